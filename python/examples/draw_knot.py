"""Draw a knotted fiber conformation, coloured by its knotted portion.

    python examples/draw_knot.py [RESULTS.jsonl] [OUT.png]

Takes the first knotted conformation kept in a committed results file (default
results/fig2b/local.jsonl), identifies and locates its knot with knotflow, and draws the fiber
in 3D: grey outside the knotted portion, coloured along it. Writes OUT.png (default
knotted_fiber.png).
"""

from __future__ import annotations

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import knotflow  # noqa: E402
from knotflow import results  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main() -> None:
    path = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "results/fig2b/local.jsonl"
    out = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else pathlib.Path("knotted_fiber.png")
    knotted = [s for s in results.snapshots(path) if s["knot"] not in (None, "0_1", "?")]
    if not knotted:
        sys.exit(f"{path}: no knotted conformation among its snapshots")
    # A simple knot (up to 6 crossings) whose knotted portion has the most points: the
    # easiest to see.
    def simple(s):
        return all(int(f.lstrip("+-").split("_")[0].rstrip("an")) <= 6 for f in s["knot"].split("#"))

    snap = max(knotted, key=lambda s: (s["knot"] != "unknown" and simple(s), s["end"] - s["start"]))
    x = snap["positions"]
    knot = knotflow.identify(x, locate=True)
    p = knot.portion
    print(
        f"{path.name}: point {snap['point']}, realization {snap['realization']}, t = {snap['time']}: "
        f"{knot.name} (stored {snap['knot']}), portion {p.start}..{p.end}, arc length {p.length:.3f}"
    )

    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="3d")
    ax.plot(*x.T, color="0.7", lw=2, label="fiber")
    core = x[p.start : p.end + 1]
    colours = plt.cm.plasma(np.linspace(0, 1, len(core) - 1))
    for i in range(len(core) - 1):
        ax.plot(*core[i : i + 2].T, color=colours[i], lw=3.5)
    ax.scatter(*x[[0, -1]].T, color="k", s=12, label="ends")
    ax.set_title(
        f"{knot.name}: knotted portion {p.start}–{p.end} of {len(x)} points ({p.length:.2f} of "
        f"{np.linalg.norm(np.diff(x, axis=0), axis=1).sum():.2f})"
    )
    # Look along the direction in which the knotted portion is thinnest, so that its
    # crossings show.
    normal = np.linalg.svd(core - core.mean(0))[2][2]
    normal = normal if normal[2] >= 0 else -normal
    ax.view_init(
        elev=np.degrees(np.arcsin(normal[2])), azim=np.degrees(np.arctan2(normal[1], normal[0]))
    )
    ax.set_axis_off()  # the orientation is arbitrary; the title gives the lengths
    span = (x.max(0) - x.min(0)).max() / 2
    centre = (x.max(0) + x.min(0)) / 2
    for set_lim, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        set_lim(c - span, c + span)
    ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
