"""The optimum as a yardstick: value iteration and exact policy evaluation on a tabular task's
true tables (TabularEnv: deterministic next states and rewards, absorbing terminal states
worth 0, as the learners value them).

- ``value_iteration`` -> Q*, under the run's gamma and rewards;
- ``greedy_policy(Q, random_ties)`` -> the policy a learner acts by at epsilon 0, as action
  probabilities: uniform over the actions tied at the maximum when it breaks ties at random
  (so its value is the mean over the tied actions, the expectation of what the learner does),
  else all on the first of them, as ``q_learning.greedy_action`` does;
- ``policy_evaluation`` -> V of a (stochastic) policy, by sweeps to a tolerance;
- ``policy_gap(env, Q, gamma, random_ties)``: V*(start) - V^greedy(Q)(start), 0 for a learner
  whose greedy policy is optimal from the start state;
- ``optimal_episode(env, gamma, max_steps)``: the optimal policy's own episode from the start
  (what it steps through: MiniGrid's lava).

Sweeps stop when no value moves by more than ``tol``; with gamma < 1 the error left is below
tol gamma / (1 - gamma).
"""
import numpy as np

from ..jit import kernel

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


def _check(env, gamma):
    if not 0.0 <= gamma < 1.0:
        raise ValueError(f"gamma must be in [0, 1) for a discounted optimum, got {gamma}")
    if env.terminal[env.start]:
        raise ValueError("the start state is terminal: there is nothing to evaluate")


def optimal_values(env, gamma) -> np.ndarray:
    """V*(s) of every state of a TabularEnv."""
    _check(env, gamma)
    Q = value_iteration(env.next_state, env.reward, env.terminal, gamma, TOL)
    return np.where(env.terminal, 0.0, Q.max(axis=1))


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


def optimal_episode(env, gamma, max_steps) -> tuple:
    """The optimal policy's episode from the start state (the first of tied actions), until a
    terminal state or ``max_steps``: its states and actions, as two arrays."""
    _check(env, gamma)
    Q = value_iteration(env.next_state, env.reward, env.terminal, gamma, TOL)
    states, actions = [], []
    s = int(env.start)
    while not env.terminal[s] and len(states) < max_steps:
        a = int(np.argmax(Q[s]))  # the first maximum
        states.append(s)
        actions.append(a)
        s = int(env.next_state[s, a])
    return np.array(states, np.int64), np.array(actions, np.int64)
