"""Benchmark: the order-N Sonine Galerkin (deltamix.sonine, docs/sonine_galerkin.md) against the
paper's chain, in the same run.

Prints mixtures per second of (a) the paper's vectorised chain ``transport.coefficients(mix)``,
(b) ``transport.coefficients(mix, sonine_order=N)`` (quadrature path, on the first --n-quad
mixtures) and (c) the same with ``sonine_path="fast"`` (precomputed tables; their one-off
precomputation time is printed separately) for each N given, on the same random mixtures
(d = 2 by default), the ratios to (a), and the largest relative difference fast vs quadrature of
the seven coefficients. Medians over repeats. Single core (OMP/BLAS
threads set to 1 before numpy loads). Numbers measured on a loaded machine are only meaningful
as ratios; the fast path is also timed in CPU time (time.process_time: the time on one core,
not counting the waits for it), with the paper's chain timed the same way.
Run: .venv/bin/python benchmarks/bench_sonine.py [--n 2000] [--n-quad 200] [--orders 1,2,4] [--dim 2] [--repeats 3]
"""
import argparse
import os
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np                                   # noqa: E402

from deltamix import Mixture                          # noqa: E402
from deltamix.transport import coefficients          # noqa: E402


def random_mixtures(n, dim, seed=2024):
    rng = np.random.default_rng(seed)
    a11, a22 = rng.uniform(0.1, 1, n), rng.uniform(0.1, 1, n)
    return Mixture(10 ** rng.uniform(-1, 1, n), 10 ** rng.uniform(-1, 1, n), rng.uniform(0.05, 0.95, n),
                   a11, a22, 0.5 * (a11 + a22), dim=dim)


def timed(fn, repeats, clock=time.perf_counter):
    ts = []
    for _ in range(repeats):
        t0 = clock()
        fn()
        ts.append(clock() - t0)
    return statistics.median(ts)


def cpu_timed(fn, repeats):
    """Median CPU time of this (single-threaded) process: the time on one core, which on a shared
    machine does not count the time the process waited for it."""
    return timed(fn, repeats, clock=time.process_time)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--orders", default="1,2,4")
    ap.add_argument("--dim", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--n-quad", type=int, default=200)
    a = ap.parse_args()
    mix = random_mixtures(a.n, a.dim)
    t_paper = timed(lambda: coefficients(mix, errors="mask"), a.repeats)
    tc_paper = cpu_timed(lambda: coefficients(mix, errors="mask"), a.repeats)
    print(f"d = {a.dim}, {a.n} mixtures, median of {a.repeats}")
    print(f"paper chain (a1)-(a6), (a5):   {a.n / t_paper:12.0f} mixtures/s")
    from deltamix.sonine import SONINE_KEYS
    from deltamix.sonine.fast import fourier_tables
    sub = mix.at(slice(0, a.n_quad))
    for N in (int(v) for v in a.orders.split(",")):
        t = timed(lambda: coefficients(sub, errors="mask", sonine_order=N), max(1, a.repeats - 2))
        print(f"sonine_order = {N}, quadrature: {a.n_quad / t:12.1f} mixtures/s   ratio {t_paper / a.n * a.n_quad / t:.2e}")
        t0 = time.perf_counter()
        for kind in ("vector", "tensor"):
            fourier_tables(kind, a.dim, N)
        t_pre = time.perf_counter() - t0
        t = timed(lambda: coefficients(mix, errors="mask", sonine_order=N, sonine_path="fast"), a.repeats)
        print(f"sonine_order = {N}, fast:       {a.n / t:12.1f} mixtures/s   ratio {t_paper / t:.2e}"
              f"   (tables precomputed once in {t_pre:.1f} s)")
        tc = cpu_timed(lambda: coefficients(mix, errors="mask", sonine_order=N, sonine_path="fast"), a.repeats)
        print(f"   CPU time: fast {a.n / tc:12.1f} mixtures/s, paper chain {a.n / tc_paper:12.1f} mixtures/s, "
              f"ratio {tc_paper / tc:.2e}")
        q = coefficients(sub, errors="mask", sonine_order=N)
        f = coefficients(sub, errors="mask", sonine_order=N, sonine_path="fast")
        rel = max(float(np.nanmax(np.abs(getattr(f, k) - getattr(q, k)) / np.abs(getattr(q, k)))) for k in SONINE_KEYS)
        print(f"   fast vs quadrature, largest relative difference over the {a.n_quad} mixtures: {rel:.1e}")

if __name__ == "__main__":
    main()
