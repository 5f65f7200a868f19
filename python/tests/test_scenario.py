"""Loading, editing and saving scenarios; the errors name the field like the CLI."""

import json
import subprocess
import sys

import numpy as np
import pytest

import hppm


def test_builtins_are_listed_and_load():
    names = hppm.builtins()
    assert {"case1", "case2", "case3", "two-link"} <= set(names)
    s = hppm.Scenario.builtin("case1")
    assert s.dof == 3 and len(s.obstacles) == 2 and s.start.shape == (3,)
    assert [l.name for l in s.links] == ["L1", "L2", "L3"]


def test_unknown_builtin_lists_the_names():
    with pytest.raises(ValueError, match="'nope' is not a built-in scenario .*case1"):
        hppm.Scenario.builtin("nope")


def test_file_dict_and_json_round_trip(tmp_path):
    s = hppm.Scenario.builtin("case2")
    f = tmp_path / "case2.json"
    s.save(str(f))
    assert hppm.Scenario.load(str(f)) == s
    assert hppm.Scenario.from_dict(s.to_dict()) == s
    assert hppm.Scenario.from_json(s.to_json()) == s
    # The dict is the file format's layout: what json.load of the saved file gives.
    assert json.loads(f.read_text()) == s.to_dict()


def test_edit_obstacles_links_poses_and_settings():
    s = hppm.Scenario.builtin("case1")
    obs = s.obstacles
    obs[0].radius = 0.5
    obs.append(hppm.Obstacle.superellipse(center=(5, 5), semi_axes=(0.3, 0.2), exponent=4, name="E"))
    s.obstacles = obs
    s.planner.sphere_radius = 0.03  # a view: edits the scenario
    s.planner.tracker = "full"
    s.start = s.start + 0.01
    d = s.to_dict()
    assert d["obstacles"][0]["radius"] == 0.5
    assert d["obstacles"][2]["shape"] == "superellipse" and d["obstacles"][2]["semi_axes"] == [0.3, 0.2]
    assert d["planner"]["sphere_radius"] == 0.03 and d["planner"]["tracker"] == "full"
    assert np.allclose(d["start"], hppm.Scenario.builtin("case1").start + 0.01)
    # Links: a new arm (and the poses that go with it).
    s.links = [hppm.Link(1.0, "A"), hppm.Link(0.5, "B"), hppm.Link(0.25, "C"), hppm.Link(0.25, "D")]
    s.start = np.zeros(4)
    s.goal = np.full(4, 0.5)
    s.planner.points_per_link = [2, 2, 2, 2]
    s.planner.aux = None
    s.obstacles = [hppm.Obstacle.circle((0.0, 1.5), 0.2, repulsion=0.1, name="C")]
    assert s.dof == 4
    tips = s.forward(np.zeros(4))
    assert tips.shape == (4, 2, 2) and np.allclose(tips[-1, 1], [2.0, 0.0])
    s.check()
    assert hppm.plan(s).ok


def test_walls_polygons_and_turned_boxes_edit_and_round_trip():
    s = hppm.Scenario.builtin("chain-horn-10")
    assert {o.shape for o in s.obstacles} == {"wall"}
    assert s.obstacles[0].thickness == 0.0 and len(s.obstacles[0].vertices) == 2
    obs = s.obstacles
    obs.append(hppm.Obstacle.polygon([(2, 2), (3, 2), (2.5, 3)], repulsion=0.1, name="P"))
    box = hppm.Obstacle.superellipse(center=(-3, 3), semi_axes=(0.4, 0.1), exponent=16, name="B")
    box.angle = 0.5
    obs.append(box)
    obs.append(hppm.Obstacle.wall((3, -3), (4, -2), thickness=0.05, name="W"))
    s.obstacles = obs
    d = s.to_dict()
    assert d["obstacles"][-3]["shape"] == "polygon" and d["obstacles"][-3]["vertices"][2] == [2.5, 3]
    assert d["obstacles"][-2]["angle"] == 0.5
    assert d["obstacles"][-1]["ends"] == [[3, -3], [4, -2]] and d["obstacles"][-1]["thickness"] == 0.05
    assert hppm.Scenario.from_dict(d) == s
    assert "Obstacle.wall(" in repr(s.obstacles[-1]) and "Obstacle.polygon(" in repr(s.obstacles[-3])
    with pytest.raises(ValueError, match="'wall' or 'polygon', got 'blob'"):
        s.obstacles[0].shape = "blob"


def test_base_edit_moves_the_arm():
    s = hppm.Scenario.builtin("two-link")
    s.base = (1.0, 2.0)
    assert np.allclose(s.forward(s.start)[0, 0], [1.0, 2.0])
    assert s.to_dict()["arm"]["base"] == [1.0, 2.0]


def test_bad_file_raises_the_cli_message(tmp_path, cli):
    d = hppm.Scenario.builtin("case1").to_dict()
    d["arm"]["links"][2]["length"] = 0
    f = tmp_path / "broken.json"
    f.write_text(json.dumps(d))
    with pytest.raises(hppm.ScenarioError) as e:
        hppm.Scenario.load(str(f))
    r = cli("plan", f)
    assert r.returncode == 2
    assert r.stderr.strip() == "hppm: " + str(e.value)
    assert str(e.value).endswith("arm.links[2].length: must be > 0")


def test_bad_dict_names_the_field():
    d = hppm.Scenario.builtin("case1").to_dict()
    d["obstacles"][1]["radius"] = -1
    with pytest.raises(hppm.ScenarioError, match=r"^dict: obstacles\[1\]\.radius: "):
        hppm.Scenario.from_dict(d)
    with pytest.raises(TypeError, match="arm.base"):
        hppm.Scenario.from_dict({"arm": {"base": object()}})


def test_edited_scenario_that_cannot_be_planned_raises_with_the_field(tmp_path, cli):
    s = hppm.Scenario.builtin("case1")
    links = s.links
    links[1].length = -2.0
    s.links = links
    with pytest.raises(hppm.ScenarioError) as e:
        hppm.plan(s)
    assert e.value.field == "arm.links[1].length"
    with pytest.raises(hppm.ScenarioError):
        s.check()
    # The CLI says the same about the same scenario written to a file (with the file's name in front).
    f = tmp_path / "edited.json"
    d = hppm.Scenario.builtin("case1").to_dict()
    d["arm"]["links"][1]["length"] = -2.0
    f.write_text(json.dumps(d))
    assert cli("plan", f).stderr.strip() == f"hppm: {f}: {e.value}"


def test_start_in_collision_and_wrong_sizes_are_named():
    s = hppm.Scenario.builtin("case1")
    s.start = np.array([1.1, 0.9, 0.9])  # L2 through C1
    with pytest.raises(hppm.ScenarioError) as e:
        hppm.plan(s)
    assert e.value.field == "start"
    s = hppm.Scenario.builtin("case1")
    s.goal = np.zeros(2)
    with pytest.raises(hppm.ScenarioError) as e:
        hppm.plan(s)
    assert e.value.field == "goal"


def test_bad_options_name_the_option():
    s = hppm.Scenario.builtin("case1")
    with pytest.raises(ValueError, match="^tracker: expected 'plane' or 'full', got 'x'"):
        hppm.plan(s, tracker="x")
    with pytest.raises(ValueError, match="^lambda_min: "):
        hppm.plan(s, lambda_min=0.5)
    with pytest.raises(ValueError, match="^radius: "):
        hppm.plan(s, radius=0)
    with pytest.raises(ValueError, match="^paper: "):
        hppm.plan(s, paper=True, adaptive=True)
    with pytest.raises(ValueError, match="^corrector: "):
        s.planner.corrector = "euler"
    with pytest.raises(ValueError, match="^shape: "):
        hppm.Obstacle(shape="square")


def test_import_without_numpy_names_the_interpreter_it_was_built_for():
    # numpy = None in sys.modules makes `import numpy` fail as it does in an interpreter without NumPy.
    code = "import sys; sys.modules['numpy'] = None; import hppm"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode != 0
    last = r.stderr.strip().splitlines()[-1]
    assert last.startswith("ImportError: hppm needs NumPy, which " + sys.executable + " cannot import"), last
    assert "the module was built for " in last and "-DPython3_EXECUTABLE=" in last
