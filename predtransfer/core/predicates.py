"""The knowledge transfer predicate Psi(s, d, a) (eq. 3) and its readings.

Readings (``method.prediction.predicate``): eq. 3 as printed says T_e[s,a] > t_e, the prose
says <s,a> must be novel (fewer than t_e tries), and the authors' code tests visits of s:

- NOVEL (default, the paper's prose): <d,a> seen more than t_a times and <s,a> novel, tried
  fewer than t_e times;
- LITERAL (eq. 3 as printed): T_a[d,a] > t_a and T_e[s,a] > t_e;
- AUTHORS_CODE: after the first 10 steps, <d,a> seen at least once and s visited fewer than
  t_e times before this visit. Their pair "seen at least once" is T.Values.Sum() > 1 on a
  count table whose unseen entries default to 1 (LinearEgoAlloValue.cs:224,
  ModelBasedValue.cs:13,45). How the steps and visits are counted is the config's
  (algorithm.predicate_counts): from each task's start and by departures (ours), or as the
  authors' code counts them, from the agent's creation (their counter is never reset between
  tasks) and by arrivals (the initial placement on the start is none);
- CONFIDENT: the pair's most frequent outcome is, by the bound below, its true most likely one,
  its checked predictions have not erred too often, and <s, a> is novel; it predicts that
  mode. Its counts are kept by the predictor (learners/predictor.py: record_outcome), the
  flag ``known`` by update_known here, and its checks by Algorithm 1's learn.

A new reading: its constant and name in PREDICATES, and its test in
knowledge_transfer_predicate (or, as CONFIDENT, its own query), here; the config names it.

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

from ..jit import inline_kernel
from ..learners.predictor import mode_outcome

NOVEL, LITERAL, AUTHORS_CODE, CONFIDENT = 0, 1, 2, 3
PREDICATES = {"novel": NOVEL, "literal": LITERAL, "authors_code": AUTHORS_CODE,
              "confident": CONFIDENT}
AUTHORS_CODE_QUIET_STEPS = 10  # their code transfers from its 10th step (LinearEgoAlloValue.cs:207)


@inline_kernel
def knowledge_transfer_predicate(kind, T_a_da, T_e_sa, visits_s, t, t_a, t_e):
    """Psi(s, d, a) from the experience counts, under the reading ``kind`` (not CONFIDENT,
    whose query is confident_outcome).

    AUTHORS_CODE: ``visits_s`` is the number of earlier visits of s, ``t`` the steps taken
    (algorithm.predicate_counts). Their code counts the visit on arrival, before the test
    ``visits <= t_e`` (LinearEgoAlloValue.cs, lines 200-207), so theirs fires on the first t_e
    visits; counted by arrivals, a state the agent was placed in without arriving has -1
    earlier visits, and their code never tests it (its test runs on arrival).
    """
    if kind == NOVEL:
        return T_a_da > t_a and T_e_sa < t_e
    if kind == LITERAL:
        return T_a_da > t_a and T_e_sa > t_e
    return t >= AUTHORS_CODE_QUIET_STEPS and T_a_da >= 1 and 0 <= visits_s < t_e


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


@inline_kernel
def update_known(ak, i, union):
    """Say whether pair i now knows its mode (ak.known: the mode's slot, or -1), after its
    outcome counts changed; ``union`` = union_log(N, delta)."""
    mode = mode_outcome(ak, i)
    ak.known[i] = mode if mode >= 0 and knows(ak.out_count[i, mode], ak.T_a[i], union) else -1


@inline_kernel
def confident_outcome(ek, ak, p, s, a, i):
    """The confident predicate's query: the slot of pair i's outcome to predict for <s, a>
    when the pair knows its mode (ak.known), its checks have not distrusted it
    (ak.distrusted, kept by Algorithm 1's learn) and <s, a> is novel, else -1.

    Written without branches around the reads on purpose: with each array read behind a
    condition (`if T_e < t_e and distrusted == 0: return known`), numba could not prune the
    reference counts of those reads, and this one query halves the whole kernel's speed."""
    known, distrusted, tried = ak.known[i], ak.distrusted[i], ek.T_e[s, a]
    return known if tried < p.t_e and distrusted == 0 else -1
