"""The confident predicate's bounds (predtransfer/confidence.py) against hand-derived values."""
import math

import pytest
from scipy.stats import binomtest

from predtransfer import confidence as cf


def test_unanimous_pairs_need_13_samples_for_12_pairs_at_delta_5_percent():
    """By hand: 1 - sqrt(ln(480) / (2 n)) > 1/2 <=> n > 2 ln 480 = 12.35."""
    assert 2 * math.log(480) == pytest.approx(12.347, abs=1e-3)
    union = cf.union_log(12, 0.05)
    assert union == pytest.approx(math.log(480))
    assert not cf.knows(12, 12, union)
    assert cf.knows(13, 13, union)
    assert cf.samples_to_know(1.0, 12, 0.05) == 13


@pytest.mark.parametrize("share,n_pairs,delta", [(1.0, 256, 0.05), (0.9, 12, 0.05),
                                                  (0.75, 1024, 0.01), (0.6, 64, 0.1)])
def test_the_count_threshold_is_the_formula_solved_for_n(share, n_pairs, delta):
    """knows() switches at exactly samples_to_know(), for a mode of that share (m = share n,
    checked where share n is whole)."""
    n = cf.samples_to_know(share, n_pairs, delta)
    bound = math.log(2 * n_pairs / delta) / (2 * (share - 0.5) ** 2)
    assert n - 1 <= bound < n
    assert share - cf.mode_margin(n, n_pairs, delta) > 0.5
    assert share - cf.mode_margin(n - 1, n_pairs, delta) <= 0.5
    # the kernel's square-free form agrees (m = share n rounded: whole where it matters)
    union = cf.union_log(n_pairs, delta)
    assert cf.knows(math.ceil(share * n), n, union)
    assert not cf.knows(math.floor(share * (n - 1)), n - 1, union)


def test_a_split_pair_never_knows():
    for n in (1, 10, 10_000):
        assert not cf.knows(n // 2, n, cf.union_log(12, 0.05))
    assert not cf.knows(0, 0, cf.union_log(12, 0.05))
    with pytest.raises(ValueError):
        cf.samples_to_know(0.5, 12, 0.05)


@pytest.mark.parametrize("errors,n", [(0, 5), (1, 10), (3, 20), (10, 10), (7, 50)])
def test_wilson_lower_bound_equals_scipys(errors, n):
    """scipy's binomtest(...).proportion_ci(method='wilson') is the independent oracle."""
    expected = binomtest(errors, n).proportion_ci(0.95, method="wilson").low
    assert cf.wilson_lower(errors, n, cf.Z95) == pytest.approx(expected, abs=1e-12)


def test_wilson_by_hand_and_at_the_edges():
    """0 errors in n: the lower end is exactly 0; 1 in 1: 1 / (1 + z^2) = 0.2065."""
    assert cf.wilson_lower(0, 7, cf.Z95) == pytest.approx(0.0, abs=1e-15)
    assert cf.wilson_lower(1, 1, cf.Z95) == pytest.approx(1 / (1 + cf.Z95 ** 2))
    assert cf.wilson_lower(0, 0, cf.Z95) == 0.0


def test_the_kernel_predicate_fires_from_the_13th_unanimous_sample():
    """MiniGrid's front reading has N = 4 x 3 = 12 agent-centric pairs: with delta = 0.05 a
    pair whose outcomes agree is trusted from its 13th sample on (by hand above), and then
    predicts that outcome; a 13th sample that disagrees keeps it untrusted (12/13 - margin)."""
    import numpy as np
    from predtransfer import algorithm as alg, jit
    from predtransfer.envs import minigrid as mg
    from predtransfer.learners import predictor as pred
    from predtransfer.methods import CONFIDENT
    from conftest import REWARDS, params

    env = mg.compile_layout(mg.load_layout("MiniGrid-DistShift1-v0", 0), "nodeath", REWARDS,
                            "front", "ego")
    assert env.pair.size == 12
    p = params("q_learning", "prediction", predicate=CONFIDENT, conf_delta=0.05,
               val_epsilon=0.05)
    _, _, prediction_for = alg.step_kernels_for(p)

    @jit.kernel
    def observe(env, ak, s, d, a, s2, r):
        pred.train(env, ak, s, d, a, s2, r, 0.1, False, True, cf.union_log(12, 0.05))

    s = mg.state_index(env.dims, 0, 1, 1, 0)
    d, a = int(env.agent_state[s]), mg.FORWARD
    s2 = int(env.next_state[s, a])
    ek = alg.new_env_knowledge(env.next_state.shape[0], mg.N_ACTIONS, 0.0, p.learner)
    for agree in (True, False):
        ak = alg.new_agent_knowledge(env.pair.size, 4, 0.0)
        for n in range(1, 14):
            last = n == 13 and not agree
            observe(env, ak, s, d, a, s if last else s2, -0.01)
            fired, s_hat, r_hat = prediction_for(env, ek, ak, p, s, d, a, 0)
            assert fired == (agree and n >= 13), (agree, n)
        if agree:
            assert s_hat == s2 and np.isclose(r_hat, -0.01)


def test_one_wrong_check_distrusts_a_pair_and_one_in_twenty_does_not():
    """By hand: 1 wrong of 1 has a Wilson lower end of 1/(1 + z^2) = 0.21 > 0.05; 1 of 20,
    0.0089 < 0.05 (scipy's value in the test above)."""
    assert cf.wilson_lower(1, 1, cf.Z95) > 0.05
    assert cf.wilson_lower(1, 20, cf.Z95) < 0.05
    assert cf.wilson_lower(3, 20, cf.Z95) > 0.05


def test_the_model_based_learner_forgets_predictions_at_the_first_real_try():
    """Under the confident predicate, once <s, a> has been tried its model holds only real
    transitions (counts sum to T_e[s, a]); under the novel one the predictions stay in it.
    (Fig. 6's 10% random predictions; the checks themselves are compared with the reference
    agent's in test_reference.py.)"""
    import numpy as np
    from predtransfer import algorithm as alg
    from predtransfer.envs import grid
    from predtransfer.methods import CONFIDENT, NOVEL
    from conftest import REWARDS, params
    from test_reference import NOISE, TEST, TRAIN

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


def _corridor_agent(learner):
    """A corridor whose start's move right is known to its pair (200 unanimous samples: far
    past the bound), with the step kernels bound to it: ``c.choose()`` is Algorithm 1's choice
    in s (which uses the predictions), ``c.real(s2)`` a real try of (s, a) that went to s2,
    ``c.fires()`` whether the predicate holds for (s, a)."""
    from types import SimpleNamespace
    import numpy as np
    from predtransfer import algorithm as alg, jit
    from predtransfer.envs import grid
    from predtransfer.learners import predictor as pred
    from predtransfer.methods import CONFIDENT
    from conftest import REWARDS, params

    env = grid.compile_grid(grid.parse_map(CORRIDOR, "corridor"), REWARDS)
    s, a = 7, RIGHT
    d = int(env.agent_state[s])
    assert int(env.next_state[s, a]) == 8
    p = params(learner, "prediction", predicate=CONFIDENT, conf_delta=0.05, val_epsilon=0.05,
               epsilon=0.0)

    @jit.kernel
    def record(env, ak, s, d, a, s2, r, n):
        for _ in range(n):
            pred.train(env, ak, s, d, a, s2, r, 0.2, False, True,
                       cf.union_log(ak.T_a.shape[0], 0.05))

    ak = alg.new_agent_knowledge(env.pair.size, 2, 10.0)
    record(env, ak, s, d, a, 8, -0.01, 200)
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


@pytest.mark.parametrize("overrides,where", [
    (["method.prediction.predictor=mlp"], "method.prediction.predicate"),
    (["method.prediction.t_e.model_based=2"], "method.prediction.t_e.model_based"),
    (["method.prediction.delta=0"], "method.prediction.delta"),
    (["method.prediction.validation_epsilon.q_learning=1.5"],
     "method.prediction.validation_epsilon"),
])
def test_the_confident_predicate_refuses_what_it_cannot_do(overrides, where):
    """The network's MLP has no outcomes to count; a model-based t_e above 1 would mix
    predicted and real transitions; delta and epsilon must be probabilities."""
    from predtransfer.errors import InputError
    from predtransfer.experiment import validate
    from conftest import make_cfg
    with pytest.raises(InputError) as e:
        validate(make_cfg(["method.prediction.predicate=confident", *overrides]))
    assert where in str(e.value)
