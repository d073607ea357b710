"""Grid world navigation (paper Section III-A).

Maps are plain text, one character per cell:
    ``.`` open (-0.01), ``#`` wall (no move, -0.1), ``~`` lava (passable, -1),
    ``G`` goal (+10, then back to the start), ``S`` start (an open cell).
Environment-centric state s = (x, y). Agent-centric state d = the element types of the four
adjacent cells (up, down, left, right), outside the map counting as wall: 4**4 = 256 states.
"""
from collections import deque
from pathlib import Path

import numpy as np

from ...errors import InputError
from .. import read_text, resolve_file
from ..tabular import NO_FEATURES, TabularEnv, pairs_of

OPEN, WALL, LAVA, GOAL = 0, 1, 2, 3
ELEMENTS = {".": OPEN, "S": OPEN, "#": WALL, "~": LAVA, "G": GOAL}
N_ELEMENTS = 4
# Actions: up, down, left, right as (dx, dy); y grows downwards, as rows are read.
ACTIONS = np.array([(0, -1), (0, 1), (-1, 0), (1, 0)], dtype=np.int64)
# env.train_actions: each action as in the test task, or its effect mirrored (up <-> down,
# left <-> right): action a does what ACTIONS[MIRRORED[a]] does
ACTION_EFFECTS = {"same": None, "mirrored": (1, 0, 3, 2)}
N_AGENT_STATES = N_ELEMENTS ** len(ACTIONS)

MAPS_DIR = Path(__file__).resolve().parent / "maps"


class GridMap:
    """A parsed, validated map: ``cells[y, x]`` element codes, start and goal (x, y)."""

    def __init__(self, cells: np.ndarray, start: tuple, goal: tuple, name: str):
        self.cells, self.start, self.goal, self.name = cells, start, goal, name

    @property
    def height(self) -> int:
        return self.cells.shape[0]

    @property
    def width(self) -> int:
        return self.cells.shape[1]


def resolve_map_path(name_or_path: str) -> Path:
    """A shipped map by name (``train``, ``test1``...) or a path to the user's own file."""
    return resolve_file(name_or_path, MAPS_DIR, ".txt", "map")


# The largest map read without run.allow_large=true: 250,000 cells (500 x 500) is a tabular task
# of a million (cell, action) pairs; a 1000 x 1000 map took 5.6 GB, and a 5000 x 5000 one five
# minutes to parse alone. A map above ANNOUNCE_CELLS says it is being read.
MAX_MAP_CELLS = 250_000
ANNOUNCE_CELLS = 100_000


def parse_map(text: str, where: str, max_cells=MAX_MAP_CELLS) -> GridMap:
    """Parse and validate map text; any problem raises InputError naming ``where``. A map of
    more than ``max_cells`` cells (None: no limit) is refused before it is parsed."""
    rows = [line.rstrip("\r") for line in text.split("\n")]
    while rows and rows[-1].strip() == "":
        rows.pop()
    if not rows:
        raise InputError(where, "map is empty")
    width = len(rows[0])
    cells = width * len(rows)
    if max_cells is not None and cells > max_cells:
        raise InputError(where, f"map of {width} x {len(rows)} = {cells:,} cells is beyond the "
                         f"limit of {max_cells:,}; run.allow_large=true lifts the limit")
    if cells > ANNOUNCE_CELLS:
        print(f"[map] reading {where}: {width} x {len(rows)} = {cells:,} cells ...", flush=True)
    for i, row in enumerate(rows, start=1):
        if len(row) != width:
            raise InputError(where, f"ragged rows: line {i} has {len(row)} cells, line 1 has {width}")
        for j, ch in enumerate(row, start=1):
            if ch == "\ufeff":  # an editor's byte-order mark, invisible in most of them
                raise InputError(where, f"a byte-order mark (BOM, U+FEFF) at line {i}, column "
                                 f"{j}: save the map as UTF-8 without a BOM")
            if ch not in ELEMENTS:
                raise InputError(where, f"unknown character {ch!r} at line {i}, column {j} "
                                        f"(allowed: . # ~ G S)")
    text_cells = np.array([list(r) for r in rows])
    for ch, what in (("S", "start"), ("G", "goal")):
        n = int((text_cells == ch).sum())
        if n == 0:
            raise InputError(where, f"no {what} cell ({ch!r})")
        if n > 1:
            raise InputError(where, f"{n} {what} cells ({ch!r}); exactly one is allowed")
    cells = np.vectorize(ELEMENTS.get)(text_cells).astype(np.int64)
    (sy,), (sx,) = np.nonzero(text_cells == "S")
    (gy,), (gx,) = np.nonzero(text_cells == "G")
    grid = GridMap(cells, (int(sx), int(sy)), (int(gx), int(gy)), where)
    if not _reachable(grid):
        raise InputError(where, "goal is unreachable from the start")
    return grid


def load_map(name_or_path: str, max_cells=MAX_MAP_CELLS) -> GridMap:
    path = resolve_map_path(name_or_path)
    grid = parse_map(read_text(path, str(name_or_path)), str(name_or_path), max_cells)
    grid.name = path.stem
    return grid


def _reachable(grid: GridMap) -> bool:
    seen = {grid.start}
    todo = deque([grid.start])
    while todo:
        x, y = todo.popleft()
        if (x, y) == grid.goal:
            return True
        for dx, dy in ACTIONS:
            nx, ny = x + dx, y + dy
            if 0 <= nx < grid.width and 0 <= ny < grid.height and grid.cells[ny, nx] != WALL \
                    and (nx, ny) not in seen:
                seen.add((nx, ny))
                todo.append((nx, ny))
    return False


def element_at(grid: GridMap, x: int, y: int) -> int:
    if 0 <= x < grid.width and 0 <= y < grid.height:
        return int(grid.cells[y, x])
    return WALL  # outside the map senses as wall (the paper is silent; a map's edge acts as one)


GOAL_TRANSITIONS = ("restart", "absorbing")


def compile_grid(grid: GridMap, rewards, goal: str = "restart") -> TabularEnv:
    """Transition and reward tables of the map (paper Section III-A).

    ``rewards`` maps element name (open, wall, lava, goal) to the reward of moving into it.
    State index s = y * width + x. Moving into the goal ``goal``:
    - ``restart`` (the paper: "teleported the agent back to the start state"; the authors' code,
      World.cs EgoAlloGridWorld: newState = startState): the transition's s' is the start, so
      the learners back up 10 + gamma V(start) and the predictor records the jump (dx, dy) to
      the start;
    - ``absorbing``: s' is the goal cell, terminal (value 0), and the run loop puts the agent
      back at the start; the predictor records the step into the goal, true in every map.
    """
    if goal not in GOAL_TRANSITIONS:
        raise ValueError(f"goal must be one of {GOAL_TRANSITIONS}, got {goal!r}")
    h, w = grid.height, grid.width
    n_states, n_actions = h * w, len(ACTIONS)
    reward_of = {OPEN: rewards["open"], WALL: rewards["wall"], LAVA: rewards["lava"],
                 GOAL: rewards["goal"]}
    next_state = np.zeros((n_states, n_actions), dtype=np.int64)
    reward = np.zeros((n_states, n_actions), dtype=np.float64)
    agent_state = np.zeros(n_states, dtype=np.int64)
    coords = np.zeros((n_states, 2), dtype=np.int64)
    terminal = np.zeros(n_states, dtype=np.bool_)
    for y in range(h):
        for x in range(w):
            s = y * w + x
            coords[s] = (y, x)
            terminal[s] = goal == "absorbing" and grid.cells[y, x] == GOAL
            d = 0
            for k, (dx, dy) in enumerate(ACTIONS):
                element = element_at(grid, x + dx, y + dy)
                d += element * N_ELEMENTS ** k
                if element == WALL:
                    next_state[s, k] = s
                else:
                    next_state[s, k] = (y + dy) * w + (x + dx)
                reward[s, k] = reward_of[element]
            agent_state[s] = d
    sx, sy = grid.start
    if goal == "restart":
        next_state[next_state == grid.goal[1] * w + grid.goal[0]] = sy * w + sx
    return TabularEnv(next_state=next_state, reward=reward, agent_state=agent_state,
                      terminal=terminal, start=np.int64(sy * w + sx), coords=coords,
                      dims=np.array([h, w], dtype=np.int64), wrap=np.zeros(2, dtype=np.bool_),
                      pair=pairs_of(N_AGENT_STATES, n_actions), features=NO_FEATURES)


def with_action_effects(env: TabularEnv, effects) -> TabularEnv:
    """The task whose action a has the effect (next state, reward, events) of action
    ``effects[a]`` in ``env``; the agent-centric state and pairs are the same, so what an
    agent-centric predictor learns of (d, a) there is another action's consequence."""
    if effects is None:
        return env
    order = list(effects)
    fields = {f: getattr(env, f) for f in TabularEnv.FIELDS}
    for f in ("next_state", "reward"):
        fields[f] = np.ascontiguousarray(fields[f][:, order])
    if fields["events"].size:
        fields["events"] = np.ascontiguousarray(fields["events"][:, order])
    return TabularEnv(**fields)
