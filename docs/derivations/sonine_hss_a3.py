"""The sixth cumulant a3 of each species in the homogeneous DSMC (docs/findings.md entries 28, 32).

The engine records <V^2>_i and <V^4>_i per sample, not <V^6>_i. This script is a separate
measurement: it runs the same numba kernel (deltamix.dsmc._homogeneous_kernels.run2d, one sample
per call) from the engine's own set-up and start (``homogeneous._setup``,
``initial_velocities``), with its own seed (not the committed reference runs' sequence), and takes
after every sample the peculiar-velocity moments w^2, w^4, w^6 of each species. With
c^2 = m w^2/(2 T_i) and f_i = f_iM [1 + a2 S2 + a3 S3] (S_k the Sonine polynomials in d dimensions),
<c^4>/<c^4>_M = 1 + a2 and <c^6>/<c^6>_M = 1 + 3 a2 - a3, so

    a2 = d <w^4>/((d + 2) <w^2>^2) - 1,     a3 = 1 + 3 a2 - d^2 <w^6>/((d + 2)(d + 4) <w^2>^3)

(time averages of the moments over the production part of one replica, then the ratios;
standard errors from the independent replicas). Default: mixture (a) of Fig. 1 (x1 = 0.5,
sigma1/sigma2 = 2, m1/m2 = 4) at alpha = 0.5, d = 2, N = 10^4, 16 replicas of 1000 collisions
per particle (as the committed reference point), seed 880016.

Run:  PYTHONPATH=lib python docs/derivations/sonine_hss_a3.py [--replicas 16] [--coll 1000]
"""
from __future__ import annotations

import argparse
import math

import numpy as np

from deltamix.dsmc import _homogeneous_kernels as K
from deltamix.dsmc import homogeneous as H
from deltamix.dsmc import statistics as st


def moments(v, N1, masses):
    """(<w^2>, <w^4>, <w^6>) of species 1 and 2, w the velocity relative to the mass-weighted mean."""
    m = np.where(np.arange(v.shape[0]) < N1, masses[0], masses[1])
    U = (m[:, None] * v).sum(0) / m.sum()
    w2 = ((v - U) ** 2).sum(1)
    return [(w2[sl].mean(), (w2[sl] ** 2).mean(), (w2[sl] ** 3).mean()) for sl in (slice(0, N1), slice(N1, None))]


def replica(p, s, seedseq):
    ss_init, ss_dyn = seedseq.spawn(2)
    v = H.initial_velocities(ss_init.generate_state(4, np.uint64), s, p["initial"])
    rng = ss_dyn.generate_state(4, np.uint64)
    state = np.zeros(6)
    out = np.zeros((1, K.N_COLS))
    acc = np.zeros((2, 3))
    S = s["n_relax"] + s["n_prod"]
    for i in range(S):
        K.run2d(v, s["N1"], s["masses"], s["alphas"], s["delta"], s["pref"], 1, s["coll_per_sample"], rng, state, out)
        if i >= s["n_relax"]:
            acc += np.array(moments(v, s["N1"], s["masses"]))
    acc /= s["n_prod"]
    d = s["d"]
    res = {}
    for k, (m2, m4, m6) in enumerate(acc, start=1):
        a2 = d * m4 / ((d + 2) * m2 * m2) - 1
        res[f"a2_{k}"] = a2
        res[f"a3_{k}"] = 1 + 3 * a2 - d * d * m6 / ((d + 2) * (d + 4) * m2**3)
    T1, T2 = s["masses"][0] * acc[0, 0] / d, s["masses"][1] * acc[1, 0] / d
    res["T1_over_T2"] = T1 / T2
    return res


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--replicas", type=int, default=16)
    ap.add_argument("--coll", type=float, default=1000.0)
    ap.add_argument("--n", type=int, default=10_000)
    ap.add_argument("--alpha", type=float, default=0.5)
    ap.add_argument("--seed", type=int, default=880016)
    a = ap.parse_args()
    p, _ = H.canonical(4.0, 2.0, 0.5, a.alpha, a.alpha, a.alpha, dim=2, n_particles=a.n,
                       n_collisions_per_particle=a.coll, n_replicas=a.replicas, seed=a.seed)
    s = H._setup(p)
    reps = [replica(p, s, c) for c in np.random.SeedSequence(p["seed"]).spawn(p["n_replicas"])]
    print(f"mixture (a), alpha = {a.alpha}, d = 2, N = {a.n}, {a.replicas} replicas x {a.coll:g} "
          f"collisions per particle (relaxation {s['relax']:.0f}), seed {a.seed}")
    for q in ("T1_over_T2", "a2_1", "a2_2", "a3_1", "a3_2"):
        x = np.array([r[q] for r in reps])
        print(f"  {q:11s} {st.mean(x):+.5f} +- {x.std(ddof=1) / math.sqrt(len(x)):.5f}")


if __name__ == "__main__":
    main()
