#!/usr/bin/env python3
"""A held-out suite for the first-path bench (issue #21): user-like scenes from a generator that is not the
repository's (not tune/Suite.cpp's families), written after the tuner was changed and never used to choose its
settings. 3-7 links of uneven lengths and a reach of 2-5 units, 2-5 circles and superellipses (exponent 2, 4
or 6, aspect up to 1:2.5) on the arm along its straight joint motion; a scene is kept only when that straight
motion is blocked (`hppm verify`) and OMPL RRTConnect finds a verified path within 10 s (`hppm bench
--planner ompl:RRTConnect`), so "solvable" is decided by OMPL.

    python3 gen.py HPPM OUTDIR [COUNT] [SEED]
"""
import json, math, os, random, subprocess, sys, tempfile

hppm, out = sys.argv[1], sys.argv[2]
count = int(sys.argv[3]) if len(sys.argv) > 3 else 15
rng = random.Random(int(sys.argv[4]) if len(sys.argv) > 4 else 2112)


def link_ends(base, lengths, w):
    pts, p = [], base
    for L, a in zip(lengths, w):
        q = (p[0] + L * math.cos(a), p[1] + L * math.sin(a))
        pts.append((p, q))
        p = q
    return pts


def seg_dist(p, a, b):
    ab = (b[0] - a[0], b[1] - a[1])
    t = ((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / max(1e-300, ab[0] ** 2 + ab[1] ** 2)
    t = min(1.0, max(0.0, t))
    return math.hypot(p[0] - a[0] - t * ab[0], p[1] - a[1] - t * ab[1])


def boundary(o, k=256):
    c = o["center"]
    if o["shape"] == "circle":
        r = o["radius"]
        return [(c[0] + r * math.cos(2 * math.pi * i / k), c[1] + r * math.sin(2 * math.pi * i / k)) for i in range(k)]
    a, b = o["semi_axes"]
    e = o["exponent"]
    pts = []
    for i in range(k):
        t = 2 * math.pi * i / k
        ct, st = math.cos(t), math.sin(t)
        pts.append((c[0] + a * math.copysign(abs(ct) ** (2 / e), ct), c[1] + b * math.copysign(abs(st) ** (2 / e), st)))
    return pts


def clearance(segs, o):
    """Approximate distance from the arm to the obstacle (negative-ish when a link enters it)."""
    c = o["center"]
    if o["shape"] == "circle":
        return min(seg_dist(c, a, b) for a, b in segs) - o["radius"]
    # Superellipse: inside test along each link, else distance to a dense boundary.
    a_, b_ = o["semi_axes"]
    e = o["exponent"]
    for a, b in segs:
        for i in range(41):
            x = a[0] + (b[0] - a[0]) * i / 40 - c[0]
            y = a[1] + (b[1] - a[1]) * i / 40 - c[1]
            if abs(x / a_) ** e + abs(y / b_) ** e < 1:
                return -1.0
    bd = boundary(o)
    return min(seg_dist(p, a, b) for p in bd for a, b in segs)


def candidate(idx):
    n = rng.randint(3, 7)
    raw = [rng.uniform(0.5, 1.5) for _ in range(n)]
    reach = rng.uniform(2.0, 5.0)
    lengths = [reach * x / sum(raw) for x in raw]
    base = (rng.uniform(-1, 1), rng.uniform(-1, 1))
    start, a = [], rng.uniform(-math.pi, math.pi)
    for _ in range(n):
        start.append(a)
        a += rng.uniform(-1.0, 1.0)
    goal = [w + rng.uniform(-1.4, 1.4) for w in start]
    m = rng.randint(2, 5)
    obstacles = []
    for _ in range(300):
        if len(obstacles) >= m:
            break
        tau = rng.uniform(0.15, 0.85)
        segs = link_ends(base, lengths, [s + tau * (g - s) for s, g in zip(start, goal)])
        t = rng.randrange(n)
        u = rng.uniform(0.25, 1.0)
        (p0, p1) = segs[t]
        size = reach * rng.uniform(0.02, 0.08)
        ang = rng.uniform(-math.pi, math.pi)
        off = rng.uniform(0, 1) * size
        c = [p0[0] + u * (p1[0] - p0[0]) + off * math.cos(ang), p0[1] + u * (p1[1] - p0[1]) + off * math.sin(ang)]
        name = "H%d" % (len(obstacles) + 1)
        if rng.random() < 0.5:
            o = {"name": name, "shape": "circle", "center": c, "radius": size, "repulsion": 0.01}
        else:
            asp = rng.uniform(0.4, 2.5)
            o = {"name": name, "shape": "superellipse", "center": c, "semi_axes": [size * math.sqrt(asp), size / math.sqrt(asp)],
                 "exponent": rng.choice([2, 4, 6]), "repulsion": 0.01}
        gap = 0.01 * reach
        if clearance(link_ends(base, lengths, start), o) <= gap or clearance(link_ends(base, lengths, goal), o) <= gap:
            continue
        obstacles.append(o)
    if len(obstacles) < 2:
        return None
    return {"format": "hppm-scenario", "version": 1, "name": "heldout-%02d" % idx,
            "description": "held-out first-path suite (docs/bench-results/heldout/gen.py)",
            "arm": {"base": list(base), "links": [{"name": "L%d" % (i + 1), "length": L} for i, L in enumerate(lengths)]},
            "start": start, "goal": goal, "via": [], "obstacles": obstacles}


def run(args):
    return subprocess.run([hppm] + args, capture_output=True, text=True)


os.makedirs(out, exist_ok=True)
kept, tried = 0, 0
with tempfile.TemporaryDirectory() as tmp:
    while kept < count:
        tried += 1
        s = candidate(kept + 1)
        if s is None:
            continue
        f = os.path.join(tmp, "s.json")
        with open(f, "w") as fh:
            json.dump(s, fh, indent=1)
        # The straight joint motion, rows 0.02 apart: it must be blocked.
        d = max(abs(g - a) for a, g in zip(s["start"], s["goal"]))
        k = max(1, math.ceil(d / 0.02))
        csv = os.path.join(tmp, "line.csv")
        with open(csv, "w") as fh:
            fh.write("lambda," + ",".join("L%d" % (i + 1) for i in range(len(s["start"]))) + "\n")
            for i in range(k + 1):
                t = i / k
                fh.write("%r," % t + ",".join(repr(a + t * (g - a)) for a, g in zip(s["start"], s["goal"])) + "\n")
        v = run(["verify", f, csv])
        if v.returncode == 2:
            continue  # invalid (a pose the approximate clearance let through)
        if v.returncode == 0:
            continue  # the straight motion is free: not a scene that needs a planner
        b = run(["bench", f, "--planner", "ompl:RRTConnect", "--repeat", "1", "--time-limit", "10", "--json", "-"])
        try:
            ok = json.loads(b.stdout[b.stdout.index("{"):])["results"][0]["verified"] == 1
        except (ValueError, KeyError, IndexError):
            ok = False
        if not ok:
            continue
        kept += 1
        with open(os.path.join(out, "heldout-%02d.json" % kept), "w") as fh:
            json.dump(s, fh, indent=1)
        print("kept heldout-%02d (%d links, %d obstacles) after %d candidates" % (kept, len(s["start"]), len(s["obstacles"]), tried), flush=True)
