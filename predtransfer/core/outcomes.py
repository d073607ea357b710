"""A task's outcomes as the kernels and the optimum read them (envs/tabular.py: a TabularEnv,
deterministic, or stochastic with its outcomes in compressed rows)."""
import numpy as np


def is_stochastic(env) -> bool:
    """Whether a task lists outcomes (envs/tabular.py: stochastic_tables): its kernels draw
    them."""
    return env.succ_ptr.shape[0] > 0


def outcomes_of(env) -> tuple:
    """Any task's outcomes in stochastic_tables' compressed rows (ptr, state, prob, reward,
    events): a deterministic task's are its tables, one outcome of probability 1 per pair."""
    if is_stochastic(env):
        return env.succ_ptr, env.succ_state, env.succ_prob, env.succ_reward, env.succ_events
    events = env.events if env.events.shape == env.next_state.shape else None
    return table_outcomes(env.next_state, env.reward, events)


def table_outcomes(next_state, reward, events=None) -> tuple:
    """Deterministic tables [s, a] as outcome rows (outcomes_of): one outcome of probability
    1 a pair (``events``: its flags; None: none)."""
    n = next_state.size
    flags = np.zeros(n, np.int8) if events is None else events.reshape(-1)
    return (np.arange(n + 1, dtype=np.int64), next_state.reshape(-1).astype(np.int64),
            np.ones(n), reward.reshape(-1).astype(np.float64), flags)


def start_distribution(env) -> tuple:
    """(states, probabilities) a (re)start draws from: start_states, or the start alone."""
    if env.start_states.shape[0]:
        return env.start_states, env.start_prob
    return np.array([env.start], np.int64), np.ones(1)


def successors(env, s, a) -> dict:
    """{s': its probability} of acting a in s (a deterministic task's one next state: 1)."""
    if not is_stochastic(env):
        return {int(env.next_state[s, a]): 1.0}
    i = s * env.next_state.shape[1] + a
    out = {}
    for j in range(env.succ_ptr[i], env.succ_ptr[i + 1]):
        out[int(env.succ_state[j])] = out.get(int(env.succ_state[j]), 0.0) + float(env.succ_prob[j])
    return out


def reachable(env) -> list:
    """The non-terminal states an episode can reach from a start, in order."""
    starts, _ = start_distribution(env)
    seen = {int(s) for s in starts}
    todo = list(seen)
    while todo:
        s = todo.pop()
        if env.terminal[s]:
            continue
        for a in range(env.next_state.shape[1]):
            for s2 in successors(env, s, a):
                if s2 not in seen:
                    seen.add(s2)
                    todo.append(s2)
    return sorted(s for s in seen if not env.terminal[s])
