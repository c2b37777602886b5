"""The engine from Python: bit-identical to `runner simulate`, checkpoints, Ctrl-C, flows."""

from __future__ import annotations

import _thread
import json
import signal
import subprocess
import threading

import numpy as np
import pytest

import knotflow

# A short, small scene (a few seconds in `runner simulate`).
SCENE = dict(flow="L7", length=2.0, points=128, stokes=1e-2, rigidity=1e-3, seed=7)


def rust_float(x: float) -> str:
    """Rust's `{:.10e}`: `1.2345678901e0`, `-3.0000000000e-2`."""
    mantissa, exponent = f"{x:.10e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def runner_simulate(runner, tmp_path, keys: dict):
    scene = tmp_path / "scene.yaml"
    scene.write_text("".join(f"{k}: {json.dumps(v)}\n" for k, v in keys.items()))
    out = tmp_path / "out"
    done = subprocess.run(
        [runner, "simulate", str(scene), "--out", str(out)], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    times = [float(t) for t in (out / "times.txt").read_text().split()]
    xyz = (out / "conformations.xyz").read_text()
    summary = json.loads((out / "summary.json").read_text())
    return times, xyz, summary


def as_xyz(positions: np.ndarray) -> str:
    lines = []
    for conf in positions:
        lines.append(str(len(conf)))
        lines.extend(" ".join(rust_float(c) for c in p) for p in conf)
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize(
    "extra",
    [dict(duration=2.0), dict(duration=1.5, stokes=0.0, dt=4e-3, samples_per_time=8.0, bdf_order=3)],
)
def test_a_run_is_bit_identical_to_runner_simulate(runner, tmp_path, extra):
    keys = {**SCENE, **extra}
    times, xyz, summary = runner_simulate(runner, tmp_path, keys)
    sim = knotflow.Simulation(**keys)
    run = sim.run()
    assert run.status == summary["status"] == "completed"
    assert run.times.tolist() == times  # exact: both print the shortest round-trip text
    assert as_xyz(run.positions) == xyz
    state = sim.state
    # Full-precision floats from the same final state: equal bits, not only 11 digits.
    assert state["time"] == summary["final_time"]
    assert state["dt"] == summary["effective_dt"]
    assert state["worst_diagnostics"] == summary["worst_diagnostics"]
    assert sim.scene == summary["scene"]


def test_run_returns_arrays_with_knots_portions_and_diagnostics():
    sim = knotflow.Simulation(**SCENE)
    run = sim.run(1.0, samples_per_time=4)
    n = sim.scene["spec"]["numerics"]["points"]
    assert run.positions.shape == (5, n, 3) and run.times.tolist() == [0, 0.25, 0.5, 0.75, 1.0]
    assert run.knots == ["0_1"] * 5  # a straight start stays unknotted for a turnover time
    assert run.start.tolist() == [-1] * 5 and run.length.tolist() == [0.0] * 5
    assert set(run.diagnostics) == {
        "length_error",
        "max_stretch_error",
        "min_distance",
        "active_contacts",
        "steps",
    }
    assert run.diagnostics["steps"][-1] > run.diagnostics["steps"][0]
    assert len(run) == 5 and run.error is None
    assert np.array_equal(run.positions[-1], sim.state["positions"])
    # The next run continues after the last sample, never repeating it.
    more = sim.run(1.5, knots=False)
    assert more.times.tolist() == [1.25, 1.5] and more.knots is None


def test_checkpoint_restore_continues_bit_identically():
    sim = knotflow.Simulation(**SCENE)
    sim.run(0.5, knots=False)
    cp = sim.checkpoint()
    first = sim.run(1.0, knots=False).positions
    sim.restore(cp)
    assert sim.time == 0.5
    again = sim.run(1.0, knots=False).positions
    assert np.array_equal(first, again)
    # Through JSON, and into a fresh Simulation of the same scene.
    other = knotflow.Simulation(**SCENE)
    other.restore(knotflow.Checkpoint.from_json(cp.to_json()))
    assert np.array_equal(other.run(1.0, knots=False).positions, first)
    with pytest.raises(ValueError, match="checkpoint"):
        knotflow.Simulation(**{**SCENE, "points": 160}).restore(cp)


def test_ctrl_c_interrupts_a_long_run_cleanly():
    sim = knotflow.Simulation(**SCENE)
    # A process started with SIGINT ignored (a non-interactive shell's `cmd &`) has no Python
    # handler, and interrupt_main() then does nothing: the run would never stop. Install
    # Python's own handler for the test; the run is bounded so that a failure cannot hang.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt, match="interrupted at t ="):
            sim.run(2e4, knots=False)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    t = sim.time
    assert 0 < t < 2e4
    # The state is whole: the next run goes on from the sample it stopped at.
    run = sim.run(t + 0.5, knots=False)
    assert run.times[0] == pytest.approx(t + 0.25) and run.status == "completed"


def test_flows_and_ftle():
    f = knotflow.Flow("L7")
    assert f.spec["abc"] == pytest.approx(knotflow.table_i()["L7"]["abc"], rel=1e-3)
    x = np.array([[0.1, 0.2, 0.3], [0.5, 0.7, 0.9]])
    assert f.velocity(x).shape == (2, 3)
    g = f.gradient(x)
    assert g.shape == (2, 3, 3)
    # The gradient is that of the velocity (central differences), and traceless (ABC flows
    # are divergence-free).
    h = 1e-6
    for j in range(3):
        e = np.zeros(3)
        e[j] = h
        fd = (f.velocity(x + e) - f.velocity(x - e)) / (2 * h)
        assert np.allclose(g[:, :, j], fd, atol=1e-7)
    assert np.allclose(np.trace(g, axis1=1, axis2=2), 0, atol=1e-12)
    shear = knotflow.Flow({"linear": [[1, 0, 0], [0, -1, 0], [0, 0, 0]]})
    assert shear.ftle(horizon=2.0, tracers=4)["mean"] == pytest.approx(1.0, abs=1e-9)
    assert knotflow.Flow(111).ftle(horizon=1.0, tracers=4)["mean"] > 0
    assert set(knotflow.table_i()) >= {"RF", "111", "L7"}
