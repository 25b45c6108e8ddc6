"""Sonine-corrected homogeneous steady state of the Delta-model mixture (docs/sonine_hss.md).

Each species' distribution is f_i = f_iM [1 + a2_i S2(c_i^2)] (S2 the second Sonine polynomial in
d dimensions, c_i^2 = m_i v^2/(2 T_i)). The HSS is the zero of the four exact moment conditions
(docs/sonine_hss.md, Eqs. (S8)-(S9)) evaluated with that trial distribution:

    zeta_i*  = -(2 cd/t_i)     sum_j x_j s_ij E_ij = 0     (energy, Eq. S8)
    mu4_i*   = -(d cd/t_i^2)   sum_j x_j s_ij Q_ij = 0     (fourth moment, Eq. S9)

with t_i = gamma_i/M_i = 2T_i/(m_i sqrt(2T/mbar)^2), s_ij = (sigma_ij/sigma12)^(d-1), cd of Eq. (1.29.2)
and E_ij, Q_ij the weak-form pair integrals of psi = v^2, v^4 (Eqs. S5-S6), bilinear in
(1, a2_i) x (1, a2_j). ``truncation="linear"`` (default) drops the products a2_i a2_j (a2_i^2 in the
like pair); ``"quadratic"`` keeps them. The pair integrals are the generated tables of
``_sonine_tables`` (docs/derivations/sonine_hss_sympy.py); every function works on numpy arrays
(broadcasting) and on mpmath scalars.
"""
from __future__ import annotations

import functools

import mpmath
import numpy as np

from .. import _backend as B
from ..pairs import PAIRS, species_pairs
from ..parameters import Mixture
from ._sonine_tables import TABLES
from .maxwellian import HSSNotFound, SteadyState, gammas_from_ratio, solve_hss_maxwellian

__all__ = ["TRUNCATIONS", "pair_integrals", "moment_coefficients", "partial_cooling_rates_sonine",
           "fourth_moment_rates", "sonine_residuals", "solve_hss_sonine", "solve_hss_sonine_mp",
           "AMONS"]

TRUNCATIONS = ("linear", "quadratic")
# monomials in the Sonine coefficients: 1, a2_1, a2_2, a2_1^2, a2_1 a2_2, a2_2^2
AMONS = ("1", "a1", "a2", "a1a1", "a1a2", "a2a2")
_WEIGHT_MON = {  # (species i, pair (i, j)) weight label -> monomial
    "0": lambda i, j: "1", "i": lambda i, j: f"a{i}", "j": lambda i, j: f"a{j}",
    "ij": lambda i, j: "a" + "a".join(sorted((str(i), str(j)))),
}


def check_truncation(truncation):
    if truncation not in TRUNCATIONS:
        raise ValueError(f"truncation must be one of {TRUNCATIONS}; got {truncation!r}")
    if truncation == "quadratic" and not {"E_ij", "Q_ij"} <= set(TABLES):
        raise NotImplementedError("truncation='quadratic' needs the E_ij, Q_ij tables: run "
                                  "docs/derivations/sonine_hss_sympy.py --write")
    return truncation


@functools.lru_cache(maxsize=None)
def _rows(key, dim, mp_dps=None):
    """Rows (k, l, n, coeffs of c^0..c^M) of TABLES[key] at dimension ``dim``, in float or mpf."""
    num = (lambda a, b: mpmath.mpf(a) / b) if mp_dps else (lambda a, b: a / b)
    sqpi = mpmath.sqrt(mpmath.pi) if mp_dps else float(np.sqrt(np.pi))
    out = []
    for k, l, n, e, mons in TABLES[key]:
        M = max(m for m, *_ in mons)
        co = [0] * (M + 1)
        for m, r, a, b in mons:
            co[m] = co[m] + num(a, b) * dim**r
        if e:
            co = [x * sqpi for x in co]
        out.append((k, l, n, tuple(co)))
    return tuple(out)


def pair_integrals(key, c, rS, mu_ji, alpha, dim):
    """Weak-form pair integral ``key`` ("E_0", "Q_i", ...; docs/sonine_hss.md Eqs. S5-S6) as a
    polynomial in Delta*: the list of its coefficients of Delta*^0, Delta*^1, ...
    c = t_i/(t_i + t_j), rS = sqrt(t_i + t_j) (t_i = gamma_i/M_i), mu_ji = m_j/(m_i + m_j),
    alpha = alpha_ij. Without the factor n_i n_j sigma_ij^(d-1) pi^((d-1)/2)/Gamma(d/2)."""
    mp = B.is_mp(c, rS, mu_ji, alpha)
    rows = _rows(key, int(dim), mpmath.mp.dps if mp else None)
    p = mu_ji * (1 + alpha)
    q1 = 2 * mu_ji                       # q = q1 Delta*
    L = max(r[1] for r in rows)
    out = [0] * (L + 1)
    for k, l, n, co in rows:
        P = co[-1]
        for x in co[-2::-1]:
            P = P * c + x
        out[l] = out[l] + P * p**k * q1**l * rS**n
    return out


@functools.lru_cache(maxsize=None)
def _batch_tables(keys, dim):
    """Stacked float tables of several keys for pair_integrals_batch. Output slot (key, l) is
    q1^l rS^n(key, l) sum_(k, m) C[slot, (k, m)] p^k c^m (homogeneity: one rS power per slot);
    returns C (slots x monomials), the monomial exponents (kk, mm), per-slot l and n, the slots."""
    slots, n_of = [], {}
    for key in keys:
        for k, l, n, co in _rows(key, dim):
            if (key, l) not in n_of:
                slots.append((key, l))
                n_of[(key, l)] = n
            assert n_of[(key, l)] == n, (key, l)
    K = max(r[0] for key in keys for r in _rows(key, dim))
    M = max(len(r[3]) for key in keys for r in _rows(key, dim))
    mons = [(k, m) for k in range(K + 1) for m in range(M)]
    C = np.zeros((len(slots), len(mons)))
    for key in keys:
        for k, l, n, co in _rows(key, dim):
            for m, x in enumerate(co):
                C[slots.index((key, l)), mons.index((k, m))] += x
    used = np.flatnonzero(np.any(C != 0, axis=0))
    C = C[:, used]
    kk = np.array([mons[u][0] for u in used])
    mm = np.array([mons[u][1] for u in used])
    lv = np.array([l for _, l in slots])
    nv = np.array([n_of[s_] for s_ in slots])
    return C, kk, mm, lv, nv, tuple(slots)


def _powers(x, n):
    """x^0 .. x^n stacked (n+1, size) by repeated multiplication (no complex pow)."""
    out = np.empty((n + 1,) + x.shape, dtype=np.result_type(x, 1.0))
    out[0] = 1
    for k in range(1, n + 1):
        out[k] = out[k - 1] * x
    return out


def pair_integrals_batch(keys, c, rS, mu_ji, alpha, dim):
    """pair_integrals for several keys at once: {key: [Delta*-coefficients]}. Float arrays (real or
    complex) use one matrix product over the stacked tables; mp scalars the per-key loop."""
    keys = tuple(keys)
    if B.is_mp(c, rS, mu_ji, alpha):
        return {key: pair_integrals(key, c, rS, mu_ji, alpha, dim) for key in keys}
    C, kk, mm, lv, nv, slots = _batch_tables(keys, int(dim))
    c, rS, mu_ji, alpha = np.broadcast_arrays(*(np.asarray(v) for v in (c, rS, mu_ji, alpha)))
    shape = c.shape
    c, rS, mu_ji, alpha = (v.ravel() for v in (c, rS, mu_ji, alpha))
    cpow = _powers(c, mm.max())
    ppow = _powers(mu_ji * (1 + alpha), kk.max())
    scale = _powers(2 * mu_ji, lv.max())[lv] * _powers(rS, nv.max())[nv]
    vals = (C @ (ppow[kk] * cpow[mm])) * scale
    out = {key: [0] * (max(l for k2, l in slots if k2 == key) + 1) for key in keys}
    for a, (key, l) in enumerate(slots):
        out[key][l] = vals[a].reshape(shape)
    return out


def _poly_add(acc, coefs, w):
    for l, x in enumerate(coefs):
        acc[l] = acc[l] + w * x
    return acc


def moment_coefficients(mix, gamma1, gamma2, truncation="linear"):
    """zeta_i* (Eq. S8) and mu4_i* (Eq. S9) of species i = 1, 2 as polynomials in Delta* and the
    Sonine coefficients: {(i, "zeta"|"mu4"): {amon: [coefficients of Delta*^l]}} with amon in AMONS
    (the quadratic monomials only for truncation="quadratic"). gamma1, gamma2 independent."""
    check_truncation(truncation)
    g = {1: gamma1, 2: gamma2}
    M = {1: mix.M1, 2: mix.M2}
    t = {i: g[i] / M[i] for i in (1, 2)}
    cd = mix.cd
    dim = mix.dim
    pairs = species_pairs(mix)
    weights = ("0", "i", "j") + (("ij",) if truncation == "quadratic" else ())
    out = {}
    for i in (1, 2):
        acc = {"zeta": {}, "mu4": {}}
        for (pi_, j) in PAIRS:
            if pi_ != i:
                continue
            xj, s, mu_ji, a, Mi, Mj = pairs[(i, j)]
            tot = t[i] + t[j]
            c = t[i] / tot
            rS = B.sqrt(tot)
            batch = pair_integrals_batch(tuple(m + "_" + wl for wl in weights for m in "EQ"), c, rS, mu_ji, a, dim)
            for wl in weights:
                mon = _WEIGHT_MON[wl](i, j)
                for mom, key in (("zeta", "E_" + wl), ("mu4", "Q_" + wl)):
                    coefs = batch[key]
                    pre = -(2 * cd / t[i]) if mom == "zeta" else -(dim * cd / t[i] ** 2)
                    d_ = acc[mom].setdefault(mon, [0] * len(coefs))
                    _poly_add(d_, coefs, pre * xj * s)
        out[(i, "zeta")] = acc["zeta"]
        out[(i, "mu4")] = acc["mu4"]
    return out


def _amon_values(a1, a2):
    return {"1": 1, "a1": a1, "a2": a2, "a1a1": a1 * a1, "a1a2": a1 * a2, "a2a2": a2 * a2}


def _evaluate(coefs, D, av):
    tot = 0
    for mon, cl in coefs.items():
        P = cl[-1]
        for x in cl[-2::-1]:
            P = P * D + x
        tot = tot + av[mon] * P
    return tot


def sonine_residuals(mix, gamma1, gamma2, delta_star, a2_1, a2_2, truncation="linear"):
    """(zeta_1*, zeta_2*, mu4_1*, mu4_2*) of Eqs. (S8)-(S9) at the given state (all independent)."""
    co = moment_coefficients(mix, gamma1, gamma2, truncation)
    av = _amon_values(a2_1, a2_2)
    return tuple(_evaluate(co[(i, m)], delta_star, av) for m in ("zeta", "mu4") for i in (1, 2))


def partial_cooling_rates_sonine(mix, gamma1, gamma2, delta_star, a2_1, a2_2, truncation="linear"):
    """Reduced partial cooling rates zeta_1*, zeta_2* with the Sonine corrections, Eq. (S8);
    with a2_1 = a2_2 = 0 this is Eq. (1.29.2). ``truncation`` "linear" (default, as the HSS
    solver) or "quadratic" (the exact value for the trial distribution)."""
    return sonine_residuals(mix, gamma1, gamma2, delta_star, a2_1, a2_2, truncation)[:2]


def fourth_moment_rates(mix, gamma1, gamma2, delta_star, a2_1, a2_2, truncation="linear"):
    """mu4_i* = -(1/(n_i nu)) sum_j int dv c_i^4 J_ij[f_i, f_j], Eq. (S9), i = 1, 2."""
    return sonine_residuals(mix, gamma1, gamma2, delta_star, a2_1, a2_2, truncation)[2:]


# ------------------------------------------------------------------------------ float solver
_ORDER = (("zeta", 1), ("zeta", 2), ("mu4", 1), ("mu4", 2))
_CHUNK = 2048
_START_TOL = 1e-2     # bracket width in ln(T1/T2) of the Maxwellian start: the Sonine shift (~5e-2) is larger, and
                     # Newton needs as many steps as from the converged Maxwellian HSS (3.2 on average)


def _stage(mix, u, truncation):
    g1, g2 = gammas_from_ratio(mix, np.exp(u))
    co = moment_coefficients(mix, g1, g2, truncation)
    return g1, g2, [co[(i, m)] for m, i in _ORDER]


def _res_jac(stage, D, a1, a2):
    """Residuals (4, n) and their derivatives in (D, a1, a2) (4, 3, n) from stage coefficients."""
    av = _amon_values(a1, a2)
    dav = {"1": (0, 0), "a1": (1, 0), "a2": (0, 1), "a1a1": (2 * a1, 0), "a1a2": (a2, a1), "a2a2": (0, 2 * a2)}
    R, J = [], []
    for coefs in stage:
        r = dD = da1 = da2 = 0
        for mon, cl in coefs.items():
            P = cl[-1]
            dP = 0
            for x in cl[-2::-1]:
                dP = dP * D + P
                P = P * D + x
            r = r + av[mon] * P
            dD = dD + av[mon] * dP
            da1 = da1 + dav[mon][0] * P
            da2 = da2 + dav[mon][1] * P
        R.append(r)
        J.append([dD, da1, da2])
    return np.array(R), np.array(J)


def _newton(m, u, D, a1, a2, truncation, tol, maxiter, h=1e-30):
    n = u.size
    active = np.arange(n)
    conv = np.zeros(n, bool)
    for _ in range(maxiter):
        if active.size == 0:
            break
        ma = m.take(active)
        ua, Da, a1a, a2a = u[active], D[active], a1[active], a2[active]
        # complex step in u: one evaluation gives R (real part) and dR/du (imaginary part / h)
        _, _, st = _stage(ma, ua + 1j * h, truncation)
        Rc, Jc = _res_jac(st, Da, a1a, a2a)
        R, J, Ju = Rc.real, Jc.real, Rc.imag / h
        Jac = np.concatenate([Ju[:, None, :], J], axis=1)       # (4 eq, 4 var, n)
        Jac = np.moveaxis(Jac, -1, 0)                           # (n, 4, 4)
        ok = np.isfinite(Jac).all(axis=(1, 2)) & (np.abs(np.linalg.det(Jac)) > 0)
        step = np.full((active.size, 4), np.nan)
        if ok.any():
            step[ok] = np.linalg.solve(Jac[ok], -R.T[ok][..., None])[..., 0]
        u[active] = ua + step[:, 0]
        D[active] = Da + step[:, 1]
        a1[active] = a1a + step[:, 2]
        a2[active] = a2a + step[:, 3]
        # exact Jacobian -> quadratic convergence: after a step of size h the error is O(h^2), so a
        # step below tol^0.6 (4e-9 for tol = 1e-14) leaves an error far below tol
        small = np.max(np.abs(step), axis=1) <= tol**0.6 * (1 + np.abs(u[active]) + np.abs(D[active]))
        bad = ~np.isfinite(step).all(axis=1)
        conv[active[small]] = True
        active = active[~small & ~bad]
    return conv


# ------------------------------------------------------------------------------ fast linear path
# The linear truncation's residuals and exact Jacobian in (u = ln(T1/T2), Delta*, a2_1, a2_2), in
# real arithmetic: the same generated tables (_batch_tables), with the u-independent part (the
# powers of p = mu_ji (1 + alpha_ij), q1^l, x_j s_ij and the constant prefactor) folded once per
# mixture into polynomials in c = t_i/(t_i + t_j); the like pairs have c = 1/2 and are folded
# completely. Per Newton iteration only c, rS = sqrt(t_i + t_j) and t_i change, with
# d ln t_1/du = x2 gamma2, d ln t_2/du = -x1 gamma1 and dc_12/du = c_12 c_21.
_KEYS_LINEAR = ("E_0", "Q_0", "E_i", "Q_i", "E_j", "Q_j")
_EQ = {("zeta", 1): 0, ("zeta", 2): 1, ("mu4", 1): 2, ("mu4", 2): 3}


@functools.lru_cache(maxsize=None)
def _linear_layout(dim):
    """The linear keys' stacked table (_batch_tables) arranged for species i: one row per slot
    (key, l), weight i -> a2_i ("own"), j -> a2_j ("other"); rows sorted by their degree in c.
    Returns a dict: CkT (M rows, K+1) with CkT[m rows + r, k] the coefficient of p^k c^m in row r;
    Clike (rows, K+1) the like pair's coefficients of p^k at c = 1/2 (weights i and j both own);
    l, n (q^l and rS^n in the row), const (the prefactors -2 and -d of Eqs. S8, S9 without cd),
    slot: row -> l * 6 + group, its D* power and (moment, weight 0/own/other) (one to one),
    cnt[m] = rows of degree >= m. No BLAS and no reductions on the float path (element-wise
    operations in a fixed order), so that its bits do not depend on the BLAS kernels."""
    C, kk, mm, lv, nv, slots = _batch_tables(_KEYS_LINEAR, dim)
    K, M = int(kk.max()) + 1, int(mm.max()) + 1
    deg = np.array([mm[C[a] != 0].max() for a in range(len(slots))])
    order = np.argsort(-deg, kind="stable")
    Ck = np.zeros((len(slots), M, K))
    for a in range(len(slots)):
        for col in np.flatnonzero(C[a]):
            Ck[a, mm[col], kk[col]] += C[a, col]
    Ck, deg, lv, nv = Ck[order], deg[order], lv[order], nv[order]
    slots = [slots[o] for o in order]
    Clike = np.zeros(Ck[:, 0].shape)                     # the like pair's c = 1/2 (exact powers)
    for m_ in range(M):
        Clike += Ck[:, m_] * 0.5**m_
    for a, (key, l) in enumerate(slots):        # like pair: weight j is the same species as i
        if key.endswith("_j"):
            Clike[slots.index((key[:-1] + "i", l))] += Clike[a]
            Clike[a] = 0
    mom = np.array([0 if key[0] == "E" else 1 for key, _ in slots])
    w = np.array([{"0": 0, "i": 1, "j": 2}[key[2:]] for key, _ in slots])
    slot = lv * 6 + mom * 3 + w                          # row -> (l, moment-weight group), one to one
    assert len(set(slot.tolist())) == len(slots)
    cnt = np.array([int((deg >= m_).sum()) for m_ in range(M)])
    n0 = np.where(mom == 0, 3, 5)
    assert np.array_equal(nv + lv, n0), "homogeneity: rS^n D*^l with n + l = 3 (energy), 5 (4th moment)"
    rows = len(slots)
    return dict(CkT=np.ascontiguousarray(Ck.transpose(1, 0, 2)).reshape(M * rows, K), M=M, rows=rows,
                Clike=Clike, l=lv, n=nv, slot=slot, cnt=cnt, L=int(lv.max()) + 1,
                const=(-2.0, -float(dim)))


def _scatter(rows, slot, L):
    """(L, 6, n) array with row r of ``rows`` at position slot[r] (one to one) and zeros elsewhere."""
    out = np.zeros((L * 6, rows.shape[-1]))
    out[slot] = rows
    return out.reshape(L, 6, -1)


class _LinearSystem:
    """The four linear-truncation conditions (S8)-(S9) of a batch of mixtures (a FrozenMixture),
    prepared once: the u-independent part of every pair integral (powers of p = mu_ji (1 + alpha_ij)
    and q1 = 2 mu_ji, x_j s_ij, the constant prefactor) is folded into polynomials in c per mixture,
    the like pairs (c = 1/2) completely. ``res_jac(u, D, a1, a2)`` gives the residuals (a list of 4 arrays, in
    the order zeta_1*, zeta_2*, mu4_1*, mu4_2*) and the exact Jacobian in (u, D, a1, a2) (4 lists of
    4 arrays: J[equation][variable])."""

    def __init__(self, m, _parts=None):
        if _parts is not None:
            self.__dict__.update(_parts)
            return
        lay = self.lay = _linear_layout(int(m.dim))
        self.m = m
        pairs = species_pairs(m)
        n = m.x1.size
        M, rows, L = lay["M"], lay["rows"], lay["L"]
        K = lay["CkT"].shape[1]
        self.A, self.Kl, self.f, self.q1 = {}, {}, {}, {}

        def poly_p(C, ppow):
            """sum_k C[:, k] p^k over the nonzero C[:, k] only, element-wise, k ascending"""
            out = np.zeros((C.shape[0], n))
            for k in range(K):
                nz = np.flatnonzero(C[:, k])
                if nz.size:
                    out[nz] += C[nz, k:k + 1] * ppow[k]
            return out

        for i in (1, 2):
            for (a, b) in ((i, 3 - i), (i, i)):
                xj, s, mu_ji, alpha, _, _ = pairs[(a, b)]
                ppow = _powers(np.broadcast_to(mu_ji * (1 + np.asarray(alpha, float)), (n,)), K - 1)
                self.f[(a, b)] = np.broadcast_to(xj * s * m.cd, (n,))
                if a == b:           # c = 1/2, q1 = 1: grouped (L, 6, n) coefficients of y^l
                    self.Kl[i] = _scatter(poly_p(lay["Clike"], ppow), lay["slot"], L)
                else:                # (M, rows, n) coefficients of c^m; q1 = 2 mu_ji goes into y
                    self.A[i] = poly_p(lay["CkT"], ppow).reshape(M, rows, n)
                    self.q1[i] = np.broadcast_to(2 * np.asarray(mu_ji, float), (n,))

    def take(self, idx):
        """The system of the mixtures ``idx`` only (the still-active Newton points)."""
        parts = dict(self.__dict__)
        parts["m"] = self.m.take(idx)
        parts["A"] = {i: a[:, :, idx] for i, a in self.A.items()}
        parts["Kl"] = {i: k[..., idx] for i, k in self.Kl.items()}
        parts["f"] = {p: v[idx] for p, v in self.f.items()}
        parts["q1"] = {i: v[idx] for i, v in self.q1.items()}
        return _LinearSystem(None, _parts=parts)

    def res_jac(self, u, D, a1, a2):
        m, lay = self.m, self.lay
        cnt, L = lay["cnt"], lay["L"]
        t = np.exp(u)
        den = m.x1 * t + m.x2
        g1, g2 = t / den, 1 / den
        ti = {1: g1 / m.M1, 2: g2 / m.M2}                     # t_i = gamma_i/M_i
        dlt = {1: m.x2 * g2, 2: -m.x1 * g1}                  # d ln t_i/du
        S = ti[1] + ti[2]
        c12 = ti[1] / S
        cc = {1: c12, 2: 1 - c12}                            # c of the cross pair (i, j)
        dc12 = c12 * cc[2]
        dc = {1: dc12, 2: -dc12}
        dlnS = c12 * dlt[1] + cc[2] * dlt[2]
        rS = np.sqrt(S)
        n = u.size

        def dpoly(Vl, y, deriv=True):
            """sum_l Vl[l] y^l (Vl: (L, 6, n)) and its y-derivative, by Horner: every row is
            r^n D*^l = r^n0 y^l with y = D*/r, n0 = n + l (3: energy, 5: fourth moment)"""
            P = Vl[-1]
            dP = np.zeros_like(P) if deriv else None
            for l in range(L - 2, -1, -1):
                if deriv:
                    dP = dP * y + P
                P = P * y + Vl[l]
            return P, dP

        a = {1: a1, 2: a2}
        out_R, out_J = [None] * 4, [None] * 4
        for i in (1, 2):
            A, c = self.A[i], cc[i]
            P = A[-1].copy()
            dP = np.zeros_like(P)
            for md in range(A.shape[0] - 2, -1, -1):        # Horner in c, only the rows of degree > md
                r = cnt[md + 1]
                dP[:r] *= c
                dP[:r] += P[:r]
                P[:r] *= c
                P += A[md]
            yc = self.q1[i] * D / rS                         # q/rS, q = q1 Delta*
            raw, rawD = dpoly(_scatter(P, lay["slot"], L), yc)
            rawU, _ = dpoly(_scatter(dP, lay["slot"], L), yc, deriv=False)
            rl = np.sqrt(2 * ti[i])                          # rS of the like pair
            yl = D / rl
            rawl, rawlD = dpoly(self.Kl[i], yl)
            tinv = 1 / ti[i]
            own, oth = a[i], a[3 - i]
            rS2, rl2 = S, 2 * ti[i]
            c0, c1 = lay["const"]
            sc3 = (c0 * tinv * rS2 * rS) * self.f[(i, 3 - i)]   # const x_j s_ij cd t_i^-1 r^3
            sl3 = (c0 * tinv * rl2 * rl) * self.f[(i, i)]
            f5 = c1 / c0 * tinv                                  # t_i^-2 r^5, const -d
            for k, (n0, sc, sl) in enumerate(((3, sc3, sl3), (5, sc3 * rS2 * f5, sl3 * rl2 * f5))):
                b = 3 * k
                Rg = sc * raw[b:b + 3] + sl * rawl[b:b + 3]
                RD = (sc * self.q1[i] / rS) * rawD[b:b + 3] + (sl / rl) * rawlD[b:b + 3]
                # d/du: c (cross pair), rS and rl (n/2 d ln S with n = n0 - l), t_i^-e (e = k + 1)
                Ru = sc * (dc[i] * rawU[b:b + 3] + dlnS * (0.5 * n0 * raw[b:b + 3] - 0.5 * yc * rawD[b:b + 3])) \
                    + sl * dlt[i] * (0.5 * n0 * rawl[b:b + 3] - 0.5 * yl * rawlD[b:b + 3]) \
                    - (k + 1) * dlt[i] * Rg
                eq = 2 * k + (i - 1)                         # zeta_1, zeta_2, mu4_1, mu4_2
                out_R[eq] = Rg[0] + own * Rg[1] + oth * Rg[2]
                ja = {i: Rg[1], 3 - i: Rg[2]}
                out_J[eq] = (Ru[0] + own * Ru[1] + oth * Ru[2], RD[0] + own * RD[1] + oth * RD[2], ja[1], ja[2])
        return out_R, out_J

def _solve4(J, R):
    """Newton steps -J^-1 R of a batch of 4x4 systems, J[equation][variable] and R[equation] arrays
    (n,), variables (u, D, a1, a2), equations (zeta_1, zeta_2, mu4_1, mu4_2). Block
    elimination in closed form: the fourth-moment rows' a2 block (2x2, the relaxation of the
    cumulants) is eliminated, leaving a 2x2 Schur complement in (u, D*); explicit 2x2 inverses.
    Returns the four step arrays (du, dD, da1, da2); NaN or inf where a block is singular."""
    def inv2(a, b, c, d):                    # [[a, b], [c, d]]^-1
        det = a * d - b * c
        return d / det, -b / det, -c / det, a / det

    with np.errstate(all="ignore"):
        q11, q12, q21, q22 = inv2(J[2][2], J[2][3], J[3][2], J[3][3])     # Qa^-1
        Wu1 = q11 * J[2][0] + q12 * J[3][0]                                # Qa^-1 Qy, Qa^-1 Rq
        Wu2 = q21 * J[2][0] + q22 * J[3][0]
        WD1 = q11 * J[2][1] + q12 * J[3][1]
        WD2 = q21 * J[2][1] + q22 * J[3][1]
        r1 = q11 * R[2] + q12 * R[3]
        r2 = q21 * R[2] + q22 * R[3]
        # Schur complement Zy - Za Qa^-1 Qy and right-hand side -Rz + Za Qa^-1 Rq
        s11 = J[0][0] - J[0][2] * Wu1 - J[0][3] * Wu2
        s12 = J[0][1] - J[0][2] * WD1 - J[0][3] * WD2
        s21 = J[1][0] - J[1][2] * Wu1 - J[1][3] * Wu2
        s22 = J[1][1] - J[1][2] * WD1 - J[1][3] * WD2
        b1 = -R[0] + J[0][2] * r1 + J[0][3] * r2
        b2 = -R[1] + J[1][2] * r1 + J[1][3] * r2
        i11, i12, i21, i22 = inv2(s11, s12, s21, s22)
        du = i11 * b1 + i12 * b2
        dD = i21 * b1 + i22 * b2
        da1 = -(r1 + Wu1 * du + WD1 * dD)
        da2 = -(r2 + Wu2 * du + WD2 * dD)
    return du, dD, da1, da2


def _newton_linear(system, u, D, a1, a2, tol, maxiter):
    """Newton's method on the linear-truncation conditions with the exact real Jacobian of
    ``_LinearSystem``; updates u, D, a1, a2 in place, returns the converged mask. A point stops
    when its step s_k (max over the four unknowns) is below tol^0.6 (as ``_newton``: the error left
    is O(s_k^2)), or when the error after it, estimated from the quadratic convergence as
    s_k^3/s_(k-1)^2 (e_(k+1) = K e_k^2 with K = s_k/s_(k-1)^2), is below tol/100; both relative
    to 1 + |u| + |Delta*|."""
    n = u.size
    active = np.arange(n)
    conv = np.zeros(n, bool)
    prev = np.full(n, np.nan)                # no estimate before the second step
    sysa = system
    xs = (u, D, a1, a2)
    for _ in range(maxiter):
        if active.size == 0:
            break
        full = active.size == n
        xa = [x.copy() if full else x[active] for x in xs]
        R, Jac = sysa.res_jac(*xa)
        step = _solve4(Jac, R)
        for x, x0, dx in zip(xs, xa, step):
            if full:
                x += dx
            else:
                x[active] = x0 + dx
        sk = np.maximum.reduce([np.abs(dx) for dx in step])
        scale = 1 + np.abs(u[active]) + np.abs(D[active])
        with np.errstate(all="ignore"):
            predicted = sk**3 / prev[active] ** 2
        small = (sk <= tol**0.6 * scale) | ((predicted <= 0.01 * tol * scale) & (sk <= 1e-3 * scale))
        bad = ~np.isfinite(sk)
        conv[active[small]] = True
        prev[active] = sk
        keep = ~small & ~bad
        if not keep.all():
            sysa = sysa.take(np.flatnonzero(keep))
        active = active[keep]
    return conv

def _flatten(mix):
    from .maxwellian import FrozenMixture
    m = Mixture(*(np.atleast_1d(getattr(mix, f)).ravel() for f in
                  ("mass_ratio", "diameter_ratio", "x1", "alpha11", "alpha22", "alpha12")), dim=mix.dim)
    return FrozenMixture(m)


def solve_hss_sonine(mix, errors="raise", truncation="linear", tol=1e-14, maxiter=40):
    """Sonine-corrected HSS (docs/sonine_hss.md Sec. 4), float path, vectorised.

    Solves zeta_1* = zeta_2* = mu4_1* = mu4_2* = 0 (Eqs. S8-S9) for (ln(T1/T2), Delta*, a2_1, a2_2)
    by Newton's method started at the Maxwellian HSS (bracketed to 1e-2 in ln(T1/T2)) with
    a2 = 0, so that the first step is the linearised one. Linear truncation: exact real Jacobian
    (the pair integrals' u-independent parts folded once per mixture, the ln(T1/T2) derivative by
    the chain rule) and a closed-form block solve of the 4x4 systems; truncation="quadratic" is
    then started at the linear solution (complex-step derivative in ln(T1/T2)). The root found is
    the physical one: continuously connected to the Maxwellian HSS, a2 -> 0 in the elastic limit.
    errors: "raise" -> HSSNotFound naming the failed mixtures; "mask" -> NaN there.
    """
    check_truncation(truncation)
    if mix.is_mp:
        raise ValueError("solve_hss(precision='float') got an mpmath mixture; use precision='mp'")
    shape = mix.shape
    m = _flatten(mix)
    n = m.x1.size
    mx = solve_hss_maxwellian(mix, errors=errors, tol=_START_TOL)   # a start: Newton refines it
    g1 = np.atleast_1d(mx.gamma1).ravel().astype(float)
    g2 = np.atleast_1d(mx.gamma2).ravel().astype(float)
    D = np.atleast_1d(mx.delta_star).ravel().astype(float).copy()
    good = np.isfinite(g1) & np.isfinite(D)
    u = np.where(good, np.log(np.where(good, g1 / g2, 1.0)), 0.0)
    # the start rounded to 8 decimals: the Maxwellian solver's libm calls (exp, expm1, log) may
    # differ in the last bits between machines, and Newton's last step would carry that over
    u, D = np.round(u, 8), np.round(D, 8)
    a1 = np.zeros(n)
    a2 = np.zeros(n)
    elastic = (m.alpha11 == 1) & (m.alpha22 == 1) & (m.alpha12 == 1)
    todo = np.flatnonzero(good & ~elastic)
    conv = np.ones(n, bool)
    if todo.size:
        for lo in range(0, todo.size, _CHUNK):      # chunks: the stacked tables stay in cache
            idx = todo[lo:lo + _CHUNK]
            mt = m.take(idx)
            ut, Dt = u[idx].copy(), D[idx].copy()
            a1t, a2t = np.zeros(idx.size), np.zeros(idx.size)
            ok = _newton_linear(_LinearSystem(mt), ut, Dt, a1t, a2t, tol, maxiter)
            if truncation == "quadratic":
                ok &= _newton(mt, ut, Dt, a1t, a2t, "quadratic", tol, maxiter)
            ok &= np.isfinite(ut) & np.isfinite(Dt) & (Dt >= 0)
            u[idx], D[idx], a1[idx], a2[idx] = ut, Dt, a1t, a2t
            conv[idx] = ok
    conv &= good
    failed = np.flatnonzero(~conv)
    if failed.size:
        msg = (f"no Sonine homogeneous steady state found (Newton did not converge, or Delta* < 0) for "
               f"{failed.size} of {n} mixtures, first indices {failed[:10].tolist()}"
               + (f" ({mix.as_dict()})" if not shape else ""))
        if errors == "raise":
            raise HSSNotFound(msg, failed=np.unravel_index(failed, shape) if shape else failed)
        u[failed] = D[failed] = a1[failed] = a2[failed] = np.nan
    G1, G2 = gammas_from_ratio(m, np.exp(u))
    rs = (lambda a: a.reshape(shape)) if shape else (lambda a: a.reshape(()).item() * 1.0)
    return SteadyState(delta_star=rs(D), gamma1=rs(G1), gamma2=rs(G2), a2_1=rs(a1), a2_2=rs(a2), hss="sonine")


def solve_hss_sonine_mp(mix, dps=40, truncation="linear", start=None):
    """Sonine-corrected HSS at ``dps`` digits: mpmath.findroot (multidimensional Newton) on the four
    conditions (S8)-(S9) in (gamma1, Delta*, a2_1, a2_2), gamma2 = (1 - x1 gamma1)/x2, started from a
    6-digit rounding of the float solution. Scalar mixtures only."""
    check_truncation(truncation)
    if not mix.is_mp and int(np.prod(mix.shape)) != 1:
        raise ValueError("solve_hss(precision='mp') takes a single mixture")
    fl = mix if not mix.is_mp else Mixture(*(float(getattr(mix, f)) for f in
                                             ("mass_ratio", "diameter_ratio", "x1", "alpha11", "alpha22",
                                              "alpha12")), dim=mix.dim)
    if start is None:
        s = solve_hss_sonine(fl, truncation=truncation)
        start = tuple(float(f"{float(v):.6g}") for v in (s.gamma1, s.delta_star, s.a2_1, s.a2_2))
    with mpmath.workdps(dps + 10):
        mmp = mix if mix.is_mp else mix.to_mp()
        x1, x2 = mmp.x1, mmp.x2
        if all(getattr(mmp, a) == 1 for a in ("alpha11", "alpha22", "alpha12")):
            z = mpmath.mpf(0)
            return SteadyState(delta_star=z, gamma1=mpmath.mpf(1), gamma2=mpmath.mpf(1), a2_1=z, a2_2=z,
                               hss="sonine")

        def eqs(g1, D, a1, a2):
            return sonine_residuals(mmp, g1, (1 - x1 * g1) / x2, D, a1, a2, truncation)

        try:
            root = mpmath.findroot(eqs, tuple(mpmath.mpf(v) for v in start),
                                   tol=mpmath.mpf(10) ** (-(dps + 5)))
        except (ValueError, ZeroDivisionError) as exc:
            raise HSSNotFound(f"mpmath.findroot did not converge for the Sonine HSS of {mix.as_dict()}: "
                              f"{exc}") from None
        g1, D, a1, a2 = (mpmath.re(root[k]) for k in range(4))
        g2 = (1 - x1 * g1) / x2
        if not (g1 > 0 and g2 > 0 and D >= 0):
            raise HSSNotFound(f"mpmath Sonine HSS root is unphysical (gamma1={mpmath.nstr(g1, 5)}, "
                              f"Delta*={mpmath.nstr(D, 5)}) for {mix.as_dict()}")
        res = max(abs(r) for r in eqs(g1, D, a1, a2))
        if res > mpmath.mpf(10) ** (-dps):
            raise HSSNotFound(f"mpmath Sonine HSS residual {mpmath.nstr(res, 3)} above 1e-{dps} for "
                              f"{mix.as_dict()}")
    return SteadyState(delta_star=D, gamma1=g1, gamma2=g2, a2_1=a1, a2_2=a2, hss="sonine")
