"""The weak-form quadrature engine (lib/deltamix/hp/collision_quadrature.py) and the partial
cooling rates of Eq. (1.29.2) evaluated with it."""
import random

import mpmath
import numpy as np
import pytest

from deltamix.hp import collision_quadrature as Q
from deltamix.parameters import Mixture


def _mp_mixture(rng, dim):
    s = lambda lo, hi: mpmath.mpf(f"{rng.uniform(lo, hi):.3f}")
    return (Mixture(s(0.2, 5), s(0.4, 2.5), s(0.1, 0.9), s(0.3, 1), s(0.3, 1), s(0.3, 1), dim=dim),
            s(0.4, 1.8), s(0.4, 1.8), s(0.05, 1.2))


def zeta_printed(mix, g1, g2, D):
    """Eq. (1.29.2) transcribed directly from the paper (theta_i = m_i T/(mbar T_i),
    theta_ij = m_i T_j/(m_j T_i)), independently of deltamix.cooling."""
    d = mix.dim
    pi = mpmath.pi
    M = {1: mix.M1, 2: mix.M2}
    g = {1: g1, 2: g2}
    x = {1: mix.x1, 2: mix.x2}
    s = {(1, 1): mix.s11, (2, 2): mix.s22, (1, 2): 1, (2, 1): 1}
    al = {(1, 1): mix.alpha11, (2, 2): mix.alpha22, (1, 2): mix.alpha12, (2, 1): mix.alpha12}
    c1 = 4 * pi ** (mpmath.mpf(d - 1) / 2) / (d * mpmath.gamma(mpmath.mpf(d) / 2))
    c2 = 4 * pi ** (mpmath.mpf(d) / 2) / (d * mpmath.gamma(mpmath.mpf(d) / 2))
    out = []
    for i in (1, 2):
        th_i = M[i] / g[i]
        z = 0
        for j in (1, 2):
            mu_ji = M[j] / (M[i] + M[j])
            th_ij = (M[i] * g[j]) / (M[j] * g[i])
            a = al[(i, j)]
            sd = s[(i, j)] ** (d - 1)
            z += c1 * x[j] * sd * mu_ji * (1 + a) * th_i ** mpmath.mpf(-0.5) * mpmath.sqrt(1 + th_ij) \
                * (1 - mu_ji * (1 + a) * (1 + th_ij) / 2)
            z -= c2 * x[j] * sd * mu_ji * D * (2 * mu_ji * D / mpmath.sqrt(pi) * mpmath.sqrt(th_i)
                                               * mpmath.sqrt(1 + th_ij) - 1 + mu_ji * (1 + a) * (1 + th_ij))
        out.append(z)
    return out


def test_half_range_gauss_rule_integrates_gaussian_moments_exactly():
    with mpmath.workdps(30):
        X, W = Q._half_hermite(6, mpmath.mp.dps)
        for k in range(12):
            exact = mpmath.gamma(mpmath.mpf(k + 1) / 2) / 2
            approx = mpmath.fsum(w * x**k for x, w in zip(X, W))
            assert abs(approx - exact) < mpmath.mpf(10) ** -27 * exact


@pytest.mark.parametrize("dim", [2, 3])
def test_elastic_collisions_without_delta_conserve_pair_energy(dim):
    # int (m_i v1'^2 + m_j v2'^2 - m_i v1^2 - m_j v2^2) over the weak form = 0 for alpha=1, Delta=0,
    # but equals the (positive) injected energy when Delta > 0
    with mpmath.workdps(20):
        mi, mj = mpmath.mpf("1.7"), mpmath.mpf("0.4")
        F = lambda v1, v2, v1p, v2p: (mi * Q._dot(v1p, v1p) + mj * Q._dot(v2p, v2p)
                                      - mi * Q._dot(v1, v1) - mj * Q._dot(v2, v2))
        scale = Q.weak_form_integral(lambda *v: mi * Q._dot(v[0], v[0]), mi, mj, "0.6", "1.3", 1, 0, dim)
        I0 = Q.weak_form_integral(F, mi, mj, "0.6", "1.3", 1, 0, dim, n_hermite=3)
        assert abs(I0) < mpmath.mpf(10) ** -18 * abs(scale)
        I1 = Q.weak_form_integral(F, mi, mj, "0.6", "1.3", 1, "0.3", dim, n_hermite=3)
        assert I1 > 0.01 * abs(scale)


def test_adaptive_tanh_sinh_and_half_range_gauss_rules_agree():
    # the fast default rule for sigma.g against brute-force adaptive quadrature (d = 2)
    with mpmath.workdps(18):
        mix = Mixture(mpmath.mpf("2.3"), mpmath.mpf("0.7"), mpmath.mpf("0.35"),
                      mpmath.mpf("0.8"), mpmath.mpf("0.6"), mpmath.mpf("0.9"), dim=2)
        g1, g2, D = mpmath.mpf("1.3"), mpmath.mpf("0.8"), mpmath.mpf("0.45")
        Pi = Q.traceless_dyad
        F = lambda v1, v2, v1p, v2p: Q.contract(Pi(v2), Pi(v1p)) - Q.contract(Pi(v2), Pi(v1))
        a = Q.pair_integral(mix, g1, g2, D, 1, 2, F, n_hermite=3, g1_rule="gauss")
        b = Q.pair_integral(mix, g1, g2, D, 1, 2, F, n_hermite=3, g1_rule="tanh-sinh")
        assert abs(a - b) < mpmath.mpf(10) ** -16 * abs(b)


def test_more_hermite_nodes_do_not_change_polynomial_moments():
    with mpmath.workdps(20):
        mix = Mixture(mpmath.mpf("0.5"), mpmath.mpf("1.7"), mpmath.mpf("0.6"),
                      mpmath.mpf("0.7"), mpmath.mpf("0.95"), mpmath.mpf("0.5"), dim=2)
        a = Q.partial_cooling_rates_quadrature(mix, mpmath.mpf("0.9"), mpmath.mpf("1.2"), mpmath.mpf("0.3"),
                                               n_hermite=3, n_g1=6)
        b = Q.partial_cooling_rates_quadrature(mix, mpmath.mpf("0.9"), mpmath.mpf("1.2"), mpmath.mpf("0.3"),
                                               n_hermite=6, n_g1=10)
        for x, y in zip(a, b):
            assert abs(x - y) < mpmath.mpf(10) ** -18 * max(1, abs(y))


@pytest.mark.parametrize("dim,seed", [(2, 1), (2, 2), (2, 3), (3, 4)])
def test_partial_cooling_rates_of_eq_1_29_2_equal_weak_form_quadrature(dim, seed):
    rng = random.Random(seed)
    with mpmath.workdps(25):
        mix, g1, g2, D = _mp_mixture(rng, dim)
        zq = Q.partial_cooling_rates_quadrature(mix, g1, g2, D)
        zp = zeta_printed(mix, g1, g2, D)
        for a, b in zip(zq, zp):
            assert abs(a - b) < mpmath.mpf(10) ** -21 * max(1, abs(b))
        try:
            from deltamix.cooling import partial_cooling_rates
        except ImportError:  # pragma: no cover
            return
        zc = partial_cooling_rates(mix, g1, g2, D)
        for a, b in zip(zq, zc):
            assert abs(a - b) < mpmath.mpf(10) ** -21 * max(1, abs(b))


def test_weak_form_engine_agrees_with_plain_monte_carlo_in_three_dimensions():
    # independent of the engine's change of variables and Gauss rules: sample v1, v2, sigma
    rng = np.random.default_rng(20261214)
    mi, mj, Ti, Tj, al, De = 1.6, 0.7, 0.55, 1.2, 0.75, 0.4
    N, d = 1_000_000, 3
    acc = []
    for _ in range(4):
        v1 = rng.normal(size=(N, d)) * np.sqrt(Ti / mi)
        v2 = rng.normal(size=(N, d)) * np.sqrt(Tj / mj)
        sg = rng.normal(size=(N, d))
        sg /= np.linalg.norm(sg, axis=1, keepdims=True)
        sdg = np.einsum("na,na->n", sg, v1 - v2)
        w = mj / (mi + mj) * ((1 + al) * sdg + 2 * De)
        v1p = v1 - w[:, None] * sg
        F = mi * (np.einsum("na,na->n", v1p, v1p) - np.einsum("na,na->n", v1, v1)) * np.einsum("na,na->n", v2, v2)
        acc.append(np.where(sdg > 0, sdg, 0.0) * F * 4 * np.pi)
    acc = np.concatenate(acc)
    mc, err = acc.mean(), acc.std() / np.sqrt(acc.size)
    with mpmath.workdps(20):
        Fq = lambda v1, v2, v1p, v2p: mi * (Q._dot(v1p, v1p) - Q._dot(v1, v1)) * Q._dot(v2, v2)
        ref = float(Q.weak_form_integral(Fq, mi, mj, Ti, Tj, al, De, 3, n_hermite=3))
    assert abs(mc - ref) < 5 * err
    assert err < 0.01 * abs(ref)
