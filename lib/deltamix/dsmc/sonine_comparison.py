"""The converged Sonine transport against the simulation (issue 17 item 4; docs/findings.md 30).

Every coefficient measured by the DSMC of issues 9 (hydrodynamic modes: eta*, the diffusive
mode's k^2 coefficient d2, c*, Gamma*, the heat mode's B and h2; D* = 2 d2 of the one-component
gas) and 11 (zero-flux segregation: a = D_p*/D*, b = D_T*/D*, Lambda at g* = 0, -2 and
lim Lambda/(-g*) for g* -> -inf; the apparent a/(1 + b kappa) of the gravity-only strip points) against the
paper's theory, the order-N Sonine Galerkin (N = 1 .. ``N_MAX``, ``transport.coefficients(mix,
sonine_order=N)``) and its converged value (``sonine.extrapolate`` on ``sonine.CONVERGED_ORDERS``,
the same extrapolation as ``sonine_order="converged"``), each at the Maxwellian HSS (Eq. n1) and
at the Sonine HSS (docs/sonine_hss.md).

The mode coefficients are fitted exactly as ``notebooks/fig_dsmc_modes.ipynb`` fits them for
``table_dsmc_transport``: weighted least squares over the simulated wave numbers, and the same
fit applied to the theory's eigenvalues at the same k with the same weights (k^4 terms bias both
alike). The measurements are read from the committed outputs of issues 9 and 11
(``figures/data/fig_dsmc_modes.csv``, ``table_dsmc_segregation.csv``, ``fig_segregation_dsmc.csv``).

``comparison_rows`` builds the table's rows; ``goal_verdict`` evaluates the issue's goal with
the number of comparisons in mind (``statistics``-style Bonferroni control over the family).
"""
from __future__ import annotations

import csv
import dataclasses
import re

import numpy as np

from .. import sonine, stability
from ..segregation import mixture_grid
from ..steady_state import HSS_KINDS, check_hss, solve_hss
from ..transport import coefficients
from .fits import weighted_power_fit

__all__ = ["N_MAX", "HSS_KINDS", "THEORIES", "MODE_QUANTITIES", "SEGREGATION_QUANTITIES",
           "read_mode_measurements", "read_segregation_measurements", "read_strip_measurements",
           "theory_coefficients", "mode_coefficients", "comparison_rows", "goal_verdict",
           "GOAL_TOLERANCE_SE", "GOAL_TOLERANCE_REL", "GOAL_B_REL", "GOAL_ETA_REL"]

#: the highest Sonine order shown (the converged value uses orders 5-8 anyway)
N_MAX = 8
#: theory columns: the paper's (a1)-(a6), (a5), then N = 1 .. N_MAX and the converged value
THEORIES = ("paper",) + tuple(f"N={n}" for n in range(1, N_MAX + 1)) + ("converged",)
MODE_QUANTITIES = ("eta*", "diffusion d2", "sound speed c*", "sound damping Gamma*", "heat mode B",
                   "heat mode h2", "D* (mono: 2 d2)")
SEGREGATION_QUANTITIES = ("a", "b", "Lambda(0)", "Lambda(-2)", "Lambda/(-g*) at -inf", "a_app")
#: the issue's goal: |DSMC - theory| <= max(2 SE, 2 % of the theory) for every coefficient;
#: b within 10 % with the right sign; eta* within 1.5 %
GOAL_TOLERANCE_SE = 2.0
GOAL_TOLERANCE_REL = 0.02
GOAL_B_REL = 0.10
GOAL_ETA_REL = 0.015

_NUM = re.compile(r"^np\.float64\((.*)\)$")


def _float(s):
    """A float from a CSV cell ('' -> nan; the ``np.float64(x)`` repr of older tables -> x)."""
    s = s.strip()
    if s == "":
        return float("nan")
    m = _NUM.match(s)
    return float(m.group(1) if m else s)


def read_mode_measurements(path, series=("reference", "check halved", "check amplitude0.1"),
                           systems=("fig2", "mono", "disparate")):
    """{(series, system): {"alpha", "k", "dof", mode: {"re", "re_se", "im", "im_se"}}} from
    ``figures/data/fig_dsmc_modes.csv`` (modes "heat", "diffusion", "sound", "transverse"; one
    entry per simulated wave number, in increasing k). The findings-10 mixture and the CI runs
    are left out: they measure no coefficient."""
    out = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            key = (r["series"], r["system"])
            if r["series"] not in series or r["system"] not in systems:
                continue
            rec = out.setdefault(key, {"alpha": _float(r["alpha"]), "dof": int(_float(r["dof"])), "rows": []})
            rec["rows"].append((_float(r["k"]), r["mode"], _float(r["re"]), _float(r["re_se"]),
                                _float(r["im"]), _float(r["im_se"])))
    for rec in out.values():
        ks = sorted({row[0] for row in rec["rows"]})
        rec["k"] = np.array(ks)
        for mode in ("heat", "diffusion", "sound", "transverse"):
            rows = sorted((row for row in rec["rows"] if row[1] == mode), key=lambda row: row[0])
            if [row[0] for row in rows] != ks:
                raise ValueError(f"mode {mode!r} lacks some wave numbers in {path}")
            rec[mode] = {n: np.array([row[i] for row in rows]) for n, i in
                         (("re", 2), ("re_se", 3), ("im", 4), ("im_se", 5))}
        del rec["rows"]
    return out


_MIX_KEYS = ("mass_ratio", "diameter_ratio", "x1", "alpha11", "alpha22", "alpha12")


def read_segregation_measurements(path, exclusion=2.0):
    """[{point, mixture parameters, a, a_se, b, b_se, lambda_g0(_se), lambda_gm2(_se),
    lambda_over_g_inf(_se), dof, hss_T1_over_T2, hss_delta_star}] of
    ``figures/data/table_dsmc_segregation.csv`` at the table's main exclusion, in the table's
    order; ``point`` is the letter A, B, ... the table and the figure use."""
    out = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if _float(r["exclusion"]) != exclusion:
                continue
            rec = {k: _float(r[k]) for k in _MIX_KEYS + (
                "a", "a_se", "b", "b_se", "lambda_g0", "lambda_g0_se", "lambda_gm2", "lambda_gm2_se",
                "lambda_over_g_inf", "lambda_over_g_inf_se", "hss_T1_over_T2", "hss_delta_star",
                "alpha")}
            rec["dof"] = int(_float(r["dof"]))
            rec["name"] = f"{r['mixture']} ({rec['alpha']:g})"
            rec["point"] = chr(ord("A") + len(out))
            out.append(rec)
    return out


def read_strip_measurements(path, first_letter):
    """[{point, mixture parameters, a_app, a_app_se, dof}] of the gravity-only points of
    ``figures/data/fig_segregation_dsmc.csv`` (series reference_gravity_only), lettered from
    ``first_letter`` on (K, L after the ten points of the main table)."""
    out, seen = [], set()
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["series"] != "reference_gravity_only" or r["point"] in seen:
                continue
            seen.add(r["point"])
            rec = {k: _float(r[k]) for k in _MIX_KEYS + ("a_apparent", "a_apparent_se", "alpha")}
            rec.update(dof=int(_float(r["dof"])), name=f"{r['mixture']} ({rec['alpha']:g})",
                       point=r["point"])
            out.append(rec)
    if out and out[0]["point"] != first_letter:
        raise ValueError(f"the gravity-only points start at {out[0]['point']!r}, not {first_letter!r}")
    return out


def _mixtures(params, dim):
    return mixture_grid({k: np.array([p[k] for p in params], float) for k in _MIX_KEYS}, dim=dim)


def _pick(c, i):
    """Entry i of a batched ``transport.Coefficients``."""
    return dataclasses.replace(c, **{f.name: np.asarray(getattr(c, f.name))[i] for f in dataclasses.fields(c)
                                     if f.name not in ("heat_flux", "sonine_order")})


def theory_coefficients(mix, hss, sonine_path="quadrature"):
    """{theory: transport.Coefficients} for the batch of mixtures ``mix`` at the HSS ``hss``
    ("maxwellian" or "sonine"): "paper" (the paper's expressions, Eqs. a1-a6, a5), "N=1" ..
    "N=N_MAX" (the order-N Galerkin, quadrature path) and "converged" (``sonine.extrapolate``
    on the orders ``sonine.CONVERGED_ORDERS``, exactly what ``sonine_order="converged"`` computes,
    from the same orders, so each order is solved once). The converged record's
    ``sonine_order`` is "converged"; its extrapolation errors are in ``.converged_error``
    (attribute of the returned dict, keyed like ``sonine.SONINE_KEYS``). sonine_path:
    "quadrature" or "fast" (``transport.coefficients``)."""
    check_hss(hss)
    out = {"paper": coefficients(mix, hss=hss)}
    for n in range(1, N_MAX + 1):
        out[f"N={n}"] = coefficients(mix, hss=hss, sonine_order=n, sonine_path=sonine_path)
    seq = [out[f"N={n}"] for n in sonine.CONVERGED_ORDERS]
    vals, errs = sonine.extrapolate_sequence(seq)
    out["converged"] = dataclasses.replace(seq[-1], sonine_order="converged", **vals)
    out = _Theories(out)
    out.converged_error = errs
    return out


class _Theories(dict):
    converged_error: dict


def _fit(k, y, se, powers, idx):
    c, e = weighted_power_fit(k, y, se, powers)
    return c[idx], e[idx]


#: (quantity, mode, part, powers, index of the coefficient, sign) of the fits of
#: notebooks/fig_dsmc_modes.ipynb; eta* is converted from the transverse coefficient afterwards
_MODE_FITS = (("eta*", "transverse", "re", (2, 4), 0, -1.0),
              ("diffusion d2", "diffusion", "re", (2, 4), 0, -1.0),
              ("sound speed c*", "sound", "abs_im", (1, 3), 0, 1.0),
              ("sound damping Gamma*", "sound", "re", (2, 4), 0, -1.0),
              ("heat mode B", "heat", "re", (0, 2), 0, 1.0),
              ("heat mode h2", "heat", "re", (0, 2), 1, 1.0))


def mode_coefficients(meas, mix, theories):
    """{quantity: {"dsmc", "se", theory: value}} of one mode system: the coefficients of
    ``table_dsmc_transport`` (eta* from s_perp = -a k^2 - b k^4 through Eq. 2.3.2; the diffusive d2, c*,
    Gamma*, B, h2; D* = 2 d2 when both species are equal) fitted to the measured modes ``meas``
    (an entry of ``read_mode_measurements``) and, with the same weights, to the eigenvalues of
    every theory in ``theories`` ({name: Coefficients of this one mixture}) at the same k."""
    k = meas["k"]
    modes = {name: stability.modes_for_mixture(mix, k, coeffs=co) for name, co in theories.items()}
    mu, x1 = float(mix.mu), float(mix.x1)
    out = {}
    for q, mode, part, powers, idx, sign in _MODE_FITS:
        m = meas[mode]
        y = np.abs(m["im"]) if part == "abs_im" else m["re"]
        se = m["im_se"] if part == "abs_im" else m["re_se"]
        conv = (lambda a: stability.viscosity_from_transverse_coefficient(mu, x1, -a)) if q == "eta*" else \
               (lambda a: sign * a)
        c, e = _fit(k, y, se, powers, idx)
        rec = {"dsmc": conv(c), "se": abs(conv(e) - conv(0.0))}
        for name, md in modes.items():
            if mode == "transverse":
                th = np.asarray(md.transverse, float)
            else:
                n = {"heat": 0, "diffusion": 1, "sound": 2}[mode]
                lon = md.longitudinal[:, n]
                th = np.abs(lon.imag) if part == "abs_im" else lon.real
            rec[name] = conv(_fit(k, th, se, powers, idx)[0])
        out[q] = rec
    if _equal_species(mix):
        out["D* (mono: 2 d2)"] = {key: 2 * v for key, v in out["diffusion d2"].items()}
    return out


def _equal_species(mix):
    return float(mix.mass_ratio) == 1.0 and float(mix.diameter_ratio) == 1.0 and \
        float(mix.alpha11) == float(mix.alpha22) == float(mix.alpha12)


def _kappa(mix, hss, h=1e-6):
    """kappa = d ln T/d x1 along the HSS at fixed Delta (T* = 1/Delta*^2): a central difference
    of the HSS of the kind ``hss`` (float path; step h in x1)."""
    up = solve_hss(mix.replace(x1=mix.x1 + h), hss=hss).delta_star
    dn = solve_hss(mix.replace(x1=mix.x1 - h), hss=hss).delta_star
    return -2 * (np.log(up) - np.log(dn)) / (2 * h)


def _deviations(rec, name):
    v, d, se = rec[name], rec["dsmc"], rec["se"]
    return (d - v) / se, 100 * (d / v - 1) if v != 0 else float("nan")


def comparison_rows(mode_meas, segregation_meas, strip_meas, mode_mixtures, dim=2, sonine_path="quadrature"):
    """The rows of ``table_sonine_vs_dsmc``: one per (group, system or point, quantity, HSS),
    each with the DSMC value ``dsmc`` and its standard error ``se`` (jackknife over independent
    replicas, ``dof`` degrees of freedom), the value of every theory of ``THEORIES`` (key = the
    theory's name), their deviations ``dev_se:<theory>`` = (DSMC - theory)/SE and
    ``dev_pct:<theory>`` = 100 (DSMC/theory - 1).

    mode_meas: ``read_mode_measurements``; segregation_meas: ``read_segregation_measurements``;
    strip_meas: ``read_strip_measurements``; mode_mixtures: {system: {mass_ratio,
    diameter_ratio, x1}} (the modes campaign's mixtures; alpha from the measurement).
    Segregation: a = D_p*/D*, b = D_T*/D*, Lambda(g*) = (b - g* a)/(x1 x2) (Eq. 3.4), and at the
    gravity-only points a_app = a/(1 + b kappa) with kappa = d ln T/d x1 of the same HSS.
    sonine_path: "quadrature" (default) or "fast" (``transport.coefficients``)."""
    rows = []
    # ------------------------------------------------------------------ hydrodynamic modes
    order = ("fig2", "mono", "disparate")
    keys = sorted(mode_meas, key=lambda s: (s[0] != "reference", s[0], order.index(s[1])))
    mparams = {}                       # one theory per mixture (the checks repeat the Fig. 2 point)
    for ser, sys_ in keys:
        a = mode_meas[(ser, sys_)]["alpha"]
        mparams.setdefault((sys_, a), {**mode_mixtures[sys_], "alpha11": a, "alpha22": a, "alpha12": a})
    index = {key: i for i, key in enumerate(mparams)}
    mix = _mixtures(list(mparams.values()), dim)
    for hss in HSS_KINDS:
        th = theory_coefficients(mix, hss, sonine_path)
        for ser, sys_ in keys:
            i = index[(sys_, mode_meas[(ser, sys_)]["alpha"])]
            co = mode_coefficients(mode_meas[(ser, sys_)], mix.at(i), {n: _pick(c, i) for n, c in th.items()})
            label = sys_ if ser == "reference" else f"{sys_} ({ser.split()[-1]})"
            group = "modes" if ser == "reference" else "modes check"
            for q in MODE_QUANTITIES:
                if q in co:
                    rows.append(_row(group, label, q, hss, co[q], mode_meas[(ser, sys_)]["dof"]))
    # ------------------------------------------------------------------ segregation
    for hss in HSS_KINDS:
        allp = segregation_meas + strip_meas
        mix = _mixtures(allp, dim)
        th = theory_coefficients(mix, hss, sonine_path)
        ns = len(segregation_meas)
        x1x2 = np.asarray(mix.x1) * (1 - np.asarray(mix.x1))
        ratio = {n: (np.asarray(c.D_p, float) / np.asarray(c.D, float),
                     np.asarray(c.D_T, float) / np.asarray(c.D, float)) for n, c in th.items()}
        kappa = _kappa(mix, hss) if strip_meas else None
        for i, p in enumerate(allp):
            label = f"{p['point']}: {p['name']}"
            if i < ns:
                quantities = {"a": ("a", lambda a, b: a), "b": ("b", lambda a, b: b),
                              "Lambda(0)": ("lambda_g0", lambda a, b: b / x1x2[i]),
                              "Lambda(-2)": ("lambda_gm2", lambda a, b: (b + 2 * a) / x1x2[i]),
                              "Lambda/(-g*) at -inf": ("lambda_over_g_inf", lambda a, b: a / x1x2[i])}
            else:
                quantities = {"a_app": ("a_apparent", lambda a, b: a / (1 + b * kappa[i]))}
            for q, (col, f) in quantities.items():
                rec = {"dsmc": p[col], "se": p[col + "_se"]}
                for n in THEORIES:
                    rec[n] = float(f(ratio[n][0][i], ratio[n][1][i]))
                rows.append(_row("segregation" if i < ns else "segregation strip", label, q, hss, rec, p["dof"]))
    return rows


def _row(group, label, q, hss, rec, dof):
    row = {"group": group, "system": label, "quantity": q, "hss": hss, "dsmc": float(rec["dsmc"]),
           "se": float(rec["se"]), "dof": int(dof)}
    for n in THEORIES:
        row[n] = float(rec[n])
    for n in THEORIES:
        row[f"dev_se:{n}"], row[f"dev_pct:{n}"] = _deviations(row, n)
    return row


def _t_critical(dof, two_sided_p):
    """The Student-t quantile t with P(|T_dof| > t) = two_sided_p."""
    from scipy.stats import t as student_t
    return float(student_t.isf(two_sided_p / 2, dof))


def goal_verdict(rows, hss="sonine", theory="converged", fwer=0.05):
    """The issue's goal for ``theory`` at the HSS ``hss``, per quantity of the main rows (groups
    "modes", "segregation", "segregation strip"; the discretisation checks are not part of it):

    - ``within``: the points with |DSMC - theory| <= max(2 SE, 2 % of |theory|) (the goal as
      stated), and ``n``;
    - ``significant``: the points whose deviation is significant after Bonferroni control over
      all M comparisons of the goal at family-wise false-alarm probability ``fwer`` (two-sided
      Student t with the row's dof) *and* larger than 2 % of the theory: a real gap, not a
      fluctuation (with M ~ 70 comparisons about 4 exceed 2 SE by chance alone);
    - for b: ``sign_resolved`` (|b_DSMC| > 3 SE), ``sign_agrees`` among them, ``within_10pct``;
      for eta*: ``within_1.5pct``.
    Returns {quantity: {...}} with the lists of failing points."""
    check_hss(hss)
    if theory not in THEORIES:
        raise ValueError(f"theory must be one of {THEORIES}; got {theory!r}")
    main = [r for r in rows if r["hss"] == hss and r["group"] in ("modes", "segregation", "segregation strip")]
    M = len(main)
    out = {}
    for r in main:
        q = out.setdefault(r["quantity"], {"n": 0, "within": 0, "outside": [], "significant": [],
                                           "max_abs_dev_se": 0.0, "max_abs_dev_pct": 0.0})
        d, v, se = r["dsmc"], r[theory], r["se"]
        q["n"] += 1
        ok = abs(d - v) <= max(GOAL_TOLERANCE_SE * se, GOAL_TOLERANCE_REL * abs(v))
        q["within"] += ok
        if not ok:
            q["outside"].append(r["system"])
        tc = _t_critical(r["dof"], fwer / M)
        if abs(d - v) > tc * se and abs(d - v) > GOAL_TOLERANCE_REL * abs(v):
            q["significant"].append(r["system"])
        q["t_critical"] = tc
        q["max_abs_dev_se"] = max(q["max_abs_dev_se"], abs(r[f"dev_se:{theory}"]))
        q["max_abs_dev_pct"] = max(q["max_abs_dev_pct"], abs(r[f"dev_pct:{theory}"]))
        if r["quantity"] == "b":
            resolved = abs(d) > 3 * se
            q.setdefault("sign_resolved", 0)
            q.setdefault("sign_agrees", 0)
            q.setdefault("sign_wrong", [])
            q.setdefault("within_10pct", 0)
            q["sign_resolved"] += resolved
            if resolved:
                if np.sign(d) == np.sign(v):
                    q["sign_agrees"] += 1
                else:
                    q["sign_wrong"].append(r["system"])
            q["within_10pct"] += abs(d / v - 1) <= GOAL_B_REL
        if r["quantity"] == "eta*":
            q.setdefault("within_1.5pct", 0)
            q["within_1.5pct"] += abs(d / v - 1) <= GOAL_ETA_REL
    for q in out.values():
        q["comparisons"] = M
    return out
