#!/usr/bin/env python
"""Symbolic derivation of the linear-stability matrices M0, M1, M2 (paper Eqs. 2.5-2.8).

Route (independent of the printed matrices):
  1. write the Navier-Stokes hydrodynamic equations 1.23-1.26 in physical units for fields
     x1, p, T, U = (U_z, U_y) depending on (z, y, t), with the constitutive relations
     1.19-1.22 and the scalings 1.27-1.29 of the transport coefficients written out;
  2. transport coefficients D*, ..., eta*, zeta_U are given an arbitrary linear dependence on
     the local fields (x1, T) -- to show that their gradients never survive at linear order --
     and zeta0*(x1, Delta*) is a linear Taylor polynomial about the HSS, where zeta0* = 0,
     with Delta* = Delta / sqrt(2T/mbar);
  3. perturb every field by eps * delta y(z, t) ~ exp(i k_phys z + s t) (one Fourier component
     of the paper's transform 2.3.1, exp(-i k.l), whose inverse carries exp(+i k.l)), keep
     O(eps), read off s * y_hat;
  4. convert to the reduced variables 2.1-2.3 (tau = nu_H t, k = k_phys * ell_H,
     rho = dx1/x1, theta = dT/T, Pi = dp/p, w = dU/v_th) and split by powers of k.

Run:  PYTHONPATH=lib python docs/derivations/derive_stability_matrices.py
It prints the derived matrices and the element-by-element comparison with the printed
Eqs. 2.6-2.8 and with Appendix B's element lists (b5, b6, b7.0, b9, b12).
"""
from __future__ import annotations

import sympy as sp

# ---------------------------------------------------------------------------------------
# Symbols of the reduced description (what the library takes as input)
# ---------------------------------------------------------------------------------------
mu, x1, d = sp.symbols("mu x1 d", positive=True)
A, B = sp.symbols("A B", real=True)
Ds, Dps, DTs, Dpps, Ls, lams, etas, zU = sp.symbols(
    "Dstar Dpstar DTstar Dppstar Lstar lamstar etastar zeta_U", real=True)
k = sp.symbols("k", real=True)
x2 = 1 - x1
mu12 = mu / (1 + mu)

REDUCED_SYMBOLS = dict(mu=mu, x1=x1, d=d, A=A, B=B, D=Ds, D_p=Dps, D_T=DTs, D_pp=Dpps,
                       L=Ls, lam=lams, eta=etas, zeta_U=zU)

VARIABLES = ("rho", "theta", "Pi", "w_par")  # paper's order (2.5)


def derive():
    """Linearise Eqs. 1.23-1.26 about the HSS; return (M0, M1, M2, c_perp).

    c_perp is the transverse coefficient: d w_perp/d tau = -c_perp k^2 w_perp (2.3.2).
    """
    # physical constants and HSS values (m1 = mu m2)
    m2, n0, T0, sig, Delta = sp.symbols("m2 n_H T_H sigma12 Delta", positive=True)
    m1 = mu * m2
    z, y, t, eps, kp, s = sp.symbols("z y t epsilon k_phys s")
    mbar = (m1 + m2) / 2
    p0 = n0 * T0

    # fields = HSS value + eps * amplitude * exp(i k_phys z + s t): one Fourier component of the
    # inverse of 2.3.1 (kernel exp(+i k.l)); the transverse direction is y.
    hx, hp, hT, hz, hy = sp.symbols("hx hp hT hz hy")
    W = sp.exp(sp.I * kp * z + s * t)
    X = x1 + eps * hx * W
    P = p0 + eps * hp * W
    TT = T0 + eps * hT * W
    U = (eps * hz * W, eps * hy * W)
    coords = (z, y)

    n = P / TT
    rho_mass = P * ((m1 - m2) * X + m2) / TT
    vth = sp.sqrt(2 * TT / mbar)
    nu = n * sig ** (d - 1) * vth
    Dst_loc = Delta / vth                 # Delta* = Delta / v_th  (proportional to T^-1/2)
    Dst_H = Delta / sp.sqrt(2 * T0 / mbar)

    # reduced transport coefficients with an arbitrary dependence on the local fields:
    # their gradients are second order and must drop out
    def coeff(val, name):
        cx, cT = sp.symbols(f"d{name}_dx d{name}_dT")
        return val + cx * (X - x1) + cT * (TT - T0)

    Dst, Dpst, DTst = coeff(Ds, "D"), coeff(Dps, "Dp"), coeff(DTs, "DT")
    Dppst, Lst, lamst, etast = coeff(Dpps, "Dpp"), coeff(Ls, "L"), coeff(lams, "lam"), coeff(etas, "eta")
    zUl = coeff(zU, "zU")
    # zeta0*(x1, Delta*) about the HSS (where it vanishes), to second order:
    # A = x1 dzeta0*/dx1, B = (Delta*/2) dzeta0*/dDelta* (total derivatives, normal solution)
    q2x, q2D = sp.symbols("q_xx q_DD")  # arbitrary second-order Taylor terms (must drop out)
    zeta0st = (A / x1) * (X - x1) + (2 * B / Dst_H) * (Dst_loc - Dst_H) \
        + q2x * (X - x1) ** 2 + q2D * (Dst_loc - Dst_H) ** 2

    # physical coefficients, Eqs. 1.27-1.29
    Dc = rho_mass * TT / (m1 * m2 * nu) * Dst
    Dpc = P / (rho_mass * nu) * Dpst
    DTc = P / (rho_mass * nu) * DTst            # the D' of 1.23/1.26
    etac = P / nu * etast
    Dppc = n / (mbar * nu) * Dppst
    Lc = TT / (mbar * nu) * Lst
    lamc = P / (mbar * nu) * lamst
    zeta0 = nu * zeta0st

    grad = lambda f: [sp.diff(f, c) for c in coords]
    div = lambda vec: sum(sp.diff(vec[i], coords[i]) for i in range(2))
    adv = lambda f: sum(U[i] * sp.diff(f, coords[i]) for i in range(2))
    divU = div(U)

    # fluxes
    flux_j = [m1 * m2 * n / rho_mass * Dc * gx + rho_mass / P * Dpc * gp + rho_mass / TT * DTc * gT
              for gx, gp, gT in zip(grad(X), grad(P), grad(TT))]          # = -j1, Eq. 1.19
    flux_q = [TT ** 2 * Dppc * gx + Lc * gp + lamc * gT
              for gx, gp, gT in zip(grad(X), grad(P), grad(TT))]          # = -q, Eq. 1.21
    # traceless symmetric velocity gradient (1.20) and viscous heating
    S = [[sp.diff(U[k_], coords[l_]) + sp.diff(U[l_], coords[k_])
          - 2 / d * (1 if k_ == l_ else 0) * divU for k_ in range(2)] for l_ in range(2)]
    heating = sum(etac * S[l_][k_] * sp.diff(U[k_], coords[l_]) for l_ in range(2) for k_ in range(2))

    # Eqs. 1.23-1.26 written as  residual = d_t field - RHS = 0
    res_x = sp.diff(X, t) + adv(X) - rho_mass / (n ** 2 * m1 * m2) * div(flux_j)
    res_U = [sp.diff(U[l_], t) + adv(U[l_]) + sp.diff(P, coords[l_]) / rho_mass
             - sum(sp.diff(etac * S[l_][k_], coords[k_]) for k_ in range(2)) / rho_mass
             for l_ in range(2)]
    res_p = sp.diff(P, t) + adv(P) + zeta0 * P + (d + 2) / d * P * divU \
        - 2 / d * div(flux_q) - 2 / d * heating + P * zUl * divU
    res_T = sp.diff(TT, t) + adv(TT) + zeta0 * TT + 2 / d * TT * divU \
        + TT / n * (m2 - m1) / (m1 * m2) * div(flux_j) \
        - 2 / (d * n) * div(flux_q) - 2 / (d * n) * heating + TT * zUl * divU

    def linearise(res):
        assert sp.simplify(res.subs(eps, 0)) == 0, "the HSS is not a solution"
        lin = sp.diff(res, eps).subs(eps, 0) / W
        return sp.powsimp(sp.expand(sp.powsimp(sp.expand(lin), force=True)), force=True)

    # reduced variables 2.1-2.3: tau = nu_H t, k = k_phys ell_H, ell_H = v_th,H / nu_H
    nuH = nu.subs(eps, 0)
    vthH = vth.subs(eps, 0)
    ellH = vthH / nuH
    zs = sp.symbols("rho theta Pi w_par w_perp")
    scale = [x1, T0, p0, vthH, vthH]
    red = dict(zip((hx, hT, hp, hz, hy), [c * v for c, v in zip(scale, zs)]))
    Mfull = sp.zeros(5, 5)
    for a, res in enumerate((res_x, res_T, res_p, res_U[0], res_U[1])):
        lin = linearise(res)
        # lin = s * h_a + (linear in amplitudes): d h_a/dt = s h_a = -(rest)
        rest = sp.expand(lin - s * red_amp(a, hx, hT, hp, hz, hy))
        assert not rest.has(s)
        e = sp.expand(-rest.subs(red) / (nuH * scale[a]))
        e = sp.powsimp(sp.expand(sp.powsimp(e.subs(kp, k / ellH), force=True)), force=True)
        for b in range(5):
            Mfull[a, b] = sp.factor(sp.expand(e.coeff(zs[b])))
        assert sp.simplify(e - sum(Mfull[a, b] * zs[b] for b in range(5))) == 0
    for b in range(4):  # the transverse velocity decouples
        assert Mfull[4, b] == 0 and Mfull[b, 4] == 0
    M = Mfull[:4, :4]
    M0 = M.applyfunc(lambda e: sp.factor(e.subs(k, 0)))
    M1 = M.applyfunc(lambda e: sp.factor(sp.diff(e, k).subs(k, 0) / sp.I))
    M2 = M.applyfunc(lambda e: sp.factor(sp.diff(e, k, 2).subs(k, 0) / 2))
    assert (M - (M0 + sp.I * k * M1 + k ** 2 * M2)).applyfunc(sp.expand) == sp.zeros(4, 4)
    c_perp = sp.factor(-Mfull[4, 4] / k ** 2)
    return M0, M1, M2, c_perp


def red_amp(a, hx, hT, hp, hz, hy):
    return (hx, hT, hp, hz, hy)[a]


def printed():
    """Eqs. 2.6-2.8 exactly as printed."""
    f = (mu * x1 + x2) / mu12
    g = (1 - mu) / (4 * mu12)
    M0 = sp.Matrix([[0, 0, 0, 0], [-A, B, 0, 0], [-A, B, 0, 0], [0, 0, 0, 0]])
    M1 = sp.Matrix([[0, 0, 0, 0], [0, 0, 0, -(2 / d + zU)], [0, 0, 0, -((d + 2) / d + zU)],
                    [0, 0, -sp.Rational(1, 4) * (1 + mu) / (x1 * mu + x2), 0]])
    M2 = sp.Matrix([
        [-f * Ds / 4, -f * DTs / (4 * x1), -f * Dps / (4 * x1), 0],
        [x1 * (g * Ds - 2 / d * Dpps), g * DTs - 2 / d * lams, g * Dps - 2 / d * Ls, 0],
        [-2 / d * x1 * Dpps, -2 / d * lams, -2 / d * Ls, 0],
        [0, 0, 0, -(d - 1) / (2 * d) * (1 + mu) / (mu * x1 + x2) * etas]])
    return M0, M1, M2


def appendix_b_elements():
    """Element lists of Appendix B: b5, b6, b7.0, b9, b12 (as printed), keyed by (matrix, i, j), 1-based."""
    f = (mu * x1 + x2) / mu12
    g = (1 - mu) / (4 * mu12)
    return {
        ("M2", 2, 2): g * DTs - 2 / d * lams,                      # b5
        ("M2", 2, 3): g * Dps - 2 / d * Ls,                        # b5 (and b12)
        ("M2", 1, 2): -f * DTs / (4 * x1),                         # b5
        ("M2", 1, 3): -f * Dps / (4 * x1),                         # b6
        ("M1", 2, 4): -(2 / d + zU),                               # b6
        ("M1", 4, 3): -sp.Rational(1, 4) * (1 + mu) / (x1 * mu + x2),  # b6
        ("M1", 3, 4): -((d + 2) / d + zU),                         # b7.0
        ("M2", 1, 1): -f * Ds / 4,                                 # b9
        ("M2", 3, 3): -2 / d * Ls,                                 # b12
        ("M2", 4, 4): -(1 + mu) / (mu * x1 + x2) * (d - 1) / d * etas,  # b12
    }


def structured_generic():
    """Generic matrices with the sparsity pattern of 2.6-2.8 (rows theta, Pi of M0 equal):
    M0 rows theta and Pi = (-A, B, 0, 0); M1 entries e24, e34, e43; M2 the 3x3 block f_ij
    (i, j = 1..3) and f44. Returns (M0, M1, M2, symbols)."""
    e24, e34, e43 = sp.symbols("e24 e34 e43")
    f = {(i, j): sp.Symbol(f"f{i}{j}") for i in range(1, 4) for j in range(1, 4)}
    f44 = sp.Symbol("f44")
    G0 = sp.Matrix([[0, 0, 0, 0], [-A, B, 0, 0], [-A, B, 0, 0], [0, 0, 0, 0]])
    G1 = sp.zeros(4, 4)
    G1[1, 3], G1[2, 3], G1[3, 2] = e24, e34, e43
    G2 = sp.zeros(4, 4)
    for (i, j), v in f.items():
        G2[i - 1, j - 1] = v
    G2[3, 3] = f44
    return G0, G1, G2


def small_k_charpoly(M0=None, M1=None, M2=None):
    """Small-k coefficients from the characteristic polynomial 2.11, order by order in k (2.14.1).

    Independent of any eigenvector algebra: substitute s = B + a k + b k^2 (B mode) or
    s = a k + b k^2 (zero modes) into det(M0 + i k M1 + k^2 M2 - s) and solve the lowest
    nontrivial orders (k, k^2 for the B mode; k^3, k^4 for the zero modes, as Appendix B says).
    Done once for the generic structured matrices (structured_generic), so the result holds for
    any matrices with the pattern of 2.6-2.8; the given matrices are then substituted.
    Returns {n: (s_n^(0), s_n^(1), s_n^(2))}, n = 1 (B mode), 2 (diffusive), 3 (+i c), 4 (-i c),
    with c^2 = -e43 (e24 - e34) > 0 assumed (true for 2.7: e24 - e34 = 1, e43 < 0).
    """
    G0, G1, G2 = structured_generic()
    a, b = sp.symbols("a b")
    M = G0 + sp.I * k * G1 + k ** 2 * G2
    out = {}
    P = sp.expand((M - (B + a * k + b * k ** 2) * sp.eye(4)).det(method="berkowitz"))
    assert sp.solve(P.coeff(k, 1), a) == [0]
    sol = sp.solve(sp.expand(P.coeff(k, 2).subs(a, 0)), b)
    assert len(sol) == 1
    out[1] = (B, sp.Integer(0), sol[0])
    P = sp.expand((M - (a * k + b * k ** 2) * sp.eye(4)).det(method="berkowitz"))
    assert all(sp.expand(P.coeff(k, j)) == 0 for j in range(3))
    o3 = sp.factor(P.coeff(k, 3))                       # a (a^2 - e43 (e24 - e34)) B-ish: cubic in a
    roots = sp.solve(o3, a)
    assert len(roots) == 3 and 0 in roots, roots
    o4 = sp.expand(P.coeff(k, 4))
    e24, e34, e43 = sp.symbols("e24 e34 e43")
    c = sp.sqrt(-e43 * (e24 - e34))
    for r in roots:
        sol = sp.solve(sp.expand(o4.subs(a, r)), b)
        assert len(sol) == 1
        if r == 0:
            out[2] = (sp.Integer(0), sp.Integer(0), sp.factor(sol[0]))
        else:
            assert sp.expand(r ** 2 + c ** 2) == 0, r
            # physical branch e43 < 0 < e24 - e34: tell +i c from -i c at a probe point
            probe = {e24: sp.Rational(1, 3), e34: sp.Rational(-2, 3), e43: -sp.Rational(1, 4)}
            n = 3 if sp.im(r.subs(probe)) > 0 else 4
            out[n] = (sp.Integer(0), sp.I * c if n == 3 else -sp.I * c, sp.factor(sol[0]))
    if M0 is None:
        return out
    # substitute the given matrices (check they have the structure)
    sub = {A: -M0[1, 0], B: M0[1, 1], e24: M1[1, 3], e34: M1[2, 3], e43: M1[3, 2],
           sp.Symbol("f44"): M2[3, 3]}
    sub.update({sp.Symbol(f"f{i}{j}"): M2[i - 1, j - 1] for i in range(1, 4) for j in range(1, 4)})
    Gs = [Gx.subs(sub, simultaneous=True) for Gx in (G0, G1, G2)]
    assert all(sp.simplify(Gx - Mx) == sp.zeros(4, 4) for Gx, Mx in zip(Gs, (M0, M1, M2)))
    return {n: tuple(sp.simplify(v.subs(sub, simultaneous=True)) for v in vals) for n, vals in out.items()}



def b1_first_order():
    """Order k of det(M - s) with s = s0 + a k, for the generic structured matrices (Eq. b1)."""
    G0, G1, G2 = structured_generic()
    s0, a = sp.symbols("s0 a")
    P = sp.expand((G0 + sp.I * k * G1 + k ** 2 * G2 - (s0 + a * k) * sp.eye(4)).det(method="berkowitz"))
    return sp.factor(P.coeff(k, 1)), s0, a


def appendix_b_closed_forms(M0, M1, M2):
    """Appendix B's formulas b2, b7, b8, b10, b11 in terms of the elements of (M0, M1, M2)."""
    Am, Bm = -M0[1, 0], M0[1, 1]
    e = lambda Mx, i, j: Mx[i - 1, j - 1]
    M11, M12, M13 = e(M2, 1, 1), e(M2, 1, 2), e(M2, 1, 3)
    M22, M23, M33, M44 = e(M2, 2, 2), e(M2, 2, 3), e(M2, 3, 3), e(M2, 4, 4)
    M24, M34, M43 = e(M1, 2, 4), e(M1, 3, 4), e(M1, 4, 3)
    s1_2 = (Bm * (M22 + M23) - M24 * M43 - Am * (M12 + M13)) / Bm
    s2_2 = (Bm * M11 + Am * M12) / Bm
    sq = M43 * (M24 - M34)
    Gam = (Am * (M43 * M12 * (M24 - M34) - sq * (M12 + M13)) - sq * (sq + M43 * M34)
           + Bm * (M43 * M11 * (M24 - M34) - sq * (M11 - M23 + M33 + M44)))
    s34_2 = Gam / (Bm * ((M24 - M34) * M43 - 3 * sq))
    return {1: (Bm, 0, s1_2), 2: (0, 0, s2_2), 3: (0, sp.sqrt(sq), s34_2), 4: (0, -sp.sqrt(sq), s34_2)}


def appendix_b_mats():
    """Printed 2.6-2.8 with every element Appendix B lists replaced by Appendix B's value."""
    M0, M1, M2 = (Mx.copy() for Mx in printed())
    mats = {"M0": M0, "M1": M1, "M2": M2}
    for (name, i, j), val in appendix_b_elements().items():
        mats[name][i - 1, j - 1] = val
    return M0, M1, M2


def random_points(count=5, seed=0):
    """Random physical values of the reduced symbols (rationals): mu > 0, 0 < x1 < 1, d in {2, 3},
    B < 0, D*, eta* > 0, the rest of either sign."""
    import random
    rnd = random.Random(seed)
    q = lambda lo, hi: sp.Rational(rnd.randint(int(lo * 1000), int(hi * 1000)), 1000)
    pts = []
    for _ in range(count):
        pts.append({mu: q(0.2, 5), x1: q(0.05, 0.95), d: rnd.choice([2, 3]), A: q(-2, 2), B: q(-2, -0.1),
                    Ds: q(0.1, 3), Dps: q(-1, 1), DTs: q(-1, 1), Dpps: q(-1, 1), Ls: q(-1, 1),
                    lams: q(-1, 1), etas: q(0.1, 3), zU: q(-0.5, 0.5)})
    return pts


def same(e1, e2, points=None):
    """e1 == e2: symbolically if simplify can tell, else at random physical points (to 1e-25).
    (Square roots of negative expressions are compared on the principal branch at the points.)"""
    if sp.simplify(e1 - e2) == 0:
        return True
    for pt in points or random_points():
        v = complex(sp.N((e1 - e2).subs(pt), 40))
        if abs(v) > 1e-25:
            return False
    return True


def compare(derived_mats, printed_mats):
    """Rows (matrix, i, j, derived, printed, derived - printed) for every element (1-based)."""
    rows = []
    for name, Md, Mp in zip(("M0", "M1", "M2"), derived_mats, printed_mats):
        for i in range(4):
            for j in range(4):
                diff = sp.simplify(Md[i, j] - Mp[i, j])
                rows.append((name, i + 1, j + 1, Md[i, j], Mp[i, j], diff))
    return rows


def main():
    M0, M1, M2, c_perp = derive()
    derived_mats = (M0, M1, M2)
    pr = printed()
    print("Derived matrices (order rho, theta, Pi, w_par; Fourier kernel exp(-i k.l)):")
    for name, Mx in zip(("M0", "M1", "M2"), derived_mats):
        print(f"\n{name} =")
        sp.pprint(Mx, wrap_line=False)
    print("\nElement-by-element comparison with the printed Eqs. 2.6-2.8 (1-based indices):")
    ndiff = 0
    for name, i, j, dv, pv, diff in compare(derived_mats, pr):
        if diff != 0:
            ndiff += 1
            print(f"  {name}[{i},{j}]  derived = {sp.simplify(dv)}   printed = {pv}   "
                  f"derived - printed = {sp.factor(diff)}")
    print(f"  ({ndiff} elements differ; all other elements agree exactly)")
    print("\nAppendix B element lists (b5, b6, b7.0, b9, b12) versus printed 2.6-2.8 and derived:")
    mats_p = dict(zip(("M0", "M1", "M2"), pr))
    mats_d = dict(zip(("M0", "M1", "M2"), derived_mats))
    for (name, i, j), val in appendix_b_elements().items():
        dp = sp.simplify(val - mats_p[name][i - 1, j - 1])
        dd = sp.simplify(val - mats_d[name][i - 1, j - 1])
        print(f"  {name}[{i},{j}] (App. B) - printed = {sp.factor(dp)};  (App. B) - derived = {sp.factor(dd)}")

    b1, s0_, a_ = b1_first_order()
    print("\nOrder k of det(M - s), s = s0 + a k (generic structured matrices):", b1,
          "  [b1: s0^2 a (4 s0 - 3B)]")
    print("\nSmall-k coefficients from the characteristic polynomial, generic structured matrices")
    print("(M0 rows theta, Pi = (-A, B, 0, 0); M1: e24, e34, e43; M2: f_ij, i,j <= 3, and f44):")
    for n, vals in sorted(small_k_charpoly().items()):
        print(f"  s{n}:  s^(0) = {vals[0]},  s^(1) = {vals[1]},  s^(2) = {sp.simplify(vals[2])}")
    print("\nSmall-k coefficients from the characteristic polynomial of the DERIVED matrices:")
    ck = small_k_charpoly(*derived_mats)
    ab_d = appendix_b_closed_forms(*derived_mats)
    for n in (1, 2, 3, 4):
        print(f"  s{n}: s^(0) = {ck[n][0]},  s^(1) = {sp.simplify(ck[n][1])},  s^(2) = {sp.factor(ck[n][2])}")
        for o in range(3):
            assert same(ck[n][o], ab_d[n][o]), (n, o)
    print("  -> Appendix B's b2, b7, b8, b10-b11, fed with the derived elements, agree exactly.")
    ab_b = appendix_b_closed_forms(*appendix_b_mats())
    ck_p = small_k_charpoly(*pr)
    print("Appendix B as printed (its own element lists) minus char-poly on the printed 2.6-2.8:")
    for n in (1, 2, 3, 4):
        print(f"  s{n}^(2): {sp.factor(sp.simplify(ab_b[n][2] - ck_p[n][2]))}")
    print("Char-poly on printed 2.6-2.8 minus char-poly on derived matrices:")
    for n in (1, 2, 3, 4):
        print(f"  s{n}^(2): {sp.factor(sp.simplify(ck_p[n][2] - ck[n][2]))}")
    print("\nTransverse mode (2.3.2): d w_perp/d tau = -c_perp k^2 w_perp with c_perp =", c_perp)
    ratio = sp.simplify(-M2[3, 3] / c_perp)
    print("Longitudinal / transverse viscous damping  = ", ratio, "  [expected 2(d-1)/d]")
    assert sp.simplify(ratio - 2 * (d - 1) / d) == 0


if __name__ == "__main__":
    main()
