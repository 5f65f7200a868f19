"""A parameter sweep from Python: scale the repulsion of two obstacles over a log grid, plan every cell with
the default planner and with the paper's fixed radius, and draw each plan's outcome as a map.

    PYTHONPATH=build/python python3 python/examples/sweep_repulsion.py case1 sweep-case1.png
    PYTHONPATH=build/python python3 python/examples/sweep_repulsion.py case2 sweep-case2.png --size 16

The plans run on a thread pool: hppm.plan releases the GIL, so the threads plan in parallel.
"""

import argparse
import concurrent.futures as cf
import os

import matplotlib

matplotlib.use("Agg")  # a file, no window
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap

import hppm

# Every status plan() can end with, in the order of the map's legend (reached_goal first).
STATUSES = [
    "reached_goal",
    "other_root",
    "returned_below_zero",
    "diverged",
    "corrector_failed",
    "max_steps",
    "unsafe",
    "cancelled",
]
COLOURS = ["#2a9d8f", "#e9c46a", "#f4a261", "#e76f51", "#9b2226", "#6d597a", "#000000", "#bbbbbb"]


def sweep(scenario, first, second, factors, paper, workers):
    """Plans the scenario with obstacle `first`'s repulsion scaled by factors[j] and `second`'s by factors[i];
    returns (status index, spheres) grids, row i = second's factor, column j = first's."""
    base = scenario.obstacles

    def cell(i, j):
        obstacles = scenario.obstacles  # copies: edit them and assign the list back
        obstacles[first].repulsion = base[first].repulsion * factors[j]
        obstacles[second].repulsion = base[second].repulsion * factors[i]
        s = scenario.copy()
        s.obstacles = obstacles
        r = hppm.plan(s, paper=paper, time_limit=10.0)
        return i, j, STATUSES.index(r.status), r.spheres if r.ok else 0

    n = len(factors)
    status = np.zeros((n, n), dtype=int)
    spheres = np.zeros((n, n), dtype=int)
    with cf.ThreadPoolExecutor(max_workers=workers) as pool:
        for i, j, k, m in pool.map(lambda ij: cell(*ij), [(i, j) for i in range(n) for j in range(n)]):
            status[i, j], spheres[i, j] = k, m
    return status, spheres


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenario", nargs="?", default="case1", help="a built-in name or a scenario file")
    ap.add_argument("out", nargs="?", default="sweep.png", help="the picture to write")
    ap.add_argument("--obstacles", default="0,1", help="the two obstacles whose repulsion is scaled (i,j)")
    ap.add_argument("--size", type=int, default=24, help="grid cells per axis")
    ap.add_argument("--range", type=float, default=10.0, help="factors from 1/R to R (log spaced)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    a = ap.parse_args()

    s = hppm.Scenario.load(a.scenario)
    first, second = (int(t) for t in a.obstacles.split(","))
    names = [o.name or f"obstacle {k}" for k, o in enumerate(s.obstacles)]
    factors = np.geomspace(1.0 / a.range, a.range, a.size)

    fig, axes = plt.subplots(1, 2, figsize=(12, 5.4), sharey=True)
    cmap = ListedColormap(COLOURS)
    extent = (np.log10(factors[0]), np.log10(factors[-1])) * 2
    for ax, paper in zip(axes, (False, True)):
        status, spheres = sweep(s, first, second, factors, paper, a.workers)
        reached = status == 0
        mode = "paper (fixed radius)" if paper else "default (adaptive radius)"
        counts = {STATUSES[k]: int(np.sum(status == k)) for k in np.unique(status)}
        print(f"{s.name}, {mode}: {int(reached.sum())} of {status.size} reached the goal; {counts}; "
              f"spheres median {np.median(spheres[reached]) if reached.any() else 0:.0f}")
        ax.imshow(status, origin="lower", extent=extent, cmap=cmap, vmin=-0.5, vmax=len(STATUSES) - 0.5,
                  interpolation="nearest")
        ax.plot(0, 0, "w+", ms=12, mew=2)  # the scenario's own values
        ax.set_title(f"{mode}: {int(reached.sum())}/{status.size} reach the goal")
        ax.set_xlabel(f"log10 of the factor on {names[first]}'s repulsion ({s.obstacles[first].repulsion:g})")
    axes[0].set_ylabel(f"log10 of the factor on {names[second]}'s repulsion ({s.obstacles[second].repulsion:g})")
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in COLOURS]
    fig.legend(handles, STATUSES, loc="lower center", ncol=len(STATUSES), fontsize=8, frameon=False)
    fig.suptitle(f"{s.name}: the outcome of a plan against two obstacles' repulsion (+ = the scenario's values)")
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    fig.savefig(a.out, dpi=80)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
