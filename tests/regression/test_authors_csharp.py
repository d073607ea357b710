"""The authors' own program as an oracle: ``variant=authors_code`` rerun on the conditions of
their C# runs (results/reference/authors_csharp_<map>.csv: full length, as many seeds) must be
shown equivalent to them on every metric by the rule of predtransfer/analysis/authors.py, in
every map their program was run on.

Unlike test_curves.py, the reference here is not the project's own earlier output but another
program's, so a failure means the variant no longer does what the authors' code does. The
planted change shows the check can fail: the initial Q of 0 instead of their 10.

NOT_SHOWN records the comparisons that 10 seeds could not show equivalent although no
difference was detected: each must stay so (its entry goes when it becomes equivalent), and
every other comparison must be equivalent.
"""
import pytest

from predtransfer.analysis import authors
from predtransfer.run import runner
from predtransfer.run.config import compose, validate


# (map, learner, method, metric): why. Measured, AUTHORS_CSHARP.md: test map 3's model-based
# learner without transfer reaches its minimum at step 2,571 +- 134 against their 2,485 +- 130,
# 86 steps inside a margin of 177, TOST p 0.069; Holm no-difference p 1.
NOT_SHOWN = {("test3", "model_based", "no_transfer", "step_of_minimum"):
             "within the margin, but not shown with 10 seeds"}


def _rerun(reference, test_map, results_dir, extra=()):
    """The project's side of a reference table, computed afresh (no stored run copied)."""
    cfg = compose([*authors.run_overrides(reference, test_map), f"run.results_dir={results_dir}",
                   "run.reuse_from=[]", "run.jobs=2", *extra])
    validate(cfg)
    runner.run_figure(cfg)
    return authors.project_runs(results_dir, authors.figure_for(test_map))


def test_the_reference_tables_are_found():
    assert "test1" in authors.reference_maps()
    assert {key[0] for key in NOT_SHOWN} <= set(authors.reference_maps())


@pytest.mark.parametrize("test_map", authors.reference_maps())
def test_the_variant_is_equivalent_to_the_authors_program(test_map, tmp_path):
    reference = authors.load_reference(authors.reference_path(test_map))
    ours, params, got_map = _rerun(reference, test_map, tmp_path)
    assert got_map == test_map
    authors.check_conditions(reference, ours, params)
    rows = authors.compare(reference, ours)
    assert len(rows) == 4 * len(authors.METRICS)
    known = [(test_map, r.learner, r.method, r.metric) in NOT_SHOWN for r in rows.itertuples()]
    failed = rows[[v != (authors.NOT_SHOWN if k else authors.EQUIVALENT)
                   for v, k in zip(rows.verdict, known)]]
    assert failed.empty, "\n" + authors.full_table(failed)


def test_a_planted_change_fails_the_check(tmp_path):
    """Q-learning without transfer from Q = 0 (theirs: 10) is a different program: its cost of
    learning is a third of theirs."""
    reference = authors.load_reference(authors.reference_path("test1"))
    no_transfer = reference[(reference.learner == "q_learning")
                            & (reference.method == "no_transfer")]
    ours, _, _ = _rerun(no_transfer, "test1", tmp_path,
                        ["learner.q_init=0", "figure.learners=[q_learning]",
                         "figure.methods=[no_transfer]"])
    rows = authors.compare(reference, ours)
    assert len(rows) == len(authors.METRICS)
    assert (rows.verdict == authors.DIFFERENT).all(), authors.full_table(rows)
