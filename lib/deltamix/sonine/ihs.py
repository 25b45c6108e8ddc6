"""Inelastic hard spheres (Delta = 0): the order-N Sonine Galerkin around the homogeneous cooling
state (HCS) of one species, Maxwellian reference (a2 = 0); derivation: docs/sonine_galerkin.md Sec. 6b.

At Delta = 0 there is no steady state: the reference state cools, d_t T = -zeta0 T, and the
first-order Chapman-Enskog equations of the one-species problem (Brey, Dufty, Kim & Santos, PRE 58,
4638 (1998)) carry the time derivative of the normal solution,

    (-zeta0 T d_T - zeta0/2 + L) A = A_src        (grad ln T; heat flux)
    (-zeta0 T d_T + L) B = zeta0 A                (grad ln n; B_src = 0 for a Maxwellian f^(0))
    (-zeta0 T d_T + L) C = C_src                  (grad u; stress)
    (-zeta0 T d_T + L_D) D = D_src                (grad x1 of a mechanically equivalent tracer)

(the zeta0/2 and zeta0 A come from d_t grad ln T = -grad zeta0 = -zeta0 (grad ln n + grad ln T/2)).
With the trial functions of ``mono`` (f_M v L_k^(d/2)(v^2), k = 1..N; f_M (v v - v^2/d) L_k^(d/2+1)(v^2),
k = 0..N) the collision matrix Lam is the Delta-model's at Delta* = 0 (``collision_matrix_mono``) and
-zeta0 T d_T projects, through x L_k^(a)'(x) = k L_k^(a) - (k+a) L_(k-1)^(a), onto a lower
bidiagonal matrix (G_k = n_k/2 the per-component norms, n_k = binom(k+a, k)):

    heat flux, a = d/2:    Z^A[k,k] = -zeta (k+1) G_k,     Z^A[k,k-1] = zeta (k+a) G_(k-1)
                           Z^B[k,k] = -zeta (k+1/2) G_k,   Z^B[k,k-1] = zeta (k+a) G_(k-1)
    stress, a = d/2+1:     Z^C[k,k] = -zeta (k+1/2) G_k,   Z^C[k,k-1] = zeta (k+a) G_(k-1)
    self-diffusion:        Z^B on k = 0..N (a = d/2)

    (Lam + Z^A) a = r,  r_k = delta_k1 (d+2)/4;   (Lam + Z^B) b = zeta G a;   (Lam + Z^C) e = -delta_k0

    kappa* = (d+2)/2 a_1,  mu* = (d+2)/2 b_1,  eta* = -e_0/2,

zeta = ``hcs_cooling_rate`` = sqrt2 cd (1 - alpha^2), Eq. (n2) (``cooling.zeta0_mono``) at Delta* = 0.
Units are the library's (nu = n sigma^(d-1) sqrt(2T/m): eta = (p/nu) eta*, kappa = (p/(m nu)) kappa*,
mu = (T^2/(m nu)) mu*); ``elastic_units`` converts to BDKS's eta/eta0, kappa/kappa0, n mu/(T kappa0).
Order 1 (vector) and 0 (tensor) are BDKS's first Sonine forms with a2 = 0,

    eta* = 1/(nu_eta* - zeta*/2),  kappa* = ((d-1)/d)/(nu_kappa* - 2 zeta*),  mu* = 2 zeta* kappa*/(2 nu_kappa* - 3 zeta*)

(in BDKS units, nu_eta* = (1+alpha)(2d+3-3alpha)/(4d), nu_kappa* = (1+alpha)(11d+16-3(d+8)alpha)/(16d),
zeta* = (d+2)(1-alpha^2)/(4d): ``first_sonine_bdks``); at alpha = 1 every order is ``mono``'s
(Chapman-Cowling).
"""
from __future__ import annotations

import math

import mpmath
import numpy as np

from .. import _backend as B
from .galerkin import laguerre_norm
from .elements import pair_elements

__all__ = ["hcs_cooling_rate", "collision_matrix_mono", "cooling_matrix", "hcs_transport_mono", "hcs_self_diffusion", "elastic_units", "first_sonine_bdks"]

_KINDS = ("A", "B", "C", "D")


def hcs_cooling_rate(alpha, dim):
    """zeta0/nu = sqrt2 cd (1 - alpha^2) of the Maxwellian HCS: Eq. (n2) at Delta* = 0 (the same
    formula as ``cooling.zeta0_mono``, which this layer may not import; the test checks they agree)."""
    return B.sqrt(B.num(2, alpha)) * B.cd(dim, like=alpha) * (1 - alpha) * (1 + alpha)


def collision_matrix_mono(kind, alpha, dim, N):
    """Lam[..., k, l] = int psi_k L[f_M phi_l] (k, l = 0..N, per component) of one species at
    Delta* = 0 ("vector" or "tensor"; ``elements.pair_elements`` of the like pair, own + cross, as
    ``sonine.mono``): float arrays [m, N+1, N+1] over the flattened alpha, or [1, ...] of mpf."""
    mp = isinstance(alpha, mpmath.mpf)
    one = mpmath.mpf(1) if mp else 1.0
    a = alpha if mp else np.ravel(np.asarray(alpha, dtype=float))
    own, cross = pair_elements(kind, dim, N, one, one, one / 2, a, 0 * one, one, one, one)
    return -(own + cross)


def cooling_matrix(kind, N, dim, zeta=1):
    """The projected cooling operator Z (module doc) for ``kind`` "A" (heat flux, grad T), "B"
    (heat flux, grad n; both on k = 1..N, a = d/2), "C" (stress, k = 0..N, a = d/2+1) or "D"
    (self-diffusion: "B" on k = 0..N), as a
    list of lists (rows: test k, columns: trial l), times ``zeta`` (float or mpf)."""
    if kind not in _KINDS:
        raise ValueError(f"kind must be 'A', 'B', 'C' or 'D'; got {kind!r}")
    mp = isinstance(zeta, mpmath.mpf)
    a = (mpmath.mpf(dim) / 2 if mp else dim / 2) + (1 if kind == "C" else 0)
    ks = list(range(0, N + 1)) if kind in ("C", "D") else list(range(1, N + 1))
    half = mpmath.mpf(1) / 2 if mp else 0.5
    shift = half if kind != "A" else 1
    G = {k: laguerre_norm(k, a) * half for k in range(N + 1)}
    Z = [[0 * zeta for _ in ks] for _ in ks]
    for r, k in enumerate(ks):
        Z[r][r] = -zeta * (k + shift) * G[k]
        if r > 0:
            Z[r][r - 1] = zeta * (k + a) * G[k - 1]
    return Z


def _check(alpha, dim, N, nmin):
    if not (isinstance(N, (int, np.integer)) and N >= nmin):
        raise ValueError(f"sonine order N must be an integer >= {nmin}; got {N!r}")
    if not (isinstance(dim, (int, np.integer)) and dim >= 2):
        raise ValueError(f"dimension d must be an integer >= 2; got {dim!r}")
    a = np.asarray(float(alpha) if isinstance(alpha, mpmath.mpf) else alpha, dtype=float)
    if not np.all((a > 0) & (a <= 1)):
        raise ValueError(f"alpha must lie in (0, 1]; got {alpha!r}")


def hcs_transport_mono(alpha, dim=3, N=1, N_stress=None):
    """(eta*, kappa*, mu*) of one IHS species (Delta = 0) around the Maxwellian HCS at Sonine order
    N of the heat flux (N >= 1) and N_stress of the stress (default N - 1, the same number of
    polynomials as Chapman-Cowling's [eta]_N, [lambda]_N); module doc, docs/sonine_galerkin.md
    Sec. 6b. Library units (``elastic_units`` for BDKS's). alpha: float array (broadcast) or mpf."""
    if N_stress is None:
        N_stress = N - 1
    _check(alpha, dim, N, 1)
    _check(alpha, dim, N_stress, 0)
    d = dim
    mp = isinstance(alpha, mpmath.mpf)
    zeta = hcs_cooling_rate(alpha, d)
    LamV = collision_matrix_mono("vector", alpha, d, N)
    LamT = collision_matrix_mono("tensor", alpha, d, N_stress)
    if mp:
        G = [laguerre_norm(k, mpmath.mpf(d) / 2) / 2 for k in range(1, N + 1)]

        def system(Lam, kind, n):
            Z = cooling_matrix(kind, n, d, zeta)
            return mpmath.matrix(Lam.tolist()) + mpmath.matrix(Z)
        Lv = LamV[0, 1:, 1:]
        A = system(Lv, "A", N)
        a = mpmath.lu_solve(A, mpmath.matrix([mpmath.mpf(d + 2) / 4] + [0] * (N - 1)))
        b = mpmath.lu_solve(system(Lv, "B", N), mpmath.matrix([zeta * G[k] * a[k] for k in range(N)]))
        e = mpmath.lu_solve(system(LamT[0], "C", N_stress), mpmath.matrix([-1] + [0] * N_stress))
        f = mpmath.mpf(d + 2) / 2
        return -e[0] / 2, f * a[0], f * b[0]
    shape = np.shape(np.asarray(alpha, dtype=float))
    zeta = np.ravel(np.broadcast_to(np.asarray(zeta, dtype=float), shape))

    def Zmat(kind, n):
        return zeta[:, None, None] * np.array(cooling_matrix(kind, n, d, 1.0))[None]
    Lv = LamV[:, 1:, 1:]
    m = Lv.shape[0]
    r = np.zeros((m, N))
    r[:, 0] = (d + 2) / 4
    a = np.linalg.solve(Lv + Zmat("A", N), r[..., None])[..., 0]
    G = np.array([laguerre_norm(k, d / 2) / 2 for k in range(1, N + 1)])
    b = np.linalg.solve(Lv + Zmat("B", N), (zeta[:, None] * G * a)[..., None])[..., 0]
    rt = np.zeros((m, N_stress + 1))
    rt[:, 0] = -1
    e = np.linalg.solve(LamT + Zmat("C", N_stress), rt[..., None])[..., 0]
    f = (d + 2) / 2
    return tuple(v.reshape(shape) for v in (-e[:, 0] / 2, f * a[:, 0], f * b[:, 0]))


def hcs_self_diffusion(alpha, dim=3, N=0):
    """D* of a mechanically equivalent tracer (self-diffusion) in the Maxwellian HCS at Sonine
    order N >= 0 (docs/sonine_galerkin.md Sec. 6b): the tracer's operator L_D is the "own" part of
    the like pair only (its partners are the whole gas, unperturbed), trial f_M v L_k^(d/2)(v^2),
    k = 0..N, (L_D + Z) c = r, Z = ``cooling_matrix("D", ...)`` (= "B" on k = 0..N), r_k = -delta_k0/2,
    D* = -c_0, in the units of the library's D* (the equal-species mixture's D* at alpha = 1).
    First order: D* = 1/(nu_D* - zeta*/2) with BDKS's nu_D* = (d+2)(1+alpha)/(4d) (a2 = 0), i.e.
    D*(alpha)/D*(1) = nu_D*(1)/(nu_D*(alpha) - zeta*(alpha)/2). Float arrays or mpf scalars."""
    _check(alpha, dim, N, 0)
    mp = isinstance(alpha, mpmath.mpf)
    one = mpmath.mpf(1) if mp else 1.0
    a = alpha if mp else np.ravel(np.asarray(alpha, dtype=float))
    own, _ = pair_elements("vector", dim, N, one, one, one / 2, a, 0 * one, one, one, one)
    zeta = hcs_cooling_rate(alpha, dim)
    if mp:
        M = mpmath.matrix((-own[0]).tolist()) + mpmath.matrix(cooling_matrix("D", N, dim, zeta))
        return -mpmath.lu_solve(M, mpmath.matrix([-one / 2] + [0] * N))[0]
    shape = np.shape(np.asarray(alpha, dtype=float))
    z = np.ravel(np.broadcast_to(np.asarray(zeta, dtype=float), shape))
    M = -own + z[:, None, None] * np.array(cooling_matrix("D", N, dim, 1.0))[None]
    r = np.zeros((M.shape[0], N + 1))
    r[:, 0] = -0.5
    return (-np.linalg.solve(M, r[..., None])[..., 0, 0]).reshape(shape)


def elastic_units(dim, like=None):
    """(c_eta, c_kappa): eta/eta0 = c_eta eta*, kappa/kappa0 = c_kappa kappa*, n mu/(T kappa0) =
    c_kappa mu* for the library's eta*, kappa*, mu* (module doc), with BDKS's elastic first-Sonine
    eta0 = (d+2) Gamma(d/2)/(8 pi^((d-1)/2)) sqrt(mT)/sigma^(d-1), kappa0 = d(d+2)/(2(d-1)) eta0/m:
    c_eta = nu0/nu = 1/r, c_kappa = 2(d-1)/(d(d+2) r), r = nu/nu0 = sqrt2 (d+2) Gamma(d/2)/(8 pi^((d-1)/2))."""
    if isinstance(like, mpmath.mpf):
        d = mpmath.mpf(dim)
        r = mpmath.sqrt(2) * (d + 2) * mpmath.gamma(d / 2) / (8 * mpmath.pi ** ((d - 1) / 2))
    else:
        d = dim
        r = math.sqrt(2) * (d + 2) * math.gamma(d / 2) / (8 * math.pi ** ((d - 1) / 2))
    return 1 / r, 2 * (d - 1) / (d * (d + 2) * r)


def first_sonine_bdks(alpha, dim=3):
    """(eta*, kappa*, mu*) of Brey, Dufty, Kim & Santos, PRE 58, 4638 (1998), first Sonine, in
    their units (eta0, kappa0, kappa0 T/n), with the HCS cumulant a2 = 0 (module doc; the general-d
    standard first-Sonine forms as restated by Garzo, Santos & Montanero, Physica A 376, 94 (2007),
    with a2 = 0): the published closed forms the Galerkin is tested against."""
    d = dim
    nu_eta = (1 + alpha) * (2 * d + 3 - 3 * alpha) / (4 * d)
    nu_kappa = (1 + alpha) * (11 * d + 16 - 3 * (d + 8) * alpha) / (16 * d)
    zeta = (d + 2) * (1 - alpha) * (1 + alpha) / (4 * d)
    kappa = (d - 1) / d / (nu_kappa - 2 * zeta)
    return 1 / (nu_eta - zeta / 2), kappa, 2 * zeta * kappa / (2 * nu_kappa - 3 * zeta)
