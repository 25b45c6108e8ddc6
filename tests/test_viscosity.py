"""Shear viscosity, Eq. (a5), with the derived collision frequencies tau_ij* (docs/shear_viscosity.md).

Three independent verifications: (i) direct quadrature / Monte Carlo of the weak form,
(ii) limits (elastic Chapman-Enskog results, monocomponent IHS, mechanically equivalent
particles), (iii) relabelling symmetry and reciprocity of tau_12, tau_21.
"""
import math
import random

import mpmath
import numpy as np
import pytest

from deltamix.hp import collision_quadrature as Q
from deltamix.parameters import Mixture, relabel
from deltamix.viscosity import (nu_eta_mono, shear_collision_frequencies, shear_viscosity,
                                shear_viscosity_mono)


def _rand_mix(rng, dim, mp=False, alpha_one=False):
    u = lambda lo, hi: rng.uniform(lo, hi)
    vals = [u(0.2, 5), u(0.4, 2.5), u(0.1, 0.9)] + ([1, 1, 1] if alpha_one else [u(0.3, 1) for _ in range(3)])
    if mp:
        vals = [mpmath.mpf(f"{v:.4f}") for v in vals]
    return Mixture(*vals, dim=dim)


def eta0_elastic(d, m=1.0, T=1.0, sigma=1.0):
    """Chapman-Enskog first-Sonine (here exact-to-first-order) viscosity of elastic hard spheres
    in d dimensions: eta0 = (d+2) Gamma(d/2)/(8 pi^((d-1)/2)) sqrt(m T)/sigma^(d-1)."""
    return (d + 2) * math.gamma(d / 2) / (8 * math.pi ** ((d - 1) / 2)) * math.sqrt(m * T) / sigma ** (d - 1)


# ----------------------------------------------------------------------------- (i) quadrature
@pytest.mark.parametrize("seed", [11, 12, 13])
def test_tau_closed_forms_equal_weak_form_quadrature_in_two_dimensions(seed):
    rng = random.Random(seed)
    with mpmath.workdps(25):
        mix = _rand_mix(rng, 2, mp=True)
        g1, g2, D = (mpmath.mpf(f"{rng.uniform(0.4, 1.8):.3f}"), mpmath.mpf(f"{rng.uniform(0.4, 1.8):.3f}"),
                     mpmath.mpf(f"{rng.uniform(0.05, 1.2):.3f}"))
        tq = Q.shear_collision_frequencies_quadrature(mix, g1, g2, D)
        tc = shear_collision_frequencies(mix, g1, g2, D)
        for a, b in zip(tq, tc):
            assert abs(a - b) < mpmath.mpf(10) ** -21 * abs(b)
        eq = Q.shear_viscosity_quadrature(mix, g1, g2, D)
        assert abs(eq - shear_viscosity(mix, g1, g2, D)) < mpmath.mpf(10) ** -21 * eq


def test_tau_closed_forms_equal_weak_form_quadrature_in_three_dimensions():
    rng = random.Random(31)
    with mpmath.workdps(18):
        mix = _rand_mix(rng, 3, mp=True)
        g1, g2, D = mpmath.mpf("1.37"), mpmath.mpf("0.71"), mpmath.mpf("0.52")
        tq = Q.shear_collision_frequencies_quadrature(mix, g1, g2, D, n_g1=5)
        tc = shear_collision_frequencies(mix, g1, g2, D)
        for a, b in zip(tq, tc):
            assert abs(a - b) < mpmath.mpf(10) ** -15 * abs(b)


def test_tau_closed_forms_agree_with_seeded_monte_carlo_in_three_dimensions():
    # plain Monte Carlo of the weak form (v1, v2, sigma sampled), independent of the quadrature
    # engine; reduced units mbar = 1, sqrt(2T/mbar) = 1, n = sigma12 = 1
    rng = np.random.default_rng(777)
    mix = Mixture(2.5, 1.4, 0.4, 0.7, 0.85, 0.6, dim=3)
    g1, g2, D = 1.25, 0.8333333333333334, 0.6
    d = 3
    M = {1: mix.M1, 2: mix.M2}
    T = {1: g1 / 2, 2: g2 / 2}
    x = {1: mix.x1, 2: mix.x2}

    def pp(a, b):  # Pi(a):Pi(b)
        ab = np.einsum("na,na->n", a, b)
        return ab**2 - np.einsum("na,na->n", a, a) * np.einsum("na,na->n", b, b) / d

    def sample(i, j, kind, N=500_000, reps=4):
        out = []
        for _ in range(reps):
            v1 = rng.normal(size=(N, d)) * np.sqrt(T[i] / M[i])
            v2 = rng.normal(size=(N, d)) * np.sqrt(T[j] / M[j])
            sg = rng.normal(size=(N, d))
            sg /= np.linalg.norm(sg, axis=1, keepdims=True)
            s = np.einsum("na,na->n", sg, v1 - v2)
            w = M[j] / (M[i] + M[j]) * ((1 + mix.alpha12) * s + 2 * D)
            v1p = v1 - w[:, None] * sg
            phi, mphi = (v1, M[i]) if kind == "own" else (v2, M[j])   # trial function m Pi(v)
            F = M[i] * mphi * (pp(phi, v1p) - pp(phi, v1))
            out.append(np.where(s > 0, s, 0) * F * 4 * np.pi * x[i] * x[j])
        a = np.concatenate(out)
        return a.mean(), a.std() / np.sqrt(a.size)

    norm = (d - 1) * (d + 2)
    I, e = sample(1, 2, "cross")
    tau12_mc, tau12_err = -I / (norm * x[2] * T[2] ** 2), e / (norm * x[2] * T[2] ** 2)
    I, e = sample(2, 1, "cross")
    tau21_mc, tau21_err = -I / (norm * x[1] * T[1] ** 2), e / (norm * x[1] * T[1] ** 2)
    t11, t12, t21, t22 = shear_collision_frequencies(mix, g1, g2, D)
    assert abs(tau12_mc - t12) < 5 * tau12_err and tau12_err < 0.02 * abs(t12)
    assert abs(tau21_mc - t21) < 5 * tau21_err and tau21_err < 0.02 * abs(t21)
    # the J_12[f_1^(1), f_2^(0)] part of tau11 (x2 * own_12 in the closed form)
    from deltamix.viscosity import pair_own
    I, e = sample(1, 2, "own")
    own_mc, own_err = -I / (norm * x[1] * T[1] ** 2), e / (norm * x[1] * T[1] ** 2)
    own = 4 * mix.cd / (d + 2) * x[2] * pair_own(mix.M1 / g1, mix.M2 / g2, mix.mu21, mix.alpha12, D, d,
                                                    math.sqrt(math.pi))
    assert abs(own_mc - own) < 5 * own_err and own_err < 0.02 * abs(own)


# ----------------------------------------------------------------------------- (ii) limits
@pytest.mark.parametrize("dim", [2, 3, 4, 5])
def test_elastic_monocomponent_limit_is_the_chapman_enskog_hard_sphere_viscosity(dim):
    # eta = (p/nu) eta*, nu = n sigma^(d-1) sqrt(2T/m); m = T = sigma = n = 1
    eta = 1.0 / math.sqrt(2.0) * shear_viscosity_mono(1.0, 0.0, dim)
    assert eta == pytest.approx(eta0_elastic(dim), rel=1e-14)
    # and the same through the mixture formula (mechanically equivalent species)
    mix = Mixture(1.0, 1.0, 0.37, 1.0, 1.0, 1.0, dim=dim)
    assert 1.0 / math.sqrt(2.0) * shear_viscosity(mix, 1.0, 1.0, 0.0) == pytest.approx(eta0_elastic(dim), rel=1e-14)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("alpha", [0.3, 0.6, 0.9, 1.0])
def test_monocomponent_ihs_collision_frequency_is_brey_dufty_kim_santos(alpha, dim):
    # Delta = 0: nu_eta/nu_0 = (1+alpha)(2d+3-3 alpha)/(4d) = (3/4d)(1 - alpha + 2d/3)(1+alpha)
    # (Brey, Dufty, Kim, Santos PRE 58, 4638 (1998); Garzo & Dufty 2002), nu_0 = n T/eta0
    nu0_red = 1.0 / math.sqrt(2.0) / eta0_elastic(dim)     # n T/eta0 in units of nu (m=T=n=sigma=1)
    assert nu_eta_mono(alpha, 0.0, dim) / nu0_red == pytest.approx((1 + alpha) * (2 * dim + 3 - 3 * alpha) / (4 * dim), rel=1e-14)


@pytest.mark.parametrize("seed", range(5))
def test_elastic_binary_mixture_equals_chapman_cowling_first_approximation(seed):
    # d = 3, alpha_ij = 1, Delta = 0, T1 = T2: Hirschfelder-Curtiss-Bird Eq. (8.2-22) with A* = 1
    rng = random.Random(seed)
    mu, r, x1 = rng.uniform(0.1, 10), rng.uniform(0.3, 3), rng.uniform(0.05, 0.95)
    m1, m2, s1, s2, T, n = mu, 1.0, r, 1.0, 1.0, 1.0
    x2, s12 = 1 - x1, (s1 + s2) / 2
    e1 = 5 / 16 * math.sqrt(math.pi * m1 * T) / (math.pi * s1**2)
    e2 = 5 / 16 * math.sqrt(math.pi * m2 * T) / (math.pi * s2**2)
    e12 = 5 / 16 * math.sqrt(2 * math.pi * m1 * m2 * T / (m1 + m2)) / (math.pi * s12**2)
    f = m1 * m2 / (m1 + m2) ** 2
    H11 = x1**2 / e1 + 2 * x1 * x2 / e12 * f * (5 / 3 + m2 / m1)
    H22 = x2**2 / e2 + 2 * x1 * x2 / e12 * f * (5 / 3 + m1 / m2)
    H12 = -2 * x1 * x2 / e12 * f * (5 / 3 - 1)
    eta_cc = (H11 * x2**2 - 2 * H12 * x1 * x2 + H22 * x1**2) / (H11 * H22 - H12**2)
    nu = n * s12**2 * math.sqrt(2 * T / ((m1 + m2) / 2))
    eta = n * T / nu * shear_viscosity(Mixture(mu, r, x1, 1, 1, 1, dim=3), 1.0, 1.0, 0.0)
    assert eta == pytest.approx(eta_cc, rel=1e-13)


def ghd_dilute_taus(mix, g1, g2):
    """Delta = 0 literature values, d = 3: the kinetic shear-viscosity collision frequencies of
    Garzo, Hrenya & Dufty, PRE 76, 031304 (2007) (dilute limit chi_ij = 1, i.e. the inelastic
    hard-sphere Boltzmann mixture of Garzo & Dufty 2002), as transcribed in MFIX
    (model/GhdTheory/shear_viscosity.f, C. Hrenya's notes), written in the reduced units of
    Eq. (1.28): nu = n sigma12^2 v0, v0 = sqrt(2T/mbar), theta_i = m_i T/(mbar T_i),
    beta_ij = mu_ij theta_j - mu_ji theta_i.  The HCS term -zeta0/2 on the diagonal is not part
    of tau_ii (it vanishes in the HSS)."""
    th = {1: mix.M1 / g1, 2: mix.M2 / g2}
    x = {1: mix.x1, 2: mix.x2}
    mu = {(1, 2): mix.mu12, (2, 1): mix.mu21}
    s2 = {1: mix.s11**2, 2: mix.s22**2}
    al = {1: mix.alpha11, 2: mix.alpha22}
    a12 = mix.alpha12
    c = 4 * math.sqrt(math.pi) / 15
    out = {}
    for i, j in ((1, 2), (2, 1)):
        S = th[i] + th[j]
        beta = mu[(i, j)] * th[j] - mu[(j, i)] * th[i]
        own = (x[j] * mu[(j, i)] * (1 + a12) * th[i] ** 1.5 / math.sqrt(th[j])
               * (6 * beta / (th[i] ** 2 * math.sqrt(S)) + (9 - 3 * a12) / 2 * mu[(j, i)] / th[i] ** 2 * math.sqrt(S)
                  + 5 / (th[i] * math.sqrt(S))))
        out[(i, i)] = c * (x[i] * s2[i] / math.sqrt(2 * th[i]) * (9 - 3 * al[i]) * (1 + al[i]) + 2 * own)
        out[(i, j)] = 2 * c * (x[i] * mu[(i, j)] * th[j] ** 1.5 / math.sqrt(th[i]) * (1 + a12)
                               * (6 * beta / (th[j] ** 2 * math.sqrt(S)) + (9 - 3 * a12) / 2 * mu[(j, i)] / th[j] ** 2
                                  * math.sqrt(S) - 5 / (th[j] * math.sqrt(S))))
    return out[(1, 1)], out[(1, 2)], out[(2, 1)], out[(2, 2)]


@pytest.mark.parametrize("seed", range(8))
def test_delta_zero_limit_equals_garzo_hrenya_dufty_dilute_inelastic_mixture(seed):
    # inelastic hard spheres (d = 3), Delta = 0, arbitrary unequal partial temperatures
    rng = random.Random(400 + seed)
    mix = _rand_mix(rng, 3)
    g1, g2 = rng.uniform(0.3, 2), rng.uniform(0.3, 2)
    ours = shear_collision_frequencies(mix, g1, g2, 0.0)
    lit = ghd_dilute_taus(mix, g1, g2)
    for a, b in zip(ours, lit):
        assert a == pytest.approx(b, rel=1e-13)


@pytest.mark.parametrize("seed", range(6))
def test_mechanically_equivalent_particles_give_the_monocomponent_delta_model_viscosity(seed):
    rng = random.Random(100 + seed)
    dim = rng.choice([2, 3])
    alpha, D, x1 = rng.uniform(0.2, 1), rng.uniform(0, 1.5), rng.uniform(0.05, 0.95)
    mix = Mixture.common(1.0, 1.0, x1, alpha, dim=dim)
    assert shear_viscosity(mix, 1.0, 1.0, D) == pytest.approx(shear_viscosity_mono(alpha, D, dim), rel=1e-13)
    # partial viscosities are then x_i eta*
    t11, t12, t21, t22 = shear_collision_frequencies(mix, 1.0, 1.0, D)
    eta = shear_viscosity_mono(alpha, D, dim)
    assert t11 * x1 * eta + t12 * (1 - x1) * eta == pytest.approx(x1, rel=1e-13)


def test_monocomponent_delta_model_formula_equals_quadrature_with_injection():
    # the Delta-dependent terms of the monocomponent formula, checked directly (d = 2)
    with mpmath.workdps(22):
        alpha, D = mpmath.mpf("0.65"), mpmath.mpf("0.8")
        mix = Mixture.common(mpmath.mpf(1), mpmath.mpf(1), mpmath.mpf("0.5"), alpha, dim=2)
        eq = Q.shear_viscosity_quadrature(mix, mpmath.mpf(1), mpmath.mpf(1), D)
        assert abs(eq - shear_viscosity_mono(alpha, D, 2)) < mpmath.mpf(10) ** -19 * eq


def test_mechanically_equivalent_hss_viscosity_at_the_monocomponent_steady_state():
    # HSS of a one-component gas: Delta* from the zero of Eq. (n2); eta* > 0 and finite
    from deltamix.cooling import delta_star_mono
    for alpha in (0.2, 0.5, 0.8, 0.99):
        D = delta_star_mono(alpha)
        tau = nu_eta_mono(alpha, D, 2)
        assert tau > 0


# ----------------------------------------------------------------------------- (iii) symmetry
@pytest.mark.parametrize("seed", range(8))
def test_relabelling_species_leaves_eta_invariant_and_swaps_the_taus(seed):
    rng = random.Random(200 + seed)
    dim = rng.choice([2, 3, 4])
    mix = _rand_mix(rng, dim)
    g1, g2, D = rng.uniform(0.3, 2), rng.uniform(0.3, 2), rng.uniform(0, 1.5)
    t = shear_collision_frequencies(mix, g1, g2, D)
    r = shear_collision_frequencies(relabel(mix), g2, g1, D)
    assert r[0] == pytest.approx(t[3], rel=1e-13)
    assert r[3] == pytest.approx(t[0], rel=1e-13)
    assert r[1] == pytest.approx(t[2], rel=1e-13)
    assert r[2] == pytest.approx(t[1], rel=1e-13)
    assert shear_viscosity(relabel(mix), g2, g1, D) == pytest.approx(shear_viscosity(mix, g1, g2, D), rel=1e-13)


@pytest.mark.parametrize("seed", range(6))
def test_tau12_tau21_reciprocity_holds_at_equal_partial_temperatures(seed):
    # n_2 T_2^2 tau_12 = n_1 T_1^2 tau_21: for elastic collisions this is microreversibility
    # (self-adjointness of the linearised operator); the closed forms show it persists for any
    # alpha_12 and Delta as long as T1 = T2 (both Maxwellians then share one temperature)
    rng = random.Random(300 + seed)
    dim = rng.choice([2, 3])
    mix = _rand_mix(rng, dim)
    for D in (0.0, rng.uniform(0.1, 1.5)):
        t11, t12, t21, t22 = shear_collision_frequencies(mix, 0.8, 0.8, D)
        assert mix.x2 * t12 == pytest.approx(mix.x1 * t21, rel=1e-13)
    # ... and is broken as soon as T1 != T2 (even for elastic collisions without injection)
    for a, D in ((1.0, 0.0), (0.6, 0.4)):
        g1, g2 = 1.3, 0.7
        t11, t12, t21, t22 = shear_collision_frequencies(mix.replace(alpha12=a), g1, g2, D)
        assert abs(mix.x2 * g2**2 * t12 - mix.x1 * g1**2 * t21) > 1e-3 * abs(mix.x1 * g1**2 * t21)


def test_cross_frequency_tau_ij_is_proportional_to_x_i_only():
    # tau_ij* / x_i (i != j) does not depend on composition; tau_ii* is linear in x1
    base = dict(mass_ratio=1.8, diameter_ratio=0.7, alpha11=0.8, alpha22=0.6, alpha12=0.75, dim=2)
    xs = np.array([0.1, 0.4, 0.8])
    t11, t12, t21, t22 = shear_collision_frequencies(Mixture(x1=xs, **base), 1.1, 0.9, 0.4)
    assert np.allclose(t12 / xs, (t12 / xs)[0], rtol=1e-14)
    assert np.allclose(t21 / (1 - xs), (t21 / (1 - xs))[0], rtol=1e-14)
    slope = np.diff(t11) / np.diff(xs)
    assert slope[0] == pytest.approx(slope[1], rel=1e-12)


def test_eq_a5_is_cramers_rule_of_the_two_by_two_system():
    rng = np.random.default_rng(5)
    mix = Mixture(rng.uniform(0.2, 5, 20), rng.uniform(0.4, 2.5, 20), rng.uniform(0.1, 0.9, 20),
                  rng.uniform(0.3, 1, 20), rng.uniform(0.3, 1, 20), rng.uniform(0.3, 1, 20), dim=2)
    g1, g2, D = rng.uniform(0.3, 2, 20), rng.uniform(0.3, 2, 20), rng.uniform(0, 1.5, 20)
    t11, t12, t21, t22 = shear_collision_frequencies(mix, g1, g2, D)
    eta = shear_viscosity(mix, g1, g2, D)
    for k in range(20):
        sol = np.linalg.solve([[t11[k], t12[k]], [t21[k], t22[k]]], [mix.x1[k] * g1[k], mix.x2[k] * g2[k]])
        assert eta[k] == pytest.approx(sol.sum(), rel=1e-12)


# ----------------------------------------------------------------------------- API behaviour
def test_elastic_self_frequencies_are_positive_and_cross_frequencies_negative():
    rng = np.random.default_rng(9)
    mix = Mixture(rng.uniform(0.1, 10, 50), rng.uniform(0.3, 3, 50), rng.uniform(0.05, 0.95, 50), 1, 1, 1, dim=3)
    t11, t12, t21, t22 = shear_collision_frequencies(mix, 1.0, 1.0, 0.0)
    assert np.all(t11 > 0) and np.all(t22 > 0) and np.all(t12 < 0) and np.all(t21 < 0)
    assert np.all(t11 * t22 - t12 * t21 > 0)


def test_vectorised_float_path_matches_mpmath_scalars():
    rng = np.random.default_rng(3)
    p = [rng.uniform(0.2, 5, 4), rng.uniform(0.4, 2.5, 4), rng.uniform(0.1, 0.9, 4)] + [rng.uniform(0.3, 1, 4) for _ in range(3)]
    g1, g2, D = rng.uniform(0.3, 2, 4), rng.uniform(0.3, 2, 4), rng.uniform(0, 1.5, 4)
    eta = shear_viscosity(Mixture(*p, dim=3), g1, g2, D)
    assert eta.shape == (4,)
    with mpmath.workdps(30):
        for k in range(4):
            m = Mixture(*(mpmath.mpf(float(a[k])) for a in p), dim=3)
            e = shear_viscosity(m, mpmath.mpf(float(g1[k])), mpmath.mpf(float(g2[k])), mpmath.mpf(float(D[k])))
            assert isinstance(e, mpmath.mpf)
            assert float(e) == pytest.approx(eta[k], rel=1e-13)


@pytest.mark.parametrize("bad", [dict(gamma1=0.0), dict(gamma2=-1.0), dict(delta_star=-0.1)])
def test_bad_state_variables_raise_value_error_naming_them(bad):
    mix = Mixture(1.5, 1.0, 0.5, 0.9, 0.9, 0.9)
    kw = dict(gamma1=1.0, gamma2=1.0, delta_star=0.3)
    kw.update(bad)
    with pytest.raises(ValueError, match=list(bad)[0]):
        shear_viscosity(mix, **kw)


def test_nan_state_entries_propagate_instead_of_raising():
    mix = Mixture(1.5, 1.0, 0.5, 0.9, 0.9, 0.9)
    eta = shear_viscosity(mix, np.array([1.0, np.nan]), np.array([1.0, 1.0]), np.array([0.3, 0.3]))
    assert np.isfinite(eta[0]) and np.isnan(eta[1])


def test_hss_viscosity_is_invariant_under_relabelling():
    from deltamix.steady_state import solve_hss
    mix = Mixture(3.0, 1.5, 0.3, 0.7, 0.9, 0.8, dim=2)
    s, r = solve_hss(mix), solve_hss(relabel(mix))
    e1 = shear_viscosity(mix, s.gamma1, s.gamma2, s.delta_star)
    e2 = shear_viscosity(relabel(mix), r.gamma1, r.gamma2, r.delta_star)
    assert e1 > 0 and e1 == pytest.approx(e2, rel=1e-10)
