"""Shared fixtures: the repository root, the `runner` binary (the Rust API the package is
checked against) and a corpus of curves."""

from __future__ import annotations

import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT


@pytest.fixture(scope="session")
def runner() -> str:
    """`runner`, from KNOTFLOW_RUNNER or built here (a no-op after `cargo test --release`)."""
    given = os.environ.get("KNOTFLOW_RUNNER")
    if given:
        return given
    subprocess.run(
        ["cargo", "build", "--release", "--quiet", "--bin", "runner"], cwd=ROOT, check=True
    )
    return str(ROOT / "target" / "release" / "runner")


def torus_knot(p: int, q: int, n: int = 240) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 2 + np.cos(q * t)
    return np.stack([r * np.cos(p * t), r * np.sin(p * t), -np.sin(q * t)], axis=1)


def figure_eight(n: int = 240) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 2 + np.cos(2 * t)
    return np.stack([r * np.cos(3 * t), r * np.sin(3 * t), np.sin(4 * t)], axis=1)


def fiber_walk(n: int, seed: int, radius: float) -> np.ndarray:
    """A smooth walk of unit steps whose tangent turns a little each step and is pulled inwards
    outside a sphere (engine/benches/knot.rs's recipe, numpy's generator): knotted often
    enough, and never so tangled that an invariant gets expensive."""
    rng = np.random.default_rng(seed)
    p, t = np.zeros(3), np.array([1.0, 0.0, 0.0])
    out = np.empty((n, 3))
    for i in range(n):
        out[i] = p
        t = t + 0.3 * rng.uniform(-1, 1, 3)
        r = np.linalg.norm(p)
        if r > radius:
            t = t - 0.3 * p / r
        t /= np.linalg.norm(t)
        p = p + t
    return out


def open_from_ring(ring: np.ndarray, shift: int = 0) -> np.ndarray:
    """A ring cut open at point `shift` (the ends stay next to each other)."""
    return np.roll(ring, -shift, axis=0)


def corpus() -> list:
    """Open curves: torus knots (both handednesses), figure eights, a composite, fiber-like walks."""
    rng = np.random.default_rng(20261219)
    curves = []
    for p, q in [(2, 3), (3, 2), (2, 5), (2, 7), (3, 4)]:
        for shift in (0, 37):
            curves.append(open_from_ring(torus_knot(p, q), shift))
    curves.append(open_from_ring(torus_knot(2, 3) * [1, 1, -1], 11))  # mirror
    curves.append(figure_eight())
    curves.append(open_from_ring(figure_eight() + rng.normal(scale=0.01, size=(240, 3)), 50))
    # Two trefoils one after the other, joined by a straight piece: 3_1#3_1.
    a = open_from_ring(torus_knot(2, 3), 0)
    b = open_from_ring(torus_knot(2, 3), 0) + [12.0, 0, 0]
    curves.append(np.concatenate([a, b]))
    # Seeds 0..29 of N = 150, 160, ...: unknots, 3_1 and 4_1 of both kinds, 5_1, 5_2, `unknown`.
    for s in range(30):
        n = 150 + 10 * s
        curves.append(fiber_walk(n, s, 0.9 * np.sqrt(n)))
    return curves


@pytest.fixture(scope="session")
def curves() -> list:
    return corpus()


def write_chains(path: pathlib.Path, chains: list) -> None:
    """KymoKnot's format (N, then N lines), with every double written exactly."""
    with open(path, "w") as f:
        for c in chains:
            f.write(f"{len(c)}\n")
            for x, y, z in c:
                f.write(f"{float(x)!r} {float(y)!r} {float(z)!r}\n")
