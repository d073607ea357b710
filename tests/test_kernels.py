"""Kernels against the plain-Python reference and against known values."""
import numpy as np
import pytest

from predtransfer import algorithm as alg
from predtransfer.envs import grid
from predtransfer.learners import model_based as mb
from predtransfer.reference import ReferenceQAgent

from conftest import REWARDS, params


def _kernel_run(env, p, steps, seed, q_init=10.0):
    ek = alg.new_env_knowledge(env.next_state.shape[0], 4, q_init, p.learner)
    ak = alg.new_agent_knowledge(grid.N_AGENT_STATES * 4, 2, q_init)
    rewards, counters = alg.run_task(env, ek, ak, p, steps, seed)
    return rewards, ek, ak


@pytest.mark.parametrize("method", ["no_transfer", "prediction"])
def test_q_learning_kernel_follows_the_reference_trajectory(test1, method):
    p = params("q_learning", method)
    rewards, ek, _ = _kernel_run(test1, p, 30000, seed=7)
    ref = ReferenceQAgent(test1, grid.N_AGENT_STATES, prediction=method == "prediction")
    ref_rewards = ref.run(30000, seed=7)
    assert np.array_equal(rewards, np.array(ref_rewards))
    assert np.array_equal(ek.Q, np.array(ref.Q))


def _value_iteration(env, gamma, sweeps=2000):
    n_states = env.next_state.shape[0]
    V = np.zeros(n_states)
    for _ in range(sweeps):
        Q = env.reward + gamma * np.where(env.terminal[env.next_state], 0.0, V[env.next_state])
        V = Q.max(axis=1)
    return Q


SMALL_MAP = """\
#######
#S..~.#
#.#.~.#
#...#G#
#.~...#
#######
"""


def test_model_based_learner_converges_to_value_iteration():
    env = grid.compile_grid(grid.parse_map(SMALL_MAP, "small"), REWARDS)
    # epsilon > 0 so every action of every reachable state is tried; then the model is the
    # true (deterministic) MDP and the sweeps must have solved eq. 4 for it
    p = params("model_based", "no_transfer", theta=1e-12, epsilon=0.3)
    _, ek, _ = _kernel_run(env, p, 20000, seed=3)
    Q_star = _value_iteration(env, p.gamma)
    reachable = (ek.visits > 0) & ~env.terminal
    assert reachable.sum() == (grid.parse_map(SMALL_MAP, "s").cells != grid.WALL).sum() - 1
    assert (ek.total[reachable] > 0).all()
    assert np.allclose(ek.Q[reachable], Q_star[reachable], atol=1e-8)


def test_priority_queue_pops_in_priority_order():
    rng = np.random.default_rng(0)
    n = 200
    ek = alg.new_env_knowledge(n, 4, 0.0, alg.MODEL_BASED)
    best = {}
    for _ in range(1000):
        s, pr = int(rng.integers(n)), float(rng.random())
        mb.queue_raise(ek, s, pr)
        best[s] = max(best.get(s, 0.0), pr)
    popped = [mb.queue_pop(ek) for _ in range(ek.size[0])]
    assert sorted(popped) == sorted(best)
    assert [best[s] for s in popped] == sorted(best.values(), reverse=True)
