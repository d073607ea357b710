"""The knowledge transfer predicate's readings at their boundaries, and the confident
predicate's bounds (core/predicates.py), against hand-derived values and scipy."""
import math

import pytest
from scipy.stats import binomtest

from predtransfer.core import predicates as cf
from predtransfer.core.predicates import (
    AUTHORS_CODE,
    LITERAL,
    NOVEL,
    knowledge_transfer_predicate,
)

# The knowledge transfer predicate at its exact boundaries, for t_a = 5, t_e = 10. Expected
# values written out by hand from each reading's rule (methods.py):
#   novel: T_a > t_a and T_e < t_e;  literal (eq. 3 as printed): T_a > t_a and T_e > t_e;
#   authors_code (LinearEgoAlloValue.cs:200-207): t >= 10, T_a >= 1, and their count of visits
#   to s, which includes the present arrival (visits before it + 1), <= t_e; so with 9 earlier
#   visits theirs is 10 <= 10 (fires), with 10 it is 11 (does not).
T_A, T_E = 5, 10


#                 T_e (or visits) = 9      10     11
NOVEL_TABLE = {4: (False, False, False),
               5: (False, False, False),
               6: (True, False, False)}


LITERAL_TABLE = {4: (False, False, False),
                 5: (False, False, False),
                 6: (False, False, True)}


AUTHORS_TABLE = {0: (False, False, False),     # T_a = 0: never experienced
                 1: (True, False, False),
                 2: (True, False, False)}


@pytest.mark.parametrize("kind, table", [(NOVEL, NOVEL_TABLE), (LITERAL, LITERAL_TABLE)])
def test_predicate_boundaries(kind, table):
    for T_a, row in table.items():
        for T_e, expected in zip((T_E - 1, T_E, T_E + 1), row):
            # visits and t play no part in these readings: extreme values change nothing
            for visits, t in ((0, 0), (10 ** 6, 10 ** 6)):
                got = knowledge_transfer_predicate(kind, T_a, T_e, visits, t, T_A, T_E)
                assert got is expected, (T_a, T_e, visits, t)


def test_authors_code_predicate_boundaries():
    for T_a, row in AUTHORS_TABLE.items():
        for visits, expected in zip((T_E - 1, T_E, T_E + 1), row):
            for T_e in (0, 10 ** 6):  # T_e plays no part in this reading
                assert knowledge_transfer_predicate(AUTHORS_CODE, T_a, T_e, visits, 10, T_A,
                                                    T_E) is expected
                # quiet for the first 10 steps of a task (t = 0..9)
                assert knowledge_transfer_predicate(AUTHORS_CODE, T_a, T_e, visits, 9, T_A,
                                                    T_E) is False
                # counted by arrivals, a placement without arrival has -1 earlier visits:
                # their code makes no test there
                assert knowledge_transfer_predicate(AUTHORS_CODE, T_a, T_e, -1, 10, T_A,
                                                    T_E) is False


def test_unanimous_pairs_need_13_samples_for_12_pairs_at_delta_5_percent():
    """By hand: 1 - sqrt(ln(480) / (2 n)) > 1/2 <=> n > 2 ln 480 = 12.35."""
    assert 2 * math.log(480) == pytest.approx(12.347, abs=1e-3)
    union = cf.union_log(12, 0.05)
    assert union == pytest.approx(math.log(480))
    assert not cf.knows(12, 12, union)
    assert cf.knows(13, 13, union)
    assert cf.samples_to_know(1.0, 12, 0.05) == 13


@pytest.mark.parametrize("share,n_pairs,delta", [(1.0, 256, 0.05), (0.9, 12, 0.05),
                                                  (0.75, 1024, 0.01), (0.6, 64, 0.1)])
def test_the_count_threshold_is_the_formula_solved_for_n(share, n_pairs, delta):
    """knows() switches at exactly samples_to_know(), for a mode of that share (m = share n,
    checked where share n is whole)."""
    n = cf.samples_to_know(share, n_pairs, delta)
    bound = math.log(2 * n_pairs / delta) / (2 * (share - 0.5) ** 2)
    assert n - 1 <= bound < n
    assert share - cf.mode_margin(n, n_pairs, delta) > 0.5
    assert share - cf.mode_margin(n - 1, n_pairs, delta) <= 0.5
    # the kernel's square-free form agrees (m = share n rounded: whole where it matters)
    union = cf.union_log(n_pairs, delta)
    assert cf.knows(math.ceil(share * n), n, union)
    assert not cf.knows(math.floor(share * (n - 1)), n - 1, union)


def test_a_split_pair_never_knows():
    for n in (1, 10, 10_000):
        assert not cf.knows(n // 2, n, cf.union_log(12, 0.05))
    assert not cf.knows(0, 0, cf.union_log(12, 0.05))
    with pytest.raises(ValueError):
        cf.samples_to_know(0.5, 12, 0.05)


@pytest.mark.parametrize("errors,n", [(0, 5), (1, 10), (3, 20), (10, 10), (7, 50)])
def test_wilson_lower_bound_equals_scipys(errors, n):
    """scipy's binomtest(...).proportion_ci(method='wilson') is the independent oracle."""
    expected = binomtest(errors, n).proportion_ci(0.95, method="wilson").low
    assert cf.wilson_lower(errors, n, cf.Z95) == pytest.approx(expected, abs=1e-12)


def test_wilson_by_hand_and_at_the_edges():
    """0 errors in n: the lower end is exactly 0; 1 in 1: 1 / (1 + z^2) = 0.2065."""
    assert cf.wilson_lower(0, 7, cf.Z95) == pytest.approx(0.0, abs=1e-15)
    assert cf.wilson_lower(1, 1, cf.Z95) == pytest.approx(1 / (1 + cf.Z95 ** 2))
    assert cf.wilson_lower(0, 0, cf.Z95) == 0.0


def test_one_wrong_check_distrusts_a_pair_and_one_in_twenty_does_not():
    """By hand: 1 wrong of 1 has a Wilson lower end of 1/(1 + z^2) = 0.21 > 0.05; 1 of 20,
    0.0089 < 0.05 (scipy's value in the test above)."""
    assert cf.wilson_lower(1, 1, cf.Z95) > 0.05
    assert cf.wilson_lower(1, 20, cf.Z95) < 0.05
    assert cf.wilson_lower(3, 20, cf.Z95) > 0.05


# ------------------------------------------------------- the kwik known-ness's exact bound
def _scipy_shows_majority(m, n, delta):
    return n > 0 and binomtest(m, n).proportion_ci(1 - delta, method="exact").low > 0.5


def _scipy_boundary(n, delta):
    """The least m whose Clopper-Pearson lower end (scipy's) lies above 1/2, n + 1 if none: by
    bisection, the lower end rising with m (a property of the interval)."""
    lo, hi = 0, n + 1  # the boundary is in [lo, hi]
    while lo < hi:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if _scipy_shows_majority(mid, n, delta) else (mid + 1, hi)
    return lo


@pytest.mark.parametrize("delta", [0.05, 0.01, 0.2])
def test_majority_shown_is_clopper_pearson_above_one_half_as_scipy_computes_it(delta):
    """scipy's binomtest(m, n).proportion_ci(1 - delta, method='exact') is the independent
    oracle: the kernel's decision is its lower end above 1/2, for every m of n <= 120 (against
    scipy's boundary, found by bisection, checked on both of its sides) and around the
    boundary at large n (where the kernel stops summing early)."""
    for n in range(121):
        boundary = _scipy_boundary(n, delta)
        for m in range(n + 1):
            assert cf.majority_shown(m, n, delta) == (m >= boundary), (m, n, boundary)
        for m in (boundary - 1, boundary):  # the bisection's answer, tested directly
            if 0 <= m <= n:
                assert cf.majority_shown(m, n, delta) == _scipy_shows_majority(m, n, delta)
    for n in (500, 2_000, 20_000):
        centre = int(n / 2 + 1.96 * math.sqrt(n) / 2)
        for m in [*range(centre - 40, centre + 40), n - 1, n]:
            assert cf.majority_shown(m, n, delta) == _scipy_shows_majority(m, n, delta), (m, n)


def test_majority_shown_by_hand():
    """Unanimous: 2^-n < 0.025 from n = 6 (2^-5 = 0.031); one dissent: (n + 1) / 2^n < 0.025
    from n = 9 (10/512; 9/256 = 0.035 at n = 8); a tie or less never."""
    assert not cf.majority_shown(5, 5, 0.05) and cf.majority_shown(6, 6, 0.05)
    assert not cf.majority_shown(7, 8, 0.05) and cf.majority_shown(8, 9, 0.05)
    assert not cf.majority_shown(5, 10, 0.05) and not cf.majority_shown(0, 0, 0.05)
