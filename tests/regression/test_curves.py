"""CI regression: every case (each curve figure, and the grid figures under the authors' code's
variant) rerun at a reduced size matches results/reference/ within the tolerance of
tests/regression/curves.py (TOLERANCE_SE standard errors of the reference's seed-to-seed spread,
plus a floor for values that do not vary), and the check can fail.

This finds changes, not bugs: it compares the code with its own earlier output. The oracles
are the unit tests. A case is rerun only when a selected test needs it (`-k fig3` reruns Fig. 3
alone); the reruns share one results folder, so each training is done once.
"""
import json
from pathlib import Path

import pytest

from tests.regression import curves as regression

REFERENCE = Path(__file__).resolve().parents[2] / "results" / "reference"


def _reference(case):
    return json.loads(regression.reference_path(REFERENCE, case).read_text())


@pytest.fixture(scope="module")
def rerun(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("regression")
    done = {}

    def get(case):
        if case not in done:
            done[case] = regression.run(case, tmp)
        return done[case]
    return get


@pytest.mark.parametrize("case", regression.CASES)
def test_case_matches_its_reference(rerun, case):
    failures = regression.compare(_reference(case), rerun(case))
    assert not failures, "\n".join(failures)


def _record(mean, sd, curve, case="figX"):
    return {"case": case, "conditions": [{
        "learner": "q_learning", "method": "prediction", "variant": "novel", "n_seeds": 4,
        "metrics": {"cost_of_learning": {"mean": mean, "sd": sd}},
        "curve": {"step": [0, 10], "mean": curve, "sd": [0.0, 2.0]}}]}


def test_compare_rule_on_hand_made_records():
    """Tolerance 3 SE = 3 * sd / sqrt(4) = 1.5 * sd, plus 1e-9 * (1 + |mean|)."""
    ref = _record(-100.0, 2.0, [0.0, -50.0])
    assert regression.compare(ref, _record(-102.9, 9.0, [0.0, -52.9])) == []   # 2.9 < 3
    out = regression.compare(ref, _record(-103.1, 2.0, [0.0, -50.0]))          # 3.1 > 3
    assert len(out) == 1 and "figX q_learning prediction novel: cost_of_learning" in out[0]
    out = regression.compare(ref, _record(-100.0, 2.0, [1e-6, -50.0]))         # sd 0: floor
    assert len(out) == 1 and "curve off at 1 of 2 points, first at step 0" in out[0]
    assert regression.compare(ref, _record(-100.0, 2.0, [1e-10, -50.0])) == []
    other = _record(-100.0, 2.0, [0.0, -50.0])
    other["conditions"][0].update(method="no_transfer", variant="")
    out = regression.compare(ref, other)
    assert sorted(out) == ["figX q_learning no_transfer: condition not in the reference",
                           "figX q_learning prediction novel: condition missing"]


def test_the_check_flags_a_perturbed_learner(tmp_path):
    """Q-learning's alpha 0.2 -> 0.25 in Fig. 3: flagged, and only for Q-learning (the
    model-based learner does not use alpha), naming figure, method and metric."""
    failures = regression.compare(_reference("fig3"),
                                  regression.run("fig3", tmp_path, ["learner.alpha=0.25"]))
    assert failures
    assert all(f.startswith("fig3 q_learning") for f in failures), failures
    assert any("fig3 q_learning prediction novel: cost_of_learning" in f for f in failures)
    assert any("fig3 q_learning no_transfer: cumulative reward curve off" in f
               for f in failures)
