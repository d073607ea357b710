"""Dyna-Q (Sutton 1990; Sutton & Barto 2018, Section 8.2), a learner of the package (its face:
learners/__init__.py): the compute-matched control of transfer by prediction.

Each transition, real or predicted, is a Q-learning update (eq. 2). Each real transition is
also recorded in a model of the task learned from the agent's own experience only (the latest
successor and reward of each (s, a): exact in a deterministic task), and is followed by
``planning_steps`` planning updates: each a Q-learning update with the model's transition of a
pair drawn uniformly among the pairs tried so far (one ``np.random.random()`` a draw, so the
plain-Python agent of tests/ sees the same stream).

Why it is the control: with Q-learning, transfer by prediction spends up to 1 + |A| value
updates a step (the real one and one per action whose consequence is predicted) where no
transfer spends 1. Dyna-Q without transfer spends the same budget on its own model: if
prediction still wins, the gain is the transferred knowledge, not the extra computation.
``planning_steps: 0`` (the default) gives it |A| planning updates a step, that budget. Its
update returns the planning updates it did, which ``work`` counts as value updates.

SARSA's and Expected SARSA's controls (dyna_sarsa.py, dyna_expected_sarsa.py) are the same
Dyna over their own update, with this model, this budget (``learner.dyna_q.planning_steps``)
and Expected SARSA's target for the planning updates (``plan``).
"""
from dataclasses import dataclass

import numpy as np

from ..jit import inline_kernel
from ..schema import key
from .expected_sarsa import expected_update
from .q_learning import q_update

NAME, ID = "dyna_q", 2
TITLE, SHORT = "Dyna-Q (compute-matched)", "DQ"


@dataclass
class Config:
    planning_steps: int = key("planning updates after each real step; 0: as many as the task "
                              "has actions (prediction's budget)", lo=0)


PARAMS = ("planning_steps",)
COMPUTE_MATCHED = None  # it is Q-learning's control; prediction with it is not the paper's
COMPUTE = "value_updates"
# The model: each pair's latest successor and reward, whether it was tried, and the tried pairs
# in the order first tried (drawn from by index).
KNOWLEDGE = ("dyna_next", "dyna_reward", "dyna_tried", "dyna_pairs", "dyna_n")
ON_POLICY = False  # Q-learning's update


def work(updates, predictions, returned) -> dict:
    """Its work a step (learners/: work): each update of L_e and each planning update is a
    value update (the update returns the planning updates); each real transition, one update
    of its model (the updates that are not predictions)."""
    return {"value_updates": updates + returned, "backups": 0 * updates,
            "model_updates": updates - predictions}


def params(cfg) -> dict:
    return dict(planning_steps=int(cfg.learner.dyna_q.planning_steps))


def knowledge(n_states, n_actions, capacities, used) -> dict:
    ms = n_states if used else 0
    return dict(dyna_next=np.zeros((ms, n_actions), np.int64),
                dyna_reward=np.zeros((ms, n_actions)),
                dyna_tried=np.zeros((ms, n_actions), np.bool_),
                dyna_pairs=np.zeros(ms * n_actions, np.int64),
                dyna_n=np.zeros(1, np.int64))


@inline_kernel
def update(env, ek, p, s, a, s2, r, real, a2):
    """Eq. 2 with the transition (a2 unread); after a real one, the model's record and the
    planning updates. Returns the planning updates done."""
    q_update(ek.Q, env.terminal, s, a, s2, r, p.alpha, p.gamma)
    if not real:
        return 0
    return plan(env, ek, p, s, a, s2, r, False)


@inline_kernel
def plan(env, ek, p, s, a, s2, r, expected):
    """A real transition recorded in the model, then the planning updates: Q-learning's, or
    with ``expected`` (a constant of the caller) Expected SARSA's (learners/expected_sarsa.py:
    the Dyna controls of SARSA and Expected SARSA, whose modelled transitions have no next
    action). Returns the planning updates done."""
    n_actions = ek.Q.shape[1]
    if not ek.dyna_tried[s, a]:
        ek.dyna_tried[s, a] = True
        ek.dyna_pairs[ek.dyna_n[0]] = s * n_actions + a
        ek.dyna_n[0] += 1
    ek.dyna_next[s, a] = s2
    ek.dyna_reward[s, a] = r
    n = p.planning_steps if p.planning_steps > 0 else n_actions
    for _ in range(n):
        pair = ek.dyna_pairs[int(np.random.random() * ek.dyna_n[0])]
        u, b = pair // n_actions, pair % n_actions
        if expected:
            expected_update(ek.Q, env.terminal, u, b, ek.dyna_next[u, b], ek.dyna_reward[u, b],
                            p.alpha, p.gamma, p.epsilon)
        else:
            q_update(ek.Q, env.terminal, u, b, ek.dyna_next[u, b], ek.dyna_reward[u, b],
                     p.alpha, p.gamma)
    return n


@inline_kernel
def forget(ek, s, a):
    """Nothing to drop: the model holds real transitions only, and a predicted one left only
    its update of Q."""


@inline_kernel
def prior(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat):
    """Prediction as a prior: one predicted update with the point prediction (s_hat, r_hat)
    (Algorithm 1 stops it at the first real try of (s, a)); the distribution is the
    model-based learner's."""
    return update(env, ek, p, s, a, s_hat, r_hat, False, -1)
