"""The confident predicate in the kernels: when it fires, what it checks, what the
model-based learner forgets (hand-derived, on scripted experience)."""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from predtransfer import jit
from predtransfer.core import algorithm as alg
from predtransfer.core import predicates as cf
from predtransfer.core.predicates import CONFIDENT, KWIK, NOVEL
from predtransfer.envs.grid import env as grid
from predtransfer.envs.minigrid import env as mg
from predtransfer.learners import predictor as pred
from tests.helpers import REWARDS, params
from tests.integration.test_reference import NOISE, TEST, TRAIN


def test_the_kernel_predicate_fires_from_the_13th_unanimous_sample():
    """MiniGrid's front reading has N = 4 x 3 = 12 agent-centric pairs: with delta = 0.05 a
    pair whose outcomes agree is trusted from its 13th sample on (by hand above), and then
    predicts that outcome; a 13th sample that disagrees keeps it untrusted (12/13 - margin)."""
    env = mg.compile_layout(mg.load_layout("MiniGrid-DistShift1-v0", 0), "nodeath", REWARDS,
                            "front", "ego")
    assert env.pair.size == 12
    p = params("q_learning", "prediction", predicate=CONFIDENT, conf_delta=0.05,
               val_epsilon=0.05)
    _, _, prediction_for = alg.step_kernels_for(p)

    @jit.kernel
    def observe(env, ak, p, s, d, a, s2, r):
        slot = pred.train(env, ak, s, d, a, s2, r, 0.1, False, True)
        cf.update_known(ak, p, env.pair[d, a], -1, slot, cf.union_log(12, 0.05))

    s = mg.state_index(env.dims, 0, 1, 1, 0)
    d, a = int(env.agent_state[s]), mg.FORWARD
    s2 = int(env.next_state[s, a])
    ek = alg.new_env_knowledge(env.next_state.shape[0], mg.N_ACTIONS, 0.0, p.learner)
    for agree in (True, False):
        ak = alg.new_agent_knowledge(env.pair.size, 4, 0.0)
        for n in range(1, 14):
            last = n == 13 and not agree
            observe(env, ak, p, s, d, a, s if last else s2, -0.01)
            fired, s_hat, r_hat = prediction_for(env, ek, ak, p, s, d, a, 0)
            assert fired == (agree and n >= 13), (agree, n)
        if agree:
            assert s_hat == s2 and np.isclose(r_hat, -0.01)


def test_the_model_based_learner_forgets_predictions_at_the_first_real_try():
    """Under the confident predicate, once <s, a> has been tried its model holds only real
    transitions (counts sum to T_e[s, a]); under the novel one the predictions stay in it.
    (Fig. 6's 10% random predictions; the checks themselves are compared with the reference
    agent's in test_reference.py.)"""
    train, test = (grid.compile_grid(grid.parse_map(m, n), REWARDS) for m, n in
                   ((TRAIN, "train"), (TEST, "test")))
    for predicate in (CONFIDENT, NOVEL):
        p = params("model_based", "prediction", predicate=predicate, conf_delta=0.05,
                   val_epsilon=0.05)
        ak = alg.new_agent_knowledge(train.pair.size, 2, 10.0)
        ek = alg.new_env_knowledge(train.next_state.shape[0], 4, 10.0, p.learner)
        alg.run_task(train, ek, ak, p, 20000, 1)
        q = p._replace(**NOISE, error_rate=0.1)
        ek = alg.new_env_knowledge(test.next_state.shape[0], 4, 10.0, q.learner)
        _, counters = alg.run_task(test, ek, ak, q, 20000, 2)
        tried = ek.T_e > 0
        model = ek.total[tried]
        assert counters[alg.PREDICTIONS] > 0
        if predicate == CONFIDENT:
            assert np.array_equal(model, ek.T_e[tried].astype(float))
            assert ak.val_n.sum() > 0  # first tries checked predictions
        else:
            assert (model > ek.T_e[tried]).any()


# --------------------------------------------------------- validation and retraction by hand
CORRIDOR = "######\n#S..G#\n######\n"  # s = y * 6 + x: the start is 7, right of it 8


RIGHT = 3  # grid.ACTIONS[3] = (1, 0)


def _corridor_agent(learner, **kw):
    """A corridor whose start's move right is known to its pair (200 unanimous samples: far
    past the bound), with the step kernels bound to it: ``c.choose()`` is Algorithm 1's choice
    in s (which uses the predictions), ``c.real(s2)`` a real try of (s, a) that went to s2,
    ``c.fires()`` whether the predicate holds for (s, a)."""
    env = grid.compile_grid(grid.parse_map(CORRIDOR, "corridor"), REWARDS)
    s, a = 7, RIGHT
    d = int(env.agent_state[s])
    assert int(env.next_state[s, a]) == 8
    p = params(learner, "prediction", predicate=CONFIDENT, conf_delta=0.05, val_epsilon=0.05,
               epsilon=0.0, **kw)

    @jit.kernel
    def record(env, ak, p, s, d, a, s2, r, n):
        for _ in range(n):
            slot = pred.train(env, ak, s, d, a, s2, r, 0.2, False, True)
            cf.update_known(ak, p, env.pair[d, a], -1, slot,
                            cf.union_log(ak.T_a.shape[0], 0.05))

    ak = alg.new_agent_knowledge(env.pair.size, 2, 10.0)
    record(env, ak, p, s, d, a, 8, -0.01, 200)
    ek = alg.new_env_knowledge(env.next_state.shape[0], 4, 10.0, p.learner)
    act, observe, prediction_for = alg.step_kernels_for(p)
    counters = np.zeros(alg.N_COUNTERS, np.int64)
    return SimpleNamespace(
        ak=ak, ek=ek, s=s, a=a, i=int(env.pair[d, a]),
        fires=lambda: prediction_for(env, ek, ak, p, s, d, a, 0)[0],
        choose=lambda: act(env, ek, ak, p, s, d, 0, counters),
        real=lambda s2: observe(env, ek, ak, p, s, d, a, s2, s2, int(env.agent_state[s2]),
                                -0.01, counters))


def test_q_learning_checks_each_used_prediction_and_a_wrong_one_in_two_distrusts_the_pair():
    """By hand: a check per real try that follows a used prediction (Q-learning goes on
    predicting until t_e = 1000 tries); 0 wrong of 1 keeps the pair (Wilson lower 0); a try
    with no prediction since the last is not a check; 1 wrong of 2 has Wilson lower
    (0.5 + z^2/4 - z sqrt(1/8 + z^2/16)) / (1 + z^2/2) = 0.0945 > 0.05: no longer trusted."""
    z2 = cf.Z95 ** 2
    assert (0.5 + z2 / 4 - cf.Z95 * math.sqrt(1 / 8 + z2 / 16)) / (1 + z2 / 2) \
        == pytest.approx(0.0945, abs=1e-4)
    c = _corridor_agent("q_learning")
    assert c.fires()
    c.choose()
    assert c.ek.pred_s[c.s, c.a] == 8
    c.real(8)
    assert (c.ak.val_n[c.i], c.ak.val_err[c.i], c.ek.pred_s[c.s, c.a]) == (1, 0, -1)
    assert c.fires()
    c.real(8)  # no prediction used since the last try: no check
    assert (c.ak.val_n[c.i], c.ak.val_err[c.i]) == (1, 0)
    c.choose()
    c.real(c.s)  # the world did something else than predicted (the agent stayed)
    assert (c.ak.val_n[c.i], c.ak.val_err[c.i]) == (2, 1)
    assert not c.fires()
    assert c.ak.val_n.sum() == 2  # no other pair was checked
    for _ in range(30):  # distrusted for good: nothing predicted, so nothing checked again
        c.choose()
        c.real(8)
    assert not c.fires() and c.ak.val_n[c.i] == 2 and c.ek.pred_s[c.s, c.a] == -1


def test_the_model_based_learner_drops_the_predicted_transition_at_the_first_real_try():
    """By hand: Algorithm 1's choice in s puts the predicted <7, right, 8> in the model
    (weight 1); the first real try, which went to 9 instead (a made-up world), leaves the
    model with that real transition alone: successor 8 weighs 0, 9 weighs 1, total 1; then
    <s, a> is no longer novel (t_e = 1) and nothing more is predicted for it."""
    c = _corridor_agent("model_based")
    ek, s, a = c.ek, c.s, c.a

    def weights():
        return {int(ek.succ[s, a, k]): ek.count[s, a, k] for k in range(ek.n_succ[s, a])}
    assert c.fires()
    c.choose()
    assert weights() == {8: 1.0} and ek.total[s, a] == 1.0
    c.real(9)
    assert weights() == {8: 0.0, 9: 1.0} and ek.total[s, a] == 1.0
    assert (c.ak.val_n[c.i], c.ak.val_err[c.i]) == (1, 1)
    assert not c.fires()


# ------------------------------------------------------------------- the kwik known-ness
def test_kwik_known_ness_through_a_scripted_sequence_with_contradictions():
    """n_known = 2, delta = 0.05, outcomes of the corridor's <start, right> fed to Algorithm
    1's learn: A (moved to 8) or B (stayed, 7). By hand, P(X >= m | Bin(n, 1/2)) < 0.025 after
    a contradiction: (m, n) = (7, 8): 9/256 = 0.035, no; (8, 9): 10/512 = 0.0195, yes;
    (8, 10): 56/1024 = 0.055, no; (9, 11): 67/2048 = 0.033, no; (10, 12): 79/4096 = 0.019, yes.
    The sequence A A B A A A A A A B A A: known after 2 A; unknown at the first B (a
    contradiction); known again at outcome 9 (8 A of 9); unknown at the second B; known at 12."""
    env = grid.compile_grid(grid.parse_map(CORRIDOR, "corridor"), REWARDS)
    s, a = 7, RIGHT
    d = int(env.agent_state[s])
    p = params("q_learning", "prediction", predicate=CONFIDENT, conf_delta=0.05,
               knownness=KWIK, n_known=2)
    _, observe, prediction_for = alg.step_kernels_for(p)
    ak = alg.new_agent_knowledge(env.pair.size, 2, 10.0)
    ek = alg.new_env_knowledge(env.next_state.shape[0], 4, 10.0, p.learner)
    counters = np.zeros(alg.N_COUNTERS, np.int64)
    i = int(env.pair[d, a])
    known, contradicted = [], []
    for s2 in (8, 8, 7, 8, 8, 8, 8, 8, 8, 7, 8, 8):
        observe(env, ek, ak, p, s, d, a, s2, s2, int(env.agent_state[s2]), -0.01, counters)
        known.append(bool(prediction_for(env, ek, ak, p, s, d, a, 0)[0]))
        contradicted.append(int(ak.contradictions[i]))
    T, F = True, False
    assert known == [F, T, F, F, F, F, F, F, T, F, F, T]
    assert contradicted == [0, 0, 1, 1, 1, 1, 1, 1, 1, 2, 2, 2]
    assert ak.known[i] == 0  # the mode is A, the first outcome's slot
    assert ak.contradictions.sum() == 2  # no other pair


@pytest.mark.parametrize("right_before, trusted", [(0, False), (7, False), (8, True)])
def test_kwik_validation_distrusts_a_wrong_check_unless_the_right_ones_are_a_majority(
        right_before, trusted):
    """By hand: a wrong check after r right ones leaves r right of r + 1, trusted only if
    P(X >= r | Bin(r + 1, 1/2)) = (r + 2) / 2^(r + 1) < delta / 2 = 0.025: r = 7, 9/256 = 0.035
    (distrusted); r = 8, 10/512 = 0.0195 (trusted). validation_epsilon (0.05 here) is not read:
    by the Wilson bound 1 wrong of 8 would keep the pair (0.022 < 0.05). The wrong outcome
    itself does not make the pair unknown: 200 of 201 show its mode."""
    assert cf.wilson_lower(1, 8, cf.Z95) < 0.05
    c = _corridor_agent("q_learning", knownness=KWIK, n_known=1)
    for _ in range(right_before):
        c.choose()
        c.real(8)
    c.choose()
    c.real(c.s)  # wrong: the agent stayed
    assert (c.ak.val_n[c.i], c.ak.val_err[c.i]) == (right_before + 1, 1)
    assert c.ak.contradictions[c.i] == 1 and c.ak.known[c.i] == 0
    assert c.fires() == trusted
