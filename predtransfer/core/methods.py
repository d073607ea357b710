"""Knowledge transfer methods: the parts each one plugs into Algorithm 1's loop.

Every method fills up to three slots of the loop in algorithm.py:
- transfer before acting (prediction: Algorithm 1's ForEach over actions; shared features:
  Q-value initialisation of novel states);
- action selection (abstract policy; the others use the learner's own policy);
- agent-centric training after acting.

- NO_TRANSFER: the environment-centric learner alone.
- SHARED_FEATURES (Konidaris et al. 2012, as Section III describes it): an
  agent-centric Q-learner on real rewards over (d, a); on each of the first ``sf_visits`` visits
  to s, Q_env[s, a] = Q_agent[d, a] for every a.
- ABSTRACT_POLICY (Freire & Costa 2015): for each d, the union of greedy actions (ties
  included) over the visited states with that d in earlier tasks; with probability
  (tau - t) / tau, falling linearly from 1 to 0 over the first tau steps of a task, act
  uniformly from that set, else by the learner's policy; no set for d -> the learner's policy.
- PREDICTION: Algorithm 1 with the knowledge transfer predicate Psi (eq. 3; its readings
  are in predicates.py).

Agent-centric knowledge is indexed by the agent-centric pair of (d, a), ``env.pair[d, a]``:
(d, a) itself in the grid and the robot; in the network, where d holds five links, the pair is
the link a's own (binned quality, is-destination), so "per action" (Section III-C1).
"""
import numpy as np
from ..jit import kernel

NO_TRANSFER, SHARED_FEATURES, ABSTRACT_POLICY, PREDICTION = 0, 1, 2, 3
# What a predicted transition updates in the model-based learner: the prioritized sweep a real
# one starts (Section II's "as if it had happened"), or Q[s, a] alone (algorithm.update_learner).
PREDICTED_UPDATES = ("sweep", "backup")
METHODS = {"no_transfer": NO_TRANSFER, "shared_features": SHARED_FEATURES,
           "abstract_policy": ABSTRACT_POLICY, "prediction": PREDICTION}

@kernel
def shared_features_initialise(Q, Q_agent, pair, s, d):
    """Transfer by shared features: the agent-centric values become the initial Q[s, :]."""
    for a in range(Q.shape[1]):
        Q[s, a] = Q_agent[pair[d, a]]


@kernel
def shared_features_train(Q_agent, pair, terminal, d, a, s2, d2, r, alpha, gamma):
    """Agent-centric Q-learning on real rewards over the pairs (d, a); d2 is observed in s2."""
    if terminal[s2]:
        target = r
    else:
        best = Q_agent[pair[d2, 0]]
        for b in range(1, pair.shape[1]):
            best = max(best, Q_agent[pair[d2, b]])
        target = r + gamma * best
    i = pair[d, a]
    Q_agent[i] += alpha * (target - Q_agent[i])


@kernel
def abstract_policy_action(greedy, pair, d, t, tau):
    """An action of the abstract policy for d, or -1 to leave the choice to the learner: one
    of the actions whose agent-centric pair (d, a) was greedy before, uniformly.

    No set for d draws nothing: a task that starts with no sets (the training task) reads
    neither tau nor the random stream here, so its run is the same for every tau and is
    trained once for all of them (runner.run_params)."""
    if t >= tau:
        return -1
    n = 0
    for a in range(pair.shape[1]):
        n += greedy[pair[d, a]]
    if n == 0:
        return -1
    if np.random.random() >= (tau - t) / tau:
        return -1
    k = int(np.random.random() * n)
    for a in range(pair.shape[1]):
        if greedy[pair[d, a]]:
            if k == 0:
                return a
            k -= 1
    return -1


@kernel
def abstract_policy_learn(greedy, pair, Q, visits, terminal, agent_state):
    """At a task's end: mark the agent-centric pair of each visited state's greedy actions
    (ties included) as greedy."""
    for s in range(Q.shape[0]):
        if visits[s] == 0 or terminal[s]:
            continue
        best = Q[s, 0]
        for a in range(1, Q.shape[1]):
            best = max(best, Q[s, a])
        for a in range(Q.shape[1]):
            if Q[s, a] == best:
                greedy[pair[agent_state[s], a]] = 1
