"""Vibrational density of states of disk packings by the kernel polynomial method (Sect. 4.3).

The thesis's vDOS ``g(omega)`` (Fig. 4.1) is the distribution of the eigenfrequencies
``omega_q = sqrt(lambda_q)`` of ``M^-1 D`` (Eq. 4.1-4.2), equivalently of the symmetric matrix
``A = M^-1/2 D M^-1/2`` (:func:`mass_normalized`). Dense diagonalisation of the 6144 x 6144
matrix of one N = 2048 packing costs ~12 s; the book needs 100 packings x ~8 stiffness ratios, so
the default path here is the kernel polynomial method (KPM) of Weisse, Wellein, Alvermann and
Fehske, Rev. Mod. Phys. 78, 275 (2006):

1. scale ``A`` to ``X = (A - b) / a`` with spectrum inside [-1, 1] (:func:`spectral_bounds`);
2. Chebyshev moments ``mu_n = tr T_n(X) / dim`` by stochastic trace estimation with Rademacher
   vectors, blocked over the vectors and with the doubling trick
   ``mu_2n = 2 <T_n|T_n> - mu_0``, ``mu_2n+1 = 2 <T_n+1|T_n> - mu_1`` (RMP Eq. 89) so that
   ``n_moments`` moments cost ``n_moments / 2`` sparse block products (:func:`kpm_moments`);
3. Jackson kernel damping (RMP Eq. 71) and, instead of evaluating the density pointwise and
   mapping it by ``g(omega) = 2 omega rho(omega^2)``, the *cumulative* spectral distribution
   ``F(x) = [g_0 mu_0 (pi - theta) - 2 sum_n g_n mu_n sin(n theta) / n] / pi``, ``x = cos theta``,
   integrated exactly over each frequency bin ``[w1, w2] -> [w1^2, w2^2]`` (:func:`kpm_cumulative`,
   :func:`vdos`). Bin integration is exact for the square-root map (no Jacobian singularity at
   omega = 0) and conserves the total weight; a bin whose lower edge is omega = 0 also collects the
   Jackson-broadened tail that leaks below lambda = 0.

Exact zero modes (the two uniform translations of a periodic packing; all rotations when
``k_t = 0``) are a delta at lambda = 0. They are removed in moment space: their exact contribution
``n_zero / dim * T_n(x_0)``, ``x_0 = -b / a``, is subtracted from the estimated moments and the
rest renormalised by ``dim / (dim - n_zero)``. The subtraction is exact in expectation (the
trace estimator is unbiased), so g(omega) integrates to 1 over the non-zero modes.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.sparse as sp
from scipy.linalg import eigh_tridiagonal
from scipy.sparse.linalg import eigsh

from granwave_core import _validate as V
from granwave_core._numba import njit

__all__ = [
    "SpectralBounds",
    "mass_normalized",
    "spectral_bounds",
    "max_frequency",
    "jackson_kernel",
    "kpm_moments",
    "kpm_cumulative",
    "kpm_density",
    "vdos",
    "vdos_dense",
    "binned_vdos",
    "NormalModes",
    "normal_modes",
    "VDOS_DEFAULTS",
]

#: Defaults of :func:`vdos`, chosen by ``benchmarks/bench_ch4_spectral.py`` (N = 2048, rho = 1,
#: bins d omega = 0.05 on 0..7): per packing L1(KPM - dense) ~ 0.03, the same as L1 between the
#: dense vDOS of two packings; highest peak within one bin, cutoff bin identical; ~1.3 s against
#: 12 s (idle machine) to 100 s (loaded) for dense eigvalsh. The Jackson resolution
#: ``d lambda ~ pi lambda_max / 1024`` gives ``d omega = d lambda / (2 omega) < 0.05`` above
#: omega ~ 0.7 for lambda_max <= 45 (omega_c <= 6.7); the stochastic part averages out over
#: configurations (16 vectors x 100 packings).
VDOS_DEFAULTS = dict(n_moments=1024, n_vectors=16)

#: Default memory limit of the dense paths (``max_bytes=`` overrides it): they need about
#: ``16 dim^2`` bytes (eigenvalues, :func:`vdos_dense`) and ``32 dim^2`` (eigenvectors,
#: :func:`normal_modes`), so the default admits dim <= 16384 and 11585.
MAX_BYTES = 4 * 2**30


class SpectralBounds(NamedTuple):
    """Interval ``[lo, hi]`` containing the spectrum of ``A``; ``X = (A - b) / a``."""

    lo: float
    hi: float

    @property
    def a(self) -> float:
        return 0.5 * (self.hi - self.lo)

    @property
    def b(self) -> float:
        return 0.5 * (self.hi + self.lo)

    def scale(self, lam):
        """lambda -> x = (lambda - b) / a."""
        return (np.asarray(lam, dtype=float) - self.b) / self.a


# --- validation -------------------------------------------------------------------------------


def _check_matrix(A, name="A"):
    """Return ``A`` as float64 CSR with sorted indices, checking it is real, square and
    symmetric."""
    dtype = A.dtype if sp.issparse(A) else np.asarray(A).dtype
    if dtype.kind not in "biuf":
        raise ValueError(f"{name} must be a real symmetric matrix, got dtype {dtype}")
    if not sp.issparse(A):
        arr = np.asarray(A)
        if arr.ndim != 2:
            raise ValueError(f"{name} must be a 2-D square matrix, got shape {arr.shape}")
        A = sp.csr_matrix(arr)
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        raise ValueError(f"{name} must be square, got shape {A.shape}")
    if A.shape[0] < 2:
        raise ValueError(f"{name} must be at least 2 x 2, got shape {A.shape}")
    A = sp.csr_matrix(A, dtype=np.float64)
    A.sort_indices()
    if not np.all(np.isfinite(A.data)):
        raise ValueError(f"{name} must be finite, got a non-finite entry")
    asym = abs(A - A.T)
    scale = abs(A).max() if A.nnz else 0.0
    if asym.nnz and asym.max() > 1e-10 * max(scale, 1e-300):
        raise ValueError(
            f"{name} must be symmetric (|A - A^T| <= 1e-10 max|A|), got max|A - A^T| = "
            f"{asym.max():.3e} with max|A| = {scale:.3e}")
    return A


def _check_bounds(bounds):
    if isinstance(bounds, SpectralBounds):
        return bounds
    b = V.finite_array("bounds", bounds, ndim=1)
    if b.size != 2 or not b[1] > b[0]:
        raise ValueError(f"bounds must be (lo, hi) with hi > lo, got {bounds!r}")
    return SpectralBounds(float(b[0]), float(b[1]))


def _rng(rng):
    if isinstance(rng, np.random.Generator):
        return rng
    if rng is None:
        raise ValueError("rng must be a numpy.random.Generator or an integer seed, got None")
    if isinstance(rng, (int, np.integer)) and not isinstance(rng, bool):
        return np.random.default_rng(int(rng))
    raise ValueError(f"rng must be a numpy.random.Generator or an integer seed, got {rng!r}")


# --- matrices and bounds ----------------------------------------------------------------------


def mass_normalized(D, mass):
    """``A = M^-1/2 D M^-1/2`` for a diagonal mass matrix (Eq. 4.1 in symmetric form).

    Parameters
    ----------
    D : sparse (n, n)
        Symmetric dynamical matrix (Eq. 4.2).
    mass : array (n,)
        Diagonal of the mass matrix ``M`` (m, m, I per disk), > 0.

    Returns
    -------
    scipy.sparse.csr_matrix
        ``A`` with the eigenvalues ``lambda_q = omega_q^2`` of ``M^-1 D``.
    """
    D = _check_matrix(D, "D")
    m = V.positive_array("mass", mass)
    if m.size != D.shape[0]:
        raise ValueError(f"mass must have length {D.shape[0]} (= D.shape[0]), got {m.size}")
    s = sp.diags(1.0 / np.sqrt(m))
    A = sp.csr_matrix(s @ D @ s)
    A.sort_indices()
    return A


def _largest_eigenvalue(A, rng):
    """Accurate largest eigenvalue (ARPACK ``eigsh``, tol 1e-8)."""
    if A.shape[0] <= 64:
        return float(np.linalg.eigvalsh(A.toarray())[-1])
    v0 = rng.standard_normal(A.shape[0])
    return float(eigsh(A, k=1, which="LA", v0=v0, tol=1e-8, return_eigenvectors=False)[0])


def _lanczos_upper(A, rng, steps=100):
    """Upper estimate ``theta_max + |beta_k z_k|`` of lambda_max from ``steps`` Lanczos steps.

    ``theta_max`` is the largest Ritz value (a lower bound of lambda_max) and ``|beta_k z_k|`` the
    residual norm of its Ritz pair; an eigenvalue lies within that distance of ``theta_max``
    (Kahan), which bounds lambda_max once the top Ritz pair has found the top of the spectrum.
    Cheap and robust for clustered spectra where ARPACK's convergence to 1e-8 stalls. Plain
    Lanczos (no reorthogonalisation: ghosts do not raise the largest Ritz value).
    """
    n = A.shape[0]
    if n <= 200:
        return float(np.linalg.eigvalsh(A.toarray())[-1])
    k = min(steps, n)
    q = rng.standard_normal(n)
    q /= np.linalg.norm(q)
    q_prev = np.zeros(n)
    alpha, beta = np.zeros(k), np.zeros(k)
    b = 0.0
    for j in range(k):
        w = A @ q - b * q_prev
        alpha[j] = q @ w
        w -= alpha[j] * q
        b = float(np.linalg.norm(w))
        beta[j] = b
        if b < 1e-14 * max(abs(alpha[j]), 1.0):
            k = j + 1
            break
        q_prev, q = q, w / b
    theta, z = eigh_tridiagonal(alpha[:k], beta[:k - 1])
    return float(theta[-1] + abs(beta[k - 1] * z[-1, -1]))


def spectral_bounds(A, *, margin=0.01, psd=True, seed=0):
    """Interval containing the spectrum of the symmetric matrix ``A``.

    The largest eigenvalue is bounded from 100 Lanczos steps (largest Ritz value plus its
    residual norm, :func:`_lanczos_upper`); for a positive semi-definite ``A`` (a stable
    packing's dynamical matrix) the lower edge is ``-1e-9 lambda_max``, otherwise the smallest
    eigenvalue is bounded the same way. The interval is widened by ``margin`` times its width
    (upwards only for ``psd``) so that rounding never puts an eigenvalue outside [-1, 1] after
    scaling (KPM requires it; RMP 78, 275, Sect. II.B). :func:`kpm_moments` checks
    ``|mu_n| <= 1`` and raises if the bounds were too tight.

    Parameters
    ----------
    A : sparse (n, n), symmetric
    margin : float, >= 0
    psd : bool
        Take 0 as the lower spectral edge (not checked: a stable packing's matrix is PSD;
        with ``psd=False`` the smallest eigenvalue comes from Lanczos too).
    seed : int
        Seed of the Lanczos start vector (results are deterministic).

    Returns
    -------
    SpectralBounds
    """
    A = _check_matrix(A)
    margin = V.finite_scalar("margin", margin, lo=0.0)
    rng = np.random.default_rng(seed)
    hi = _lanczos_upper(A, rng)
    if psd:
        if hi <= 0:
            raise ValueError(f"A must be positive semi-definite with a positive largest "
                             f"eigenvalue, got lambda_max = {hi!r}")
        # a tiny margin below 0 only: rounding puts zero modes at |lambda| ~ 1e-13, and a wide
        # negative margin would make cos(t sqrt(lambda)) = cosh(t sqrt(-lambda)) huge there
        # (waves.vaf_chebyshev expands that entire function over the whole interval)
        return SpectralBounds(-1e-9 * hi, hi * (1.0 + margin))
    lo = -_lanczos_upper(-A, rng)
    width = max(hi - lo, 1e-300)
    return SpectralBounds(lo - margin * width, hi + margin * width)


def max_frequency(A, *, seed=0):
    """Cutoff ``omega_c = sqrt(lambda_max)`` (Fig. 4.1: g(omega) = 0 for omega >= omega_c).

    Lanczos (``eigsh``) on ``A = M^-1/2 D M^-1/2``; in units of 1/t0 when ``A`` is built with
    k_n = m = 1.
    """
    A = _check_matrix(A)
    lam = _largest_eigenvalue(A, np.random.default_rng(seed))
    return float(np.sqrt(max(lam, 0.0)))


# --- Chebyshev recurrence kernel ---------------------------------------------------------------


@njit
def _cheb_step(indptr, indices, data, inv_a, b, X, Y):
    """In place ``Y <- 2 (A X - b X) / a - Y`` for CSR ``A`` and blocks X, Y of shape (n, m).

    One fused three-term Chebyshev step (RMP 78, 275, Eq. 28), row by row in a fixed order
    (deterministic). ``Y`` holds ``T_{n-1}`` on entry and ``T_{n+1}`` on exit.
    """
    n, m = X.shape
    acc = np.empty(m)
    two_inv_a = 2.0 * inv_a
    for i in range(n):
        for c in range(m):
            acc[c] = -b * X[i, c]
        for jj in range(indptr[i], indptr[i + 1]):
            j = indices[jj]
            v = data[jj]
            for c in range(m):
                acc[c] += v * X[j, c]
        for c in range(m):
            Y[i, c] = two_inv_a * acc[c] - Y[i, c]


@njit
def _cheb_step_blocks3(bindptr, bindices, bdata, inv_a, b, X, Y):
    """:func:`_cheb_step` for a matrix of full 3 x 3 blocks (x, y, theta of a disk): block row
    P is rows 3P..3P+2, ``bdata[jj]`` the block at block column ``bindices[jj]``.

    Each row adds the same products in the same order as :func:`_cheb_step` on the CSR matrix
    whose rows list their blocks in this order, column by column (bit-identical); a row of
    ``X`` is read once per block instead of once per entry.
    """
    n, m = X.shape
    acc0 = np.empty(m)
    acc1 = np.empty(m)
    acc2 = np.empty(m)
    two_inv_a = 2.0 * inv_a
    for P in range(n // 3):
        r = 3 * P
        for c in range(m):
            acc0[c] = -b * X[r, c]
            acc1[c] = -b * X[r + 1, c]
            acc2[c] = -b * X[r + 2, c]
        for jj in range(bindptr[P], bindptr[P + 1]):
            q = 3 * bindices[jj]
            for k in range(3):
                v0 = bdata[jj, 0, k]
                v1 = bdata[jj, 1, k]
                v2 = bdata[jj, 2, k]
                for c in range(m):
                    x = X[q + k, c]
                    acc0[c] += v0 * x
                    acc1[c] += v1 * x
                    acc2[c] += v2 * x
        for c in range(m):
            Y[r, c] = two_inv_a * acc0[c] - Y[r, c]
            Y[r + 1, c] = two_inv_a * acc1[c] - Y[r + 1, c]
            Y[r + 2, c] = two_inv_a * acc2[c] - Y[r + 2, c]


def _cheb_first(A, bounds, X):
    """``T_1 X = (A X - b X) / a``."""
    return (A @ X - bounds.b * X) / bounds.a


def jackson_kernel(n_moments):
    """Jackson damping factors ``g_n``, n = 0..N-1 (RMP 78, 275, Eq. 71)."""
    N = V.positive_int("n_moments", n_moments, minimum=2)
    n = np.arange(N)
    q = np.pi / (N + 1)
    return ((N - n + 1) * np.cos(q * n) + np.sin(q * n) / np.tan(q)) / (N + 1)


def kpm_moments(A, n_moments, *, n_vectors, rng, bounds=None):
    """Chebyshev moments of the spectral density of ``A`` by stochastic trace estimation.

    ``mu_n = (1 / dim) tr T_n((A - b) / a)`` estimated as ``(1 / (R dim)) sum_r r^T T_n r`` over
    ``R = n_vectors`` Rademacher vectors, all vectors in one block; the doubling identities
    (RMP 78, 275, Eq. 89) give 2 moments per sparse block product.

    Parameters
    ----------
    A : sparse (n, n), symmetric
    n_moments : int, even, >= 4
    n_vectors : int, >= 1
    rng : numpy.random.Generator or int seed
    bounds : SpectralBounds or (lo, hi), optional
        Default :func:`spectral_bounds` (A).

    Returns
    -------
    mu : ndarray (n_moments,)
        ``mu[0] = 1`` up to rounding.
    """
    A = _check_matrix(A)
    N = V.positive_int("n_moments", n_moments, minimum=4)
    if N % 2:
        raise ValueError(f"n_moments must be even (doubling trick), got {N}")
    R = V.positive_int("n_vectors", n_vectors)
    gen = _rng(rng)
    bounds = spectral_bounds(A) if bounds is None else _check_bounds(bounds)
    dim = A.shape[0]
    r = gen.integers(0, 2, size=(dim, R)).astype(np.float64) * 2.0 - 1.0
    mu = np.empty(N)
    t_prev = r.copy()
    t_cur = _cheb_first(A, bounds, r)
    mu0 = float(np.sum(r * r))
    mu1 = float(np.sum(r * t_cur))
    mu[0], mu[1] = mu0, mu1
    for n in range(1, N // 2):
        # moments 2n, 2n+1 need T_n and T_{n+1}
        mu[2 * n] = 2.0 * float(np.sum(t_cur * t_cur)) - mu0
        _cheb_step(A.indptr, A.indices, A.data, 1.0 / bounds.a, bounds.b, t_cur, t_prev)
        t_prev, t_cur = t_cur, t_prev  # t_cur = T_{n+1}, t_prev = T_n
        mu[2 * n + 1] = 2.0 * float(np.sum(t_cur * t_prev)) - mu1
    mu /= R * dim
    _check_moments(mu, 1.0, bounds)
    return mu


def _check_moments(mu, limit, bounds):
    """|mu_n| <= limit holds when the spectrum lies in the bounds (|T_n(x)| <= 1 on [-1, 1])."""
    ratio = float(np.max(np.abs(mu) / (np.asarray(limit) * (1.0 + 1e-6) + 1e-300)))
    if not ratio <= 1.0:
        raise ValueError(
            f"Chebyshev moments grew to {ratio:.3e} times their bound |T_n| <= 1: expected the "
            f"spectrum of A inside bounds = ({bounds.lo!r}, {bounds.hi!r}), got eigenvalues "
            "outside")


def _remove_zero_modes(mu, bounds, n_zero, dim):
    if n_zero == 0:
        return mu
    x0 = float(bounds.scale(0.0))
    tn = np.cos(np.arange(mu.size) * np.arccos(np.clip(x0, -1.0, 1.0)))
    f = n_zero / dim
    return (mu - f * tn) / (1.0 - f)


def kpm_cumulative(mu, bounds, lam, *, kernel="jackson"):
    """Cumulative spectral distribution ``F(lambda)`` from Chebyshev moments.

    ``F(x) = [g_0 mu_0 (pi - theta) - 2 sum_{n>=1} g_n mu_n sin(n theta) / n] / pi`` with
    ``x = cos theta = (lambda - b) / a``: the exact integral from -1 to x of the KPM density
    (RMP 78, 275, Eq. 70). Values of ``lambda`` outside the bounds are clipped (F = 0 below,
    ``mu_0`` above; ``-inf`` gives exactly 0).
    """
    mu = V.finite_array("mu", mu, ndim=1)
    bounds = _check_bounds(bounds)
    g = jackson_kernel(mu.size) if kernel == "jackson" else np.ones(mu.size)
    lam = np.asarray(lam, dtype=float)
    if np.any(np.isnan(lam)):
        raise ValueError("lam must not be NaN (+-inf allowed), got NaN")
    theta = np.arccos(np.clip(bounds.scale(lam), -1.0, 1.0))
    n = np.arange(1, mu.size)
    s = np.sin(np.multiply.outer(theta, n)) @ (g[1:] * mu[1:] / n)
    return (g[0] * mu[0] * (np.pi - theta) - 2.0 * s) / np.pi


def kpm_density(mu, bounds, lam):
    """KPM density ``rho(lambda)`` (per unit lambda) with the Jackson kernel (RMP Eq. 70).

    ``rho(lambda) = [g_0 mu_0 + 2 sum_n g_n mu_n T_n(x)] / (pi a sqrt(1 - x^2))``; zero outside
    the bounds. Use :func:`vdos` for binned frequency densities.
    """
    mu = V.finite_array("mu", mu, ndim=1)
    bounds = _check_bounds(bounds)
    lam = V.finite_array("lam", lam)
    x = bounds.scale(lam)
    inside = np.abs(x) < 1
    xc = np.clip(x, -1 + 1e-15, 1 - 1e-15)
    g = jackson_kernel(mu.size)
    theta = np.arccos(xc)
    n = np.arange(1, mu.size)
    series = g[0] * mu[0] + 2.0 * (np.cos(np.multiply.outer(theta, n)) @ (g[1:] * mu[1:]))
    return np.where(inside, series / (np.pi * bounds.a * np.sqrt(1.0 - xc * xc)), 0.0)


def _check_edges(omega_edges):
    e = V.increasing_grid("omega_edges", omega_edges)
    if e[0] < 0:
        raise ValueError(f"omega_edges must be >= 0, got omega_edges[0] = {e[0]!r}")
    return e


def _vdos_args(A, omega_edges, n_zero):
    A = _check_matrix(A)
    edges = _check_edges(omega_edges)
    n_zero = V.positive_int("n_zero", n_zero, minimum=0)
    dim = A.shape[0]
    if n_zero >= dim:
        raise ValueError(f"n_zero must be < dim = {dim}, got {n_zero}")
    return A, edges, n_zero, dim


def _nonzero_modes(lam, n_zero):
    """Indices (increasing) of the eigenvalues left when the ``n_zero`` of smallest magnitude
    are dropped."""
    return np.sort(np.argsort(np.abs(lam), kind="stable")[n_zero:])


def binned_vdos(omega, omega_edges):
    """vDOS of a list of eigenfrequencies: ``g = counts / (len(omega) * d_omega)`` per bin, so
    that ``sum g d_omega = 1`` when the bins cover the spectrum (``numpy.histogram`` bins)."""
    omega = V.finite_array("omega", omega, ndim=1)
    edges = _check_edges(omega_edges)
    if omega.size == 0:
        raise ValueError("omega must hold at least one frequency, got an empty array")
    counts, _ = np.histogram(omega, bins=edges)
    return counts / (omega.size * np.diff(edges))


def vdos_dense(A, omega_edges, *, n_zero=0, max_bytes=MAX_BYTES):
    """vDOS by dense diagonalisation (``numpy.linalg.eigvalsh``), same bins and normalisation.

    The ``n_zero`` eigenvalues of smallest magnitude are dropped; ``omega = sqrt(max(lambda,0))``;
    ``g = counts / ((dim - n_zero) * d_omega)`` (:func:`binned_vdos`). A matrix whose dense
    copies need more than ``max_bytes`` (about ``16 dim^2``) is refused.
    """
    A, edges, n_zero, dim = _vdos_args(A, omega_edges, n_zero)
    V.check_bytes(f"dense eigenvalues of a {dim} x {dim} matrix", 16 * dim**2, max_bytes)
    lam = np.linalg.eigvalsh(A.toarray())
    omega = np.sqrt(np.maximum(lam[_nonzero_modes(lam, n_zero)], 0.0))
    return binned_vdos(omega, edges)


class NormalModes(NamedTuple):
    """Non-zero normal modes of ``A`` with their kinetic energies (thesis Sect. 4.4, Fig 4.6).

    omega : (dim - n_zero,) eigenfrequencies ``sqrt(max(lambda, 0))``, in eigenvalue order.
    K : translational energy ``(K_x + K_y) / 2`` of each mode.
    Q : rotational energy of each mode (zeros without rotations).
    """

    omega: np.ndarray
    K: np.ndarray
    Q: np.ndarray


def normal_modes(A, *, dof, n_zero=0, max_bytes=MAX_BYTES):
    """Dense eigenvectors of ``A = M^-1/2 D M^-1/2`` and their energies (Sect. 4.4, Fig 4.6).

    The thesis's ``K_v = sum_i m u_iv^2 / 2N`` (v = x, y), ``Q = sum_i I_i theta_i^2 / 2N``
    with the eigenvector ``u_q`` taken as a velocity (``u_dot_q = u_q / t0``). For the unit
    mass-weighted eigenvector ``w = M^1/2 u`` of ``A`` these are ``K_v = sum_i w_iv^2 / 2N``
    and ``Q = sum_i w_itheta^2 / 2N``, hence ``K_x + K_y + Q = 1 / 2N`` (``2 K + Q``) for every
    mode; N is the number of disks of ``A`` (``dim / dof``, rattlers removed).

    Parameters
    ----------
    A : sparse (dim, dim)
        Mass-weighted dynamical matrix, DOF order ``x_1, y_1, theta_1, x_2, ...`` (``dof = 3``)
        or ``x_1, y_1, x_2, ...`` (``dof = 2``, then ``Q = 0``).
    dof : {2, 3}
        Degrees of freedom per disk.
    n_zero : int
        Exact zero modes to drop (the ``n_zero`` eigenvalues of smallest magnitude).
    max_bytes : refuse a matrix whose dense eigenvectors need more (about ``32 dim^2`` bytes).

    Returns
    -------
    NormalModes
    """
    A = _check_matrix(A)
    if dof not in (2, 3):
        raise ValueError(f"dof must be 2 or 3, got {dof!r}")
    dim = A.shape[0]
    if dim % dof:
        raise ValueError(f"A.shape[0] = {dim} must be a multiple of dof = {dof}")
    n_zero = V.positive_int("n_zero", n_zero, minimum=0)
    if n_zero >= dim:
        raise ValueError(f"n_zero must be < dim = {dim}, got {n_zero}")
    V.check_bytes(f"dense eigenvectors of a {dim} x {dim} matrix", 32 * dim**2, max_bytes)
    n = dim // dof
    lam, w = np.linalg.eigh(A.toarray())
    w2 = (w * w).reshape(n, dof, -1)
    kx, ky = w2[:, 0].sum(0), w2[:, 1].sum(0)
    q = w2[:, 2].sum(0) if dof == 3 else np.zeros_like(kx)
    keep = _nonzero_modes(lam, n_zero)
    return NormalModes(np.sqrt(np.maximum(lam[keep], 0.0)), (0.5 * (kx + ky) / (2 * n))[keep],
                       (q / (2 * n))[keep])


def vdos(A, omega_edges, *, method="kpm", n_moments=None, n_vectors=None, rng=0, n_zero=0,
         bounds=None, max_bytes=MAX_BYTES):
    """Vibrational density of states ``g(omega)`` per frequency bin (Fig. 4.1).

    Parameters
    ----------
    A : sparse (n, n)
        ``M^-1/2 D M^-1/2`` (:func:`mass_normalized`); eigenvalues ``omega_q^2``.
    omega_edges : array (n_bins + 1,)
        Increasing bin edges in 1/t0, >= 0.
    method : {"kpm", "dense"}
    n_moments, n_vectors : int
        KPM moments and random vectors (defaults :data:`VDOS_DEFAULTS`).
    rng : numpy.random.Generator or int seed
    n_zero : int
        Number of exact zero modes to remove (delta at lambda = 0; see module docstring).
    bounds : SpectralBounds, optional
    max_bytes : memory limit of the KPM vectors (``8 dim n_vectors`` bytes, times 3) or of the
        dense path (:func:`vdos_dense`).

    Returns
    -------
    g : ndarray (n_bins,)
        Probability density per unit omega in each bin, normalised over the ``dim - n_zero``
        non-zero modes: ``sum(g * diff(omega_edges)) = 1`` for bins covering the spectrum.
    """
    V.choice("method", method, {"kpm", "dense"})
    if method == "dense":
        return vdos_dense(A, omega_edges, n_zero=n_zero, max_bytes=max_bytes)
    A, edges, n_zero, dim = _vdos_args(A, omega_edges, n_zero)
    n_moments = VDOS_DEFAULTS["n_moments"] if n_moments is None else n_moments
    n_vectors = VDOS_DEFAULTS["n_vectors"] if n_vectors is None else n_vectors
    V.check_bytes(f"KPM with {n_vectors} vectors of dimension {dim}",
                 24 * dim * V.positive_int("n_vectors", n_vectors), max_bytes)
    bounds = spectral_bounds(A) if bounds is None else _check_bounds(bounds)
    mu = kpm_moments(A, n_moments, n_vectors=n_vectors, rng=rng, bounds=bounds)
    mu = _remove_zero_modes(mu, bounds, n_zero, dim)
    lam_edges = edges ** 2
    lam_edges[edges <= 0] = -np.inf  # the first bin collects the leakage below lambda = 0
    F = kpm_cumulative(mu, bounds, lam_edges)
    return np.diff(F) / np.diff(edges)
