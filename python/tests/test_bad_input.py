"""Bad input raises ValueError or TypeError naming the argument, never a crash."""

from __future__ import annotations

import numpy as np
import pytest

import knotflow
from conftest import torus_knot

RING = torus_knot(2, 3, 60)


@pytest.mark.parametrize(
    "curve, error, message",
    [
        (np.zeros((10, 2)), ValueError, r"curve: expected an \(N, 3\) array"),
        (np.zeros(12), ValueError, r"curve: expected an \(N, 3\)"),
        (np.zeros((2, 3, 3, 3)), ValueError, "curve: expected"),
        (RING[:3], ValueError, "curve: chain has 3 points: at least 4"),
        (np.where(np.arange(60)[:, None] == 5, np.nan, RING), ValueError, "curve: point 5 is not finite"),
        (np.where(np.arange(60)[:, None] == 8, np.inf, RING), ValueError, "curve: point 8 is not finite"),
        (np.insert(RING, 10, RING[10], axis=0), ValueError, "curve: points 10 and 11 coincide"),
        ([["a", "b", "c"]] * 5, TypeError, "curve: expected an"),
        ("3_1", TypeError, "curve: expected"),
        (None, TypeError, "curve: expected"),
        (RING.astype(complex), TypeError, "curve: expected real"),
    ],
)
def test_bad_curves_name_the_argument(curve, error, message):
    with pytest.raises(error, match=message):
        knotflow.identify(curve)


def test_a_bad_curve_in_a_batch_is_named_or_skipped():
    batch = [RING, RING[:2], RING]
    with pytest.raises(ValueError, match=r"curves\[1\]: chain has 2 points"):
        knotflow.identify(batch)
    with pytest.raises(ValueError, match=r"curves\[2\]: expected an \(N, 3\)"):
        knotflow.identify([RING, RING, RING[:, :2]])
    knots = knotflow.identify(batch, on_error="none")
    assert knots[1] is None and knots[0].name == knots[2].name != "0_1"


def test_bad_options():
    with pytest.raises(ValueError, match="closure: unknown closure `mi`"):
        knotflow.identify(RING, closure="mi")
    with pytest.raises(TypeError, match="closed"):
        knotflow.identify(RING, closed="yes")
    with pytest.raises(ValueError, match="on_error"):
        knotflow.identify(RING, on_error="ignore")
    with pytest.raises(ValueError, match="budget"):
        knotflow.homfly(RING, budget=0)


@pytest.mark.parametrize(
    "keys, error, message",
    [
        (dict(flow="L99"), ValueError, "`flow`: unknown flow label `L99`"),
        (dict(flow={"abc": [0, 0, 0]}), ValueError, "`flow`"),
        (dict(flow={"spiral": 1}), ValueError, "unknown flow kind `spiral`"),
        (dict(stokes=-1.0), ValueError, "`stokes`: must be a finite number ≥ 0, got -1"),
        (dict(rigidity=float("nan")), ValueError, "`rigidity`"),
        (dict(length=2.0, points=16), ValueError, "`points`"),
        (dict(bdf_order=5), ValueError, "`bdf_order`"),
        (dict(accuracy="ultra"), ValueError, "`accuracy`"),
        (dict(contact_force="on"), ValueError, "`contact_force`: expected a number or `off`"),
        (dict(contact_tolerance=0.0), ValueError, r"`contact_tolerance`: must lie in \(0, 1\), got 0"),
        (dict(stokes="abc"), TypeError, "`stokes`"),
        (dict(points=-3), TypeError, "`points`"),
        (dict(flwo="L7"), TypeError, "unknown field `flwo`"),
        (dict(initial={"mode": 0, "amplitude": 0.1}), ValueError, "`initial.mode`"),
        (dict(initial={"file": "/nonexistent/curve.txt"}), ValueError, "`initial.file`: cannot read"),
        (dict(seed=object()), TypeError, "seed: cannot use a object"),
    ],
)
def test_bad_scene_keys_give_the_runners_messages(keys, error, message):
    with pytest.raises(error, match=message):
        knotflow.Simulation(**keys)


def test_bad_run_and_flow_arguments():
    sim = knotflow.Simulation(length=1.0, points=64, radius=0.02)
    with pytest.raises(ValueError, match="duration"):
        sim.run(-1.0)
    sim.run(0.25, knots=False)
    with pytest.raises(ValueError, match="samples_per_time"):
        sim.run(0.5, samples_per_time=10.0)
    with pytest.raises(ValueError, match="closure"):
        sim.run(0.5, closure="nope")
    with pytest.raises(ValueError, match="unknown flow label"):
        knotflow.Flow("L13")
    with pytest.raises(ValueError, match=r"points: expected an \(N, 3\)"):
        knotflow.Flow("L7").velocity(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="horizon"):
        knotflow.Flow("L7").ftle(horizon=0.0)
    with pytest.raises(ValueError, match="checkpoint"):
        knotflow.Checkpoint.from_json("{}")
