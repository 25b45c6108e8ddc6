"""High-precision (mpmath) checks: independent evaluations at 30+ digits."""
