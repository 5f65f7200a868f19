"""Long calls: the GIL is released, a CancelToken, a time limit or Ctrl-C ends them; tune() works."""

import _thread
import threading
import time

import numpy as np
import pytest

import hppm


def test_tune_solves_case3_and_the_result_plans():
    s = hppm.Scenario.builtin("case3")
    assert not hppm.plan(s).ok  # the paper's printed rows do not reach the goal
    seen = []
    t = hppm.tune(s, budget_s=60, seed=1, progress=seen.append)
    assert t.ok and t.status == "tuned", t.reason
    assert t.plan.ok and hppm.plan(t.scenario).ok
    assert seen and {"stage", "planes_tried", "seconds"} <= set(seen[-1])


def test_a_cancel_token_ends_a_tune_running_on_another_thread(blocked):
    # The main thread runs Python while the tune runs: only possible when tune() released the GIL.
    token = hppm.CancelToken()
    out = {}
    worker = threading.Thread(target=lambda: out.update(r=hppm.tune(blocked, budget_s=120, cancel=token)))
    t0 = time.monotonic()
    worker.start()
    spins = 0
    while time.monotonic() - t0 < 0.5:
        spins += 1
    token.cancel()
    worker.join(timeout=60)
    assert not worker.is_alive()
    assert out["r"].status == "cancelled" and not out["r"].ok
    assert time.monotonic() - t0 < 60  # not the 120 s budget
    assert spins > 1000


def test_ctrl_c_raises_keyboard_interrupt_out_of_a_tune(blocked):
    timer = threading.Timer(0.3, _thread.interrupt_main)
    t0 = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        hppm.tune(blocked, budget_s=120)
    assert time.monotonic() - t0 < 60
    timer.join()


def test_plan_stops_on_a_token_and_on_a_time_limit():
    s = hppm.Scenario.builtin("case2")
    token = hppm.CancelToken()
    token.cancel()
    r = hppm.plan(s, paper=True, cancel=token)
    assert r.status == "cancelled" and token.cancelled
    token.reset()
    assert hppm.plan(s, paper=True, cancel=token).ok
    assert hppm.plan(s, paper=True, time_limit=1e-9).status == "cancelled"
    with pytest.raises(ValueError, match="^time_limit: "):
        hppm.plan(s, time_limit=0)


def test_an_exception_in_the_progress_callback_ends_the_tune(blocked):
    def boom(_):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        hppm.tune(blocked, budget_s=120, progress=boom)


def test_verify_and_cspace_take_a_token():
    s = hppm.Scenario.builtin("case2")
    r = hppm.plan(s, paper=True)
    token = hppm.CancelToken()
    token.cancel()
    v = hppm.verify(s, r.path, cancel=token)
    assert not v.ok and v.cancelled
    with pytest.raises(ValueError, match="cancelled"):
        hppm.cspace_plane(s, size=64, cancel=token)
    assert np.isfinite(hppm.verify(s, r.path).min_clearance)
