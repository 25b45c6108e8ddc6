"""Direct simulation Monte Carlo (DSMC) of the homogeneous Boltzmann equation (1.1)-(1.2) of a
binary Delta-model mixture: the homogeneous steady state (HSS) that Eq. (n1) approximates with
the Maxwellian cooling rates (1.29.2).

Units (docs/dsmc.md): masses in mbar = (m1+m2)/2, lengths in sigma12, velocities in an arbitrary
v0 (``delta`` = Delta/v0, default 1, so that v0 = Delta), number density n = 1, time in
t0 = 1/(n sigma12^(d-1) v0). Temperatures are in mbar v0^2. The measured steady quantities
(T1/T2, Delta* = Delta/sqrt(2T/mbar), T* = 1/Delta*^2, a2_i) are dimensionless; time series
are also given against the number of collisions per particle.

Collision rule: the direct form of Eqs. (1.3)-(1.4) (see ``collision_rule``). Collision rates:
those of the Boltzmann operator (1.2); a particle of species i meets particles of species j at
the rate n_j sigma_ij^(d-1) int dsigma (sigma.g)_+ averaged over the pair distribution, so the
number of i-j collisions per unit volume and time is n_i n_j sigma_ij^(d-1) <beta_d g> / (1 +
delta_ij) (the 1/2 for identical species).

Backends: ``"numba"`` (default; majorant-frequency / no-time-counter method, one candidate pair
at a time, deltamix._dsmc_kernels) and ``"numpy"`` (reference: vectorised Nanbu-Babovsky time
steps; every particle gets one random partner per step and the pair collides with probability
rate * dt / P(pair); same steady state, independent code path).
"""
from __future__ import annotations

import json
import math
import os
import tempfile
import time as _time
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "DSMCResult", "simulate_hss", "collision_rule", "save_result", "load_result",
    "simulate_hss_cached", "default_relaxation", "temperature_relaxation_rate",
    "integrated_autocorrelation_time", "QUANTITIES", "run_point", "point_seed", "mixture_key",
    "load_reference",
]

ALGORITHM_VERSION = "dsmc-2"

# candidate-pair majorants of the numba backend (docs/dsmc.md): "species_max" (default) bounds
# |g| by vmax_i + vmax_j for every pair of the type; "speed_classes" by b_k + b_l, b the upper
# edge of the particle's speed class (exact as well, 3x fewer rejections but slower per collision
# because of the class bookkeeping; a different random stream)
MAJORANTS = ("species_max", "speed_classes")
# speed classes: classes up to the largest speed at a rebuild, and available before a rebuild
SPEED_CLASSES_FILL = 12
SPEED_CLASSES_MAX = 32

# steady-state quantities reported (means and standard errors)
QUANTITIES = ("T1_over_T2", "delta_star", "T_star", "gamma1", "gamma2", "T", "T1", "T2",
              "a2_1", "a2_2", "collision_frequency", "collision_frequency_reduced")


# ----------------------------------------------------------------------------- geometry
def beta_d(d):
    """int d sigma_hat Theta(sigma_hat.e)(sigma_hat.e) = pi^((d-1)/2)/Gamma((d+1)/2) (2 in d=2)."""
    return math.pi ** ((d - 1) / 2) / math.gamma((d + 1) / 2)


def sphere_area(d):
    """Area S_d = 2 pi^(d/2)/Gamma(d/2) of the unit sphere in d dimensions."""
    return 2 * math.pi ** (d / 2) / math.gamma(d / 2)


# ----------------------------------------------------------------------------- collision rule
def collision_rule(v1, v2, m1, m2, sigma_hat, alpha, delta):
    """Post-collision velocities of the Delta-model, the direct form of Eqs. (1.3)-(1.4).

    For an approaching pair (sigma_hat . g12 > 0, g12 = v1 - v2; not checked here):
        v1' = v1 - mu_ji [(1 + alpha_ij)(sigma_hat.g12) + 2 Delta] sigma_hat,
        v2' = v2 + mu_ij [(1 + alpha_ij)(sigma_hat.g12) + 2 Delta] sigma_hat,
    mu_ij = m_i/(m_i + m_j). Vectorised: velocities (..., d), masses/alpha/delta broadcast over
    the leading axes. Returns (v1', v2').
    """
    v1 = np.asarray(v1, dtype=float)
    v2 = np.asarray(v2, dtype=float)
    s = np.asarray(sigma_hat, dtype=float)
    m1 = np.asarray(m1, dtype=float)[..., None]
    m2 = np.asarray(m2, dtype=float)[..., None]
    a = np.asarray(alpha, dtype=float)[..., None]
    dl = np.asarray(delta, dtype=float)[..., None]
    gn = np.sum(s * (v1 - v2), axis=-1, keepdims=True)
    J = ((1 + a) * gn + 2 * dl) * s
    return v1 - m2 / (m1 + m2) * J, v2 + m1 / (m1 + m2) * J


# ----------------------------------------------------------------------------- result
@dataclass
class DSMCResult:
    """Result of ``simulate_hss``.

    ``means[q]`` for q in QUANTITIES: mean over replicas of the per-replica steady-state
    estimate (time averages over the production samples; ratios are taken of the averages).
    ``stderrs[q]``: its standard error by batch means pooled over replicas: each replica's
    production is cut into B contiguous blocks, B = min(n_blocks, production / (10 tau_int[q])),
    tau_int the integrated autocorrelation time (in samples) of the instantaneous series of q
    (for T, Delta*, T*, collision frequency: of T, and at least 2/lambda_c from the linear theory),
    and SE = std(all R*B block estimates)/sqrt(R*B) (= ``block_stderrs``; with B = 1 it is the
    plain replica error). ``replica_stderrs[q]``: std over the R replicas / sqrt(R) (unbiased
    but noisy for few replicas). ``replica_values[q]``: the R per-replica estimates. ``time_series``: "collisions_per_particle" (S,), and (R, S)
    arrays "time", "T1", "T2", "T", "T1_over_T2", "a2_1", "a2_2" (instantaneous values at the
    S sample points, the first at t = 0; the production part starts at index ``relax_index``).
    ``params``: every input (as requested) and derived run setting. ``runtime_s`` is not
    written to files (it is not reproducible).
    """

    params: dict
    means: dict
    stderrs: dict
    block_stderrs: dict
    replica_stderrs: dict
    tau_int: dict
    blocks_per_replica: dict
    replica_values: dict
    n_collisions: int
    n_candidates: int
    collisions_by_type: dict
    time_series: dict
    relax_index: int
    runtime_s: float = field(default=float("nan"), compare=False)

    def __getattr__(self, name):
        # convenience: res.T1_over_T2, res.delta_star, ... (means)
        means = self.__dict__.get("means")
        if means is not None and name in means:
            return means[name]
        raise AttributeError(name)

    def err(self, name):
        """Standard error of quantity ``name``."""
        return self.stderrs[name]

    def summary(self):
        lines = [f"DSMC d={self.params['dim']} N={self.params['n_particles']} "
                 f"R={self.params['n_replicas']} backend={self.params['backend']}"]
        for q in ("T1_over_T2", "delta_star", "T_star", "a2_1", "a2_2"):
            lines.append(f"  {q:12s} = {self.means[q]:.6g} +- {self.stderrs[q]:.2g}"
                         f" (replicas: {self.replica_stderrs[q]:.2g}; tau_int "
                         f"{self.tau_int[q]:.3g} samples, {self.blocks_per_replica[q]} blocks/replica)")
        return "\n".join(lines)

    # serialisation ---------------------------------------------------------------------------
    def to_dict(self, time_series=True):
        """JSON-serialisable dict; ``time_series=False`` leaves the time series out."""
        d = {
            "format": "deltamix-dsmc-result",
            "params": self.params,
            "means": self.means,
            "stderrs": self.stderrs,
            "block_stderrs": self.block_stderrs,
            "replica_stderrs": self.replica_stderrs,
            "tau_int": self.tau_int,
            "blocks_per_replica": self.blocks_per_replica,
            "replica_values": self.replica_values,
            "n_collisions": int(self.n_collisions),
            "n_candidates": int(self.n_candidates),
            "collisions_by_type": self.collisions_by_type,
            "relax_index": int(self.relax_index),
        }
        if time_series:
            d["time_series"] = {k: np.asarray(v).tolist() for k, v in self.time_series.items()}
        return d

    @classmethod
    def from_dict(cls, d):
        if d.get("format") != "deltamix-dsmc-result":
            raise ValueError("not a deltamix DSMC result file")
        return cls(params=d["params"], means=d["means"], stderrs=d["stderrs"],
                   block_stderrs=d["block_stderrs"], replica_stderrs=d["replica_stderrs"],
                   tau_int=d["tau_int"], blocks_per_replica=d["blocks_per_replica"],
                   replica_values=d["replica_values"],
                   n_collisions=d["n_collisions"], n_candidates=d["n_candidates"],
                   collisions_by_type=d["collisions_by_type"], relax_index=d["relax_index"],
                   time_series={k: np.asarray(v, dtype=float)
                                for k, v in d.get("time_series", {}).items()})


def save_result(result: DSMCResult, path, time_series=True):
    """Write ``result`` as JSON to ``path`` atomically (temporary file in the same directory,
    then os.replace), with mode 0644. Sorted keys, exact float repr, no timestamps: the same run
    gives the same bytes. ``time_series=False`` writes everything but the time series
    (``load_result`` then gives ``time_series == {}``)."""
    path = os.fspath(path)
    dirname = os.path.dirname(os.path.abspath(path))
    os.makedirs(dirname, exist_ok=True)
    text = json.dumps(result.to_dict(time_series=time_series), sort_keys=True, separators=(",", ":"))
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".json", dir=dirname)
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
            fh.write("\n")
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)                    # mkstemp creates 0600
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def load_result(path) -> DSMCResult:
    """Read a file written by ``save_result`` (with or without the time series)."""
    with open(path) as fh:
        return DSMCResult.from_dict(json.load(fh))


# ----------------------------------------------------------------------------- parameters
def _mixture(mass_ratio, diameter_ratio, x1, alpha11, alpha22, alpha12, dim):
    from .parameters import Mixture
    if isinstance(mass_ratio, Mixture):
        mix = mass_ratio
        if any(a is not None for a in (diameter_ratio, x1, alpha11, alpha22, alpha12)):
            raise ValueError("pass either a Mixture or the six mixture parameters, not both")
        if mix.shape not in ((), (1,)):
            raise ValueError("mixture: simulate_hss needs a single mixture (scalar parameters)")
        return mix
    if any(a is None for a in (diameter_ratio, x1, alpha11, alpha22, alpha12)):
        raise ValueError("mixture parameters: mass_ratio, diameter_ratio, x1, alpha11, alpha22, "
                         "alpha12 are all required (or pass a Mixture)")
    return Mixture(mass_ratio, diameter_ratio, x1, alpha11, alpha22, alpha12, dim=dim)


def _f(x):
    return float(np.asarray(x, dtype=float).reshape(-1)[0])


def _theory_state(mix, delta):
    """Maxwellian-theory HSS (n1): (Delta*, gamma1, gamma2); monocomponent fallback."""
    from .cooling import delta_star_mono
    from .steady_state import HSSNotFound, solve_hss
    try:
        ss = solve_hss(mix)
        return _f(ss.delta_star), _f(ss.gamma1), _f(ss.gamma2)
    except HSSNotFound:  # pragma: no cover - only a start value: a monocomponent estimate
        x1 = _f(mix.x1)
        a = x1 * x1 * _f(mix.alpha11) + 2 * x1 * (1 - x1) * _f(mix.alpha12) + (1 - x1) ** 2 * _f(mix.alpha22)
        return float(delta_star_mono(a)), 1.0, 1.0


def temperature_relaxation_rate(delta_star, dim, alpha):
    """lambda_c = Delta* (4 Delta* + sqrt(2 pi) alpha) / (2 d): linear relaxation rate of the
    temperature, per collision per particle, of a monocomponent Maxwellian Delta-model gas.

    From Eq. (n2): d Delta*/dt = Delta* nu zeta0*(Delta*)/2 (since T ~ Delta*^-2 and
    dT/dt = -zeta0* nu T), linearised about its zero, where -d zeta0*/d Delta* =
    sqrt(2) cd (4 Delta* + sqrt(2 pi) alpha), divided by the Maxwellian collision frequency per
    particle d sqrt(2) cd nu. See docs/dsmc.md."""
    return delta_star * (4 * delta_star + math.sqrt(2 * math.pi) * alpha) / (2 * dim)


def default_relaxation(delta_star, dim, alpha):
    """Default relaxation length in collisions per particle: 8 / lambda_c (at least 20), with
    lambda_c = ``temperature_relaxation_rate``; 200 if lambda_c is not positive."""
    lam = temperature_relaxation_rate(delta_star, dim, alpha)
    if not lam > 0:
        return 200.0
    return float(max(20.0, math.ceil(8.0 / lam)))


def _check_pos_int(name, value, minimum):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}; got {value!r}")
    return int(value)


def _check_pos_float(name, value, allow_zero=False):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a finite number {'>= 0' if allow_zero else '> 0'}; got {value!r}") from None
    if not math.isfinite(x) or x < 0 or (x == 0 and not allow_zero):
        raise ValueError(f"{name} must be a finite number {'>= 0' if allow_zero else '> 0'}; got {value!r}")
    return x


def _canonical(mass_ratio=None, diameter_ratio=None, x1=None, alpha11=None, alpha22=None,
               alpha12=None, *, dim=2, n_particles=10_000, n_collisions_per_particle=200.0,
               relax_collisions_per_particle=None, n_replicas=4, seed=0, delta=1.0,
               sample_every=1.0, n_blocks=10, backend="numba", sigma_sampling="kernel",
               initial="maxwellian", initial_temperature=None, progress=False, n_workers=1,
               majorant="species_max"):
    """Validated, JSON-serialisable dict of the parameters that determine a run's output."""
    mix = _mixture(mass_ratio, diameter_ratio, x1, alpha11, alpha22, alpha12, dim)
    d = mix.dim
    N = _check_pos_int("n_particles", n_particles, 4)
    N1 = int(round(_f(mix.x1) * N))
    if N1 < 2 or N - N1 < 2:
        raise ValueError(f"n_particles: round(x1 N) = {N1} and N - N1 = {N - N1} must both be >= 2")
    delta = _check_pos_float("delta", delta, allow_zero=True)
    ncpp = _check_pos_float("n_collisions_per_particle", n_collisions_per_particle)
    if relax_collisions_per_particle is not None:
        relax_collisions_per_particle = _check_pos_float(
            "relax_collisions_per_particle", relax_collisions_per_particle, allow_zero=True)
    R = _check_pos_int("n_replicas", n_replicas, 1)
    seed = _check_pos_int("seed", seed, 0)
    sample_every = _check_pos_float("sample_every", sample_every)
    n_blocks = _check_pos_int("n_blocks", n_blocks, 1)
    if backend not in ("numba", "numpy"):
        raise ValueError(f"backend must be 'numba' or 'numpy'; got {backend!r}")
    if sigma_sampling not in ("kernel", "uniform"):
        raise ValueError(f"sigma_sampling must be 'kernel' or 'uniform'; got {sigma_sampling!r}")
    if backend == "numpy":
        sigma_sampling = "uniform"
    if initial not in ("maxwellian", "shell"):
        raise ValueError(f"initial must be 'maxwellian' or 'shell'; got {initial!r}")
    if initial_temperature is not None:
        initial_temperature = _check_pos_float("initial_temperature", initial_temperature)
    _check_pos_int("n_workers", n_workers, 1)
    if majorant not in MAJORANTS:
        raise ValueError(f"majorant must be one of {MAJORANTS}; got {majorant!r}")
    if majorant == "speed_classes" and (backend != "numba" or sigma_sampling != "kernel"):
        raise ValueError("majorant='speed_classes' needs backend='numba' and sigma_sampling='kernel'")
    p = {"algorithm": ALGORITHM_VERSION}
    p.update({k: float(_f(v)) if k != "dim" else int(v) for k, v in mix.as_dict().items()})
    p.update(dict(n_particles=N, n_collisions_per_particle=ncpp,
                  relax_collisions_per_particle=relax_collisions_per_particle, n_replicas=R,
                  seed=seed, delta=delta, sample_every=sample_every, n_blocks=n_blocks,
                  backend=backend, sigma_sampling=sigma_sampling, initial=initial,
                  initial_temperature=initial_temperature))
    if majorant != "species_max":
        # only non-default values are recorded, so default runs keep their parameters (and
        # file bytes, and cache keys) of before the option existed
        p["majorant"] = majorant
    return p, mix


# ----------------------------------------------------------------------------- setup
def _setup(p, mix):
    d = p["dim"]
    N = p["n_particles"]
    N1 = int(round(p["x1"] * N))
    N2 = N - N1
    mu = p["mass_ratio"]
    masses = np.array([2 * mu / (1 + mu), 2 / (1 + mu)])
    r = p["diameter_ratio"]
    sig = np.array([2 * r / (1 + r), 2 / (1 + r), 1.0])          # sigma_11, sigma_22, sigma_12
    alphas = np.array([p["alpha11"], p["alpha22"], p["alpha12"]])
    delta = p["delta"]
    if delta > 0:
        ds_th, g1_th, g2_th = _theory_state(mix, delta)
    else:
        ds_th, g1_th, g2_th = 0.0, 1.0, 1.0
    if p["initial_temperature"] is not None:
        T0 = p["initial_temperature"]
    elif delta > 0 and ds_th > 0:
        T0 = 0.5 * delta**2 / ds_th**2                           # Delta* = Delta/sqrt(2T/mbar)
    else:
        T0 = 0.5
    # initial partial temperatures: the theory's T1/T2 when T0 is the theory's, else T1 = T2
    if p["initial_temperature"] is None and delta > 0:
        Ti0 = np.array([g1_th * T0, g2_th * T0])
    else:
        Ti0 = np.array([T0, T0])
    relax = p["relax_collisions_per_particle"]
    a_eff = (N1**2 * alphas[0] + N2**2 * alphas[1] + 2 * N1 * N2 * alphas[2]) / N**2
    if relax is None:
        relax = default_relaxation(ds_th, d, a_eff) if delta > 0 else 0.0
    lam_c = temperature_relaxation_rate(ds_th, d, a_eff) if delta > 0 else 0.0
    K = beta_d(d) if p["sigma_sampling"] == "kernel" else sphere_area(d)
    # rate prefactors P_t w_t sigma_t^(d-1) K (n = 1): like pairs N_i^2/(2N), unlike N1 N2/N
    pref = np.array([N1**2 / (2 * N), N2**2 / (2 * N), N1 * N2 / N]) * sig ** (d - 1) * K
    coll_per_sample = max(1, int(round(p["sample_every"] * N / 2)))
    n_relax = int(math.ceil(relax / p["sample_every"])) if relax > 0 else 0
    n_prod = max(4, int(math.ceil(p["n_collisions_per_particle"] / p["sample_every"] - 1e-9)))
    return dict(d=d, N=N, N1=N1, N2=N2, masses=masses, sig=sig, alphas=alphas, delta=delta,
                T0=T0, Ti0=Ti0, relax=relax, pref=pref, coll_per_sample=coll_per_sample,
                n_relax=n_relax, n_prod=n_prod, theory=(ds_th, g1_th, g2_th), lam_c=lam_c)


def _initial_velocities(rng, s, initial):
    d, N1, N2 = s["d"], s["N1"], s["N2"]
    v = np.empty((s["N"], d))
    for sp, (a, b) in enumerate(((0, N1), (N1, N1 + N2))):
        scale = math.sqrt(s["Ti0"][sp] / s["masses"][sp])
        z = rng.standard_normal((b - a, d))
        if initial == "shell":
            z *= math.sqrt(d) / np.linalg.norm(z, axis=1, keepdims=True)
        v[a:b] = scale * z
    m = np.where(np.arange(s["N"]) < N1, s["masses"][0], s["masses"][1])
    U = (m[:, None] * v).sum(0) / m.sum()
    v -= U
    return np.ascontiguousarray(v)


# ----------------------------------------------------------------------------- backends
def _moments_numpy(v, N1, masses, out_row):
    from . import _dsmc_kernels as K
    d = v.shape[1]
    m = np.where(np.arange(v.shape[0]) < N1, masses[0], masses[1])
    U = (m[:, None] * v).sum(0) / m.sum()
    w = ((v - U) ** 2).sum(1)
    out_row[K.COL_V2_1] = w[:N1].mean()
    out_row[K.COL_V2_2] = w[N1:].mean()
    out_row[K.COL_V4_1] = (w[:N1] ** 2).mean()
    out_row[K.COL_V4_2] = (w[N1:] ** 2).mean()
    out_row[K.COL_T1] = masses[0] * out_row[K.COL_V2_1] / d
    out_row[K.COL_T2] = masses[1] * out_row[K.COL_V2_2] / d
    out_row[K.COL_P] = np.linalg.norm((m[:, None] * v).sum(0))


def _run_numpy(v, s, rng, state, out, n_samples):
    """Reference backend: Nanbu-Babovsky time steps with random pairing.

    Per step of length dt every particle is paired with one partner drawn uniformly among the
    other N - 1 (random permutation; for odd N one particle sits out, P(pair) = 1/N). The pair
    (k, l) of type t collides with sigma_hat uniform on the sphere with probability
    p = rate_kl dt / P(pair), rate_kl = w_t sigma_t^(d-1) S_d (sigma_hat.g)_+; dt is chosen so
    that p <= 1 with the bound gmax_t. The fixed point of the scheme is J[f] = 0, as for the
    exact process."""
    from . import _dsmc_kernels as K
    N, d, N1 = s["N"], s["d"], s["N1"]
    masses, alphas, delta, sig = s["masses"], s["alphas"], s["delta"], s["sig"]
    Sd = sphere_area(d)
    w = np.array([(1.0 / N) * s["N1"] / (s["N1"] - 1), (1.0 / N) * s["N2"] / (s["N2"] - 1), 1.0 / N])
    qpair = (N - 1) if N % 2 == 0 else N
    cpair = qpair * w * sig ** (d - 1) * Sd          # p = cpair[t] * gn_+ * dt
    npair = N // 2
    t, nacc, ncand = state[0], state[1], state[2]
    by_type = state[3:6]
    for i in range(n_samples):
        target = nacc + s["coll_per_sample"]
        while nacc < target:
            sp2 = np.sqrt((v * v).sum(1))
            vm = np.array([sp2[:N1].max(), sp2[N1:].max()])
            gmax = np.array([2 * vm[0], 2 * vm[1], vm[0] + vm[1]])
            dt = 1.0 / np.max(cpair * gmax)
            perm = rng.permutation(N)
            a = perm[0:2 * npair:2]
            b = perm[1:2 * npair:2]
            swap = (a >= N1) & (b < N1)                 # unlike pairs: species 1 first
            a, b = np.where(swap, b, a), np.where(swap, a, b)
            ta = a >= N1
            tb = b >= N1
            tp = np.where(ta == tb, ta.astype(int), 2)
            if d == 2:
                phi = 2 * np.pi * rng.random(npair)
                sh = np.stack([np.cos(phi), np.sin(phi)], axis=1)
            else:
                sh = rng.standard_normal((npair, d))
                sh /= np.linalg.norm(sh, axis=1, keepdims=True)
            gn = ((v[a] - v[b]) * sh).sum(1)
            p = cpair[tp] * np.maximum(gn, 0.0) * dt
            acc = rng.random(npair) < p
            ka, kb, kt, ks = a[acc], b[acc], tp[acc], sh[acc]
            mk = masses[np.where(ka >= N1, 1, 0)]
            ml = masses[np.where(kb >= N1, 1, 0)]
            v[ka], v[kb] = collision_rule(v[ka], v[kb], mk, ml, ks, alphas[kt], delta)
            t += dt
            ncand += npair
            nacc += int(acc.sum())
            by_type += np.bincount(kt, minlength=3)
        out[i, K.COL_COLL] = nacc
        out[i, K.COL_TIME] = t
        _moments_numpy(v, N1, masses, out[i])
    state[0], state[1], state[2] = t, nacc, ncand


def _run_replica(p, s, seedseq, progress_cb=None):
    """One replica: returns (samples array (S, N_COLS), state)."""
    from . import _dsmc_kernels as K
    ss_init, ss_dyn = seedseq.spawn(2)
    v = _initial_velocities(np.random.Generator(np.random.PCG64(ss_init)), s, p["initial"])
    S = 1 + s["n_relax"] + s["n_prod"]
    out = np.zeros((S, K.N_COLS))
    K.moments(v, s["N1"], s["masses"], out[0])
    state = np.zeros(6)
    if p["backend"] == "numba":
        rng = ss_dyn.generate_state(4, np.uint64)
        mode = K.MODE_KERNEL if p["sigma_sampling"] == "kernel" else K.MODE_UNIFORM
    else:
        rng = np.random.Generator(np.random.PCG64(ss_dyn))
    chunk = max(1, int(2e7 // max(1, s["coll_per_sample"])))   # ~1-2 s of work per call
    i = 1
    while i < S:
        n = min(chunk, S - i)
        if p.get("majorant", "species_max") == "speed_classes":
            K.run_classes(v, s["N1"], s["masses"], s["alphas"], s["delta"], s["pref"], n,
                          s["coll_per_sample"], rng, state, out[i:i + n],
                          SPEED_CLASSES_FILL, SPEED_CLASSES_MAX)
        elif p["backend"] == "numba" and s["d"] == 2 and mode == K.MODE_KERNEL:
            K.run2d(v, s["N1"], s["masses"], s["alphas"], s["delta"], s["pref"], n,
                    s["coll_per_sample"], rng, state, out[i:i + n])
        elif p["backend"] == "numba":
            K.run(v, s["N1"], s["masses"], s["alphas"], s["delta"], s["pref"], mode, n,
                  s["coll_per_sample"], rng, state, out[i:i + n])
        else:
            _run_numpy(v, s, rng, state, out[i:i + n], n)
        i += n
        if progress_cb is not None:
            progress_cb(n * s["coll_per_sample"])
    return out, state


# ----------------------------------------------------------------------------- estimators
def _estimates(out, start, stop, s):
    """Steady-state estimates from samples start+1..stop of one replica (time averages over
    those rows; the collision frequency from the counts and times between rows start and stop)."""
    from . import _dsmc_kernels as K
    rows = out[start + 1:stop + 1]
    d = s["d"]
    x1 = s["N1"] / s["N"]
    T1 = rows[:, K.COL_T1].mean()
    T2 = rows[:, K.COL_T2].mean()
    T = x1 * T1 + (1 - x1) * T2
    v21, v22 = rows[:, K.COL_V2_1].mean(), rows[:, K.COL_V2_2].mean()
    v41, v42 = rows[:, K.COL_V4_1].mean(), rows[:, K.COL_V4_2].mean()
    delta = s["delta"]
    ds = delta / math.sqrt(2 * T)              # mbar = 1
    dcoll = out[stop, K.COL_COLL] - out[start, K.COL_COLL]
    dtime = out[stop, K.COL_TIME] - out[start, K.COL_TIME]
    nu = 2 * dcoll / (s["N"] * dtime) if dtime > 0 else float("nan")
    return {
        "T1_over_T2": T1 / T2, "delta_star": ds,
        "T_star": (2 * T / delta**2) if delta > 0 else float("inf"),
        "gamma1": T1 / T, "gamma2": T2 / T, "T": T, "T1": T1, "T2": T2,
        "a2_1": d / (d + 2) * v41 / v21**2 - 1, "a2_2": d / (d + 2) * v42 / v22**2 - 1,
        "collision_frequency": nu, "collision_frequency_reduced": nu / math.sqrt(2 * T),
    }


def _mean_se(vals):
    vals = np.asarray(vals, dtype=float)
    if not np.all(np.isfinite(vals)):          # e.g. T* = inf when Delta = 0
        return float(vals.mean()), float("nan")
    m = float(vals.mean())
    se = float(vals.std(ddof=1) / math.sqrt(len(vals))) if len(vals) > 1 else float("nan")
    return m, se


# instantaneous series whose autocorrelation sets the block length of each quantity
_TAU_SERIES = {"T1_over_T2": "T1_over_T2", "delta_star": "T", "T_star": "T", "gamma1": "T1_over_T2",
               "gamma2": "T1_over_T2", "T": "T", "T1": "T1", "T2": "T2", "a2_1": "a2_1",
               "a2_2": "a2_2", "collision_frequency": "T", "collision_frequency_reduced": "a2_1"}


def integrated_autocorrelation_time(x, c=5.0):
    """Integrated autocorrelation time (in samples) of the rows of ``x`` (replicas x samples):
    tau = 1 + 2 sum_{k=1}^{W} rho(k), rho the replica-averaged normalised autocorrelation, W the
    smallest window with W >= c tau(W) (Sokal's automatic windowing)."""
    x = np.atleast_2d(np.asarray(x, dtype=float))
    n = x.shape[1]
    if n < 4 or not np.all(np.isfinite(x)):
        return 1.0
    y = x - x.mean(axis=1, keepdims=True)
    f = np.fft.rfft(y, n=2 * n, axis=1)
    acf = np.fft.irfft(f * np.conj(f), axis=1)[:, :n].mean(axis=0)
    if acf[0] <= 0:
        return 1.0
    rho = acf / acf[0]
    tau = 1.0
    for W in range(1, n):
        tau = 1.0 + 2.0 * rho[1:W + 1].sum()
        if W >= c * tau:
            break
    return float(max(tau, 1.0))


def _time_series(runs, s):
    from . import _dsmc_kernels as K
    ts = {
        "collisions_per_particle": 2 * runs[0][0][:, K.COL_COLL] / s["N"],
        "time": np.array([o[:, K.COL_TIME] for o, _ in runs]),
        "T1": np.array([o[:, K.COL_T1] for o, _ in runs]),
        "T2": np.array([o[:, K.COL_T2] for o, _ in runs]),
    }
    x1r = s["N1"] / s["N"]
    ts["T"] = x1r * ts["T1"] + (1 - x1r) * ts["T2"]
    ts["T1_over_T2"] = ts["T1"] / ts["T2"]
    d = s["d"]
    ts["a2_1"] = np.array([d / (d + 2) * o[:, K.COL_V4_1] / o[:, K.COL_V2_1] ** 2 - 1 for o, _ in runs])
    ts["a2_2"] = np.array([d / (d + 2) * o[:, K.COL_V4_2] / o[:, K.COL_V2_2] ** 2 - 1 for o, _ in runs])
    ts["momentum"] = np.array([o[:, K.COL_P] for o, _ in runs])
    return ts


# ----------------------------------------------------------------------------- driver
def simulate_hss(mass_ratio, diameter_ratio=None, x1=None, alpha11=None, alpha22=None,
                 alpha12=None, *, dim=2, n_particles=10_000, n_collisions_per_particle=200.0,
                 relax_collisions_per_particle=None, n_replicas=4, seed=0, delta=1.0,
                 sample_every=1.0, n_blocks=10, backend="numba", sigma_sampling="kernel",
                 initial="maxwellian", initial_temperature=None, progress=False,
                 n_workers=1, majorant="species_max") -> DSMCResult:
    """DSMC of the homogeneous Delta-model mixture, Eqs. (1.1)-(1.4) with g = 0; measures the
    HSS that Eq. (n1) (with the Maxwellian rates 1.29.2) approximates.

    Parameters
    ----------
    mass_ratio, diameter_ratio, x1, alpha11, alpha22, alpha12 : the mixture (m1/m2,
        sigma1/sigma2, mole fraction, restitution coefficients), or a single
        ``deltamix.parameters.Mixture`` as first argument (then ``dim`` is taken from it).
    n_particles : N; N1 = round(x1 N) particles of species 1 (the realised x1 = N1/N is used
        in the estimators).
    n_collisions_per_particle : length of the production (measurement) part, in collisions per
        particle (2 x accepted collisions / N); rounded up to whole samples.
    relax_collisions_per_particle : discarded relaxation part; None -> ``default_relaxation``.
    n_replicas, seed : independent replicas from ``numpy.random.SeedSequence(seed).spawn``.
    delta : Delta in units of v0 (>= 0; Delta = 0 is the inelastic hard-sphere gas).
    sample_every : collisions per particle between samples of T_i and <V^4>_i.
    n_blocks : maximum number of time blocks per replica in the batch-means standard error
        (fewer when the autocorrelation time is long; see DSMCResult).
    backend : "numba" (fast) or "numpy" (reference, sigma_hat uniform, time-stepped).
    sigma_sampling : "kernel" (sigma_hat drawn from (sigma_hat.g)_+, acceptance |g|/gmax) or
        "uniform" (sigma_hat uniform on the sphere, acceptance (sigma_hat.g)_+/gmax); same process.
    initial : "maxwellian" or "shell" (all speeds of a species equal; a2 = -2/(d+2)).
    initial_temperature : T(0) in mbar v0^2; None -> the Maxwellian-theory HSS temperature
        (deltamix.steady_state.solve_hss, with its T1/T2), or T = 1/2 if delta = 0.
    progress : tqdm progress bar. n_workers : replicas run in parallel threads (no effect on
        the results).
    majorant : "species_max" (default: |g| <= vmax_i + vmax_j for every candidate of type ij) or
        "speed_classes" (opt-in, numba + kernel sampling only: |g| <= b_k + b_l with b the upper
        edge of each particle's speed class; the same process, exact, acceptance ~0.63
        instead of ~0.22, but the class bookkeeping makes it 0.7-0.8x as fast per collision on
        the benchmark machine (docs/dsmc.md); a different random stream, so other numbers for
        the same seed).

    Returns a ``DSMCResult``; the output is a deterministic function of the parameters.
    """
    p, mix = _canonical(mass_ratio, diameter_ratio, x1, alpha11, alpha22, alpha12, dim=dim,
                        n_particles=n_particles, n_collisions_per_particle=n_collisions_per_particle,
                        relax_collisions_per_particle=relax_collisions_per_particle,
                        n_replicas=n_replicas, seed=seed, delta=delta, sample_every=sample_every,
                        n_blocks=n_blocks, backend=backend, sigma_sampling=sigma_sampling,
                        initial=initial, initial_temperature=initial_temperature,
                        n_workers=n_workers, majorant=majorant)
    from . import _dsmc_kernels as K
    t_start = _time.perf_counter()
    s = _setup(p, mix)
    R = p["n_replicas"]
    children = np.random.SeedSequence(p["seed"]).spawn(R)
    S = 1 + s["n_relax"] + s["n_prod"]

    bar = None
    cb = None
    if progress:
        from tqdm.auto import tqdm
        import threading
        lock = threading.Lock()
        bar = tqdm(total=R * (S - 1) * s["coll_per_sample"], unit="coll", unit_scale=True,
                   desc="DSMC")

        def cb(n):
            with lock:
                bar.update(n)
    try:
        if n_workers > 1 and R > 1:
            from concurrent.futures import ThreadPoolExecutor
            with ThreadPoolExecutor(max_workers=min(n_workers, R)) as ex:
                runs = list(ex.map(lambda c: _run_replica(p, s, c, cb), children))
        else:
            runs = [_run_replica(p, s, c, cb) for c in children]
    finally:
        if bar is not None:
            bar.close()

    r0 = s["n_relax"]
    ts = _time_series(runs, s)
    means, stderrs, rse, bse, repv, taus, nbl = {}, {}, {}, {}, {}, {}, {}
    per_rep = [_estimates(out, r0, S - 1, s) for out, _ in runs]
    for q in QUANTITIES:
        vals = [e[q] for e in per_rep]
        m, se = _mean_se(vals)
        means[q] = m
        rse[q] = se
        repv[q] = [float(x) for x in vals]
        # batch means: blocks of >= 10 integrated autocorrelation times of the instantaneous
        # series of q (or of the quantity it is a function of), pooled over replicas
        series = ts[_TAU_SERIES[q]][:, r0 + 1:]
        tau = integrated_autocorrelation_time(series)
        if _TAU_SERIES[q] == "T" and s["lam_c"] > 0:
            # floor from the linear theory: the temperature's autocorrelation decays as
            # exp(-lambda_c c) in collisions per particle c, so tau_int ~ 2/lambda_c; a short
            # production run cannot resolve it from the data alone
            tau = max(tau, 2.0 / (s["lam_c"] * p["sample_every"]))
        B = int(min(p["n_blocks"], max(1, s["n_prod"] // max(1.0, 10 * tau))))
        L = s["n_prod"] // B
        blocks = [_estimates(out, r0 + b * L, r0 + (b + 1) * L, s)[q]
                  for out, _ in runs for b in range(B)]
        bm, bs = _mean_se(blocks)
        bse[q] = bs
        taus[q] = float(tau)
        nbl[q] = B
        stderrs[q] = bs if R * B > 1 else float("nan")
    ncoll = int(sum(st[1] for _, st in runs))
    ncand = int(sum(st[2] for _, st in runs))
    by_type = {"11": int(sum(st[3] for _, st in runs)), "22": int(sum(st[4] for _, st in runs)),
               "12": int(sum(st[5] for _, st in runs))}
    derived = dict(N1=s["N1"], N2=s["N2"], x1_realised=s["N1"] / s["N"], masses=s["masses"].tolist(),
                   sigmas=s["sig"].tolist(), initial_temperature_used=s["T0"],
                   initial_partial_temperatures=s["Ti0"].tolist(),
                   relax_collisions_per_particle_used=s["relax"],
                   collisions_per_sample=s["coll_per_sample"], n_relax_samples=s["n_relax"],
                   n_production_samples=s["n_prod"],
                   theory_delta_star=s["theory"][0], theory_T1_over_T2=s["theory"][1] / s["theory"][2])
    params = dict(p)
    params["derived"] = derived
    return DSMCResult(params=params, means=means, stderrs=stderrs, block_stderrs=bse,
                      replica_stderrs=rse, tau_int=taus, blocks_per_replica=nbl,
                      replica_values=repv, n_collisions=ncoll, n_candidates=ncand,
                      collisions_by_type=by_type, time_series=ts, relax_index=r0,
                      runtime_s=_time.perf_counter() - t_start)


def simulate_hss_cached(path, *args, time_series=True, **kwargs) -> DSMCResult:
    """``simulate_hss(*args, **kwargs)``, unless ``path`` holds a result with the same
    parameters (then it is loaded). The result is written to ``path`` atomically (mode 0644);
    ``time_series=False`` writes it without the time series (and accepts a file without them;
    with ``time_series=True`` a file without them is rerun)."""
    p, _ = _canonical(*args, **kwargs)
    if os.path.exists(path):
        try:
            old = load_result(path)
        except (ValueError, KeyError, json.JSONDecodeError):
            old = None
        if old is not None and (old.time_series or not time_series):
            req = {k: v for k, v in old.params.items() if k != "derived"}
            if req == json.loads(json.dumps(p)):
                return old
    res = simulate_hss(*args, **kwargs)
    save_result(res, path, time_series=time_series)
    return res


# ----------------------------------------------------------------------------- figure points
MIXTURE_FIELDS = ("mass_ratio", "diameter_ratio", "x1", "alpha11", "alpha22", "alpha12")


def point_seed(seed, index, alpha):
    """Seed of one (mixture, alpha) point of a DSMC figure family: seed + 1000 index +
    round(1000 alpha) (index = position of the mixture in the config's list)."""
    return seed + 1000 * index + round(1000 * alpha)


def run_point(label, index, spec, alpha, *, dim, n_particles, n_collisions_per_particle,
              n_replicas, seed, n_workers=1, cache_dir="results/dsmc", time_series=True):
    """One DSMC point of the figure family (notebooks fig_dsmc_hss, table_dsmc and
    figures/data/dsmc_reference/make_reference.py share it): the mixture ``spec`` of the config
    ({fixed: {...}, alpha: <swept name>, alpha12_rule: ...}) at ``alpha``, seeded by
    ``point_seed``, cached in ``cache_dir`` under a name keyed by the sha256 of the parameters.
    Returns (mixture, DSMCResult)."""
    import hashlib
    from pathlib import Path

    from .segregation import mixture_grid
    name = spec["alpha"]
    mix = mixture_grid({**spec["fixed"], name: alpha}, dim=dim, alpha12_rule=spec.get("alpha12_rule"))
    run = dict(n_particles=n_particles, n_collisions_per_particle=n_collisions_per_particle,
               n_replicas=n_replicas, seed=point_seed(seed, index, alpha))
    key = json.dumps({"dim": dim, "spec": spec, "alpha": alpha, **run}, sort_keys=True)
    path = Path(cache_dir) / f"{label}_{name}{alpha:g}_{hashlib.sha256(key.encode()).hexdigest()[:16]}.json"
    return mix, simulate_hss_cached(str(path), mix, n_workers=n_workers, time_series=time_series, **run)


def mixture_key(params):
    """Hashable key of a mixture from a result's ``params`` (the six ratios/alphas to 12 digits
    and d), to match CI-sized points with reference points."""
    return tuple(round(float(params[k]), 12) for k in MIXTURE_FIELDS) + (int(params["dim"]),)


def load_reference(directory):
    """{mixture_key: DSMCResult} for every result file (*.json) in ``directory``."""
    from pathlib import Path
    return {mixture_key(r.params): r for r in map(load_result, sorted(Path(directory).glob("*.json")))}
