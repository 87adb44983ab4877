"""Per-particle and wavenumber-space energies of the linear(ized) chain (Eqs 3.26-3.41, App. D).

Real space (Eqs 3.26-3.33). With the stiffness matrix K of Eq 3.11 (negative semi-definite,
``(K u)_p = k_p (u_{p+1} - u_p) - k_{p-1} (u_p - u_{p-1})`` with walls u_0 = u_{N+1} = 0 and
the N + 1 springs k of ``contacts.spring_constants``) the force is F = K u and

* ``KE_p = b_p v_p^2 / 2``                       (diagonal of KE = M v v^T / 2, Eq 3.27)
* ``PE_p = -F_p u_p / 2``                        (diagonal of PE = -K u u^T / 2, Eq 3.30)
* ``TE_p = KE_p + PE_p``                         (Eq 3.33)

This "matrix" split is the one the thesis uses (Eqs 3.30, D.7-D.8; D.6 equals D.8). It gives
particle p its own squares and half of each cross term: ``PE_p = 1/2 [(k_{p-1} + k_p) u_p^2 -
k_{p-1} u_{p-1} u_p - k_p u_p u_{p+1}]``, which can be negative. The "spring" split (Eq D.3 read
literally: half of each adjacent spring energy ``k (u_j - u_i)^2 / 2``, the wall springs wholly
to particles 1 and N) is non-negative; both sum to the same total ``-u^T K u / 2``.
(The printed D.3-D.5 are inconsistent: D.3 halves the spring energies, D.5 already assigns
``3/4 kappa^(2/3) (u_i^2 - u_i u_{i+1})`` per particle, and D.6 adds the D.5 pieces without the
half; D.6 = D.8 is the matrix split. D.7 also prints ``-1/2 K u u^T = +1/2 K u u^T``.)

Center of energy R(t) (Eq 3.34) and mean squared width r^2(t) (Eq 3.35) use p = 1..N.

Wavenumber space (Eqs 3.36-3.37). With the DFT matrix ``F_{mn} = exp(-2 pi i m n / N)``
(Matlab ``dftmtx``; ``F^-1 = conj(F) / N`` and F symmetric), the diagonal of ``F (a b^T) F^-1``
is ``(F a)_m (F^-1 b)_m = fft(a)_m conj(fft(b)_m) / N`` for real b. Hence, without forming any
N x N matrix,

``TE^(k_m) = [fft(b v)_m conj(fft(v)_m) - fft(K u)_m conj(fft(u)_m)] / (2 N)``,  k_m = 2 pi m / N.

It is complex in general (M and K do not commute with the DFT); its sum over m is the trace,
the (real) total energy, and ``TE^(k_{N-m}) = conj(TE^(k_m))`` for real fields. The book folds
the pair (m, N - m) into one real wavenumber k_m in [0, pi]: ``2 Re TE^(k_m)`` for
0 < m < N/2 and ``Re TE^(k_m)`` for m = 0 and m = N/2. The 32 bins of width pi/32 = 0.0982
(Eq 3.39) then cover [0, pi]; the folded values sum to the total energy (Eq 3.40).
"""

from __future__ import annotations

import numpy as np

from granwave_core import _validate as V
from granwave_core.chain.contacts import spring_constants

__all__ = [
    "N_BINS",
    "BIN_WIDTH",
    "stiffness_force",
    "particle_energies",
    "source_energy",
    "energy_moments",
    "wavenumber_energy",
    "wavenumber_grid",
    "bin_index",
    "bin_of_mode",
    "bin_energy",
    "normalized_bins",
]

#: Number of wavenumber bins (Sect. 3.4.2).
N_BINS = 32
#: Bin width pi / 32 = 0.0982 (Sect. 3.4.2).
BIN_WIDTH = np.pi / N_BINS


def _springs(masses, stiffness):
    b = V.positive_array("masses", masses)
    return b, spring_constants(b, stiffness)


def stiffness_force(springs, u):
    """F = K u (Eq 3.29) for displacements u of shape (N, ...) with fixed walls."""
    k = np.asarray(springs, dtype=float)
    u = np.asarray(u, dtype=float)
    if k.shape[0] != u.shape[0] + 1:
        raise ValueError(f"springs must have N + 1 = {u.shape[0] + 1} entries, got {k.shape[0]}")
    shape = (-1,) + (1,) * (u.ndim - 1)
    pad = np.zeros((u.shape[0] + 2,) + u.shape[1:])
    pad[1:-1] = u
    stretch = np.diff(pad, axis=0) * k.reshape(shape)   # k_i (u_{i+1} - u_i), i = 0..N
    return stretch[1:] - stretch[:-1]


def particle_energies(masses, u, v, stiffness="hertz", split="matrix"):
    """Kinetic, potential and total energy of every particle (Eqs 3.27, 3.30, 3.33).

    Parameters
    ----------
    masses : (N,) positive masses b.
    u, v : (N, ...) displacements and velocities (particle axis first).
    stiffness : as in ``eigenmodes`` ("hertz" is Eq 3.10), or an (N + 1,) spring array.
    split : "matrix" (thesis, ``PE_p = -F_p u_p / 2``) or "spring" (half of each adjacent
        spring energy, wall springs wholly to the end particles).

    Returns
    -------
    KE, PE, TE : arrays shaped like u.
    """
    b, k = _springs(masses, stiffness)
    u = np.asarray(u, dtype=float)
    v = np.asarray(v, dtype=float)
    if u.shape != v.shape or u.shape[0] != b.size:
        raise ValueError(f"u and v must have shape (N = {b.size}, ...), got {u.shape}, {v.shape}")
    V.choice("split", split, ("matrix", "spring"))
    shape = (-1,) + (1,) * (u.ndim - 1)
    ke = 0.5 * b.reshape(shape) * v * v
    if split == "matrix":
        pe = -0.5 * stiffness_force(k, u) * u
    else:
        pad = np.zeros((b.size + 2,) + u.shape[1:])
        pad[1:-1] = u
        es = 0.5 * k.reshape(shape) * np.diff(pad, axis=0) ** 2   # spring energies 0..N
        w_left = np.full(b.size, 0.5)
        w_right = np.full(b.size, 0.5)
        w_left[0] = 1.0
        w_right[-1] = 1.0
        pe = w_left.reshape(shape) * es[:-1] + w_right.reshape(shape) * es[1:]
    return ke, pe, ke + pe


def source_energy(masses, u12, v12, stiffness="hertz"):
    """Total energy TE_1 of particle 1 (Eq 3.33, matrix split) from the fields of particles 1
    and 2 alone: ``TE_1 = b_1 v_1^2 / 2 - F_1 u_1 / 2`` with ``F_1 = k_1 (u_2 - u_1) - k_0 u_1``
    (wall u_0 = 0, Eqs 3.27, 3.29-3.30). Equals ``particle_energies(...)[2][0]`` without
    synthesizing the other particles (the source of the first-particle impulse, Fig 3.5).

    Parameters
    ----------
    masses : (N,) positive masses b.
    u12, v12 : (2, ...) displacements and velocities of particles 1 and 2 (rows).
    stiffness : as in ``particle_energies``, or the (N + 1,) spring array.

    Returns
    -------
    TE_1 : array shaped like ``u12[0]``.
    """
    b, k = _springs(masses, stiffness)
    u12 = np.asarray(u12, dtype=float)
    v12 = np.asarray(v12, dtype=float)
    if u12.shape != v12.shape or u12.shape[0] != 2:
        raise ValueError(f"u12 and v12 must have shape (2, ...), got {u12.shape}, {v12.shape}")
    f1 = k[1] * (u12[1] - u12[0]) - k[0] * u12[0]
    return 0.5 * b[0] * v12[0] ** 2 - 0.5 * f1 * u12[0]


def energy_moments(te):
    """Total energy, center of energy R (Eq 3.34) and mean squared width r^2 (Eq 3.35).

    ``te`` has the particle axis first, particles numbered 1..N. Returns (E, R, r2) with the
    particle axis removed.
    """
    te = np.asarray(te, dtype=float)
    p = np.arange(1, te.shape[0] + 1, dtype=float).reshape((-1,) + (1,) * (te.ndim - 1))
    e = te.sum(axis=0)
    r = (p * te).sum(axis=0) / e
    r2 = (p * p * te).sum(axis=0) / e - r * r
    return e, r, r2


def wavenumber_grid(n):
    """Folded wavenumbers ``k_m = 2 pi m / N``, m = 0 .. N // 2 (in [0, pi]), of the DFT of
    Eqs 3.36-3.37 (module docstring: the pair m, N - m folded into one k_m)."""
    n = V.positive_int("n", n)
    return 2.0 * np.pi * np.arange(n // 2 + 1) / n


def wavenumber_energy(masses, u, v, stiffness="hertz", fold=True):
    """Total energy per wavenumber, the diagonal of ``F TE F^-1`` (Eqs 3.36-3.37).

    Computed from FFTs along the particle axis (see the module docstring), O(N log N) per
    time sample; no N x N matrix is formed.

    Parameters
    ----------
    masses : (N,) masses.
    u, v : (N, ...) fields.
    stiffness : see ``particle_energies``.
    fold : True -> real energies on ``wavenumber_grid(N)`` (pairs m, N - m combined);
        False -> the complex diagonal for m = 0 .. N - 1 exactly as Eq 3.37.

    Returns
    -------
    (N // 2 + 1, ...) float array if ``fold`` else (N, ...) complex array.
    """
    b, k = _springs(masses, stiffness)
    u = np.asarray(u, dtype=float)
    v = np.asarray(v, dtype=float)
    n = b.size
    shape = (-1,) + (1,) * (u.ndim - 1)
    f = stiffness_force(k, u)
    if not fold:
        d = (np.fft.fft(b.reshape(shape) * v, axis=0) * np.conj(np.fft.fft(v, axis=0))
             - np.fft.fft(f, axis=0) * np.conj(np.fft.fft(u, axis=0)))
        return d / (2.0 * n)
    d = (np.fft.rfft(b.reshape(shape) * v, axis=0) * np.conj(np.fft.rfft(v, axis=0))
         - np.fft.rfft(f, axis=0) * np.conj(np.fft.rfft(u, axis=0))).real / (2.0 * n)
    w = np.full(n // 2 + 1, 2.0)
    w[0] = 1.0
    if n % 2 == 0:
        w[-1] = 1.0
    return d * w.reshape(shape)


def bin_index(k, n_bins=N_BINS, width=BIN_WIDTH):
    """0-based bin of each wavenumber: bin r (1-based) holds [(r - 1) w, r w); k = pi -> last
    (the bins of Eq 3.39, width pi/32, Sect. 3.4.2)."""
    k = np.asarray(k, dtype=float)
    return np.clip(np.floor(k / width + 1e-12).astype(int), 0, n_bins - 1)


def bin_of_mode(mode, n):
    """0-based bin (Eq 3.39) of the wavenumber ``2 pi mode / (N + 1)`` of the standing wave
    ``u_i(0) = u0 sin(mode 2 pi i / (N + 1))`` (Eq 3.23): mode 85 of N = 256 is in bin 22
    (1-based), as in Figs 3.11-3.13."""
    mode = V.positive_int("mode", mode)
    n = V.positive_int("n", n)
    return int(bin_index(2 * np.pi * mode / (n + 1)))


def bin_energy(tek, k, n_bins=N_BINS, width=BIN_WIDTH):
    """Binned spectral energy e^(r) (Eq 3.39), shape (n_bins, ...) from (K, ...) energies."""
    tek = np.asarray(tek, dtype=float)
    idx = bin_index(k, n_bins, width)
    out = np.zeros((n_bins,) + tek.shape[1:])
    np.add.at(out, idx, tek)
    return out


def normalized_bins(e):
    """Normalized binned energy ê^(r) = e^(r) / sum_r e^(r) (Eq 3.41), bins on axis 0."""
    e = np.asarray(e, dtype=float)
    return e / e.sum(axis=0, keepdims=True)
