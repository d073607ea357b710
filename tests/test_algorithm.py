"""Invariants of Algorithm 1 (Section II), checked step by step."""
import numpy as np
import pytest

from predtransfer import algorithm as alg
from predtransfer.envs import grid
from predtransfer.methods import AUTHORS_CODE, LITERAL, NOVEL, knowledge_transfer_predicate

from conftest import params


def _trained_agent(train_env, p, steps=20000):
    ak = alg.new_agent_knowledge(grid.N_AGENT_STATES * 4, 2, 10.0)
    ek = alg.new_env_knowledge(train_env.next_state.shape[0], 4, 10.0, p.learner)
    alg.run_task(train_env, ek, ak, p, steps, 1)
    return ak


@pytest.mark.parametrize("learner", ["q_learning", "model_based"])
def test_per_step_update_and_predicate_counts(train_env, test1, learner):
    """At most 1 + |A| L_e updates, exactly |A| predicate evaluations, at most |A| predictions
    and one L_a training per step (the Python loop drives the same two kernels)."""
    p = params(learner, "prediction")
    ak = _trained_agent(train_env, p)
    ek = alg.new_env_knowledge(test1.next_state.shape[0], 4, 10.0, p.learner)
    counters = np.zeros(alg.N_COUNTERS, np.int64)
    np.random.seed(0)
    s, n_actions, transferred = int(test1.start), 4, 0
    for t in range(3000):
        before = counters.copy()
        d = test1.agent_state[s]
        # the predicate's verdicts, from the counts before the step, vectorised over actions
        fires = (ak.T_a[test1.pair[d]] > p.t_a) & (ek.T_e[s] < p.t_e)
        T_e_before, T_a_before = ek.T_e[s].copy(), ak.T_a[test1.pair[d]].copy()
        a = alg.choose(test1, ek, ak, p, p.learner, p.method, alg.kernel_predictor(p), False, s,
                       d, t, counters)
        s2, r = test1.next_state[s, a], test1.reward[s, a]
        alg.learn(test1, ek, ak, p, p.learner, p.method, alg.kernel_predictor(p), False, False, 0.0, s, d, a, s2, s2, test1.agent_state[s2],
                  r, counters)
        step = counters - before
        assert 1 <= step[alg.ENV_UPDATES] <= 1 + n_actions
        assert step[alg.PREDICATE_EVALS] == n_actions
        assert step[alg.PREDICTIONS] == fires.sum() == step[alg.ENV_UPDATES] - 1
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


# The knowledge transfer predicate at its exact boundaries, for t_a = 5, t_e = 10. Expected
# values written out by hand from each reading's rule (methods.py):
#   novel: T_a > t_a and T_e < t_e;  literal (eq. 3 as printed): T_a > t_a and T_e > t_e;
#   authors_code (LinearEgoAlloValue.cs:200-207): t >= 10, T_a >= 1, and their count of visits
#   to s, which includes the present arrival (visits before it + 1), <= t_e; so with 9 earlier
#   visits theirs is 10 <= 10 (fires), with 10 it is 11 (does not).
T_A, T_E = 5, 10
#                 T_e (or visits) = 9      10     11
NOVEL_TABLE = {4: (False, False, False),
               5: (False, False, False),
               6: (True, False, False)}
LITERAL_TABLE = {4: (False, False, False),
                 5: (False, False, False),
                 6: (False, False, True)}
AUTHORS_TABLE = {0: (False, False, False),     # T_a = 0: never experienced
                 1: (True, False, False),
                 2: (True, False, False)}


@pytest.mark.parametrize("kind, table", [(NOVEL, NOVEL_TABLE), (LITERAL, LITERAL_TABLE)])
def test_predicate_boundaries(kind, table):
    for T_a, row in table.items():
        for T_e, expected in zip((T_E - 1, T_E, T_E + 1), row):
            # visits and t play no part in these readings: extreme values change nothing
            for visits, t in ((0, 0), (10 ** 6, 10 ** 6)):
                got = knowledge_transfer_predicate(kind, T_a, T_e, visits, t, T_A, T_E)
                assert got is expected, (T_a, T_e, visits, t)


def test_authors_code_predicate_boundaries():
    for T_a, row in AUTHORS_TABLE.items():
        for visits, expected in zip((T_E - 1, T_E, T_E + 1), row):
            for T_e in (0, 10 ** 6):  # T_e plays no part in this reading
                assert knowledge_transfer_predicate(AUTHORS_CODE, T_a, T_e, visits, 10, T_A,
                                                    T_E) is expected
                # quiet for the first 10 steps of a task (t = 0..9)
                assert knowledge_transfer_predicate(AUTHORS_CODE, T_a, T_e, visits, 9, T_A,
                                                    T_E) is False


def test_predictions_are_clipped_to_the_space_and_wrap_round_headings():
    """The robot's state space (15 x 15 cells, 8 headings; index (x * 15 + y) * 8 + heading).
    From the corner cell (0, 14) facing bin 7, a predicted change of (-2, +3, +2) clips x to 0
    and y to 14 and wraps the heading to 1: state (0 * 15 + 14) * 8 + 1 = 113. A change of
    (+3, -3, -9) from (13, 1, 0) gives (14, 0, 7): (14 * 15 + 0) * 8 + 7 = 1687."""
    from predtransfer.envs import robot
    from predtransfer.learners import predictor
    env = robot.Discretisation((0.0, 0.0, 4.0, 4.0)).tabular_env()
    ak = alg.new_agent_knowledge(env.pair.size, 3, 0.0)
    d, a = 5, 2
    for start, change, expected in (((0, 14, 7), (-2, 3, 2), 113),
                                    ((13, 1, 0), (3, -3, -9), 1687)):
        s = (start[0] * 15 + start[1]) * 8 + start[2]
        ak.delta[env.pair[d, a]] = change
        ak.r_hat[env.pair[d, a]] = -0.5
        assert predictor.predict(env, ak, s, d, a) == (expected, -0.5)
