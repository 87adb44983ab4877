"""Arrival-time picking on the coherent wave front (thesis Sect. 2.3.4, Tables 2.4-2.6).

Markers of a displacement signal u(t) on a window t[0..T-1] (``MARKERS``):

* ``"peak"``: the global maximum of u over the window;
* ``"5%"``, ``"10%"``, ``"70%"``, ``"90%"`` (rising side): the FIRST sample, searching from
  t[0], with ``u >= f * u_peak`` (u_peak = the sample maximum);
* ``"zero"``: the first sample after the peak with ``u <= 0`` (NaN if there is none).

:func:`front_markers` adds falling-side levels (Chapter 5, Fig 5.4: 10 % and 50 % of the peak
on both sides): the first sample after the peak with ``u <= f * u_peak``.

``method="sample"`` returns the sample times themselves (the thesis's rule: no interpolation;
with ``t = linspace(0, 256, 8192)`` this reproduces the ordered-chain rows of Tables 2.4 and 2.6,
see tests/test_picking.py). ``method="interp"`` refines them: linear interpolation between the
two samples bracketing the threshold (or zero), and the vertex of the parabola through the
maximum sample and its neighbours for the peak. If u_peak <= 0 all markers are NaN.

Velocities: picking from the source, ``v = p / t_p`` (Table 2.4), and over a common distance,
``v = d / (t_{p+d} - t_p)`` with d = 7 (Table 2.6).
"""

from __future__ import annotations

import numpy as np

from granwave_core import _validate as V
from granwave_core._numba import njit

MARKERS = ("5%", "10%", "70%", "90%", "peak", "zero")
FRACTIONS = (0.05, 0.1, 0.7, 0.9)
METHODS = ("interp", "sample")


@njit
def _pick_markers(t, u, fractions, falling, interp, n_end, interior):
    """Markers for each row of u (R, T) -> (R, F + 2 + G): rising fractions..., peak, zero,
    falling fractions (first sample after the peak with u <= g * u_peak)...; row r is searched
    only in its first ``n_end[r]`` samples; with ``interior`` a maximum on the last of them
    (a peak not yet reached) gives NaN markers."""
    n_rows = u.shape[0]
    nf = fractions.size
    ng = falling.size
    out = np.full((n_rows, nf + 2 + ng), np.nan)
    for r in range(n_rows):
        x = u[r]
        n_t = n_end[r]
        if n_t < 2:
            continue
        ip = 0
        for m in range(1, n_t):
            if x[m] > x[ip]:
                ip = m
        up = x[ip]
        if not up > 0.0 or (interior and ip == n_t - 1):
            continue
        for q in range(nf):
            level = fractions[q] * up
            for m in range(n_t):
                if x[m] >= level:
                    if interp and m > 0:
                        out[r, q] = t[m - 1] + (level - x[m - 1]) / (x[m] - x[m - 1]) * (
                            t[m] - t[m - 1])
                    else:
                        out[r, q] = t[m]
                    break
        tp = t[ip]
        if interp and 0 < ip < n_t - 1:
            # vertex of the parabola through (t[ip-1], t[ip], t[ip+1])
            t0, t1, t2 = t[ip - 1], t[ip], t[ip + 1]
            y0, y1, y2 = x[ip - 1], x[ip], x[ip + 1]
            num = (t1 - t0) ** 2 * (y1 - y2) - (t1 - t2) ** 2 * (y1 - y0)
            den = (t1 - t0) * (y1 - y2) - (t1 - t2) * (y1 - y0)
            if den != 0.0:
                tp = t1 - 0.5 * num / den
        out[r, nf] = tp
        for q in range(ng + 1):
            level = 0.0 if q == 0 else falling[q - 1] * up
            col = nf + 1 if q == 0 else nf + 1 + q
            for m in range(ip + 1, n_t):
                if x[m] <= level:
                    if interp:
                        out[r, col] = t[m - 1] + (x[m - 1] - level) / (x[m - 1] - x[m]) * (
                            t[m] - t[m - 1])
                    else:
                        out[r, col] = t[m]
                    break
    return out


def _ends(t, t_end, shape):
    """Per-row sample counts of the search windows ``t < t_end`` (all samples if None)."""
    if t_end is None:
        return np.full(int(np.prod(shape)), t.size, dtype=np.int64)
    te = np.broadcast_to(V.real_array("t_end", t_end), shape).ravel()
    if np.any(np.isnan(te)):
        raise ValueError("t_end must be a time (or +inf for the whole signal), got nan")
    return np.searchsorted(t, te, side="left").astype(np.int64)


def _check(t, u, method, name, fractions, allow_empty=False):
    t = V.increasing_grid("t", t)
    u = V.finite_array("u", u)
    if u.ndim < 1 or u.shape[-1] != t.size:
        raise ValueError(f"u must have shape (..., T) with T = len(t) = {t.size}, got {u.shape}")
    V.choice("method", method, METHODS)
    f = np.atleast_1d(np.asarray(fractions, dtype=float))
    if f.ndim != 1 or (f.size == 0 and not allow_empty) or np.any(~(f > 0.0)) \
            or np.any(~(f < 1.0)):
        raise ValueError(
            f"{name} must be a non-empty list of numbers in (0, 1), got {fractions!r}")
    return t, np.ascontiguousarray(u.reshape(-1, t.size)), f


def pick_markers(t, u, *, method="interp", fractions=FRACTIONS) -> np.ndarray:
    """Arrival times of the wave-front markers (Sect. 2.3.4).

    Parameters
    ----------
    t : (T,) strictly increasing times.
    u : (..., T) signals (e.g. ensemble-averaged displacements of several particles).
    method : "interp" (sub-sample refinement, default) or "sample" (thesis rule).
    fractions : rising-side fractions of the peak, each in (0, 1); default (0.05, 0.1, 0.7, 0.9).

    Returns
    -------
    (..., len(fractions) + 2) array: the rising-side times, then the peak time, then the first
    zero crossing after the peak (columns ``MARKERS`` for the default fractions). NaN where a
    marker does not exist.
    """
    t, flat, f = _check(t, u, method, "fractions", fractions)
    ends = _ends(t, None, np.shape(u)[:-1])
    out = _pick_markers(t, flat, f, np.zeros(0), method == "interp", ends, False)
    return out.reshape(np.shape(u)[:-1] + (f.size + 2,))


FRONT_MARKERS = ("10%L", "50%L", "peak", "50%R", "10%R", "ZC")


def front_markers(t, u, *, method="interp", rising=(0.1, 0.5), falling=(0.5, 0.1),
                  t_end=None):
    """Coherent-front markers of Chapter 5 (Fig 5.4): rising levels, peak, falling levels, ZC.

    Returns (..., len(rising) + 1 + len(falling) + 1): for the defaults the columns are
    ``FRONT_MARKERS`` = 10 % and 50 % of the peak before it, the peak, 50 % and 10 % after it,
    and the first zero crossing after the peak (same rules and refinement as
    :func:`pick_markers`). ``t_end`` (broadcast against ``u.shape[:-1]``) limits each signal's
    search to ``t < t_end``, e.g. before a reflection can arrive; markers not found there are
    NaN, and so are all markers of a signal whose maximum is the last sample searched (the peak
    has not arrived yet).
    """
    t, flat, f = _check(t, u, method, "rising", rising)
    _, _, g = _check(t, flat, method, "falling", falling)
    ends = _ends(t, t_end, np.shape(u)[:-1])
    out = _pick_markers(t, flat, f, g, method == "interp", ends, True)
    nf = f.size
    order = list(range(nf + 1)) + list(range(nf + 2, nf + 2 + g.size)) + [nf + 1]
    return out[:, order].reshape(np.shape(u)[:-1] + (nf + 2 + g.size,))


def front_width(t_peak, t_half):
    """Scaled half width at half maximum on the rising side, ``(t_peak - t_50%) / t_peak``
    (Eq 5.16)."""
    return (np.asarray(t_peak, dtype=float) - np.asarray(t_half, dtype=float)) / np.asarray(
        t_peak, dtype=float)


def picking_velocity(particle, times):
    """Velocity picked from the source, ``particle / time`` (Table 2.4, Fig 2.7).

    ``particle`` (1-based numbers) broadcasts against ``times``; e.g.
    ``picking_velocity(p[:, None], pick_markers(t, u))`` for u of shape (P, T).
    """
    return np.asarray(particle, dtype=float) / np.asarray(times, dtype=float)


def common_distance_velocity(t_near, t_far, distance=7):
    """Velocity over a common distance, ``distance / (t_far - t_near)`` (Table 2.6, Fig 2.8)."""
    d = V.finite_scalar("distance", distance, lo=0.0, lo_open=True)
    return d / (np.asarray(t_far, dtype=float) - np.asarray(t_near, dtype=float))


__all__ = [
    "FRACTIONS",
    "FRONT_MARKERS",
    "MARKERS",
    "METHODS",
    "common_distance_velocity",
    "front_markers",
    "front_width",
    "pick_markers",
    "picking_velocity",
]
