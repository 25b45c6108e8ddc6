"""Thermal diffusion factor, Eq. (3.4), its limits, and the marginal curves Lambda = 0."""
import numpy as np
import pytest

from deltamix import Mixture, ParameterError, relabel
from deltamix.segregation import (marginal_curves, mixture_grid, segregation_indicator,
                                  thermal_diffusion_factor)
from deltamix.transport import coefficients

MIXES = [Mixture.common(4, 2, 0.5, 0.5), Mixture.common(0.5, 0.2, 0.5, 0.7), Mixture(2, 3, 0.3, 0.6, 0.9, 0.75)]


@pytest.mark.parametrize("mix", MIXES)
def test_lambda_from_eq_3_4_equals_the_zero_flux_definition_3_1(mix):
    """Eq. (3.1): -Lambda d ln T/dz = d ln(n1/n2)/dz in a state with j1 = 0 and dp/dz = -rho g.
    Build that state's gradients from the constitutive relation j1 = -(p/nu)[D* dx1 +
    D_p* d ln p + D_T* d ln T] (1.19, 1.27) for a chosen d ln T/dz, and compare."""
    c = coefficients(mix)
    x1 = float(mix.x1)
    for gstar in (0.0, -2.0, 3.5):
        dlnT = -0.01                       # hot bottom plate: dT/dz < 0
        # g* = rho g/(n dT/dz) and dp/dz = -rho g (3.2)  =>  d ln p/dz = -g* d ln T/dz
        dlnp = -gstar * dlnT
        dx1 = -(c.D_p * dlnp + c.D_T * dlnT) / c.D           # j1 = 0
        dln_ratio = dx1 / (x1 * (1 - x1))                     # d ln(x1/x2)/dz
        lam_def = -dln_ratio / dlnT
        assert thermal_diffusion_factor(mix, gstar, coeffs=c) == pytest.approx(lam_def, rel=1e-12)


@pytest.mark.parametrize("mix", MIXES)
def test_relabelling_flips_the_sign_of_lambda(mix):
    for gstar in (0.0, -2.0):
        a = thermal_diffusion_factor(mix, gstar)
        b = thermal_diffusion_factor(relabel(mix), gstar)
        assert b == pytest.approx(-a, rel=1e-9)


def test_mechanically_equivalent_particles_do_not_segregate():
    mix = Mixture.common(1.0, 1.0, 0.4, 0.6)
    for gstar in (0.0, -2.0):
        assert abs(thermal_diffusion_factor(mix, gstar)) < 1e-12
    assert abs(segregation_indicator(mix, -np.inf)) < 1e-12


@pytest.mark.parametrize("mix", MIXES)
def test_limits_g0_and_infinite_gravity(mix):
    c = coefficients(mix)
    x1x2 = float(mix.x1 * mix.x2)
    assert thermal_diffusion_factor(mix, 0.0, coeffs=c) == pytest.approx(c.D_T / (x1x2 * c.D), rel=1e-14)
    big = -1e9
    assert segregation_indicator(mix, -np.inf, coeffs=c) == pytest.approx(
        thermal_diffusion_factor(mix, big, coeffs=c) / abs(big), rel=1e-7)
    assert np.sign(segregation_indicator(mix, -np.inf, coeffs=c)) == np.sign(c.D_p)


def test_infinite_or_nan_gstar_is_rejected_where_lambda_itself_is_asked_for():
    with pytest.raises(ParameterError, match="gstar"):
        thermal_diffusion_factor(MIXES[0], -np.inf)
    with pytest.raises(ParameterError, match="gstar"):
        segregation_indicator(MIXES[0], np.nan)


def test_mixture_grid_rejects_unknown_names_and_applies_the_mean_rule():
    with pytest.raises(ParameterError, match="unknown"):
        mixture_grid({"mass": 1.0})
    m = mixture_grid({"mass_ratio": 1, "diameter_ratio": 2, "x1": 0.5, "alpha11": 0.5, "alpha22": 0.9},
                     alpha12_rule="mean")
    assert float(m.alpha12) == pytest.approx(0.7)


def test_marginal_curves_find_every_branch_and_lie_on_lambda_zero():
    """Fig. figg0's plane (g* = 0, x1 = 0.5, alpha = 0.5) has two separate branches of Lambda = 0
    (figures/fig_g0.png). Every refined vertex must have |indicator| tiny compared with the grid
    values, and an independent fine scan of the sign along several columns must cross Lambda = 0
    exactly as often as the returned curves cross those columns."""
    x = np.linspace(1.0, 4.0, 25)
    y = np.geomspace(0.1, 10.0, 25)
    mc = marginal_curves("diameter_ratio", x, "mass_ratio", y, {"x1": 0.5, "alpha": 0.5}, 0.0,
                         log_y=True)
    assert len(mc.curves) == 2
    scale = np.nanmax(np.abs(mc.indicator))
    for curve in mc.curves:
        vals = segregation_indicator(mixture_grid({"x1": 0.5, "alpha": 0.5, "diameter_ratio": curve[:, 0],
                                                   "mass_ratio": curve[:, 1]}), 0.0)
        interior = (curve[:, 0] > x[0]) & (curve[:, 0] < x[-1]) & (curve[:, 1] > y[0]) & (curve[:, 1] < y[-1])
        assert np.all(np.abs(vals[interior]) < 1e-9 * scale)
    # every refined vertex keeps one coordinate exactly on a grid line (refined along its edge),
    # so rounding-level changes of the library cannot slide points along the curve
    for curve in mc.curves:
        on_grid = np.isin(curve[:, 0], x) | np.isin(curve[:, 1], y)
        assert on_grid.all()
    for j in range(2, x.size - 1, 5):              # columns between grid lines
        xm = 0.5 * (x[j] + x[j + 1])
        yy = np.geomspace(y[0], y[-1], 400)       # independent fine evaluation along the column
        col = segregation_indicator(mixture_grid({"x1": 0.5, "alpha": 0.5, "diameter_ratio": xm,
                                                  "mass_ratio": yy}), 0.0)
        changes = np.count_nonzero(np.diff(np.sign(col)) != 0)
        crossings = sum(np.count_nonzero(np.diff(np.sign(c[:, 0] - xm)) != 0) for c in mc.curves)
        assert crossings == changes, (xm, crossings, changes)
