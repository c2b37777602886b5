"""Committed results files as pandas tables, and the reports' probability estimate."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

import knotflow
from knotflow import results, stats

pd = pytest.importorskip("pandas")


def committed(root):
    files = sorted(root.glob("results/*/*.jsonl"))
    assert files, "no committed results files"
    return files


def test_every_committed_results_file_loads(root):
    versions = set()
    for path in committed(root):
        per_real = results.load(path, per="realization")
        header = per_real.attrs["header"]
        # Version 1 (written before trajectories were keyed without their duration) is read
        # as it was; the quickstart is of the current version.
        assert header["format"] == results.FORMAT and header["version"] in (1, results.VERSION)
        versions.add(header["version"])
        assert len(per_real) == header["realizations"], path
        samples = results.load(path)
        assert len(samples) == per_real["samples"].sum(), path
        assert (samples["knot"] != "0_1").sum() == per_real["knotted"].sum(), path
        points = per_real.attrs["point_columns"]
        assert list(samples.columns[: len(points)]) == points
    assert results.VERSION in versions


def test_rows_hold_the_records_values(root):
    path = root / "results/quickstart/base.jsonl"
    lines = path.read_text().splitlines()
    first = json.loads(lines[1])
    df = results.load(path)
    real = results.load(path, per="realization")
    assert real.loc[0, "key"] == first["key"] and int(real.loc[0, "seed"]) == first["seed"]
    assert real.loc[0, "length"] == first["point"]["length"]
    rows = df[df["realization"] == first["realization"]]
    rows = rows[rows["length"] == first["point"]["length"]] if "length" in rows else rows
    (first_index, count), = first["series"]["times"]["indexed"]["runs"]
    per_time = first["series"]["times"]["indexed"]["per_time"]
    assert rows["time"].iloc[0] == first_index / per_time


def report_rows(path):
    """The probability table of a committed report: {point label: cells}."""
    text = path.read_text()
    lines = text.splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("| Point | Flow | N |"))
    header = [c.strip() for c in lines[start].strip("|").split("|")]
    rows = {}
    for line in lines[start + 2 :]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        rows[cells[0]] = dict(zip(header, cells))
    return rows


def number(cell):
    return float(re.match(r"[-+0-9.e]+", cell).group())


@pytest.mark.parametrize("name", ["quickstart/base", "fig2b/local"])
def test_probability_is_the_reports_estimate(root, name):
    figure, profile = name.split("/")
    df = results.load(root / f"results/{figure}/{profile}.jsonl")
    table = stats.probability(df)
    report = root / "results/reports" / (f"{figure}.md" if profile in ("base", "local") else f"{figure}.{profile}.md")
    rows = report_rows(report)
    assert len(table) == len(rows)
    keys = df.attrs["point_columns"]
    checked = 0
    def matches(label, est):
        cells = dict(part.split(" = ", 1) for part in label.split(", "))
        if set(cells) != set(keys):
            return False
        for k in keys:
            v = est[k]
            if isinstance(v, str) or not re.fullmatch(r"[-+0-9.e]+", cells[k]):
                if cells[k] != str(v):
                    return False
            elif not float(cells[k]) == pytest.approx(float(v), rel=1e-3):
                return False
        return True

    for _, est in table.iterrows():
        (label,) = [l for l in rows if matches(l, est)]
        row = rows[label]
        assert int(row["Samples"]) == est["samples"], label
        assert int(row["Knotted"]) == est["knotted"], label
        assert int(row["Realizations"]) == est["realizations"], label
        assert number(row["P"]) == pytest.approx(est["p"], rel=5e-3, abs=1e-12), label
        if 0 < est["knotted"] < est["samples"]:
            assert number(row["± honest"]) == pytest.approx(est["honest_error"], rel=5e-3, abs=1e-12)
            assert number(row["n_eff"]) == pytest.approx(est["effective_samples"], rel=5e-3)
            assert number(row["τ (turnover times)"]) == pytest.approx(est["tau"], rel=5e-3)
            assert row["Method"] == est["honest_error_method"], label
        else:
            # A constant indicator: τ, n_eff and the honest error are not measured (issue 21).
            assert row["± honest"] == row["n_eff"] == row["τ (turnover times)"] == "—", label
        checked += 1
    assert checked == len(rows) > 0


def test_estimate_on_plain_indicators():
    e = stats.estimate([np.array([False, False, True, True]), [0, 1, 0, 0]])
    assert (e["samples"], e["knotted"], e["realizations"]) == (8, 3, 2)
    assert e["p"] == 3 / 8
    assert e["interval_95_low"] <= e["p_corrected"] <= e["interval_95_high"]
    assert e["interval_method"].startswith("realizations")
    none = stats.estimate([np.zeros(100, bool)])
    assert none["p"] == 0 and none["upper_bound_95"] == pytest.approx(0.03)
    with pytest.raises(ValueError, match=r"realizations\[0\]: expected booleans"):
        stats.estimate([[0, 2]])


def test_unknown_versions_and_bad_tables_are_refused(root, tmp_path):
    src = (root / "results/quickstart/base.jsonl").read_text().splitlines()
    header = json.loads(src[0])
    header["version"] = 99
    bad = tmp_path / "v99.jsonl"
    bad.write_text("\n".join([json.dumps(header)] + src[1:]) + "\n")
    with pytest.raises(ValueError, match="header field `version` is 99, this runner reads versions 1 and 2"):
        results.load(bad)
    other = tmp_path / "other.jsonl"
    other.write_text('{"format": "something-else"}\n')
    with pytest.raises(ValueError, match="header field `format`"):
        results.load(other)
    damaged = tmp_path / "damaged.jsonl"
    damaged.write_text("\n".join(src[:3] + ["{not json"] + src[4:]) + "\n")
    with pytest.raises(ValueError, match="line 4"):
        results.load(damaged)
    with pytest.raises(OSError):
        results.load(tmp_path / "missing.jsonl")
    with pytest.raises(ValueError, match="per"):
        results.load(root / "results/quickstart/base.jsonl", per="point")
    per_real = results.load(root / "results/quickstart/base.jsonl", per="realization")
    with pytest.raises(ValueError, match="per='sample'"):
        stats.probability(per_real)
    with pytest.raises(TypeError, match="df"):
        stats.probability([1, 2, 3])
