"""The worked example of docs/python.md runs and draws its picture."""

import os
import runpy
import sys

import pytest


def test_plot_example_writes_the_picture(tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    src = os.environ.get("HPPM_SOURCE_DIR") or os.path.join(os.path.dirname(__file__), "..", "..")
    out = tmp_path / "case2.png"
    monkeypatch.setattr(sys, "argv", ["plot_case2.py", str(out)])
    runpy.run_path(os.path.join(src, "python", "examples", "plot_case2.py"), run_name="__main__")
    assert out.stat().st_size > 20000  # a drawn figure, not an empty canvas
