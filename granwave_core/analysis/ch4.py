"""Chapter 4 reductions shared by the figures and the claims: vDOS peaks and cutoffs, the
attenuation exponent, the lattice-model fits (Eqs 4.4-4.5) and the numerical band edges.

Every function takes stored datasets (``ch4_vdos``, ``ch4_modes``, ``ch4_waves``) or plain
arrays; nothing here recomputes physics.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import least_squares
from scipy.signal import find_peaks

from granwave_core.disks.lattice import K_MAX_L, lattice_dispersion

#: Number of delete-one-block jackknife blocks over the vDOS configurations.
N_JK_BLOCKS = 10

#: Fit range of the attenuation exponent gamma ~ k^a (k in 1/d0; the Rayleigh regime is the
#: long-wavelength end, below the first dips of the phase speeds).
GAMMA_FIT_K = (0.1, 1.3)
GAMMA_ALT_K = ((0.1, 1.0), (0.2, 1.3), (0.1, 1.6))

#: Smoothing of the averaged vDOS before peak search: a running mean over this many bins.
PEAK_SMOOTH_BINS = 3


def jackknife(values_fn, n: int, n_blocks: int = N_JK_BLOCKS):
    """Delete-one-block jackknife of a statistic of configurations ``0..n-1``.

    ``values_fn(index_array) -> array`` computes the statistic on a subset. Returns
    ``(full, se)``.
    """
    full = np.asarray(values_fn(np.arange(n)), dtype=float)
    nb = min(n_blocks, n)
    if nb < 2:
        return full, np.full_like(full, np.nan)
    blocks = np.array_split(np.arange(n), nb)
    reps = np.stack([np.asarray(values_fn(np.setdiff1d(np.arange(n), b)), dtype=float)
                     for b in blocks])
    se = np.sqrt((nb - 1) / nb * ((reps - reps.mean(0)) ** 2).sum(0))
    return full, se


def _smooth(g, w=PEAK_SMOOTH_BINS):
    if w <= 1:
        return np.asarray(g, dtype=float)
    ker = np.ones(w) / w
    return np.convolve(np.asarray(g, dtype=float), ker, mode="same")


def peak_position(omega, g) -> float:
    """Frequency of the highest maximum of g (smoothed, parabolic refinement)."""
    s = _smooth(g)
    i = int(np.argmax(s))
    if 0 < i < s.size - 1:
        a, b, c = s[i - 1], s[i], s[i + 1]
        den = a - 2 * b + c
        off = 0.5 * (a - c) / den if den != 0 else 0.0
        return float(omega[i] + off * (omega[1] - omega[0]))
    return float(omega[i])


def local_maxima(omega, g, *, min_prominence: float) -> np.ndarray:
    """Frequencies of the local maxima of smoothed g with prominence >= ``min_prominence``."""
    s = _smooth(g)
    idx, _ = find_peaks(s, prominence=min_prominence)
    return np.asarray(omega)[idx]


def vdos_mean(vdos, case):
    """Configuration-averaged g(omega) of one rho case."""
    return vdos["g"].sel(case=case).mean("realization").values


def vdos_peak(vdos, case):
    """Highest-peak frequency of the averaged vDOS and its jackknife SE over configurations."""
    g = vdos["g"].sel(case=case).values  # (realization, omega)
    om = vdos["omega"].values
    return jackknife(lambda idx: peak_position(om, g[idx].mean(0)), g.shape[0])


def second_peak(vdos, case, *, k_se: float = 3.0):
    """Local maxima of the averaged vDOS above the main one, kept when their prominence exceeds
    ``k_se`` times the jackknife SE of g at the peak. Returns ``(omegas, prominences, se)``."""
    g = vdos["g"].sel(case=case).values
    om = vdos["omega"].values
    mean, se = jackknife(lambda idx: _smooth(g[idx].mean(0)), g.shape[0])
    idx, props = find_peaks(mean, prominence=0.0)
    keep = props["prominences"] > k_se * se[idx]
    return om[idx][keep], props["prominences"][keep], se[idx][keep]


def cutoff(vdos, case):
    """omega_c: configuration mean of the largest eigenfrequency, with its SE."""
    w = vdos["omega_max"].sel(case=case).values
    return float(w.mean()), float(w.std(ddof=1) / np.sqrt(w.size)) if w.size > 1 else np.nan


# ------------------------------------------------------------------------------------------
# waves: fitted dispersion and attenuation


def fit_table(waves, mode, rho):
    """Fitted omega(k), gamma(k) and their uncertainties for one mode and rho (dims k)."""
    sel = dict(mode=mode, rho=rho)
    return {v: waves[v].sel(**sel).values
            for v in ("omega_fit", "gamma_fit", "omega_unc", "gamma_unc", "fit_rms")} | {
        "k": waves["k"].values}


def power_law(k, y, se, k_range):
    """Weighted least-squares slope of log y vs log k for k in ``k_range``: ``(a, se_a, n)``."""
    k, y, se = map(np.asarray, (k, y, se))
    m = (k >= k_range[0]) & (k <= k_range[1]) & (y > 0) & np.isfinite(y)
    if m.sum() < 3:
        return np.nan, np.nan, int(m.sum())
    x, ly = np.log(k[m]), np.log(y[m])
    sl = np.where(np.isfinite(se[m]) & (se[m] > 0), se[m] / y[m], np.nanmedian(se[m] / y[m]))
    w = 1.0 / np.maximum(sl, 1e-6) ** 2
    X = np.stack([np.ones_like(x), x], 1)
    cov = np.linalg.inv(X.T @ (w[:, None] * X))
    beta = cov @ X.T @ (w * ly)
    res = ly - X @ beta
    chi2 = float((w * res ** 2).sum() / max(m.sum() - 2, 1))
    return float(beta[1]), float(np.sqrt(cov[1, 1] * max(chi2, 1.0))), int(m.sum())


def attenuation_exponent(waves, mode, rho, k_range=GAMMA_FIT_K, alt=GAMMA_ALT_K):
    """Exponent a of gamma(k) ~ k^a: value, statistical SE, and the largest change over the
    alternative fit ranges (systematic)."""
    f = fit_table(waves, mode, rho)
    a, se, n = power_law(f["k"], f["gamma_fit"], f["gamma_unc"], k_range)
    syst = max((abs(power_law(f["k"], f["gamma_fit"], f["gamma_unc"], r)[0] - a)
                for r in alt), default=0.0)
    return a, se, float(syst), n


# ------------------------------------------------------------------------------------------
# lattice model fits (Eqs 4.4, 4.5)


def fit_rt_model(k, omega, unc, rho, *, l0=0.45, c0=0.75):
    """Least-squares (c_r, l) of Eq 4.5 to the RT branch points ``(k, omega, unc, rho)``
    (1-D arrays of equal length). Returns ``(c_r, l, se_c_r, se_l)``."""
    k, omega, unc, rho = map(np.asarray, (k, omega, unc, rho))
    s = np.where(np.isfinite(unc) & (unc > 0), unc, np.nanmedian(unc))

    def resid(p):
        c, ll = p
        model = np.array([lattice_dispersion(kk, rr, c_t=1.0, c_r=c, l=ll)[1]
                          for kk, rr in zip(k, rho)])
        return (model - omega) / s

    r = least_squares(resid, [c0, l0], bounds=([0.1, 0.2], [1.5, 1.0]))
    J = r.jac
    dof = max(k.size - 2, 1)
    cov = np.linalg.pinv(J.T @ J) * max((r.fun ** 2).sum() / dof, 1.0)
    return float(r.x[0]), float(r.x[1]), float(np.sqrt(cov[0, 0])), float(np.sqrt(cov[1, 1]))


def fit_tr_model(k, omega, unc, rho, *, l):  # noqa: E741
    """Least-squares c_t of Eq 4.4 at fixed l. Returns ``(c_t, se_c_t)``."""
    k, omega, unc, rho = map(np.asarray, (k, omega, unc, rho))
    s = np.where(np.isfinite(unc) & (unc > 0), unc, np.nanmedian(unc))
    base = np.array([lattice_dispersion(kk, rr, c_t=1.0, c_r=1.0, l=l)[0]
                     for kk, rr in zip(k, rho)])
    w = 1.0 / s ** 2
    c = float((w * base * omega).sum() / (w * base ** 2).sum())
    res = (c * base - omega) / s
    dof = max(k.size - 1, 1)
    se = float(np.sqrt(max((res ** 2).sum() / dof, 1.0) / (w * base ** 2).sum()))
    return c, se


def k_max(l):  # noqa: E741
    """Zone-boundary wavenumber of the model, pi / (2 l)."""
    return K_MAX_L / l
