"""Model-based RL with prioritized sweeping (paper eq. 4; Moore & Atkeson 1993).

The model keeps, for each (s, a), up to K observed successors with their counts T[s,a,s'] and
reward sums (so R[s,a,s'] is a mean), and for each s' the list of (s, a) that led to it. Q is
computed by eq. 4:  Q[s,a] = sum_s' P(s'|s,a) (R[s,a,s'] + gamma max_a' Q[s',a']).

Prioritized sweeping after a real transition from s: s enters the queue with infinite priority;
each iteration pops the state u of highest priority, backs up all of its actions by eq. 4 (one
"backup"), and raises each predecessor (p, b) of u to priority |dV(u)| * w, where w is
P(u|p,b) (Moore & Atkeson) or the count T[p,b,u] (the authors' code). It stops after
``max_backups`` backups or when the top priority falls to ``theta``; the rest of the queue is
kept for the next sweep. Pairs (s, a) never tried keep their initial value (optimism).
"""
import numpy as np

from .q_learning import state_value
from ..jit import inline_kernel, kernel

WEIGHT_PROBABILITY, WEIGHT_COUNT = 0, 1


# ----------------------------------------------------------------------------- priority queue
# A binary max-heap of states with a position index, so a state's priority can be raised in
# O(log n). heap[i] is a state, pos[s] its place in heap (-1: not queued), prio[s] its priority,
# size[0] the number queued.

@inline_kernel
def _swap(heap, pos, i, j):
    a, b = heap[i], heap[j]
    heap[i], heap[j] = b, a
    pos[b], pos[a] = i, j


@kernel
def _sift_up(heap, pos, prio, i):
    while i > 0:
        parent = (i - 1) >> 1
        if prio[heap[parent]] >= prio[heap[i]]:
            break
        _swap(heap, pos, i, parent)
        i = parent


@kernel
def _sift_down(heap, pos, prio, i, n):
    while True:
        left = 2 * i + 1
        if left >= n:
            return
        child = left
        if left + 1 < n and prio[heap[left + 1]] > prio[heap[left]]:
            child = left + 1
        if prio[heap[i]] >= prio[heap[child]]:
            return
        _swap(heap, pos, i, child)
        i = child


@kernel
def queue_raise(heap, pos, prio, size, s, priority):
    """Queue s with priority max(its current priority, ``priority``)."""
    if pos[s] < 0:
        n = size[0]
        heap[n] = s
        pos[s] = n
        prio[s] = priority
        size[0] = n + 1
        _sift_up(heap, pos, prio, n)
    elif priority > prio[s]:
        prio[s] = priority
        _sift_up(heap, pos, prio, pos[s])


@kernel
def queue_pop(heap, pos, prio, size):
    """Remove and return the state of highest priority (the queue must not be empty)."""
    top = heap[0]
    n = size[0] - 1
    size[0] = n
    pos[top] = -1
    if n > 0:
        last = heap[n]
        heap[0] = last
        pos[last] = 0
        _sift_down(heap, pos, prio, 0, n)
    return top


# ----------------------------------------------------------------------------------- model
@kernel
def model_add(succ, count, reward_sum, n_succ, total, preds, n_preds, s, a, s2, r):
    """Record one transition <s, a, s', r> in the counts T and reward sums R."""
    n_actions = succ.shape[1]
    k = 0
    while k < n_succ[s, a] and succ[s, a, k] != s2:
        k += 1
    if k == n_succ[s, a]:
        if k == succ.shape[2]:
            raise ValueError("model-based learner: more successors of one (s, a) than its capacity")
        succ[s, a, k] = s2
        n_succ[s, a] = k + 1
        m = n_preds[s2]
        if m == preds.shape[1]:
            raise ValueError("model-based learner: more predecessors of one state than its capacity")
        preds[s2, m] = s * n_actions + a
        n_preds[s2] = m + 1
    count[s, a, k] += 1.0
    reward_sum[s, a, k] += r
    total[s, a] += 1.0


@inline_kernel
def backup(Q, terminal, succ, count, reward_sum, n_succ, total, s, a, gamma):
    """Eq. 4 for one pair that has been tried (total[s, a] > 0)."""
    q = 0.0
    for k in range(n_succ[s, a]):
        s2 = succ[s, a, k]
        c = count[s, a, k]
        q += c * (reward_sum[s, a, k] / c + gamma * state_value(Q, terminal, s2))
    Q[s, a] = q / total[s, a]


@kernel
def prioritized_sweep(Q, terminal, succ, count, reward_sum, n_succ, total, preds, n_preds,
                      heap, pos, prio, size, s, gamma, max_backups, theta, weight):
    """Sweep from s (see module docstring); returns the number of state backups done."""
    n_actions = Q.shape[1]
    queue_raise(heap, pos, prio, size, s, np.inf)
    n_backups = 0
    while n_backups < max_backups and size[0] > 0 and prio[heap[0]] > theta:
        u = queue_pop(heap, pos, prio, size)
        v_old = state_value(Q, terminal, u)
        for b in range(n_actions):
            if total[u, b] > 0.0:
                backup(Q, terminal, succ, count, reward_sum, n_succ, total, u, b, gamma)
        n_backups += 1
        dv = abs(state_value(Q, terminal, u) - v_old)
        if dv <= theta:
            continue
        for i in range(n_preds[u]):
            p = preds[u, i] // n_actions
            b = preds[u, i] % n_actions
            k = 0
            while succ[p, b, k] != u:
                k += 1
            w = count[p, b, k]
            if weight == WEIGHT_PROBABILITY:
                w /= total[p, b]
            if dv * w > theta:
                queue_raise(heap, pos, prio, size, p, dv * w)
    return n_backups
