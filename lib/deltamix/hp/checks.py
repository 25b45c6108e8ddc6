"""High-precision verification of the HSS and of the normal-solution derivatives.

Each ``check_*`` function returns a :class:`CheckResult`: the number of mixtures, the worst
*digits of agreement* per quantity (digits = -log10 of the relative difference, see
:func:`digits`), the worst case's parameters, failures and timings. Tests
(``tests/test_hss.py``, ``tests/test_derivatives.py``) and the ``precision_report``
notebook call the same functions.

What is independent of what
---------------------------
* ``zeta_printed`` is a second transcription of Eq. (1.29.2) *as printed* (theta_i,
  theta_ij, physical masses and diameters), sharing no code with ``deltamix.cooling``
  (which uses a rearranged form). It is the residual function for the HSS checks and the
  vector field of the unsteady homogeneous equations.
* The float HSS (vectorised regula falsi in ln(T1/T2)) and the mp HSS
  (``mpmath.findroot`` in (gamma1, Delta*) from a 6-digit start) are two solvers; the check
  also re-solves from a deliberately different start.
* The analytic partial derivatives (``derivatives.cooling_rate_partials``) are compared with
  ``mpmath.diff`` of ``cooling.partial_cooling_rates`` with gamma2 = (1 - x1 gamma1)/x2.
* a11 (d gamma1/d Delta*) and a16 (d gamma1/d x1) are compared with two constructions
  that use neither the quadratic (a11) nor the formula (a16): the eigenvectors of the
  ``mpmath.diff`` Jacobian of the unsteady equations, and the flow of the unsteady
  equations themselves (``trajectory_slope``, ``normal_solution_dx1``; ``approach_slopes`` is
  the literal one-trajectory version, slower to converge).
* ``check_cooling_quadrature`` compares Eq. (1.29.2) with the weak-form quadrature of
  ``hp.collision_quadrature`` (direct collision rule, no closed form).

Measured (2 cores, loaded machine): float HSS ~10 us per mixture (vectorised); mp HSS at
dps = 40 ~40-70 ms per mixture (pure-Python mpmath backend; about half of it is findroot
iterating towards hss_mp's tol = 10^(-2 dps), which lies below the working precision
10^-(dps+10), so every solve runs to maxsteps: 28 instead of 15 evaluations); ``trajectory_slope`` ~1.5-2 s; a16 by the unsteady
flow ~4 s; a16 via Jacobian slopes ~0.2 s.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import mpmath
import numpy as np

from ..parameters import Mixture

__all__ = [
    "CheckResult", "digits", "sample_parameters", "sample_mixtures", "exact_mp", "PrintedZeta", "zeta_printed",
    "unsteady_rhs", "jacobian_slopes", "trajectory_slope", "approach_slopes", "approach_slope_estimate", "normal_solution_dx1",
    "check_hss_sample", "check_derivatives_sample", "check_cooling_quadrature", "run_all",
]

_FIELDS = ("mass_ratio", "diameter_ratio", "x1", "alpha11", "alpha22", "alpha12")


# --------------------------------------------------------------------------------- results
@dataclass
class CheckResult:
    """Outcome of one check over a sample of mixtures.

    digits[q]: worst (smallest) digits of agreement of quantity q over the sample;
    worst[q]: the mixture (as a dict) and the two values at that worst case;
    failures: list of (mixture dict, message) for points where a solve or a construction failed;
    extra: check-specific numbers (counts, medians); timings: seconds.
    """

    name: str
    n: int
    digits: dict = field(default_factory=dict)
    worst: dict = field(default_factory=dict)
    failures: list = field(default_factory=list)
    extra: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)

    def record(self, q, dig, case=None):
        dig = float(dig)
        if q not in self.digits or dig < self.digits[q]:
            self.digits[q] = dig
            self.worst[q] = case
        return dig

    def min_digits(self, *qs):
        qs = qs or tuple(self.digits)
        return min(self.digits[q] for q in qs)

    def as_dict(self):
        """JSON-ready form (mpf values as strings) for the precision_report notebook."""
        def conv(v):
            if isinstance(v, (mpmath.mpf, mpmath.mpc)):
                return mpmath.nstr(v, 20)
            if isinstance(v, dict):
                return {k: conv(x) for k, x in v.items()}
            if isinstance(v, (list, tuple)):
                return [conv(x) for x in v]
            if isinstance(v, (np.floating, np.integer)):
                return v.item()
            return v
        return {"name": self.name, "n": self.n, "digits": conv(self.digits), "worst": conv(self.worst),
                "failures": conv(self.failures), "extra": conv(self.extra), "timings": conv(self.timings)}

    def summary(self):
        lines = [f"{self.name}: {self.n} mixtures"]
        for q, v in self.digits.items():
            lines.append(f"  {q:32s} worst {v:6.2f} digits")
        for k, v in self.extra.items():
            lines.append(f"  {k}: {v}")
        for k, v in self.timings.items():
            lines.append(f"  time {k}: {v:.3g} s")
        if self.failures:
            lines.append(f"  failures: {len(self.failures)} (first: {self.failures[0]})")
        return "\n".join(lines)


def digits(a, b, scale=None, cap=60.0):
    """Digits of agreement -log10(|a - b| / s), s = max(|a|, |b|) (or ``scale`` if given).

    Works on floats and mpf; exact agreement gives ``cap``. Use ``scale`` for quantities that
    can vanish (the difference is then measured against a natural size of the quantity).
    """
    conv = lambda v: v if isinstance(v, mpmath.mpf) else mpmath.mpf(float(np.asarray(v).reshape(())))
    a, b = conv(a), conv(b)
    s = max(abs(a), abs(b)) if scale is None else mpmath.mpf(scale)
    d = abs(a - b)
    if d == 0:
        return cap
    if s == 0:
        return -cap
    return min(cap, float(-mpmath.log10(d / s)))


# --------------------------------------------------------------------------------- sampling
def sample_parameters(n, seed, dims=(2, 3), near_elastic_fraction=0.2):
    """Random mixture parameters across the issue's range (deterministic in ``seed``).

    alpha_ij: uniform in (0, 1) or, with probability ``near_elastic_fraction`` each,
    1 - 10^U(-9, -3) (near-elastic; 1 - 1e-6 is inside that range); x1 uniform in (0, 1);
    mass and diameter ratios log-uniform in [1e-2, 1e2]; d drawn from ``dims``.
    Returns a dict of float arrays (keys = Mixture fields) and an int array "dim".
    """
    rng = np.random.default_rng(seed)
    alphas = rng.uniform(0.0, 1.0, (3, n))
    near = rng.random((3, n)) < near_elastic_fraction
    alphas = np.where(near, 1.0 - 10.0 ** rng.uniform(-9, -3, (3, n)), alphas)
    alphas = np.clip(alphas, 1e-6, 1.0)
    x1 = rng.uniform(0.0, 1.0, n)
    x1 = np.clip(x1, 1e-6, 1 - 1e-6)
    mr = 10.0 ** rng.uniform(-2, 2, n)
    dr = 10.0 ** rng.uniform(-2, 2, n)
    dim = rng.choice(np.asarray(dims), n)
    return {"mass_ratio": mr, "diameter_ratio": dr, "x1": x1, "alpha11": alphas[0],
            "alpha22": alphas[1], "alpha12": alphas[2], "dim": dim}


def sample_mixtures(params):
    """Group sampled parameters by dimension: list of (d, Mixture array, indices)."""
    out = []
    for d in np.unique(params["dim"]):
        idx = np.flatnonzero(params["dim"] == d)
        out.append((int(d), Mixture(*(params[f][idx] for f in _FIELDS), dim=int(d)), idx))
    return out


def _case(mix):
    return mix.as_dict()


# --------------------------------------------------------------------------------- Eq. (1.29.2) as printed
def exact_mp(mix):
    """The scalar float mixture as an mpmath Mixture holding *exactly* the same binary values
    (mpf(float), not mpf(repr(float))): a decimal round trip changes 1 - alpha by up to half an
    ulp of alpha, i.e. by a relative 1e-17/(1 - alpha), which near the elastic limit would make
    the float and mp solvers solve different mixtures."""
    if mix.is_mp:
        return mix
    return Mixture(*(mpmath.mpf(float(np.asarray(getattr(mix, f)).reshape(-1)[0])) for f in _FIELDS), dim=mix.dim)


def _mp_params(mix):
    """Raw mpf parameters (mu, r, x1, a11, a22, a12, d) of a scalar mixture at current precision."""
    vals = []
    for f in _FIELDS:
        v = getattr(mix, f)
        vals.append(v if isinstance(v, mpmath.mpf) else mpmath.mpf(float(np.asarray(v).reshape(-1)[0])))
    return tuple(vals) + (mix.dim,)


class PrintedZeta:
    """Eq. (1.29.2) transcribed literally, mpmath only, from raw parameters p = (mu, r, x1,
    alpha11, alpha22, alpha12, d): masses m1 = mu, m2 = 1; diameters sigma1 = r, sigma2 = 1.

    zeta_i* = 4 pi^((d-1)/2)/(d Gamma(d/2)) sum_j x_j (sigma_ij/sigma12)^(d-1) mu_ji (1+a_ij)
                 theta_i^(-1/2) (1+theta_ij)^(1/2) [1 - mu_ji (1+a_ij)(1+theta_ij)/2]
            - 4 pi^(d/2)/(d Gamma(d/2)) sum_j x_j (sigma_ij/sigma12)^(d-1) mu_ji Delta*
                 [2 mu_ji Delta* theta_i^(1/2) (1+theta_ij)^(1/2)/sqrt(pi) - 1 + mu_ji (1+a_ij)(1+theta_ij)]

    theta_i = m_i T/(mbar T_i) = m_i/(mbar gamma_i), theta_ij = m_i T_j/(m_j T_i) (Eq. 1.29.3).
    Constants are computed once (at the precision current at construction); a call with
    ``terms=True`` also returns, per species, the sum of the absolute values of the individual
    terms (the natural scale against which a residual is small).
    """

    def __init__(self, p):
        mu, r, x1, a11, a22, a12, d = p
        d = mpmath.mpf(d)
        self.m = {1: mu, 2: mpmath.mpf(1)}
        self.mbar = (self.m[1] + self.m[2]) / 2
        sig = {1: r, 2: mpmath.mpf(1)}
        sig12 = (sig[1] + sig[2]) / 2
        x = {1: x1, 2: 1 - x1}
        al = {(1, 1): a11, (2, 2): a22, (1, 2): a12, (2, 1): a12}
        self.k1 = 4 * mpmath.pi ** ((d - 1) / 2) / (d * mpmath.gamma(d / 2))
        self.k2 = 4 * mpmath.pi ** (d / 2) / (d * mpmath.gamma(d / 2))
        self.sqpi = mpmath.sqrt(mpmath.pi)
        self.pair = {}
        for i in (1, 2):
            for j in (1, 2):
                mu_ji = self.m[j] / (self.m[i] + self.m[j])
                w = x[j] * ((sig[i] + sig[j]) / 2 / sig12) ** (d - 1) * mu_ji
                self.pair[(i, j)] = (mu_ji, w, al[(i, j)])

    def __call__(self, gamma1, gamma2, delta, terms=False):
        m, g = self.m, {1: gamma1, 2: gamma2}
        k1, k2 = self.k1, self.k2
        out, scale = [], []
        for i in (1, 2):
            th_i = m[i] / (self.mbar * g[i])
            z, sc = 0, 0
            for j in (1, 2):
                mu_ji, w, a = self.pair[(i, j)]
                th_ij = m[i] * g[j] / (m[j] * g[i])
                t1 = k1 * w * (1 + a) / mpmath.sqrt(th_i) * mpmath.sqrt(1 + th_ij)
                t1b = t1 * (-mu_ji * (1 + a) * (1 + th_ij) / 2)
                t2 = -k2 * w * delta * 2 * mu_ji * delta * mpmath.sqrt(th_i) * mpmath.sqrt(1 + th_ij) / self.sqpi
                t3 = k2 * w * delta
                t4 = -k2 * w * delta * mu_ji * (1 + a) * (1 + th_ij)
                z += t1 + t1b + t2 + t3 + t4
                if terms:
                    sc += abs(t1) + abs(t1b) + abs(t2) + abs(t3) + abs(t4)
            out.append(z)
            scale.append(sc)
        return (tuple(out), tuple(scale)) if terms else tuple(out)


def zeta_printed(p, gamma1, gamma2, delta, terms=False):
    """Eq. (1.29.2) as printed (see :class:`PrintedZeta`): (zeta1*, zeta2*) at one state."""
    return PrintedZeta(p)(gamma1, gamma2, delta, terms=terms)


def unsteady_rhs(p):
    """Vector field of the unsteady homogeneous equations in reduced time d tau = nu dt:

        d Delta*/d tau = (1/2) Delta* zeta0*,     d gamma1/d tau = gamma1 (zeta0* - zeta1*),

    zeta0* = x1 gamma1 zeta1* + x2 gamma2 zeta2*, gamma2 = (1 - x1 gamma1)/x2 (T = x1 T1 + x2 T2,
    dT_i/dt = -zeta_i T_i, Delta* ~ T^(-1/2)). Dividing the two gives the relation quoted after
    Eq. (a16) in the physics notes, (1/2) Delta* zeta0* d gamma1/d Delta* = gamma1 (zeta0* - zeta1*).
    Uses ``zeta_printed``. Returns f(D, g1) -> (dD/dtau, dg1/dtau).
    """
    x1 = p[2]
    x2 = 1 - x1
    zeta = PrintedZeta(p)

    def f(D, g1):
        g2 = (1 - x1 * g1) / x2
        z1, z2 = zeta(g1, g2, D)
        z0 = x1 * g1 * z1 + x2 * g2 * z2
        return D * z0 / 2, g1 * (z0 - z1)

    return f


# --------------------------------------------------------------------------------- HSS
def _hss_point(args):
    """One mixture of ``check_hss_sample`` (top level so that it can run in a worker process)."""
    from ..cooling import partial_cooling_rates
    from ..steady_state import HSSNotFound
    from .hss_mp import solve_hss_mp

    case, (D_f, g1_f, g2_f), dps, restart, residuals = args
    m1 = Mixture(**case)
    out = {"records": [], "failure": None, "t_mp": 0.0, "start_digits": None}
    rec = out["records"].append
    with mpmath.workdps(dps):
        start = (float(f"{g1_f:.6g}"), float(f"{D_f:.6g}"))
        t0 = time.perf_counter()
        try:
            s = solve_hss_mp(exact_mp(m1), dps=dps, start=start)
        except HSSNotFound as exc:
            out["failure"] = f"mp: {exc}"
            return out
        out["t_mp"] = time.perf_counter() - t0
        rec(("Delta* float vs mp", digits(D_f, s.delta_star)))
        rec(("gamma1 float vs mp", digits(g1_f, s.gamma1)))
        rec(("T1/T2 float vs mp", digits(g1_f / g2_f, s.gamma1 / s.gamma2)))
        out["start_digits"] = max(digits(start[0], s.gamma1), digits(start[1], s.delta_star))
    if not residuals:
        return out
    with mpmath.workdps(dps + 10):
        p = _mp_params(m1)
        zeta = PrintedZeta(p)
        (z1, z2), (c1, c2) = zeta(s.gamma1, s.gamma2, s.delta_star, terms=True)
        tiny = mpmath.mpf(10) ** (-dps - 9)
        rec(("residual |zeta_i*|/sum|terms| (printed)",
             min(-float(mpmath.log10(abs(z1) / c1 + tiny)), -float(mpmath.log10(abs(z2) / c2 + tiny)))))
        rec(("x1 gamma1 + x2 gamma2 = 1", digits(p[2] * s.gamma1 + (1 - p[2]) * s.gamma2, 1)))
        # cooling.py vs the printed transcription at a generic (non-steady) state
        g1 = s.gamma1 * mpmath.mpf("1.25")
        g2 = (1 - p[2] * g1) / (1 - p[2])
        if g2 <= 0:
            g1 = s.gamma1 * mpmath.mpf("0.8")
            g2 = (1 - p[2] * g1) / (1 - p[2])
        D = s.delta_star * mpmath.mpf("0.8")
        ours, sc = zeta(g1, g2, D, terms=True)
        theirs = partial_cooling_rates(exact_mp(m1), g1, g2, D)
        rec(("cooling.py vs printed (1.29.2), off-steady", min(digits(ours[i], theirs[i], scale=sc[i]) for i in range(2))))
    if restart:
        with mpmath.workdps(dps):
            try:
                t = 1.01 * g1_f / g2_f                       # T1/T2 shifted by 1%
                x1f = float(case["x1"])
                s2 = solve_hss_mp(exact_mp(m1), dps=dps, start=(t / (x1f * t + 1 - x1f), D_f * 0.99))
                g1b, Db = s2.gamma1, s2.delta_star
                if isinstance(g1b, mpmath.mpc) or isinstance(Db, mpmath.mpc):
                    # Newton passed through gamma2 < 0 (complex square roots) and came back
                    out["restart_complex"] = (case, mpmath.nstr(mpmath.im(g1b), 3), mpmath.nstr(mpmath.im(Db), 3))
                    g1b, Db = mpmath.re(g1b), mpmath.re(Db)
                rec(("mp root vs mp root from 1%-shifted start",
                     min(digits(s.gamma1, g1b), digits(s.delta_star, Db))))
            except HSSNotFound:
                out["restart_failed"] = True
    return out


def check_hss_sample(n, seed, dps=40, params=None, restart_every=10, processes=1, residuals=True):
    """Float ``solve_hss`` (vectorised) vs the mp re-solve at ``dps`` digits over ``n`` random mixtures.

    The mp root is computed with ``hss_mp.solve_hss_mp`` from the 6-digit rounding of the float
    solution, exactly as ``solve_hss(precision="mp")`` does (there the start comes from a scalar
    float solve; here from the vectorised one, to save time). Reports digits of agreement of
    Delta*, gamma1 and T1/T2 (float vs mp); the mp solution's residual |zeta_i*| / (sum of
    |terms| of zeta_i*) in the independent printed transcription at dps + 10 digits; the
    agreement of ``cooling.partial_cooling_rates`` with that transcription off the steady state;
    and the independence of the mp root: the largest digits of agreement between the 6-digit
    start and the root (extra["max digits start vs mp root"], ~6: findroot did the work), and for
    every ``restart_every``-th mixture a re-solve from a start shifted by 1% in T1/T2 and Delta*.
    ``processes`` > 1 spreads the mp solves over a multiprocessing pool; ``residuals=False`` skips
    the residual and transcription checks (float-vs-mp digits only, for large samples).
    """
    from ..steady_state import solve_hss

    params = params or sample_parameters(n, seed)
    res = CheckResult("hss float vs mp", n)
    t0 = time.perf_counter()
    jobs = []
    for d, mix, idx in sample_mixtures(params):
        fl = solve_hss(mix, errors="mask")
        for k in range(len(idx)):
            case = mix.at(k).as_dict()
            if not np.isfinite(fl.delta_star[k]):
                res.failures.append((case, "float solve_hss failed"))
                continue
            jobs.append((case, (float(fl.delta_star[k]), float(fl.gamma1[k]), float(fl.gamma2[k])), dps,
                         bool(restart_every) and len(jobs) % restart_every == 0, residuals))
    res.timings["float solve (vectorised, all)"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    if processes > 1:
        import multiprocessing as mp_
        with mp_.get_context("fork").Pool(processes) as pool:
            outs = pool.map(_hss_point, jobs, chunksize=max(1, len(jobs) // (8 * processes)))
    else:
        outs = [_hss_point(j) for j in jobs]
    res.timings["mp part (wall)"] = time.perf_counter() - t0
    starts, t_mp, restarts_failed = [], [], 0
    for job, out in zip(jobs, outs):
        if out["failure"]:
            res.failures.append((job[0], out["failure"]))
            continue
        for q, dig in out["records"]:
            res.record(q, dig, job[0])
        starts.append(out["start_digits"])
        t_mp.append(out["t_mp"])
        restarts_failed += bool(out.get("restart_failed"))
        if out.get("restart_complex"):
            res.extra.setdefault("restarts that returned a complex root", []).append(out["restart_complex"])
    res.extra["max digits start vs mp root"] = float(max(starts)) if starts else None
    res.extra["restarts that did not converge"] = restarts_failed
    res.timings["mp solve, per mixture (median)"] = float(np.median(t_mp)) if t_mp else None
    return res


# --------------------------------------------------------------------------------- normal solution
def _eig2(J):
    """Eigenvalues and slopes v_g1/v_D of the eigenvectors of a real 2x2 matrix ((a, b), (c, e)).
    Returns [(lam, slope), ...] sorted by |lam| (slow first) or None if complex."""
    (a, b), (c, e) = J
    tr, det = a + e, a * e - b * c
    disc = (a - e) ** 2 + 4 * b * c
    if disc < 0:
        return None
    rd = mpmath.sqrt(disc)
    out = []
    for lam in ((tr + rd) / 2, (tr - rd) / 2):
        # (J - lam) v = 0: v = (b, lam - a) or (lam - e, c); take the one of larger norm
        if abs(b) + abs(lam - a) >= abs(lam - e) + abs(c):
            slope = (lam - a) / b
        else:
            slope = c / (lam - e)
        out.append((lam, slope))
    out.sort(key=lambda t: abs(t[0]))
    return out


def jacobian_slopes(p, D, g1):
    """Eigen-directions of the Jacobian of ``unsteady_rhs`` at the fixed point (D, g1), with
    the Jacobian from ``mpmath.diff`` (numerical differentiation at the working precision).

    The normal solution gamma1(Delta*) is the invariant curve through the fixed point along
    the slow eigenvector (eigenvalue of smaller magnitude); its slope is Eq. (a11)'s root,
    and that eigenvalue equals B of Eq. (2.10). Returns [(lam_slow, slope_slow),
    (lam_fast, slope_fast)] or None when the eigenvalues are complex (a focus: no real slope).
    """
    f = unsteady_rhs(p)
    J = [[mpmath.diff(lambda u: f(u, g1)[i], D), mpmath.diff(lambda v: f(D, v)[i], g1)] for i in (0, 1)]
    return _eig2(J)


def _gbs_step(f, y, H, tol, kmax=18):
    """One Gragg-Bulirsch-Stoer step (modified midpoint + Richardson extrapolation in h^2)
    of y' = f(y) over H; returns (y(H), converged)."""
    table = []
    for k in range(kmax):
        nk = 2 * (k + 1)
        h = H / nk
        z0 = list(y)
        fz = f(*z0)
        z1 = [z0[q] + h * fz[q] for q in range(2)]
        for _ in range(nk - 1):
            fz = f(*z1)
            z0, z1 = z1, [z0[q] + 2 * h * fz[q] for q in range(2)]
        fz = f(*z1)
        row = [[(z1[q] + z0[q] + h * fz[q]) / 2 for q in range(2)]]
        for j in range(1, k + 1):
            ratio = (mpmath.mpf(nk) / (2 * (k - j + 1))) ** 2 - 1
            prev = table[k - 1][j - 1]
            row.append([row[j - 1][q] + (row[j - 1][q] - prev[q]) / ratio for q in range(2)])
        table.append(row)
        if k >= 2:
            err = max(abs(row[k][q] - table[k - 1][k - 1][q]) for q in range(2))
            if err < tol:
                return row[k], True
    return table[-1][-1], False


def _flow(f, y0, T, tol, h0):
    """Integrate y' = f(y) from 0 to T with GBS steps of size <= h0 (halving on failure)."""
    y, t = list(y0), mpmath.mpf(0)
    h = mpmath.mpf(h0)
    while t < T:
        step = min(h, T - t)
        y1, ok = _gbs_step(f, y, step, tol)
        if not ok:
            h = h / 2
            continue
        y, t = y1, t + step
    return y


def trajectory_slope(p, D, g1, target_digits=20, direction=(1, -0.7)):
    """d gamma1/d Delta* at the fixed point from the flow of the unsteady homogeneous equations.

    Construction (uses neither Eq. (a11) nor a Jacobian): start two trajectories of
    ``unsteady_rhs`` at the generic states y* +- e u0, u0 = (a D, b g1), (a, b) = ``direction``,
    e = 10^-(target_digits/2), i.e. *off* both invariant curves, and integrate them with a
    Gragg-Bulirsch-Stoer integrator to tau = H and 2H (H = 1/rate, rate = |f(y0)|/|y0 - y*|, a
    rough estimate from the vector field). Near the fixed point the flow is linear:
    w(tau) = (y+(tau) - y-(tau))/2 = e exp(J tau) u0 + O(e^3) (the quadratic terms cancel in
    the half-difference), with exp(J tau) u0 = c_s exp(lam_s tau) v_s + c_f exp(lam_f tau) v_f.
    Three equally spaced states determine the flow map E = exp(J H) = [w1 w2][w0 w1]^-1, and
    the curve gamma1(Delta*) that a generic trajectory approaches as tau -> infinity (the normal
    solution; the fast component dies first) has at the fixed point the slope of E's eigenvector
    with the eigenvalue closest to 1. This is the "integrate towards the steady point and
    differentiate the resulting curve" check, with the differentiation done on the
    linearised flow instead of by fitting one trajectory's curve (a generic trajectory
    approaches its limit slope only as |Delta* - Delta*_s|^(r-1), r = lam_f/lam_s, and r is as
    small as ~1.02 in the sampled range, so curve fitting would give few digits).
    Error O(e^2) = 10^-target_digits plus the integrator tolerance (set below that).

    Works internally at eps + target + 10 digits (the fixed point is re-converged there by
    Newton on the same vector field). Returns (slope_slow, slope_fast, lam_slow, lam_fast) or
    None for a focus (complex pair).
    """
    eps_digits = max(3, int(round(target_digits / 2)))
    with mpmath.workdps(eps_digits + target_digits + 10):
        f = unsteady_rhs(tuple(mpmath.mpf(v) for v in p[:6]) + (p[6],))
        e = mpmath.mpf(10) ** (-eps_digits)
        D, g1 = mpmath.findroot(lambda a, b: f(a, b), (mpmath.mpf(D), mpmath.mpf(g1)))
        u0 = (e * direction[0] * D, e * direction[1] * g1)
        yp = (D + u0[0], g1 + u0[1])
        ym = (D - u0[0], g1 - u0[1])
        fp, fm = f(*yp), f(*ym)
        rate = max(abs((fp[0] - fm[0]) / (2 * u0[0])), abs((fp[1] - fm[1]) / (2 * u0[1])))
        H = 1 / rate
        tol = e * mpmath.mpf(10) ** (-target_digits - 3) * min(abs(D), abs(g1))
        w = [(u0[0], u0[1])]
        for _ in range(2):
            yp = _flow(f, yp, H, tol, H / 4)
            ym = _flow(f, ym, H, tol, H / 4)
            w.append(((yp[0] - ym[0]) / 2, (yp[1] - ym[1]) / 2))
        A = mpmath.matrix([[w[0][0], w[1][0]], [w[0][1], w[1][1]]])
        Bm = mpmath.matrix([[w[1][0], w[2][0]], [w[1][1], w[2][1]]])
        E = Bm * A ** -1
        ev = _eig2(((E[0, 0], E[0, 1]), (E[1, 0], E[1, 1])))
        if ev is None:
            return None
        # slow mode: eigenvalue of E closest to 1 (both in (0, 1) for a stable node)
        ev.sort(key=lambda t: -abs(t[0]))
        (ms, ss), (mf, sf) = ev
        return ss, sf, mpmath.log(ms) / H, mpmath.log(mf) / H


def approach_slopes(p, D, g1, start=(1.2, 0.9), shrink=1e-6, dps=25, max_steps=4000):
    """The literal construction: one trajectory of the unsteady equations from a *far* generic
    state (D*_s start[0], gamma1_s start[1]) towards the steady point (D, g1).

    Returns a list of (tau, delta, chord slope, local slope) at the times where
    |Delta* - Delta*_s| / Delta*_s has fallen by successive factors of 10, down to ``shrink``:
    chord = (gamma1 - gamma1_s)/(Delta* - Delta*_s), local = (d gamma1/d tau)/(d Delta*/d tau), i.e.
    the slope of the curve gamma1(Delta*) traced by the trajectory. Both tend to the slow root of
    (a11) as |delta|^(r-1) (r = lam_f/lam_s > 1) plus O(delta) curvature terms, so this converges
    only for well-separated rates and moderate stiffness (the number of steps grows like
    r ln(1/shrink)); ``trajectory_slope`` is the accurate version of the same statement.
    """
    with mpmath.workdps(dps):
        f = unsteady_rhs(tuple(mpmath.mpf(v) for v in p[:6]) + (p[6],))
        D, g1 = mpmath.findroot(lambda a, b: f(a, b), (mpmath.mpf(D), mpmath.mpf(g1)))
        y = [D * start[0], g1 * start[1]]
        f0 = f(*y)
        rate = max(abs(f0[0] / (y[0] - D)), abs(f0[1] / (y[1] - g1)))
        h = 1 / (2 * rate)
        tol = mpmath.mpf(10) ** (-dps + 5) * min(abs(D), abs(g1))
        out, tau, target, steps = [], mpmath.mpf(0), abs(y[0] - D) / D / 10, 0
        while steps < max_steps:
            y, ok = _gbs_step(f, y, h, tol)
            if not ok:
                raise ArithmeticError("approach_slopes: GBS step did not converge")
            tau += h
            steps += 1
            rel = abs(y[0] - D) / D
            if rel <= target:
                fy = f(*y)
                out.append((tau, y[0] - D, (y[1] - g1) / (y[0] - D), fy[1] / fy[0]))
                target /= 10
                if rel <= shrink:
                    break
            # the step can grow once the fast transient has decayed
            if steps % 20 == 0:
                h *= 2
        return out


def approach_slope_estimate(p, D, g1, shrink=1e-7, dps=25):
    """d gamma1/d Delta* from two literal trajectories (``approach_slopes``) started on either side
    of the steady point ((1.2, 0.9) and (0.8, 1.1) times (Delta*_s, gamma1_s)): the chords
    c(delta) = g + c1 delta + O(delta^2, |delta|^(r-1)) at the last recorded delta_+ > 0 and
    delta_- < 0 are extrapolated linearly to delta = 0. Returns (estimate, table_plus, table_minus)."""
    tp = approach_slopes(p, D, g1, start=(1.2, 0.9), shrink=shrink, dps=dps)
    tm = approach_slopes(p, D, g1, start=(0.8, 1.1), shrink=shrink, dps=dps)
    with mpmath.workdps(dps):
        (_, dp, cp, _), (_, dm, cm, _) = tp[-1], tm[-1]
        est = (cp * dm - cm * dp) / (dm - dp)
    return est, tp, tm


def normal_solution_dx1(mix, dps=30, eta=None, slope="trajectory", target_digits=20):
    """(d gamma1/d x1) of Eq. (a16) from the normal solution at neighbouring x1, at fixed Delta*.

    The normal solution is a function gamma1 = h(x1, Delta*): for each x1 it is the invariant
    (slow) curve of the unsteady equations through *that* x1's steady point
    (Delta*_s(x1), gamma1_s(x1)). Eq. (a16) is dh/dx1 at fixed Delta* = Delta*_s(x1_0), NOT
    d gamma1_s/d x1 along the HSS (where Delta*_s also moves). Construction: for x1' = x1_0 +- eta,
    solve the HSS at x1' (mp, ``dps`` + 10 digits), take the slow slope h_D(x1') of its curve
    (``trajectory_slope``, or ``jacobian_slopes`` with slope="jacobian") and evaluate
    h(x1', Delta*_s(x1_0)) = gamma1_s(x1') + h_D(x1') (Delta*_s(x1_0) - Delta*_s(x1')) + O(eta^2);
    the O(eta^2) remainder is even in eta to leading order, so the central difference
    [h(x1_0 + eta) - h(x1_0 - eta)]/(2 eta) has error O((eta/min(x1, x2))^2) (default
    eta = 1e-8 min(x1, x2), since x1 itself is the scale on which h varies near x1 -> 0 or 1).
    Equivalent to dgamma1_s/dx1 - (a11) dDelta*_s/dx1. Returns the estimate, or None if a
    neighbouring steady point is a focus.
    """
    from .hss_mp import solve_hss_mp

    with mpmath.workdps(dps + 10):
        mp0 = exact_mp(mix)
        x10 = mp0.x1
        eta = mpmath.mpf(eta) if eta is not None else mpmath.mpf(10) ** -8 * min(x10, 1 - x10)
        s0 = solve_hss_mp(mp0, dps=dps + 10)
        vals = []
        for sgn in (1, -1):
            m = mp0.replace(x1=x10 + sgn * eta)
            s = solve_hss_mp(m, dps=dps + 10)
            p = _mp_params(m)
            if slope == "trajectory":
                t = trajectory_slope(p, s.delta_star, s.gamma1, target_digits=target_digits)
                g = None if t is None else t[0]
            else:
                j = jacobian_slopes(p, s.delta_star, s.gamma1)
                g = None if j is None else j[0][1]
            if g is None:
                return None
            vals.append(s.gamma1 + g * (s0.delta_star - s.delta_star))
        return (vals[0] - vals[1]) / (2 * eta)


def _numdiff_partials(mix_mp, g1, D):
    """mpmath.diff of cooling.partial_cooling_rates with gamma2 = (1 - x1 gamma1)/x2:
    (d/dDelta*)_{gamma1,x1}, (d/dgamma1)_{Delta*,x1}, (d/dx1)_{gamma1,Delta*} per species."""
    from ..cooling import partial_cooling_rates
    x1 = mix_mp.x1

    def z(i, g1_, D_, x1_):
        m = mix_mp if x1_ is x1 else mix_mp.replace(x1=x1_)
        return partial_cooling_rates(m, g1_, (1 - x1_ * g1_) / (1 - x1_), D_)[i]

    out = {}
    for i in (0, 1):
        out[("d_delta", i)] = mpmath.diff(lambda u: z(i, g1, u, x1), D)
        out[("d_gamma1", i)] = mpmath.diff(lambda u: z(i, u, D, x1), g1)
        out[("d_x1", i)] = mpmath.diff(lambda u: z(i, g1, D, u), x1)
    return out


def check_derivatives_sample(n, seed, dps=30, params=None, trajectory=True, a16="trajectory", a16_every=1,
                             partials=True):
    """Analytic derivatives vs independent numerics, over ``n`` random mixtures.

    1. ``derivatives.cooling_rate_partials`` (mp path and float path) vs ``mpmath.diff`` of
       ``cooling.partial_cooling_rates`` (gamma2 = (1 - x1 gamma1)/x2), at the HSS and at a
       generic off-steady state (gamma1 x 1.25, Delta* x 0.8). Scale: sum of |partials| of
       both species (a partial can vanish).
    2. a11: ``normal_solution(root="printed")`` and ``root="slow"`` (mp) vs the slow
       eigen-slope of the mpmath.diff Jacobian of the unsteady equations and vs
       ``trajectory_slope``; counts mixtures where the printed root is the *fast* one, and
       checks that the focus classification (Y^2 - 4XZ < 0) agrees with the Jacobian's.
    3. a16: ``normal_solution`` vs ``normal_solution_dx1`` (every ``a16_every``-th mixture) with
       the slopes h_D(x1') from the unsteady flow (a16="trajectory") or from the mpmath.diff
       Jacobian (a16="jacobian"); a16=None skips it.
    4. Float path: ``normal_solution`` on float inputs vs the mp values (digits delivered by
       the float pipeline for a11, a16, A (2.9), B (2.10)); and B vs the slow eigenvalue.
    """
    from ..derivatives import cooling_rate_partials, normal_solution, NoNormalSolution
    from ..steady_state import solve_hss, HSSNotFound

    params = params or sample_parameters(n, seed)
    res = CheckResult("derivatives vs numerical differentiation / unsteady flow", n)
    res.extra.update({"printed root is the fast one": [], "focus (no real a11)": 0,
                      "focus classification disagrees": []})
    t_traj = t_a16 = 0.0
    count = 0
    for d, mix, idx in sample_mixtures(params):
        fl = solve_hss(mix, errors="mask")
        for k in range(len(idx)):
            m1 = mix.at(k)
            case = _case(m1)
            count += 1
            with mpmath.workdps(dps):
                try:
                    s = solve_hss(exact_mp(m1), precision="mp", dps=dps + 10)
                except HSSNotFound as exc:
                    res.failures.append((case, f"mp HSS: {exc}"))
                    continue
                mm = exact_mp(m1)
                # 1. partials
                for label, (g1, D) in () if not partials else (("HSS", (s.gamma1, s.delta_star)),
                                       ("off-steady", (s.gamma1 * mpmath.mpf("1.25"), s.delta_star * mpmath.mpf("0.8")))):
                    g2 = (1 - mm.x1 * g1) / mm.x2
                    if g2 <= 0:
                        continue
                    num = _numdiff_partials(mm, g1, D)
                    an = cooling_rate_partials(mm, g1, g2, D)
                    anf = cooling_rate_partials(m1, float(g1), float(g2), float(D))
                    for q in ("d_delta", "d_gamma1", "d_x1"):
                        sc = abs(num[(q, 0)]) + abs(num[(q, 1)])
                        for i in (0, 1):
                            res.record(f"partial {q} mp vs mpmath.diff ({label})",
                                       digits(getattr(an, q)[i], num[(q, i)], scale=sc), case)
                            res.record(f"partial {q} float vs mpmath.diff ({label})",
                                       digits(float(np.asarray(getattr(anf, q)[i])), num[(q, i)], scale=sc), case)
                # 2. a11
                p = _mp_params(mm)
                jac = jacobian_slopes(p, s.delta_star, s.gamma1)
                try:
                    ns_p = normal_solution(mm, s, root="printed")
                    ns_s = normal_solution(mm, s, root="slow")
                except NoNormalSolution:
                    res.extra["focus (no real a11)"] += 1
                    if jac is not None:
                        res.extra["focus classification disagrees"].append(case)
                    continue
                if jac is None:
                    res.extra["focus classification disagrees"].append(case)
                    continue
                (lam_s, g_s), (lam_f, g_f) = jac
                sc = abs(g_s) + abs(g_f) + abs(s.gamma1 / s.delta_star) * mpmath.mpf(10) ** -12
                res.record("a11 slow root vs Jacobian slow slope", digits(ns_s.dgamma1_ddelta, g_s, scale=sc), case)
                dp = digits(ns_p.dgamma1_ddelta, g_s, scale=sc)
                if digits(ns_p.dgamma1_ddelta, g_f, scale=sc) > dp:
                    res.extra["printed root is the fast one"].append(case)
                else:
                    res.record("a11 printed root vs Jacobian slow slope", dp, case)
                res.record("B (2.10) vs slow eigenvalue", digits(ns_s.B, lam_s), case)
                if trajectory:
                    t0 = time.perf_counter()
                    tr = trajectory_slope(p, s.delta_star, s.gamma1, target_digits=20)
                    t_traj += time.perf_counter() - t0
                    if tr is None:
                        res.failures.append((case, "trajectory flow map has complex eigenvalues"))
                    else:
                        res.record("a11 slow root vs unsteady-trajectory slope",
                                   digits(ns_s.dgamma1_ddelta, tr[0], scale=sc), case)
                        res.record("slow eigenvalue Jacobian vs trajectory", digits(lam_s, tr[2]), case)
                # 3. a16
                if a16 and a16_every and k % a16_every == 0:
                    t0 = time.perf_counter()
                    a16v = normal_solution_dx1(mm, dps=dps, slope=a16)
                    t_a16 += time.perf_counter() - t0
                    if a16v is None:
                        res.failures.append((case, "a16 construction hit a focus"))
                    else:
                        sc16 = abs(ns_s.dgamma1_dx1) + abs(s.gamma1)
                        res.record(f"a16 vs normal solution at neighbouring x1 ({a16})",
                                   digits(ns_s.dgamma1_dx1, a16v, scale=sc16), case)
                # 4. float path
                if np.isfinite(fl.delta_star[k]):
                    try:
                        nf = normal_solution(m1, _hss_at(fl, k), root="slow")
                        for q, ref, scale in (("a11", ns_s.dgamma1_ddelta, sc),
                                              ("a16", ns_s.dgamma1_dx1, abs(ns_s.dgamma1_dx1) + abs(s.gamma1)),
                                              ("A (2.9)", ns_s.A, None), ("B (2.10)", ns_s.B, None)):
                            val = {"a11": nf.dgamma1_ddelta, "a16": nf.dgamma1_dx1, "A (2.9)": nf.A, "B (2.10)": nf.B}[q]
                            if scale is None:
                                scale = abs(ref) + mpmath.mpf(10) ** -300
                            res.record(f"{q} float path vs mp", digits(float(np.asarray(val)), ref, scale=scale), case)
                    except NoNormalSolution:
                        res.failures.append((case, "float path: focus but mp path not"))
    res.timings["trajectory slopes (total)"] = t_traj
    res.timings["a16 constructions (total)"] = t_a16
    return res


def _hss_at(fl, k):
    from ..steady_state import SteadyState
    return SteadyState(delta_star=float(fl.delta_star[k]), gamma1=float(fl.gamma1[k]), gamma2=float(fl.gamma2[k]))


def run_all(n_hss=200, n_derivatives=8, seed=0, dps=40, processes=1, trajectory=True):
    """The checks of this module in one call (for the precision_report notebook): returns
    {"hss": CheckResult, "derivatives": CheckResult[, "quadrature": CheckResult]}."""
    out = {"hss": check_hss_sample(n_hss, seed, dps=dps, processes=processes),
           "derivatives": check_derivatives_sample(n_derivatives, seed + 1, dps=30, trajectory=trajectory,
                                                   a16="trajectory" if trajectory else "jacobian")}
    try:
        out["quadrature"] = check_cooling_quadrature(seed=seed + 2)
    except NotImplementedError:
        pass
    return out


# --------------------------------------------------------------------------------- quadrature
def check_cooling_quadrature(n=6, seed=0, dps=30, params=None, n_hermite=3):
    """Eq. (1.29.2) (``cooling.partial_cooling_rates``, mp path) vs the weak-form quadrature
    ``hp.collision_quadrature.partial_cooling_rates_quadrature`` (Gauss-Hermite in the centre-of-mass
    and transverse relative velocity, half-range Gauss in sigma.g: exact for this polynomial
    moment, so the agreement is limited only by the working precision), at ``dps`` digits.

    States: the mp HSS of each mixture and a generic off-steady state (gamma1 x 1.25 or x 0.8,
    Delta* x 0.8 + 0.1). Digits are relative to the sum of |terms| of the printed formula (the
    rates vanish at the HSS). Also checks the quadrature's zeta0* = x1 gamma1 zeta1* + x2 gamma2 zeta2*
    at the HSS against 0 on the same scale.
    """
    from ..cooling import partial_cooling_rates
    from ..steady_state import HSSNotFound, solve_hss
    from .collision_quadrature import partial_cooling_rates_quadrature

    params = params or sample_parameters(n, seed)
    res = CheckResult("cooling rates (1.29.2) vs weak-form quadrature", n)
    t_q = 0.0
    for d, mix, idx in sample_mixtures(params):
        for k in range(len(idx)):
            m1 = mix.at(k)
            case = _case(m1)
            with mpmath.workdps(dps):
                try:
                    s = solve_hss(exact_mp(m1), precision="mp", dps=dps + 10)
                except HSSNotFound as exc:
                    res.failures.append((case, f"mp HSS: {exc}"))
                    continue
                mm = exact_mp(m1)
                zeta = PrintedZeta(_mp_params(mm))
                g1 = s.gamma1 * mpmath.mpf("1.25")
                if (1 - mm.x1 * g1) <= 0:
                    g1 = s.gamma1 * mpmath.mpf("0.8")
                states = (("HSS", s.gamma1, s.gamma2, s.delta_star),
                          ("off-steady", g1, (1 - mm.x1 * g1) / mm.x2, s.delta_star * mpmath.mpf("0.8") + mpmath.mpf("0.1")))
                for label, a1, a2, D in states:
                    t0 = time.perf_counter()
                    q = partial_cooling_rates_quadrature(mm, a1, a2, D, n_hermite=n_hermite)
                    t_q += time.perf_counter() - t0
                    c = partial_cooling_rates(mm, a1, a2, D)
                    _, sc = zeta(a1, a2, D, terms=True)
                    res.record(f"zeta_i* (1.29.2) vs quadrature ({label})",
                               min(digits(c[i], q[i], scale=sc[i]) for i in range(2)), case)
                    if label == "HSS":
                        z0 = mm.x1 * a1 * q[0] + mm.x2 * a2 * q[1]
                        res.record("quadrature zeta0* at the HSS vs 0",
                                   digits(z0, 0, scale=mm.x1 * a1 * sc[0] + mm.x2 * a2 * sc[1]), case)
    res.timings["quadrature (total)"] = t_q
    return res
