"""Self-collision from Python: Scenario.self_collision reads and writes the file's arm.self_collision, is
kept when the links or the base change, round-trips through to_dict / save, and plan() and verify() honour
it (a path that folds a link through another is refused, naming the two links)."""

import numpy as np

import hppm


def swinging_chain():
    """Three links (0.5, 0.5, 0.7) and no obstacles. The straight motion turns the last joint from +1.5 rad
    the long way round to 2 pi - 1.5: on the way L3 points back along L2, past its base, through L1's tip."""
    s = hppm.Scenario.builtin("case1")
    s.obstacles = []
    s.links = [hppm.Link(0.5, "L1"), hppm.Link(0.5, "L2"), hppm.Link(0.7, "L3")]
    s.start = np.array([0.0, 1.6, 3.1])
    s.goal = np.array([0.0, 1.6, 1.6 + 2 * np.pi - 1.5])
    return s


def test_self_collision_read_write_and_kept():
    s = hppm.Scenario.builtin("case1")
    assert s.self_collision is False
    s.self_collision = True
    assert s.self_collision is True
    links = s.links
    links[0].length *= 1.01
    s.links = links  # an edit of the arm keeps its rule
    assert s.self_collision is True
    s.base = tuple(s.base)  # setting the base rebuilds the arm too
    assert s.self_collision is True
    d = s.to_dict()
    assert d["arm"]["self_collision"] is True
    assert hppm.Scenario.from_dict(d).self_collision is True
    s.self_collision = False
    assert "self_collision" not in s.to_dict()["arm"]


def test_verify_names_the_two_links():
    s = swinging_chain()
    path = np.linspace(s.start, s.goal, 400)  # the straight motion, finely sampled
    assert hppm.verify(s, path).ok  # the rule off: links may pass through each other
    s.self_collision = True
    v = hppm.verify(s, path)
    assert not v.ok
    assert "self-collision" in v.reason and "L1" in v.reason and "L3" in v.reason, v.reason


def test_plan_keeps_the_links_apart():
    s = swinging_chain()
    s.self_collision = True
    r = hppm.plan(s)
    assert not r.ok  # the straight motion is the only curve here (no obstacles: no field)
    assert r.status in ("unsafe", "corrector_failed"), r.status
