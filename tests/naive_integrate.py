"""Slow, obviously correct twin of granwave_core.chain.integrate (design convention 4).

Textbook velocity Verlet for one Hertz chain (Eq 3.5), numpy per step, no tricks.
"""

import numpy as np

from granwave_core.chain.contacts import hertz_overlap, hertz_stiffness


def hertz_acceleration(u, b, kappa, delta0):
    """``u'' = (F_{i-1} - F_i) / b_i`` with ``F_c = kappa_c max(delta_c, 0)^(3/2)`` (Eq 3.5)."""
    padded = np.concatenate(([0.0], u, [0.0]))          # fixed walls u_0 = u_{N+1} = 0
    delta = delta0 - (padded[1:] - padded[:-1])         # overlap of contact c between c and c+1
    force = kappa * np.maximum(delta, 0.0) ** 1.5
    return (force[:-1] - force[1:]) / b


def hertz_energy(u, v, b, kappa):
    """Total energy ``sum b v^2 / 2 + sum (2/5) kappa max(delta, 0)^(5/2)``."""
    delta0 = hertz_overlap(kappa)
    padded = np.concatenate(([0.0], u, [0.0]))
    delta = delta0 - (padded[1:] - padded[:-1])
    return 0.5 * np.sum(b * v**2) + np.sum(0.4 * kappa * np.maximum(delta, 0.0) ** 2.5)


def naive_hertz_verlet(masses, u0, v0, dt, n_steps, form="B7"):
    """Velocity Verlet; returns (u, v) of shape (n_steps + 1, N), every step."""
    b = np.asarray(masses, dtype=float)
    kappa = hertz_stiffness(b, form)
    delta0 = hertz_overlap(kappa)
    u = np.array(u0, dtype=float) * np.ones_like(b)
    v = np.array(v0, dtype=float) * np.ones_like(b)
    a = hertz_acceleration(u, b, kappa, delta0)
    us, vs = [u.copy()], [v.copy()]
    for _ in range(n_steps):
        v_half = v + 0.5 * dt * a
        u = u + dt * v_half
        a = hertz_acceleration(u, b, kappa, delta0)
        v = v_half + 0.5 * dt * a
        us.append(u.copy())
        vs.append(v.copy())
    return np.array(us), np.array(vs)
