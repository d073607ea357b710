"""MiniGrid (Farama's ``minigrid``, through Gymnasium) compiled into the project's tables.

A fixed layout is a Gymnasium id plus the reset seed that fixes it (LavaCrossing draws its
crossings from the seed; DistShift has one layout). ``load_layout`` resets the real
environment once and reads its grid; ``compile_layout`` turns it into a TabularEnv, so runs go
at kernel speed. tests/unit/test_minigrid.py replays random actions through ``gymnasium.make(id)``
and through the tables and requires the same pose, reward, terminated and truncated at every
step.

Environment-centric state: (ended, y, x, heading). ``ended`` is 1 after a step that ended the
episode (goal; lava under ``native``): those states are terminal, so the predictor learns the
change of ``ended`` like any other state variable and so predicts termination itself.
Actions: MiniGrid's left (0), right (1), forward (2), the three that act in these layouts.
Headings are MiniGrid's: 0 east, 1 south, 2 west, 3 north (y grows downwards).

Agent-centric state (``reading``), from what the agent's egocentric view (``obs["image"]``)
shows next to it, each cell as an element (open, wall, lava, goal: grid.py's codes; a door is
open or wall as it can be walked through, keys, balls and boxes block):
- ``front``: the cell ahead (4 states);
- ``front_left_right``: the cells ahead, to the left and to the right (64);
- ``front_compass``: the cell ahead and the heading (16), the reading closest to the paper's
  agent, which knows the map frame.
``frame``: ``ego`` records each move in the agent's frame (forward, sideways, turn) and rotates
the prediction by the heading; ``map`` is the paper's map-frame change (dx, dy, turn).

Rewards (``rewards_kind``):
- ``nodeath``: lava passable (MiniGrid's own NoDeath wrapper) at ``rewards.lava``; every other
  step ``rewards.open``, a forward move into something that blocks ``rewards.wall``; the goal
  ``rewards.goal`` and the episode ends (the grid study's values);
- ``native``: MiniGrid's own: 1 - 0.9 t / max_steps on reaching the goal, 0 otherwise; lava
  ends the episode. Both truncate at the environment's max_steps.
"""
import difflib
import functools

import gymnasium
import minigrid  # noqa: F401 (registers the MiniGrid ids)
import numpy as np
from minigrid.core.world_object import WorldObj
from minigrid.minigrid_env import MiniGridEnv
from minigrid.wrappers import NoDeath

from ...core.algorithm import EVENT_GOAL, EVENT_LAVA
from ...errors import InputError
from ..grid.env import GOAL, LAVA, N_ELEMENTS, OPEN, WALL
from ..tabular import NO_FEATURES, TabularEnv, pairs_of

LEFT, RIGHT, FORWARD = 0, 1, 2
N_ACTIONS = 3
HEADINGS = np.array([(1, 0), (0, 1), (-1, 0), (0, -1)], dtype=np.int64)  # MiniGrid DIR_TO_VEC
READINGS = {"front": N_ELEMENTS, "front_left_right": N_ELEMENTS ** 3,
            "front_compass": N_ELEMENTS * len(HEADINGS)}
FRAMES = ("ego", "map")
REWARD_KINDS = ("nodeath", "native")
NATIVE_SUCCESS, NATIVE_DECAY = 1.0, 0.9  # MiniGridEnv._reward: 1 - 0.9 * (step_count / max_steps)
CHARS = {OPEN: ".", WALL: "#", LAVA: "~", GOAL: "G"}


def minigrid_ids() -> list:
    return sorted(k for k in gymnasium.envs.registry if k.startswith("MiniGrid-"))


def check_id(env_id: str, where: str) -> None:
    """InputError unless ``env_id`` is a registered MiniGrid environment with a fixed layout."""
    if env_id not in gymnasium.envs.registry:
        close = difflib.get_close_matches(str(env_id), minigrid_ids(), n=3, cutoff=0.5)
        raise InputError(where, f"unknown Gymnasium id {env_id!r}"
                         + (f" (close: {', '.join(close)})" if close else
                            " (MiniGrid ids look like MiniGrid-DistShift1-v0)"))
    env = gymnasium.make(env_id)
    try:
        u = env.unwrapped
        if not isinstance(u, MiniGridEnv):
            raise InputError(where, f"{env_id} is not a MiniGrid environment")
        # An environment that overrides step moves objects during an episode (the obstacles of
        # Dynamic-Obstacles), and one that overrides _reward pays otherwise: neither is a
        # fixed layout the tables can hold.
        if type(u).step is not MiniGridEnv.step:
            raise InputError(where, f"{env_id} is not a fixed layout: its step moves objects "
                                    "during an episode")
        if type(u)._reward is not MiniGridEnv._reward:
            raise InputError(where, f"{env_id} has its own success reward; only MiniGrid's "
                                    "1 - 0.9 t / max_steps is compiled")
    finally:
        env.close()


def element_of(obj) -> int:
    """The element code of a MiniGrid cell's object (None: open floor)."""
    if obj is None:
        return OPEN
    if obj.type == "goal":
        return GOAL
    if obj.type == "lava":
        return LAVA
    return OPEN if obj.can_overlap() else WALL


class Layout:
    """A fixed MiniGrid layout: ``cells[y, x]`` element codes, start pose, time limit."""

    def __init__(self, env_id, seed, cells, start, max_steps, blockers=None):
        self.env_id, self.seed, self.cells = env_id, seed, cells
        self.start, self.max_steps = start, max_steps  # start: (x, y, heading)
        # (x, y) -> MiniGrid's type of each blocking object that is not a wall (a closed door,
        # a key, a ball, a box): what a richer action set could open or move
        self.blockers = blockers or {}

    @property
    def name(self) -> str:
        return f"{self.env_id}@{self.seed}"

    def text(self) -> str:
        """The layout as text (start marked by its heading), part of a run's hash."""
        rows = [[CHARS[int(c)] for c in row] for row in self.cells]
        x, y, h = self.start
        rows[y][x] = ">v<^"[h]
        return f"{self.name} max_steps={self.max_steps}\n" + "\n".join("".join(r) for r in rows)


@functools.lru_cache(maxsize=64)
def load_layout(env_id: str, seed: int) -> Layout:
    """The layout ``gymnasium.make(env_id).reset(seed=seed)`` builds (check_id first)."""
    env = gymnasium.make(env_id)
    try:
        env.reset(seed=int(seed))
        u = env.unwrapped
        cells = np.array([[element_of(u.grid.get(x, y)) for x in range(u.width)]
                          for y in range(u.height)], dtype=np.int64)
        start = (int(u.agent_pos[0]), int(u.agent_pos[1]), int(u.agent_dir))
        blockers = {}
        for (y, x) in zip(*np.nonzero(cells == WALL)):
            obj = u.grid.get(int(x), int(y))
            if obj is not None and obj.type != "wall":
                blockers[int(x), int(y)] = obj.type
        return Layout(env_id, int(seed), cells, start, int(u.max_steps), blockers)
    finally:
        env.close()


def _reaches_goal(cells, start, passable) -> bool:
    """Whether a path of passable cells (4-neighbours: turning and moving forward reach each
    of them) leads from the start cell to a goal."""
    h, w = cells.shape
    seen, todo = {start}, [start]
    while todo:
        x, y = todo.pop()
        if cells[y, x] == GOAL:
            return True
        for dx, dy in HEADINGS:
            nxt = (int(x + dx), int(y + dy))
            if 0 <= nxt[0] < w and 0 <= nxt[1] < h and nxt not in seen and \
                    passable(nxt, int(cells[nxt[1], nxt[0]])):
                seen.add(nxt)
                todo.append(nxt)
    return False


def check_solvable(layout: Layout, rewards_kind: str, where: str) -> None:
    """InputError, naming why, unless the agent's three actions (left, right, forward) can take
    it from the start to a goal: over open cells and goals, and lava where it is passable
    (``nodeath``); a closed door, a key, a ball or a box blocks for good, as these actions can
    neither open nor move it."""
    lava_passes = rewards_kind == "nodeath"

    def passable(cell, element):
        return element in (OPEN, GOAL) or (element == LAVA and lava_passes)
    start = layout.start[:2]
    if _reaches_goal(layout.cells, start, passable):
        return
    actions = "the agent's actions are left, right, forward"
    kinds = sorted(set(layout.blockers.values()))

    def opened(kinds_opened):  # passable, with the blockers of these kinds out of the way
        return lambda n, e: passable(n, e) or layout.blockers.get(n) in kinds_opened
    if _reaches_goal(layout.cells, start, opened(kinds)):
        alone = [k for k in kinds if _reaches_goal(layout.cells, start, opened({k}))]
        behind = (f"a {' or a '.join(alone)}" if alone else
                  f"objects in the way ({', '.join(kinds)})")
        raise InputError(where, f"the goal cannot be reached: it is behind {behind}, and "
                         f"{actions} (no pickup, toggle or drop)")
    if not lava_passes and _reaches_goal(layout.cells, start,
                                         lambda n, e: passable(n, e) or e == LAVA):
        raise InputError(where, "the goal cannot be reached without stepping into lava, which "
                         "ends the episode under env.rewards_kind=native")
    raise InputError(where, "the goal cannot be reached from the start")


def _cell(cells, x, y) -> int:
    h, w = cells.shape
    return int(cells[y, x]) if 0 <= x < w and 0 <= y < h else WALL


def _reading_state(reading: str, front: int, left: int, right: int, heading: int) -> int:
    if reading == "front":
        return front
    if reading == "front_left_right":
        return (front * N_ELEMENTS + left) * N_ELEMENTS + right
    return front * len(HEADINGS) + heading


def agent_state_in_grid(cells, x, y, heading, reading) -> int:
    """The agent-centric state by direct lookup in the map (what compile_layout tabulates)."""
    fx, fy = HEADINGS[heading]
    front = _cell(cells, x + fx, y + fy)
    left = _cell(cells, x + fy, y - fx)    # left of (fx, fy) in a y-down frame: (fy, -fx)
    right = _cell(cells, x - fy, y + fx)
    return _reading_state(reading, front, left, right, heading)


def agent_state_from_image(image, heading: int, reading: str) -> int:
    """The agent-centric state from the agent's own egocentric view: ``obs["image"]`` is
    [view x, view y, (type, colour, state)] with the agent at the bottom centre facing up."""
    n = image.shape[0]
    ax, ay = n // 2, n - 1

    def element(i, j):
        t, c, s = (int(v) for v in image[i, j])
        return element_of(WorldObj.decode(t, c, s)) if t != 0 else WALL  # unseen: blocks
    return _reading_state(reading, element(ax, ay - 1), element(ax - 1, ay),
                          element(ax + 1, ay), heading)


def state_index(dims, ended, y, x, heading) -> int:
    return ((ended * dims[1] + y) * dims[2] + x) * dims[3] + heading


def compile_layout(layout: Layout, rewards_kind: str, rewards, reading: str,
                   frame: str) -> TabularEnv:
    """The layout's transition, reward and event tables (see the module docstring)."""
    if rewards_kind not in REWARD_KINDS:
        raise ValueError(f"rewards_kind must be one of {REWARD_KINDS}, got {rewards_kind!r}")
    if reading not in READINGS or frame not in FRAMES:
        raise ValueError(f"unknown reading {reading!r} or frame {frame!r}")
    cells = layout.cells
    h, w = cells.shape
    dims = np.array([2, h, w, len(HEADINGS)], dtype=np.int64)
    n = int(np.prod(dims))
    native = rewards_kind == "native"
    r_open, r_wall, r_lava, r_goal = ((0.0, 0.0, 0.0, NATIVE_SUCCESS) if native else
                                      (rewards["open"], rewards["wall"], rewards["lava"],
                                       rewards["goal"]))
    next_state = np.zeros((n, N_ACTIONS), np.int64)
    reward = np.zeros((n, N_ACTIONS))
    events = np.zeros((n, N_ACTIONS), np.int8)
    agent_state = np.zeros(n, np.int64)
    coords = np.zeros((n, 4), np.int64)
    terminal = np.zeros(n, np.bool_)
    for ended in (0, 1):
        for y in range(h):
            for x in range(w):
                for hd in range(len(HEADINGS)):
                    s = state_index(dims, ended, y, x, hd)
                    coords[s] = (ended, y, x, hd)
                    terminal[s] = ended == 1
                    agent_state[s] = agent_state_in_grid(cells, x, y, hd, reading)
                    if ended:  # never acted from: the episode is over
                        next_state[s] = s
                        continue
                    next_state[s, LEFT] = state_index(dims, 0, y, x, (hd - 1) % 4)
                    next_state[s, RIGHT] = state_index(dims, 0, y, x, (hd + 1) % 4)
                    reward[s, LEFT] = reward[s, RIGHT] = r_open
                    fx, fy = HEADINGS[hd]
                    ahead = _cell(cells, x + fx, y + fy)
                    if ahead == WALL:
                        next_state[s, FORWARD], reward[s, FORWARD] = s, r_wall
                        continue
                    ends = ahead == GOAL or (ahead == LAVA and native)
                    next_state[s, FORWARD] = state_index(dims, int(ends), y + fy, x + fx, hd)
                    reward[s, FORWARD] = {OPEN: r_open, LAVA: r_lava, GOAL: r_goal}[ahead]
                    events[s, FORWARD] = {OPEN: 0, LAVA: EVENT_LAVA, GOAL: EVENT_GOAL}[ahead]
    sx, sy, sh = layout.start
    return TabularEnv(
        next_state=next_state, reward=reward, agent_state=agent_state, terminal=terminal,
        start=np.int64(state_index(dims, 0, sy, sx, sh)), coords=coords, dims=dims,
        wrap=np.array([False, False, False, True]),
        pair=pairs_of(READINGS[reading], N_ACTIONS), features=NO_FEATURES,
        time_limit=np.int64(layout.max_steps),
        success_decay=NATIVE_DECAY if native else 0.0, events=events,
        ego=np.array([2, 1, 3], np.int64) if frame == "ego" else np.zeros(0, np.int64),
        headings=HEADINGS.copy())


def pose_of(env: TabularEnv, s: int) -> tuple:
    """(x, y, heading, ended) of a compiled state."""
    ended, y, x, hd = (int(v) for v in env.coords[s])
    return x, y, hd, ended


def make_gym(env_id: str, rewards_kind: str, rewards):
    """The real environment under a reward setting, as a Gymnasium agent would run it:
    ``gymnasium.make(env_id)``, and for ``nodeath`` the wrapper below."""
    env = gymnasium.make(env_id)
    return NoDeathRewards(env, rewards) if rewards_kind == "nodeath" else env


class NoDeathRewards(gymnasium.Wrapper):
    """MiniGrid under the ``nodeath`` rewards: MiniGrid's NoDeath wrapper keeps the agent
    alive in lava at ``rewards.lava``; reaching the goal pays ``rewards.goal``, a forward
    move into something that blocks ``rewards.wall``, every other step ``rewards.open``."""

    def __init__(self, env, rewards):
        super().__init__(NoDeath(env, no_death_types=("lava",),
                                 death_cost=float(rewards["lava"])))
        self.rewards = dict(rewards)

    def step(self, action):
        u = self.unwrapped
        front = u.grid.get(*u.front_pos)
        obs, reward, terminated, truncated, info = self.env.step(action)
        if action == u.actions.forward and front is not None and front.type == "lava":
            pass  # NoDeath's death cost, 0 + rewards.lava
        elif terminated:
            reward = self.rewards["goal"]
        elif action == u.actions.forward and not (front is None or front.can_overlap()):
            reward = self.rewards["wall"]
        else:
            reward = self.rewards["open"]
        return obs, float(reward), terminated, truncated, info
