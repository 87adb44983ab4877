"""Spectral quantities (granwave_core.chain.spectral; Eqs 2.35-2.47, App. A)."""

import numpy as np
import pytest

from granwave_core.chain import (
    FREQ_BIN,
    binned_statistic,
    dominant_frequency,
    eigenmode_energy_impulse,
    eigenmodes,
    fft2d,
    frequency_bins,
    group_velocity_curve,
    impulse_response,
    ordered_chain_modes,
    participation_ratio,
    participation_ratio_thesis_p0,
    sample_masses,
    temporal_fft,
)
from naive import naive_dominant_frequency, naive_participation_ratio

# --- participation ratio --------------------------------------------------------------------


def test_participation_ratio_ordered_even_n():
    """N = 256: every sine mode sin(i j pi / (N + 1)) has P = 2 (N + 1) / 3 = 171.33."""
    n = 256
    _, S = eigenmodes(np.ones(n))
    P = participation_ratio(S)
    np.testing.assert_allclose(P, 2 * (n + 1) / 3, rtol=1e-10)
    assert P[0] == pytest.approx(171.3333, abs=1e-4)
    assert round(P[0]) == 171  # the thesis's L_max = 171


def test_participation_ratio_ordered_odd_n_exception():
    """For odd N, mode j = (N + 1) / 2 (sin^4 sums pick up the cos(4x) term) has P = (N + 1) / 2."""
    n = 255
    _, S = ordered_chain_modes(n)
    P = participation_ratio(S)
    j = (n + 1) // 2
    assert P[j - 1] == pytest.approx((n + 1) / 2, rel=1e-10)
    others = np.delete(P, j - 1)
    np.testing.assert_allclose(others, 2 * (n + 1) / 3, rtol=1e-10)


def test_participation_ratio_thesis_formula():
    """Eq 2.37 with the printed sin(i j pi / N) gives 2N/3 = 170.667 (the thesis's value)."""
    assert participation_ratio_thesis_p0(256) == pytest.approx(170.6667, abs=1e-4)
    assert participation_ratio_thesis_p0(256) == pytest.approx(2 * 256 / 3, rel=1e-12)
    assert participation_ratio_thesis_p0(256, j=5) == pytest.approx(2 * 256 / 3, rel=1e-12)


def test_participation_ratio_vs_naive_and_scale_invariance():
    b = sample_masses(100, 0.5, rng=1)
    _, S = eigenmodes(b)
    P = participation_ratio(S)
    np.testing.assert_allclose(P, naive_participation_ratio(S), rtol=1e-12)
    np.testing.assert_allclose(participation_ratio(3.0 * S), P, rtol=1e-12)
    assert np.all((P >= 1) & (P <= 100))
    # a perfectly localized vector has P = 1, a uniform one P = N
    np.testing.assert_allclose(participation_ratio(np.eye(5)), 1.0)
    np.testing.assert_allclose(participation_ratio(np.ones((5, 1))), 5.0)


# --- energies and dominant frequency --------------------------------------------------------


def test_eigenmode_energy_impulse_sums_to_source_energy():
    b = sample_masses(128, 0.5, rng=2)
    omega, S = eigenmodes(b)
    for source in (1, 50):
        E = eigenmode_energy_impulse(omega, S, b, 0.05, source=source)
        assert E.sum() == pytest.approx(b[source - 1] * 0.05**2 / 2, rel=1e-12)
        assert np.all(E >= 0)


def test_eigenmode_energy_matches_time_domain():
    """E_j = a_j^2 omega_j^2 / 2 equals the energy of mode j extracted from u(t), v(t)."""
    b = sample_masses(64, 0.35, rng=3)
    omega, S = eigenmodes(b)
    ds = impulse_response(b, 0.05, np.array([0.0, 17.3]))
    u, v = ds.u.values[:, 1], ds.v.values[:, 1]
    z, dz = S.T @ (b * u), S.T @ (b * v)
    E_t = 0.5 * (dz**2 + omega**2 * z**2)
    np.testing.assert_allclose(E_t, eigenmode_energy_impulse(omega, S, b, 0.05), atol=1e-16)


def test_dominant_frequency_ordered_oracle():
    """Ordered chain, k = n pi / (N + 1): V0 is eigenvector n, Omega(k) = 2 sin(k / 2) (Eq 2.40)."""
    n = 256
    omega, S = eigenmodes(np.ones(n))
    m = np.arange(1, n + 1)
    k = m * np.pi / (n + 1)
    np.testing.assert_allclose(dominant_frequency(omega, S, np.ones(n), k), 2 * np.sin(k / 2),
                               rtol=1e-9)
    # second moment of a single-mode spectrum is omega^2
    np.testing.assert_allclose(dominant_frequency(omega, S, np.ones(n), k[:5], moment=2),
                               (2 * np.sin(k[:5] / 2)) ** 2, rtol=1e-9)
    assert np.isnan(dominant_frequency(omega, S, np.ones(n), 0.0))


def test_dominant_frequency_vs_naive_and_shape():
    b = sample_masses(80, 0.35, rng=4)
    omega, S = eigenmodes(b)
    k = np.linspace(0.05, np.pi, 13)
    got = dominant_frequency(omega, S, b, k)
    np.testing.assert_allclose(got, naive_dominant_frequency(omega, S, b, k), rtol=1e-9)
    assert dominant_frequency(omega, S, b, k.reshape(13, 1)).shape == (13, 1)


# --- binning ----------------------------------------------------------------------------------


def test_frequency_bins():
    assert FREQ_BIN == 0.078125
    e = frequency_bins()
    assert e.size == 33 and e[0] == 0.0 and e[-1] == pytest.approx(2.5)
    np.testing.assert_allclose(np.diff(e), FREQ_BIN)
    assert frequency_bins(0.5, 1.2)[-1] == pytest.approx(1.5)


def test_binned_statistic_pools_realizations():
    w = np.array([[0.01, 0.05, 0.2], [0.1, 0.9, 3.0]])
    x = np.array([[1.0, 3.0, 5.0], [2.0, 4.0, 6.0]])
    counts, mean, total = binned_statistic(w, x, [0.0, 0.1, 0.2, 1.0])
    np.testing.assert_array_equal(counts, [2, 1, 2])
    np.testing.assert_allclose(total, [4.0, 2.0, 9.0])
    np.testing.assert_allclose(mean, [2.0, 2.0, 4.5])
    counts, mean, _ = binned_statistic(w, x, [5.0, 6.0])
    assert counts[0] == 0 and np.isnan(mean[0])


def test_density_of_states_ordered_chain():
    omega, _ = eigenmodes(np.ones(256))
    counts, _, _ = binned_statistic(omega, np.ones(256), frequency_bins())
    assert counts.sum() == 256
    # DOS of the ordered chain ~ 1/sqrt(4 - w^2): rises towards the band edge
    assert counts[24] > counts[2]


# --- FFTs -------------------------------------------------------------------------------------


def test_temporal_fft_peak():
    dt = 0.05
    t = np.arange(4096) * dt
    w0 = 2 * np.pi * 200 / (4096 * dt)  # on the FFT grid
    om, U = temporal_fft(np.array([np.sin(w0 * t), 2 * np.cos(w0 * t)]), dt)
    assert om[np.argmax(U[0])] == pytest.approx(w0)
    assert U[1].max() == pytest.approx(2 * U[0].max(), rel=1e-9)
    om2, U2 = temporal_fft(np.sin(w0 * t), dt, omega_max=3.0)
    assert om2.max() <= 3.0 and U2.shape == om2.shape
    assert om[-1] == pytest.approx(np.pi / dt)


def test_fft2d_travelling_wave():
    """u_p = cos(w t - k p) peaks at (k, w), k > 0 (Eq 2.19 sign convention)."""
    n, dt, nt = 64, 0.1, 1024
    k0 = 2 * np.pi * 10 / n
    w0 = 2 * np.pi * 50 / (nt * dt)
    p = np.arange(1, n + 1)[:, None]
    t = np.arange(nt) * dt
    k, om, U = fft2d(np.cos(w0 * t - k0 * p), dt)
    assert k[0] == 0.0 and k[-1] == pytest.approx(np.pi) and U.shape == (k.size, om.size)
    ik, iw = np.unravel_index(np.argmax(U), U.shape)
    assert k[ik] == pytest.approx(k0) and om[iw] == pytest.approx(w0)
    # the wave travelling the other way is at k = k0 only after sign flip: not in [0, pi] x w>0
    k2, om2, U2 = fft2d(np.cos(w0 * t + k0 * p), dt)
    assert U2[ik, iw] < 1e-6 * U[ik, iw]


def test_fft2d_ordered_chain_dispersion():
    """2D FFT of the ordered-chain impulse response lies on omega = 2 sin(k/2) (Fig 2.9(b))."""
    t = np.linspace(0, 256, 8192)
    ds = impulse_response(np.ones(256), 0.05, t)
    k, om, U = fft2d(ds.u.values, t[1] - t[0], omega_max=2.5)
    rows = (k > 0.3) & (k < 2.5)
    wpk = om[np.argmax(U[rows], axis=1)]
    np.testing.assert_allclose(wpk, 2 * np.sin(k[rows] / 2), atol=0.05)


def test_group_velocity_curve():
    assert group_velocity_curve(0, 256) == pytest.approx(2.0)
    assert group_velocity_curve(128, 256) == pytest.approx(2 * np.sqrt(0.75))
    np.testing.assert_allclose(group_velocity_curve(np.array([0, 100, 200]), 256),
                               2 * np.sqrt(1 - np.array([0, 100, 200]) ** 2 / 256**2))
    assert np.isnan(group_velocity_curve(300, 256))
    # general Omega_pi from Eq 2.45: v_g(omega) = sqrt(Omega_pi^2 - omega^2) / 2 = p / t_max
    w = group_velocity_curve(50, 256, omega_pi=1.8)
    assert np.sqrt(1.8**2 - w**2) / 2 == pytest.approx(50 / 256)


def test_bad_input():
    with pytest.raises(ValueError, match=r"values must have the shape of omega \(3,\), got \(2,\)"):
        binned_statistic(np.ones(3), np.ones(2), [0, 1])
    with pytest.raises(ValueError, match="edges must be strictly increasing"):
        binned_statistic(np.ones(3), np.ones(3), [0, 1, 1])
    with pytest.raises(ValueError, match="dt must be > 0.0, got -0.1"):
        temporal_fft(np.ones(8), -0.1)
    with pytest.raises(ValueError, match=r"omega \(N,\), S \(N, N\) and masses \(N,\) must agree"):
        dominant_frequency(np.ones(3), np.eye(3), np.ones(4), 0.1)
    with pytest.raises(ValueError, match="source must lie in 1..3"):
        eigenmode_energy_impulse(np.ones(3), np.eye(3), np.ones(3), 0.05, source=4)
    with pytest.raises(ValueError, match="width must be > 0.0, got 0.0"):
        frequency_bins(0.0)
