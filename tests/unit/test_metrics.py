"""How the paper reads a curve (core/metrics.py): hand-made curves, and the numba loops
against the numpy definitions they replace, bit for bit."""
import numpy as np
import pytest

from predtransfer.core import metrics


def test_metrics_of_a_hand_made_curve():
    # 10 steps of -1, then +0.5 for 90 steps: min -10 at step 10, recouped at step 30
    rewards = np.concatenate([-np.ones(10), 0.5 * np.ones(90)])
    m = metrics.curve_metrics(rewards)
    assert m["cost_of_learning"] == -10 and m["step_of_minimum"] == 10
    assert m["zero_crossing_step"] == 30
    assert m["asymptotic_slope"] == pytest.approx(0.5)
    assert m["convergence_step"] == 10
    assert m["final_cumulative_reward"] == pytest.approx(35)
    never = metrics.curve_metrics(-np.ones(50))
    assert never["zero_crossing_step"] is None
    assert tuple(m) == metrics.CURVE_METRICS  # what run.objective may name


def test_thinned_curve_keeps_exact_minimum_and_zero_crossing():
    rng = np.random.default_rng(1)
    rewards = np.concatenate([-rng.random(777), rng.random(5000)])
    steps, C = metrics.thin_curve(rewards, 50)
    m = metrics.curve_metrics(rewards)
    assert C.min() == m["cost_of_learning"]
    assert m["step_of_minimum"] in steps and m["zero_crossing_step"] in steps


def _numpy_cumulative(rewards):
    """The readable definitions metrics.py's loops replace (their numpy expressions)."""
    return np.concatenate(([0.0], np.cumsum(rewards)))


def _numpy_convergence_step(C, slope, intercept):
    T = len(C) - 1
    t0 = min(int(round((1 - metrics.FINAL_FRACTION) * T)), T - 1)
    g = C - (intercept + slope * np.arange(T + 1))
    delta = max(metrics.CONVERGENCE_REL_TOL * float(np.abs(g).max()),
                metrics.CONVERGENCE_NOISE_SDS * float(np.std(g[t0:])))
    outside = np.nonzero(np.abs(g) > delta)[0]
    return 0 if len(outside) == 0 else int(outside[-1] + 1)


CURVES = {  # name: rewards; the kinds of curve the runs make, and edge cases
    "learning": lambda rng: np.concatenate([-rng.random(3000), 0.01 * rng.random(40_000)]),
    "grid steps": lambda rng: rng.choice([-0.01, -0.1, -1.0, 10.0], 20_000, p=[.9, .05, .04, .01]),
    "never recoups": lambda rng: -rng.random(5000),
    "flat": lambda rng: np.zeros(1000),
    "constant slope": lambda rng: np.full(1000, 0.25),
    "signed zeros": lambda rng: np.array([-0.0, 0.0, -0.0, 1.0, -1.0]),
    "one step": lambda rng: np.array([-3.0]),
    "two steps": lambda rng: np.array([2.0, -5.0]),
}


@pytest.mark.parametrize("name", CURVES)
def test_the_curve_loops_equal_their_numpy_definitions_bit_for_bit(name):
    """cumulative and convergence_step (numba loops) against the numpy expressions they
    replace, on the kinds of curve runs make and random others: equal to the last bit (a
    loop summing in another order, or a gap fused into one rounding, would differ)."""
    for seed in range(5):
        rewards = CURVES[name](np.random.default_rng(seed))
        C = metrics.cumulative(rewards)
        expected = _numpy_cumulative(rewards)
        assert C.tobytes() == expected.tobytes()  # (bytes: tells -0.0 from 0.0)
        slope, intercept = metrics.asymptote(C)
        assert metrics.convergence_step(C, slope, intercept) == _numpy_convergence_step(
            expected, slope, intercept)
        for tilt in (0.0, 1e-3, -0.3):  # lines that leave parts of the curve outside
            assert metrics.convergence_step(C, slope + tilt, intercept) == \
                _numpy_convergence_step(expected, slope + tilt, intercept)


def test_checkpoints_are_evenly_spaced_and_end_at_the_last_step():
    assert list(metrics.checkpoint_steps(1000, 4)) == [250, 500, 750, 1000]
    assert list(metrics.checkpoint_steps(3, 10)) == [1, 2, 3]  # repeats dropped
    assert len(metrics.checkpoint_steps(1000, 0)) == 0


def test_log_spaced_checkpoints_start_at_a_4000th_of_the_run():
    """1,000 steps, 4 checkpoints: from max(1, 1000 / 4000) = 1, a factor of 10 apart; 400,000
    steps, 100: from 100, each about 8.7% past the last (4000^(1/99) = 1.0873), to the end."""
    assert list(metrics.checkpoint_steps(1000, 4, "log")) == [1, 10, 100, 1000]
    at = metrics.checkpoint_steps(400_000, 100, "log")
    assert len(at) == 100 and at[0] == 100 and at[-1] == 400_000
    assert np.allclose(at[1:] / at[:-1], 4000 ** (1 / 99), rtol=0.05)
    assert list(metrics.checkpoint_steps(3, 10, "log")) == [1, 2, 3]  # repeats dropped


@pytest.mark.parametrize("gaps, want", [
    ([5.0, 2.0, 0.5, 0.0], 300),       # within 1 from the third checkpoint on
    ([0.5, 2.0, 0.5, 0.0], 300),       # an early visit within it that does not last counts not
    ([0.0, 0.0, 0.0, 0.0], 100),       # optimal at the first checkpoint
    ([0.0, 0.0, 0.0, 1.5], None),      # not within it at the end
    ([5.0, 1.0, 1.0, 1.0], 200),       # exactly epsilon is within
])
def test_time_to_an_epsilon_optimal_policy_by_hand(gaps, want):
    assert metrics.epsilon_optimal_step([100, 200, 300, 400], gaps, 1.0) == want
