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
"""
import numpy as np

from ..jit import kernel
from .algorithm import EVENT_GOAL, POLICY_DTYPE, greedy_actions

TOL = 1e-10


@kernel
def value_iteration(next_state, reward, terminal, gamma, tol):
    """Q* by Bellman optimality sweeps (in place, states in order), until no value moves by
    ``tol`` or more."""
    n_states, n_actions = next_state.shape
    V = np.zeros(n_states)
    Q = np.zeros((n_states, n_actions))
    while True:
        delta = 0.0
        for s in range(n_states):
            if terminal[s]:
                continue
            best = -np.inf
            for a in range(n_actions):
                s2 = next_state[s, a]
                Q[s, a] = reward[s, a] + (0.0 if terminal[s2] else gamma * V[s2])
                best = max(best, Q[s, a])
            delta = max(delta, abs(best - V[s]))
            V[s] = best
        if delta < tol:
            return Q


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


def _check(env, gamma):
    if not 0.0 <= gamma < 1.0:
        raise ValueError(f"gamma must be in [0, 1) for a discounted optimum, got {gamma}")
    if env.terminal[env.start]:
        raise ValueError("the start state is terminal: there is nothing to evaluate")


def optimal_values(env, gamma) -> np.ndarray:
    """V*(s) of every state of a TabularEnv."""
    return np.where(env.terminal, 0.0, optimal_q(env, gamma).max(axis=1))


def greedy_value(env, Q, gamma, random_ties=True) -> float:
    """The exact discounted value at the start state of the greedy policy of Q."""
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
    snapshot_at)."""
    return greedy_gains(env.next_state, env.reward, env.terminal, _events(env),
                        int(env.start), np.ascontiguousarray(policies, dtype=POLICY_DTYPE),
                        int(env.time_limit), float(env.success_decay))


RANDOM_GAIN_STEPS = 20_000


def random_policy_gain(env) -> float:
    """random_gain over RANDOM_GAIN_STEPS steps; episodic_random_gain in an episodic task."""
    if env.time_limit > 0:
        return float(episodic_random_gain(env.next_state, env.reward, env.terminal,
                                          _events(env), int(env.start), int(env.time_limit),
                                          float(env.success_decay)))
    return float(random_gain(env.next_state, env.reward, env.terminal, int(env.start),
                             RANDOM_GAIN_STEPS))


def greedy_episode(env, policy, max_steps) -> tuple:
    """The episode from the start state of ``policy`` (each state's action: a greedy policy,
    algorithm.greedy_actions), until a terminal state or ``max_steps``: its states and actions,
    as two arrays."""
    states, actions = [], []
    s = int(env.start)
    while not env.terminal[s] and len(states) < max_steps:
        a = int(policy[s])
        states.append(s)
        actions.append(a)
        s = int(env.next_state[s, a])
    return np.array(states, np.int64), np.array(actions, np.int64)


def optimal_q(env, gamma) -> np.ndarray:
    """Q* of a TabularEnv under ``gamma`` (value_iteration to TOL)."""
    _check(env, gamma)
    return value_iteration(env.next_state, env.reward, env.terminal, gamma, TOL)


def optimal_episode(env, gamma, max_steps) -> tuple:
    """greedy_episode of the optimal policy."""
    return greedy_episode(env, greedy_actions(optimal_q(env, gamma)), max_steps)
