#!/usr/bin/env python
"""Make the committed DSMC reference run that the CI-sized runs of notebooks/fig_dsmc_hss.ipynb
and notebooks/table_dsmc.ipynb are checked against.

    cd /work/main && PYTHONPATH=lib .venv/bin/python figures/data/dsmc_reference/make_reference.py

Runs the `reference` parameter set of the `fig_dsmc_hss` entry of config/config.yaml, point by
point exactly as the notebook does (same mixtures, seeds seed + 1000 * index + round(1000 alpha),
same cache files in results/dsmc/, so a later `--config dsmc_set=reference` run of the notebook
loads them instead of rerunning), and writes one JSON file per (mixture, alpha) point here with
deltamix.dsmc.save_result (atomic), the time series dropped (means, standard errors, replica
values, parameters and collision counts are kept).
"""
import dataclasses
import sys
import time
from pathlib import Path

import yaml

from deltamix.dsmc import run_point, save_result

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[2]


def main():
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    p = config["figures"]["fig_dsmc_hss"]["param_sets"]["reference"]
    cache_dir = REPO / "results" / "dsmc"
    t0 = time.process_time(), time.perf_counter()
    for index, (label, spec) in enumerate(p["mixtures"].items()):
        for alpha in p["alphas"]:
            t = time.perf_counter()
            _, res = run_point(label, index, spec, alpha, dim=p["dim"], n_particles=p["n_particles"],
                               n_collisions_per_particle=p["n_collisions_per_particle"],
                               n_replicas=p["n_replicas"], seed=p["seed"], n_workers=p["n_workers"],
                               cache_dir=cache_dir)
            slim = dataclasses.replace(res, time_series={})
            out = save_result(slim, HERE / f"{label}_alpha{alpha:g}.json")
            print(f"{label} alpha={alpha:g}: T1/T2 = {res.T1_over_T2:.6f}({res.err('T1_over_T2'):.1g}) "
                  f"Delta* = {res.delta_star:.6f}({res.err('delta_star'):.1g}) "
                  f"{time.perf_counter() - t:.1f} s -> {Path(out).name}", flush=True)
    print(f"total: {time.process_time() - t0[0]:.0f} s CPU, {time.perf_counter() - t0[1]:.0f} s wall")


if __name__ == "__main__":
    sys.exit(main())
