"""Numerical checks quoted in docs/zeta_U.md (run time ~1 min on one core).

Run:  PYTHONPATH=lib /work/devenv/bin/python docs/derivations/zeta_U_checks.py

A. closed forms xi_k*, omega_ik* against mpmath numerical differentiation of Eq. (1.29.2)
   (cooling.partial_cooling_rates, gammas independent), 30 digits;
B. seeded Monte Carlo of the weak form with the trial function inserted (no use of 1.29.2);
C. zeta_U (a7-a10, derived xi) against the linear response of the two-temperature dynamics,
   and the printed (a8) variant, with relabelling 1 <-> 2;
D. limits: mechanically equivalent particles, Delta* -> 0 (alpha -> 1).
"""
import time

import mpmath
import numpy as np

from deltamix.cooling import partial_cooling_rates
from deltamix.cooling_first_order import (first_order_coefficients, omega_matrix, weak_form_monte_carlo,
                                          xi_coefficients, xi_coefficients_printed, zeta_U,
                                          zeta_U_linear_response)
from deltamix.derivatives import normal_solution
from deltamix.parameters import Mixture, relabel
from deltamix.steady_state import solve_hss

POINTS = {
    "P1 d=2 mu=2 s=1.5 x1=0.3 a=(.8,.9,.85)": Mixture(2.0, 1.5, 0.3, 0.8, 0.9, 0.85, dim=2),
    "P2 d=2 mu=5 s=1 x1=0.5 a=0.7": Mixture.common(5.0, 1.0, 0.5, 0.7, dim=2),
    "P3 d=3 mu=0.5 s=2 x1=0.2 a=(.9,.6,.75)": Mixture(0.5, 2.0, 0.2, 0.9, 0.6, 0.75, dim=3),
    "P4 d=2 mu=10 s=1 x1=0.5 a=0.9": Mixture.common(10.0, 1.0, 0.5, 0.9, dim=2),
}


def hss_point(mix):
    h = solve_hss(mix)
    ns = normal_solution(mix, h)
    return float(h.gamma1), float(h.gamma2), float(h.delta_star), float(ns.dgamma1_ddelta)


def part_A():
    print("A. closed forms vs mpmath.diff of (1.29.2), 30 digits")
    mpmath.mp.dps = 30
    worst = 0
    for name, mix in POINTS.items():
        g1, g2, D, _ = hss_point(mix)
        mm = mix.to_mp()
        G1, G2, DD = mpmath.mpf(g1), mpmath.mpf(g2), mpmath.mpf(D)
        xi = xi_coefficients(mm, G1, G2, DD)
        W = omega_matrix(mm, G1, G2, DD)
        z0 = lambda a, b: mm.x1 * a * partial_cooling_rates(mm, a, b, DD)[0] + mm.x2 * b * partial_cooling_rates(mm, a, b, DD)[1]
        for k in range(2):
            num = mpmath.diff(z0, (G1, G2), (1 - k, k))
            worst = max(worst, abs(num - xi[k]) / abs(xi[k]))
            for i in range(2):
                gz = lambda a, b, i=i: (a if i == 0 else b) * partial_cooling_rates(mm, a, b, DD)[i]
                num = -mpmath.diff(gz, (G1, G2), (1 - k, k))
                worst = max(worst, abs(num - W[i][k]) / abs(W[i][k]))
    print(f"   max relative difference over 4 points x 6 coefficients: {mpmath.nstr(worst, 3)}")


def part_B(n=4_000_000):
    print(f"B. weak-form Monte Carlo, {n} samples per ordered pair, seed 2024 (value +- 1 s.e.; z = (MC - formula)/s.e.)")
    for name, mix in POINTS.items():
        g1, g2, D, _ = hss_point(mix)
        t = time.time()
        r = weak_form_monte_carlo(mix, g1, g2, D, n_samples=n, seed=2024)
        dt = time.time() - t
        xi = xi_coefficients(mix, g1, g2, D)
        xp = xi_coefficients_printed(mix, g1, g2, D)
        W = omega_matrix(mix, g1, g2, D)
        z1, z2 = partial_cooling_rates(mix, g1, g2, D)
        print(f"   {name}: gamma1={g1:.6f} Delta*={D:.6f}  ({dt:.1f} s)")
        for i, gz in enumerate((g1 * z1, g2 * z2)):
            v, e = r["gz"][i]
            print(f"     gamma_{i+1} zeta_{i+1}* (HSS: 0): MC {v:+.5f} +- {e:.5f}   formula {float(gz):+.2e}   z={(v-gz)/e:+.2f}")
        for k in range(2):
            v, e = r["xi"][0][k], r["xi"][1][k]
            print(f"     xi_{k+1}*: MC {v:+.5f} +- {e:.5f}   derived {float(xi[k]):+.5f} (z={(v-xi[k])/e:+.2f})"
                  f"   printed a8 {float(xp[k]):+.5f} (z={(v-xp[k])/e:+.1f})")
        for i in range(2):
            for k in range(2):
                v, e = r["omega"][0][i, k], r["omega"][1][i, k]
                print(f"     omega_{i+1}{k+1}*: MC {v:+.5f} +- {e:.5f}   derived {float(W[i][k]):+.5f}   z={(v-W[i][k])/e:+.2f}")


def part_C():
    print("C. zeta_U: (a7)-(a10) with derived xi vs linear response of the two-temperature dynamics")
    for name, mix in POINTS.items():
        g1, g2, D, gp = hss_point(mix)
        zl, slope, E = zeta_U_linear_response(mix, g1, D, dps=30)
        c = first_order_coefficients(mix, g1, g2, D, gp)
        zp = zeta_U(mix, g1, g2, D, gp, variant="printed")
        rm = relabel(mix)
        h2 = solve_hss(rm)
        gp2 = normal_solution(rm, h2).dgamma1_ddelta
        zd2 = zeta_U(rm, h2.gamma1, h2.gamma2, h2.delta_star, gp2)
        zp2 = zeta_U(rm, h2.gamma1, h2.gamma2, h2.delta_star, gp2, variant="printed")
        print(f"   {name}: dgamma1/dDelta* a11 {gp:+.12f}, slow eigenvector {float(slope):+.12f};"
              f" eigenvalues {float(E[0]):+.4f}, {float(E[1]):+.4f}")
        print(f"     xi*=({float(c['xi'][0]):+.6f},{float(c['xi'][1]):+.6f}) omega11*={float(c['omega'][0]):+.6f}"
              f" omega12*={float(c['omega'][1]):+.6f} Lambda1*={float(c['Lambda1']):+.6f}"
              f" varpi1*={float(c['varpi'][0]):+.6e}")
        print(f"     zeta_U derived {float(c['zeta_U']):+.12e}   linear response {float(zl):+.12e}"
              f"   rel diff {abs(float(c['zeta_U'] - zl) / float(zl)):.1e}")
        print(f"     relabelled: derived {float(zd2):+.12e};  printed a8: {float(zp):+.6e}, relabelled {float(zp2):+.6e}")


def part_D():
    print("D. limits")
    base = dict(mass_ratio=3.0, diameter_ratio=1.4, x1=0.4, alpha11=0.75, alpha22=0.85, alpha12=0.8)
    print("   mechanically equivalent (mass ratio 1, diameter ratio 1, alpha 0.8): ", end="")
    m0 = Mixture.common(1.0, 1.0, 0.4, 0.8)
    g1, g2, D, gp = hss_point(m0)
    print(f"gamma1={g1:.15f}, dgamma1/dDelta*={gp:.1e}, zeta_U={float(zeta_U(m0, g1, g2, D, gp)):.1e},"
          f" xi1 - (x1/x2) xi2 = {float(xi_coefficients(m0, g1, g2, D)[0] - 0.4/0.6*xi_coefficients(m0, g1, g2, D)[1]):.1e}")
    print("   approach to mechanical equivalence, m1/m2 = 1+e, sigma1/sigma2 = 1+e/2, alpha11 = 0.8+e/10:")
    for e in (0.2, 0.1, 0.05, 0.025):
        mix = Mixture(1 + e, 1 + e / 2, 0.4, 0.8 + e / 10, 0.8, 0.8)
        g1, g2, D, gp = hss_point(mix)
        z = float(zeta_U(mix, g1, g2, D, gp))
        print(f"     e={e:<6} zeta_U={z:+.6e}  zeta_U/e^2={z/e**2:+.6f}")
    print("   Delta* -> 0 along the HSS (all alpha = 1 - a, mass ratio 3, diameter ratio 1.4, x1 = 0.4):")
    for a in (0.1, 0.01, 0.001):
        mix = Mixture(3.0, 1.4, 0.4, 1 - a, 1 - a, 1 - a)
        g1, g2, D, gp = hss_point(mix)
        z = float(zeta_U(mix, g1, g2, D, gp))
        print(f"     1-alpha={a:<6} Delta*={D:.4e} gamma1={g1:.6f} dgamma1/dDelta*={gp:+.4e} zeta_U={z:+.4e}")


if __name__ == "__main__":
    part_A()
    part_C()
    part_D()
    part_B()
