"""Benchmark: the Sonine-corrected HSS (docs/sonine_hss.md) against the Maxwellian HSS and the
Maxwellian chain, on the same random mixtures, in the same run.

Prints mixtures per second (median over repeats) for (a) solve_hss(hss="maxwellian"),
(b) solve_hss(hss="sonine") (linear truncation), (c) coefficients() (the whole Maxwellian chain),
and the ratios (b)/(a), (b)/(c). Single core (OMP/OpenBLAS threads = 1; run it under
``taskset -c 0``). Rates from the process's CPU time (time.process_time), which a machine shared
with other jobs disturbs far less than wall time; the ratios are the measurement that counts.
Issue 16's target: (b) >= 1e5 mixtures/s.
Run: .venv/bin/python benchmarks/bench_sonine_hss.py [--n 100000] [--repeats 3]
"""
import argparse
import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np                                   # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_chain import random_mixtures              # noqa: E402
from deltamix.steady_state import solve_hss           # noqa: E402
from deltamix.transport import coefficients           # noqa: E402


def rate(fn, mix, repeats):
    ts = []
    for _ in range(repeats):
        t = time.process_time()
        fn(mix)
        ts.append(time.process_time() - t)
    return mix.x1.size / statistics.median(ts)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args()
    mix = random_mixtures(a.n)
    s = solve_hss(mix, hss="sonine", errors="mask")
    print(f"{a.n} random mixtures; Sonine HSS failed at {int(np.isnan(s.delta_star).sum())}")
    rm = rate(lambda m: solve_hss(m, errors="mask"), mix, a.repeats)
    rs = rate(lambda m: solve_hss(m, hss="sonine", errors="mask"), mix, a.repeats)
    rc = rate(lambda m: coefficients(m, errors="mask"), mix, a.repeats)
    print(f"maxwellian HSS   {rm:12.0f} mixtures/s")
    print(f"sonine HSS       {rs:12.0f} mixtures/s   ratio to maxwellian HSS {rs / rm:.3f}")
    print(f"maxwellian chain {rc:12.0f} mixtures/s   sonine HSS / chain {rs / rc:.3f}")


if __name__ == "__main__":
    main()
