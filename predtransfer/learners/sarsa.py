"""SARSA (Rummery & Niranjan 1994; Sutton & Barto 2018, Section 6.4), a learner of the package
(its face: learners/__init__.py): the on-policy learner.

Its update of a real transition bootstraps from the action the agent takes next in s':

    Q[s,a] += alpha * (r + gamma * Q[s', a'] - Q[s,a]),

so it declares ``ON_POLICY`` and Algorithm 1 hands it a' (core/algorithm.py: the real update
waits until ``choose`` has picked a' in s', after the predictions made there). Where there is
no next action to give (a2 = -1: a predicted transition, a real one cut by the time limit or
ending the task) the target is Expected SARSA's, the expectation of Q[s', A'] under the
epsilon-greedy policy (learners/expected_sarsa.py): the value of the policy it learns,
without a draw that would shift the run's random stream. A terminal s' is worth 0.

Being on-policy, it (as Expected SARSA) learns the best policy that keeps exploring, not
Q*: where an exploring move costs (lava beside the short way), its greedy policy can stay
away from the optimum's, and the yardstick's policy gap (core/optimality.py) measures that
distance (tests/unit/test_sarsa.py: the fixed point, and the textbook's cliff).
"""
from ..jit import inline_kernel
from . import q_learning
from .expected_sarsa import expected_update

NAME, ID = "sarsa", 3
TITLE, SHORT = "SARSA", "S"
Config = None  # its rate, discount and exploration are the learner block's common keys
PARAMS = ()
# The compute-matched control of its transfer by prediction (up to 1 + |A| updates a step):
# Dyna with its own update, |A| planning updates after each real one (learners/dyna_q.py)
COMPUTE_MATCHED = ("dyna_sarsa", {})
COMPUTE = "value_updates"
KNOWLEDGE = ()
ON_POLICY = True
# Q-learning's: one value update an update of L_e, no keys or knowledge of its own, nothing
# for a predicted transition to leave but its update of Q
work, params, knowledge, forget = q_learning.work, q_learning.params, q_learning.knowledge, \
    q_learning.forget


@inline_kernel
def sarsa_update(Q, terminal, s, a, s2, r, a2, alpha, gamma, epsilon):
    """Q[s,a] += alpha * (r + gamma * Q[s', a'] - Q[s,a]); Expected SARSA's target where
    a2 < 0 (no next action) or s' is terminal (worth 0 either way)."""
    if a2 < 0 or terminal[s2]:
        expected_update(Q, terminal, s, a, s2, r, alpha, gamma, epsilon)
    else:
        Q[s, a] += alpha * (r + gamma * Q[s2, a2] - Q[s, a])


@inline_kernel
def update(env, ek, p, s, a, s2, r, real, a2):
    """SARSA's update with one transition and the next action a2 (-1: none); no backups."""
    sarsa_update(ek.Q, env.terminal, s, a, s2, r, a2, p.alpha, p.gamma, p.epsilon)
    return 0


@inline_kernel
def prior(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat):
    """Prediction as a prior: one predicted update with the point prediction (s_hat, r_hat),
    as Q-learning's (no next action: the expected target)."""
    return update(env, ek, p, s, a, s_hat, r_hat, False, -1)
