"""Network routing runs: Q-learning against value iteration, the predicate's warm-up."""
import numpy as np
import pytest

from predtransfer.core import algorithm as alg
from predtransfer.envs.network import domain
from predtransfer.run import runner
from predtransfer.run.conditions import conditions
from predtransfer.run.config import validate
from tests.helpers import make_cfg


def _cond(method="no_transfer", *overrides):
    cfg = make_cfg(["figure=fig9", f"figure.methods=[{method}]", *overrides])
    validate(cfg)
    return conditions(cfg)[0]


def _tiny(method="no_transfer", steps=300_000):
    cond = _cond(method, "env.network.nodes=10", "env.network.degree=3",
                 f"run.steps={steps}")
    p = alg.Params(**cond["params"])
    ak, _ = domain.train(cond, p, 0)
    return cond, p, ak


def test_q_learning_converges_to_the_value_iteration_policy_on_a_tiny_network():
    cond, p, ak = _tiny()
    net, env = domain.task_of(cond)
    n_states, n_actions = env.next_state.shape
    ek = domain.new_env_knowledge(cond, n_states, n_actions, p.learner)
    run = domain.network_kernel(int(p.learner), int(p.method), alg.kernel_predictor(p))
    nc = cond["env"]["network"]
    run(env, net.beta, 10.0, ek, ak, p, np.int64(cond["steps"]), np.int64(5), np.int64(100),
        np.int64(1000), np.array([0], np.int64), np.zeros(1), np.zeros(cond["steps"]),
        np.zeros(alg.N_COUNTERS, np.int64))
    q_star = domain.value_iteration(env, p.gamma, 1e-12)
    best = domain.greedy_actions(q_star)
    learned = domain.greedy_actions(ek.Q)
    # States whose best action beats the others by more than 3 sd of Q-learning's noise
    # (alpha 0.2 over hop costs of sd <= 0.29: sd ~0.1) must have found it.
    ordered = np.sort(q_star, axis=1)
    clear = (~env.terminal) & (ordered[:, -1] - ordered[:, -2] > 0.3)
    assert clear.sum() >= 10
    assert (learned[clear] == best[clear]).all()
    optimum = domain.reward_per_step(env, best, nc["max_hops"])
    assert domain.reward_per_step(env, learned, nc["max_hops"]) == pytest.approx(optimum, rel=0.02)


def test_predictions_start_after_1000_transmissions():
    cond = _cond("prediction", "run.steps=999")
    _, summary = runner.run_one(cond, 0)
    assert summary["predictions_per_step"] == 0
    _, summary = runner.run_one({**cond, "steps": 3000}, 0)
    # from step 1000 on, every action of every state is predicted (t_e = 1000 for Q-learning)
    assert summary["predictions_per_step"] == pytest.approx(5 * 2000 / 3000, rel=0.01)
