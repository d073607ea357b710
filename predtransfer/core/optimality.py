"""The optimum as a yardstick: value iteration and exact policy evaluation on a tabular task's
true tables (TabularEnv: deterministic next states and rewards, absorbing terminal states
worth 0, as the learners value them).

- ``value_iteration`` -> Q*, under the run's gamma and rewards;
- ``greedy_policy(Q, random_ties)`` -> the policy a learner acts by at epsilon 0, as action
  probabilities: uniform over the actions tied at the maximum when it breaks ties at random
  (so its value is the mean over the tied actions, the expectation of what the learner does),
  else all on the first of them, as ``q_learning.greedy_action`` does;
- ``policy_evaluation`` -> V of a (stochastic) policy, by sweeps to a tolerance;
- ``greedy_gain`` / ``gains``: the reward per step of a greedy policy from the start, the
  slope of the cumulative-reward curve it would draw (exact: a deterministic policy's path
  ends in a cycle; in an episodic task, one with a time limit, every episode walks the same
  path, so the gain is one episode's reward over its length); ``random_policy_gain`` the
  uniform random policy's. A run's policy gap
  (envs/grid/domain.py) is read on this scale: under the paper's gamma 0.9 a goal 100 steps
  away is worth 0.9^100 x 10 ~ 3e-4 at the start, so the discounted value there hardly tells
  a policy that reaches the goal from one that never does;
- ``policy_gap(env, Q, gamma, random_ties)``: V*(start) - V^greedy(Q)(start), 0 for a learner
  whose greedy policy is optimal from the start state;
- ``greedy_episode(env, policy, max_steps)`` / ``optimal_episode(env, gamma, max_steps)``: a greedy
  policy's own episode from the start, and the optimal policy's (what it steps through:
  MiniGrid's lava).

Sweeps stop when no value moves by more than ``tol``; with gamma < 1 the error left is below
tol gamma / (1 - gamma).

A stochastic task (core/outcomes.py) is read through its outcomes, with expectations:
``expected_value_iteration`` for Q*, and a policy's gain from its Markov chain (the agent
restarting from the start distribution after a terminal state): ``chain_gain``, exact, from
the chain's closed classes (each one's stationary distribution, weighted by the probability
of ending in it), or in an episodic task ``episodic_chain_gain``, E[an episode's reward] /
E[its length] summed over the distribution of the states still in the episode. The random
policy's gain there is the same, for the uniform policy.
"""
import numpy as np
from scipy import sparse
from scipy.sparse import csgraph
from scipy.sparse.linalg import spsolve

from ..jit import kernel
from .algorithm import EVENT_GOAL, POLICY_DTYPE, greedy_actions
from .outcomes import is_stochastic, outcomes_of, start_distribution, table_outcomes

TOL = 1e-10


def value_iteration(next_state, reward, terminal, gamma, tol):
    """Q* of deterministic tables [s, a]: expected_value_iteration over their one outcome of
    probability 1 a pair (1.0 x a value is that value: the same Q*)."""
    ptr, state, prob, rewards, _ = table_outcomes(next_state, reward)
    return expected_value_iteration(ptr, state, prob, rewards, terminal, next_state.shape[1],
                                    gamma, tol)


@kernel
def greedy_policy(Q, random_ties):
    """pi[s, a]: the greedy action's probability; ties exactly as the learners see them (==)."""
    n_states, n_actions = Q.shape
    pi = np.zeros((n_states, n_actions))
    for s in range(n_states):
        best = Q[s].max()
        n_ties = 0
        for a in range(n_actions):
            if Q[s, a] == best:
                n_ties += 1
                if not random_ties:
                    pi[s, a] = 1.0
                    break
        if random_ties:
            for a in range(n_actions):
                if Q[s, a] == best:
                    pi[s, a] = 1.0 / n_ties
    return pi


@kernel
def policy_evaluation(next_state, reward, terminal, pi, gamma, tol):
    """V^pi by expectation sweeps; terminal states are worth 0."""
    n_states, n_actions = next_state.shape
    V = np.zeros(n_states)
    while True:
        delta = 0.0
        for s in range(n_states):
            if terminal[s]:
                continue
            v = 0.0
            for a in range(n_actions):
                if pi[s, a] > 0.0:
                    s2 = next_state[s, a]
                    v += pi[s, a] * (reward[s, a] + (0.0 if terminal[s2] else gamma * V[s2]))
            delta = max(delta, abs(v - V[s]))
            V[s] = v
        if delta <= tol:
            return V


@kernel
def greedy_gain(next_state, reward, terminal, start, policy):
    """The reward per step, from the start state, of the deterministic policy ``policy`` (each
    state's action: algorithm.greedy_actions), the agent restarting after a terminal state as
    the runs do: the path from the start enters a cycle, and the gain is the cycle's mean
    reward (exact)."""
    n_states = next_state.shape[0]
    first_visit = np.full(n_states, -1)
    reward_before = np.zeros(n_states + 1)  # the rewards summed before each step of the path
    s, t, total = start, 0, 0.0
    while first_visit[s] < 0:
        first_visit[s] = t
        reward_before[t] = total
        a = policy[s]
        total += reward[s, a]
        s2 = next_state[s, a]
        s = start if terminal[s2] else s2
        t += 1
    return (total - reward_before[first_visit[s]]) / (t - first_visit[s])


@kernel
def episodic_greedy_gain(next_state, reward, terminal, events, start, policy, time_limit,
                         success_decay):
    """greedy_gain in an episodic task (time_limit > 0): the deterministic policy walks
    the same episode from the start every time, until a terminal state or ``time_limit``
    steps, a success paying its reward less success_decay x (episode step / time_limit) as in
    the runs (algorithm.task_kernel); the gain is that episode's reward over its length."""
    s, total, k = start, 0.0, 0
    while True:
        a = policy[s]
        k += 1
        r = reward[s, a]
        if events[s, a] & EVENT_GOAL:
            r = r - success_decay * (k / time_limit)
        total += r
        s2 = next_state[s, a]
        if terminal[s2] or k == time_limit:
            return total / k
        s = s2


@kernel
def greedy_gains(next_state, reward, terminal, events, start, policies, time_limit,
                 success_decay):
    """The gain of each policy of ``policies`` [checkpoint, state]: greedy_gain, or
    episodic_greedy_gain where the task has a time limit."""
    out = np.zeros(policies.shape[0])
    for c in range(policies.shape[0]):
        if time_limit > 0:
            out[c] = episodic_greedy_gain(next_state, reward, terminal, events, start,
                                          policies[c], time_limit, success_decay)
        else:
            out[c] = greedy_gain(next_state, reward, terminal, start, policies[c])
    return out


@kernel
def random_gain(next_state, reward, terminal, start, steps):
    """The uniform random policy's reward per step from the start state: the state
    distribution of the lazy chain (stay with probability 1/2, which keeps the stationary
    distribution and removes periodicity) over ``steps`` steps, its expected rewards averaged
    (the Cesaro mean, to O(1/steps))."""
    n_states, n_actions = next_state.shape
    x = np.zeros(n_states)
    x[start] = 1.0
    total = 0.0
    for _ in range(steps):
        y = 0.5 * x
        r = 0.0
        for s in range(n_states):
            if x[s] == 0.0:
                continue
            for a in range(n_actions):
                w = x[s] / n_actions
                r += w * reward[s, a]
                s2 = next_state[s, a]
                y[start if terminal[s2] else s2] += 0.5 * w
        total += r  # the expected reward of a move from this step's distribution
        x = y
    return total / steps


@kernel
def episodic_random_gain(next_state, reward, terminal, events, start, time_limit,
                         success_decay):
    """The uniform random policy's reward per step in an episodic task: episodes renew at the
    start, so the gain is E[an episode's reward] / E[its length] (renewal-reward), both
    summed exactly over the distribution of the states still in the episode at each of its
    ``time_limit`` steps."""
    n_states, n_actions = next_state.shape
    x = np.zeros(n_states)
    x[start] = 1.0
    total, length = 0.0, 0.0
    for k in range(1, time_limit + 1):
        y = np.zeros(n_states)
        for s in range(n_states):
            if x[s] == 0.0:
                continue
            length += x[s]
            w = x[s] / n_actions
            for a in range(n_actions):
                r = reward[s, a]
                if events[s, a] & EVENT_GOAL:
                    r = r - success_decay * (k / time_limit)
                total += w * r
                s2 = next_state[s, a]
                if not terminal[s2]:
                    y[s2] += w
        x = y
    return total / length


@kernel
def expected_value_iteration(ptr, state, prob, reward, terminal, n_actions, gamma, tol):
    """Q* of a task given by its outcomes (core/outcomes.py: outcomes_of) by Bellman
    optimality sweeps with expectations (in place, states in order), until no value moves by
    ``tol`` or more."""
    n_states = terminal.shape[0]
    V = np.zeros(n_states)
    Q = np.zeros((n_states, n_actions))
    while True:
        delta = 0.0
        for s in range(n_states):
            if terminal[s]:
                continue
            best = -np.inf
            for a in range(n_actions):
                i = s * n_actions + a
                q = 0.0
                for j in range(ptr[i], ptr[i + 1]):
                    s2 = state[j]
                    q += prob[j] * (reward[j] + (0.0 if terminal[s2] else gamma * V[s2]))
                Q[s, a] = q
                best = max(best, q)
            delta = max(delta, abs(best - V[s]))
            V[s] = best
        if delta < tol:
            return Q


@kernel
def episodic_chain_gain(ptr, state, prob, reward, events, terminal, starts, start_prob, pi,
                        time_limit, success_decay):
    """The reward per step of the policy ``pi`` [s, a] (action probabilities) in an episodic
    stochastic task: episodes renew at the start distribution, so the gain is E[an episode's
    reward] / E[its length], both summed exactly over the distribution of the states still in
    the episode at each of its ``time_limit`` steps (a success pays its reward less
    success_decay x (episode step / time_limit), as in the runs)."""
    n_states, n_actions = pi.shape
    x = np.zeros(n_states)
    for i in range(starts.shape[0]):
        x[starts[i]] += start_prob[i]
    total, length = 0.0, 0.0
    for k in range(1, time_limit + 1):
        y = np.zeros(n_states)
        for s in range(n_states):
            if x[s] == 0.0:
                continue
            length += x[s]
            for a in range(n_actions):
                w = x[s] * pi[s, a]
                if w == 0.0:
                    continue
                i = s * n_actions + a
                for j in range(ptr[i], ptr[i + 1]):
                    q = w * prob[j]
                    r = reward[j]
                    if events[j] & EVENT_GOAL:
                        r = r - success_decay * (k / time_limit)
                    total += q * r
                    if not terminal[state[j]]:
                        y[state[j]] += q
        x = y
    return total / length


def _policy_chain(env, pi):
    """The Markov chain of the policy ``pi`` [s, a] in a task given by its outcomes: (P, the
    expected reward of a step from each state, the start distribution), a terminal
    successor replaced by the start distribution (the agent restarts, as in the runs)."""
    ptr, state, prob, reward, _ = outcomes_of(env)
    n_states, n_actions = pi.shape
    starts, start_prob = start_distribution(env)
    pair = np.repeat(np.arange(n_states * n_actions), np.diff(ptr))  # each outcome's (s, a)
    rows = pair // n_actions
    weight = np.where(env.terminal[rows], 0.0, pi.reshape(-1)[pair] * prob)  # never left
    expected = np.bincount(rows, weight * reward, minlength=n_states)
    ends = env.terminal[state]
    # a terminal outcome's weight goes to each start, in proportion
    r_rows = np.concatenate([rows[~ends], np.repeat(rows[ends], len(starts))])
    r_cols = np.concatenate([state[~ends], np.tile(starts, int(ends.sum()))])
    r_vals = np.concatenate([weight[~ends], np.outer(weight[ends], start_prob).reshape(-1)])
    P = sparse.csr_matrix((r_vals, (r_rows, r_cols)), shape=(n_states, n_states))
    x0 = np.zeros(n_states)
    np.add.at(x0, starts, start_prob)
    return P, expected, x0


def chain_gain(env, pi) -> float:
    """The long-run reward per step of the policy ``pi`` [s, a] from the start distribution
    (_policy_chain), exact: the chain ends in one of its closed classes, with the probability
    the transient states' absorption equations give, and earns there its stationary
    distribution's mean reward."""
    P, expected, x0 = _policy_chain(env, pi)
    _, labels = csgraph.connected_components(P, directed=True, connection="strong")
    coo = P.tocoo()
    leaves = labels[coo.row] != labels[coo.col]
    closed = np.ones(labels.max() + 1, bool)
    closed[labels[coo.row[leaves]]] = False
    in_closed = closed[labels]
    # the mass that ends in each state of a closed class: its start mass, plus what flows in
    # from the transient states, h P, where h (I - P_TT) = x0_T
    mass = np.where(in_closed, x0, 0.0)
    transient = np.flatnonzero(~in_closed)
    if len(transient) and x0[transient].sum() > 0.0:
        P_tt = P[transient][:, transient]
        h = spsolve((sparse.identity(len(transient), format="csc") - P_tt).T.tocsc(),
                    x0[transient])
        flow = np.asarray(P[transient].T @ np.atleast_1d(h)).reshape(-1)
        mass += np.where(in_closed, flow, 0.0)
    gain = 0.0
    for c in np.unique(labels[in_closed & (mass > 0.0)]):
        members = np.flatnonzero(labels == c)
        m = len(members)
        # pi_C (P_CC - I) = 0 with sum(pi_C) = 1: the last equation replaced by the sum
        A = (P[members][:, members].T - sparse.identity(m)).tolil()
        A[m - 1, :] = np.ones(m)
        b = np.zeros(m)
        b[m - 1] = 1.0
        stationary = np.atleast_1d(spsolve(A.tocsc(), b))
        gain += mass[members].sum() * float(stationary @ expected[members])
    return gain / mass.sum()  # (1 but for rounding)


def _stochastic_gain(env, pi) -> float:
    """A policy's gain in a stochastic task: episodic_chain_gain or chain_gain."""
    if env.time_limit > 0:
        ptr, state, prob, reward, events = outcomes_of(env)
        starts, start_prob = start_distribution(env)
        return float(episodic_chain_gain(ptr, state, prob, reward, events, env.terminal,
                                         starts, start_prob, pi, int(env.time_limit),
                                         float(env.success_decay)))
    return chain_gain(env, pi)


def _one_hot(policy, n_actions) -> np.ndarray:
    pi = np.zeros((len(policy), n_actions))
    pi[np.arange(len(policy)), policy] = 1.0
    return pi


def _check(env, gamma):
    if not 0.0 <= gamma < 1.0:
        raise ValueError(f"gamma must be in [0, 1) for a discounted optimum, got {gamma}")
    if env.terminal[env.start]:
        raise ValueError("the start state is terminal: there is nothing to evaluate")


def _deterministic(env, what):
    if is_stochastic(env):
        raise ValueError(f"{what} reads a deterministic task's tables; this task is stochastic")


def optimal_values(env, gamma) -> np.ndarray:
    """V*(s) of every state of a TabularEnv."""
    return np.where(env.terminal, 0.0, optimal_q(env, gamma).max(axis=1))


def greedy_value(env, Q, gamma, random_ties=True) -> float:
    """The exact discounted value at the start state of the greedy policy of Q (a
    deterministic task's)."""
    _deterministic(env, "greedy_value")
    _check(env, gamma)
    pi = greedy_policy(np.ascontiguousarray(Q, dtype=np.float64), bool(random_ties))
    V = policy_evaluation(env.next_state, env.reward, env.terminal, pi, gamma, TOL)
    return float(V[env.start])


def policy_gap(env, Q, gamma, random_ties=True) -> float:
    """V*(start) - V^greedy(Q)(start): how far the learner's greedy policy is from optimal."""
    return float(optimal_values(env, gamma)[env.start]) - greedy_value(env, Q, gamma,
                                                                        random_ties)


def gain(env, Q) -> float:
    """The gain of the greedy policy of Q in a TabularEnv (gains)."""
    return float(gains(env, greedy_actions(np.ascontiguousarray(Q, dtype=np.float64))[None])[0])


def _events(env):
    """The event table the episodic kernels read (a task without events: none of them)."""
    return env.events if env.events.shape == env.next_state.shape else \
        np.zeros(env.next_state.shape, np.int8)


def gains(env, policies) -> np.ndarray:
    """The gain of each greedy policy of ``policies`` [checkpoint, state] (algorithm.run_task's
    snapshot_at); in a stochastic task, of its Markov chain (_stochastic_gain)."""
    if is_stochastic(env):
        n_actions = env.next_state.shape[1]
        return np.array([_stochastic_gain(env, _one_hot(policy, n_actions))
                         for policy in np.asarray(policies)])
    return greedy_gains(env.next_state, env.reward, env.terminal, _events(env),
                        int(env.start), np.ascontiguousarray(policies, dtype=POLICY_DTYPE),
                        int(env.time_limit), float(env.success_decay))


RANDOM_GAIN_STEPS = 20_000


def random_policy_gain(env) -> float:
    """random_gain over RANDOM_GAIN_STEPS steps; episodic_random_gain in an episodic task;
    in a stochastic task, the uniform policy's exact gain (_stochastic_gain)."""
    if is_stochastic(env):
        return _stochastic_gain(env, np.full(env.next_state.shape, 1.0 / env.next_state.shape[1]))
    if env.time_limit > 0:
        return float(episodic_random_gain(env.next_state, env.reward, env.terminal,
                                          _events(env), int(env.start), int(env.time_limit),
                                          float(env.success_decay)))
    return float(random_gain(env.next_state, env.reward, env.terminal, int(env.start),
                             RANDOM_GAIN_STEPS))


def greedy_episode(env, policy, max_steps) -> tuple:
    """The episode from the start state of ``policy`` (each state's action: a greedy policy,
    algorithm.greedy_actions), until a terminal state or ``max_steps``: its states and actions,
    as two arrays (a deterministic task's: a stochastic one has no single episode)."""
    _deterministic(env, "greedy_episode")
    states, actions = [], []
    s = int(env.start)
    while not env.terminal[s] and len(states) < max_steps:
        a = int(policy[s])
        states.append(s)
        actions.append(a)
        s = int(env.next_state[s, a])
    return np.array(states, np.int64), np.array(actions, np.int64)


def optimal_q(env, gamma) -> np.ndarray:
    """Q* of a TabularEnv under ``gamma``: expected_value_iteration to TOL over its outcomes
    (a deterministic task's: one a pair)."""
    _check(env, gamma)
    ptr, state, prob, reward, _ = outcomes_of(env)
    return expected_value_iteration(ptr, state, prob, reward, env.terminal,
                                    int(env.next_state.shape[1]), gamma, TOL)


def optimal_episode(env, gamma, max_steps) -> tuple:
    """greedy_episode of the optimal policy."""
    return greedy_episode(env, greedy_actions(optimal_q(env, gamma)), max_steps)
