#!/usr/bin/python3
"""A sweep from Python: bvh8's largest leaf (leaf=1..16) at every ISA this CPU runs, over the
same million random rays, with the walk's counters, plotted. docs/python.md explains it.

    PYTHONPATH=build/python /usr/bin/python3 docs/python_sweep.py

SWEEP_LEVEL (default 7), SWEEP_RAYS (default 1,000,000) and SWEEP_OUT (default
bvh8_leaf_sweep.png) change what it does; the tests run it small.
"""
import os
import time

import matplotlib
import numpy as np

import sphereflake

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

level = int(os.environ.get("SWEEP_LEVEL", 7))
count = int(os.environ.get("SWEEP_RAYS", 1_000_000))
out = os.environ.get("SWEEP_OUT", "bvh8_leaf_sweep.png")

# Incoherent rays: from a ball of radius 3 through the flake's ball, seeded.
rng = np.random.default_rng(9)
origins = rng.normal(size=(count, 3))
origins *= 3.0 / np.linalg.norm(origins, axis=1, keepdims=True)
directions = rng.uniform(-1.5, 1.5, size=(count, 3)) - origins
directions /= np.linalg.norm(directions, axis=1, keepdims=True)



def seconds(backend):
    """One closest-hit pass over every ray, wall time."""
    start = time.perf_counter()
    backend.intersect(origins, directions)
    return time.perf_counter() - start


leaves = (1, 2, 4, 8, 16)
fig, (speed, work) = plt.subplots(1, 2, figsize=(10, 4))
for isa in ("sse2", "avx2", "avx512"):
    rates, tests = [], []
    for leaf in leaves:
        try:
            backend = sphereflake.Backend(f"bvh8:leaf={leaf},isa={isa}", level)
        except ValueError as e:  # an ISA this CPU lacks
            print(f"isa={isa}: {e}")
            break
        best = min(seconds(backend) for _ in range(3))
        c = backend.count(origins, directions)
        rates.append(count / best / 1e6)
        tests.append((c["bound_tests"] + c["sphere_tests"]) / c["rays"])
        print(f"bvh8:leaf={leaf},isa={isa}: {rates[-1]:.2f} Mrays/s, "
              f"{tests[-1]:.1f} tests per ray")
    if rates:
        speed.plot(leaves[:len(rates)], rates, marker="o", label=isa)
        work.plot(leaves[:len(tests)], tests, marker="o", label=isa)
for ax, label in ((speed, "Mrays/s (best of 3)"), (work, "bound + sphere tests per ray")):
    ax.set_xscale("log", base=2)
    ax.set_xticks(leaves, [str(leaf) for leaf in leaves])
    ax.set_xlabel("bvh8 leaf= (largest leaf)")
    ax.set_ylabel(label)
    ax.grid(True, alpha=0.3)
    ax.legend()
fig.suptitle(f"bvh8 at level {level}, {count:,} random rays, all threads")
fig.tight_layout()
fig.savefig(out, dpi=90)
print(f"wrote {out}")
