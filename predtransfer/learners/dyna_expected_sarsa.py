"""Dyna-Expected-SARSA, a learner of the package (its face: learners/__init__.py): the
compute-matched control of Expected SARSA's transfer by prediction, as Dyna-Q is
Q-learning's (learners/dyna_q.py).

Each transition is Expected SARSA's update; each real one is then recorded in Dyna-Q's model
and followed by its planning updates, Expected SARSA's too. Its budget is Dyna-Q's block,
``learner.dyna_q.planning_steps`` (0: |A| a step, transfer by prediction's).
"""
from ..jit import inline_kernel
from . import dyna_q, expected_sarsa

NAME, ID = "dyna_expected_sarsa", 6
TITLE, SHORT = "Dyna-Expected-SARSA (compute-matched)", "DES"
Config = None  # its planning budget is learner.dyna_q's
PARAMS, params = dyna_q.PARAMS, dyna_q.params
KNOWLEDGE, knowledge = dyna_q.KNOWLEDGE, dyna_q.knowledge
COMPUTE_MATCHED = None  # it is Expected SARSA's control
COMPUTE, work = dyna_q.COMPUTE, dyna_q.work
ON_POLICY = expected_sarsa.ON_POLICY
forget = dyna_q.forget


@inline_kernel
def update(env, ek, p, s, a, s2, r, real, a2):
    """Expected SARSA's update; after a real transition, Dyna's planning. Returns the
    planning updates."""
    expected_sarsa.update(env, ek, p, s, a, s2, r, real, a2)
    if not real:
        return 0
    return dyna_q.plan(env, ek, p, s, a, s2, r, True)


@inline_kernel
def prior(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat):
    """Prediction as a prior: one predicted update with the point prediction."""
    return update(env, ek, p, s, a, s_hat, r_hat, False, -1)
