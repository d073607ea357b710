"""The statistics of the confident predicate (issue 12): when an agent-centric pair "knows".

The predicate that uses them is in algorithm.py (confident_outcome, and the checks in learn):
per-pair outcome counts (learners/predictor.py), validation of used predictions, and the
model-based learner's retraction of predicted transitions.

The mode bound. Pair (d, a) has been met n times; its most frequent discrete outcome (the
rounded change of every state variable, with termination where the domain has it) was seen m
times. Let p be the true probability of that outcome. Hoeffding's inequality for the mean of
n independent Bernoulli(p) draws gives P(m/n - p >= eps) <= exp(-2 n eps^2). With a union
bound over the N pairs and both tails, every pair's share is within eps of its p at once with
probability at least 1 - delta when

    eps(n) = sqrt(ln(2 N / delta) / (2 n)).

If m/n - eps(n) > 1/2 then p > 1/2, so the mode is the true most likely outcome (an outcome of
probability above one half has no rival): the pair "knows" and its prediction may be used.
A unanimous pair (m = n) knows once 1 - eps(n) > 1/2, that is n > 2 ln(2 N / delta): for N =
12 and delta = 0.05, n > 2 ln 480 = 12.35, so 13 samples.

The validation bound. A pair whose used predictions were checked n times against the real
outcome (each at the next real try of its (s, a)) and found wrong e times stops being trusted
when the 95% Wilson score interval's lower end for its error rate exceeds epsilon:

    lower = (phat + z^2/(2n) - z sqrt(phat (1 - phat)/n + z^2/(4 n^2))) / (1 + z^2/n),

phat = e / n, z = 1.959964 (two-sided 95%). Wilson's interval keeps its coverage at the small
n and extreme rates a validation sees, where the normal interval does not.
"""
import math

from .jit import inline_kernel

Z95 = 1.959963984540054  # scipy.stats.norm.ppf(0.975)


@inline_kernel
def mode_margin(n, n_pairs, delta):
    """eps(n) of the module docstring: the half-width that holds for all pairs at once."""
    return math.sqrt(math.log(2.0 * n_pairs / delta) / (2.0 * n))


@inline_kernel
def union_log(n_pairs, delta):
    """ln(2 N / delta), the union bound's term of eps(n): once per run, not per query."""
    return math.log(2.0 * n_pairs / delta)


@inline_kernel
def knows(mode_count, n, union):
    """True when the mode's share less eps(n) exceeds one half (never for n = 0), with
    ``union`` = union_log(N, delta): m/n - 1/2 > sqrt(union / (2n)), squared so that a query
    needs no square root: m/n - 1/2 > 0 and 2n (m/n - 1/2)^2 > union."""
    if n <= 0:
        return False
    x = mode_count / n - 0.5
    return x > 0.0 and 2.0 * n * x * x > union


@inline_kernel
def wilson_lower(errors, n, z):
    """The lower end of the Wilson score interval for the rate errors / n (0 for n = 0)."""
    if n <= 0:
        return 0.0
    phat = errors / n
    z2 = z * z
    centre = phat + z2 / (2.0 * n)
    half = z * math.sqrt(phat * (1.0 - phat) / n + z2 / (4.0 * n * n))
    return (centre - half) / (1.0 + z2 / n)


def samples_to_know(share: float, n_pairs: int, delta: float) -> int:
    """The fewest samples at which a pair whose mode has share ``share`` knows (the bound
    solved for n: n > ln(2 N / delta) / (2 (share - 1/2)^2)); shares <= 1/2 never know."""
    if share <= 0.5:
        raise ValueError("a mode of share <= 1/2 never knows")
    return math.floor(math.log(2.0 * n_pairs / delta) / (2.0 * (share - 0.5) ** 2)) + 1
