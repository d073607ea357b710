"""Expected SARSA (van Seijen et al. 2009; Sutton & Barto 2018, Section 6.6), a learner of the
package (its face: learners/__init__.py).

Its update bootstraps from the expected value of s' under the policy it acts by, the
epsilon-greedy policy of Q (learners/q_learning.py: epsilon_greedy):

    Q[s,a] += alpha * (r + gamma * E_pi[Q[s', A']] - Q[s,a]),
    E_pi[Q[s', A']] = (1 - epsilon) max_a' Q[s',a'] + epsilon mean_a' Q[s',a'],

and 0 for a terminal s'. The greedy part is max_a' Q[s',a'] whichever tied action the policy
picks (``random_ties`` or not), so the expectation draws nothing. It needs no next action, so
its updates run where Q-learning's do; with epsilon 0 it is Q-learning. Its epsilon is the
run's (``learner.epsilon``, or a prediction method's own), the policy it evaluates.
"""
from ..jit import inline_kernel
from . import q_learning
from .q_learning import state_value

NAME, ID = "expected_sarsa", 4
TITLE, SHORT = "Expected SARSA", "ES"
Config = None  # its rate, discount and exploration are the learner block's common keys
PARAMS = ()
# The compute-matched control of its transfer by prediction (up to 1 + |A| updates a step):
# Dyna with its own update, |A| planning updates after each real one (learners/dyna_q.py)
COMPUTE_MATCHED = ("dyna_expected_sarsa", {})
COMPUTE = "value_updates"
KNOWLEDGE = ()
ON_POLICY = False  # the expectation stands in for the next action
# Q-learning's: one value update an update of L_e, no keys or knowledge of its own, nothing
# for a predicted transition to leave but its update of Q
work, params, knowledge, forget = q_learning.work, q_learning.params, q_learning.knowledge, \
    q_learning.forget


@inline_kernel
def expected_value(Q, terminal, s, epsilon):
    """E[Q[s, A]] for A drawn by the epsilon-greedy policy of Q, and 0 for a terminal s."""
    if terminal[s]:
        return 0.0
    total = 0.0
    for a in range(Q.shape[1]):
        total += Q[s, a]
    return (1.0 - epsilon) * state_value(Q, terminal, s) + epsilon * (total / Q.shape[1])


@inline_kernel
def expected_update(Q, terminal, s, a, s2, r, alpha, gamma, epsilon):
    """Q[s,a] += alpha * (r + gamma * E_pi[Q[s', A']] - Q[s,a])."""
    Q[s, a] += alpha * (r + gamma * expected_value(Q, terminal, s2, epsilon) - Q[s, a])


@inline_kernel
def update(env, ek, p, s, a, s2, r, real, a2):
    """The expected update with one transition, real or predicted alike (a2 unread); no state
    backups."""
    expected_update(ek.Q, env.terminal, s, a, s2, r, p.alpha, p.gamma, p.epsilon)
    return 0


@inline_kernel
def prior(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat):
    """Prediction as a prior: one predicted update with the point prediction (s_hat, r_hat),
    as Q-learning's."""
    return update(env, ek, p, s, a, s_hat, r_hat, False, -1)
