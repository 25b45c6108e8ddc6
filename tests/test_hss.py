"""Homogeneous steady state, Eq. (n1) with Eq. (1.29.2): closed forms, residuals, float vs mp.

Independent references: the closed-form root of Eq. (n2) and an mpmath root of its quadratic;
Eqs. (2.13), (2.14) for mechanically equivalent particles; a second, literal transcription of
Eq. (1.29.2) in deltamix.hp.checks (PrintedZeta); the mpmath HSS at 40 digits.
"""
from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest

from deltamix import diffusion
from deltamix.cooling import delta_star_mono, partial_cooling_rates, zeta0_mono
from deltamix.derivatives import normal_solution
from deltamix.hp import checks
from deltamix.hp.hss_mp import solve_hss_mp
from deltamix.parameters import Mixture
from deltamix.steady_state import solve_hss

ALPHAS = [1e-3, 0.05, 0.3, 0.5, 0.7, 0.9, 0.99, 1 - 1e-6, 1.0]


def cd(d):
    return math.pi ** ((d - 1) / 2) / (d * math.gamma(d / 2))


# ----------------------------------------------------------------------------- monocomponent limit
@pytest.mark.parametrize("d", [2, 3])
def test_delta_star_mono_is_the_positive_root_of_eq_n2(d):
    """delta_star_mono(alpha) (the closed form quoted after Eq. (n2)) is the positive zero of zeta0*
    of Eq. (n2): evaluated at 30 digits and compared with mpmath's roots of
    -2 D^2 - sqrt(2 pi) alpha D + (1 - alpha^2) = 0; zeta0_mono vanishes there."""
    with mpmath.workdps(50):
        for a in ALPHAS:
            am = mpmath.mpf(a)
            roots = mpmath.polyroots([-2, -mpmath.sqrt(2 * mpmath.pi) * am, 1 - am**2], extraprec=100)
            pos = max(mpmath.re(r) for r in roots)
            D = delta_star_mono(am)
            assert D >= 0
            assert abs(D - pos) <= mpmath.mpf(10) ** -35 * max(pos, mpmath.mpf(10) ** -50)
            terms = 1 + am**2 + 2 * D**2 + mpmath.sqrt(2 * mpmath.pi) * am * D
            assert abs(zeta0_mono(am, D, dim=d)) <= mpmath.mpf(10) ** -45 * terms


def test_delta_star_mono_float_is_accurate_to_1e_14_away_from_the_elastic_limit():
    for a in [1e-3, 0.05, 0.3, 0.5, 0.7, 0.9]:
        with mpmath.workdps(30):
            ref = delta_star_mono(mpmath.mpf(a))
        assert abs(delta_star_mono(a) - float(ref)) <= 1e-14 * float(ref)


def test_delta_star_mono_float_is_accurate_to_1e_14_near_the_elastic_limit():
    for a in [0.99, 1 - 1e-6]:
        with mpmath.workdps(30):
            ref = delta_star_mono(mpmath.mpf(a))
        assert abs(delta_star_mono(a) - float(ref)) <= 1e-14 * float(ref)


@pytest.mark.parametrize("d", [2, 3])
def test_eq_1_29_2_reduces_to_eq_n2_for_mechanically_equivalent_particles(d):
    """gamma1 = gamma2 = 1, m1 = m2, sigma1 = sigma2, alpha_ij = alpha: zeta1* = zeta2* = zeta0* of (n2),
    for any Delta* and any x1."""
    rng = np.random.default_rng(11)
    a = rng.uniform(0, 1, 50)
    D = rng.uniform(0, 2, 50)
    x1 = rng.uniform(0.01, 0.99, 50)
    mix = Mixture.common(1.0, 1.0, x1, a, dim=d)
    z1, z2 = partial_cooling_rates(mix, np.ones(50), np.ones(50), D)
    ref = zeta0_mono(a, D, dim=d)
    scale = math.sqrt(2) * cd(d) * (1 + a**2 + 2 * D**2 + math.sqrt(2 * math.pi) * a * D)
    assert np.all(np.abs(z1 - ref) <= 1e-14 * scale)
    assert np.all(np.abs(z2 - ref) <= 1e-14 * scale)


@pytest.mark.parametrize("d", [2, 3])
def test_hss_of_mechanically_equivalent_particles_is_the_monocomponent_state(d):
    """solve_hss gives Delta* = delta_star_mono(alpha) (closed form evaluated at 30 digits) and
    T1 = T2 = T for m1 = m2, sigma1 = sigma2, including alpha = 1 - 1e-6."""
    a = np.array([a for a in ALPHAS if a < 1])
    x1 = np.linspace(0.05, 0.95, a.size)
    s = solve_hss(Mixture.common(1.0, 1.0, x1, a, dim=d))
    with mpmath.workdps(30):
        ref = np.array([float(delta_star_mono(mpmath.mpf(v))) for v in a])
    assert np.all(np.abs(s.delta_star - ref) <= 1e-12 * ref)
    assert np.all(np.abs(s.gamma1 - 1) <= 1e-12) and np.all(np.abs(s.gamma2 - 1) <= 1e-12)


@pytest.mark.parametrize("d", [2, 3])
def test_eqs_2_13_and_2_14_for_mechanically_equivalent_particles(d):
    """(d zeta0*/d Delta*)_s = -sqrt(2) cd (sqrt(2 pi) alpha + 4 Delta*) (2.13) and
    B = -(cd/sqrt(2)) Delta* (sqrt(2 pi) alpha + 4 Delta*) < 0 (2.14); d gamma1/d Delta* = 0 and A = 0."""
    a = np.array([0.05, 0.3, 0.5, 0.7, 0.9, 0.99, 1 - 1e-4])
    mix = Mixture.common(1.0, 1.0, np.full(a.size, 0.3), a, dim=d)
    s = solve_hss(mix)
    ns = normal_solution(mix, s, root="printed")
    D = s.delta_star
    k = math.sqrt(2 * math.pi) * a + 4 * D
    assert np.allclose(ns.dzeta0_ddelta, -math.sqrt(2) * cd(d) * k, rtol=1e-12, atol=0)
    assert np.allclose(ns.B, -cd(d) / math.sqrt(2) * D * k, rtol=1e-12, atol=0)
    assert np.all(ns.B < 0)
    # the printed root of (a11) is the one that vanishes for mechanically equivalent particles
    assert np.all(np.abs(ns.dgamma1_ddelta) <= 1e-12)
    # A (2.9) = 0: compare with the size of the partial x1-derivatives that enter it
    size = np.abs(ns.partials.d_x1[0]) + np.abs(ns.partials.d_x1[1]) + cd(d)
    assert np.all(np.abs(ns.A) <= 1e-12 * size)


@pytest.mark.parametrize("d", [2, 3])
def test_pressure_and_thermal_diffusion_vanish_for_mechanically_equivalent_particles(d):
    """D_p* = D_T* = 0 (Sec. II, after Eq. (2.10)) through Eqs. (a1), (a2), (a4)."""
    a = np.array([0.1, 0.5, 0.8, 0.95, 1 - 1e-5])
    x1 = np.array([0.1, 0.3, 0.5, 0.7, 0.9])
    mix = Mixture.common(1.0, 1.0, x1, a, dim=d)
    s = solve_hss(mix)
    ns = normal_solution(mix, s, root="printed")
    nuD = diffusion.nu_D(mix, s.gamma1, s.gamma2, s.delta_star)
    Dp = diffusion.D_p(mix, s.gamma1, nuD)
    DT = diffusion.D_T(mix, s.delta_star, ns.dgamma1_ddelta, ns.dzeta0_ddelta, Dp, nuD)
    Dst = diffusion.D(mix, s.gamma1, ns.dgamma1_dx1, ns.dzeta0_dx1, Dp, DT, nuD)
    assert np.all(np.abs(Dp) <= 1e-12 * x1 / nuD)
    assert np.all(np.abs(DT) <= 1e-12 * x1 / nuD)
    assert np.all(Dst > 0)


# ----------------------------------------------------------------------------- residuals
def test_partial_cooling_rates_match_the_printed_eq_1_29_2():
    """cooling.py's rearranged formula equals a literal transcription of Eq. (1.29.2) at generic,
    non-steady states (gamma1, gamma2 independent), to ~30 digits at 40-digit precision."""
    P = checks.sample_parameters(40, seed=7)
    rng = np.random.default_rng(8)
    worst = 99.0
    with mpmath.workdps(40):
        for d, mix, idx in checks.sample_mixtures(P):
            for k in range(len(idx)):
                m = mix.at(k).to_mp()
                g1, g2 = (mpmath.mpf(v) for v in 10 ** rng.uniform(-1, 1, 2))
                D = mpmath.mpf(rng.uniform(0, 3))
                ours, sc = checks.zeta_printed(checks._mp_params(m), g1, g2, D, terms=True)
                theirs = partial_cooling_rates(m, g1, g2, D)
                worst = min(worst, *(checks.digits(ours[i], theirs[i], scale=sc[i]) for i in range(2)))
    assert worst > 35


def _zeta_terms_numpy(mix, g1, g2, D):
    """|terms| of Eq. (1.29.2) as printed (each product separately), numpy, per species."""
    m = {1: mix.mass_ratio, 2: 1.0}
    mbar = (m[1] + 1) / 2
    sig = {1: mix.diameter_ratio, 2: 1.0}
    sig12 = (sig[1] + 1) / 2
    x = {1: mix.x1, 2: 1 - mix.x1}
    al = {(1, 1): mix.alpha11, (2, 2): mix.alpha22, (1, 2): mix.alpha12, (2, 1): mix.alpha12}
    g = {1: g1, 2: g2}
    d = mix.dim
    k1 = 4 * cd(d)
    k2 = 4 * math.sqrt(math.pi) * cd(d)
    out = []
    for i in (1, 2):
        th_i = m[i] / (mbar * g[i])
        sc = 0
        for j in (1, 2):
            th_ij = m[i] * g[j] / (m[j] * g[i])
            mu_ji = m[j] / (m[i] + m[j])
            w = x[j] * ((sig[i] + sig[j]) / 2 / sig12) ** (d - 1) * mu_ji
            a = al[(i, j)]
            t1 = k1 * w * (1 + a) * np.sqrt((1 + th_ij) / th_i)
            sc = sc + t1 * (1 + mu_ji * (1 + a) * (1 + th_ij) / 2) + k2 * w * D * (
                2 * mu_ji * D * np.sqrt(th_i * (1 + th_ij) / math.pi) + 1 + mu_ji * (1 + a) * (1 + th_ij))
        out.append(sc)
    return out


def test_float_hss_residual_is_below_1e_12_of_the_terms_on_20000_mixtures():
    """|zeta_i*| at the float HSS, relative to the sum of the absolute values of the individual
    products in Eq. (1.29.2), is < 1e-12 over the issue's parameter range (20000 mixtures)."""
    P = checks.sample_parameters(20000, seed=21)
    for d, mix, idx in checks.sample_mixtures(P):
        s = solve_hss(mix)
        z = partial_cooling_rates(mix, s.gamma1, s.gamma2, s.delta_star)
        scale = _zeta_terms_numpy(mix, s.gamma1, s.gamma2, s.delta_star)
        for i in (0, 1):
            rel = np.abs(z[i]) / scale[i]
            assert np.all(rel < 1e-12), (d, i, float(rel.max()), mix.at(int(np.argmax(rel))).as_dict())


def test_mp_hss_residual_is_below_1e_40_and_independent_of_the_start():
    """The 40-digit HSS satisfies the printed Eq. (1.29.2) to ~40 digits relative to its terms; its
    start was only 6 digits (so findroot did the work), and a start shifted by 1% (T1/T2 and Delta*) converges to the
    same root to > 38 digits."""
    r = checks.check_hss_sample(60, seed=5, dps=40, restart_every=3)
    assert not r.failures, r.failures[:3]
    assert r.digits["residual |zeta_i*|/sum|terms| (printed)"] > 39
    assert r.digits["x1 gamma1 + x2 gamma2 = 1"] > 39
    assert r.extra["max digits start vs mp root"] < 11     # 6-digit start, never accidentally the root
    assert r.extra["restarts that did not converge"] == 0
    assert r.digits["mp root vs mp root from 1%-shifted start"] > 38
    assert "restarts that returned a complex root" not in r.extra
    assert r.digits["cooling.py vs printed (1.29.2), off-steady"] > 40


# ----------------------------------------------------------------------------- float vs mp
@pytest.mark.slow
@pytest.mark.parametrize("seed", [2024, 2025])
def test_float_hss_agrees_with_mp_to_1e_12_on_2000_random_mixtures(seed):
    """Float solve_hss vs the mpmath HSS (40 digits) over 2 x 1000 random mixtures (one sample per
    seed, split so that each test stays < 60 s) across the issue's range: mass and diameter ratios
    1e-2..1e2 (log-uniform), x1 in (0, 1), d in {2, 3}, alpha_ij in (0, 1) with 20% of them in
    [1 - 1e-3, 1 - 1e-9] (near-elastic). Relative agreement of Delta*, gamma1, T1/T2 better than
    1e-12 (the issue asks for 1e-10; measured worst ~1e-14). Measured cost: ~40-70 ms per mp solve
    (pure-Python mpmath), two processes."""
    r = checks.check_hss_sample(1000, seed=seed, dps=40, restart_every=0, processes=2, residuals=False)
    assert not r.failures, r.failures[:3]
    for q in ("Delta* float vs mp", "gamma1 float vs mp", "T1/T2 float vs mp"):
        assert r.digits[q] > 12, (q, r.digits[q], r.worst[q])


@pytest.mark.parametrize("eps", [1e-6, 1e-9, 1e-12])
def test_float_hss_agrees_with_mp_to_1e_13_near_the_elastic_limit(eps):
    """alpha_ij = 1 - eps u (u in [0.5, 1]), 12 random mixtures each: the float HSS keeps 13 digits
    of Delta* and T1/T2 (the O(1-alpha) coefficient of zeta_i* is formed without cancellation).
    The mp mixture holds exactly the float's binary values (checks.exact_mp)."""
    rng = np.random.default_rng(77)
    n = 12
    a = 1 - eps * rng.uniform(0.5, 1, (3, n))
    mix = Mixture(10 ** rng.uniform(-2, 2, n), 10 ** rng.uniform(-2, 2, n), rng.uniform(0.05, 0.95, n),
                  a[0], a[1], a[2], dim=2)
    s = solve_hss(mix)
    with mpmath.workdps(40):
        for k in range(n):
            sm = solve_hss_mp(checks.exact_mp(mix.at(k)), dps=40)
            assert checks.digits(s.delta_star[k], sm.delta_star) > 13
            assert checks.digits(s.gamma1[k] / s.gamma2[k], sm.gamma1 / sm.gamma2) > 13


@pytest.mark.parametrize("x1", [1 - 1e-4, 1 - 1e-6, 1e-4, 1e-6])
def test_float_hss_is_well_conditioned_when_one_species_dominates(x1):
    """x1 -> 1 and x1 -> 0 both keep T1/T2 and Delta* to 1e-13 (the solver zeroes the minority
    species' cooling rate)."""
    mix = Mixture(0.0127, 6.64, x1, 0.28, 0.5, 0.6, dim=3)
    s = solve_hss(mix)
    with mpmath.workdps(40):
        sm = solve_hss_mp(checks.exact_mp(mix), dps=40)
        assert checks.digits(s.gamma1 / s.gamma2, sm.gamma1 / sm.gamma2) > 13
        assert checks.digits(s.delta_star, sm.delta_star) > 13


def test_near_elastic_mp_hss_matches_the_monocomponent_closed_form():
    """At alpha = 1 - 1e-6 (mechanically equivalent) the mp HSS equals Eq. (n2)'s root to 35 digits."""
    with mpmath.workdps(45):
        a = 1 - mpmath.mpf(10) ** -6
        m = Mixture.common(mpmath.mpf(1), mpmath.mpf(1), mpmath.mpf("0.3"), a)
        s = solve_hss_mp(m, dps=45)
        assert checks.digits(s.delta_star, delta_star_mono(a)) > 35
        assert abs(s.gamma1 - 1) < mpmath.mpf(10) ** -35


def test_mp_hss_carries_the_requested_digits_at_default_global_precision():
    mix = Mixture(4.0, 2.0, 0.5, 0.7, 0.7, 0.7)
    assert mpmath.mp.dps == 15
    s = solve_hss(mix, precision="mp", dps=40)
    with mpmath.workdps(60):
        ref = solve_hss_mp(mix, dps=60)
        assert checks.digits(s.delta_star, ref.delta_star) > 38


def test_eq_1_29_2_equals_the_weak_form_quadrature_of_the_collision_integrals():
    """zeta_i* of Eq. (1.29.2) equal -(1/(d n_i T_i)) sum_j int m_i v^2 J_ij[f_iM, f_jM] evaluated
    by quadrature of the weak form with the direct Delta-model collision rule
    (hp.collision_quadrature; exact for this moment), to > 22 digits at 25-digit precision, at the
    HSS and off it, for 4 random mixtures (d = 2 and 3)."""
    r = checks.check_cooling_quadrature(4, seed=3, dps=25)
    assert not r.failures, r.failures[:3]
    assert r.min_digits() > 22, r.summary()
