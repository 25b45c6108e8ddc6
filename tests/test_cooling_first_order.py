"""First-order cooling rate zeta_U, Eqs. (a7)-(a10) (derivation and checks: docs/zeta_U.md)."""
import math

import mpmath
import numpy as np
import pytest

from deltamix.cooling import partial_cooling_rates
from deltamix.cooling_first_order import (first_order_coefficients, omega_coefficients, omega_matrix,
                                          weak_form_monte_carlo, xi_coefficients, xi_coefficients_printed,
                                          zeta_U, zeta_U_linear_response)
from deltamix.derivatives import normal_solution
from deltamix.parameters import Mixture, relabel
from deltamix.steady_state import solve_hss

P1 = Mixture(2.0, 1.5, 0.3, 0.8, 0.9, 0.85, dim=2)
P2 = Mixture.common(5.0, 1.0, 0.5, 0.7, dim=2)
P3 = Mixture(0.5, 2.0, 0.2, 0.9, 0.6, 0.75, dim=3)


def hss(mix):
    h = solve_hss(mix)
    return h.gamma1, h.gamma2, h.delta_star, normal_solution(mix, h).dgamma1_ddelta


def zU_hss(mix, variant="derived"):
    g1, g2, D, gp = hss(mix)
    return zeta_U(mix, g1, g2, D, gp, variant=variant)


# ------------------------------------------------------------------ collision integrals
@pytest.mark.parametrize("mix", [P1, P3], ids=["d2", "d3"])
def test_xi_is_the_gamma_derivative_of_the_maxwellian_total_cooling_rate(mix):
    mpmath.mp.dps = 30
    mm = mix.to_mp()
    G1, G2, D = mpmath.mpf("0.7"), mpmath.mpf("1.3"), mpmath.mpf("0.45")
    z0 = lambda a, b: (mm.x1 * a * partial_cooling_rates(mm, a, b, D)[0]
                       + mm.x2 * b * partial_cooling_rates(mm, a, b, D)[1])
    xi = xi_coefficients(mm, G1, G2, D)
    for k in range(2):
        num = mpmath.diff(z0, (G1, G2), (1 - k, k))
        assert abs(num - xi[k]) < mpmath.mpf(10) ** -25 * abs(num)


@pytest.mark.parametrize("mix", [P1, P3], ids=["d2", "d3"])
def test_omega_is_minus_the_gamma_derivative_of_the_partial_cooling_power(mix):
    mpmath.mp.dps = 30
    mm = mix.to_mp()
    G1, G2, D = mpmath.mpf("1.2"), mpmath.mpf("0.8"), mpmath.mpf("0.3")
    W = omega_matrix(mm, G1, G2, D)
    assert omega_coefficients(mm, G1, G2, D) == W[0]
    for i in range(2):
        gz = lambda a, b: (a if i == 0 else b) * partial_cooling_rates(mm, a, b, D)[i]
        for k in range(2):
            num = -mpmath.diff(gz, (G1, G2), (1 - k, k))
            assert abs(num - W[i][k]) < mpmath.mpf(10) ** -25 * abs(num)


def test_energy_balance_links_xi_to_the_mole_fraction_weighted_omega_columns():
    # zeta = sum_i x_i gamma_i zeta_i  =>  xi_k = -sum_i x_i omega_ik (two independent closed forms)
    rng = np.random.default_rng(7)
    n = 50
    mix = Mixture(rng.uniform(0.1, 10, n), rng.uniform(0.3, 3, n), rng.uniform(0.05, 0.95, n),
                  rng.uniform(0.2, 1, n), rng.uniform(0.2, 1, n), rng.uniform(0.2, 1, n), dim=3)
    g1, g2, D = rng.uniform(0.2, 3, n), rng.uniform(0.2, 3, n), rng.uniform(0, 1, n)
    xi = xi_coefficients(mix, g1, g2, D)
    W = omega_matrix(mix, g1, g2, D)
    for k in range(2):
        np.testing.assert_allclose(xi[k], -(mix.x1 * W[0][k] + mix.x2 * W[1][k]), rtol=1e-12, atol=1e-13)


@pytest.mark.parametrize("mix", [P2, P3], ids=["P2-d2", "P3-d3"])
def test_weak_form_monte_carlo_confirms_derived_xi_omega_and_rejects_printed_a8(mix):
    g1, g2, D, _ = hss(mix)
    r = weak_form_monte_carlo(mix, g1, g2, D, n_samples=1_500_000, seed=11)
    xi = xi_coefficients(mix, g1, g2, D)
    xp = xi_coefficients_printed(mix, g1, g2, D)
    W = omega_matrix(mix, g1, g2, D)
    for i in range(2):                     # steady state: the Maxwellian cooling powers vanish
        v, e = r["gz"][i]
        assert abs(v) < 4.5 * e
    (mxi, exi), (mom, eom) = r["xi"], r["omega"]
    for k in range(2):
        assert abs(mxi[k] - xi[k]) < 4.5 * exi[k]
        for i in range(2):
            assert abs(mom[i, k] - W[i][k]) < 4.5 * eom[i, k]
    # the printed (a8) is many standard errors away for at least one species
    assert max(abs(mxi[k] - xp[k]) / exi[k] for k in range(2)) > 8


# ------------------------------------------------------------------ the a8 comparison
def test_printed_a8_agrees_with_derivation_in_its_delta0_and_delta1_terms_only():
    rng = np.random.default_rng(3)
    n = 40
    mix = Mixture(rng.uniform(0.1, 10, n), rng.uniform(0.3, 3, n), rng.uniform(0.05, 0.95, n),
                  rng.uniform(0.2, 1, n), rng.uniform(0.2, 1, n), rng.uniform(0.2, 1, n), dim=2)
    g1, g2 = rng.uniform(0.3, 3, n), rng.uniform(0.3, 3, n)
    ev = lambda f, D: np.array(f(mix, g1, g2, D))
    # decompose in powers of Delta* (both are quadratics in Delta*)
    def coeffs(f):
        y0, y1, y2 = ev(f, 0.0), ev(f, 1.0), ev(f, 2.0)
        return y0, (4 * y1 - y2 - 3 * y0) / 2, (y2 - 2 * y1 + y0) / 2
    cd_, cp_ = coeffs(xi_coefficients), coeffs(xi_coefficients_printed)
    np.testing.assert_allclose(cp_[0], cd_[0], rtol=1e-12)
    np.testing.assert_allclose(cp_[1], cd_[1], rtol=1e-12)
    assert np.max(np.abs(cp_[2] - cd_[2])) > 0.1
    # pinned: printed - derived = -4 (d+1) cd Delta*^2 x_i sum_j x_j s_ij mu_ji [(th_i/th_j)^2 - 1] / G_ij
    d = 2
    cd = math.pi ** ((d - 1) / 2) / (d * math.gamma(d / 2))
    m1 = 2 * mix.mu / (1 + mix.mu); m2 = 2 / (1 + mix.mu)
    th = {1: m1 / g1, 2: m2 / g2}
    x = {1: mix.x1, 2: 1 - mix.x1}
    mu = {(1, 1): 0.5, (2, 2): 0.5, (2, 1): 1 / (1 + mix.mu), (1, 2): mix.mu / (1 + mix.mu)}  # mu_ij
    r = mix.diameter_ratio
    s = {(1, 1): 2 * r / (1 + r), (2, 2): 2 / (1 + r), (1, 2): 1.0, (2, 1): 1.0}
    for i in (1, 2):
        expect = 0
        for j in (1, 2):
            G = np.sqrt((th[i] + th[j]) / (th[i] * th[j]))
            expect = expect + x[j] * s[(i, j)] ** (d - 1) * mu[(j, i)] * ((th[i] / th[j]) ** 2 - 1) / G
        expect = -4 * (d + 1) * cd * x[i] * expect
        np.testing.assert_allclose(cp_[2][i - 1] - cd_[2][i - 1], expect, rtol=1e-10, atol=1e-12)


def test_a8_with_swapped_last_theta_ratio_is_identical_to_the_derivation():
    rng = np.random.default_rng(5)
    n = 60
    for d in (2, 3):
        mix = Mixture(rng.uniform(0.1, 10, n), rng.uniform(0.3, 3, n), rng.uniform(0.05, 0.95, n),
                      rng.uniform(0.2, 1, n), rng.uniform(0.2, 1, n), rng.uniform(0.2, 1, n), dim=d)
        g1, g2, D = rng.uniform(0.3, 3, n), rng.uniform(0.3, 3, n), rng.uniform(0, 1.5, n)
        np.testing.assert_allclose(xi_coefficients_printed(mix, g1, g2, D, corrected=True),
                                   xi_coefficients(mix, g1, g2, D), rtol=1e-12, atol=1e-13)


def test_printed_and_derived_a8_coincide_for_mechanically_equivalent_species():
    m = Mixture.common(1.0, 1.0, 0.3, 0.6, dim=2)
    np.testing.assert_allclose(xi_coefficients_printed(m, 1.0, 1.0, 0.4), xi_coefficients(m, 1.0, 1.0, 0.4),
                               rtol=1e-14)


def test_zeta_U_pinned_values_derived_and_printed_at_P2():
    # regression values of docs/zeta_U.md (Sec. 8); derived confirmed to 15 digits by linear response
    assert zU_hss(P2) == pytest.approx(-1.612669727364e-02, rel=1e-10)
    assert zU_hss(P2, "printed") == pytest.approx(-2.633397e-02, rel=1e-6)
    assert zU_hss(P2, "corrected") == pytest.approx(zU_hss(P2), rel=1e-13)


# ------------------------------------------------------------------ zeta_U
@pytest.mark.parametrize("mix", [P1, P2, P3], ids=["P1", "P2", "P3"])
def test_zeta_U_equals_linear_response_of_two_temperature_dynamics_to_dilatation(mix):
    g1, g2, D, gp = hss(mix)
    zl, slope, E = zeta_U_linear_response(mix, g1, D, dps=30)
    assert float(slope) == pytest.approx(gp, rel=1e-12)            # a11 is the slow direction
    c = first_order_coefficients(mix, g1, g2, D, gp)
    assert c["zeta_U"] == pytest.approx(float(zl), rel=1e-11)
    # Lambda_1* of (a10) is the fast (temperature-ratio) relaxation eigenvalue
    fast = max((float(e.real) for e in E), key=abs)
    assert c["Lambda1"] == pytest.approx(fast, rel=1e-11)
    # and varpi is a pure partial-temperature shift: x1 varpi1 + x2 varpi2 = 0
    assert mix.x1 * c["varpi"][0] + mix.x2 * c["varpi"][1] == pytest.approx(0, abs=1e-16)


@pytest.mark.parametrize("mix", [P1, P2, P3, Mixture(8.0, 0.5, 0.85, 0.5, 0.95, 0.7)],
                         ids=["P1", "P2", "P3", "P4"])
def test_zeta_U_is_invariant_under_relabelling(mix):
    for variant in ("derived", "corrected"):
        assert zU_hss(relabel(mix), variant) == pytest.approx(zU_hss(mix, variant), rel=1e-10, abs=1e-16)


def test_printed_a8_inserted_in_a9_a10_is_not_relabelling_invariant():
    # documents that (a8) as printed is a misprint, not a convention: with it zeta_U depends on labels
    a, b = zU_hss(P2, "printed"), zU_hss(relabel(P2), "printed")
    assert abs(a - b) > 0.2 * abs(a)


def test_mechanically_equivalent_species_give_zeta_U_zero_monocomponent_result():
    m = Mixture.common(1.0, 1.0, 0.4, 0.8, dim=2)
    assert abs(zU_hss(m)) < 1e-15
    # approach is quadratic in the deviation (both varpi1 and xi1 - x1 xi2/x2 are O(e))
    z = [zU_hss(Mixture(1 + e, 1 + e / 2, 0.4, 0.8 + e / 10, 0.8, 0.8)) for e in (0.04, 0.02)]
    assert z[0] / z[1] == pytest.approx(4.0, rel=0.05)


def test_zeta_U_vanishes_in_the_IHS_limit_delta_to_zero():
    # Delta* = 0: no source term, zeta_U = 0 for any temperatures (the dilute IHS result)
    assert zeta_U(P1, 0.8, 1.0857142857142856, 0.0, -0.3) == 0.0
    # along the HSS as alpha -> 1, Delta* -> 0 and zeta_U ~ Delta*^2
    ratios = []
    for a in (1e-2, 1e-3):
        m = Mixture(3.0, 1.4, 0.4, 1 - a, 1 - a, 1 - a)
        g1, g2, D, gp = hss(m)
        ratios.append(zeta_U(m, g1, g2, D, gp) / D**2)
    assert ratios[0] == pytest.approx(ratios[1], rel=0.02)
    assert abs(ratios[1]) < 1e-1


def test_vectorised_and_mpmath_paths_agree():
    mix = Mixture([2.0, 5.0, 0.5], [1.5, 1.0, 2.0], [0.3, 0.5, 0.2], [0.8, 0.7, 0.9], [0.9, 0.7, 0.6],
                  [0.85, 0.7, 0.75], dim=2)
    g1, g2, D, gp = hss(mix)
    z = zeta_U(mix, g1, g2, D, gp)
    assert np.shape(z) == (3,)
    mpmath.mp.dps = 25
    for k in range(3):
        mk = mix.at(k)
        zk = zeta_U(mk.to_mp(), mpmath.mpf(float(g1[k])), mpmath.mpf(float(g2[k])), mpmath.mpf(float(D[k])),
                    mpmath.mpf(float(gp[k])))
        assert isinstance(zk, mpmath.mpf)
        assert float(zk) == pytest.approx(z[k], rel=1e-12)


def test_unknown_variant_raises_value_error_naming_it():
    with pytest.raises(ValueError, match="variant"):
        zeta_U(P1, 1.0, 1.0, 0.1, 0.0, variant="typo")
