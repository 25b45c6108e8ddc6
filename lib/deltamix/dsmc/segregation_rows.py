"""The table rows of the segregation points (docs/dsmc_segregation.md; part of
``deltamix.dsmc.zero_flux``): every number of one point from its G and T columns
(``segregation_point``) or from a G column alone (``gravity_point``), with the theory.
"""
from __future__ import annotations

import math

from .segregation_theory import theory_ratios, theory_ratios_at_state, theory_ratios_sonine_hss
from .zero_flux_fits import (temperature_composition_slope, thermal_diffusion_factor_direct,
                             thermal_diffusion_factor_from_ratios, zero_flux_fit)

__all__ = ["GSTARS", "THEORY_FIELDS", "SONINE_FIELDS", "segregation_point", "gravity_point"]

GSTARS = (0.0, -2.0, -math.inf)   # Fig. figg0 (g* = 0), Fig. 4 (g* = -2), Fig. 3 (|g*| -> inf)
# the theory of ``theory_ratios`` that every point carries, as columns theory_<name>
THEORY_FIELDS = ("a", "b", "a_coupled", "b_coupled", "kappa", "T1_over_T2", "delta_star")
# the theory at the Sonine HSS (``theory_ratios_sonine_hss``), as columns theory_sonine_hss_<name>
SONINE_FIELDS = ("a", "b", "T1_over_T2", "delta_star", "a2_1", "a2_2")


def _sonine_columns(sonine):
    return {f"theory_sonine_hss_{k}": sonine[k] for k in SONINE_FIELDS}


def segregation_point(gravity, heat, mix, hss=None, exclusion=2.0, theory=None, sonine=None):
    """Every number of one segregation point (docs/dsmc_segregation.md): ``gravity`` and
    ``heat`` are the G and T runs (``ColumnProfiles``) of the mixture ``mix``, ``hss`` an
    optional homogeneous DSMC result of the same mixture. Returns a flat dict: the joint
    zero-flux fit (a, b, their SEs and covariance, dof, the window's x1, Knudsen numbers),
    Lambda at g* = 0, -2 and the limit Lambda/|g*| for g* -> -inf with SEs, the apparent
    ratio of the G run alone (b = 0, the sign of D_p* whatever b), Lambda by its definition
    (3.1) in the T run, d ln T/d x1 of the G run, the theory (Eqs. a1-a3 and the three-function
    Galerkin, at the window's composition), the same ratios at the Sonine HSS
    (``theory_sonine_hss_*``: Eqs. a1-a3 at its T1/T2 and Delta*, ``theory_ratios_sonine_hss``) and,
    with ``hss``, the theory at the simulated HSS.
    The fit is repeated with the normal stress P_xx in place of p (``a_Pxx``, ``b_Pxx``): the
    difference is of Burnett order (a measure of the distance from Navier-Stokes). ``theory``:
    ``theory_ratios(mix)`` if already computed, ``sonine`` likewise ``theory_ratios_sonine_hss(mix)``."""
    fit = zero_flux_fit([gravity, heat], exclusion=exclusion)
    fit_xx = zero_flux_fit([gravity, heat], exclusion=exclusion, pressure="Pxx")
    lam31 = thermal_diffusion_factor_direct(heat, exclusion)
    th = theory if theory is not None else theory_ratios(mix)
    son = sonine if sonine is not None else theory_ratios_sonine_hss(mix)
    alone = gravity_point(gravity, mix, exclusion=exclusion, theory=th, sonine=son)   # the G column alone
    row = {"a": fit.a, "a_se": fit.a_se, "b": fit.b, "b_se": fit.b_se, "cov_ab": fit.cov_ab,
           "dof": fit.dof, "x1_window": fit.x1, "bins_G": fit.n_bins[0], "bins_T": fit.n_bins[1],
           "Kn_T_max": fit.kn_max["Kn_T"], "Kn_p_max": fit.kn_max["Kn_p"],
           "Kn_x_max": fit.kn_max["Kn_x"], "a_apparent": alone["a_apparent"],
           "a_apparent_se": alone["a_apparent_se"],
           "lambda_definition_T": lam31[0], "lambda_definition_T_se": lam31[1],
           "kappa": alone["kappa"], "kappa_se": alone["kappa_se"], "exclusion": exclusion,
           "a_Pxx": fit_xx.a, "a_Pxx_se": fit_xx.a_se, "b_Pxx": fit_xx.b, "b_Pxx_se": fit_xx.b_se}
    names = {0.0: "lambda_g0", -2.0: "lambda_gm2", -math.inf: "lambda_over_g_inf"}
    for g in GSTARS:
        row[names[g]] = fit.lambda_(g)
        row[names[g] + "_se"] = fit.lambda_se(g)
    row.update({f"theory_{k}": th[k] for k in THEORY_FIELDS})
    row.update(_sonine_columns(son))
    for tag, (ta, tb) in (("theory", (th["a"], th["b"])), ("coupled", (th["a_coupled"], th["b_coupled"])),
                          ("sonine_hss", (son["a"], son["b"]))):
        for g in GSTARS:
            row[f"{tag}_{names[g]}"] = thermal_diffusion_factor_from_ratios(ta, tb, fit.x1, g)
    if hss is not None:
        g1 = hss.means["gamma1"]
        at = theory_ratios_at_state(mix, g1, hss.means["delta_star"])
        row.update(hss_T1_over_T2=hss.means["T1_over_T2"], hss_T1_over_T2_se=hss.stderrs["T1_over_T2"],
                   hss_delta_star=hss.means["delta_star"], theory_at_dsmc_hss_a=at["a"],
                   theory_at_dsmc_hss_b=at["b"])
    return row


def gravity_point(gravity, mix, exclusion=2.0, theory=None, sonine=None):
    """The numbers of a point simulated with a G column only (no T column): the apparent ratio
    a_app of the zero-flux fit with b = 0, which has the sign of D_p* whenever |b kappa| < 1
    (in the column (1 + b kappa) dx1 = -a d ln p, docs/dsmc_segregation.md Sec. 1), and so the
    sign of lim Lambda/|g*| = a/(x1 x2) for g* -> -inf (Fig. 3); the measured
    kappa = d ln T/d x1; the theory of ``theory_ratios``. Returns a flat dict with the keys of
    ``segregation_point`` that a G column determines (``lambda_over_g_inf`` is a_app/(x1 x2))
    and ``b_kappa_coupled``, the three-function Galerkin's b times the measured kappa (the size
    of the neglected factor); the theory at the Sonine HSS as in ``segregation_point`` (``sonine``:
    ``theory_ratios_sonine_hss(mix)`` if already computed)."""
    app = zero_flux_fit([gravity], exclusion=exclusion, fixed={"b": 0.0})
    kap = temperature_composition_slope(gravity, exclusion)
    th = theory if theory is not None else theory_ratios(mix)
    w = app.x1 * (1.0 - app.x1)
    row = {"a_apparent": app.a, "a_apparent_se": app.a_se, "dof": app.dof, "x1_window": app.x1,
           "bins_G": app.n_bins[0], "Kn_p_max": app.kn_max["Kn_p"], "kappa": kap[0],
           "kappa_se": kap[1], "exclusion": exclusion, "lambda_over_g_inf": app.a / w,
           "lambda_over_g_inf_se": app.a_se / w, "b_kappa_coupled": th["b_coupled"] * kap[0]}
    row.update({f"theory_{k}": th[k] for k in THEORY_FIELDS})
    if sonine is None and mix is None:
        raise ValueError("gravity_point: without the mixture (mix=None) pass the Sonine-HSS "
                         "ratios as sonine= (the keys of theory_ratios_sonine_hss)")
    son = sonine if sonine is not None else theory_ratios_sonine_hss(mix)
    row.update(_sonine_columns(son))
    row["theory_lambda_over_g_inf"] = th["a"] / w
    row["sonine_hss_lambda_over_g_inf"] = son["a"] / w
    row["coupled_lambda_over_g_inf"] = th["a_coupled"] / w
    return row
