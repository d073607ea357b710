"""The Gymnasium family (envs/gym_tabular/) against Gymnasium itself: every state and action of
each shipped task through its own step, the draw fixed on a grid (toy_text draws an outcome
as the first whose cumulative probability exceeds one uniform draw, so the share of the grid
that gives each outcome is its probability), its resets the same way, its TimeLimit by
walking episodes; the readings by hand; bad tasks refused in one line."""
import gymnasium
import numpy as np
import pytest

from predtransfer.core.outcomes import is_stochastic
from predtransfer.envs.gym_tabular import env as gt
from predtransfer.envs.gym_tabular import readings
from predtransfer.errors import InputError

GRID = 60  # draws per state and action: (k + 1/2) / GRID; every shipped probability is a
# multiple of 1/GRID (1/3, 0.8 and 0.1), so each outcome's share is exact
START_GRID = 3000  # resets: Taxi's 300 starts of 1/300 each

TASKS = {
    "frozen_lake_firm": ({"id": "FrozenLake-v1", "kwargs": {"is_slippery": False},
                          "map_size": 8, "map_seed": 1}, "frozen_lake"),
    "frozen_lake_slippery": ({"id": "FrozenLake-v1", "kwargs": {"is_slippery": True},
                              "map_size": 8, "map_seed": 2}, "frozen_lake"),
    "frozen_lake_12_slippery": ({"id": "FrozenLake-v1", "kwargs": {"is_slippery": True},
                                 "map_size": 12, "map_seed": 3}, "frozen_lake"),
    "frozen_lake_4x4_slippery": ({"id": "FrozenLake-v1"}, "frozen_lake"),  # its default ice
    "cliff_walking": ({"id": "CliffWalking-v1"}, "cliff_walking"),
    "cliff_walking_slippery": ({"id": "CliffWalking-v1", "kwargs": {"is_slippery": True}},
                               "cliff_walking"),
    "taxi": ({"id": "Taxi-v4"}, "taxi"),
    "taxi_rainy": ({"id": "Taxi-v4", "kwargs": {"is_rainy": True}}, "taxi"),
}


class Fixed:
    """An np_random whose uniform draw is set by hand."""

    def __init__(self, u):
        self.u = u

    def random(self, *args, **kwargs):
        return self.u


def _gym(task):
    kwargs = dict(task.get("kwargs", {}))
    if task.get("map_size"):
        kwargs["desc"] = gymnasium.envs.toy_text.frozen_lake.generate_random_map(
            size=task["map_size"], p=0.8, seed=task["map_seed"])
    return gymnasium.make(task["id"], **kwargs)


def _tables(env):
    """{(s, a): {(s', r): probability}} of the compiled task, and its terminal flags."""
    n_actions = env.next_state.shape[1]
    out = {}
    for s in range(env.next_state.shape[0]):
        for a in range(n_actions):
            row = {}
            if is_stochastic(env):
                i = s * n_actions + a
                for j in range(env.succ_ptr[i], env.succ_ptr[i + 1]):
                    k = (int(env.succ_state[j]), float(env.succ_reward[j]))
                    row[k] = row.get(k, 0.0) + float(env.succ_prob[j])
            else:
                row[(int(env.next_state[s, a]), float(env.reward[s, a]))] = 1.0
            out[s, a] = row
    return out


@pytest.mark.parametrize("name", TASKS)
def test_every_step_is_gymnasiums_own(name):
    """From every state an episode can be in (the starts, and what a step from one reaches
    without ending it), each action's outcomes with their probabilities, rewards and
    terminations, as Gymnasium's step gives them."""
    task, reading = TASKS[name]
    env = gt.compile_task(task, reading, None, None, "env.test")
    u = _gym(task).unwrapped
    tables = _tables(env)
    n_actions = u.action_space.n
    reached = {int(s) for s in np.flatnonzero(u.initial_state_distrib)}
    frontier = list(reached)
    checked = 0
    while frontier:
        s = frontier.pop()
        for a in range(n_actions):
            seen = {}
            for k in range(GRID):
                u.np_random = Fixed((k + 0.5) / GRID)
                u.s = s
                s2, r, terminated, truncated, _ = u.step(a)
                assert not truncated  # (the unwrapped env never truncates)
                assert bool(env.terminal[s2]) == terminated, (s, a, s2)
                seen[(int(s2), float(r))] = seen.get((int(s2), float(r)), 0) + 1 / GRID
                if not terminated and int(s2) not in reached:
                    reached.add(int(s2))
                    frontier.append(int(s2))
            assert seen.keys() == tables[s, a].keys(), (s, a)
            for k, q in seen.items():
                assert q == pytest.approx(tables[s, a][k], abs=1e-9), (s, a, k)
            checked += 1
    assert checked >= 0.5 * env.next_state.size  # most of the table was reachable and checked
    assert is_stochastic(env) == ("slippery" in name or "rainy" in name or "taxi" in name)


@pytest.mark.parametrize("name", TASKS)
def test_starts_are_gymnasiums_resets(name):
    task, reading = TASKS[name]
    env = gt.compile_task(task, reading, None, None, "env.test")
    u = _gym(task).unwrapped
    counts = {}
    for k in range(START_GRID):
        u.np_random = Fixed((k + 0.5) / START_GRID)
        s, _ = u.reset()
        counts[int(s)] = counts.get(int(s), 0) + 1 / START_GRID
    if env.start_states.shape[0] == 0:
        assert counts == {int(env.start): pytest.approx(1.0)}
    else:
        ours = dict(zip(env.start_states.tolist(), env.start_prob.tolist()))
        assert counts.keys() == ours.keys()
        for s, q in counts.items():
            assert q == pytest.approx(ours[s], abs=1e-9)


@pytest.mark.parametrize("name", ["frozen_lake_slippery", "taxi"])
def test_episodes_are_truncated_where_gymnasiums_time_limit_truncates(name):
    """Episodes of Gymnasium's wrapped environment, each action one that cannot end the
    episode where there is one (else a random one): an episode that does not end by itself
    is truncated at the compiled time limit, and only then."""
    task, reading = TASKS[name]
    env = gt.compile_task(task, reading, None, None, "env.test")
    tables = _tables(env)
    n_actions = env.next_state.shape[1]
    wrapped = _gym(task)
    rng = np.random.default_rng(0)
    truncations = 0
    for episode in range(30):
        s, _ = wrapped.reset(seed=episode)
        for k in range(1, int(env.time_limit) + 1):
            safe = [a for a in range(n_actions)
                    if not any(env.terminal[s2] for s2, _ in tables[s, a])]
            a = int(rng.choice(safe)) if safe and episode % 2 else int(rng.integers(n_actions))
            s, _, terminated, truncated, _ = wrapped.step(a)
            if terminated or truncated:
                break
        assert truncated == (not terminated and k == env.time_limit)
        truncations += truncated
    assert env.time_limit == wrapped.spec.max_episode_steps and truncations > 0


def test_the_readings_by_hand():
    """FrozenLake's 4x4 map (SFFF / FHFH / FFFH / HFFG), neighbours left, down, right, up, each
    0 frozen, 1 hole, 2 goal, 3 the edge: the start sees the edge left and above,
    3 + 3 x 64; (1, 2) holes left and right, 1 + 1 x 16; (3, 2) the edge below and the goal
    to its right, 3 x 4 + 2 x 16. CliffWalking's start (3, 0), neighbours up, right, down,
    left: open, cliff, edge, edge: 1 x 4 + 3 x 16 + 3 x 64. Taxi, walls south, north, east,
    west as bits, then 16 x (passenger elsewhere 0 / here 1 / in the taxi 2, + 3 if the
    destination is here): at R (0, 0) with the passenger there bound for G, walls north and
    west, 2 + 8 + 16 x 1; at Y (4, 0) carrying the passenger to Y, walls south, east and
    west, 1 + 4 + 8 + 16 x (2 + 3)."""
    fl = readings.frozen_lake(gymnasium.make("FrozenLake-v1").unwrapped)
    assert [fl.agent_state[s] for s in (0, 6, 14)] == [3 + 3 * 64, 1 + 16, 3 * 4 + 2 * 16]
    assert fl.coords[6].tolist() == [1, 2] and fl.dims.tolist() == [4, 4]
    cw = readings.cliff_walking(gymnasium.make("CliffWalking-v1").unwrapped)
    assert cw.agent_state[36] == 1 * 4 + 3 * 16 + 3 * 64
    u = gymnasium.make("Taxi-v4").unwrapped
    tx = readings.taxi(u)
    assert tx.agent_state[u.encode(0, 0, 0, 1)] == 2 + 8 + 16 * 1
    assert tx.agent_state[u.encode(4, 0, 4, 2)] == 1 + 4 + 8 + 16 * (2 + 3)
    assert tx.coords[u.encode(4, 0, 4, 2)].tolist() == [4, 0, 4, 2]


@pytest.mark.parametrize("task, reading, problem", [
    ({"id": "NoSuchTask-v0"}, "frozen_lake", "Gymnasium cannot make it"),
    ({"id": "CartPole-v1"}, "frozen_lake", "observation_space is not Discrete"),
    ({"id": "Taxi-v4", "kwargs": {"fickle_passenger": True}}, "taxi",
     "its step draws more than its model"),
    ({"id": "Taxi-v4"}, "frozen_lake", "has no attribute|variables do not make"),
    ({"id": "FrozenLake-v1"}, "no_such_module:reading", "cannot import"),
])
def test_a_task_the_tables_cannot_hold_is_refused_in_one_line(task, reading, problem):
    with pytest.raises(InputError, match=problem) as e:
        gt.compile_task(task, reading, None, None, "env.test")
    assert "\n" not in str(e.value)


def test_a_model_hook_stands_for_toy_texts_p(tmp_path, monkeypatch):
    """A hook of the user's gives the model: here FrozenLake's own P with the start moved;
    the compiled start is the hook's, and the replay refuses the model where the real reset
    and step disagree (they do not here: the replay is of steps, not of resets)."""
    (tmp_path / "my_model.py").write_text(
        "def model(env):\n"
        "    import numpy as np\n"
        "    start = np.zeros(env.observation_space.n)\n"
        "    start[1] = 1.0\n"
        "    return env.P, start\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    env = gt.compile_task({"id": "FrozenLake-v1", "kwargs": {"is_slippery": False}},
                          "frozen_lake", None, "my_model:model", "env.test")
    assert env.start == 1
