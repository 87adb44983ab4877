"""Disordered 2D bidisperse disk packings by FIRE energy minimization (thesis Sect. 4.2).

The thesis (Chapter 4, Sect. 4.2) prepares its initial configurations :math:`\\{r_i(0)\\}` as
follows: a 50:50 binary mixture of ``N`` disks of equal mass ``m`` and diameters ``d_L`` and
``d_S`` with ``d_L / d_S = 1.4`` is placed at random in a periodic square box, and the frictionless
energy :math:`E_n = \\sum_{i<j} k_n \\xi_{ij}^2 / 2` (overlap
:math:`\\xi_{ij} = (d_i + d_j)/2 - r_{ij} > 0`) is minimized with FIRE until the largest
acceleration is below :math:`10^{-6} k_n d_0 / m`, :math:`d_0 = (d_L + d_S)/2`.

Units throughout: ``k_n = 1``, ``m = 1``, ``d0 = 1`` (so ``d_S = 2/2.4``, ``d_L = 1.4 d_S``),
``t0 = sqrt(m/k_n) = 1``; the box side ``L`` is fixed by the area fraction
:math:`\\phi = \\sum_i \\pi d_i^2 / 4 / L^2`.

FIRE follows Bitzek, Koskinen, Gaehler, Moseler & Gumbsch, PRL 97, 170201 (2006) with the
paper's parameters (``N_min = 5``, ``f_inc = 1.1``, ``f_dec = 0.5``, ``alpha_start = 0.1``,
``f_alpha = 0.99``, ``dt_max = 10 dt0``). The MD part is **velocity Verlet** (as in the paper's
reference implementation and jax-md's ``fire_descent``); the FIRE velocity mixing and the
P = F.v test use the new forces of each step, the velocities are zeroed when P <= 0.

Forces are computed in numba over a Verlet neighbour list (pair cutoff ``(d_i + d_j)/2 + skin``)
built with ``scipy.spatial.cKDTree(boxsize=L)`` and rebuilt as soon as any disk has moved more
than ``skin/2`` since the last build, which guarantees that no overlapping pair is missed.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import cKDTree

from granwave_core import _validate as V
from granwave_core._numba import njit

__all__ = [
    "FIRE_PARAMS",
    "FireState",
    "Packing",
    "bidisperse_diameters",
    "box_length",
    "contacts",
    "fire_minimize",
    "find_rattlers",
    "make_packing",
    "overlap_energy",
    "overlap_forces",
    "virial_pressure",
]

#: FIRE parameters of Bitzek et al. (2006); ``dt0`` and ``dt_max`` in units of t0.
FIRE_PARAMS = dict(n_min=5, f_inc=1.1, f_dec=0.5, alpha_start=0.1, f_alpha=0.99,
                   dt0=0.05, dt_max=0.5)

PHI_WARN = 0.95
_STATUS_CONVERGED, _STATUS_REBUILD, _STATUS_MAXITER = 0, 1, 2


# ---------------------------------------------------------------------------------------------
# diameters and box
# ---------------------------------------------------------------------------------------------


def bidisperse_diameters(n, ratio=1.4):
    """Diameters of a 50:50 binary mixture with ``d_L/d_S = ratio`` and ``(d_L + d_S)/2 = 1``
    (the disks of Sect. 4.2).

    Parameters
    ----------
    n : int
        Number of disks; must be even (the mixture is exactly 50:50) and >= 2.
    ratio : float
        Size ratio ``d_L/d_S`` > 0 (thesis: 1.4). ``ratio < 1`` just swaps the names.

    Returns
    -------
    ndarray, shape (n,)
        ``n/2`` small disks (``d_S = 2/(1 + ratio)``) first, then ``n/2`` large ones.
    """
    n = V.positive_int("n", n, minimum=2)
    if n % 2:
        raise ValueError(f"n must be even for a 50:50 mixture, got {n}")
    ratio = V.finite_scalar("ratio", ratio, lo=0.0, lo_open=True)
    d_s = 2.0 / (1.0 + ratio)
    return np.concatenate([np.full(n // 2, d_s), np.full(n // 2, ratio * d_s)])


def box_length(diam, phi):
    """Side ``L`` of the square box with area fraction ``phi = sum(pi d_i^2/4) / L^2``
    (Sect. 4.2; the thesis uses phi = 0.9, Fig 4.1)."""
    diam = V.positive_array("diam", diam)
    phi = V.finite_scalar("phi", phi, lo=0.0, hi=1.0, lo_open=True, hi_open=True)
    return float(math.sqrt(np.sum(np.pi * diam**2 / 4.0) / phi))


def _wrap(pos, box):
    p = np.mod(pos, box)
    p[p >= box] -= box       # np.mod(-1e-18, L) rounds to L
    return p


# ---------------------------------------------------------------------------------------------
# numba kernels
# ---------------------------------------------------------------------------------------------


@njit
def _forces(pos, diam, box, pi_, pj_, acc):
    """Harmonic overlap forces (m = k_n = 1) over the pair list; returns the energy."""
    acc[:] = 0.0
    e = 0.0
    half = 0.5 * box
    for c in range(pi_.size):
        i = pi_[c]
        j = pj_[c]
        dx = pos[i, 0] - pos[j, 0]
        dy = pos[i, 1] - pos[j, 1]
        # minimum image; |dx| < L + skin because positions are wrapped at each list build
        if dx > half:
            dx -= box
        elif dx < -half:
            dx += box
        if dy > half:
            dy -= box
        elif dy < -half:
            dy += box
        s = 0.5 * (diam[i] + diam[j])
        r2 = dx * dx + dy * dy
        if r2 < s * s:
            r = math.sqrt(r2)
            xi = s - r
            f = xi / r
            acc[i, 0] += f * dx
            acc[i, 1] += f * dy
            acc[j, 0] -= f * dx
            acc[j, 1] -= f * dy
            e += 0.5 * xi * xi
    return e


@njit
def _max_norm(a):
    m = 0.0
    for i in range(a.shape[0]):
        v = a[i, 0] * a[i, 0] + a[i, 1] * a[i, 1]
        if v > m:
            m = v
    return math.sqrt(m)


@njit
def _fire_run(pos, vel, acc, anew, diam, box, pi_, pj_, pos_ref, half_skin, scal, ints,
              tol, max_iter, n_min, f_inc, f_dec, alpha_start, f_alpha, dt_max):
    """FIRE with velocity Verlet until converged, a list rebuild is due, or max_iter.

    ``scal = [dt, alpha]``, ``ints = [n_iter, n_pos, pending]``; ``pending = 1`` means the
    positions were advanced but the forces at the new positions are not computed yet.
    """
    n = pos.shape[0]
    hs2 = half_skin * half_skin
    while True:
        dt = scal[0]
        if ints[2] == 0:
            if ints[0] >= max_iter:
                return _STATUS_MAXITER
            for i in range(n):
                pos[i, 0] += dt * vel[i, 0] + 0.5 * dt * dt * acc[i, 0]
                pos[i, 1] += dt * vel[i, 1] + 0.5 * dt * dt * acc[i, 1]
            ints[0] += 1
            for i in range(n):
                dx = pos[i, 0] - pos_ref[i, 0]
                dy = pos[i, 1] - pos_ref[i, 1]
                if dx * dx + dy * dy > hs2:
                    ints[2] = 1
                    return _STATUS_REBUILD
        ints[2] = 0
        _forces(pos, diam, box, pi_, pj_, anew)
        p = 0.0
        vv = 0.0
        ff = 0.0
        for i in range(n):
            for k in range(2):
                vel[i, k] += 0.5 * dt * (acc[i, k] + anew[i, k])
                acc[i, k] = anew[i, k]
                p += acc[i, k] * vel[i, k]
                vv += vel[i, k] * vel[i, k]
                ff += acc[i, k] * acc[i, k]
        if _max_norm(acc) < tol:
            return _STATUS_CONVERGED
        alpha = scal[1]
        if ff > 0.0:
            c = alpha * math.sqrt(vv) / math.sqrt(ff)
            for i in range(n):
                for k in range(2):
                    vel[i, k] = (1.0 - alpha) * vel[i, k] + c * acc[i, k]
        if p > 0.0:
            ints[1] += 1
            if ints[1] > n_min:
                scal[0] = min(dt * f_inc, dt_max)
                scal[1] = alpha * f_alpha
        else:
            ints[1] = 0
            scal[0] = dt * f_dec
            scal[1] = alpha_start
            vel[:] = 0.0
        if ints[0] >= max_iter:
            return _STATUS_MAXITER


# ---------------------------------------------------------------------------------------------
# neighbour list, forces, contacts
# ---------------------------------------------------------------------------------------------


def _pair_list(pos, diam, box, skin):
    """Pairs i < j with minimum-image distance < (d_i + d_j)/2 + skin, sorted by (i, j)."""
    p = _wrap(pos, box)
    tree = cKDTree(p, boxsize=box)
    pairs = tree.query_pairs(r=float(diam.max()) + skin, output_type="ndarray")
    if pairs.size == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    i, j = np.minimum(pairs[:, 0], pairs[:, 1]), np.maximum(pairs[:, 0], pairs[:, 1])
    d = p[i] - p[j]
    d -= box * np.floor(d / box + 0.5)
    keep = np.hypot(d[:, 0], d[:, 1]) < 0.5 * (diam[i] + diam[j]) + skin
    i, j = i[keep], j[keep]
    order = np.lexsort((j, i))
    return i[order].astype(np.int64), j[order].astype(np.int64)


def _spatial_order(pos, box, cell=2.0):
    """Permutation sorting disks by cell rows (boustrophedon), for cache locality."""
    nc = max(int(box // cell), 1)
    c = np.minimum((pos / box * nc).astype(np.int64), nc - 1)
    cx = np.where(c[:, 1] % 2 == 0, c[:, 0], nc - 1 - c[:, 0])
    return np.lexsort((pos[:, 0], cx, c[:, 1]))


def _check_config(pos, diam, box):
    diam = V.positive_array("diam", diam)
    pos = V.finite_array("pos", pos, ndim=2)
    if pos.shape != (diam.size, 2):
        raise ValueError(f"pos must have shape ({diam.size}, 2), got {pos.shape}")
    box = V.finite_scalar("box", box, lo=0.0, lo_open=True)
    if box < 2.0 * diam.max():
        raise ValueError(
            f"box must be >= 2 max(diam) = {2.0 * diam.max():.4g} for the minimum-image "
            f"convention, got {box:.4g}")
    return pos, diam, box


def overlap_forces(pos, diam, box):
    """Forces (= accelerations, m = k_n = 1) of the harmonic overlap energy E_n of Sect. 4.2,
    shape (N, 2)."""
    pos, diam, box = _check_config(pos, diam, box)
    i, j = _pair_list(pos, diam, box, 0.0)
    acc = np.zeros_like(pos)
    _forces(pos, diam, box, i, j, acc)
    return acc


def overlap_energy(pos, diam, box):
    """Total overlap energy :math:`E_n = \\sum_{i<j} k_n \\xi_{ij}^2/2` (k_n = 1) that the
    packings of Sect. 4.2 minimize."""
    pos, diam, box = _check_config(pos, diam, box)
    i, j = _pair_list(pos, diam, box, 0.0)
    return float(_forces(pos, diam, box, i, j, np.zeros_like(pos)))


def contacts(pos, diam, box):
    """Overlapping pairs with the minimum-image convention: the contacts of Sect. 4.2 and of the
    dynamical matrix (Eq 4.2).

    Parameters
    ----------
    pos : ndarray, shape (N, 2)
        Positions (any real values; wrapped into the box).
    diam : ndarray, shape (N,)
    box : float
        Side of the periodic square box.

    Returns
    -------
    i, j : ndarray of int, shape (M,)
        Contact pairs, ``i < j``, sorted lexicographically by ``(i, j)``.
    n_ij : ndarray, shape (M, 2)
        Unit vectors from ``j`` to ``i``, :math:`(r_i - r_j)/|r_i - r_j|` (minimum image).
    r_ij : ndarray, shape (M,)
        Centre distances.
    overlap : ndarray, shape (M,)
        :math:`\\xi_{ij} = (d_i + d_j)/2 - r_{ij} > 0`.
    """
    pos, diam, box = _check_config(pos, diam, box)
    i, j = _pair_list(pos, diam, box, 0.0)
    d = pos[i] - pos[j]
    d -= box * np.floor(d / box + 0.5)
    r = np.hypot(d[:, 0], d[:, 1])
    xi = 0.5 * (diam[i] + diam[j]) - r
    keep = xi > 0.0
    i, j, d, r, xi = i[keep], j[keep], d[keep], r[keep], xi[keep]
    return i, j, d / r[:, None], r, xi


def virial_pressure(r_ij, overlap, box):
    """2D virial pressure :math:`P = (1/(2L^2)) \\sum_c f_c r_c`, ``f_c = k_n xi_c`` (k_n = 1), of
    a packing of Sect. 4.2 (a property of the packings; the thesis quotes none)."""
    return float(np.sum(np.asarray(overlap) * np.asarray(r_ij)) / (2.0 * box * box))


def find_rattlers(n, i, j, min_contacts=3):
    """Rattlers: disks left with fewer than ``min_contacts`` contacts after iterative removal
    (left out of the dynamical matrix of Eq 4.2, whose zero modes they would add to the vDOS
    of Fig 4.1).

    A frictionless disk in 2D needs at least d + 1 = 3 contacts to be mechanically stable
    (two or fewer forces of purely normal direction cannot balance unless collinear, and
    then the disk is unstable transversally), so the default is 3. Removing a disk lowers
    its neighbours' counts, so the removal is repeated until no disk with
    ``0 < count < min_contacts`` is left; disks without contacts are rattlers as well.

    Parameters
    ----------
    n : int
        Number of disks.
    i, j : array of int, shape (M,)
        Contact pairs.
    min_contacts : int

    Returns
    -------
    ndarray of bool, shape (n,)
        True for rattlers.
    """
    n = V.positive_int("n", n)
    min_contacts = V.positive_int("min_contacts", min_contacts)
    i = np.asarray(i, dtype=np.int64)
    j = np.asarray(j, dtype=np.int64)
    if i.shape != j.shape or i.ndim != 1:
        raise ValueError(f"i and j must be 1-D of equal length, got {i.shape} and {j.shape}")
    if i.size and (min(i.min(), j.min()) < 0 or max(i.max(), j.max()) >= n):
        raise ValueError(f"contact indices must lie in 0..{n - 1}")
    rattler = np.zeros(n, bool)
    active = np.ones(i.size, bool)
    while True:
        z = np.bincount(i[active], minlength=n) + np.bincount(j[active], minlength=n)
        new = (~rattler) & (z < min_contacts)
        if not new.any():
            return rattler
        rattler |= new
        active &= ~(rattler[i] | rattler[j])


# ---------------------------------------------------------------------------------------------
# FIRE
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FireState:
    """State of the FIRE minimizer (positions unwrapped; Bitzek et al. 2006 notation).

    Attributes
    ----------
    pos, vel, acc : ndarray, shape (N, 2)
        Positions, velocities and accelerations (= forces, m = 1).
    dt, alpha : float
        Current time step and mixing parameter.
    n_pos : int
        Steps since P = F.v was last <= 0.
    n_iter : int
        MD steps done.
    converged : bool
        Whether ``max |acc| < tol`` was reached.
    n_rebuild : int
        Neighbour-list builds.
    """

    pos: np.ndarray
    vel: np.ndarray
    acc: np.ndarray
    dt: float
    alpha: float
    n_pos: int
    n_iter: int
    converged: bool
    n_rebuild: int = 0

    @property
    def residual(self) -> float:
        """Largest acceleration ``max_i |a_i|`` (units k_n d0/m)."""
        return float(np.sqrt(np.max(np.sum(self.acc**2, axis=1)))) if self.acc.size else 0.0


def fire_minimize(pos, diam, box, *, tol=1e-6, max_iter=200_000, skin=0.3, progress=False,
                  **fire):
    """Minimize the harmonic overlap energy with FIRE (Bitzek et al., PRL 97, 170201, 2006), as
    in Sect. 4.2 (stopping once the largest acceleration is below ``tol``).

    Parameters
    ----------
    pos : ndarray, shape (N, 2)
        Starting positions.
    diam : ndarray, shape (N,)
    box : float
        Periodic square box side.
    tol : float
        Stop once :math:`\\max_i |a_i| <` tol (units k_n d0/m; thesis: 1e-6).
    max_iter : int
        Maximal number of MD steps; the returned state says whether it converged.
    skin : float
        Neighbour-list skin (units d0); rebuilt when a disk moved more than ``skin/2``.
    progress : bool
        Show a tqdm bar (updated at each neighbour-list rebuild).
    **fire
        Overrides of :data:`FIRE_PARAMS` (``n_min, f_inc, f_dec, alpha_start, f_alpha, dt0,
        dt_max``).

    Returns
    -------
    FireState
    """
    pos, diam, box = _check_config(pos, diam, box)
    tol = V.finite_scalar("tol", tol, lo=0.0, lo_open=True)
    max_iter = V.positive_int("max_iter", max_iter, minimum=0)
    skin = V.finite_scalar("skin", skin, lo=0.0, lo_open=True)
    unknown = set(fire) - set(FIRE_PARAMS)
    if unknown:
        raise ValueError(f"FIRE parameters must be among {sorted(FIRE_PARAMS)}, "
                         f"got {sorted(unknown)}")
    prm = {**FIRE_PARAMS, **fire}
    if box < 2.0 * (diam.max() + skin):
        raise ValueError(
            f"box must be >= 2 (max(diam) + skin) = {2 * (diam.max() + skin):.4g} so that the "
            f"minimum image is unique within the neighbour-list cutoff, got {box:.4g}")
    # work in a spatial (cell) order for memory locality; undone on return
    order = _spatial_order(_wrap(pos, box), box)
    inv = np.empty_like(order)
    inv[order] = np.arange(order.size)
    pos = _wrap(pos, box)[order]
    diam = diam[order]
    vel = np.zeros_like(pos)
    acc = np.zeros_like(pos)
    anew = np.zeros_like(pos)
    scal = np.array([float(prm["dt0"]), float(prm["alpha_start"])])
    ints = np.zeros(3, np.int64)
    pi_, pj_ = _pair_list(pos, diam, box, skin)
    n_rebuild = 1
    pos_ref = pos.copy()
    _forces(pos, diam, box, pi_, pj_, acc)
    status = _STATUS_CONVERGED if _max_norm(acc) < tol else _STATUS_REBUILD
    bar = None
    if progress:
        from tqdm.auto import tqdm
        bar = tqdm(total=max_iter, desc=f"FIRE N={diam.size}", unit="step")
    try:
        while status != _STATUS_CONVERGED:
            if status == _STATUS_REBUILD and ints[2] == 1:
                pos = _wrap(pos, box)
                pi_, pj_ = _pair_list(pos, diam, box, skin)
                pos_ref = pos.copy()
                n_rebuild += 1
            before = int(ints[0])
            status = _fire_run(pos, vel, acc, anew, diam, box, pi_, pj_, pos_ref, 0.5 * skin,
                               scal, ints, tol, max_iter, int(prm["n_min"]),
                               float(prm["f_inc"]), float(prm["f_dec"]),
                               float(prm["alpha_start"]), float(prm["f_alpha"]),
                               float(prm["dt_max"]))
            if bar is not None:
                bar.update(int(ints[0]) - before)
                bar.set_postfix(residual=f"{_max_norm(acc):.2e}", refresh=False)
            if status == _STATUS_MAXITER:
                break
    finally:
        if bar is not None:
            bar.close()
    pos, vel, acc = pos[inv], vel[inv], acc[inv]
    return FireState(pos=pos, vel=vel, acc=acc, dt=float(scal[0]), alpha=float(scal[1]),
                     n_pos=int(ints[1]), n_iter=int(ints[0]),
                     converged=status == _STATUS_CONVERGED, n_rebuild=n_rebuild)


# ---------------------------------------------------------------------------------------------
# packings
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Packing:
    """A mechanically equilibrated periodic disk packing (thesis Sect. 4.2).

    Attributes
    ----------
    pos : ndarray, shape (N, 2)
        Positions in ``[0, L)``.
    diam : ndarray, shape (N,)
        Diameters (units d0).
    box : float
        Box side ``L``.
    phi : float
        Area fraction.
    seed : int or None
        Seed of the random initial positions.
    pressure : float
        Virial pressure :math:`P = (1/(2L^2)) \\sum_c f_c r_c` (units k_n; in 2D k_n/d0^0).
    z_mean : float
        Mean contact number of the non-rattlers (NaN if all disks are rattlers).
    rattlers : ndarray of bool, shape (N,)
        See :func:`find_rattlers`.
    residual : float
        Final :math:`\\max_i |a_i|` (units k_n d0/m).
    n_iter : int
        FIRE steps.
    """

    pos: np.ndarray
    diam: np.ndarray
    box: float
    phi: float
    seed: int | None
    pressure: float
    z_mean: float
    rattlers: np.ndarray
    residual: float
    n_iter: int
    wall_time: float = field(default=float("nan"), compare=False)

    def __post_init__(self):
        n = np.shape(self.diam)[0] if np.ndim(self.diam) == 1 else -1
        if n < 2:
            raise ValueError(f"diam must be a 1-D array of length >= 2, got shape "
                             f"{np.shape(self.diam)}")
        if np.shape(self.pos) != (n, 2):
            raise ValueError(f"pos must have shape ({n}, 2), got {np.shape(self.pos)}")
        if np.shape(self.rattlers) != (n,):
            raise ValueError(f"rattlers must have shape ({n},), got {np.shape(self.rattlers)}")

    @property
    def n(self) -> int:
        """Number of disks."""
        return int(self.diam.size)

    def contacts(self):
        """Contact list ``(i, j, n_ij, r_ij, overlap)``, see :func:`contacts`."""
        return contacts(self.pos, self.diam, self.box)


def make_packing(n, phi=0.9, seed=0, *, ratio=1.4, tol=1e-6, max_iter=200_000, skin=0.3,
                 progress=False):
    """A random bidisperse packing relaxed with FIRE (thesis Sect. 4.2).

    ``n`` disks (50:50, :func:`bidisperse_diameters`) are placed uniformly at random with
    ``numpy.random.default_rng(seed)`` in the box of :func:`box_length` and the harmonic
    overlap energy is minimized with :func:`fire_minimize` until ``max |a| < tol``.

    Parameters
    ----------
    n : int
        Even number of disks, large enough that the box exceeds twice the neighbour cutoff
        (n >= 16 at phi = 0.9).
    phi : float
        Area fraction in (0, 1) (thesis: 0.9). Above 0.95 a warning is issued (overlaps of
        several per cent of d0; the harmonic model is stretched).
    seed : int
    ratio : float
        ``d_L/d_S`` (thesis: 1.4).
    tol : float
        Convergence threshold on ``max |a|`` (thesis: 1e-6 k_n d0/m).
    max_iter : int
    skin : float
    progress : bool
        tqdm progress bar.

    Returns
    -------
    Packing

    Raises
    ------
    RuntimeError
        If FIRE does not converge within ``max_iter`` steps.
    """
    import time

    phi = V.finite_scalar("phi", phi, lo=0.0, hi=1.0, lo_open=True, hi_open=True)
    if phi > PHI_WARN:
        warnings.warn(f"phi = {phi} > {PHI_WARN}: large overlaps, the harmonic model is "
                      "stretched", stacklevel=2)
    seed = V.positive_int("seed", seed, minimum=0)
    diam = bidisperse_diameters(n, ratio)
    box = box_length(diam, phi)
    skin = V.finite_scalar("skin", skin, lo=0.0, lo_open=True)
    if box < 2.0 * (diam.max() + skin):
        raise ValueError(
            f"n = {n} disks at phi = {phi} give a box L = {box:.4g}, but L must be >= "
            f"2 (d_L + skin) = {2 * (diam.max() + skin):.4g} for the minimum image; use more "
            "disks")
    rng = np.random.default_rng(seed)
    pos0 = rng.uniform(0.0, box, size=(diam.size, 2))
    t0 = time.perf_counter()
    st = fire_minimize(pos0, diam, box, tol=tol, max_iter=max_iter, skin=skin,
                       progress=progress)
    wall = time.perf_counter() - t0
    if not st.converged:
        raise RuntimeError(
            f"FIRE did not converge: max |a| = {st.residual:.3e} > tol = {tol:g} after "
            f"max_iter = {max_iter} steps (n = {n}, phi = {phi}, seed = {seed})")
    pos = _wrap(st.pos, box)
    i, j, _, r, xi = contacts(pos, diam, box)
    ratt = find_rattlers(diam.size, i, j)
    live = ~(ratt[i] | ratt[j])
    n_live = int((~ratt).sum())
    z_mean = 2.0 * live.sum() / n_live if n_live else float("nan")
    return Packing(pos=pos, diam=diam, box=box, phi=phi, seed=seed,
                   pressure=virial_pressure(r, xi, box), z_mean=float(z_mean), rattlers=ratt,
                   residual=st.residual, n_iter=st.n_iter, wall_time=wall)
