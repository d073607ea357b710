"""Prediction as a prior (method.prediction.prior=pseudo_counts; learners/: prior), on scripted
experience, by hand.

A corridor whose start's move right training has seen four times: three times to the next
cell (8, reward -0.01) and once, say mis-sensed, as no move (7, reward -0.5). The prior is that
distribution; eq. 4 on its pseudo-counts, then on them and one real transition, is computed
here from the numbers alone."""
import numpy as np
import pytest

from predtransfer import jit
from predtransfer.core import algorithm as alg
from predtransfer.envs.grid import env as grid
from predtransfer.learners import predictor as pred
from tests.helpers import REWARDS, make_cfg, params

CORRIDOR = "######\n#S..G#\n######\n"  # s = y * 6 + x: the start is 7, right of it 8
S, RIGHT, MOVED = 7, 3, 8
GAMMA, Q0, KAPPA = 0.9, 10.0, 0.1
# (next state, reward, times seen in training)
SEEN = ((MOVED, -0.01, 3), (S, -0.5, 1))


@jit.kernel
def _record(env, ak, s, d, a, s2, r, alpha, n):
    """Training under the prior, as Algorithm 1's learn records it."""
    for _ in range(n):
        pred.train(env, ak, s, d, a, s2, r, alpha, False, False)
        pred.record_outcome(ak, env.pair[d, a], r)
        pred.record_reward(ak, env.pair[d, a], r)


def _agent(learner="model_based", **options):
    env = grid.compile_grid(grid.parse_map(CORRIDOR, "corridor"), REWARDS)
    p = params(learner, "prediction", epsilon=0.0, prior=True, prior_kappa=KAPPA, t_e=1,
               **options)
    d = int(env.agent_state[S])
    ak = alg.new_agent_knowledge(env.pair.size, 2, Q0)
    for s2, r, n in SEEN:
        _record(env, ak, S, d, RIGHT, s2, r, p.predictor_alpha, n)
    ek = alg.new_env_knowledge(env.next_state.shape[0], 4, Q0, p.learner)
    act, observe, _ = alg.step_kernels_for(p)
    counters = np.zeros(alg.N_COUNTERS, np.int64)

    def visit():
        act(env, ek, ak, p, S, d, 0, counters)

    def real():  # the real try: the move right, as training mostly saw it
        observe(env, ek, ak, p, S, d, RIGHT, MOVED, MOVED, int(env.agent_state[MOVED]), -0.01,
                counters)

    def count(s2):  # the model's count of s2 after (S, RIGHT)
        k = list(ek.succ[S, RIGHT, :ek.n_succ[S, RIGHT]]).index(s2)
        return ek.count[S, RIGHT, k]
    return ek, visit, real, count, counters


# eq. 4 by hand: every other state and action untried, so V = Q0 everywhere Q[7, right] reads
PRIOR_Q = (0.75 * (-0.01 + GAMMA * Q0) + 0.25 * (-0.5 + GAMMA * Q0))  # 8.8675
# one real move (count 1) beside the pseudo-counts 0.075 (moved) and 0.025 (no move)
AFTER_REAL_Q = ((1.0 + 0.075) * (-0.01 + GAMMA * Q0) + 0.025 * (-0.5 + GAMMA * Q0)) / 1.1


@pytest.mark.parametrize("visits", [1, 2, 5])
def test_the_prior_is_the_outcome_distribution_of_strength_kappa_however_often_visited(visits):
    ek, visit, _, count, counters = _agent()
    for _ in range(visits):
        visit()
    assert count(MOVED) == pytest.approx(KAPPA * 3 / 4)
    assert count(S) == pytest.approx(KAPPA * 1 / 4)
    assert ek.total[S, RIGHT] == pytest.approx(KAPPA)  # replaced at each visit, not added
    assert ek.Q[S, RIGHT] == pytest.approx(PRIOR_Q)
    assert counters[alg.PREDICTIONS] == visits  # one prediction a visit: right's pair alone
    assert counters[alg.PREDICTIONS_RIGHT] == visits  # its most frequent outcome is the truth


def test_one_real_transition_outweighs_the_prior_and_ends_it():
    """After the real move, P(8 | 7, right) = 1.075 / 1.1 (the prior keeps 1 / 11 of the
    weight), and a later visit predicts nothing (t_e = 1)."""
    ek, visit, real, count, counters = _agent()
    visit()
    real()
    assert count(MOVED) / ek.total[S, RIGHT] == pytest.approx(1.075 / 1.1)
    assert ek.Q[S, RIGHT] == pytest.approx(AFTER_REAL_Q)
    visit()
    assert counters[alg.PREDICTIONS] == 1 and ek.total[S, RIGHT] == pytest.approx(1.1)


@pytest.mark.parametrize("options", [{"retract_predicted": True}, {"model_latest": True}])
def test_retracted_or_under_the_latest_model_the_real_transition_alone_stays(options):
    """Exactly: the prior's pseudo-counts come out to zero, and Q[7, right] is eq. 4 on the one
    real transition, -0.01 + 0.9 x 10."""
    ek, visit, real, count, _ = _agent(**options)
    visit()
    real()
    assert count(S) == 0.0 and count(MOVED) == 1.0 and ek.total[S, RIGHT] == 1.0
    assert ek.Q[S, RIGHT] == pytest.approx(-0.01 + GAMMA * Q0)


def test_q_learning_takes_the_most_frequent_outcome_and_the_median_reward_once():
    """Q-learning's one predicted update: to 8 (seen 3 of 4 times) with the median reward
    -0.01 (the mis-sensed -0.5 moves it not at all): Q = 10 + 0.2 (-0.01 + 9 - 10); after
    the real try, visits predict no more."""
    ek, visit, real, _, counters = _agent("q_learning")
    visit()
    assert ek.Q[S, RIGHT] == pytest.approx(Q0 + 0.2 * (-0.01 + GAMMA * Q0 - Q0))
    real()
    q = ek.Q[S, RIGHT]
    visit()
    assert ek.Q[S, RIGHT] == q and counters[alg.PREDICTIONS] == 1


def test_q_learning_s_median_reward_passes_over_mis_sensed_rewards_of_the_true_outcome():
    """A mis-sensed reward recorded with the true outcome (the move right, -0.7 once beside
    -0.01 three times) shifts that outcome's mean to -0.1825, not the median: Q-learning's
    update reads -0.01."""
    env = grid.compile_grid(grid.parse_map(CORRIDOR, "corridor"), REWARDS)
    p = params("q_learning", "prediction", epsilon=0.0, prior=True, prior_kappa=KAPPA, t_e=1)
    d = int(env.agent_state[S])
    ak = alg.new_agent_knowledge(env.pair.size, 2, Q0)
    for r in (-0.01, -0.7, -0.01, -0.01):
        _record(env, ak, S, d, RIGHT, MOVED, r, p.predictor_alpha, 1)
    ek = alg.new_env_knowledge(env.next_state.shape[0], 4, Q0, p.learner)
    act, _, prediction_for = alg.step_kernels_for(p)
    assert prediction_for(env, ek, ak, p, S, d, RIGHT, 0) == (True, MOVED, -0.01)
    act(env, ek, ak, p, S, d, 0, np.zeros(alg.N_COUNTERS, np.int64))
    assert ek.Q[S, RIGHT] == pytest.approx(Q0 + 0.2 * (-0.01 + GAMMA * Q0 - Q0))


@jit.kernel
def _median(ak, rewards):
    for r in rewards:
        ak.rew_samples[0, ak.rew_n[0] % pred.REWARD_SAMPLES] = r
        ak.rew_n[0] += 1
    return pred.reward_median(ak, 0)


@pytest.mark.parametrize("rewards, median", [
    ([-0.5, -0.01, -0.01, -0.01], -0.01),
    ([-0.01, -0.5], -0.5),                                  # an even count: the lower one
    ([3.0, 1.0, 2.0], 2.0),
    # 20 rewards: the window holds the last 15, 0..14 (the first five, 100s, are gone)
    ([100.0] * 5 + [float(k) for k in range(15)], 7.0),
    ([], 0.0),                                              # none: the predictor's estimate
])
def test_the_reward_median_is_the_lower_median_of_the_last_samples(rewards, median):
    ak = alg.new_agent_knowledge(1, 2, 0.0)
    assert pred.REWARD_SAMPLES == 15
    assert _median(ak, np.array(rewards, float)) == median


@jit.kernel
def _mode(ak, counts):
    for k in range(counts.shape[0]):
        ak.prior_s[k], ak.prior_c[k] = 100 + k, counts[k]
    return pred.prior_mode(ak, counts.shape[0])


@pytest.mark.parametrize("counts, mode", [([1, 3], 101), ([3, 1], 100), ([2, 2], 100),
                                          ([1, 2, 2], 101), ([5], 100)])
def test_the_prior_s_point_state_is_its_most_frequent_outcome_the_first_of_ties(counts, mode):
    ak = alg.new_agent_knowledge(1, 2, 0.0)
    assert _mode(ak, np.array(counts, float)) == mode


def test_the_config_sets_t_e_to_one_and_kappa_for_every_learner():
    """method.prediction.prior=pseudo_counts alone: t_e 1 (Q-learning's 1000 is not read) and
    the model-based learner's kappa from method.prediction.kappa; without it no run reads
    kappa (its id unchanged)."""
    from predtransfer.run.conditions import conditions
    for prior, expect in (("pseudo_counts", True), ("none", False)):
        cfg = make_cfg(["figure.methods=[prediction]", "figure.learners=[q_learning,model_based]",
                        f"method.prediction.prior={prior}", "method.prediction.kappa=0.3"])
        by_learner = {c["learner"]: c["params"] for c in conditions(cfg)
                      if c["method"] == "prediction"}
        for learner, p in by_learner.items():
            assert p["prior"] is expect
            assert p["t_e"] == (1 if expect else {"q_learning": 1000, "model_based": 1}[learner])
        assert by_learner["model_based"]["prior_kappa"] == (0.3 if expect else 0.0)
        assert by_learner["q_learning"]["prior_kappa"] == 0.0
