"""Numerical backend dispatch: float64 numpy arrays (fast path) or mpmath scalars (truth path).

Formulas in this package are written once, with the functions below, so that the same code
evaluates on numpy arrays (broadcasting) and on ``mpmath.mpf`` scalars at any precision.
"""
from __future__ import annotations

import math

import mpmath
import numpy as np

__all__ = ["is_mp", "sqrt", "pi", "gamma", "cd", "asarray", "num"]


def is_mp(*xs) -> bool:
    """True if any argument is an mpmath number (then the mpmath path is used)."""
    return any(isinstance(x, (mpmath.mpf, mpmath.mpc)) for x in xs)


def sqrt(x):
    return mpmath.sqrt(x) if is_mp(x) else np.sqrt(x)


def pi(*likes):
    """pi as an mpf (current precision) if any of ``likes`` is an mpmath number, else a float."""
    return +mpmath.pi if is_mp(*likes) else math.pi


def gamma(x, like=None):
    return mpmath.gamma(x) if is_mp(like, x) else math.gamma(x)


def cd(d, like=None):
    """The recurring dimensional factor pi^((d-1)/2) / (d Gamma(d/2)).

    Eq. (1.29.2) has 4 cd in front of its first sum and 4 sqrt(pi) cd in front of its second;
    Eq. (a4) has 2 cd; Eq. (n2) has sqrt(2) cd.
    """
    if is_mp(like):
        d = mpmath.mpf(d)
        return mpmath.pi ** ((d - 1) / 2) / (d * mpmath.gamma(d / 2))
    return math.pi ** ((d - 1) / 2) / (d * math.gamma(d / 2))


def asarray(x):
    """numpy float array unless x is an mpmath scalar (kept as is)."""
    if is_mp(x):
        return x
    return np.asarray(x, dtype=float)


def num(x, like=None):
    """The constant x as an mpf if ``like`` is an mpmath number, else as a float."""
    return mpmath.mpf(x) if is_mp(like) else float(x)
