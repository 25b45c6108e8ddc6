"""The paper's qualitative claims, each checked directly with the library (the figure notebooks
assert them too, on the figure grids). Where a claim fails in general, see docs/findings.md."""
import numpy as np
import pytest

from deltamix import Mixture
from deltamix.segregation import mixture_grid, segregation_indicator
from deltamix.stability import modes_for_mixture
from deltamix.transport import coefficients

ALPHA = np.linspace(0.05, 0.99, 48)
FIG1 = {
    "a": dict(x1=0.5, diameter_ratio=2.0, mass_ratio=4.0, alpha=ALPHA),
    "b": dict(x1=0.5, diameter_ratio=0.2, mass_ratio=0.5, alpha=ALPHA),
    "c": dict(x1=0.2, diameter_ratio=1.0, mass_ratio=1.0, alpha22=0.9, alpha11=ALPHA),
}


@pytest.mark.parametrize("name", list(FIG1))
def test_B_is_negative_for_the_fig1_mixtures_and_grows_in_magnitude_with_inelasticity(name):
    """Sec. III A: 'B is always negative; its magnitude increases with decreasing alpha'."""
    rule = "mean" if name == "c" else None
    c = coefficients(mixture_grid(FIG1[name], alpha12_rule=rule))
    assert np.all(c.B < 0)
    assert np.all(np.diff(c.B) > 0)          # B increases (|B| decreases) with alpha


def test_all_longitudinal_and_transverse_modes_decay_for_the_fig2_mixture():
    """Sec. III B: all Re s_n(k) < 0 for the Fig. 2 mixture (x1 = 0.5, sigma1/sigma2 = 0.2,
    m1/m2 = 0.5, alpha = 0.5), checked on 0 < k <= 5, wider than the figure."""
    k = np.linspace(1e-3, 5.0, 400)
    for variant in ("derived", "printed"):
        m = modes_for_mixture(Mixture.common(0.5, 0.2, 0.5, 0.5), k, variant=variant)
        assert np.all(np.real(m.longitudinal) < 0), variant
        assert np.all(np.asarray(m.transverse) < 0)


def test_fig3_lambda_is_negative_whenever_the_larger_particles_are_heavier_if_alpha11_le_alpha22():
    """Sec. IV B: with |g*| -> infinity, x1 = 0.5, sigma1/sigma2 = 2, alpha22 = 0.9,
    alpha12 = (alpha11 + alpha22)/2: 'Lambda < 0 whenever m1 > m2' (sign of D_p*). Holds for
    alpha11 <= alpha22 = 0.9; beyond, the marginal curve rises above m1/m2 = 1 (next test)."""
    a11, mr = np.meshgrid(np.linspace(0.05, 0.9, 40), np.geomspace(1.001, 10.0, 40))
    mix = mixture_grid(dict(x1=0.5, diameter_ratio=2.0, alpha22=0.9, alpha11=a11, mass_ratio=mr),
                       alpha12_rule="mean")
    assert np.all(segregation_indicator(mix, -np.inf) < 0)


def test_fig3_lambda_becomes_positive_for_light_large_particles():
    """Sec. IV B: for m1 < m2 a region with Lambda > 0 appears and grows as m1/m2 decreases."""
    a11 = np.linspace(0.05, 1.0, 40)
    frac = []
    for mr in (0.9, 0.7, 0.5):
        mix = mixture_grid(dict(x1=0.5, diameter_ratio=2.0, alpha22=0.9, alpha11=a11, mass_ratio=mr),
                           alpha12_rule="mean")
        frac.append(np.mean(segregation_indicator(mix, -np.inf) > 0))
    assert frac[-1] > 0 and frac[0] <= frac[1] <= frac[2]


def test_fig3_marginal_mass_ratio_exceeds_one_for_alpha11_above_alpha22():
    """Finding (docs/findings.md): at alpha11 = alpha22 the marginal curve passes exactly through
    m1/m2 = 1 (equal masses and equal alphas give T1 = T2, so D_p* = 0), and for
    alpha11 > alpha22 it lies above 1 (1.0486 at alpha11 = 1): there Lambda > 0 although m1 > m2."""
    from scipy.optimize import brentq

    def ind(m, a):
        mix = mixture_grid(dict(x1=0.5, diameter_ratio=2.0, alpha22=0.9, alpha11=a, mass_ratio=m),
                           alpha12_rule="mean")
        return float(segregation_indicator(mix, -np.inf))

    assert brentq(lambda m: ind(m, 0.9), 0.5, 2.0, xtol=1e-14) == pytest.approx(1.0, abs=1e-12)
    assert brentq(lambda m: ind(m, 1.0), 0.5, 2.0, xtol=1e-14) > 1.04
