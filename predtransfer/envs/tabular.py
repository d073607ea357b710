"""The array form every tabular environment is compiled to before a run.

A deterministic tabular task is fully described by its transition and reward tables; the grid
world compiles to this form, so Algorithm 1's loop is a table look-up per step.
"""
import numpy as np
from numba.experimental import structref

from ..jit import State, StateType, define_state


@structref.register
class TabularEnvType(StateType):
    pass


class TabularEnv(State):
    """Transition and reward tables of a deterministic tabular task (fields below)."""

    FIELDS = (
        "next_state",    # int64[nS, nA]: s' after action a in s (deterministic tasks)
        "reward",        # float64[nS, nA]: r of that transition
        "agent_state",   # int64[nS]: the agent-centric state d the sensors report in s
        "terminal",      # bool[nS]: s' ends a trial; its value is 0 and the agent restarts
        "start",         # int64: the start state
        "coords",        # int64[nS, k]: environment-centric state variables of s (x, y, ...)
        "dims",          # int64[k]: size of each state variable (index = mixed radix, last fastest)
        "wrap",          # bool[k]: variable wraps around (headings) instead of clipping
        "pair",          # int64[nD, nA]: the agent-centric pair index of (d, a), which indexes
                         # agent-centric knowledge: d * nA + a, or a coarser code of the pair
                         # where d is large (a network link's binned quality)
        "features",      # float64[nD, nA, f]: the pair's features for a function-approximating
                         # predictor (network: log beta, is-destination); zero-size elsewhere
        # episodic tasks (MiniGrid); the defaults below make a task without episodes:
        "time_limit",    # int64: an episode is truncated after this many steps (0: never)
        "success_decay", # float64: a success's reward falls by this x (episode step / time_limit)
                         # (MiniGrid's own 1 - 0.9 t / max_steps)
        "events",        # int8[nS, nA]: EVENT_GOAL / EVENT_LAVA flags of each transition
                         # (core/algorithm.py)
        # egocentric prediction: the predictor records a move in the agent's own frame
        "ego",           # int64[3]: the indices of the x, y and heading variables; empty: the
                         # map frame (the paper's)
        "headings",      # int64[nH, 2]: the forward unit vector (dx, dy) of each heading
    )
    DEFAULTS = dict(time_limit=np.int64(0), success_decay=0.0,
                    events=np.zeros((0, 0), np.int8), ego=np.zeros(0, np.int64),
                    headings=np.zeros((0, 2), np.int64))


define_state(TabularEnv, TabularEnvType)


def pairs_of(n_agent_states: int, n_actions: int) -> np.ndarray:
    """The pair table where every (d, a) is its own agent-centric pair: d * nA + a."""
    return np.arange(n_agent_states * n_actions, dtype=np.int64).reshape(n_agent_states,
                                                                         n_actions)


NO_FEATURES = np.zeros((0, 0, 0))
