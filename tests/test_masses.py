"""Mass distributions with matched moments (granwave_core.chain.masses; App. C, Table 2.2)."""

import math

import numpy as np
import pytest
from scipy import stats

from granwave_core.chain import (
    distribution_moments,
    sample_masses,
    sample_moments,
    truncated_normal_moments,
)


def ensemble(xi, distribution="normal", r=500, n=256, seed=2018):
    rng = np.random.default_rng(seed)
    return np.array([sample_masses(n, xi, distribution, rng) for _ in range(r)])


# --- analytic moments ---------------------------------------------------------------------------


@pytest.mark.parametrize("xi", [0.1, 0.35, 0.5, 0.8, 1.5])
def test_truncated_normal_moments_vs_scipy(xi):
    tn = stats.truncnorm(-1.0 / xi, np.inf, loc=1.0, scale=xi)
    expected = [tn.moment(k) for k in range(1, 6)]
    np.testing.assert_allclose(truncated_normal_moments(xi), expected, rtol=1e-10)


def test_truncated_normal_moments_small_xi_and_zero():
    np.testing.assert_array_equal(truncated_normal_moments(0.0), np.ones(5))
    # truncation invisible at xi = 0.1: moments of N(1, xi^2): 1, 1 + xi^2, 1 + 3 xi^2, ...
    xi = 0.1
    np.testing.assert_allclose(truncated_normal_moments(xi, 3), [1, 1 + xi**2, 1 + 3 * xi**2],
                               rtol=1e-12)
    np.testing.assert_allclose(distribution_moments(xi, "normal", 5, truncated=False),
                               [1, 1 + xi**2, 1 + 3 * xi**2, 1 + 6 * xi**2 + 3 * xi**4,
                                1 + 10 * xi**2 + 15 * xi**4], rtol=1e-12)


@pytest.mark.parametrize("distribution", ["normal", "uniform", "binary"])
def test_first_two_moments_matched(distribution):
    """App. C: mean 1 and second moment 1 + xi^2 for all three (untruncated normal)."""
    xi = 0.3
    m = distribution_moments(xi, distribution, 2, truncated=False)
    np.testing.assert_allclose(m, [1.0, 1.0 + xi**2], rtol=1e-12)


def _standard_errors(xi, distribution, n_samples):
    m = distribution_moments(xi, distribution, 10)
    # Var(b^n) = E b^2n - (E b^n)^2
    var = np.array([m[2 * n - 1] - m[n - 1] ** 2 for n in range(1, 6)])
    return np.sqrt(np.maximum(var, 0) / n_samples)


@pytest.mark.parametrize("distribution,xi", [("normal", 0.2), ("normal", 0.5), ("normal", 0.8),
                                             ("uniform", 0.2), ("uniform", 0.5),
                                             ("binary", 0.35), ("binary", 0.8)])
def test_sampled_moments_match_analytic(distribution, xi):
    b = ensemble(xi, distribution, r=200)
    got = sample_moments(b).moments.mean(axis=0)
    expected = distribution_moments(xi, distribution, 5)
    se = _standard_errors(xi, distribution, b.size)
    assert np.all(np.abs(got - expected) <= 5 * se), (got, expected, se)


def test_table_2_2_normal_means_need_truncation():
    """Table 2.2, thesis p. (Chapter 2): ensemble mean <M1> of unscaled normal masses
    (500 chains x 256). Our redraw rule (truncation to b > 0) reproduces it within a few
    standard errors; the untruncated normal (mean exactly 1) is rejected."""
    thesis = {0.35: 1.0022, 0.5: 1.0274}  # Table 2.2, thesis p. (Chapter 2)
    for xi, m1_thesis in thesis.items():
        b = ensemble(xi)
        se = b.std() / math.sqrt(b.size)
        assert abs(b.mean() - m1_thesis) < 4 * se
        assert abs(truncated_normal_moments(xi, 1)[0] - m1_thesis) < 4 * se
    # analytic truncated mean at xi = 0.5 is 1.0276
    assert truncated_normal_moments(0.5, 1)[0] == pytest.approx(1.027624, abs=1e-6)
    se = ensemble(0.5).std() / math.sqrt(500 * 256)
    assert abs(1.0 - thesis[0.5]) > 10 * se


def test_sample_moments_shapes_and_std():
    b = ensemble(0.2, r=3, n=50)
    sm = sample_moments(b, n_max=4)
    assert sm.moments.shape == (3, 4) and sm.std.shape == (3,)
    np.testing.assert_allclose(sm.moments[:, 0], b.mean(axis=1))
    np.testing.assert_allclose(sm.std, np.sqrt(sm.moments[:, 1] - sm.moments[:, 0] ** 2))
    sm0 = sample_moments(b.T, axis=0)
    np.testing.assert_allclose(sm0.moments, sample_moments(b).moments)


# --- sampling rules -----------------------------------------------------------------------------


@pytest.mark.parametrize("distribution", ["normal", "uniform", "binary"])
def test_determinism_same_seed(distribution):
    a = sample_masses(256, 0.3, distribution, rng=np.random.default_rng(7))
    b = sample_masses(256, 0.3, distribution, rng=np.random.default_rng(7))
    c = sample_masses(256, 0.3, distribution, rng=7)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a, c)
    assert np.all(a > 0)


def test_common_random_numbers_across_xi():
    """The same standard variates for every xi: b(xi) - 1 is proportional to xi."""
    for distribution in ("uniform", "binary", "normal"):
        base = sample_masses(256, 0.1, distribution, rng=11) - 1.0
        for xi in (0.2, 0.35):
            np.testing.assert_allclose(sample_masses(256, xi, distribution, rng=11) - 1.0,
                                       base * xi / 0.1, rtol=1e-12, atol=1e-15)
    # normal with redraws: untouched positions keep the common variate
    lo = sample_masses(256, 0.2, "normal", rng=3) - 1.0
    hi = sample_masses(256, 0.8, "normal", rng=3) - 1.0
    same = np.isclose(hi, lo * 4.0)
    assert same.mean() > 0.8 and np.all(hi[~same] > -1.0)
    # the generator is advanced the same way for xi = 0 (ones) and xi > 0 (no redraw needed)
    g1, g2 = np.random.default_rng(5), np.random.default_rng(5)
    np.testing.assert_array_equal(sample_masses(10, 0.0, rng=g1), np.ones(10))
    sample_masses(10, 0.1, rng=g2)
    assert g1.random() == g2.random()


def test_binary_and_uniform_supports():
    b = sample_masses(1000, 0.35, "binary", rng=1)
    assert set(np.round(b, 12)) == {0.65, 1.35}
    u = sample_masses(1000, 0.5, "uniform", rng=1)
    assert u.min() >= 1 - math.sqrt(3) * 0.5 and u.max() <= 1 + math.sqrt(3) * 0.5


def test_normal_truncation_keeps_masses_positive():
    b = sample_masses(100000, 1.5, "normal", rng=0)
    assert np.all(b > 0)
    assert b.mean() == pytest.approx(truncated_normal_moments(1.5, 1)[0], abs=0.02)


def test_scaled_masses_have_unit_mean():
    b = sample_masses(256, 0.5, rng=4, scale=True)
    assert b.mean() == pytest.approx(1.0, abs=1e-14)


# --- bad input ----------------------------------------------------------------------------------


def test_bad_input():
    msg = r"uniform masses need xi < 1/sqrt\(3\) = 0.5774 for positive masses, got 0.8"
    with pytest.raises(ValueError, match=msg):
        sample_masses(10, 0.8, "uniform", rng=1)
    with pytest.raises(ValueError, match="binary masses need xi < 1.*got 1.0"):
        sample_masses(10, 1.0, "binary", rng=1)
    with pytest.raises(ValueError, match="xi must be >= 0.0, got -0.1"):
        sample_masses(10, -0.1, rng=1)
    with pytest.raises(ValueError, match="rng must be a numpy.random.Generator.*got None"):
        sample_masses(10, 0.1)
    with pytest.raises(ValueError, match=r"distribution must be one of .*got 'lognormal'"):
        sample_masses(10, 0.1, "lognormal", rng=1)
    with pytest.raises(ValueError, match="n must be an integer >= 1, got 0"):
        sample_masses(0, 0.1, rng=1)
    with pytest.raises(ValueError, match="uniform masses need xi"):
        distribution_moments(0.6, "uniform")
