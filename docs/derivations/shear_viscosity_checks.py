"""Numbers quoted in docs/shear_viscosity.md: closed-form tau_ij* (deltamix.viscosity) against the
direct weak-form quadrature (deltamix.hp.collision_quadrature), and Eq. (1.29.2) against the same
quadrature.  Run:  PYTHONPATH=lib python docs/derivations/shear_viscosity_checks.py
"""
import random
import time

import mpmath

from deltamix.cooling import partial_cooling_rates
from deltamix.hp import collision_quadrature as Q
from deltamix.parameters import Mixture
from deltamix.viscosity import shear_collision_frequencies, shear_viscosity


def digits(a, b):
    e = abs(a - b) / max(abs(b), mpmath.mpf(10) ** -mpmath.mp.dps)
    return float(-mpmath.log10(e)) if e > 0 else float(mpmath.mp.dps)


def case(rng, dim, dps, **kw):
    with mpmath.workdps(dps):
        f = lambda lo, hi: mpmath.mpf(f"{rng.uniform(lo, hi):.3f}")
        mix = Mixture(f(0.2, 5), f(0.4, 2.5), f(0.1, 0.9), f(0.3, 1), f(0.3, 1), f(0.3, 1), dim=dim)
        g1, g2, D = f(0.4, 1.8), f(0.4, 1.8), f(0.05, 1.2)
        t0 = time.time()
        tq = Q.shear_collision_frequencies_quadrature(mix, g1, g2, D, **kw)
        zq = Q.partial_cooling_rates_quadrature(mix, g1, g2, D, **kw)
        el = time.time() - t0
        tc = shear_collision_frequencies(mix, g1, g2, D)
        zc = partial_cooling_rates(mix, g1, g2, D)
        dt = min(digits(a, b) for a, b in zip(tq, tc))
        dz = min(digits(a, b) for a, b in zip(zq, zc))
        p = {k: float(getattr(mix, k)) for k in ("mass_ratio", "diameter_ratio", "x1", "alpha11", "alpha22", "alpha12")}
        print(f"d={dim} dps={dps} {p} gamma1={float(g1)} gamma2={float(g2)} Delta*={float(D)}")
        print(f"   tau* = {[mpmath.nstr(t, 12) for t in tc]}  eta* = {mpmath.nstr(shear_viscosity(mix, g1, g2, D), 12)}")
        print(f"   min digits tau (closed vs quadrature) = {dt:.1f};  zeta_i (1.29.2 vs quadrature) = {dz:.1f};  {el:.1f} s")


if __name__ == "__main__":
    rng = random.Random(2026)
    for _ in range(3):
        case(rng, 2, 30)
    case(rng, 3, 20)
    case(rng, 4, 16, n_hermite=3, n_g1=5)
