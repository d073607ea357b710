"""The confident predicate's bounds (predtransfer/confidence.py) against hand-derived values."""
import math

import pytest
from scipy.stats import binomtest

from predtransfer import confidence as cf


def test_unanimous_pairs_need_13_samples_for_12_pairs_at_delta_5_percent():
    """By hand: 1 - sqrt(ln(480) / (2 n)) > 1/2 <=> n > 2 ln 480 = 12.35."""
    assert 2 * math.log(480) == pytest.approx(12.347, abs=1e-3)
    assert not cf.knows(12, 12, 12, 0.05)
    assert cf.knows(13, 13, 12, 0.05)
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


def test_a_split_pair_never_knows():
    for n in (1, 10, 10_000):
        assert not cf.knows(n // 2, n, 12, 0.05)
    assert not cf.knows(0, 0, 12, 0.05)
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
