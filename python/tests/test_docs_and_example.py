"""Docstrings for help(), and the example script."""

from __future__ import annotations

import subprocess
import sys

import pytest

import knotflow


def test_every_public_name_has_a_docstring():
    for name in knotflow.__all__:
        obj = getattr(knotflow, name)
        if isinstance(obj, str):
            continue
        assert obj.__doc__ and len(obj.__doc__.strip()) > 20, name
    for method in ("run", "checkpoint", "restore"):
        assert getattr(knotflow.Simulation, method).__doc__, method
    for f in (
        knotflow.results.load,
        knotflow.results.snapshots,
        knotflow.stats.probability,
        knotflow.stats.estimate,
    ):
        assert f.__doc__ and len(f.__doc__) > 100, f.__name__


def test_the_example_draws_a_knotted_conformation(root, tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "knot.png"
    done = subprocess.run(
        [sys.executable, str(root / "python/examples/draw_knot.py"), str(root / "results/fig2b/local.jsonl"), str(out)],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    assert "portion" in done.stdout and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
