"""Slow, obviously correct twins of the disk kernels (granwave_core.disks.packing, dynmat).

All-pairs O(N^2) numpy forces and the textbook FIRE loop; a dense dynamical matrix assembled by
a Python loop over contacts from the Jacobian of u_perp; the total pair energy of Eq 4.2 for a
finite-difference Hessian.
"""

import numpy as np


def naive_forces(pos, diam, box):
    """All-pairs harmonic overlap forces (k_n = m = 1) and energy, minimum image."""
    n = diam.size
    acc = np.zeros((n, 2))
    e = 0.0
    for i in range(n - 1):
        d = pos[i] - pos[i + 1:]
        d -= box * np.floor(d / box + 0.5)
        r = np.sqrt(np.sum(d * d, axis=1))
        s = 0.5 * (diam[i] + diam[i + 1:])
        hit = r < s
        if not hit.any():
            continue
        xi = (s - r)[hit]
        f = (xi / r[hit])[:, None] * d[hit]
        acc[i] += f.sum(axis=0)
        acc[i + 1:][hit] -= f
        e += 0.5 * np.sum(xi * xi)
    return acc, e


def naive_fire(pos, diam, box, n_steps, *, tol=1e-6, n_min=5, f_inc=1.1, f_dec=0.5,
               alpha_start=0.1, f_alpha=0.99, dt0=0.05, dt_max=0.5):
    """FIRE (Bitzek et al. 2006) with velocity Verlet, at most ``n_steps`` MD steps.

    Returns ``(pos, vel, acc, energies, n_iter, converged)``; ``energies`` has the energy at
    the start and after each step.
    """
    x = np.mod(np.array(pos, float), box)
    v = np.zeros_like(x)
    a, e = naive_forces(x, diam, box)
    energies = [e]
    dt, alpha, n_pos = dt0, alpha_start, 0
    if np.max(np.linalg.norm(a, axis=1)) < tol:
        return x, v, a, np.array(energies), 0, True
    for step in range(1, n_steps + 1):
        x = x + dt * v + 0.5 * dt * dt * a
        a_new, e = naive_forces(x, diam, box)
        energies.append(e)
        v = v + 0.5 * dt * (a + a_new)
        a = a_new
        if np.max(np.linalg.norm(a, axis=1)) < tol:
            return x, v, a, np.array(energies), step, True
        p = np.sum(a * v)
        fnorm = np.linalg.norm(a)
        if fnorm > 0:
            v = (1 - alpha) * v + alpha * np.linalg.norm(v) * a / fnorm
        if p > 0:
            n_pos += 1
            if n_pos > n_min:
                dt = min(dt * f_inc, dt_max)
                alpha *= f_alpha
        else:
            n_pos = 0
            dt *= f_dec
            alpha = alpha_start
            v = np.zeros_like(v)
    return x, v, a, np.array(energies), n_steps, False


def naive_contacts(pos, diam, box):
    """Contacts by a double loop: list of (i, j, n, r, xi) with i < j."""
    out = []
    n = diam.size
    for i in range(n):
        for j in range(i + 1, n):
            d = pos[i] - pos[j]
            d = d - box * np.round(d / box)
            r = float(np.hypot(*d))
            xi = 0.5 * (diam[i] + diam[j]) - r
            if xi > 0:
                out.append((i, j, d / r, r, xi))
    return out


def naive_dynmat(packing, rho, *, prestress=True, remove_rattlers=True, rotations=True):
    """Dense Eq 4.2 by a loop over contacts, from the Jacobian J of u_perp (2 x 6).

    u_perp = (I - n n^T)(u_i - u_j) - (d_i th_i + d_j th_j)/2 t, so the tangential block is
    k_t J^T J; the normal block is the textbook Hessian of k_n xi^2/2 on the centres,
    H = k_n n n^T - (k_n xi/r)(I - n n^T) (without the last term if not prestress).
    """
    keep = (np.flatnonzero(~packing.rattlers) if remove_rattlers
            else np.arange(packing.n))
    where = {int(k): a for a, k in enumerate(keep)}
    dof = 3 if rotations else 2
    big = np.zeros((dof * keep.size, dof * keep.size))
    for i, j, n, r, xi in naive_contacts(packing.pos, packing.diam, packing.box):
        if i not in where or j not in where:
            continue
        t = np.array([-n[1], n[0]])
        p = np.eye(2) - np.outer(n, n)
        h = np.outer(n, n) - (xi / r * p if prestress else 0.0)
        jac = np.zeros((2, 6))
        jac[:, 0:2] = p
        jac[:, 2] = -0.5 * packing.diam[i] * t
        jac[:, 3:5] = -p
        jac[:, 5] = -0.5 * packing.diam[j] * t
        loc = np.zeros((6, 6))
        loc[0:2, 0:2] += h
        loc[3:5, 3:5] += h
        loc[0:2, 3:5] -= h
        loc[3:5, 0:2] -= h
        loc += rho * jac.T @ jac
        sel = [0, 1, 2, 3, 4, 5] if rotations else [0, 1, 3, 4]
        loc = loc[np.ix_(sel, sel)]
        gi = [dof * where[i] + a for a in range(dof)]
        gj = [dof * where[j] + a for a in range(dof)]
        g = gi + gj
        big[np.ix_(g, g)] += loc
    return big


def pair_energy_total(packing, u, rho, *, pairs=None):
    """Total energy E = sum_c e_c of Eq 4.2 at displacements ``u`` (shape (N, 3): x, y, theta).

    The contact network is held fixed (the contacts of the reference packing, or ``pairs``):
    the normal part is k_n xi^2/2 with the exact distance xi = (d_i + d_j)/2 - |r_ij + u_ij|
    (so its Hessian at u = 0 carries the prestress term), the tangential part is the
    quadratic k_t |u_perp|^2/2 with u_perp from the thesis definition, n fixed at u = 0.
    """
    u = np.asarray(u, float)
    if pairs is None:
        pairs = [(i, j) for i, j, *_ in naive_contacts(packing.pos, packing.diam, packing.box)]
    i, j = np.array(pairs, dtype=int).T
    d = packing.pos[i] - packing.pos[j]
    d = d - packing.box * np.round(d / packing.box)
    n = d / np.linalg.norm(d, axis=1)[:, None]
    s = 0.5 * (packing.diam[i] + packing.diam[j])
    xi = s - np.linalg.norm(d + u[i, :2] - u[j, :2], axis=1)
    uij = u[i, :2] - u[j, :2]
    th = 0.5 * (packing.diam[i] * u[i, 2] + packing.diam[j] * u[j, 2])
    # theta_ij x n with theta_ij = th n_z, and n_z x n = (-n_y, n_x)
    cross = th[:, None] * np.stack([-n[:, 1], n[:, 0]], axis=1)
    uperp = uij - np.sum(uij * n, axis=1)[:, None] * n - cross
    return float(np.sum(0.5 * xi * xi) + 0.5 * rho * np.sum(uperp * uperp))


def naive_mode_energies(D, mass, dof):
    """Thesis Sect. 4.4 literally: the generalised eigenproblem D u = omega^2 M u with
    u^T M u = 1 (scipy.linalg.eigh(D, M)), then, mode by mode and disk by disk,
    K_v = sum_i m u_iv^2 / 2N (v = x, y), K = (K_x + K_y) / 2 and Q = sum_i I_i theta_i^2 / 2N.

    Returns ``(omega, K, Q)`` for every mode, in increasing eigenvalue order.
    """
    import scipy.linalg

    lam, u = scipy.linalg.eigh(D, np.diag(mass))
    n = D.shape[0] // dof
    K = np.zeros(lam.size)
    Q = np.zeros(lam.size)
    for q in range(lam.size):
        kx = ky = th = 0.0
        for i in range(n):
            kx += mass[dof * i] * u[dof * i, q] ** 2
            ky += mass[dof * i + 1] * u[dof * i + 1, q] ** 2
            if dof == 3:
                th += mass[dof * i + 2] * u[dof * i + 2, q] ** 2
        K[q] = 0.5 * (kx / (2 * n) + ky / (2 * n))
        Q[q] = th / (2 * n)
    return np.sqrt(np.maximum(lam, 0.0)), K, Q


def plain_chebyshev_moments(A, w0, P, n_moments, bounds):
    """The moments ``mu[n, m, j] = P[:, m, j]^T T_n((A - b) / a) w0[:, m]`` by the plain blocked
    recurrence, in the summation order the production kernel promises: each row of
    ``2 (A - b) T_n / a - T_{n-1}`` starts from ``-b T_n[i]`` and adds ``A[i, j] T_n[j]`` over
    the row's stored entries in order; every projection sums over all rows in order. Vectorised
    over columns only (elementwise, so the same rounding as a scalar loop)."""
    W = np.asarray(w0, dtype=float)
    W = W[:, None] if W.ndim == 1 else W
    Pm = np.asarray(P, dtype=float)
    Pm = Pm[:, None, :] if Pm.ndim == 2 else Pm
    n = W.shape[0]

    def project(T):
        out = np.zeros((W.shape[1], Pm.shape[2]))
        for i in range(n):
            out = out + Pm[i] * T[i][:, None]
        return out

    two_inv_a = 2.0 * (1.0 / bounds.a)  # as the kernel: 2 * inv_a
    t_prev, t_cur = W.copy(), (A @ W - bounds.b * W) / bounds.a
    mu = [project(t_prev), project(t_cur)]
    for _ in range(2, n_moments):
        new = np.empty_like(t_cur)
        for i in range(n):
            acc = -bounds.b * t_cur[i]
            for jj in range(A.indptr[i], A.indptr[i + 1]):
                acc = acc + A.data[jj] * t_cur[A.indices[jj]]
            new[i] = two_inv_a * acc - t_prev[i]
        t_prev, t_cur = t_cur, new
        mu.append(project(t_cur))
    return np.array(mu)
