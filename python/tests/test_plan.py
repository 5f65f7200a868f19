"""plan() and verify(): the paper's counts, the same path as the CLI, the report, threads."""

import concurrent.futures

import numpy as np
import pytest

import hppm


def read_csv(path):
    rows = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return rows[:, 0], rows[:, 1:]


def test_case1_paper_mode_is_the_papers_146_spheres():
    s = hppm.Scenario.builtin("case1")
    r = hppm.plan(s, paper=True)
    assert (r.status, r.spheres) == ("reached_goal", 146)
    assert r.ok and bool(r)
    assert r.path.shape == (147, 3) and r.path.dtype == np.float64
    assert np.array_equal(r.path[0], s.start)
    assert np.max(np.abs(r.path[-1] - s.goal)) < 1e-6
    assert r.lambdas.shape == (147,) and r.lambdas[0] == 0.0 and abs(r.lambdas[-1] - 1.0) < 1e-9
    assert r.segments.shape == (147,) and not r.segments.any()


@pytest.mark.parametrize("name,paper,spheres", [("case1", True, 146), ("case2", True, 325), ("case2", False, None)])
def test_same_path_as_the_cli(tmp_path, cli, name, paper, spheres):
    s = hppm.Scenario.builtin(name)
    r = hppm.plan(s, paper=paper)
    out = tmp_path / "path.csv"
    args = ["plan", name, "--out", out] + (["--paper"] if paper else [])
    assert cli(*args).returncode == 0
    lam, rows = read_csv(out)
    assert np.array_equal(rows, r.path)  # bit for bit: the CSV holds shortest round-trip numbers
    assert np.array_equal(lam, r.lambdas)
    if spheres is not None:
        assert r.spheres == spheres


def test_report_has_the_cli_reports_fields(tmp_path, cli):
    s = hppm.Scenario.builtin("case2")
    r = hppm.plan(s, paper=True)
    rep = r.report
    assert rep["status"] == r.status == "reached_goal"
    assert rep["steps"] == r.spheres == 325
    assert rep["rows"] == len(r.path)
    assert rep["lambda_crossings"] == r.crossings == 3
    import json

    f = tmp_path / "r.json"
    assert cli("plan", "case2", "--paper", "--report", f).returncode == 0
    assert set(json.loads(f.read_text())) == set(rep)


def test_other_planner_options_reach_the_core():
    s = hppm.Scenario.builtin("case1")
    full = hppm.plan(s, paper=True, tracker="full", corrector="newton")
    assert full.ok and full.spheres != 0
    first = hppm.plan(hppm.Scenario.builtin("case2"), paper=True, first_crossing=True)
    assert first.status == "other_root"  # the paper's stop rule stops at the wrong root on case 2
    few = hppm.plan(s, paper=True, max_steps=20)
    assert few.status == "max_steps"


def test_verify_accepts_the_plan_and_rejects_a_collision_and_a_gap():
    s = hppm.Scenario.builtin("case1")
    r = hppm.plan(s, paper=True)
    v = hppm.verify(s, r.path)
    assert v.ok and v.collision_free and v.gap_free and v.min_clearance > 0
    assert v.report["ok"] is True
    bad = r.path.copy()
    bad[70] = [1.1, 0.9, 0.9]  # L3 through C2
    v = hppm.verify(s, bad, max_step=10.0)
    assert not v.ok and not v.collision_free
    assert v.first_collision["obstacle"] == "C2"
    gap = r.path[::20]
    v = hppm.verify(s, gap)
    assert not v.ok and not v.gap_free
    with pytest.raises(ValueError, match=r"path: expected an N x 3 array .* got shape \(147, 2\)"):
        hppm.verify(s, r.path[:, :2])


def test_eight_python_threads_plan_at_once():
    s = hppm.Scenario.builtin("case2")
    serial = hppm.plan(s, paper=True)
    with concurrent.futures.ThreadPoolExecutor(max_workers=8) as pool:
        results = list(pool.map(lambda _: hppm.plan(s, paper=True), range(8)))
    for r in results:
        assert r.status == "reached_goal" and r.spheres == 325
        assert np.array_equal(r.path, serial.path)


def test_plan_copies_the_scenario():
    s = hppm.Scenario.builtin("case1")
    r = hppm.plan(s, paper=True)
    s.planner.sphere_radius = 0.05
    assert r.scenario.planner.sphere_radius == 0.02
