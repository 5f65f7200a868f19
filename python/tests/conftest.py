"""Shared fixtures of the hppm module's tests: the module from the build tree (PYTHONPATH, set by ctest),
the hppm CLI of the same build (HPPM_CLI) and scenarios the tests build."""

import math
import os
import subprocess

import pytest

import hppm


@pytest.fixture
def cli():
    """Runs the hppm CLI of this build: cli(args...) -> CompletedProcess (text)."""
    exe = os.environ.get("HPPM_CLI")
    if not exe or not os.path.exists(exe):
        pytest.skip("HPPM_CLI is not set (ctest sets it)")

    def run(*args):
        return subprocess.run([exe, *map(str, args)], capture_output=True, text=True, timeout=120)

    return run


def blocked_two_link():
    """A two-link arm whose start and goal lie in different components of C-space: the first link must turn
    through +-pi/2, where a circle blocks it on either side. No planner, tuner or guide can succeed, so a
    tune() on it runs until its budget, cancel or Ctrl-C."""
    return hppm.Scenario.from_dict(
        {
            "format": "hppm-scenario",
            "version": 1,
            "name": "blocked two-link",
            "arm": {"base": [0, 0], "links": [{"name": "L1", "length": 1.0}, {"name": "L2", "length": 0.5}]},
            "start": [0.0, 0.0],
            "goal": [math.pi, math.pi],
            "obstacles": [
                {"name": "N", "shape": "circle", "center": [0, 0.6], "radius": 0.3, "repulsion": 0.1},
                {"name": "S", "shape": "circle", "center": [0, -0.6], "radius": 0.3, "repulsion": 0.1},
            ],
        }
    )


@pytest.fixture
def blocked():
    return blocked_two_link()
