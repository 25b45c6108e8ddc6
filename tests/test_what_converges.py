"""docs/findings.md entry 31 (docs/what_converges.md): the marginal curves Lambda = 0 of Figs.
figg0, 3 and 4 with the order-N Sonine Galerkin (docs/sonine_galerkin.md) against the paper's
(a1)-(a3) and the committed DSMC signs (figures/data/fig_segregation_dsmc.csv, issue 11).

N = 4 is the order of the corrected figures in d = 2 (config entries fig_g0_sonine, fig3_sonine,
fig4_sonine; fast path); the fig_g0 statement is also checked with the converged values (quadrature
path, extrapolation in N)."""
import csv
from pathlib import Path

import numpy as np
import pytest

from deltamix import Mixture
from deltamix.dsmc.zero_flux import resolved_sign
from deltamix.segregation import segregation_indicator
from deltamix.transport import coefficients

REPO = Path(__file__).resolve().parents[1]
N_FIG = 4


def _indicator(mix, g_star, sonine_order=None, path="fast"):
    opts = {} if sonine_order is None else dict(sonine_order=sonine_order, sonine_path=path)
    return np.asarray(segregation_indicator(mix, g_star, coeffs=coefficients(mix, **opts)), float)


def _dsmc_points():
    with open(REPO / "figures" / "data" / "fig_segregation_dsmc.csv") as f:
        return [r for r in csv.DictReader(f) if r["series"].startswith("reference")]


def test_sonine_marginal_curves_give_the_dsmc_sign_at_every_resolved_point_where_a1_a3_miss_some():
    """Every DSMC point of the three planes whose sign of Lambda is resolved at 3 SE has the sign of
    the N = 4 Galerkin's Lambda; the paper's (a1)-(a3) miss the sign at three points of Fig. figg0
    (D_T* of (a2) has the wrong sign there, entry 22) and at none of Figs. 3 and 4."""
    miss_paper, miss_sonine, n = {}, [], 0
    for r in _dsmc_points():
        s = resolved_sign(float(r["lambda"]), float(r["lambda_se"]), 3.0)
        if s == 0:
            continue
        n += 1
        mix = Mixture(float(r["mass_ratio"]), float(r["diameter_ratio"]), float(r["x1"]), float(r["alpha11"]),
                      float(r["alpha22"]), float(r["alpha12"]), dim=2)
        g = float(r["g_star"])
        if np.sign(_indicator(mix, g, N_FIG)) != s:
            miss_sonine.append((r["panel"], r["point"]))
        if np.sign(_indicator(mix, g)) != s:
            miss_paper.setdefault(r["panel"], []).append(r["point"])
    assert n >= 12
    assert not miss_sonine, miss_sonine
    assert sorted(miss_paper) == ["fig_g0"] and len(miss_paper["fig_g0"]) == 3, miss_paper


def test_fig_g0_marginal_curve_moves_to_equal_masses_converged():
    """Fig. figg0 (g* = 0, x1 = 0.5, alpha = 0.5): sign(Lambda) = sign(D_T*). With the Galerkin the
    marginal curve lies within 15 % of m1/m2 = 1 for every sigma1/sigma2 in 1.5-4 (Lambda < 0 at
    m1/m2 = 0.85, > 0 at 1.15), while (a2) gives Lambda < 0 at both; the same holds converged in N."""
    sig = np.array([1.5, 2.5, 4.0, 1.5, 2.5, 4.0])
    m = np.array([0.85, 0.85, 0.85, 1.15, 1.15, 1.15])
    mix = Mixture(m, sig, 0.5, 0.5, 0.5, 0.5, dim=2)
    expect = np.sign(m - 1)
    assert np.all(np.sign(_indicator(mix, 0.0, N_FIG)) == expect)
    assert np.all(_indicator(mix, 0.0) < 0)
    conv = Mixture(np.array([0.85, 1.15]), 2.5, 0.5, 0.5, 0.5, 0.5, dim=2)
    assert np.all(np.sign(_indicator(conv, 0.0, "converged", path="quadrature")) == [-1, 1])


def test_fig4_marginal_curve_rises_by_five_to_fifteen_percent_and_fig3_does_not_move():
    """Fig. 4 (g* = -2, sigma1/sigma2 = 2): the Galerkin's curve lies 5-15 % above the paper's in
    m1/m2 (between them Lambda > 0 with the Galerkin, < 0 with (a1)-(a3); paper's curve from
    figures/data/fig4.csv: 0.805, 0.941, 1.0 at alpha = 0.1, 0.55, 1). Fig. 3 (|g*| -> infinity,
    sign(D_p*)): the two curves agree to 1 % in m1/m2 at alpha11 = 0.1, 0.55, 1."""
    a = np.array([0.1, 0.55, 1.0])
    paper_curve = np.array([0.805, 0.941, 1.0])
    for f, paper_sign, sonine_sign in ((1.05, -1, 1), (0.95, 1, 1), (1.15, -1, -1)):
        mix = Mixture(f * paper_curve, 2.0, 0.5, a, a, a, dim=2)
        assert np.all(np.sign(_indicator(mix, -2.0)) == paper_sign), f
        assert np.all(np.sign(_indicator(mix, -2.0, N_FIG)) == sonine_sign), f
    fig3_curve = np.array([0.686, 0.849, 1.05])
    for f, s in ((0.99, 1), (1.01, -1)):
        mix = Mixture(f * fig3_curve, 2.0, 0.5, a, 0.9, 0.5 * (a + 0.9), dim=2)
        assert np.all(np.sign(_indicator(mix, -np.inf)) == s), f
        assert np.all(np.sign(_indicator(mix, -np.inf, N_FIG)) == s), f


def test_fig3_marginal_curve_is_where_the_only_source_of_D_p_vanishes_at_every_order():
    """D_p*'s only source is Y_1 = 1 - rho1/(rho x1 gamma1) (docs/sonine_galerkin.md Eq. (S5)), so at
    the mixture of Fig. 3's plane (alpha11 = 0.55) where x1 gamma1 = rho1/rho, D_p* vanishes at every
    order: (a1), N = 1, 2, 4 (fast path), to 1e-12 of its size a few per cent away."""
    from scipy.optimize import brentq
    from deltamix.steady_state import solve_hss

    def mix(m):
        return Mixture(m, 2.0, 0.5, 0.55, 0.9, 0.725, dim=2)

    def y1(m):
        h = solve_hss(mix(m))
        rho1 = 0.5 * m / (0.5 * m + 0.5)
        return float(0.5 * h.gamma1 - rho1)

    m0 = brentq(y1, 0.5, 1.5, xtol=1e-14)
    scale = abs(float(coefficients(mix(1.05 * m0)).D_p))
    for opts in ({}, dict(sonine_order=1), dict(sonine_order=2), dict(sonine_order=4, sonine_path="fast")):
        assert abs(float(coefficients(mix(m0), **opts).D_p)) < 1e-12 * scale, opts


@pytest.mark.slow
def test_order_four_fig4_marginal_mass_ratio_is_the_converged_one_to_two_per_mille():
    """~1 min: docs/derivations/marginal_curve_convergence.py's largest difference, Fig. 4 at alpha = 0.1
    (g* = -2): the zero in m1/m2 of Lambda with the converged Galerkin (quadrature) lies within 0.2 % of
    the order-4 zero (0.887), and both more than 8 % above the paper's (0.805)."""
    from scipy.optimize import brentq

    def lam(m, **opts):
        return float(_indicator(Mixture(m, 2.0, 0.5, 0.1, 0.1, 0.1, dim=2), -2.0, **opts))

    m4 = brentq(lambda m: lam(m, sonine_order=4), 0.7, 1.2, xtol=1e-8)
    mp = brentq(lam, 0.7, 1.2, xtol=1e-8)
    lo, hi = 0.998 * m4, 1.002 * m4
    assert lam(lo, sonine_order="converged", path="quadrature") > 0 > lam(hi, sonine_order="converged",
                                                                           path="quadrature")
    assert m4 > 1.08 * mp
