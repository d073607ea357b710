"""Invariants of Algorithm 1 (Section II), checked step by step, and the predictors it uses."""
import numpy as np
import pytest

from predtransfer.core import algorithm as alg
from predtransfer.envs.grid import env as grid
from predtransfer.learners import LEARNERS
from tests.helpers import FIGURE_LEARNERS, params


def _trained_agent(train_env, p, steps=20000):
    ak = alg.new_agent_knowledge(grid.N_AGENT_STATES * 4, 2, 10.0)
    ek = alg.new_env_knowledge(train_env.next_state.shape[0], 4, 10.0, p.learner)
    alg.run_task(train_env, ek, ak, p, steps, 1)
    return ak


@pytest.mark.parametrize("learner", FIGURE_LEARNERS)
def test_per_step_update_and_predicate_counts(train_env, test1, learner):
    """One real L_e update and at most |A| predicted ones a step, exactly |A| predicate
    evaluations, at most |A| predictions and one L_a training per step (the Python loop
    drives choose and learn through the step kernels, as the robot does: compiled for the
    learner, as the task kernel is). An on-policy learner's real update waits for the next
    action: it lands in the next step (into a terminal state, at once)."""
    p = params(learner, "prediction")
    ak = _trained_agent(train_env, p)
    ek = alg.new_env_knowledge(test1.next_state.shape[0], 4, 10.0, p.learner)
    act, observe, _ = alg.step_kernels_for(p)
    on_policy, waiting = LEARNERS[learner].ON_POLICY, False
    counters = np.zeros(alg.N_COUNTERS, np.int64)
    np.random.seed(0)
    s, n_actions, transferred = int(test1.start), 4, 0
    for t in range(3000):
        before = counters.copy()
        d = test1.agent_state[s]
        # the predicate's verdicts, from the counts before the step, vectorised over actions
        fires = (ak.T_a[test1.pair[d]] > p.t_a) & (ek.T_e[s] < p.t_e)
        T_e_before, T_a_before = ek.T_e[s].copy(), ak.T_a[test1.pair[d]].copy()
        a = act(test1, ek, ak, p, s, d, t, counters)
        s2, r = int(test1.next_state[s, a]), test1.reward[s, a]
        observe(test1, ek, ak, p, s, d, a, s2, s2, test1.agent_state[s2], r, counters)
        step = counters - before
        real = step[alg.ENV_UPDATES] - step[alg.PREDICTIONS]
        assert real == (waiting + test1.terminal[s2] if on_policy else 1)
        waiting = on_policy and not test1.terminal[s2]
        assert step[alg.PREDICATE_EVALS] == n_actions
        assert step[alg.PREDICTIONS] == fires.sum()
        assert step[alg.AGENT_TRAINING] == 1
        taken = np.arange(n_actions) == a   # the real experience of <s, a'> and of <d, a'>
        assert (ek.T_e[s] - T_e_before == taken).all()
        assert (ak.T_a[test1.pair[d]] - T_a_before == taken).all()
        # each real transition, and each predicted one with the sweep, starts a sweep of at
        # most max_backups backups; Q-learning does none
        sweeps = 1 + (step[alg.PREDICTIONS] if p.predicted_sweep else 0)
        assert step[alg.BACKUPS] <= (p.max_backups * sweeps if learner == "model_based" else 0)
        transferred += step[alg.PREDICTIONS]
        s = int(test1.start) if test1.terminal[s2] else int(s2)
    assert transferred > 0  # the predicate did fire: the test is not vacuous
    # every real transition updated L_e, but an on-policy learner's last (its a' never came)
    assert counters[alg.ENV_UPDATES] - counters[alg.PREDICTIONS] == 3000 - waiting


def test_perfect_predictor_predicts_the_real_transitions(test1):
    p = params("q_learning", "noisy_prediction", oracle=True, error_rate=0.0)
    ak = alg.new_agent_knowledge(grid.N_AGENT_STATES * 4, 2, 10.0)
    for s in range(test1.next_state.shape[0]):
        for a in range(4):
            s_hat, r_hat = alg.agent_centric_predict(test1, ak, p, alg.kernel_predictor(p), s, test1.agent_state[s], a)
            assert (s_hat, r_hat) == (test1.next_state[s, a], test1.reward[s, a])


def test_learned_predictor_is_right_where_it_has_experience(train_env, test1):
    """Grid transitions are a function of (d, a): after training, a well-experienced predictor
    predicts every test-map transition of those (d, a) exactly (rewards to within 1e-6)."""
    p = params("q_learning", "prediction")
    ak = _trained_agent(train_env, p, steps=200000)
    checked = 0
    for s in range(test1.next_state.shape[0]):
        d = test1.agent_state[s]
        for a in range(4):
            if ak.T_a[test1.pair[d, a]] < 100:
                continue
            s_hat, r_hat = alg.agent_centric_predict(test1, ak, p, alg.kernel_predictor(p), s, d, a)
            assert s_hat == test1.next_state[s, a]
            assert abs(r_hat - test1.reward[s, a]) < 1e-6
            checked += 1
    assert checked > 1000


def test_noisy_predictor_errs_at_its_rate(test1):
    p = params("q_learning", "noisy_prediction", oracle=True, error_rate=0.3)
    ak = alg.new_agent_knowledge(grid.N_AGENT_STATES * 4, 2, 10.0)
    np.random.seed(5)
    s = int(test1.start) + 1 + test1.dims[1]  # an interior open cell
    wrong = 0
    n = 20000
    for _ in range(n):
        s_hat, r_hat = alg.agent_centric_predict(test1, ak, p, alg.kernel_predictor(p), s, test1.agent_state[s], 3)
        if (s_hat, r_hat) != (test1.next_state[s, 3], test1.reward[s, 3]):
            wrong += 1
            assert -1.0 <= r_hat <= 0.0
            dy, dx = np.abs(test1.coords[s_hat] - test1.coords[s])
            assert dy <= 1 and dx <= 1
    assert abs(wrong / n - 0.3) < 0.015
