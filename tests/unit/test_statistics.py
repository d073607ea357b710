"""The bootstrap intervals behind every band and claim, against their known coverage; the
multiplicity correction and the no-benefit test against values computed by hand."""
import gc
import itertools

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from predtransfer.analysis import statistics
from predtransfer.errors import InputError
from predtransfer.analysis.statistics import (INCONCLUSIVE,
                                              NOT_REPRODUCED, REPRODUCED, UNDECIDED,
                                              bootstrap_mean_ci, holm,
                                              holm_verdicts, no_benefit, sign_flip_p)


def test_percentile_bootstrap_covers_the_mean_about_95_percent_of_the_time():
    """2,000 samples of 50 normal values with mean 3: the 95% percentile interval of the mean
    contains 3 in about 94.2% of them. (The percentile interval is the normal one with the
    plug-in standard deviation, so it covers P(|t_49| < 1.96 sqrt(49/50)) = P(|t_49| < 1.940)
    = 0.942.) 2,000 repeats have a standard error of 0.5%: 92.5%-96% is 3 of them either side.
    A 90% interval (percentiles 5, 95) would cover 89%; a 99% one 98.6%."""
    rng = np.random.default_rng(0)
    hits = 0
    for i in range(2000):
        x = rng.normal(3.0, 2.0, 50)
        mean, lo, hi = bootstrap_mean_ci(x, 1000, seed=i)
        assert mean == x.mean()
        hits += lo <= 3.0 <= hi
    assert 0.925 <= hits / 2000 <= 0.96


def test_intervals_over_an_axis_are_per_column_and_seeded():
    """Curves: one interval per step (column). The same seed gives the same interval."""
    rng = np.random.default_rng(1)
    table = rng.normal(0, 1, (20, 3)) + np.array([0.0, 10.0, -10.0])
    mean, lo, hi = bootstrap_mean_ci(table, 500, seed=4)
    assert mean.shape == lo.shape == hi.shape == (3,)
    assert (lo < mean).all() and (mean < hi).all()
    assert np.allclose(mean, [0, 10, -10], atol=1)
    again = bootstrap_mean_ci(table, 500, seed=4)
    assert all(np.array_equal(a, b) for a, b in zip((mean, lo, hi), again))
    for j in range(3):  # each column as if alone (the same resampled rows)
        one = bootstrap_mean_ci(table[:, j], 500, seed=4)
        assert np.allclose(one, (mean[j], lo[j], hi[j]), rtol=1e-12)


@pytest.mark.parametrize("shape", [(20,), (20, 300), (5, 3), (2,)])
def test_the_bootstrap_is_scipys_percentile_bootstrap(shape):
    """metrics.bootstrap_mean_ci computes scipy.stats.bootstrap's percentile interval of the
    mean by a matrix product: the very same resamples and quantiles, so equal up to rounding."""
    values = np.random.default_rng(3).normal(50.0, 20.0, size=shape)
    mean, lo, hi = bootstrap_mean_ci(values, 2000, 11)
    ref = stats.bootstrap((values,), np.mean, n_resamples=2000, axis=0, vectorized=True,
                          confidence_level=0.95, method="percentile",
                          rng=np.random.default_rng(11)).confidence_interval
    assert np.allclose(lo, ref.low, rtol=1e-12, atol=1e-10)
    assert np.allclose(hi, ref.high, rtol=1e-12, atol=1e-10)
    assert np.allclose(mean, values.mean(axis=0), rtol=1e-15)


def _costs(**by_method):
    return pd.DataFrame([{"method": m, "variant": "", "seed": seed, "cost_of_learning": v}
                         for m, values in by_method.items() for seed, v in enumerate(values)])


def test_the_transfer_share_is_the_ratio_of_mean_gains_by_hand():
    """Prediction 0, -10, -20; scratch -20, -40, -30; no transfer -100, -90, -110 (seeds 0-2;
    prediction's seed 3 has no partner and is left out). Transfer's gain over scratch 20, 30,
    10 (mean 20), the whole gain 100, 80, 90 (mean 90): share 20 / 90. A ratio of resampled
    sums lies between the seeds' own ratios (0.2, 0.375, 0.111), so the interval does too.
    Where prediction gains nothing over no transfer there is no share."""
    s = _costs(prediction=[0, -10, -20, 99], scratch=[-20, -40, -30], none=[-100, -90, -110])
    conds = [{"method": m, "variant": ""} for m in ("prediction", "scratch", "none")]
    x = statistics.transfer_share(s, *conds, "cost_of_learning")
    assert x["n_seeds"] == 3 and x["gain"] == 90 and x["transfer_gain"] == 20
    assert x["share"] == pytest.approx(20 / 90, rel=1e-12)
    assert 10 / 90 <= x["ci_low"] < x["share"] < x["ci_high"] <= 0.375
    assert x["resamples_without_gain"] == 0
    flat = _costs(prediction=[-100, -90, -110], scratch=[-20, -40, -30], none=[0, -10, -20])
    assert statistics.transfer_share(flat, *conds, "cost_of_learning")["share"] is None


def test_holm_adjusts_as_by_hand():
    """Holm by hand for p = (0.01, 0.04, 0.03, 0.2): sorted 0.01, 0.03, 0.04, 0.2 times 4, 3, 2,
    1 gives 0.04, 0.09, 0.08, 0.2; made monotone: 0.04, 0.09, 0.09, 0.2; back in the given order."""
    assert np.allclose(holm([0.01, 0.04, 0.03, 0.2]), [0.04, 0.09, 0.09, 0.2])
    assert np.allclose(holm([0.5, 0.3]), [0.6, 0.6])  # 0.3 x 2 = 0.6; 0.5 x 1 raised to 0.6
    assert np.allclose(holm([0.9]), [0.9]) and len(holm([])) == 0


def test_sign_flip_p_by_hand():
    """Five positive differences: of the 2^5 sign patterns only all-plus and all-minus give a mean
    as far from 0, so p = 2/32 exactly (scipy enumerates them all); all zero: p = 1."""
    assert sign_flip_p(np.arange(1.0, 6.0), 9999, 0) == pytest.approx(2 / 32)
    # (1, 2, 3, -4, 5): |mean| reached by flips of sums >= 7 in either direction: the sign
    # patterns with sum of (+-1, +-2, ..., +-5) >= 7 are 5 of 32 (15, 13, 11, 9, 7 are the sums
    # of flipping none, 1, 2, 3, 4; also flipping 1 and 2 gives 9, 1 and 3 gives 7: 7 patterns)
    assert sign_flip_p(np.array([1.0, 2, 3, -4, 5]), 9999, 0) == pytest.approx(2 * 7 / 32)
    assert sign_flip_p(np.zeros(8), 999, 0) == 1.0
    assert sign_flip_p(np.array([3.0]), 999, 0) == 1.0


def test_holm_leaves_the_garbage_that_existed_before_it_to_the_collector():
    """statsmodels' Holm ends with a full gc.collect() (0.2 s a family in a process with the
    analysis loaded): holm keeps what existed before the call out of it, and gives it back,
    so a cycle made before is collected by the next collection, not by holm's."""
    class Cycle:
        collected = []

        def __del__(self):
            Cycle.collected.append(1)
    a, b = Cycle(), Cycle()
    a.other, b.other = b, a
    del a, b
    gc.disable()  # no automatic collection meanwhile
    try:
        assert np.allclose(holm([0.01, 0.04]), [0.02, 0.04])
        assert Cycle.collected == []    # holm's own collection did not reach it
        gc.collect()
        assert Cycle.collected == [1, 1]  # and it was not left frozen
    finally:
        gc.enable()


def test_holm_controls_the_familywise_error_on_planted_nulls():
    """200 families of 6 comparisons of 20 seeds, every true difference 0: uncorrected, about
    1 - 0.95^6 = 26% of the families reject somewhere; after Holm at most 5% (8% is 2
    standard errors of 200 families above it; a family no raw p-value of which is below 5%
    cannot reject after Holm, so only the others are corrected). With one comparison of each
    of 50 families planted at 1.5 standard deviations, Holm still finds it in most."""
    gc.freeze()  # statsmodels' Holm runs gc.collect on every call: over this process's heap, slow
    try:
        raw, corrected, found = _planted_families()
    finally:
        gc.unfreeze()
    assert raw / 200 > 0.2
    assert corrected / 200 <= 0.08
    assert found / 50 > 0.9


def _planted_families():
    rng = np.random.default_rng(7)
    raw = corrected = 0
    for f in range(200):
        p = np.array([sign_flip_p(row, 999, 100 * f + j)
                      for j, row in enumerate(rng.normal(0, 1, (6, 20)))])
        if (p < 0.05).any():
            raw += 1
            corrected += (holm(p) < 0.05).any()
    found = 0
    for f in range(50):
        d = rng.normal(0, 1, (6, 20))
        d[0] += 1.5
        p = np.array([sign_flip_p(row, 999, 100 * f + j) for j, row in enumerate(d)])
        found += holm(p)[0] < 0.05
    return raw, corrected, found


def test_holm_verdicts_of_one_family_by_hand():
    """p 0.01, 0.04, 0.03: Holm multiplies the sorted ones by 3, 2, 1 (0.03, 0.06, 0.04) and
    keeps them monotone (0.03, 0.06, 0.06): only the first stays below 5%."""
    family = [{"p_value": 0.01, "verdict": "reproduced"},
              {"p_value": 0.04, "verdict": "not reproduced"},
              {"p_value": 0.03, "verdict": "reproduced"}]
    holm_verdicts(family)
    assert [x["p_holm"] for x in family] == pytest.approx([0.03, 0.06, 0.06])
    assert [x["verdict_holm"] for x in family] == ["reproduced", "inconclusive", "inconclusive"]


def test_a_pairs_study_pools_its_pairs_by_hand():
    """Three pairs whose two seeds each score better = 1 + d against a control of 1: counts
    of verdicts before and after Holm as given; normalised improvements d / 1, so the six
    scores are 1, 1, 2, 2, -1, -1, whose IQM (one cut at each end of six) is
    (-1 + 1 + 1 + 2) / 4 = 0.75; better wins both runs of two pairs and none of the third:
    probability of improvement 2/3."""
    from predtransfer.studies import pairs
    cs = [{"claim": "G1", "reading": "r", "learner": "q_learning", "difference": d,
           "verdict": v, "verdict_holm": vh, "values": [[1 + d, 1.0], [1 + d, 1.0]]}
          for d, v, vh in [(1.0, "reproduced", "reproduced"), (2.0, "reproduced", "inconclusive"),
                           (-1.0, "not reproduced", "not reproduced")]]
    p = pairs.pooled(cs, "G1", "r", "q_learning")
    assert (p["reproduced"], p["reproduced_holm"], p["not_reproduced_holm"]) == (2, 1, 1)
    assert p["iqm"] == 0.75 and p["unscaled_pairs"] == 0
    assert p["p_improvement"] == pytest.approx(2 / 3)


def test_a_pairs_study_pools_its_transfer_shares_by_hand():
    """Five pairs: shares 0.1, 0.2, 0.3 and 0.9, and one where prediction gains nothing (no
    share): median (0.2 + 0.3) / 2 = 0.25, quartiles (numpy's linear) 0.175 and 0.45, 1 of 5
    without gain; the median's interval lies within the shares' range."""
    from predtransfer.studies import pairs
    cs = [{"claim": "S", "reading": "r", "learner": "q_learning",
           "transfer_share": {"share": x}} for x in (0.1, 0.9, None, 0.3, 0.2)]
    cs.append({"claim": "G1", "reading": "r", "learner": "q_learning"})  # a claim without
    (row,) = pairs.transfer_shares(cs)
    assert (row["claim"], row["pairs"], row["without_gain"]) == ("S", 5, 1)
    assert row["median"] == pytest.approx(0.25) and (row["q1"], row["q3"]) == pytest.approx(
        (0.175, 0.45))
    assert 0.1 <= row["low"] <= 0.25 <= row["high"] <= 0.9


def test_a_lower_is_better_claim_reads_in_its_direction_by_hand():
    """One pair, 6 seeds: prediction reaches the optimum at step 100 + seed, no transfer at
    300 + 2 seed. Claimed lower: the mean paired difference is no transfer's less
    prediction's, the mean of 200 + seed = 202.5, reproduced; the means keep the
    metric's sign; each seed's normalised improvement (300 + 2k - 100 - k) / 305 is positive;
    a time to an event claimed without ``lower`` is refused before any run."""
    from omegaconf import OmegaConf

    from predtransfer.studies import pairs
    rows = [{"pair": "p", "reading": "r", "learner": "q_learning", "env": "e", "method": m,
             "variant": "", "seed": k, "steps": 1000, "epsilon_optimal_step": float(v),
             "ends_epsilon_optimal": 1.0}
            for k in range(6) for m, v in (("prediction", 100 + k), ("no_transfer", 300 + 2 * k))]
    claim = {"better": "prediction", "than": "no_transfer", "metric": "epsilon_optimal_step",
             "text": "x"}
    (c,) = pairs.compare(pd.DataFrame(rows), OmegaConf.create({"S": {**claim, "lower": True}}))
    # a time to an event: the log-rank test (every prediction seed before every no-transfer
    # seed: reproduced), the restricted means' difference beside it
    assert c["difference"] == pytest.approx(202.5) and c["verdict"] == "reproduced"
    assert (c["mean_a"], c["mean_b"]) == pytest.approx((102.5, 305.0))
    assert c["a"] == "prediction" and c["b"] == "no_transfer" and "km_a" in c
    scores = pairs._scores([c])[0]
    assert scores == pytest.approx([(200 + k) / 305 for k in range(6)])
    with pytest.raises(InputError, match="lower: true"):  # sooner is better, said so
        pairs.check_spec(OmegaConf.create({"name": "s", "question": "q", "figure": "transfer",
                                           "pairs": {"p": []}, "claims": {"S": claim}}))


def test_the_optimum_table_counts_each_pairs_chosen_tau_alone_by_hand():
    """Two pairs; abstract policy at tau 1 and 2 (4 scored seeds each) and their tuning
    runs, which pick tau 2 in pair a and tau 1 in pair b. The row counts those 8 runs alone:
    the final gaps 0.1 (a, tau 2) and 0.3 (b, tau 1) give a mean of 0.2, ending
    epsilon-optimal where the gap is 0 (none of them); lava per episode 2 / 4 = 0.5."""
    from predtransfer.run.conditions import TUNING
    from predtransfer.studies import pairs
    rows = []
    for pair, chosen in (("a", "tau=2"), ("b", "tau=1")):
        for variant, gap in (("tau=1", 0.3 if pair == "b" else 0.9),
                             ("tau=2", 0.1 if pair == "a" else 0.9)):
            for tuning in (False, True):
                for seed in range(4):
                    rows.append({"pair": pair, "reading": "r", "learner": "q_learning",
                                 "method": "abstract_policy", "seed": seed, "steps": 100,
                                 "variant": (TUNING if tuning else "") + variant,
                                 "final_cumulative_reward": 1.0 if variant == chosen else 0.0,
                                 "final_policy_gap": gap, "ends_epsilon_optimal": 0.0,
                                 "epsilon_optimal_step": 101.0, "lava_deaths": 2.0,
                                 "episodes": 4.0, "final_policy_lava_steps": 0.0,
                                 "optimal_lava_steps": 0.0})
    lines = pairs.optimum_lines(pd.DataFrame(rows))
    (row,) = [line for line in lines if line.startswith("| r |")]
    assert row.split(" | ")[3:8] == ["0.2000", "0 of 8", "101", "0.50", "0.00"]


def _two(x, y):
    return pd.DataFrame([{"method": m, "seed": i, "v": float(v)}
                         for m, vs in (("a", x), ("b", y)) for i, v in enumerate(vs)])


def test_paired_needs_the_minimum_of_seeds_and_some_variation():
    """Below min_seeds, or with both sides one and the same constant, a comparison has no
    verdict: no p-value (so it enters no Holm family), no halves, no no-benefit test."""
    a, b = {"method": "a"}, {"method": "b"}
    few = statistics.paired(_two([5, 6, 7], [1, 2, 3]), a, b, "v", min_seeds=4,
                            no_benefit_margins={"m": 1.0})
    assert few["verdict"] == statistics.TOO_FEW_SEEDS and few["n_seeds"] == 3
    assert "p_value" not in few and "no_benefit" not in few and few["halves"] is None
    same = statistics.paired(_two([0] * 6, [0] * 6), a, b, "v", no_benefit_margins={"m": 1.0})
    assert same["verdict"] == statistics.NO_EVIDENCE and "no_benefit" not in same
    apart = statistics.paired(_two([2] * 6, [0] * 6), a, b, "v")  # constant, not equal
    assert apart["verdict"] == statistics.REPRODUCED and apart["p_value"] < 0.05
    assert statistics.paired(_two([5, 6, 7, 8, 9], [1, 2, 3, 4, 5]), a, b, "v",
                             min_seeds=5)["verdict"] == statistics.REPRODUCED


# ------------------------------------------------------------------ pooled over tasks
def test_the_interquartile_mean_is_the_mean_of_the_middle_half_by_hand():
    # 8 scores over two tasks: the lowest two (1, 2) and highest two (7, 8) cut: (3+4+5+6)/4
    assert statistics.iqm([np.array([8.0, 1.0, 5.0, 4.0]), np.array([2.0, 7.0, 3.0, 6.0])]) \
        == 4.5


def test_the_normalised_improvement_scales_by_the_controls_mean_in_the_task():
    # seed by seed over the control's mean |-100|: (-10 - -90) / 100, (-20 - -110) / 100
    got = statistics.normalised_improvement(np.array([-10.0, -20.0]), np.array([-90.0, -110.0]))
    assert np.allclose(got, [0.8, 0.9])
    assert statistics.normalised_improvement(np.array([1.0]), np.array([0.0])) is None


def test_the_probability_of_improvement_by_hand():
    """Task 1: x (1, 3) against y (2, 2): 3 beats both 2s, 1 neither: 2/4. Task 2: x (2, 2)
    against y (2, 1): each x beats the 1 and ties the 2: 2/4 + (2/4)/2 = 3/4. Mean 5/8."""
    tasks = [np.array([[1.0, 2.0], [3.0, 2.0]]), np.array([[2.0, 2.0], [2.0, 1.0]])]
    point, lo, hi = statistics.probability_of_improvement(tasks, n_boot=500)
    assert point == 0.625 and lo <= point <= hi


def test_the_stratified_bootstrap_resamples_runs_within_each_task_only():
    """Task A's runs all 0, task B's all 1: every resample within the tasks keeps ten of each,
    so the IQM (five of each in the middle) is 0.5 in every resample; a bootstrap over all
    twenty runs at once would move it."""
    tasks = [np.zeros(10), np.ones(10)]
    assert statistics.iqm_ci(tasks, n_boot=500) == (0.5, 0.5, 0.5)
    point, lo, hi = statistics.iqm_ci([np.arange(10.0), np.arange(10.0) + 5], n_boot=500)
    assert lo < point < hi


def test_the_performance_profile_is_the_share_of_runs_above_each_tau_by_hand():
    tasks = [np.array([-0.5, 0.5]), np.array([1.0, 0.0])]
    share, lo, hi = statistics.performance_profile(tasks, np.array([-1.0, 0.0, 0.5, 1.0]),
                                                   n_boot=500)
    assert list(share) == [1.0, 0.5, 0.25, 0.0]
    assert (lo <= share).all() and (share <= hi).all()


def test_no_benefit_is_one_sided_against_its_margin():
    """A constant improvement of 0.5 is below a margin of 1 (no benefit shown: reproduced, p 0)
    and 2 above it (not reproduced); 1 against 1 is neither. The one-sided p-value of
    mean(d) < margin is the share of the 2^5 sign flips of d - margin whose mean is at most
    the observed one, counted here by enumeration."""
    y = np.array([3.0, -1.0, 7.0, 2.0, 0.0])
    low = no_benefit(y + 0.5, y, 1.0)
    assert low["verdict"] == REPRODUCED and low["p_value"] == 0.0
    assert low["bound_low"] == low["bound_high"] == 0.5
    assert no_benefit(y + 2.0, y, 1.0)["verdict"] == NOT_REPRODUCED
    assert no_benefit(y + 1.0, y, 1.0)["verdict"] == INCONCLUSIVE
    d = np.array([0.0, -1.0, 1.5, 0.5, -0.5])  # improvements; margin 1: d - 1 = -1, -2, .5, ...
    shifted = d - 1.0
    flips = [np.mean(shifted * np.array(signs))
             for signs in itertools.product((1, -1), repeat=len(d))]
    expected = np.mean(np.array(flips) <= shifted.mean() + 1e-12)
    out = no_benefit(y + d, y, 1.0)
    assert out["p_value"] == pytest.approx(expected)
    assert out["bound_low"] < d.mean() < out["bound_high"]


def test_the_log_rank_test_by_hand():
    """a's events at 1, 2, 3 and b's at 4, 5, 6: at each of a's times the expected events of a
    are d n_a / n (1/2, 2/5, 1/4: 1.15 in all against 3 observed) and the variance
    n_a n_b d (n - d) / (n^2 (n - 1)) (1/4, 6/25, 3/16: 0.6775), so the statistic is
    1.85^2 / 0.6775 = 5.0517 on one degree of freedom."""
    p, excess = statistics.logrank([1, 2, 3], [1, 1, 1], [4, 5, 6], [1, 1, 1])
    assert excess == pytest.approx(1.85)
    assert p == pytest.approx(stats.chi2.sf(1.85 ** 2 / 0.6775, 1))
    assert statistics.logrank([4, 5, 6], [1, 1, 1], [1, 2, 3], [1, 1, 1])[1] == pytest.approx(-1.85)
    assert statistics.logrank([9, 9], [0, 0], [9, 9], [0, 0]) == (1.0, 0.0)  # no event


def test_the_kaplan_meier_median_by_hand():
    """Times 2, 4 (censored), 6, 8: S falls to 3/4 at 2 and to 3/4 x 1/2 at 6, the first time
    below one half: the median is 6. With every run censored it is never reached."""
    assert statistics.km_median([2, 4, 6, 8], [1, 0, 1, 1])["median"] == 6
    assert statistics.km_median([9, 9, 9], [0, 0, 0])["median"] is None


def test_a_late_seed_moves_the_restricted_mean_not_the_log_rank_verdict():
    """Prediction epsilon-optimal at 800-2,000 steps on 9 seeds and at 204,000 on the tenth,
    no transfer at 3,200 on all ten: prediction's restricted mean is the later (21,640 against
    3,200), yet its events come sooner: "no transfer later than prediction" is reproduced by
    the log-rank test. A run that never gets there (censored at its length) counts as the
    run's length in the restricted mean. (The median is the first time S falls below one half:
    1,300, the sixth of ten.)"""
    pred = [800, 900, 1000, 1100, 1200, 1300, 1500, 1800, 2000, 204000]
    rows = [{"method": "prediction", "variant": "", "seed": i, "steps": 400_000,
             "epsilon_optimal_step": t, "ends_epsilon_optimal": 1.0} for i, t in enumerate(pred)]
    rows += [{"method": "no_transfer", "variant": "", "seed": i, "steps": 400_000,
              "epsilon_optimal_step": 3200, "ends_epsilon_optimal": 1.0} for i in range(10)]
    s = pd.DataFrame(rows)
    a, b = {"method": "no_transfer", "variant": ""}, {"method": "prediction", "variant": ""}
    out = statistics.time_to_event(s, a, b, "epsilon_optimal_step")
    assert out["mean_b"] == pytest.approx(np.mean(pred)) and out["difference"] < 0
    assert out["verdict"] == REPRODUCED and out["p_value"] < 0.05
    assert out["km_b"]["median"] == 1300 and out["km_a"]["median"] == 3200
    s.loc[(s.method == "prediction") & (s.seed == 9), ["epsilon_optimal_step",
                                                        "ends_epsilon_optimal"]] = [400_001, 0.0]
    censored = statistics.time_to_event(s, a, b, "epsilon_optimal_step")
    assert censored["mean_b"] == pytest.approx((sum(pred[:9]) + 400_000) / 10)
    assert censored["verdict"] == REPRODUCED


def test_a_pairs_claim_whose_method_was_not_run_says_not_run():
    """Two pairs; shared features run in pair a only: claim T (prediction vs no transfer) is
    judged on both, claim F (shared features vs no transfer) on pair a, and on pair b it is
    *not run*, counted apart and named in the index line, never a verdict."""
    from omegaconf import OmegaConf

    from predtransfer.studies import pairs
    rows = [{"pair": p, "reading": "r", "learner": "q_learning", "env": "e", "method": m,
             "variant": "", "seed": k, "steps": 1000, "cost_of_learning": float(v + k % 2)}
            for p in ("a", "b") for k in range(6)
            for m, v in (("prediction", -10), ("no_transfer", -50), ("shared_features", -40))
            if not (p == "b" and m == "shared_features")]
    spec = OmegaConf.create({
        "T": {"better": "prediction", "than": "no_transfer", "metric": "cost_of_learning",
              "text": "t"},
        "F": {"better": "shared_features", "than": "no_transfer",
              "metric": "cost_of_learning", "text": "f"}})
    s = pd.DataFrame(rows)
    judged = {(c["claim"], c["pair"]) for c in pairs.compare(s, spec)}
    assert judged == {("T", "a"), ("T", "b"), ("F", "a")}
    (unrun,) = pairs.not_run_claims(s, spec)
    assert (unrun["claim"], unrun["pairs"], unrun["methods"]) == ("F", 1, ["shared_features"])
    cs = pairs.compare(s, spec)
    statistics.holm_verdicts(cs)
    said = " ".join(pairs.verdict_sentences(cs, [unrun]))
    assert said.endswith("not run (no verdict): F (r, Q).")
    assert "Of 2 claim cells" in said  # T on pairs a and b, F on a alone


def test_a_pairs_study_s_verdict_is_counted_in_sentences_and_a_table_by_hand():
    """Claim A on 4 pairs: reproduced on all 4 (Q), on 3 and not on 1 (MB); claim B (Q): on 3,
    inconclusive on 1, not on none; a share claim S (Q): transfer on 1 pair, negligible on 2,
    undecided on 1 (share 5% with its interval across the 10% minimum). So of the 3 plain
    cells 1 is reproduced on every pair, 1 more on most pairs and not on any, and 1 is not
    reproduced on at least one pair (A MB, 1 of 4); the share claim: 1 of 4 above, 2 below."""
    from predtransfer.studies import pairs
    R, NR, INC = statistics.REPRODUCED, statistics.NOT_REPRODUCED, statistics.INCONCLUSIVE

    def cell(claim, learner, verdicts, share=None):
        return [{"claim": claim, "reading": "r", "learner": learner, "pair": f"p{i}",
                 "verdict": v, "verdict_holm": v,
                 **({"transfer_share": share[i]} if share else {})}
                for i, v in enumerate(verdicts)]
    shares = [{"share": s, "ci_low": lo, "ci_high": hi} for s, lo, hi in
              ((0.5, 0.3, 0.7), (0.01, 0.0, 0.02), (0.0, -0.01, 0.01), (0.05, -0.1, 0.2))]
    cs = (cell("A", "q_learning", [R] * 4) + cell("A", "model_based", [R, R, R, NR])
          + cell("B", "q_learning", [R, R, R, INC]) + cell("S", "q_learning", [R] * 4, shares))
    said = pairs.verdict_sentences(cs)
    assert len(said) == 2
    assert said[0].startswith("Of 3 claim cells") and "on 4 pairs), 1 is reproduced on every " \
        "pair and 1 more on most pairs" in said[0]
    assert said[1].startswith("1 is not reproduced on at least one pair, most often A (r, MB) "
                              "on 1 of 4")
    assert "above its minimum on 1 of 4 pair verdicts and below it on 2" in said[1]
    table = "\n".join(pairs.verdict_table(cs))
    assert "| r | Q | 4 / 0 of 4 | 3 / 0 of 4 | transfer 1, negligible 2 of 4 |" in table
    assert "| r | MB | 3 / 1 of 4 | – | – |" in table


def test_a_lower_is_better_gap_claim_reads_in_its_direction_by_hand():
    """One pair, 6 seeds, a metric that is no time to an event: prediction's final gap to the
    optimum 0.1 + 0.01 k, no transfer's 0.3 + 0.02 k. Claimed lower: the mean paired
    difference is no transfer's less prediction's, the mean of 0.2 + 0.01 k = 0.225,
    reproduced, by the bootstrap (not the log-rank test); the means keep the metric's sign."""
    from omegaconf import OmegaConf

    from predtransfer.studies import pairs
    rows = [{"pair": "p", "reading": "r", "learner": "q_learning", "env": "e", "method": m,
             "variant": "", "seed": k, "steps": 1000, "final_policy_gap": v}
            for k in range(6) for m, v in (("prediction", 0.1 + 0.01 * k),
                                           ("no_transfer", 0.3 + 0.02 * k))]
    claim = {"better": "prediction", "than": "no_transfer", "metric": "final_policy_gap",
             "text": "x", "lower": True}
    (c,) = pairs.compare(pd.DataFrame(rows), OmegaConf.create({"G": claim}))
    assert c["difference"] == pytest.approx(0.225) and c["verdict"] == "reproduced"
    assert (c["mean_a"], c["mean_b"]) == pytest.approx((0.125, 0.35)) and "km_a" not in c
