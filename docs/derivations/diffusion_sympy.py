"""Independent Chapman-Enskog derivation of D_p* (a1), D_T* (a2), D* (a3): docs/diffusion.md.

Vector part of the first-order Chapman-Enskog equation for species 1 in the HSS, first Sonine
approximation, with nu_D* of Eq. (a4) taken as given. Everything that the paper's (a1)-(a3)
leave implicit is done here by sympy from the definitions:

  * f_1^(0) is the Maxwellian (1.29.1) at n_1 = x1 p/T, T_1 = gamma1(x1, Delta*(T)) T with
    Delta* = Delta/sqrt(2T/mbar); gamma1 is represented by its first-order Taylor polynomial
    about the reference point (slopes g1x = (d gamma1/d x1)_Delta*, a16, and g1D = d gamma1/d Delta*,
    a11), which is all a first-order (gradient) calculation can see;
  * the vector moment int m_1 V [-V.grad f_1M - rho^-1 grad p . d_V f_1M] dV is integrated
    explicitly in Cartesian coordinates for d = 2 and d = 3 (and shown to be d-independent);
  * zeta^(0)(x1, p, T) = nu(p, T) zeta0*(x1, Delta*(T)) with zeta0* = 0 at the point (HSS) but
    with slopes z0x = d zeta0*/d x1 and z0D = d zeta0*/d Delta* (totals, a14-a15);
    d_t^(0) ln p = d_t^(0) ln T = -zeta^(0), d_t^(0) x1 = 0, so d_t^(0) grad ln p =
    d_t^(0) grad ln T = -grad zeta^(0), d_t^(0) grad x1 = 0;
  * j1 = -(p/nu) [D* grad x1 + D_p* grad ln p + D_T* grad ln T]   (1.19 with 1.27);
  * int m_1 V L_1[f^(1)] dV = nu nu_D* j1 (momentum exchange of the first-Sonine trial functions,
    a4; checked by quadrature in diffusion_checks.py).

Run:  PYTHONPATH=lib .venv/bin/python docs/derivations/diffusion_sympy.py   (~5 s)
"""
from __future__ import annotations

import functools

import sympy as sp

# ------------------------------------------------------------------------------- symbols
x1, p, T = sp.symbols("x1 p T", positive=True)               # fields (composition, pressure, T)
m1, m2, sig, Dl = sp.symbols("m1 m2 sigma12 Delta", positive=True)
g1, g1x, g1D = sp.symbols("gamma1 g1x g1D", real=True)         # gamma1 and its slopes at the point
z0x, z0D = sp.symbols("z0x z0D", real=True)                    # slopes of zeta0* at the point
x10, T0 = sp.symbols("x1_0 T_0", positive=True)                # the reference (HSS) point
nuD = sp.symbols("nu_D", positive=True)                        # nu_D* of (a4), given
Dst, Dp, DT = sp.symbols("Dstar D_p D_T")                      # unknown reduced coefficients
gX, gP, gT = sp.symbols("gX gP gT")                            # grad x1, grad ln p, grad ln T (one component)
mu = m1 / m2
mbar = (m1 + m2) / 2


def delta_star(T_):
    return Dl / sp.sqrt(2 * T_ / mbar)


def gamma1_field(x1_, T_):
    """gamma1(x1, Delta*(T)) to first order about the reference point."""
    return g1 + g1x * (x1_ - x10) + g1D * (delta_star(T_) - delta_star(T0))


def zeta0_star_field(x1_, T_):
    """zeta0*(x1, Delta*(T)) to first order about an HSS point (zeta0* = 0 there)."""
    return z0x * (x1_ - x10) + z0D * (delta_star(T_) - delta_star(T0))


def nu_field(p_, T_, dim):
    """Effective collision frequency nu = n sigma12^(d-1) sqrt(2T/mbar), n = p/T (text after 1.29)."""
    return (p_ / T_) * sig ** (dim - 1) * sp.sqrt(2 * T_ / mbar)


def at_point(expr):
    return sp.simplify(expr.subs({x1: x10, T: T0}))


# ------------------------------------------------------------------- source-term moments
def source_moment(dim):
    """Coefficients (of grad x1, grad ln p, grad ln T) of

        S_1 = int dV m_1 V_1 [ -V_1 d_1 f_1M - (1/rho) (d_1 p) d f_1M/d V_1 ]

    (gradients along e_1), by explicit Cartesian integration of the Maxwellian (1.29.1) in
    dimension ``dim``. Chain rule: d_1 f = f_{n1} d_1 n_1 + f_{T1} d_1 T_1."""
    V = sp.symbols(f"V1:{dim + 1}", real=True)
    n1s, T1s = sp.symbols("n1s T1s", positive=True)
    V2 = sum(v ** 2 for v in V)
    fM = n1s * (m1 / (2 * sp.pi * T1s)) ** sp.Rational(dim, 2) * sp.exp(-m1 * V2 / (2 * T1s))

    def integrate(expr):
        out = sp.expand(expr)
        for v in V:
            out = sp.integrate(out, (v, -sp.oo, sp.oo), conds="none")
        return sp.simplify(out)

    # velocity moments needed (no assumption beyond the Maxwellian form)
    Mn = integrate(m1 * V[0] ** 2 * sp.diff(fM, n1s))             # int m1 V1^2 df/dn1
    MT = integrate(m1 * V[0] ** 2 * sp.diff(fM, T1s))             # int m1 V1^2 df/dT1
    Mv = integrate(m1 * V[0] * sp.diff(fM, V[0]))                 # int m1 V1 df/dV1

    # fields as functions of (x1, p, T)
    n1 = x1 * p / T
    T1 = gamma1_field(x1, T) * T
    rho = (p / T) * (m1 * x1 + m2 * (1 - x1))
    # grad F = dF/dx1 gX + p dF/dp gP + T dF/dT gT
    grad = lambda F: sp.diff(F, x1) * gX + p * sp.diff(F, p) * gP + T * sp.diff(F, T) * gT
    S = -(Mn * grad(n1) + MT * grad(T1)) - (1 / rho) * (p * gP) * Mv
    S = S.subs({n1s: n1, T1s: T1})
    S = sp.expand(at_point(S))
    return {k: sp.simplify(S.coeff(k)) for k in (gX, gP, gT)}, (Mn, MT, Mv)


def time_derivative_of_flux(dim):
    """Coefficients of d_t^(0) j1 at an HSS point.

    j1 = -(p/nu)[D* gX + D_p* gP + D_T* gT]; the coefficients p/nu, D*, D_p*, D_T* depend on
    (x1, p, T), and d_t^(0) of them is proportional to d_t^(0) p = -zeta^(0) p or
    d_t^(0) T = -zeta^(0) T, i.e. to zeta^(0) = 0 at the point; d_t^(0) x1 = 0. Only the
    gradients are differentiated: d_t^(0) gX = 0, d_t^(0) gP = d_t^(0) gT = -grad zeta^(0)."""
    nu = nu_field(p, T, dim)
    zeta0 = nu * zeta0_star_field(x1, T)                    # zeta^(0) as a local function of the fields
    grad = lambda F: sp.diff(F, x1) * gX + p * sp.diff(F, p) * gP + T * sp.diff(F, T) * gT
    # d_t^(0) of a general coefficient c(x1, p, T): dc/dp (-zeta0 p) + dc/dT (-zeta0 T) -> 0 at the point
    c = sp.Function("c")(x1, p, T)
    coeff_rate = at_point(sp.diff(c, p) * (-zeta0 * p) + sp.diff(c, T) * (-zeta0 * T))
    assert sp.simplify(coeff_rate.doit()) == 0
    dgrad = -grad(zeta0)                                    # d_t^(0) grad ln p = d_t^(0) grad ln T
    dj = -(p / nu) * (Dp * dgrad + DT * dgrad)
    dj = sp.expand(at_point(dj))
    return {k: sp.simplify(dj.coeff(k)) for k in (gX, gP, gT)}


@functools.lru_cache(maxsize=None)
def derive(dim=2):
    """Solve  d_t^(0) j1 + nu nu_D* j1 = S_1  (coefficient by coefficient) for D*, D_p*, D_T*.

    Returns (sol, src, moments) with sol = {Dst: ..., Dp: ..., DT: ...} in terms of the symbols
    gamma1, g1x, g1D, z0x, z0D, nu_D, Delta*, m1, m2, x1_0."""
    src, moments = source_moment(dim)
    dj = time_derivative_of_flux(dim)
    nu = at_point(nu_field(p, T, dim))
    j1 = sp.expand(-(p / nu) * (Dst * gX + Dp * gP + DT * gT))
    eqs = [sp.simplify(dj[k] + nu * nuD * j1.coeff(k) - src[k]) for k in (gX, gP, gT)]
    sol = sp.solve(eqs, [Dst, Dp, DT], dict=True)
    assert len(sol) == 1
    Ds0 = delta_star(T0)
    sol = {k: sp.simplify(v) for k, v in sol[0].items()}
    return sol, src, moments, Ds0


def printed(Ds0):
    """Eqs. (a1)-(a3) as printed, in the same symbols (x1 = x1_0, Delta* = Ds0)."""
    x1p, x2p = x10, 1 - x10
    Dp_pr = x1p / nuD * (g1 - mu / (x2p + mu * x1p))                               # (a1)
    DT_pr = -(x1p * Ds0 * g1D + Ds0 * z0D * Dp_pr) / (2 * nuD + Ds0 * z0D)          # (a2)
    D_pr = (g1 + x1p * g1x + (Dp_pr + DT_pr) * z0x) / nuD                           # (a3)
    return {Dst: D_pr, Dp: Dp_pr, DT: DT_pr}


def compare(dim=2):
    """derived - printed for each coefficient (sympy-simplified; 0 means identical)."""
    sol, src, moments, Ds0 = derive(dim)
    pr = printed(Ds0)
    return {str(k): sp.simplify(sol[k] - pr[k]) for k in (Dst, Dp, DT)}, sol, src, moments


@functools.lru_cache(maxsize=None)
def reduced_functions(dim=2):
    """The derived D*, D_p*, D_T* as numpy functions of
    (x1, mu, gamma1, g1x, g1D, z0x, z0D, nu_D*, Delta*)  (reduced; m2 = 1, Delta set by Delta*)."""
    sol, _, _, Ds0 = derive(dim)
    Dsym, musym = sp.symbols("Dstar_val mu_val", positive=True)
    # eliminate the dimensional symbols: m2 = 1, m1 = mu, Delta such that Delta*(T0) = Dsym
    sub = {m1: musym, m2: 1}
    out = []
    for k in (Dst, Dp, DT):
        e = sp.simplify(sol[k].subs(sub))
        Dl_of = sp.solve(sp.Eq(Ds0.subs(sub), Dsym), Dl)[0]
        e = sp.simplify(e.subs(Dl, Dl_of))
        assert not (e.free_symbols & {p, T, T0, sig, Dl, m1, m2}), e.free_symbols
        out.append(sp.lambdify((x10, musym, g1, g1x, g1D, z0x, z0D, nuD, Dsym), e, "numpy"))
    return tuple(out)     # (D*, D_p*, D_T*)


def reduced_expressions(dim=2):
    """The derived D*, D_p*, D_T* in reduced symbols (m2 = 1, m1 = mu, Delta written via Delta*)."""
    sol, _, _, Ds0 = derive(dim)
    Dsym, musym = sp.symbols("Delta_s mu", positive=True)
    sub = {m1: musym, m2: 1}
    Dl_of = sp.solve(sp.Eq(Ds0.subs(sub), Dsym), Dl)[0]
    return {str(k): sp.factor(sp.simplify(sol[k].subs(sub).subs(Dl, Dl_of))) for k in (Dp, DT, Dst)}


if __name__ == "__main__":
    for dim in (2, 3):
        diff, sol, src, (Mn, MT, Mv) = compare(dim)
        print(f"d = {dim}: int m1 V1^2 df/dn1 = {Mn}, int m1 V1^2 df/dT1 = {MT}, int m1 V1 df/dV1 = {Mv}")
        print("  source S_1 (coefficients of grad x1, grad ln p, grad ln T):",
              {str(k): sp.factor(v) for k, v in src.items()})
        print("  derived - printed (a1)-(a3):", diff)
    for k, v in reduced_expressions(2).items():
        print(f"  derived {k} =", v)
