"""The array form every tabular environment is compiled to before a run.

A deterministic tabular task is fully described by its transition and reward tables; the grid
world compiles to this form, so Algorithm 1's loop is a table look-up per step.

A stochastic task (``stochastic_tables``) also lists each (s, a)'s outcomes, in compressed
sparse rows: outcome j of (s, a), for j in [succ_ptr[s * nA + a], succ_ptr[s * nA + a + 1]),
is reached with probability succ_prob[j] and gives succ_state[j], succ_reward[j] and
succ_events[j]; it may also start each episode in a state drawn from start_states with
start_prob. The kernels compiled for a stochastic task draw one outcome from the run's random
stream at each step whose (s, a) has more than one, and a start at each (re)start where there
is more than one (core/algorithm.py: draw_outcome, draw_start); a deterministic task's kernels
draw nothing (core/outcomes.py: is_stochastic picks them). There ``next_state`` and ``reward`` are the
most likely outcome's state (the first of ties, in the outcomes' order) and the expected
reward: what a point prediction of the consequence (Fig. 6's perfect predictor, the counter
of right predictions) is measured against.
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
        # stochastic tasks (module docstring); empty in a deterministic one:
        "succ_ptr",      # int64[nS * nA + 1]: where each (s, a)'s outcomes start
        "succ_state",    # int64[n]: each outcome's next state
        "succ_prob",     # float64[n]: its probability
        "succ_reward",   # float64[n]: its reward
        "succ_events",   # int8[n]: its EVENT_* flags
        "start_states",  # int64[m]: the states a (re)start may place the agent in (empty: start)
        "start_prob",    # float64[m]: their probabilities
    )
    DEFAULTS = dict(time_limit=np.int64(0), success_decay=0.0,
                    events=np.zeros((0, 0), np.int8), ego=np.zeros(0, np.int64),
                    headings=np.zeros((0, 2), np.int64),
                    succ_ptr=np.zeros(0, np.int64), succ_state=np.zeros(0, np.int64),
                    succ_prob=np.zeros(0), succ_reward=np.zeros(0),
                    succ_events=np.zeros(0, np.int8), start_states=np.zeros(0, np.int64),
                    start_prob=np.zeros(0))


define_state(TabularEnv, TabularEnvType)


def pairs_of(n_agent_states: int, n_actions: int) -> np.ndarray:
    """The pair table where every (d, a) is its own agent-centric pair: d * nA + a."""
    return np.arange(n_agent_states * n_actions, dtype=np.int64).reshape(n_agent_states,
                                                                         n_actions)


NO_FEATURES = np.zeros((0, 0, 0))


# Probabilities of one (s, a), or of the starts, must sum to 1 within this.
PROBABILITY_TOL = 1e-9


def stochastic_tables(outcomes, n_actions, starts=None) -> dict:
    """A stochastic task's TabularEnv fields from its outcomes: ``outcomes[s * n_actions + a]``
    is a list of (probability, next state, reward, events) for (s, a) (outcomes of
    probability 0 are dropped, equal next states are kept apart: a Gymnasium model may list
    them so); ``starts``: (probability, state) pairs (None: the env's own start alone).
    Returns next_state, reward, events (each outcome's flags, or'ed over a pair's) and the
    succ_* and start_* fields; ValueError naming the pair whose probabilities do not sum to 1."""
    n_pairs = len(outcomes)
    ptr = np.zeros(n_pairs + 1, np.int64)
    state, prob, reward, events = [], [], [], []
    next_state = np.zeros(n_pairs, np.int64)
    mean_reward = np.zeros(n_pairs)
    any_events = np.zeros(n_pairs, np.int8)
    for i, row in enumerate(outcomes):
        row = [(float(q), int(s2), float(r), int(e)) for q, s2, r, e in row if q > 0.0]
        total = sum(q for q, *_ in row)
        if not row or abs(total - 1.0) > PROBABILITY_TOL:
            s, a = divmod(i, n_actions)
            raise ValueError(f"the outcomes of state {s}, action {a} have probabilities "
                             f"summing to {total}, not 1")
        best = max(range(len(row)), key=lambda j: (row[j][0], -j))  # the first of the likeliest
        next_state[i] = row[best][1]
        mean_reward[i] = sum(q * r for q, _, r, _ in row)
        for q, s2, r, e in row:
            prob.append(q)
            state.append(s2)
            reward.append(r)
            events.append(e)
            any_events[i] |= e
        ptr[i + 1] = len(state)
    fields = dict(next_state=next_state.reshape(-1, n_actions),
                  reward=mean_reward.reshape(-1, n_actions),
                  events=any_events.reshape(-1, n_actions),
                  succ_ptr=ptr, succ_state=np.asarray(state, np.int64),
                  succ_prob=np.asarray(prob), succ_reward=np.asarray(reward),
                  succ_events=np.asarray(events, np.int8))
    if starts is not None:
        starts = [(float(q), int(s)) for q, s in starts if q > 0.0]
        total = sum(q for q, _ in starts)
        if not starts or abs(total - 1.0) > PROBABILITY_TOL:
            raise ValueError(f"the start probabilities sum to {total}, not 1")
        fields["start_states"] = np.asarray([s for _, s in starts], np.int64)
        fields["start_prob"] = np.asarray([q for q, _ in starts])
    return fields
