"""Statistics of knotting, computed by the engine's estimators (``engine::stats``).

:func:`probability` gives, per parameter point, the estimate and error bars that the reports'
probability table prints: P, the binomial error, the spread between realizations, batch
means, the autocorrelation time τ, n_eff and the "honest" error with the method chosen.
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from . import _core

_COLUMNS = [
    "p",
    "honest_error",
    "honest_error_method",
    "binomial_error",
    "between_realizations_error",
    "batch_means_error",
    "batch_length",
    "autocorrelation_time",
    "tau",
    "effective_samples",
    "samples",
    "knotted",
    "realizations",
    "upper_bound_95",
    "fit_sigma",
    "p_corrected",
    "interval_95_low",
    "interval_95_high",
    "interval_method",
    "upper_bound_95_correlated",
]


def estimate(realizations: Sequence[Any]) -> Dict[str, Any]:
    """The engine's estimate from knotted/unknotted indicators, one sequence per realization.

    Each item is a 1-d boolean array (True = knotted) in time order. Returns a dict: ``p``,
    ``honest_error``, ``honest_error_method``, ``binomial_error``,
    ``between_realizations_error``, ``batch_means_error``, ``batch_length``,
    ``autocorrelation_time`` (in samples), ``effective_samples``, ``samples``, ``knotted``,
    ``realizations``, ``upper_bound_95`` (3/n where no sample is knotted), ``fit_sigma``, and
    the start-corrected estimate ``p_corrected`` with its 95 % interval ``interval_95_low``,
    ``interval_95_high`` (``interval_method``) and ``upper_bound_95_correlated``.
    """
    if isinstance(realizations, np.ndarray) and realizations.ndim == 1:
        realizations = [realizations]
    arrays = []
    for i, r in enumerate(realizations):
        a = np.asarray(r)
        if a.ndim != 1:
            raise ValueError(f"realizations[{i}]: expected a 1-d sequence, got shape {a.shape}")
        if a.dtype != np.bool_:
            if not np.isin(a, (0, 1)).all():
                raise ValueError(f"realizations[{i}]: expected booleans (True = knotted)")
            a = a.astype(bool)
        arrays.append(np.ascontiguousarray(a))
    return _core.probability(arrays)


def probability(df, by: Optional[Sequence[str]] = None):
    """Knot probability per parameter point of a table from ``results.load(path)``.

    ``df`` has one row per sample (``per="sample"``, the default of ``load``); a sample is
    knotted when its ``knot`` is not ``0_1`` (a failed analysis, ``?``, counts as knotted, as in
    the reports). Rows are grouped by ``by`` (default: the file's sweep keys,
    ``df.attrs["point_columns"]``), each realization's samples kept in time order, and passed to
    the engine's estimator, so the numbers are those of the report's probability table.

    Returns a DataFrame with one row per point: its keys, then ``p``, ``honest_error``,
    ``honest_error_method``, ``binomial_error``, ``between_realizations_error``,
    ``batch_means_error``, ``batch_length``, ``autocorrelation_time`` (samples), ``tau``
    (turnover times), ``effective_samples``, ``samples``, ``knotted``, ``realizations``,
    ``upper_bound_95``, ``fit_sigma``, ``p_corrected``, ``interval_95_low``,
    ``interval_95_high``, ``interval_method`` and ``upper_bound_95_correlated``.
    """
    import pandas as pd

    if not isinstance(df, pd.DataFrame):
        raise TypeError(f"df: expected a pandas DataFrame, got {type(df).__name__}")
    if df.attrs.get("per") == "realization" or "knot" not in df.columns:
        raise ValueError(
            "df: needs one row per sample with a `knot` column: "
            "use knotflow.results.load(path) (per='sample')"
        )
    for c in ("realization", "time"):
        if c not in df.columns:
            raise ValueError(f"df: missing column `{c}`")
    keys: List[str] = list(by) if by is not None else list(df.attrs.get("point_columns", []))
    missing = [k for k in keys if k not in df.columns]
    if missing:
        raise ValueError(f"by: columns {missing} are not in the table")
    rows = []
    groups = [((), df)] if not keys else df.groupby(keys, sort=False, dropna=False)
    for point, group in groups:
        point = point if isinstance(point, tuple) else (point,)
        # The reports' order: realizations by index (stable), samples in file order.
        reals = []
        for _, r in sorted(group.groupby("realization", sort=False), key=lambda kv: kv[0]):
            reals.append(np.asarray(r["knot"].to_numpy() != "0_1", dtype=bool))
        e = estimate(reals)
        per_time = group["samples_per_time"].iloc[0] if "samples_per_time" in group else np.nan
        e["tau"] = e["autocorrelation_time"] / per_time
        row = dict(zip(keys, point))
        row.update({c: e[c] for c in _COLUMNS})
        rows.append(row)
    return pd.DataFrame(rows, columns=keys + _COLUMNS)
