"""core/optimality.py against oracles that share none of its code: every deterministic policy
enumerated and valued by a linear solve, Monte Carlo rollouts, and a corridor by hand; for
stochastic tasks, a gamble by hand, linear solves over the outcomes and walks drawing them."""
import itertools
import random

import numpy as np
import pytest

from predtransfer.core import optimality as opt
from predtransfer.core.algorithm import EVENT_GOAL
from predtransfer.envs.tabular import NO_FEATURES, TabularEnv, pairs_of, stochastic_tables


def _env(next_state, reward, terminal, start=0):
    next_state = np.asarray(next_state, np.int64)
    n_states, n_actions = next_state.shape
    flags = np.zeros(n_states, bool)
    flags[terminal] = True
    return TabularEnv(next_state=next_state, reward=np.asarray(reward, float),
                      agent_state=np.zeros(n_states, np.int64), terminal=flags,
                      start=np.int64(start), coords=np.zeros((n_states, 1), np.int64),
                      dims=np.array([n_states]), wrap=np.zeros(1, bool),
                      pair=pairs_of(1, n_actions), features=NO_FEATURES)


def _solve(env, policy, gamma):
    """V of a deterministic policy: (I - gamma P) V = r over the non-terminal states."""
    n = env.next_state.shape[0]
    P, r = np.zeros((n, n)), np.zeros(n)
    for s in range(n):
        if not env.terminal[s]:
            s2 = env.next_state[s, policy[s]]
            r[s] = env.reward[s, policy[s]]
            if not env.terminal[s2]:
                P[s, s2] = gamma
    return np.linalg.solve(np.eye(n) - P, r)


@pytest.mark.parametrize("seed", range(12))
def test_value_iteration_is_the_best_of_every_deterministic_policy(seed):
    rng = np.random.default_rng(seed)
    n_states, n_actions, gamma = 5, 3, 0.9
    env = _env(rng.integers(0, n_states, (n_states, n_actions)),
               rng.normal(0.0, 1.0, (n_states, n_actions)), [n_states - 1])
    values = []
    for policy in itertools.product(range(n_actions), repeat=n_states):
        V = _solve(env, policy, gamma)
        values.append(V)
        pi = np.zeros((n_states, n_actions))
        pi[np.arange(n_states), policy] = 1.0
        V_eval = opt.policy_evaluation(env.next_state, env.reward, env.terminal, pi, gamma,
                                       opt.TOL)
        assert np.allclose(V_eval, V, atol=1e-8)
    assert np.allclose(opt.optimal_values(env, gamma), np.max(values, axis=0), atol=1e-8)


def _corridor():
    """States 0 -> 1 -> 2 -> 3 (terminal). Action 0 steps forward: -1, or +10 into the goal;
    action 1 stays put: -1."""
    return _env([[1, 0], [2, 1], [3, 2], [3, 3]],
                [[-1.0, -1.0], [-1.0, -1.0], [10.0, -1.0], [0.0, 0.0]], [3])


def test_the_corridor_by_hand():
    env, gamma = _corridor(), 0.9
    # V*(0) = -1 + 0.9 (-1 + 0.9 x 10) = 6.2
    assert opt.optimal_values(env, gamma)[0] == pytest.approx(6.2, abs=1e-9)
    Q = np.zeros((4, 2))  # every action tied
    # the first of the ties is forward: optimal
    assert opt.policy_gap(env, Q, gamma, random_ties=False) == pytest.approx(0.0, abs=1e-9)
    # ties at random: V2 = (10 + (-1 + 0.9 V2)) / 2, so V2 = 4.5 / 0.55; then
    # V1 = (-1 + 0.45 V2) / 0.55 and V0 = (-1 + 0.45 V1) / 0.55
    v2 = 4.5 / 0.55
    v1 = (-1 + 0.45 * v2) / 0.55
    v0 = (-1 + 0.45 * v1) / 0.55
    assert opt.greedy_value(env, Q, gamma) == pytest.approx(v0, abs=1e-9)
    assert opt.policy_gap(env, Q, gamma) == pytest.approx(6.2 - v0, abs=1e-9)
    Q[2] = [0.0, 1.0]  # staying is greedy in state 2: the goal is never reached
    v2 = -1 / (1 - gamma)  # -1 a step for ever
    v1 = (-1 + 0.45 * v2) / 0.55
    v0 = (-1 + 0.45 * v1) / 0.55
    assert opt.greedy_value(env, Q, gamma) == pytest.approx(v0, abs=1e-8)


def test_the_greedy_value_with_ties_is_the_mean_of_rollouts_breaking_them_at_random():
    """Integer Q values make ties common; rollouts draw among the tied actions uniformly."""
    rng = np.random.default_rng(3)
    n_states, n_actions, gamma = 8, 4, 0.8
    env = _env(rng.integers(0, n_states, (n_states, n_actions)),
               rng.normal(0.0, 1.0, (n_states, n_actions)), [n_states - 1])
    Q = rng.integers(0, 2, (n_states, n_actions)).astype(float)
    exact = opt.greedy_value(env, Q, gamma)
    draw = random.Random(5)
    tied = [[a for a in range(n_actions) if Q[s, a] == Q[s].max()] for s in range(n_states)]
    next_state, reward = env.next_state.tolist(), env.reward.tolist()
    terminal = env.terminal.tolist()
    returns = []
    for _ in range(20000):
        s, g, discount = int(env.start), 0.0, 1.0
        while not terminal[s] and discount > 1e-9:  # what is cut is below 1e-8
            a = draw.choice(tied[s])
            g += discount * reward[s][a]
            discount *= gamma
            s = next_state[s][a]
        returns.append(g)
    se = np.std(returns) / np.sqrt(len(returns))
    assert se > 0  # the ties made the return random
    assert abs(np.mean(returns) - exact) < 4 * se


def test_an_undiscounted_or_terminal_start_is_refused():
    env = _corridor()
    with pytest.raises(ValueError, match="gamma"):
        opt.optimal_values(env, 1.0)
    with pytest.raises(ValueError, match="terminal"):
        opt.optimal_values(_env(env.next_state, env.reward, [3], start=3), 0.9)


def test_the_optimal_episode_walks_the_corridor():
    states, actions = opt.optimal_episode(_corridor(), 0.9, 100)
    assert list(states) == [0, 1, 2] and list(actions) == [0, 0, 0]
    states, _ = opt.optimal_episode(_env([[1, 0], [0, 1], [2, 2]], np.zeros((3, 2)), [2]),
                                    0.9, 5)
    assert len(states) == 5  # no terminal reachable: cut at max_steps



def _ring():
    """A continuing task: 0 -> 1 -> 2 -> goal (3, terminal: the agent restarts at 0).
    Action 0 steps forward (-1 a step, +10 into the goal), action 1 stays (-2)."""
    return _env([[1, 0], [2, 1], [3, 2], [3, 3]],
                [[-1.0, -2.0], [-1.0, -2.0], [10.0, -2.0], [0.0, 0.0]], [3])


def _walk(env, policy, steps, draw=None):
    """Mean reward per step of ``policy`` (a state's action list: one, or several drawn
    uniformly) over ``steps`` plain-Python steps from the start, restarting after terminal."""
    s, total = int(env.start), 0.0
    for _ in range(steps):
        acts = policy[s]
        a = acts[0] if draw is None else draw.choice(acts)
        total += float(env.reward[s, a])
        s2 = int(env.next_state[s, a])
        s = int(env.start) if env.terminal[s2] else s2
    return total / steps


def test_the_gain_of_the_ring_by_hand():
    env = _ring()
    forward = np.array([[1.0, 0.0]] * 4)
    assert opt.gain(env, forward) == pytest.approx((-1 - 1 + 10) / 3)
    stay_in_1 = forward.copy()
    stay_in_1[1] = [0.0, 1.0]  # walks to 1 and stays: -2 a step for ever
    assert opt.gain(env, stay_in_1) == pytest.approx(-2.0)
    assert opt.gain(env, np.zeros((4, 2))) == pytest.approx(8 / 3)  # ties: the first, forward
    policies = np.array([[0, 0, 0, 0], [0, 1, 0, 0]])  # forward; stay_in_1, by hand
    assert list(opt.gains(env, policies)) == pytest.approx([8 / 3, -2])


@pytest.mark.parametrize("seed", range(6))
def test_the_gain_of_a_greedy_policy_is_its_long_run_mean_reward(seed):
    """The cycle's mean against a long plain-Python walk of the same deterministic policy."""
    rng = np.random.default_rng(seed)
    n_states, n_actions = 30, 4
    env = _env(rng.integers(0, n_states, (n_states, n_actions)),
               rng.normal(0.0, 1.0, (n_states, n_actions)), [n_states - 1])
    Q = rng.normal(0.0, 1.0, (n_states, n_actions))
    policy = [[int(np.argmax(Q[s]))] for s in range(n_states)]
    steps = 200_000  # the walk's mean is within (cycle's transient) / steps of the gain
    assert opt.gain(env, Q) == pytest.approx(_walk(env, policy, steps), abs=n_states * 10 / steps)


def test_the_random_policys_gain_is_a_long_random_walks_mean_reward():
    rng = np.random.default_rng(4)
    n_states, n_actions = 12, 3
    next_state = rng.integers(0, n_states, (n_states, n_actions))
    next_state[:, 0] = (np.arange(n_states) + 1) % n_states  # one class: a walk's mean is the gain
    env = _env(next_state, rng.normal(0.0, 1.0, (n_states, n_actions)), [n_states - 1])
    walk = _walk(env, [list(range(n_actions))] * n_states, 400_000, random.Random(2))
    assert opt.random_policy_gain(env) == pytest.approx(walk, abs=0.01)
    # and the ring's by hand: each action half the time; the chain over 0, 1, 2 (3 restarts
    # at 0) has the stationary distribution of (0 -> 1 -> 2 -> 0 w.p. 1/2, else stay),
    # uniform over the three: mean reward (-1.5 -1.5 + 4) / 3
    assert opt.random_policy_gain(_ring()) == pytest.approx(1 / 3, abs=1e-3)


def _episodic(env, time_limit, goal_events, success_decay=0.0):
    """``env`` with a time limit and EVENT_GOAL on the (state, action) pairs ``goal_events``."""
    events = np.zeros(env.next_state.shape, np.int8)
    for s, a in goal_events:
        events[s, a] = EVENT_GOAL
    fields = {f: getattr(env, f) for f in TabularEnv.FIELDS
              if f not in ("time_limit", "events", "success_decay")}
    return TabularEnv(**fields, time_limit=np.int64(time_limit), events=events,
                      success_decay=float(success_decay))


def test_the_episodic_gain_of_the_corridor_by_hand():
    """Forward reaches the goal in 3 steps (-1, -1, +10); a time limit of 2 cuts every
    episode before it; a decaying success pays 10 - decay x 3 / time_limit."""
    forward = np.array([[1.0, 0.0]] * 4)
    corridor = _corridor()
    assert opt.gain(_episodic(corridor, 5, [(2, 0)]), forward) == pytest.approx(8 / 3)
    assert opt.gain(_episodic(corridor, 2, [(2, 0)]), forward) == pytest.approx(-1.0)
    assert opt.gain(_episodic(corridor, 5, [(2, 0)], 0.9), forward) == \
        pytest.approx((-2 + 10 - 0.9 * 3 / 5) / 3)
    stay = forward.copy()
    stay[1] = [0.0, 1.0]  # stays in 1 until the time limit: -1 a step
    assert opt.gain(_episodic(corridor, 5, [(2, 0)]), stay) == pytest.approx(-1.0)


def _episodic_walk(env, steps, draw):
    """Mean reward per step of the uniform random policy over ``steps`` plain-Python steps,
    episodes ending at a terminal state or the time limit, a success's reward decaying."""
    s, k, total = int(env.start), 0, 0.0
    n_actions = env.next_state.shape[1]
    for _ in range(steps):
        a = draw.randrange(n_actions)
        k += 1
        r = float(env.reward[s, a])
        if env.events[s, a] & EVENT_GOAL:
            r -= env.success_decay * k / env.time_limit
        total += r
        s2 = int(env.next_state[s, a])
        if env.terminal[s2] or k == env.time_limit:
            s, k = int(env.start), 0
        else:
            s = s2
    return total / steps


def test_the_random_policys_episodic_gain_is_a_long_random_walks_mean_reward():
    env = _episodic(_corridor(), 4, [(2, 0)], 0.9)
    walk = _episodic_walk(env, 400_000, random.Random(8))
    assert opt.random_policy_gain(env) == pytest.approx(walk, abs=0.01)
    # by hand, a time limit of 1: one step an episode, -1 whatever the action
    assert opt.random_policy_gain(_episodic(_corridor(), 1, [(2, 0)])) == pytest.approx(-1.0)


def test_greedy_actions_are_the_first_of_tied_maxima():
    """The policy a checkpoint stores: numpy's argmax (its first maximum), ties included."""
    from predtransfer.core.algorithm import greedy_actions
    Q = np.random.default_rng(3).integers(0, 3, size=(200, 5)).astype(float)  # many ties
    assert np.array_equal(greedy_actions(Q), np.argmax(Q, axis=1))


# --------------------------------------------------------------------------- stochastic tasks
def _stochastic_env(outcomes, n_actions, terminal, start=0, starts=None, **extra):
    """A TabularEnv from outcomes[s * n_actions + a] = [(p, s', r, events)] (stochastic_tables)."""
    fields = stochastic_tables(outcomes, n_actions, starts)
    n_states = fields["next_state"].shape[0]
    flags = np.zeros(n_states, bool)
    flags[terminal] = True
    return TabularEnv(**fields, agent_state=np.zeros(n_states, np.int64), terminal=flags,
                      start=np.int64(start), coords=np.zeros((n_states, 1), np.int64),
                      dims=np.array([n_states]), wrap=np.zeros(1, bool),
                      pair=pairs_of(1, n_actions), features=NO_FEATURES, **extra)


def _gamble():
    """State 0 and a terminal 1. Action 0 gambles: +1 and the end half the time, else 0 and
    stay; action 1 stays for 0.1. Under gamma 0.9, by hand: staying is worth 0.1 / (1 - 0.9)
    = 1; gambling once, then staying, 0.5 x 1 + 0.5 x 0.9 x 1 = 0.95; gambling for ever
    0.5 / (1 - 0.45) = 10/11: Q* = (0.95, 1). Gains (a restart after the end): gambling 0.5
    a step, staying 0.1, the uniform policy 0.3."""
    return _stochastic_env([[(0.5, 1, 1.0, 0), (0.5, 0, 0.0, 0)], [(1.0, 0, 0.1, 0)],
                            [(1.0, 1, 0.0, 0)], [(1.0, 1, 0.0, 0)]], 2, [1])


def test_the_gamble_by_hand():
    env = _gamble()
    assert opt.optimal_q(env, 0.9)[0] == pytest.approx([0.95, 1.0], abs=1e-8)
    assert list(opt.gains(env, np.array([[0, 0], [1, 0]]))) == pytest.approx([0.5, 0.1])
    assert opt.random_policy_gain(env) == pytest.approx(0.3)
    # the point tables: the likeliest outcome (the first of ties) and the expected reward
    assert env.next_state[0].tolist() == [1, 0] and env.reward[0] == pytest.approx([0.5, 0.1])


def _random_stochastic(rng, n_states, n_actions, width, terminal):
    """Each (s, a) with ``width`` outcomes of random probabilities, states and rewards."""
    outcomes = []
    for _ in range(n_states * n_actions):
        q = rng.dirichlet(np.ones(width))
        outcomes.append([(q[k], int(rng.integers(0, n_states)), float(rng.normal()), 0)
                         for k in range(width)])
    return _stochastic_env(outcomes, n_actions, terminal)


def _transition_matrix(env, policy):
    """P[s, s'] and r[s] of a deterministic policy, from the outcome arrays by plain loops."""
    n, n_actions = env.next_state.shape
    P, r = np.zeros((n, n)), np.zeros(n)
    for s in range(n):
        i = s * n_actions + policy[s]
        for j in range(env.succ_ptr[i], env.succ_ptr[i + 1]):
            r[s] += env.succ_prob[j] * env.succ_reward[j]
            P[s, env.succ_state[j]] += env.succ_prob[j]
    return P, r


@pytest.mark.parametrize("seed", range(8))
def test_expected_value_iteration_is_the_best_of_every_deterministic_policy(seed):
    """Each policy valued by (I - gamma P) V = r, terminal states worth 0."""
    rng = np.random.default_rng(seed)
    n_states, n_actions, gamma = 5, 3, 0.9
    env = _random_stochastic(rng, n_states, n_actions, 3, [n_states - 1])
    live = ~env.terminal
    values = []
    for policy in itertools.product(range(n_actions), repeat=n_states):
        P, r = _transition_matrix(env, policy)
        P[:, ~live] = 0.0
        P[~live], r[~live] = 0.0, 0.0
        values.append(np.linalg.solve(np.eye(n_states) - gamma * P, r))
    assert np.allclose(opt.optimal_values(env, gamma), np.max(values, axis=0), atol=1e-8)


def _stochastic_walk(env, policy, steps, rng):
    """The mean reward of a plain-Python walk drawing each outcome, restarting after a
    terminal state (policy[s]: the actions drawn from uniformly)."""
    n_actions = env.next_state.shape[1]
    s, total = int(env.start), 0.0
    for _ in range(steps):
        i = s * n_actions + rng.choice(policy[s])
        lo, hi = env.succ_ptr[i], env.succ_ptr[i + 1]
        j = rng.choices(range(lo, hi), weights=env.succ_prob[lo:hi])[0]
        total += env.succ_reward[j]
        s2 = int(env.succ_state[j])
        s = int(env.start) if env.terminal[s2] else s2
    return total / steps


@pytest.mark.parametrize("seed", range(3))
def test_a_stochastic_gain_is_a_long_walks_mean_reward(seed):
    """chain_gain (a greedy policy's, the uniform policy's) against walks of 200,000 steps:
    the walks' standard error is about 0.005 here (these seeds' chains have one closed class
    each, so one walk's mean is the gain)."""
    rng = np.random.default_rng(seed)
    n_states, n_actions = 10, 3
    env = _random_stochastic(rng, n_states, n_actions, 2, [n_states - 1])
    Q = rng.normal(0.0, 1.0, (n_states, n_actions))
    greedy = [[int(np.argmax(Q[s]))] for s in range(n_states)]
    walker = random.Random(seed)
    assert opt.gain(env, Q) == pytest.approx(_stochastic_walk(env, greedy, 200_000, walker),
                                             abs=0.03)
    uniform = [list(range(n_actions))] * n_states
    assert opt.random_policy_gain(env) == pytest.approx(
        _stochastic_walk(env, uniform, 200_000, walker), abs=0.03)


def test_a_chain_that_ends_in_one_of_two_loops_earns_their_mix():
    """From 0 the single action goes to 1 or 2 (0.3, 0.7), each a loop of its own paying 1
    and 5: the walk ends in one for good, so the gain from the start is 0.3 x 1 + 0.7 x 5."""
    env = _stochastic_env([[(0.3, 1, 0.0, 0), (0.7, 2, 0.0, 0)], [(1.0, 1, 1.0, 0)],
                           [(1.0, 2, 5.0, 0)], [(1.0, 3, 0.0, 0)]], 1, [3])
    assert opt.gains(env, np.zeros((1, 4), np.int32))[0] == pytest.approx(3.8)


def test_a_start_distribution_weighs_the_gain():
    """Two absorbing loops (1 a step, 5 a step) and no way between them: starting in each
    half the time, the long-run mean reward is 3."""
    env = _stochastic_env([[(1.0, 0, 1.0, 0)], [(1.0, 1, 5.0, 0)], [(1.0, 2, 0.0, 0)]], 1,
                          [2], starts=[(0.5, 0), (0.5, 1)])
    assert opt.gains(env, np.zeros((1, 3), np.int32))[0] == pytest.approx(3.0)


def test_the_episodic_gamble_by_hand():
    """The gamble with a time limit of 2 and its win a success: gambling, an episode is one
    step (+1, ended) half the time, else two (0, then +1 or 0): E[reward] = 0.5 + 0.25 = 0.75
    over E[length] = 1.5; staying, 0.1 a step."""
    outcomes = [[(0.5, 1, 1.0, EVENT_GOAL), (0.5, 0, 0.0, 0)], [(1.0, 0, 0.1, 0)],
                [(1.0, 1, 0.0, 0)], [(1.0, 1, 0.0, 0)]]
    env = _stochastic_env(outcomes, 2, [1], time_limit=np.int64(2))
    assert list(opt.gains(env, np.array([[0, 0], [1, 0]]))) == pytest.approx([0.5, 0.1])
    # (0.75 / 1.5 = 0.5: the limit does not change the gamble's rate, by hand as by the renewal)
    decayed = _stochastic_env(outcomes, 2, [1], time_limit=np.int64(2), success_decay=0.5)
    # a success at step k pays 1 - 0.5 k / 2: step 1 w.p. 0.5 (0.75), step 2 w.p. 0.25 (0.5)
    assert opt.gains(decayed, np.array([[0, 0]]))[0] == pytest.approx((0.375 + 0.125) / 1.5)


def test_outcomes_that_do_not_sum_to_one_are_refused():
    with pytest.raises(ValueError, match="state 0, action 1 .* summing to 0.9"):
        stochastic_tables([[(1.0, 0, 0.0, 0)], [(0.5, 0, 0.0, 0), (0.4, 0, 0.0, 0)]], 2)


def test_what_reads_one_episode_refuses_a_stochastic_task():
    with pytest.raises(ValueError, match="stochastic"):
        opt.greedy_episode(_gamble(), np.zeros(2, np.int32), 10)
