"""How predicted transitions stay in the model-based learner's counts (method.prediction.
predicted_counts, retract; learners/model_based.py), on scripted experience, by hand.

A corridor whose start's move right (to cell 8) training has seen three times: the paper's
predictor then predicts 1 - 0.8^3 = 0.49 of a cell, which rounds to no move, so each visit of
the start before its first real try adds a predicted "stay in 7" to the model."""
import numpy as np
import pytest

from predtransfer import jit
from predtransfer.core import algorithm as alg
from predtransfer.envs.grid import env as grid
from predtransfer.learners import predictor as pred
from tests.helpers import REWARDS, params

CORRIDOR = "######\n#S..G#\n######\n"  # s = y * 6 + x: the start is 7, right of it 8
S, RIGHT, REAL = 7, 3, 8


@jit.kernel
def _record(env, ak, s, d, a, s2, r, alpha, n):
    for _ in range(n):
        pred.train(env, ak, s, d, a, s2, r, alpha, False, False)


def _agent(**options):
    env = grid.compile_grid(grid.parse_map(CORRIDOR, "corridor"), REWARDS)
    p = params("model_based", "prediction", epsilon=0.0, **options)
    d = int(env.agent_state[S])
    ak = alg.new_agent_knowledge(env.pair.size, 2, 10.0)
    _record(env, ak, S, d, RIGHT, REAL, -0.01, p.predictor_alpha, 3)
    ek = alg.new_env_knowledge(env.next_state.shape[0], 4, 10.0, p.learner)
    act, observe, prediction_for = alg.step_kernels_for(p)
    counters = np.zeros(alg.N_COUNTERS, np.int64)
    assert prediction_for(env, ek, ak, p, S, d, RIGHT, 0)[:2] == (True, S)  # "no move"

    def visit():
        act(env, ek, ak, p, S, d, 0, counters)

    def real():
        observe(env, ek, ak, p, S, d, RIGHT, REAL, REAL, int(env.agent_state[REAL]), -0.01,
                counters)

    def count(s2):  # the model's count of s2 after (S, RIGHT)
        k = list(ek.succ[S, RIGHT, :ek.n_succ[S, RIGHT]]).index(s2)
        return ek.count[S, RIGHT, k]
    return ek, visit, real, count


@pytest.mark.parametrize("k", range(1, 11))
def test_k_visits_leave_k_predicted_counts_or_one(k):
    """Every visit adds one (the paper's way); ``once`` keeps one, whatever k."""
    for once, expected in ((False, k), (True, 1)):
        ek, visit, _, count = _agent(predicted_once=once)
        for _ in range(k):
            visit()
        assert ek.total[S, RIGHT] == expected == count(S)
        assert ek.pred_count[S, RIGHT].sum() == (1 if once else 0)  # kept apart only if read


def test_after_the_first_real_try_the_predictions_weigh_k_once_one_or_retracted_none():
    """Five visits, then the real try to 8: the model's P(8 | 7, right) is 1/6 (every visit),
    1/2 (once) and 1 (retract, with either), and with retraction Q[7, right] is eq. 4 on the
    real transition alone: -0.01 + 0.9 x 10 (8 untried: its initial 10)."""
    for options, p_real in (({}, 1 / 6), ({"predicted_once": True}, 1 / 2),
                            ({"retract_predicted": True}, 1.0),
                            ({"predicted_once": True, "retract_predicted": True}, 1.0)):
        ek, visit, real, count = _agent(**options)
        for _ in range(5):
            visit()
        real()
        assert count(REAL) / ek.total[S, RIGHT] == pytest.approx(p_real), options
        if p_real == 1.0:
            assert count(S) == 0.0 and ek.total[S, RIGHT] == 1.0
            assert ek.pred_count[S, RIGHT].sum() == 0.0
            assert ek.Q[S, RIGHT] == pytest.approx(-0.01 + 0.9 * 10.0)
