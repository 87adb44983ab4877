"""Spectral quantities of the chain (thesis Sects. 2.2.7-2.2.10, 2.3.5-2.3.8, App. A).

* participation ratio / localization length, Eqs 2.35-2.37;
* eigenmodal energies, Eqs A.5-A.7 and 2.41; dominant frequency Omega(k), Eqs 2.42-2.43;
* frequency binning (bin width 0.0781, Figs 2.11, 2.13);
* temporal FFT and 2D FFT of space-time signals (Fig 2.9); group-velocity curve, Eqs 2.45-2.47.
"""

from __future__ import annotations

import numpy as np

from granwave_core import _validate as V

FREQ_BIN = 2.5 / 32  # 0.078125, the thesis's "0.0781" (32 bins on [0, 2.5])


def participation_ratio(S) -> np.ndarray:
    """Participation ratio ``P_j = 1 / sum_i s_ij^4`` of each eigenvector (Eq 2.35).

    Each column is first normalized to unit Euclidean length (the thesis's condition
    ``sum_i S_ij^2 = 1``; the M-orthonormal columns of ``eigenmodes`` are not). P_j is the
    dimensionless localization length L_j (Sect. 2.2.7).

    For the ordered chain with fixed walls every mode has ``P = 2 (N + 1) / 3`` (171.33 for
    N = 256), except mode j = (N + 1) / 2 when N is odd, which has ``P = (N + 1) / 2``.

    P is scale-invariant: each column is first scaled by the power of 2 nearest below its
    ``max |s_ij|`` (exact in floating point, so the result is bit for bit that of the unscaled
    formula wherever ``s^4`` neither overflows nor underflows), which keeps amplitudes from
    1e-300 to 1e300 in range.
    """
    S = V.finite_array("S", S, ndim=2)
    if S.size == 0:
        raise ValueError(f"S must be non-empty, got shape {S.shape}")
    S = np.ldexp(S, -np.frexp(np.abs(S).max(axis=0))[1])
    s2 = S**2
    norm = s2.sum(axis=0)
    if np.any(norm == 0):
        raise ValueError("S must have no all-zero column, got one")
    return norm**2 / (s2**2).sum(axis=0)


def participation_ratio_thesis_p0(n, j=1) -> float:
    """P0 from the thesis's printed eigenvectors ``sin(i j pi / N)``, i = 1..N (Eq 2.37).

    ``(sum_i sin^2)^2 / sum_i sin^4`` evaluated numerically; it equals 2N/3 (170.667 for
    N = 256, "approx 171"). Erratum: Eq 2.37 prints the sum of sin^-4, and the vectors of
    N particles between fixed walls are sin(i j pi / (N + 1)), giving 2 (N + 1) / 3 = 171.33
    (``participation_ratio(ordered_chain_modes(N)[1])``).
    """
    n = V.positive_int("n", n, minimum=2)
    j = V.positive_int("j", j)
    s = np.sin(np.arange(1, n + 1) * j * np.pi / n)
    return float((s**2).sum() ** 2 / (s**4).sum())


def _mode_inputs(omega, S, masses):
    omega = V.positive_array("omega", omega)
    S = V.finite_array("S", S, ndim=2)
    b = V.positive_array("masses", masses)
    if S.shape != (omega.size, omega.size) or b.size != omega.size:
        raise ValueError(
            f"omega (N,), S (N, N) and masses (N,) must agree, got {omega.shape}, {S.shape}, "
            f"{b.shape}")
    return omega, S, b


def eigenmode_energy_impulse(omega, S, masses, v0, source=1) -> np.ndarray:
    """Eigenmode energies of an impulse v0 on particle ``source`` (Eq A.5 with Eq 2.29).

    ``E_j = a_j^2 omega_j^2 / 2`` with ``a_j = (S^-1 v0)_j / omega_j = b_n S_nj v0 / omega_j``,
    i.e. ``E_j = (b_n S_nj v0)^2 / 2``; constant in time, summing to ``b_n v0^2 / 2``.
    """
    omega, S, b = _mode_inputs(omega, S, masses)
    v0 = V.finite_scalar("v0", v0)
    n = int(V.particles("source", source, b.size)[0])
    a = b[n] * S[n] * v0 / omega
    return 0.5 * a**2 * omega**2


def dominant_frequency(omega, S, masses, k, *, moment=1) -> np.ndarray:
    """Dominant frequency Omega(k) of a sinusoidal initial velocity (Eqs 2.41-2.43).

    The initial velocity is ``V0(k)_i = sin(k i)``, i = 1..N (the thesis says only "a sine or
    cosine function in terms of wavenumber", Eq 2.32 and App. A; this form is our choice).
    ``A_j = (S^-1 V0)_j / omega_j`` with ``S^-1 = S^T M``, ``E_j(k) = A_j^2 omega_j^2 / 2`` and
    ``Omega(k) = M^(1)(k) = sum_j omega_j E_j / sum_j E_j`` (``moment=m`` gives M^(m), Eq 2.42).

    Parameters
    ----------
    omega, S, masses : modes (``eigenmodes``) and masses of one chain.
    k : wavenumbers (any shape), e.g. ``n pi / (N + 1)``.
    moment : order m of the moment (1 = Omega(k)).

    Returns
    -------
    Array of k's shape; NaN where all E_j vanish (e.g. k = 0). For the ordered chain and
    ``k = n pi / (N + 1)`` it is exactly ``2 sin(k / 2)`` (Eq 2.40).
    """
    omega, S, b = _mode_inputs(omega, S, masses)
    kk = V.finite_array("k", k)
    i = np.arange(1, b.size + 1)
    v0 = np.sin(np.outer(i, kk.ravel()))  # (N, K)
    E = 0.5 * (S.T @ (b[:, None] * v0)) ** 2  # (modes, K) = A_j^2 omega_j^2 / 2
    tot = E.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = (omega**moment) @ E / tot
    out[tot == 0] = np.nan
    return out.reshape(kk.shape)


def frequency_bins(width=FREQ_BIN, omega_max=2.5, *, max_bins=10**7) -> np.ndarray:
    """Bin edges ``0, width, 2 width, ...`` up to at least ``omega_max`` (Figs 2.11, 2.13);
    more than ``max_bins`` bins are refused."""
    width = V.finite_scalar("width", width, lo=0.0, lo_open=True)
    omega_max = V.finite_scalar("omega_max", omega_max, lo=0.0, lo_open=True)
    bins = np.ceil(omega_max / width - 1e-9)
    if bins > max_bins:
        raise ValueError(f"width = {width!r} would give {bins:.4g} bins up to omega_max = "
                         f"{omega_max!r}, more than max_bins = {max_bins}; pass a larger width "
                         "or max_bins=")
    nb = int(bins)
    return width * np.arange(nb + 1)


def binned_statistic(omega, values, edges):
    """Count, mean and sum of ``values`` in frequency bins (density of states, <P>, <E>).

    ``omega`` and ``values`` may have any (equal) shape, e.g. (realizations, N): all entries
    are pooled, which is the ensemble binning of Figs 2.11 and 2.13. Bins are
    [e_i, e_{i+1}) (the last one closed, as ``numpy.histogram``); entries outside are dropped.

    Returns
    -------
    counts (B,), mean (B,) (NaN for empty bins), sum (B,).
    """
    w = V.finite_array("omega", omega).ravel()
    x = V.finite_array("values", values)
    if x.shape != np.shape(omega):
        raise ValueError(f"values must have the shape of omega {np.shape(omega)}, got {x.shape}")
    e = V.increasing_grid("edges", edges)
    counts, _ = np.histogram(w, e)
    sums, _ = np.histogram(w, e, weights=x.ravel())
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(counts > 0, sums / np.maximum(counts, 1), np.nan)
    return counts, mean, sums


def temporal_fft(u, dt, omega_max=None):
    """Amplitude spectrum along the last (time) axis (Fig 2.9(a, c)).

    ``|U(omega)| = dt |rfft(u)|`` (approximates the continuous transform), angular frequency
    ``omega = 2 pi f`` from 0 to the Nyquist frequency ``pi / dt``.

    Returns
    -------
    omega (W,), ``|U|`` (..., W); truncated to ``omega <= omega_max`` if given.
    """
    u = V.finite_array("u", u)
    dt = V.finite_scalar("dt", dt, lo=0.0, lo_open=True)
    U = dt * np.abs(np.fft.rfft(u, axis=-1))
    om = 2.0 * np.pi * np.fft.rfftfreq(u.shape[-1], dt)
    if omega_max is not None:
        keep = om <= V.finite_scalar("omega_max", omega_max, lo=0.0)
        om, U = om[keep], U[..., keep]
    return om, U


def fft2d(u, dt, omega_max=None):
    """Space-time amplitude spectrum ``|U(k, omega)|`` of u (particles, time) (Fig 2.9(b, d)).

    ``U(k, omega) = dt sum_p sum_m u_p(t_m) exp(-i (omega t_m - k p))`` (the sign convention of
    Eq 2.19, so a wave travelling towards larger p appears at k > 0, omega > 0); particle
    spacing 1, k in [0, pi], omega in [0, pi/dt].

    Returns
    -------
    k (K,), omega (W,), ``|U|`` (K, W).
    """
    u = V.finite_array("u", u, ndim=2)
    dt = V.finite_scalar("dt", dt, lo=0.0, lo_open=True)
    p = u.shape[0]
    Ut = np.fft.rfft(u, axis=1)  # exp(-i omega t)
    nk = p // 2 + 1  # k_m = 2 pi m / P, m = 0..P//2, covers [0, pi]
    U = np.abs(dt * p * np.fft.ifft(Ut, axis=0)[:nk])  # exp(+i k p)
    k = 2.0 * np.pi * np.arange(nk) / p
    om = 2.0 * np.pi * np.fft.rfftfreq(u.shape[1], dt)
    if omega_max is not None:
        keep = om <= V.finite_scalar("omega_max", omega_max, lo=0.0)
        om, U = om[keep], U[:, keep]
    return k, om, U


def group_velocity_curve(p, t_max, omega_pi=2.0):
    """Highest frequency reaching particle p within ``t_max`` (Eqs 2.45-2.47).

    From ``v_g(omega) = sqrt(Omega_pi^2 - omega^2) / 2`` (Eq 2.45) and ``v_g t_max = p``
    (Eq 2.46): ``omega(p) = sqrt(Omega_pi^2 - 4 p^2 / t_max^2)``, which for Omega_pi = 2 is
    Eq 2.47, ``omega(p) = 2 sqrt(1 - p^2 / t_max^2)``. (Writing Eq 2.47 as
    ``Omega_pi sqrt(1 - p^2/t_max^2)`` is correct only for Omega_pi = 2.) NaN where
    ``2 p / t_max > Omega_pi`` (no frequency is fast enough).
    """
    t_max = V.finite_scalar("t_max", t_max, lo=0.0, lo_open=True)
    omega_pi = V.finite_scalar("omega_pi", omega_pi, lo=0.0, lo_open=True)
    p = np.asarray(p, dtype=float)
    arg = omega_pi**2 - 4.0 * p**2 / t_max**2
    with np.errstate(invalid="ignore"):
        return np.where(arg >= 0, np.sqrt(np.maximum(arg, 0.0)), np.nan)


__all__ = [
    "FREQ_BIN",
    "binned_statistic",
    "dominant_frequency",
    "eigenmode_energy_impulse",
    "fft2d",
    "frequency_bins",
    "group_velocity_curve",
    "participation_ratio",
    "participation_ratio_thesis_p0",
    "temporal_fft",
]
