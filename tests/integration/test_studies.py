"""Studies end to end at a tiny size (readings, pairs, targets), their inputs checked, and
the pairs study's diagnosis."""
import json
import re

import pandas as pd
import pytest
from omegaconf import OmegaConf

from predtransfer import CONF_DIR, studies
from predtransfer.envs.grid import env as grid
from predtransfer.envs.grid.generate import MapSpec, generate_pair
from predtransfer.errors import InputError
from predtransfer.run.config import compose, composer, describe
from predtransfer.studies import common, pairs
from tests.helpers import study_folder

STUDY = """\
# Question: a test.
question: Does the predicate reading move G1?
figures: [fig3]
overrides: [run.seeds=2, run.steps=400, run.train_steps=400, run.curve_points=20,
            run.bootstrap=50, run.jobs=1]
readings:
  paper: []
  literal: [method.prediction.predicate=literal]
"""


@pytest.fixture
def readings_study(tmp_path, monkeypatch):
    return study_folder(tmp_path, monkeypatch, {"tiny": STUDY})


def test_a_study_runs_each_reading_and_shares_the_runs_it_does_not_change(readings_study):
    root = readings_study / "out" / "experiments"
    verdicts = studies.run("tiny", [f"run.results_dir={root}"])
    assert list(verdicts) == ["paper", "literal"]
    assert {c["claim"] for c in verdicts["paper"]} == {"G1", "G2", "G3"}
    assert len(verdicts["paper"]) == 6  # 3 claims x 2 learners of fig3
    # 2 learners x (no transfer, shared features, 4 taus, prediction) x 2 seeds under paper;
    # the literal reading changes only the 2 x 2 prediction runs
    runs = list((root / "tiny" / "runs" / "fig3").glob("*.sha256"))
    assert len(runs) == 2 * 7 * 2 + 2 * 2
    assert common.report_path(root, "tiny").parent == readings_study / "out"  # beside the root
    report = common.report_path(root, "tiny").read_text()
    assert "Does the predicate reading move G1?" in report and "| literal |" in report
    assert (root / "tiny" / "verdicts.png").is_file() and (root / "tiny" / "verdicts.pdf").is_file()
    # no creation date: redrawn from the same runs, the committed PDF stays the same file
    assert b"/CreationDate" not in (root / "tiny" / "verdicts.pdf").read_bytes()
    assert json.loads((root / "tiny" / "verdicts.json").read_text()).keys() == {"paper", "literal"}
    assert "## tiny" in (readings_study / "out" / "EXPERIMENTS.md").read_text()


def test_bad_studies_stop_before_any_run(readings_study):
    root = readings_study / "out2"
    with pytest.raises(InputError, match="no such study"):
        studies.run("nope", [f"run.results_dir={root}"])
    with pytest.raises(InputError, match="reading paper"):
        studies.run("tiny", ["learner.alpha=7", f"run.results_dir={root}"])
    assert not root.exists()


def _every_study_override_list() -> list:
    """The override lists the studies of experiments/ compose (as study.py, pairs.py and
    targets.py build them), and some a user could type, right and wrong."""
    from omegaconf import OmegaConf
    lists = []
    for name in common.known():
        spec = OmegaConf.to_container(common.load(name))
        kind = spec.get("kind", "readings")
        if kind == "readings":
            lists += [[f"figure={f}", *spec["overrides"], *changes, "run.results_dir=x"]
                      for changes in spec["readings"].values() for f in spec["figures"]]
        elif kind == "pairs":
            pairs = spec.get("pairs") or {"g": ["env.train_map=train", "env.test_map=test2"]}
            lists += [[f"figure={spec['figure']}", *spec["overrides"], *p, *changes,
                       f"figure.name={k}", f"figure.title='Pair {k}'", "run.results_dir=x"]
                      for k, p in pairs.items()
                      for changes in (spec.get("readings") or {"d": []}).values()]
        else:
            lists += [[f"figure={p['figure']}", *spec["overrides"], *p.get("overrides", []),
                       f"method.prediction.predicate={pred}", "run.results_dir=x"]
                      for p in spec["parts"].values() for pred in spec["predicates"]]
    return lists + [
        [], ["figure=fig6", "variant=authors_code", "learner.alpha=0.1", "env=grid"],
        ["learner.alpha=0.1", "figure=fig3"],             # a value before a group's choice
        ["figure=fig3", "+extra.key=1"], ["figure=fig3", "~run.bootstrap"],
        ["figure=fig3", "run.seed=3"], ["figure=fig3", "run.seeds=many"],
        ["figure=fig3", "run.seeds=1,2"], ["figur=fig3"], ["figure=nosuch"],
        ["figure=fig3", "learner.alpha=0.1", "learner.alpha=0.3"], ["figure=fig3", "run.steps"]]


def test_the_composer_makes_hydras_very_configs_and_errors():
    """config.composer composes each set of group choices once and sets the values itself
    with Hydra's own function: every config a study composes, and a user's right and wrong
    overrides, against Hydra's compose itself (the oracle): the same YAML and flags, or the
    same error line."""
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    from omegaconf import OmegaConf

    def hydra(overrides):
        try:
            with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
                cfg = hydra_compose(config_name="config", overrides=overrides)
            return OmegaConf.to_yaml(cfg), OmegaConf.is_struct(cfg), OmegaConf.is_readonly(cfg)
        except Exception as e:
            return str(describe(e, lambda: ["run.seeds", "run.steps"]))

    lists = _every_study_override_list()
    assert len(lists) > 80
    wants = [hydra(overrides) for overrides in lists]
    with composer() as compose:
        for overrides, want in zip(lists, wants):
            try:
                cfg = compose(overrides)
                got = OmegaConf.to_yaml(cfg), OmegaConf.is_struct(cfg), OmegaConf.is_readonly(cfg)
            except InputError as e:
                got = str(e)
            if isinstance(got, str):  # (the hint's keys differ: the oracle's are two)
                got, want = (re.sub(r" \(did you mean [^)]*\)", "", x) for x in (got, want))
            assert got == want, overrides
        a, b = compose(["figure=fig3"]), compose(["figure=fig3"])
        a.learner.alpha = 0.5  # each config its own: a copy of the composed choices
        assert b.learner.alpha != 0.5


TINY = ["run.seeds=2", "run.steps=3000", "run.train_steps=3000", "run.curve_points=20",
        "run.bootstrap=50", "run.jobs=1"]


GENERATED = f"""\
# Question: a test.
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
def generated_study(tmp_path, monkeypatch):
    return study_folder(tmp_path, monkeypatch, {"gen": GENERATED})


def test_a_generated_pairs_study_runs_end_to_end(generated_study):
    root = generated_study / "out" / "experiments"
    record = studies.run("gen", [f"run.results_dir={root}"])
    cs = record["comparisons"]
    # 2 pairs x 2 readings x 2 learners, one claim
    assert len(cs) == 8 and {c["pair"] for c in cs} == {"seed5", "seed6"}
    summary = pd.read_parquet(root / "gen" / "summary.parquet")
    assert {"pair", "reading", "cost_of_learning", "method", "seed"} <= set(summary.columns)
    # no transfer's runs are shared by the readings: one id, run once
    runs = list((root / "gen" / "runs" / "seed5").glob("*.sha256"))
    assert len(runs) == 2 * 2 * 1 + 2 * 2 * 2     # learners x seeds x (none; 2 predictors)
    report = common.report_path(root, "gen").read_text()
    assert "## Pooled" in report and "seed6" in report
    for c in cs:  # every pair that fails is explained in the report
        if c["verdict"] != "reproduced":
            assert f"- {c['pair']} {c['reading']}" in report
    assert (root / "gen" / "differences.png").stat().st_size > 0
    assert b"/CreationDate" not in (root / "gen" / "differences.pdf").read_bytes()
    index = (generated_study / "out" / "EXPERIMENTS.md").read_text()
    assert "## gen" in index and "pairs reproduced" in index
    assert (root / "gen" / "maps" / "seed5" / "train.txt").read_text() == \
        generate_pair(5, MapSpec(width=12, height=8, lava_pools=2, pool_size=3))[0]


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
    return "# Question: a test.\n" + OmegaConf.to_yaml(OmegaConf.create(spec))


def test_a_sweep_study_runs_end_to_end(tmp_path, monkeypatch):
    root = study_folder(tmp_path, monkeypatch, {"sw": _spec_text(SWEEP)}) / "out" / "experiments"
    record = studies.run("sw", [f"run.results_dir={root}"])
    assert {(c["predicate"], c["variant"]) for c in record["comparisons"]} == {
        (p, v) for p in ("novel", "confident") for v in ("p=0%", "p=30%")}
    assert (root / "sw" / "query_errors.png").is_file()
    assert b"/CreationDate" not in (root / "sw" / "query_errors.pdf").read_bytes()
    index = json.loads((root / "sw" / "index.json").read_text())
    assert "targets met" in index["verdict"]
    report = common.report_path(root, "sw").read_text()
    assert "| T1 |" in report and "## query_errors" in report
    # no transfer reads no predicate: its runs are made once for both predicates
    summary = pd.read_parquet(root / "sw" / "summary.parquet")
    none = summary[summary.method == "no_transfer"]
    assert none.run_id.nunique() == 2 and len(none) == 4


@pytest.mark.parametrize("change,expected", [
    ({"predicates": ["novel", "wise"]}, "unknown predicate 'wise'"),
    ({"targets": {"T1": {"kind": "best", "text": "x"}}}, "kind must be one of"),
    ({"targets": {"T1": {"kind": "at_least", "text": "x", "predicate": "confident",
                         "metric": "m", "parts": ["nope"]}}}, "unknown part 'nope'"),
    ({"targets": {"T1": {"kind": "pairs_share", "text": "x", "study": "gen", "claim": "G1",
                         "reading": "r", "share": 0.9}}}, "study 'gen' is not among 'pairs'"),
])
def test_a_bad_sweep_spec_stops_before_any_run(tmp_path, monkeypatch, change, expected):
    study_folder(tmp_path, monkeypatch, {"sw": _spec_text({**SWEEP, **change})})
    with pytest.raises(InputError, match=expected) as e:
        studies.run("sw", [f"run.results_dir={tmp_path / 'out'}"])
    assert "experiments/sw.yaml" in str(e.value)
    assert not (tmp_path / "out").exists()
