"""Studies end to end at a tiny size (readings, pairs, targets, tuning), their inputs checked, and
the pairs study's diagnosis."""
import json
import re

import pandas as pd
import pytest
from omegaconf import OmegaConf

from predtransfer.envs.grid import env as grid
from predtransfer.envs.grid.generate import MapSpec, generate_pair
from predtransfer.errors import InputError
from predtransfer.run import store
from predtransfer.run.conditions import conditions
from predtransfer.run.config import compose, validate
from predtransfer.studies import common, pairs
# The command's module loaded too, as `python -m predtransfer.studies.report` in this process
# loads it: importing a submodule binds its name in the package, which must shadow nothing.
from predtransfer.studies import report as _report_command  # noqa: F401
from tests.helpers import make_cfg, run_study, study_folder

STUDY = """\
kind: readings
question: Does the predicate reading move G1?
figures: [fig3]
overrides: [run.seeds=2, run.steps=400, run.train_steps=400, run.curve_points=20,
            run.bootstrap=50, run.jobs=1]
readings:
  paper: []
  literal: [method.prediction.predicate=literal]
"""


@pytest.fixture
def readings_study(tmp_path):
    return study_folder(tmp_path, {"tiny": STUDY})


def test_a_study_runs_each_reading_and_shares_the_runs_it_does_not_change(readings_study):
    root = readings_study / "out" / "experiments"
    verdicts = run_study("tiny", f"run.results_dir={root}")
    assert list(verdicts) == ["paper", "literal"]
    assert {c["claim"] for c in verdicts["paper"]} == {"G1", "G2", "G3"}
    assert len(verdicts["paper"]) == 6  # 3 claims x 2 learners of fig3
    # 2 learners x (no transfer, shared features, 4 taus, prediction, its 2 controls) x 2 seeds
    # and the 4 taus' tuning runs x 1 seed, under paper; the literal reading changes only the
    # 2 x 2 runs of prediction, the 2 x 2 of prediction from scratch and the 2 of the
    # model-based compute-matched control (its budget is its prediction's, measured on a pilot)
    runs = list((root / "tiny" / "runs" / "fig3").glob("*.sha256"))
    assert len(runs) == 2 * (9 * 2 + 4) + 2 * 2 * 2 + 2
    # the report inside the study's folder, nothing beside the root (no EXPERIMENTS.md: the
    # index is its own command's)
    assert sorted(p.name for p in root.parent.iterdir()) == ["experiments"]
    report = common.report_path(root / "tiny", "tiny").read_text()
    assert "Does the predicate reading move G1?" in report and "| literal |" in report
    assert (root / "tiny" / "verdicts.png").is_file() and (root / "tiny" / "verdicts.pdf").is_file()
    # no creation date: redrawn from the same runs, the committed PDF stays the same file
    assert b"/CreationDate" not in (root / "tiny" / "verdicts.pdf").read_bytes()
    assert json.loads((root / "tiny" / "verdicts.json").read_text()).keys() == {"paper", "literal"}
    assert not (root / "EXPERIMENTS.md").exists()
    assert "## tiny" in common.write_index(root).read_text()
    assert "(tiny/TINY" in (root / "EXPERIMENTS.md").read_text()


def test_bad_studies_stop_before_any_run(readings_study):
    root = readings_study / "out2"
    with pytest.raises(InputError, match="Could not find 'experiment/nope'"):
        run_study("nope", f"run.results_dir={root}")
    with pytest.raises(InputError, match="reading paper"):
        run_study("tiny", "learner.alpha=7", f"run.results_dir={root}")
    assert not root.exists()


TINY = ["run.seeds=2", "run.steps=3000", "run.train_steps=3000", "run.curve_points=20",
        "run.bootstrap=50", "run.jobs=1"]


GENERATED = f"""\
question: Does G1 hold on two small generated pairs?
kind: pairs
figure: transfer
overrides: [{", ".join(TINY)}, "figure.methods=[no_transfer,prediction]"]
generate: {{pairs: 2, seed: 5, width: 12, height: 8, lava_pools: 2, pool_size: 3}}
readings:
  q_gamma0: []
  sample_mean: [method.prediction.predictor=sample_mean]
claims:
  G1: {{better: prediction, than: no_transfer, metric: cost_of_learning, text: "lower cost"}}
"""


@pytest.fixture
def generated_study(tmp_path):
    return study_folder(tmp_path, {"gen": GENERATED})


def test_a_generated_pairs_study_runs_end_to_end(generated_study, monkeypatch):
    root = generated_study / "out" / "experiments"
    record = run_study("gen", f"run.results_dir={root}")
    cs = record["comparisons"]
    # 2 pairs x 2 readings x 2 learners, one claim
    assert len(cs) == 8 and {c["pair"] for c in cs} == {"seed5", "seed6"}
    summary = pd.read_parquet(root / "gen" / "summary.parquet")
    assert {"pair", "reading", "cost_of_learning", "method", "seed"} <= set(summary.columns)
    # no transfer's runs are shared by the readings: one id, run once
    runs = list((root / "gen" / "runs" / "seed5").glob("*.sha256"))
    assert len(runs) == 2 * 2 * 1 + 2 * 2 * 2     # learners x seeds x (none; 2 predictors)
    report = common.report_path(root / "gen", "gen").read_text()
    assert "## Pooled" in report
    assert set(pd.read_csv(root / "gen" / "per_pair.csv").pair) == {"seed5", "seed6"}
    verdicts = ("reproduced", "not reproduced", "inconclusive")
    for c in cs:  # every pair that fails is explained in the report
        if c["verdict"] in verdicts[1:]:
            assert f"- {c['pair']} {c['reading']}" in report
    silent = [c for c in cs if c["verdict"] not in verdicts]  # (2 seeds: too few), counted
    assert not silent or f"{len(silent)} claim cells have no verdict" in report
    assert (root / "gen" / "differences.png").stat().st_size > 0
    assert b"/CreationDate" not in (root / "gen" / "differences.pdf").read_bytes()
    index = common.write_index(root).read_text()
    assert "## gen" in index and "reproduced on every pair" in index
    assert "![gen](gen/verdicts.png)" in index
    if silent:  # 2 seeds: no verdict on any pair, and the sentence says so
        assert "have no verdict on any pair (too few seeds or no evidence)" in index
    assert (root / "gen" / "maps" / "seed5" / "train.txt").read_text() == \
        generate_pair(5, MapSpec(width=12, height=8, lava_pools=2, pool_size=3))[0]
    # run again, every run stored: the record's diagnoses are those of the very runs stored,
    # so none is made again, and the report is the same file
    before = (root / "gen" / "comparisons.json").read_bytes()
    monkeypatch.setattr(pairs, "diagnose", lambda *a: pytest.fail("diagnosed again"))
    run_study("gen", f"run.results_dir={root}")
    assert (root / "gen" / "comparisons.json").read_bytes() == before


def test_a_pairs_study_refuses_a_domain_without_test_env_before_any_run(generated_study,
                                                                         monkeypatch):
    """Its diagnosis reads each test task's tables (envs/__init__.py: OPTIONAL)."""
    (generated_study / "no_diagnosis.py").write_text(
        "from predtransfer.envs.grid.domain import (METRICS, validate, task_names, env_texts,\n"
        "                                           train, test)  # noqa: F401\n")
    monkeypatch.syspath_prepend(str(generated_study))
    root = generated_study / "out" / "experiments"
    with pytest.raises(InputError, match="env.domain=no_diagnosis.*no test_env"):
        run_study("gen", f"run.results_dir={root}", "env.domain=no_diagnosis")
    assert not list(root.rglob("*.parquet"))  # no run


def test_generated_maps_are_not_shipped_maps():
    shipped = {p.read_text() for p in grid.MAPS_DIR.glob("*.txt")}
    for seed in range(1000, 1020):  # experiments/generated.yaml's seeds
        assert not set(generate_pair(seed, MapSpec())) & shipped


SMALL_TRAIN = """\
##########
#S...~...#
#.##.~.#.#
#....~..G#
##########
"""


SMALL_TEST = """\
#########
#S.~....#
#.#~.##.#
#...~..G#
#########
"""


@pytest.mark.parametrize("goal", grid.GOAL_TRANSITIONS)
def test_diagnosis_finds_exactly_the_wrong_predictions(tmp_path, goal):
    """Grid moves depend on the agent-centric state alone except the restart goal's jump back
    to the start, which depends on where the goal is: with sample means trained long, an
    absorbing goal gives no wrong prediction at all, a restart goal wrong next states only
    for moves into the goal (hand-derived; the diagnosis does not know it)."""
    for name, text in (("a", SMALL_TRAIN), ("b", SMALL_TEST)):
        (tmp_path / f"{name}.txt").write_text(text)
    cfg = compose(["figure=transfer", f"env.train_map={tmp_path / 'a.txt'}",
                   f"env.test_map={tmp_path / 'b.txt'}", f"env.goal={goal}",
                   "method.prediction.predictor=sample_mean", "run.train_steps=60000",
                   f"run.results_dir={tmp_path / 'r'}"])
    d = pairs.diagnose(cfg, "q_learning")
    assert d["predicted"] > 0
    if goal == "absorbing":
        assert d["wrong_next_state"] == 0 and d["wrong_reward"] == 0
    else:
        assert d["wrong_next_state"] > 0 and d["wrong_reward"] == 0
        for w in d["worst_pairs"]:  # d's neighbour in the direction of a is the goal
            assert w["d"] // grid.N_ELEMENTS ** w["a"] % grid.N_ELEMENTS == grid.GOAL


SWEEP = {
    "question": "Is the confident predicate never worse than no transfer here?",
    "kind": "targets",
    "overrides": [*TINY, "method.noisy_prediction.error_rates=[0.0,0.3]",
                  "figure.learners=[q_learning]"],
    "predicates": ["novel", "confident"],
    "parts": {"query_errors": {"figure": "fig6", "axis": "random answers"}},
    "targets": {"T1": {"kind": "not_worse", "text": "not worse", "predicate": "confident",
                       "metric": "cost_of_learning", "parts": ["query_errors"]}},
}


def _spec_text(spec) -> str:
    return OmegaConf.to_yaml(OmegaConf.create(spec))


def test_a_targets_study_runs_end_to_end(tmp_path):
    root = study_folder(tmp_path, {"sw": _spec_text(SWEEP)}) / "out" / "experiments"
    record = run_study("sw", f"run.results_dir={root}")
    assert {(c["predicate"], c["variant"]) for c in record["comparisons"]} == {
        (p, v) for p in ("novel", "confident") for v in ("p=0%", "p=30%")}
    assert (root / "sw" / "query_errors.png").is_file()
    assert b"/CreationDate" not in (root / "sw" / "query_errors.pdf").read_bytes()
    index = json.loads((root / "sw" / "index.json").read_text())
    assert re.match(r"[01] of 1 target checks \(target x reading\) are met\.", index["verdict"])
    assert "meets T1" in index["verdict"] and "| T1 |" in index["table"][2]
    report = common.report_path(root / "sw", "sw").read_text()
    assert "| T1 |" in report and "## query_errors" in report
    # no transfer reads no predicate: its runs are made once for both predicates
    summary = pd.read_parquet(root / "sw" / "summary.parquet")
    none = summary[summary.method == "no_transfer"]
    assert none.run_id.nunique() == 2 and len(none) == 4


@pytest.mark.parametrize("change,where,expected", [
    ({"predicates": ["novel", "wise"]}, "study.predicates", "unknown value 'wise'"),
    ({"judged": ["novel", "wise"]}, "experiments/sw.yaml", "'wise' is not one of"),
    ({"targets": {"T1": {"kind": "best", "text": "x"}}}, "experiments/sw.yaml",
     "kind must be one of"),
    ({"targets": {"T1": {"kind": "at_least", "text": "x", "predicate": "confident",
                         "metric": "m", "parts": ["nope"]}}}, "experiments/sw.yaml",
     "unknown part 'nope'"),
    ({"targets": {"T1": {"kind": "pairs_share", "text": "x", "study": "gen", "claim": "G1",
                         "reading": "r", "share": 0.9}}}, "experiments/sw.yaml",
     "study 'gen' is not among 'pairs_studies'"),
])
def test_a_bad_targets_spec_stops_before_any_run(tmp_path, change, where, expected):
    study_folder(tmp_path, {"sw": _spec_text({**SWEEP, **change})})
    with pytest.raises(InputError, match=expected) as e:
        run_study("sw", f"run.results_dir={tmp_path / 'out'}")
    assert e.value.where == where
    assert not (tmp_path / "out").exists()


DOSE = """\
kind: pairs
question: "How does transfer grow with training?"
figure: transfer
overrides: [run.seeds=3, run.steps=2000, env.test_map=test1, "figure.methods=[no_transfer,prediction]",
            "figure.controls=[prediction_scratch]", "figure.learners=[q_learning]"]
dose:
  key: run.train_steps
  values: [0, 3000]
  lines:
    same: [env.train_map=test1]
    mirrored: [env.train_map=test1, env.train_actions=mirrored]
claims:
  beats_scratch: {better: prediction, than: prediction_scratch, metric: cost_of_learning,
                  share_over: no_transfer, text: "the share that is transfer"}
"""


def test_a_dose_response_study_makes_a_pair_per_line_and_dose(tmp_path):
    """Two training tasks x two doses: four pairs, named line_dose; with no training steps
    prediction is the predictor learned in the test task alone, run for run, so the share of
    its gain that is transfer is exactly 0 (its interval too), while training with mirrored
    actions changes it; the report answers per learner and draws the dose figure."""
    root = study_folder(tmp_path, {"doses": DOSE}) / "out" / "experiments"
    record = run_study("doses", f"run.results_dir={root}")
    cs = {c["pair"]: c for c in record["comparisons"] if c["claim"] == "beats_scratch"}
    assert set(cs) == {"same_0", "same_3000", "mirrored_0", "mirrored_3000"}
    for pair in ("same_0", "mirrored_0"):
        share = cs[pair]["transfer_share"]
        assert cs[pair]["difference"] == 0 and share["ci_low"] == share["ci_high"] == 0
    assert cs["same_3000"]["transfer_share"]["share"] != 0
    # mirrored actions in training: another predictor, so another share (the same maps)
    assert cs["mirrored_3000"]["transfer_share"] != cs["same_3000"]["transfer_share"]
    report = common.report_path(root / "doses", "doses").read_text()
    assert "## Dose-response" in report and "Q-learning: transfer shown in" in report
    assert (root / "doses" / "dose.png").stat().st_size > 0
    assert "dose.png" in common.write_index(root).read_text()


TUNING = """\
kind: tuning
question: "Which values does each method take?"
figure: transfer
overrides: [run.seeds=2, run.steps=1500, run.train_steps=1500, run.curve_points=20,
            run.bootstrap=50, run.jobs=1, method.abstract_policy.tuning_share=0]
generate: {pairs: 2, seed: 3000, width: 12, height: 8, wall_density: 0.1, lava_pools: 1,
           pool_size: 2, lava_free: false}
methods: [no_transfer, abstract_policy, prediction, compute_matched]
objective: cost_of_learning
budget: {q_learning: 3}
sampler_seed: 7
space:
  q_learning: {learner.alpha: [0.1, 0.2, 0.5], learner.q_init: [0.0, 10.0]}
method_space:
  abstract_policy: {learner.q_init: null, method.abstract_policy.taus: [[100], [1000]]}
"""


def test_a_tuning_study_picks_each_methods_best_trial_and_writes_the_variant(tmp_path):
    """Three trials per method, the paper's values first; each method's pick is its trial of
    the highest mean cost of learning over the pairs' runs (read back from the stored runs
    here, independently of the study's own scoring); the compute-matched control is tuned
    against prediction's pick (its pilot runs prediction at those values); the variant file
    it writes composes, and under it each method runs at its pick."""
    root = study_folder(tmp_path, {"tune": TUNING}) / "out" / "experiments"
    run_study("tune", f"run.results_dir={root}")
    folder = root / "tune"
    record = common.load_record(folder)
    for cell, trials in record["trials"].items():
        assert len(trials) == 3 and len({json.dumps(t, sort_keys=True) for t in trials}) == 3
    assert record["trials"]["q_learning no_transfer"][0] == {"learner.alpha": 0.2,
                                                             "learner.q_init": 10.0}
    assert record["trials"]["q_learning abstract_policy"][0]["method.abstract_policy.taus"] == [100]
    rows = []
    for part in record["parts"]:
        s = pd.DataFrame(store.summary_records(store.runs_dir(folder, part["pair"]),
                                               part["run_ids"]))
        s = s[s.method.isin(part["methods"])]
        rows += [{"method": m, "trial": part["trial"], "cost": c}
                 for m, c in zip(s.method, s.cost_of_learning)]
    means = pd.DataFrame(rows).groupby(["method", "trial"]).cost.mean()
    assert means.groupby("method").size().to_dict() == {m: 3 for m in
                                                        ("abstract_policy", "compute_matched",
                                                         "no_transfer", "prediction")}
    text = (folder / "tuned.yaml").read_text()
    variant = OmegaConf.create(text.split("\n", 1)[1])
    for method in ("no_transfer", "abstract_policy", "prediction", "compute_matched"):
        best = int(means[method].idxmax())
        want = [f"{k}={json.dumps(v)}" for k, v in
                record["trials"][f"q_learning {method}"][best].items()]
        assert list(variant.per_method.q_learning[method]) == want, method
    # under the variant, each condition runs at its pick (a figure of the study's learner)
    cfg = make_cfg(["figure=fig3", "figure.learners=[q_learning]"])
    cfg.per_method = OmegaConf.to_container(variant.per_method)
    validate(cfg)
    conds = {c["method"]: c for c in conditions(cfg)}
    picked = dict(o.split("=") for o in variant.per_method.q_learning.no_transfer)
    assert conds["no_transfer"]["q_init"] == float(picked["learner.q_init"])
    assert conds["no_transfer"]["params"]["alpha"] == float(picked["learner.alpha"])
    assert (folder / "tuning.png").stat().st_size > 0
    assert "## The tuned values" in common.report_path(folder, "tune").read_text()
