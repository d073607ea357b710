"""Dyna-Q (learners/dyna_q.py), the compute-matched control, against values derived by hand.
Its whole trajectory against the plain-Python agent: tests/integration/test_reference.py."""
import numpy as np
import pytest
from numba import njit

from predtransfer.core import algorithm as alg
from predtransfer.learners import dyna_q
from tests.helpers import params
from tests.unit.test_sweeping import _bare_env

ALPHA, GAMMA = 0.2, 0.9  # the production values (conf/learner/tabular.yaml)


def _knowledge(n_states):
    return alg.new_env_knowledge(n_states, 4, 10.0, alg.LEARNERS["dyna_q"])


def test_one_real_step_then_four_planning_updates_by_hand():
    """Q starts at 10. The real <0, 0, 1, -1>: 10 + 0.2 (-1 + 0.9 x 10 - 10) = 9.6. The only
    pair tried is (0, 0), so the 4 planning updates (|A|) replay it: q + 0.2 (8 - q) gives 9.28,
    9.024, 8.8192, 8.65536. Nothing else moves."""
    env, ek = _bare_env(3, [2]), _knowledge(3)
    p = params("dyna_q")
    assert p.alpha == ALPHA and p.gamma == GAMMA and p.planning_steps == 0
    assert dyna_q.update(env, ek, p, 0, 0, 1, -1.0, True, -1) == 4
    assert ek.Q[0, 0] == pytest.approx(8.65536, abs=1e-12)
    Q = np.full((3, 4), 10.0)
    Q[0, 0] = ek.Q[0, 0]
    assert np.array_equal(ek.Q, Q)
    assert (ek.dyna_n[0], ek.dyna_next[0, 0], ek.dyna_reward[0, 0]) == (1, 1, -1.0)


def test_a_predicted_transition_is_one_update_and_not_remembered():
    env, ek = _bare_env(3, [2]), _knowledge(3)
    assert dyna_q.update(env, ek, params("dyna_q"), 0, 1, 2, 5.0, False, -1) == 0
    assert ek.Q[0, 1] == pytest.approx(10 + 0.2 * (5 - 10))  # the terminal state is worth 0
    assert ek.dyna_n[0] == 0 and not ek.dyna_tried.any()


@njit
def _seed(seed):
    np.random.seed(seed)  # numba's generator, which the kernels draw from


def test_planning_draws_the_tried_pairs_uniformly_and_remembers_the_latest_outcome():
    """Two pairs tried, (0, 0) -> 1 and (1, 2) -> terminal 2 with reward 1; then (0, 0) again,
    now to 2 with reward 0. With a rate of 1e-4 every update of either pair moves its Q a
    known factor towards its target (1 for (1, 2); 0 + 0.9 x 0 = 0 for (0, 0), its latest
    outcome, not a target through state 1): Q - target is multiplied by (1 - 1e-4) per update,
    so each pair's number of updates is read off its Q. Of 3000 planning updates the shares
    are about even (binomial, 1500 +- 27: 1350-1650 is 5.5 standard deviations)."""
    env, ek = _bare_env(3, [2]), _knowledge(3)
    rate = 1e-4
    p = params("dyna_q", planning_steps=1, alpha=rate)
    _seed(1)
    dyna_q.update(env, ek, p, 0, 0, 1, 0.0, True, -1)
    dyna_q.update(env, ek, p, 1, 2, 2, 1.0, True, -1)
    dyna_q.update(env, ek, p, 0, 0, 2, 0.0, True, -1)
    assert ek.dyna_n[0] == 2 and list(ek.dyna_pairs[:2]) == [0, 1 * 4 + 2]
    assert (ek.dyna_next[0, 0], ek.dyna_reward[0, 0]) == (2, 0.0)
    q00, q12 = ek.Q[0, 0], ek.Q[1, 2]
    dyna_q.update(env, ek, p._replace(planning_steps=3000), 1, 2, 2, 1.0, True, -1)
    n12 = np.log((ek.Q[1, 2] - 1) / (q12 - 1)) / np.log(1 - rate) - 1  # less the real one
    n00 = np.log(ek.Q[0, 0] / q00) / np.log(1 - rate)
    assert n12 == pytest.approx(round(n12), abs=1e-3) and n00 == pytest.approx(round(n00), abs=1e-3)
    assert round(n12) + round(n00) == 3000
    assert 1350 <= round(n00) <= 1650


def test_a_learner_missing_a_member_of_its_face_is_one_line_naming_it():
    """learners.FACE checked on a module like dyna_q's without its forget and with a str ID."""
    import types

    import pytest

    from predtransfer import learners
    from predtransfer.learners import dyna_q
    broken = types.ModuleType("my_learner")
    broken.__dict__.update({k: getattr(dyna_q, k) for k in learners.FACE if k != "forget"})
    broken.ID = "7"
    with pytest.raises(TypeError) as e:
        learners.check_face(broken)
    message = str(e.value)
    assert "\n" not in message and "my_learner" in message
    assert "forget (must be a kernel)" in message and "ID (must be an int)" in message
    assert "update" not in message.split(":", 1)[1]
    learners.check_face(dyna_q)  # the real one passes
