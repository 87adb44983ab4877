"""Standing waves, velocity autocorrelations and power spectra of disk packings (Sect. 4.3-4.4).

Initial condition (Table 4.1): ``u(0) = 0`` and ``{u_dot_i(0), theta_dot_i(0)} = {A, A_theta}
sin(k . r_i(0))`` with amplitude 1e-3 and ``k = 2 pi n_k / L`` along x or y (periodic box):
L mode ``A || k``, TR mode ``A perp k``, RT mode ``A_theta`` only (:func:`standing_wave`).

Observables (text after Table 4.1): ``u_dot_k(t) = sum_i u_dot_i(t) exp(-i k . r_i)``, its
longitudinal part ``u_dot_k . k_hat``, its transverse part (in 2D the single component along
``k_hat_perp``) and ``theta_dot_k``; the normalised VAF of the projection ``X`` is
``C(t) = <Re[X(t) conj X(0)]> / <|X(0)|^2>``. The thesis's ``< >`` is taken as an average of
numerator and denominator separately over the two directions of ``k`` (the two rows of Table 4.1)
and, when the caller sums the ``parts``, over packings. The phase uses ``r_i(t) ~ r_i(0)``:
Eq. 4.1 is harmonic about the initial positions and the displacements are O(1e-3 t0 * t), so
the thesis's ``r_i(t)`` (footnote 5) changes the phase by O(k * 1e-3 t), below 1e-3 for t < 100
at the wave numbers of Figs 4.2-4.5; since the system is linear, the amplitude also cancels in C.

Method. With ``w = M^1/2 u_dot`` and ``A = M^-1/2 D M^-1/2``, Eq. 4.1 with ``u(0) = 0`` gives
``w(t) = cos(sqrt(A) t) w(0)``, so every projection is a bilinear form
``X(t) = p^T cos(sqrt(A) t) w0`` with ``p = M^-1/2 c`` (``c`` = the real or imaginary part of the
Fourier observation vector). With ``A = a X + b`` scaled to [-1, 1], one three-term Chebyshev
recurrence per initial vector gives the moments ``mu_n = p^T T_n(X) w0`` for all observation
vectors at once (:func:`chebyshev_moments`), and then

* ``C(t)`` from the Chebyshev expansion of the entire function ``f_t(lambda) = cos(t sqrt(lambda))``
  (``cosh(t sqrt(-lambda))`` for the few negative lambda of the safety margin), coefficients by
  Chebyshev-Gauss quadrature (DCT-II), no kernel damping: the series converges
  super-exponentially once ``n > t sqrt(lambda_max) / 2`` (for ``lo = 0`` the coefficients are
  exactly ``2 (-1)^n J_2n(t omega_max)``), so ``n_moments`` is chosen from ``t_max omega_max``
  with a Bessel-transition margin (:func:`moments_for_time`);
* ``S(omega)``: the spectral measure of the same bilinear form, ``num(t) = sum_q s_q cos(omega_q
  t)``, Jackson-damped (Weisse et al., RMP 78, 275 (2006)) and mapped to omega by
  ``S(omega) = 2 omega sigma(omega^2) / den``. This defines the power spectrum through
  ``C(t) = int_0^inf S(omega) cos(omega t) d omega`` (Wiener-Khinchin: the ensemble power
  spectrum ``<|u_dot_k(omega)|^2>`` of the thesis is the Fourier transform of the VAF; for
  ``C = exp(-gamma t) cos(omega_a t)`` it is the Lorentzian of footnote 7 up to normalisation),
  so ``int S d omega = 1``.

:func:`vaf_verlet` integrates the same problem with velocity Verlet as a direct check, and
:func:`fit_damped_cosine` fits Eq. 4.3, ``C(t) = exp(-gamma t) cos(omega t)``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.fft
from scipy.optimize import curve_fit

from granwave_core import _validate as V
from granwave_core._numba import njit
from granwave_core.disks.spectral import (
    _cheb_first,
    _cheb_step,
    _cheb_step_blocks3,
    _check_bounds,
    _check_matrix,
    _check_moments,
    jackson_kernel,
    spectral_bounds,
)

__all__ = [
    "MODES",
    "DIRECTIONS",
    "StandingWave",
    "WaveResponse",
    "DampedCosineFit",
    "standing_wave",
    "mass_weight",
    "moments_for_time",
    "propagator_coefficients",
    "chebyshev_moments",
    "vaf_chebyshev",
    "spectrum_chebyshev",
    "response_from_moments",
    "average_responses",
    "vaf_verlet",
    "mode_response",
    "fit_damped_cosine",
]

MODES = ("L", "TR", "RT")
DIRECTIONS = ("x", "y")


class StandingWave(NamedTuple):
    """Table 4.1 initial velocities and the Fourier observation vectors (velocity space).

    * ``v0`` (3n,): initial velocities (x_1, y_1, theta_1, x_2, ...).
    * ``obs`` (3n, 2): the real and imaginary parts of the projection of ``exp(-i k . r_i)``:
      ``X = obs[:, 0] @ u_dot + 1j * obs[:, 1] @ u_dot``.
    * ``k`` (2,): wave vector.
    """

    v0: np.ndarray
    obs: np.ndarray
    k: np.ndarray


class WaveResponse(NamedTuple):
    """VAF and spectrum parts of one or several bilinear forms (same Chebyshev moments).

    ``C = num / den`` and ``S = spec / den``; sum ``num``, ``spec`` and ``den`` over packings to
    average them as the thesis's ``< >``.
    """

    t: np.ndarray | None
    num: np.ndarray | None
    omega: np.ndarray | None
    spec: np.ndarray | None
    den: float
    n_moments: int

    @property
    def C(self):
        return None if self.num is None else self.num / self.den

    @property
    def S(self):
        return None if self.spec is None else self.spec / self.den


class DampedCosineFit(NamedTuple):
    """Fit of Eq. 4.3: ``C(t) = exp(-gamma t) cos(omega t)`` on ``0 <= t <= t_window``."""

    omega: float
    gamma: float
    se_omega: float
    se_gamma: float
    t_window: float
    rms: float


# --- standing waves ---------------------------------------------------------------------------


def standing_wave(pos, diam, box, mode, direction, n_k, *, keep=None, amplitude=1e-3):
    """Initial velocities of Table 4.1 and the observation vectors of the matching VAF.

    Parameters
    ----------
    pos : array (N, 2)
        Disk centres r_i(0) in d0.
    diam : array (N,)
        Diameters (used for d0 = mean diameter, which sets the largest allowed n_k).
    box : float
        Side L of the periodic square box.
    mode : {"L", "TR", "RT"}
    direction : {"x", "y"}
        Direction of ``k`` (the two rows of Table 4.1 per mode).
    n_k : int
        ``k = 2 pi n_k / L``, ``1 <= n_k <= floor(L / d0)`` (``k d0 <= 2 pi``).
    keep : array of int, optional
        Indices of the disks kept in the dynamical matrix (rattlers removed), in DOF order.
    amplitude : float
        ``|A|`` or ``A_theta`` (1e-3 d0/t0 or 1/t0 in Table 4.1).

    Returns
    -------
    StandingWave
        ``v0`` and ``obs`` have 3 n entries, n = len(keep) (or N).
    """
    pos = V.finite_array("pos", pos, ndim=2)
    if pos.shape[1] != 2:
        raise ValueError(f"pos must have shape (N, 2), got {pos.shape}")
    diam = V.positive_array("diam", diam)
    if diam.size != pos.shape[0]:
        raise ValueError(f"diam must have length {pos.shape[0]} (= len(pos)), got {diam.size}")
    box = V.finite_scalar("box", box, lo=0.0, lo_open=True)
    V.choice("mode", mode, set(MODES))
    V.choice("direction", direction, set(DIRECTIONS))
    n_max = int(np.floor(box / float(np.mean(diam))))
    n_k = V.positive_int("n_k", n_k)
    if n_k > n_max:
        raise ValueError(f"n_k must be in 1..{n_max} (k d0 <= 2 pi for L = {box:g}), got {n_k}")
    amplitude = V.finite_scalar("amplitude", amplitude, lo=0.0, lo_open=True)
    if keep is not None:
        keep = np.asarray(keep)
        if keep.ndim != 1 or keep.size == 0 or not np.issubdtype(keep.dtype, np.integer):
            raise ValueError(f"keep must be a non-empty 1-D integer array, got {keep!r}")
        if keep.min() < 0 or keep.max() >= pos.shape[0]:
            raise ValueError(f"keep must index 0..{pos.shape[0] - 1}, got "
                             f"{int(keep.min())}..{int(keep.max())}")
        pos = pos[keep]
    n = pos.shape[0]
    kmag = 2.0 * np.pi * n_k / box
    axis = 0 if direction == "x" else 1
    k = np.zeros(2)
    k[axis] = kmag
    phase = pos @ k
    dof = {"L": axis, "TR": 1 - axis, "RT": 2}[mode]
    v0 = np.zeros(3 * n)
    v0[dof::3] = amplitude * np.sin(phase)
    obs = np.zeros((3 * n, 2))
    obs[dof::3, 0] = np.cos(phase)
    obs[dof::3, 1] = -np.sin(phase)
    return StandingWave(v0, obs, k)


def mass_weight(v0, obs, mass):
    """Velocity-space vectors -> ``w0 = M^1/2 v0`` and ``P = M^-1/2 obs`` (so X = P^T w): the
    Table 4.1 initial condition and observables in the symmetric form of Eq 4.1."""
    mass = V.positive_array("mass", mass)
    v0 = V.finite_array("v0", v0)
    obs = V.finite_array("obs", obs)
    if v0.shape[0] != mass.size or obs.shape[0] != mass.size:
        raise ValueError(f"v0 and obs must have {mass.size} rows (= len(mass)), got "
                         f"{v0.shape[0]} and {obs.shape[0]}")
    s = np.sqrt(mass)
    return v0 * s.reshape((-1,) + (1,) * (v0.ndim - 1)), obs / s.reshape(
        (-1,) + (1,) * (obs.ndim - 1))


# --- Chebyshev moments of bilinear forms -------------------------------------------------------


def _check_vectors(A, w0, P):
    n = A.shape[0]
    W = V.finite_array("w0", w0)
    Pm = V.finite_array("P", P)
    if W.ndim == 1:
        W = W[:, None]
        if Pm.ndim == 1:
            Pm = Pm[:, None]
        if Pm.ndim != 2:
            raise ValueError(f"P must have shape (n, q) for a 1-D w0, got {Pm.shape}")
        Pm = Pm[:, None, :]
    elif W.ndim == 2:
        if Pm.ndim != 3 or Pm.shape[1] != W.shape[1]:
            raise ValueError(f"P must have shape (n, {W.shape[1]}, q) for w0 of shape "
                             f"{W.shape}, got {Pm.shape}")
    else:
        raise ValueError(f"w0 must be 1-D (n,) or 2-D (n, m), got shape {W.shape}")
    if W.shape[0] != n or Pm.shape[0] != n:
        raise ValueError(f"w0 and P must have {n} rows (= A.shape[0]), got {W.shape[0]} "
                         f"and {Pm.shape[0]}")
    return np.ascontiguousarray(W), np.ascontiguousarray(Pm)


def moments_for_time(t_max, bounds):
    """Number of Chebyshev moments for a converged ``cos(t sqrt(A))`` expansion up to t_max
    (the VAFs of Figs 4.2-4.5).

    The coefficients behave like ``2 (-1)^n J_2n(z)`` with ``z = t_max sqrt(hi - lo)``
    (``= t_max omega_max`` for lo = 0; module docstring), negligible (< 1e-12 relative) once
    ``2 n > z + 8 z^(1/3)`` (past the Bessel transition region); 16 more for safety. Even.
    """
    bounds = _check_bounds(bounds)
    t_max = V.finite_scalar("t_max", t_max, lo=0.0)
    z = t_max * np.sqrt(2.0 * bounds.a)  # = t omega_max for lo = 0
    n = int(np.ceil(0.5 * (z + 8.0 * np.cbrt(z)))) + 16
    return n + (n % 2)


def chebyshev_moments(A, w0, P, n_moments, *, bounds):
    """``mu[n, m, j] = P[:, m, j]^T T_n((A - b) / a) w0[:, m]`` for n < n_moments: the Chebyshev
    moments of the solution of Eq 4.1 (kernel polynomial method, Weisse et al., RMP 78, 275
    (2006); module docstring).

    One blocked three-term recurrence over the m initial vectors (numba CSR kernel, fixed
    summation order, deterministic). Shapes as in :func:`vaf_chebyshev`.
    """
    A = _check_matrix(A)
    W, Pm = _check_vectors(A, w0, P)
    bounds = _check_bounds(bounds)
    N = V.positive_int("n_moments", n_moments, minimum=2)
    return _moments(A, W, Pm, N, bounds)


def _moments(A, W, Pm, N, bounds):
    """The moments of :func:`chebyshev_moments`, bit-identical to the plain blocked recurrence
    ``T_{n+1} = 2 (A - b) T_n / a - T_{n-1}`` (:func:`~granwave_core.disks.spectral._cheb_step`
    on ``A`` as given) with ``mu[n] = P^T T_n`` summed over all rows in order.

    Three reorganisations change where numbers sit in memory, not one floating-point operation
    (every row of ``T_{n+1}`` adds the same products in the same order; row results do not
    depend on the order rows are processed in):

    * rows are stored in reverse Cuthill-McKee order (:func:`_stored_layout`), so the rows of
      ``T_n`` that a row's neighbours need are close in memory;
    * a matrix of full 3 x 3 blocks (a packing's x, y, theta) runs the block kernel
      :func:`~granwave_core.disks.spectral._cheb_step_blocks3`;
    * columns whose observation vectors have the same non-zero rows are run together
      (:func:`_column_groups`) and projected on those rows only, in increasing original row
      order: a skipped term is an exact zero times a finite number, and adding it would not
      change the sum. The Table 4.1 observation vectors live on one DOF kind each (x, y or
      theta), so the projection reads a third of ``P``.

    Measured on the thesis's N = 32768 packing by ``benchmarks/bench_ch4_spectral.py``.
    """
    mu = np.empty((N, W.shape[1], Pm.shape[2]))
    order, kernel, arrays = _stored_layout(A)
    inv = np.empty_like(order)
    inv[order] = np.arange(order.size)
    first = _cheb_first(A, bounds, W)
    inv_a, b = 1.0 / bounds.a, bounds.b
    for cols, rows in _column_groups(Pm):
        mu_g = np.zeros((N, cols.size, Pm.shape[2]))
        if rows.size:
            Pc = Pm[np.ix_(rows, cols)]
            pos = inv[rows]
            t_prev = np.ascontiguousarray(W[np.ix_(order, cols)])
            t_cur = np.ascontiguousarray(first[np.ix_(order, cols)])
            _project_rows(Pc, t_prev, pos, mu_g[0])
            _project_rows(Pc, t_cur, pos, mu_g[1])
            for n in range(2, N):
                kernel(*arrays, inv_a, b, t_cur, t_prev)
                t_prev, t_cur = t_cur, t_prev
                _project_rows(Pc, t_cur, pos, mu_g[n])
        mu[:, cols] = mu_g
    return mu


def _full_blocks3(A):
    """``(indptr, indices, data)`` of ``A`` as full 3 x 3 blocks whose rows list their entries
    block by block (the three columns of a block in order), or None if ``A`` is not such a
    matrix. ``data[jj, a, k]`` is the entry of row 3P + a, column 3 indices[jj] + k."""
    n = A.shape[0]
    lens = np.diff(A.indptr).astype(np.int64)
    if n % 3 or np.any(lens % 3):
        return None
    L = lens.reshape(-1, 3)
    if np.any(L != L[:, :1]):
        return None
    blen = L[:, 0] // 3  # blocks per block row
    indptr = np.zeros(n // 3 + 1, dtype=np.int64)
    np.cumsum(blen, out=indptr[1:])
    within = 3 * (np.arange(indptr[-1]) - np.repeat(indptr[:-1], blen))
    starts = [np.repeat(A.indptr[a:-1:3].astype(np.int64), blen) + within for a in range(3)]
    cols = [A.indices[s[:, None] + np.arange(3)] for s in starts]  # (blocks, 3) per block row
    c0 = cols[0]
    if not (np.all(c0 % 3 == np.arange(3)) and np.all(c0 == c0[:, :1] + np.arange(3))
            and all(np.array_equal(c, c0) for c in cols[1:])):
        return None
    data = np.stack([A.data[s[:, None] + np.arange(3)] for s in starts], axis=1)
    return indptr, (c0[:, 0] // 3).astype(np.int64), data


def _stored_layout(A):
    """``(order, kernel, arrays)``: stored row r is row ``order[r]`` of ``A``; ``kernel(*arrays,
    inv_a, b, X, Y)`` is the Chebyshev step on stored rows. Block rows (3 x 3 blocks, else
    single rows) in reverse Cuthill-McKee order of their graph, each keeping its entries in
    their original sequence."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    blocks = _full_blocks3(A)
    if blocks is None:
        bs, (indptr, indices, data) = 1, (A.indptr.astype(np.int64), A.indices, A.data)
    else:
        bs, (indptr, indices, data) = 3, blocks
    nb = indptr.size - 1
    graph = csr_matrix((np.ones(indices.size), indices, indptr), shape=(nb, nb))
    border = reverse_cuthill_mckee(graph, symmetric_mode=False).astype(np.int64)
    binv = np.empty_like(border)
    binv[border] = np.arange(nb)
    lens = np.diff(indptr)[border]
    ptr = np.zeros(nb + 1, dtype=np.int64)
    np.cumsum(lens, out=ptr[1:])
    src = np.repeat(indptr[border] - ptr[:-1], lens) + np.arange(ptr[-1])
    idx = binv[indices[src]].astype(A.indices.dtype)
    if bs == 1:
        return border, _cheb_step, (ptr.astype(A.indptr.dtype), idx, data[src])
    order = (3 * border[:, None] + np.arange(3)).ravel()
    return order, _cheb_step_blocks3, (ptr, idx, np.ascontiguousarray(data[src]))


def _column_groups(Pm):
    """``[(cols, rows), ...]``: the columns m of ``Pm[i, m, j]`` grouped by the set of rows i
    where ``Pm[i, m, :]`` is non-zero (``rows`` increasing), groups in order of first column."""
    nz = Pm[:, :, 0] != 0
    for j in range(1, Pm.shape[2]):
        nz |= Pm[:, :, j] != 0
    keys = np.packbits(nz, axis=0).T
    _, first, label = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    label = np.asarray(label).ravel()
    return [(np.flatnonzero(label == g), np.flatnonzero(nz[:, m]))
            for g, m in sorted(enumerate(first), key=lambda gm: gm[1])]


@njit
def _project_rows(Pc, T, pos, out):
    """In place ``out[m, j] = sum_i' Pc[i', m, j] T[pos[i'], m]`` (the ``mu[n]`` of
    :func:`chebyshev_moments` on the rows ``pos`` of the stored ``T``), summed over i' in order
    (deterministic)."""
    n, M, J = Pc.shape
    for m in range(M):
        for j in range(J):
            out[m, j] = 0.0
    for i in range(n):
        k = pos[i]
        for m in range(M):
            x = T[k, m]
            for j in range(J):
                out[m, j] += Pc[i, m, j] * x


_COS_CACHE: dict = {}


def _cos_coefficients(t, bounds, N):
    """Chebyshev coefficients ``c[i, n]`` of ``cos(t_i sqrt(a x + b))`` on [-1, 1] (DCT-II).

    Memoised on (t, bounds, N) for the last few calls: a block of standing waves evaluates
    hundreds of responses on one time grid with one recurrence length (read-only result)."""
    key = (np.asarray(t, dtype=float).tobytes(), float(bounds.a), float(bounds.b), int(N))
    c = _COS_CACHE.get(key)
    if c is None:
        c = propagator_coefficients(np.asarray(t, dtype=float), bounds, N, kind="cos")
        c.setflags(write=False)
        if len(_COS_CACHE) >= 4:
            _COS_CACHE.pop(next(iter(_COS_CACHE)))
        _COS_CACHE[key] = c
    return c


def propagator_coefficients(t, bounds, n_moments, *, kind="cos"):
    """Chebyshev coefficients ``c[i, n]``, n < n_moments, of the propagators of ``u'' = -A u``
    (Eq 4.1 for a packing, Eq 2.17 in the symmetric form of Eq 2.20 for a chain) on the
    spectrum ``lambda = a x + b``, x in [-1, 1], at the times ``t_i``:

    * ``kind="cos"``: ``cos(t sqrt(lambda))`` (the velocity after an initial velocity);
    * ``kind="sin"``: ``sin(t sqrt(lambda)) / sqrt(lambda)`` (the displacement after it; ``t``
      at lambda = 0);

    continued as ``cosh`` / ``sinh`` for the negative lambda of a safety margin. Both are entire
    functions of lambda, so the series converges super-exponentially past ``n ~ t
    sqrt(hi - lo) / 2`` (:func:`moments_for_time`; Jacobi-Anger: for lo = 0 the cos coefficients
    are ``2 (-1)^n J_2n(t sqrt(hi))``). By Chebyshev-Gauss quadrature (DCT-II) on
    ``max(2 n_moments, 64)`` nodes; ``f(X) v = sum_n c_n T_n(X) v``.
    """
    V.choice("kind", kind, ("cos", "sin"))
    t = np.asarray(t, dtype=float)
    K = max(2 * n_moments, 64)
    x = np.cos(np.pi * (np.arange(K) + 0.5) / K)
    lam = bounds.a * x + bounds.b
    s = np.sqrt(np.abs(lam))
    ts = np.multiply.outer(t, s)
    neg = lam < 0
    if kind == "cos":
        f = np.cos(ts)
        f[:, neg] = np.cosh(ts[:, neg])
    else:  # t sinc: sin(ts) / s, exact at s = 0
        f = t[:, None] * np.sinc(ts / np.pi)
        f[:, neg] = t[:, None] * np.where(ts[:, neg] > 0, np.sinh(ts[:, neg])
                                          / np.where(ts[:, neg] > 0, ts[:, neg], 1.0), 1.0)
    c = scipy.fft.dct(f, type=2, axis=1)[:, :n_moments] / K
    c[:, 0] *= 0.5
    return c


def _prepare(A, w0, P, bounds):
    A = _check_matrix(A)
    W, Pm = _check_vectors(A, w0, P)
    bounds = spectral_bounds(A) if bounds is None else _check_bounds(bounds)
    g0 = np.einsum("imj,im->mj", Pm, W)  # X_j(0) for every initial vector m
    den = float(np.sum(g0 * g0))
    if not den > 0:
        raise ValueError("the observation vectors are orthogonal to w0 (|X(0)|^2 = 0); "
                         "expected a non-zero initial projection, got 0")
    return A, W, Pm, bounds, g0, den


def _response(A, w0, P, t, omega, bounds, n_moments):
    A, W, Pm, bounds, g0, den = _prepare(A, w0, P, bounds)
    if t is not None:
        t = V.increasing_grid("t", t)
        if t[0] < 0:
            raise ValueError(f"t must be >= 0, got t[0] = {t[0]!r}")
    if omega is not None:
        omega = V.increasing_grid("omega", omega)
        if omega[0] < 0:
            raise ValueError(f"omega must be >= 0, got omega[0] = {omega[0]!r}")
    if n_moments is None:
        if t is None:
            raise ValueError("n_moments must be given when no time grid t is, got None")
        N = moments_for_time(t[-1], bounds)
    else:
        N = V.positive_int("n_moments", n_moments, minimum=4)
    mu = _moments(A, W, Pm, N, bounds)
    _check_moments(mu, np.linalg.norm(W, axis=0)[:, None] * np.linalg.norm(Pm, axis=0), bounds)
    return response_from_moments(mu, bounds, t=t, omega=omega)


def response_from_moments(mu, bounds, *, t=None, omega=None):
    """VAF parts and spectrum from the moments ``mu[n, m, j]`` of :func:`chebyshev_moments`
    (the VAFs of Fig 4.2 and the power spectra of Figs 4.3 and 4.5).

    ``mu[0] = P^T w0`` is ``X(0)``, so ``den = sum mu[0]^2`` and the moments of the spectral
    measure of ``num(t)`` are ``nu_n = sum_mj mu[n, m, j] mu[0, m, j]``. Pass a column subset
    ``mu[:, cols]`` to evaluate some initial vectors of one blocked recurrence on their own.
    ``t`` and ``omega`` must be validated grids (as in :func:`vaf_chebyshev`).
    """
    mu = np.asarray(mu, dtype=float)
    if mu.ndim != 3 or mu.shape[0] < 4:
        raise ValueError(f"mu must have shape (n_moments >= 4, m, j), got {mu.shape}")
    bounds = _check_bounds(bounds)
    N = mu.shape[0]
    g0 = mu[0]
    den = float(np.sum(g0 * g0))
    if not den > 0:
        raise ValueError("the observation vectors are orthogonal to w0 (|X(0)|^2 = 0); "
                         "expected a non-zero initial projection, got 0")
    nu = np.einsum("nmj,mj->n", mu, g0)  # moments of the spectral measure of num(t)
    num = spec = None
    if t is not None:
        num = _cos_coefficients(t, bounds, N) @ nu
    if omega is not None:
        g = jackson_kernel(N)
        x = bounds.scale(omega ** 2)
        inside = np.abs(x) < 1
        xc = np.clip(x, -1 + 1e-15, 1 - 1e-15)
        theta = np.arccos(xc)
        series = g[0] * nu[0] + 2.0 * (np.cos(np.multiply.outer(theta, np.arange(1, N)))
                                       @ (g[1:] * nu[1:]))
        sigma = series / (np.pi * bounds.a * np.sqrt(1.0 - xc * xc))
        spec = np.where(inside, 2.0 * omega * sigma, 0.0)
    return WaveResponse(t, num, omega, spec, den, N)


def average_responses(parts) -> WaveResponse:
    """The thesis's ``< >`` over several responses (the two k directions of Table 4.1,
    packings): ``num``, ``spec`` and ``den`` summed separately, so that
    ``C = sum num / sum den`` and ``S = sum spec / sum den``. The grids are those of the first
    part (all must share them)."""
    parts = list(parts)
    if not parts or not all(isinstance(p, WaveResponse) for p in parts):
        raise ValueError(f"parts must be a non-empty sequence of WaveResponse, got {parts!r}")
    first = parts[0]
    num = None if first.num is None else sum(p.num for p in parts)
    spec = None if first.spec is None else sum(p.spec for p in parts)
    return WaveResponse(first.t, num, first.omega, spec, sum(p.den for p in parts),
                        first.n_moments)


def vaf_chebyshev(A, w0, P, t, *, bounds=None, n_moments=None, return_parts=False):
    """Normalised VAF ``C(t) = sum_mj X_mj(t) X_mj(0) / sum_mj X_mj(0)^2`` by Chebyshev expansion.

    ``X_mj(t) = P[:, m, j]^T cos(sqrt(A) t) w0[:, m]`` (module docstring; thesis C_alpha(k, t)
    after Table 4.1 with the real and imaginary Fourier parts as j and the directions as m).

    Parameters
    ----------
    A : sparse (n, n)
        ``M^-1/2 D M^-1/2``, symmetric PSD.
    w0 : array (n,) or (n, m)
        Mass-weighted initial velocities ``M^1/2 u_dot(0)`` (:func:`mass_weight`).
    P : array (n, q) or (n, m, q)
        Mass-weighted observation vectors ``M^-1/2 c`` for each initial vector.
    t : array
        Increasing times >= 0 (units t0).
    bounds : SpectralBounds, optional
        Default :func:`~granwave_core.disks.spectral.spectral_bounds` (A).
    n_moments : int, optional
        Default :func:`moments_for_time` (t[-1], bounds) (converged to rounding).
    return_parts : bool
        Return the :class:`WaveResponse` (``num``, ``den``) instead of ``C``.

    Returns
    -------
    C : ndarray (len(t),), or WaveResponse
    """
    r = _response(A, w0, P, t, None, bounds, n_moments)
    return r if return_parts else r.C


def spectrum_chebyshev(A, w0, P, omega, *, bounds=None, n_moments=1024, return_parts=False):
    """Power spectrum ``S(omega)`` with ``C(t) = int_0^inf S(omega) cos(omega t) d omega`` (the
    power spectra of Figs 4.3 and 4.5).

    Jackson-damped KPM estimate of the spectral measure of the bilinear forms of
    :func:`vaf_chebyshev` (same arguments), mapped from lambda to ``omega = sqrt(lambda)``;
    resolution ``d lambda ~ pi (hi - lo) / (2 n_moments)``, i.e. ``d omega ~ d lambda / 2 omega``.
    """
    r = _response(A, w0, P, None, omega, bounds, n_moments)
    return r if return_parts else r.S


def mode_response(A, mass, pos, diam, box, mode, n_k, *, t=None, omega=None, keep=None,
                  directions=DIRECTIONS, bounds=None, n_moments=None):
    """VAF and spectrum of one Table 4.1 mode, averaged over the k directions (both rows).

    Builds :func:`standing_wave` for each direction, mass-weights it and evaluates both
    directions in one blocked recurrence. Returns a :class:`WaveResponse` (``.C``, ``.S``); sum
    the parts of several packings for the ensemble average.
    """
    if not directions:
        raise ValueError(f"directions must be a non-empty subset of {DIRECTIONS}, got "
                         f"{directions!r}")
    waves = [standing_wave(pos, diam, box, mode, d, n_k, keep=keep) for d in directions]
    v0 = np.stack([w.v0 for w in waves], axis=1)
    obs = np.stack([w.obs for w in waves], axis=1)
    w0, P = mass_weight(v0, obs, mass)
    if n_moments is None and t is None:
        n_moments = 1024
    return _response(A, w0, P, t, omega, bounds, n_moments)


# --- direct integration -----------------------------------------------------------------------


def vaf_verlet(A, w0, P, t, dt, *, return_parts=False):
    """Same VAF as :func:`vaf_chebyshev` by velocity-Verlet integration of ``x'' = -A x`` (Eq 4.1
    in mass-weighted form), a direct check of the Chebyshev VAFs of Fig 4.2.

    ``x(0) = 0``, ``x'(0) = w0``; the velocities at the steps ``t / dt`` are projected on P.
    Global error O(dt^2) (phase error ``~ t omega^3 dt^2 / 24``). ``t`` must lie on the step grid.
    """
    A = _check_matrix(A)
    W, Pm = _check_vectors(A, w0, P)
    t = V.increasing_grid("t", t)
    dt = V.finite_scalar("dt", dt, lo=0.0, lo_open=True)
    if t[0] < 0:
        raise ValueError(f"t must be >= 0, got t[0] = {t[0]!r}")
    steps = np.rint(t / dt).astype(np.int64)
    off = np.abs(steps * dt - t)
    if np.any(off > 1e-9 * np.maximum(1.0, t)):
        i = int(np.argmax(off))
        raise ValueError(f"t must be multiples of dt = {dt!r}, got t[{i}] = {t[i]!r}")
    g0 = np.einsum("imj,im->mj", Pm, W)
    den = float(np.sum(g0 * g0))
    if not den > 0:
        raise ValueError("the observation vectors are orthogonal to w0 (|X(0)|^2 = 0); "
                         "expected a non-zero initial projection, got 0")
    x = np.zeros_like(W)
    v = W.copy()
    acc = np.zeros_like(W)
    num = np.empty(t.size)
    step = 0
    for i, s in enumerate(steps):
        while step < s:
            v += 0.5 * dt * acc
            x += dt * v
            acc = -(A @ x)
            v += 0.5 * dt * acc
            step += 1
        num[i] = float(np.sum(np.einsum("imj,im->mj", Pm, v) * g0))
    r = WaveResponse(t, num, None, None, den, 0)
    return r if return_parts else r.C


# --- Eq. 4.3 fit ------------------------------------------------------------------------------


def _damped_cos(t, omega, gamma):
    return np.exp(-gamma * t) * np.cos(omega * t)


def _initial_guess(t, C):
    """omega from the mean spacing of the first zero crossings, gamma from the extrema."""
    s = np.sign(C)
    idx = np.nonzero(s[1:] * s[:-1] < 0)[0]
    if idx.size == 0:
        raise ValueError("C must cross zero at least once to start the fit (no oscillation), "
                         "got no zero crossing; pass omega0")
    tz = t[idx] - C[idx] * (t[idx + 1] - t[idx]) / (C[idx + 1] - C[idx])
    if tz.size >= 2:
        omega = np.pi / np.mean(np.diff(tz[:6]))
    else:
        omega = 0.5 * np.pi / tz[0]
    # envelope from the absolute extrema between crossings
    ext_t, ext_c = [0.0], [abs(C[0])]
    bounds = np.concatenate(([0], idx + 1, [t.size]))
    for lo, hi in zip(bounds[1:-1], bounds[2:]):
        if hi - lo >= 1:
            j = lo + int(np.argmax(np.abs(C[lo:hi])))
            ext_t.append(t[j])
            ext_c.append(abs(C[j]))
    ext_t, ext_c = np.array(ext_t), np.array(ext_c)
    good = ext_c > 1e-3 * ext_c[0]
    if good.sum() >= 2:
        slope = np.polyfit(ext_t[good][:6], np.log(ext_c[good][:6]), 1)[0]
        gamma = max(-slope, 1e-6 * omega)
    else:
        gamma = 0.1 * omega
    return float(omega), float(gamma)


def fit_damped_cosine(t, C, *, t_max=None, omega0=None, gamma0=None, n_decay=3.0,
                      min_periods=3.0):
    """Fit Eq. 4.3, ``C(t) = exp(-gamma t) cos(omega t)``, to a VAF.

    Window rule: fit on ``0 <= t <= t_w`` with ``t_w = max(n_decay / gamma, min_periods * 2 pi /
    omega)`` (envelope down to ``e^-n_decay`` but at least ``min_periods`` periods), capped by
    ``t_max`` and the data; ``t_w`` is computed from the starting values, the fit is done, and
    ``t_w`` is recomputed once from the fitted values and the fit repeated.

    Starting values: ``omega0`` (e.g. the peak of S(omega)) and ``gamma0`` if given, else from the
    zero crossings (``omega = pi / mean spacing``) and the decay of the extrema.

    Returns
    -------
    DampedCosineFit
        ``omega, gamma`` (1/t0), their standard errors from the covariance of
        ``scipy.optimize.curve_fit``, the window ``t_window`` and the RMS residual in the window.
        A VAF that is not one damped cosine (two branches at small rho) shows a large ``rms``:
        callers should flag fits with rms above a few percent of C(0).
    """
    t = V.increasing_grid("t", t)
    C = V.finite_array("C", C, ndim=1)
    if C.size != t.size:
        raise ValueError(f"C must have the length of t ({t.size}), got {C.size}")
    if t.size < 8:
        raise ValueError(f"t must have at least 8 points for a 2-parameter fit, got {t.size}")
    if t_max is not None:
        t_max = V.finite_scalar("t_max", t_max, lo=t[0], lo_open=True)
    n_decay = V.finite_scalar("n_decay", n_decay, lo=0.0, lo_open=True)
    min_periods = V.finite_scalar("min_periods", min_periods, lo=0.0, lo_open=True)
    if omega0 is None or gamma0 is None:
        w_guess, g_guess = _initial_guess(t, C)
        omega0 = w_guess if omega0 is None else omega0
        gamma0 = g_guess if gamma0 is None else gamma0
    omega = V.finite_scalar("omega0", omega0, lo=0.0, lo_open=True)
    gamma = V.finite_scalar("gamma0", gamma0, lo=0.0)
    t_end = t[-1] if t_max is None else min(t_max, t[-1])
    popt = pcov = None
    tw = t_end
    for _ in range(2):
        tw = max(n_decay / max(gamma, 1e-300), min_periods * 2 * np.pi / omega)
        tw = min(tw, t_end)
        sel = t <= tw
        if sel.sum() < 8:
            sel = np.arange(t.size) < 8
            tw = float(t[7])
        popt, pcov = curve_fit(_damped_cos, t[sel], C[sel], p0=(omega, gamma),
                               bounds=([0.0, 0.0], [np.inf, np.inf]), method="trf")
        omega, gamma = float(popt[0]), float(popt[1])
        if not omega > 0:
            raise ValueError("the fit of Eq. 4.3 collapsed to omega = 0 (no oscillation); "
                             f"expected omega > 0, got {omega!r}")
    resid = C[sel] - _damped_cos(t[sel], omega, gamma)
    se = np.sqrt(np.clip(np.diag(pcov), 0.0, None))
    return DampedCosineFit(omega, gamma, float(se[0]), float(se[1]), float(tw),
                           float(np.sqrt(np.mean(resid ** 2))))
