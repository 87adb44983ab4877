"""Arrival-time picking on the coherent wave front (thesis Sect. 2.3.4, Tables 2.4-2.6).

Markers of a displacement signal u(t) on a window t[0..T-1] (``MARKERS``):

* ``"peak"``: the global maximum of u over the window;
* ``"5%"``, ``"10%"``, ``"70%"``, ``"90%"`` (rising side): the FIRST sample, searching from
  t[0], with ``u >= f * u_peak`` (u_peak = the sample maximum);
* ``"zero"``: the first sample after the peak with ``u <= 0`` (NaN if there is none).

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
def _pick_markers(t, u, fractions, interp):
    """Markers for each row of u (R, T) -> (R, F + 2): fractions..., peak, zero."""
    n_rows, n_t = u.shape
    nf = fractions.size
    out = np.full((n_rows, nf + 2), np.nan)
    for r in range(n_rows):
        x = u[r]
        ip = 0
        for m in range(1, n_t):
            if x[m] > x[ip]:
                ip = m
        up = x[ip]
        if not up > 0.0:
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
        for m in range(ip + 1, n_t):
            if x[m] <= 0.0:
                if interp:
                    out[r, nf + 1] = t[m - 1] + x[m - 1] / (x[m - 1] - x[m]) * (t[m] - t[m - 1])
                else:
                    out[r, nf + 1] = t[m]
                break
    return out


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
    t = V.increasing_grid("t", t)
    u = V.finite_array("u", u)
    if u.ndim < 1 or u.shape[-1] != t.size:
        raise ValueError(f"u must have shape (..., T) with T = len(t) = {t.size}, got {u.shape}")
    V.choice("method", method, METHODS)
    f = np.atleast_1d(np.asarray(fractions, dtype=float))
    if f.ndim != 1 or f.size == 0 or np.any(~(f > 0.0)) or np.any(~(f < 1.0)):
        raise ValueError(
            f"fractions must be a non-empty list of numbers in (0, 1), got {fractions!r}")
    out = _pick_markers(t, np.ascontiguousarray(u.reshape(-1, t.size)), f, method == "interp")
    return out.reshape(u.shape[:-1] + (f.size + 2,))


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
    "MARKERS",
    "METHODS",
    "common_distance_velocity",
    "pick_markers",
    "picking_velocity",
]
