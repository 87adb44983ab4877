"""Slow, obviously correct twins of the fast kernels (design convention 4).

Each function does the textbook thing with dense matrices and Python loops; the tests compare
the fast implementations in granwave_core against them.
"""

import numpy as np
import scipy.linalg

from granwave_core._numba import njit
from granwave_core.chain.contacts import spring_constants
from granwave_core.chain.modes import eigenmodes

# ---------------------------------------------------------------------------------------------
# chain linear (granwave_core.chain.modes, spectral, picking; Eqs 2.17-2.43, 3.11-3.25)
# ---------------------------------------------------------------------------------------------


def stiffness_matrix(masses, stiffness="unit"):
    """Dense K of Eq 2.17 / 3.11 (negative definite): diag -(k_l + k_r), off-diagonals +k."""
    k = spring_constants(masses, stiffness)
    return -np.diag(k[:-1] + k[1:]) + np.diag(k[1:-1], 1) + np.diag(k[1:-1], -1)


def naive_eigenmodes(masses, stiffness="unit"):
    """Generalized symmetric problem (-K) s = omega^2 M s, dense; S^T M S = I by construction."""
    b = np.asarray(masses, dtype=float)
    w2, S = scipy.linalg.eigh(-stiffness_matrix(b, stiffness), np.diag(b))
    return np.sqrt(w2), S


def naive_eig_A(masses, stiffness="unit"):
    """Eigen decomposition of A = -M^-1 K (Eq 2.18) with numpy.linalg.eig, columns rescaled to
    s^T M s = 1 and sorted by frequency (the thesis's recipe)."""
    b = np.asarray(masses, dtype=float)
    A = -stiffness_matrix(b, stiffness) / b[:, None]
    w2, S = np.linalg.eig(A)
    w2, S = w2.real, S.real
    order = np.argsort(w2)
    w2, S = w2[order], S[:, order]
    S = S / np.sqrt(np.einsum("ij,i,ij->j", S, b, S))
    return np.sqrt(w2), S


def naive_synthesize(omega, S, z0, w0, t, particles):
    """u_p(t) = sum_j S_pj (z0_j cos(w_j t) + w0_j sin(w_j t) / w_j), p 1-based, loop over modes."""
    rows = np.asarray(particles) - 1
    u = np.zeros((rows.size, len(t)))
    v = np.zeros((rows.size, len(t)))
    for j in range(len(omega)):
        c, s = np.cos(omega[j] * t), np.sin(omega[j] * t)
        z = z0[j] * c + w0[j] * s / omega[j]
        dz = -z0[j] * omega[j] * s + w0[j] * c
        u += S[rows, j][:, None] * z
        v += S[rows, j][:, None] * dz
    return u, v


def naive_impulse_full(masses, v0, t, source=1):
    """Full space-time impulse response of all particles (Eq 2.30 with S^-1 = S^T M):
    u = S C1 H^-1 S^-1 v0, v = S C2 S^-1 v0 with dense matrices."""
    b = np.asarray(masses, dtype=float)
    omega, S = naive_eig_A(b)
    vv = np.zeros(b.size)
    vv[source - 1] = v0
    a = (S.T @ (b * vv)) / omega  # a = H^-1 S^-1 v0 (Eq 2.29)
    x = np.outer(omega, t)
    u = S @ (a[:, None] * np.sin(x))
    v = S @ ((a * omega)[:, None] * np.cos(x))
    return u, v


# the previous production synthesis (until issue 15): exact angle addition, two trig calls per
# block of 64 samples and mode, every mode, full sign-fixed eigenvectors; benchmarks/bench_ch2.py
# times it beside impulse_fields and tests/test_modes.py checks that the two agree


@njit
def exact_cos_sin_fill(omega, t0, dt, block, C, Sn):
    """Fill ``C[j, m] = cos(omega_j (t0 + m dt))`` and ``Sn[j, m] = sin(...)`` by exact angle
    addition: t = t_b + r dt with block starts t_b = t0 + b*block*dt. Each entry costs two
    products and one sum of exactly evaluated cos/sin, so rounding errors do not accumulate.
    ``C`` or ``Sn`` may have zero rows (not wanted)."""
    n_t = max(C.shape[1], Sn.shape[1])
    want_c = C.shape[0] > 0
    want_s = Sn.shape[0] > 0
    cr = np.empty(block)
    sr = np.empty(block)
    for j in range(omega.size):
        w = omega[j]
        for r in range(block):
            cr[r] = np.cos(w * (r * dt))
            sr[r] = np.sin(w * (r * dt))
        for start in range(0, n_t, block):
            a = w * (t0 + start * dt)
            ca = np.cos(a)
            sa = np.sin(a)
            cnt = min(block, n_t - start)
            if want_c:
                for r in range(cnt):
                    C[j, start + r] = ca * cr[r] - sa * sr[r]
            if want_s:
                for r in range(cnt):
                    Sn[j, start + r] = sa * cr[r] + ca * sr[r]


def table_impulse_u(masses, v0, t, particles, chunk=1024):
    """u at ``particles`` (1-based) after an impulse v0 on particle 1 (Eq 2.31), uniform t."""
    b = np.asarray(masses, dtype=float)
    omega, S = eigenmodes(b)
    a = S[np.asarray(particles) - 1] * ((S[0] * (b[0] * v0)) / omega)
    dt = (t[-1] - t[0]) / (t.size - 1)
    u = np.zeros((a.shape[0], t.size))
    C, Sn = np.empty((0, chunk)), np.empty((omega.size, chunk))
    for start in range(0, t.size, chunk):
        stop = min(start + chunk, t.size)
        exact_cos_sin_fill(omega, t[0] + start * dt, dt, 64, C[:, :stop - start],
                           Sn[:, :stop - start])
        u[:, start:stop] += a @ Sn[:, :stop - start]
    return u


def naive_participation_ratio(S):
    """P_j = 1 / sum_i s_ij^4 with sum_i s_ij^2 = 1 (Eq 2.35), column by column."""
    out = []
    for j in range(S.shape[1]):
        s = S[:, j] / np.sqrt(np.sum(S[:, j] ** 2))
        out.append(1.0 / np.sum(s**4))
    return np.array(out)


def naive_dominant_frequency(omega, S, masses, k):
    """Omega(k) of Eq 2.43 for V0_i = sin(k i), one k at a time, with S^-1 = inv(S)."""
    Sinv = np.linalg.inv(S)
    i = np.arange(1, len(masses) + 1)
    out = []
    for kk in np.atleast_1d(k):
        A = (Sinv @ np.sin(kk * i)) / omega
        E = 0.5 * A**2 * omega**2
        out.append(np.sum(omega * E) / np.sum(E))
    return np.array(out)


def naive_pick_markers(t, u, fractions=(0.05, 0.1, 0.7, 0.9), interp=False):
    """Markers of one signal: first sample >= f*peak; argmax; first sample <= 0 after the peak."""
    u = list(u)
    ip = int(np.argmax(u))
    up = u[ip]
    out = []
    for f in fractions:
        m = next(m for m in range(len(u)) if u[m] >= f * up)
        if interp and m > 0:
            out.append(np.interp(f * up, [u[m - 1], u[m]], [t[m - 1], t[m]]))
        else:
            out.append(t[m])
    if interp and 0 < ip < len(u) - 1:
        c = np.polyfit(t[ip - 1:ip + 2], u[ip - 1:ip + 2], 2)
        out.append(-c[1] / (2 * c[0]))
    else:
        out.append(t[ip])
    zero = [m for m in range(ip + 1, len(u)) if u[m] <= 0]
    if not zero:
        out.append(np.nan)
    elif interp:
        m = zero[0]
        out.append(np.interp(0.0, [u[m], u[m - 1]], [t[m], t[m - 1]]))
    else:
        out.append(t[zero[0]])
    return np.array(out)


def naive_front_markers(t, u, rising=(0.1, 0.5), falling=(0.5, 0.1), interp=False):
    """Chapter 5 markers of one signal: rising levels, peak, falling levels (first sample after
    the peak with u <= g*peak), zero crossing -- written out with plain loops."""
    base = naive_pick_markers(t, u, fractions=rising, interp=interp)  # rising..., peak, zero
    u = list(u)
    ip = int(np.argmax(u))
    up = u[ip]
    fall = []
    for g in falling:
        later = [m for m in range(ip + 1, len(u)) if u[m] <= g * up]
        if not later:
            fall.append(np.nan)
        elif interp:
            m = later[0]
            fall.append(np.interp(g * up, [u[m], u[m - 1]], [t[m], t[m - 1]]))
        else:
            fall.append(t[later[0]])
    n = len(rising)
    return np.concatenate([base[: n + 1], fall, base[n + 1:]])
