"""The examples of docs/python.md run, draw their pictures, and compute what they say."""

import os
import runpy
import sys

import numpy as np
import pytest

import hppm

SRC = os.environ.get("HPPM_SOURCE_DIR") or os.path.join(os.path.dirname(__file__), "..", "..")


def example(name):
    return os.path.join(SRC, "python", "examples", name)


def test_plot_example_writes_the_picture(tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    out = tmp_path / "case2.png"
    monkeypatch.setattr(sys, "argv", ["plot_case2.py", str(out)])
    runpy.run_path(example("plot_case2.py"), run_name="__main__")
    assert out.stat().st_size > 20000  # a drawn figure, not an empty canvas


def test_sweep_example_plans_each_cell_with_its_repulsions():
    pytest.importorskip("matplotlib")
    sweep = runpy.run_path(example("sweep_repulsion.py"))  # not __main__: the functions only
    s = hppm.Scenario.builtin("case1")
    factors = np.array([0.1, 1.0, 10.0])
    status, spheres = sweep["sweep"](s, 0, 1, factors, False, 4)
    assert status.shape == spheres.shape == (3, 3)
    for i, fi in enumerate(factors):
        for j, fj in enumerate(factors):
            obstacles = s.obstacles
            obstacles[0].repulsion *= fj  # column: the first obstacle
            obstacles[1].repulsion *= fi  # row: the second
            t = s.copy()
            t.obstacles = obstacles
            r = hppm.plan(t)
            assert sweep["STATUSES"][status[i, j]] == r.status, (i, j)
            assert spheres[i, j] == (r.spheres if r.ok else 0), (i, j)
    assert sweep["STATUSES"][status[1, 1]] == "reached_goal"  # the scenario's own values
    assert len(np.unique(status)) > 1  # the sweep reaches other outcomes: the edits took effect
    assert s.obstacles[0].repulsion == hppm.Scenario.builtin("case1").obstacles[0].repulsion  # s untouched


def test_sweep_example_writes_the_map(tmp_path, monkeypatch, capsys):
    pytest.importorskip("matplotlib")
    out = tmp_path / "sweep.png"
    monkeypatch.setattr(sys, "argv", ["sweep_repulsion.py", "case1", str(out), "--size", "5", "--workers", "2"])
    runpy.run_path(example("sweep_repulsion.py"), run_name="__main__")
    assert out.stat().st_size > 10000
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("Case study 1, default (adaptive radius): ") and " of 25 reached the goal" in lines[0]
    assert lines[1].startswith("Case study 1, paper (fixed radius): ")
