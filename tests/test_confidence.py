"""The confident predicate's bounds (predtransfer/confidence.py) against hand-derived values."""
import math

import pytest
from scipy.stats import binomtest

from predtransfer import confidence as cf


def test_unanimous_pairs_need_13_samples_for_12_pairs_at_delta_5_percent():
    """By hand: 1 - sqrt(ln(480) / (2 n)) > 1/2 <=> n > 2 ln 480 = 12.35."""
    assert 2 * math.log(480) == pytest.approx(12.347, abs=1e-3)
    assert not cf.knows(12, 12, 12, 0.05)
    assert cf.knows(13, 13, 12, 0.05)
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


def test_a_split_pair_never_knows():
    for n in (1, 10, 10_000):
        assert not cf.knows(n // 2, n, 12, 0.05)
    assert not cf.knows(0, 0, 12, 0.05)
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
    _, _, prediction_for = alg.step_kernels(int(p.learner), int(p.method))

    @jit.kernel
    def observe(env, ak, s, d, a, s2, r):
        pred.train(env, ak, s, d, a, s2, r, 0.1, False)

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
