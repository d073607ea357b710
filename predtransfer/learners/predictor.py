"""Agent-centric learning systems L_a: predict the consequence <s', r> of action a from d.

Kernels take the TabularEnv (``env``) and AgentKnowledge (``ak``) StructRefs and read their
arrays where they use them (see jit.py for why).

``predict``/``train``: the paper's predictor (Section III-A1): one gamma = 0 Q-learner per
predicted quantity (each change of an environment-centric state variable, and r), indexed by
the agent-centric pair (d, a) (``env.pair``): ``est += rate * (target - est)``. With rate = alpha it is the paper's reading; with
rate = 1 / T_a[d, a] it is the per-(d, a) sample mean of the authors' code. Where the environment
sets ``env.ego`` (MiniGrid) the x and y changes are recorded in the agent's own frame (forward,
sideways) and rotated back by the heading when predicting. Predicted changes are rounded to
whole cells; the predicted state is clipped to the map (or wrapped, for
variables such as a heading).

``oracle_predict``: the perfect predictor of Section III-A3 with simulated errors: right with
probability 1 - p; otherwise r ~ U(r_low, r_high) and s' uniform in the box of offsets
low..high (inclusive) around the agent in every state variable (the paper: U(-1, 0) and the
3 x 3 box -1..1; the authors' code: U(-0.1, 0) and the 2 x 2 box -1..0).
"""
import numpy as np

from ..jit import inline_kernel

OUTCOMES = 8  # distinct outcomes counted per pair; further ones count in T_a only (so a pair
              # of many outcomes is less sure of its mode, never more)
# Prediction as a prior: each pair's last REWARD_SAMPLES rewards, whose median is Q-learning's
# predicted reward. Ours: odd, so that a full window's median is one of its samples, and so
# many that at 30% mis-sensed samples fewer than 1 window in 10 has a majority of them.
REWARD_SAMPLES = 15


@inline_kernel
def _index(coords, dims, wrap, s, delta_rounded):
    """Mixed-radix index of coords[s] + delta, clipped (or wrapped) into the state space."""
    idx = np.int64(0)  # typed int64 at once (jit.py)
    for j in range(dims.shape[0]):
        c = coords[s, j] + delta_rounded[j]
        n = dims[j]
        if wrap[j]:
            c = c % n
        elif c < 0:
            c = 0
        elif c >= n:
            c = n - 1
        idx = idx * n + c
    return idx


@inline_kernel
def predict(env, ak, s, d, a, round_position):
    """The learned prediction <s'^, r^> for action a from s with agent-centric state d: s plus
    the rounded change, or with ``round_position`` (the authors' code, Math.Round(delta + s)
    in LinearEgoAlloValue.cs:212) s plus the change, rounded; both round half to even, as
    numpy and C#'s Math.Round do. A change in the agent's frame (env.ego) is rounded before it
    is turned into the map's."""
    i = env.pair[d, a]
    scratch = ak.scratch
    by_position = round_position and env.ego.shape[0] == 0
    for j in range(scratch.shape[0]):
        if by_position:
            c = env.coords[s, j]
            scratch[j] = int(np.rint(c + ak.delta[i, j])) - c
        else:
            scratch[j] = int(np.rint(ak.delta[i, j]))
    return _index_from_frame(env, s, scratch), ak.r_hat[i]


@inline_kernel
def _index_from_frame(env, s, scratch):
    """The state s + change, the change in ``scratch`` in the predictor's frame: with
    ``env.ego`` its (forward, sideways) part is rotated by the heading into (dx, dy)."""
    if env.ego.shape[0] > 0:
        xv, yv = env.ego[0], env.ego[1]
        h = env.coords[s, env.ego[2]]
        fx, fy = env.headings[h, 0], env.headings[h, 1]
        forward, side = scratch[xv], scratch[yv]
        scratch[xv] = forward * fx - side * fy
        scratch[yv] = forward * fy + side * fx
    return _index(env.coords, env.dims, env.wrap, s, scratch)


@inline_kernel
def train(env, ak, s, d, a, s2, r, alpha, sample_mean, outcomes):
    """One training observation <d, a> -> <s' - s, r>; counts T_a of the pair, and with
    ``outcomes`` (the confident predicate) the outcome itself (record_outcome). Returns the
    outcome's slot (record_outcome's; -1 without ``outcomes``)."""
    i = env.pair[d, a]
    ak.T_a[i] += 1
    rate = 1.0 / ak.T_a[i] if sample_mean else alpha
    ego = env.ego.shape[0] > 0
    for j in range(env.dims.shape[0]):
        change = env.coords[s2, j] - env.coords[s, j]
        if env.wrap[j]:  # the shorter way round, e.g. heading bin 7 -> 0 is +1
            n = env.dims[j]
            change = (change + n // 2) % n - n // 2
        if ego and (j == env.ego[0] or j == env.ego[1]):
            # the move in the agent's frame: forward along the heading's vector f = (fx, fy),
            # sideways along its right-hand vector (-fy, fx) (y grows downwards)
            h = env.coords[s, env.ego[2]]
            fx, fy = env.headings[h, 0], env.headings[h, 1]
            dx = env.coords[s2, env.ego[0]] - env.coords[s, env.ego[0]]
            dy = env.coords[s2, env.ego[1]] - env.coords[s, env.ego[1]]
            change = dx * fx + dy * fy if j == env.ego[0] else dy * fx - dx * fy
        ak.delta[i, j] += rate * (change - ak.delta[i, j])
        ak.scratch[j] = change
    ak.r_hat[i] += rate * (r - ak.r_hat[i])
    if outcomes:
        return record_outcome(ak, i, r)
    return -1


@inline_kernel
def record_outcome(ak, i, r):
    """Count the outcome in ak.scratch (the whole-cell change train has just observed) for
    pair i (whether the pair then knows its mode is the confident predicate's:
    core/predicates.py); returns its slot, or -1 if it has none (no room)."""
    n = ak.out_n[i]
    k = np.int64(0)  # typed int64 at once (jit.py)
    while k < n:
        same = True
        for j in range(ak.scratch.shape[0]):
            if ak.out_change[i, k, j] != ak.scratch[j]:
                same = False
                break
        if same:
            break
        k += 1
    if k == n and n < ak.out_change.shape[1]:
        for j in range(ak.scratch.shape[0]):
            ak.out_change[i, k, j] = ak.scratch[j]
        ak.out_n[i] = n + 1
    if k < ak.out_n[i]:  # (no room: counted in T_a alone)
        ak.out_count[i, k] += 1
        ak.out_rsum[i, k] += r
        return k
    return -1


@inline_kernel
def record_reward(ak, i, r):
    """Keep r among pair i's last REWARD_SAMPLES rewards (the prior's reward_median)."""
    ak.rew_samples[i, ak.rew_n[i] % REWARD_SAMPLES] = r
    ak.rew_n[i] += 1


@inline_kernel
def table_prior(env, ak, s, i):
    """Pair i's prior from s (prior_outcomes) and its point prediction: (outcomes, the most
    frequent outcome's state, the median of the pair's recent rewards)."""
    n = prior_outcomes(env, ak, s, i)
    return n, prior_mode(ak, n), reward_median(ak, i)


@inline_kernel
def mode_outcome(ak, i):
    """The slot of pair i's most frequent outcome (the first on ties), or -1 if none."""
    best, best_k = np.int64(0), np.int64(-1)  # typed int64 at once (jit.py)
    for k in range(ak.out_n[i]):
        if ak.out_count[i, k] > best:
            best, best_k = ak.out_count[i, k], k
    return best_k


@inline_kernel
def predict_outcome(env, ak, s, i, k):
    """<s'^, r^> of outcome k of pair i from s: its change (rotated as in predict) and the
    outcome's mean reward."""
    scratch = ak.scratch
    for j in range(scratch.shape[0]):
        scratch[j] = ak.out_change[i, k, j]
    return _index_from_frame(env, s, scratch), ak.out_rsum[i, k] / ak.out_count[i, k]


@inline_kernel
def prior_outcomes(env, ak, s, i):
    """Prediction as a prior: pair i's outcome distribution from s, written into ak.prior_s
    (the outcome's state), ak.prior_r (its mean reward) and ak.prior_c (its count), in the
    order the outcomes were first seen; returns their number."""
    n = ak.out_n[i]
    for k in range(n):
        ak.prior_s[k], ak.prior_r[k] = predict_outcome(env, ak, s, i, k)
        ak.prior_c[k] = ak.out_count[i, k]
    return n


@inline_kernel
def point_prior(ak, s_hat, r_hat):
    """A prediction without an outcome distribution (Fig. 6's perfect predictor, the network's)
    as a prior of one outcome; returns 1."""
    ak.prior_s[0], ak.prior_r[0], ak.prior_c[0] = s_hat, r_hat, 1.0
    return 1


@inline_kernel
def prior_mode(ak, n):
    """The state of the prior's most frequent outcome (the first seen on ties)."""
    mode = np.int64(0)  # typed int64 at once (jit.py)
    for k in range(n):
        if ak.prior_c[k] > ak.prior_c[mode]:
            mode = k
    return ak.prior_s[mode]


@inline_kernel
def reward_median(ak, i):
    """The lower median of pair i's last REWARD_SAMPLES rewards (all, if fewer; the predictor's
    estimate, if none): a reward estimate that a minority of mis-sensed samples cannot move,
    not even those counted with the true outcome, as they are in its mean."""
    n = min(ak.rew_n[i], REWARD_SAMPLES)
    if n == 0:
        return ak.r_hat[i]
    x = ak.rew_sorted
    for k in range(n):  # insertion sort of the window into the work space
        v = ak.rew_samples[i, k]
        j = k
        while j > 0 and x[j - 1] > v:
            x[j] = x[j - 1]
            j -= 1
        x[j] = v
    return x[(n - 1) // 2]


@inline_kernel
def oracle_predict(env, ak, s, a, error_rate, low, high, r_low, r_high):
    """The true <s', r> with probability 1 - error_rate, a random one otherwise."""
    if error_rate > 0.0 and np.random.random() < error_rate:
        return random_consequence(env, ak, s, low, high, r_low, r_high)
    return env.next_state[s, a], env.reward[s, a]


@inline_kernel
def random_consequence(env, ak, s, low, high, r_low, r_high):
    """A random <s', r> from s (Fig. 6's errors; the confident predicate study's sensing
    errors): each variable moved by a uniform whole offset in low..high, r ~ U(r_low, r_high)."""
    scratch = ak.scratch
    for j in range(scratch.shape[0]):
        scratch[j] = low + int(np.random.random() * (high - low + 1))
    r = r_low + (r_high - r_low) * np.random.random()
    return _index(env.coords, env.dims, env.wrap, s, scratch), r
