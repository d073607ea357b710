"""Studies (predtransfer/study.py): a small one run end to end, and its inputs checked."""
import json
import re

import pytest

from predtransfer import study
from predtransfer.errors import InputError

from conftest import study_folder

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
def studies(tmp_path, monkeypatch):
    return study_folder(tmp_path, monkeypatch, {"tiny": STUDY})


def test_a_study_runs_each_reading_and_shares_the_runs_it_does_not_change(studies):
    root = studies / "out" / "experiments"
    verdicts = study.run("tiny", [f"run.results_dir={root}"])
    assert list(verdicts) == ["paper", "literal"]
    assert {c["claim"] for c in verdicts["paper"]} == {"G1", "G2", "G3"}
    assert len(verdicts["paper"]) == 6  # 3 claims x 2 learners of fig3
    # 2 learners x (no transfer, shared features, 4 taus, prediction) x 2 seeds under paper;
    # the literal reading changes only the 2 x 2 prediction runs
    runs = list((root / "tiny" / "runs" / "fig3").glob("*.sha256"))
    assert len(runs) == 2 * 7 * 2 + 2 * 2
    assert study.report_path(root, "tiny").parent == studies / "out"  # beside the root
    report = study.report_path(root, "tiny").read_text()
    assert "Does the predicate reading move G1?" in report and "| literal |" in report
    assert (root / "tiny" / "verdicts.png").is_file() and (root / "tiny" / "verdicts.pdf").is_file()
    # no creation date: redrawn from the same runs, the committed PDF stays the same file
    assert b"/CreationDate" not in (root / "tiny" / "verdicts.pdf").read_bytes()
    assert json.loads((root / "tiny" / "verdicts.json").read_text()).keys() == {"paper", "literal"}
    assert "## tiny" in (studies / "out" / "EXPERIMENTS.md").read_text()


def test_bad_studies_stop_before_any_run(studies):
    root = studies / "out2"
    with pytest.raises(InputError, match="no such study"):
        study.run("nope", [f"run.results_dir={root}"])
    with pytest.raises(InputError, match="reading paper"):
        study.run("tiny", ["learner.alpha=7", f"run.results_dir={root}"])
    assert not root.exists()


def _every_study_override_list() -> list:
    """The override lists the studies of experiments/ compose (as study.py, pairs.py and
    sweeps.py build them), and some a user could type, right and wrong."""
    from omegaconf import OmegaConf
    lists = []
    for name in study.known():
        spec = OmegaConf.to_container(study.load(name))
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
    from hydra import compose as hydra_compose, initialize_config_dir
    from omegaconf import OmegaConf
    from predtransfer import CONF_DIR
    from predtransfer.config import composer, describe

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
