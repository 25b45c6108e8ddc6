"""Numerical checks of docs/diffusion.md (derivation of D_p*, D_T*, D*, Eqs. a1-a4).

1. The sympy-derived D*, D_p*, D_T* (diffusion_sympy.py), evaluated with the HSS inputs of
   deltamix.derivatives.normal_solution, against deltamix.transport.coefficients (which codes
   a1-a3 as printed), at random HSS mixtures in d = 2 and 3.
2. Ablations: what D_T* and D* become if the HSS gradient of zeta^(0) were dropped
   (d_t^(0) grad T = 0, the naive "zeta^(0) = 0" reading) or if partial derivatives at fixed gamma1
   were used instead of the totals (a14)-(a15): shows that those terms are needed.
3. Collision side: int m_1 V L_1[f^(1)] with the first-Sonine trial functions
   f_i^(1) = f_iM V.j_i/(n_i T_i), j_2 = -j_1, inserted in BOTH slots of J_12 (and the like-species
   J_11 terms, which must vanish by momentum conservation), by the weak-form quadrature of
   deltamix.hp.collision_quadrature.weak_form_integral, against nu_D* of (a4). This does not use
   the Galilean-shift argument of nu_D_quadrature.

Run:  PYTHONPATH=lib .venv/bin/python docs/derivations/diffusion_checks.py   (~30 s)
"""
from __future__ import annotations

import importlib.util
from pathlib import Path

import mpmath
import numpy as np

from deltamix import Mixture
from deltamix.derivatives import normal_solution
from deltamix.diffusion import nu_D
from deltamix.steady_state import solve_hss
from deltamix.transport import coefficients

HERE = Path(__file__).resolve().parent
_spec = importlib.util.spec_from_file_location("diffusion_sympy", HERE / "diffusion_sympy.py")
dsym = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(dsym)


def random_mixtures(n, dim, seed):
    """n random scalar mixtures (mass/diameter ratios log-uniform in [0.2, 5], x1 in [0.1, 0.9],
    alpha_ij in [0.4, 0.98])."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        out.append(Mixture(10 ** rng.uniform(-0.7, 0.7), 10 ** rng.uniform(-0.7, 0.7), rng.uniform(0.1, 0.9),
                           *rng.uniform(0.4, 0.98, 3), dim=dim))
    return out


def hss_inputs(mix):
    """(x1, mu, gamma1, g1x, g1D, z0x, z0D, nu_D*, Delta*) at the HSS: the arguments of the
    derived functions. Slopes from normal_solution (a11, a16, totals a14-a15), nu_D* from (a4)."""
    s = solve_hss(mix)
    ns = normal_solution(mix, s)
    nuD = nu_D(mix, s.gamma1, s.gamma2, s.delta_star)
    return (mix.x1, mix.mu, s.gamma1, ns.dgamma1_dx1, ns.dgamma1_ddelta, ns.dzeta0_dx1, ns.dzeta0_ddelta,
            nuD, s.delta_star), s, ns


def compare_with_library(mixtures, dim):
    """max relative |derived - library| for (D*, D_p*, D_T*) over the mixtures."""
    fD, fDp, fDT = dsym.reduced_functions(dim)
    worst = np.zeros(3)
    rows = []
    for mix in mixtures:
        args, _, _ = hss_inputs(mix)
        c = coefficients(mix)
        der = np.array([fD(*args), fDp(*args), fDT(*args)], dtype=float)
        lib = np.array([c.D, c.D_p, c.D_T], dtype=float)
        rel = np.abs(der - lib) / np.maximum(np.abs(lib), 1e-300)
        worst = np.maximum(worst, rel)
        rows.append((der, lib))
    return worst, rows


def ablations(mix):
    """(D*, D_p*, D_T*) derived; without the grad zeta^(0) term; with fixed-gamma1 partials."""
    fD, fDp, fDT = dsym.reduced_functions(mix.dim)
    args, s, ns = hss_inputs(mix)
    full = tuple(float(f(*args)) for f in (fD, fDp, fDT))
    a = list(args); a[5] = 0.0; a[6] = 0.0
    no_grad_zeta = tuple(float(f(*a)) for f in (fD, fDp, fDT))
    p = ns.partials
    x1, x2, g1, g2 = mix.x1, mix.x2, s.gamma1, s.gamma2
    z0D_partial = x1 * g1 * p.d_delta[0] + x2 * g2 * p.d_delta[1]
    z0x_partial = x1 * g1 * p.d_x1[0] + x2 * g2 * p.d_x1[1]
    a = list(args); a[5] = z0x_partial; a[6] = z0D_partial
    partial = tuple(float(f(*a)) for f in (fD, fDp, fDT))
    return full, no_grad_zeta, partial


# ------------------------------------------------------------------ collision side by quadrature
def nu_D_trial_function_quadrature(mix, gamma1, gamma2, delta_star, n_hermite=3, **kw):
    """nu_D* from int m_1 V L_1[f^(1)] = nu nu_D* j_1 with the trial functions inserted in both slots.

    Units of collision_quadrature (nu = 1, T = 1/2, n_i = x_i, m_i = M_i). For j_1 = J e_a and
    f_1^(1) = f_1M V.j_1/(n_1 T_1), f_2^(1) = -f_2M V.j_1/(n_2 T_2), summing over a = 1..d makes the
    integrand rotation invariant:  sum_a int m_1 V_a J_12[...] = I_12[F], with
    F = m_1 (v1'-v1).(v1/(n_1 T_1) - v2/(n_2 T_2)), so nu_D* = -I_12[F]/d (J = 1).
    Returns (nu_D*, like-species residual of J_11 in units of nu_D*)."""
    from deltamix.hp.collision_quadrature import _species, pair_integral
    M, x, T, s, al = _species(mix, gamma1, gamma2)
    d = mix.dim
    dot = lambda a, b: mpmath.fsum(ai * bi for ai, bi in zip(a, b))

    def F12(v1, v2, v1p, v2p):
        dv = [a - b for a, b in zip(v1p, v1)]
        return M[1] * (dot(dv, v1) / (x[1] * T[1]) - dot(dv, v2) / (x[2] * T[2]))

    def F11(v1, v2, v1p, v2p):        # J_11[f1^(1), f1M] + J_11[f1M, f1^(1)]
        dv = [a - b for a, b in zip(v1p, v1)]
        return M[1] * (dot(dv, v1) + dot(dv, v2)) / (x[1] * T[1])

    I12 = pair_integral(mix, gamma1, gamma2, delta_star, 1, 2, F12, n_hermite, **kw)
    I11 = pair_integral(mix, gamma1, gamma2, delta_star, 1, 1, F11, n_hermite, **kw)
    nu = -I12 / d
    return nu, -I11 / d / nu


def collision_side(points, dps=25):
    out = []
    with mpmath.workdps(dps):
        for mix in points:
            s = solve_hss(mix, precision="mp", dps=dps + 10)
            mm = mix.to_mp()
            q, like = nu_D_trial_function_quadrature(mm, s.gamma1, s.gamma2, s.delta_star)
            closed = nu_D(mm, s.gamma1, s.gamma2, s.delta_star)
            out.append((q, closed, abs(q - closed) / abs(closed), like))
    return out


# --------------------------------------------- independent check: invariant manifold of a moment system
def moment_system_flux_coefficients(mix, k=None, dps=50):
    """(D*, D_p*, D_T*) read off the slow invariant subspace of a linear kinetic moment system;
    uses neither the Chapman-Enskog algebra nor (a1)-(a3), (a11), (a16).

    Closure: each species a Maxwellian with its own density n_i, drift u_i and temperature T_i
    (exactly the first-Sonine vector trial function plus the Maxwellian/first-Sonine scalar part
    that the paper's (1.29.2) and zeta_U use). Exact moment equations of (1.1), linearised about
    the HSS, one Fourier mode exp(ikx) (longitudinal, 1D), g = 0:

        d_t dn_i = -ik n_i du_i
        rho_i d_t du_i = -ik (T_i dn_i + n_i dT_i) + R_i,  R_1 = -R_2 = -nu_D (rho1 rho2/rho)(du_1 - du_2)
        d_t dT_i = -(2/d) ik T_i du_i - T_i d zeta_i

    with zeta_i(n1, n2, T1, T2) = nu(n, T) zeta_i*(x1, T1/T, T2/T, Delta/sqrt(2T/mbar)) from (1.29.2)
    (partials by mpmath.diff) and nu_D* from (a4). Units mbar = sigma12 = n = 1, T = 1/2 (nu = 1,
    p/nu = 1/2). At small k, the four hydrodynamic eigenvectors (eigenvalues -> 0, 0, 0, B)
    span the normal solution; on that subspace the mass flux j1 = rho1 rho2 (du1 - du2)/rho is a
    linear function K h of h = (dx1, dln p, dln T, dU), and K/(ik) -> -(p/nu)(D*, D_p*, D_T*, 0).
    Returns ((D*, D_p*, D_T*), coefficient of dU, heat-mode eigenvalue at k)."""
    from deltamix.cooling import partial_cooling_rates
    from deltamix.hp.hss_mp import solve_hss_mp
    with mpmath.workdps(dps):
        mpf = mpmath.mpf
        mm = mix.to_mp()
        s = solve_hss_mp(mm, dps=dps)
        d = mix.dim
        Mi = {1: mm.M1, 2: mm.M2}
        x = {1: mm.x1, 2: 1 - mm.x1}
        T0 = mpf(1) / 2
        Dl = s.delta_star * mpmath.sqrt(2 * T0)
        n = {i: x[i] for i in (1, 2)}
        Ti = {1: s.gamma1 * T0, 2: s.gamma2 * T0}
        rho = {i: Mi[i] * n[i] for i in (1, 2)}
        rhot = rho[1] + rho[2]
        nuD = nu_D(mm, s.gamma1, s.gamma2, s.delta_star)          # nu = 1

        def zeta(i, n1, n2, T1, T2):
            nt = n1 + n2
            T = (n1 * T1 + n2 * T2) / nt
            mx = mm.replace(x1=n1 / nt)
            z = partial_cooling_rates(mx, T1 / T, T2 / T, Dl / mpmath.sqrt(2 * T))
            return nt * mpmath.sqrt(2 * T) * z[i - 1]

        base = (n[1], n[2], Ti[1], Ti[2])
        dz = {}
        for i in (1, 2):
            for a in range(4):
                def f(t, i=i, a=a):
                    v = list(base); v[a] = v[a] + t
                    return zeta(i, *v)
                dz[(i, a)] = mpmath.diff(f, 0)
        k = mpf(10) ** (-(dps // 3)) if k is None else mpf(k)
        ik = 1j * k
        L = mpmath.zeros(6, 6)        # z = (dn1, dn2, du1, du2, dT1, dT2)
        fr = nuD * rho[1] * rho[2] / rhot
        for i in (1, 2):
            ni_, ui, Tidx = i - 1, i + 1, i + 3
            L[ni_, ui] = -ik * n[i]
            L[ui, ni_] = -ik * Ti[i] / rho[i]
            L[ui, Tidx] = -ik * n[i] / rho[i]
            sign = 1 if i == 1 else -1
            L[ui, 2] += -sign * fr / rho[i]
            L[ui, 3] += sign * fr / rho[i]
            L[Tidx, ui] = -(mpf(2) / d) * ik * Ti[i]
            for a, col in enumerate((0, 1, 4, 5)):
                L[Tidx, col] += -Ti[i] * dz[(i, a)]
        E, ER = mpmath.eig(L)
        # hydrodynamic modes: the three eigenvalues O(k) and the one continuously connected to B,
        # the slow eigenvalue of the k = 0 temperature block (the normal solution; docs/normal_solution.md)
        Tb = mpmath.matrix([[L[4, 4], L[4, 5]], [L[5, 4], L[5, 5]]])
        B0 = min(mpmath.eig(Tb, left=False, right=False), key=abs)
        order = sorted(range(6), key=lambda q: abs(E[q]))
        assert abs(E[order[2]]) < k ** mpf("0.5") < abs(E[order[3]]), "three O(k) modes expected"
        rest = sorted(order[3:], key=lambda q: abs(E[q] - B0))
        assert abs(E[rest[0]] - B0) < k ** mpf("0.5") < abs(E[rest[1]] - B0)
        hyd = sorted(order[:3] + rest[:1])
        ptot = sum(Ti[i] * n[i] for i in (1, 2))
        ntot = n[1] + n[2]
        Wh = mpmath.zeros(4, 4)
        Wj = mpmath.zeros(1, 4)
        for c, q in enumerate(hyd):
            v = [ER[r, q] for r in range(6)]
            dn1, dn2, du1, du2, dT1, dT2 = v
            dp = Ti[1] * dn1 + Ti[2] * dn2 + n[1] * dT1 + n[2] * dT2
            dx1 = (x[2] * dn1 - x[1] * dn2) / ntot
            dlnp = dp / ptot
            dlnT = dlnp - (dn1 + dn2) / ntot
            dU = (rho[1] * du1 + rho[2] * du2) / rhot
            Wh[0, c], Wh[1, c], Wh[2, c], Wh[3, c] = dx1, dlnp, dlnT, dU
            Wj[0, c] = rho[1] * rho[2] * (du1 - du2) / rhot
        K = Wj * mpmath.inverse(Wh)
        coef = [-(K[0, c] / ik) / ptot for c in range(4)]             # p/nu = ptot (nu = 1)
        return tuple(mpmath.re(c) for c in coef[:3]), coef[3], E[rest[0]]


if __name__ == "__main__":
    for dim in (2, 3):
        mixes = random_mixtures(40, dim, seed=11 + dim)
        worst, rows = compare_with_library(mixes, dim)
        print(f"d = {dim}: 40 random HSS mixtures, max rel |derived - library| (D*, D_p*, D_T*) = {worst}")
    for mix in [Mixture(4, 2, 0.3, 0.5, 0.5, 0.6), Mixture(0.5, 1.5, 0.6, 0.9, 0.7, 0.8, dim=3),
                Mixture(4.307, 1.008, 0.04, 0.235, 0.235, 0.235)]:
        full, ng, pa = ablations(mix)
        print(f"{mix.as_dict()}\n  derived (D*, D_p*, D_T*) = {full}\n  without grad zeta0     = {ng}"
              f"\n  fixed-gamma1 partials  = {pa}")
    pts = [Mixture(4, 2, 0.3, 0.5, 0.5, 0.6), Mixture(0.5, 1.5, 0.6, 0.9, 0.7, 0.8, dim=3),
           Mixture(10, 0.5, 0.8, 0.7, 0.95, 0.8)]
    MOMENT_POINTS = pts + [Mixture(4.307, 1.008, 0.04, 0.235, 0.235, 0.235),
                           Mixture(20.11721758352928, 0.015154364292451669, 0.026291839112585435,
                                   0.567733547385104, 0.7261723992928332, 0.9099192841229385)]
    for mix in MOMENT_POINTS:
        r, cU, ev = moment_system_flux_coefficients(mix, dps=60)
        with mpmath.workdps(40):
            co = coefficients(mix.to_mp(), precision="mp", dps=40)
            rel = [abs(a / b - 1) for a, b in zip(r, (co.D, co.D_p, co.D_T))]
            print(f"moment system {mix.as_dict()}: (D*, D_p*, D_T*) = {[mpmath.nstr(v, 16) for v in r]}, "
                  f"rel diff to (a1)-(a3) at 40 digits = {[mpmath.nstr(v, 2) for v in rel]}, |dU coef| = "
                  f"{mpmath.nstr(abs(cU), 2)}, heat-mode eigenvalue {mpmath.nstr(ev.real, 12)} vs B = "
                  f"{mpmath.nstr(co.B, 12)}, nu_D* = {mpmath.nstr(co.nu_D, 8)}")
    for mix, (q, c, rel, like) in zip(pts, collision_side(pts)):
        print(f"d={mix.dim} mu={float(mix.mu)}: nu_D* quadrature (trial functions) = {mpmath.nstr(q, 20)}, "
              f"(a4) = {mpmath.nstr(c, 20)}, rel diff = {mpmath.nstr(rel, 3)}, J_11 residual = {mpmath.nstr(like, 3)}")
