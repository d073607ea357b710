"""Dyna-SARSA, a learner of the package (its face: learners/__init__.py): the compute-matched
control of SARSA's transfer by prediction, as Dyna-Q is Q-learning's (learners/dyna_q.py).

Each transition is SARSA's update (with the next action: it is on-policy, as SARSA is); each
real one is then recorded in Dyna-Q's model and followed by its planning updates, Expected
SARSA's (a modelled transition has no next action: learners/sarsa.py). Its budget is Dyna-Q's
block, ``learner.dyna_q.planning_steps`` (0: |A| a step, transfer by prediction's).
"""
from ..jit import inline_kernel
from . import dyna_q, sarsa

NAME, ID = "dyna_sarsa", 5
TITLE, SHORT = "Dyna-SARSA (compute-matched)", "DS"
Config = None  # its planning budget is learner.dyna_q's
PARAMS, params = dyna_q.PARAMS, dyna_q.params
KNOWLEDGE, knowledge = dyna_q.KNOWLEDGE, dyna_q.knowledge
COMPUTE_MATCHED = None  # it is SARSA's control
COMPUTE, work = dyna_q.COMPUTE, dyna_q.work
ON_POLICY = sarsa.ON_POLICY
forget = dyna_q.forget


@inline_kernel
def update(env, ek, p, s, a, s2, r, real, a2):
    """SARSA's update; after a real transition, Dyna's planning. Returns the planning updates."""
    sarsa.update(env, ek, p, s, a, s2, r, real, a2)
    if not real:
        return 0
    return dyna_q.plan(env, ek, p, s, a, s2, r, True)


@inline_kernel
def prior(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat):
    """Prediction as a prior: one predicted update with the point prediction."""
    return update(env, ek, p, s, a, s_hat, r_hat, False, -1)
