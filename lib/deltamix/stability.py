"""Linear stability of the HSS: matrices M0, M1, M2 (Eqs. 2.5-2.8), longitudinal modes (2.10.0,
2.11), the transverse shear mode (2.3.2, 2.4) and the small-k expansion (2.14.1, Appendix B).

Everything is in the reduced units of Sec. III: tau = nu_H t, ell = r n_H sigma12^(d-1) (k is
dimensionless), variables (rho, theta, Pi, w_par) = (dx1/x1, dT/T, dp/p, dU_par/v_th) in the
paper's order, Fourier kernel exp(-i k.l) (Eq. 2.3.1).

Two variants of the matrices:
  "derived"  -- from linearising Eqs. 1.23-1.26 with the scalings 1.27-1.29
                (docs/stability_matrices.md; symbolic derivation in
                docs/derivations/derive_stability_matrices.py);
  "printed"  -- Eqs. 2.6-2.8 exactly as printed.
They differ only in the six heat-flux entries listed in ``PRINTED_DIFFERS_FROM_DERIVED``: the
printed 2.8 has -(2/d) {x1 D''*, lambda*, L*} in rows theta and Pi where the derivation gives
-(1/d) {x1 D''*, lambda*, L*}.

Sign convention: with the kernel exp(-i k.l) a gradient becomes +i k, which fixes the sign of
i k M1. The opposite kernel flips M1 -> -M1; the spectrum is unchanged (conjugation by
diag(1, 1, 1, -1), i.e. w_par -> -w_par, maps M1 to -M1 and leaves M0, M2 alone).

Float path only: mpmath inputs are converted to float (the eigenvalue problem is 4 x 4 and
well conditioned away from exceptional points; the small-k closed forms of Appendix B are
checked symbolically in tests/test_stability_matrices_derivation.py).
"""
from __future__ import annotations

import itertools
from typing import NamedTuple

import numpy as np

__all__ = [
    "VARIABLES", "PRINTED_DIFFERS_FROM_DERIVED", "longitudinal_matrices", "appendix_b_matrices",
    "longitudinal_modes", "transverse_mode", "transverse_coefficient",
    "viscosity_from_transverse_coefficient", "SmallK",
    "small_k_from_matrices", "appendix_b_formulas", "small_k_coefficients", "modes_for_mixture",
    "MixtureModes", "growth_scan", "GrowthScan",
]

VARIABLES = ("rho", "theta", "Pi", "w_par")

#: (matrix, row, column), 0-based, where the printed 2.6-2.8 differ from the derived matrices.
PRINTED_DIFFERS_FROM_DERIVED = frozenset({
    ("M2", 1, 0), ("M2", 1, 1), ("M2", 1, 2),   # theta row: -(2/d) vs -(1/d) {x1 D''*, lambda*, L*}
    ("M2", 2, 0), ("M2", 2, 1), ("M2", 2, 2),   # Pi row:    -(2/d) vs -(1/d) {x1 D''*, lambda*, L*}
})

#: Elements where Appendix B's element lists (b5, b6, b7.0, b9, b12) differ from the printed 2.8.
APPENDIX_B_DIFFERS_FROM_PRINTED = frozenset({("M2", 3, 3)})  # b12: M44 is twice the 2.8 value

_PERMS4 = np.array(list(itertools.permutations(range(4))))  # (24, 4)


# ---------------------------------------------------------------------------------------------
# validation helpers
# ---------------------------------------------------------------------------------------------
def _finite(name, x):
    a = np.asarray(x, dtype=float)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite (got {x!r})")
    return a


def _check_mu_x1(mu, x1):
    mu = _finite("mu", mu)
    x1 = _finite("x1", x1)
    if np.any(mu <= 0):
        raise ValueError(f"mu = m1/m2 must be > 0 (got {mu!r})")
    if np.any((x1 <= 0) | (x1 >= 1)):
        raise ValueError(f"x1 must lie in the open interval (0, 1) (got {x1!r})")
    return mu, x1


def _check_mu_x1_d(mu, x1, d):
    mu, x1 = _check_mu_x1(mu, x1)
    d = _finite("d", d)
    if np.any(d < 1):
        raise ValueError(f"d (dimension) must be >= 1 (got {d!r})")
    return mu, x1, d


# ---------------------------------------------------------------------------------------------
# matrices
# ---------------------------------------------------------------------------------------------
def longitudinal_matrices(mu, x1, d, A, B, D, D_p, D_T, D_pp, L, lam, eta, zeta_U, variant="derived"):
    """Matrices M0, M1, M2 of Eq. (2.5) for the longitudinal variables (rho, theta, Pi, w_par).

    Eqs. (2.6)-(2.8). Inputs are reduced: mu = m1/m2, mole fraction x1, dimension d, A (2.9),
    B (2.10), D*, D_p*, D_T* (a1-a3), D''*, L*, lambda* (a6), eta* (a5), zeta_U (a7); all
    broadcast together. Returns three float arrays of shape (..., 4, 4).

    variant="derived": from the linearised Eqs. 1.23-1.26 (docs/stability_matrices.md);
    variant="printed": Eqs. 2.6-2.8 exactly as printed -- differs only in the heat-flux entries
    of rows theta and Pi of M2 (``PRINTED_DIFFERS_FROM_DERIVED``): printed -(2/d){x1 D''*,
    lambda*, L*}, derived -(1/d){x1 D''*, lambda*, L*}.
    """
    if variant not in ("derived", "printed"):
        raise ValueError(f"variant must be 'derived' or 'printed' (got {variant!r})")
    mu, x1, d = _check_mu_x1_d(mu, x1, d)
    vals = [_finite(n, v) for n, v in zip(
        ("A", "B", "D", "D_p", "D_T", "D_pp", "L", "lam", "eta", "zeta_U"),
        (A, B, D, D_p, D_T, D_pp, L, lam, eta, zeta_U))]
    mu, x1, d, A, B, D, D_p, D_T, D_pp, L, lam, eta, zeta_U = np.broadcast_arrays(mu, x1, d, *vals)
    shape = mu.shape
    x2 = 1.0 - x1
    mu12 = mu / (1.0 + mu)
    f = (mu * x1 + x2) / mu12                 # (mu x1 + x2)/mu12
    g = (1.0 - mu) / (4.0 * mu12)             # (1 - mu)/(4 mu12)
    h = (1.0 if variant == "derived" else 2.0) / d   # heat-flux prefactor: 1/d derived, 2/d printed

    M0 = np.zeros(shape + (4, 4))
    M0[..., 1, 0] = -A
    M0[..., 1, 1] = B
    M0[..., 2, 0] = -A
    M0[..., 2, 1] = B

    M1 = np.zeros(shape + (4, 4))
    M1[..., 1, 3] = -(2.0 / d + zeta_U)
    M1[..., 2, 3] = -((d + 2.0) / d + zeta_U)
    M1[..., 3, 2] = -0.25 * (1.0 + mu) / (x1 * mu + x2)

    M2 = np.zeros(shape + (4, 4))
    M2[..., 0, 0] = -0.25 * f * D
    M2[..., 0, 1] = -0.25 * f * D_T / x1
    M2[..., 0, 2] = -0.25 * f * D_p / x1
    M2[..., 1, 0] = x1 * (g * D - h * D_pp)
    M2[..., 1, 1] = g * D_T - h * lam
    M2[..., 1, 2] = g * D_p - h * L
    M2[..., 2, 0] = -h * x1 * D_pp
    M2[..., 2, 1] = -h * lam
    M2[..., 2, 2] = -h * L
    M2[..., 3, 3] = -(d - 1.0) / (2.0 * d) * (1.0 + mu) / (mu * x1 + x2) * eta
    return M0, M1, M2


def appendix_b_matrices(mu, x1, d, A, B, D, D_p, D_T, D_pp, L, lam, eta, zeta_U):
    """The matrices implied by Appendix B's element lists (b5, b6, b7.0, b9, b12) as printed.

    They equal the printed 2.6-2.8 except M44 (b12): -(1+mu)/(mu x1 + x2) (d-1)/d eta*, twice
    the 2.8 value (``APPENDIX_B_DIFFERS_FROM_PRINTED``). Elements Appendix B does not list are
    taken from 2.6-2.8 (they do not enter b2-b11).
    """
    M0, M1, M2 = longitudinal_matrices(mu, x1, d, A, B, D, D_p, D_T, D_pp, L, lam, eta, zeta_U,
                                       variant="printed")
    mu_, x1_, d_, eta_ = np.broadcast_arrays(*(np.asarray(v, float) for v in (mu, x1, d, eta)))
    M2 = M2.copy()
    M2[..., 3, 3] = -(1.0 + mu_) / (mu_ * x1_ + 1.0 - x1_) * (d_ - 1.0) / d_ * eta_
    return M0, M1, M2


def transverse_coefficient(mu, x1, eta):
    """c_perp in d w_perp/d tau = -c_perp k^2 w_perp: (1+mu)/(4(x2 + mu x1)) eta*, Eq. (2.3.2)."""
    mu, x1 = _check_mu_x1(mu, x1)
    eta = _finite("eta", eta)
    return (1.0 + mu) / (4.0 * (1.0 - x1 + mu * x1)) * eta


def viscosity_from_transverse_coefficient(mu, x1, c_perp):
    """eta* from the coefficient c_perp of s_perp = -c_perp k^2, Eq. (2.3.2) solved for eta*:
    eta* = 4(x2 + mu x1)/(1+mu) c_perp (the inverse of ``transverse_coefficient``)."""
    mu, x1 = _check_mu_x1(mu, x1)
    c_perp = _finite("c_perp", c_perp)
    return 4.0 * (1.0 - x1 + mu * x1) / (1.0 + mu) * c_perp


def transverse_mode(k, mu, x1, eta):
    """Decay rate of the d-1 transverse shear modes, Eqs. (2.3.2), (2.4):
    s_perp(k) = -(1+mu)/(4(x2 + mu x1)) eta* k^2.

    ``k`` (any shape) broadcasts against the parameters.
    """
    k = _finite("k", k)
    return -transverse_coefficient(mu, x1, eta) * k ** 2


# ---------------------------------------------------------------------------------------------
# small-k expansion
# ---------------------------------------------------------------------------------------------
class SmallK(NamedTuple):
    """Coefficients of s_n(k) = s_n^(0) + k s_n^(1) + k^2 s_n^(2) (Eq. 2.14.1), n = 1..4 on the
    last axis in Appendix B's order: s1 -> B (heat/cooling mode), s2 -> diffusive mode,
    s3 -> +i c k sound, s4 -> -i c k sound."""

    s0: np.ndarray
    s1: np.ndarray
    s2: np.ndarray

    def evaluate(self, k):
        """s_n(k) to O(k^2) for an array of k: shape (..., nk, 4)."""
        k = np.asarray(k, dtype=float)[:, None]
        return self.s0[..., None, :] + k * self.s1[..., None, :] + k ** 2 * self.s2[..., None, :]


def small_k_from_matrices(M0, M1, M2):
    """Systematic (Rayleigh-Schroedinger / Kato) perturbation theory of M0 + i k M1 + k^2 M2
    to O(k^2), vectorised over leading axes -- Eq. (2.14.1) from the matrices alone.

    Uses only that M0 is diagonalisable with spectrum {B (simple), 0 (threefold)}, so that
    M0^2 = B M0 and P_B = M0/B is the spectral projector (B = tr M0 != 0), and that the
    first-order operator on the zero eigenspace has distinct eigenvalues:
      s1 = B + k i tr(P_B M1) + k^2 [tr(P_B M2) - tr(P_B M1 P_0 M1)/B],
      zero modes: K1 = L M1 R, K2 = L M2 R + L M1 P_B M1 R / B on range(P_0) (R basis, L dual),
      s^(1) = i lambda_j(K1), s^(2) = (Y K2 X)_jj with K1 = X diag(lambda) Y.
    Returns SmallK ordered as Appendix B (see SmallK).
    """
    M0, M1, M2 = np.broadcast_arrays(*(np.asarray(m, dtype=float) for m in (M0, M1, M2)))
    B = np.asarray(np.trace(M0, axis1=-2, axis2=-1))
    if np.any(B == 0):
        raise ValueError("B = tr M0 must be nonzero for the small-k expansion")
    scale = np.max(np.abs(M0), axis=(-2, -1))
    if np.any(np.abs(M0 @ M0 - B[..., None, None] * M0).max(axis=(-2, -1)) > 1e-10 * scale ** 2):
        raise ValueError("M0 must satisfy M0^2 = B M0 (spectrum {B, 0, 0, 0}, diagonalisable)")
    I = np.eye(4)
    PB = M0 / B[..., None, None]
    P0 = I - PB
    Bc = B[..., None, None]
    tr = lambda X: np.asarray(np.trace(X, axis1=-2, axis2=-1))
    s1_first = 1j * tr(PB @ M1)
    s1_second = tr(PB @ M2) - tr(PB @ M1 @ P0 @ M1) / B
    # basis of range(P0): leading 3 left singular vectors (P0 has rank 3)
    U, _, _ = np.linalg.svd(P0)
    R = U[..., :, :3]                                   # (..., 4, 3), orthonormal columns
    Lm = np.swapaxes(R, -1, -2) @ P0                    # dual: Lm R = 1, Lm v_B = 0
    K1 = Lm @ M1 @ R
    K2 = Lm @ M2 @ R + Lm @ M1 @ PB @ M1 @ R / Bc
    lam, X = np.linalg.eig(K1)
    Y = np.linalg.inv(X)
    s2_zero = np.einsum("...jk,...kl,...lj->...j", Y, K2.astype(complex), X)
    s1_zero = 1j * lam
    # order: diffusive (smallest |s^(1)|), then Im s^(1) > 0 (s3), Im s^(1) < 0 (s4)
    idx_diff = np.argmin(np.abs(s1_zero), axis=-1)
    key = np.where(np.arange(3) == idx_diff[..., None], np.inf, np.imag(s1_zero))
    order = np.argsort(-key, axis=-1, kind="stable")     # diffusive first (inf), then Im desc.
    s1_zero = np.take_along_axis(s1_zero, order, axis=-1)
    s2_zero = np.take_along_axis(s2_zero, order, axis=-1)
    zeros = np.zeros(B.shape + (3,), dtype=complex)
    s0 = np.concatenate([B[..., None].astype(complex), zeros], axis=-1)
    s1 = np.concatenate([s1_first[..., None], s1_zero], axis=-1)
    s2 = np.concatenate([s1_second[..., None].astype(complex), s2_zero], axis=-1)
    return SmallK(s0, s1, s2)


def appendix_b_formulas(M0, M1, M2):
    """Appendix B closed forms, Eqs. (b2), (b7), (b8), (b10), (b11), evaluated with the matrix
    elements read from (M0, M1, M2) (A = -M0_21, B = M0_22; 1-based element names as the paper).

    s1: B, 0, [B(M22+M23) - M24 M43 - A(M12+M13)]/B                         (b2)
    s2: 0, 0, (B M11 + A M12)/B                                               (b8)
    s3,4: 0, +-sqrt(M43 (M24 - M34)), Gamma/(B[(M24-M34) M43 - 3 s^(1)2])    (b7, b10, b11)
    """
    M0, M1, M2 = np.broadcast_arrays(*(np.asarray(m, dtype=float) for m in (M0, M1, M2)))
    A = -M0[..., 1, 0]
    B = M0[..., 1, 1]
    if np.any(B == 0):
        raise ValueError("B must be nonzero for the small-k expansion (Appendix B)")
    e = lambda M, i, j: M[..., i - 1, j - 1]
    M11, M12, M13 = e(M2, 1, 1), e(M2, 1, 2), e(M2, 1, 3)
    M22, M23, M33, M44 = e(M2, 2, 2), e(M2, 2, 3), e(M2, 3, 3), e(M2, 4, 4)
    M24, M34, M43 = e(M1, 2, 4), e(M1, 3, 4), e(M1, 4, 3)
    s1_2 = (B * (M22 + M23) - M24 * M43 - A * (M12 + M13)) / B                          # (b2)
    s2_2 = (B * M11 + A * M12) / B                                                        # (b8)
    s34_1sq = M43 * (M24 - M34)                                                           # (b7)
    s34_1 = np.sqrt(s34_1sq.astype(complex))
    Gam = (A * (M43 * M12 * (M24 - M34) - s34_1sq * (M12 + M13))
           - s34_1sq * (s34_1sq + M43 * M34)
           + B * (M43 * M11 * (M24 - M34) - s34_1sq * (M11 - M23 + M33 + M44)))           # (b11)
    s34_2 = Gam / (B * ((M24 - M34) * M43 - 3.0 * s34_1sq))                               # (b10)
    z = np.zeros_like(B)
    s0 = np.stack([B, z, z, z], axis=-1).astype(complex)
    s1 = np.stack([z.astype(complex), z.astype(complex), s34_1, -s34_1], axis=-1)
    s2 = np.stack([s1_2, s2_2, s34_2, s34_2], axis=-1).astype(complex)
    return SmallK(s0, s1, s2)


def small_k_coefficients(mu, x1, d, A, B, D, D_p, D_T, D_pp, L, lam, eta, zeta_U, source="derived"):
    """s_n^(0), s_n^(1), s_n^(2), n = 1..4, of Eq. (2.14.1) (Appendix B ordering; see SmallK).

    source:
      "derived"     -- perturbation theory (small_k_from_matrices) on the derived matrices;
      "printed"     -- perturbation theory on the printed 2.6-2.8;
      "appendix_b"  -- Appendix B's closed forms (b2, b7, b8, b10, b11) with Appendix B's own
                       element lists (b5, b6, b7.0, b9, b12) exactly as printed.
    The closed forms b2, b8, b10-b11 are right as formulas (they equal the perturbation theory
    for any matrices with the structure of 2.6-2.8); "appendix_b" differs from "printed" only
    through b12's M44 (twice 2.8), which doubles the viscous part of the sound damping s3,4^(2).
    """
    args = (mu, x1, d, A, B, D, D_p, D_T, D_pp, L, lam, eta, zeta_U)
    if source == "derived":
        return small_k_from_matrices(*longitudinal_matrices(*args, variant="derived"))
    if source == "printed":
        return small_k_from_matrices(*longitudinal_matrices(*args, variant="printed"))
    if source == "appendix_b":
        return appendix_b_formulas(*appendix_b_matrices(*args))
    raise ValueError(f"source must be 'derived', 'printed' or 'appendix_b' (got {source!r})")


# ---------------------------------------------------------------------------------------------
# eigenvalues and branch sorting
# ---------------------------------------------------------------------------------------------
def _match(pred, cur, with_ambiguity=False):
    """Permute cur (..., 4) to minimise sum_i |pred_i - cur_perm(i)|^2 (all 24 permutations).

    with_ambiguity: also return the runner-up assignment (best among permutations giving
    different values) and the two costs c1 <= c2."""
    cand = cur[..., _PERMS4]                                   # (..., 24, 4)
    cost = np.sum(np.abs(cand - pred[..., None, :]) ** 2, axis=-1)
    best = np.argmin(cost, axis=-1)
    out = np.take_along_axis(cand, best[..., None, None], axis=-2)[..., 0, :]
    if not with_ambiguity:
        return out
    scale = 1.0 + np.max(np.abs(cur), axis=-1)
    differs = np.max(np.abs(cand - out[..., None, :]), axis=-1) > 1e-12 * scale[..., None]
    c1 = np.min(cost, axis=-1)
    cost2 = np.where(differs, cost, np.inf)
    second = np.argmin(cost2, axis=-1)
    c2 = np.take_along_axis(cost2, second[..., None], axis=-1)[..., 0]
    alt = np.take_along_axis(cand, second[..., None, None], axis=-2)[..., 0, :]
    return out, alt, c1, c2


_PAIRS = tuple(itertools.combinations(range(4), 2))


def _exceptional_point_convention(cur, scale):
    """Deterministic labels through exceptional points (EPs), where two branches meet and the
    continuation is not unique. Since conj M(k) = S M(k) S with S = diag(1, 1, 1, -1), the
    spectrum is real or in conjugate pairs. For branches a < b (stateless, applied on every
    accepted step):
      R1: while a, b are a conjugate pair, a has Im > 0;
      R2: while a, b are both real and within 1e-5 (x scale) of each other -- just born from
          an EP, or about to merge -- a has the larger real part.
    Eigenvalues near an EP carry O(sqrt(eps)) ~ 1e-8 noise, hence the tolerances."""
    cur = cur.copy()
    eta = 1e-7 * scale
    delta = 1e-5 * scale
    for a, b in _PAIRS:
        ca, cb = cur[..., a], cur[..., b]
        pair = (np.abs(ca - np.conj(cb)) <= delta) & (np.abs(ca.imag) > eta)
        both_real = (np.abs(ca.imag) <= eta) & (np.abs(cb.imag) <= eta) & (np.abs(ca - cb) <= delta)
        swap = (pair & (ca.imag < 0)) | (both_real & (ca.real < cb.real))
        cur[..., a], cur[..., b] = np.where(swap, cb, ca), np.where(swap, ca, cb)
    return cur


def _eigvals(k, M0, M1, M2):
    k = np.asarray(k, dtype=float)
    Mk = (M0[..., None, :, :] + 1j * k[:, None, None] * M1[..., None, :, :]
          + (k ** 2)[:, None, None] * M2[..., None, :, :])
    return np.linalg.eigvals(Mk)


_CUBE_ROOTS_OF_UNITY = np.exp(2j * np.pi * np.arange(3) / 3.0)


def _quartic_roots(a, b, c, d):
    """The four roots of z^4 + a z^3 + b z^2 + c z + d (complex arrays, vectorised): Ferrari's
    method (depressed quartic, resolvent cubic by Cardano, two quadratics), then one Newton step
    per root, taken only where it is short against the distance to the other roots (so that two
    roots of a cluster cannot be pulled onto one). Returns shape (..., 4). A screen only: its
    accuracy is checked by the caller (_max_real_eigenvalue)."""
    a2 = a * a
    P = b - 3.0 * a2 / 8.0
    Q = c - a * b / 2.0 + a2 * a / 8.0
    R = d - a * c / 4.0 + a2 * b / 16.0 - 3.0 * a2 * a2 / 256.0
    # resolvent m^3 + P m^2 + (P^2/4 - R) m - Q^2/8 = 0; m = t - P/3, t^3 + p t + q = 0
    P2 = P * P
    p = -P2 / 12.0 - R
    q = -P2 * P / 108.0 + P * R / 3.0 - Q * Q / 8.0
    disc = np.sqrt(q * q / 4.0 + p * p * p / 27.0)
    u3 = np.where(np.abs(-q / 2.0 + disc) >= np.abs(-q / 2.0 - disc), -q / 2.0 + disc, -q / 2.0 - disc)
    u = u3 ** (1.0 / 3.0)
    best = np.zeros_like(u)
    for j in range(3):
        uj = u * _CUBE_ROOTS_OF_UNITY[j]
        with np.errstate(divide="ignore", invalid="ignore"):
            mj = np.where(uj != 0, uj - p / (3.0 * uj), 0.0) - P / 3.0
        best = np.where(np.abs(mj) > np.abs(best), mj, best)
    m = best
    s = np.sqrt(2.0 * m)
    with np.errstate(divide="ignore", invalid="ignore"):
        h = np.where(s != 0, Q / (2.0 * s), 0.0)
    # y^2 - s y + (P/2 + m + h) = 0 and y^2 + s y + (P/2 + m - h) = 0; where s = 0 (Q = 0) the
    # quartic is biquadratic: y^2 = (-P +- sqrt(P^2 - 4R))/2
    r1 = np.sqrt(s ** 2 - 4.0 * (P / 2.0 + m + h))
    r2 = np.sqrt(s ** 2 - 4.0 * (P / 2.0 + m - h))
    y = np.stack([(s + r1) / 2.0, (s - r1) / 2.0, (-s + r2) / 2.0, (-s - r2) / 2.0], axis=-1)
    w = np.sqrt(P ** 2 - 4.0 * R)
    yb = np.sqrt(np.stack([(-P + w) / 2.0, (-P + w) / 2.0, (-P - w) / 2.0, (-P - w) / 2.0], axis=-1))
    yb = yb * np.array([1.0, -1.0, 1.0, -1.0])
    y = np.where((s == 0)[..., None], yb, y)
    z = y - a[..., None] / 4.0
    coef = [np.ones_like(a)[..., None], a[..., None], b[..., None], c[..., None], d[..., None]]
    val = coef[0]
    der = np.zeros_like(z)
    for cc in coef[1:]:
        der = der * z + val
        val = val * z + cc
    with np.errstate(divide="ignore", invalid="ignore"):
        step = np.where(der != 0, val / der, 0.0)
    gap = np.abs(z[..., :, None] - z[..., None, :]) + np.diag(np.full(4, np.inf))
    ok = np.isfinite(step) & (np.abs(step) < 0.1 * np.min(gap, axis=-1))
    return np.where(ok, z - step, z)


def _max_real_eigenvalue(k, M0, M1, M2, tol):
    """max_n Re s_n(k) of M(k) = M0 + i k M1 + k^2 M2 (shape (..., nk)), the same floats as
    ``_eigvals(k, M0, M1, M2).real.max(axis=-1)`` wherever growth_scan reads them: at the k of
    the largest value over the grid and wherever the value is near ``tol``.

    A 4 x 4 LAPACK eigenvalue call costs ~20 us, and the stability scan needs 10^6 of them.
    Here every M(k) is screened with the roots of its characteristic polynomial (vectorised,
    _quartic_roots), good to ~1e-8 |M| even at exceptional points (square-root splitting), and
    LAPACK (the same call on the same matrix, so the same bits) is run only where the screen
    cannot decide: within 2 m of the mixture's largest screened value or within m of tol, with
    the margin m = 1e-5 (1 + 4 (max|M0_ij| + k max|M1_ij| + k^2 max|M2_ij|)); and wherever the screen fails its own checks (the
    roots' elementary symmetric functions against the coefficients, agreement with LAPACK at the
    points computed by both). Outside those points the value returned is the screen's, which
    is below the maximum by more than m and on the same side of tol as LAPACK's. If a check
    fails anywhere, or a matrix is not finite, every point is computed with LAPACK."""
    k = np.asarray(k, dtype=float)
    M0, M1, M2 = np.broadcast_arrays(M0, M1, M2)
    bshape = M0.shape[:-2]
    f0, f1, f2 = (m.reshape((-1, 4, 4)) for m in (M0, M1, M2))

    def matrices(i, kk):          # M(k) exactly as _eigvals builds it (same operations, same bits)
        return (f0[i] + 1j * kk[:, None, None] * f1[i] + (kk ** 2)[:, None, None] * f2[i])

    def lapack_all():
        return np.linalg.eigvals(f0[..., None, :, :] + 1j * k[:, None, None] * f1[..., None, :, :]
                                 + (k ** 2)[:, None, None] * f2[..., None, :, :]).real.max(axis=-1)

    if not (np.all(np.isfinite(f0)) and np.all(np.isfinite(f1)) and np.all(np.isfinite(f2))):
        return lapack_all().reshape(bshape + k.shape)
    # characteristic polynomial z^4 - e1 z^3 + e2 z^2 - e3 z + e4 (Newton's identities) from the
    # traces t_j(k) = tr M(k)^j, polynomials in k of degree 2j: their coefficients come from
    # products of the (n, 4, 4) coefficient matrices of M(k) = C0 + k C1 + k^2 C2, and are then
    # evaluated on the k grid (Horner), so no (n, nk, 4, 4) array is formed
    C1 = [f0.astype(complex), 1j * f1, f2.astype(complex)]
    C2 = [sum(C1[i] @ C1[m - i] for i in range(max(0, m - 2), min(m, 2) + 1)) for m in range(5)]
    trp = lambda X, Y: np.einsum("nij,nji->n", X, Y)
    c_t1 = [np.trace(C, axis1=-2, axis2=-1) for C in C1]
    c_t2 = [np.trace(C, axis1=-2, axis2=-1) for C in C2]
    c_t3 = [sum(trp(C2[i], C1[m - i]) for i in range(max(0, m - 2), min(m, 4) + 1)) for m in range(7)]
    c_t4 = [sum(trp(C2[i], C2[m - i]) for i in range(max(0, m - 4), min(m, 4) + 1)) for m in range(9)]

    def horner(c):
        out = np.broadcast_to(c[-1][:, None], (f0.shape[0], k.size)).astype(complex)
        for cc in c[-2::-1]:
            out = out * k + cc[:, None]
        return out

    t1, t2, t3, t4 = (horner(c) for c in (c_t1, c_t2, c_t3, c_t4))
    e1 = t1
    e2 = (e1 * t1 - t2) / 2.0
    e3 = (e2 * t1 - e1 * t2 + t3) / 3.0
    e4 = (e3 * t1 - e2 * t2 + e1 * t3 - t4) / 4.0
    z = _quartic_roots(-e1, e2, -e3, e4)
    amax = lambda f: np.max(np.abs(f), axis=(-2, -1))[:, None]
    scale = 1.0 + 4.0 * (amax(f0) + k * amax(f1) + k ** 2 * amax(f2))          # >= 1 + |M(k)|_2
    # the roots reproduce the coefficients (a failed Ferrari branch does not)
    z0, z1, z2, z3 = np.moveaxis(z, -1, 0)
    sym = [z0 + z1 + z2 + z3,
           z0 * z1 + z0 * z2 + z0 * z3 + z1 * z2 + z1 * z3 + z2 * z3,
           z0 * z1 * z2 + z0 * z1 * z3 + z0 * z2 * z3 + z1 * z2 * z3,
           z0 * z1 * z2 * z3]
    bad = ~np.all(np.isfinite(z), axis=-1)
    for j, (sj, ej) in enumerate(zip(sym, (e1, e2, e3, e4))):
        bad |= ~(np.abs(sj - ej) <= 1e-9 * scale ** (j + 1))
    screen = z.real.max(axis=-1)
    margin = 1e-5 * scale
    top = np.max(np.where(bad, -np.inf, screen), axis=-1)
    need = bad | (screen >= top[:, None] - 2.0 * margin) | (np.abs(screen - tol) <= margin)
    i_mix, i_k = np.nonzero(need)
    exact = np.linalg.eigvals(matrices(i_mix, k[i_k])).real.max(axis=-1)
    if np.any(~(np.abs(exact - screen[need]) <= 0.1 * margin[need]) & ~bad[need]):
        return lapack_all().reshape(bshape + k.shape)
    screen[need] = exact
    return screen.reshape(bshape + k.shape)


def longitudinal_modes(k, M0, M1, M2, sort=True, refine=2):
    """Eigenvalues s_n(k) of M = M0 + i k M1 + k^2 M2, Eqs. (2.10.0)-(2.11).

    ``k``: 1-D array of nonnegative wave numbers (any order, repeats allowed); M0, M1, M2: (..., 4, 4),
    broadcasting. Returns a complex array of shape (..., nk, 4).

    sort=True orders the eigenvalues into continuous branches labelled as Appendix B:
    [..., 0] -> s1 (tends to B), [..., 1] -> s2 (diffusive, tends to 0 as k^2),
    [..., 2] -> s3 (sound, +i c k), [..., 3] -> s4 (sound, -i c k). Procedure: at wave numbers
    below k_ref (a small fraction of the scales |B|/c and sqrt(|B|/|M2|)) each eigenvalue is
    assigned to the nearest term of the small-k expansion (small_k_from_matrices), which is
    exact as k -> 0; above k_ref the branches are followed by minimum-distance assignment
    (all 24 permutations, sum of squared distances) to a linear prediction from the two
    previous points, on a grid refined ``refine`` times between user points (plus a geometric
    run-in from k_ref to the first user point); a step whose assignment is ambiguous (the
    runner-up assignment not clearly worse, as near an exceptional point) is bisected for the
    batch elements concerned until it is not. Where two branches meet at an exceptional point
    the continuation is not unique; the convention is: the lower-indexed branch of a complex-
    conjugate pair has Im > 0, and when a pair turns real it takes the larger real part
    (see _exceptional_point_convention).
    Returned values are the eigenvalues at the user's k only.
    """
    k = _finite("k", k)
    if k.ndim != 1 or k.size == 0:
        raise ValueError("k must be a nonempty 1-D array of wave numbers")
    if np.any(k < 0):
        raise ValueError("k must be nonnegative (the spectrum is even in k: s_n(-k) = s_n(k) "
                         "with s3 <-> s4)")
    M0, M1, M2 = np.broadcast_arrays(*(np.asarray(m, dtype=float) for m in (M0, M1, M2)))
    if M0.shape[-2:] != (4, 4):
        raise ValueError("M0, M1, M2 must have shape (..., 4, 4)")
    if not sort:
        return _eigvals(k, M0, M1, M2)
    refine = int(refine)
    if refine < 1:
        raise ValueError("refine must be an integer >= 1")

    sk = small_k_from_matrices(M0, M1, M2)
    B = np.abs(sk.s0[..., 0].real)
    c = np.max(np.abs(sk.s1), axis=-1)
    n2 = np.max(np.abs(M2), axis=(-2, -1))
    with np.errstate(divide="ignore"):
        kscale = np.minimum.reduce([np.ones_like(B), B / np.where(c > 0, c, np.inf) * np.ones_like(B),
                                    np.sqrt(B / np.where(n2 > 0, n2, np.inf)) * np.ones_like(B)])
    k_ref = float(1e-3 * np.min(kscale))            # one k_ref for the whole batch

    # working grid: run-in from k_ref, then user points with `refine` substeps
    ku = np.unique(k)
    above = ku[ku > k_ref]
    if above.size:
        run_in = np.geomspace(k_ref, above[0], 24)[:-1]
        sub = [above[:1]]
        for a, b in zip(above[:-1], above[1:]):
            sub.append(np.linspace(a, b, refine + 1)[1:])
        kw = np.concatenate([run_in] + sub)
    else:
        kw = np.empty(0)
    below = ku[ku <= k_ref]

    out = {}
    if below.size:
        ev = _eigvals(below, M0, M1, M2)
        pred = sk.evaluate(below)
        sorted_below = _match(pred, ev)
        for j, kk in enumerate(below):
            out[kk] = sorted_below[..., j, :]
    if kw.size:
        bshape = M0.shape[:-2]
        f0, f1, f2 = (m.reshape((-1, 4, 4)) for m in (M0, M1, M2))
        start = _match(sk.evaluate(kw[:1])[..., 0, :], _eigvals(kw[:1], M0, M1, M2)[..., 0, :])
        prev2_k, prev2, prev_k, prev = None, None, kw[0], start.reshape((-1, 4))
        pos = {kw[0]: prev}
        for kt in kw[1:]:
            cur = _advance(f0, f1, f2, prev2_k, prev2, prev_k, prev, kt, 0)
            prev2_k, prev2, prev_k, prev = prev_k, prev, kt, cur
            pos[kt] = cur
        for kk in above:
            out[kk] = pos[kk].reshape(bshape + (4,))
    return np.stack([out[kk] for kk in k], axis=-2)


_MAX_BISECT = 30       # bisection depth for an ambiguous step
_MAX_BISECT_TIE = 8    # ... for an exact tie (it never resolves; bisect only to isolate the EP)


def _settle_tie(out, alt):
    """Between two assignments that tie exactly (they differ by swapping branches a < b, values
    related by conjugation symmetry), pick the EP convention: a conjugate pair -> a has Im > 0;
    two real values -> a has the larger real part."""
    scale = 1.0 + np.max(np.abs(out), axis=-1)
    diff = np.abs(out - alt) > 1e-12 * scale[:, None]
    res = out.copy()
    for i in range(out.shape[0]):
        pos = np.nonzero(diff[i])[0]
        if pos.size != 2:
            continue
        a, b = pos
        for X in (out[i], alt[i]):
            xa, xb = X[a], X[b]
            real = abs(xa.imag) <= 1e-7 * scale[i] and abs(xb.imag) <= 1e-7 * scale[i]
            if (real and xa.real >= xb.real) or (not real and xa.imag > 0):
                res[i] = X
                break
    return res


def _advance(M0, M1, M2, k2, s2, k1, s1, kt, depth):
    """Branch values at kt, continuing (k2, s2), (k1, s1) (flattened batch (n, 4)). Steps whose
    assignment is ambiguous are bisected (for the affected batch elements only) until they are
    not (at most 2^-30 of the step; 2^-8 for an exact tie), and ties are settled by the
    exceptional-point convention, which is
    applied on every accepted step."""
    ev = np.linalg.eigvals(M0 + 1j * kt * M1 + kt ** 2 * M2)
    if k2 is None:
        pred = s1
    else:
        pred = s1 + (kt - k1) / (k1 - k2) * (s1 - s2)
    cur, alt, c1, c2 = _match(pred, ev, with_ambiguity=True)
    tie = (c2 - c1) <= 1e-8 * c1          # exact tie: conjugation symmetry of a pair at an EP
    amb = (c2 - c1) < 3.0 * c1            # the step is too coarse to tell branches apart
    refine_more = amb & (depth < np.where(tie, _MAX_BISECT_TIE, _MAX_BISECT))
    if np.any(refine_more):
        idx = np.nonzero(refine_more)[0]
        km = 0.5 * (k1 + kt)
        sub = lambda x: None if x is None else x[idx]
        mid = _advance(M0[idx], M1[idx], M2[idx], k2, sub(s2), k1, s1[idx], km, depth + 1)
        cur[idx] = _advance(M0[idx], M1[idx], M2[idx], k1, s1[idx], km, mid, kt, depth + 1)
    done = ~refine_more
    settle = done & tie
    if np.any(settle):
        cur[settle] = _settle_tie(cur[settle], alt[settle])
    if np.any(done):
        scale = 1.0 + np.max(np.abs(cur[done]), axis=-1)
        cur[done] = _exceptional_point_convention(cur[done], scale)
    return cur


# ---------------------------------------------------------------------------------------------
# convenience: from a mixture
# ---------------------------------------------------------------------------------------------
class MixtureModes(NamedTuple):
    """Longitudinal eigenvalues (..., nk, 4) (Appendix B order), transverse rate (..., nk),
    and the reduced coefficients used."""

    longitudinal: np.ndarray
    transverse: np.ndarray
    coefficients: object


def modes_for_mixture(mix, k, variant="derived", coeffs=None, heat_flux=None, **coefficient_options):
    """Longitudinal eigenvalues (2.10.0) and transverse decay rate (2.3.2) for a Mixture.

    Uses ``coeffs`` (a ``transport.Coefficients`` already computed for ``mix``) or computes
    them with ``deltamix.transport.coefficients(mix, heat_flux=..., **coefficient_options)``, and
    feeds them to ``longitudinal_matrices(..., variant)`` and ``longitudinal_modes``.
    heat_flux: "paper" (Eq. a6, the default when coefficients are computed here) or "sonine"
    (docs/heat_flux.md); with ``coeffs`` it must match ``coeffs.heat_flux`` if given. The Sonine
    order goes through ``coefficient_options`` (``sonine_order=N`` or "converged").
    """
    from .transport import coefficients
    if coeffs is not None:
        if heat_flux is not None and heat_flux != coeffs.heat_flux:
            raise ValueError(f"heat_flux={heat_flux!r} but the coefficients given were computed with "
                             f"heat_flux={coeffs.heat_flux!r}")
        co = coeffs
    else:
        co = coefficients(mix, heat_flux=heat_flux or "paper", **coefficient_options)
    mats = _matrices_of(mix, co, variant)
    k = _finite("k", k)
    lon = longitudinal_modes(k, *mats)
    mu = np.asarray(mix.mu, dtype=float)
    x1 = np.asarray(mix.x1, dtype=float)
    tr = transverse_mode(k, mu[..., None], x1[..., None], np.asarray(co.eta, dtype=float)[..., None])
    return MixtureModes(lon, tr, co)


def _matrices_of(mix, co, variant):
    fl = lambda v: np.asarray(v, dtype=float)
    return longitudinal_matrices(fl(mix.mu), fl(mix.x1), float(mix.dim), fl(co.A), fl(co.B), fl(co.D), fl(co.D_p),
                                 fl(co.D_T), fl(co.D_pp), fl(co.L), fl(co.lam), fl(co.eta), fl(co.zeta_U),
                                 variant=variant)


class GrowthScan(NamedTuple):
    """Result of ``growth_scan`` (arrays over the mixtures): the largest Re s_n(k) over the k grid
    and the four longitudinal modes, the grid k where it is reached, the smallest grid k with
    Re s > tol (NaN if none), and the coefficients used."""

    max_growth: np.ndarray
    k_max_growth: np.ndarray
    k_onset: np.ndarray
    coefficients: object


def growth_scan(mix, k, variant="derived", heat_flux="paper", coeffs=None, tol=1e-12, sonine_order=None):
    """Scan the longitudinal modes (2.10.0) of an array of mixtures on the wave numbers ``k`` (all
    > 0) for a growing mode, Re s_n(k) > tol (unsorted eigenvalues: only the largest real part
    matters). heat_flux: "paper" (a6) or "sonine" (docs/heat_flux.md). Used for the stability
    scan of docs/findings.md entry 10. sonine_order: None (the paper's coefficients) or the order N /
    "converged" of the Sonine Galerkin (``transport.coefficients``)."""
    from .transport import coefficients
    k = _finite("k", k)
    if k.ndim != 1 or np.any(k <= 0):
        raise ValueError(f"k must be a 1-d array of wave numbers > 0 (got shape {k.shape}, min {k.min()!r})")
    co = coeffs if coeffs is not None else coefficients(mix, heat_flux=heat_flux, errors="mask",
                                                        sonine_order=sonine_order)
    re = _max_real_eigenvalue(k, *_matrices_of(mix, co, variant), tol=tol)    # (..., nk)
    with np.errstate(invalid="ignore"):
        grow = re > tol
    first = np.where(grow.any(axis=-1), k[np.argmax(grow, axis=-1)], np.nan)
    return GrowthScan(re.max(axis=-1), k[np.argmax(re, axis=-1)], first, co)
