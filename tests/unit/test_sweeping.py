"""Prioritized sweeping (learners/model_based.py) on hand-built models, against values
derived by hand and value iteration on the model; the sweep's priority queue against sorting."""
import numpy as np
import pytest

from predtransfer.core import algorithm as alg
from predtransfer.envs.tabular import NO_FEATURES, TabularEnv, pairs_of
from predtransfer.learners import model_based as mb
from tests.helpers import params


# ----------------------------------------------- prioritized sweeping on hand-built models
def _bare_env(n_states, terminal):
    """The only table prioritized sweeping reads is ``terminal``."""
    flags = np.zeros(n_states, bool)
    flags[terminal] = True
    return TabularEnv(next_state=np.zeros((n_states, 4), np.int64), reward=np.zeros((n_states, 4)),
                      agent_state=np.zeros(n_states, np.int64), terminal=flags, start=np.int64(0),
                      coords=np.zeros((n_states, 1), np.int64), dims=np.array([n_states]),
                      wrap=np.zeros(1, bool), pair=pairs_of(1, 4), features=NO_FEATURES)


def _model_value_iteration(ek, env, gamma, sweeps=500):
    """Eq. 4 iterated to its fixed point on the learner's own model; untried pairs keep their
    initial value (0 here)."""
    Q = np.zeros_like(ek.Q)
    for _ in range(sweeps):
        V = np.where(env.terminal, 0.0, Q.max(axis=1))
        for s in range(Q.shape[0]):
            for a in range(Q.shape[1]):
                n = ek.n_succ[s, a]
                if n:
                    succ, c = ek.succ[s, a, :n], ek.count[s, a, :n]
                    Q[s, a] = (ek.reward_sum[s, a, :n] + gamma * c * V[succ]).sum() / c.sum()
    return Q


GAMMA, THETA, BUDGET = 0.9, 1e-5, 200   # the production values (conf/learner/tabular.yaml)


def test_one_sweep_reaches_every_predecessor_of_a_tree():
    """A binary in-tree of 15 states (each internal state has two predecessors, its children)
    whose root leads to the goal. Every move is in the model before the goal's reward is
    first seen; then one sweep from the root must give every state gamma^depth, as value
    iteration on the model does, in exactly 15 backups (each state changes once). Backing up
    one predecessor per state would reach 4 of them."""
    n, goal = 15, 15
    env = _bare_env(n + 1, goal)
    ek = alg.new_env_knowledge(n + 1, 4, 0.0, alg.MODEL_BASED)
    for child in range(1, n):
        mb.model_add(ek, child, 0, (child - 1) // 2, 0.0, False)
    mb.model_add(ek, 0, 0, goal, 1.0, False)
    backups = mb.prioritized_sweep(env, ek, 0, GAMMA, BUDGET, THETA, mb.WEIGHT_PROBABILITY)
    assert backups == n
    depth = np.floor(np.log2(np.arange(n) + 1))
    assert np.allclose(ek.Q[:n, 0], GAMMA ** depth, rtol=1e-12)
    assert np.allclose(ek.Q, _model_value_iteration(ek, env, GAMMA), rtol=1e-12)


def _chain(n, reward, max_backups=BUDGET):
    """States 0 -> 1 -> ... -> n-1 -> goal (n); the goal's reward is seen last, and one sweep
    starts from n-1. Returns (backups, Q of action 0, the learner's knowledge)."""
    env = _bare_env(n + 1, n)
    ek = alg.new_env_knowledge(n + 1, 4, 0.0, alg.MODEL_BASED)
    for s in range(n - 1):
        mb.model_add(ek, s, 0, s + 1, 0.0, False)
    mb.model_add(ek, n - 1, 0, n, reward, False)
    backups = mb.prioritized_sweep(env, ek, n - 1, GAMMA, max_backups, THETA,
                                   mb.WEIGHT_PROBABILITY)
    return backups, ek.Q[:n, 0].copy(), ek, env


def test_the_sweep_stops_where_the_change_falls_to_theta():
    """Reward 1e-3 at the end of a chain of 60: the state j steps back changes by
    1e-3 * 0.9^j, and is queued (and backed up) only while its successor's change exceeds
    theta = 1e-5: 0.9^(j-1) > 0.01 holds up to j = 44 (0.9^43 = 0.0108, 0.9^44 = 0.0097).
    So 1 + 44 = 45 backups, and the 15 states further back keep their initial 0."""
    backups, q, _, _ = _chain(60, 1e-3)
    assert backups == 45
    j = np.arange(59, -1, -1)  # steps back from the last state
    assert np.allclose(q[j <= 44], 1e-3 * GAMMA ** j[j <= 44], rtol=1e-12)
    assert (q[j > 44] == 0).all()


def test_the_sweep_stops_at_its_budget_and_keeps_the_rest_queued():
    """Reward 1e5 at the end of a chain of 300: the state j steps back is reached while
    1e5 * 0.9^(j-1) > 1e-5, i.e. up to j = 219 (0.9^218 = 1.06e-10, 0.9^219 = 0.95e-10), 220
    states in all. One sweep stops at its budget of 200 backups with the 201st state still
    queued; the next sweep (from the last state, which no longer changes) goes on from it:
    1 + 20 backups, and the 80 states further back keep their initial 0."""
    backups, q, ek, env = _chain(300, 1e5)
    assert backups == BUDGET
    assert (q[300 - BUDGET:] > 0).all() and (q[:300 - BUDGET] == 0).all()
    assert ek.size[0] == 1 and ek.heap[0] == 300 - BUDGET - 1
    more = mb.prioritized_sweep(env, ek, 299, GAMMA, BUDGET, THETA, mb.WEIGHT_PROBABILITY)
    assert more == 1 + 20
    assert (ek.Q[80:300, 0] > 0).all() and (ek.Q[:80, 0] == 0).all()


@pytest.mark.parametrize("cap_values, popped", [(False, 7), (True, 4)])
def test_the_cap_counts_popped_states_or_q_values(cap_values, popped):
    """A chain of 10 whose every state also has a tried action 1 into the goal with reward -1
    (so a backed-up Q[s, 1] is -1, one never backed up keeps its initial 0); the last state's
    action 0 reaches the goal with reward 1. A cap of 7: counted in states, 7 states are
    backed up; counted in Q values, the first three popped states take 2 values each and the
    fourth only its action 0 (7 values): Q[6, 0] = 0.9^3 while Q[6, 1] stays 0."""
    n, goal = 10, 10
    env = _bare_env(n + 1, goal)
    ek = alg.new_env_knowledge(n + 1, 4, 0.0, alg.MODEL_BASED)
    for s in range(n):
        mb.model_add(ek, s, 0, s + 1 if s < n - 1 else goal, 0.0 if s < n - 1 else 1.0, False)
        mb.model_add(ek, s, 1, goal, -1.0, False)
    backups = mb.prioritized_sweep(env, ek, n - 1, GAMMA, 7, THETA, mb.WEIGHT_PROBABILITY,
                                   cap_values)
    assert backups == popped
    backed = np.arange(n - popped, n)
    assert np.allclose(ek.Q[backed, 0], GAMMA ** (n - 1 - backed), rtol=1e-12)
    assert (ek.Q[: n - popped, 0] == 0).all()
    expected_q1 = np.where(np.arange(n) >= n - (3 if cap_values else popped), -1.0, 0.0)
    assert ek.Q[:n, 1].tolist() == expected_q1.tolist()
    assert ek.size[0] == 1 and ek.heap[0] == n - popped - 1  # the next state back, queued


@pytest.mark.parametrize("matched, expected", [(0.0, 3), (5.0, 5), (4.5, 4)])
def test_the_matched_budget_spends_its_account_from_the_queue(matched, expected):
    """The model-based learner's update with the last move of the chain of 60 above (45
    backups to settle) and a sweep budget of 3 backups: 3 alone; with the compute-matched
    control's budget of 5 (or 4.5) backups a step, its account gains 5 - 3 = 2 (1.5), spent
    whole on the states still queued behind the sweep: 2 (1) more, the chain's next states
    back, and 0 (0.5) left in the account."""
    n = 60
    env = _bare_env(n + 1, n)
    ek = alg.new_env_knowledge(n + 1, 4, 0.0, alg.MODEL_BASED)
    for s in range(n - 1):
        mb.model_add(ek, s, 0, s + 1, 0.0, False)
    p = params("model_based", max_backups=3, matched_backups=matched, gamma=GAMMA,
               theta=THETA, ps_weight=mb.WEIGHT_PROBABILITY)
    assert mb.update(env, ek, p, n - 1, 0, n, 1e-3, True, -1) == expected
    assert (ek.Q[n - expected:n, 0] > 0).all() and (ek.Q[:n - expected, 0] == 0).all()
    assert ek.mb_credit[0] == (matched - expected if matched else 0.0)


def test_the_matched_budget_draws_tried_states_once_the_queue_is_empty():
    """One tried state, 0 -> the goal (reward 1): its sweep backs up 0 alone (no
    predecessors: the queue is then empty). A budget of 1.5 backups a step leaves 0.5 in the
    account after the first step, nothing spent; after the second, 1.0: one backup, of a state
    drawn among the tried ones, 0 (the only one), so its value stays 1 (its model is one
    transition). Two steps, 3 backups: the budget's 1.5 a step, exactly."""
    env = _bare_env(2, 1)
    ek = alg.new_env_knowledge(2, 4, 0.0, alg.MODEL_BASED)
    p = params("model_based", max_backups=200, matched_backups=1.5, gamma=GAMMA, theta=THETA,
               ps_weight=mb.WEIGHT_PROBABILITY)
    assert mb.update(env, ek, p, 0, 0, 1, 1.0, True, -1) == 1
    assert ek.mb_credit[0] == 0.5 and ek.size[0] == 0
    assert mb.update(env, ek, p, 0, 0, 1, 1.0, True, -1) == 2
    assert ek.mb_credit[0] == 0.0
    assert ek.mb_n_states[0] == 1 and ek.mb_states[0] == 0  # listed once, at its first try
    assert ek.Q[0, 0] == 1.0


@pytest.mark.parametrize("dv, weight, to_u, elsewhere, expected", [
    (1e-4, mb.WEIGHT_PROBABILITY, 1, 3, 2),   # 1e-4 * 1/4 = 2.5e-5 > theta: p backed up
    (3e-5, mb.WEIGHT_PROBABILITY, 1, 3, 1),   # 3e-5 * 1/4 = 7.5e-6 < theta: p not queued
    (3e-5, mb.WEIGHT_COUNT, 1, 3, 2),         # 3e-5 * 1 > theta
    (5e-6, mb.WEIGHT_COUNT, 3, 1, 1),         # 5e-6 * 3 = 1.5e-5 > theta, but dv < theta
])
@pytest.mark.parametrize("u_first", [True, False])
def test_predecessor_priority_weights_by_probability_or_count(dv, weight, to_u, elsewhere,
                                                              expected, u_first):
    """u has one predecessor p, which reached u ``to_u`` times and another state
    ``elsewhere`` times. u's value rises from 0 by dv; p is queued when dv > theta and
    dv * w > theta, w = P(u | p, a) or the count T[p, a, u]: a change within theta is never
    passed on, whatever the weight. Backups: u alone (1), or u and then p (2). ``u_first``:
    whether u or the other state is p's first successor (the weight is u's, wherever it is
    kept)."""
    u, p, other, goal = 0, 1, 2, 3
    env = _bare_env(4, goal)
    ek = alg.new_env_knowledge(4, 4, 0.0, alg.MODEL_BASED)
    for target, times in ((u, to_u), (other, elsewhere))[::1 if u_first else -1]:
        for _ in range(times):
            mb.model_add(ek, p, 0, target, 0.0, False)
    # u's value becomes dv: its one action reaches a state of value dv / gamma
    mb.model_add(ek, u, 0, other, 0.0, False)
    ek.Q[other, :] = dv / GAMMA
    assert mb.prioritized_sweep(env, ek, u, GAMMA, BUDGET, THETA, weight) == expected
    assert ek.size[0] == 0  # nothing left queued (p was backed up, or never queued)
    assert ek.Q[u, 0] == pytest.approx(dv, rel=1e-12)


def test_priority_queue_pops_in_priority_order():
    rng = np.random.default_rng(0)
    n = 200
    ek = alg.new_env_knowledge(n, 4, 0.0, alg.MODEL_BASED)
    best = {}
    for _ in range(1000):
        s, pr = int(rng.integers(n)), float(rng.random())
        mb.queue_raise(ek, s, pr)
        best[s] = max(best.get(s, 0.0), pr)
    popped = [mb.queue_pop(ek) for _ in range(ek.size[0])]
    assert sorted(popped) == sorted(best)
    assert [best[s] for s in popped] == sorted(best.values(), reverse=True)
    # emptied, down to the last state popped alone: nothing is left marked queued, and a
    # state queued again is popped again
    assert ek.size[0] == 0 and (ek.pos == -1).all()
    mb.queue_raise(ek, popped[-1], 0.5)
    assert ek.size[0] == 1 and mb.queue_pop(ek) == popped[-1] and ek.pos[popped[-1]] == -1


# --------------------------------------------- the tracking model and the predicted sweep
def test_the_latest_model_is_value_iteration_on_the_last_transitions():
    """The authors' tracking model: (0, a0) is seen going to 1 (reward 0), then to 2 (reward 3),
    then to 1 again (reward 1); (1, a0) -> goal with 2, (2, a0) -> goal with 8. The last
    transitions define the MDP: Q[1, 0] = 2, Q[2, 0] = 8, Q[0, 0] = 1 + 0.9 * 2 = 2.8 (counts
    would give (0 + 3 + 1) / 3 + 0.9 * (2 * 2 + 8) / 3 = 4.933...). Untried pairs start at 0."""
    goal = 3
    env = _bare_env(4, goal)
    for latest, q00 in ((True, 1 + GAMMA * 2), (False, 4 / 3 + GAMMA * (2 * 2 + 8) / 3)):
        ek = alg.new_env_knowledge(4, 4, 0.0, alg.MODEL_BASED)
        for s, s2, r in ((1, goal, 2.0), (2, goal, 8.0), (0, 1, 0.0), (0, 2, 3.0), (0, 1, 1.0)):
            mb.model_add(ek, s, 0, s2, r, latest)
            mb.prioritized_sweep(env, ek, s, GAMMA, BUDGET, 0.0, mb.WEIGHT_COUNT)
        assert ek.Q[1, 0] == 2.0 and ek.Q[2, 0] == 8.0
        assert abs(ek.Q[0, 0] - q00) < 1e-12, latest
        if latest:
            assert ek.count[0, 0, :ek.n_succ[0, 0]].tolist() == [1.0, 0.0]  # 2 is let go
            assert np.allclose(ek.Q, _model_value_iteration(ek, env, GAMMA))


def test_a_predicted_sweep_is_the_sweep_a_real_transition_starts():
    """Model-based L_e with predicted_update=sweep: a predicted transition must change the
    model, Q, the queue and the backup count exactly as the same transition would if real;
    with backup, only Q[s, a] changes. On the chain 0 -> ... -> 59 -> goal of
    test_the_sweep_stops_where_the_change_falls_to_theta, its last move (reward 1e-3) given to
    update_learner: 45 backups."""
    n = 60
    p = params("model_based", "prediction")
    assert p.predicted_sweep and p.theta == THETA  # the paper variant's reading
    results = []
    for real, sweep in ((True, True), (False, True), (False, False)):
        env = _bare_env(n + 1, n)
        ek = alg.new_env_knowledge(n + 1, 4, 0.0, alg.MODEL_BASED)
        for s in range(n - 1):
            mb.model_add(ek, s, 0, s + 1, 0.0, False)
        counters = np.zeros(alg.N_COUNTERS, np.int64)
        alg.update_learner(env, ek, p._replace(predicted_sweep=sweep), alg.MODEL_BASED,
                           n - 1, 0, n, 1e-3, real, -1, counters)
        results.append((ek.Q.copy(), ek.count.copy(), ek.size[0], counters[alg.BACKUPS]))
    (q_real, c_real, size_real, b_real), (q_pred, c_pred, size_pred, b_pred), \
        (q_one, c_one, _, b_one) = results
    assert np.array_equal(q_real, q_pred) and np.array_equal(c_real, c_pred)
    assert size_real == size_pred and b_real == b_pred == 45
    assert np.argwhere(q_one != 0.0).tolist() == [[n - 1, 0]] and b_one == 0
    assert np.array_equal(c_one, c_real)
