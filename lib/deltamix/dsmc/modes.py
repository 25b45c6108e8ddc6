"""Hydrodynamic modes from a spatial DSMC run (``deltamix.dsmc.spatial.simulate_modes``).

The run stores, per replica, the linear response r_j(t) of the four longitudinal fields
z = (n1/N1, n2/N2, g_x/(N v_th), e/(N d T/2)) at wave number q to a small imposed wave of each
field j (half the difference of the runs with +amplitude and -amplitude, divided by the
amplitude), and the response of g_y to the transverse wave. Linearised hydrodynamics says that
after the kinetic transient (t >= t0)

    R(t) = [r_1(t) ... r_4(t)] = exp(M(q) (t - t0)) A,

with M(q) the 4 x 4 generator of the longitudinal fields (the paper's M(k) of Eq. (2.5) in
another basis: same eigenvalues) and A the responses at t0. ``fit_response`` finds M and A by
nonlinear least squares over every stored time (all fields, all perturbed kinds), starting from
the log of the least-squares propagator over a short lag. The eigenvalues of M are the four
longitudinal modes (heat, diffusion, the sound pair), the transverse rate s_perp(q) comes from
r(t) = a exp(s_perp (t - t0)). Using the mean response, not lagged correlations of the
fluctuating fields, keeps the regressors free of noise (no errors-in-variables bias).

Reduced units: rates per nu_H = sqrt(2T) (T the run's measured temperature), k = q l_H
(l_H = 1 in the simulation units). Error bars: jackknife over replicas (delete one, refit),
G - 1 degrees of freedom for the G stored groups of replicas (independent estimates); each
jackknife fit's modes are matched to the full fit's.
"""
from __future__ import annotations

import functools
import itertools
import math
from dataclasses import dataclass

import numba as nb
import numpy as np
from scipy import linalg, optimize

__all__ = ["fit_response", "fit_decay", "ModeMeasurement", "measure_modes", "match_modes", "theory_modes",
           "sonine_hss_state"]


def match_modes(ev, reference):
    """Permutation of ``ev`` closest (sum of |differences|) to ``reference`` (same length)."""
    ev = np.asarray(ev)
    ref = np.asarray(reference)
    best = None
    for perm in itertools.permutations(range(len(ev))):
        cost = float(np.sum(np.abs(ev[list(perm)] - ref)))
        if best is None or cost < best[0]:
            best = (cost, perm)
    return ev[list(best[1])]


def _sorted(ev):
    return ev[np.lexsort((ev.imag, ev.real))]


def _basis(tt, params, n_pairs):
    """Columns exp(s t) for the real rates and exp(a t) cos(b t), exp(a t) sin(b t) for each
    complex pair; params = (real rates..., a_1, b_1, ...) with the pairs last. ``params`` may
    also be a stack (B, n) of parameter vectors: then (B, T, P), each the same numbers as
    alone (the arithmetic is elementwise)."""
    params = np.asarray(params, float)
    n_real = params.shape[-1] - 2 * n_pairs
    par = params[..., None]                       # broadcasts against the times
    cols = [np.exp(par[..., i, :] * tt) for i in range(n_real)]
    for p_ in range(n_pairs):
        a, b = par[..., n_real + 2 * p_, :], par[..., n_real + 2 * p_ + 1, :]
        e = np.exp(a * tt)
        cols += [e * np.cos(b * tt), e * np.sin(b * tt)]
    return np.stack(cols, axis=-1)


@nb.njit(cache=True, nogil=True)
def _normal_equations(Phi, W2, Y):
    """The weighted normal equations of every signal j for each basis b of the stack Phi
    (B, T, P): A[b, j] = sum_t (Phi_tp W2_tj) Phi_tq and r[b, j] = sum_t (Phi_tp W2_tj) Y_tj,
    each sum in time order from 0 (the order and products of ``np.einsum("tp,tj,tq->jpq")``;
    compiled without fast-math: no fused multiply-add, no reassociation)."""
    B, T, P = Phi.shape
    J = W2.shape[1]
    A = np.zeros((B, J, P, P))
    r = np.zeros((B, J, P))
    for b in range(B):
        for t in range(T):
            for j in range(J):
                w = W2[t, j]
                y = Y[t, j]
                for p in range(P):
                    pw = Phi[b, t, p] * w
                    r[b, j, p] += pw * y
                    for q in range(P):
                        A[b, j, p, q] += pw * Phi[b, t, q]
    return A, r


def _eigs(params, n_pairs):
    n_real = len(params) - 2 * n_pairs
    ev = [complex(params[i]) for i in range(n_real)]
    for p_ in range(n_pairs):
        a, b = params[n_real + 2 * p_], abs(params[n_real + 2 * p_ + 1])
        ev += [complex(a, -b), complex(a, b)]
    return np.array(ev)


def fit_response(t, R, t0, start, n_pairs, weights=None):
    """Fit the responses R (T, F, J) at times t (T,) for t >= t0 with a sum of modes:
    R(t) = sum_n exp(s_n (t - t0)) B_n (real modes; complex pairs as exp(a t) (cos, sin)(b t)),
    the amplitude matrices B_n free (linear least squares for given rates: variable
    projection), the rates by nonlinear least squares from ``start`` (real rates, then (a, b)
    of each of the ``n_pairs`` pairs). Linear hydrodynamics gives exactly this form, with
    s_n the eigenvalues of M(q). Returns (eigenvalues sorted by real part, rates, residual
    sum of squares). ``weights`` (shape of R): residual weights, e.g. 1/SE of each mean
    response (then the linear solves are weighted per signal as well).

    Speed: Levenberg-Marquardt (MINPACK) with scipy's forward-difference Jacobian; its n steps
    are evaluated together with the point (scipy's ``workers`` hook), the normal equations in
    numba (``_normal_equations``), each number computed as one vector at a time with
    ``np.einsum`` would (same products, sums in time order): the same bits as the plain fit,
    in about half its time (benchmarks/bench_modes_fit.py; tests/test_dsmc_modes_fit.py)."""
    t = np.asarray(t, float)
    R = np.asarray(R, float)
    use = np.flatnonzero(t >= t0 - 1e-12)
    if use.size < len(start) + 2:
        raise ValueError("fit_response: too few times after t0")
    tt = t[use] - t[use[0]]
    Y = R[use].reshape(use.size, -1)
    W = np.ones_like(Y) if weights is None else np.asarray(weights, float)[use].reshape(use.size, -1)

    W2 = np.ascontiguousarray(W * W)
    Y = np.ascontiguousarray(Y)

    def resids(pars):
        """The weighted residuals at each parameter vector of the stack ``pars`` (B, n), in one
        pass (the finite-difference Jacobian needs n + 1 of them per step)."""
        Phi = _basis(tt, pars, n_pairs)                             # (B, T, P)
        # weighted normal equations of every signal at once: (Phi^T W_j^2 Phi) c_j = Phi^T W_j^2 y_j
        A, b = _normal_equations(Phi, W2, Y)                        # (B, J, P, P), (B, J, P)
        coef = np.linalg.solve(A, b[..., None])[..., 0]            # (B, J, P)
        return [((Phi[i].copy() @ coef[i].copy().T - Y) * W).ravel() for i in range(len(Phi))]

    def resid(par):
        return resids(np.asarray(par, float)[None, :])[0]

    def batched(fun, xs):
        # scipy's map-like `workers` hook: the finite-difference steps, evaluated together
        # (``fun`` is ``resid`` as least_squares wraps it; same numbers, one pass)
        return resids(np.array(list(xs), float))

    res = optimize.least_squares(resid, np.asarray(start, float), method="lm", xtol=1e-13,
                                 ftol=1e-13, max_nfev=400, workers=batched)
    if not res.success or not np.all(np.isfinite(res.x)):
        raise ValueError(f"fit_response did not converge: {res.message}")
    ev = _eigs(res.x, n_pairs)
    return _sorted(ev), res.x, float(np.sum(res.fun ** 2))


def _start_from(ev):
    """Start parameters and the number of complex pairs from eigenvalues (pairs: Im != 0;
    a pair's members must be conjugates up to rounding)."""
    ev = np.asarray(ev, complex)
    ev = np.where(np.abs(ev.imag) < 1e-9 * np.maximum(1.0, np.abs(ev)), ev.real + 0j, ev)
    real = sorted(float(z.real) for z in ev if abs(z.imag) < 1e-12)
    pairs = sorted((float(z.real), float(z.imag)) for z in ev if z.imag >= 1e-12)
    if len(real) + 2 * len(pairs) != len(ev):
        raise ValueError(f"eigenvalues {ev} are not real or complex-conjugate pairs")
    par = real + [x for ab in pairs for x in ab]
    return par, len(pairs)


def fit_decay(t, r, t0, weights=None):
    """Fit r(t) = a exp(s (t - t0)) (t >= t0) by (weighted) least squares; returns (s, a)."""
    t = np.asarray(t, float)
    r = np.asarray(r, float)
    use = np.flatnonzero(t >= t0 - 1e-12)
    tt = t[use] - t[use[0]]
    rr = r[use]
    w = np.ones_like(rr) if weights is None else np.asarray(weights, float)[use]
    pos = rr > 0.2 * abs(rr[0])
    s0 = np.polyfit(tt[pos], np.log(rr[pos]), 1)[0] if pos.sum() >= 2 and rr[0] > 0 else -1.0
    res = optimize.least_squares(lambda th: (th[1] * np.exp(th[0] * tt) - rr) * w, [s0, rr[0]],
                                 method="lm", xtol=1e-14, ftol=1e-14)
    return float(res.x[0]), float(res.x[1])


def _weights(x, axis=0, floor=0.2):
    """1/SE of the mean over ``axis`` (replicas), each SE floored at ``floor`` times the median
    SE of its signal (the responses at the first samples have almost no noise)."""
    x = np.asarray(x, float)
    n = x.shape[axis]
    se = x.std(axis=axis, ddof=1) / math.sqrt(n)
    med = np.median(se, axis=0, keepdims=True) if se.ndim > 1 else np.median(se)
    return 1.0 / np.maximum(se, floor * np.maximum(med, 1e-300))


@dataclass
class ModeMeasurement:
    """Measured modes of one spatial run, in the paper's reduced units (tau = nu_H t,
    k = q l_H, nu_H = sqrt(2 T) with T the run's measured temperature).

    k (K,); longitudinal (K, 4) complex eigenvalues s_n(k) (ordered as the ``reference`` given
    to ``measure_modes``, else by real part); longitudinal_se (K, 4) complex: jackknife
    standard errors of the real and imaginary parts; transverse (K,), transverse_se (K,);
    dof = R - 1; t0: start of the fits, t_end (K,): their end at each k, the last time the
    mean response is above 4 standard errors (reduced time)."""

    k: np.ndarray
    longitudinal: np.ndarray
    longitudinal_se: np.ndarray
    transverse: np.ndarray
    transverse_se: np.ndarray
    dof: int
    nu_H: float
    t0: float
    t_end: np.ndarray = None


def signal_window(R, snr=4.0):
    """Index of the last stored time at which the mean response (over groups, axis 0) is above
    ``snr`` times its standard error (Frobenius norms over the remaining axes but time, axis 2
    of R (groups, kinds, times, fields) or axis 1 of (groups, times)). Fitting beyond it fits
    noise only (and lets a growing exponential of negligible amplitude absorb it)."""
    R = np.asarray(R, float)
    n = R.shape[0]
    m = R.mean(0)
    se = R.std(0, ddof=1) / math.sqrt(n)
    t_axis = 1 if R.ndim >= 4 else 0
    other = tuple(a for a in range(m.ndim) if a != t_axis)
    sig = np.sqrt((m ** 2).sum(axis=other))
    noise = np.sqrt((se ** 2).sum(axis=other))
    above = np.flatnonzero(sig > snr * noise)
    return int(above[-1]) if above.size else 0


def measure_modes(result, t0=None, reference=None, T=None, alternatives=()):
    """Modes of a ``simulate_modes`` result, in reduced units.

    ``t0``: start of the fits in reduced time (default: 2 mean free times of the most
    collisional species, past the imposed waves' kinetic transient). ``reference``: (K, 4)
    complex eigenvalues in reduced units (e.g. the theory's): they start the fits (and fix
    which modes are real and which a complex pair) and order the measured modes; the measured
    values do not depend on them otherwise. ``alternatives``: more (K, 4) eigenvalue sets (e.g.
    other theory variants) to start from; at each k the fit with the smallest weighted residual
    is kept (this also chooses between real and complex structures). ``T``: the temperature
    that sets nu_H = sqrt(2T) (default: the run's measured T)."""
    ex = result.extra["modes"]
    d = result.params["derived"]
    T = result.means["T"] if T is None else T
    nu_H = math.sqrt(2.0 * T)
    t = np.asarray(ex["time_engine"], float)                # engine time of the samples
    t0e = 2.0 * min(d["mean_free_time"]) if t0 is None else t0 / nu_H
    R = np.asarray(ex["response"], float)                  # (groups, kinds, times, K, 4)
    TR = np.asarray(ex["transverse_response"], float)      # (groups, times, K)
    nrep = R.shape[0]
    kk = np.asarray(ex["k"], float)
    K = kk.size
    ref = None if reference is None else np.asarray(reference) * nu_H     # engine units

    if ref is None:
        raise ValueError("measure_modes needs reference eigenvalues (e.g. the theory's), to "
                         "start the fits and to order the modes")

    # weights from the replica scatter of the full set (the same for the jackknife fits)
    W = _weights(R)                                        # (kinds, times, K, 4)
    WT = _weights(TR)                                      # (times, K)

    # per k, the stored times while the response is above 4 standard errors (full set)
    last = [max(signal_window(R[:, :, :, j, :]), int(np.searchsorted(t, t0e)) + 8) for j in range(K)]
    last_t = [max(signal_window(TR[:, :, j]), int(np.searchsorted(t, t0e)) + 8) for j in range(K)]

    def fit_all(Rs, TRs, starts_list):
        lon = np.zeros((K, 4), complex)
        tra = np.zeros(K)
        for j in range(K):
            e = last[j] + 1
            data = np.transpose(Rs[:, :e, j, :], (1, 2, 0))               # (times, 4, kinds)
            wj = np.transpose(W[:, :e, j, :], (1, 2, 0))
            best = None
            for starts in starts_list:
                par, n_pairs = _start_from(starts[j])
                try:
                    ev, _, rss = fit_response(t[:e], data, t0e, par, n_pairs, weights=wj)
                except (np.linalg.LinAlgError, ValueError):
                    continue
                if np.all(np.isfinite(ev)) and (best is None or rss < best[1]):
                    best = (ev, rss)
            if best is None:
                raise RuntimeError(f"measure_modes: no fit converged at k = {kk[j]}")
            lon[j] = match_modes(best[0], ref[j])
            et = last_t[j] + 1
            tra[j] = fit_decay(t[:et], TRs[:et, j], t0e, weights=WT[:et, j])[0]
        return lon, tra

    starts_list = [ref] + [np.asarray(a) * nu_H for a in alternatives]
    full_lon, full_tra = fit_all(R.mean(0), TR.mean(0), starts_list)
    ref = full_lon
    jl = np.zeros((nrep, K, 4), complex)
    jt = np.zeros((nrep, K))
    for r in range(nrep):
        keep = [i for i in range(nrep) if i != r]
        jl[r], jt[r] = fit_all(R[keep].mean(0), TR[keep].mean(0), [full_lon] + starts_list)
    f = (nrep - 1) / nrep
    lse = np.sqrt(f * np.sum((jl.real - jl.real.mean(0)) ** 2, axis=0)) + \
        1j * np.sqrt(f * np.sum((jl.imag - jl.imag.mean(0)) ** 2, axis=0))
    tse = np.sqrt(f * np.sum((jt - jt.mean(0)) ** 2, axis=0))
    return ModeMeasurement(k=kk, longitudinal=full_lon / nu_H, longitudinal_se=lse / nu_H,
                           transverse=full_tra / nu_H, transverse_se=tse / nu_H, dof=nrep - 1,
                           nu_H=nu_H, t0=t0e * nu_H,
                           t_end=np.array([t[i] for i in last]) * nu_H)


_MIX_FIELDS = ("mass_ratio", "diameter_ratio", "x1", "alpha11", "alpha22", "alpha12")


@functools.lru_cache(maxsize=64)
def _sonine_state(params, dim, dps):
    from ..parameters import Mixture
    from ..steady_state import SteadyState, solve_hss
    s = solve_hss(Mixture(*params, dim=dim), precision="mp", dps=dps, hss="sonine")
    return SteadyState(delta_star=float(s.delta_star), gamma1=float(s.gamma1), gamma2=float(s.gamma2),
                       a2_1=float(s.a2_1), a2_2=float(s.a2_2), hss="sonine")


def sonine_hss_state(mix, dps=30):
    """The Sonine-corrected HSS (docs/sonine_hss.md) of a single mixture, solved by the mp path at
    ``dps`` digits and rounded to floats: a state that does not depend on the CPU's last bits."""
    return _sonine_state(tuple(float(getattr(mix, f)) for f in _MIX_FIELDS), int(mix.dim), int(dps))


def theory_modes(mix, k, variant="derived", heat_flux="paper", hss="maxwellian", dps=30):
    """The linear theory's modes at wave numbers ``k`` (``stability.modes_for_mixture``) with the
    transport coefficients at the HSS ``hss``: "maxwellian" (Eq. n1, as the paper) or "sonine"
    (``sonine_hss_state``; a stated approximation, ``transport.coefficients``: the Appendix-A
    coefficients with the Maxwellian trial functions at the Sonine T1/T2 and Delta*, without the a2
    corrections of the first-order collision frequencies). variant, heat_flux: as
    ``modes_for_mixture``."""
    from .. import stability
    from ..steady_state import check_hss
    from ..transport import coefficients
    if check_hss(hss) == "maxwellian":
        return stability.modes_for_mixture(mix, k, variant=variant, heat_flux=heat_flux)
    co = coefficients(mix, hss=sonine_hss_state(mix, dps), heat_flux=heat_flux)
    return stability.modes_for_mixture(mix, k, variant=variant, coeffs=co)
