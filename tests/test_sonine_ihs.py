"""Inelastic hard spheres (Delta = 0): the order-N Sonine Galerkin around the Maxwellian cooling
state (lib/deltamix/sonine/ihs.py, docs/sonine_galerkin.md Sec. 6b) against the published first
Sonine forms of Brey, Dufty, Kim & Santos (1998) with a2 = 0, the elastic (Chapman-Cowling) limit,
an independent quadrature of the cooling operator, and the mp path."""
import math

import mpmath
import numpy as np
import pytest

from deltamix.sonine.galerkin import laguerre_norm
from deltamix.sonine.ihs import collision_matrix_mono, cooling_matrix, hcs_cooling_rate, hcs_self_diffusion, elastic_units, first_sonine_bdks, hcs_transport_mono
from deltamix.sonine.mono import shear_viscosity_mono, thermal_conductivity_mono
from deltamix import Mixture
from deltamix.cooling import zeta0_mono
from deltamix.sonine.galerkin import vector_galerkin

ALPHAS = np.array([0.2, 0.35, 0.5, 0.65, 0.8, 0.9, 0.99])


@pytest.mark.parametrize("dim", [2, 3])
def test_first_sonine_is_the_bdks_closed_form_without_a2(dim):
    """Order 1 (heat flux) and 0 (stress), converted to eta0, kappa0 units: BDKS's
    eta* = 1/(nu_eta* - zeta*/2), kappa* = ((d-1)/d)/(nu_kappa* - 2 zeta*), mu* = 2 zeta* kappa*/(2 nu_kappa* - 3 zeta*)."""
    eta, kappa, mu = hcs_transport_mono(ALPHAS, dim, N=1)
    ce, ck = elastic_units(dim)
    E, K, M = first_sonine_bdks(ALPHAS, dim)
    np.testing.assert_allclose(ce * eta, E, rtol=1e-12, atol=0)
    np.testing.assert_allclose(ck * kappa, K, rtol=1e-12, atol=0)
    np.testing.assert_allclose(ck * mu, M, rtol=1e-12, atol=0)


def test_bdks_forms_have_their_known_values():
    """The transcription itself at hand-evaluated points (exact fractions): elastic 1, 1, 0;
    d = 3, alpha = 1/2: nu_eta* = 15/16, zeta* = 5/16, nu_kappa* = 65/64, so eta* = 32/25,
    kappa* = 128/75, mu* = 512/525; d = 2, alpha = 1/2: nu_eta* = 33/32, zeta* = 3/8,
    nu_kappa* = 69/64, so eta* = 32/27, kappa* = 32/21, mu* = 256/231."""
    for dim in (2, 3):
        assert first_sonine_bdks(1.0, dim) == (1.0, 1.0, 0.0)
    for dim, ref in ((3, (32 / 25, 128 / 75, 512 / 525)), (2, (32 / 27, 32 / 21, 256 / 231))):
        for v, r in zip(first_sonine_bdks(0.5, dim), ref):
            assert v == pytest.approx(r, rel=1e-15)


@pytest.mark.parametrize("dim", [2, 3])
def test_elastic_limit_is_the_delta_model_galerkin_at_every_order(dim):
    """alpha = 1: zeta0 = 0, so every order equals sonine.mono at Delta* = 0 (Chapman-Cowling
    successive approximations, pinned in test_sonine_galerkin), and mu* = 0."""
    for N in range(1, 7):
        eta, kappa, mu = hcs_transport_mono(np.array([1.0]), dim, N)
        assert kappa[0] == pytest.approx(thermal_conductivity_mono(1.0, 0.0, dim, N), rel=1e-13)
        assert eta[0] == pytest.approx(shear_viscosity_mono(1.0, 0.0, dim, N - 1), rel=1e-13)
        assert mu[0] == 0.0
    if dim == 3:   # Chapman-Cowling's fifth approximations, in the elastic units
        e0 = hcs_transport_mono(1.0, 3, 1)[0]
        k1 = hcs_transport_mono(1.0, 3, 1)[1]
        assert hcs_transport_mono(1.0, 3, 5, N_stress=4)[0] / e0 == pytest.approx(1.016028, abs=5e-7)
        assert hcs_transport_mono(1.0, 3, 5)[1] / k1 == pytest.approx(1.025197, abs=5e-7)


def _projection_by_quadrature(kind, k, l, dim):
    """int psi_k (d + c.d/dc)[f_M phi_l] dc per component (contraction / n_c for the stress),
    by radial tanh-sinh quadrature, with d/dc from d/dx L_l^(a) = -L_(l-1)^(a+1): no integration
    by parts and not the identity x L_k' = k L_k - (k+a) L_(k-1) the code uses."""
    d = mpmath.mpf(dim)
    a = d / 2 + (1 if kind == "C" else 0)
    sphere = 2 * mpmath.pi ** (d / 2) / mpmath.gamma(d / 2)
    p = 1 if kind != "C" else 2          # psi ~ c^p (angular part) L_k(c^2)

    def g(c):                            # radial part of f_M phi_l (f_M = pi^(-d/2) e^(-c^2))
        return mpmath.laguerre(l, a, c * c) * mpmath.exp(-c * c) / mpmath.pi ** (d / 2)

    def dg(c):
        dL = -mpmath.laguerre(l - 1, a + 1, c * c) if l > 0 else 0
        return 2 * c * (dL - mpmath.laguerre(l, a, c * c)) * mpmath.exp(-c * c) / mpmath.pi ** (d / 2)

    def integrand(c):
        # (d + c d/dc)[Y_p(c_hat) c^p g(c)] = Y_p(c_hat) c^p [(d + p) g + c g'(c)]
        h = (d + p) * g(c) + c * dg(c)
        return c ** (d - 1) * c ** (2 * p) * mpmath.laguerre(k, a, c * c) * h
    radial = mpmath.quad(integrand, [0, 3, mpmath.inf])
    # angular averages: <c_x^2> = c^2/d per component; contraction/n_c of (cc - c^2/d)^2 = 2 c^4/(d(d+2))
    ang = 1 / d if kind != "C" else 2 / (d * (d + 2))
    return sphere * ang * radial


@pytest.mark.parametrize("dim", [2, 3])
def test_cooling_matrix_is_the_projected_scaling_operator(dim):
    """Z = (zeta/2) [int psi_k (d + c.d/dc)(f_M phi_l) + s G_k delta_kl] with s = -1 (A: the extra
    -zeta/2 of grad ln T), 0 (B), +1 (C: eta ~ T^(1/2)), checked element by element (mp, 20 digits)."""
    mpmath.mp.dps = 20
    try:
        N = 2
        for kind, s in (("A", -1), ("B", 0), ("C", 1), ("D", 0)):
            Z = cooling_matrix(kind, N, dim, mpmath.mpf(1))
            ks = range(0, N + 1) if kind in ("C", "D") else range(1, N + 1)
            a = mpmath.mpf(dim) / 2 + (1 if kind == "C" else 0)
            for r, k in enumerate(ks):
                for c, l in enumerate(ks):
                    ref = _projection_by_quadrature(kind, k, l, dim) / 2
                    if k == l:
                        ref += s * laguerre_norm(k, a) / 4
                    assert abs(Z[r][c] - ref) < mpmath.mpf(10) ** -15, (kind, k, l)
    finally:
        mpmath.mp.dps = 15


def test_mp_path_agrees_with_float_path():
    mpmath.mp.dps = 25
    try:
        for dim in (2, 3):
            ref = hcs_transport_mono(mpmath.mpf("0.6"), dim, 2)
            flt = hcs_transport_mono(np.array(0.6), dim, 2)
            for r, f in zip(ref, flt):
                assert abs(float(f) / float(r) - 1) < 1e-12
    finally:
        mpmath.mp.dps = 15


@pytest.mark.parametrize("dim,orders", [
    (2, (1, 2, 10, 11, 12)), (3, (1, 2, 7, 8, 9)),
    pytest.param(3, (1, 2, 10, 11, 12), marks=pytest.mark.slow)])
def test_moderate_inelasticity_converges_in_sonine_order(dim, orders):
    """alpha = 0.8, 0.9: the order-to-order change of eta*, kappa*, mu* shrinks over the last three
    orders and is below 1e-3 of the first correction (N = 1 -> 2); the slowest is mu* in d = 2,
    1.4e-6 relative at N = 12 (docs/sonine_galerkin.md Sec. 6b)."""
    s = [hcs_transport_mono(np.array([0.8, 0.9]), dim, N) for N in orders]
    for q in range(3):
        v = [x[q] for x in s]
        assert np.all(abs(v[4] - v[3]) < abs(v[3] - v[2]))
        assert np.all(abs(v[4] - v[3]) < 1e-3 * abs(v[1] - v[0]))


@pytest.mark.parametrize("dim,alpha,n_max", [(2, 0.5, 6), (3, 0.5, 8), (2, 0.3, 4), (3, 0.3, 5)])
def test_strong_inelasticity_the_maxwellian_reference_galerkin_loses_positivity(dim, alpha, n_max):
    """The heat-flux matrix Lam + Z^A (symmetrised, in the orthonormal basis) acquires a negative
    eigenvalue at a finite order: its diagonal grows like the collision frequency (~ sqrt k) but
    the cooling part like -zeta k (docs/sonine_galerkin.md Sec. 6b), so at strong inelasticity
    the kappa*, mu* sequences cannot converge (eta* still does at these orders)."""
    N = n_max
    Lam = collision_matrix_mono("vector", alpha, dim, N)
    M = Lam[0, 1:, 1:] + zeta0_mono(alpha, 0.0, dim) * np.array(cooling_matrix("A", N, dim, 1.0))
    G = np.array([laguerre_norm(k, dim / 2) / 2 for k in range(1, N + 1)])
    S = (M + M.T) / 2 / np.sqrt(np.outer(G, G))
    assert np.linalg.eigvalsh(S[:1, :1]).min() > 0
    assert np.linalg.eigvalsh(S).min() < 0


def test_hcs_cooling_rate_is_eq_n2_at_zero_injection():
    for dim in (2, 3):
        np.testing.assert_allclose(hcs_cooling_rate(ALPHAS, dim), zeta0_mono(ALPHAS, 0.0, dim), rtol=1e-14)
        ce, _ = elastic_units(dim)   # and BDKS's zeta* = (d+2)(1-alpha^2)/(4d) in nu0 = p/eta0 = nu ce
        np.testing.assert_allclose(hcs_cooling_rate(ALPHAS, dim) / ce, (dim + 2) * (1 - ALPHAS**2) / (4 * dim),
                                   rtol=1e-14)


@pytest.mark.parametrize("dim", [2, 3])
def test_self_diffusion_elastic_limit_is_the_equal_species_mixture_galerkin(dim):
    """alpha = 1: the tracer Galerkin equals D* of the order-N vector Galerkin of two mechanically
    equivalent species (x1 = 0.3, T1 = T2, no injection) at every order N = 0..3."""
    mix = Mixture(1.0, 1.0, 0.3, 1.0, 1.0, 1.0, dim=dim)
    for N in range(4):
        ref = vector_galerkin(mix, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, N).D
        assert float(hcs_self_diffusion(1.0, dim, N)) == pytest.approx(float(ref), rel=1e-13)


@pytest.mark.parametrize("dim", [2, 3])
def test_self_diffusion_first_sonine_is_one_over_nu_d_minus_half_zeta(dim):
    """N = 0: D*(alpha)/D*(1) = nu_D*(1)/(nu_D*(alpha) - zeta*(alpha)/2), nu_D* = (d+2)(1+alpha)/(4d),
    zeta* = (d+2)(1-alpha^2)/(4d) (BDKS units, a2 = 0); the ratio removes the units."""
    nu = (dim + 2) * (1 + ALPHAS) / (4 * dim)
    zeta = (dim + 2) * (1 - ALPHAS**2) / (4 * dim)
    ref = (dim + 2) * 2 / (4 * dim) / (nu - zeta / 2)
    np.testing.assert_allclose(hcs_self_diffusion(ALPHAS, dim, 0) / hcs_self_diffusion(1.0, dim, 0), ref,
                               rtol=1e-12, atol=0)
    mpmath.mp.dps = 25
    try:
        r = hcs_self_diffusion(mpmath.mpf("0.6"), dim, 2)
        assert abs(float(hcs_self_diffusion(np.array(0.6), dim, 2)) / float(r) - 1) < 1e-12
    finally:
        mpmath.mp.dps = 15


def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="alpha"):
        hcs_transport_mono(1.2, 3, 1)
    with pytest.raises(ValueError, match="sonine order"):
        hcs_transport_mono(0.5, 3, 0)
    with pytest.raises(ValueError, match="kind"):
        cooling_matrix("E", 2, 3)
