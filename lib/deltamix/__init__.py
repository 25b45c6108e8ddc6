"""deltamix: kinetic theory of a dilute binary granular mixture in the Delta-model.

Reproduction of V. Garzó, R. Brito and R. Soto, "Applications of the kinetic theory for a model
of a confined quasi-two dimensional granular mixture: stability analysis and thermal diffusion
segregation". See docs/API.md for where each equation lives.
"""
from .parameters import Mixture, ParameterError, relabel
from .steady_state import HSSNotFound, SteadyState, solve_hss

__all__ = ["Mixture", "ParameterError", "relabel", "HSSNotFound", "SteadyState", "solve_hss"]
__version__ = "0.1.0"
