"""Linear stability of the HSS (Sec. III, Appendix B): matrices, modes, small-k expansion.

Coefficients are random synthetic values with the physical signs (B < 0, D* > 0, eta* > 0;
A, D_p*, D_T*, heat-flux coefficients, zeta_U of either sign), seeded.
"""
import numpy as np
import pytest

from deltamix import stability as st

KEYS = ("mu", "x1", "d", "A", "B", "D", "D_p", "D_T", "D_pp", "L", "lam", "eta", "zeta_U")


def random_params(rng, shape=(), d=None):
    p = dict(mu=rng.uniform(0.2, 5.0, shape), x1=rng.uniform(0.05, 0.95, shape),
             d=np.full(shape, 2.0) if d is None else np.full(shape, float(d)),
             A=rng.normal(0, 1.0, shape), B=-rng.uniform(0.1, 2.0, shape),
             D=rng.uniform(0.1, 3.0, shape), D_p=rng.normal(0, 0.5, shape),
             D_T=rng.normal(0, 0.5, shape), D_pp=rng.normal(0, 0.5, shape),
             L=rng.normal(0, 0.5, shape), lam=rng.normal(0, 0.5, shape),
             eta=rng.uniform(0.1, 3.0, shape), zeta_U=rng.normal(0, 0.3, shape))
    if d is None:
        p["d"] = rng.choice([2.0, 3.0], size=shape) if shape else np.float64(rng.choice([2.0, 3.0]))
    return p


def at(p, i):
    return {key: np.asarray(v)[i] for key, v in p.items()}


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)


@pytest.mark.parametrize("variant", ["derived", "printed"])
def test_eigenvalues_at_k0_are_0_0_0_B(rng, variant):
    p = random_params(rng, (50,))
    M = st.longitudinal_matrices(**p, variant=variant)
    s = st.longitudinal_modes(np.array([0.0]), *M)[:, 0, :]
    assert np.allclose(s[:, 0], p["B"], rtol=0, atol=1e-14)
    assert np.abs(s[:, 1:]).max() < 1e-14


@pytest.mark.parametrize("variant", ["derived", "printed"])
def test_small_k_expansion_matches_eigenvalues_with_error_of_order_k3(rng, variant):
    """|s_n(k) - (s0 + k s1 + k^2 s2)| scales as k^3 for the sound modes; the heat and
    diffusive modes are even in k (the spectrum of M(-k) equals that of M(k)), so theirs
    scales as k^4."""
    p = random_params(rng, (40,))
    M = st.longitudinal_matrices(**p, variant=variant)
    sk = st.small_k_coefficients(**p, source=variant)
    k = 1e-3 * 2.0 ** np.arange(4)
    err = np.abs(st.longitudinal_modes(k, *M) - sk.evaluate(k))       # (40, 4 k, 4 modes)
    slope = np.log2(err[:, 1:, :] / err[:, :-1, :])
    assert slope[:, :, 2:].min() > 2.9 and slope[:, :, 2:].max() < 3.1
    assert slope[:, 1:, :2].min() > 3.85 and slope[:, 1:, :2].max() < 4.15


def test_appendix_b_formulas_b2_b8_b10_b11_equal_perturbation_theory_for_any_structured_matrices(rng):
    """Appendix B's closed forms are right as formulas: for random matrices with the sparsity
    pattern of 2.6-2.8 (not only the physical ones) they equal Kato perturbation theory."""
    n = 200
    M0 = np.zeros((n, 4, 4)); M1 = np.zeros((n, 4, 4)); M2 = np.zeros((n, 4, 4))
    A, B = rng.normal(size=n), -rng.uniform(0.1, 3, n)
    M0[:, 1, 0] = M0[:, 2, 0] = -A
    M0[:, 1, 1] = M0[:, 2, 1] = B
    M1[:, 1, 3], M1[:, 2, 3] = rng.normal(size=n), rng.normal(size=n)
    M1[:, 3, 2] = -np.sign(M1[:, 1, 3] - M1[:, 2, 3]) * rng.uniform(0.1, 2, n)   # sound: s1^2 < 0
    M2[:, :3, :3] = rng.normal(size=(n, 3, 3))
    M2[:, 3, 3] = rng.normal(size=n)
    a = st.appendix_b_formulas(M0, M1, M2)
    b = st.small_k_from_matrices(M0, M1, M2)
    for x, y in zip(a, b):
        assert np.allclose(x, y, rtol=1e-11, atol=1e-12)


def test_appendix_b_as_printed_misses_half_of_sound_damping_change_through_b12_M44(rng):
    """With b12's M44 (twice 2.8's) the expansion of the printed matrices is only O(k^2)
    accurate for the sound modes, the error being exactly (M44_b12 - M44_2.8)/2 k^2."""
    p = random_params(rng, (20,))
    M = st.longitudinal_matrices(**p, variant="printed")
    pert = st.small_k_coefficients(**p, source="printed")
    appb = st.small_k_coefficients(**p, source="appendix_b")
    mu, x1, d, eta = p["mu"], p["x1"], p["d"], p["eta"]
    dM44 = -(1 + mu) / (mu * x1 + 1 - x1) * (d - 1) / d * eta - M[2][:, 3, 3]
    assert np.allclose(appb.s2[:, :2], pert.s2[:, :2], rtol=1e-12, atol=1e-14)
    assert np.allclose(appb.s2[:, 2:] - pert.s2[:, 2:], (dM44 / 2)[:, None], rtol=1e-12, atol=1e-14)
    assert np.allclose(appb.s0, pert.s0) and np.allclose(appb.s1, pert.s1, atol=1e-14)


def test_printed_heat_flux_factor_changes_only_the_heat_mode_damping(rng):
    """Printed -(2/d) vs derived -(1/d) heat-flux entries: only s1^(2) changes, by -(L*+lambda*)/d
    (the sound damping contains M33 - M23, where the heat-flux parts cancel)."""
    p = random_params(rng, (30,))
    der = st.small_k_coefficients(**p, source="derived")
    pri = st.small_k_coefficients(**p, source="printed")
    assert np.allclose(pri.s2[:, 0] - der.s2[:, 0], -(p["L"] + p["lam"]) / p["d"], rtol=1e-11, atol=1e-13)
    assert np.allclose(pri.s2[:, 1:], der.s2[:, 1:], rtol=1e-11, atol=1e-13)


def test_sound_speed_is_c_of_b7_1(rng):
    """s_{3,4}^(1) = +- i c with c = sqrt((1+mu)/(4(mu x1 + x2))) (Eq. b7.1), independent of zeta_U."""
    p = random_params(rng, (30,))
    sk = st.small_k_coefficients(**p)
    c = np.sqrt((1 + p["mu"]) / (4 * (p["mu"] * p["x1"] + 1 - p["x1"])))
    assert np.allclose(sk.s1[:, 2], 1j * c, rtol=1e-13) and np.allclose(sk.s1[:, 3], -1j * c, rtol=1e-13)
    assert np.allclose(sk.s1[:, :2], 0, atol=1e-13)


def test_b8_sign_argument_needs_A_DT_nonpositive_not_A_negative(rng):
    """s2^(2) = -(mu x1+x2)/(4 mu12) [D* + A D_T*/(x1 B)]: its sign is set by the label-invariant
    product A D_T*, not by the sign of A (which flips under 1 <-> 2). A D_T* > x1 |B| D*
    makes the diffusive mode grow at small k even with B < 0 and D* > 0."""
    p = random_params(rng)
    p.update(A=2.0, D_T=1.0, B=-0.5, D=0.3, x1=0.4)
    sk = st.small_k_coefficients(**p)
    mu, x1 = p["mu"], p["x1"]
    expected = -(mu * x1 + 1 - x1) * (1 + mu) / (4 * mu) * (p["D"] + p["A"] * p["D_T"] / (x1 * p["B"]))
    assert np.isclose(sk.s2[1].real, expected, rtol=1e-12)
    assert sk.s2[1].real > 0
    s = st.longitudinal_modes(np.array([0.01]), *st.longitudinal_matrices(**p))[0]
    assert s[1].real > 0 and abs(s[1].imag) < 1e-12
    # same mixture relabelled: A -> -(x2/x1) A and D_T* -> -D_T*, s2^(2) unchanged
    q = relabelled(p)
    assert np.sign(q["A"]) != np.sign(p["A"])
    assert np.isclose(st.small_k_coefficients(**q).s2[1].real, sk.s2[1].real, rtol=1e-12)


def relabelled(p):
    """Species 1 <-> 2: mu -> 1/mu, x1 -> x2, rho -> -(x1/x2) rho, so A -> -(x2/x1) A;
    D_p*, D_T*, D''* change sign; B, D*, L*, lambda*, eta*, zeta_U are invariant."""
    q = dict(p)
    q.update(mu=1 / p["mu"], x1=1 - p["x1"], A=-(1 - p["x1"]) / p["x1"] * p["A"],
             D_p=-p["D_p"], D_T=-p["D_T"], D_pp=-p["D_pp"])
    return q


@pytest.mark.parametrize("variant", ["derived", "printed"])
def test_spectrum_is_invariant_under_relabelling_species(rng, variant):
    p = random_params(rng, (25,))
    k = np.linspace(0, 3, 31)
    s = st.longitudinal_modes(k, *st.longitudinal_matrices(**p, variant=variant))
    t = st.longitudinal_modes(k, *st.longitudinal_matrices(**relabelled(p), variant=variant))
    assert np.allclose(s, t, rtol=1e-9, atol=1e-11)      # same branches, not just the same sets


@pytest.mark.parametrize("d", [2, 3])
def test_longitudinal_to_transverse_viscous_damping_ratio_is_2_dminus1_over_d(rng, d):
    p = random_params(rng, (20,), d=d)
    for variant in ("derived", "printed"):
        M2 = st.longitudinal_matrices(**p, variant=variant)[2]
        ratio = -M2[:, 3, 3] / st.transverse_coefficient(p["mu"], p["x1"], p["eta"])
        assert np.allclose(ratio, 2 * (d - 1) / d, rtol=1e-14)
    # Appendix B's b12 value of M44 would give twice that
    M2b = st.appendix_b_matrices(**p)[2]
    ratio_b = -M2b[:, 3, 3] / st.transverse_coefficient(p["mu"], p["x1"], p["eta"])
    assert np.allclose(ratio_b, 4 * (d - 1) / d, rtol=1e-14)


def test_transverse_mode_decays_as_eq_2_4(rng):
    mu, x1, eta = 2.0, 0.3, 1.7
    k = np.array([0.0, 0.5, 2.0])
    expected = -(1 + mu) / (4 * (0.7 + mu * 0.3)) * eta * k ** 2
    assert np.allclose(st.transverse_mode(k, mu, x1, eta), expected, rtol=1e-15)
    assert st.transverse_mode(k[:, None], np.array([1.0, 2.0]), x1, eta).shape == (3, 2)


def test_mechanically_equivalent_particles_have_an_exactly_diffusive_concentration_mode(rng):
    """mu = 1, A = D_p* = D_T* = D''* = L* = lambda* = 0: rho decouples, s2 = -(D*/2) k^2
    at every k, and the other three are the monocomponent modes."""
    p = random_params(rng, (10,))
    p.update(mu=np.ones(10), A=np.zeros(10), D_p=np.zeros(10), D_T=np.zeros(10),
             D_pp=np.zeros(10), L=np.zeros(10), lam=np.zeros(10))
    k = np.linspace(0, 4, 41)
    s = st.longitudinal_modes(k, *st.longitudinal_matrices(**p))
    assert np.allclose(s[..., 1], -(p["D"] / 2)[:, None] * k ** 2, rtol=1e-10, atol=1e-13)


def test_fourier_sign_convention_does_not_change_the_spectrum(rng):
    """exp(+i k.l) instead of 2.3.1's exp(-i k.l) flips M1 -> -M1, a similarity
    (w_par -> -w_par): the spectrum, and so every branch, is the same."""
    p = random_params(rng, (15,))
    M0, M1, M2 = st.longitudinal_matrices(**p)
    k = np.linspace(0, 2, 21)
    s = st.longitudinal_modes(k, M0, M1, M2)
    t = st.longitudinal_modes(k, M0, -M1, M2)
    assert np.allclose(s, t, rtol=1e-10, atol=1e-12)


def _step_bound(Ma, Mb):
    """Rigorous bound on the largest branch jump between two matrices' spectra under a
    minimum-sum-of-squares assignment: 2 x the optimal matching distance, itself at most
    min{(2n-1) cond(V) |E|  (A diagonalisable, Bauer-Fike + continuity),
        4 2^(-1/n) (|A| + |B|)^(1-1/n) |E|^(1/n)  (Bhatia-Elsner-Krause)}, n = 4."""
    E = np.linalg.norm(Mb - Ma, 2)
    conds = []
    for X in (Ma, Mb):
        _, V = np.linalg.eig(X)
        conds.append(np.linalg.cond(V))
    bf = 7 * min(conds) * E
    bek = 4 * 2 ** -0.25 * (np.linalg.norm(Ma, 2) + np.linalg.norm(Mb, 2)) ** 0.75 * E ** 0.25
    return 2 * min(bf, bek)


def test_branch_sorting_is_continuous_and_does_not_depend_on_the_grid(rng):
    p = random_params(rng, (6,))
    M0, M1, M2 = st.longitudinal_matrices(**p)
    k = np.linspace(0, 1.5, 151)
    s = st.longitudinal_modes(k, M0, M1, M2)
    for i in range(6):
        jumps = np.abs(np.diff(s[i], axis=0)).max(axis=-1)
        Mk = M0[i] + 1j * k[:, None, None] * M1[i] + k[:, None, None] ** 2 * M2[i]
        bounds = np.array([_step_bound(Mk[j], Mk[j + 1]) for j in range(k.size - 1)])
        assert np.all(jumps <= bounds), i
    # coarse grid = fine grid restricted to the coarse points (branches are grid-independent)
    kf = np.linspace(0, 1.5, 601)
    sf = st.longitudinal_modes(kf, M0, M1, M2)
    assert np.allclose(sf[:, ::4, :], s, rtol=0, atol=1e-12)
    # and the labels at small k are Appendix B's
    assert np.allclose(s[:, 0, 0], p["B"])
    assert np.all(s[:, 1, 2].imag > 0) and np.all(s[:, 1, 3].imag < 0)
    assert np.all(np.abs(s[:, 1, 1]) < np.abs(s[:, 1, 2]))


def test_branches_are_in_the_users_k_order(rng):
    p = random_params(rng)
    M = st.longitudinal_matrices(**p)
    k = np.array([0.8, 0.0, 0.3, 0.3, 1.2])
    s = st.longitudinal_modes(k, *M)
    order = np.argsort(k, kind="stable")
    assert np.allclose(s[order], st.longitudinal_modes(k[order], *M), rtol=0, atol=1e-13)


def test_vectorised_calls_agree_with_pointwise_calls(rng):
    p = random_params(rng, (3, 4))
    k = np.linspace(0, 2, 41)
    M = st.longitudinal_matrices(**p)
    s = st.longitudinal_modes(k, *M)
    sk = st.small_k_coefficients(**p)
    ab = st.small_k_coefficients(**p, source="appendix_b")
    assert s.shape == (3, 4, 41, 4) and sk.s2.shape == (3, 4, 4)
    for i in range(3):
        for j in range(4):
            q = at(p, (i, j))
            Mq = st.longitudinal_matrices(**q)
            for a, b in zip(Mq, M):
                assert np.array_equal(a, b[i, j])
            assert np.allclose(st.longitudinal_modes(k, *Mq), s[i, j], rtol=0, atol=1e-13)
            for a, b in zip(st.small_k_coefficients(**q), sk):
                assert np.allclose(a, b[i, j], rtol=1e-13, atol=1e-15)
            for a, b in zip(st.small_k_coefficients(**q, source="appendix_b"), ab):
                assert np.allclose(a, b[i, j], rtol=1e-13, atol=1e-15)
    # broadcasting a scalar against an array
    q = at(p, (0, 0))
    q["eta"] = np.array([q["eta"], 2 * q["eta"]])
    assert st.longitudinal_matrices(**q)[2].shape == (2, 4, 4)


@pytest.mark.parametrize("bad, match", [
    (dict(mu=0.0), "mu"), (dict(mu=-1.0), "mu"), (dict(x1=0.0), "x1"), (dict(x1=1.0), "x1"),
    (dict(d=0.5), "d"), (dict(eta=np.nan), "eta"), (dict(B=np.inf), "B")])
def test_bad_parameters_raise_value_error_naming_the_parameter(rng, bad, match):
    p = random_params(rng)
    p.update(bad)
    with pytest.raises(ValueError, match=match):
        st.longitudinal_matrices(**p)


def test_bad_k_and_variant_raise_value_error(rng):
    M = st.longitudinal_matrices(**random_params(rng))
    with pytest.raises(ValueError, match="k"):
        st.longitudinal_modes(np.array([-0.1, 0.2]), *M)
    with pytest.raises(ValueError, match="variant"):
        st.longitudinal_matrices(**random_params(rng), variant="typo")
    with pytest.raises(ValueError, match="source"):
        st.small_k_coefficients(**random_params(rng), source="typo")
    p = random_params(rng)
    p["B"] = 0.0
    with pytest.raises(ValueError, match="B"):
        st.small_k_coefficients(**p)


# ---------------------------------------------------------------------------------------------
# with the real coefficients (deltamix.transport)
# ---------------------------------------------------------------------------------------------
def test_modes_for_mixture_are_invariant_under_relabelling_the_species():
    """The whole chain (HSS, transport coefficients, matrices, branches) is label-independent."""
    from deltamix import Mixture, relabel
    mix = Mixture([0.5, 4.0, 1.0], [0.2, 2.0, 1.0], [0.5, 0.5, 0.2], [0.5, 0.5, 0.5],
                  [0.5, 0.5, 0.9], [0.5, 0.5, 0.7], dim=2)
    k = np.linspace(0, 1.0, 21)
    a = st.modes_for_mixture(mix, k)
    b = st.modes_for_mixture(relabel(mix), k)
    assert a.longitudinal.shape == (3, 21, 4) and a.transverse.shape == (3, 21)
    assert np.allclose(a.longitudinal, b.longitudinal, rtol=1e-8, atol=1e-10)
    assert np.allclose(a.transverse, b.transverse, rtol=1e-10, atol=1e-14)
    assert np.allclose(a.longitudinal[:, 0, 0], a.coefficients.B, rtol=1e-12)


def test_modes_for_mixture_mechanically_equivalent_limit_has_diffusive_mode_minus_D_k2_over_2():
    from deltamix import Mixture
    mix = Mixture.common(1.0, 1.0, 0.3, 0.7, dim=2)
    k = np.linspace(0, 1.5, 16)
    m = st.modes_for_mixture(mix, k)
    D = float(m.coefficients.D)
    assert abs(float(m.coefficients.A)) < 1e-10
    assert np.allclose(m.longitudinal[:, 1], -0.5 * D * k ** 2, rtol=1e-8, atol=1e-12)
    assert np.allclose(m.transverse, st.transverse_mode(k, 1.0, 0.3, m.coefficients.eta), rtol=1e-14)


def test_modes_with_the_sonine_heat_flux_use_its_coefficients_and_refuse_mismatched_ones():
    from deltamix import Mixture
    from deltamix.stability import modes_for_mixture
    from deltamix.transport import coefficients
    mix = Mixture.common(0.5, 0.2, 0.5, 0.5)
    k = np.array([0.0, 0.2, 0.5])
    a = modes_for_mixture(mix, k, heat_flux="sonine")
    assert a.coefficients.heat_flux == "sonine"
    b = modes_for_mixture(mix, k, coeffs=coefficients(mix, heat_flux="sonine"))
    assert np.array_equal(a.longitudinal, b.longitudinal)
    p = modes_for_mixture(mix, k)
    assert p.coefficients.heat_flux == "paper"
    # conduction damps the heat mode: its k^2 coefficient contains -(L* + lambda*)/d; the diffusive
    # mode, whose k^2 coefficient has no heat-flux coefficient, hardly moves
    assert np.all(a.longitudinal[1:, 0].real < p.longitudinal[1:, 0].real)
    assert a.longitudinal[1, 1] == pytest.approx(p.longitudinal[1, 1], rel=0.01)
    with pytest.raises(ValueError, match="heat_flux='paper'.*'sonine'"):
        modes_for_mixture(mix, k, coeffs=coefficients(mix, heat_flux="sonine"), heat_flux="paper")


def test_growth_scan_finds_the_known_finite_k_instability_and_none_for_the_fig2_mixture():
    from deltamix import Mixture
    from deltamix.stability import growth_scan
    mix = Mixture.common(np.array([0.25, 0.5]), np.array([2.0, 0.2]), np.array([0.9, 0.5]), np.array([0.1, 0.5]))
    k = np.linspace(0.01, 2.0, 200)
    r = growth_scan(mix, k)
    assert r.max_growth[0] > 0 and 0.6 < r.k_onset[0] < 0.8          # findings entry 10: unstable from k ~ 0.72
    assert r.max_growth[1] < 0 and np.isnan(r.k_onset[1])
    with pytest.raises(ValueError, match="k must be"):
        growth_scan(mix, np.array([0.0, 1.0]))


def test_viscosity_from_the_transverse_coefficient_inverts_eq_2_3_2():
    from deltamix.stability import transverse_coefficient, viscosity_from_transverse_coefficient
    mu = np.array([0.25, 1.0, 4.0])[:, None]
    x1 = np.array([0.1, 0.5, 0.9])[None, :]
    eta = 0.4
    c = transverse_coefficient(mu, x1, eta)
    assert np.allclose(viscosity_from_transverse_coefficient(mu, x1, c), eta, rtol=1e-15, atol=0)
    # mechanically equivalent species: s_perp = -(eta*/2) k^2, so eta* = 2 c_perp
    assert viscosity_from_transverse_coefficient(1.0, 0.3, 0.21) == pytest.approx(0.42, rel=1e-15)
    with pytest.raises(ValueError, match="x1"):
        viscosity_from_transverse_coefficient(1.0, 1.0, 0.2)
    with pytest.raises(ValueError, match="c_perp"):
        viscosity_from_transverse_coefficient(1.0, 0.5, np.nan)


@pytest.mark.parametrize("dim", [2, 3])
def test_growth_scan_screen_gives_the_lapack_floats_of_the_brute_force_scan(dim):
    """growth_scan screens M(k) with characteristic-polynomial roots and calls LAPACK only where
    the screen cannot decide; its results must be the very floats of LAPACK on every point."""
    from deltamix.segregation import mixture_grid
    from deltamix.transport import coefficients
    rng = np.random.default_rng(15 + dim)
    n = 150
    mix = mixture_grid(dict(mass_ratio=10 ** rng.uniform(-1, 1, n), diameter_ratio=10 ** rng.uniform(-0.7, 0.7, n),
                            x1=rng.uniform(0.05, 0.95, n), alpha=rng.uniform(0.05, 1.0, n)), dim=dim)
    k = np.linspace(0.05, 5.0, 60)
    for hf in ("paper", "sonine"):
        co = coefficients(mix, heat_flux=hf, errors="mask")
        for variant in ("derived", "printed"):
            Ms = st._matrices_of(mix, co, variant)
            brute = st._eigvals(k, *Ms).real.max(axis=-1)
            # tol at a brute-force value: the threshold decision is a tie there
            for tol in (1e-12, float(np.sort(brute.ravel())[-n])):
                r = st.growth_scan(mix, k, variant=variant, coeffs=co, tol=tol)
                assert np.array_equal(r.max_growth, brute.max(axis=-1))
                assert np.array_equal(r.k_max_growth, k[np.argmax(brute, axis=-1)])
                grow = brute > tol
                assert np.array_equal(r.k_onset, np.where(grow.any(-1), k[np.argmax(grow, -1)], np.nan),
                                      equal_nan=True)


def test_quartic_roots_are_the_eigenvalues_to_screen_accuracy():
    rng = np.random.default_rng(7)
    M = rng.normal(size=(300, 4, 4)) + 1j * rng.normal(size=(300, 4, 4))
    M[:50] = np.diag([1.0, 0.0, 0.0, 0.0])                 # triple zero root: Q = 0, the biquadratic branch
    M[50:150] = M[50:150].real                             # real matrices: real roots and conjugate pairs
    c = np.array([np.poly(m) for m in M])                  # numpy's coefficients, independent of the screen
    z = st._quartic_roots(c[:, 1], c[:, 2], c[:, 3], c[:, 4])
    ev = np.linalg.eigvals(M)
    dist = np.abs(z[:, :, None] - ev[:, None, :])
    assert np.max(np.min(dist, axis=-1)) < 1e-6            # every root is an eigenvalue
    assert np.max(np.min(dist, axis=-2)) < 1e-6            # every eigenvalue is a root
