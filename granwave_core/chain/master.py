"""Master equation for the binned spectral energy (thesis Sect. 3.3.2, Eqs 3.38-3.42).

``d ê / dt = Q ê`` (Eq 3.42). Convention used here: ``Q[s, r]`` is the rate at which bin s
gains energy from bin r (column r = the source bin), so that with bin r agitated alone
(``ê(0) = e_r``) ``dê_s/dt(0) = Q[s, r]``. (The thesis names the same number ``Q_rs`` and its
text and Fig 3.15 caption describe the direction of the transfer in opposite ways.)

The column of an agitated bin r is measured from the standing-wave ensemble (a mode in bin r):

* Procedure 1 (the first ``n_steps`` = 80 output samples): ``ê_r = 1 - Q_RR t`` and
  ``ê_s = Q_rs t`` (least squares through the fixed intercept); ``Q[r, r] = -Q_RR``,
  ``Q[s, r] = Q_rs``.
* Procedure 2: ``ê_r = exp(-x1 t) + y1`` and ``ê_s = x2 (1 - exp(-t / y2))``; by Taylor
  expansion at t = 0, ``Q[r, r] = -x1`` and ``Q[s, r] = x2 / y2``. The printed decay form starts
  at 1 + y1, not at the normalized 1 it claims to fit; ``decay_form="consistent"`` fits
  ``(1 - y1) exp(-x1 t) + y1`` instead (then ``Q[r, r] = -(1 - y1) x1``).

:func:`q_matrices` assembles both matrices from the responses to one standing-wave mode per
agitated bin (Sect. 3.3.2, Figs 3.15 and 3.17).
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy import linalg, optimize

from granwave_core.chain.energy import N_BINS, bin_of_mode

__all__ = [
    "fit_procedure1",
    "fit_procedure2_decay",
    "fit_procedure2_rise",
    "procedure2_column",
    "q_matrices",
    "assemble_q",
    "integrate_master",
    "master_distance",
]


def _through_origin(t, y):
    """Slope of y = a t by least squares and its standard error."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    stt = np.sum(t * t)
    a = np.sum(t * y) / stt
    dof = max(t.size - 1, 1)
    s2 = np.sum((y - a * t) ** 2) / dof
    return a, np.sqrt(s2 / stt)


def fit_procedure1(t, e, agitated, n_steps=80):
    """Procedure 1 of Sect. 3.3.2 on one ensemble-mean response (the Q of Fig 3.15): fits
    ``ê_r = 1 - Q_RR t`` and ``ê_s = Q_rs t`` to the first ``n_steps`` samples.

    Parameters
    ----------
    t : (T,) times starting at 0.
    e : (B, T) normalized binned energies ⟨ê^(s)(t)⟩.
    agitated : 0-based agitated bin r.
    n_steps : number of output samples used (thesis 80).

    Returns
    -------
    q : (B,) the column Q[:, r] (Q[r, r] = -Q_RR).
    se : (B,) least-squares standard errors.
    """
    t = np.asarray(t, float)[:n_steps]
    e = np.asarray(e, float)[:, :n_steps]
    q = np.empty(e.shape[0])
    se = np.empty(e.shape[0])
    for s in range(e.shape[0]):
        y = 1.0 - e[s] if s == agitated else e[s]
        a, sa = _through_origin(t, y)
        q[s], se[s] = (-a if s == agitated else a), sa
    return q, se


def _decay_printed(t, x1, y1):
    return np.exp(-x1 * t) + y1


def _decay_consistent(t, x1, y1):
    return (1.0 - y1) * np.exp(-x1 * t) + y1


def _rise(t, x2, y2):
    return x2 * (1.0 - np.exp(-t / y2))


def fit_procedure2_decay(t, e, decay_form="printed"):
    """Procedure 2 of Sect. 3.3.2 for the agitated bin: fit ``exp(-x1 t) + y1`` (printed) or
    ``(1 - y1) exp(-x1 t) + y1``; returns ``(x1, y1), (se_x1, se_y1)`` (NaN on failure)."""
    f = _decay_printed if decay_form == "printed" else _decay_consistent
    t = np.asarray(t, float)
    e = np.asarray(e, float)
    y1_0 = float(np.mean(e[-max(t.size // 5, 1):]))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            p, cov = optimize.curve_fit(f, t, e, p0=(0.3, y1_0),
                                        bounds=([0.0, -1.0], [50.0, 2.0]), maxfev=20000)
        return p, np.sqrt(np.diag(cov))
    except (RuntimeError, ValueError):
        return np.array([np.nan, np.nan]), np.array([np.nan, np.nan])


def fit_procedure2_rise(t, e):
    """Procedure 2 of Sect. 3.3.2 for a receiving bin: fit ``x2 (1 - exp(-t / y2))``; returns
    ``(x2, y2), (se_x2, se_y2)`` (NaN on failure)."""
    t = np.asarray(t, float)
    e = np.asarray(e, float)
    x2_0 = max(float(np.mean(e[-max(t.size // 5, 1):])), 1e-8)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            p, cov = optimize.curve_fit(_rise, t, e, p0=(x2_0, 2.0),
                                        bounds=([0.0, 1e-3], [2.0, 1e4]), maxfev=20000)
        return p, np.sqrt(np.diag(cov))
    except (RuntimeError, ValueError):
        return np.array([np.nan, np.nan]), np.array([np.nan, np.nan])


def procedure2_column(t, e, agitated, decay_form="printed", rows=None):
    """Column Q[:, r] from Procedure 2 of Sect. 3.3.2 (the Q of Fig 3.17) plus the fit
    parameters (B, 2) (x1, y1 in the agitated row, x2, y2 elsewhere). ``rows``: fit only these
    receiving bins (the others are NaN); default all."""
    e = np.asarray(e, float)
    q = np.full(e.shape[0], np.nan)
    par = np.full((e.shape[0], 2), np.nan)
    for s in range(e.shape[0]) if rows is None else rows:
        if s == agitated:
            (x1, y1), _ = fit_procedure2_decay(t, e[s], decay_form)
            par[s] = x1, y1
            q[s] = -x1 if decay_form == "printed" else -(1.0 - y1) * x1
        else:
            (x2, y2), _ = fit_procedure2_rise(t, e[s])
            par[s] = x2, y2
            q[s] = x2 / y2
    return q, par


def q_matrices(e_fine, t_fine, modes, n, step, n_steps=80, t_fit2=40.0, decay_form="printed",
               proc2=True, step2=2):
    """Q by Procedures 1 and 2 (Sect. 3.3.2) from the ensemble-mean responses to standing waves.

    Column r of Q is measured from the mode that agitates bin r (``bin_of_mode``).

    Parameters
    ----------
    e_fine : (M, B, T) normalized binned energies ⟨ê^(s)(t)⟩ (Eq 3.41), one (B, T) per mode.
    t_fine : (T,) their time grid, starting at 0.
    modes : the M standing-wave modes (Eq 3.23).
    n : chain length N (the wavenumber of a mode is 2 pi mode / (N + 1)).
    step : Procedure 1 uses every ``step``-th sample (output step ``step * dt``) and the first
        ``n_steps`` of them (:func:`fit_procedure1`).
    t_fit2, step2 : Procedure 2 fits ``t <= t_fit2`` at every ``step2``-th sample
        (:func:`procedure2_column` with ``decay_form``).
    proc2 : False skips Procedure 2 (its outputs stay NaN).

    Returns
    -------
    q1, q1_se : (B, B) Procedure-1 matrix and the least-squares SEs of its entries.
    q2 : (B, B) Procedure-2 matrix.
    par2 : (B, B, 2) Procedure-2 fit parameters ((x1, y1) on the diagonal, (x2, y2) off it).
    Bins no mode agitates stay NaN.
    """
    q1 = np.full((N_BINS, N_BINS), np.nan)
    q1_se = np.full((N_BINS, N_BINS), np.nan)
    q2 = np.full((N_BINS, N_BINS), np.nan)
    par2 = np.full((N_BINS, N_BINS, 2), np.nan)
    sel2 = t_fine <= t_fit2 + 1e-9
    for m, mode in enumerate(modes):
        r = bin_of_mode(mode, n)
        col, se = fit_procedure1(t_fine[::step], e_fine[m][:, ::step], r, n_steps)
        q1[:, r], q1_se[:, r] = col, se
        if not proc2:
            continue
        c2, pr = procedure2_column(t_fine[sel2][::step2], e_fine[m][:, sel2][:, ::step2], r,
                                   decay_form)
        q2[:, r], par2[:, r] = c2, pr
    return q1, q1_se, q2, par2


def assemble_q(columns: dict, n_bins: int):
    """The transfer matrix Q of Eq 3.42, (B, B), from ``{agitated bin r: column (B,)}``; bins
    without a column stay NaN."""
    q = np.full((n_bins, n_bins), np.nan)
    for r, col in columns.items():
        q[:, r] = col
    return q


def integrate_master(q, e0, t):
    """ê(t) = expm(Q t) ê(0) (Eq 3.42) at times t; returns (B, T)."""
    q = np.asarray(q, float)
    if not np.all(np.isfinite(q)):
        raise ValueError("Q must be finite (assemble every column before integrating)")
    e0 = np.asarray(e0, float)
    t = np.asarray(t, float)
    w, vecs = linalg.eig(q)
    cond = np.linalg.cond(vecs)
    if cond < 1e8:
        c = np.linalg.solve(vecs, e0.astype(complex))
        out = (vecs @ (c[:, None] * np.exp(np.outer(w, t)))).real
    else:
        out = np.stack([linalg.expm(q * ti) @ e0 for ti in t], axis=1)
    return out


def master_distance(pred, sim, bins=None):
    """RMS over time of pred - sim for the given bins (all bins if None): (per-bin RMS,
    RMS over all selected bins and times). Measures how well the master equation (Eq 3.42)
    predicts the simulated binned energies (Fig 3.18)."""
    pred = np.asarray(pred, float)
    sim = np.asarray(sim, float)
    if bins is not None:
        pred, sim = pred[list(bins)], sim[list(bins)]
    d = pred - sim
    return np.sqrt(np.mean(d * d, axis=-1)), float(np.sqrt(np.mean(d * d)))
