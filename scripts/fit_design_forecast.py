#!/usr/bin/env python3
"""Where do turnover times constrain λc and δ of P = A (λ − λc)^δ? A Fisher forecast.

Reads a target profile's compact results (default: fig2b target_128). Each point's variance
of P is taken from its own 95 % interval at its last complete round, as
Var = P (1 − P) τ / T with T the analysed turnover times, which defines τ, the turnover
times per independent sample that the knots' lifetimes impose there. Then, for an assumed true
law (the paper's λc, δ with A refitted, and two others), the Fisher matrix of (ln A, λc, δ)
gives σ(λc) and σ(δ) for any allocation of turnover times over the points, and a CPU cost
per turnover time from the records' `computed.cpu_seconds` prices each one.

Usage: scripts/fit_design_forecast.py [results/fig2b/target_128.jsonl]
"""
import json
import sys
from collections import defaultdict

import numpy as np

path = sys.argv[1] if len(sys.argv) > 1 else "results/fig2b/target_128.jsonl"
lines = [json.loads(l) for l in open(path)]
header, records = lines[0], lines[1:]

# CPU seconds per simulated turnover time at each length.
cpu_sum, time_sum = defaultdict(float), defaultdict(float)
for r in records:
    length = r["point"]["length"]
    cpu_sum[length] += r["computed"]["cpu_seconds"]
    time_sum[length] += r["duration"]
cpu = {length: cpu_sum[length] / time_sum[length] for length in cpu_sum}


def transient(length):
    # fig2b target_128's transient_law: 300 up to λ = 10, rising to 500 at λ = 12.
    return 300.0 if length <= 10 else 300.0 + 100.0 * (length - 10)


points = []  # (length, P, analysed turnover times, τ or None, analysed fraction)
for t in header["targets"]:
    length, p = t["point"]["length"], t["p"]
    analysed = t["duration"] - transient(length)
    T = t["realizations"] * analysed
    tau = None
    if p and p > 0:
        low, high = t["interval_95"]
        var = ((high - low) / (2 * 1.96)) ** 2
        tau = var * T / (p * (1 - p))
    points.append((length, p, T, tau, analysed / t["duration"]))

print("point  P  analysed turnover times  τ (turnover times per independent sample)  CPU s per turnover time")
for length, p, T, tau, _ in points:
    print(f"λ = {length:5}  {p:.3g}  {T:.0f}  {'–' if tau is None else f'{tau:.1f}'}  {cpu[length]:.4f}")


def covariance(alloc, law, tau_onset=None):
    """Covariance of (ln A, λc, δ) with `alloc[λ]` analysed turnover times at each point."""
    a, lc, d = law
    F = np.zeros((3, 3))
    for length, _, _, tau, _ in points:
        if length <= lc or alloc.get(length, 0) <= 0:
            continue
        if tau_onset is not None and length == min(l for l, p, *_ in points if p):
            tau = tau_onset
        P = a * (length - lc) ** d
        var = P * (1 - P) * (tau if tau else 1.0) / alloc[length]
        g = np.array([P, -a * d * (length - lc) ** (d - 1), P * np.log(length - lc)])
        F += np.outer(g, g) / var
    return np.linalg.inv(F)


def sigmas(alloc, law, tau_onset=None):
    c = covariance(alloc, law, tau_onset)
    return np.sqrt(c[1, 1]), np.sqrt(c[2, 2])


def cpu_hours(extra):
    """CPU of `extra[λ]` more analysed turnover times, transients included."""
    frac = {length: f for length, *_, f in points}
    return sum(extra[l] / frac[l] * cpu[l] for l in extra) / 3600


now = {length: T for length, _, T, _, _ in points}
# Every point at round 3 (32 realizations), then every point at its 40 000 budget.
round3 = {l: 32 * (1000 - transient(l)) for l in now}
budget = {l: 40 * (1000 - transient(l)) for l in now}
to_budget = {l: budget[l] - round3[l] for l in now}
cost = cpu_hours(to_budget)
onset = min(l for l, p, *_ in points if p)
same_at_onset = dict(round3)
same_at_onset[onset] += cost * 3600 / cpu[onset] * (1000 - transient(onset)) / 1000

laws = {
    "paper's (2.1, 2.9), A refitted 4.55e-4": (4.55e-4, 2.1, 2.9),
    "(1.8, 2.6), A 6e-4": (6e-4, 1.8, 2.6),
    "(2.3, 3.1), A 3e-4": (3e-4, 2.3, 3.1),
}
print(f"\nround 3 → every point at its budget costs {cost:.2f} CPU-h; the same CPU at λ = {onset} instead")
print("law | τ at the onset | σ(λc), σ(δ) at round 3 | every point at 40 000 | the same CPU at the onset")
for name, law in laws.items():
    for tau_onset in (None, 6.0, 16.0):
        row = [sigmas(a, law, tau_onset) for a in (round3, budget, same_at_onset)]
        cells = " | ".join(f"{s[0]:.2f}, {s[1]:.2f}" for s in row)
        label = "measured" if tau_onset is None else f"{tau_onset:g}"
        print(f"{name} | {label} | {cells}")

print("\nuniform scaling of round 3 (paper's law): turnover times × k → σ(λc), σ(δ)")
for k in (1, 2, 4, 8, 16):
    s = sigmas({l: k * round3[l] for l in round3}, laws["paper's (2.1, 2.9), A refitted 4.55e-4"])
    print(f"  k = {k:2}: {s[0]:.3f}, {s[1]:.3f}, CPU-h of the whole design {cpu_hours({l: k * round3[l] for l in round3}):.1f}")

print(f"\nλ = {onset} raised to B turnover times (the other points at their 40 000), paper's law:")
for B in (40000, 80000, 160000, 320000):
    a = dict(budget)
    a[onset] = B / 1000 * (1000 - transient(onset))
    s = sigmas(a, laws["paper's (2.1, 2.9), A refitted 4.55e-4"])
    extra = cpu_hours({onset: a[onset] - budget[onset]})
    print(f"  B = {B}: σ(λc) = {s[0]:.3f}, σ(δ) = {s[1]:.3f}, {extra:.2f} CPU-h beyond the budget")
