"""The spatial DSMC engine (deltamix.dsmc.spatial, _spatial_kernels) and the mode fits
(deltamix.dsmc.modes).

Expected values come from outside the engine: the Boltzmann collision rate of an elastic
Maxwellian gas, the ideal-gas structure factor, the barometric law, the homogeneous engine
(an independent code path) and synthetic data with known rates for the fits.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import linalg

from deltamix.dsmc import _homogeneous_kernels as HK
from deltamix.dsmc import modes, simulate_hss, spatial
from deltamix.dsmc import statistics as st
from deltamix.dsmc.checks import CheckFamily
from deltamix.parameters import Mixture

ELASTIC = Mixture(0.5, 2.0, 0.4, 1.0, 1.0, 1.0)


def _state(mix, seed=1, **kw):
    p, _, geo = spatial.canonical(mix, **kw)
    return spatial.State(p, geo, np.random.SeedSequence(seed).generate_state(4, np.uint64),
                         np.random.SeedSequence(seed + 1).generate_state(4, np.uint64)), p, geo


def _energy(s):
    m = np.where(np.arange(s.v.shape[0]) < s.N1, s.geo["masses"][0], s.geo["masses"][1])
    return math.fsum((0.5 * m * (s.v * s.v).sum(1)).tolist()), m


def test_periodic_box_keeps_every_particle_and_the_momentum_to_rounding():
    s, p, geo = _state(Mixture.common(0.5, 0.2, 0.5, 0.6), n_particles=3000, box_length=20.0)
    _, m = _energy(s)
    P0 = (m[:, None] * s.v).sum(0)
    scale = (m[:, None] * np.abs(s.v)).sum()
    for _ in range(20):
        s.advance(25)
        assert np.all((s.x >= 0) & (s.x < p["box_length"]))
        assert s.cnt.sum() == 3000 and s.cnt[0::2].sum() == s.N1
        assert np.all(np.abs((m[:, None] * s.v).sum(0) - P0) < 1e-12 * scale)
    assert s.counters[0] > 10 * 3000


@pytest.mark.parametrize("cell_fraction, n", [(0.25, 8000), (1.0, 8000), (0.25, 40000)])
def test_cell_collision_rate_is_the_boltzmann_rate_of_an_elastic_maxwellian_gas(cell_fraction, n):
    """nu = n sigma beta_d <|g|> per particle for equal masses and diameters (4 sqrt(pi T) / 2 in
    d = 2 with n = sigma = m = 1) at any occupancy of the cells: 12 to 60 particles per cell.
    (A time counter carried between steps gave 8 % too few collisions at 12 per cell.)"""
    mix = Mixture(1.0, 1.0, 0.5, 1.0, 1.0, 1.0)
    s, p, geo = _state(mix, n_particles=n, box_length=60.0, delta=0.0, initial_temperature=0.5,
                       cell_fraction=cell_fraction)
    s.advance(50)
    c0, t0 = s.counters[0], s.time
    row = np.zeros(HK.N_COLS)
    HK.moments(s.v, s.N1, geo["masses"], row)
    T = 0.5 * (row[HK.COL_T1] + row[HK.COL_T2])          # the sample's own temperature
    s.advance(400)
    n_coll = s.counters[0] - c0
    nu = 2 * n_coll / n / (s.time - t0)
    expected = 2.0 * math.sqrt(2 * T * 2) * math.sqrt(math.pi) / 2   # beta_2 <|g|>, m = 1
    assert abs(nu / expected - 1) < 6 / math.sqrt(n_coll) + 2e-3, (nu, expected)


def test_elastic_gas_keeps_its_energy_and_a_maxwellian():
    s, p, geo = _state(ELASTIC, n_particles=3000, box_length=20.0, delta=0.0,
                       initial_temperature=1.0)
    E0, _ = _energy(s)
    s.advance(1000)
    assert _energy(s)[0] == pytest.approx(E0, rel=1e-12)
    res = spatial.simulate_periodic(ELASTIC, delta=0.0, initial_temperature=1.0,
                                    n_particles=4000, box_length=30.0, n_replicas=4,
                                    run_time=40, relax_time=2.0, seed=3)
    fam = CheckFamily()
    for q in ("a2_1", "a2_2"):
        fam.add("Maxwellian: a2 = 0", q, res.means[q], res.stderrs[q], res.dof)
    fam.add("equal temperatures", "T1/T2", res.means["T1_over_T2"], res.stderrs["T1_over_T2"],
            res.dof, 1.0)
    assert fam.verdict().passed, fam.text()
    assert max(res.stderrs["a2_1"], res.stderrs["a2_2"]) < 0.01


def test_elastic_gas_has_the_ideal_gas_structure_factor():
    """S_nn(q) = 1, S_11 = x1, S_22 = x2, S_12 = 0 (independent uniform positions)."""
    x1 = 0.4
    res = spatial.simulate_periodic(ELASTIC, delta=0.0, initial_temperature=1.0,
                                    n_particles=3000, box_length=40.0, n_replicas=8,
                                    run_time=150, sample_every=1.0, relax_time=2.0,
                                    structure_modes=(1, 2, 4), seed=4)
    S = res.extra["structure"]
    fam = CheckFamily()
    for key, want in (("S_nn", 1.0), ("S_11", x1), ("S_22", 1 - x1), ("S_12", 0.0)):
        for m, val, se in zip(S["modes"], S[key], S[key + "_se"]):
            fam.add("ideal-gas structure factor", f"{key} m={m}", val, se, res.dof, want)
    assert fam.verdict().passed, fam.text()
    assert max(S["S_nn_se"]) < 0.15


@pytest.mark.slow
def test_periodic_box_reproduces_the_homogeneous_engines_hss():
    """The spatially resolved HSS (local collisions in cells) equals the homogeneous engine's
    (an independent code path) within the errors: T1/T2 and Delta* of the Fig. 2 mixture."""
    mix = Mixture.common(0.5, 0.2, 0.5, 0.5)
    sp = spatial.simulate_periodic(mix, n_particles=20000, box_length=40.0, n_replicas=6,
                                   run_time=60, seed=11)
    ho = simulate_hss(mix, n_particles=20000, n_replicas=6, n_collisions_per_particle=150,
                      seed=12)
    fam = CheckFamily()
    for q in ("T1_over_T2", "delta_star", "a2_1", "a2_2"):
        fam.add("spatial = homogeneous", q, sp.means[q], sp.stderrs[q], sp.dof, ho.means[q],
                ho.stderrs[q], ho.dof)
    assert fam.verdict().passed, fam.text()
    assert sp.stderrs["delta_star"] / sp.means["delta_star"] < 3e-4


def test_specular_walls_conserve_the_energy_of_an_elastic_gas():
    s, p, geo = _state(ELASTIC, n_particles=2000, box_length=15.0, delta=0.0,
                       initial_temperature=1.0, boundaries=("specular", "specular"))
    E0, _ = _energy(s)
    s.advance(500)
    E1, _ = _energy(s)
    assert E1 == pytest.approx(E0, rel=1e-12)
    assert np.all((s.x >= 0) & (s.x <= p["box_length"]))
    assert s.wall_stats[:, 0].sum() > 100


def test_thermal_walls_bring_an_elastic_gas_to_the_wall_temperature():
    s, p, geo = _state(ELASTIC, n_particles=3000, box_length=10.0, delta=0.0,
                       initial_temperature=1.0, boundaries=("thermal", "thermal"),
                       wall_temperatures=(2.5, 2.5))
    s.advance(3000)
    Ts = []
    row = np.zeros(HK.N_COLS)
    for _ in range(60):
        s.advance(20)
        HK.moments(s.v, s.N1, geo["masses"], row)
        Ts.append(0.4 * row[HK.COL_T1] + 0.6 * row[HK.COL_T2])
    T = st.mean(Ts)
    assert T == pytest.approx(2.5, rel=0.03), T


@pytest.mark.slow
def test_elastic_gas_under_gravity_between_specular_walls_follows_the_barometric_law():
    """n_i(x) ~ exp(m_i g x / T) for each species in equilibrium (elastic, Delta = 0): the
    log-density slopes of 4 independent columns against m_i g/T with T the column's own
    temperature (falling particles heat the gas: T rises from 1 to 1.125 here)."""
    mix = Mixture(3.0, 1.0, 0.5, 1.0, 1.0, 1.0)
    g = -0.15
    fam = CheckFamily()
    slopes, wants = [], []
    row = np.zeros(HK.N_COLS)
    for rep in range(4):
        s, p, geo = _state(mix, n_particles=6000, box_length=8.0, delta=0.0,
                           initial_temperature=1.0, boundaries=("specular", "specular"),
                           gravity=g, seed=21 + 10 * rep)
        s.advance(6000)                    # several diffusion times L^2/D of the species
        h = np.zeros((2, 8))
        Ts = []
        for _ in range(200):
            s.advance(10)
            for sp_, sl in ((0, slice(0, s.N1)), (1, slice(s.N1, None))):
                h[sp_] += np.histogram(s.x[sl], bins=8, range=(0, p["box_length"]))[0]
            HK.moments(s.v, s.N1, geo["masses"], row)
            Ts.append(0.5 * (row[HK.COL_T1] + row[HK.COL_T2]))
        T = st.mean(Ts)
        xc = (np.arange(8) + 0.5) * p["box_length"] / 8
        slopes.append([np.polyfit(xc, np.log(h[i]), 1)[0] / (m * g / T)
                       for i, m in enumerate(geo["masses"])])
    slopes = np.array(slopes)                  # slope / (m g / T), 1 if barometric
    for i in range(2):
        m_, se_, dof_ = st.replica_mean_se(slopes[:, i])
        fam.add("barometric law", f"species {i + 1}", m_, se_, dof_, 1.0)
        assert se_ < 0.05
    assert fam.verdict().passed, (fam.text(), slopes)


@pytest.mark.parametrize("kw, name", [
    (dict(cell_fraction=0.0), "cell_fraction"),
    (dict(cell_fraction=1.5), "cell_fraction"),
    (dict(dt_fraction=2.0), "dt_fraction"),
    (dict(box_length=0.2), "box_length"),
    (dict(boundaries=("periodic", "specular")), "boundaries"),
    (dict(boundaries=("thermal", "thermal"), wall_temperatures=(-1.0, 1.0)), "wall_temperatures"),
    (dict(boundaries=("thermal", "specular")), "wall_temperatures"),
    (dict(gravity=-1.0), "gravity"),
    (dict(n_particles=50, box_length=500.0), "n_particles"),
    (dict(run_time=0.0), "run_time"),
])
def test_bad_input_is_refused_naming_the_parameter(kw, name):
    with pytest.raises(ValueError, match=name):
        spatial.canonical(Mixture.common(0.5, 0.2, 0.5, 0.6), **{"n_particles": 1000, **kw})


def test_modes_bad_input_is_refused_naming_the_parameter():
    mix = Mixture.common(1.0, 1.0, 0.5, 0.5)
    for kw, name in ((dict(modes=()), "modes"), (dict(modes=(1, 1)), "modes"),
                     (dict(kinds=("n1", "rho")), "kinds"), (dict(amplitude=0.9), "amplitude"),
                     (dict(k_min=-0.1), "k_min")):
        with pytest.raises(ValueError, match=name):
            spatial.modes_parameters(mix, n_particles=4000, **kw)


def test_response_fit_recovers_known_modes_from_noisy_synthetic_data():
    """R(t) = exp(M t) A + noise with a known M (a heat-like fast mode, a diffusive one and a
    damped sound pair): the fitted eigenvalues are within their errors over 40 noise draws (the
    scatter of the fits sets the errors)."""
    rng = np.random.default_rng(5)
    ev_true = np.array([-0.6, -0.01, -0.02 + 0.15j, -0.02 - 0.15j])
    V = rng.normal(size=(4, 4)) + 0.5 * np.eye(4)
    D = np.zeros((4, 4))
    D[0, 0], D[1, 1] = ev_true[0].real, ev_true[1].real
    D[2:, 2:] = [[-0.02, 0.15], [-0.15, -0.02]]
    M = V @ D @ np.linalg.inv(V)
    A = rng.normal(size=(4, 4))
    t = np.concatenate([np.arange(0, 6.4, 0.1), np.geomspace(6.5, 60, 40)])
    clean = np.array([linalg.expm(M * ti) @ A for ti in t])
    start, n_pairs = modes._start_from(ev_true * 1.3)
    fits = []
    for _ in range(40):
        noisy = clean + 0.01 * rng.normal(size=clean.shape)
        ev, _, _ = modes.fit_response(t, noisy, 0.0, start, n_pairs)
        fits.append(modes.match_modes(ev, ev_true))
    fits = np.array(fits)
    for part in (np.real, np.imag):
        x = part(fits)
        mean, sd = x.mean(0), x.std(0, ddof=1)
        se = sd / math.sqrt(len(x))
        assert np.all(np.abs(mean - part(ev_true)) < 5 * se + 1e-12), (part, mean, se)
    assert np.real(fits[:, 0]).std() < 0.05 and np.real(fits[:, 1]).std() < 0.002


@pytest.mark.slow
def test_jackknife_errors_of_the_modes_match_the_seed_to_seed_spread():
    """16 independent runs (seeds) of a cheap modes point (monodisperse gas, k = 0.4, N = 2000,
    8 replicas each): the scatter of the fitted rates over seeds matches their reported
    jackknife errors (ratio of standard deviations in the F(15, 16 x 7) range at a family-wise
    1e-6; the jackknife SE^2 is treated like a replica variance on R - 1 degrees of freedom)."""
    from deltamix import stability
    mix = Mixture.common(1.0, 1.0, 0.5, 0.5)
    k = np.array([0.4])
    ref = stability.modes_for_mixture(mix, k).longitudinal
    est = {q: ([], []) for q in ("heat", "diffusion", "sound Re", "sound Im", "transverse")}
    for seed in range(16):
        r = spatial.simulate_modes(mix, n_particles=2000, k_min=0.4, modes=(1,), amplitude=0.15,
                                   n_replicas=8, run_time=20, seed=500 + seed)
        m = modes.measure_modes(r, reference=ref)
        j = 0
        for q, val, se in (("heat", m.longitudinal[j, 0].real, m.longitudinal_se[j, 0].real),
                           ("diffusion", m.longitudinal[j, 1].real, m.longitudinal_se[j, 1].real),
                           ("sound Re", m.longitudinal[j, 2].real, m.longitudinal_se[j, 2].real),
                           ("sound Im", abs(m.longitudinal[j, 2].imag), m.longitudinal_se[j, 2].imag),
                           ("transverse", m.transverse[j], m.transverse_se[j])):
            est[q][0].append(val)
            est[q][1].append(se)
    ps, ratios = [], {}
    for q, (vals, ses) in est.items():
        ratio, p = st.variance_ratio_test(vals, ses, 7)
        ratios[q] = ratio
        ps.append(p)
    v = st.judge(ps, labels=list(est))
    print("seed-to-seed / jackknife ratios:", {q: round(r, 3) for q, r in ratios.items()})
    assert v.passed, (v.text(), ratios)


def test_theory_modes_at_the_sonine_hss_use_its_state_and_differ_from_the_maxwellian_modes():
    """``modes.theory_modes``: hss="maxwellian" is ``stability.modes_for_mixture`` bit for bit;
    hss="sonine" equals the modes of the float coefficients at the float Sonine HSS (the mp state
    rounded to floats agrees with it to >= 12 digits) and, for the Fig. 2 mixture, where T1/T2
    moves by about 1 %, its heat-mode and sound-damping rates differ from the Maxwellian ones by
    far more than that agreement."""
    from deltamix import stability
    from deltamix.transport import coefficients
    dm = modes
    mix = Mixture(0.5, 0.2, 0.5, 0.5, 0.5, 0.5)
    k = np.array([0.1, 0.3, 0.6])
    mx = stability.modes_for_mixture(mix, k, variant="derived", heat_flux="paper")
    assert np.array_equal(dm.theory_modes(mix, k).longitudinal, mx.longitudinal)
    for hf in ("paper", "sonine"):
        got = dm.theory_modes(mix, k, heat_flux=hf, hss="sonine")
        ref = stability.modes_for_mixture(mix, k, variant="derived",
                                          coeffs=coefficients(mix, hss="sonine", heat_flux=hf))
        np.testing.assert_allclose(got.longitudinal, ref.longitudinal, rtol=1e-10, atol=1e-13)
        np.testing.assert_allclose(got.transverse, ref.transverse, rtol=1e-10)
    son = dm.theory_modes(mix, k, hss="sonine")
    assert np.all(np.abs(son.longitudinal[:, 0].real / mx.longitudinal[:, 0].real - 1) > 1e-3)
    assert np.all(np.abs(son.longitudinal[:, 2].real / mx.longitudinal[:, 2].real - 1) > 1e-3)
