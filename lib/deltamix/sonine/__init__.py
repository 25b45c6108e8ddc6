"""Navier-Stokes coefficients of the Delta-model mixture to order N in Sonine polynomials
(issue 17; derivation and checks: docs/sonine_galerkin.md).

``sonine_coefficients(mix, hss, ns, order)`` gives D*, D_p*, D_T*, D''*, L*, lambda*, eta* of the
order-N Galerkin (``galerkin``) with exact collision matrix elements (``elements``, Gauss rules of
``rules``); ``order="converged"`` extrapolates in N (``extrapolate``). ``transport.coefficients(mix,
sonine_order=N)`` is the entry point of the package; ``mono`` holds the one-species limit and ``ihs``
the one-species inelastic hard spheres (Delta = 0) around the cooling state.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .galerkin import tensor_galerkin, vector_galerkin

__all__ = ["SONINE_KEYS", "CONVERGED_ORDERS", "check_order", "SonineCoefficients", "sonine_coefficients",
           "coefficient_sequence", "aitken", "extrapolate", "extrapolate_sequence"]

#: the coefficients the Galerkin replaces (the rest of ``transport.Coefficients`` does not depend on N)
SONINE_KEYS = ("D", "D_p", "D_T", "D_pp", "L", "lam", "eta")
#: the orders "converged" uses: Aitken on the last three (6, 7, 8), error from the shift against
#: Aitken on (5, 6, 7) (``extrapolate``)
CONVERGED_ORDERS = (5, 6, 7, 8)


def check_order(order):
    """``order`` unchanged if it is an integer >= 0 or "converged", else ValueError naming it."""
    if isinstance(order, str):
        if order != "converged":
            raise ValueError(f"sonine_order must be an integer >= 0 or 'converged'; got {order!r}")
        return order
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or order < 0:
        raise ValueError(f"sonine_order must be an integer >= 0 or 'converged'; got {order!r}")
    return int(order)


class SonineCoefficients(NamedTuple):
    """D*, D_p*, D_T*, D''*, L*, lambda*, eta* at one order (``error`` is None) or extrapolated
    (``error``: a dict of the same keys, |extrapolated - value at the highest order|)."""

    D: object
    D_p: object
    D_T: object
    D_pp: object
    L: object
    lam: object
    eta: object
    order: object
    error: object = None


def _at_order(mix, hss, ns, N, path="quadrature"):
    v = vector_galerkin(mix, hss.gamma1, hss.gamma2, hss.delta_star, ns.dgamma1_ddelta, ns.dgamma1_dx1,
                        ns.B, ns.dzeta0_dx1, N, path=path)
    eta = tensor_galerkin(mix, hss.gamma1, hss.gamma2, hss.delta_star, N, path=path)
    return SonineCoefficients(v.D, v.D_p, v.D_T, v.D_pp, v.L, v.lam, eta, N)


def aitken(a, b, c):
    """Aitken's Delta^2 extrapolation of the sequence a, b, c (last three orders) and its error
    estimate |extrapolated - c|; where the differences do not shrink geometrically (ratio outside
    (-1, 1) or a zero denominator) it returns c with error |c - b| (no extrapolation)."""
    d1, d2 = b - a, c - b
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(d1 != 0, d2 / np.where(d1 != 0, d1, 1), 0.0)
        ok = (np.abs(r) < 0.9) & (d1 != 0)
        ext = np.where(ok, c + d2 * r / np.where(ok, 1 - r, 1), c)
    err = np.where(ok, np.abs(ext - c), np.abs(c - b))
    return ext, err


def extrapolate(a, b, c, e):
    """(value, error) from four successive orders a, b, c, e: value = Aitken(b, c, e); error =
    max(|value - e|, |value - Aitken(a, b, c)|), i.e. the correction itself or, if larger, how much
    the extrapolation moved when one more order was added (the sequences of the figure mixtures are
    not monotone below N ~ 5, docs/sonine_galerkin.md Sec. 8)."""
    v, err = aitken(b, c, e)
    v0, _ = aitken(a, b, c)
    return v, np.maximum(err, np.abs(v - v0))


def extrapolate_sequence(seq):
    """({key: value}, {key: error}) of ``extrapolate`` on four ``SonineCoefficients`` at
    successive orders (CONVERGED_ORDERS), for every key of SONINE_KEYS."""
    vals, errs = {}, {}
    for key in SONINE_KEYS:
        vals[key], errs[key] = extrapolate(*(np.asarray(getattr(s, key), dtype=float) for s in seq))
    return vals, errs


def coefficient_sequence(mix, hss, ns, orders, path="quadrature"):
    """[SonineCoefficients at each N in ``orders``] (float path)."""
    return [_at_order(mix, hss, ns, int(N), path) for N in orders]


def sonine_coefficients(mix, hss, ns, order, path="quadrature"):
    """The seven Sonine-dependent coefficients at ``order`` (integer N >= 0; mp or float) or
    ``"converged"`` (float path: ``extrapolate`` on the orders CONVERGED_ORDERS; several seconds
    per mixture in d = 3). ``hss`` and ``ns`` are the HSS and the normal solution
    (``steady_state.solve_hss``, ``derivatives.normal_solution``). path: "quadrature" (default)
    or "fast" (``sonine.fast``: precomputed tables, for large batches, ~1e-12 relative)."""
    order = check_order(order)
    if order != "converged":
        return _at_order(mix, hss, ns, order, path)
    vals, errs = extrapolate_sequence(coefficient_sequence(mix, hss, ns, CONVERGED_ORDERS, path))
    return SonineCoefficients(*(vals[k] for k in SONINE_KEYS), "converged", errs)
