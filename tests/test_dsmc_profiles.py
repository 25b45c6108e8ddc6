"""Columns between walls, with gravity: the wall and gravity paths of the spatial engine
(``_spatial_kernels.stream``), the profile driver (``deltamix.dsmc.profiles``) and the
zero-flux analysis (``deltamix.dsmc.zero_flux``), docs/dsmc_segregation.md.

Expected values come from outside the code under test: exact conservation laws (the energy of
a free flight in a uniform field, the impulse of the walls and of gravity), equilibrium
statistical mechanics (barometric law of each species, uniform temperature, the wall
temperature of an elastic gas between walls of one temperature, the equilibrium pressure
diffusion ratio x1 x2 (m2 - m1)/(x1 m1 + x2 m2)), energy conservation (the heat flux of an
elastic gas between walls of two temperatures), and synthetic profiles of known ratios.
Statistical checks are judged together with Bonferroni's rule at a family-wise false-alarm
probability of 1e-6 (``CheckFamily``).
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from deltamix.dsmc import _spatial_kernels as K
from deltamix.dsmc import profiles as P
from deltamix.dsmc import spatial as S
from deltamix.dsmc import statistics as st
from deltamix.dsmc import zero_flux as Z
from deltamix.dsmc.checks import CheckFamily
from deltamix.dsmc.results import DSMCResult
from deltamix.parameters import Mixture

SPECULAR = np.array([K.BC_SPECULAR, K.BC_SPECULAR], dtype=np.int64)
THERMAL = np.array([K.BC_THERMAL, K.BC_THERMAL], dtype=np.int64)
ELASTIC = Mixture(4.0, 2.0, 0.5, 1.0, 1.0, 1.0)            # hard disks, no energy injection
FIG3 = Mixture(0.5, 2.0, 0.5, 0.5, 0.9, 0.7)               # a Fig. 3 mixture (alpha11 = 0.5)


def _rng(seed):
    return np.random.SeedSequence(seed).generate_state(4, np.uint64)


# ----------------------------------------------------------------------------- the engine
@pytest.mark.parametrize("g", [0.0, -1.0, 1.0])
@pytest.mark.parametrize("bc", [SPECULAR, THERMAL])
def test_a_particle_on_a_wall_moving_outwards_is_turned_back_not_pinned_to_the_wall(g, bc):
    """A particle exactly on a wall (as after a clamp or a collision right after a bounce) and
    moving out of the box must be reflected (or re-emitted) at once. Before the fix the root
    finder, which looks for crossings at t > 0 only, found none: the particle stayed pinned at
    x = 0 or L with its outward velocity, which gravity kept increasing."""
    L, dt = 10.0, 0.1
    x = np.array([0.0, L])
    v = np.array([[-0.5, 0.1], [0.5, -0.2]])
    ws = np.zeros((2, 3))
    K.stream(x, v, 1, np.array([1.0, 1.0]), dt, L, g, bc, np.array([1.0, 1.0]), _rng(1), ws)
    assert ws[0, K.WALL_HITS] == 1 and ws[1, K.WALL_HITS] == 1
    assert v[0, 0] > 0 and v[1, 0] < 0, "not turned back"
    assert 0.0 < x[0] < 0.5 and L - 0.5 < x[1] < L, x
    if bc is SPECULAR:
        assert v[0, 0] == pytest.approx(0.5 + g * dt) and v[1, 0] == pytest.approx(-0.5 + g * dt)
        assert x[0] == pytest.approx(0.5 * dt + 0.5 * g * dt * dt)


def test_specular_flight_under_gravity_conserves_every_particles_mechanical_energy():
    """Without collisions, every particle between specular walls in a uniform field keeps
    E = m v^2/2 - m g x (exact parabolas and elastic bounces), whatever the number of
    bounces, and stays in [0, L]."""
    rng = np.random.default_rng(11)
    n, L, g, dt = 4000, 3.0, -2.0, 0.05
    x = rng.uniform(0, L, n)
    v = rng.normal(0, 1.5, (n, 2))
    x[:3] = [0.0, L, 1e-300]
    v[:3, 0] = [-1.0, 1.0, -1e-3]
    m = np.array([2.0, 0.5])
    mk = np.where(np.arange(n) < n // 2, m[0], m[1])
    E0 = 0.5 * mk * (v * v).sum(1) - mk * g * x
    ws = np.zeros((2, 3))
    for _ in range(400):
        K.stream(x, v, n // 2, m, dt, L, g, SPECULAR, np.zeros(2), _rng(2), ws)
        assert np.all((x >= 0) & (x <= L))
    E1 = 0.5 * mk * (v * v).sum(1) - mk * g * x
    scale = 0.5 * mk * (v * v).sum(1) + mk * abs(g) * L
    assert np.max(np.abs(E1 - E0) / scale) < 1e-12
    assert ws[:, K.WALL_HITS].sum() > 1000


def test_wall_impulse_plus_weight_equals_the_change_of_total_momentum_exactly():
    """Collisions conserve momentum, so over any stretch of a run with walls and gravity the
    momentum the walls gave to the gas plus the impulse of gravity, M g t, equals the change of
    the total momentum, to rounding (thermal and specular walls)."""
    for walls, ratios in ((("specular", "specular"), (None, None)), (("thermal", "specular"), (1.5, None))):
        p, _, geo = P.profiles_parameters(FIG3, n_particles=400, box_length=5.0, n_bins=10,
                                          walls=walls, wall_temperature_ratios=ratios,
                                          gravity_height=4.0, n_replicas=1, run_time=10.0)
        s = S.State(p, geo, _rng(3), _rng(4))
        mk = np.where(np.arange(400) < s.N1, geo["masses"][0], geo["masses"][1])
        s.advance(50)
        P0 = float((mk * s.v[:, 0]).sum())
        s.wall_stats[:] = 0.0
        t0 = s.time
        s.advance(700)
        P1 = float((mk * s.v[:, 0]).sum())
        impulse = s.wall_stats[:, K.WALL_MOMENTUM].sum() + mk.sum() * p["gravity"] * (s.time - t0)
        scale = mk.sum() * abs(p["gravity"]) * (s.time - t0)
        assert abs((P1 - P0) - impulse) < 1e-9 * scale, (walls, P1 - P0, impulse)


def test_the_profile_sampling_step_is_the_engines_time_step():
    """``profiles.sampled_step`` (stream, sort, sample, collide, sample) moves the state exactly
    as ``spatial.State.advance(1)``: same positions, velocities, random stream, counters and
    wall statistics, bit for bit."""
    p, _, geo = P.profiles_parameters(FIG3, n_particles=400, box_length=5.0, n_bins=10,
                                      walls=("thermal", "specular"),
                                      wall_temperature_ratios=(1.5, None), gravity_height=4.0,
                                      n_replicas=1, run_time=10.0)
    a = S.State(p, geo, _rng(5), _rng(6))
    a.advance(30)
    b = a.copy()
    acc = np.zeros((10, 2, len(P.FIELDS)))
    for _ in range(25):
        a.advance(1)
        P.sampled_step(b, acc)
    for name in ("x", "v", "rng", "counters", "wall_stats"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert a.time == b.time
    assert acc[:, :, 0].sum() == 2 * 25 * 400


# ----------------------------------------------------------------------------- physics
def _jk(col, fn):
    """Jackknife (values, SEs, dof) of fn(fields) over the replicas of ``col``."""
    return Z.jackknife(lambda keep: fn(col.fields(col.replica_subset(keep))), col.R)


def _mean(x):
    return math.fsum(np.asarray(x, float).tolist()) / len(x)


def test_elastic_mixture_under_gravity_follows_each_species_barometric_law():
    """Elastic hard disks without energy injection between specular walls relax to
    equilibrium in the field: n_i(z) ~ exp(m_i g z/T) for each species at one uniform T (at
    every height, Knudsen layers included), and the zero-flux fit gives the equilibrium
    ratio -dx1/dln p = x1 x2 (m2 - m1)/(x1 m1 + x2 m2) (exact statistical mechanics, which the
    kinetic theory's D_p*/D* must reach as alpha -> 1)."""
    r = P.simulate_profiles(ELASTIC, delta=0.0, initial_temperature=1.0, n_particles=600,
                            box_length=5.0, n_bins=20, gravity_height=5.0, n_replicas=8,
                            relax_time=50.0, run_time=400.0, seed=3)
    col = Z.ColumnProfiles(r)
    m, g = col.fields()["masses"], r.params["gravity"]

    def est(f):
        T = _mean(f["T"])
        s1 = Z.line_fit(f["z"], Z.det_ln(f["n1"]))[0]
        s2 = Z.line_fit(f["z"], Z.det_ln(f["n2"]))[0]
        return s1 * T / (m[0] * g), s2 * T / (m[1] * g), Z.line_fit(f["z"], f["T"])[0] / T
    (b1, b2, tslope), (e1, e2, et), dof = _jk(col, est)
    fit = Z.zero_flux_fit([col], exclusion=0.0, fixed={"b": 0.0})
    # the same fit applied to the exact bin averages of the barometric densities at the
    # measured temperature (normalised to N_i in the column)
    T, L, nb_ = _mean(col.fields()["T"]), 5.0, 20
    edges = np.linspace(0.0, L, nb_ + 1)
    dens = []
    for i, Ni in enumerate((300, 300)):
        k = m[i] * g / T
        w = np.exp(k * edges[1:]) - np.exp(k * edges[:-1])
        dens.append(Ni * w / w.sum())
    x_ex = dens[0] / (dens[0] + dens[1])
    exact = -Z.line_fit(Z.det_ln((dens[0] + dens[1]) * T), x_ex)[0]
    fam = CheckFamily()
    fam.add("barometric law", "species 1: slope T/(m1 g)", b1, e1, dof, 1.0)
    fam.add("barometric law", "species 2: slope T/(m2 g)", b2, e2, dof, 1.0)
    fam.add("uniform temperature", "d ln T/dz", tslope, et, dof, 0.0)
    fam.add("equilibrium pressure diffusion", "a", fit.a, fit.a_se, fit.dof, exact)
    assert fam.verdict().passed, fam.text()
    assert e1 < 0.02 and fit.a_se < 0.1 * abs(exact)        # the checks resolve something
    weight = -r.params["n_particles"] * g                    # M |g| with mbar = 1
    push = [(w[0][2] + w[1][2]) / t for w, t in zip(col.wall_stats, col.production_time)]
    assert abs(_mean(push) / weight - 1) < 0.01


@pytest.mark.parametrize("gravity_height", [None, 5.0])
def test_thermal_walls_hold_an_elastic_gas_at_the_wall_temperature(gravity_height):
    """Two diffuse walls at one temperature T_w (the gas starts at T_w/2): the elastic gas
    relaxes to equilibrium at T_w, in both the normal (P_xx/n) and the full temperature, and
    no energy flows through the walls. A re-emission with the wrong speed law (a half
    Maxwellian instead of the flux-weighted one) gives T_x != T_w."""
    r = P.simulate_profiles(ELASTIC, delta=0.0, initial_temperature=2.0, n_particles=600,
                            box_length=5.0, n_bins=20, walls=("thermal", "thermal"),
                            wall_temperature_ratios=(0.5, 0.5), gravity_height=gravity_height,
                            n_replicas=8, relax_time=50.0, run_time=400.0, seed=4)
    col = Z.ColumnProfiles(r)
    Tw = r.params["wall_temperatures"][0]

    def est(f):
        n = math.fsum(f["n"].tolist())
        return math.fsum(f["p"].tolist()) / n, math.fsum(f["Pxx"].tolist()) / n
    (T, Tx), (eT, eTx), dof = _jk(col, est)
    A = r.params["n_particles"] / r.params["box_length"]
    flux = [(w[0][1] + w[1][1]) / (t * A) for w, t in zip(col.wall_stats, col.production_time)]
    m, se, fdof = st.replica_mean_se(flux)
    fam = CheckFamily()
    fam.add("gas at the wall temperature", "T", T, eT, dof, Tw)
    fam.add("gas at the wall temperature", "P_xx/n", Tx, eTx, dof, Tw)
    fam.add("no net energy through the walls", "sum of wall energy fluxes", m, se, fdof, 0.0)
    assert fam.verdict().passed, fam.text()
    assert eTx < 0.005 * Tw


def test_elastic_gas_between_walls_at_two_temperatures_carries_the_wall_heat_flux():
    """Hot wall below, cold wall above, elastic gas: what the hot wall gives, the cold wall
    takes back, and the heat flux sampled in the bulk (before and after the collisions of a
    step, ``sampled_step``; collisions relax the heat flux, so samples taken only after them
    would be low by O(nu dt)) equals it."""
    r = P.simulate_profiles(ELASTIC, delta=0.0, initial_temperature=2.0, n_particles=600,
                            box_length=5.0, n_bins=20, walls=("thermal", "thermal"),
                            wall_temperature_ratios=(1.5, 0.75), n_replicas=8, relax_time=50.0,
                            run_time=400.0, seed=5)
    col = Z.ColumnProfiles(r)
    A = r.params["n_particles"] / r.params["box_length"]
    lower = [w[0][1] / (t * A) for w, t in zip(col.wall_stats, col.production_time)]
    upper = [w[1][1] / (t * A) for w, t in zip(col.wall_stats, col.production_time)]
    (q,), (eq,), dof = _jk(col, lambda f: (_mean(f["q"][5:15]),))
    ml, sl, dl = st.replica_mean_se(lower)
    mb, sb, db = st.replica_mean_se([a + b for a, b in zip(lower, upper)])
    fam = CheckFamily()
    fam.add("energy conservation", "hot + cold wall fluxes", mb, sb, db, 0.0)
    fam.add("bulk heat flux = wall flux", "q", q, eq, dof, ml, sl, dl)
    assert fam.verdict().passed, fam.text()
    assert ml > 20 * sl and ml > 0.2                           # a heat flux is resolved


def test_a_profiles_run_is_a_deterministic_function_of_its_parameters():
    """Same parameters and seed: the same file bytes, with 1 or 2 worker threads and with a
    progress bar; another seed: another run."""
    kw = dict(n_particles=300, box_length=5.0, n_bins=10, walls=("thermal", "specular"),
              wall_temperature_ratios=(1.5, None), gravity_height=5.0, n_replicas=2,
              relax_time=5.0, run_time=10.0, seed=9)
    ref = json.dumps(P.simulate_profiles(FIG3, **kw).to_dict(), sort_keys=True)
    assert json.dumps(P.simulate_profiles(FIG3, n_workers=2, **kw).to_dict(), sort_keys=True) == ref
    assert json.dumps(P.simulate_profiles(FIG3, progress=True, **kw).to_dict(), sort_keys=True) == ref
    kw["seed"] = 10
    assert json.dumps(P.simulate_profiles(FIG3, **kw).to_dict(), sort_keys=True) != ref


@pytest.mark.parametrize("kw, match", [
    (dict(walls=("periodic", "specular")), "walls must be a pair"),
    (dict(walls=("thermal", "specular")), r"wall_temperature_ratios\[0\]: a thermal wall"),
    (dict(wall_temperature_ratios=(1.2, None)), r"wall_temperature_ratios\[0\] must be None"),
    (dict(walls=("thermal", "specular"), wall_temperature_ratios=(-1.0, None)),
     r"wall_temperature_ratios\[0\] must be a finite number in \(0"),
    (dict(gravity_height=0.0), r"gravity_height must be a finite number in \(0"),
    (dict(n_bins=2), r"n_bins must be an integer in \[4"),
    (dict(n_bins=10_000), r"n_bins must be an integer in \[4, \d+\]"),
    (dict(run_time=1.0, sample_every=0.8), "two halves"),
    (dict(box_length=0.5), "box_length must be >= 3 mean free paths"),
])
def test_bad_profile_parameters_name_the_parameter_and_its_range(kw, match):
    with pytest.raises(ValueError, match=match):
        P.profiles_parameters(FIG3, **kw)


def test_a_run_without_energy_injection_needs_an_explicit_relaxation():
    with pytest.raises(ValueError, match="relax_time"):
        P.simulate_profiles(ELASTIC, delta=0.0, initial_temperature=1.0, n_particles=300,
                            box_length=5.0, n_bins=10, n_replicas=1, run_time=2.0)


# ----------------------------------------------------------------------------- analysis
def test_local_mean_free_paths_equal_the_engines_at_the_start_state():
    """``zero_flux.mean_free_paths`` at the uniform start state (n_i = x_i, T_i = gamma_i T)
    gives the engine's mean free paths (``spatial.geometry``): the same formula."""
    p, _, geo = P.profiles_parameters(FIG3, n_particles=2000, box_length=10.0)
    f = {"n1": np.array([p["x1"]]), "n2": np.array([1 - p["x1"]]), "x1": np.array([p["x1"]]),
         "T1": np.array([geo["gamma1"] * geo["T"]]), "T2": np.array([geo["gamma2"] * geo["T"]])}
    l1, l2, _ = Z.mean_free_paths(f, p)
    assert l1[0] == pytest.approx(geo["mean_free_path"][0], rel=1e-14)
    assert l2[0] == pytest.approx(geo["mean_free_path"][1], rel=1e-14)


def _synthetic_run(lnp, lnT, a, b, c, noise, R, seed, d=2, N=2000, L=10.0):
    """A profiles result whose bins hold exactly x1 = c - a ln p - b ln T (+ Gaussian noise of
    size ``noise`` per replica and bin) at rest: count_s = n_s V, m v_x^2 = m v_perp^2 = N_s T."""
    nb_ = len(lnp)
    rng = np.random.default_rng(seed)
    params = dict(dim=d, n_particles=N, n_bins=nb_, box_length=L, mass_ratio=0.5,
                  diameter_ratio=2.0, x1=0.5)
    V = N / nb_
    sums = np.zeros((R, nb_, 2, len(P.FIELDS)))
    for r in range(R):
        x1 = c - a * np.asarray(lnp) - b * np.asarray(lnT) + noise * rng.normal(size=nb_)
        T = np.exp(lnT)
        n = np.exp(lnp) / T
        for sp, ns in ((0, x1 * n), (1, (1 - x1) * n)):
            cnt = ns * V
            sums[r, :, sp, 0] = cnt
            sums[r, :, sp, 2] = cnt * T
            sums[r, :, sp, 3] = cnt * T * (d - 1)
    extra = {"profiles": {"fields": list(P.FIELDS), "n_bins": nb_, "samples": 1,
                          "sums": sums.tolist(), "wall_stats": np.zeros((R, 2, 3)).tolist(),
                          "segregation_halves": np.zeros((R, 2)).tolist(),
                          "production_time": [1.0] * R}}
    return DSMCResult(params=params, means={}, stderrs={}, dof=R - 1, tau_int={},
                      replica_values={}, n_collisions=0, n_candidates=0, collisions_by_type={},
                      time_series={}, relax_index=0, extra=extra)


def _two_synthetic_runs(noise, seed, R=8):
    z = (np.arange(40) + 0.5) / 4
    grav = _synthetic_run(-z / 10, -0.03 * z, 0.11, -0.04, 0.6, noise, R, seed)
    heat = _synthetic_run(0.002 * np.sin(z), 0.3 * np.exp(-z / 1.5), 0.11, -0.04, 0.5, noise, R,
                          seed + 1)
    return Z.ColumnProfiles(grav), Z.ColumnProfiles(heat)


def test_zero_flux_fit_recovers_the_ratios_of_exact_synthetic_profiles():
    """Profiles that satisfy x1 = c_r - a ln p - b ln T exactly (two runs: a pressure gradient
    with a weak temperature gradient, and a temperature layer at uniform pressure): the joint
    fit returns a and b to rounding, and each run alone with the other ratio fixed too."""
    g, h = _two_synthetic_runs(0.0, 1)
    fit = Z.zero_flux_fit([g, h], exclusion=0.0)
    assert fit.a == pytest.approx(0.11, abs=1e-12) and fit.b == pytest.approx(-0.04, abs=1e-12)
    assert fit.a_se < 1e-12 and fit.b_se < 1e-12 and fit.dof == 7
    assert Z.zero_flux_fit([g], exclusion=0.0, fixed={"b": -0.04}).a == pytest.approx(0.11, abs=1e-12)
    assert Z.zero_flux_fit([h], exclusion=0.0, fixed={"a": 0.11}).b == pytest.approx(-0.04, abs=1e-12)
    assert fit.lambda_(-2.0) == pytest.approx((-0.04 + 2 * 0.11) / (fit.x1 * (1 - fit.x1)))


def test_jackknife_errors_of_the_zero_flux_fit_match_the_spread_over_noise_draws():
    """Synthetic profiles with independent noise per replica (300 draws of 8 replicas): the
    spread of the fitted ratios over the draws agrees with the jackknife standard errors
    (F test of the variance ratio, Bonferroni at 1e-6), and errors 1.5 times too large or too
    small would be rejected."""
    res = [Z.zero_flux_fit(list(_two_synthetic_runs(2e-3, 100 + 2 * s)), exclusion=0.0)
           for s in range(300)]
    ps = []
    for q in ("a", "b"):
        est = [getattr(f, q) for f in res]
        ses = [getattr(f, q + "_se") for f in res]
        ps.append(st.variance_ratio_test(est, ses, res[0].dof)[1])
        for wrong in (1.5, 1 / 1.5):
            assert st.variance_ratio_test(est, [s * wrong for s in ses], res[0].dof)[1] < 1e-6 / 2
    assert st.judge(ps).passed, ps


def test_bulk_window_leaves_out_the_requested_mean_free_paths_at_each_wall():
    r = P.simulate_profiles(FIG3, n_particles=600, box_length=5.0, n_bins=20, gravity_height=5.0,
                            n_replicas=2, relax_time=10.0, run_time=20.0, seed=1)
    col = Z.ColumnProfiles(r)
    f = col.fields()
    lam = Z.mean_free_paths(f, r.params)[2]
    for e in (0.0, 2.0, 3.0):
        w = Z.bulk_window(f, r.params, e)
        assert np.array_equal(w, (f["z"] >= e * lam[0]) & (5.0 - f["z"] >= e * lam[-1]))
    assert Z.bulk_window(f, r.params, 0.0).all() and not Z.bulk_window(f, r.params, 3.0)[:2].any()
    with pytest.raises(ValueError, match="fewer than 3 bins"):
        Z.zero_flux_fit([col], exclusion=50.0, fixed={"b": 0.0})


def test_theory_ratios_equal_the_float_coefficients_and_reach_the_equilibrium_ratio_as_alpha_to_1():
    """``theory_ratios`` (mpmath) equals D_p*/D*, D_T*/D* of ``transport.coefficients`` (float)
    and the three-function Galerkin of ``heat_flux``; kappa equals a float central difference of
    ln T*(x1); and near the elastic limit a = D_p*/D* reaches the equilibrium value
    x1 x2 (1 - mu)/(x2 + mu x1) of statistical mechanics, while (a2) gives b -> 0."""
    from deltamix.transport import coefficients
    from deltamix.steady_state import solve_hss
    th = Z.theory_ratios(FIG3)
    c = coefficients(FIG3)
    assert th["a"] == pytest.approx(float(c.D_p / c.D), rel=1e-11)
    assert th["b"] == pytest.approx(float(c.D_T / c.D), rel=1e-10)
    h = 1e-6
    k = (np.log(float(solve_hss(FIG3.replace(x1=0.5 + h)).T_star))
         - np.log(float(solve_hss(FIG3.replace(x1=0.5 - h)).T_star))) / (2 * h)
    assert th["kappa"] == pytest.approx(k, rel=1e-6)
    near = Z.theory_ratios(Mixture(4.0, 2.0, 0.3, 0.9999, 0.9999, 0.9999))
    mu, x1 = 4.0, 0.3
    assert near["a"] == pytest.approx(x1 * (1 - x1) * (1 - mu) / (1 - x1 + mu * x1), rel=1e-3)
    assert abs(near["b"]) < 1e-3 < abs(near["b_coupled"])


def test_lambda_standard_error_is_the_jackknife_error_of_lambda_itself():
    """``ZeroFluxFit.lambda_se`` (from the jackknife covariance of a and b) equals the jackknife
    standard error of Lambda(g*) computed replica subset by replica subset."""
    g, h = _two_synthetic_runs(2e-3, 7)
    fit = Z.zero_flux_fit([g, h], exclusion=0.0)
    for gstar in (0.0, -2.0, 3.5):
        def est(keep):
            sub = [Z.ColumnProfiles.__new__(Z.ColumnProfiles) for _ in range(2)]
            for s_, col in zip(sub, (g, h)):
                s_.__dict__.update(col.__dict__)
                s_.sums = col.sums[list(keep)]
                s_.R = len(keep)
            f = Z.zero_flux_fit(sub, exclusion=0.0)
            return ((f.b - gstar * f.a) / (fit.x1 * (1 - fit.x1)),)
        (lam,), (se,), _ = Z.jackknife(est, g.R)
        assert fit.lambda_(gstar) == pytest.approx(lam, rel=1e-12)
        assert fit.lambda_se(gstar) == pytest.approx(se, rel=1e-6)
    assert fit.lambda_(-math.inf) == pytest.approx(fit.a / (fit.x1 * (1 - fit.x1)))


def test_lambda_by_its_definition_equals_b_over_x1_x2_at_uniform_pressure():
    """In a column at uniform pressure Eq. (3.1), -d ln(n1/n2)/d ln T, and Eq. (3.4) at g* = 0,
    b/(x1 x2), agree (exact synthetic profiles of small segregation)."""
    z = (np.arange(40) + 0.5) / 4
    run = Z.ColumnProfiles(_synthetic_run(np.zeros(40), 0.3 * np.exp(-z / 1.5), 0.1, 0.01, 0.5,
                                          0.0, 4, 3))
    lam, se, dof = Z.thermal_diffusion_factor_direct(run, exclusion=0.0)
    assert lam == pytest.approx(0.01 / 0.25, rel=2e-3) and se < 1e-12 and dof == 3


def test_temperature_follows_the_composition_in_a_synthetic_column():
    z = (np.arange(40) + 0.5) / 4
    x1 = 0.45 + 0.01 * z
    lnT = 0.7 * x1                                     # kappa = 0.7 by construction
    run = Z.ColumnProfiles(_synthetic_run(-z / 10, lnT, 0.0, -1.0 / 0.7, 0.0, 0.0, 4, 3))
    k, se, _ = Z.temperature_composition_slope(run, exclusion=0.0)
    assert k == pytest.approx(0.7, rel=1e-10)


def test_a_gravity_column_alone_gives_a_over_one_plus_b_kappa_and_so_the_sign_of_a():
    """In a G column T follows the composition, ln T = kappa (x1 - x0), so the zero-flux
    condition x1 = c - a ln p - b ln T reads (1 + b kappa) dx1 = -a d ln p: the fit with b = 0
    (``gravity_point``) returns a/(1 + b kappa), of the sign of a when |b kappa| < 1. Exact
    synthetic column with a = 0.11, b = 0.05, kappa = 0.7."""
    z = (np.arange(40) + 0.5) / 4
    lnp = -z / 10
    a, b, c, kap = 0.11, 0.05, 0.5, 0.7
    x1 = (c + 0.5 * b * kap) / (1 + b * kap) - a / (1 + b * kap) * lnp
    lnT = kap * (x1 - 0.5)
    run = Z.ColumnProfiles(_synthetic_run(lnp, lnT, a, b, c, 0.0, 4, 3))
    theory = {k: 0.0 for k in ("a", "b", "a_coupled", "b_coupled", "kappa", "T1_over_T2",
                               "delta_star")}
    with pytest.raises(ValueError, match="sonine="):
        Z.gravity_point(run, None, exclusion=0.0, theory=theory)
    sonine = {k: 0.0 for k in ("a", "b", "T1_over_T2", "delta_star", "a2_1", "a2_2")}
    r = Z.gravity_point(run, None, exclusion=0.0, theory=theory, sonine=sonine)
    assert r["a_apparent"] == pytest.approx(a / (1 + b * kap), rel=1e-9)
    assert r["kappa"] == pytest.approx(kap, rel=1e-9)
    w = r["x1_window"] * (1 - r["x1_window"])
    assert r["lambda_over_g_inf"] == pytest.approx(r["a_apparent"] / w, rel=1e-12)
    assert r["a_apparent_se"] < 1e-9


def test_resolved_sign_is_zero_within_the_stated_number_of_standard_errors():
    assert Z.resolved_sign(0.31, 0.1) == 1 and Z.resolved_sign(-0.31, 0.1) == -1
    assert Z.resolved_sign(0.29, 0.1) == 0 and Z.resolved_sign(-0.29, 0.1) == 0
    assert Z.resolved_sign(0.29, 0.1, n_se=2.0) == 1
    assert list(Z.resolved_sign([1.0, -1.0, 0.1], [0.1, 0.1, 0.1])) == [1, -1, 0]
    with pytest.raises(ValueError, match="se must be >= 0"):
        Z.resolved_sign(1.0, float("nan"))


def test_theory_at_its_own_hss_gives_back_the_theory_and_coupled_coefficients_are_one_chain():
    """``theory_ratios_at_state`` at the theory's own HSS is ``theory_ratios``; the mp and the
    float paths of ``transport.coupled_coefficients`` agree, and its ratios are the ones
    ``theory_ratios`` reports."""
    from deltamix.steady_state import solve_hss
    from deltamix.transport import coupled_coefficients
    mix = Mixture.common(4.0, 2.0, 0.5, 0.5)
    th = Z.theory_ratios(mix)
    s = solve_hss(mix, precision="mp", dps=30)
    at = Z.theory_ratios_at_state(mix, s.gamma1, s.delta_star)
    assert at["a"] == pytest.approx(th["a"], rel=1e-13) and at["b"] == pytest.approx(th["b"], rel=1e-12)
    cf = coupled_coefficients(mix)
    cm = coupled_coefficients(mix, precision="mp", dps=30)
    for k in cf._fields:
        assert float(getattr(cf, k)) == pytest.approx(float(getattr(cm, k)), rel=1e-12), k
    assert th["b_coupled"] == pytest.approx(float(cm.D_T / cm.D), rel=1e-14)


def test_marginal_curves_with_coupled_coefficients_differ_and_default_is_unchanged():
    """``coefficients_fn`` of ``segregation.marginal_curves``: None is the paper's coefficients
    (the same curves bit for bit as passing them explicitly); the three-function Galerkin
    moves the g* = 0 curve of Fig. figg0 to m1/m2 ~ 1."""
    from deltamix.segregation import marginal_curves
    from deltamix.transport import coefficients, coupled_coefficients
    xs, ys = np.linspace(1, 4, 13), np.geomspace(0.1, 10, 13)
    args = ("diameter_ratio", xs, "mass_ratio", ys, {"x1": 0.5, "alpha": 0.5}, 0.0)
    a = marginal_curves(*args, log_y=True, refine=False)
    b = marginal_curves(*args, log_y=True, refine=False,
                        coefficients_fn=lambda m: coefficients(m, errors="mask"))
    assert np.array_equal(a.indicator, b.indicator)
    c = marginal_curves(*args, log_y=True, refine=False,
                        coefficients_fn=lambda m: coupled_coefficients(m, errors="mask"))
    assert len(c.curves) == 1 and np.all(np.abs(np.log(c.curves[0][:, 1])) < 0.05)
    assert not np.array_equal(np.sign(a.indicator), np.sign(c.indicator))


def test_segregation_halves_are_the_difference_of_the_stored_half_means():
    res = _synthetic_run(np.zeros(10), np.zeros(10), 0.0, 0.0, 0.5, 0.0, 3, 1)
    res.extra["profiles"]["segregation_halves"] = [[0.1, 0.08], [0.2, 0.19], [0.0, 0.03]]
    m, se, dof = Z.segregation_halves(res)
    d = [0.02, 0.01, -0.03]
    assert m == pytest.approx(sum(d) / 3) and dof == 2
    assert se == pytest.approx(np.std(d, ddof=1) / math.sqrt(3))


# ----------------------------------------------------------------------------- calibration
CHEAP_G = dict(n_particles=300, box_length=5.0, n_bins=10, gravity_height=5.0, n_replicas=6,
               run_time=100.0)
N_SEEDS = 120


@pytest.fixture(scope="module")
def seeds_of_a_cheap_gravity_column():
    return [P.simulate_profiles(FIG3, seed=5000 + s, **CHEAP_G) for s in range(N_SEEDS)]


@pytest.mark.slow
def test_reported_errors_of_the_profiles_match_the_seed_to_seed_spread(seeds_of_a_cheap_gravity_column):
    """120 seeds of a cheap gravity column (N = 300, 6 replicas): the spread of the mean
    segregation (replica errors, Student t) and of the fitted a (b = 0; jackknife errors)
    agrees with the reported standard errors (F test of the variance ratio, Bonferroni at
    1e-6), and errors off by a factor 1.5 either way are rejected."""
    runs = seeds_of_a_cheap_gravity_column
    fits = [Z.zero_flux_fit([Z.ColumnProfiles(r)], exclusion=1.0, fixed={"b": 0.0}) for r in runs]
    series = {"segregation": ([r.means["segregation"] for r in runs],
                              [r.stderrs["segregation"] for r in runs], runs[0].dof),
              "a (b = 0)": ([f.a for f in fits], [f.a_se for f in fits], fits[0].dof)}
    ps = []
    for name, (est, ses, dof) in series.items():
        ratio, p = st.variance_ratio_test(est, ses, dof)
        ps.append(p)
        for wrong in (1.5, 1 / 1.5):
            assert st.variance_ratio_test(est, [s * wrong for s in ses], dof)[1] < 1e-6 / 2, (name, wrong)
    assert st.judge(ps, labels=list(series)).passed, ps


# ----------------------------------------------------------------------------- the CI-sized set
def test_ci_sized_gravity_column_agrees_with_the_committed_reference_of_the_same_column():
    """Campaign segregation_ci (the CI-sized set: the reference's G column of point A with 4
    replicas and a shorter production) against the committed reference run of that column in
    campaign segregation (16 replicas, independent seeds): the fitted a (b = 0) and the mean
    segregation agree (Welch, Bonferroni at 1e-6), and the CI run resolves the sign of D_p*.
    Like with like: every parameter but the replicas, the production and the seed is the same.
    A change of the engine that moves the physics by many standard errors fails here."""
    from pathlib import Path

    import yaml

    from deltamix.dsmc import campaigns
    from deltamix.dsmc.results import load_result
    repo = Path(__file__).resolve().parents[1]
    config = yaml.safe_load((repo / "config" / "config.yaml").read_text())["dsmc_campaigns"]
    (pt,) = campaigns.points("segregation_ci", config["segregation_ci"], "ci")
    ref_pt = next(p for p in campaigns.points("segregation", config["segregation"], "reference")
                  if p.name == pt.name)
    strip = lambda run: {k: v for k, v in run.items() if k not in ("n_replicas", "run_time", "seed")}
    assert strip(pt.run) == strip(ref_pt.run) and pt.mixture() == ref_pt.mixture()
    ref = load_result(repo / "figures" / "data" / "dsmc" / "segregation" / f"{pt.name}.json")
    res = campaigns.run_point(pt)
    mine = Z.zero_flux_fit([Z.ColumnProfiles(res)], fixed={"b": 0.0})
    theirs = Z.zero_flux_fit([Z.ColumnProfiles(ref)], fixed={"b": 0.0})
    fam = CheckFamily()
    fam.add("CI run = reference", "a (b = 0)", mine.a, mine.a_se, mine.dof, theirs.a, theirs.a_se,
            theirs.dof)
    fam.add("CI run = reference", "segregation", res.means["segregation"],
            res.stderrs["segregation"], res.dof, ref.means["segregation"],
            ref.stderrs["segregation"], ref.dof)
    assert fam.verdict().passed, fam.text()
    assert mine.a / mine.a_se > 5


def test_theory_ratios_at_the_sonine_hss_are_the_float_chain_there_and_not_the_maxwellian_ones():
    """``theory_ratios_sonine_hss`` (mpmath, 30 digits) equals D_p*/D*, D_T*/D* of the float
    ``transport.coefficients(hss="sonine")`` and the float Sonine HSS; at point H of the
    segregation table (sigma1/sigma2 = 1.5, m1/m2 = 8, alpha = 0.5) the two HSS differ by 3 % in
    T1/T2, so the Sonine a and b must differ from the Maxwellian ones far beyond that agreement."""
    from deltamix.steady_state import solve_hss
    from deltamix.transport import coefficients
    mix = Mixture.common(8.0, 1.5, 0.5, 0.5)
    son = Z.theory_ratios_sonine_hss(mix)
    c = coefficients(mix, hss="sonine")
    s = solve_hss(mix, hss="sonine")
    assert son["a"] == pytest.approx(float(c.D_p / c.D), rel=1e-10)
    assert son["b"] == pytest.approx(float(c.D_T / c.D), rel=1e-9)
    for k, v in (("T1_over_T2", s.T1_over_T2), ("delta_star", s.delta_star), ("a2_1", s.a2_1), ("a2_2", s.a2_2)):
        assert son[k] == pytest.approx(float(v), rel=1e-11), k
    th = Z.theory_ratios(mix)
    assert abs(son["T1_over_T2"] / th["T1_over_T2"] - 1) > 0.01
    assert abs(son["a"] / th["a"] - 1) > 1e-3 and abs(son["b"] / th["b"] - 1) > 1e-3


def test_committed_segregation_table_has_the_sonine_hss_theory_beside_the_maxwellian_one():
    """figures/data/table_dsmc_segregation.csv: at every point (main exclusion) the columns
    theory_sonine_hss_a, _b equal the float chain at the Sonine HSS of that mixture (an independent
    path: float Newton solver and float coefficients) and differ from the Maxwellian-HSS columns
    theory_a by more than 0.1 % at the eight points where the two HSS differ by more than 0.5 % in
    T1/T2 (the Sonine column is not the Maxwellian one)."""
    import csv
    from pathlib import Path
    from deltamix.transport import coefficients
    path = Path(__file__).resolve().parents[1] / "figures" / "data" / "table_dsmc_segregation.csv"
    rows = [r for r in csv.DictReader(path.open()) if r["theory_sonine_hss_a"] and float(r["exclusion"]) == 2.0]
    assert len(rows) == 10
    fields = ("mass_ratio", "diameter_ratio", "x1", "alpha11", "alpha22", "alpha12")
    mixes = Mixture(*(np.array([float(r[f]) for r in rows]) for f in fields))
    c = coefficients(mixes, hss="sonine")
    a_f, b_f = np.asarray(c.D_p / c.D), np.asarray(c.D_T / c.D)
    a_s = np.array([float(r["theory_sonine_hss_a"]) for r in rows])
    b_s = np.array([float(r["theory_sonine_hss_b"]) for r in rows])
    np.testing.assert_allclose(a_s, a_f, rtol=1e-9)
    np.testing.assert_allclose(b_s, b_f, rtol=1e-8)
    tm = np.array([float(r["theory_T1_over_T2"]) for r in rows])
    ts = np.array([float(r["theory_sonine_hss_T1_over_T2"]) for r in rows])
    np.testing.assert_allclose(ts, np.asarray(c.T1_over_T2), rtol=1e-11)
    differ = np.abs(ts / tm - 1) > 0.005
    assert differ.sum() == 8
    a_m = np.array([float(r["theory_a"]) for r in rows])
    assert np.all(np.abs(a_s / a_m - 1)[differ] > 1e-3)
