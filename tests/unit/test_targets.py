"""Studies of kind targets (studies/targets.py): the targets' arithmetic on a made-up summary
whose verdicts are known by hand."""
import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

from predtransfer.studies import targets

SEEDS = range(5)


def _rows(part, predicate, learner, method, variant, costs, accuracy=np.nan):
    return [{"part": part, "predicate": predicate, "learner": learner, "method": method,
             "variant": variant, "seed": seed, "env": "test1", "cost_of_learning": c,
             "convergence_step": 1000.0, "final_cumulative_reward": c,
             "prediction_accuracy": accuracy, "predictions_per_step": 1.0}
            for seed, c in zip(SEEDS, costs)]


@pytest.fixture(scope="module")
def made_up():
    """No transfer costs -100 on every seed. At 0% errors the novel predicate gains 60, the
    confident one 50 (50/60 = 83% kept); at 10% the confident one costs 20 more than no
    transfer on every seed (its interval lies below 0), the novel one gains 10 +- 1."""
    rows = []
    for predicate in ("novel", "confident"):
        rows += _rows("errors", predicate, "q_learning", "no_transfer", "", [-100.0] * 5)
    rows += _rows("errors", "novel", "q_learning", "noisy_prediction", "p=0%", [-40.0] * 5)
    rows += _rows("errors", "confident", "q_learning", "noisy_prediction", "p=0%", [-50.0] * 5)
    rows += _rows("errors", "novel", "q_learning", "noisy_prediction", "p=10%",
                  [-91.0, -89.0, -90.0, -91.0, -89.0])
    rows += _rows("errors", "confident", "q_learning", "noisy_prediction", "p=10%", [-120.0] * 5)
    # a robot-like part: one prediction run per predicate, its variant the predicate's name
    for predicate, cost, acc in (("novel", -30.0, 0.6), ("confident", -35.0, 0.9)):
        rows += _rows("robot", predicate, "model_based", "no_transfer", "", [-50.0] * 5)
        rows += _rows("robot", predicate, "model_based", "prediction", predicate,
                      [cost + k for k in (-1, 0, 1, 0, 0)], acc)
    summary = pd.DataFrame(rows)
    return summary, targets.compare(summary)


def _target(**kw):
    return OmegaConf.create({"text": "t", **kw})


def test_differences_are_signed_so_that_above_zero_is_better(made_up):
    _, cs = made_up
    c = {(c["part"], c["predicate"], c["variant"]): c for c in cs}
    assert c["errors", "confident", "p=0%"]["cost_of_learning"]["difference"] == 50.0
    assert c["errors", "confident", "p=10%"]["cost_of_learning"]["ci_high"] == -20.0
    # the same convergence step everywhere: 0 sooner
    assert c["errors", "novel", "p=0%"]["convergence_step"]["difference"] == 0.0
    assert c["robot", "confident", "confident"]["accuracy"]["mean"] == pytest.approx(0.9)


def test_not_worse_fails_exactly_where_the_interval_lies_below_zero(made_up):
    summary, cs = made_up
    t = targets.check_target("T1", _target(kind="not_worse", predicate="confident",
                                          metric="cost_of_learning", parts=["errors"]),
                            cs, summary, {})
    assert not t["met"]
    assert [(x["variant"], x["ok"]) for x in t["checks"]] == [("p=0%", True), ("p=10%", False)]


def test_keeps_compares_the_gains_over_no_transfer(made_up):
    summary, cs = made_up
    kw = dict(kind="keeps", predicate="confident", of="novel", variant="p=0%",
              metric="cost_of_learning", parts=["errors"])
    t = targets.check_target("T2", _target(share=0.8, **kw), cs, summary, {})
    assert t["met"] and t["checks"][0]["kept"] == pytest.approx(50 / 60)
    assert not targets.check_target("T2", _target(share=0.9, **kw), cs, summary, {})["met"]


def test_robot_targets_accuracy_and_cost_against_the_novel_predicate(made_up):
    summary, cs = made_up
    acc = targets.check_target("T3", _target(kind="at_least", predicate="confident",
                                            metric="prediction_accuracy", value=0.85,
                                            parts=["robot"]), cs, summary, {})
    assert acc["met"]
    cost = targets.check_target("T4", _target(kind="not_worse", predicate="confident",
                                             than="novel", metric="cost_of_learning",
                                             parts=["robot"]), cs, summary, {})
    # confident - novel: -5 on every seed (the same +-1 pattern in both): below 0
    assert not cost["met"] and cost["checks"][0]["difference"] == pytest.approx(-5.0)


def test_pairs_share_counts_pairs_per_learner():
    record = {"comparisons": [
        {"claim": "G1", "reading": "confident", "learner": learner, "verdict": v}
        for learner, verdicts in (("q_learning", ["reproduced"] * 19 + ["inconclusive"]),
                                  ("model_based", ["reproduced"] * 20))
        for v in verdicts] + [{"claim": "G1", "reading": "other", "learner": "q_learning",
                               "verdict": "not reproduced"}]}
    t = _target(kind="pairs_share", study="gen", reading="confident", claim="G1", share=0.95)
    out = targets.check_target("T5", t, [], None, {"gen": record})
    assert out["met"] and out["per_learner"]["q_learning"]["share"] == 0.95
    assert not targets.check_target("T5", _target(**{**t, "share": 0.96}), [], None,
                                   {"gen": record})["met"]


def test_not_worse_after_holm_fails_only_where_a_cell_is_worse_at_the_corrected_level(made_up):
    """At 10% errors the confident predicate costs 20 more on each of 5 seeds: its interval
    lies below 0 (not met), but the exact sign-flip p-value of 5 seeds is 2/2^5 = 0.0625, not
    below 5% even before the correction; Holm over the family's two cells (both 0.0625)
    adjusts it to 2 x 0.0625 = 0.125: met after Holm. The keeps target has no test."""
    summary, cs = made_up
    t = targets.check_target("T1", _target(kind="not_worse", predicate="confident",
                                          metric="cost_of_learning", parts=["errors"]),
                            cs, summary, {})
    worse = t["checks"][1]
    assert worse["p_value"] == pytest.approx(0.0625) and worse["p_holm"] == pytest.approx(0.125)
    assert not t["met"] and t["met_holm"] and worse["ok_holm"]
    kept = targets.check_target("T2", _target(kind="keeps", predicate="confident", of="novel",
                                             variant="p=0%", metric="cost_of_learning",
                                             parts=["errors"], share=0.8), cs, summary, {})
    assert kept["met_holm"] is None


def test_pairs_share_after_holm_counts_the_pairs_reproduced_after_their_correction():
    record = {"comparisons": [
        {"claim": "G1", "reading": "confident", "learner": "q_learning", "verdict": "reproduced",
         "verdict_holm": vh} for vh in ["reproduced"] * 18 + ["inconclusive"] * 2]}
    t = _target(kind="pairs_share", study="gen", reading="confident", claim="G1", share=0.9)
    out = targets.check_target("T5", t, [], None, {"gen": record})
    assert out["met"] and out["met_holm"]
    assert out["per_learner"]["q_learning"]["share_holm"] == 0.9
    strict = targets.check_target("T5", _target(**{**t, "share": 0.95}), [], None, {"gen": record})
    assert strict["met"] and not strict["met_holm"]


def _pairs_record(claim, reading, verdicts_by_learner):
    return {"comparisons": [
        {"claim": claim, "reading": reading, "learner": learner, "verdict": v,
         "verdict_holm": vh}
        for learner, verdicts in verdicts_by_learner.items() for v, vh in verdicts]}


def test_pairs_not_worse_fails_on_one_worse_pair_and_passes_identical_runs():
    """One pair of 3 significantly worse (not reproduced) fails the target; identical runs
    (no evidence: both policies optimal in every run) are no worse; after Holm that pair is
    inconclusive, so the target is met after the correction."""
    worse = ("not reproduced", "inconclusive")
    gen = _pairs_record("final_policy", "prior", {
        "q_learning": [("no evidence", "no evidence")] * 3,
        "model_based": [("reproduced", "reproduced"), ("inconclusive", "inconclusive"), worse]})
    mg = _pairs_record("final_policy", "prior2", {"q_learning": [("inconclusive",) * 2]})
    t = _target(kind="pairs_not_worse", studies=["gen", "mg"], claim="final_policy",
                readings={"gen": "prior", "mg": "prior2"})
    out = targets.check_target("T6", t, [], None, {"gen": gen, "mg": mg})
    assert not out["met"] and out["met_holm"] and out["evidence"] is None
    assert out["per_learner"]["gen model_based"] == {"worse": 1, "pairs": 3, "worse_holm": 0}
    assert out["per_learner"]["mg q_learning"]["pairs"] == 1
    fine = _pairs_record("final_policy", "prior", {"q_learning": [("no evidence",) * 2] * 3})
    assert targets.check_target("T6", t, [], None, {"gen": fine, "mg": mg})["met"]
    few = _pairs_record("final_policy", "prior", {"q_learning": [("too few seeds",) * 2]})
    short = targets.check_target("T6", t, [], None, {"gen": few, "mg": mg})
    assert not short["met"] and short["evidence"] == "too few seeds"


def test_each_target_is_checked_for_every_judged_reading_but_its_own_yardstick(made_up):
    """Without a predicate of its own a target is checked for each reading (the keeps target
    not for novel, whose gain it measures against); a pairs target reads each reading under
    the pairs study's name for it, and where the study has none it is not run."""
    summary, cs = made_up
    spec = OmegaConf.create({
        "predicates": ["novel", "confident"], "judged": ["novel", "confident"],
        "pairs_readings": {"gen": {"confident": "conf"}},
        "targets": {
            "T1": {"kind": "not_worse", "text": "t", "metric": "cost_of_learning",
                   "parts": ["errors"]},
            "T2": {"kind": "keeps", "text": "t", "of": "novel", "share": 0.8,
                   "variant": "p=0%", "metric": "cost_of_learning", "parts": ["errors"]},
            "T5": {"kind": "pairs_share", "text": "t", "study": "gen", "claim": "G1",
                   "share": 0.9}}})
    record = _pairs_record("G1", "conf", {"q_learning": [("reproduced",) * 2] * 10})
    out = targets.check_targets(spec, cs, summary, {"gen": record})
    got = {(t["target"], t["reading"]): t for t in out}
    assert list(got) == [("T1", "novel"), ("T1", "confident"), ("T2", "confident"),
                         ("T5", "novel"), ("T5", "confident")]
    assert got["T1", "novel"]["met"] and not got["T1", "confident"]["met"]
    assert got["T5", "novel"]["evidence"] == targets.NOT_RUN and not got["T5", "novel"]["met"]
    assert got["T5", "confident"]["met"]
    assert targets.judged(spec, OmegaConf.create({"predicate": "novel"})) == ["novel"]
    assert list(targets.readings(OmegaConf.create(
        {"predicates": ["novel"], "readings": {"prior": ["method.prediction.prior=x"]}}))) == [
        "novel", "prior"]


def test_against_another_reading_pairs_prediction_runs_whatever_their_variant():
    """A reading that is not a predicate (a prior) labels its prediction run with its
    predicate's name ("novel"): against the novel predicate it pairs with novel's run."""
    rows = []
    for reading, cost in (("novel", -30.0), ("prior", -40.0)):
        rows += _rows("robot", reading, "model_based", "no_transfer", "", [-50.0] * 5)
        rows += _rows("robot", reading, "model_based", "prediction", "novel",
                      [cost + k for k in (-1, 0, 1, 0, 0)], 0.9)
    summary = pd.DataFrame(rows)
    cs = targets.compare(summary)
    t = targets.check_target("T4", _target(kind="not_worse", predicate="prior", than="novel",
                                          metric="cost_of_learning", parts=["robot"]),
                            cs, summary, {})
    assert t["checks"][0]["difference"] == pytest.approx(-10.0) and not t["met"]


def test_the_targets_verdict_in_sentences_and_a_table_by_hand():
    """T1 met under a, not under b; T2 met under neither (b: not run); T3 met under both: 3 of
    6 checks met, no reading meets T2, every reading meets T3, a meets most (2 of 3)."""
    from predtransfer.studies import targets
    ts = [{"target": n, "reading": r, "met": m, "evidence": e, "text": f"{n} holds"}
          for n, r, m, e in (
        ("T1", "a", True, None), ("T1", "b", False, None), ("T2", "a", False, None),
        ("T2", "b", False, "not run"), ("T3", "a", True, None), ("T3", "b", True, None))]
    assert targets.verdict_sentences(ts) == [
        "3 of 6 target checks (target x reading) are met.",
        "No reading meets T2; every reading meets T3.",
        "The reading that meets most is a, 2 of the 3 targets it is checked on."]
    table = "\n".join(targets.targets_table(ts))
    assert "| T1 | T1 holds | met | not met |" in table
    assert "| T2 | T2 holds | not met | not run |" in table
