"""A figure's conditions and run ids: an id changes exactly when something its run reads
changes, and every learner declares the face the package reads (learners/__init__.py)."""
import numpy as np
import pytest

from predtransfer import learners
from predtransfer.core import algorithm as alg
from predtransfer.core.methods import METHODS
from predtransfer.run.conditions import (PILOT_ROOT, PREDICTION_METHODS, conditions, hashed_params,
                                         run_id)
from tests.helpers import make_cfg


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


# The runs a prediction value moves: prediction's, and the model-based compute-matched
# control's, whose budget its pilot (transfer by prediction) measures
PILOTED = ("model_based", "compute_matched", "")


def test_a_shared_value_changes_every_run_and_a_methods_only_its_own():
    assert changed(["learner.gamma=0.8"]) == set(ids())
    moved = changed(["method.prediction.t_a=7"])
    assert PILOTED in moved
    assert all(method in PREDICTION_METHODS for _, method, _ in moved - {PILOTED})


def test_the_authors_counts_move_only_the_runs_of_their_predicate():
    """How the authors_code predicate counts reruns its prediction runs and nothing else; under
    the novel predicate, which counts neither, no id moves. The rounding is every learned
    prediction's."""
    counts = ["method.prediction.steps_counted=agent", "method.prediction.visits_counted=arrivals"]
    assert changed(counts) == set()
    predicate = ["method.prediction.predicate=authors_code"]
    before = ids(*predicate)
    after = ids(*predicate, *counts)
    assert {k for k in before if before[k] != after[k]} == {k for k in before
                                                          if k[1] in PREDICTION_METHODS
                                                          or k == PILOTED}
    assert changed(["method.prediction.rounding=position"]) == {k for k in ids()
                                                                if k[1] in PREDICTION_METHODS
                                                                or k == PILOTED}


def test_every_learner_declares_its_face():
    assert len({m.ID for m in learners.LEARNERS.values()}) == len(learners.LEARNERS)
    for name, m in learners.LEARNERS.items():
        assert all(hasattr(m, attr) for attr in learners.FACE), name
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


def _of(cfg_overrides, method, learner):
    return next(c for c in conditions(make_cfg(["figure=fig3", *cfg_overrides]))
                if c["method"] == method and c["learner"] == learner)


def test_the_compute_matched_control_is_no_transfer_on_prediction_s_budget():
    """Beside Q-learning it is Dyna-Q without transfer, |A| planning updates a step; beside the
    model-based learner, that learner without transfer whose budget is measured on a pilot:
    transfer by prediction on seeds of their own (learner.model_based.matched_pilot_seeds,
    spawned from root_seed + PILOT_ROOT), so its run id follows the pilot's condition and
    seeds. Each is no transfer otherwise: the same exploration and rates, and a run id of its
    own, while no transfer's ids stay what they were before the control existed (the matched
    budget is left out of a hash while off)."""
    dyna = _of([], "compute_matched", "q_learning")
    q = _of([], "no_transfer", "q_learning")["params"]
    assert "pilot" not in dyna
    dyna = dyna["params"]
    assert dyna["learner"] == learners.LEARNERS["dyna_q"].ID and dyna["method"] == METHODS["no_transfer"]
    assert dyna["planning_steps"] == 0  # 0: |A|
    assert {k: v for k, v in dyna.items() if k not in ("learner", "planning_steps")} == \
        {k: v for k, v in q.items() if k not in ("learner", "planning_steps")}
    matched = _of([], "compute_matched", "model_based")
    plain = _of([], "no_transfer", "model_based")
    assert matched["params"] == plain["params"]  # the budget is set at run time
    assert matched["config_hash"] != plain["config_hash"]
    assert "matched_backups" not in hashed_params(plain["params"])
    pilot, scored = matched["pilot"], _of([], "prediction", "model_based")
    assert pilot["method"] == "prediction" and pilot["n_seeds"] == 5
    assert pilot["root_seed"] == scored["root_seed"] + PILOT_ROOT
    assert pilot["params"] == scored["params"] and pilot["train_steps"] == scored["train_steps"]
    fewer = _of(["learner.model_based.matched_pilot_seeds=3"], "compute_matched", "model_based")
    assert fewer["config_hash"] != matched["config_hash"]
    assert fewer["params"] == matched["params"]
    # Dyna-Q, a control itself, has none: its figure runs the rest
    beside = conditions(make_cfg(["figure=fig3", "figure.learners=[q_learning,dyna_q]"]))
    assert {c["method"] for c in beside if c["learner"] == "dyna_q"} == {
        "no_transfer", "shared_features", "abstract_policy", "prediction", "prediction_scratch"}
    before = ids("figure.methods=[no_transfer,prediction]")
    assert {k: v for k, v in ids().items() if k in before} == before


def test_each_tau_runs_again_on_tuning_seeds_of_its_own():
    """Each tau gets a tuning condition: method.abstract_policy.tuning_share of run.seeds,
    rounded up (0.1 of 20: 2; 0.12 of 20: 3), spawned from another root (streams no scored seed
    has); the scored conditions keep their ids and seeds."""
    assert len([c for c in conditions(make_cfg(["method.abstract_policy.tuning_share=0.1"]))
                if c["variant"].startswith("tuning ") and c["n_seeds"] == 2]) == 2 * 4
    conds = conditions(make_cfg(["figure=fig3", "method.abstract_policy.tuning_share=0.12"]))
    ap = [c for c in conds if c["method"] == "abstract_policy" and c["learner"] == "q_learning"]
    scored = {c["variant"]: c for c in ap if not c["variant"].startswith("tuning ")}
    tuning = {c["variant"][len("tuning "):]: c for c in ap if c["variant"].startswith("tuning ")}
    assert set(scored) == set(tuning) == {"tau=100", "tau=1000", "tau=10000", "tau=100000"}
    for tau, c in tuning.items():
        assert c["params"] == scored[tau]["params"] and c["n_seeds"] == 3
        assert c["root_seed"] == scored[tau]["root_seed"] + 1 and scored[tau]["n_seeds"] == 20
    none = ids("method.abstract_policy.tuning_share=0")
    assert {k: v for k, v in ids().items() if k in none} == none
    assert len(ids()) == len(none) + 2 * 4


def _per_method(cfg, values):
    cfg.per_method = values
    return cfg


def test_a_methods_own_values_move_its_runs_alone():
    """per_method: a (learner, method)'s own values change that condition's runs alone (and
    the model-based compute-matched control's when they are prediction's: its pilot measures
    prediction as it is scored), and reach the Params it runs with; the control's own values
    leave its pilot alone."""
    base = {(c["learner"], c["method"], c["variant"]): c
            for c in conditions(make_cfg(["figure=fig3"]))}

    def moved(values):
        after = {(c["learner"], c["method"], c["variant"]): c
                 for c in conditions(_per_method(make_cfg(["figure=fig3"]), values))}
        assert after.keys() == base.keys()
        return {k for k in base if run_id(base[k], 0) != run_id(after[k], 0)}, after

    got, after = moved({"q_learning": {"no_transfer": ["learner.alpha=0.5",
                                                       "learner.q_init=0.0"]}})
    assert got == {("q_learning", "no_transfer", "")}
    cond = after["q_learning", "no_transfer", ""]
    assert cond["params"]["alpha"] == 0.5 and cond["q_init"] == 0.0
    got, after = moved({"model_based": {"prediction": ["learner.model_based.epsilon=0.1"]}})
    assert got == {("model_based", "prediction", "novel"), ("model_based", "compute_matched", "")}
    assert after["model_based", "compute_matched", ""]["pilot"]["params"]["epsilon"] == 0.1
    assert after["model_based", "compute_matched", ""]["params"]["epsilon"] == 0.0
    got, after = moved({"model_based": {"compute_matched": ["learner.q_init=0.0"]}})
    assert got == {("model_based", "compute_matched", "")}
    assert after["model_based", "compute_matched", ""]["pilot"]["q_init"] == 10.0
    # abstract policy's tau as one of its values: one tau, no tuning seeds
    one_tau = conditions(_per_method(make_cfg(["figure=fig3"]), {"q_learning": {
        "abstract_policy": ["method.abstract_policy.taus=[1000]",
                            "method.abstract_policy.tuning_share=0"]}}))
    assert [(c["learner"], c["variant"]) for c in one_tau if c["method"] == "abstract_policy"] \
        == [("q_learning", "tau=1000"), *((("model_based", v) for v in
                                          [k[2] for k in base if k[:2] == ("model_based",
                                                                           "abstract_policy")]))]


def test_the_env_block_reaches_the_domain_whole_and_ids_hash_each_task_name_once():
    """Every env key but the family and its module is in the condition (a domain may read
    env.train_map, say); run ids hash train_map and test_map as the task names the condition
    carries, and a trained agent's name the training task's alone: a changed test map
    changes the run ids and not the trained agent's name, a changed training map both."""
    from predtransfer.run import runner
    cfg = make_cfg(["figure=fig3", "figure.methods=[prediction]", "figure.learners=[q_learning]"])
    cond = conditions(cfg)[0]
    assert cond["env"]["train_map"] == "train" and cond["env"]["test_map"] == "test1"
    assert "family" not in cond["env"] and "domain" not in cond["env"]

    def keys(*overrides):
        c = conditions(make_cfg(["figure=fig3", "figure.methods=[prediction]",
                                 "figure.learners=[q_learning]", *overrides]))[0]
        _, p_train, seed, _ = runner.run_params(c, 0)
        return c["config_hash"], runner.training_key(c, p_train, seed)

    base = keys()
    test2, train2 = keys("env.test_map=test2"), keys("env.train_map=test3")
    assert test2[0] != base[0] and test2[1] == base[1]
    assert train2[0] != base[0] and train2[1] != base[1]
