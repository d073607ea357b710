"""CI regression: every curve figure rerun at a reduced size matches results/reference/ within
the tolerance of predtransfer/regression.py (TOLERANCE_SE standard errors of the reference's
seed-to-seed spread, plus a floor for values that do not vary), and the check can fail."""
import json
from pathlib import Path

import pytest

from predtransfer import regression

REFERENCE = Path(__file__).resolve().parent.parent / "results" / "reference"


def _reference(figure):
    return json.loads(regression.reference_path(REFERENCE, figure).read_text())


@pytest.fixture(scope="module")
def reruns(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("regression")
    return {f: regression.run(f, tmp) for f in regression.CURVE_FIGURES}


@pytest.mark.parametrize("figure", regression.CURVE_FIGURES)
def test_figure_matches_its_reference(reruns, figure):
    failures = regression.compare(_reference(figure), reruns[figure])
    assert not failures, "\n".join(failures)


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
