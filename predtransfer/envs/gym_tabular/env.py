"""A Gymnasium task compiled into a TabularEnv (envs/tabular.py), deterministic or stochastic.

A task is a Gymnasium id with its keyword arguments (FrozenLake's map may be drawn by
Gymnasium's own ``generate_random_map`` from a size, a frozen share and a seed). Its model is
read from the unwrapped environment: toy_text's ``P[s][a]``, a list of (probability, next
state, reward, terminated), and its ``initial_state_distrib``; or from a hook of yours,
``module:function`` of the unwrapped environment returning (P, initial distribution) in those
forms. Compiling checks what the tables need and Gymnasium does not promise: Discrete spaces,
probabilities summing to 1, ``terminated`` a function of the next state (the tables flag
states as terminal), and state indices that the reading's variables make (mixed radix). It
also replays every state and action through the environment's own ``step`` (its draw fixed
within each outcome's share of the probability: toy_text draws once, by categorical_sample),
after a reset whose chances are all taken, so a task whose step departs from its model
(Taxi's fickle passenger) is refused before any run.
"""
import importlib

import gymnasium
import numpy as np
from gymnasium.envs.toy_text.frozen_lake import generate_random_map

from ...errors import InputError
from ..tabular import NO_FEATURES, TabularEnv, pairs_of, stochastic_tables
from .readings import READINGS

# Gymnasium warns through its logger (a deprecated id: CliffWalking-v0); the runs print their own
gymnasium.logger.min_level = gymnasium.logger.ERROR


def _function(name: str, where: str):
    """``module:function``, imported; InputError naming ``where`` if it is not one."""
    module, _, attr = name.partition(":")
    try:
        fn = getattr(importlib.import_module(module), attr) if attr else None
    except (ImportError, AttributeError) as e:
        raise InputError(where, f"cannot import {name!r} ({e})") from None
    if not callable(fn):
        raise InputError(where, f"{name!r} is not module:function")
    return fn


def make(task: dict, where: str):
    """(the unwrapped environment, its spec's max_episode_steps or 0) of a task dict (id,
    kwargs, map_size, map_seed, map_p)."""
    kwargs = dict(task.get("kwargs") or {})
    if task.get("map_size"):
        kwargs.pop("map_name", None)
        kwargs["desc"] = generate_random_map(size=int(task["map_size"]),
                                             p=float(task.get("map_p", 0.8)),
                                             seed=int(task.get("map_seed", 0)))
    try:
        env = gymnasium.make(str(task["id"]), **kwargs)
    except Exception as e:  # an unknown id, a bad argument: Gymnasium's own words
        raise InputError(f"{where}.id={task['id']}", f"Gymnasium cannot make it ({e})") from None
    u = env.unwrapped
    for space in ("observation_space", "action_space"):
        if not isinstance(getattr(u, space), gymnasium.spaces.Discrete):
            raise InputError(f"{where}.id={task['id']}", f"its {space} is not Discrete")
    return u, int(env.spec.max_episode_steps or 0)


def model(u, hook, where):
    """(P, initial distribution) of the unwrapped environment (module docstring)."""
    if hook:
        return _function(hook, f"{where}.model")(u)
    if not hasattr(u, "P") or not hasattr(u, "initial_state_distrib"):
        raise InputError(where, f"{type(u).__name__} has no P and initial_state_distrib to "
                                "read its model from: name a hook in env.model")
    return u.P, u.initial_state_distrib


def reading_of(name: str, where: str):
    """A shipped reading by name, or a function of yours as module:function."""
    if name in READINGS:
        return READINGS[name]
    if ":" not in name:
        raise InputError(where, f"no such reading {name!r} (shipped: {', '.join(READINGS)}; "
                                "or module:function)")
    return _function(name, where)


class _Draw:
    """A stand-in for an environment's np_random whose one uniform draw is fixed."""

    def __init__(self, u):
        self.u = u

    def random(self, *args, **kwargs):
        return self.u


# Where in an outcome's share of the probability the stand-in's draw is set: near its start,
# its middle and near its end (a step that draws for something else, at a chance below or
# above the draw, is caught at one of them).
DRAW_AT = (1e-6, 0.5, 1 - 1e-6)


def check_step(u, outcomes, where):
    """Every state and action through the environment's own step, its draw set within each
    outcome's share of the probability (DRAW_AT): the step must give that outcome (a draw it
    makes otherwise than by np_random.random is an AttributeError of the stand-in)."""
    n_actions = u.action_space.n
    saved = u.np_random
    try:
        # first a reset whose draws are all near 0, so that whatever it may arm by chance
        # (Taxi's fickle passenger) is armed for the steps after it
        u.np_random = _Draw(DRAW_AT[0])
        try:
            u.reset()
        except AttributeError as e:
            raise InputError(where, f"its reset draws more than its model ({e})") from None
        for i, row in enumerate(outcomes):
            s, a = divmod(i, n_actions)
            below = 0.0
            for q, s2, r, terminated in row:
                for at in DRAW_AT if q > 0.0 else ():
                    u.np_random = _Draw(below + q * at)
                    u.s = s
                    try:
                        got = u.step(a)
                    except AttributeError as e:
                        raise InputError(where, f"its step draws more than its model (state "
                                                f"{s}, action {a}: {e})") from None
                    if (int(got[0]), float(got[1]), bool(got[2])) != (s2, r, terminated):
                        raise InputError(where, f"its step departs from its model: state {s}, "
                                                f"action {a} gave {got[:3]}, the model "
                                                f"{(s2, r, terminated)}")
                below += q
    finally:
        u.np_random = saved


def _terminal_states(outcomes, initial, n_actions, where) -> np.ndarray:
    """The states a step into ends the episode, checked to be a function of the next state
    over the steps the agent can take: from the states reachable from a start without
    passing an episode's end (Taxi lists steps between states no episode reaches, a
    passenger already delivered, which end nothing)."""
    n_states = len(outcomes) // n_actions
    reached = np.zeros(n_states, bool)
    frontier = [s for s, q in enumerate(initial) if q > 0.0]
    reached[frontier] = True
    ends = {}  # next state -> whether a step into it ended the episode
    while frontier:
        s = frontier.pop()
        for row in outcomes[s * n_actions:(s + 1) * n_actions]:
            for q, s2, _, t in row:
                if q <= 0.0:
                    continue
                if ends.setdefault(s2, t) != t:
                    raise InputError(where, f"entering state {s2} ends an episode from some "
                                            "states and not from others: the tables flag "
                                            "states")
                if not t and not reached[s2]:
                    reached[s2] = True
                    frontier.append(s2)
    terminal = np.zeros(n_states, bool)
    terminal[[s2 for s2, t in ends.items() if t]] = True
    return terminal


def compile_task(task: dict, reading: str, time_limit, hook, where: str) -> TabularEnv:
    """The TabularEnv of a task (module docstring); ``time_limit``: None for its spec's
    (0: none); ``where``: the config key naming it, for the messages."""
    u, spec_limit = make(task, where)
    P, initial = model(u, hook, where)
    n_states, n_actions = int(u.observation_space.n), int(u.action_space.n)
    outcomes = [[(float(q), int(s2), float(r), bool(t)) for q, s2, r, t in P[s][a]]
                for s in range(n_states) for a in range(n_actions)]
    terminal = _terminal_states(outcomes, initial, n_actions, where)
    check_step(u, outcomes, where)
    try:
        fields = stochastic_tables([[(q, s2, r, 0) for q, s2, r, _ in row] for row in outcomes],
                                   n_actions, [(float(q), s) for s, q in enumerate(initial)])
    except ValueError as e:
        raise InputError(where, str(e)) from None
    r = reading_of(reading, "env.reading")(u)
    radix = np.ravel_multi_index(tuple(r.coords.T), tuple(r.dims)) if len(r.dims) else None
    if radix is None or not np.array_equal(radix, np.arange(n_states)):
        raise InputError("env.reading", f"{reading}'s variables do not make {task['id']}'s state "
                                        "indices (mixed radix, last fastest)")
    starts = fields["start_states"]
    deterministic = (fields["succ_ptr"][-1] == n_states * n_actions and len(starts) == 1)
    if deterministic:  # one outcome each, one start: the tables alone, the kernels draw nothing
        fields = {k: fields[k] for k in ("next_state", "reward")}
    limit = spec_limit if time_limit is None else int(time_limit)
    return TabularEnv(**fields, agent_state=r.agent_state.astype(np.int64),
                      terminal=terminal, start=np.int64(starts[0]),
                      coords=r.coords.astype(np.int64), dims=r.dims.astype(np.int64),
                      wrap=np.zeros(len(r.dims), bool),
                      pair=pairs_of(r.n_agent_states, n_actions), features=NO_FEATURES,
                      time_limit=np.int64(limit))


def describe(task: dict) -> str:
    """What names a task: its id, map and arguments (figure titles, the runs' summary)."""
    kwargs = dict(task.get("kwargs") or {})
    text = str(task["id"])
    if task.get("map_size"):
        text += f"[{task['map_size']}x{task['map_size']} map, seed {task.get('map_seed', 0)}]"
    return text + "".join(f" {k}={v}" for k, v in sorted(kwargs.items()))


def task_text(task: dict) -> str:
    """The text hashed into a run's id: the task's arguments, its map and Gymnasium's
    version (a release that changes a task reruns its runs)."""
    u, limit = make(task, "env")
    desc = getattr(u, "desc", None)
    rows = "\n".join("".join(c.decode() if isinstance(c, bytes) else str(c) for c in row)
                     for row in np.asarray(desc)) if desc is not None else ""
    return f"{describe(task)}\ngymnasium {gymnasium.__version__}\nmax_episode_steps {limit}\n{rows}"
