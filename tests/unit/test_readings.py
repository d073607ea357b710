"""The readings study's robustness counts on hand-made verdicts: a degenerate reading (its
prediction runs made no prediction) is left out where it is one, and a seed-unstable cell's
changes are not the reading's."""
import pytest
from omegaconf import OmegaConf

from predtransfer.errors import InputError
from predtransfer.studies import narrowed, readings

R, NR, INC = "reproduced", "not reproduced", "inconclusive"


def _cell(claim, env, learner, verdict, unstable=False):
    return {"claim": claim, "figure": {"test1": "fig3", "test2": "fig4"}[env], "env": env,
            "learner": learner, "verdict": verdict, "seed_unstable": unstable,
            "comparisons": [{"ci_low": 1.0, "ci_high": 2.0}]}


def _rows(reading_predictions):
    """Summary records: one prediction and one no-transfer run per (figure, learner)."""
    out = {}
    for reading, per_cell in reading_predictions.items():
        out[reading] = [{"figure": f, "learner": lrn, "method": m,
                         "predictions_per_step": n if m == "prediction" else 0.0}
                        for (f, lrn), n in per_cell.items()
                        for m in ("prediction", "no_transfer")]
    return out


def test_a_reading_without_predictions_is_degenerate_only_where_it_made_none():
    rows = _rows({"paper": {("fig3", "q_learning"): 3.8, ("fig4", "q_learning"): 3.1},
                  "literal": {("fig3", "q_learning"): 0.0, ("fig4", "q_learning"): 0.08}})
    assert readings.degenerate(rows) == {("literal", "fig3", "q_learning")}


def test_robustness_leaves_out_degenerate_readings_and_names_unstable_cells():
    verdicts = {
        "paper": [_cell("G1", "test1", "q_learning", R), _cell("G1", "test2", "q_learning", R),
                  _cell("G2", "test2", "q_learning", R, unstable=True)],
        "literal": [_cell("G1", "test1", "q_learning", INC), _cell("G1", "test2", "q_learning", R),
                    _cell("G2", "test2", "q_learning", NR)],
    }
    idle = {("literal", "fig3", "q_learning")}
    counts = readings.robustness(verdicts, idle)
    assert counts["robust"] == 1                       # G1 test2 alone agrees everywhere
    assert counts["robust_used"] == 2                  # and G1 test1 without the idle reading
    assert counts["unstable_keys"] == [("G2", "fig4", "test2", "q_learning")]
    text = readings.markdown("s", _spec(), verdicts, 10, "x/verdicts.png", "x", idle)
    assert "| literal | 2 | 0 | none | G1 test1 Q | G2 test2 Q |" in text


def _spec():
    from omegaconf import OmegaConf
    return OmegaConf.create({"question": "?", "readings": {"paper": [], "literal": ["x=1"]}})


def test_a_cell_shows_its_holm_verdict_only_where_it_differs():
    plain = _cell("G1", "test1", "q_learning", R)
    assert readings._cell({**plain, "verdict_holm": R}) == "reproduced [1, 2]"
    assert readings._cell({**plain, "verdict_holm": INC}) == \
        "reproduced [1, 2] (Holm: inconclusive)"


def test_only_readings_narrows_a_pairs_study_without_a_readings_block_to_its_default():
    """A pairs study without a readings block runs one reading, ``default``: naming it keeps
    it (with no overrides); naming another stops in one line that offers ``default``."""
    spec = OmegaConf.create({"name": "p", "kind": "pairs", "only_readings": ["default"]})
    assert OmegaConf.to_container(narrowed(spec).readings) == {"default": []}
    spec.only_readings = ["paper"]
    with pytest.raises(InputError, match=r"paper: name one or more of the study's readings "
                                         r"\(default\)"):
        narrowed(spec)
    listed = OmegaConf.create({"name": "p", "kind": "pairs", "only_readings": ["b"],
                               "readings": {"a": [], "b": ["x=1"], "c": []}})
    assert OmegaConf.to_container(narrowed(listed).readings) == {"b": ["x=1"]}


def test_a_cell_not_run_under_every_reading_is_shown_but_not_counted_robust():
    """A claim not run under any reading has one verdict everywhere, which is no robustness:
    it is left out of the counts, and its table cell says not run."""
    nr = {**_cell("E2", "test1", "q_learning", "not run"), "not_run": ["p=20%"]}
    verdicts = {"paper": [_cell("G1", "test1", "q_learning", R), nr],
                "other": [_cell("G1", "test1", "q_learning", NR), nr]}
    counts = readings.robustness(verdicts, set())
    assert (counts["cells"], counts["robust"]) == (1, 0)
    assert readings._cell(nr) == "not run (p=20%)"


def test_a_report_that_fails_leaves_the_previous_set_whole(tmp_path, monkeypatch, capsys):
    """The record is written, then the report fails halfway (verdicts.json rewritten, a new
    figure): the previous record and report come back whole, the stored runs untouched, and
    one line says why; a report that succeeds leaves no copy behind. A folder that is no
    study is refused with nothing created there."""
    import json

    from predtransfer import studies
    from predtransfer.studies import common, report
    folder = tmp_path / "s"
    (folder / "runs").mkdir(parents=True)
    (folder / "runs" / "r.parquet").write_text("a run")
    common.write_record(folder, {"kind": "readings", "v": 1})
    (folder / "READINGS.md").write_text("old report")
    (folder / "verdicts.json").write_text("old verdicts")
    common.drop_previous(folder)

    def failing(record, out_dir):
        (out_dir / "verdicts.json").write_text("new verdicts")
        (out_dir / "new.png").write_text("half a figure")
        raise ValueError("min() arg is an empty sequence")
    monkeypatch.setattr(studies.readings, "report", failing)
    common.write_record(folder, {"kind": "readings", "v": 2})
    with pytest.raises(InputError, match="previous one is kept whole") as e:
        studies.write_report(folder)
    assert "ValueError: min() arg is an empty sequence" in str(e.value)
    assert json.loads((folder / "study.json").read_text())["v"] == 1
    assert (folder / "verdicts.json").read_text() == "old verdicts"
    assert (folder / "READINGS.md").read_text() == "old report"
    assert sorted(p.name for p in folder.iterdir()) == ["READINGS.md", "runs", "study.json",
                                                        "verdicts.json"]
    assert (folder / "runs" / "r.parquet").read_text() == "a run"

    monkeypatch.setattr(studies.readings, "report", lambda record, out_dir: (
        out_dir / "verdicts.json").write_text(f"verdicts {record['v']}"))
    studies.write_report(folder)
    assert (folder / "verdicts.json").read_text() == "verdicts 1"
    assert not (folder / common.PREVIOUS).exists()

    empty = tmp_path / "empty"
    empty.mkdir()
    assert report.main([str(empty)]) == 2
    assert "no stored study here" in capsys.readouterr().err
    assert list(empty.iterdir()) == []


def test_the_readings_verdict_in_three_sentences_by_hand():
    """The robustness example above: 1 of 3 cells keeps one verdict everywhere, 2 under every
    reading that uses prediction; literal moves G1 test1 Q (degenerate there) and G2 test2 Q
    (seed-unstable under paper), so no verdict by its own effect; one more reading, x, moves
    G1 test2 Q alone: the reading that moves most by its own effect."""
    verdicts = {
        "paper": [_cell("G1", "test1", "q_learning", R), _cell("G1", "test2", "q_learning", R),
                  _cell("G2", "test2", "q_learning", R, unstable=True)],
        "literal": [_cell("G1", "test1", "q_learning", INC), _cell("G1", "test2", "q_learning", R),
                    _cell("G2", "test2", "q_learning", NR)],
        "x": [_cell("G1", "test1", "q_learning", R), _cell("G1", "test2", "q_learning", NR),
              _cell("G2", "test2", "q_learning", R)],
    }
    said = readings.verdict_sentences(verdicts, {("literal", "fig3", "q_learning")})
    assert said == [
        "0 of 3 claim cells keep one verdict under every reading, 1 under every reading that "
        "uses prediction there (a reading whose prediction runs made no prediction left out "
        "where it did not).",
        "The reading that moves most verdicts by its own effect is x (1: G1 test2 Q).",
        "1 of the cells that move are seed-unstable under paper (its two halves of the seeds "
        "disagree), so their change is not the reading's."]
