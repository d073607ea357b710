"""Every claim's verdict rule on synthetic results whose verdicts are known in advance.

Each synthetic value is  mean(condition, metric) + shared(seed, metric) + own(condition, seed,
metric):  the shared part (large) is common to every condition of a seed, as common random
numbers make it; the own part is drawn per condition as symmetric pairs (v, -v), |v| < 1. So the
paired difference of two conditions over seeds is their difference of means plus a sample that
is symmetric about 0 and smaller than 2 in size: means 3 or more apart give a difference of
that sign at every seed (every bootstrap resample agrees: the verdict is certain), equal means
give a symmetric sample of mean exactly 0 (the interval contains 0: inconclusive).
"""
import json

import numpy as np
import pandas as pd
import pytest

from predtransfer.analysis import claims

N_SEEDS = 12
METRICS = ("cost_of_learning", "convergence_step", "final_cumulative_reward",
           "asymptotic_slope", "prediction_accuracy", "accuracy_trusted",
           "accuracy_trusted_pose", "accuracy_trusted_near")
R, NR, INC = claims.REPRODUCED, claims.NOT_REPRODUCED, claims.INCONCLUSIVE


def synthetic(figure, env, learner, means, seed=0, metrics=METRICS):
    """Rows for ``means``: {(method, variant): {metric: mean}} (missing metrics: 0)."""
    rng = np.random.default_rng(seed)
    shared = rng.normal(0, 100, (N_SEEDS, len(metrics)))
    rows = []
    for (method, variant), m in means.items():
        v = rng.uniform(-1, 1, (N_SEEDS // 2, len(metrics)))
        own = np.concatenate([v, -v])
        for seed_index in range(N_SEEDS):
            row = dict(figure=figure, env=env, learner=learner, method=method, variant=variant,
                       seed=seed_index)
            for j, metric in enumerate(metrics):
                row[metric] = m.get(metric, 0.0) + shared[seed_index, j] + own[seed_index, j]
            rows.append(row)
    return pd.DataFrame(rows)


def grid(cost=None, conv=None, final=None, learner="q_learning"):
    """Figs. 3-5 methods; each argument maps a method to its mean (default 0)."""
    names = {"no_transfer": "", "shared_features": "", "abstract_policy": "tau=100",
             "prediction": "novel"}
    means = {(m, v): {"cost_of_learning": (cost or {}).get(m, 0.0),
                      "convergence_step": (conv or {}).get(m, 0.0),
                      "final_cumulative_reward": (final or {}).get(m, 0.0)}
             for m, v in names.items()}
    return synthetic("fig3", "test1", learner, means)


def verdicts(found):
    return {c["claim"]: c["verdict"] for c in found}


@pytest.mark.parametrize("cost, conv, final, expected", [
    # prediction costs less (by 100: G3's margins 10), converges sooner than all three, ends
    # higher; shared features equal to none (no benefit beyond the margins)
    ({"prediction": 100}, {"prediction": -10}, {"prediction": 100},
     {"G1": R, "G2": R, "G3": R}),
    # prediction costs more; converges later than none only; shared features lowers the cost
    ({"prediction": -10, "shared_features": 10}, {"prediction": 0, "shared_features": 5,
                                                   "abstract_policy": 5}, {},
     {"G1": NR, "G2": INC, "G3": NR}),
    # equal costs; prediction converges later than abstract policy; shared features' final
    # reward higher (a benefit: G3 not reproduced, prediction's effect 0 making its margin 0)
    ({}, {"prediction": -10, "abstract_policy": -20}, {"shared_features": 10},
     {"G1": INC, "G2": NR, "G3": NR}),
])
def test_grid_claims(cost, conv, final, expected):
    assert verdicts(claims.grid_claims(grid(cost, conv, final))) == expected


def test_g3_is_reproduced_when_shared_features_is_worse():
    """A no-benefit claim has two outcomes: a worse method shows no benefit."""
    found = verdicts(claims.grid_claims(grid({"shared_features": -10}, {}, {"shared_features": -10})))
    assert found["G3"] == R


def test_paired_intervals_are_narrower_than_unpaired_when_noise_is_shared():
    """The comparison pairs by seed: the shared part cancels. An unpaired percentile bootstrap of
    the same two samples (resampled independently) is far wider."""
    s = grid({"prediction": 10})
    c = claims.paired(s, {"method": "prediction"}, {"method": "no_transfer"},
                      "cost_of_learning")
    x = s[s.method == "prediction"].cost_of_learning.to_numpy()
    y = s[s.method == "no_transfer"].cost_of_learning.to_numpy()
    rng = np.random.default_rng(1)
    diffs = [rng.choice(x, len(x)).mean() - rng.choice(y, len(y)).mean() for _ in range(4000)]
    lo, hi = np.percentile(diffs, [2.5, 97.5])
    assert 0 < c["ci_high"] - c["ci_low"] < (hi - lo) / 10
    assert c["ci_low"] > 0 and lo < 0   # paired: reproduced; unpaired would not see it
    assert c["difference"] == pytest.approx(10, abs=1)
    assert c["n_seeds"] == N_SEEDS


def fig6(final, conv, cost, learner="q_learning"):
    """Fig. 6 conditions: no transfer and the error rates; each argument maps a label
    ('none', 0, 1, 5, 10, 20, 30 in %) to its mean."""
    means = {("no_transfer", ""): {"final_cumulative_reward": final.get("none", 0.0),
                                   "convergence_step": conv.get("none", 0.0),
                                   "cost_of_learning": cost.get("none", 0.0)}}
    for rate in (0, 1, 5, 10, 20, 30):
        means[("noisy_prediction", f"p={rate}%")] = {
            "final_cumulative_reward": final.get(rate, 0.0),
            "convergence_step": conv.get(rate, 0.0), "cost_of_learning": cost.get(rate, 0.0)}
    return synthetic("fig6", "test1", learner, means)


FALLING = {0: 100, 1: 50, 5: 40, 10: 30, 20: 20, 30: 10}   # the 0 -> 1% drop (50) largest


@pytest.mark.parametrize("final, conv, cost, expected, first_largest", [
    # falls at every step, first drop largest; above 10% slower than none; every rate cheaper
    (FALLING, {"none": 0, 20: 10, 30: 10}, {"none": -10},
     {"E1": R, "E2": R, "E3": R}, True),
    # falls at every step but the 5 -> 10% drop (60) is the largest; 20% converges sooner than
    # none; the 30% rate costs more than none
    ({**FALLING, 10: -20, 20: -30, 30: -40}, {"none": 0, 20: -10, 30: 10},
     {"none": -10, 30: -20}, {"E1": NR, "E2": NR, "E3": NR}, False),
    # the 20 -> 30% step does not fall (equal): inconclusive; above 10% equal convergence;
    # 1% costs the same as none, the rest less
    ({**FALLING, 30: 20}, {}, {"none": -10, 1: -10}, {"E1": INC, "E2": INC, "E3": INC}, True),
])
def test_error_claims(final, conv, cost, expected, first_largest):
    found = claims.error_claims(fig6(final, conv, cost))
    assert verdicts(found) == expected
    assert found[0]["first_drop_is_largest"] is first_largest
    # E2 looks only above 10% errors, E3 at every rate
    assert [c["a"] for c in found[1]["comparisons"]] == ["noisy_prediction p=20%",
                                                         "noisy_prediction p=30%"]
    assert len(found[2]["comparisons"]) == 6


def robot(conv, slope, cost, final, accuracy):
    names = {"no_transfer": "", "shared_features": "", "abstract_policy": "tau=100",
             "prediction": "novel"}
    means = {(m, v): {"convergence_step": conv.get(m, 0.0), "asymptotic_slope": slope.get(m, 0.0),
                      "cost_of_learning": cost.get(m, 0.0),
                      "final_cumulative_reward": final.get(m, 0.0)} for m, v in names.items()}
    s = synthetic("fig8", "test", "model_based", means)
    # accuracy: the paper's 74% plus a per-seed spread of +-1% (symmetric), on prediction only
    spread = np.tile([-0.01, 0.0, 0.01], N_SEEDS // 3)
    # each definition of the accuracy its own level, so a claim reading the wrong one shows
    for column, shift in SHIFTS.items():
        s[column] = np.where(s.method == "prediction",
                             accuracy + shift + spread[s.seed.to_numpy()], np.nan)
    return s


# the definitions' levels around ``accuracy`` (that of R1's definition, the pose cell alone)
SHIFTS = {"accuracy_trusted_pose": 0.0, "prediction_accuracy": -0.04, "accuracy_trusted": 0.04,
          "accuracy_trusted_near": 0.20}


@pytest.mark.parametrize("conv, slope, cost, final, accuracy, expected", [
    # 74% on average; prediction 10 sooner than none; abstract policy sooner still and to a
    # lower slope; shared features worse than none in both
    ({"no_transfer": 10, "abstract_policy": -10}, {"abstract_policy": -10},
     {"shared_features": -10}, {"shared_features": -10}, 0.74,
     {"R1": R, "R1-used": NR, "R1-trusted": NR, "R1-near": NR, "R2": R, "R3": R, "R4": R}),
    # 70%: outside any interval of a +-1% spread; prediction later than none; abstract policy
    # later than prediction; shared features better than none in cost
    ({"no_transfer": -10, "abstract_policy": 10}, {"abstract_policy": -10},
     {"shared_features": 10}, {}, 0.70,
     {"R1": NR, "R1-used": NR, "R1-trusted": R, "R1-near": NR, "R2": NR, "R3": NR, "R4": NR}),
    # equal convergence everywhere; equal slope; shared features worse in cost, equal final
    ({}, {}, {"shared_features": -10}, {}, 0.78,
     {"R1": NR, "R1-used": R, "R1-trusted": NR, "R1-near": NR, "R2": INC, "R3": INC, "R4": INC}),
])
def test_robot_claims(conv, slope, cost, final, accuracy, expected):
    assert verdicts(claims.robot_claims(robot(conv, slope, cost, final, accuracy))) == expected


def network(conv, final):
    names = {"no_transfer": "", "shared_features": "", "abstract_policy": "tau=100",
             "prediction": "novel"}
    means = {(m, v): {"convergence_step": conv.get(m, 0.0),
                      "final_cumulative_reward": final.get(m, 0.0)} for m, v in names.items()}
    return synthetic("fig9", "mesh64", "q_learning", means)


@pytest.mark.parametrize("conv, final, expected", [
    ({"prediction": -10}, {"shared_features": 10, "abstract_policy": 20},
     {"N1": R, "N2": R, "N3": R}),
    ({"prediction": 10}, {"shared_features": -10, "abstract_policy": -20},
     {"N1": NR, "N2": NR, "N3": NR}),
    ({"prediction": -10, "no_transfer": -10}, {"shared_features": 10, "abstract_policy": 10},
     {"N1": R, "N2": INC, "N3": INC}),
])
def test_network_claims(conv, final, expected):
    assert verdicts(claims.network_claims(network(conv, final))) == expected


def test_best_tau_is_the_highest_mean_final_reward():
    """Claims compare the abstract policy's best tau: here tau=1000, whose convergence is
    sooner than prediction's (G2 not reproduced), while tau=100 converges later."""
    s = grid({}, {"prediction": -10})
    other = s[s.method == "abstract_policy"].copy()
    other["variant"] = "tau=1000"
    other["final_cumulative_reward"] += 50
    other["convergence_step"] -= 30
    found = claims.grid_claims(pd.concat([s, other], ignore_index=True))
    g2 = next(c for c in found if c["claim"] == "G2")
    assert g2["comparisons"][2]["a"] == "abstract_policy tau=1000"
    assert g2["verdict"] == NR


def test_the_tuning_runs_pick_the_tau_and_are_never_scored():
    """tau=100 has the higher final reward on the scored runs, tau=1000 on the tuning runs
    (seeds of their own): tau=1000 is compared (its scored runs), and no tuning run is."""
    s = grid({}, {"prediction": -10})
    ap = s[s.method == "abstract_policy"]
    other = ap.assign(variant="tau=1000", final_cumulative_reward=ap.final_cumulative_reward - 50,
                      convergence_step=ap.convergence_step - 30)
    tuning = pd.concat([ap.assign(variant="tuning tau=100"),
                        ap.assign(variant="tuning tau=1000",
                                  final_cumulative_reward=ap.final_cumulative_reward + 50)])
    found = claims.grid_claims(pd.concat([s, other, tuning], ignore_index=True))
    g2 = next(c for c in found if c["claim"] == "G2")
    assert g2["comparisons"][2]["a"] == "abstract_policy tau=1000"
    shown = claims.best_variants(pd.concat([s, other, tuning], ignore_index=True))
    assert set(shown[shown.method == "abstract_policy"].variant) == {"tau=1000"}
    # without tuning runs, the scored runs pick (the paper's way): tau=100
    assert set(claims.best_variants(pd.concat([s, other])).query(
        "method == 'abstract_policy'").variant) == {"tau=100"}


WORK = ("updates_per_step", "predictions_per_step", "backups_per_step")


def test_the_controls_claims_and_the_transfer_share():
    """Costs (higher is better): prediction 0, scratch -30, compute-matched -100, no transfer
    -100: G1-matched reproduced, the share of the gain that is transfer 30 / 100 exactly
    (each condition's own noise sums to 0 over the seeds), its interval above the 10% minimum:
    transfer; with scratch at -5 the share is 5%, its interval below: negligible transfer; a
    compute-matched control as good as prediction: G1-matched inconclusive. Without work
    counters no binding is judged."""
    names = {("no_transfer", ""): -100.0, ("prediction", "novel"): 0.0,
             ("prediction_scratch", "novel"): -30.0, ("compute_matched", ""): -100.0,
             ("shared_features", ""): -100.0, ("abstract_policy", "tau=100"): -100.0}
    s = synthetic("fig4", "test2", "q_learning",
                  {k: {"cost_of_learning": v} for k, v in names.items()})
    found = {c["claim"]: c for c in claims.control_claims(s)}
    assert found["G1-scratch"]["verdict"] == claims.TRANSFER
    assert found["G1-matched"]["verdict"] == R and "binding" not in found["G1-matched"]
    share = found["G1-scratch"]["transfer_share"]
    assert share["share"] == pytest.approx(0.3, rel=1e-9)
    assert 0.1 < share["ci_low"] < 0.3 < share["ci_high"]
    names[("prediction_scratch", "novel")] = -5.0
    s = synthetic("fig4", "test2", "q_learning",
                  {k: {"cost_of_learning": v} for k, v in names.items()})
    assert verdicts(claims.control_claims(s))["G1-scratch"] == claims.NEGLIGIBLE_TRANSFER
    names[("compute_matched", "")] = 0.0
    s = synthetic("fig4", "test2", "q_learning",
                  {k: {"cost_of_learning": v} for k, v in names.items()})
    assert verdicts(claims.control_claims(s))["G1-matched"] == INC


def _with_work(learner, prediction, control):
    """Prediction far better than its control (cost 0 against -100), each with work counters
    (updates, predictions, backups a step), no transfer and scratch without any work."""
    names = {("no_transfer", ""): (-100.0, (1, 0, 0)), ("prediction", "novel"): (0.0, prediction),
             ("prediction_scratch", "novel"): (-30.0, prediction),
             ("compute_matched", ""): (-100.0, control)}
    s = synthetic("fig3", "test1", learner, {k: {"cost_of_learning": v} for k, (v, _) in
                                             names.items()})
    for (method, _), (_, work) in names.items():
        s.loc[s.method == method, list(WORK)] = work
    return next(c for c in claims.correct(claims.control_claims(s))
                if c["claim"] == "G1-matched")


@pytest.mark.parametrize("learner, prediction, control, ratio, verdict", [
    # Dyna-Q: 1 update and 4 planning updates a step against prediction's 1 + 3.8 updates
    ("q_learning", (4.8, 3.8, 0), (1, 0, 4), 5 / 4.8, R),
    # model-based: backups are what it matches; 1.1 against 3.2 does not bind
    ("model_based", (2.8, 1.8, 3.2), (1, 0, 1.1), 1.1 / 3.2, claims.UNBOUND),
    # 2.9 against 3.2 (91%) binds
    ("model_based", (2.8, 1.8, 3.2), (1, 0, 2.9), 2.9 / 3.2, R),
])
def test_a_control_that_does_not_bind_is_no_evidence(learner, prediction, control, ratio,
                                                     verdict):
    """The control's work a step, counted as the learner that ran it counts it (Dyna-Q's
    planning updates are value updates), against prediction's in the kind its learner's
    control matches: below 90% its claim is no evidence, whatever its interval (and its Holm
    verdict the same)."""
    c = _with_work(learner, prediction, control)
    assert c["binding"]["ratio"] == pytest.approx(ratio)
    assert c["verdict"] == verdict and c["verdict_holm"] == verdict


def _cell(name, verdicts_and_p, **extra):
    """A claim cell with hand-set comparisons (verdict, p-value)."""
    comparisons = [{"verdict": v, "p_value": p} for v, p in verdicts_and_p]
    return {"claim": name, "figure": "fig3", "learner": "q_learning",
            "comparisons": comparisons, **extra}


def _no_benefit_cell(tests):
    """A G3 cell whose comparisons' one-sided tests at the default margin are hand-set."""
    return _cell("G3", [(INC, 1.0)] * len(tests)) | {"comparisons": [
        {"verdict": INC, "no_benefit": {claims.DEFAULT: {"verdict": v, "p_value": p}}}
        for v, p in tests]}


def test_holm_within_a_claim_family_by_hand():
    """G1 over three cells with p = 0.01, 0.03, 0.04: Holm's adjusted p-values are 0.03, 0.06,
    0.06, so only the first cell keeps its verdict (the third's "not reproduced" becomes
    inconclusive too). G3 (no benefit) over two cells, one-sided p = 0.04 (no benefit shown),
    0.5 (a benefit shown) and 0.001 (no benefit shown): adjusted 0.08, 0.5, 0.003, so the
    first cell's "no benefit" is corrected away while its benefit stands (not reproduced: the
    correction never makes a no-benefit verdict easier), and the second's stays (reproduced).
    G2 is a family of its own: its one p 0.04 stays."""
    found = claims.correct([
        _cell("G1", [(R, 0.01)]), _cell("G1", [(R, 0.03)]), _cell("G1", [(NR, 0.04)]),
        _no_benefit_cell([(R, 0.04), (NR, 0.5)]), _no_benefit_cell([(R, 0.001)]),
        _cell("G2", [(R, 0.04)])])
    assert [c["verdict_holm"] for c in found] == [R, INC, INC, NR, R, R]
    assert [x["no_benefit"][claims.DEFAULT]["verdict_holm"] for x in found[3]["comparisons"]] \
        == [INC, NR]
    p_holm = [x["p_holm"] for c in (*found[:3], found[5]) for x in c["comparisons"]]
    assert p_holm == pytest.approx([0.03, 0.06, 0.06, 0.04])
    assert [x["no_benefit"][claims.DEFAULT]["p_holm"] for c in found[3:5]
            for x in c["comparisons"]] == pytest.approx([0.08, 0.5, 0.003])


def test_the_halves_are_the_first_and_second_half_of_the_seeds_in_seed_order():
    """Prediction's cost is 10 better than none's at the first 6 seeds only: the full sample and
    the first half reproduce G1, the second half (a symmetric sample about 0) is inconclusive:
    the cell is seed-unstable. The rows are shuffled so that seed order, not row order, counts."""
    s = grid({"prediction": 0})
    first = (s.method == "prediction") & (s.seed < N_SEEDS // 2)
    s.loc[first, "cost_of_learning"] += 10
    s = s.sample(frac=1.0, random_state=3)
    g1 = verdicts_of(claims.grid_claims(s), "G1")
    assert g1["comparisons"][0]["halves"] == [R, INC]
    assert g1["halves"] == [R, INC] and g1["seed_unstable"]
    assert not verdicts_of(claims.grid_claims(grid({"prediction": 10})), "G1")["seed_unstable"]


def verdicts_of(found, name):
    return next(c for c in found if c["claim"] == name)


@pytest.mark.parametrize("sf_cost, default, sensitivity", [
    (-100, R, [R, R, R, R]),      # no benefit: below every margin
    (-96, R, [NR, NR, R, R]),     # 4 better: above 2% (1) and 5% (2.5), below 10% (5)
    (-90, NR, [NR, NR, NR, INC]), # 10 better: above 10% (5); at 20% (10) undecidable
])
def test_g3_is_one_sided_against_a_share_of_prediction_s_effect(sf_cost, default, sensitivity):
    """No transfer's mean cost -100, prediction's -50 (effect 50: margins 1, 2.5, 5, 10 at 2,
    5, 10 and 20%) and final reward 200 and 300 (effect 100: margins 2 to 20), shared features'
    final reward no transfer's: shared features ``100 + sf_cost`` better in cost shows no
    benefit where its one-sided bounds lie below the margin, a benefit where above."""
    s = grid({"no_transfer": -100, "prediction": -50, "shared_features": sf_cost}, {},
             {"no_transfer": 200, "prediction": 300, "shared_features": 200})
    g3 = verdicts_of(claims.grid_claims(s), "G3")
    margins = [x["no_benefit"][claims.DEFAULT]["margin"] for x in g3["comparisons"]]
    assert margins == pytest.approx([5, 10])
    assert g3["verdict"] == default
    assert [g3["no_benefit"][k] for k in ("2%", "5%", "10%", "20%")] == sensitivity


OPTIMALITY_METRICS = ("epsilon_optimal_step", "convergence_step", "final_cumulative_reward",
                      "gap_to_optimal")


@pytest.mark.parametrize("pred, expected", [(-1000, R), (1000, NR), (0, INC)])
def test_g2_against_the_optimum_compares_the_time_to_an_epsilon_optimal_policy(pred, expected):
    """Every run epsilon-optimal near step 3,000 (seeds spread by about 100), prediction's
    1,000 steps sooner or later or not at all: the log-rank test (which knows no pairing, so
    the shift is made larger than the seeds' spread) calls it, whatever the curves'
    convergence says."""
    names = {"no_transfer": "", "shared_features": "", "abstract_policy": "tau=100",
             "prediction": "novel"}
    means = {(m, v): {"epsilon_optimal_step": 3000.0 + (pred if m == "prediction" else 0.0),
                      "convergence_step": -50.0 if m == "prediction" else 0.0}
             for m, v in names.items()}
    s = synthetic("fig3", "test1", "q_learning", means, metrics=OPTIMALITY_METRICS).assign(
        ends_epsilon_optimal=1.0, steps=400_000)
    found = claims.optimality_claims(s)
    assert verdicts(found) == {"G2-opt": expected}
    assert [c["metric"] for c in found[0]["comparisons"]] == ["epsilon_optimal_step"] * 3
    # without the runs' checkpoints there is no such claim
    no_checkpoints = s.assign(epsilon_optimal_step=np.nan)
    assert claims.optimality_claims(no_checkpoints) == []


def _ends(shares):
    """Fig. 6 rows whose ends_epsilon_optimal is 1 for the first k of 12 seeds (k per rate)."""
    rows = []
    for (method, variant), k in shares.items():
        for seed in range(N_SEEDS):
            rows.append(dict(figure="fig6", env="test1", learner="model_based", method=method,
                             variant=variant, seed=seed, epsilon_optimal_step=float(seed),
                             ends_epsilon_optimal=float(seed < k), steps=400_000))
    return pd.DataFrame(rows)


@pytest.mark.parametrize("k30, expected", [(12, R), (1, NR), (6, INC)])
def test_e3b_asks_that_most_seeds_end_epsilon_optimal_at_every_error_rate(k30, expected):
    shares = {("no_transfer", ""): 12, **{("noisy_prediction", f"p={r}%"): 12
                                           for r in (0, 1, 5, 10, 20)},
              ("noisy_prediction", "p=30%"): k30}
    found = {c["claim"]: c for c in claims.optimality_claims(_ends(shares))}
    assert found["E3b"]["verdict"] == expected
    last = found["E3b"]["comparisons"][-1]
    assert last["mean_a"] == pytest.approx(k30 / N_SEEDS)
    assert len(found["E3b"]["comparisons"]) == 6
    assert "p_value" not in last  # an interval of a share: not in a Holm family
    assert found["E3b"]["steps"] == 400_000  # CLAIMS.md's "seeds x steps" for its cell


@pytest.mark.parametrize("pred_gap, expected", [(-10, R), (10, NR)])
def test_n3_against_the_optimum_compares_the_final_gaps(pred_gap, expected):
    names = {"no_transfer": "", "shared_features": "", "abstract_policy": "tau=100",
             "prediction": "novel"}
    means = {(m, v): {"gap_to_optimal": pred_gap if m == "prediction" else 0.0}
             for m, v in names.items()}
    s = synthetic("fig9", "network", "q_learning", means, metrics=OPTIMALITY_METRICS).drop(
        columns="epsilon_optimal_step")
    assert verdicts(claims.optimality_claims(s)) == {"N3-opt": expected}


def test_a_verdict_on_fewer_seeds_than_the_minimum_is_too_few_seeds():
    """One seed's "difference 19 [19, 19]" has no spread: whatever its sign, no claim is
    reproduced or not from it. The claims of a summary cut to the first seeds are all "too
    few seeds" below the minimum, and judged again at it."""
    full = grid({"prediction": 10}, {"prediction": -10})
    for n, expected in ((1, claims.TOO_FEW_SEEDS), (4, claims.TOO_FEW_SEEDS), (5, None)):
        found = claims.all_claims(full[full.seed < n], min_seeds=5)
        # the grid's synthetic runs have no controls: those claims are not run, whatever n
        assert {c["claim"] for c in found if c["verdict"] == claims.NOT_RUN} == {
            "G1-scratch", "G1-matched"}
        found = [c for c in found if c["verdict"] != claims.NOT_RUN]
        if expected is None:
            assert claims.TOO_FEW_SEEDS not in {c["verdict"] for c in found}
        else:
            assert {c["verdict"] for c in found} == {expected}
            assert {c["verdict_holm"] for c in found} == {expected}
        assert all(c["n_seeds"] == n for c in found)
    # the minimum is the caller's: 4 seeds suffice when it is 4
    assert verdicts(claims.grid_claims(full[full.seed < 4], min_seeds=4))["G1"] == R


def test_constant_and_equal_sides_are_no_evidence():
    """A one-step run's curves are all zero: equal constants on both sides are no evidence for
    "no benefit" (G3) nor for anything else; equal constants on one side only are evidence."""
    zero = grid()
    for metric in ("cost_of_learning", "convergence_step", "final_cumulative_reward"):
        zero[metric] = 0.0
    found = verdicts(claims.grid_claims(zero))
    assert found == {"G1": claims.NO_EVIDENCE, "G2": claims.NO_EVIDENCE, "G3": claims.NO_EVIDENCE}
    shifted = zero.copy()
    shifted.loc[shifted.method == "prediction", "cost_of_learning"] = 7.0  # constant, not equal
    assert verdicts(claims.grid_claims(shifted))["G1"] == R


def test_a_claim_not_reproduced_stays_so_beside_a_comparison_without_evidence():
    """G2 compares prediction with three methods: converging later than one of them is not
    reproduced even where another comparison has no evidence."""
    s = grid()
    s["convergence_step"] = 0.0
    s.loc[s.method == "abstract_policy", "convergence_step"] = -5.0  # always 5 steps sooner
    assert verdicts(claims.grid_claims(s))["G2"] == NR


def test_claims_md_states_the_seeds_and_steps_found(tmp_path):
    """CLAIMS.md's header and every row name the seeds and steps the verdicts rest on, from
    the stored summary: none of them a constant of the code."""
    s = grid({"prediction": 10}, {"prediction": -10})
    s = s[s.seed < 7].assign(train_steps=1234, steps=567)
    s.to_parquet(tmp_path / "summary.parquet")
    claims.write(tmp_path)
    text = (tmp_path / "CLAIMS.md").read_text()
    assert "fig3 7 seeds, 1,234 + 567 steps" in text
    assert "| 7 × 567 |" in text
    assert "20 seeds" not in text
    cells = json.loads((tmp_path / "claims.json").read_text())
    assert {(c["n_seeds"], c["steps"]) for c in cells if c["verdict"] != claims.NOT_RUN} == {
        (7, 567)}


def test_a_claim_whose_conditions_were_not_run_is_not_run():
    """Fig. 6 run at 5% errors only: E1-E3 (stated over the paper's rates 0-30%) and their
    readings against the optimum say *not run*, naming the rates; none is reproduced or not
    (the two verdicts empty comparisons would give: every one of none reproduced, no first
    drop). Rates beyond the paper's join the comparisons."""
    s = fig6({}, {}, {})
    only_5 = s[s.variant.isin(["", "p=5%"])].assign(epsilon_optimal_step=1.0,
                                                    ends_epsilon_optimal=1.0)
    found = claims.correct(claims.error_claims(only_5) + claims.optimality_claims(only_5))
    assert {c["claim"]: c["verdict"] for c in found} == {
        k: claims.NOT_RUN for k in ("E1", "E2", "E3", "E2-opt", "E3b")}
    assert all(c["verdict_holm"] == claims.NOT_RUN for c in found)
    assert found[1]["not_run"] == ["noisy_prediction p=20%", "noisy_prediction p=30%"]
    assert "noisy_prediction p=5%" not in found[2]["not_run"]
    extra = synthetic("fig6", "test1", "q_learning", {("noisy_prediction", "p=50%"): {}})
    e3 = claims.error_claims(pd.concat([s, extra]))[2]
    assert e3["verdict"] != claims.NOT_RUN and len(e3["comparisons"]) == 7


def test_claims_on_a_subset_of_methods():
    """Figs. 3-5 run with no transfer and prediction alone: G1 is judged; G2, G3, G2-opt and
    the controls' claims are not run, each naming what is missing; a not-run claim's
    comparisons that were run enter no Holm family (G1's p-value alone is corrected, so
    Holm changes nothing)."""
    s = grid({"prediction": 10}, {"prediction": -10})
    s = s[s.method.isin(["no_transfer", "prediction"])].assign(
        epsilon_optimal_step=1.0, ends_epsilon_optimal=1.0)
    found = {c["claim"]: c for c in claims.all_claims(s)}
    assert found["G1"]["verdict"] == R
    assert {k for k, c in found.items() if c["verdict"] == claims.NOT_RUN} == {
        "G2", "G3", "G2-opt", "G1-scratch", "G1-matched"}
    assert found["G2"]["not_run"] == ["shared_features", "abstract_policy"]
    assert found["G1-matched"]["not_run"] == ["compute_matched"]
    g2_run = found["G2"]["comparisons"][0]
    assert "p_value" in g2_run and "p_holm" not in g2_run
    assert found["G1"]["comparisons"][0]["p_holm"] == found["G1"]["comparisons"][0]["p_value"]


def test_claims_md_says_what_was_not_run(tmp_path):
    s = grid({"prediction": 10})
    s[s.method.isin(["no_transfer", "prediction"])].to_parquet(tmp_path / "summary.parquet")
    claims.write(tmp_path)
    text = (tmp_path / "CLAIMS.md").read_text()
    assert "| – (shared_features, abstract_policy not run) | **not run** |" in text
    assert "- G3 fig3 q_learning: **not run** (shared_features not run)" in text
