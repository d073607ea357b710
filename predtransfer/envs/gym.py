"""The paper's grid worlds as Gymnasium environments, so any Gymnasium agent can run on them.

    import gymnasium, predtransfer.envs.gym
    env = gymnasium.make("predtransfer/GridWorld-test1-v0")          # a shipped map
    env = gymnasium.make("predtransfer/GridWorld-v0", map="my.txt")  # a map file of yours

The environment steps the very tables the kernels run (envs/grid/env.py: compile_grid), so a rollout
equals the kernel environment step for step (tests/unit/test_gym.py, with Gymnasium's own
check_env). Observation: the environment-centric state, s = y * width + x (Discrete); ``info``
carries the agent-centric state d (the four neighbours' elements, 0..255) as
``agent_centric`` and the cell as ``xy``. Actions: up, down, left, right. Rewards as the
grid config's (conf/env/grid.yaml). The goal (``goal``):
- ``restart`` (the paper's and the default): the goal move pays its reward and the agent is
  back at the start; the task never terminates (wrap it in a TimeLimit, or pass
  ``max_episode_steps`` to gymnasium.make);
- ``absorbing``: the goal move pays its reward and terminates the episode.
"""
import gymnasium
from gymnasium import spaces

from .grid.env import GOAL_TRANSITIONS, compile_grid, load_map

DEFAULT_REWARDS = {"open": -0.01, "wall": -0.1, "lava": -1.0, "goal": 10.0}  # conf/env/grid.yaml
SHIPPED = ("train", "test1", "test2", "test3")


class GridWorldEnv(gymnasium.Env):
    metadata = {"render_modes": ["ansi"]}

    def __init__(self, map="train", rewards=None, goal="restart", render_mode=None):
        if goal not in GOAL_TRANSITIONS:
            raise ValueError(f"goal must be one of {GOAL_TRANSITIONS}, got {goal!r}")
        self.grid = load_map(str(map))
        self.tables = compile_grid(self.grid, {**DEFAULT_REWARDS, **(rewards or {})}, goal)
        n_states, n_actions = self.tables.next_state.shape
        self.observation_space = spaces.Discrete(n_states)
        self.action_space = spaces.Discrete(n_actions)
        self.render_mode = render_mode
        self._s = int(self.tables.start)

    def _info(self):
        y, x = (int(v) for v in self.tables.coords[self._s])
        return {"agent_centric": int(self.tables.agent_state[self._s]), "xy": (x, y)}

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)  # the task is deterministic: the seed changes nothing
        self._s = int(self.tables.start)
        return self._s, self._info()

    def step(self, action):
        if not self.action_space.contains(action):
            raise ValueError(f"action must be in {self.action_space}, got {action!r}")
        a = int(action)
        s2 = int(self.tables.next_state[self._s, a])
        reward = float(self.tables.reward[self._s, a])
        terminated = bool(self.tables.terminal[s2])
        self._s = s2
        return s2, reward, terminated, False, self._info()

    def render(self):
        if self.render_mode != "ansi":
            return None
        rows = [[".#~G"[int(c)] for c in row] for row in self.grid.cells]
        x, y = self._info()["xy"]
        rows[y][x] = "A"
        return "\n".join("".join(r) for r in rows)


def register() -> None:
    """Register predtransfer/GridWorld-v0 (``map=`` any map) and one id per shipped map."""
    entry = "predtransfer.envs.gym:GridWorldEnv"
    if "predtransfer/GridWorld-v0" not in gymnasium.envs.registry:
        gymnasium.register(id="predtransfer/GridWorld-v0", entry_point=entry)
    for name in SHIPPED:
        env_id = f"predtransfer/GridWorld-{name}-v0"
        if env_id not in gymnasium.envs.registry:
            gymnasium.register(id=env_id, entry_point=entry, kwargs={"map": name})


register()
