"""The statistics behind every band, interval and verdict: the seeded percentile bootstrap of
a mean, and the paired comparison of two conditions over seeds (seed i has the same random
streams in every condition, so differences are taken seed by seed).

The verdict of one comparison: *reproduced* when the whole 95% interval of the mean paired
difference (signed so that positive is the claim's direction) lies above 0; *not
reproduced* when it lies below 0; otherwise *inconclusive*.

Beside it, for a skeptical reader:
- its two-sided p-value by the seeds' sign-flip permutation test (``sign_flip_p``), so that
  the Holm-Bonferroni correction (statsmodels' ``multipletests``) can be applied within a
  claim's family of comparisons (``holm``);
- its verdict on each of two disjoint halves of the seeds (the first and the second half in
  seed order), so that a verdict the halves disagree on is marked seed-unstable;
- for a claim of no benefit, a one-sided test against a margin fixed before the runs
  (``no_benefit``).

No verdict without evidence: a comparison over fewer than ``MIN_SEEDS`` common seeds (settable:
``run.min_seeds``, ``--min-seeds``) is *too few seeds*, and one whose two sides are each the same
for every seed and equal to each other (all-zero curves of a one-step run, say) is *no
evidence*; neither has a p-value, a verdict on halves or a no-benefit test, and neither
enters a Holm family. A comparison one of whose conditions was not run at all is *not run*
(``paired`` and ``time_to_event`` name the missing conditions), never a verdict either way.
"""
import gc
import warnings

import numpy as np
from scipy.stats import permutation_test, trim_mean
from statsmodels.duration.survfunc import SurvfuncRight, survdiff
from statsmodels.stats.multitest import multipletests

N_BOOT = 10_000  # the claims' resamples
SEED = 2018
BOOTSTRAP_SEED = 12345  # the figures' bands and the tables' intervals
REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE = "reproduced", "not reproduced", "inconclusive"
TOO_FEW_SEEDS, NO_EVIDENCE = "too few seeds", "no evidence"
UNBOUND = "no evidence (the control does not bind)"
NOT_RUN = "not run"  # a comparison one of whose conditions has no runs at all
EVIDENCELESS = (NOT_RUN, TOO_FEW_SEEDS, NO_EVIDENCE, UNBOUND)
# A share of prediction's gain that is transfer, against its stated minimum (transfer_verdict)
TRANSFER, NEGLIGIBLE_TRANSFER = "transfer", "negligible transfer"
UNDECIDED = "undecided"  # a transfer share whose interval straddles its minimum
# The fewest seeds a verdict rests on. One seed has no spread, and at 4 the bootstrap has 35
# distinct resamples. Even at 5 the sign-flip p-value behind the Holm verdicts is at least
# 2/2^5 = 6%, so a Holm verdict needs 6 seeds or more: the two columns say so side by side.
MIN_SEEDS = 5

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
    if values.shape[0] < 2:
        return mean, mean, mean
    alpha = (1 - CONFIDENCE) / 2
    lo, hi = np.quantile(bootstrap_means(values, n_boot, seed), [alpha, 1 - alpha], axis=0)
    return mean, lo, hi


def bootstrap_means(values: np.ndarray, n_boot: int, seed: int) -> np.ndarray:
    """The n_boot resampled means over the first axis (bootstrap_mean_ci's resamples)."""
    n = values.shape[0]
    draws = np.random.default_rng(seed).integers(0, n, (n_boot, n))
    counts = (draws[:, :, None] == np.arange(n)).sum(axis=1).astype(float)  # n_boot x n
    return (counts @ values.reshape(n, -1) / n).reshape((n_boot,) + values.shape[1:])


def sign_flip_p(differences: np.ndarray, n_resamples: int, seed: int) -> float:
    """Two-sided p-value of "the paired conditions are exchangeable within a seed": scipy's
    permutation test of the mean difference with the seeds' signs flipped at random (exact
    when 2^n is at most n_resamples). Exact at every level, as the percentile bootstrap is not
    in the tails at 20 seeds, where Holm's thresholds (5% / 18 for G2) lie: planted nulls
    showed the bootstrap's p-values rejecting 12% of families after Holm (test_statistics.py)."""
    d = np.asarray(differences, dtype=float)
    if len(d) < 2 or np.all(d == 0):
        return 1.0
    return float(permutation_test((d,), np.mean, permutation_type="samples", vectorized=True,
                                  n_resamples=n_resamples, alternative="two-sided",
                                  rng=np.random.default_rng(seed)).pvalue)


N_PERMUTATIONS = 9_999


def verdict_of(lo: float, hi: float) -> str:
    return REPRODUCED if lo > 0 else NOT_REPRODUCED if hi < 0 else INCONCLUSIVE


ALPHA = 1 - CONFIDENCE


def holm(p_values) -> np.ndarray:
    """Holm-Bonferroni adjusted p-values of one family (statsmodels' multipletests)."""
    p = np.asarray(p_values, dtype=float)
    if len(p) == 0:
        return p
    # multipletests' Holm ends with a full gc.collect(), slow with numba's, scipy's and
    # matplotlib's objects loaded (docs/performance.md), in hundreds of families. gc.freeze()
    # puts the objects that exist already out of that collection's reach for the call (they
    # are collected as ever afterwards); the p-values are the same.
    frozen_before = gc.get_freeze_count()
    gc.freeze()
    try:
        return multipletests(p, alpha=ALPHA, method="holm")[1]
    finally:
        if not frozen_before:  # (what someone else froze stays frozen)
            gc.unfreeze()


def holm_verdicts(family: list) -> None:
    """Holm-Bonferroni over one family of comparisons (``paired``'s records): each gets its
    adjusted p-value (``p_holm``) and keeps its verdict when that is below 5%, else is
    inconclusive (``verdict_holm``). A comparison without a p-value (without the evidence
    for a verdict) is left out of the family and keeps its verdict."""
    for x in family:
        if "p_value" not in x:
            x["verdict_holm"] = x["verdict"]
    family = [x for x in family if "p_value" in x]
    for x, p in zip(family, holm([x["p_value"] for x in family])):
        x["p_holm"] = float(p)
        x["verdict_holm"] = x["verdict"] if p < ALPHA else INCONCLUSIVE


def no_benefit(x: np.ndarray, y: np.ndarray, margin: float, n_boot: int = N_BOOT,
               seed: int = SEED) -> dict:
    """The one-sided test of "x improves on y by less than ``margin``" (paired over seeds;
    higher is better): *reproduced* when the one-sided 95% upper bound of the mean difference
    x - y (the 95th percentile of its bootstrap means) lies below the margin, *not
    reproduced* when the one-sided 95% lower bound (the 5th percentile) lies above it, else
    *inconclusive*. Its p-value is the one-sided sign-flip permutation test of mean(x - y) <
    margin, what a correction may make harder (never easier) to reject."""
    d = np.asarray(x, dtype=float) - np.asarray(y, dtype=float)
    if len(d) < 2:
        lo = hi = float(d.mean()) if len(d) else 0.0
    else:
        lo, hi = np.quantile(bootstrap_means(d, n_boot, seed), [ALPHA, 1 - ALPHA])
    shifted = d - margin
    if len(d) < 2:
        p = 1.0
    elif np.all(shifted == shifted[0]):  # a constant difference: below the margin or not
        p = 0.0 if shifted[0] < 0 else 1.0
    else:
        p = float(permutation_test((shifted,), np.mean, permutation_type="samples",
                                   vectorized=True, n_resamples=N_PERMUTATIONS,
                                   alternative="less", rng=np.random.default_rng(seed)).pvalue)
    verdict = REPRODUCED if hi < margin else NOT_REPRODUCED if lo > margin else INCONCLUSIVE
    return {"margin": float(margin), "bound_low": float(lo), "bound_high": float(hi),
            "p_value": p, "verdict": verdict}


def transfer_verdict(share: dict, minimum: float) -> str:
    """A transfer share (``transfer_share``'s record) against its stated minimum: *transfer*
    when its 95% interval lies above it, *negligible transfer* when below, else *undecided*
    (also where prediction gains nothing, so there is no share)."""
    if share["share"] is None:
        return UNDECIDED
    if share["ci_low"] > minimum:
        return TRANSFER
    if share["ci_high"] < minimum:
        return NEGLIGIBLE_TRANSFER
    return UNDECIDED


def evidence_verdict(x: np.ndarray, y: np.ndarray, min_seeds: int):
    """TOO_FEW_SEEDS or NO_EVIDENCE when two conditions' values over their common seeds cannot
    support a verdict (see the module's docstring), else None."""
    if len(x) < min_seeds:
        return TOO_FEW_SEEDS
    if np.all(x == x[0]) and np.all(y == x[0]):
        return NO_EVIDENCE
    return None


def paired(summary, a: dict, b: dict, metric: str, min_seeds=MIN_SEEDS,
           no_benefit_margins=None) -> dict:
    """Mean of ``metric`` under conditions a and b, and the bootstrap interval of the mean paired
    difference a - b over seeds (the callers order a and b so that positive is the claim's
    direction: a lower cost or later convergence of b, say), its p-value, its verdict on each
    half of the seeds (from 4 seeds); given ``no_benefit_margins`` ({label: margin}),
    ``no_benefit``'s test of "a improves on b by less than the margin" at each (``no_benefit``: {label: record}); or, without the
    evidence for a verdict, ``evidence_verdict``'s, and none of the tests. The record carries
    the seeds and the test steps it rests on. A condition without any runs makes the
    comparison NOT_RUN (``not_run``: its label)."""
    absent = not_run(summary, a, b)
    if absent:
        return not_run_record(metric, _label(a), _label(b), absent)
    seeds, xs, ys = paired_values(summary, a, b, metric)
    d = xs - ys
    mean, lo, hi = bootstrap_mean_ci(d, N_BOOT, SEED)
    out = {"metric": metric, "a": _label(a), "b": _label(b), "n_seeds": int(len(seeds)),
           "steps": run_steps(summary, a, b),
           "mean_a": float(xs.mean()), "mean_b": float(ys.mean()),
           "difference": float(mean), "ci_low": float(lo), "ci_high": float(hi)}
    missing = evidence_verdict(xs, ys, min_seeds)
    if missing is not None:
        return {**out, "verdict": missing, "halves": None}
    out.update(verdict=verdict_of(lo, hi), p_value=sign_flip_p(d, N_PERMUTATIONS, SEED),
               halves=[verdict_of(*bootstrap_mean_ci(h, N_BOOT, SEED)[1:])
                       for h in np.array_split(d[np.argsort(seeds.to_numpy())], 2)]
               if len(d) >= 4 else None)
    if no_benefit_margins is not None:
        out["no_benefit"] = {k: no_benefit(xs, ys, m) for k, m in no_benefit_margins.items()}
    return out


# ----------------------------------------------------------------- time to an event, censored
# A run that does not end epsilon-optimal is censored at its length: its time to an
# epsilon-optimal policy is not known, only that it is later. Averaging it as the run's length
# (a restricted mean) lets one late seed move a mean by tens of thousands of steps; the
# Kaplan-Meier median and the log-rank test (statsmodels' SurvfuncRight and survdiff) treat it
# as censored. The log-rank test takes the two conditions' seeds as independent samples (it
# knows no pairing), which only costs it power.
TIME_METRICS = {"epsilon_optimal_step": "ends_epsilon_optimal"}  # time -> its event flag


def km_median(times, events) -> dict:
    """The Kaplan-Meier median time and its 95% interval (statsmodels'; None: not reached,
    later than the runs' end). Where the interval is undefined (every event at one time: the
    log-log transform has no spread to work with) its ends are the median."""
    with warnings.catch_warnings():  # statsmodels' log-log transform at S = 0 or 1
        warnings.simplefilter("ignore", RuntimeWarning)
        sf = SurvfuncRight(np.asarray(times, float), np.asarray(events, float))
        median, (lo, hi) = sf.quantile(0.5), sf.quantile_ci(0.5)
    median = None if median is None or not np.isfinite(median) else float(median)

    def bound(x):
        if x is None or np.isnan(x):
            return median
        return None if np.isinf(x) else float(x)
    return {"median": median, "ci_low": bound(lo), "ci_high": bound(hi)}


def logrank(ta, ea, tb, eb) -> tuple:
    """The log-rank test of two censored samples: (its two-sided p-value, observed less
    expected events of a: above 0, a's events come sooner)."""
    ta, ea, tb, eb = (np.asarray(x, float) for x in (ta, ea, tb, eb))
    times, events = np.r_[ta, tb], np.r_[ea, eb]
    if events.sum() == 0:
        return 1.0, 0.0
    group = np.r_[np.zeros(len(ta)), np.ones(len(tb))]
    try:
        p = float(survdiff(times, events, group)[1])
    except np.linalg.LinAlgError:  # no variance: every event at one time, both alike
        p = 1.0
    excess = 0.0
    for t in np.unique(times[events > 0]):
        events_at = ((times == t) & (events > 0)).sum()
        expected_a = events_at * (ta >= t).sum() / (times >= t).sum()
        excess += ((ta == t) & (ea > 0)).sum() - expected_a
    return (p if np.isfinite(p) else 1.0), float(excess)


def _time_verdict(ta, ea, tb, eb) -> tuple:
    """(the log-rank p-value, the verdict of "a later than b" at 5%: the claims' direction,
    above 0 is b's lower value)."""
    p, excess = logrank(ta, ea, tb, eb)
    return p, INCONCLUSIVE if p >= ALPHA else REPRODUCED if excess < 0 else NOT_REPRODUCED


def time_to_event(summary, a: dict, b: dict, metric: str, min_seeds=MIN_SEEDS) -> dict:
    """``paired``'s record for a time to an event (TIME_METRICS), censored at the run's end:
    the verdict by the log-rank test at 5% (reproduced when a's events come later than b's,
    the claims' direction), its p-value (for Holm) and verdicts on each half of the seeds,
    the Kaplan-Meier medians with their intervals; beside them, as ``paired`` gives, the
    restricted means (a censored run counted at the run's length) and the bootstrap interval
    of their paired difference."""
    out = paired(summary, a, b, metric, min_seeds=min_seeds)
    if out["verdict"] == NOT_RUN:
        return out
    seeds, (xa, xb, ea, eb) = seed_values(summary, (a, b, a, b),
                                          [metric, metric, TIME_METRICS[metric],
                                           TIME_METRICS[metric]])
    steps = run_steps(summary, a, b)
    horizon = steps if isinstance(steps, int) else max(steps or [np.inf])
    ta, tb = np.minimum(xa, horizon), np.minimum(xb, horizon)
    out.update(mean_a=float(ta.mean()), mean_b=float(tb.mean()),
               km_a=km_median(ta, ea), km_b=km_median(tb, eb), censored_at=horizon)
    if out["verdict"] in EVIDENCELESS:
        return out
    d = ta - tb
    out["difference"], out["ci_low"], out["ci_high"] = (
        float(v) for v in bootstrap_mean_ci(d, N_BOOT, SEED))
    out["p_value"], out["verdict"] = _time_verdict(ta, ea, tb, eb)
    order = np.argsort(seeds.to_numpy())
    out["halves"] = ([_time_verdict(*(x[h] for x in (ta, ea, tb, eb)))[1]
                      for h in np.array_split(order, 2)] if len(d) >= 4 else None)
    return out


def seed_values(summary, conds, metric):
    """The seeds common to every condition of ``conds``, and ``metric`` under each on them
    (``metric``: one for all, or a list of one per condition)."""
    metrics = [metric] * len(conds) if isinstance(metric, str) else list(metric)
    by_seed = [summary[_rows_of(summary, c)].set_index("seed")[m].astype(float)
               for c, m in zip(conds, metrics)]
    seeds = by_seed[0].index
    for x in by_seed[1:]:
        seeds = seeds.intersection(x.index)
    return seeds, [x[seeds].to_numpy() for x in by_seed]


def paired_values(summary, a: dict, b: dict, metric: str):
    """The seeds common to conditions a and b, and ``metric`` under each, in that order."""
    seeds, (x, y) = seed_values(summary, (a, b), metric)
    if len(seeds) == 0:
        raise ValueError(f"no common seeds for {a} and {b}")
    return seeds, x, y


def transfer_share(summary, prediction: dict, scratch: dict, none: dict, metric: str,
                   n_boot: int = N_BOOT, seed: int = SEED) -> dict:
    """The share of prediction's gain over no transfer that is transfer, on ``metric`` (higher
    is better): (mean prediction - mean scratch) / (mean prediction - mean no transfer), with
    scratch the same predictor learned in the test task alone. 1: all of the gain comes from
    the training task; 0: scratch gains as much; below 0: scratch gains more. A ratio of means
    over the seeds the three conditions share, with the 95% percentile bootstrap interval of
    the seeds resampled together (bootstrap_means: the claims' resamples). None where
    prediction gains nothing (its mean gain <= 0: no gain to share); resamples whose gain is
    <= 0 are left out of the interval, and their share is reported."""
    seeds, (p, s, n) = seed_values(summary, (prediction, scratch, none), metric)
    gains = np.column_stack([p - s, p - n])  # transfer's gain, the whole gain
    whole = float(gains[:, 1].mean())
    out = {"metric": metric, "n_seeds": int(len(seeds)), "share": None, "ci_low": None,
           "ci_high": None, "gain": whole, "transfer_gain": float(gains[:, 0].mean())}
    if len(seeds) == 0 or whole <= 0:
        return out
    draws = bootstrap_means(gains, n_boot, seed) if len(seeds) > 1 else gains[:1]
    kept = draws[:, 1] > 0
    lo, hi = np.quantile(draws[kept, 0] / draws[kept, 1], [ALPHA / 2, 1 - ALPHA / 2])
    return {**out, "share": out["transfer_gain"] / whole, "ci_low": float(lo),
            "ci_high": float(hi), "resamples_without_gain": float(1 - kept.mean())}


# ------------------------------------------------------------ pooled over tasks (rliable's)
# Scores pooled over many tasks (a study's pairs), as Agarwal et al. (2021, "Deep RL at the
# edge of the statistical precipice") recommend and their rliable library computes: the
# interquartile mean, the probability of improvement and the performance profile, each with a
# stratified bootstrap interval (runs resampled within each task, the tasks kept). rliable
# itself cannot be installed beside this project's pandas (its arch pin), so its three
# estimators are written here on numpy and scipy, each checked against a hand computation in
# tests/unit/test_statistics.py.
POOLED_BOOT = 2_000  # resamples of the pooled intervals (rliable's examples use 2,000)


def normalised_improvement(better: np.ndarray, than: np.ndarray) -> np.ndarray:
    """Per seed of one task, better's value minus than's, over |than's mean| in that task:
    for a cost of learning (<= 0), 1 is "no cost left", 0 "as costly as than", -1 "twice
    as costly". None where than's mean is 0 (nothing to scale by)."""
    scale = abs(float(np.mean(than)))
    if scale == 0:
        return None
    return (np.asarray(better, float) - np.asarray(than, float)) / scale


def iqm(scores) -> float:
    """The interquartile mean: the mean of the middle 50% of all scores (scipy's trim_mean with
    a quarter cut at each end, rliable's ``aggregate_iqm``)."""
    return float(trim_mean(np.concatenate([np.ravel(s) for s in scores]), 0.25))


def _stratified(tasks: list, n_boot: int, seed: int) -> list:
    """Each task's rows resampled with replacement, n_boot times: one (n_boot, n, ...) array
    per task."""
    rng = np.random.default_rng(seed)
    return [t[rng.integers(0, len(t), (n_boot, len(t)))] for t in tasks]


def iqm_ci(tasks: list, n_boot: int = POOLED_BOOT, seed: int = SEED):
    """The IQM of every task's scores, and its 95% stratified bootstrap interval."""
    draws = np.concatenate(_stratified([np.asarray(t, float) for t in tasks], n_boot, seed),
                           axis=1)
    lo, hi = np.quantile(trim_mean(draws, 0.25, axis=1), [ALPHA / 2, 1 - ALPHA / 2])
    return iqm(tasks), float(lo), float(hi)


def _p_improvement(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """P(X > Y) + P(X = Y) / 2 over every run of x against every run of y (the last axis)."""
    gt = (x[..., :, None] > y[..., None, :]).mean(axis=(-2, -1))
    eq = (x[..., :, None] == y[..., None, :]).mean(axis=(-2, -1))
    return gt + eq / 2


def probability_of_improvement(tasks: list, n_boot: int = POOLED_BOOT, seed: int = SEED):
    """rliable's probability of improvement of X over Y: per task, the Mann-Whitney
    P(X > Y) + P(X = Y) / 2 over its runs; averaged over tasks; with its 95% stratified
    bootstrap interval. ``tasks``: one (n, 2) array per task, columns X and Y (a seed's two
    runs resampled together)."""
    tasks = [np.asarray(t, float) for t in tasks]
    point = float(np.mean([_p_improvement(t[:, 0], t[:, 1]) for t in tasks]))
    per_task = [_p_improvement(d[..., 0], d[..., 1]) for d in _stratified(tasks, n_boot, seed)]
    lo, hi = np.quantile(np.mean(per_task, axis=0), [ALPHA / 2, 1 - ALPHA / 2])
    return point, float(lo), float(hi)


def performance_profile(tasks: list, taus: np.ndarray, n_boot: int = POOLED_BOOT,
                        seed: int = SEED):
    """The share of all runs whose score exceeds each tau, with its 95% stratified bootstrap
    band (rliable's ``create_performance_profile``): three arrays over taus."""
    tasks = [np.asarray(t, float) for t in tasks]
    every = np.concatenate(tasks)
    point = (every[:, None] > taus).mean(axis=0)
    draws = np.concatenate(_stratified(tasks, n_boot, seed), axis=1)  # n_boot x runs
    shares = (draws[:, :, None] > taus).mean(axis=1)
    lo, hi = np.quantile(shares, [ALPHA / 2, 1 - ALPHA / 2], axis=0)
    return point, lo, hi


def run_steps(summary, *conds):
    """The test steps the conditions' runs lasted (their ``steps`` column), or None where the
    rows do not say."""
    if "steps" not in summary:
        return None
    rows = summary[np.logical_or.reduce([_rows_of(summary, c) for c in conds])]
    steps = sorted({int(v) for v in rows.steps.dropna()})
    return steps[0] if len(steps) == 1 else steps or None


def not_run(summary, *conds) -> list:
    """The labels of the conditions of ``conds`` that have no rows in ``summary``, once each."""
    return list(dict.fromkeys(_label(c) for c in conds if not _rows_of(summary, c).any()))


def not_run_record(metric: str, a: str, b: str, absent: list) -> dict:
    """A comparison of a against b that has no verdict: the conditions ``absent`` were not
    run."""
    return {"metric": metric, "a": a, "b": b, "n_seeds": 0, "steps": None, "verdict": NOT_RUN,
            "not_run": list(absent), "halves": None}


def _rows_of(summary, cond):
    """The rows of ``summary`` under the condition {column: value}, as a mask."""
    mask = np.ones(len(summary), dtype=bool)
    for k, v in cond.items():
        mask &= (summary[k] == v).to_numpy()
    return mask


def _label(cond: dict) -> str:
    return " ".join(str(v) for k, v in cond.items() if k in ("method", "variant") and v)
