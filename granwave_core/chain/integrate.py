"""Nonlinear Hertzian chain: velocity Verlet integration (thesis Eqs 3.5 / 5.3, Sect. 2.3.1, 5.3).

Dimensionless model of N moving particles between fixed walls ``u_0 = u_{N+1} = 0`` with N + 1
contacts ``c = 0..N`` between padded particles c and c + 1 (0 and N + 1 are the walls):

    delta_c = Delta_c - (u_{c+1} - u_c),        F_c = kappa_c max(delta_c, 0)^(3/2)   (Eq 3.1)
    b_i u_i'' = F_{i-1} - F_i                                                      (Eq 3.5 / 5.3)

with ``kappa`` from :func:`granwave_core.chain.contacts.hertz_stiffness` (Eq B.7 = Eq 2.12 by
default, or Eq 3.6 as printed) and ``Delta = kappa^(-2/3)`` (Eq 2.13 / B.8), so every contact
carries the static force 1 and ``u = 0`` is the static equilibrium. The thesis solves this with
"Verlet integration" (Sect. 2.3.1 with dt = 0.00038147; Sect. 5.2.3, symplectic Verlet); here it
is velocity Verlet.

Implementation notes
--------------------
* One numba kernel, batched over realizations (``prange``), each realization's state copied to
  local arrays. Each step is one vectorizable pass over the chain (:func:`_kick_drift_force`:
  closing half kick of the previous step, half kick, drift, new contact force), one square
  root per contact and step; the pass stops where the chain is still exactly at rest (ahead
  of an impulse's front), where it would change nothing. It performs exactly the
  floating-point operations of textbook velocity Verlet, so the recorded states are those of
  the plain scheme.
* The kernel works with the dynamic force ``F_c - F_c(Delta_c)``: the static force
  ``kappa_c Delta_c^(3/2)`` is 1 in exact arithmetic, so subtracting it (as computed in floating
  point) changes nothing physically but makes ``u = 0, v = 0`` an exact fixed point.
* Energy: ``E = sum b v^2 / 2 + sum_c (2/5) kappa_c max(delta_c, 0)^(5/2)`` is conserved. Its
  static part ``E_static = sum_c (2/5) kappa_c Delta_c^(5/2)`` dwarfs the wave energy, so the
  kernel evaluates the wave energy ``E - E_static`` directly. Because the static forces are all 1
  and ``sum_c (delta_c - Delta_c) = 0`` (fixed walls), ``E - E_static = sum b v^2 / 2 +
  sum_c [V_c(delta_c) - V_c(Delta_c) - V_c'(Delta_c)(delta_c - Delta_c)]``, and each bracket is
  written in a cancellation-free closed form (see :func:`_excess_potential`).
"""

from __future__ import annotations

import math
import warnings
from typing import NamedTuple

import numba
import numpy as np
import xarray as xr

from granwave_core import _validate as V
from granwave_core._numba import njit, parallel_njit, prange
from granwave_core.chain.contacts import hertz_overlap, hertz_stiffness, linearized_stiffness
from granwave_core.chain.modes import MAX_BYTES, _single_source

__all__ = ["ContactOpenedError", "VerletResult", "hertz_impulse", "hertz_verlet", "max_stable_dt"]

#: ``dt * omega_bound`` must stay below this (velocity Verlet is stable for ``dt omega < 2``;
#: the margin covers the stiffening of the Hertz contact at large compression).
STABILITY_FRACTION = 0.5
#: Default limit of the time steps of one call (a few minutes for a 512-particle chain);
#: ``max_steps=`` overrides it (``max_bytes=``, default 4 GiB, bounds the recorded arrays).
MAX_STEPS = 200_000_000


class ContactOpenedError(RuntimeError):
    """A contact opened (``delta <= 0``) in a run with ``allow_opening=False``."""

    def __init__(self, message, *, realization, step, time, contact, overlap):
        super().__init__(message)
        self.realization = realization
        self.step = step
        self.time = time
        self.contact = contact
        self.overlap = overlap


class VerletResult(NamedTuple):
    """Output of :func:`hertz_verlet`. Leading axis ``R`` is absent for a single chain.

    Attributes
    ----------
    u, v : (R, P, T) displacement and velocity of the recorded particles at ``times``
        (NaN after a realization was stopped by a contact opening).
    energy : (R, T) wave energy ``E - E_static`` at ``times``.
    times : (T,) ``k n_sub dt``.
    particles : (P,) recorded particles, 1-based.
    u_end, v_end : (R, N) final state (at the stopping step for a stopped realization; its
        velocity is then the half-step velocity).
    opened_step : (R,) first step after which some contact had ``delta <= 0``, -1 if never.
    opened_contact : (R,) that contact c (between particles c and c + 1, 0 and N + 1 = walls).
    opened_overlap : (R,) its overlap ``delta_c`` (NaN if never opened).
    stopped : (R,) True where the run was cut short (opening with ``allow_opening=False``).
    energy_drift : (R,) ``max_t |E(t) - E(0)| / (E(0) - E_static)`` over the recorded times
        (absolute deviation when the wave energy is 0).
    dt : float, the time step used.
    """

    u: np.ndarray
    v: np.ndarray
    energy: np.ndarray
    times: np.ndarray
    particles: np.ndarray
    u_end: np.ndarray
    v_end: np.ndarray
    opened_step: np.ndarray
    opened_contact: np.ndarray
    opened_overlap: np.ndarray
    stopped: np.ndarray
    energy_drift: np.ndarray
    dt: float


# ----------------------------------------------------------------------------------------------
# kernel
# ----------------------------------------------------------------------------------------------


@njit
def _force_pass(u, kap, dlt, fs, g):
    """Dynamic contact forces ``g_c = kappa_c max(delta_c, 0)^(3/2) - fs_c`` (Eq 3.1), c = 0..N.

    Returns the number of contacts with ``delta_c <= 0``.
    """
    n = u.size
    n_open = 0
    d = dlt[0] - u[0]
    n_open += d <= 0.0
    d = max(d, 0.0)
    g[0] = kap[0] * d * math.sqrt(d) - fs[0]
    for c in range(1, n):
        d = dlt[c] - (u[c] - u[c - 1])
        n_open += d <= 0.0
        d = max(d, 0.0)
        g[c] = kap[c] * d * math.sqrt(d) - fs[c]
    d = dlt[n] + u[n - 1]
    n_open += d <= 0.0
    d = max(d, 0.0)
    g[n] = kap[n] * d * math.sqrt(d) - fs[n]
    return n_open


@njit
def _kick_drift_force(u, v, g, hb, kap, dlt, fs, dt, second, active):
    """One fused pass of velocity Verlet over the chain; returns the number of open contacts.

    For each particle i (in order): kick ``v_i += w`` and, if ``second`` is 1, once more
    ``v_i += w`` (the closing half kick of the previous step and the opening half kick of this
    one, both with ``w = dt / (2 b_i) (g_i - g_{i+1})``; ``second`` = 0 adds an exact 0), drift
    ``u_i += dt v_i``, then the new force of contact i (particles i - 1 and i), whose
    neighbours are both updated by now. ``g[i + 1]`` is read before it is overwritten, so the
    pass computes exactly what separate kick-drift and force passes would (and vectorizes).

    ``active``: particles ``i >= active`` are at rest (u = v = 0, hence their contacts carry
    exactly the static force, g = 0), and for them the pass would change nothing: their kick is
    an exact 0 and their contact force is recomputed as exactly 0. The pass therefore stops
    after particle ``active`` (which may start moving now: it is kicked by contact ``active``)
    and ``active + 1`` (whose update is the no-op, but whose contact with ``active`` must be
    recomputed); after the pass :func:`_advance_front` moves ``active`` on. Bit-identical to the
    whole pass (``active = N``; ``tests/test_integrate.py``); an impulse's front reaches the far
    end of a 512-particle chain at about t = 400 of Chapter 5's 512.
    """
    n = u.size
    stop = min(active + 2, n)
    n_open = 0
    u_prev = 0.0                            # left wall
    for i in range(stop):
        w = hb[i] * (g[i] - g[i + 1])
        vi = (v[i] + w) + second * w
        ui = u[i] + dt * vi
        v[i] = vi
        u[i] = ui
        d = dlt[i] - (ui - u_prev)
        n_open += d <= 0.0
        d = max(d, 0.0)
        g[i] = kap[i] * d * math.sqrt(d) - fs[i]
        u_prev = ui
    if stop == n:
        d = dlt[n] + u_prev                 # right wall
        n_open += d <= 0.0
        d = max(d, 0.0)
        g[n] = kap[n] * d * math.sqrt(d) - fs[n]
    return n_open


@njit
def _advance_front(u, v, active):
    """``active`` after a pass of :func:`_kick_drift_force`: one more if particle ``active``
    has moved (the only particle that can have started in that pass)."""
    if active < u.size and (u[active] != 0.0 or v[active] != 0.0):
        return active + 1
    return active


@njit
def _first_at_rest(u, v):
    """The ``active`` of :func:`_kick_drift_force` for a state: the first particle from which
    all are at rest (N if the last one moves)."""
    a = u.size
    while a > 0 and u[a - 1] == 0.0 and v[a - 1] == 0.0:
        a -= 1
    return a


@njit
def _half_kick(v, g, hb):
    """Closing half kick ``v_i += dt / (2 b_i) (g_i - g_{i+1})``."""
    for i in range(v.size):
        v[i] = v[i] + hb[i] * (g[i] - g[i + 1])


@njit
def _first_open(u, dlt):
    """First contact with ``delta_c <= 0`` and its overlap."""
    n = u.size
    for c in range(n + 1):
        left = u[c - 1] if c > 0 else 0.0
        right = u[c] if c < n else 0.0
        d = dlt[c] - (right - left)
        if d <= 0.0:
            return c, d
    return -1, np.nan


@njit
def _excess_potential(kap, dlt, sq_dlt, du):
    """``V(delta) - V(Delta) - V'(Delta)(delta - Delta)`` for ``V = (2/5) kappa delta^(5/2)``.

    ``du = u_{c+1} - u_c`` so ``delta = Delta - du``. With ``s = sqrt(delta)``, ``S = sqrt(Delta)``
    and ``w = (s - S) = -du / (s + S)`` the bracket is ``kappa / 5 w^2 (2 s^3 + 4 S s^2 +
    6 S^2 s + 3 S^3)`` for ``delta > 0``, and ``kappa Delta S (3/5 Delta - delta)`` for an open
    contact (``V = 0``); both are free of cancellation.
    """
    d = dlt - du
    big_s = sq_dlt
    if d > 0.0:
        s = math.sqrt(d)
        w = -du / (s + big_s)
        return 0.2 * kap * w * w * (((2.0 * s + 4.0 * big_s) * s + 6.0 * big_s * big_s) * s
                                    + 3.0 * big_s * big_s * big_s)
    return kap * dlt * big_s * (0.6 * dlt - d)


@njit
def _wave_energy(b, u, v, kap, dlt, sq_dlt):
    """``E - E_static``: kinetic energy plus the excess potential of all N + 1 contacts."""
    n = u.size
    e = 0.0
    for i in range(n):
        e += 0.5 * b[i] * v[i] * v[i]
    e += _excess_potential(kap[0], dlt[0], sq_dlt[0], u[0])
    for c in range(1, n):
        e += _excess_potential(kap[c], dlt[c], sq_dlt[c], u[c] - u[c - 1])
    e += _excess_potential(kap[n], dlt[n], sq_dlt[n], -u[n - 1])
    return e


@parallel_njit
def _verlet_kernel(b, kappa, delta0, u0, v0, dt, n_blocks, n_sub, rec, allow_opening,
                   out_u, out_v, out_e, u_end, v_end, open_step, open_contact, open_overlap,
                   stopped):
    """Velocity Verlet for R chains in parallel (Eq 3.5); records every ``n_sub`` steps.

    Shapes: b, u0, v0, u_end, v_end (R, N); kappa, delta0 (R, N + 1); rec (P,) 0-based particle
    indices; out_u, out_v (R, P, n_blocks + 1); out_e (R, n_blocks + 1); open_* and stopped (R,).
    Output arrays must be pre-filled (NaN / -1 / False) by the caller.
    """
    n_real, n = b.shape
    n_rec = rec.size
    for r in prange(n_real):
        bb = b[r].copy()
        hb = 0.5 * dt / bb                  # half-kick factor dt / (2 b_i)
        kap = kappa[r].copy()
        dlt = delta0[r].copy()
        sq_dlt = np.sqrt(dlt)
        fs = kap * dlt * sq_dlt             # static forces (= 1 in exact arithmetic)
        u = u0[r].copy()
        v = v0[r].copy()
        g = np.empty(n + 1)

        n_open = _force_pass(u, kap, dlt, fs, g)
        if n_open > 0:
            c, d = _first_open(u, dlt)
            open_step[r] = 0
            open_contact[r] = c
            open_overlap[r] = d
            if not allow_opening:
                stopped[r] = True
        for p in range(n_rec):
            out_u[r, p, 0] = u[rec[p]]
            out_v[r, p, 0] = v[rec[p]]
        out_e[r, 0] = _wave_energy(bb, u, v, kap, dlt, sq_dlt)

        step = 0
        active = _first_at_rest(u, v)
        for blk in range(n_blocks):
            if stopped[r]:
                break
            for s in range(n_sub):
                n_open = _kick_drift_force(u, v, g, hb, kap, dlt, fs, dt, 0.0 if s == 0 else 1.0,
                                           active)
                active = _advance_front(u, v, active)
                step += 1
                if n_open > 0 and open_step[r] < 0:
                    c, d = _first_open(u, dlt)
                    open_step[r] = step
                    open_contact[r] = c
                    open_overlap[r] = d
                    if not allow_opening:
                        stopped[r] = True
                        break
            if stopped[r]:
                break
            _half_kick(v, g, hb)
            for p in range(n_rec):
                out_u[r, p, blk + 1] = u[rec[p]]
                out_v[r, p, blk + 1] = v[rec[p]]
            out_e[r, blk + 1] = _wave_energy(bb, u, v, kap, dlt, sq_dlt)
        u_end[r] = u
        v_end[r] = v


# ----------------------------------------------------------------------------------------------
# public wrappers
# ----------------------------------------------------------------------------------------------


def _omega_bound(masses2d, form):
    """Gershgorin bound on the largest linearized frequency (springs 3/2 kappa^(2/3), Eq 3.10)."""
    w2 = 0.0
    for m in masses2d:
        k = linearized_stiffness(hertz_stiffness(m, form))
        w2 = max(w2, float(np.max(2.0 * (k[:-1] + k[1:]) / m)))
    return math.sqrt(w2)


def max_stable_dt(masses, form: str = "B7") -> float:
    """Largest time step accepted without ``unsafe_dt``: ``STABILITY_FRACTION / omega_bound``.

    ``omega_bound = sqrt(max_i 2 (k_{i-1,i} + k_{i,i+1}) / b_i)`` (Gershgorin) bounds the
    largest eigenfrequency of the linearized chain (Eq 3.10, ``k = 3/2 kappa^(2/3)``).
    """
    m = np.asarray(masses, dtype=float)
    m2 = V.positive_array("masses", m if m.ndim == 2 else m[None, :], ndim=2)
    return STABILITY_FRACTION / _omega_bound(m2, form)


def _workers(workers) -> int:
    available = numba.config.NUMBA_NUM_THREADS
    if workers is None:
        return available
    w = V.positive_int("workers", workers, 1)
    if w > available:
        raise ValueError(f"workers must be <= {available} (numba threads available), got {w}")
    return w


def _state(name, x, shape):
    arr = V.finite_array(name, x)
    try:
        return np.ascontiguousarray(np.broadcast_to(arr, shape), dtype=float)
    except ValueError:
        raise ValueError(
            f"{name} must have shape {shape} (masses' shape), got {arr.shape}"
        ) from None


def _check_steps(n_steps, max_steps, how):
    limit = V.finite_scalar("max_steps", max_steps, lo=0.0, lo_open=True)
    if n_steps > limit:
        raise ValueError(f"the run would take {n_steps:.4g} time steps ({how}), more than "
                         f"max_steps = {limit:.4g}; use a larger dt or pass max_steps=")


def hertz_verlet(masses, u0, v0, dt, n_steps, n_sub, record=None, *, form="B7",
                 allow_opening=False, unsafe_dt=False, workers=None, max_steps=MAX_STEPS,
                 max_bytes=MAX_BYTES) -> VerletResult:
    """Integrate the nonlinear Hertz chain (Eq 3.5 / 5.3) from a given state by velocity Verlet.

    Parameters
    ----------
    masses : (N,) or (R, N) positive scaled masses b (one chain or a batch of R chains).
    u0, v0 : initial displacements and velocities, broadcastable to ``masses``' shape.
    dt : time step (> 0).
    n_steps : number of steps; must be a multiple of ``n_sub``.
    n_sub : record every ``n_sub`` steps (``n_steps / n_sub + 1`` records including t = 0).
    record : 1-based particles to record (default: all).
    form : contact stiffness, "B7" (Eq B.7 = Eq 2.12, default) or "3.6" (Eq 3.6 / 5.4 as printed).
    allow_opening : if False (default) a contact with ``delta <= 0`` stops that realization and
        raises :class:`ContactOpenedError`; if True the force of an open contact is 0 (Eq 3.1,
        ``delta >= 0``), e.g. for sonic-vacuum runs.
    unsafe_dt : skip the stability guard ``dt <= max_stable_dt(masses, form)``.
    workers : numba threads for this call (default: all).
    max_steps : refuse (ValueError, before running) more than this many steps (default 2e8).
    max_bytes : refuse recorded arrays ``u, v, energy`` larger than this (default 4 GiB).

    Returns
    -------
    VerletResult
    """
    m = np.asarray(masses, dtype=float)
    single = m.ndim == 1
    m2 = V.positive_array("masses", m[None, :] if single else m, ndim=2)
    n_real, n = m2.shape
    V.choice("form", form, ("B7", "3.6"))
    dt = V.finite_scalar("dt", dt, lo=0.0, lo_open=True)
    n_sub = V.positive_int("n_sub", n_sub, 1)
    n_steps = V.positive_int("n_steps", n_steps, 0)
    if n_steps % n_sub:
        raise ValueError(f"n_steps must be a multiple of n_sub = {n_sub}, got {n_steps}")
    _check_steps(n_steps, max_steps, f"n_steps = {n_steps}")
    u0 = _state("u0", u0, m.shape).reshape(n_real, n)
    v0 = _state("v0", v0, m.shape).reshape(n_real, n)
    rec = np.arange(n) if record is None else V.particles("record", record, n)
    V.check_bytes(f"recording {rec.size} particles of {n_real} chains at {n_steps // n_sub + 1} "
                "times", 8 * n_real * (2 * rec.size + 1) * (n_steps // n_sub + 1), max_bytes)
    if not unsafe_dt:
        dt_max = STABILITY_FRACTION / _omega_bound(m2, form)
        if dt > dt_max:
            raise ValueError(
                f"dt = {dt:.6g} is unstable for these masses: need dt < {dt_max:.6g} "
                f"(dt * omega_bound <= {STABILITY_FRACTION}, omega_bound = "
                f"{STABILITY_FRACTION / dt_max:.6g} from the linearized springs); "
                "pass unsafe_dt=True to override"
            )
    threads = _workers(workers)

    kappa = np.stack([hertz_stiffness(mr, form) for mr in m2])
    delta0 = hertz_overlap(kappa.ravel()).reshape(kappa.shape)
    n_blocks = n_steps // n_sub
    n_t = n_blocks + 1
    out_u = np.full((n_real, rec.size, n_t), np.nan)
    out_v = np.full((n_real, rec.size, n_t), np.nan)
    out_e = np.full((n_real, n_t), np.nan)
    u_end = np.empty((n_real, n))
    v_end = np.empty((n_real, n))
    open_step = np.full(n_real, -1, dtype=np.int64)
    open_contact = np.full(n_real, -1, dtype=np.int64)
    open_overlap = np.full(n_real, np.nan)
    stopped = np.zeros(n_real, dtype=np.bool_)

    previous = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        _verlet_kernel(m2, kappa, delta0, u0, v0, dt, n_blocks, n_sub, rec, bool(allow_opening),
                       out_u, out_v, out_e, u_end, v_end, open_step, open_contact, open_overlap,
                       stopped)
    finally:
        numba.set_num_threads(previous)

    if stopped.any():
        hit = np.flatnonzero(stopped)
        r = int(hit[np.argmin(open_step[hit])])
        c, step = int(open_contact[r]), int(open_step[r])
        where = f"realization {r}: " if not single else ""
        raise ContactOpenedError(
            f"{where}contact between particles {c} and {c + 1} opened at step {step} "
            f"(t = {step * dt:.6g}), overlap {open_overlap[r]:.3g}; "
            "pass allow_opening=True for a sonic-vacuum run",
            realization=r, step=step, time=step * dt, contact=c, overlap=float(open_overlap[r]),
        )

    e0 = out_e[:, :1]
    dev = np.nanmax(np.abs(out_e - e0), axis=1)
    drift = np.where(e0[:, 0] > 0, dev / np.where(e0[:, 0] > 0, e0[:, 0], 1.0), dev)
    times = np.arange(n_t) * (n_sub * dt)

    def sq(a):
        return a[0] if single else a

    return VerletResult(
        u=sq(out_u), v=sq(out_v), energy=sq(out_e), times=times, particles=rec + 1,
        u_end=sq(u_end), v_end=sq(v_end), opened_step=sq(open_step),
        opened_contact=sq(open_contact), opened_overlap=sq(open_overlap), stopped=sq(stopped),
        energy_drift=sq(drift), dt=dt,
    )


def _output_step(t) -> float:
    """Spacing of a uniform grid starting at 0 (ValueError naming what is wrong otherwise)."""
    t = V.increasing_grid("t", t)
    if t[0] != 0.0:
        raise ValueError(f"t must start at 0, got t[0] = {float(t[0])!r}")
    dt_out = t[-1] / (t.size - 1)
    k = np.arange(t.size)
    err = np.abs(t - k * dt_out)
    if err.max() > 1e-9 * dt_out + 4 * np.finfo(float).eps * t[-1]:
        i = int(np.argmax(err))
        raise ValueError(
            f"t must be a uniform grid (expected t[{i}] = {k[i] * dt_out:.10g} for spacing "
            f"{dt_out:.10g}), got t[{i}] = {float(t[i])!r}"
        )
    return dt_out


def _substeps(dt, dt_out, n_t, fit_dt, max_steps):
    """Steps per output interval for a requested ``dt``: ``dt_out / dt`` if that is an integer
    (within 1e-9), else (the step does not fit the grid) ``ceil(dt_out / dt)``, i.e. the largest
    step ``dt_out / n_sub`` below ``dt``, if ``fit_dt`` allows it (None: with a warning)."""
    with np.errstate(over="ignore"):
        x = dt_out / dt                     # inf for a subnormal dt: refused just below
    _check_steps(x * (n_t - 1), max_steps, f"{n_t - 1} output intervals of {dt_out:.6g} at "
                 f"dt = {dt:.6g}")
    n_fit = max(round(x), 1)
    if abs(x - n_fit) <= 1e-9 * n_fit:
        return n_fit
    n_sub = math.ceil(x)
    nearest = (f"the output spacing {dt_out:.10g} is not a multiple of dt = {dt!r}; nearest "
               f"steps that fit: {dt_out / n_sub:.10g} ({n_sub} per output interval) and "
               f"{dt_out / (n_sub - 1):.10g} ({n_sub - 1})" if n_sub > 1 else
               f"dt = {dt!r} is larger than the output spacing {dt_out:.10g}, which fits")
    if fit_dt is False:
        raise ValueError(f"dt must fit the output grid: {nearest}; pass one of them or "
                         "fit_dt=True")
    if fit_dt is None:
        warnings.warn(f"hertz_impulse: {nearest}; using dt = {dt_out / n_sub:.10g} (pass that "
                      "dt, or fit_dt=True to accept the change)", stacklevel=3)
    return n_sub


def hertz_impulse(masses, v0, t, *, dt, particles=None, source=1, form="B7",
                  allow_opening=False, unsafe_dt=False, workers=None, fit_dt=None,
                  max_steps=MAX_STEPS, max_bytes=MAX_BYTES) -> xr.Dataset:
    """Impulse response of the nonlinear Hertz chain (Eq 3.5 / 5.3 with Eqs 2.12-2.13 / B.7-B.8).

    Initial condition Eq 2.28: ``u = 0``, ``v = 0`` except ``v_source(0) = v0``. Integrated with
    velocity Verlet (Sect. 2.3.1: dt = 0.00038147; Sect. 5.3: dt = 1/1024).

    Parameters
    ----------
    masses : (N,) one chain, or (R, N) a batch of R chains.
    v0 : impulse velocity given to particle ``source``.
    t : output times, a uniform grid starting at 0.
    dt : time step. Used as given when the output spacing ``dt_out`` is a multiple of it
        (within 1e-9 relative). Otherwise every output time could not be a step, and
        ``fit_dt`` decides: False refuses (ValueError naming the nearest steps that fit),
        True uses ``dt_eff = dt_out / ceil(dt_out / dt)`` (the largest step below dt that fits),
        None (default) does the same with a warning naming both steps.
    particles : 1-based particles to record (default: all).
    source : 1-based particle receiving the impulse.
    form, allow_opening, unsafe_dt, workers, max_bytes : see :func:`hertz_verlet`.
    max_steps : refuse (ValueError, before running) a ``dt`` that needs more steps than this to
        reach ``t[-1]`` (default 2e8).

    Returns
    -------
    xarray.Dataset
        ``u``, ``v`` on (particle, time), or (realization, particle, time) for a batch;
        ``energy`` (wave energy ``E - E_static``) and ``opening_time`` (first time a contact had
        ``delta <= 0``, NaN if never). attrs: dt (effective), dt_requested, n_sub, form, v0,
        source, energy_drift (max over realizations), allow_opening and opened (0/1).
    """
    m = np.asarray(masses, dtype=float)
    if m.ndim not in (1, 2):
        raise ValueError(f"masses must be a 1-D (N,) or 2-D (R, N) array, got shape {m.shape}")
    V.positive_array("masses", m, ndim=m.ndim)
    n = m.shape[-1]
    v0 = V.finite_scalar("v0", v0)
    dt = V.finite_scalar("dt", dt, lo=0.0, lo_open=True)
    t = np.asarray(t, dtype=float)
    dt_out = _output_step(t)
    src = _single_source(source, n)
    if particles is not None:  # checked here so that an error names this function's argument
        particles = V.particles("particles", particles, n) + 1
    if fit_dt not in (None, True, False):
        raise ValueError(f"fit_dt must be None, True or False, got {fit_dt!r}")
    n_sub = _substeps(dt, dt_out, t.size, fit_dt, max_steps)
    dt_eff = dt_out / n_sub
    vel = np.zeros(m.shape)
    vel[..., src] = v0
    res = hertz_verlet(m, 0.0, vel, dt_eff, n_sub * (t.size - 1), n_sub, particles, form=form,
                       allow_opening=allow_opening, unsafe_dt=unsafe_dt, workers=workers,
                       max_steps=max_steps, max_bytes=max_bytes)
    dims = ("particle", "time") if m.ndim == 1 else ("realization", "particle", "time")
    coords = {"particle": res.particles, "time": t}
    if m.ndim == 2:
        coords["realization"] = np.arange(m.shape[0])
    opening_time = np.where(res.opened_step >= 0, res.opened_step * dt_eff, np.nan)
    return xr.Dataset(
        {
            "u": (dims, res.u, {"long_name": "displacement", "equation": "Eq 3.5"}),
            "v": (dims, res.v, {"long_name": "velocity"}),
            "energy": (dims[:-2] + ("time",), res.energy,
                       {"long_name": "wave energy E - E_static (conserved)"}),
            "opening_time": (dims[:-2], opening_time,
                             {"long_name": "first time a contact had delta <= 0 (NaN: never)"}),
        },
        coords=coords,
        attrs={
            "model": "nonlinear Hertz chain, Eq 3.5, velocity Verlet",
            "dt": dt_eff, "dt_requested": dt, "n_sub": n_sub, "form": form, "v0": v0,
            "source": src + 1, "energy_drift": float(np.max(res.energy_drift)),
            "allow_opening": int(bool(allow_opening)),
            "opened": int(bool(np.any(res.opened_step >= 0))),
        },
    )
