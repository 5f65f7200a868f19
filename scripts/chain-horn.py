#!/usr/bin/env python3
"""Writes resources/scenarios/chain-horn-N.json: OMPL's planar kinematic-chain benchmark, the "horn".

The facts come from OMPL's demos/KinematicChainBenchmark.cpp (Bryant Gipson, Mark Moll; Rice University,
BSD licence): createHornEnvironment(N, ln N / N) and its main(). N links of length 1/N chained from the
origin; two walls of N - 1 zero-thickness segments, the outer starting at (1/N, -eps), the inner at
(1/N, +eps), eps = ln N / N, each segment turned pi/N further than the last, the outer's of length
(1 + pi eps) / N and the inner's (1 - pi eps) / N. Start [0, pi/N, ..., pi/N] and goal [pi - 0.001, 0, ..., 0]
in OMPL's relative joint angles; hppm's are absolute (link i's angle is the sum of the first i + 1). OMPL's
validity checker also tests a 0.001-long stub beyond the tip, collinear with the last link: here it is part
of the last link (length 1/N + 0.001). OMPL's checker also refuses self-intersecting chains: here
arm.self_collision is on (links that share no joint may not touch). tests/core/tst_shapes.cpp
(chainHorn_isOmplsBenchmark) rebuilds the scene from these facts and compares.

Usage: scripts/chain-horn.py N [N ...]   (run from the repository root)
"""
import json
import math
import sys


def horn(n):
    eps = math.log(n) / n
    w = 1.0 / n
    walls = []
    for name, y0, scale in (("outer", -eps, w * (1 + math.pi * eps)), ("inner", eps, w * (1 - math.pi * eps))):
        x, y, th = w, y0, 0.0
        for i in range(n - 1):
            th += math.pi / n
            xn, yn = x + math.cos(th) * scale, y + math.sin(th) * scale
            walls.append({"name": "%s%d" % (name, i + 1), "shape": "wall", "ends": [[x, y], [xn, yn]],
                          "thickness": 0.0, "repulsion": 0.0})
            x, y = xn, yn
    links = [{"name": "L%d" % (i + 1), "length": w} for i in range(n)]
    links[-1]["length"] = w + 0.001
    rel_start = [0.0] + [math.pi / n] * (n - 1)
    rel_goal = [math.pi - 0.001] + [0.0] * (n - 1)
    absolute = lambda rel: [sum(rel[: i + 1]) for i in range(n)]
    return {
        "format": "hppm-scenario",
        "version": 1,
        "name": "OMPL kinematic chain, horn, %d links" % n,
        "description": (
            "OMPL's planar kinematic-chain benchmark (demos/KinematicChainBenchmark.cpp, Gipson and Moll, Rice "
            "University): %d links of length 1/%d curled inside a horn of two walls of %d zero-thickness "
            "pieces each (eps = ln N / N = %.6g), to be pulled out and laid straight along the negative x "
            "axis. OMPL's 0.001 tip stub is part of the last link. As in OMPL's demo the chain may not cross "
            "itself (arm.self_collision)."
            % (n, n, n - 1, eps)),
        "arm": {"base": [0.0, 0.0], "links": links, "self_collision": True},
        "start": absolute(rel_start),
        "goal": absolute(rel_goal),
        "via": [],
        "obstacles": walls,
        "planner": {"points_per_link": 1, "sphere_radius": 0.02, "safety_margin": 0.0, "max_steps": 20000},
    }


def main():
    for arg in sys.argv[1:]:
        n = int(arg)
        with open("resources/scenarios/chain-horn-%d.json" % n, "w") as f:
            json.dump(horn(n), f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    main()
