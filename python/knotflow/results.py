"""Compact results files (``results/<name>/<profile>.jsonl``) as pandas tables.

The file is read by the runner's own reader (format ``knotflow-compact-results``, version 1):
each realization's settings are checked against its key, and a file of another format or
version is refused with a ``ValueError`` that says which.
"""

from __future__ import annotations

import os
from typing import Any, Dict, List, Union

import numpy as np

from . import _core

#: The format and layout version this package reads.
FORMAT: str = _core.RESULTS_FORMAT
VERSION: int = _core.RESULTS_VERSION

_REALIZATION_COLUMNS = [
    "realization",
    "seed",
    "outcome",
    "error",
    "recoveries",
    "samples",
    "knotted",
    "wall_seconds",
    "steps",
    "samples_per_time",
    "duration",
    "transient",
    "key",
]
_SAMPLE_COLUMNS = ["time", "knot", "portion_start", "portion_end", "portion_length"]


def load(path: Union[str, "os.PathLike[str]"], per: str = "sample"):
    """Read a compact results file into a pandas DataFrame.

    Parameters
    ----------
    path : str or path
        e.g. ``"results/fig2b/local.jsonl"``.
    per : ``"sample"`` (default) or ``"realization"``
        One row per analysed sample: the point's sweep keys (``flow``, ``length``, ...),
        ``realization``, ``seed``, ``outcome``, ``samples_per_time``, then ``time``, ``knot``
        (``0_1`` unknotted, ``?`` a failed analysis), ``portion_start``, ``portion_end``
        (grid indices of the knotted portion, −1 where none was located) and
        ``portion_length`` (its arc length, 0 where none). Or one
        row per realization: the sweep keys, ``realization``, ``seed``, ``outcome``
        (``completed``, ``recovered``, ``failed``), ``error``, ``recoveries``, ``samples``,
        ``knotted``, ``wall_seconds``, ``steps``, run settings and the cache ``key``.

    ``df.attrs`` holds ``header`` (the file's header: name, profile, engine version, FTLE),
    ``point_columns`` (the sweep keys) and ``per``.

    Raises ``ValueError`` for a file of another format or version (or a damaged line, named),
    ``OSError`` when it cannot be read.
    """
    import pandas as pd

    if per not in ("sample", "realization"):
        raise ValueError(f"per: expected 'sample' or 'realization', got {per!r}")
    raw: Dict[str, Any] = _core.read_results(os.fspath(path))
    realizations: List[Dict[str, Any]] = raw["realizations"]
    point_columns: List[str] = []
    for r in realizations:
        for k in r["point"]:
            if k not in point_columns:
                point_columns.append(k)
    clash = [k for k in point_columns if k in _REALIZATION_COLUMNS + _SAMPLE_COLUMNS]
    if clash:
        raise ValueError(f"{path}: sweep keys {clash} clash with the table's own columns")
    rows = []
    for r in realizations:
        row = {k: r["point"].get(k) for k in point_columns}
        row.update({k: r[k] for k in _REALIZATION_COLUMNS})
        rows.append(row)
    table = pd.DataFrame(rows, columns=point_columns + _REALIZATION_COLUMNS)
    if len(table):
        table["seed"] = table["seed"].astype(np.uint64)
    if per == "realization":
        out = table
    else:
        s = raw["samples"]
        record = np.asarray(s["record"], dtype=np.int64)
        keep = point_columns + ["realization", "seed", "outcome", "samples_per_time"]
        out = table[keep].iloc[record].reset_index(drop=True)
        out["time"] = np.asarray(s["time"])
        out["knot"] = pd.Series(s["knot"], dtype="object")
        out["portion_start"] = np.asarray(s["start"])
        out["portion_end"] = np.asarray(s["end"])
        out["portion_length"] = np.asarray(s["length"])
    out.attrs["header"] = raw["header"]
    out.attrs["point_columns"] = point_columns
    out.attrs["per"] = per
    out.attrs["path"] = os.fspath(path)
    return out


def snapshots(path: Union[str, "os.PathLike[str]"]):
    """The conformations a results file keeps for figures, as a list of dicts: the point's
    sweep keys under ``point``, ``realization``, ``time``, ``knot``, ``start`` and ``end`` of
    the knotted portion (−1 where none) and ``positions``, an ``(N, 3)`` array."""
    raw = _core.read_results(os.fspath(path))
    out = []
    for r in raw["realizations"]:
        for s in r["snapshots"]:
            out.append({"point": r["point"], "realization": r["realization"], **s})
    return out
