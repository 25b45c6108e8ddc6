"""Shared pytest fixtures (keep minimal)."""

import mpmath
import pytest


@pytest.fixture(autouse=True)
def _restore_mpmath_precision():
    """Each test starts and ends at the same global mpmath precision: a test that sets
    mpmath.mp.dps must not change the precision seen by later tests (order independence)."""
    prec = mpmath.mp.prec
    yield
    mpmath.mp.prec = prec
