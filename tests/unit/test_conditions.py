"""A figure's conditions and run ids: an id changes exactly when something its run reads
changes, and every learner declares the face the package reads (learners/__init__.py)."""
import numpy as np
import pytest

from predtransfer import learners
from predtransfer.core import algorithm as alg
from predtransfer.run.conditions import conditions, run_id
from tests.helpers import make_cfg

FACE = ("NAME", "ID", "TITLE", "SHORT", "Config", "PARAMS", "params", "KNOWLEDGE", "knowledge",
        "update", "forget")


def ids(*overrides):
    """{(learner, method, variant): run id of seed 0} of Fig. 3 under the overrides."""
    return {(c["learner"], c["method"], c["variant"]): run_id(c, 0)
            for c in conditions(make_cfg(["figure=fig3", *overrides]))}


def changed(overrides):
    before, after = ids(), ids(*overrides)
    assert before.keys() == after.keys()
    return {k for k in before if before[k] != after[k]}


@pytest.mark.parametrize("override", ["learner.model_based.theta=2.0e-5",
                                      "learner.model_based.model=latest",
                                      "learner.model_based.max_backups=100"])
def test_a_learners_own_value_changes_only_its_runs(override):
    """A model-based value reruns the model-based runs and leaves Q-learning's ids alone (its
    runs hold the model-based Params neutral)."""
    moved = changed([override])
    assert moved == {k for k in ids() if k[0] == "model_based"}


def test_a_shared_value_changes_every_run_and_a_methods_only_its_own():
    assert changed(["learner.gamma=0.8"]) == set(ids())
    moved = changed(["method.prediction.t_a=7"])
    assert moved and all(method == "prediction" for _, method, _ in moved)


def test_the_authors_counts_move_only_the_runs_of_their_predicate():
    """How the authors_code predicate counts reruns its prediction runs and nothing else; under
    the prose predicate, which counts neither, no id moves. The rounding is every learned
    prediction's."""
    counts = ["method.prediction.steps_counted=agent", "method.prediction.visits_counted=arrivals"]
    assert changed(counts) == set()
    predicate = ["method.prediction.predicate=authors_code"]
    before = ids(*predicate)
    after = ids(*predicate, *counts)
    assert {k for k in before if before[k] != after[k]} == {k for k in before
                                                          if k[1] == "prediction"}
    assert changed(["method.prediction.rounding=position"]) == {k for k in ids()
                                                                if k[1] == "prediction"}


def test_every_learner_declares_its_face():
    assert len({m.ID for m in learners.LEARNERS.values()}) == len(learners.LEARNERS)
    for name, m in learners.LEARNERS.items():
        assert all(hasattr(m, attr) for attr in FACE), name
        assert m.NAME == name and alg.LEARNERS[name] == m.ID
        assert set(m.PARAMS) <= set(alg.Params._fields)
        assert set(m.KNOWLEDGE) <= set(alg.EnvKnowledge.FIELDS)
        capacities = {"max_successors": 3, "max_predecessors": 5}
        used = m.knowledge(7, 4, capacities, True)
        assert set(used) == set(m.KNOWLEDGE)
        # a run of another learner carries no room for this one's: nothing sized by the task
        small, large = (m.knowledge(n, 4, capacities, False) for n in (7, 70))
        assert {k: a.shape for k, a in small.items()} == {k: a.shape for k, a in large.items()}


def test_the_knowledge_of_a_run_is_sized_for_its_learner_alone():
    """Q-learning's knowledge carries no model; the model-based learner's has one of the
    capacities asked for (successors per pair, predecessors per state)."""
    q = alg.new_env_knowledge(6, 4, 10.0, alg.Q_LEARNING, 3, 5)
    mb = alg.new_env_knowledge(6, 4, 10.0, alg.MODEL_BASED, 3, 5)
    assert q.succ.size == 0 and q.heap.size == 0
    assert mb.succ.shape == (6, 4, 3) and mb.preds.shape == (6, 5)
    assert np.all(mb.pos == -1) and np.all(q.Q == 10.0)
