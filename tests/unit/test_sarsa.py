"""SARSA and Expected SARSA (learners/sarsa.py, learners/expected_sarsa.py): their updates by
hand, and the textbook's cliff (Sutton & Barto 2018, Example 6.6), where acting
epsilon-greedily they learn the safe path and Q-learning the optimal one along the edge."""
import numpy as np
import pytest

from predtransfer.core import algorithm as alg
from predtransfer.envs.gym_tabular.env import compile_task
from predtransfer.learners import expected_sarsa, q_learning, sarsa
from tests.helpers import params
from tests.unit.test_sweeping import _bare_env

ALPHA, GAMMA, EPSILON = 0.5, 0.9, 0.1


def _knowledge(learner):
    """Three states, the last terminal; Q[1] = (2, 6, 0, 4): max 6, mean 3."""
    env = _bare_env(3, [2])
    ek = alg.new_env_knowledge(3, 4, 0.0, alg.LEARNERS[learner])
    ek.Q[1] = [2.0, 6.0, 0.0, 4.0]
    p = params(learner)._replace(alpha=ALPHA, gamma=GAMMA, epsilon=EPSILON)
    return env, ek, p


@pytest.mark.parametrize("a2, target", [
    (0, 1 + GAMMA * 2.0),                                      # Q[s', a'] of the action taken
    (1, 1 + GAMMA * 6.0),
    (-1, 1 + GAMMA * ((1 - EPSILON) * 6.0 + EPSILON * 3.0)),   # none: the expectation, 5.7
])
def test_sarsa_bootstraps_from_the_next_action(a2, target):
    env, ek, p = _knowledge("sarsa")
    assert sarsa.update(env, ek, p, 0, 0, 1, 1.0, True, a2) == 0
    assert ek.Q[0, 0] == pytest.approx(ALPHA * target)
    assert ek.Q[0, 1:].tolist() == [0.0] * 3 and ek.Q[1].tolist() == [2.0, 6.0, 0.0, 4.0]


@pytest.mark.parametrize("learner", ["sarsa", "expected_sarsa"])
def test_a_terminal_state_is_worth_nothing(learner):
    env, ek, p = _knowledge(learner)
    ek.Q[2] = 100.0  # never read
    {"sarsa": sarsa, "expected_sarsa": expected_sarsa}[learner].update(env, ek, p, 0, 0, 2,
                                                                       1.0, True, 1)
    assert ek.Q[0, 0] == pytest.approx(ALPHA * 1.0)


@pytest.mark.parametrize("a2", [-1, 0, 1])
def test_expected_sarsa_reads_no_next_action(a2):
    env, ek, p = _knowledge("expected_sarsa")
    expected_sarsa.update(env, ek, p, 0, 0, 1, 1.0, True, a2)
    assert ek.Q[0, 0] == pytest.approx(ALPHA * (1 + GAMMA * 5.7))


def test_expected_sarsa_without_exploration_is_q_learning():
    env, ek, p = _knowledge("expected_sarsa")
    expected_sarsa.update(env, ek, p._replace(epsilon=0.0), 0, 0, 1, 1.0, True, -1)
    env_q, ek_q, p_q = _knowledge("q_learning")
    q_learning.update(env_q, ek_q, p_q, 0, 0, 1, 1.0, True, -1)
    assert ek.Q[0, 0] == ek_q.Q[0, 0] == pytest.approx(ALPHA * (1 + GAMMA * 6.0))


# ------------------------------------------------------------------------------ the cliff
CLIFF_STEPS = 100_000  # some 2,000 episodes: the textbook shows 500


def _greedy_path(env, Q):
    """The states the greedy policy (first of ties) visits from the start to the goal, or None
    if it does not get there in 100 moves."""
    s, path = int(env.start), [int(env.start)]
    for _ in range(100):
        s = int(env.next_state[s, int(np.argmax(Q[s]))])
        path.append(s)
        if env.terminal[s]:
            return path
    return None


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_on_the_cliff_sarsa_keeps_off_the_edge_and_q_learning_walks_it(seed):
    """CliffWalking, 4 x 12: the shortest path (13 moves) runs along the cliff, where an
    exploring move falls (-100, back to the start). Acting epsilon-greedily (0.1, alpha 0.5,
    Q from 0, undiscounted, as the textbook), Q-learning learns that shortest path and keeps
    falling off it as it explores; SARSA and Expected SARSA learn the value of the policy they
    act by and keep off the edge: fewer falls, more reward a step while learning. Expected
    SARSA's greedy path is the longer, safer one; SARSA's greedy policy (of a Q that its
    sampled targets keep moving at alpha 0.5) is not checked: the textbook's claim is its
    online reward."""
    env = compile_task({"id": "CliffWalking-v1"}, "cliff_walking", 0, None, "cliff")
    n_states = env.next_state.shape[0]
    out = {}
    for learner in ("q_learning", "sarsa", "expected_sarsa"):
        p = params(learner)._replace(alpha=0.5, gamma=1.0, epsilon=0.1)
        ek = alg.new_env_knowledge(n_states, 4, 0.0, p.learner)
        ak = alg.new_agent_knowledge(env.pair.size, len(env.dims), 0.0)
        rewards, _ = alg.run_task(env, ek, ak, p, CLIFF_STEPS, seed)
        late = rewards[CLIFF_STEPS // 2:]
        out[learner] = (_greedy_path(env, ek.Q), late.mean(), np.sum(late == -100.0))
    edge = {int(s) for s in np.flatnonzero(env.coords[:, 0] == 2)}  # the row along the cliff
    q_path, q_reward, q_falls = out["q_learning"]
    assert q_path is not None and len(q_path) - 1 == 13 and edge <= set(q_path)
    for learner in ("sarsa", "expected_sarsa"):
        _, reward, falls = out[learner]
        assert reward > q_reward and falls < q_falls / 2, learner
    path = out["expected_sarsa"][0]
    assert path is not None and len(path) - 1 > 13 and len(edge & set(path)) < len(edge) / 2


def test_expected_sarsa_converges_to_the_value_of_the_best_exploring_policy():
    """In a deterministic task Expected SARSA's update draws nothing, so it converges, at any
    rate, to the fixed point of Q(s,a) = r + gamma E_pi[Q(s', A')] under its epsilon-greedy
    policy pi: value iteration of that equation (written here), not of eq. 2's max. Where
    exploring costs (a lava cell beside the short way), that fixed point is not Q*, which is why
    an on-policy learner's greedy policy can stay short of the optimum (the figures' policy
    gap). A small map, epsilon 0.5 and 2,000,000 steps, so every pair is tried thousands of
    times (the convergence is asymptotic: a pair tried a dozen times is still far from it)."""
    from predtransfer.envs.grid import env as grid
    from tests.helpers import REWARDS
    text = "#######\n#S..~.#\n#.#.#.#\n#..~.G#\n#######\n"
    env = grid.compile_grid(grid.parse_map(text, "small"), REWARDS, "restart")
    eps, gamma = 0.5, 0.9
    ns, R, T = env.next_state, env.reward, env.terminal
    Q = np.zeros(ns.shape)
    for _ in range(2000):
        V = np.where(T, 0.0, (1 - eps) * Q.max(axis=1) + eps * Q.mean(axis=1))
        Q = R + gamma * V[ns]
    Q_star = np.zeros(ns.shape)
    for _ in range(2000):
        Q_star = R + gamma * np.where(T, 0.0, Q_star.max(axis=1))[ns]
    p = params("expected_sarsa")._replace(alpha=0.5, gamma=gamma, epsilon=eps)
    ek = alg.new_env_knowledge(ns.shape[0], 4, 0.0, p.learner)
    ak = alg.new_agent_knowledge(env.pair.size, len(env.dims), 0.0)
    alg.run_task(env, ek, ak, p, 2_000_000, 3)
    tried = ek.T_e > 0
    assert tried[ek.visits > 0].all() and ek.T_e[tried].min() > 1000
    assert np.abs(ek.Q - Q)[tried].max() < 1e-9
    assert np.abs(Q - Q_star)[tried].max() > 0.1  # (not Q*: the test can tell them apart)
