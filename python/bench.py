"""Knot identification and localisation at N = 1536 on 24 chains: knotflow, and Topoly when it
is installed (`pip install topoly`), in the same run.

    python bench.py [--chains 24] [--points 1536] [--topoly-locate-chains 1]

The chains are fiber-like (a tangent turned by a small random rotation each unit step and
pulled inwards outside a sphere of radius 1.5·√N: the recipe of engine/benches/knot.rs, with
numpy's generator), seeded 0, 1, … Times are wall seconds for the whole set; "per chain" divides
by the chains timed. knotflow's batch runs on every core (rayon, GIL released); its serial
column calls it one chain at a time. Topoly is run as its users call it: `alexander` with its
default closure (Closure.TWO_POINTS, 200 random closures, its own worker pool) and with one
deterministic closure (Closure.MASS_CENTER); its localisation is the knot fingerprint matrix
(`alexander(..., matrix=True)`) read by `find_spots`, over every subchain, so it is timed on
fewer chains (`--topoly-locate-chains`).
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import knotflow


def fiber_like(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    radius = 1.5 * np.sqrt(n)
    p = np.zeros(3)
    t = np.array([1.0, 0.0, 0.0])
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


def timed(f):
    start = time.perf_counter()
    value = f()
    return time.perf_counter() - start, value


def topoly_name(result) -> str:
    """Topoly's answer for one chain: its most probable knot ('0_1' for the unknot)."""
    if isinstance(result, dict):
        if not result:
            return "0_1"
        return max(result.items(), key=lambda kv: kv[1])[0]
    return str(result)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--chains", type=int, default=24)
    ap.add_argument("--points", type=int, default=1536)
    ap.add_argument("--topoly-locate-chains", type=int, default=1)
    args = ap.parse_args()
    chains = [fiber_like(args.points, s) for s in range(args.chains)]
    rows = []

    t_id, knots = timed(lambda: knotflow.identify(chains))
    rows.append(("knotflow identify (batch, all cores)", t_id, len(chains)))
    t_ser, serial = timed(lambda: [knotflow.identify(c) for c in chains])
    rows.append(("knotflow identify (one chain at a time)", t_ser, len(chains)))
    assert [k.name for k in serial] == [k.name for k in knots]
    t_loc, located = timed(lambda: knotflow.identify(chains, locate=True))
    rows.append(("knotflow identify + locate (batch, all cores)", t_loc, len(chains)))
    t_locs, _ = timed(lambda: [knotflow.locate(c) for c in chains])
    rows.append(("knotflow locate (one chain at a time)", t_locs, len(chains)))

    names = [k.name for k in knots]
    print(f"{args.chains} chains of N = {args.points}: " + ", ".join(names))
    print(
        "knotted portions (points): "
        + ", ".join(f"{k.portion.start}-{k.portion.end}" for k in located if k.portion)
    )

    try:
        import topoly
    except ImportError:
        topoly = None
        print("topoly: not installed (pip install topoly)")
    if topoly is not None:
        lists = [c.tolist() for c in chains]
        t_tp, tp = timed(lambda: [topoly.alexander(c) for c in lists])
        rows.append(("topoly alexander (TWO_POINTS, 200 closures)", t_tp, len(chains)))
        t_tm, tm = timed(
            lambda: [topoly.alexander(c, closure=topoly.Closure.MASS_CENTER, tries=1) for c in lists]
        )
        rows.append(("topoly alexander (MASS_CENTER, 1 closure)", t_tm, len(chains)))
        agree = sum(
            topoly_name(a).lstrip("+-") == n.lstrip("+-") or (n == "0_1" and topoly_name(a) == "0_1")
            for a, n in zip(tp, names)
        )
        print(f"topoly (TWO_POINTS) names: {[topoly_name(a) for a in tp]}")
        print(f"topoly agrees with knotflow (unsigned names) on {agree}/{len(chains)} chains")
        k = min(args.topoly_locate_chains, len(chains))
        if k > 0:
            knotted = [i for i, n in enumerate(names) if n != "0_1"][:k] or list(range(k))
            sub = [lists[i] for i in knotted]

            def fingerprint():
                spots = []
                for c in sub:
                    m = topoly.alexander(
                        c, closure=topoly.Closure.MASS_CENTER, tries=1, matrix=True
                    )
                    spots.append(topoly.find_spots(m))
                return spots

            t_fp, spots = timed(fingerprint)
            rows.append((f"topoly matrix + find_spots (knotted chains {knotted})", t_fp, len(sub)))
            print(f"topoly find_spots: {spots}")
            print(
                "knotflow portions of the same chains: "
                + ", ".join(f"{located[i].portion.start}-{located[i].portion.end}" for i in knotted if located[i].portion)
            )

    cores = os.cpu_count()
    print(f"\nN = {args.points}, {args.chains} chains, {cores} cores")
    print("| what | chains | wall s | per chain (ms) |")
    print("|---|---|---|---|")
    for what, seconds, n in rows:
        print(f"| {what} | {n} | {seconds:.3f} | {1000 * seconds / n:.1f} |")


if __name__ == "__main__":
    main()
