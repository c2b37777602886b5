"""Knot identification and localisation at N = 1536 on 24 chains: knotflow, and Topoly when it
is installed (`pip install topoly`), in the same run.

    python bench.py [--chains 24] [--points 1536] [--topoly-default-chains 2]
                    [--topoly-locate-chains 1] [--topoly-matrix-density 128]

The chains are fiber-like (a tangent turned by a small random rotation each unit step and
pulled inwards outside a sphere of radius 1.5·√N: the recipe of engine/benches/knot.rs, with
numpy's generator), seeded 0, 1, … Times are wall seconds for the whole set; "per chain" divides
by the chains timed. knotflow's batch runs on every core (rayon, GIL released); its serial
column calls it one chain at a time. Topoly is run as its users call it: `alexander` with its
default closure (Closure.TWO_POINTS, 200 random closures, its own worker pool) and with one
deterministic closure (Closure.MASS_CENTER); the default takes minutes per chain at this N, so
it is timed on `--topoly-default-chains` chains. Its localisation is the knot fingerprint
matrix (`alexander(..., matrix=True)`, one subchain every `--topoly-matrix-density` points)
read by `find_spots`, timed on `--topoly-locate-chains` knotted chains.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import time

import numpy as np

import knotflow


def unsigned(name: str) -> str:
    """A knot name without chirality marks, factor by factor (Topoly writes none)."""
    return "#".join(factor.lstrip("+-") for factor in name.split("#"))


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


class Rows(list):
    """The table's rows, each also printed when measured (a slow Topoly step loses nothing)."""

    def append(self, row):
        what, seconds, n = row
        print(f"  {what}: {seconds:.3f} s for {n} chains", flush=True)
        super().append(row)


def topoly_name(result) -> str:
    """Topoly's answer for one chain: its most probable knot ('0_1' for the unknot)."""
    if isinstance(result, dict):
        if not result:
            return "0_1"
        return max(result.items(), key=lambda kv: kv[1])[0]
    return str(result)


def _fingerprint(chains, density, queue) -> None:
    import topoly

    spots = []
    for c in chains:
        m = topoly.alexander(
            c, closure=topoly.Closure.MASS_CENTER, tries=1, matrix=True, matrix_density=density
        )
        spots.append(topoly.find_spots(m))
    queue.put(spots)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--chains", type=int, default=24)
    ap.add_argument("--points", type=int, default=1536)
    ap.add_argument("--topoly-locate-chains", type=int, default=1)
    ap.add_argument("--topoly-default-chains", type=int, default=2)
    ap.add_argument("--topoly-matrix-density", type=int, default=128)
    ap.add_argument("--topoly-locate-timeout", type=float, default=300.0)
    args = ap.parse_args()
    chains = [fiber_like(args.points, s) for s in range(args.chains)]
    rows = Rows()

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
        t_tm, tm = timed(
            lambda: [topoly.alexander(c, closure=topoly.Closure.MASS_CENTER, tries=1) for c in lists]
        )
        rows.append(("topoly alexander (MASS_CENTER, 1 closure)", t_tm, len(chains)))
        d = min(args.topoly_default_chains, len(chains))
        t_tp, tp = timed(lambda: [topoly.alexander(c) for c in lists[:d]])
        rows.append(("topoly alexander (default: TWO_POINTS, 200 closures)", t_tp, d))
        for label, answers in (("MASS_CENTER", tm), ("TWO_POINTS", tp)):
            got = [topoly_name(a) for a in answers]
            agree = sum(unsigned(g) == unsigned(n) for g, n in zip(got, names))
            print(f"topoly ({label}) names: {got}")
            print(f"  same (unsigned) name as knotflow on {agree}/{len(got)} chains")
        k = min(args.topoly_locate_chains, len(chains))
        if k > 0:
            knotted = [i for i, n in enumerate(names) if n != "0_1"][:k] or list(range(k))
            sub = [lists[i] for i in knotted]

            # In a child process with a time limit: the fingerprint matrix can take hours.
            ctx = multiprocessing.get_context("fork")
            queue = ctx.Queue()
            child = ctx.Process(
                target=_fingerprint, args=(sub, args.topoly_matrix_density, queue)
            )
            start = time.perf_counter()
            child.start()
            child.join(args.topoly_locate_timeout)
            t_fp = time.perf_counter() - start
            what = f"topoly matrix (density {args.topoly_matrix_density}) + find_spots, chains {knotted}"
            if child.is_alive():
                child.terminate()
                child.join()
                rows.append((what + f": stopped after {args.topoly_locate_timeout} s", t_fp, len(sub)))
            else:
                rows.append((what, t_fp, len(sub)))
                print(f"topoly find_spots: {queue.get()}")
            print(
                "knotflow portions of the same chains: "
                + ", ".join(
                    f"{located[i].portion.start}-{located[i].portion.end}"
                    for i in knotted
                    if located[i].portion
                )
            )

    cores = os.cpu_count()
    print(f"\nN = {args.points}, {args.chains} chains, {cores} cores")
    print("| what | chains | wall s | per chain (ms) |")
    print("|---|---|---|---|")
    for what, seconds, n in rows:
        print(f"| {what} | {n} | {seconds:.3f} | {1000 * seconds / n:.1f} |")


if __name__ == "__main__":
    main()
