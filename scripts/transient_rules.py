"""Synthetic check of transient rules (docs/accuracy-and-performance.md, "A transient per point").

Alternating knotted/unknotted process: unknotted waits exponential with rate
k(t) = k (1 - exp(-t/T)) (a straight start that needs time to crumple), knotted lifetimes
exponential with mean tau; 4 samples per turnover time, realizations of 1000 turnover times.
Compares reading from t = 300, from an MSER truncation, from a sequential early-low rule,
and from t = 500: bias of the pooled P and coverage of a jackknife-t 95 % interval.

    python3 scripts/transient_rules.py T k tau realizations trials
"""
import sys

import numpy as np
from scipy import stats

rng = np.random.default_rng(1)


def realization(T, k, tau, duration=1000.0, per_time=4):
    t, state, switches = 0.0, 0, []
    while t < duration:
        if state == 0:
            while True:  # thinning of the rising rate
                t += rng.exponential(1 / k)
                if t >= duration or T <= 0 or rng.random() < 1 - np.exp(-t / T):
                    break
        else:
            t += rng.exponential(tau)
        switches.append(t)
        state ^= 1
    times = np.arange(0, duration * per_time + 1) / per_time
    return times, np.searchsorted(switches, times, side="right") % 2 == 1


def early_low(series):
    d = np.array([f[: round(len(f) / 3)].mean() - f[round(len(f) / 3):].mean() for f in series])
    half = stats.t.ppf(0.975, len(d) - 1) * d.std(ddof=1) / np.sqrt(len(d))
    return d.mean() + half < 0


def interval(series):
    k = np.array([f.sum() for f in series], float)
    n = np.array([len(f) for f in series], float)
    r = len(k)
    jack = np.array([(k.sum() - k[i]) / (n.sum() - n[i]) for i in range(r)])
    se = np.sqrt((r - 1) / r * ((jack - jack.mean()) ** 2).sum())
    p, q = k.sum() / n.sum(), stats.t.ppf(0.975, r - 1)
    return p, p - q * se, p + q * se


def sequential(times, series, floor=300.0, step=50.0, cap=650.0):
    t0 = floor
    while t0 < cap and early_low([f[times >= t0] for f in series]):
        t0 += step
    return t0


def mser(times, series, floor=300.0, batch=10.0):
    edges = np.arange(floor, times[-1] + 1e-9, batch)
    y = np.array([np.mean([f[(times >= a) & (times < b)].mean() for f in series])
                  for a, b in zip(edges[:-1], edges[1:])])
    n = len(y)
    cost = [((y[d:] - y[d:].mean()) ** 2).sum() / (n - d) ** 2 for d in range(n // 2 + 1)]
    return floor + int(np.argmin(cost)) * batch


def main():
    T, k, tau = (float(a) for a in sys.argv[1:4])
    realizations, trials = int(sys.argv[4]), int(sys.argv[5])
    p_true = k * tau / (1 + k * tau)
    rules = {"300": lambda t, s: 300.0, "mser": mser, "sequential": sequential,
             "500": lambda t, s: 500.0}
    out = {name: [] for name in rules}
    for _ in range(trials):
        runs = [realization(T, k, tau) for _ in range(realizations)]
        times, series = runs[0][0], [f for _, f in runs]
        for name, rule in rules.items():
            t0 = rule(times, series)
            p, low, high = interval([f[times >= t0] for f in series])
            out[name].append((p, low <= p_true <= high))
    for name, v in out.items():
        v = np.array(v)
        print(f"{name:>10}: P = {p_true:.4f}, mean estimate {v[:, 0].mean():.4f} "
              f"(bias {v[:, 0].mean() / p_true - 1:+.3f}), coverage {v[:, 1].mean():.3f}")


if __name__ == "__main__":
    main()
