"""The statistics behind every band, interval and verdict: the seeded percentile bootstrap of
a mean, and the paired comparison of two conditions over seeds (seed i has the same random
streams in every condition, so differences are taken seed by seed).

The verdict of one comparison: *reproduced* when the whole 95% interval of the mean paired
difference (signed so that positive is the claim's direction) lies above 0; *not
reproduced* when it lies below 0; otherwise *inconclusive*.
"""
import numpy as np

N_BOOT = 10_000  # the claims' resamples
SEED = 2018
BOOTSTRAP_SEED = 12345  # the figures' bands and the tables' intervals
REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE = "reproduced", "not reproduced", "inconclusive"

BOOTSTRAP_METHOD = "percentile"  # robust where every seed gives the same value (BCa is not)
CONFIDENCE = 0.95


def bootstrap_mean_ci(values: np.ndarray, n_boot: int, seed: int = 0, axis: int = 0):
    """Mean over ``axis`` and its 95% percentile bootstrap interval, seeded, so reproducible.

    It is scipy.stats.bootstrap's percentile interval of the mean (the same resamples: one
    ``rng.integers(0, n, (n_boot, n))`` draw of a default_rng(seed); the same linear quantiles;
    tests/unit/test_statistics.py checks the two agree to 1e-12), computed as a matrix product of
    how often each value is drawn with the values: a curve of 20 seeds x 1000 points takes
    milliseconds instead of half a second, without scipy's 2000 x 20 x 1000 gather. Fewer than
    two values: the interval is the value itself."""
    values = np.moveaxis(np.asarray(values, dtype=float), axis, 0)
    mean = values.mean(axis=0)
    n = values.shape[0]
    if n < 2:
        return mean, mean, mean
    draws = np.random.default_rng(seed).integers(0, n, (n_boot, n))
    counts = (draws[:, :, None] == np.arange(n)).sum(axis=1).astype(float)  # n_boot x n
    means = (counts @ values.reshape(n, -1) / n).reshape((n_boot,) + values.shape[1:])
    alpha = (1 - CONFIDENCE) / 2
    lo, hi = np.quantile(means, [alpha, 1 - alpha], axis=0)
    return mean, lo, hi


def paired(summary, a: dict, b: dict, metric: str) -> dict:
    """Mean of ``metric`` under conditions a and b, and the bootstrap interval of the mean paired
    difference a - b over seeds (the callers order a and b so that positive is the claim's
    direction: a lower cost or later convergence of b, say)."""
    def pick(cond):
        rows = summary
        for k, v in cond.items():
            rows = rows[rows[k] == v]
        return rows.set_index("seed")[metric].astype(float)
    x, y = pick(a), pick(b)
    seeds = x.index.intersection(y.index)
    if len(seeds) == 0:
        raise ValueError(f"no common seeds for {a} and {b}")
    d = x[seeds].to_numpy() - y[seeds].to_numpy()
    mean, lo, hi = bootstrap_mean_ci(d, N_BOOT, SEED)
    verdict = REPRODUCED if lo > 0 else NOT_REPRODUCED if hi < 0 else INCONCLUSIVE
    return {"metric": metric, "a": _label(a), "b": _label(b), "n_seeds": int(len(seeds)),
            "mean_a": float(x[seeds].mean()), "mean_b": float(y[seeds].mean()),
            "difference": float(mean), "ci_low": float(lo), "ci_high": float(hi),
            "verdict": verdict}


def _label(cond: dict) -> str:
    return " ".join(str(v) for k, v in cond.items() if k in ("method", "variant") and v)
