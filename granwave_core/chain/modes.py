"""Exact eigenmode solution of the linear(ized) chain (Eqs 2.17-2.33, 3.11-3.25).

The chain ``M u'' = K u`` (Eq 2.17 / 3.11) has N moving particles between fixed walls
(u_0 = u_{N+1} = 0) and N + 1 springs k (``contacts.spring_constants``). With ``A = -M^-1 K``
the eigenproblem ``A s = omega^2 s`` (Eq 2.20) is solved through the symmetric tridiagonal
matrix ``D = M^-1/2 (-K) M^-1/2`` (same eigenvalues; ``S = M^-1/2 Y``), which gives
M-orthonormal eigenvectors ``S^T M S = I`` (Eq 2.21) and hence ``S^-1 = S^T M``.

The solution (Eqs 2.24-2.27 with f = 0) is, per mode j,
``z_j(t) = z0_j cos(omega_j t) + w0_j sin(omega_j t) / omega_j``, ``u = S z``, with
``z0 = S^T M u0`` (Eq 2.25) and ``w0 = S^T M v0`` (so ``a = H^-1 w0``, Eq 2.26).

Erratum (Eqs 2.31, 3.22, 5.14): the printed impulse response
``u_p = v0 sum_j S_pj S_1j sin(omega_j t) / omega_j`` uses ``S^-1 = S^T``; with M-orthonormal
vectors the exact coefficient is ``(S^-1 v0)_j = b_n S_nj v0`` for an impulse on particle n.
The two agree only when the source mass is 1. ``impulse_response(coefficients="thesis")``
reproduces the printed form.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from scipy import linalg

from granwave_core import _validate as V
from granwave_core._numba import njit
from granwave_core.chain.contacts import spring_constants

_SIGN_TOL = 1e-8
_BLOCK = 64  # block length of the angle-addition cos/sin tables
_RESEED = 16  # blocks between exact seeds of the block-start recurrence
_CHUNK = 1024  # time samples per BLAS product in synthesize
_DROP = 1e-16  # relative size below which a mode is left out of a synthesis (_synthesize)
#: Default memory limit of one call (``max_bytes=`` overrides it): the dense eigenvectors of a
#: chain of about 15900 particles.
MAX_BYTES = 4 * 2**30


def _fix_signs(S: np.ndarray) -> np.ndarray:
    """Make the first component with |s_ij| >= (1 - 1e-8) max_i |s_ij| positive, per column
    (in place: S must be a fresh array).

    Deterministic also for the ordered chain, whose eigenvectors have several components of
    equal magnitude (the closed form sin(i j pi / (N + 1)) satisfies the same rule).
    """
    a = np.abs(S)
    first = np.argmax(a >= (1.0 - _SIGN_TOL) * a.max(axis=0), axis=0)
    del a
    sign = np.sign(S[first, np.arange(S.shape[1])])
    sign[sign == 0] = 1.0
    S *= sign
    return S


def eigenmodes(masses, stiffness="unit", *, max_bytes=MAX_BYTES):
    """Eigenfrequencies and M-orthonormal eigenvectors of the chain (Eqs 2.20-2.21, 3.13-3.14).

    Parameters
    ----------
    masses : (N,) array
        Positive scaled masses b (the diagonal of M).
    stiffness : "unit", "hertz", "hertz-3.6" or (N + 1,) array
        Springs, see ``contacts.spring_constants``: "unit" is Chapter 2 (Eq 2.16), "hertz" the
        linearized Hertz chain of Chapter 3 (Eq 3.10).
    max_bytes : refuse (ValueError) a chain whose dense eigenvectors need more memory
        (about ``17 N^2`` bytes: the LAPACK output and one temporary), default 4 GiB.

    Returns
    -------
    omega : (N,) ascending eigenfrequencies omega_j > 0.
    S : (N, N) eigenvectors as columns, ``S.T @ diag(masses) @ S = I``; the sign of each column
        is fixed so that its first largest-magnitude component is positive.
    """
    b = V.positive_array("masses", masses)
    V.check_bytes(f"eigenmodes of N = {b.size} particles", 17 * b.size**2, max_bytes)
    lam, Y, rs = _tridiagonal_eigen(b, stiffness)
    Y *= rs[:, None]
    return np.sqrt(lam), _fix_signs(Y)


def _tridiagonal(b, stiffness):
    """Diagonal, off-diagonal of ``D = M^-1/2 (-K) M^-1/2`` (Eq 2.20 in symmetric form) and
    ``rs = M^-1/2``."""
    k = spring_constants(b, stiffness)
    rs = 1.0 / np.sqrt(b)
    return (k[:-1] + k[1:]) * rs * rs, -k[1:-1] * rs[:-1] * rs[1:], rs


def _tridiagonal_eigen(b, stiffness):
    """Eigenvalues ``lambda = omega^2`` and orthonormal eigenvectors Y of
    ``D = M^-1/2 (-K) M^-1/2`` (Eq 2.20 in symmetric form), and ``rs = M^-1/2`` (``S = rs Y``,
    columns not sign-fixed)."""
    diag, off, rs = _tridiagonal(b, stiffness)
    if b.size == 1:
        lam, Y = diag.copy(), np.ones((1, 1))
    else:
        lam, Y = linalg.eigh_tridiagonal(diag, off)
    if lam[0] <= 0.0:
        raise ValueError(f"eigenvalues omega^2 must be > 0 (fixed walls), got {lam[0]!r}")
    return lam, Y, rs


def modal_coefficients(masses, S, u0=None, v0=None):
    """Initial modal amplitudes ``z0 = S^T M u0`` and ``w0 = S^T M v0`` (Eqs 2.25-2.26).

    ``S^T M = S^-1`` for M-orthonormal S. The thesis's ``a`` (Eq 2.26) is ``w0 / omega`` and
    ``b`` (Eq 2.25) is ``z0``. ``None`` means zero.

    Returns
    -------
    z0, w0 : (N,) arrays.
    """
    b = V.positive_array("masses", masses)
    S = V.finite_array("S", S, ndim=2)
    if S.shape != (b.size, b.size):
        raise ValueError(f"S must have shape (N, N) = {(b.size, b.size)}, got {S.shape}")
    out = []
    for name, x in (("u0", u0), ("v0", v0)):
        if x is None:
            out.append(np.zeros(b.size))
            continue
        x = V.finite_array(name, x, ndim=1)
        if x.size != b.size:
            raise ValueError(f"{name} must have N = {b.size} entries, got {x.size}")
        out.append(S.T @ (b * x))
    return out[0], out[1]


@njit
def _cos_sin_fill(omega, t0, dt, block, C, Sn):
    """Fill ``C[j, m] = cos(omega_j (t0 + m dt))`` and ``Sn[j, m] = sin(...)`` by angle
    addition, ``t = t_b + r dt``, with rotation recurrences instead of trig calls: per mode
    the in-block table ``(cos, sin)(omega r dt)``, r < block, is ``r`` rotations by
    ``omega dt``, and each block start ``t_b = t0 + b block dt`` is a rotation by
    ``omega block dt`` of the previous one, re-seeded from exact trig every ``_RESEED``
    blocks: about ``2 n_t / (block _RESEED)`` trig calls per mode instead of ``4 n_t / block``.
    Each rotation adds ~2 ulp, so an entry is within ``2 (block + _RESEED) eps`` (< 4e-14) of
    exact trig at the same arguments, whose error is the rounding of ``omega t`` itself
    (ulp(1000) = 1.1e-13; tests/test_modes.py). ``C`` or ``Sn`` may have zero rows.
    """
    n_t = max(C.shape[1], Sn.shape[1])
    want_c = C.shape[0] > 0
    want_s = Sn.shape[0] > 0
    cr = np.empty(block)
    sr = np.empty(block)
    for j in range(omega.size):
        w = omega[j]
        c1 = np.cos(w * dt)
        s1 = np.sin(w * dt)
        cr[0] = 1.0
        sr[0] = 0.0
        for r in range(1, block):
            cr[r] = cr[r - 1] * c1 - sr[r - 1] * s1
            sr[r] = sr[r - 1] * c1 + cr[r - 1] * s1
        cb = np.cos(w * (block * dt))
        sb = np.sin(w * (block * dt))
        ca = sa = 0.0
        for start in range(0, n_t, block):
            if start % (_RESEED * block) == 0:     # exact seed every _RESEED blocks
                ca = np.cos(w * (t0 + start * dt))
                sa = np.sin(w * (t0 + start * dt))
            cnt = min(block, n_t - start)
            if want_c:
                seg = C[j, start:start + cnt]   # 1-D views: these loops vectorize
                for r in range(cnt):
                    seg[r] = ca * cr[r] - sa * sr[r]
            if want_s:
                seg = Sn[j, start:start + cnt]
                for r in range(cnt):
                    seg[r] = sa * cr[r] + ca * sr[r]
            ca, sa = ca * cb - sa * sb, sa * cb + ca * sb


def _uniform_step(t: np.ndarray):
    """Step of a uniform grid (within a few ulp, as from ``numpy.linspace``), else None."""
    dt = (t[-1] - t[0]) / (t.size - 1)
    ideal = t[0] + dt * np.arange(t.size)
    tol = 16 * np.finfo(float).eps * max(abs(t[0]), abs(t[-1]))
    return dt if np.max(np.abs(t - ideal)) <= tol else None


def _fill_tables(omega, t, start, dt, C, Sn):
    """cos/sin tables for the samples t[start : start + width] into C, Sn (N, width)."""
    if dt is not None:
        _cos_sin_fill(omega, t[0] + start * dt, dt, _BLOCK, C, Sn)
        return
    x = np.outer(omega, t[start:start + max(C.shape[1], Sn.shape[1])])
    if C.shape[0]:
        np.cos(x, out=C)
    if Sn.shape[0]:
        np.sin(x, out=Sn)


def cos_sin_table(omega, t, *, max_bytes=MAX_BYTES):
    """Matrices ``cos(omega_j t_m)`` and ``sin(omega_j t_m)``, shape (N, T).

    On a uniform grid (e.g. ``numpy.linspace``) a numba kernel evaluates them by angle
    addition with rotation recurrences (:func:`_cos_sin_fill`; many times faster than
    ``numpy.cos`` of the outer product and as accurate); otherwise ``numpy.cos/sin``.
    Tables larger than ``max_bytes`` (``16 N T`` bytes) are refused.
    """
    omega = V.finite_array("omega", omega, ndim=1)
    t = V.increasing_grid("t", t)
    V.check_bytes(f"cos/sin tables of {omega.size} x {t.size}", 16 * omega.size * t.size,
                max_bytes)
    C = np.empty((omega.size, t.size))
    Sn = np.empty((omega.size, t.size))
    _fill_tables(omega, t, 0, _uniform_step(t), C, Sn)
    return C, Sn


def _synthesize(omega, S_rows, z0, w0, t, velocity, chunk=_CHUNK):
    """u, v (P, T) at the selected rows of S (0-based rows already taken).

    ``u = A_c cos + A_s sin`` and ``v = B_c cos + B_s sin`` with (P, N) coefficient matrices,
    only those that are non-zero (an impulse needs sin for u, cos for v). Time runs in chunks:
    the (N, chunk) tables (:func:`_fill_tables`) are multiplied by the matrices with BLAS.

    Negligible modes are left out: mode j is dropped when every coefficient ``|a_pj|`` of it is
    at most ``_DROP / N`` times its row's ``sum_j |a_pj|``. The dropped terms then change
    ``u_p`` by at most ``_DROP sum_j |a_pj| <= _DROP sqrt(2N) max_t |u_p|`` (Parseval:
    the mean of u_p^2 is sum_j a_pj^2 / 2), i.e. < 3e-15 relative for N = 256 -- rounding
    level. In a disordered chain these are the modes localized away from the source or from
    every recorded particle (a third of them for 9 particles at xi = 0.5).
    """
    n, p = omega.size, S_rows.shape[0]
    has_z, has_w = bool(np.any(z0)), bool(np.any(w0))
    terms = []  # (output, cos or sin, coefficient matrix)
    if has_z:
        terms.append(("u", "cos", S_rows * z0))
    if has_w:
        terms.append(("u", "sin", S_rows * (w0 / omega)))
    if velocity and has_w:
        terms.append(("v", "cos", S_rows * w0))
    if velocity and has_z:
        terms.append(("v", "sin", -S_rows * (z0 * omega)))
    keep = np.zeros(n, dtype=bool)
    for _, _, a in terms:
        size = np.abs(a)
        keep |= np.any(size > (_DROP / n) * size.sum(axis=1, keepdims=True), axis=0)
    omega = omega[keep]
    terms = [(name, kind, a[:, keep]) for name, kind, a in terms]
    out = {"u": np.zeros((p, t.size)), "v": np.zeros((p, t.size)) if velocity else None}
    first = {name: min(i for i, term in enumerate(terms) if term[0] == name)
             for name in {term[0] for term in terms}}
    dt = _uniform_step(t)
    width = min(chunk, t.size)
    kinds = {kind for _, kind, _ in terms}
    C = np.empty((omega.size if "cos" in kinds else 0, width))
    Sn = np.empty((omega.size if "sin" in kinds else 0, width))
    for start in range(0, t.size, width):
        stop = min(start + width, t.size)
        tables = {"cos": C[:, :stop - start], "sin": Sn[:, :stop - start]}
        _fill_tables(omega, t, start, dt, tables["cos"], tables["sin"])
        for i, (name, kind, a) in enumerate(terms):
            if i == first[name]:
                np.matmul(a, tables[kind], out=out[name][:, start:stop])
            else:
                out[name][:, start:stop] += a @ tables[kind]
    return out["u"], out["v"]


def synthesize(omega, S, z0, w0, t, particles=None, *, velocity=True):
    """Displacements (and velocities) from modal amplitudes (Eqs 2.24, 2.27 with f = 0).

    ``z_j(t) = z0_j cos(omega_j t) + w0_j sin(omega_j t) / omega_j``, ``u_p = sum_j S_pj z_j``,
    ``v_p = sum_j S_pj dz_j/dt``, evaluated only at the requested particles (see
    :func:`_synthesize`: chunked cos/sin tables times BLAS, negligible modes left out).

    Parameters
    ----------
    omega : (N,) positive eigenfrequencies.
    S : (N, N) eigenvectors (columns).
    z0, w0 : (N,) modal displacement and velocity amplitudes (``modal_coefficients``).
    t : (T,) strictly increasing times.
    particles : 1-based particle numbers (default all 1..N).
    velocity : also return v (else v is None).

    Returns
    -------
    u, v : (P, T) float64 arrays (v None if ``velocity=False``).
    """
    omega = V.positive_array("omega", omega)
    n = omega.size
    S = V.finite_array("S", S, ndim=2)
    if S.shape != (n, n):
        raise ValueError(f"S must have shape (N, N) = {(n, n)}, got {S.shape}")
    z0 = V.finite_array("z0", z0, ndim=1)
    w0 = V.finite_array("w0", w0, ndim=1)
    if z0.size != n or w0.size != n:
        raise ValueError(f"z0 and w0 must have N = {n} entries, got {z0.size} and {w0.size}")
    t = V.increasing_grid("t", t)
    idx = np.arange(n) if particles is None else V.particles("particles", particles, n)
    return _synthesize(omega, S[idx], z0, w0, t, velocity)


def _single_source(source, n) -> int:
    """0-based index of one 1-based source particle (a list is refused, not truncated)."""
    if np.ndim(source) != 0:
        raise ValueError(f"source must be a single particle number in 1..{n}, got {source!r}")
    return int(V.particles("source", source, n)[0])


def _particle_numbers(particles, n):
    return np.arange(1, n + 1) if particles is None else V.particles("particles", particles, n) + 1


def impulse_fields(masses, v0, t, *, source=1, particles=None, stiffness="unit", modes=None,
                   coefficients="exact", velocity=True, method="modes"):
    """Displacement and velocity after an impulse v0 on particle ``source`` (Eq 2.31): the one
    implementation of the impulse solution (Eqs 2.28-2.31, 3.19-3.22), as plain arrays.

    Initial conditions u(0) = 0, v_n(0) = v0, v_i(0) = 0 for i != n (Eq 2.28).
    ``u_p(t) = sum_j S_pj c_j sin(omega_j t) / omega_j``, ``v_p(t) = sum_j S_pj c_j cos(omega_j t)``
    with ``c_j = (S^-1 v0)_j = S_nj (b_n v0)`` ("exact", default). ``coefficients="thesis"`` uses
    ``c_j = S_nj v0`` as printed in Eq 2.31 (erratum: it drops the source mass b_n; identical
    when b_n = 1; otherwise the source starts with velocity v0 / b_n instead of v0 and the total
    energy is v0^2 / (2 b_n) instead of b_n v0^2 / 2).

    Parameters
    ----------
    masses : (N,) positive masses.
    v0 : float, initial velocity of the source (thesis 0.05).
    t : (T,) strictly increasing output times, or a single time.
    source : int, the 1-based source particle (1 in Chapter 2).
    particles : 1-based particle numbers to return (default all).
    stiffness : see ``eigenmodes``.
    modes : (omega, S), optional: the chain's ``eigenmodes(masses, stiffness)`` if already known.
    coefficients : "exact" or "thesis".
    velocity : also return v (else v is None).
    method : "modes" (default) or "chebyshev". "modes" sums the eigenmodes (Eq 2.31) of the
        eigen-decomposition; "chebyshev" evaluates the same solution without one,
        ``u = M^-1/2 sin(sqrt(D) t) D^-1/2 w``, ``v = M^-1/2 cos(sqrt(D) t) w`` with
        ``w = M^1/2 v(0)`` (so ``c_j`` as above), by Chebyshev expansions in the tridiagonal
        ``D`` (:func:`_chebyshev_fields`): cost ``O(N t omega_max)`` per output time instead of
        the eigen-solve's ``O(N^2)`` and more, for a few output times of a long chain (the
        snapshots of Fig 3.8). ``modes`` is unused. Accuracy: the expansion variable shifts D by
        half its spectral width, which costs the slowest modes relative accuracy (rounding
        amplified by about omega_max^2 / omega_min^2): on the thesis's N = 2049 chains with
        xi = 0.35 u agrees with "modes" to about 1e-8 of its peak and v to 3e-11
        (``benchmarks/bench_ch3.py``); on the ordered chain it is the more accurate of the two.

    Returns
    -------
    u, v : (P, T) float64 arrays (v None if ``velocity=False``).
    """
    b = V.positive_array("masses", masses)
    v0 = V.finite_scalar("v0", v0)
    t_arr = V.finite_array("t", t, ndim=None).reshape(-1)
    single = t_arr.size == 1
    if not single:
        t_arr = V.increasing_grid("t", t_arr)
    n = b.size
    src = _single_source(source, n)
    V.choice("coefficients", coefficients, ("exact", "thesis"))
    V.choice("method", method, ("modes", "chebyshev"))
    pnum = _particle_numbers(particles, n)
    if method == "chebyshev":
        w = np.zeros(n)  # M^1/2 v(0): Y-space coefficient s_src * (b v0 or v0) / rs_src
        w[src] = np.sqrt(b[src]) * v0 if coefficients == "exact" else v0 / np.sqrt(b[src])
        return _chebyshev_fields(b, stiffness, w, t_arr, pnum - 1, velocity)
    if modes is not None:
        omega, S = modes
        s_src, s_rows = S[src], S[pnum - 1]
    else:  # only the rows of S that are used; a column's sign cancels in S_pj S_nj
        V.check_bytes(f"eigenmodes of N = {n} particles", 17 * n**2, MAX_BYTES)
        lam, Y, rs = _tridiagonal_eigen(b, stiffness)
        omega = np.sqrt(lam)
        s_src, s_rows = Y[src] * rs[src], Y[pnum - 1] * rs[pnum - 1, None]
    w0 = s_src * ((b[src] * v0) if coefficients == "exact" else v0)
    if single:  # the chunked synthesis needs a grid of >= 2 samples: add one, drop it
        u, v = _synthesize(omega, s_rows, np.zeros(n), w0,
                           np.array([t_arr[0], t_arr[0] + 1.0]), velocity)
        return u[:, :1], (v[:, :1] if velocity else None)
    return _synthesize(omega, s_rows, np.zeros(n), w0, t_arr, velocity)


def _chebyshev_fields(b, stiffness, w, t, rows, velocity):
    """``u = M^-1/2 sin(sqrt(D) t) D^-1/2 w`` and ``v = M^-1/2 cos(sqrt(D) t) w`` at the times
    ``t`` (rows ``rows``), by one three-term Chebyshev recurrence in ``X = (D - b) / a``.

    The spectrum of the positive definite ``D`` lies in ``[0, hi]`` with ``hi`` the Gershgorin
    bound (rigorous, no eigenvalue needed); the series length is :func:`moments_for_time` for
    ``t[-1]`` (converged to rounding) and the coefficients are
    :func:`~granwave_core.disks.waves.propagator_coefficients`.
    """
    from granwave_core.disks.spectral import SpectralBounds
    from granwave_core.disks.waves import moments_for_time, propagator_coefficients

    diag, off, rs = _tridiagonal(b, stiffness)
    side = np.zeros(diag.size)
    side[:-1] += np.abs(off)
    side[1:] += np.abs(off)
    bounds = SpectralBounds(0.0, float(np.max(diag + side)))
    N = moments_for_time(float(np.max(t)), bounds)
    cu = propagator_coefficients(t, bounds, N, kind="sin")
    cv = propagator_coefficients(t, bounds, N, kind="cos") if velocity else np.zeros((0, N))
    u = np.zeros((t.size, diag.size))
    v = np.zeros((cv.shape[0], diag.size))
    _chebyshev_sum(diag, off, 1.0 / bounds.a, bounds.b, np.asarray(w, dtype=float), cu, cv, u, v)
    u = (u * rs).T[rows]
    return u, ((v * rs).T[rows] if velocity else None)


@njit
def _chebyshev_sum(diag, off, inv_a, b, w, cu, cv, u, v):
    """In place ``u[i] += sum_n cu[i, n] T_n(X) w`` (and ``v`` with ``cv``) for the tridiagonal
    ``X = (D - b) / a`` (``diag``, ``off``), ``T_0 = w``, ``T_1 = X w``,
    ``T_{n+1} = 2 X T_n - T_{n-1}`` (Weisse et al., RMP 78, 275 (2006), Eq. 28)."""
    n = diag.size
    N = cu.shape[1]
    prev = w.copy()
    cur = np.empty(n)
    nxt = np.empty(n)
    _shifted_product(diag, off, b, w, cur)
    for i in range(n):
        cur[i] = cur[i] * inv_a
    two_inv_a = 2.0 * inv_a
    for m in range(N):
        T = prev if m == 0 else cur
        _accumulate(cu[:, m], T, u)
        _accumulate(cv[:, m], T, v)
        if m >= 1 and m < N - 1:
            _shifted_product(diag, off, b, cur, nxt)
            for i in range(n):
                nxt[i] = two_inv_a * nxt[i] - prev[i]
            prev, cur, nxt = cur, nxt, prev


@njit
def _shifted_product(diag, off, b, x, out):
    """``out = (D - b) x`` for the tridiagonal ``D`` (``diag``, ``off``), row by row in a fixed
    order (diagonal, left, right)."""
    n = diag.size
    for i in range(n):
        acc = (diag[i] - b) * x[i]
        if i > 0:
            acc += off[i - 1] * x[i - 1]
        if i < n - 1:
            acc += off[i] * x[i + 1]
        out[i] = acc


@njit
def _accumulate(c, T, out):
    """In place ``out[k] += c[k] T`` for every row k."""
    for k in range(c.size):
        ck = c[k]
        for i in range(T.size):
            out[k, i] += ck * T[i]


def impulse_response(masses, v0, t, *, source=1, particles=None, stiffness="unit",
                     coefficients="exact"):
    """:func:`impulse_fields` as an ``xarray.Dataset`` with ``u`` and ``v`` on dims
    (particle, time), particle numbers 1-based as in the thesis (Eq 2.31)."""
    t = V.increasing_grid("t", t)
    n = V.positive_array("masses", masses).size
    pnum = _particle_numbers(particles, n)
    u, v = impulse_fields(masses, v0, t, source=source, particles=particles,
                          stiffness=stiffness, coefficients=coefficients)
    src = _single_source(source, n)
    return _dataset(u, v, pnum, t, dict(
        initial_condition="impulse", v0=float(v0), source=src + 1, n=n,
        stiffness=stiffness if isinstance(stiffness, str) else "array",
        coefficients=coefficients, equation="Eq 2.31 (exact coefficient b_n S_nj v0)"
        if coefficients == "exact" else "Eq 2.31 as printed (S_nj v0)"))


def standing_wave(masses, mode, u0, t, *, particles=None, stiffness="unit"):
    """Response to a standing-wave initial displacement (Eqs 3.23-3.25).

    ``u_i(0) = u0 sin(mode 2 pi i / (N + 1))``, i = 1..N, v(0) = 0; then
    ``u(t) = S C2 S^-1 u(0)`` (Eq 3.25) with ``S^-1 = S^T M``. Eq 3.25 as printed projects with
    ``S^T`` alone (the same dropped mass matrix as Eq 2.31); the exact projection is used here.

    Parameters
    ----------
    masses : (N,) positive masses.
    mode : int >= 1, the thesis's mode number (script N in Eq 3.25).
    u0 : float, amplitude (thesis 0.01).
    t : (T,) strictly increasing times.
    particles, stiffness : as in ``impulse_response``.

    Returns
    -------
    xarray.Dataset with ``u`` and ``v`` on dims (particle, time).
    """
    b = V.positive_array("masses", masses)
    mode = V.positive_int("mode", mode)
    u0 = V.finite_scalar("u0", u0)
    t = V.increasing_grid("t", t)
    n = b.size
    pnum = _particle_numbers(particles, n)
    omega, S = eigenmodes(b, stiffness)
    i = np.arange(1, n + 1)
    z0, w0 = modal_coefficients(b, S, u0=u0 * np.sin(mode * 2.0 * np.pi * i / (n + 1)))
    u, v = _synthesize(omega, S[pnum - 1], z0, w0, t, True)
    return _dataset(u, v, pnum, t, dict(
        initial_condition="standing wave", mode=mode, u0=u0, n=n,
        stiffness=stiffness if isinstance(stiffness, str) else "array", equation="Eq 3.25"))


def _dataset(u, v, pnum, t, attrs):
    return xr.Dataset(
        {"u": (("particle", "time"), u, {"long_name": "displacement"}),
         "v": (("particle", "time"), v, {"long_name": "velocity"})},
        coords={"particle": ("particle", pnum.astype(np.int64)), "time": ("time", t)},
        attrs=attrs,
    )


def ordered_chain_modes(n, *, max_bytes=MAX_BYTES):
    """Closed-form modes of the ordered chain (unit masses and springs, fixed walls).

    ``omega_j = 2 sin(j pi / (2 (N + 1)))``, ``S_ij = sqrt(2 / (N + 1)) sin(i j pi / (N + 1))``,
    i, j = 1..N (columns M-orthonormal with M = I, signs as in ``eigenmodes``).

    Erratum (Sect. 2.2.7): the thesis prints ``omega_j^2 = 2 sin^2(j pi / N)`` and eigenvectors
    ``sin(i j pi / N)``, i = 1..N-1. For N moving particles between fixed walls the eigenvalues
    of Eq 2.36 are ``4 sin^2(j pi / (2 (N + 1)))`` (the maximum frequency is 2, Eq 2.40, not
    sqrt(2)) and the eigenvectors ``sin(i j pi / (N + 1))``. ``max_bytes`` as in
    :func:`eigenmodes` (here about ``18 N^2`` bytes).
    """
    n = V.positive_int("n", n)
    V.check_bytes(f"ordered_chain_modes of N = {n} particles", 18 * n**2, max_bytes)
    j = np.arange(1, n + 1)
    omega = 2.0 * np.sin(j * np.pi / (2.0 * (n + 1)))
    S = np.sqrt(2.0 / (n + 1)) * np.sin(np.outer(j, j) * np.pi / (n + 1))
    return omega, _fix_signs(S)


__all__ = [
    "cos_sin_table",
    "eigenmodes",
    "impulse_response",
    "modal_coefficients",
    "ordered_chain_modes",
    "standing_wave",
    "synthesize",
]
