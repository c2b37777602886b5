"""Identification and localisation on numpy arrays, against `runner knots --json` (the Rust
API) on a corpus."""

from __future__ import annotations

import json
import pickle
import subprocess

import numpy as np
import pytest

import knotflow
from conftest import torus_knot, write_chains


def rust_reports(runner, tmp_path, chains, *args):
    path = tmp_path / "chains.txt"
    write_chains(path, chains)
    out = subprocess.run(
        [runner, "knots", str(path), "--json", *args], capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr
    return [json.loads(line) for line in out.stdout.splitlines()]


def test_identification_matches_the_rust_api_on_the_corpus(runner, tmp_path, curves):
    rust = rust_reports(runner, tmp_path, curves, "--locate")
    assert len(rust) == len(curves)
    ours = knotflow.identify(curves, locate=True)
    names = set()
    for i, (r, k) in enumerate(zip(rust, ours)):
        names.add(k.name)
        assert k.name == r["knot"], i
        assert k.candidates == r["candidates"], i
        assert k.chirality == r["chirality"], i
        assert k.signature == r["signature"], i
        assert [k.alexander.coefficients.get(e, 0) for e in range(len(r["alexander"]))] == r[
            "alexander"
        ], i
        assert sorted(k.jones.coefficients.items()) == [tuple(t) for t in r["jones"]], i
        if r["start"] is None:
            assert k.portion is None, i
        else:
            assert (k.portion.start, k.portion.end) == (r["start"], r["end"]), i
            assert k.portion.length == r["length"], i
    # The corpus exercises the names it is meant to, knotted and not.
    assert {"+3_1", "-3_1", "4_1", "0_1", "unknown"} <= names, names
    assert any("#" in n for n in names), names


def test_closed_curves_and_other_closures_match_the_rust_api(runner, tmp_path, curves):
    rings = curves[:6]
    rust = rust_reports(runner, tmp_path, rings, "--ring")
    assert [k.name for k in knotflow.identify(rings, closed=True)] == [r["knot"] for r in rust]
    for closure in ("direct", "stochastic"):
        rust = rust_reports(runner, tmp_path, curves[:8], "--closure", closure)
        ours = knotflow.identify(curves[:8], closure=closure)
        assert [k.name for k in ours] == [r["knot"] for r in rust], closure
        assert [k.agreement for k in ours] == [r["agreement"] for r in rust], closure


def test_a_batch_gives_what_each_curve_gives_alone(curves):
    batch = knotflow.identify(curves[:10], locate=True)
    for c, k in zip(curves[:10], batch):
        alone = knotflow.identify(c, locate=True)
        assert (alone.name, alone.alexander, alone.jones) == (k.name, k.alexander, k.jones)
        assert (alone.portion is None) == (k.portion is None)
        if k.portion is not None:
            assert (alone.portion.start, alone.portion.end) == (k.portion.start, k.portion.end)


def test_an_mn3_array_is_a_batch_and_lists_are_accepted():
    ring = torus_knot(2, 3, 120)
    stack = np.stack([ring, ring * [1, 1, -1]])
    knots = knotflow.identify(stack, closed=True)
    assert [k.name for k in knots] == ["+3_1", "-3_1"]
    assert knotflow.identify(ring.tolist(), closed=True).name == "+3_1"
    assert knotflow.identify([]) == []


def test_trefoil_invariants_and_portion():
    ring = torus_knot(2, 3, 200)
    k = knotflow.identify(ring, closed=True, homfly=True)
    assert k.name == "+3_1" and k.crossings == 3 and k.chirality == 1
    assert k.factors == ["+3_1"] and k.is_knotted
    assert str(k.alexander) == "1 - t + t^2" and k.alexander == "1 - t + t^2"
    assert k.alexander.coefficients == {0: 1, 1: -1, 2: 1}
    # The right-handed trefoil's Jones polynomial is -t^-4 + t^-3 + t^-1 or its mirror; it
    # has three terms with coefficients -1, 1, 1 in some order of exponents.
    assert sorted(k.jones.coefficients.values()) == [-1, 1, 1]
    # HOMFLY-PT of a trefoil: 2 v^2 - v^4 + v^2 z^2 (or its mirror v -> -1/v).
    h = k.homfly.coefficients
    assert sorted(h.values()) == [-1, 1, 2] and len(h) == 3
    assert knotflow.homfly(ring, closed=True) == k.homfly
    mirror = knotflow.homfly(ring * [1, 1, -1], closed=True)
    assert {(-v, z): c for (v, z), c in mirror.coefficients.items()} == h
    # Cut open, the knot is located and lies inside the chain.
    p = knotflow.locate(ring)
    assert p is not None and 0 <= p.start < p.end < len(ring)
    assert p.points == p.end - p.start + 1
    seg = np.linalg.norm(np.diff(ring, axis=0), axis=1)
    assert p.length == pytest.approx(seg[p.start : p.end].sum(), rel=1e-12)
    assert p.start_arclength == pytest.approx(seg[: p.start].sum(), rel=1e-12, abs=1e-15)
    assert knotflow.knot_core(ring).start == p.start


def test_unknot_and_polynomial_helpers():
    t = np.linspace(0, 2 * np.pi, 50, endpoint=False)
    circle = np.stack([np.cos(t), np.sin(t), 0 * t], axis=1)
    k = knotflow.identify(circle)
    assert k.name == "0_1" and not k.is_knotted and k.crossings == 0 and k.portion is None
    assert knotflow.locate(circle) is None
    assert str(knotflow.alexander(circle)) == "1"
    assert knotflow.jones([circle, circle]) == [knotflow.jones(circle)] * 2
    assert knotflow.homfly(circle).coefficients == {(0, 0): 1}


def test_results_pickle_and_repr():
    cp = knotflow.Simulation(length=1.0, points=64, radius=0.02).checkpoint()
    assert pickle.loads(pickle.dumps(cp)) == cp
    k = knotflow.identify(torus_knot(2, 3), locate=True)
    assert "3_1" in repr(k) and "Portion" in repr(k)


def test_batches_are_identical_at_any_thread_count(tmp_path, curves):
    """One rayon thread or all of them: the same knots and portions, bit for bit."""
    import os
    import sys

    (tmp_path / "curves.pkl").write_bytes(pickle.dumps(curves[:20]))
    script = (
        "import sys, json, pickle, knotflow\n"
        "cs = pickle.load(open(sys.argv[1], 'rb'))\n"
        "ks = knotflow.identify(cs, locate=True)\n"
        "print(json.dumps([[k.name, k.portion and [k.portion.start, k.portion.end, k.portion.length]] for k in ks]))\n"
    )
    outs = []
    for threads in ("1", "3"):
        env = {**os.environ, "RAYON_NUM_THREADS": threads}
        done = subprocess.run(
            [sys.executable, "-c", script, str(tmp_path / "curves.pkl")],
            capture_output=True, text=True, env=env,
        )
        assert done.returncode == 0, done.stderr
        outs.append(json.loads(done.stdout))
    assert outs[0] == outs[1]
    assert any(k[1] for k in outs[0])


def test_a_random_polygon_past_the_budget_is_an_honest_unknown_as_in_the_rust_api(
    runner, tmp_path
):
    # 100 points uniform in the cube: ~700 crossings, far past what the state sums afford.
    chain = np.random.default_rng(3).uniform(-1.0, 1.0, (100, 3))
    (rust,) = rust_reports(runner, tmp_path, [chain])
    k = knotflow.identify(chain)
    assert rust["limited"] is not None
    assert k.limited is not None and "skipped" in k.limited
    assert k.name == rust["knot"]
    assert k.diagram_crossings == rust["crossings"]
    # The determinant is exact whatever its size, and the same number the runner prints.
    det = rust["limited"]["determinant"]
    assert det is not None and f"|Δ(−1)| = {det}" in k.limited
    if det != "1":  # |Δ(−1)| ≠ 1 proves a knot
        assert k.is_knotted
