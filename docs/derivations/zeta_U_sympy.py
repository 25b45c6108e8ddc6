"""Symbolic part of the zeta_U derivation (docs/zeta_U.md).

Run:  PYTHONPATH=lib /work/devenv/bin/python docs/derivations/zeta_U_sympy.py

1. Source term: for f_i^(0) -> f_iM with T_i = gamma_i(Delta*) T, Delta* = Delta/sqrt(2T/mbar),
   the div U part of -(D_t^(1) + V.grad) f_i^(0) is
       [f + (2/d + zeta_U) T d_T f + (1/d) V.d_V f] div U
     = [-(1/d) Delta* d_Delta* f + zeta_U T d_T f] div U ,
   and its m_i V^2/(d n_i) moment is  -(1/d) T Delta* gamma_i' + zeta_U T (gamma_i - Delta* gamma_i'/2).
   Checked here for d = 2 and d = 3 by explicit radial integration.
2. xi_k* = d zeta0*/d gamma_k (Eq. 1.29.2, gamma's independent, general d) against the closed
   form coded in lib/deltamix/cooling_first_order.py, and the printed (a8) against both:
   which terms agree, the difference, and which candidate corrections remove it identically.
3. omega_ik* = -d(gamma_i zeta_i*)/d gamma_k against the closed form in omega_matrix.
"""
import sympy as sp

# ----------------------------------------------------------------------------- 1. source term
V, T, n, m, mbar, Dl = sp.symbols("V T n m mbar Delta", positive=True)
zU = sp.Symbol("zeta_U")
gfun = sp.Function("gamma")


def check_source(d):
    Ds = Dl / sp.sqrt(2 * T / mbar)
    Ti = gfun(Ds) * T
    f = n * (m / (2 * sp.pi * Ti)) ** sp.Rational(d, 2) * sp.exp(-m * V**2 / (2 * Ti))
    dTf = sp.diff(f, T)
    # V . d_V f for an isotropic f is V df/dV
    src = f + (sp.Rational(2, d) + zU) * T * dTf + sp.Rational(1, d) * V * sp.diff(f, V)
    # -(1/d) Delta* d/dDelta* f at fixed V, T: Delta d/dDelta (Delta* is proportional to Delta)
    claim = -sp.Rational(1, d) * Dl * sp.diff(f, Dl) + zU * T * dTf
    ok1 = sp.simplify((src - claim) / f) == 0
    # moment m V^2/(d n) over d^dV (radial measure S_d V^(d-1) dV)
    Sd = 2 * sp.pi ** sp.Rational(d, 2) / sp.gamma(sp.Rational(d, 2))
    g0, g1 = sp.symbols("g0 g1", positive=True)          # gamma(Delta*) and gamma'(Delta*)
    x = sp.Symbol("x", positive=True)
    expr = claim.doit()
    expr = expr.subs(sp.Subs(sp.Derivative(gfun(x), x), x, Ds), g1)
    expr = expr.replace(lambda e: isinstance(e, sp.Derivative), lambda e: g1)
    expr = expr.subs(gfun(Ds), g0)
    mom = sp.integrate(sp.expand(m * V**2 / (d * n) * expr * Sd * V ** (d - 1)), (V, 0, sp.oo))
    target = -sp.Rational(1, d) * T * Ds * g1 + zU * T * (g0 - Ds * g1 / 2)
    ok2 = sp.simplify(mom - target) == 0
    return ok1, ok2


for d_ in (2, 3):
    print(f"1. d={d_}: source identity {check_source(d_)[0]}, moment identity {check_source(d_)[1]}")

# ----------------------------------------------------------------------------- 2. xi
d, D, x1 = sp.symbols("d Delta x1", positive=True)
g1, g2, M1, M2 = sp.symbols("gamma1 gamma2 M1 M2", positive=True)
a11, a22, a12, s11, s22, cd = sp.symbols("alpha11 alpha22 alpha12 s11 s22 c_d", positive=True)
x = {1: x1, 2: 1 - x1}
M = {1: M1, 2: M2}
g = {1: g1, 2: g2}
al = {(1, 1): a11, (2, 2): a22, (1, 2): a12, (2, 1): a12}
s = {(1, 1): s11, (2, 2): s22, (1, 2): 1, (2, 1): 1}
mu = lambda i, j: M[i] / (M[i] + M[j])          # mu_ij = m_i/(m_i+m_j)
th = {i: M[i] / g[i] for i in (1, 2)}
sq = sp.sqrt
half = sp.Rational(1, 2)


def zeta(i):
    """Eq. (1.29.2) as printed (cd = pi^((d-1)/2)/(d Gamma(d/2)), 4 pi^(d/2)/(d Gamma) = 4 sqrt(pi) cd)."""
    r = 0
    for j in (1, 2):
        tij = th[i] / th[j]
        w = x[j] * s[i, j] ** (d - 1) * mu(j, i)
        r += 4 * cd * w * (1 + al[i, j]) * th[i] ** (-half) * (1 + tij) ** half * (
            1 - half * mu(j, i) * (1 + al[i, j]) * (1 + tij))
        r -= 4 * sq(sp.pi) * cd * w * D * (2 * mu(j, i) * D / sq(sp.pi) * th[i] ** half * (1 + tij) ** half
                                          - 1 + mu(j, i) * (1 + al[i, j]) * (1 + tij))
    return r


Z = sum(x[i] * g[i] * zeta(i) for i in (1, 2))
xi = {k: sp.diff(Z, g[k]) for k in (1, 2)}


def xi_closed(k):
    r = 0
    for j in (1, 2):
        G = sq(g[k] / M[k] + g[j] / M[j])
        r += x[j] * s[k, j] ** (d - 1) * mu(j, k) * cd * (3 * (1 - al[k, j] ** 2) * G
                                                          - 4 * sq(sp.pi) * al[k, j] * D - 4 * D**2 / G)
    return x[k] * r


def xi_a8(i, bracket=None, pref=None):
    """(a8) as printed; bracket/pref (functions of th_i, th_j) replace the Delta*^2 pieces."""
    r = 0
    for j in (1, 2):
        ti, tj = th[i], th[j]
        w = s[i, j] ** (d - 1) * mu(j, i)
        r += 3 * cd * ti * x[i] * x[j] * w * (1 - al[i, j] ** 2) * (ti + tj) ** half * ti ** (-sp.Rational(3, 2)) * tj ** (-half)
        br = bracket(ti, tj) if bracket else d - d * (ti + tj) / ti + (d + 1) * ti / tj
        pf = pref(ti, tj) if pref else (ti + tj) ** (-half) * ti ** sp.Rational(3, 2) * tj ** (-half)
        r -= 4 * cd * x[i] * D * x[j] * w * (sq(sp.pi) * al[i, j] + pf * D * br)
    return r


def is_zero(e):
    e = sp.simplify(sp.expand(e))
    return e == 0


# numeric spot check first (sympy simplification of nested radicals can be slow)
vals = {d: 2, x1: sp.Rational(3, 10), g1: sp.Rational(7, 10), g2: sp.Rational(13, 10), M1: sp.Rational(4, 3),
        M2: sp.Rational(2, 3), a11: sp.Rational(4, 5), a22: sp.Rational(9, 10), a12: sp.Rational(17, 20),
        s11: sp.Rational(6, 5), s22: sp.Rational(4, 5), cd: sp.Rational(1, 3)}
for k in (1, 2):
    diff_closed = (xi[k] - xi_closed(k))
    num = [sp.N(diff_closed.subs(vals).subs(D, Dv), 30) for Dv in (0, sp.Rational(1, 3), sp.Rational(7, 10))]
    print(f"2. xi_{k}: derivative - closed form at three Delta* (d=2): {[f'{float(v):.1e}' for v in num]}")
    for dd in (2, 3, 5):
        vv = dict(vals); vv[d] = dd
        e = sp.expand((xi[k] - xi_a8(k)).subs(vv))
        print(f"   d={dd}: (derived - printed a8) by power of Delta*:",
              [f"{float(sp.N(e.coeff(D, p))):.6g}" for p in range(3)])

# the Delta*^2 coefficient, exactly: derived is -4 cd x_i sum_j x_j s mu_ji (th_i th_j)^(1/2) (th_i+th_j)^(-1/2)
cands = {
    "as printed": None,
    "(d+1) th_i/th_j -> (d+1) th_j/th_i": lambda ti, tj: d - d * (ti + tj) / ti + (d + 1) * tj / ti,
    "(d+1) -> d": lambda ti, tj: d - d * (ti + tj) / ti + d * ti / tj,
    "(d+1) -> (d-1)": lambda ti, tj: d - d * (ti + tj) / ti + (d - 1) * ti / tj,
    "th_i <-> th_j in whole bracket": lambda ti, tj: d - d * (ti + tj) / tj + (d + 1) * tj / ti,
    "first d -> (d+1)": lambda ti, tj: (d + 1) - d * (ti + tj) / ti + (d + 1) * ti / tj,
}
for name, br in cands.items():
    zs = []
    for k in (1, 2):
        for dd in (2, 3):
            vv = dict(vals); vv[d] = dd
            for gg in ((sp.Rational(7, 10), sp.Rational(13, 10)), (sp.Rational(1, 1), sp.Rational(1, 1)),
                       (sp.Rational(3, 2), sp.Rational(2, 5))):
                vv[g1], vv[g2] = gg
                zs.append(abs(float(sp.N((xi[k] - xi_a8(k, bracket=br)).subs(vv).subs(D, sp.Rational(1, 2)), 25))))
    print(f"   candidate {name!r}: max |derived - candidate| over 12 points = {max(zs):.3e}")

# symbolic identity for the accepted correction, general d and general gammas (Delta*^2 coefficient)
k = 1
fix = lambda ti, tj: d - d * (ti + tj) / ti + (d + 1) * tj / ti
e = sp.expand(xi[k] - xi_a8(k, bracket=fix))
c2 = sp.simplify(sp.powsimp(e.coeff(D, 2), force=True))
c1 = sp.simplify(e.coeff(D, 1))
c0 = sp.simplify(sp.powsimp(e.coeff(D, 0), force=True))
print("   symbolic (general d, gammas, masses): derived - corrected a8, Delta*^0,1,2 coefficients:", c0, c1, c2)

# ----------------------------------------------------------------------------- 3. omega
import sys
sys.path.insert(0, "lib")
import mpmath
from deltamix.parameters import Mixture
from deltamix.cooling_first_order import omega_matrix

mpmath.mp.dps = 30
mix = Mixture(mpmath.mpf(2), mpmath.mpf("1.5"), mpmath.mpf("0.3"), mpmath.mpf("0.8"), mpmath.mpf("0.9"),
              mpmath.mpf("0.85"), dim=3)
vals3 = {d: 3, x1: sp.Rational(3, 10), g1: sp.Rational(7, 10), g2: sp.Rational(13, 10), M1: sp.Rational(4, 3),
         M2: sp.Rational(2, 3), a11: sp.Rational(4, 5), a22: sp.Rational(9, 10), a12: sp.Rational(17, 20),
         s11: sp.Rational(6, 5), s22: sp.Rational(4, 5), cd: sp.pi / (3 * sp.gamma(sp.Rational(3, 2))), D: sp.Rational(2, 5)}
W = omega_matrix(mix, mpmath.mpf("0.7"), mpmath.mpf("1.3"), mpmath.mpf("0.4"))
for i in (1, 2):
    for kk in (1, 2):
        sym = -sp.diff(g[i] * zeta(i), g[kk]).subs(vals3)
        print(f"3. omega_{i}{kk}*: sympy {float(sp.N(sym, 20)):+.15f}  closed form {float(W[i-1][kk-1]):+.15f}"
              f"  diff {float(sp.N(sym, 30) - sp.Float(str(W[i-1][kk-1]), 30)):.1e}")
