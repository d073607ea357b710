"""Studies (predtransfer/study.py): a small one run end to end, and its inputs checked."""
import json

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
