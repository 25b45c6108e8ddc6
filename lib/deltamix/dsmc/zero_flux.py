"""Zero-flux segregation measured from steady DSMC profiles (docs/dsmc_segregation.md).

In a closed column at rest (U = 0) every species' mass flux vanishes, j_1 = 0, and the
Navier-Stokes mass flux (1.19) with (1.27) gives Eq. (3.3):

    d x1 = -a d ln p - b d ln T,     a = D_p*/D*,  b = D_T*/D*.

Integrated over a bulk window in which a and b are (nearly) constant,
x1 = c - a ln p - b ln T. ``zero_flux_fit`` fits this relation by least squares to the bins of
the bulk windows of one or more runs (one intercept c per run; a and b shared): a gravity
column between specular walls (ln p varies, ln T follows the composition) and a column with a
thermal wall and no gravity (ln T varies, p is uniform) together determine both ratios.
Eq. (3.4) then gives the thermal diffusion factor Lambda(g*) = (b - g* a)/(x1 x2).

Fields per bin (``bin_fields``) come from the time-averaged sums of
``deltamix.dsmc.profiles`` (ratios of averages): n_i, x1, the mass-average flow U, the partial
temperatures T_i = m_i <(v - U)^2>/d (Eq. 1.9), T = sum n_i T_i / n, p = n T (1.8), the normal
stress P_xx, the mass flux j_1 = m_1 n_1 (u_1 - U) (1.13) and the heat flux q_x (1.15).
The bulk window (``bulk_window``) leaves out ``exclusion`` mean free paths next to each wall,
the mean free path evaluated at the wall's bin (``mean_free_paths``: Maxwellians at the local
n_i, T_i). Local Knudsen numbers (``knudsen_numbers``) are lambda |d ln T/dz|,
lambda |d ln p/dz|, lambda |d x1/dz| from central differences.

Error bars: jackknife over replicas (delete one replica of every run, refit), R - 1 degrees of
freedom; runs analysed together must have the same number of replicas (they are independent,
so the pairing of their replicas is arbitrary). All arithmetic uses correctly rounded sums
(math.fsum), explicit 2 x 2 normal equations and the deterministic logarithm of
``dsmc._detmath``: the same bits on any machine.

The analysis is split by idea; this module gathers their public names:
  column_fields       fields per bin, bulk window, mean free paths, Knudsen numbers
  jackknife           delete-one jackknife over replicas, the correctly rounded line fit
  zero_flux_fits      the fits of Eq. (3.3), Lambda (3.1), (3.4), d ln T/d x1, resolved signs
  segregation_theory  the theory's ratios a, b (mpmath)
  segregation_rows    the table rows of a segregation point
  point_names         experiment tags of campaign points
"""
from __future__ import annotations

from .column_fields import (ColumnProfiles, bin_fields, bulk_window, det_ln, knudsen_numbers,
                            mean_free_paths)
from .jackknife import jackknife, jackknife_covariance, line_fit
from .point_names import pair_runs, run_tag
from .segregation_rows import GSTARS, SONINE_FIELDS, THEORY_FIELDS, gravity_point, segregation_point
from .segregation_theory import theory_ratios, theory_ratios_at_state, theory_ratios_sonine_hss
from .zero_flux_fits import (PRESSURES, ZeroFluxFit, resolved_sign, segregation_halves,
                             temperature_composition_slope, thermal_diffusion_factor_direct,
                             thermal_diffusion_factor_from_ratios, zero_flux_fit)

__all__ = ["ColumnProfiles", "bin_fields", "mean_free_paths", "bulk_window", "knudsen_numbers",
           "zero_flux_fit", "ZeroFluxFit", "PRESSURES", "jackknife", "jackknife_covariance",
           "line_fit", "theory_ratios", "theory_ratios_at_state", "theory_ratios_sonine_hss",
           "thermal_diffusion_factor_from_ratios", "thermal_diffusion_factor_direct",
           "temperature_composition_slope", "segregation_halves", "segregation_point", "GSTARS",
           "THEORY_FIELDS", "SONINE_FIELDS", "run_tag", "pair_runs", "gravity_point", "resolved_sign", "det_ln"]
