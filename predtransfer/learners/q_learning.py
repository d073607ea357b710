"""Tabular Q-learning (paper eq. 2), a learner of the package (its face: learners/__init__.py),
and the action selection every learner shares.

Kernels take arrays and scalars only. Random numbers come from numba's generator, seeded once
per task by the caller; every draw is ``np.random.random()`` so a plain-Python agent using
``numpy.random.RandomState(seed).random_sample()`` sees the very same stream
(tests/reference_agent.py).
"""
import numpy as np

from ..jit import inline_kernel

NAME, ID = "q_learning", 0
TITLE, SHORT = "Q-learning", "Q"
Config = None  # its rate, discount and exploration are the learner block's common keys
PARAMS = ()    # Params' alpha, gamma, epsilon and random_ties are every learner's
# The compute-matched control of its transfer by prediction (up to 1 + |A| updates a step):
# Dyna-Q, |A| planning updates after each real one (learners/dyna_q.py); what it matches
COMPUTE_MATCHED = ("dyna_q", {})
COMPUTE = "value_updates"
KNOWLEDGE = ()
ON_POLICY = False  # its update bootstraps from max_a' Q[s', a'], not the next action


def work(updates, predictions, returned) -> dict:
    """Its work a step (learners/: work) from the counters: every update of L_e is one value
    update; it keeps no model and does no backups."""
    return {"value_updates": updates, "backups": 0 * updates, "model_updates": 0 * updates}


def params(cfg) -> dict:
    return {}


def knowledge(n_states, n_actions, capacities, used) -> dict:
    return {}


@inline_kernel
def state_value(Q, terminal, s):
    """max_a Q[s, a], and 0 for a terminal state (the goal is absorbing)."""
    if terminal[s]:
        return 0.0
    best = Q[s, 0]
    for a in range(1, Q.shape[1]):
        if Q[s, a] > best:
            best = Q[s, a]
    return best


@inline_kernel
def q_update(Q, terminal, s, a, s2, r, alpha, gamma):
    """Eq. 2: Q[s,a] += alpha * (r + gamma * max_a' Q[s',a'] - Q[s,a])."""
    Q[s, a] += alpha * (r + gamma * state_value(Q, terminal, s2) - Q[s, a])


@inline_kernel
def greedy_action(Q, s, random_ties):
    """argmax_a Q[s, a]; ties broken uniformly at random, or to the first, by ``random_ties``."""
    n_actions = Q.shape[1]
    best = Q[s, 0]
    n_ties = np.int64(1)  # typed int64 at once (jit.py)
    for a in range(1, n_actions):
        q = Q[s, a]
        if q > best:
            best = q
            n_ties = 1
        elif q == best:
            n_ties += 1
    if n_ties == 1 or not random_ties:
        for a in range(n_actions):
            if Q[s, a] == best:
                return a
    k = int(np.random.random() * n_ties)
    for a in range(n_actions):
        if Q[s, a] == best:
            if k == 0:
                return a
            k -= 1
    return n_actions - 1  # unreachable


@inline_kernel
def epsilon_greedy(Q, s, epsilon, random_ties):
    """With probability epsilon a uniformly random action, else the greedy one."""
    if epsilon > 0.0 and np.random.random() < epsilon:
        return int(np.random.random() * Q.shape[1])
    return greedy_action(Q, s, random_ties)


@inline_kernel
def update(env, ek, p, s, a, s2, r, real, a2):
    """Eq. 2 with one transition, real or predicted alike (a2, the next action, unread); no
    state backups."""
    q_update(ek.Q, env.terminal, s, a, s2, r, p.alpha, p.gamma)
    return 0


@inline_kernel
def forget(ek, s, a):
    """Nothing to drop: a predicted transition left only its update of Q."""


@inline_kernel
def prior(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat):
    """Prediction as a prior: one predicted update with the point prediction (s_hat, r_hat)
    (Algorithm 1 stops it at the first real try of (s, a)); the distribution is the
    model-based learner's."""
    return update(env, ek, p, s, a, s_hat, r_hat, False, -1)
