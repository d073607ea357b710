"""The authors' own program as an oracle: ``variant=authors_code`` rerun on the conditions of
their C# runs (results/reference/authors_csharp_test1.csv: full length, 10 seeds) must be
shown equivalent to them on every metric by the rule of predtransfer/analysis/authors.py.

Unlike test_curves.py, the reference here is not the project's own earlier output but another
program's, so a failure means the variant no longer does what the authors' code does. The
planted change shows the check can fail: the initial Q of 0 instead of their 10.
"""
import pytest

from predtransfer.analysis import authors
from predtransfer.run import runner
from predtransfer.run.config import compose, validate


def _overrides(reference, results_dir, extra=()):
    """The project's side of the reference: its figure, the variant, the CSV's t_e per
    learner for the prediction runs; computed afresh (no stored run copied)."""
    t_e = reference[reference.method == "prediction"].groupby("learner").t_e.first()
    return [f"figure={authors.FIGURE}", f"variant={authors.VARIANT}",
            *(f"method.prediction.t_e.{learner}={int(v)}" for learner, v in t_e.items()),
            f"run.seeds={reference.seed.nunique()}", f"run.results_dir={results_dir}",
            "run.reuse_from=[]", "run.jobs=2", *extra]


def _rerun(reference, results_dir, extra=()):
    cfg = compose(_overrides(reference, results_dir, extra))
    validate(cfg)
    runner.run_figure(cfg)
    return authors.project_runs(results_dir)


@pytest.fixture(scope="module")
def reference():
    return authors.load_reference(authors.reference_path("test1"))


def test_the_variant_is_equivalent_to_the_authors_program(reference, tmp_path):
    ours, params, _ = _rerun(reference, tmp_path)
    authors.check_conditions(reference, ours, params)
    rows = authors.compare(reference, ours)
    assert len(rows) == 4 * len(authors.METRICS)
    failed = rows[rows.verdict != authors.EQUIVALENT]
    assert failed.empty, "\n" + authors.full_table(failed)


def test_a_planted_change_fails_the_check(reference, tmp_path):
    """Q-learning without transfer from Q = 0 (theirs: 10) is a different program: its cost of
    learning is a third of theirs."""
    no_transfer = reference[(reference.learner == "q_learning")
                            & (reference.method == "no_transfer")]
    ours, _, _ = _rerun(no_transfer, tmp_path, ["learner.q_init=0", "figure.learners=[q_learning]",
                                            "figure.methods=[no_transfer]"])
    rows = authors.compare(reference, ours[ours.method == "no_transfer"])
    rows = rows[(rows.learner == "q_learning") & (rows.method == "no_transfer")]
    assert (rows.verdict == authors.DIFFERENT).all(), authors.full_table(rows)
