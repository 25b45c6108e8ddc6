"""Diffusion and heat-flux coefficients, Eqs. (a1)-(a4), (a6): limits and symmetries."""
import math

import numpy as np
import pytest

from deltamix import Mixture, relabel, solve_hss
from deltamix import diffusion
from deltamix.cooling import delta_star_mono
from deltamix.derivatives import normal_solution


def _diffusion(mix, errors="raise"):
    s = solve_hss(mix)
    ns = normal_solution(mix, s, errors=errors)
    nuD = diffusion.nu_D(mix, s.gamma1, s.gamma2, s.delta_star)
    Dp = diffusion.D_p(mix, s.gamma1, nuD)
    DT = diffusion.D_T(mix, s.delta_star, ns.dgamma1_ddelta, ns.dzeta0_ddelta, Dp, nuD)
    D = diffusion.D(mix, s.gamma1, ns.dgamma1_dx1, ns.dzeta0_dx1, Dp, DT, nuD)
    return dict(nuD=nuD, Dp=Dp, DT=DT, D=D, heat=diffusion.heat_flux_coefficients(mix, s.gamma1, s.gamma2, D, Dp, DT))


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("alpha", [0.3, 0.7, 0.95])
def test_mechanically_equivalent_particles_have_no_pressure_or_thermal_diffusion(alpha, dim):
    mix = Mixture.common(1.0, 1.0, 0.3, alpha, dim=dim)
    r = _diffusion(mix)
    assert abs(r["Dp"]) < 1e-13 and abs(r["DT"]) < 1e-13
    assert all(abs(h) < 1e-13 for h in r["heat"])
    # nu_D for equal species: cd [sqrt(2)(1+alpha) + sqrt(pi) Delta*], and D* = 1/nu_D*
    cd = math.pi ** ((dim - 1) / 2) / (dim * math.gamma(dim / 2))
    nu = cd * (math.sqrt(2) * (1 + alpha) + math.sqrt(math.pi) * delta_star_mono(alpha))
    assert r["nuD"] == pytest.approx(nu, rel=1e-13)
    assert r["D"] == pytest.approx(1 / nu, rel=1e-12)


MIXTURES = [(4, 2, 0.5, 0.5, 0.5, 0.5), (0.5, 0.2, 0.5, 0.5, 0.5, 0.5), (1, 1, 0.2, 0.5, 0.9, 0.7),
            (10, 0.3, 0.8, 0.2, 0.95, 0.6), (0.02, 5, 0.1, 0.9, 0.4, 0.65)]


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("p", MIXTURES)
def test_relabelling_keeps_D_and_flips_pressure_and_thermal_diffusion(p, dim):
    mix = Mixture(*p, dim=dim)
    a, b = _diffusion(mix), _diffusion(relabel(mix))
    assert b["nuD"] == pytest.approx(a["nuD"], rel=1e-12)
    assert b["D"] == pytest.approx(a["D"], rel=1e-10)
    assert b["Dp"] == pytest.approx(-a["Dp"], rel=1e-10, abs=1e-14)
    assert b["DT"] == pytest.approx(-a["DT"], rel=1e-9, abs=1e-14)
    # heat flux: D'' flips (grad x1 flips), L and lambda are invariant
    (Dpp, L, lam), (Dpp2, L2, lam2) = a["heat"], b["heat"]
    assert Dpp2 == pytest.approx(-Dpp, rel=1e-9, abs=1e-14)
    assert L2 == pytest.approx(L, rel=1e-9, abs=1e-14)
    assert lam2 == pytest.approx(lam, rel=1e-9, abs=1e-14)


def test_diffusion_coefficient_is_positive_over_moderate_mixtures():
    """The paper states D* > 0 (after Eq. 3.4). True for mass and diameter ratios in [0.1, 10];
    with alpha12 = (alpha11 + alpha22)/2 and x1 in [0.2, 0.8]. At small x1 of a heavy species, in extreme corners (e.g. m1/m2 ~ 50 with
    sigma1/sigma2 ~ 0.03) or with alpha12 far below alpha11 and alpha22, D* < 0 does occur: see
    docs/findings.md."""
    rng = np.random.default_rng(7)
    n = 5000
    a11, a22 = rng.uniform(0.05, 1, n), rng.uniform(0.05, 1, n)
    mix = Mixture(10 ** rng.uniform(-1, 1, n), 10 ** rng.uniform(-1, 1, n), rng.uniform(0.2, 0.8, n),
                  a11, a22, 0.5 * (a11 + a22))
    r = _diffusion(mix, errors="mask")
    ok = np.isfinite(r["D"])          # a11 has no real root at a few extreme mixtures (focus)
    assert ok.mean() > 0.99
    assert np.all(r["nuD"] > 0)
    assert np.all(r["D"][ok] > 0), f"D* <= 0 at {np.flatnonzero(r['D'] <= 0)[:10]}"


def test_a11_without_real_root_is_reported_not_silent():
    from deltamix.derivatives import NoNormalSolution
    mix = Mixture(0.018544133813667835, 0.02082009561758764, 0.9368736707767489, 0.343361656769286,
                  0.49600027069617864, 0.4213384224751486)
    with pytest.raises(NoNormalSolution, match="a11"):
        normal_solution(mix, solve_hss(mix))


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("p, g1, g2, D", [((4, 2, 0.3, 0.5, 0.5, 0.6), 1.2, 0.9, 0.0),
                                          ((4, 2, 0.3, 0.5, 0.5, 0.6), 1.2, 0.9, 0.4),
                                          ((0.3, 0.5, 0.6, 0.7, 0.2, 0.35), 0.8, 1.3, 0.7)])
def test_nu_D_of_eq_a4_agrees_with_quadrature_of_the_momentum_exchange_to_18_digits(p, g1, g2, D, dim):
    import mpmath
    from deltamix.hp.collision_quadrature import nu_D_quadrature
    with mpmath.workdps(22):
        mix = Mixture(*p, dim=dim).to_mp()
        g1, g2, D = mpmath.mpf(g1), mpmath.mpf(g2), mpmath.mpf(D)
        q = nu_D_quadrature(mix, g1, g2, D)
        closed = diffusion.nu_D(mix, g1, g2, D)
        assert abs(q - closed) <= mpmath.mpf(10) ** -18 * abs(closed)
