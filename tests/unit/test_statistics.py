"""The bootstrap intervals behind every band and claim, against their known coverage."""
import numpy as np
import pytest
from scipy import stats

from predtransfer.analysis.statistics import bootstrap_mean_ci


def test_percentile_bootstrap_covers_the_mean_about_95_percent_of_the_time():
    """2,000 samples of 50 normal values with mean 3: the 95% percentile interval of the mean
    contains 3 in about 94.2% of them. (The percentile interval is the normal one with the
    plug-in standard deviation, so it covers P(|t_49| < 1.96 sqrt(49/50)) = P(|t_49| < 1.940)
    = 0.942.) 2,000 repeats have a standard error of 0.5%: 92.5%-96% is 3 of them either side.
    A 90% interval (percentiles 5, 95) would cover 89%; a 99% one 98.6%."""
    rng = np.random.default_rng(0)
    hits = 0
    for i in range(2000):
        x = rng.normal(3.0, 2.0, 50)
        mean, lo, hi = bootstrap_mean_ci(x, 1000, seed=i)
        assert mean == x.mean()
        hits += lo <= 3.0 <= hi
    assert 0.925 <= hits / 2000 <= 0.96


def test_intervals_over_an_axis_are_per_column_and_seeded():
    """Curves: one interval per step (column). The same seed gives the same interval."""
    rng = np.random.default_rng(1)
    table = rng.normal(0, 1, (20, 3)) + np.array([0.0, 10.0, -10.0])
    mean, lo, hi = bootstrap_mean_ci(table, 500, seed=4)
    assert mean.shape == lo.shape == hi.shape == (3,)
    assert (lo < mean).all() and (mean < hi).all()
    assert np.allclose(mean, [0, 10, -10], atol=1)
    again = bootstrap_mean_ci(table, 500, seed=4)
    assert all(np.array_equal(a, b) for a, b in zip((mean, lo, hi), again))
    for j in range(3):  # each column as if alone (the same resampled rows)
        one = bootstrap_mean_ci(table[:, j], 500, seed=4)
        assert np.allclose(one, (mean[j], lo[j], hi[j]), rtol=1e-12)


@pytest.mark.parametrize("shape", [(20,), (20, 300), (5, 3), (2,)])
def test_the_bootstrap_is_scipys_percentile_bootstrap(shape):
    """metrics.bootstrap_mean_ci computes scipy.stats.bootstrap's percentile interval of the
    mean by a matrix product: the very same resamples and quantiles, so equal up to rounding."""
    values = np.random.default_rng(3).normal(50.0, 20.0, size=shape)
    mean, lo, hi = bootstrap_mean_ci(values, 2000, 11)
    ref = stats.bootstrap((values,), np.mean, n_resamples=2000, axis=0, vectorized=True,
                          confidence_level=0.95, method="percentile",
                          rng=np.random.default_rng(11)).confidence_interval
    assert np.allclose(lo, ref.low, rtol=1e-12, atol=1e-10)
    assert np.allclose(hi, ref.high, rtol=1e-12, atol=1e-10)
    assert np.allclose(mean, values.mean(axis=0), rtol=1e-15)
