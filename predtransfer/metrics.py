"""How the paper reads a cumulative-reward curve (Section III-A2), as plain functions.

For a run with per-step rewards r_1..r_T and cumulative reward C_t = r_1 + ... + r_t (C_0 = 0):

- cost_of_learning: min_t C_t (t = 0..T), "the largest negative cumulative reward reached
  during learning"; step_of_minimum: the first t where it is reached.
- zero_crossing_step: the first t after the minimum with C_t >= 0, "the time required to
  recoup the cost of learning"; 0 if the curve never goes below 0; None if it never recoups.
- asymptotic_slope: the mean reward per step over the last 10% of the run, (C_T - C_0.9T) /
  (0.1 T): "the quality of the learned solution".
- convergence_step: "the point where the curve converges to its asymptotic slope". The run is
  cut into 100 windows; a window has converged when its mean reward is at least
  asymptotic_slope - (0.25 |asymptotic_slope| + 0.001). convergence_step is the start of the
  first window from which every later window has converged. The tolerance is one-sided
  (learning windows are worse than the final ones) and wide enough that epsilon-greedy noise in
  a converged window does not count as learning.
"""
import numpy as np

FINAL_FRACTION = 0.1
N_WINDOWS = 100
SLOPE_REL_TOL, SLOPE_ABS_TOL = 0.25, 0.001


def cumulative(rewards: np.ndarray) -> np.ndarray:
    """C_0..C_T (length T + 1, starting at 0)."""
    return np.concatenate(([0.0], np.cumsum(rewards)))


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
    t0 = min(int(round((1 - FINAL_FRACTION) * T)), T - 1)
    slope = float((C[T] - C[t0]) / (T - t0))
    return {
        "cost_of_learning": cost,
        "step_of_minimum": step_min,
        "zero_crossing_step": zero,
        "convergence_step": convergence_step(rewards, slope),
        "asymptotic_slope": slope,
        "final_cumulative_reward": float(C[T]),
    }


def convergence_step(rewards: np.ndarray, slope: float) -> int:
    T = len(rewards)
    n = min(N_WINDOWS, T)
    edges = np.linspace(0, T, n + 1).astype(int)
    sums = np.add.reduceat(rewards, edges[:-1])
    means = sums / np.diff(edges)
    ok = means >= slope - (SLOPE_REL_TOL * abs(slope) + SLOPE_ABS_TOL)
    bad = np.nonzero(~ok)[0]
    return 0 if len(bad) == 0 else int(edges[bad[-1] + 1])


def thin_curve(rewards: np.ndarray, n_points: int) -> tuple:
    """Steps and C_t at n_points evenly spaced steps over the run, n_points more over its first
    tenth (the early phase where the cost of learning is read), and the exact minimum and zero
    crossing. Returns (steps, cumulative) sorted by step, without repeats."""
    C = cumulative(rewards)
    T = len(rewards)
    m = curve_metrics(rewards)
    keep = [np.linspace(0, T, n_points + 1).round().astype(int),
            np.linspace(0, max(T // 10, 1), n_points + 1).round().astype(int),
            [m["step_of_minimum"]]]
    if m["zero_crossing_step"] is not None:
        keep.append([m["zero_crossing_step"]])
    steps = np.unique(np.clip(np.concatenate(keep), 0, T))
    return steps, C[steps]


def bootstrap_mean_ci(values: np.ndarray, n_boot: int, seed: int = 0, axis: int = 0):
    """Mean over ``axis`` and its 95% percentile bootstrap interval (seeded, so reproducible)."""
    values = np.asarray(values, dtype=float)
    n = values.shape[axis]
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, n, size=(n_boot, n))
    boots = np.take(values, idx, axis=axis).mean(axis=axis + 1)
    lo, hi = np.percentile(boots, [2.5, 97.5], axis=0)
    return values.mean(axis=axis), lo, hi
