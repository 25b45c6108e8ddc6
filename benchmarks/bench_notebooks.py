"""Benchmark: the library work of the slowest theory notebooks of the workflow (issue 15 item 2).

Each is timed (median over repeats, seconds) and printed with its ratio to a baseline measured
in the same run: one Maxwellian HSS chain, ``transport.coefficients`` on the stability scan's
1050 grid mixtures (so the ratios are comparable across machines and loads).

  stability scan   the four ``growth_scan`` calls of notebooks/table_stability_scan.ipynb
                   (config/config.yaml's grid and k), and the same four scans with LAPACK on
                   every M(k) (``stability._eigvals``, what growth_scan did before it screened
                   with characteristic-polynomial roots); their ratio is the screen's gain.
  table_smallk     modes_for_mixture + small_k_coefficients of notebooks/table_smallk.ipynb.
  precision (d=2)  with --precision: the mp checks of notebooks/precision_report.ipynb in d = 2
                   (the d = 3 notebook costs about 4 x the d = 2 one, 18.6 s against 4.6 s user
                   CPU in one loaded measurement, most of it the mpmath weak-form quadrature of
                   hp/collision_quadrature.py on 3^3 x 3^2 x 8 nodes; not timed here).

Run: .venv/bin/python benchmarks/bench_notebooks.py [--dim 2] [--repeats 3] [--precision]
Single core: OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 (set below before numpy loads).
"""
import argparse
import itertools
import os
import statistics
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np                                    # noqa: E402
import yaml                                           # noqa: E402

from deltamix import Mixture                           # noqa: E402
from deltamix import stability as st                  # noqa: E402
from deltamix.segregation import mixture_grid         # noqa: E402
from deltamix.transport import coefficients           # noqa: E402

REPO = Path(__file__).resolve().parents[1]
CASES = [(hf, v) for hf in ("paper", "sonine") for v in ("derived", "printed")]


def params(name):
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    return cfg["figures"][name]["params"]


def timed(fn, repeats):
    ts = []
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts), out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dim", type=int, default=2, choices=(2, 3))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--precision", action="store_true", help="also time the d = 2 precision checks")
    a = ap.parse_args()

    p = params("table_stability_scan")
    grid = np.array(list(itertools.product(p["mass_ratios"], p["diameter_ratios"], p["x1s"], p["alphas"]))).T
    mix = mixture_grid(dict(mass_ratio=grid[0], diameter_ratio=grid[1], x1=grid[2], alpha=grid[3]), dim=a.dim)
    k = np.linspace(p["k_max"] / p["n_k"], p["k_max"], p["n_k"])
    t_base, _ = timed(lambda: coefficients(mix, errors="mask"), a.repeats)
    print(f"d = {a.dim}; baseline: coefficients() on {grid.shape[1]} mixtures: {t_base:.3f} s")

    def rows(name, t):
        print(f"  {name:<44s} {t:8.3f} s   {t / t_base:8.1f} x baseline")

    co = {hf: coefficients(mix, heat_flux=hf, errors="mask") for hf in ("paper", "sonine")}
    t_scan, scans = timed(lambda: [st.growth_scan(mix, k, variant=v, coeffs=co[hf], tol=p["tol"])
                                   for hf, v in CASES], a.repeats)
    t_brute, brute = timed(lambda: [st._eigvals(k, *st._matrices_of(mix, co[hf], v)).real.max(axis=-1)
                                    for hf, v in CASES], 1)
    same = all(np.array_equal(r.max_growth, b.max(axis=-1)) for r, b in zip(scans, brute))
    rows("stability scan (4 growth_scan, screened)", t_scan)
    rows("stability scan, LAPACK on every M(k)", t_brute)
    print(f"  screen gain: {t_brute / t_scan:.1f} x; max_growth identical to the LAPACK scan: {same}")

    q = params("table_smallk")

    def smallk():
        m = Mixture.common(q["mass_ratio"], q["diameter_ratio"], q["x1"], q["alpha"], dim=a.dim)
        mm = st.modes_for_mixture(m, np.linspace(q["k_min"], q["k_max"], q["n_fit"]), variant="derived")
        c = mm.coefficients
        args = [np.asarray(v, float) for v in (m.mu, m.x1, float(a.dim), c.A, c.B, c.D, c.D_p, c.D_T,
                                               c.D_pp, c.L, c.lam, c.eta, c.zeta_U)]
        return [st.small_k_coefficients(*args, source=s) for s in ("derived", "printed", "appendix_b")]
    rows("table_smallk (modes + small-k coefficients)", timed(smallk, a.repeats)[0])

    if a.precision:
        from deltamix.hp import checks
        r = params("precision_report")
        t_hss, _ = timed(lambda: checks.check_hss_sample(r["n_hss"], r["seed"], dps=r["dps"], processes=1), 1)
        rows(f"precision: check_hss_sample ({r['n_hss']}, dps {r['dps']})", t_hss)
        t_der, _ = timed(lambda: checks.check_derivatives_sample(r["n_derivatives"], r["seed"] + 1, dps=30,
                                                                 trajectory=False, a16="jacobian"), 1)
        rows("precision: check_derivatives_sample", t_der)


if __name__ == "__main__":
    main()
