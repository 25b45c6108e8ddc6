"""The converged Sonine transport against the simulation (deltamix.dsmc.sonine_comparison, the
workflow output table_sonine_vs_dsmc, docs/findings.md entry 30).

The row-building is checked against what other code computed independently: the mode fits
against the committed table_dsmc_transport (written by notebooks/fig_dsmc_modes.ipynb, its own
fit code), the paper's a and b against the mpmath values of table_dsmc_segregation, the
converged record against ``transport.coefficients(sonine_order="converged")``; the goal's
bookkeeping on rows whose answer is known. The statements of findings entry 30 are asserted on
the committed table (the reference measurements do not fluctuate from build to build), and a
slow test rebuilds the rows and compares them with the committed table at its rounding.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from deltamix.dsmc import sonine_comparison as sc
from deltamix.segregation import mixture_grid
from deltamix.transport import coefficients

REPO = Path(__file__).resolve().parents[1]
DATA = REPO / "figures" / "data"
MODES = DATA / "fig_dsmc_modes.csv"
SEGREGATION = DATA / "table_dsmc_segregation.csv"
STRIP = DATA / "fig_segregation_dsmc.csv"
TABLE = DATA / "table_sonine_vs_dsmc.csv"
MODE_SYSTEMS = {"fig2": {"x1": 0.5, "diameter_ratio": 0.2, "mass_ratio": 0.5},
                "mono": {"x1": 0.5, "diameter_ratio": 1.0, "mass_ratio": 1.0},
                "disparate": {"x1": 0.5, "diameter_ratio": 3.0, "mass_ratio": 10.0}}


def _mode_mixture(system, alpha):
    return mixture_grid({**MODE_SYSTEMS[system], "alpha": alpha})


def _committed_rows():
    with open(TABLE, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k, v in r.items():
            if k not in ("group", "system", "quantity", "hss"):
                r[k] = float(v)
    return rows


def _pick(rows, group=None, quantity=None, hss="sonine"):
    return [r for r in rows if (group is None or r["group"] == group)
            and (quantity is None or r["quantity"] == quantity) and r["hss"] == hss]


# ------------------------------------------------------------------------ readers and inputs
def test_mode_systems_are_the_modes_campaigns_mixtures():
    import yaml
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    camp = cfg["dsmc_campaigns"]["modes"]["mixtures"]
    for name, fixed in MODE_SYSTEMS.items():
        assert camp[name]["fixed"] == fixed
    assert cfg["figures"]["table_sonine_vs_dsmc"]["params"]["mode_systems"] == MODE_SYSTEMS


def test_readers_give_ten_segregation_points_two_strip_points_and_five_mode_series():
    seg = sc.read_segregation_measurements(SEGREGATION)
    strip = sc.read_strip_measurements(STRIP, "K")
    modes = sc.read_mode_measurements(MODES)
    assert [p["point"] for p in seg] == list("ABCDEFGHIJ")
    assert [p["point"] for p in strip] == ["K", "L"]
    assert sorted(modes) == sorted([("reference", "fig2"), ("reference", "mono"), ("reference", "disparate"),
                                    ("check halved", "fig2"), ("check amplitude0.1", "fig2")])
    assert all(m["k"].size == 5 and np.all(np.diff(m["k"]) > 0) for m in modes.values())
    with pytest.raises(ValueError, match="start at"):
        sc.read_strip_measurements(STRIP, "M")


def _table_dsmc_transport():
    with open(DATA / "table_dsmc_transport.csv", newline="") as f:
        return {(r["system"], r["coefficient"]): r for r in csv.DictReader(f)}


def test_mode_fits_reproduce_table_dsmc_transport_of_the_modes_notebook():
    # the notebook's own fit code wrote that table: DSMC value, SE and the derived-(a6) theory
    ref = _table_dsmc_transport()
    modes = sc.read_mode_measurements(MODES)
    names = {"reference": "{}", "check halved": "{} (halved)", "check amplitude0.1": "{} (amplitude0.1)"}
    n = 0
    for (series, system), meas in modes.items():
        mix = _mode_mixture(system, meas["alpha"])
        co = sc.mode_coefficients(meas, mix, {"paper": coefficients(mix)})
        for q, rec in co.items():
            r = ref[(names[series].format(system), q)]
            for key, col in (("dsmc", "dsmc"), ("se", "se"), ("paper", "derived_a6")):
                assert rec[key] == pytest.approx(sc._float(r[col]), rel=1e-9, abs=1e-12), (series, system, q, key)
            n += 1
    assert n == 31


def test_paper_ratios_reproduce_the_mpmath_theory_of_table_dsmc_segregation():
    seg = sc.read_segregation_measurements(SEGREGATION)
    with open(SEGREGATION, newline="") as f:
        ref = [r for r in csv.DictReader(f) if float(r["exclusion"]) == 2.0]
    mix = mixture_grid({k: np.array([p[k] for p in seg]) for k in
                        ("mass_ratio", "diameter_ratio", "x1", "alpha11", "alpha22", "alpha12")})
    c = coefficients(mix)
    for i, r in enumerate(ref):
        assert float(c.D_p[i] / c.D[i]) == pytest.approx(float(r["theory_a"]), rel=1e-10)
        assert float(c.D_T[i] / c.D[i]) == pytest.approx(float(r["theory_b"]), rel=1e-9)


def test_converged_record_is_transports_converged_value_and_order_one_the_coupled_galerkin():
    mix = _mode_mixture("fig2", 0.5)
    th = sc.theory_coefficients(mix, "sonine")
    ref = coefficients(mix, hss="sonine", sonine_order="converged")
    for key in ("D", "D_p", "D_T", "D_pp", "L", "lam", "eta"):
        assert float(getattr(th["converged"], key)) == pytest.approx(float(getattr(ref, key)), rel=1e-13, abs=1e-15)
        assert th.converged_error[key] >= 0
    n1 = coefficients(mix, hss="sonine", sonine_order=1)
    assert float(th["N=1"].D_T) == float(n1.D_T)
    assert float(th["paper"].D_T) == float(coefficients(mix, hss="sonine").D_T)


# ------------------------------------------------------------------------ the goal's bookkeeping
def _row(q, dsmc, se, value, group="segregation", system="P", dof=15, hss="sonine"):
    rec = {"dsmc": dsmc, "se": se, **{t: value for t in sc.THEORIES}}
    return sc._row(group, system, q, hss, rec, dof)


def test_goal_verdict_counts_tolerances_signs_and_bonferroni_significance():
    rows = [_row("b", -0.10, 0.01, -0.105, system="in: 2 SE"),          # 0.5 SE
            _row("b", -0.10, 0.001, -0.1015, system="in: 2 %"),         # 1.5 SE but 1.5 %
            _row("b", 0.05, 0.01, -0.02, system="wrong sign"),          # 7 SE, sign resolved (5 SE)
            _row("b", 0.02, 0.01, -0.03, system="unresolved"),          # 5 SE off, |b| = 2 SE
            _row("eta*", 0.38, 0.007, 0.37, group="modes", system="eta"),
            _row("eta*", 0.38, 0.007, 0.37, group="modes check", system="not counted"),
            _row("b", 0.05, 0.01, 0.0, system="other hss", hss="maxwellian")]
    v = sc.goal_verdict(rows)
    b = v["b"]
    assert b["n"] == 4 and b["within"] == 2 and b["outside"] == ["wrong sign", "unresolved"]
    assert b["sign_resolved"] == 3 and b["sign_agrees"] == 2 and b["sign_wrong"] == ["wrong sign"]
    assert b["within_10pct"] == 2
    # M = 5 comparisons: t_crit(15 dof, 0.05/5 two-sided) = 2.947 (tables); 7 SE and 5 SE are significant
    assert b["t_critical"] == pytest.approx(2.947, abs=1e-3)
    assert b["significant"] == ["wrong sign", "unresolved"]
    e = v["eta*"]
    assert e["n"] == 1 and e["within"] == 1 and e["within_1.5pct"] == 0 and e["comparisons"] == 5
    assert "not counted" not in str(v)


def test_bad_hss_or_theory_names_the_parameter_and_the_allowed_values():
    with pytest.raises(ValueError, match=r"hss must be one of \('maxwellian', 'sonine'\); got 'dsmc'"):
        sc.theory_coefficients(_mode_mixture("mono", 0.5), "dsmc")
    with pytest.raises(ValueError, match="theory must be one of"):
        sc.goal_verdict([], theory="N=9")


def test_float_reader_accepts_the_np_float64_repr_and_blank_cells():
    assert sc._float("np.float64(0.25)") == 0.25
    assert math.isnan(sc._float(" "))
    assert sc._float("-1e-3") == -1e-3


# ------------------------------------------------------------------------ findings entry 30
def test_finding_30_sign_of_b_converged_right_at_every_resolved_point_paper_wrong_at_six():
    rows = _committed_rows()
    for hss in sc.HSS_KINDS:
        b = _pick(rows, "segregation", "b", hss)
        assert len(b) == 10
        resolved = [r for r in b if abs(r["dsmc"]) > 3 * r["se"]]
        assert len(resolved) == 10
        assert all(np.sign(r["dsmc"]) == np.sign(r["converged"]) for r in resolved)
        assert sum(np.sign(r["dsmc"]) != np.sign(r["paper"]) for r in resolved) == 6
        # the sign is already right at N = 1 (the three-function Galerkin) at every point
        assert all(np.sign(r["dsmc"]) == np.sign(r["N=1"]) for r in resolved)


def test_finding_30_converged_b_closer_than_the_papers_at_nine_of_ten_points_not_at_h():
    b = _pick(_committed_rows(), "segregation", "b")
    closer = [r["system"][0] for r in b if abs(r["dsmc"] - r["converged"]) < abs(r["dsmc"] - r["paper"])]
    assert closer == list("ABCDEFGIJ")
    h = next(r for r in b if r["system"].startswith("H"))
    assert h["dev_se:converged"] < -15 and -65 < h["dev_pct:converged"] < -55
    # within 10 % only at J (alpha = 0.95); 11-27 % at the other points but H
    within = [r["system"][0] for r in b if abs(r["dev_pct:converged"]) <= 10]
    assert within == ["J"]
    assert all(10 < abs(r["dev_pct:converged"]) < 28 for r in b if r["system"][0] not in "HJ")


def test_finding_30_a_at_alpha_half_5_to_13_percent_above_the_converged_theory_within_2pct_at_alpha_ge_09():
    a = _pick(_committed_rows(), "segregation", "a")
    weak = [r for r in a if r["system"][0] in "BDJ"]            # alpha11 >= 0.9
    strong = [r for r in a if r["system"][0] in "ACEFG"]        # alpha = 0.5, sigma ratio 1.1-2, m1/m2 <= 1.5
    assert all(abs(r["dsmc"] - r["converged"]) <= max(2 * r["se"], 0.065 * abs(r["converged"])) for r in weak)
    assert all(6 < r["dev_pct:converged"] < 11 for r in strong)
    # the Sonine HSS moves a towards the simulation at each of those five points
    mx = {r["system"]: r for r in _pick(_committed_rows(), "segregation", "a", "maxwellian")}
    assert all(abs(r["dev_pct:converged"]) < abs(mx[r["system"]]["dev_pct:converged"]) for r in strong)
    # N barely matters for a: N = 1 to converged within 3 % everywhere
    assert all(abs(r["N=1"] / r["converged"] - 1) < 0.03 for r in a)


def test_finding_30_mode_coefficients_goal_met_but_eta_and_h2():
    rows = _committed_rows()
    v = sc.goal_verdict(rows)
    for q in ("diffusion d2", "sound speed c*", "sound damping Gamma*", "heat mode B", "D* (mono: 2 d2)"):
        assert v[q]["within"] == v[q]["n"], q
    eta = _pick(rows, "modes", "eta*")
    assert v["eta*"]["within_1.5pct"] == 0 and all(2.5 < r["dev_pct:converged"] < 4.5 for r in eta)
    # eta*: 2.0-2.3 % closer than the paper's, the rest at 1.4-2.0 SE each, 3.1 SE combined
    stouffer = sum(r["dev_se:converged"] for r in eta) / math.sqrt(3)
    assert 2.8 < stouffer < 3.4
    assert all(r["converged"] > r["paper"] for r in eta)
    # Gamma*: within the goal only at the Sonine HSS (at the Maxwellian HSS 2.4-3.1 SE, 3-5.5 %)
    gm = _pick(rows, "modes", "sound damping Gamma*", "maxwellian")
    assert sum(abs(r["dsmc"] - r["converged"]) <= max(2 * r["se"], 0.02 * r["converged"]) for r in gm) == 0
    # the disparate mixture's diffusion: 31 % off with the paper, within 1 % converged
    d = next(r for r in _pick(rows, "modes", "diffusion d2") if r["system"] == "disparate")
    assert abs(d["dev_pct:converged"]) < 1 and d["dev_pct:paper"] > 30
    # h2: the converged theory is negative, the simulation positive in all three systems
    h2 = _pick(rows, "modes", "heat mode h2")
    assert all(r["converged"] < 0 < r["dsmc"] for r in h2)
    assert sum(r["dev_se:converged"] for r in h2) / math.sqrt(3) > 3.5


def test_finding_30_significant_gaps_after_bonferroni_are_point_h_and_lambda_minus_2_at_g_h_i():
    v = sc.goal_verdict(_committed_rows())
    sig = {q: [s.split(":")[0] for s in r["significant"]] for q, r in v.items() if r["significant"]}
    assert sig == {"a": ["H"], "b": ["H"], "Lambda(0)": ["H"], "Lambda/(-g*) at -inf": ["H"],
                   "Lambda(-2)": ["G", "H", "I"]}
    assert next(iter(v.values()))["comparisons"] == 71


def test_finding_30_eta_gap_is_within_the_discretisation_effect():
    rows = _committed_rows()
    eta = {r["system"]: r for r in _pick(rows, quantity="eta*")}
    halved, default = eta["fig2 (halved)"], eta["fig2"]
    assert abs(halved["dev_pct:converged"]) < 1.5                    # halved cell and step: 1.2 %
    z = (default["dsmc"] - halved["dsmc"]) / math.hypot(default["se"], halved["se"])
    assert 0.5 < z < 1.5                                             # 2.4 % higher, 1.0 SE


def test_finding_30_h2_gap_is_carried_by_k_half_beyond_navier_stokes_order():
    from deltamix import stability
    from deltamix.dsmc.fits import weighted_power_fit
    modes = sc.read_mode_measurements(MODES)
    for system in MODE_SYSTEMS:
        m = modes[("reference", system)]
        mix = _mode_mixture(system, m["alpha"])
        co = coefficients(mix, hss="sonine", sonine_order=6)
        heat = stability.modes_for_mixture(mix, m["k"], coeffs=co).longitudinal[:, 0].real
        z = (m["heat"]["re"] - heat) / m["heat"]["re_se"]
        assert z[-1] > 1.8 and np.all(np.abs(z[:-1]) < 1.8), (system, z)      # k = 0.5 only
        use = m["k"] < 0.4
        c, e = weighted_power_fit(m["k"][use], m["heat"]["re"][use], m["heat"]["re_se"][use], (0, 2))
        ct, _ = weighted_power_fit(m["k"][use], heat[use], m["heat"]["re_se"][use], (0, 2))
        assert abs(c[1] - ct[1]) < 1.5 * e[1], system                          # k <= 0.3: agrees
        # the theory's own heat mode is not B + h2 k^2 up to k = 0.5: its fitted h2 misses the
        # k -> 0 coefficient by more than the DSMC error of h2
        kk = np.array([1e-3, 2e-3])
        s0 = stability.modes_for_mixture(mix, kk, coeffs=co).longitudinal[:, 0].real
        h2_exact = (s0[1] - s0[0]) / (kk[1] ** 2 - kk[0] ** 2)
        cf, ef = weighted_power_fit(m["k"], heat, m["heat"]["re_se"], (0, 2))
        assert h2_exact - cf[1] > 0.15, system


def test_finding_30_b_depends_on_p_or_pxx_by_9_to_48_pct_at_alpha_half_and_3_pct_at_weak_inelasticity():
    seg = {p["point"]: p for p in sc.read_segregation_measurements(SEGREGATION)}
    with open(SEGREGATION, newline="") as f:
        pxx = [float(r["b_Pxx"]) for r in csv.DictReader(f) if float(r["exclusion"]) == 2.0]
    spread = {pt: abs(b / seg[pt]["b"] - 1) for pt, b in zip("ABCDEFGHIJ", pxx)}
    assert all(0.08 < spread[p] < 0.5 for p in "ACEFGHI") and max(spread.values()) == spread["H"]
    assert all(spread[p] < 0.035 for p in "BDJ")


def test_finding_30_the_sonine_order_is_not_the_cause_n6_moves_no_deviation_by_a_tenth_of_an_se():
    main = [r for r in _committed_rows() if r["group"] != "modes check"]
    shift = lambda n: max(abs(r[f"dev_se:N={n}"] - r["dev_se:converged"]) for r in main)
    assert shift(6) < 0.1 and shift(4) < 0.6 and shift(1) > 5


def test_finding_30_sonine_hss_misses_the_simulated_temperature_ratio_by_at_most_0_8_pct_but_at_h_and_i():
    from deltamix.steady_state import solve_hss
    seg = sc.read_segregation_measurements(SEGREGATION)
    mix = mixture_grid({k: np.array([p[k] for p in seg]) for k in
                        ("mass_ratio", "diameter_ratio", "x1", "alpha11", "alpha22", "alpha12")})
    dsmc = np.array([p["hss_T1_over_T2"] for p in seg])
    son = np.abs(solve_hss(mix, hss="sonine").T1_over_T2 / dsmc - 1)
    mx = np.abs(solve_hss(mix).T1_over_T2 / dsmc - 1)
    h, i = 7, 8
    assert np.all(np.delete(son, [h, i]) < 0.009) and 0.017 < son[i] < son[h] < 0.023
    assert 0.06 < mx.max() < 0.062 and np.all(son < mx)


def test_finding_30_at_h_the_sonine_hss_removes_5_pct_of_the_b_gap_and_widens_the_a_gap():
    rows = [r for r in _committed_rows() if r["group"] == "segregation" and r["system"].startswith("H")]
    gap = {(r["quantity"], r["hss"]): r["dsmc"] - r["converged"] for r in rows}
    bm, bs = gap["b", "maxwellian"], gap["b", "sonine"]
    assert 0.03 < 1 - bs / bm < 0.07 and -0.095 < bm < -0.085
    assert abs(gap["a", "sonine"]) > abs(gap["a", "maxwellian"])
    # linear in the T1/T2 error (6.1 % -> 2.2 % -> 0): b still more than half off
    b0 = bs + (bs - bm) * 2.2 / 3.9
    dsmc = next(r["dsmc"] for r in rows if r["quantity"] == "b")
    assert 0.5 < abs(b0) / (dsmc - b0) < 0.6            # theory at the simulated T1/T2 ~ dsmc - b0


# ------------------------------------------------------------------------ the committed table
@pytest.mark.slow
def test_committed_table_is_what_the_library_builds():
    rows = sc.comparison_rows(sc.read_mode_measurements(MODES), sc.read_segregation_measurements(SEGREGATION),
                              sc.read_strip_measurements(STRIP, "K"), MODE_SYSTEMS)
    ref = _committed_rows()
    assert len(rows) == len(ref)
    for r, c in zip(rows, ref):
        assert (r["group"], r["system"], r["quantity"], r["hss"]) == (c["group"], c["system"], c["quantity"], c["hss"])
        for t in sc.THEORIES:
            assert r[t] == pytest.approx(c[t], rel=1e-5, abs=1e-9)
