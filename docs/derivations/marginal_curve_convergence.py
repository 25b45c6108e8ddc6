"""How far the corrected figures' marginal curves (N = 4 in d = 2, N = 3 in d = 3; config entries
fig_g0_sonine, fig3_sonine, fig4_sonine) are from the converged ones (docs/what_converges.md Sec. 4).

At a few points of each figure's x axis the marginal mass ratio m1/m2 (the zero of the sign-carrying
indicator of Lambda, ``segregation.segregation_indicator``) is found with the paper's (a1)-(a3), with the
figure's order-N Galerkin (fast path) and with the converged Galerkin (``sonine_order="converged"``, quadrature path:
Aitken on N = 5..8), by a batched secant iteration in ln(m1/m2) started from a bracket of +-3 % around the
order-4 root (the indicator is monotone in m1/m2 there); printed with the final residual. The paper's
root is searched in m1/m2 = 0.5-1.5 (Fig. figg0: 0.1-10) and is blank where there is none.

Run:  PYTHONPATH=lib .venv/bin/python docs/derivations/marginal_curve_convergence.py [--dim 3 --order 3]
(a few CPU minutes in d = 2, about ten in d = 3)
"""
from __future__ import annotations

import argparse

import numpy as np
from scipy.optimize import brentq

from deltamix import Mixture
from deltamix.segregation import segregation_indicator
from deltamix.transport import coefficients

#: figure -> (g*, the swept x, points x, mixture at (x, m))
FIGURES = {
    "fig_g0": (0.0, "sigma1/sigma2", [1.75, 2.5, 4.0],
               lambda x, m, d: Mixture(m, x, 0.5, 0.5, 0.5, 0.5, dim=d)),
    "fig3": (-np.inf, "alpha11", [0.1, 0.55, 1.0],
             lambda x, m, d: Mixture(m, 2.0, 0.5, x, 0.9, 0.5 * (x + 0.9), dim=d)),
    "fig4": (-2.0, "alpha", [0.1, 0.55, 1.0],
             lambda x, m, d: Mixture(m, 2.0, 0.5, x, x, x, dim=d)),
}


def indicator(mix, g, **opts):
    return np.asarray(segregation_indicator(mix, g, coeffs=coefficients(mix, **opts)), float)


def root_scalar(make, x, g, lo, hi, **opts):
    """The zero in [lo, hi], or NaN where the indicator keeps its sign there."""
    fn = lambda u: float(indicator(make(x, np.exp(u)), g, **opts))
    if np.sign(fn(np.log(lo))) == np.sign(fn(np.log(hi))):
        return float("nan")
    return float(np.exp(brentq(fn, np.log(lo), np.log(hi), xtol=1e-10)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dim", type=int, default=2)
    ap.add_argument("--order", type=int, default=4)
    a = ap.parse_args()
    rows = []
    for name, (g, xname, xs, make_d) in FIGURES.items():
        make = lambda x, m, make_d=make_d: make_d(x, m, a.dim)
        for x in xs:
            lo, hi = (0.5, 1.5) if name != "fig_g0" else (0.1, 10.0)    # fig_g0: (a2)'s curve is far from 1
            rows.append((name, g, xname, x, make, root_scalar(make, x, g, lo, hi),
                         root_scalar(make, x, g, 0.5, 1.5, sonine_order=a.order, sonine_path="fast")))
    # converged: batched secant in u = ln m from the order-N root -+ 3 %
    u0 = np.array([np.log(r[6]) - 0.03 for r in rows])
    u1 = np.array([np.log(r[6]) + 0.03 for r in rows])

    def f(u):
        out = np.empty(len(rows))
        for g in {r[1] for r in rows}:
            idx = [i for i, r in enumerate(rows) if r[1] == g]
            mixes = [rows[i][4](rows[i][3], np.exp(u[i])) for i in idx]
            mix = Mixture(*(np.array([getattr(m, k) for m in mixes], float) for k in
                            ("mass_ratio", "diameter_ratio", "x1", "alpha11", "alpha22", "alpha12")), dim=a.dim)
            out[idx] = indicator(mix, g, sonine_order="converged")
        return out

    f0, f1 = f(u0), f(u1)
    for _ in range(3):
        u2 = u1 - f1 * (u1 - u0) / (f1 - f0)
        u0, f0, u1 = u1, f1, u2
        f1 = f(u1)
    print(f"d = {a.dim}")
    print(f"| figure | x | m1/m2 at Lambda = 0: paper (a1)-(a3) | order {a.order} | converged | converged/order {a.order} - 1 | residual |")
    print("|---|---|---|---|---|---|---|")
    for r, u, res in zip(rows, u1, f1):
        name, g, xname, x, _, mp, m4 = r
        mc = float(np.exp(u))
        print(f"| {name} | {xname} = {x:g} | {mp:.5f} | {m4:.5f} | {mc:.5f} | {mc / m4 - 1:+.2e} | {res:.1e} |")


if __name__ == "__main__":
    main()
