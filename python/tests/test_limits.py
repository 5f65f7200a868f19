"""Joint limits from Python: each link's limits (on its angle relative to its parent's) readable and
writable through Link.limits and Scenario.limits, checked with the scenario file reader's own words, kept
by to_dict / to_json / save, and honoured by plan()."""

import json

import numpy as np
import pytest

import hppm


def relative(s, w):
    """The links' angles relative to their parents' (the first link's relative to +x)."""
    return np.array([w[k] - (w[l.parent] if l.parent >= 0 else 0.0) for k, l in enumerate(s.links)])


def limited_case1():
    """case1 with limits on L1 and L3 that hold the start and the goal with 0.8 rad to spare; L2 free (with
    0.3 rad the plain plan fails and no tuned plane connects within 20 s: the limits bind too hard)."""
    s = hppm.Scenario.builtin("case1")
    a, b = relative(s, s.start), relative(s, s.goal)
    lim = [(min(a[k], b[k]) - 0.8, max(a[k], b[k]) + 0.8) for k in range(s.dof)]
    s.limits = [lim[0], None, lim[2]]
    return s, lim


def test_limits_read_and_write_and_round_trip(tmp_path):
    s = hppm.Scenario.builtin("case1")
    assert s.limits == [None, None, None]
    assert all(l.limits is None for l in s.links)
    s, lim = limited_case1()
    assert s.limits == [lim[0], None, lim[2]]
    assert s.links[0].limits == lim[0] and s.links[1].limits is None
    d = s.to_dict()
    assert d["arm"]["links"][2]["limits"] == list(lim[2]) and "limits" not in d["arm"]["links"][1]
    assert hppm.Scenario.from_dict(d) == s
    f = tmp_path / "limited.json"
    s.save(str(f))
    assert hppm.Scenario.load(str(f)).limits == s.limits
    # A Link edited and assigned back: the same limits as through Scenario.limits.
    links = s.links
    links[1].limits = (-1.0, 1.0)
    links[2].limits = None
    s.links = links
    assert s.limits == [lim[0], (-1.0, 1.0), None]
    assert hppm.Link(length=2.0, limits=np.array([-0.5, 0.5])).limits == (-0.5, 0.5)


def test_plan_keeps_the_edited_limits():
    s, lim = limited_case1()
    free = hppm.plan(hppm.Scenario.builtin("case1"))
    r = hppm.plan(s)
    assert r.ok, r.status
    for k in (0, 2):
        rel = relative(s, r.path.T)
        assert np.all(rel[k] > lim[k][0]) and np.all(rel[k] < lim[k][1]), k
    # The limits change the plan (the free plan's path is not the limited one's).
    assert free.path.shape != r.path.shape or not np.allclose(free.path, r.path)


@pytest.mark.parametrize(
    "limits, message",
    [
        ((0.5, -0.5), "lo must be < hi (is [0.5, -0.5])"),
        ((0.2, 0.2), "lo must be < hi (is [0.2, 0.2])"),
        ((-100.0, 1.0), "must be two finite angles within [-4 pi, 4 pi] radians"),
        ((float("nan"), 1.0), "must be two finite angles within [-4 pi, 4 pi] radians"),
    ],
)
def test_bad_limits_raise_the_file_readers_message(tmp_path, cli, limits, message):
    s = hppm.Scenario.builtin("case1")
    with pytest.raises(hppm.ScenarioError) as e:
        s.limits = [None, limits, None]
    assert e.value.field == "arm.links[1].limits"
    assert str(e.value) == "arm.links[1].limits: " + message
    assert s.limits == [None, None, None]  # nothing of the refused edit is kept
    # The CLI says the same about the same limits in a file (after the file's name).
    d = hppm.Scenario.builtin("case1").to_dict()
    d["arm"]["links"][1]["limits"] = list(limits)
    f = tmp_path / "bad-limits.json"
    f.write_text(json.dumps(d).replace("NaN", '"NaN"') if limits[0] != limits[0] else json.dumps(d))
    r = cli("plan", f)
    assert r.returncode == 2
    if limits[0] == limits[0]:  # JSON has no NaN: the file says "must be a number" instead
        assert r.stderr.strip() == f"hppm: {f}: {e.value}"
    # A Link on its own: the same words under "limits".
    link = hppm.Link()
    with pytest.raises(hppm.ScenarioError) as e:
        link.limits = limits
    assert str(e.value) == "limits: " + message and e.value.field == "limits"
    assert link.limits is None


def test_badly_shaped_limits_are_named():
    s = hppm.Scenario.builtin("case1")
    with pytest.raises(ValueError, match=r"^arm\.links\[0\]\.limits: must be \[lo, hi\] \(radians\)"):
        s.limits = [(0.0, 1.0, 2.0), None, None]
    with pytest.raises(ValueError, match=r"^limits: expected 3 entries \(one per link\), got 2"):
        s.limits = [None, None]
    with pytest.raises(ValueError, match=r"^limits: must be \[lo, hi\] \(radians\)"):
        hppm.Link(limits="ab")


def test_a_pose_outside_the_edited_limits_is_named():
    s = hppm.Scenario.builtin("case1")
    a = relative(s, s.start)[1]
    s.limits = [None, (a + 0.1, a + 1.0), None]  # the start's L2 below the range
    with pytest.raises(hppm.ScenarioError) as e:
        hppm.plan(s)
    assert e.value.field == "start" and "below its minimum" in str(e.value)
