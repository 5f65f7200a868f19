"""The Python call's overhead on a plan: hppm.plan() timed from Python against the core's own time for the
same run (PlanResult.seconds) and against `hppm bench` (time to a verified path, same planner settings).

    PYTHONPATH=build/python python3 python/bench_overhead.py [--runs 2000] [--scenario case1] [--cli build/app/hppm]

A benchmark, not a test: run it on a quiet machine and note the load (uptime)."""

import argparse
import json
import os
import statistics
import subprocess
import time

import hppm


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=2000)
    ap.add_argument("--scenario", default="case1")
    ap.add_argument("--cli", default=os.path.join("build", "app", "hppm"))
    a = ap.parse_args()
    s = hppm.Scenario.builtin(a.scenario)
    for _ in range(50):  # warm-up
        hppm.plan(s, paper=True)
    wall, core = [], []
    for _ in range(a.runs):
        t0 = time.perf_counter()
        r = hppm.plan(s, paper=True)
        wall.append(time.perf_counter() - t0)
        core.append(r.seconds)
    assert r.ok
    w, c = statistics.median(wall), statistics.median(core)
    over = statistics.median([x - y for x, y in zip(wall, core)])
    print(f"{a.scenario} --paper, {a.runs} runs, {r.spheres} spheres")
    print(f"  python hppm.plan()      median {w * 1e3:.4f} ms (min {min(wall) * 1e3:.4f})")
    print(f"  core PlanResult.seconds median {c * 1e3:.4f} ms")
    print(f"  overhead (wall - core)  median {over * 1e6:.2f} us = {100 * over / c:.1f} % of the plan")
    if os.path.exists(a.cli):
        # hppm-plane is plan(paper=True)'s configuration: the plane tracker at the fixed radius 0.02.
        out = subprocess.run([a.cli, "bench", a.scenario, "--planner", "hppm-plane", "--repeat",
                              str(a.runs), "--json", "-"], capture_output=True, text=True, check=True).stdout
        doc = json.loads(out[out.index("{"):])
        row = doc["results"][0]
        b = row["time_to_verified_path_ms"]["median"]
        print(f"  hppm bench hppm-plane   median {b:.4f} ms ({row['steps']} spheres)")
        print(f"  python vs hppm bench    {100 * (w * 1e3 - b) / b:+.1f} %")
    print(f"  load: {open('/proc/loadavg').read().split()[:3]}")


if __name__ == "__main__":
    main()
