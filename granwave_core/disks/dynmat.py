"""Sparse dynamical matrix of frictional disks, thesis Eqs 4.1-4.2.

Small vibrations about a FIRE-equilibrated packing obey :math:`M \\ddot u = -D u` (Eq 4.1) with
the displacement vector :math:`u = (x_1, y_1, \\theta_1, x_2, \\dots)` and the mass matrix
``M = diag(m, m, I_i)``, :math:`I_i = m d_i^2/8`. ``D`` (Eq 4.2) is the Hessian of
:math:`E = \\sum_{i<j} e_{ij}` with

.. math::

    e_{ij} = k_n \\xi_{ij}^2/2 + k_t |u^\\perp_{ij}|^2/2, \\qquad
    u^\\perp_{ij} = u_{ij} - (u_{ij}\\cdot n)n - \\theta_{ij}\\times n,
    \\quad \\theta_{ij} = (d_i\\theta_i + d_j\\theta_j) n_z/2 .

With :math:`t = n_z \\times n = (-n_y, n_x)` one has
:math:`u^\\perp = t\\,[t\\cdot(u_i - u_j) - (d_i\\theta_i + d_j\\theta_j)/2]`, the relative
displacement of the contact points (radius d/2 from each centre), so the tangential part of the
Hessian is exactly :math:`k_t g g^T` with
:math:`g = (t, -d_i/2, -t, -d_j/2)` over ``(x_i, y_i, theta_i, x_j, y_j, theta_j)``: the
tangential springs are switched on *unstressed* after the minimization (thesis Sect. 4.2), the
energy is quadratic in ``u`` and carries no force at ``u = 0``, so no geometric term arises.

The normal part is the exact Hessian of :math:`k_n \\xi^2/2` with respect to the centres,
:math:`k_n n n^T - (k_n \\xi / r)(I - n n^T)`; the second ("prestress") term comes from the
normal force :math:`f = k_n \\xi` times the curvature of ``r``. It involves translations only:
:math:`\\xi` depends on the centres and not on the angles, so **no prestress term enters any
theta block** (with the thesis's energy; a model in which the contact point, not the centre
line, carried the normal force would differ). ``prestress=False`` drops it, giving the
"unstressed" normal springs :math:`k_n n n^T`.

The thesis does not say which it uses. At phi = 0.9 the pressure is ~0.03 k_n, so the term is a
~3 % correction and the data cannot tell the two apart: for three N = 2048 packings (seeds 0-2,
rho = 0, no rotations, ``benchmarks/bench_ch4_packing.py --prestress-study``) the frictionless
vDOS has its highest peak (bins of 0.05/t0) at omega t0 = 2.175 with and without the term, a
broad maximum over 2.1-2.3 (thesis: near 2.3), and its cutoff at omega t0 = 2.41 (with) and 2.42
(without); only the lowest modes move (lowest omega 0.033 with, 0.059 without). The default is
the exact Hessian (``prestress=True``), which is what Eq 4.2 literally asks for.

Units: k_n = m = d0 = 1, so ``rho = k_t/k_n`` is the only parameter and eigenvalues of
:math:`A = M^{-1/2} D M^{-1/2}` are :math:`(\\omega t_0)^2`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from granwave_core import _validate as V
from granwave_core.disks.packing import Packing, contacts

__all__ = ["DynMat", "contact_blocks", "dynamical_matrix", "mass_weighted"]


@dataclass(frozen=True)
class DynMat:
    """The dynamical matrix of Eq 4.2 and its mass matrix.

    Attributes
    ----------
    D : scipy.sparse.csr_matrix
        Symmetric ``(3n', 3n')`` (DOF order ``x_1, y_1, theta_1, x_2, ...``) or ``(2n', 2n')``
        without rotations, over the kept disks in the order of ``keep``.
    mass : ndarray
        Diagonal of ``M`` (``m, m, I_i = m d_i^2/8`` per disk; ``m, m`` without rotations).
    keep : ndarray of int
        Indices (into the packing) of the disks kept.
    n_zero : int or None
        Number of exact zero modes expected: 2 global translations, plus ``n'`` decoupled
        rotations when ``rho = 0`` with rotations. ``None`` when rattlers are kept (each
        rattler adds floppy modes whose number depends on its contacts).
    rho : float
        ``k_t/k_n``.
    dof : int
        Degrees of freedom per disk (3 or 2).
    """

    D: sp.csr_matrix
    mass: np.ndarray
    keep: np.ndarray
    n_zero: int | None
    rho: float
    dof: int

    @property
    def n(self) -> int:
        """Number of disks kept, ``n'``."""
        return int(self.keep.size)

    def mass_weighted(self) -> sp.csr_matrix:
        """:math:`A = M^{-1/2} D M^{-1/2}` (symmetric CSR); eigenvalues are omega^2."""
        return mass_weighted(self)


def mass_weighted(dm: DynMat) -> sp.csr_matrix:
    """:math:`A = M^{-1/2} D M^{-1/2}`, symmetric CSR; ``eig(A) = eig(M^{-1} D)``, the squared
    eigenfrequencies of Eq 4.1."""
    from granwave_core.disks.spectral import mass_normalized

    return mass_normalized(dm.D, dm.mass)


def contact_blocks(n_ij, r_ij, overlap, d_i, d_j, rho, *, prestress=True, rotations=True):
    """Per-contact stiffness blocks of the dynamical matrix D (Eq 4.2), shape (M, 6, 6) (or
    (M, 4, 4) without rotations).

    Local DOF order ``(x_i, y_i, theta_i, x_j, y_j, theta_j)``. Block
    :math:`K_c = k_n e e^T - (k_n\\xi/r)\\tau\\tau^T + k_t g g^T` with
    :math:`e = (n, 0, -n, 0)`, :math:`\\tau = (t, 0, -t, 0)`,
    :math:`g = (t, -d_i/2, -t, -d_j/2)`, :math:`t = (-n_y, n_x)`; k_n = 1, k_t = rho.
    """
    n_ij = np.asarray(n_ij, float)
    m = n_ij.shape[0]
    t = np.stack([-n_ij[:, 1], n_ij[:, 0]], axis=1)
    zero = np.zeros(m)
    e = np.column_stack([n_ij[:, 0], n_ij[:, 1], zero, -n_ij[:, 0], -n_ij[:, 1], zero])
    tau = np.column_stack([t[:, 0], t[:, 1], zero, -t[:, 0], -t[:, 1], zero])
    g = np.column_stack([t[:, 0], t[:, 1], -0.5 * np.asarray(d_i), -t[:, 0], -t[:, 1],
                         -0.5 * np.asarray(d_j)])
    k = e[:, :, None] * e[:, None, :]
    if prestress:
        k -= (np.asarray(overlap) / np.asarray(r_ij))[:, None, None] * (
            tau[:, :, None] * tau[:, None, :])
    if rho:
        k += rho * (g[:, :, None] * g[:, None, :])
    if not rotations:
        sel = [0, 1, 3, 4]
        k = k[:, sel][:, :, sel]
    return k


def dynamical_matrix(packing, rho, *, prestress=True, remove_rattlers=True, rotations=True):
    """Assemble the sparse dynamical matrix of Eq 4.2 for a packing.

    Parameters
    ----------
    packing : Packing
        An equilibrated packing (``make_packing``).
    rho : float
        Stiffness ratio ``k_t/k_n >= 0`` (units k_n = 1).
    prestress : bool
        Keep the normal-force term :math:`-(k_n \\xi/r)(I - nn^T)` of the translational
        Hessian (default; see the package report for the vDOS comparison behind the choice).
    remove_rattlers : bool
        Drop the rattlers (``packing.rattlers``) and every contact touching them.
    rotations : bool
        Include the angular DOFs (3 per disk). Without them the tangential springs still act
        on translations (``theta = 0``); for the frictionless vDOS use ``rho = 0``.

    Returns
    -------
    DynMat
    """
    if not isinstance(packing, Packing):
        raise ValueError(f"packing must be a Packing, got {type(packing).__name__}")
    rho = V.finite_scalar("rho", rho, lo=0.0)
    i, j, nij, r, xi = contacts(packing.pos, packing.diam, packing.box)
    n = packing.n
    if remove_rattlers:
        keep = np.flatnonzero(~np.asarray(packing.rattlers, bool))
        live = ~(packing.rattlers[i] | packing.rattlers[j])
        i, j, nij, r, xi = i[live], j[live], nij[live], r[live], xi[live]
    else:
        keep = np.arange(n)
    if keep.size < 2:
        raise ValueError(
            f"packing must have >= 2 non-rattler disks, got {keep.size} (phi = {packing.phi} "
            "below jamming?); use remove_rattlers=False to keep them")
    local = np.full(n, -1, np.int64)
    local[keep] = np.arange(keep.size)
    li, lj = local[i], local[j]
    dof = 3 if rotations else 2
    k = contact_blocks(nij, r, xi, packing.diam[i], packing.diam[j], rho,
                       prestress=prestress, rotations=rotations)
    idx = np.concatenate([dof * li[:, None] + np.arange(dof), dof * lj[:, None] + np.arange(dof)],
                         axis=1)                                   # (M, 2 dof)
    rows = np.broadcast_to(idx[:, :, None], k.shape).ravel()
    cols = np.broadcast_to(idx[:, None, :], k.shape).ravel()
    size = dof * keep.size
    d = sp.coo_matrix((k.ravel(), (rows, cols)), shape=(size, size)).tocsr()
    d.sum_duplicates()
    d = ((d + d.T) * 0.5).tocsr()          # exact symmetry (blocks are symmetric already)
    d.eliminate_zeros()
    md = np.ones((keep.size, dof))
    if rotations:
        md[:, 2] = packing.diam[keep] ** 2 / 8.0
    if remove_rattlers or not packing.rattlers.any():
        n_zero = 2 + (keep.size if rotations and rho == 0.0 else 0)
    else:
        n_zero = None
    return DynMat(D=d, mass=md.ravel(), keep=keep, n_zero=n_zero, rho=rho, dof=dof)
