"""How the paper reads a cumulative-reward curve (Section III-A2), as plain functions.

For a run with per-step rewards r_1..r_T and cumulative reward C_t = r_1 + ... + r_t (C_0 = 0):

- cost_of_learning: min_t C_t (t = 0..T), "the largest negative cumulative reward reached
  during learning"; step_of_minimum: the first t where it is reached.
- zero_crossing_step: the first t after the minimum with C_t >= 0, "the time required to
  recoup the cost of learning"; 0 if the curve never goes below 0; None if it never recoups.
- asymptotic_slope: the least-squares slope of C_t over the last 10% of the run, the mean
  reward per step of the learned solution: "the quality of the learned solution".
- convergence_step: "the point where the curve converges to its asymptotic slope". Let L_t be
  the least-squares line through the last 10% of the curve, extended back to t = 0, and
  g_t = C_t - L_t the curve's distance from it. convergence_step is the first step from which
  |g_t| stays within delta = max(5% of max_t |g_t|, 3 standard deviations of g over the last
  10%): the curve has joined its asymptote up to 5% of the largest departure from it, or up to
  the noise the converged curve shows anyway. Evaluated at every step, so fast learners
  (converging in a few thousand steps) are told apart.
- epsilon_optimal_step (beyond the paper, where a task's true tables are known): the first
  checkpoint from which the learner's greedy policy stays epsilon-optimal (its policy gap,
  optimality.py, within epsilon), a reading of "converges" that the optimum anchors: a curve
  may join its own asymptote with a poor policy.

Every run reads its 400,000-step curve once, and numpy takes about 35 ms a run over it
(measured with the machine busy; its cumsum alone 4 ms), about as long as a Q-learning run's
kernel: the passes over the whole curve are small numba loops doing the very floating-point
operations, in the same order, that the numpy expressions beside them in the comments do
(the tests check them equal, bit for bit, on random curves).
"""
import numpy as np

from ..jit import kernel

FINAL_FRACTION = 0.1
CONVERGENCE_REL_TOL = 0.05
CONVERGENCE_NOISE_SDS = 3.0


def cumulative(rewards: np.ndarray) -> np.ndarray:
    """C_0..C_T (length T + 1, starting at 0)."""
    return _cumulative(np.asarray(rewards, dtype=float))


@kernel
def _cumulative(rewards):
    # np.concatenate(([0.0], np.cumsum(rewards))): numpy's cumsum adds left to right
    C = np.zeros(rewards.shape[0] + 1)
    if rewards.shape[0] > 0:
        C[1] = rewards[0]  # (not 0.0 + r_1, which would turn a -0.0 into 0.0)
    for t in range(1, rewards.shape[0]):
        C[t + 1] = C[t] + rewards[t]
    return C


# What curve_metrics measures of every run (tests/unit/test_metrics.py keeps them equal).
CURVE_METRICS = ("cost_of_learning", "step_of_minimum", "zero_crossing_step", "convergence_step",
                 "asymptotic_slope", "final_cumulative_reward")


def curve_metrics(rewards: np.ndarray) -> dict:
    rewards = np.asarray(rewards, dtype=float)
    T = len(rewards)
    if T == 0:
        raise ValueError("curve_metrics needs at least one step")
    C = cumulative(rewards)
    step_min = int(np.argmin(C))
    cost = float(C[step_min])
    if cost >= 0:
        zero = 0
    else:
        after = np.nonzero(C[step_min:] >= 0)[0]
        zero = int(step_min + after[0]) if len(after) else None
    slope, intercept = asymptote(C)
    return {
        "cost_of_learning": cost,
        "step_of_minimum": step_min,
        "zero_crossing_step": zero,
        "convergence_step": convergence_step(C, slope, intercept),
        "asymptotic_slope": slope,
        "final_cumulative_reward": float(C[T]),
    }


def asymptote(C: np.ndarray) -> tuple:
    """Slope and intercept of the least-squares line through the last 10% of C_0..C_T."""
    T = len(C) - 1
    t0 = min(int(round((1 - FINAL_FRACTION) * T)), T - 1)
    t = np.arange(t0, T + 1, dtype=float)
    slope, intercept = np.polyfit(t - t0, C[t0:], 1)
    return float(slope), float(intercept - slope * t0)


def convergence_step(C: np.ndarray, slope: float, intercept: float) -> int:
    T = len(C) - 1
    t0 = min(int(round((1 - FINAL_FRACTION) * T)), T - 1)
    g, largest = _gap(np.asarray(C, dtype=float), float(slope), float(intercept))
    delta = max(CONVERGENCE_REL_TOL * largest, CONVERGENCE_NOISE_SDS * float(np.std(g[t0:])))
    return _last_outside(g, delta) + 1


@kernel
def _gap(C, slope, intercept):
    # g = C - (intercept + slope * np.arange(T + 1)), and np.abs(g).max()
    g = np.empty(C.shape[0])
    largest = 0.0
    for t in range(C.shape[0]):
        g[t] = C[t] - (intercept + slope * float(t))
        largest = max(largest, abs(g[t]))
    return g, largest


@kernel
def _last_outside(g, delta):
    # np.nonzero(np.abs(g) > delta)[0][-1], or -1 when there is none
    for t in range(g.shape[0] - 1, -1, -1):
        if abs(g[t]) > delta:
            return t
    return -1


def thin_curve(rewards: np.ndarray, n_points: int, metrics: dict = None, extra_steps=()) -> tuple:
    """Steps and C_t at n_points evenly spaced steps over the run, n_points more over its first
    tenth (the early phase where the cost of learning is read), and the exact minimum and zero
    crossing (from ``metrics``, the run's curve_metrics, computed here if not given), and any
    ``extra_steps`` (arrays of steps where something else was measured). Returns
    (steps, cumulative) sorted by step, without repeats."""
    C = cumulative(rewards)
    T = len(rewards)
    m = metrics if metrics is not None else curve_metrics(rewards)
    keep = [np.linspace(0, T, n_points + 1).round().astype(int),
            np.linspace(0, max(T // 10, 1), n_points + 1).round().astype(int),
            [m["step_of_minimum"]]]
    if m["zero_crossing_step"] is not None:
        keep.append([m["zero_crossing_step"]])
    keep.extend(np.asarray(e, dtype=int) for e in extra_steps)
    steps = np.unique(np.clip(np.concatenate(keep), 0, T))
    return steps, C[steps]


CHECKPOINT_SPACINGS = ("even", "log")  # run.policy_spacing
LOG_FIRST = 1 / 4000  # log spacing's first checkpoint, a share of the run (100 of 400,000 steps)


def checkpoint_steps(n_steps: int, n_checkpoints: int, spacing: str = "even") -> np.ndarray:
    """``n_checkpoints`` steps in (0, n_steps], the last at n_steps: evenly spaced, or
    geometrically from LOG_FIRST of the run (``log``: dense early on, where policies change:
    of 100 checkpoints over 400,000 steps, 45 fall in the first 4,000, where the even spacing
    has its first). Repeats, when there are more checkpoints than steps, dropped."""
    if n_steps < 1 or n_checkpoints < 1:
        return np.zeros(0, np.int64)
    if spacing == "log":
        at = np.geomspace(max(1.0, LOG_FIRST * n_steps), n_steps, n_checkpoints)
    else:
        at = np.linspace(0, n_steps, n_checkpoints + 1)[1:]
    at = at.round().astype(np.int64)
    at[-1] = n_steps
    return np.unique(np.maximum(at, 1))


def epsilon_optimal_step(at, gaps, epsilon: float):
    """Time to an epsilon-optimal policy: the first checkpoint step of ``at`` from which the
    policy gap stays within ``epsilon`` at every later checkpoint; None when the last gap is
    above it (the run ends further from the optimum)."""
    at, gaps = np.asarray(at), np.asarray(gaps, dtype=float)
    outside = np.nonzero(gaps > epsilon)[0]
    if len(outside) == 0:
        return int(at[0]) if len(at) else None
    first_within = outside[-1] + 1
    return int(at[first_within]) if first_within < len(at) else None
