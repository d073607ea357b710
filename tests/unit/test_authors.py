"""The rule that compares variant=authors_code with the authors' C# runs
(predtransfer/analysis/authors.py), on hand-made tables."""
import numpy as np
import pandas as pd
import pytest
from scipy.stats import ttest_ind

from predtransfer.analysis import authors
from predtransfer.errors import InputError

RNG = np.random.default_rng(3)
NOISE = RNG.standard_normal(10)  # one fixed sample of seed noise, mean and s.d. made exact
NOISE = (NOISE - NOISE.mean()) / NOISE.std(ddof=1)


def _table(means, sd=1.0, t_e=1000):
    """Per (learner, method): 10 seeds of every metric at mean + sd * NOISE."""
    rows = []
    for (learner, method), mean in means.items():
        for seed in range(10):
            row = dict(learner=learner, method=method, seed=seed, t_e=t_e)
            row.update({m: mean + sd * NOISE[seed] for m in authors.METRICS})
            rows.append(row)
    return pd.DataFrame(rows)


THEIRS = {("q_learning", "no_transfer"): -100.0, ("q_learning", "prediction"): -20.0}


def test_the_margin_is_a_tenth_of_their_transfer_effect():
    margins = authors.margins(_table(THEIRS))
    assert margins == {("q_learning", m): pytest.approx(8.0) for m in authors.METRICS}


def test_tost_is_the_larger_of_two_one_sided_welch_tests():
    x = 0.7 + 2.0 * NOISE
    y = RNG.standard_normal(10)
    m = 3.0
    lower = ttest_ind(x + m, y, equal_var=False, alternative="greater").pvalue
    upper = ttest_ind(x - m, y, equal_var=False, alternative="less").pvalue
    assert authors.tost(x, y, m) == pytest.approx(max(lower, upper), rel=1e-9)


@pytest.mark.parametrize("shift, sd, verdict", [
    (0.0, 1.0, authors.EQUIVALENT),       # the same numbers
    (1.0, 1.0, authors.EQUIVALENT),       # 1 of a margin of 8, within the seeds' spread
    (24.0, 1.0, authors.DIFFERENT),       # three margins off
    (6.0, 0.1, authors.DIFFERENT),        # inside the margin, but 60 s.d. off
    (6.0, 5.0, authors.NOT_SHOWN),        # near the margin with wide seeds: neither shown
])
def test_verdicts(shift, sd, verdict):
    theirs = _table(THEIRS, sd=1.0)
    ours = _table({k: v + shift for k, v in THEIRS.items()}, sd=sd)
    rows = authors.compare(theirs, ours)
    assert len(rows) == 2 * len(authors.METRICS)
    assert (rows.verdict == verdict).all(), rows[["metric", "p_value", "p_difference_holm"]]


def test_a_run_that_never_comes_back_is_different():
    theirs = _table(THEIRS)
    ours = _table(THEIRS)
    ours.loc[ours.method == "prediction", "zero_crossing_step"] = np.nan
    rows = authors.compare(theirs, ours).set_index(["method", "metric"])
    assert rows.loc[("prediction", "zero_crossing_step"), "verdict"] == authors.DIFFERENT
    assert rows.loc[("no_transfer", "zero_crossing_step"), "verdict"] == authors.EQUIVALENT


def test_the_stored_runs_must_have_the_references_t_e():
    theirs = _table(THEIRS, t_e=1)
    ours = _table(THEIRS)
    params = {("q_learning", "prediction"): {"t_e": 1000}, ("q_learning", "no_transfer"): {}}
    with pytest.raises(InputError, match="t_e.q_learning.*1000.*1"):
        authors.check_conditions(theirs, ours, params)
    authors.check_conditions(theirs, ours, {**params, ("q_learning", "prediction"): {"t_e": 1}})
    with pytest.raises(InputError, match="no stored run"):
        authors.check_conditions(theirs, ours[ours.method == "prediction"], params)
