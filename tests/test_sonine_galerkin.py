"""Navier-Stokes coefficients to order N in Sonine polynomials (issue 17; docs/sonine_galerkin.md,
lib/deltamix/sonine): exactness of the collision matrix elements, the first-order problems it must
reproduce, and the gates (Chapman-Cowling, the independent elastic solver, Onsager, relabelling,
the one-component limit)."""
import math

import mpmath
import numpy as np
import pytest

from deltamix import Mixture, relabel
from deltamix.derivatives import normal_solution
from deltamix.heat_flux import thermal_conductivity_mono as kappa_first_sonine
from deltamix.hp.collision_quadrature import pair_integral
from deltamix.sonine import aitken, check_order, extrapolate, sonine_coefficients
from deltamix.sonine.elements import pair_elements, laguerre
from deltamix.sonine.galerkin import tensor_galerkin, vector_galerkin
from deltamix.sonine.mono import shear_viscosity_mono, thermal_conductivity_mono
from deltamix.steady_state import solve_hss
from deltamix.transport import coefficients, coupled_coefficients
from deltamix.viscosity import shear_viscosity_mono as eta_first_sonine
from derivations import load_derivation


def hss_mixtures(dim):
    """Three inelastic Delta-model mixtures (unequal masses, sizes, restitutions), as one array."""
    return Mixture(np.array([4.0, 0.5, 2.0]), np.array([2.0, 1.5, 0.7]), np.array([0.5, 0.6, 0.2]),
                   np.array([0.5, 0.9, 0.7]), np.array([0.5, 0.7, 0.8]), np.array([0.5, 0.8, 0.75]), dim=dim)


def at_hss(mix, N):
    hss = solve_hss(mix)
    return sonine_coefficients(mix, hss, normal_solution(mix, hss), N)


def elastic(mix, N):
    """The order-N vector Galerkin of an elastic mixture without injection (T1 = T2, no slopes)."""
    z = 0 * np.asarray(mix.x1, dtype=float)
    return vector_galerkin(mix, 1 + z, 1 + z, z, z, z, z, z, N)


# ------------------------------------------------------------------ the first-order problems it contains
@pytest.mark.parametrize("dim", [2, 3])
def test_order_one_is_the_three_function_galerkin_of_coupled_coefficients(dim):
    mix = hss_mixtures(dim)
    s = at_hss(mix, 1)
    cc = coupled_coefficients(mix)
    for key in ("D", "D_p", "D_T", "D_pp", "L", "lam"):
        np.testing.assert_allclose(getattr(s, key), getattr(cc, key), rtol=0, atol=1e-12, err_msg=key)


@pytest.mark.parametrize("dim", [2, 3])
def test_order_zero_is_the_paper_first_sonine_approximation_a1_to_a6(dim):
    """Without the S_k V polynomials the mass flux is (a1)-(a3), the heat flux the enthalpy it
    carries (a6), and the stress at N = 0 is (a5)."""
    mix = hss_mixtures(dim)
    s = at_hss(mix, 0)
    c = coefficients(mix)
    for key in ("D", "D_p", "D_T", "D_pp", "L", "lam", "eta"):
        np.testing.assert_allclose(getattr(s, key), getattr(c, key), rtol=1e-13, atol=1e-15, err_msg=key)


# ------------------------------------------------------------------ exactness of the matrix elements
def _random_pair(rng):
    return dict(theta_i=rng.uniform(0.3, 3), theta_j=rng.uniform(0.3, 3), mu_ji=rng.uniform(0.1, 0.9),
                alpha=rng.uniform(0.2, 1.0), delta=rng.uniform(0, 1), s_ij=rng.uniform(0.5, 2),
                x_i=rng.uniform(0.1, 0.9), x_j=rng.uniform(0.1, 0.9))


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("kind", ["vector", "tensor"])
def test_raising_the_gauss_rule_orders_changes_no_matrix_element(dim, kind):
    """The product Gauss rule is exact for the integrands (polynomials of bounded degree): three
    more points in every variable change no element beyond rounding."""
    rng = np.random.default_rng(17 + dim)
    p = _random_pair(rng)
    N = 3
    a = pair_elements(kind, dim, N, **p)
    b = pair_elements(kind, dim, N, **p, extra=3)
    for x, y in zip(a, b):
        scale = np.abs(y).max()
        assert np.abs(x - y).max() < 1e-13 * scale


@pytest.mark.parametrize("kind,pairs", [
    ("vector", ((2, 1),)),
    pytest.param("vector", ((0, 0), (1, 2), (2, 2)), marks=pytest.mark.slow),
    pytest.param("tensor", ((0, 0), (2, 1), (2, 2)), marks=pytest.mark.slow)])
def test_matrix_elements_equal_the_cartesian_weak_form_quadrature(kind, pairs):
    """Independent route: hp.collision_quadrature integrates the weak form in Cartesian components
    (Gauss-Hermite in G and the transverse g, half-range Gauss in sigma.g) with the Sonine trial and
    test polynomials written out; no invariant variables, no rotation of (x, y). At 24 digits the two
    agree to 1e-20 (more than float precision: a wrong rule or term would show at 1e-16 or worse)."""
    d, N = 2, 2
    mix = Mixture(2.3, 1.4, 0.35, 0.6, 0.8, 0.7, dim=d)
    g1, g2, Ds = 1.17, 0.87, 0.43
    with mpmath.workdps(24):
        tofl = lambda v: mpmath.mpf(repr(float(v)))        # the conversion pair_integral uses
        M = {1: tofl(mix.M1), 2: tofl(mix.M2)}
        th = {1: M[1] / tofl(g1), 2: M[2] / tofl(g2)}
        x = {1: tofl(mix.x1), 2: 1 - tofl(mix.x1)}
        own, cross = pair_elements(kind, d, N, th[1], th[2], M[2] / (M[1] + M[2]), tofl(mix.alpha12), mpmath.mpf(Ds),
                                   mpmath.mpf(1), x[1], x[2])
        a = mpmath.mpf(d) / 2 + (0 if kind == "vector" else 1)
        dot = lambda u, v: u[0] * v[0] + u[1] * v[1]

        def poly(v, t, k):
            L = laguerre(k + 1, a, t * dot(v, v))[k]
            if kind == "vector":
                return [L * c for c in v]
            vv = dot(v, v)
            return [[L * (v[r] * v[c] - (vv / d if r == c else 0)) for c in range(d)] for r in range(d)]

        def inner(P, Q):
            if kind == "vector":
                return dot(P, Q)
            return sum(P[r][c] * Q[r][c] for r in range(d) for c in range(d))
        norm = d if kind == "vector" else (d - 1) * (d + 2) / 2
        for k, l in pairs:
            F_own = lambda v1, v2, v1p, v2p: (inner(poly(v1, th[1], l), poly(v1p, th[1], k))
                                              - inner(poly(v1, th[1], l), poly(v1, th[1], k)))
            F_cross = lambda v1, v2, v1p, v2p: (inner(poly(v2, th[2], l), poly(v1p, th[1], k))
                                                - inner(poly(v2, th[2], l), poly(v1, th[1], k)))
            q_own = pair_integral(mix, g1, g2, Ds, 1, 2, F_own, n_hermite=6, n_g1=7) / norm
            q_cross = pair_integral(mix, g1, g2, Ds, 1, 2, F_cross, n_hermite=6, n_g1=7) / norm
            assert abs(own[0, k, l] - q_own) < mpmath.mpf(10) ** -20 * (1 + abs(q_own)), (k, l, own[0, k, l], q_own)
            assert abs(cross[0, k, l] - q_cross) < mpmath.mpf(10) ** -20 * (1 + abs(q_cross)), (k, l)


def test_float_and_mp_matrix_elements_agree_to_12_digits():
    rng = np.random.default_rng(3)
    p = _random_pair(rng)
    f = pair_elements("tensor", 2, 2, **p)
    with mpmath.workdps(25):
        g = pair_elements("tensor", 2, 2, **{k: mpmath.mpf(v) for k, v in p.items()})
    for x, y in zip(f, g):
        y = np.array(y.tolist(), dtype=float)
        assert np.abs(x - y).max() < 1e-12 * np.abs(y).max()


# ------------------------------------------------------------------ gates: elastic limit
@pytest.mark.parametrize("dim,orders,cases", [
    (2, range(1, 4), ((4.0, 2.0, 0.5),)), (3, range(1, 3), ((0.3, 1.7, 0.7),)),
    pytest.param(2, range(1, 6), ((4.0, 2.0, 0.5), (0.25, 2.0, 0.3), (4.0, 1.0, 0.5)), marks=pytest.mark.slow),
    pytest.param(3, range(1, 4), ((4.0, 1.0, 0.5), (0.3, 1.7, 0.7)), marks=pytest.mark.slow)])
def test_elastic_thermal_diffusion_ratio_matches_the_independent_solver_at_every_order(dim, orders, cases):
    """k_T = D_T*/D* against docs/derivations/elastic_thermal_diffusion.py (its own basis, Gauss rules
    and collision operator) at every order computed there, to 1e-10."""
    etd = load_derivation("elastic_thermal_diffusion")
    if True:
        for mu, sr, x1 in cases:
            mix = Mixture(mu, sr, x1, 1.0, 1.0, 1.0, dim=dim)
            for P in orders:
                v = elastic(mix, P)
                ref = etd.thermal_diffusion_ratio(mu, sr, x1, dim, P)
                assert abs(float(v.D_T / v.D) - ref) < 1e-10, (dim, mu, sr, x1, P)


def test_hard_sphere_viscosity_and_conductivity_follow_chapman_cowling():
    """d = 3, elastic, one species: [eta]_2/[eta]_1 = 1 + 3/202 and [lambda]_2/[lambda]_1 = 1 + 1/44
    exactly; the fifth approximations 1.016028 and 1.025197 (Chapman & Cowling's numbering: [eta]_n
    has n tensor polynomials, i.e. N = n - 1 here; [lambda]_n has N = n heat polynomials)."""
    eta = [shear_viscosity_mono(1.0, 0.0, 3, N) for N in range(5)]
    lam = [thermal_conductivity_mono(1.0, 0.0, 3, N) for N in range(1, 6)]
    assert abs(eta[1] / eta[0] - (1 + 3 / 202)) < 1e-12
    assert abs(lam[1] / lam[0] - (1 + 1 / 44)) < 1e-12
    assert round(float(eta[4] / eta[0]), 6) == 1.016028
    assert round(float(lam[4] / lam[0]), 6) == 1.025197
    # and the first approximations themselves: 5/(16 sqrt(pi)) ... in the mixture's reduction
    assert abs(eta[0] - eta_first_sonine(1.0, 0.0, 3)) < 1e-14
    assert abs(lam[0] - kappa_first_sonine(1.0, 0.0, 3)[0]) < 1e-13


@pytest.mark.slow
def test_hard_sphere_chapman_cowling_limits_are_reached_at_order_8_and_by_the_extrapolation():
    """~1-2 min: N = 8 and the "converged" extrapolation (N = 5..8) against the converged 1.016034,
    1.025218 (to their printed 6 decimals, i.e. 1e-6 including the stated error)."""
    e0 = shear_viscosity_mono(1.0, 0.0, 3, 0)
    l1 = thermal_conductivity_mono(1.0, 0.0, 3, 1)
    e = [shear_viscosity_mono(1.0, 0.0, 3, N) / e0 for N in (5, 6, 7, 8)]
    lam = [thermal_conductivity_mono(1.0, 0.0, 3, N) / l1 for N in (5, 6, 7, 8)]
    assert abs(e[-1] - 1.016034) < 1e-6 and abs(lam[-1] - 1.025218) < 1e-6
    for seq, ref in ((e, 1.016034), (lam, 1.025218)):
        ext, err = extrapolate(*seq)
        assert abs(ext - ref) < 5e-7 + err and err < 2e-6


@pytest.mark.parametrize("dim", [2, 3])
def test_elastic_order_n_galerkin_obeys_onsager_reciprocity(dim):
    """Elastic, T1 = T2: L_1q = L_q1 reads D_T* = (d_1 + d_2)/(1/(M1 x1) + 1/(M2 x2)) (docs/heat_flux.md
    Sec. 7) at every order."""
    mix = Mixture(np.array([4.0, 0.3]), np.array([2.0, 0.8]), np.array([0.5, 0.7]), 1.0, 1.0, 1.0, dim=dim)
    for N in (1, 2, 3):
        v = elastic(mix, N)
        rhs = (v.partial_D_pp[0] + v.partial_D_pp[1]) / (1 / (mix.M1 * mix.x1) + 1 / (mix.M2 * mix.x2))
        np.testing.assert_allclose(v.D_T, rhs, rtol=1e-12, atol=1e-15)


# ------------------------------------------------------------------ gates: symmetries and limits
@pytest.mark.parametrize("dim", [2, 3])
def test_relabelling_keeps_D_eta_L_lambda_and_flips_D_p_D_T_D_pp_at_order_3(dim):
    mix = hss_mixtures(dim)
    a, b = at_hss(mix, 3), at_hss(relabel(mix), 3)
    for key, sign in (("D", 1), ("eta", 1), ("L", 1), ("lam", 1), ("D_p", -1), ("D_T", -1), ("D_pp", -1)):
        np.testing.assert_allclose(getattr(b, key), sign * getattr(a, key), rtol=1e-10, atol=1e-13, err_msg=key)


@pytest.mark.parametrize("dim,orders", [(2, (1, 2, 3, 4)), (3, (1, 2, 3))])
def test_mechanically_equivalent_species_are_the_one_component_delta_model_at_every_order(dim, orders):
    """Equal species: no Dufour effect (L* = D''* = 0), no diffusion driven by p or T, lambda* = kappa*
    and eta* of the one-species Galerkin of the same order (sonine.mono), which at the first order
    are the closed forms (H9) and the viscosity of docs/shear_viscosity.md."""
    for x1 in (0.3, 0.8):
        mix = Mixture(1.0, 1.0, x1, 0.7, 0.7, 0.7, dim=dim)
        hss = solve_hss(mix)
        for N in orders:
            s = sonine_coefficients(mix, hss, normal_solution(mix, hss), N)
            for key in ("L", "D_pp", "D_p", "D_T"):
                assert abs(getattr(s, key)) < 1e-13, (key, N)
            assert abs(s.lam - thermal_conductivity_mono(0.7, hss.delta_star, dim, N)) < 1e-12
            assert abs(s.eta - shear_viscosity_mono(0.7, hss.delta_star, dim, N)) < 1e-13
    ds = np.array([0.51, 0.23, 0.08])
    al = np.array([0.3, 0.7, 0.9])
    np.testing.assert_allclose(thermal_conductivity_mono(al, ds, dim, 1), kappa_first_sonine(al, ds, dim)[0],
                               rtol=1e-13)
    np.testing.assert_allclose(shear_viscosity_mono(al, ds, dim, 0), eta_first_sonine(al, ds, dim), rtol=1e-13)


# ------------------------------------------------------------------ input checks
@pytest.mark.parametrize("bad", [-1, 1.5, "conv", True, None])
def test_a_bad_sonine_order_is_refused_with_its_allowed_values(bad):
    with pytest.raises(ValueError, match="sonine_order must be an integer >= 0 or 'converged'"):
        check_order(bad)


def test_aitken_extrapolates_a_geometric_sequence_exactly_and_refuses_a_diverging_one():
    ext, err = aitken(1 + 0.5, 1 + 0.25, 1 + 0.125)
    assert abs(ext - 1) < 1e-15 and abs(err - 0.125) < 1e-15
    ext, err = aitken(1.0, 2.0, 4.0)
    assert ext == 4.0 and err == 2.0


# ------------------------------------------------------------------ library entry points and CLI
def test_transport_coefficients_take_the_sonine_order_and_keep_the_paper_default():
    mix = hss_mixtures(2)
    paper = coefficients(mix)
    assert paper.sonine_order is None and paper.heat_flux == "paper"
    c1 = coefficients(mix, sonine_order=1)
    cc = coupled_coefficients(mix)
    assert c1.heat_flux == "galerkin" and c1.sonine_order == 1
    for key in ("D", "D_p", "D_T", "D_pp", "L", "lam"):
        np.testing.assert_allclose(getattr(c1, key), getattr(cc, key), rtol=0, atol=1e-12)
    # what the order does not touch stays the paper's
    for key in ("gamma1", "Delta_star", "A", "B", "nu_D", "zeta_U"):
        np.testing.assert_array_equal(getattr(c1, key), getattr(paper, key))
    with pytest.raises(ValueError, match="leave heat_flux at its default"):
        coefficients(mix, sonine_order=2, heat_flux="sonine")
    with pytest.raises(ValueError, match="sonine_order must be"):
        coefficients(mix, sonine_order=-2)


def test_stability_and_segregation_pass_the_sonine_order_through():
    from deltamix.segregation import thermal_diffusion_factor
    from deltamix.stability import modes_for_mixture
    mix = Mixture(4.0, 2.0, 0.5, 0.5, 0.5, 0.5, dim=2)
    c2 = coefficients(mix, sonine_order=2)
    m = modes_for_mixture(mix, np.array([0.3]), sonine_order=2)
    assert m.coefficients.sonine_order == 2
    ref = modes_for_mixture(mix, np.array([0.3]), coeffs=c2)
    np.testing.assert_array_equal(np.asarray(m.longitudinal), np.asarray(ref.longitudinal))
    lam = thermal_diffusion_factor(mix, 0.0, sonine_order=2)
    assert abs(lam - c2.D_T / (mix.x1 * mix.x2 * c2.D)) < 1e-14


def test_cli_prints_the_same_keys_at_any_sonine_order(capsys):
    import json
    from deltamix.cli import main
    argv = ["point", "--mass-ratio", "4", "--diameter-ratio", "2", "--x1", "0.5", "--alpha", "0.5"]
    assert main(argv) == 0
    base = json.loads(capsys.readouterr().out)
    assert main(argv + ["--sonine-order", "2"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == set(base) | {"sonine_order"} and out["sonine_order"] == 2 and out["heat_flux"] == "galerkin"
    c2 = coefficients(Mixture(4.0, 2.0, 0.5, 0.5, 0.5, 0.5, dim=2), sonine_order=2)
    for key, v in (("D", c2.D), ("D_T", c2.D_T), ("lambda", c2.lam), ("eta", c2.eta)):
        assert out[key] == float(v)
    assert main(argv + ["--sonine-order", "2", "--heat-flux", "sonine"]) == 2
    assert "--heat-flux" in capsys.readouterr().err


@pytest.mark.parametrize("kind,dim", [("vector", 2), ("tensor", 3)])
def test_matrix_elements_agree_with_a_monte_carlo_of_the_weak_form(kind, dim):
    """Seeded Monte Carlo (hp.sonine_checks; no quadrature rule, no change of variables): every
    element at N = 2 within 4.5 standard errors."""
    from deltamix.hp.sonine_checks import matrix_elements_monte_carlo
    p = dict(theta_i=1.4, theta_j=0.7, mu_ji=0.35, alpha=0.6, delta=0.45, s_ij=1.2, x_i=0.4, x_j=0.6)
    own, cross = pair_elements(kind, dim, 2, **p)
    mo, mc, so, sc = matrix_elements_monte_carlo(kind, dim, 2, *p.values(), n_samples=300_000, seed=11)
    z = np.concatenate([((own[0] - mo) / so).ravel(), ((cross[0] - mc) / sc).ravel()])
    assert np.all(np.abs(z) < 4.5), z


def test_thermal_diffusion_of_a2_has_the_wrong_sign_for_the_fig2_and_fig1a_mixtures_at_order_6():
    """docs/findings.md entry 27: at N = 6 (d = 2, alpha = 0.5) D_T* has the sign of the three-function
    Galerkin and the opposite of (a2) for the Fig. 2 / Fig. 1(b) and Fig. 1(a) mixtures, while D* moves
    by less than 10 % (5.7 %, 8.4 %), D_p* by less than 5 % and eta* by less than 3 % from (a3), (a1), (a5)."""
    mix = Mixture(np.array([0.5, 4.0]), np.array([0.2, 2.0]), 0.5, 0.5, 0.5, 0.5, dim=2)
    paper, s6 = coefficients(mix), at_hss(mix, 6)
    assert np.all(np.sign(s6.D_T) == -np.sign(paper.D_T))
    assert np.all(np.sign(s6.D_T) == np.sign(at_hss(mix, 1).D_T))
    for key, bound in (("D", 0.10), ("D_p", 0.05), ("eta", 0.03)):
        assert np.all(np.abs(getattr(s6, key) / getattr(paper, key) - 1) < bound), key


@pytest.mark.parametrize("kind", ["vector", "tensor"])
def test_fast_path_matches_the_quadrature_path(kind):
    """sonine.fast (precomputed Fourier tables in phi, powers of A and C) against the exact rule per
    mixture: d = 2, N = 2, 40 random pairs (mass ratios and temperatures over two decades), to 1e-11
    relative to the largest element of each pair (its accuracy: docs/sonine_galerkin.md Sec. 3)."""
    rng = np.random.default_rng(5)
    m = 40
    p = dict(theta_i=10 ** rng.uniform(-1, 1, m), theta_j=10 ** rng.uniform(-1, 1, m), mu_ji=rng.uniform(0.05, 0.95, m),
             alpha=rng.uniform(0.1, 1, m), delta=rng.uniform(0, 1, m), s_ij=rng.uniform(0.5, 2, m),
             x_i=rng.uniform(0.1, 0.9, m), x_j=rng.uniform(0.1, 0.9, m))
    a = pair_elements(kind, 2, 2, **p)
    b = pair_elements(kind, 2, 2, **p, path="fast")
    for x, y in zip(a, b):
        assert np.all(np.abs(x - y) <= 1e-11 * np.abs(x).max(axis=(1, 2), keepdims=True))
    with pytest.raises(ValueError, match="path must be"):
        pair_elements(kind, 2, 2, **p, path="quick")


@pytest.mark.slow
def test_float_and_mp_chains_agree_to_12_digits_at_order_2():
    """~30 s: the whole chain (HSS, normal solution, order-2 Galerkin) at 30 digits against the float
    path, Fig. 1(a) mixture (d = 2): every one of the seven coefficients to >= 12 digits."""
    mix = Mixture(4.0, 2.0, 0.5, 0.5, 0.5, 0.5, dim=2)
    f = coefficients(mix, sonine_order=2)
    g = coefficients(mix, sonine_order=2, precision="mp", dps=30)
    for key in ("D", "D_p", "D_T", "D_pp", "L", "lam", "eta"):
        a, b = float(getattr(f, key)), getattr(g, key)
        assert abs(a - b) <= 1e-12 * abs(b), key


@pytest.mark.slow
def test_converged_order_is_the_extrapolation_of_orders_5_to_8_with_its_error():
    """~40 s: transport.coefficients(..., sonine_order="converged") is sonine.extrapolate of N = 5..8 (d = 2,
    the equal-mass Fig. 1(c) mixture, which converges fastest); its error estimate is below 1e-3."""
    mix = Mixture(1.0, 1.0, 0.2, 0.5, 0.9, 0.7, dim=2)
    c = coefficients(mix, sonine_order="converged")
    seq = [coefficients(mix, sonine_order=N) for N in (5, 6, 7, 8)]
    for key in ("D", "D_T", "lam", "eta"):
        v, err = extrapolate(*(float(getattr(s, key)) for s in seq))
        assert float(getattr(c, key)) == float(v) and err < 1e-3
    with pytest.raises(ValueError, match="float-path extrapolation"):
        coefficients(mix, sonine_order="converged", precision="mp")


def test_marginal_curves_take_the_sonine_order():
    """segregation.marginal_curves(..., sonine_order=1) evaluates the same indicator as with the
    three-function Galerkin passed as coefficients_fn (unrefined grid, Fig. figg0's plane, g* = 0)."""
    from deltamix.segregation import marginal_curves
    from deltamix.parameters import ParameterError
    args = ("diameter_ratio", np.linspace(1.0, 4.0, 4), "mass_ratio", np.geomspace(0.2, 5.0, 4),
            {"x1": 0.5, "alpha": 0.5}, 0.0)
    a = marginal_curves(*args, refine=False, sonine_order=1)
    b = marginal_curves(*args, refine=False, coefficients_fn=lambda m: coupled_coefficients(m, errors="mask"))
    assert np.isfinite(a.indicator).all()
    np.testing.assert_allclose(a.indicator, b.indicator, rtol=1e-11, atol=1e-14)
    with pytest.raises(ParameterError, match="either coefficients_fn or sonine_order"):
        marginal_curves(*args, refine=False, sonine_order=1, coefficients_fn=lambda m: coefficients(m))


def test_fast_plan_refuses_degree_bounds_that_would_drop_a_non_zero_coefficient(monkeypatch):
    """sonine.fast keeps only the coefficients its degree/parity bounds allow and checks, when the
    plan is built, that everything it drops is rounding noise: a bound one degree too tight in phi
    must be refused, not silently truncate the elements."""
    from deltamix.sonine import fast
    monkeypatch.setattr(fast, "_degree_bounds", lambda kind, N: ((lambda k: 2 * k + 1),
                                                                  (lambda k, l, n: 2 * k + 2 * l - n)))
    fast._plan.cache_clear()
    try:
        with pytest.raises(RuntimeError, match="the bounds are wrong"):
            fast._plan("vector", 2, 1)
    finally:
        fast._plan.cache_clear()
