"""Agent-centric readings of Gymnasium tasks: what the agent senses in each state, a function
of the environment's state (Section II's d), and the environment-centric state variables its
state index is made of (the predictor predicts their change).

A reading is a function of the unwrapped environment returning a Reading. The shipped ones,
by name (``env.reading``); a reading of your own is named ``module:function``.

- ``frozen_lake``: the four neighbouring tiles, in the actions' order (left, down, right, up),
  each frozen (S or F), hole, goal or beyond the edge: 4^4 readings, as the grid world's four
  neighbours; variables (row, column).
- ``cliff_walking``: the four neighbouring cells, in the actions' order (up, right, down,
  left), each open, cliff, goal or beyond the edge; variables (row, column).
- ``taxi``: the walls on the four sides (south, north, east, west: the move actions' order),
  where the passenger is (elsewhere, here, in the taxi) and whether the destination is here:
  16 x 3 x 2 readings; variables (row, column, passenger location, destination), the order
  Taxi's own encode() mixes them in.
"""
from dataclasses import dataclass

import numpy as np


@dataclass
class Reading:
    agent_state: np.ndarray   # int64[nS]: d of each state
    n_agent_states: int       # d takes values 0 .. n_agent_states - 1
    coords: np.ndarray        # int64[nS, k]: the state variables of each state
    dims: np.ndarray          # int64[k]: their sizes (the state index: mixed radix, last fastest)


def _grid_coords(n_rows, n_cols):
    rows, cols = np.divmod(np.arange(n_rows * n_cols), n_cols)
    return np.stack([rows, cols], axis=1).astype(np.int64), np.array([n_rows, n_cols], np.int64)


def _neighbours(kinds, moves):
    """d of each cell of a grid of cell kinds (0..2; 3: beyond the edge), from its neighbours
    in the order of ``moves`` ((d_row, d_col) each), base 4."""
    n_rows, n_cols = kinds.shape
    d = np.zeros(n_rows * n_cols, np.int64)
    for s in range(n_rows * n_cols):
        r, c = divmod(s, n_cols)
        for i, (dr, dc) in enumerate(moves):
            rr, cc = r + dr, c + dc
            kind = kinds[rr, cc] if 0 <= rr < n_rows and 0 <= cc < n_cols else 3
            d[s] += int(kind) * 4 ** i
    return d


def frozen_lake(env) -> Reading:
    desc = np.asarray(env.desc).astype(str)
    kinds = np.select([desc == "H", desc == "G"], [1, 2], 0)
    coords, dims = _grid_coords(*desc.shape)
    return Reading(_neighbours(kinds, [(0, -1), (1, 0), (0, 1), (-1, 0)]), 4 ** 4, coords, dims)


def cliff_walking(env) -> Reading:
    n_rows, n_cols = env.shape
    kinds = np.where(np.asarray(env._cliff), 1, 0)  # the cliff's cells (CliffWalkingEnv's own)
    kinds[n_rows - 1, n_cols - 1] = 2               # the goal: the bottom-right corner
    coords, dims = _grid_coords(n_rows, n_cols)
    return Reading(_neighbours(kinds, [(-1, 0), (0, 1), (1, 0), (0, -1)]), 4 ** 4, coords, dims)


def taxi(env) -> Reading:
    desc = np.asarray(env.desc).astype(str)
    locs = [tuple(loc) for loc in env.locs]
    n = env.observation_space.n
    d = np.zeros(n, np.int64)
    coords = np.zeros((n, 4), np.int64)
    n_rows, n_cols = desc.shape[0] - 2, (desc.shape[1] - 1) // 2
    for s in range(n):
        row, col, passenger, destination = env.decode(s)
        walls = (row == n_rows - 1, row == 0, desc[1 + row, 2 * col + 2] == "|",
                 desc[1 + row, 2 * col] == "|")
        where = 2 if passenger == len(locs) else int(locs[passenger] == (row, col))
        here = int(locs[destination] == (row, col))
        d[s] = sum(int(w) << i for i, w in enumerate(walls)) + 16 * (where + 3 * here)
        coords[s] = (row, col, passenger, destination)
    return Reading(d, 16 * 3 * 2, coords, np.array([n_rows, n_cols, len(locs) + 1, len(locs)],
                                                    np.int64))


READINGS = {"frozen_lake": frozen_lake, "cliff_walking": cliff_walking, "taxi": taxi}
