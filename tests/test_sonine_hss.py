"""Sonine-corrected HSS (docs/sonine_hss.md): collisional moments with the a2 terms and the
four-equation steady state.

Independent references: the weak form integrated by Gauss-Hermite rules in every velocity
component at 30 digits and by Monte Carlo (docs/derivations/sonine_hss_checks.py, on
deltamix.hp.collision_quadrature); Eq. (1.29.2) (the a2 = 0 energy moment); the mp path
(mpmath.findroot at 40 digits); exact symmetries (relabelling, mechanically equivalent species,
elastic limit); the committed DSMC reference points (docs/derivations/sonine_hss_dsmc.py).
"""
from __future__ import annotations

import mpmath
import numpy as np
import pytest

from deltamix import Mixture, relabel
from deltamix.cooling import partial_cooling_rates
from deltamix.steady_state import HSSNotFound, SteadyState, solve_hss
from deltamix.steady_state import sonine
from derivations import load_derivation

checks = load_derivation("sonine_hss_checks")
FIG = [Mixture(4.0, 2.0, 0.5, 0.5, 0.5, 0.5), Mixture(0.5, 0.2, 0.5, 0.7, 0.7, 0.7),
       Mixture(1.0, 1.0, 0.2, 0.5, 0.9, 0.7), Mixture(4.0, 2.0, 0.5, 0.6, 0.6, 0.6, dim=3)]


@pytest.mark.parametrize("key", ["E_0", "Q_0", "E_i", "Q_i", "E_j", "Q_j", "E_ij", "Q_ij"])
def test_pair_integrals_agree_with_weak_form_quadrature_to_25_digits_in_d2(key):
    """Unequal masses and temperatures, Delta* > 0, alpha < 1, d = 2: every generated pair integral
    against the Gauss-Hermite quadrature of the weak form in all velocity components."""
    if key not in sonine.TABLES:
        pytest.skip(f"{key} not generated")
    (case, k, a, b, dig), = checks.check_pairs(dps=30, keys=[key], cases=checks.CASES[:1])
    assert dig >= 25, f"{key}: {dig:.1f} digits ({mpmath.nstr(a, 20)} vs {mpmath.nstr(b, 20)})"


@pytest.mark.parametrize("key", ["E_i", pytest.param("Q_i", marks=pytest.mark.slow),
                                 pytest.param("Q_j", marks=pytest.mark.slow)])
def test_pair_integrals_agree_with_weak_form_quadrature_in_d3(key):
    (case, k, a, b, dig), = checks.check_pairs(dps=30, keys=[key], cases=checks.CASES[1:])
    assert dig >= 25, f"{key}: {dig:.1f} digits"


@pytest.mark.parametrize("key", ["Q_i", "Q_j"])
def test_pair_integrals_agree_with_a_plain_monte_carlo_of_the_weak_form(key):
    args = (1.6, 0.4, 0.6, 0.4, 0.7, 0.45)
    mc, se = checks.pair_monte_carlo(key, *args, 2, n=300_000, seed=3)
    exact = float(checks.pair_closed_form(key, *args, 2))
    assert abs(mc - exact) < 4.5 * se, (mc, se, exact)


def test_zero_sonine_coefficients_give_the_maxwellian_cooling_rates_of_eq_1_29_2():
    mix = Mixture(np.array([4.0, 0.5, 1.0]), np.array([2.0, 0.2, 1.3]), np.array([0.5, 0.3, 0.8]),
                  np.array([0.5, 0.7, 0.9]), np.array([0.6, 0.8, 0.3]), np.array([0.55, 0.75, 0.6]), dim=3)
    g1, g2, D = np.array([1.2, 0.8, 1.05]), np.array([0.8, 1.3, 0.9]), np.array([0.4, 0.2, 0.7])
    ref = partial_cooling_rates(mix, g1, g2, D)
    got = sonine.partial_cooling_rates_sonine(mix, g1, g2, D, 0.0, 0.0)
    for r, z in zip(ref, got):
        np.testing.assert_allclose(z, r, rtol=1e-13, atol=1e-14)


def test_elastic_maxwellian_at_equal_temperatures_conserves_the_fourth_moment_balance():
    """alpha = 1, Delta* = 0, a2 = 0, T1 = T2: equilibrium, so mu4_i* = 0 for each species
    (detailed balance), for unequal masses and sizes."""
    mix = Mixture(3.0, 0.6, 0.35, 1.0, 1.0, 1.0, dim=2)
    m4 = sonine.fourth_moment_rates(mix, 1.0, 1.0, 0.0, 0.0, 0.0)
    assert max(abs(v) for v in m4) < 1e-14


def test_sonine_hss_float_agrees_with_mp_path_to_12_digits():
    for mix in FIG:
        f = solve_hss(mix, hss="sonine")
        m = solve_hss(mix, hss="sonine", precision="mp", dps=40)
        for a, b in ((f.T1_over_T2, m.T1_over_T2), (f.delta_star, m.delta_star), (f.a2_1, m.a2_1), (f.a2_2, m.a2_2)):
            assert abs(a - float(b)) <= 1e-12 * max(abs(float(b)), 1e-3), (mix.as_dict(), a, b)


def test_sonine_hss_is_invariant_under_relabelling_of_the_species():
    mix = FIG[0]
    s, r = solve_hss(mix, hss="sonine"), solve_hss(relabel(mix), hss="sonine")
    assert abs(s.delta_star - r.delta_star) < 1e-13
    assert abs(s.T1_over_T2 * r.T1_over_T2 - 1) < 1e-13
    assert abs(s.a2_1 - r.a2_2) < 1e-13 and abs(s.a2_2 - r.a2_1) < 1e-13


def test_sonine_hss_reduces_to_one_component_for_mechanically_equivalent_species():
    """Equal masses, sizes and alphas: T1 = T2 and a2_1 = a2_2, independent of x1 (the one-component
    Delta-model a2 and Delta*)."""
    ref = solve_hss(Mixture(1.0, 1.0, 0.5, 0.6, 0.6, 0.6), hss="sonine")
    for x1 in (0.1, 0.37, 0.9):
        s = solve_hss(Mixture(1.0, 1.0, x1, 0.6, 0.6, 0.6), hss="sonine")
        assert abs(s.T1_over_T2 - 1) < 1e-13
        assert abs(s.a2_1 - s.a2_2) < 1e-13 and abs(s.a2_1 - ref.a2_1) < 1e-13
        assert abs(s.delta_star - ref.delta_star) < 1e-13
    assert ref.a2_1 < 0


def test_sonine_hss_tends_to_the_elastic_equilibrium():
    alphas = np.array([0.9, 0.99, 0.999, 1.0])
    s = solve_hss(Mixture(4.0, 2.0, 0.5, alphas, alphas, alphas), hss="sonine")
    assert s.delta_star[-1] == 0 and s.a2_1[-1] == 0 and s.a2_2[-1] == 0
    assert np.all(np.diff(np.abs(s.a2_1)) < 0) and np.all(np.diff(np.abs(s.delta_star)) < 0)
    assert abs(s.a2_1[-2]) < 1e-3 and abs(s.T1_over_T2[-2] - 1) < 1e-2


def test_sonine_hss_vectorised_equals_pointwise():
    al = np.array([0.3, 0.5, 0.8])
    mix = Mixture(np.array([4.0, 0.5, 1.0]), np.array([2.0, 0.2, 1.0]), np.array([0.5, 0.5, 0.2]), al, al, al)
    v = solve_hss(mix, hss="sonine")
    for k in range(3):
        p = solve_hss(mix.at(k), hss="sonine")
        assert abs(p.a2_1 - v.a2_1[k]) < 1e-14 and abs(p.delta_star - v.delta_star[k]) < 1e-14


def test_maxwellian_default_has_zero_sonine_coefficients_and_unchanged_fields():
    s = solve_hss(FIG[0])
    assert isinstance(s, SteadyState) and s.hss == "maxwellian" and s.a2_1 == 0 and s.a2_2 == 0
    assert s == solve_hss(FIG[0], hss="maxwellian")


def test_bad_hss_and_truncation_names_are_rejected_naming_the_parameter():
    with pytest.raises(ValueError, match="hss must be one of"):
        solve_hss(FIG[0], hss="gaussian")
    with pytest.raises(ValueError, match="truncation must be one of"):
        solve_hss(FIG[0], hss="sonine", truncation="cubic")


def test_sonine_hss_non_convergence_raises_naming_the_mixture():
    with pytest.raises(HSSNotFound, match="Sonine"):
        sonine.solve_hss_sonine(FIG[0], maxiter=1)


def test_sonine_hss_against_every_committed_dsmc_point():
    """docs/findings.md entry 28: at every committed homogeneous DSMC point (d = 2, 3) the linear
    Sonine HSS is closer to the simulation than the Maxwellian HSS for T1/T2 (where the Maxwellian
    misses by more than 0.3 %) and Delta*; at alpha >= 0.5, |Delta* error| <= 0.5 % and
    |T1/T2 error| <= 1.8 % (goal 1 %: missed at mixtures a and b in d = 2); both a2's have the sign
    of the DSMC and are within 23 % of it."""
    dsmc = load_derivation("sonine_hss_dsmc")
    rows = dsmc.table(truncations=("linear",))
    assert len(rows) == 42
    for r in rows:
        for q in ("T1_over_T2", "delta_star"):
            if abs(r[f"{q}_maxwellian_rel"]) > 3e-3:
                assert abs(r[f"{q}_sonine_linear_rel"]) < 0.5 * abs(r[f"{q}_maxwellian_rel"]), (r["point"], q)
        for q in ("a2_1", "a2_2"):
            assert np.sign(r[f"{q}_sonine_linear"]) == np.sign(r[q]), (r["point"], q)
            assert abs(r[f"{q}_sonine_linear_rel"]) < 0.23, (r["point"], q)
    assert abs(dsmc.worst(rows, "sonine_linear", "delta_star")[0]) <= 0.005
    assert abs(dsmc.worst(rows, "sonine_linear", "T1_over_T2")[0]) <= 0.018


def test_generated_tables_are_the_derivation_scripts_output():
    """lib/deltamix/steady_state/_sonine_tables.py is what docs/derivations/sonine_hss_sympy.py
    writes from its cached sympy integrals (re-deriving the cache takes ~10 min: run the script)."""
    der = load_derivation("sonine_hss_sympy")
    assert der.table(der.load()) == sonine.TABLES


def test_quadratic_terms_move_the_sonine_hss_by_less_than_a_tenth_of_the_sonine_correction():
    for mix in FIG:
        mx, lin, quad = (solve_hss(mix), solve_hss(mix, hss="sonine"),
                         solve_hss(mix, hss="sonine", truncation="quadratic"))
        for q in ("T1_over_T2", "delta_star"):
            corr = getattr(lin, q) - getattr(mx, q)
            assert abs(getattr(quad, q) - getattr(lin, q)) < 0.1 * abs(corr) + 1e-12, (mix.as_dict(), q)
        assert abs(quad.a2_1 - lin.a2_1) < 0.05 * abs(lin.a2_1)


def test_quadratic_sonine_hss_float_agrees_with_mp_path():
    mix = FIG[0]
    f = solve_hss(mix, hss="sonine", truncation="quadratic")
    m = solve_hss(mix, hss="sonine", truncation="quadratic", precision="mp", dps=30)
    assert abs(f.a2_2 - float(m.a2_2)) < 1e-13 and abs(f.delta_star - float(m.delta_star)) < 1e-13


def test_coefficients_at_the_sonine_hss_use_its_temperature_ratio_and_delta_star():
    from deltamix.transport import coefficients
    mix = FIG[0]
    s = solve_hss(mix, hss="sonine")
    c, m = coefficients(mix, hss="sonine"), coefficients(mix)
    assert c.T1_over_T2 == s.T1_over_T2 and c.Delta_star == s.delta_star
    assert c == coefficients(mix, hss=s)
    assert m == coefficients(mix, hss="maxwellian") and m.T1_over_T2 != c.T1_over_T2


@pytest.mark.parametrize("dim", [2, 3])
def test_fast_linear_residuals_and_jacobian_agree_with_the_generic_moment_evaluation(dim):
    """The solver's real-arithmetic system (_LinearSystem: pair integrals folded per mixture, the
    ln(T1/T2) derivative by the chain rule) against sonine_residuals (the per-key polynomial
    evaluation of moment_coefficients) and its central differences, at random states."""
    rng = np.random.default_rng(5)
    n = 40
    mix = Mixture(10 ** rng.uniform(-1, 1, n), 10 ** rng.uniform(-1, 1, n), rng.uniform(0.05, 0.95, n),
                  rng.uniform(0.2, 1, n), rng.uniform(0.2, 1, n), rng.uniform(0.2, 1, n), dim=dim)
    u, D = rng.uniform(-1, 1, n), rng.uniform(0, 1, n)
    a1, a2 = rng.uniform(-0.2, 0.2, n), rng.uniform(-0.2, 0.2, n)

    def ref(u_, D_, a1_, a2_):
        g1, g2 = sonine.gammas_from_ratio(mix, np.exp(u_))
        return np.array(sonine.sonine_residuals(mix, g1, g2, D_, a1_, a2_))

    R, J = sonine._LinearSystem(sonine._flatten(mix)).res_jac(u, D, a1, a2)
    R0 = ref(u, D, a1, a2)
    scale = np.abs(R0).max(axis=0)
    np.testing.assert_allclose(np.array(R), R0, rtol=0, atol=1e-13 * scale.max())
    x = [u, D, a1, a2]
    h = 1e-6
    for v in range(4):
        xp = [xi + h * (k == v) for k, xi in enumerate(x)]
        xm = [xi - h * (k == v) for k, xi in enumerate(x)]
        fd = (ref(*xp) - ref(*xm)) / (2 * h)
        for e in range(4):
            np.testing.assert_allclose(J[e][v], fd[e], rtol=0, atol=1e-7 * scale.max())


def test_transport_at_the_sonine_hss_against_the_simulation_findings_29():
    """docs/findings.md entry 29, on the committed tables (figures/data/table_dsmc_segregation.csv,
    table_dsmc_transport.csv): at the ten segregation points the Sonine HSS is closer to the
    simulated HSS (T1/T2 and Delta*) at every point; a = D_p*/D* moves towards the DSMC (chi^2 over
    the ten points 328 -> 229) while b = D_T*/D* stays where it was (every |change| < 1.1 SE, every
    point still > 8 SE off); in the modes table the sound damping with the first-Sonine heat flux
    moves towards the DSMC in all three systems and the heat mode's B away from it for the Fig. 2
    mixture and the monodisperse gas."""
    import csv
    from pathlib import Path
    data = Path(__file__).resolve().parents[1] / "figures" / "data"
    seg = [r for r in csv.DictReader((data / "table_dsmc_segregation.csv").open())
           if r["theory_sonine_hss_a"] and float(r["exclusion"]) == 2.0]
    assert len(seg) == 10
    # the transport table's older columns are written as "np.float64(x)" (repr of numpy scalars)
    f = lambda r, k: float(r[k].removeprefix("np.float64(").removesuffix(")"))
    chi2 = {}
    for r in seg:
        for q, dsmc in (("T1_over_T2", "hss_T1_over_T2"), ("delta_star", "hss_delta_star")):
            assert abs(f(r, f"theory_sonine_hss_{q}") / f(r, dsmc) - 1) < abs(f(r, f"theory_{q}") / f(r, dsmc) - 1), (r["mixture"], q)
        for q in ("a", "b"):
            zm = (f(r, q) - f(r, f"theory_{q}")) / f(r, q + "_se")
            zs = (f(r, q) - f(r, f"theory_sonine_hss_{q}")) / f(r, q + "_se")
            chi2.setdefault(q, [0.0, 0.0])
            chi2[q][0] += zm**2
            chi2[q][1] += zs**2
            if q == "b":
                assert abs(zs - zm) < 1.1 and abs(zs) > 8, (r["mixture"], zm, zs)
    assert chi2["a"][0] == pytest.approx(327.7, abs=0.1) and chi2["a"][1] == pytest.approx(228.7, abs=0.1)
    tr = {(r["system"], r["coefficient"]): r for r in csv.DictReader((data / "table_dsmc_transport.csv").open())}
    for system in ("fig2", "mono", "disparate"):
        r = tr[(system, "sound damping Gamma*")]
        assert abs(f(r, "derived_sonine_sonine_hss_dev_se")) < abs(f(r, "derived_sonine_dev_se")), system
    for system in ("fig2", "mono"):
        r = tr[(system, "heat mode B")]
        assert abs(f(r, "derived_a6_sonine_hss_dev_se")) > abs(f(r, "derived_a6_dev_se")) + 0.8, system


def test_sixth_cumulant_measurement_reproduces_the_engine_and_a3_is_large_findings_32():
    """docs/derivations/sonine_hss_a3.py (docs/findings.md entry 32) runs the engine's kernel
    with the engine's set-up: on a small run its T1/T2 and a2's are the engine's (same random
    stream, same estimators), and the lighter species' sixth cumulant a3_2 is about -0.10, far
    from 0 (a few SE of 0.002 here), as in the N = 10^4 measurement (-0.0988(1))."""
    from deltamix.dsmc import homogeneous as H
    from deltamix.dsmc import simulate_hss
    a3 = load_derivation("sonine_hss_a3")
    kw = dict(dim=2, n_particles=2000, n_collisions_per_particle=50, n_replicas=2, seed=880016)
    p, _ = H.canonical(4.0, 2.0, 0.5, 0.5, 0.5, 0.5, **kw)
    s = H._setup(p)
    reps = [a3.replica(p, s, c) for c in np.random.SeedSequence(p["seed"]).spawn(p["n_replicas"])]
    eng = simulate_hss(4.0, 2.0, 0.5, 0.5, 0.5, 0.5, **kw)
    for q in ("T1_over_T2", "a2_1", "a2_2"):
        assert np.mean([r[q] for r in reps]) == pytest.approx(eng.means[q], rel=1e-12), q
    a3_2 = np.mean([r["a3_2"] for r in reps])
    assert -0.13 < a3_2 < -0.07
    assert np.mean([r["a3_1"] for r in reps]) < 0


_SONINE_BITS = """
import hashlib, numpy as np
from deltamix import Mixture
from deltamix.steady_state import solve_hss
al = np.linspace(0.25, 0.99, 40)
out = []
for dim in (2, 3):
    for mu, r, x1 in ((4.0, 2.0, 0.5), (0.5, 0.2, 0.5), (1.0, 1.0, 0.2), (8.0, 1.5, 0.5)):
        m = Mixture(np.full_like(al, mu), np.full_like(al, r), np.full_like(al, x1), al, al, al, dim=dim)
        s = solve_hss(m, hss="sonine")
        out += [s.T1_over_T2, s.delta_star, s.a2_1, s.a2_2]
print(hashlib.sha256(np.concatenate(out).tobytes()).hexdigest())
"""


def test_float_sonine_hss_has_the_same_bits_under_another_machines_settings():
    """The float Sonine HSS (the figure and table data of fig_dsmc_hss, table_dsmc) uses no BLAS
    and no reductions: under another machine's numpy dispatch, libm and OpenBLAS kernels
    (tests/machines.py) it has the same bits as here, on 320 states in d = 2 and 3."""
    import os
    import subprocess
    import sys
    from pathlib import Path
    import machines
    repo = Path(__file__).resolve().parents[1]

    def bits(extra):
        env = machines.clean_env(extra)
        env["PYTHONPATH"] = os.pathsep.join([str(repo / "lib"), env.get("PYTHONPATH", "")])
        res = subprocess.run([sys.executable, "-c", _SONINE_BITS], capture_output=True, text=True, env=env,
                             timeout=600, cwd=repo)
        assert res.returncode == 0, res.stderr[-3000:]
        return res.stdout.strip().splitlines()[-1]

    other = machines.other_machine_env()
    if not other:
        pytest.skip("NOT INFORMATIVE HERE: this CPU has no setting to switch off")
    assert bits(other) == bits({})
