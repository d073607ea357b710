"""``make claims``: each claim of the paper checked against the stored results only.

Writes results/CLAIMS.md and results/claims.json. Every comparison is paired by seed (seed i has
the same random streams in every condition), and uses the seeded percentile bootstrap
(scipy.stats.bootstrap's resamples, metrics.py) of the mean paired difference over seeds, 95%
interval. The verdict rule, stated once:

- a claim "A is better than B" is *reproduced* when the whole interval of (A - B), signed so
  that positive means better, lies above 0; *not reproduced* when it lies below 0; otherwise
  *inconclusive*;
- a claim of "no significant benefit of A over B" is *reproduced* unless the interval lies
  above 0 in the cost of learning or in the final cumulative reward (then *not reproduced*);
- a claim made of several comparisons is reproduced when all of them are, not reproduced when
  any is not, and inconclusive otherwise;
- no verdict without evidence: a claim any of whose comparisons rests on fewer than
  ``--min-seeds`` seeds (default statistics.MIN_SEEDS) is *too few seeds*; else one that is not
  already not reproduced, with a comparison whose two sides are constant and equal, is *no
  evidence* (statistics.evidence_verdict).

Beside each verdict (``rule`` gives all of them from the comparisons'): the verdict after the
Holm-Bonferroni correction within the claim's family (``correct``), the verdict on each half of
the seeds (a cell whose halves disagree is seed-unstable), and for G3 and R4 the one-sided
no-benefit test at each margin (analysis/statistics.py).

Grid claims (Figs. 3-5, per test map and learner): G1 prediction has a lower cost of learning
than no transfer; G2 prediction converges sooner than no transfer, shared features and abstract
policy (best tau); G3 shared features gives no significant benefit over no transfer. Prediction
errors (Fig. 6, test map 1, per learner): E1 the final cumulative reward falls as the error rate
rises, and the drop from 0% to 1% is the largest; E2 above 10% errors convergence is slower than
with no transfer; E3 at every error rate the cost of learning is lower than with no transfer.
Robot (Fig. 8, model-based): R1 the prediction accuracy during the test is the paper's 74%
(reproduced when the 95% interval of the mean over seeds contains 0.74), under each of four
definitions (ACCURACY_CLAIMS); R2 prediction converges
sooner than no transfer; R3 abstract policy (best tau) converges sooner than prediction but to a
worse solution (lower asymptotic slope); R4 shared features does worse than no transfer, in cost
of learning and in final cumulative reward. Network (Fig. 9, Q-learning): N1 shared features
improves on no transfer and N2 abstract policy improves on shared features (final cumulative
reward); N3 prediction converges sooner than each of the other three.

Against prediction's two controls (control_claims, where a figure ran them: Figs. 3-5 and 8):
G1-scratch, prediction's cost of learning is lower than the same predictor's learned in the
test task alone, with the share of the gain that is transfer; G1-matched, lower than no
transfer's given prediction's value updates a step; R-scratch and R-matched the same in the
robot. Abstract policy's tau is the one of the highest mean final reward on its tuning runs,
seeds of their own (labels.best_variants), where they were run.

Read against the optimum (optimality_claims), where the runs valued the greedy policy exactly:
G2-opt, E2-opt (the time to an epsilon-optimal policy), E3b (most seeds end epsilon-optimal at
every error rate) and N3-opt (prediction ends nearest the optimum, gap_to_optimal).
"""
import argparse
import json
import sys
from functools import partial
from pathlib import Path

import numpy as np
import pandas as pd

from omegaconf import OmegaConf

from .. import CONF_DIR, learners
from ..errors import InputError, exit_status
from ..run.conditions import TUNING, error_rate_label, error_rate_of
from ..run.store import check_results_dir, locked
from ..schema import number
from .labels import best_variants
from .tables import km_text, markdown_table
from .statistics import (ALPHA, BOOTSTRAP_METHOD, EVIDENCELESS, INCONCLUSIVE, MIN_SEEDS,
                         N_BOOT, NEGLIGIBLE_TRANSFER, NO_EVIDENCE, NOT_REPRODUCED, NOT_RUN,
                         REPRODUCED, SEED, TOO_FEW_SEEDS, TRANSFER, UNBOUND, UNDECIDED,
                         bootstrap_mean_ci, holm, holm_verdicts, not_run, not_run_record, paired,
                         run_steps, time_to_event, transfer_share, transfer_verdict)

# The effect sizes the verdicts are judged by, fixed before the runs: conf/verdicts.yaml says
# each one's reason.
EFFECT_SIZES = OmegaConf.to_container(OmegaConf.load(Path(CONF_DIR) / "verdicts.yaml"))


def combine(verdicts) -> str:
    verdicts = list(verdicts)
    for missing in (NOT_RUN, TOO_FEW_SEEDS):
        if missing in verdicts:
            return missing
    if all(v == REPRODUCED for v in verdicts):
        return REPRODUCED
    if any(v == NOT_REPRODUCED for v in verdicts):
        return NOT_REPRODUCED
    for missing in (UNBOUND, NO_EVIDENCE):
        if missing in verdicts:
            return missing
    return INCONCLUSIVE


def _best(summary, method):
    rows = summary[summary.method == method]
    return {"method": method, "variant": rows.variant.iloc[0]}


class Conditions(dict):
    """A figure's conditions by method, for one learner: a method that was not run is the
    condition of that method alone, which has no rows, so every comparison of it is *not run*
    (statistics.paired) and no claim reads a verdict from it."""

    def __missing__(self, method):
        return {"method": method}


def _by_learner(summary, figure):
    """(rows, where, the shown variant of each method: Conditions) for each learner of a
    figure's runs."""
    fig = summary[summary.figure == figure]
    if fig.empty:
        return
    fig = best_variants(fig)
    for learner in fig.learner.unique():
        s = fig[fig.learner == learner]
        yield s, {"figure": figure, "env": s.env.iloc[0], "learner": learner}, Conditions(
            {m: _best(s, m) for m in s.method.unique()})


# The claims of no benefit (G3) and R4's reading of it: judged one-sided against a margin
# (statistics.no_benefit; conf/verdicts.yaml); R4's own verdict is its "does worse" comparison.
NO_BENEFIT = ("G3",)
NO_BENEFIT_READ = ("G3", "R4")
SHARE_CLAIMS = ("G1-scratch", "R-scratch")  # judged by the transfer share (transfer_verdict)
DEFAULT = "default"  # the no-benefit test at the default margin (EFFECT_SIZES)


def rule(claim: dict, verdicts: list) -> str:
    """A claim cell's verdict from its comparisons' verdicts (raw, corrected or one half's)."""
    if "first_drop_is_largest" in claim:
        verdicts = [*verdicts, REPRODUCED if claim["first_drop_is_largest"] else NOT_REPRODUCED]
    return combine(verdicts)


def no_benefit_verdict(claim: dict, label: str = DEFAULT) -> str:
    """A no-benefit reading's verdict at one margin: its comparisons' one-sided tests."""
    tests = [c.get("no_benefit", {}).get(label) for c in claim["comparisons"]]
    return combine([c["verdict"] if t is None else t["verdict"]
                    for c, t in zip(claim["comparisons"], tests)])


def _claim(name, where, comparisons, **extra) -> dict:
    """A claim's record: its verdict by ``rule`` (a no-benefit claim: by its one-sided tests at
    the default margin; a share claim: by its transfer share), the same rule on each half of
    the seeds (seed-unstable when the halves disagree) and, for a no-benefit reading, its
    verdict at every margin of the sensitivity table (``no_benefit``)."""
    out = {"claim": name, **where, "comparisons": comparisons, **extra,
           "n_seeds": min((c["n_seeds"] for c in comparisons), default=0),
           "steps": next((c["steps"] for c in comparisons if c.get("steps")), None)}
    out["verdict"] = rule(out, [c["verdict"] for c in comparisons])
    absent = list(dict.fromkeys(x for c in comparisons for x in c.get("not_run", ())))
    if absent:  # no verdict on conditions that were not run, nor on its halves
        return {**out, "verdict": NOT_RUN, "not_run": absent}
    if name in NO_BENEFIT_READ:  # a comparison without the evidence for a test keeps its own
        labels = next((list(c["no_benefit"]) for c in comparisons if "no_benefit" in c), [])
        if labels:
            out["no_benefit"] = {label: no_benefit_verdict(out, label) for label in labels}
        if name in NO_BENEFIT:
            out["verdict"] = no_benefit_verdict(out)
    if name in SHARE_CLAIMS and out["verdict"] not in EVIDENCELESS:
        out["verdict"] = transfer_verdict(extra["transfer_share"],
                                          EFFECT_SIZES["transfer_share_minimum"])
    elif name not in NO_BENEFIT and all(c.get("halves") for c in comparisons):
        out["halves"] = [rule(out, [c["halves"][i] for c in comparisons]) for i in (0, 1)]
        out["seed_unstable"] = out["halves"][0] != out["halves"][1]
    return out


def correct(claims: list) -> list:
    """Holm-Bonferroni within each claim's family (its comparisons over all its cells, one
    config variant): a comparison keeps its verdict when its adjusted p-value is below 5% and
    is inconclusive otherwise; the cell's corrected verdict is its rule over those. R1's
    comparisons (an interval containing 74%, not a test against 0) are not corrected, nor are
    the share claims (an interval of a share against its minimum). A no-benefit claim's
    correction can only make it harder: over its one-sided tests at the default margin, a
    test that shows no benefit keeps that when its adjusted p-value is below 5% and is
    inconclusive otherwise; one that shows a benefit keeps it. A claim not run is in no
    family."""
    families, no_benefit = {}, {}
    for c in claims:
        if c.get("verdict") == NOT_RUN:  # its comparisons that were run are no evidence either
            continue
        if c["claim"] in NO_BENEFIT:
            no_benefit.setdefault(c["claim"], []).extend(
                x["no_benefit"][DEFAULT] for x in c["comparisons"] if "no_benefit" in x)
        elif c["claim"] not in SHARE_CLAIMS:
            families.setdefault(c["claim"], []).extend(
                x for x in c["comparisons"] if "p_value" in x)
    for family in families.values():
        holm_verdicts(family)
    for family in no_benefit.values():
        for t, p in zip(family, holm([t["p_value"] for t in family])):
            t["p_holm"] = float(p)
            t["verdict_holm"] = (INCONCLUSIVE if t["verdict"] == REPRODUCED and p >= ALPHA
                                 else t["verdict"])
    for c in claims:
        if c.get("verdict") in EVIDENCELESS:
            c["verdict_holm"] = c["verdict"]
        elif c["claim"] in NO_BENEFIT and all("no_benefit" in x for x in c["comparisons"]):
            c["verdict_holm"] = combine(x["no_benefit"][DEFAULT]["verdict_holm"]
                                        for x in c["comparisons"])
        elif c["claim"] in NO_BENEFIT or c["claim"] in SHARE_CLAIMS:
            c["verdict_holm"] = c["verdict"]
        else:
            c["verdict_holm"] = rule(c, [x.get("verdict_holm", x["verdict"])
                                         for x in c["comparisons"]])
    return claims


OTHER_METHODS = ("no_transfer", "shared_features", "abstract_policy")


def _prediction_first(pair, s, m, metric) -> list:
    """Each other method of a figure against prediction on ``metric`` (other - prediction:
    above 0 is prediction's lower value, sooner or nearer the optimum); ``pair``: paired, with
    the claims' fewest seeds."""
    return [pair(s, m[other], m["prediction"], metric) for other in OTHER_METHODS]


def _mean(s, condition, metric) -> float:
    rows = s[(s.method == condition["method"]) & (s.variant == condition["variant"])]
    return float(rows[metric].astype(float).mean())


def _margins(s, m, metric) -> dict:
    """A no-benefit test's margins on ``metric``: each share of the sensitivity table (and the
    default, DEFAULT) of transfer by prediction's effect in the cell, |mean prediction - mean
    no transfer| (conf/verdicts.yaml)."""
    effect = abs(_mean(s, m["prediction"], metric) - _mean(s, m["no_transfer"], metric))
    shares = {DEFAULT: EFFECT_SIZES["no_benefit_margin"],
              **{f"{x:.0%}": x for x in EFFECT_SIZES["no_benefit_sensitivity"]}}
    return {label: share * effect for label, share in shares.items()}


def _no_benefit(pair, s, m, better, than) -> list:
    """``better`` against ``than`` on the cost of learning and the final reward, each with the
    no-benefit tests of "better improves on than by less than the margin"."""
    return [pair(s, m[better], m[than], k, no_benefit_margins=_margins(s, m, k))
            for k in ("cost_of_learning", "final_cumulative_reward")]


def grid_claims(summary: pd.DataFrame, min_seeds: int = MIN_SEEDS) -> list:
    pair, out = partial(paired, min_seeds=min_seeds), []
    for figure in ("fig3", "fig4", "fig5"):
        for s, where, m in _by_learner(summary, figure):
            none, pred, sf = m["no_transfer"], m["prediction"], m["shared_features"]
            out.append(_claim("G1", where, [pair(s, pred, none, "cost_of_learning")]))
            out.append(_claim("G2", where, _prediction_first(pair, s, m, "convergence_step")))
            out.append(_claim("G3", where, _no_benefit(pair, s, m, "shared_features",
                                                       "no_transfer")))
    return out


# The error rates of the paper's Fig. 6 (Section III-A3: 0%, and 1%, 5%, 10%, 20% and 30%
# random predictions), which E1-E3 are stated over: a rate of them that was not run makes its
# claims *not run*; rates run beside them join the comparisons.
PAPER_ERROR_RATES = (0.0, 0.01, 0.05, 0.1, 0.2, 0.3)


def _error_rates(s) -> tuple:
    """Fig. 6's noisy conditions, the paper's rates and any others run, in order of error rate,
    and those above 10% (E2's)."""
    rates = sorted({*s[s.method == "noisy_prediction"].variant.unique(),
                    *map(error_rate_label, PAPER_ERROR_RATES)}, key=error_rate_of)
    noisy = [{"method": "noisy_prediction", "variant": v} for v in rates]
    return noisy, [n for n in noisy if error_rate_of(n["variant"]) > 10]


def error_claims(summary: pd.DataFrame, min_seeds: int = MIN_SEEDS) -> list:
    pair, out = partial(paired, min_seeds=min_seeds), []
    for s, where, m in _by_learner(summary, "fig6"):
        none = m["no_transfer"]
        noisy, above = _error_rates(s)
        # E1: each step up in the error rate lowers the final reward; the 0 -> 1% drop is largest
        falls = [pair(s, lo, hi, "final_cumulative_reward") for lo, hi in zip(noisy, noisy[1:])]
        drops = [c.get("difference", np.nan) for c in falls]
        largest = bool(drops) and not np.isnan(drops).any() and int(np.argmax(drops)) == 0
        out.append(_claim("E1", where, falls, first_drop_is_largest=largest))
        out.append(_claim("E2", where, [pair(s, n, none, "convergence_step") for n in above]))
        out.append(_claim("E3", where, [pair(s, n, none, "cost_of_learning") for n in noisy]))
    return out


PAPER_ACCURACY = 0.74  # Section III-B2: "only 74% accurate"


# R1 under each definition of the robot's prediction accuracy (envs/robot/domain.py), the paper's
# most plausible first: "the agent-centric system learned to predict state transitions, but its
# predictions were only 74% accurate" speaks of the predicted state, for the actions taken,
# wherever the system has a prediction to make: the trusted pairs, the pose cell alone.
ACCURACY_CLAIMS = {"R1": "accuracy_trusted_pose", "R1-used": "prediction_accuracy",
                   "R1-trusted": "accuracy_trusted", "R1-near": "accuracy_trusted_near"}


def robot_claims(summary: pd.DataFrame, min_seeds: int = MIN_SEEDS) -> list:
    """R1-R4 (Fig. 8, model-based learner). R1 (under each definition of ACCURACY_CLAIMS) is
    reproduced when the 95% bootstrap interval of the mean accuracy over seeds contains the
    paper's 74%."""
    pair, out = partial(paired, min_seeds=min_seeds), []
    for s, where, m in _by_learner(summary, "fig8"):
        none, pred = m["no_transfer"], m["prediction"]
        sf, ap = m["shared_features"], m["abstract_policy"]
        for name, column in ACCURACY_CLAIMS.items():
            if column not in s:
                continue
            if not_run(s, pred):
                out.append(_claim(name, where, [not_run_record(
                    "prediction_accuracy", "prediction", "the paper's 74%", not_run(s, pred))]))
                continue
            acc = s[s.method == "prediction"][column].astype(float).dropna().to_numpy()
            mean, lo, hi = bootstrap_mean_ci(acc, N_BOOT, SEED)
            r1 = {"metric": "prediction_accuracy", "definition": column, "a": "prediction",
                  "b": "the paper's 74%", "n_seeds": int(len(acc)), "mean_a": float(mean),
                  "mean_b": PAPER_ACCURACY, "difference": float(mean - PAPER_ACCURACY),
                  "ci_low": float(lo), "ci_high": float(hi),
                  "verdict": (TOO_FEW_SEEDS if len(acc) < min_seeds else REPRODUCED
                              if lo <= PAPER_ACCURACY <= hi else NOT_REPRODUCED)}
            out.append(_claim(name, where, [r1]))
        out.append(_claim("R2", where, [pair(s, none, pred, "convergence_step")]))
        out.append(_claim("R3", where, [pair(s, pred, ap, "convergence_step"),
                                        pair(s, pred, ap, "asymptotic_slope")]))
        r4 = [pair(s, none, sf, k) for k in ("cost_of_learning", "final_cumulative_reward")]
        for c, reading in zip(r4, _no_benefit(pair, s, m, "shared_features", "no_transfer")):
            if "no_benefit" in reading:  # R4's reading as no benefit: shared features' tests
                c["no_benefit"] = reading["no_benefit"]
        out.append(_claim("R4", where, r4))
    return out


def network_claims(summary: pd.DataFrame, min_seeds: int = MIN_SEEDS) -> list:
    """N1-N3 (Fig. 9, Q-learning): "improves" is read as a higher final cumulative reward."""
    pair, out = partial(paired, min_seeds=min_seeds), []
    for s, where, m in _by_learner(summary, "fig9"):
        none, sf, ap = m["no_transfer"], m["shared_features"], m["abstract_policy"]
        out.append(_claim("N1", where, [pair(s, sf, none, "final_cumulative_reward")]))
        out.append(_claim("N2", where, [pair(s, ap, sf, "final_cumulative_reward")]))
        out.append(_claim("N3", where, _prediction_first(pair, s, m, "convergence_step")))
    return out


# The figures that run the two controls, and the name their control claims go by: G1's
# comparison again (Figs. 3-5), the robot's own (Fig. 8, which has no cost claim of the paper)
CONTROL_CLAIMS = {"fig3": "G1", "fig4": "G1", "fig5": "G1", "fig8": "R"}
SCRATCH, MATCHED = "-scratch", "-matched"


def binding(s, prediction: dict, control: dict, learner: str) -> dict:
    """How much of prediction's work a step a compute-matched control spends: both in the kind
    of work the learner's control matches (learners/: COMPUTE), means over seeds, their ratio,
    and whether it reaches the binding minimum (conf/verdicts.yaml)."""
    kind = learners.LEARNERS[learner].COMPUTE
    work = learners.work_per_step(s)
    column = f"{kind}_per_step"
    mean = {name: _mean(work, cond, column) for name, cond in
            (("prediction", prediction), ("control", control))}
    ratio = mean["control"] / mean["prediction"] if mean["prediction"] > 0 else float("inf")
    return {"kind": kind, **mean, "ratio": ratio,
            "binds": bool(ratio >= EFFECT_SIZES["binding_minimum"])}


def _has_work(s) -> bool:
    return all(_has(s, c) for c in ("updates_per_step", "predictions_per_step",
                                    "backups_per_step"))


def control_claims(summary: pd.DataFrame, min_seeds: int = MIN_SEEDS) -> list:
    """Prediction against its two controls, on G1's metric, where a figure ran them:
    *-scratch, a lower cost of learning than the same predictor learned in the test task
    alone, judged by the share of the gain that is transfer (statistics.transfer_share)
    against its minimum: *transfer*, *negligible transfer* or *undecided*; *-matched, lower
    than no transfer given prediction's work a step (Dyna-Q for Q-learning, the budget measured
    on prediction's pilot runs for the model-based learner: learners/, COMPUTE_MATCHED), so
    the gain is not the computation: a control that spends less than the binding minimum of
    prediction's work is *no evidence (the control does not bind)*, whatever its interval."""
    pair, out = partial(paired, min_seeds=min_seeds), []
    for figure, name in CONTROL_CLAIMS.items():
        for s, where, m in _by_learner(summary, figure):
            pred, metric = m["prediction"], "cost_of_learning"
            scratch, none = m["prediction_scratch"], m["no_transfer"]
            absent = not_run(s, pred, scratch, none)  # the share needs all three
            out.append(_claim(name + SCRATCH, where, [
                not_run_record(metric, "prediction", "prediction_scratch", absent) if absent
                else pair(s, pred, scratch, metric)],
                **({} if absent else {"transfer_share": transfer_share(s, pred, scratch, none,
                                                                        metric)})))
            matched = m["compute_matched"]
            extra = ({"binding": binding(s, pred, matched, where["learner"])}
                     if _has_work(s) and not not_run(s, pred, matched) else {})
            claim = _claim(name + MATCHED, where, [pair(s, pred, matched, metric)], **extra)
            if extra and not extra["binding"]["binds"] and claim["verdict"] not in EVIDENCELESS:
                claim["verdict"] = UNBOUND
                claim.pop("halves", None)
                claim.pop("seed_unstable", None)
            out.append(claim)
    return out


EPSILON_OPTIMAL_MAJORITY = 0.5  # E3b: "reaches" = most seeds end epsilon-optimal


def _share_reached(s, cond, min_seeds: int) -> dict:
    """E3b's comparison: the share of seeds whose final greedy policy is epsilon-optimal, its
    95% bootstrap interval, against a majority: reproduced when the interval lies above
    one half, not reproduced when below, else inconclusive (an interval of a share, not a test
    against 0: not Holm-corrected, as R1)."""
    if not_run(s, cond):
        return not_run_record("ends_epsilon_optimal", f"{cond['method']} {cond['variant']}",
                              "a majority of seeds", not_run(s, cond))
    rows = s[(s.method == cond["method"]) & (s.variant == cond["variant"])]
    ends = rows.ends_epsilon_optimal.astype(float).dropna().to_numpy()
    mean, lo, hi = bootstrap_mean_ci(ends, N_BOOT, SEED)
    return {"metric": "ends_epsilon_optimal", "a": f"{cond['method']} {cond['variant']}",
            "b": "a majority of seeds", "n_seeds": int(len(ends)),
            "steps": run_steps(s, {"method": cond["method"], "variant": cond["variant"]}),
            "mean_a": float(mean),
            "mean_b": EPSILON_OPTIMAL_MAJORITY, "difference": float(mean - EPSILON_OPTIMAL_MAJORITY),
            "ci_low": float(lo), "ci_high": float(hi),
            "verdict": (TOO_FEW_SEEDS if len(ends) < min_seeds else REPRODUCED
                        if lo > EPSILON_OPTIMAL_MAJORITY else NOT_REPRODUCED
                        if hi < EPSILON_OPTIMAL_MAJORITY else INCONCLUSIVE)}


def _has(s, column) -> bool:
    return column in s and s[column].notna().all()


def optimality_claims(summary: pd.DataFrame, min_seeds: int = MIN_SEEDS) -> list:
    """The claims about converging read against the optimum (runs with policy checkpoints:
    envs/grid/domain.py; the network's exact evaluation): G2-opt and E2-opt, the time to an
    epsilon-optimal policy beside G2's and E2's curve reading; E3b, the learner still reaches
    an epsilon-optimal policy at every error rate (E3 is the cost half); N3-opt, prediction
    ends nearest the optimum."""
    pair, out = partial(paired, min_seeds=min_seeds), []
    timed = partial(time_to_event, min_seeds=min_seeds)  # censored at the run's end
    for figure in ("fig3", "fig4", "fig5"):
        for s, where, m in _by_learner(summary, figure):
            if _has(s, "epsilon_optimal_step"):
                out.append(_claim("G2-opt", where,
                                  _prediction_first(timed, s, m, "epsilon_optimal_step")))
    for s, where, m in _by_learner(summary, "fig6"):
        if not _has(s, "epsilon_optimal_step"):
            continue
        noisy, above = _error_rates(s)
        out.append(_claim("E2-opt", where, [timed(s, n, m["no_transfer"], "epsilon_optimal_step")
                                            for n in above]))
        out.append(_claim("E3b", where, [_share_reached(s, n, min_seeds) for n in noisy]))
    for s, where, m in _by_learner(summary, "fig9"):
        if _has(s, "gap_to_optimal"):
            out.append(_claim("N3-opt", where, _prediction_first(pair, s, m, "gap_to_optimal")))
    return out


CLAIM_TEXT = {
    "G1": "transfer by prediction has a lower cost of learning than no transfer",
    "G2": "transfer by prediction converges sooner than no transfer, shared features and "
          "abstract policy",
    "G3": "transfer by shared features gives no significant benefit over no transfer",
    "E1": "final cumulative reward falls as the error rate rises; the 0% -> 1% drop is largest",
    "E2": "above 10% errors, convergence is slower than with no transfer",
    "E3": "at every error rate up to 30%, the cost of learning is lower than with no transfer",
    "R1": "prediction accuracy during the test is 74% (trusted pairs, pose cell: the "
          "paper's most plausible definition)",
    "R1-used": "the same, counting the predictions used (the predicate held), pose and reward",
    "R1-trusted": "the same, every trusted pair's prediction, pose and reward",
    "R1-near": "the same, trusted pairs, the pose within one cell",
    "R2": "transfer by prediction converges sooner than no transfer",
    "R3": "abstract policy converges sooner than prediction, to a worse solution (lower "
          "asymptotic slope)",
    "R4": "shared features does worse than no transfer (cost of learning and final reward)",
    "N1": "shared features improves on no transfer (final cumulative reward)",
    "N2": "abstract policy improves further, on shared features (final cumulative reward)",
    "N3": "transfer by prediction converges fastest",
    "G1-scratch": "G1 against the same predictor learned in the test task alone: the share of "
                  "prediction's gain that comes from the training task (transfer: above the "
                  "stated minimum; negligible transfer: below it)",
    "G1-matched": "G1 against no transfer given prediction's work a step: its gain is "
                  "not the extra computation",
    "R-scratch": "the robot's cost of learning with prediction is lower than with the same "
                 "predictor learned in the test enclosure alone: the share of the gain that is "
                 "transfer, as G1-scratch",
    "R-matched": "the same, against no transfer given prediction's backups a step",
    "G2-opt": "G2 against the optimum: prediction's greedy policy is epsilon-optimal sooner",
    "E2-opt": "E2 against the optimum: above 10% errors, an epsilon-optimal policy comes later "
              "than with no transfer",
    "E3b": "at every error rate up to 30%, most seeds still end with an epsilon-optimal policy",
    "N3-opt": "N3 against the optimum: prediction's final greedy policy is nearest the optimal "
              "one",
}


def _fmt(c):
    if c["verdict"] == NOT_RUN:
        return f"{c['a']} vs {c['b']}, {c['metric']}"
    if c["metric"] == "prediction_accuracy":  # an interval of the mean itself
        return (f"{c['a']}, mean {c['definition']}: {c['mean_a']:.1%} [{c['ci_low']:.1%}, "
                f"{c['ci_high']:.1%}] vs {c['b']}")
    if c["metric"] == "ends_epsilon_optimal":
        return (f"{c['a']}, seeds ending epsilon-optimal: {c['mean_a']:.0%} [{c['ci_low']:.0%}, "
                f"{c['ci_high']:.0%}] vs {c['b']}")
    if "km_a" in c:  # a time to an event, censored at the run's end
        return (f"{c['a']} vs {c['b']}, {c['metric']} (Kaplan-Meier, censored at "
                f"{c['censored_at']:,.0f}): median {km_text(c['km_a'])} vs median "
                f"{km_text(c['km_b'])}; restricted "
                f"means {c['mean_a']:,.0f} vs {c['mean_b']:,.0f}, difference "
                f"{c['difference']:,.0f} [{c['ci_low']:,.0f}, {c['ci_high']:,.0f}]")
    f = ",.3f" if c["metric"] in ("asymptotic_slope", "gap_to_optimal") else ",.0f"
    return (f"{c['a']} vs {c['b']}, {c['metric']}: {c['mean_a']:{f}} vs {c['mean_b']:{f}}, "
            f"difference {c['difference']:{f}} [{c['ci_low']:{f}}, {c['ci_high']:{f}}]")


VARIANTS_DIR = Path("variants")  # <results>/variants/<name>/: the grid figures under a variant
# The variants whose grid figures make figures also runs, each a verdict column of CLAIMS.md:
# the authors' code's readings, and the paper's with every method under its tuned values
# (experiments/tuning.yaml).
OTHER_VARIANTS = ("authors_code", "tuned")


def all_claims(summary: pd.DataFrame, min_seeds: int = MIN_SEEDS) -> list:
    return correct([c for family in (grid_claims, error_claims, robot_claims, network_claims,
                                     optimality_claims, control_claims)
                    for c in family(summary, min_seeds)])


def _outcome(c) -> str:
    """What one comparison's interval shows (its claim's verdict is on the claim's line: for a
    no-benefit claim such as G3, an interval above 0 is evidence against it)."""
    if c["verdict"] == NOT_RUN:
        return f"not run ({', '.join(c['not_run'])})"
    if c["verdict"] == TOO_FEW_SEEDS:
        return f"too few seeds ({c['n_seeds']})"
    if c["verdict"] == NO_EVIDENCE:
        return "no evidence (both sides constant and equal)"
    if c["metric"] == "prediction_accuracy":
        return "contains 74%" if c["verdict"] == REPRODUCED else "excludes 74%"
    if c["metric"] == "ends_epsilon_optimal":
        return {REPRODUCED: "interval above one half", NOT_REPRODUCED: "interval below one half",
                INCONCLUSIVE: "interval contains one half"}[c["verdict"]]
    if "km_a" in c:
        return {REPRODUCED: "log-rank: later", NOT_REPRODUCED: "log-rank: sooner",
                INCONCLUSIVE: "log-rank: no difference shown"}[c["verdict"]]
    if c["ci_low"] > 0:
        return "interval above 0"
    if c["ci_high"] < 0:
        return "interval below 0"
    return "interval contains 0"


def _tests(x) -> str:
    """A comparison's p-values, its halves' verdicts and its no-benefit test, in words."""
    if "p_value" not in x:
        return ""
    out = f"; p {x['p_value']:.4f}" + (f", Holm {x['p_holm']:.4f}" if "p_holm" in x else "")
    if x.get("halves"):
        out += f"; halves: {' / '.join(x['halves'])}"
    if DEFAULT in x.get("no_benefit", {}):
        t = x["no_benefit"][DEFAULT]
        out += (f"; no benefit beyond {t['margin']:,.1f} (one-sided 95% bounds "
                f"[{t['bound_low']:,.1f}, {t['bound_high']:,.1f}]): {t['verdict']} (p "
                f"{t['p_value']:.4f}, Holm {t.get('p_holm', t['p_value']):.4f})")
    return out


def _numbers(claims) -> list:
    lines = []
    for c in claims:
        lines.append(f"- {c['claim']} {c['figure']} {c['learner']}: **{c['verdict']}**"
                     + (f" ({', '.join(c['not_run'])} not run)" if "not_run" in c else
                        f", Holm **{c['verdict_holm']}**")
                     + (f", halves {' / '.join(c['halves'])}" if "halves" in c else ""))
        lines += [f"  - {_fmt(x)}: {_outcome(x)}{_tests(x)}" for x in c["comparisons"]]
        if "first_drop_is_largest" in c:
            lines.append(f"  - the 0% -> 1% drop is the largest: {c['first_drop_is_largest']}")
        if "transfer_share" in c:
            lines.append(f"  - the share of the gain that is transfer: {_share(c['transfer_share'])}")
        if "binding" in c:
            lines.append(f"  - {_binding(c['binding'])}")
    return lines


def _binding(b) -> str:
    return (f"the control's {b['kind'].replace('_', ' ')} a step: {b['control']:.2f} against "
            f"prediction's {b['prediction']:.2f} ({b['ratio']:.0%}: "
            f"{'binds' if b['binds'] else 'does not bind'})")


def _sensitivity_table(claims) -> list:
    """The no-benefit readings' verdicts at every margin of the sensitivity table."""
    cells = [c for c in claims if "no_benefit" in c]
    if not cells:
        return []
    labels = list(cells[0]["no_benefit"])[1:]  # the default margin is one of them
    return ["", "## No benefit, at each margin (paper variant)", "",
            "G3, and R4 read as no benefit: shared features improves on no transfer by less "
            "than the margin (one-sided, each metric; both must hold), the margin a share of "
            "transfer by prediction's effect in the same cell (conf/verdicts.yaml: "
            f"{EFFECT_SIZES['no_benefit_margin']:.0%} by default, fixed before the runs). "
            "R4's own verdict is its claim that shared features does worse.", "",
            *markdown_table(["claim", "figure", "map", "learner",
                             *(f"margin {x}" for x in labels)],
                            [[c["claim"], c["figure"], c["env"], c["learner"],
                              *(c["no_benefit"][x] for x in labels)] for c in cells])]


def _controls_table(claims) -> list:
    """Per cell with controls (paper variant): the four costs of learning, the share of the gain
    that is transfer, how much of prediction's work the compute-matched control spends, and
    the two control claims' verdicts."""
    cells = {}
    for c in claims:
        for kind in (SCRATCH, MATCHED):
            if c["claim"].endswith(kind) and c["verdict"] != NOT_RUN:
                cells.setdefault((c["figure"], c["env"], c["learner"]), {})[kind] = c
    if not cells:
        return []
    rows = []
    for (figure, env, learner), cs in cells.items():
        scratch, matched = cs.get(SCRATCH), cs.get(MATCHED)
        first = (scratch or matched)["comparisons"][0]
        bound = matched.get("binding") if matched else None
        rows.append([figure, env, learner, f"{first['mean_a']:,.0f}",
                     f"{scratch['comparisons'][0]['mean_b']:,.0f}" if scratch else "–",
                     f"{matched['comparisons'][0]['mean_b']:,.0f}" if matched else "–",
                     _share(scratch["transfer_share"]) if scratch else "–",
                     (f"{bound['control']:.2f} / {bound['prediction']:.2f} "
                      f"{bound['kind'].replace('_', ' ')} ({bound['ratio']:.0%})"
                      if bound else "–"),
                     scratch["verdict"] if scratch else "–",
                     f"{matched['verdict']} ({matched['verdict_holm']})" if matched else "–"])
    return ["", "## Prediction against its controls (paper variant)", "",
            "Cost of learning (mean over seeds; 0 is no cost) of transfer by prediction, of the "
            "same predictor learned in the test task alone (scratch) and of no transfer given "
            "prediction's work a step (compute-matched: Dyna-Q with |A| planning updates for "
            "Q-learning; for the model-based learner, at least prediction's mean backups a "
            "step, measured on pilot runs of prediction on seeds of their own before the "
            "scored runs); the share of prediction's gain over no transfer that is transfer, "
            "(prediction - scratch) / (prediction - no transfer), with its 95% bootstrap "
            "interval over seeds, judged against the minimum of "
            f"{EFFECT_SIZES['transfer_share_minimum']:.0%} (conf/verdicts.yaml): *transfer* "
            "above it, *negligible transfer* below, *undecided* across; the control's work a "
            "step against prediction's (it binds from "
            f"{EFFECT_SIZES['binding_minimum']:.0%}: below, its claim is no evidence); the "
            "verdicts of the claims against each (G1-scratch and G1-matched; the robot's "
            "R-scratch and R-matched), Holm's in brackets.", "",
            *markdown_table(["figure", "map", "learner", "prediction", "scratch",
                             "compute-matched", "transfer share", "control's work / "
                             "prediction's", "transfer (scratch)", "beats compute-matched"],
                            rows)]


def _share(x) -> str:
    if x["share"] is None:
        return f"none (prediction's mean gain over no transfer, {x['gain']:,.0f}, is not above 0)"
    return f"{x['share']:.0%} [{x['ci_low']:.0%}, {x['ci_high']:.0%}]"


def _read_summary(path: Path) -> pd.DataFrame:
    try:
        return pd.read_parquet(path)
    except Exception:  # pyarrow's errors for a truncated or altered file
        raise InputError(str(path), "damaged: a figure's run (or make plots) rebuilds it from "
                         "the stored runs") from None


def _evidence(c) -> str:
    """The seeds (the fewest of a cell's comparisons) and test steps a verdict rests on."""
    if c["verdict"] == NOT_RUN:
        return f"– ({', '.join(c['not_run'])} not run)"
    steps = c.get("steps")
    shown = (f"{steps:,}" if isinstance(steps, int) else
             "/".join(f"{x:,}" for x in steps) if steps else "?")
    return f"{c['n_seeds']} × {shown}"


def found(summary: pd.DataFrame) -> str:
    """The seeds per condition and the run lengths a results folder's runs have, per figure."""
    parts = []
    for figure, s in summary.groupby("figure", sort=True):
        tuning = s.variant.str.startswith(TUNING)
        s, tuned = s[~tuning], s[tuning]
        n = s.groupby(["method", "variant", "learner"]).seed.nunique()
        seeds = f"{n.min()}" if n.min() == n.max() else f"{n.min()}-{n.max()}"
        tau = (f" (abstract policy's tau picked on {tuned.seed.nunique()} tuning seeds)"
               if len(tuned) else "")
        lengths = ""
        if "steps" in s:
            pairs = sorted({(int(t), int(x)) for t, x in zip(s.train_steps, s.steps)})
            lengths = ", " + " or ".join(f"{t:,} + {x:,} steps" for t, x in pairs)
        parts.append(f"{figure} {seeds} seeds{tau}{lengths}")
    return "; ".join(parts)


def write(results_dir, min_seeds: int = MIN_SEEDS) -> list:
    """CLAIMS.md and claims.json from <results>/summary.parquet (the paper variant) and, where
    `make figures` stored them, the grid figures under the other variants (OTHER_VARIANTS)."""
    summary = _read_summary(Path(results_dir) / "summary.parquet")
    claims = [{**c, "config_variant": "paper"} for c in all_claims(summary, min_seeds)]
    others = {}  # variant -> its claims, for the variants make figures stored
    for name in OTHER_VARIANTS:
        path = Path(results_dir) / VARIANTS_DIR / name / "summary.parquet"
        if path.exists():
            others[name] = [{**c, "config_variant": name}
                            for c in all_claims(_read_summary(path), min_seeds)]
    Path(results_dir, "claims.json").write_text(
        json.dumps(claims + [c for cs in others.values() for c in cs], indent=1))
    other_of = {name: {(c["claim"], c["figure"], c["learner"]): c for c in cs}
                for name, cs in others.items()}
    lines = ["# The paper's claims, checked", "",
             f"Written by `make claims` from {Path(results_dir) / 'summary.parquet'} only. "
             f"The runs found (seeds per condition, training + test steps): {found(summary)}. "
             f"A verdict needs at least {min_seeds} seeds (`--min-seeds`; fewer: *too few "
             "seeds*) and two sides that are not one and the same constant (else *no "
             "evidence*). Rule (predtransfer/analysis/claims.py): paired by "
             f"seed, {N_BOOT:,}-resample {BOOTSTRAP_METHOD} bootstrap (scipy.stats.bootstrap's resamples) "
             "of the mean difference (first - second condition, ordered so that above 0 is the "
             "claim's direction), 95% interval; a better-than claim is reproduced when the "
             "interval is above 0, not reproduced when below, inconclusive when it contains 0. "
             "A no-benefit claim (G3) is judged one-sided against a margin fixed before the "
             "runs (conf/verdicts.yaml: "
             f"{EFFECT_SIZES['no_benefit_margin']:.0%} of transfer by prediction's effect in "
             "the cell): reproduced when the one-sided 95% upper bound of shared features' "
             "improvement on no transfer lies below the margin in both metrics, not reproduced "
             "when a lower bound lies above it, else inconclusive (the sensitivity table "
             "below gives other margins). A share claim (G1-scratch, R-scratch) is judged by "
             "the share of prediction's gain that is transfer against its minimum "
             f"({EFFECT_SIZES['transfer_share_minimum']:.0%}); a compute-matched claim whose "
             "control spends less than "
             f"{EFFECT_SIZES['binding_minimum']:.0%} of prediction's work a step is *{UNBOUND}*.",
             "",
             "Beside each verdict (predtransfer/analysis/statistics.py): **Holm**, the verdict "
             "after the Holm-Bonferroni correction within the claim's family (all its "
             "comparisons over all its cells; a comparison whose adjusted two-sided sign-flip "
             "p-value is not below 5% becomes inconclusive); **halves**, the verdict on the "
             "first and on the second half of the seeds, and *unstable* where they disagree; "
             "**no benefit** (R4), its reading as a no-benefit claim, judged as G3 is. For G3 "
             "the correction can only make a verdict harder: a one-sided test that shows no "
             "benefit keeps it when its Holm-adjusted one-sided sign-flip p-value is below 5%; "
             "one that shows a benefit keeps that.", "",
             "Against the optimum (the runs' exact values of their greedy policies, summary.md): "
             "G2-opt and E2-opt compare the time to an epsilon-optimal policy (at log-spaced "
             "checkpoints, run.policy_spacing), a run that does not end epsilon-optimal "
             "censored at its length: the verdict by the log-rank test at 5% (later or sooner, "
             "Holm on its p-values), with the Kaplan-Meier medians and the restricted means "
             "beside it; N3-opt compares the network's final gaps to the "
             "optimal policy; E3b asks, per error rate, for the 95% interval of the share of "
             f"seeds ending epsilon-optimal to lie above {EPSILON_OPTIMAL_MAJORITY:.0%} "
             "(below: not reproduced), and is not Holm-corrected (an interval of a share, as "
             "R1's of a mean).", "",
             "Verdicts under the paper's text (variant `paper`, the default) and, for the grid "
             "claims, under the authors' code's readings (variant `authors_code`, "
             f"results/{VARIANTS_DIR}/authors_code/) and under the paper's with every method "
             "at its own values, tuned with one budget per method on held-out generated maps "
             "(variant `tuned`, conf/variant/tuned.yaml, written by experiments/tuning.yaml: "
             f"results/experiments/tuning/TUNING.md; results/{VARIANTS_DIR}/tuned/).", ""]

    def halves(c):
        if "halves" not in c:
            return ""
        return " / ".join(c["halves"]) + (" (*unstable*)" if c["seed_unstable"] else "")

    def both(c):
        return "" if c is None else f"**{c['verdict']}** (Holm: {c['verdict_holm']})"

    lines += markdown_table(
        ["claim", "figure", "map", "learner", "seeds × steps", "verdict (paper)",
         "Holm (paper)", "halves (paper)", "no benefit (paper)",
         *(f"verdict and Holm ({name})" for name in others)],
        [[f"{c['claim']}: {CLAIM_TEXT[c['claim']]}", c["figure"], c["env"], c["learner"],
          _evidence(c), f"**{c['verdict']}**", c["verdict_holm"], halves(c),
          c["no_benefit"][DEFAULT] if c["claim"] == "R4" and "no_benefit" in c else "",
          *(both(other_of[name].get((c["claim"], c["figure"], c["learner"])))
            for name in others)]
         for c in claims])
    if "tuned" in others:
        lines += _moved_table(claims, others["tuned"])
    lines += _controls_table(claims)
    lines += _sensitivity_table(claims)
    lines += ["", "## The numbers (paper variant)", "", *_numbers(claims)]
    for name, cs in others.items():
        lines += ["", f"## The numbers ({name} variant)", "", *_numbers(cs)]
    lines.append("")
    Path(results_dir, "CLAIMS.md").write_text("\n".join(lines))
    print(f"claims -> {Path(results_dir) / 'CLAIMS.md'}, claims.json")
    return claims + [c for cs in others.values() for c in cs]


def deciding(c: dict) -> dict:
    """The comparison a claim's verdict turns on: for a better-than claim its weakest (lowest
    interval end); for G3, a no-benefit claim that a benefit beyond its margin refutes, its
    strongest; for a claim not run, its first comparison not run."""
    if c["verdict"] == NOT_RUN:
        return next(x for x in c["comparisons"] if x["verdict"] == NOT_RUN)
    pick = max if c["claim"] == "G3" else min
    return pick(c["comparisons"], key=lambda x: x["ci_low"])


def moved(claims, tuned) -> list:
    """(paper claim, tuned claim) of every cell whose verdict differs between the paper's
    values and the tuned ones."""
    tuned_of = {(c["claim"], c["figure"], c["learner"]): c for c in tuned}
    return [(c, tuned_of[k]) for c in claims
            if (k := (c["claim"], c["figure"], c["learner"])) in tuned_of
            and tuned_of[k]["verdict"] != c["verdict"]]


def _moved_table(claims, tuned) -> list:
    rows = moved(claims, tuned)
    cells = sum((c["claim"], c["figure"], c["learner"]) in
                {(t["claim"], t["figure"], t["learner"]) for t in tuned} for c in claims)
    return ["", "## The verdicts tuning moves", "",
            f"{len(rows)} of the {cells} grid cells judged under both get another verdict when "
            "every method runs under its tuned values (variant `tuned`) than under the paper's:",
            "", *markdown_table(["claim", "figure", "map", "learner", "paper", "tuned",
                                 "the deciding numbers (tuned)"],
                                [[c["claim"], c["figure"], c["env"], c["learner"],
                                  c["verdict"], t["verdict"],
                                  f"{_fmt(deciding(t))}: {_outcome(deciding(t))}"
                                  if t["verdict"] == NOT_RUN else _fmt(deciding(t))]
                                 for c, t in rows])]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m predtransfer.analysis.claims",
                                 description="Check the paper's claims against a results "
                                             "folder's stored runs: CLAIMS.md, claims.json.")
    ap.add_argument("results_dir", nargs="?", default="work",
                    help="the results folder (default: work; make claims checks results/)")
    ap.add_argument("--min-seeds", type=int, default=MIN_SEEDS,
                    help=f"the fewest seeds a verdict rests on (default {MIN_SEEDS}); below "
                         "it a claim is 'too few seeds'")
    args = ap.parse_args(argv)

    def body():
        check_results_dir(args.results_dir, "results folder")
        number(args.min_seeds, "--min-seeds", lo=2, integer=True)  # one seed has no spread
        if not (Path(args.results_dir) / "summary.parquet").is_file():
            raise InputError(args.results_dir, "no stored runs (summary.parquet) to check the "
                             "claims against: run the figures first (make figures)")
        with locked(args.results_dir, "claims"):
            write(args.results_dir, args.min_seeds)

    return exit_status("predtransfer.analysis.claims", body)


if __name__ == "__main__":
    sys.exit(main())
