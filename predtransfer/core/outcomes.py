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
    n = env.next_state.size
    events = (env.events.reshape(-1) if env.events.shape == env.next_state.shape
              else np.zeros(n, np.int8))
    return (np.arange(n + 1, dtype=np.int64), env.next_state.reshape(-1).astype(np.int64),
            np.ones(n), env.reward.reshape(-1).astype(np.float64), events)


def start_distribution(env) -> tuple:
    """(states, probabilities) a (re)start draws from: start_states, or the start alone."""
    if env.start_states.shape[0]:
        return env.start_states, env.start_prob
    return np.array([env.start], np.int64), np.ones(1)
