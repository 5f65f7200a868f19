"""Case 2 from Python: plan, then plot the arm along its path and the homotopy plane's C-space grid.

    PYTHONPATH=build/python python3 python/examples/plot_case2.py case2-python.png
"""

import sys

import matplotlib

matplotlib.use("Agg")  # a file, no window
import matplotlib.pyplot as plt
import numpy as np

import hppm


def draw_obstacles(ax, scenario):
    for o in scenario.obstacles:
        if o.shape == "circle":
            ax.add_patch(plt.Circle(o.center, o.radius, color="0.55"))
        else:  # a superellipse |x/a|^e + |y/b|^e = 1
            t = np.linspace(0, 2 * np.pi, 200)
            c, s = np.cos(t), np.sin(t)
            e = 2.0 / o.exponent
            x = o.center[0] + o.semi_axes[0] * np.sign(c) * np.abs(c) ** e
            y = o.center[1] + o.semi_axes[1] * np.sign(s) * np.abs(s) ** e
            ax.fill(x, y, color="0.55")


def main(out):
    s = hppm.Scenario.builtin("case2")
    r = hppm.plan(s, paper=True)
    print(r.status, r.spheres, "spheres,", r.crossings, "crossings,", r.path.shape[0], "rows")

    fig, (ws, cs) = plt.subplots(1, 2, figsize=(12, 5.2))
    # Workspace: obstacles, and the arm at every 25th row of the path (light = early, dark = late).
    draw_obstacles(ws, s)
    rows = list(range(0, len(r.path), 25)) + [len(r.path) - 1]
    for k in rows:
        ends = s.forward(r.path[k])  # links x (base, tip) x (x, y)
        shade = plt.cm.viridis(k / (len(r.path) - 1))
        for base, tip in ends:
            ws.plot([base[0], tip[0]], [base[1], tip[1]], color=shade, lw=2, solid_capstyle="round")
    ws.set_aspect("equal")
    ws.set_title(f"{s.name}: the arm along the path ({r.spheres} spheres)")
    ws.set_xlabel("x")
    ws.set_ylabel("y")

    # C-space: the (s, lambda) plane of the homotopy. Grey = collision, colour = log10|W|, black = g = 0
    # (every branch), red = the tracked path, which crosses lambda = 1 at other roots before the goal.
    c = hppm.cspace_plane(s, size=300, plan=r)
    field = np.ma.masked_where(c.mask | ~np.isfinite(c.field), c.field)
    cs.imshow(field, origin="lower", extent=c.extent, aspect="auto", cmap="magma", alpha=0.85)
    cs.imshow(np.ma.masked_where(~c.mask, c.mask), origin="lower", extent=c.extent, aspect="auto",
              cmap="Greys", vmin=0, vmax=1.6)
    for z in c.zero_set:
        cs.plot(z[:, 0], z[:, 1], color="black", lw=0.8)
    for piece in c.path:
        cs.plot(piece[:, 0], piece[:, 1], color="red", lw=2)
    cs.plot(*c.crossings.T, "o", color="white", mec="red", label="lambda = 1 crossings")
    cs.axhline(0, color="0.3", lw=0.6, ls="--")
    cs.axhline(1, color="0.3", lw=0.6, ls="--")
    cs.set_xlabel(c.xlabel)
    cs.set_ylabel("lambda")
    cs.set_title("the homotopy plane: collision (grey), log10|W|,\ng = 0 (black, every branch), tracked path (red)")
    cs.legend(loc="lower left")
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    print("wrote", out)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "case2-python.png")
