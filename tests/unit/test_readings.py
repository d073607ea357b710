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
