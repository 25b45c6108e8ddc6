"""Fast float path of the collision matrix elements: the raw integrals of ``elements`` written as
polynomials in the pair parameters with precomputed, mixture-independent coefficients
(docs/sonine_galerkin.md Sec. 3, "Fast path").

With x' = x - h sigma, h = A s + C, the test polynomial expands in powers of h,
psi_k(x') . phi_l = sum_n h^n T_kln(x, y, sigma), and h^n = sum_m binom(n, m) A^m C^(n-m) s^m, so

    raw[k, l] = sum_{n>=1} sum_{m<=n} binom(n, m) A^m C^(n-m) I_klnm(phi),
    I_klnm(phi) = int W s^m T_kln                                                    (S6)

(the n = 0 term is psi_k(x) - psi_k(x) = 0). Each I_klnm is a trigonometric polynomial in phi of
degree <= 4N+4 (x, y are linear in cos phi, sin phi), so it is fixed exactly by its values at
8N+9 equispaced phi (a discrete Fourier transform); those values come from the same exact Gauss
rule as ``elements`` (Sec. 3), with the h-polynomials formed by exact polynomial arithmetic at
the nodes. The per-mixture work is then a matrix product with the Fourier features of phi.
Precomputation: once per (kind, d, N) and process (seconds in d = 2 at N = 4, about ten times
more in d = 3). Opt-in: ``pair_elements(..., path="fast")`` and the ``path`` argument of the Galerkin
functions, ``sonine.sonine_coefficients`` and ``transport.coefficients(..., sonine_path="fast")``.
Accuracy: the expansion in powers of A and C loses digits when A = (1+alpha) mu_ji/cos(phi) is
large (disparate pairs); agreement with the quadrature path is 1e-13 to 6e-12 relative to the
largest element of a mixture at N <= 4 (test ``test_fast_path_matches_the_quadrature_path``), so
the mp-agreement guarantee (>= 12 digits) belongs to the quadrature path only.
"""
from __future__ import annotations

import functools
import math

import numpy as np

from .elements import invariant_nodes, laguerre

__all__ = ["fourier_tables", "raw_pair_integrals_fast"]


def _pmul(a, b):
    """Product of polynomials in h with coefficient arrays [..., q, deg+1] (broadcast over q)."""
    na, nb = a.shape[-1], b.shape[-1]
    out = np.zeros(np.broadcast_shapes(a.shape[:-1], b.shape[:-1]) + (na + nb - 1,))
    for i in range(na):
        out[..., i:i + nb] += a[..., i:i + 1] * b
    return out


def _sample(kind, d, N, cphi, sphi, nodes):
    """I[k, l, n, m] of (S6) at one phi (float, exact rule)."""
    r2, ru1, U2, s, tau, W = nodes
    K = N + 1
    a = d / 2 if kind == "vector" else d / 2 + 1
    c, sn = cphi, sphi
    cc, ss, cs = c * c, sn * sn, c * sn
    X = cc * r2 + 2 * cs * ru1 + ss * U2
    Y = ss * r2 - 2 * cs * ru1 + cc * U2
    Z = -cs * r2 + (cc - ss) * ru1 + cs * U2
    xi = c * s + sn * tau
    eta = -sn * s + c * tau
    one = np.ones_like(X)
    z = np.stack([X, -2 * xi, one], axis=-1)              # x'^2 as a polynomial in h
    Lp = [one[:, None]]
    if K > 1:
        Lp.append(np.stack([1 + a - X, 2 * xi, -one], axis=-1))
    for k in range(1, K - 1):
        nxt = np.zeros((X.shape[0], 2 * k + 3))
        nxt[:, :2 * k + 1] += (2 * k + 1 + a) * Lp[k]
        nxt -= _pmul(z, Lp[k])
        nxt[:, :2 * k - 1] -= (k + a) * Lp[k - 1]
        Lp.append(nxt / (k + 1))
    xxp = np.stack([X, -xi], axis=-1)
    yxp = np.stack([Z, -eta], axis=-1)
    if kind == "vector":
        f_own, f_cross = xxp, yxp
        trial = (laguerre(K, a, X), laguerre(K, a, Y))
    else:
        f_own = _pmul(xxp, xxp)
        f_own[:, :3] -= (X / d)[:, None] * z
        f_cross = _pmul(yxp, yxp)
        f_cross[:, :3] -= (Y / d)[:, None] * z
        trial = (laguerre(K, a, X), laguerre(K, a, Y))
    nmax = 2 * N + (2 if kind == "vector" else 3)          # degree in h of the test polynomial, + 1
    spow = np.stack([s ** m for m in range(nmax)], axis=1)   # [q, m]
    out = np.zeros((2, K, K, nmax, nmax))
    for t, (f, tr) in enumerate(((f_own, trial[0]), (f_cross, trial[1]))):
        Tr = np.stack(tr, axis=1) * W[:, None]                # [q, l]
        for k in range(K):
            P = _pmul(f, Lp[k])                               # [q, n]
            nn = P.shape[1]
            # I[l, n, m] = sum_q Tr[q, l] P[q, n] s^m
            TP = (Tr[:, :, None] * P[:, None, :]).reshape(P.shape[0], -1)     # [q, l*n]
            out[t, k, :, :nn, :nn] = (TP.T @ spow[:, :nn]).reshape(K, nn, nn)
    out[:, :, :, 0, :] = 0.0        # h^0: psi_k(x) - psi_k(x), the subtracted term of (S4)
    return out


@functools.lru_cache(maxsize=16)
def fourier_tables(kind, d, N):
    """(cos_coef, sin_coef, nmax): arrays [2 (own, cross), p, k, l, n, m] of the Fourier series of
    I_klnm(phi) (S6), p = 0..4N+4."""
    Kt = 4 * N + 4
    P = 2 * Kt + 1
    nodes = invariant_nodes(d, N)
    phis = 2 * math.pi * np.arange(P) / P
    S = np.stack([_sample(kind, d, N, math.cos(p), math.sin(p), nodes) for p in phis])   # [P, 2, k, l, n, m]
    F = np.fft.rfft(S, axis=0) / P                                                          # [Kt+1, ...]
    cos_c = 2 * F.real
    sin_c = -2 * F.imag
    cos_c[0] /= 2
    sin_c[0] = 0
    return np.moveaxis(cos_c, 0, 1), np.moveaxis(sin_c, 0, 1), S.shape[-1]


def _degree_bounds(kind, N):
    """(n_max(k), deg(k, l, n)): the degree in h of the test polynomial of order k, and the degree in
    (cos phi, sin phi) of the h^n coefficient of the (k, l) integrand (every x, y factor is linear
    in them, each power of h removes one): vector 2k+1 and 2k+2l+2-n, tensor 2k+2 and 2k+2l+4-n."""
    if kind == "vector":
        return (lambda k: 2 * k + 1), (lambda k, l, n: 2 * k + 2 * l + 2 - n)
    return (lambda k: 2 * k + 2), (lambda k, l, n: 2 * k + 2 * l + 4 - n)


#: coefficients the degree and parity bounds drop must be below this, relative to the largest
#: (they are rounding noise of the FFT; checked when the plan is built)
_DROP_TOL = 1e-13


@functools.lru_cache(maxsize=16)
def _plan(kind, d, N):
    """The evaluation plan of ``raw_pair_integrals_fast``: only the coefficients that can be
    non-zero, ordered so that the test order k uses a prefix of the features.

    Unlike pairs: features (p, trig, n, m) = [cos p phi | sin p phi] binom(n, m) A^m C^(n-m) with
    1 <= n <= n_max(k), m <= n, p = n (mod 2) (every power of h comes with a factor of matching
    parity in cos phi, sin phi) and p <= deg(k, N, n) (``_degree_bounds``); sorted by the smallest
    k that needs them, so block k is the prefix of length ``lens[k]``, with its table
    ``tabs[k]`` [lens[k], 2 (own, cross) * K] (entries with p > deg(k, l, n) exactly zero).
    Like pairs (theta_i = theta_j, phi = pi/4): the table at phi = pi/4 sampled directly with the
    exact rule, [cols (n, m), 2 K K]. Raises if a dropped coefficient is not negligible."""
    cos_c, sin_c, nmax = fourier_tables(kind, d, N)          # [2, p, k, l, n, m]
    K = N + 1
    nk, deg = _degree_bounds(kind, N)
    keep = np.zeros(cos_c.shape, dtype=bool)
    combos = []                                               # (kmin, p, trig, n, m)
    for n in range(1, nmax):
        for m in range(n + 1):
            for p in range(n % 2, cos_c.shape[1], 2):
                ks = [k for k in range(K) if n <= nk(k) and p <= deg(k, N, n)]
                if not ks:
                    continue
                for trig in ((0, 1) if p > 0 else (0,)):
                    combos.append((ks[0], p, trig, n, m))
                for k in ks:
                    for l in range(K):
                        if p <= deg(k, l, n):
                            keep[:, p, k, l, n, m] = True
    nn, mm = np.meshgrid(np.arange(nmax), np.arange(nmax), indexing="ij")
    used = (mm <= nn) & (nn >= 1)                               # the terms of (S6); the rest is never read
    drop = ~keep & used
    scale = max(np.abs(np.where(used, cos_c, 0)).max(), np.abs(np.where(used, sin_c, 0)).max())
    dropped = max(np.abs(np.where(drop, cos_c, 0)).max(), np.abs(np.where(drop, sin_c, 0)).max())
    if dropped > _DROP_TOL * scale:
        raise RuntimeError(f"sonine.fast: a coefficient outside the degree/parity bounds is {dropped / scale:.1e} "
                           f"of the largest ({kind}, d = {d}, N = {N}); the bounds are wrong")
    combos.sort()
    Kt1 = cos_c.shape[1]
    kmin, p_, trig_, n_i, m_i = (np.array(v) for v in zip(*combos))
    p_i = p_ + Kt1 * trig_                                    # column of [cos p phi | sin p phi]
    ucols = sorted(set(zip(n_i.tolist(), m_i.tolist())))
    col_n, col_m = (np.array(v) for v in zip(*ucols))
    col_binom = np.array([math.comb(n, m) for n, m in ucols], float)
    where = {c: i for i, c in enumerate(ucols)}
    c_i = np.array([where[(int(n), int(m))] for n, m in zip(n_i, m_i)])
    both = np.where(keep, cos_c, 0.0), np.where(keep, sin_c, 0.0)
    lens, tabs = [], []
    for k in range(K):
        ln = int(np.sum(kmin <= k))
        tab = np.zeros((ln, 2, K))
        for t in (0, 1):
            idx = np.nonzero(trig_[:ln] == t)[0]
            # [2 (own, cross), p, l, n, m] at this k; advanced indices -> [len(idx), 2, l]
            tab[idx] = both[t][:, p_[idx], k][np.arange(2)[None, :, None], np.arange(len(idx))[:, None, None],
                                              np.arange(K)[None, None, :], n_i[idx][:, None, None],
                                              m_i[idx][:, None, None]]
        lens.append(ln)
        tabs.append(tab.reshape(ln, 2 * K))
    # like pairs: phi = pi/4 directly
    like = _sample(kind, d, N, math.sqrt(0.5), math.sqrt(0.5), invariant_nodes(d, N))   # [2, k, l, n, m]
    cols = [(n, m) for n in range(1, nmax) for m in range(n + 1)]
    ln_, lm_ = np.array([c[0] for c in cols]), np.array([c[1] for c in cols])
    like_tab = np.moveaxis(like[:, :, :, ln_, lm_], -1, 0).reshape(len(cols), 2 * K * K)
    like_binom = np.array([math.comb(int(n), int(m)) for n, m in cols], float)
    return dict(K=K, nmax=nmax, Kt1=Kt1, p_i=p_i, c_i=c_i, col_n=col_n, col_m=col_m, col_binom=col_binom, lens=lens,
                tabsT=[np.ascontiguousarray(t.T) for t in tabs],
                like_n=ln_, like_m=lm_, like_binom=like_binom, like_tab=like_tab)


def raw_pair_integrals_fast(kind, d, N, cphi, sphi, A, C, chunk=256):
    """(own, cross) raw integrals [m, k, l] from the precomputed tables (same as
    ``elements.raw_pair_integrals`` to ~1e-12 relative; float only). Per unlike pair and test
    order k one matrix product of that order's table with the features (``_plan``; laid out
    [feature, mixture], so that block k is a contiguous prefix of rows); like pairs
    (cos phi = sin phi) use the table at phi = pi/4 and the powers of A and C alone."""
    pl = _plan(kind, d, int(N))
    K, nmax, Kt1 = pl["K"], pl["nmax"], pl["Kt1"]
    cphi, sphi, A, C = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=float)) for v in (cphi, sphi, A, C)))
    mtot = cphi.shape[0]
    own = np.empty((mtot, K, K))
    cross = np.empty((mtot, K, K))
    like = cphi == sphi
    for rows, is_like in ((np.nonzero(like)[0], True), (np.nonzero(~like)[0], False)):
        for lo in range(0, rows.shape[0], chunk):
            r = rows[lo:lo + chunk]
            if r.shape[0] == mtot:
                r = slice(None)                                          # one chunk of everything: no gathers
            Ap, Cp = _powers(A[r], nmax), _powers(C[r], nmax)             # [n, mixture]
            if is_like:
                poly = pl["like_binom"][:, None] * Ap[pl["like_m"]] * Cp[pl["like_n"] - pl["like_m"]]
                out = (pl["like_tab"].T @ poly).T.reshape(-1, 2, K, K)
                own[r], cross[r] = out[:, 0], out[:, 1]
                continue
            cs, sn = cphi[r], sphi[r]
            trig = np.empty((2 * Kt1, cs.shape[0]))                      # [cos p phi | sin p phi, mixture]
            trig[0], trig[Kt1] = 1.0, 0.0
            trig[1], trig[Kt1 + 1] = cs, sn
            c2 = 2 * cs
            for p in range(2, Kt1):                                      # Chebyshev recursion
                np.subtract(c2 * trig[p - 1], trig[p - 2], out=trig[p])
                np.subtract(c2 * trig[Kt1 + p - 1], trig[Kt1 + p - 2], out=trig[Kt1 + p])
            poly = pl["col_binom"][:, None] * Ap[pl["col_m"]] * Cp[pl["col_n"] - pl["col_m"]]   # [(n, m), mixture]
            F = trig[pl["p_i"]] * poly[pl["c_i"]]
            res = np.empty((K, 2, K, cs.shape[0]))
            for k in range(K):
                np.matmul(pl["tabsT"][k], F[:pl["lens"][k]], out=res[k].reshape(2 * K, -1))
            res = res.transpose(1, 3, 0, 2)                              # [own/cross, mixture, k, l]
            own[r], cross[r] = res[0], res[1]
    return own, cross


def _powers(v, nmax):
    """[v^0, ..., v^(nmax-1)] as rows (repeated products)."""
    out = np.empty((nmax, v.shape[0]))
    out[0] = 1.0
    for n in range(1, nmax):
        np.multiply(out[n - 1], v, out=out[n])
    return out
