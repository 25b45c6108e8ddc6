"""Derivatives of the partial cooling rates and of the normal solution, Eqs. (a11)-(a16), (2.9), (2.10).

Independent references (deltamix.hp.checks): mpmath.diff of cooling.partial_cooling_rates with
gamma2 = (1 - x1 gamma1)/x2; the eigenvectors of the mpmath.diff Jacobian of the unsteady
homogeneous equations d Delta*/d tau = Delta* zeta0*/2, d gamma1/d tau = gamma1 (zeta0* - zeta1*);
the flow of those equations integrated at high precision (trajectory_slope); and the normal
solution gamma1(x1, Delta*) rebuilt at neighbouring x1 at fixed Delta* (normal_solution_dx1).
"""
from __future__ import annotations

import mpmath
import numpy as np
import pytest

from deltamix.derivatives import NoNormalSolution, dgamma1_ddelta_roots, normal_solution
from deltamix.hp import checks
from deltamix.parameters import Mixture
from deltamix.steady_state import solve_hss

# a mixture whose steady point is a stable focus of the homogeneous relaxation (found by sampling)
FOCUS = dict(mass_ratio=25.78136255358638, diameter_ratio=76.68252269711607, x1=0.06641542053547823,
             alpha11=0.9923887631356604, alpha22=0.7049015106486061, alpha12=0.3136208973752993, dim=2)

# hand-picked cases for the expensive constructions: generic d=2, near-elastic d=2, nearly
# degenerate relaxation rates (lam_f/lam_s ~ 1.14) in d=3
CASES = [
    dict(mass_ratio=4.0, diameter_ratio=2.0, x1=0.5, alpha11=0.7, alpha22=0.7, alpha12=0.7, dim=2),
    dict(mass_ratio=0.5, diameter_ratio=0.2, x1=0.3, alpha11=1 - 1e-6, alpha22=1 - 1e-6, alpha12=1 - 1e-6, dim=2),
    dict(mass_ratio=0.04865282476657522, diameter_ratio=0.024982993313275862, x1=0.38509513448081656,
         alpha11=0.2616121342493164, alpha22=0.18790107336660344, alpha12=0.43263079080478717, dim=3),
]


def _params(cases):
    keys = ("mass_ratio", "diameter_ratio", "x1", "alpha11", "alpha22", "alpha12")
    P = {k: np.array([c[k] for c in cases], dtype=float) for k in keys}
    P["dim"] = np.array([c["dim"] for c in cases])
    return P


def test_analytic_partials_of_zeta_match_mpmath_diff():
    """(d zeta_i*/d Delta*)_gamma1, d zeta_i*/d gamma1 and (d zeta_i*/d x1)_gamma1 (gamma2 following
    from x1 gamma1 + x2 gamma2 = 1) agree with mpmath.diff to > 25 digits on the mp path and
    > 12 digits on the float path, at the HSS and off it, for 10 random mixtures."""
    r = checks.check_derivatives_sample(10, seed=31, dps=30, trajectory=False, a16=None)
    assert not r.failures, r.failures[:3]
    for q, v in r.digits.items():
        if q.startswith("partial") and " mp " in q:
            assert v > 25, (q, v, r.worst[q])
        elif q.startswith("partial"):
            assert v > 12, (q, v, r.worst[q])


def test_a11_printed_and_slow_roots_are_the_slow_eigenvector_of_the_unsteady_equations():
    """Eq. (a11) (both root choices) equals the slope of the slow eigenvector of the mpmath.diff
    Jacobian of the unsteady homogeneous equations, to > 25 digits; B (2.10) is its eigenvalue;
    and the float path delivers a11, a16, A, B to > 10 digits. 24 random mixtures."""
    r = checks.check_derivatives_sample(24, seed=32, dps=30, trajectory=False, a16=None, partials=False)
    assert not r.failures, r.failures[:3]
    assert r.extra["printed root is the fast one"] == []
    assert r.extra["focus classification disagrees"] == []
    assert r.digits["a11 slow root vs Jacobian slow slope"] > 25
    assert r.digits["a11 printed root vs Jacobian slow slope"] > 25
    assert r.digits["B (2.10) vs slow eigenvalue"] > 25
    for q in ("a11 float path vs mp", "a16 float path vs mp", "A (2.9) float path vs mp", "B (2.10) float path vs mp"):
        assert r.digits[q] > 10, (q, r.digits[q], r.worst[q])


def test_a16_is_the_x1_slope_of_the_normal_solution_at_fixed_delta_star():
    """Eq. (a16) equals d/dx1 of the normal solution gamma1(x1, Delta*) at fixed Delta* = Delta*_s,
    rebuilt from the steady points and slow eigen-slopes at x1 +- 1e-8 min(x1, x2) (> 13 digits; the central
    difference has an O(1e-16) error). It is not the derivative along the HSS."""
    for c in CASES:
        mix = Mixture(**c)
        with mpmath.workdps(30):
            s = solve_hss(mix, precision="mp", dps=40)
            ns = normal_solution(mix.to_mp(), s, root="printed")
            est = checks.normal_solution_dx1(mix, dps=30, slope="jacobian")
            assert checks.digits(ns.dgamma1_dx1, est, scale=abs(ns.dgamma1_dx1) + abs(s.gamma1)) > 13
            # the derivative along the HSS (Delta*_s moving with x1) is a different quantity
            h = mpmath.mpf(10) ** -8
            x1 = mpmath.mpf(c["x1"])
            sp = solve_hss(mix.to_mp().replace(x1=x1 + h), precision="mp", dps=40)
            sm = solve_hss(mix.to_mp().replace(x1=x1 - h), precision="mp", dps=40)
            along = (sp.gamma1 - sm.gamma1) / (2 * h)
            if c["mass_ratio"] != 1:
                assert checks.digits(along, est) < 3


@pytest.mark.slow
def test_a11_and_a16_match_the_slope_of_unsteady_homogeneous_trajectories():
    """Integrating the unsteady homogeneous equations from generic states near the steady point
    (two trajectories, Gragg-Bulirsch-Stoer at ~40 digits) gives the curve gamma1(Delta*) that
    generic states approach; its slope at the steady point equals a11 (> 15 digits), and the
    same construction at x1 +- 1e-8 min(x1, x2) gives a16 (> 13 digits). Cases: generic, near-elastic
    (alpha = 1 - 1e-6, stiff: lam_f/lam_s ~ 1e6), nearly degenerate rates in d = 3."""
    r = checks.check_derivatives_sample(len(CASES), seed=None, dps=30, params=_params(CASES),
                                        trajectory=True, a16="trajectory", a16_every=2, partials=False)
    assert not r.failures, r.failures[:3]
    assert r.digits["a11 slow root vs unsteady-trajectory slope"] > 15
    assert r.digits["slow eigenvalue Jacobian vs trajectory"] > 14
    assert r.digits["a16 vs normal solution at neighbouring x1 (trajectory)"] > 13


@pytest.mark.slow
def test_generic_trajectories_approach_the_steady_point_along_the_printed_root_of_a11():
    """The literal construction: two trajectories of the unsteady equations from far generic states
    ((1.2, 0.9) and (0.8, 1.1) times (Delta*_s, gamma1_s)), integrated until |Delta* - Delta*_s| has
    shrunk by 1e-7; the chords of the curve gamma1(Delta*) they trace, extrapolated to the steady
    point from both sides, give the printed a11 root to > 10 digits, not the fast root."""
    mix = Mixture(**CASES[0])
    with mpmath.workdps(30):
        s = solve_hss(mix, precision="mp", dps=40)
        ns = normal_solution(mix.to_mp(), s, root="printed")
        p = checks._mp_params(mix.to_mp())
        est, tp, tm = checks.approach_slope_estimate(p, s.delta_star, s.gamma1)
        (_, g_slow), (_, g_fast) = checks.jacobian_slopes(p, s.delta_star, s.gamma1)
        assert checks.digits(est, ns.dgamma1_ddelta) > 10
        assert checks.digits(est, g_fast) < 1
        # the chords converge monotonically towards the slow root on both sides
        for t in (tp, tm):
            errs = [abs(c - ns.dgamma1_ddelta) for (_, _, c, _) in t]
            assert all(b < a for a, b in zip(errs, errs[1:]))


def test_printed_root_of_a11_is_the_slow_root_throughout_the_sampled_range():
    """Over 40000 random mixtures (issue's range, d = 2 and 3) the root printed in Eq. (a11) is
    always the slow one (the normal solution) wherever a real root exists. Where Y^2 - 4XZ < 0 the
    steady point is a focus (complex relaxation rates): no real normal solution; this happens in
    ~0.1% (d = 2) and ~2% (d = 3) of the sample, for strongly disparate mixtures."""
    P = checks.sample_parameters(40000, seed=33)
    n_focus = {}
    for d, mix, idx in checks.sample_mixtures(P):
        s = solve_hss(mix)
        pr, ot, M, N = dgamma1_ddelta_roots(mix, s.gamma1, s.gamma2, s.delta_star, errors="mask")
        real = np.isfinite(pr)
        lam_p = np.abs(s.delta_star * (M + N * pr))[real]
        lam_o = np.abs(s.delta_star * (M + N * ot))[real]
        assert np.all(lam_p <= lam_o)
        n_focus[d] = int((~real).sum())
    assert 0 < n_focus[2] < 0.01 * np.sum(P["dim"] == 2)
    assert 0 < n_focus[3] < 0.05 * np.sum(P["dim"] == 3)


def test_focus_steady_points_have_complex_relaxation_rates_and_no_normal_solution():
    """Y^2 - 4XZ < 0 in Eq. (a11) <=> complex eigenvalues of the mpmath.diff Jacobian of the
    unsteady equations (a stable focus); normal_solution raises NoNormalSolution there."""
    mix = Mixture(**FOCUS)
    with mpmath.workdps(30):
        s = solve_hss(mix, precision="mp", dps=40)
        assert checks.jacobian_slopes(checks._mp_params(mix.to_mp()), s.delta_star, s.gamma1) is None
        with pytest.raises(NoNormalSolution):
            normal_solution(mix.to_mp(), s)
    with pytest.raises(NoNormalSolution):
        normal_solution(mix, solve_hss(mix))


@pytest.mark.parametrize("x1", [1 - 1e-4, 1 - 1e-6])
def test_float_a11_keeps_12_digits_when_species_1_dominates(x1):
    """Y and Z of (a11.1) are formed without O(x2) cancellations (x1 gamma1 + x2 gamma2 = 1)."""
    mix = Mixture(4.0, 2.0, x1, 0.6, 0.8, 0.7, dim=2)
    ns = normal_solution(mix, solve_hss(mix))
    with mpmath.workdps(40):
        me = checks.exact_mp(mix)
        ref = normal_solution(me, solve_hss(me, precision="mp", dps=40))
        assert checks.digits(ns.dgamma1_ddelta, ref.dgamma1_ddelta) > 12


@pytest.mark.parametrize("x1", [1e-4, 1e-6, 0.5])
def test_float_a11_keeps_14_digits_when_species_1_is_rare_or_balanced(x1):
    mix = Mixture(4.0, 2.0, x1, 0.6, 0.8, 0.7, dim=2)
    ns = normal_solution(mix, solve_hss(mix))
    with mpmath.workdps(40):
        me = checks.exact_mp(mix)
        ref = normal_solution(me, solve_hss(me, precision="mp", dps=40))
        assert checks.digits(ns.dgamma1_ddelta, ref.dgamma1_ddelta) > 14
