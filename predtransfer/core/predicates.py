"""The knowledge transfer predicate Psi(s, d, a) (eq. 3) and its readings.

Readings (``method.prediction.predicate``): eq. 3 as printed says T_e[s,a] > t_e, and so does
the sentence after it ("experienced the environment-centric state s more than t_e times");
Section II's example says <s,a> must be novel ("only when <s, a> is a novel state-action pair
and when <d, a> has been experienced before"), and the authors' code tests visits of s:

- NOVEL (default, Section II's example): <d,a> seen more than t_a times and <s,a> novel, tried
  fewer than t_e times;
- LITERAL (eq. 3 as printed, and its sentence): T_a[d,a] > t_a and T_e[s,a] > t_e;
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

Known-ness (``method.prediction.knownness``). ``bound`` (BOUND): the pair knows its mode by
the mode bound above. ``kwik`` (KWIK, after the KWIK framework's "know what it knows"): a pair
knows after n_known consistent outcomes (all its outcomes the same; ``n_known`` 1 fits a
deterministic world, where one outcome is the whole truth); an outcome other than the pair's
most frequent one so far is a contradiction (counted in ak.contradictions) and makes the pair
unknown, and from then on it knows only by the exact per-pair bound: the mode's m of n
outcomes show its share above one half, the Clopper-Pearson interval at confidence 1 - delta
having its lower end above 1/2. That interval's lower end p_L solves
P(X >= m | n, p_L) = delta / 2 and the tail grows with p, so p_L > 1/2 exactly when

    P(X >= m | Bin(n, 1/2)) = sum_{j >= m} C(n, j) / 2^n < delta / 2        (majority_shown),

a one-sided binomial test at 1/2, with no union over the pairs (each pair's own error
probability is delta / 2; the union bound's n > 2 ln(2 N / delta) needs 13 unanimous samples
for N = 12 and 22 for the grid's 1,024 pairs). Its validation is by the real outcome as soon as
it is seen, with a threshold that is not the error rate: a pair is distrusted once a check of
its used predictions is wrong while its right checks do not show, by the same exact test, that
its predictions are right more often than not (validation_epsilon is not read).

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
BOUND, KWIK = 0, 1  # the confident predicate's known-ness (method.prediction.knownness)
KNOWNNESS = {"bound": BOUND, "kwik": KWIK}
LN2 = math.log(2.0)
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
def majority_shown(m, n, delta):
    """True when m successes of n show a share above one half: P(X >= m | Bin(n, 1/2)) <
    delta / 2, the Clopper-Pearson (1 - delta) interval's lower end above 1/2 (module
    docstring). The tail's terms C(n, j) / 2^n, j = m..n, fall by (n - j) / (j + 1) < 1 (for
    m > n / 2), so the sum stops once it reaches delta / 2 or once the terms left, at most a
    geometric series of that ratio, cannot take it there: far fewer than n - m + 1 terms
    where m is far from the boundary."""
    if n <= 0 or 2 * m <= n:
        return False
    half = 0.5 * delta
    term = math.exp(math.lgamma(n + 1.0) - math.lgamma(m + 1.0) - math.lgamma(n - m + 1.0)
                    - n * LN2)
    total = term
    j = m
    while j < n:
        if total >= half:
            return False
        ratio = (n - j) / (j + 1.0)
        if total + term * ratio / (1.0 - ratio) < half:
            return True
        term *= ratio
        total += term
        j += 1
    return total < half


@inline_kernel
def update_known(ak, p, i, before, slot, union):
    """Say whether pair i now knows its mode (ak.known: the mode's slot, or -1), after its
    outcome counts changed: the outcome just recorded in ``slot`` (-1: no room), the pair's
    most frequent outcome having been ``before`` (-1: none). ``union`` = union_log(N, delta)
    for BOUND; under KWIK an outcome other than ``before`` is a contradiction."""
    mode = mode_outcome(ak, i)
    if p.knownness == KWIK:
        if before >= 0 and slot != before:
            ak.contradictions[i] += 1
        if ak.contradictions[i] == 0:
            sure = ak.T_a[i] >= p.n_known
        else:
            sure = mode >= 0 and majority_shown(ak.out_count[i, mode], ak.T_a[i], p.conf_delta)
    else:
        sure = mode >= 0 and knows(ak.out_count[i, mode], ak.T_a[i], union)
    ak.known[i] = mode if mode >= 0 and sure else -1


@inline_kernel
def distrusts(p, checks, errors):
    """Whether a pair whose used predictions were checked ``checks`` times, ``errors`` of
    them wrong (the last check among them), is no longer trusted: BOUND, the checks' Wilson
    lower bound above epsilon; KWIK, its right checks not shown a majority (majority_shown)."""
    if p.knownness == KWIK:
        return not majority_shown(checks - errors, checks, p.conf_delta)
    return wilson_lower(errors, checks, Z95) > p.val_epsilon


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
