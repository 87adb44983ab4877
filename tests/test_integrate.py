"""Tests of the nonlinear Hertz chain integrator (granwave_core.chain.integrate, Eq 3.5)."""

import numpy as np
import pytest
import scipy.linalg

from granwave_core.chain import contacts
from granwave_core.chain.integrate import (
    ContactOpenedError,
    hertz_impulse,
    hertz_verlet,
    max_stable_dt,
)
from naive_integrate import hertz_energy, naive_hertz_verlet


def masses(n, xi, seed, r=None):
    rng = np.random.default_rng(seed)
    shape = (n,) if r is None else (r, n)
    return np.clip(rng.normal(1.0, xi, shape), 0.2, None)


def linear_modes(b, form="B7"):
    """Eigen solution of the linearized chain, Eq 3.10 / 2.14: springs 3/2 kappa^(2/3)."""
    k = contacts.spring_constants(b, "hertz" if form == "B7" else "hertz-3.6")
    stiff = np.diag(k[:-1] + k[1:]) - np.diag(k[1:-1], 1) - np.diag(k[1:-1], -1)
    w2, s = scipy.linalg.eigh(stiff, np.diag(b))          # S^T M S = I
    return np.sqrt(w2), s


def linear_impulse(b, v0, t, source=1, dt=None):
    """u(t) of the linearized chain for v_source(0) = v0 (Eq 2.31 with S^-1 = S^T M).

    With ``dt`` the exact solution of velocity Verlet applied to the linear chain is returned
    instead: mode j then oscillates as ``dt sin(n theta_j) / sin(theta_j)`` with
    ``cos(theta_j) = 1 - (omega_j dt)^2 / 2``.
    """
    omega, s = linear_modes(b)
    a = s[source - 1] * b[source - 1] * v0                # modal velocities S^T M v0
    if dt is None:
        return s @ (a[:, None] * np.sin(np.outer(omega, t)) / omega[:, None])
    theta = np.arccos(1.0 - 0.5 * (omega * dt) ** 2)
    n = np.rint(t / dt)
    return s @ (a[:, None] * dt * np.sin(np.outer(theta, n)) / np.sin(theta)[:, None])


# (a) kernel vs the naive twin -------------------------------------------------------------------


@pytest.mark.parametrize("form", ["B7", "3.6"])
def test_kernel_matches_naive_twin(form):
    b = masses(16, 0.3, 1)
    rng = np.random.default_rng(2)
    u0 = 1e-2 * rng.standard_normal(16)
    v0 = 5e-2 * rng.standard_normal(16)
    dt, n_steps = 0.02, 400
    res = hertz_verlet(b, u0, v0, dt, n_steps, 1, form=form)
    ref_u, ref_v = naive_hertz_verlet(b, u0, v0, dt, n_steps, form=form)
    assert np.max(np.abs(res.u - ref_u.T)) < 1e-12 * np.max(np.abs(ref_u))
    assert np.max(np.abs(res.v - ref_v.T)) < 1e-12 * np.max(np.abs(ref_v))
    assert np.max(np.abs(res.u_end - ref_u[-1])) < 1e-12 * np.max(np.abs(ref_u))


def test_recording_subset_and_substeps():
    b = masses(16, 0.2, 3)
    ds = hertz_impulse(b, 0.05, np.arange(11) * 0.5, dt=0.03, particles=[1, 5, 16], source=3,
                       fit_dt=True)
    n_sub = int(np.ceil(0.5 / 0.03))
    assert ds.attrs["n_sub"] == n_sub and ds.attrs["dt"] == pytest.approx(0.5 / n_sub, rel=1e-15)
    assert ds.attrs["dt_requested"] == 0.03 and ds.attrs["source"] == 3
    assert ds.u.dims == ("particle", "time") and list(ds.particle.values) == [1, 5, 16]
    v_init = np.zeros(16)
    v_init[2] = 0.05
    ref_u, ref_v = naive_hertz_verlet(b, 0.0, v_init, ds.attrs["dt"], 10 * n_sub)
    np.testing.assert_allclose(ds.u.values, ref_u[::n_sub, [0, 4, 15]].T, rtol=0, atol=1e-14)
    np.testing.assert_allclose(ds.v.values, ref_v[::n_sub, [0, 4, 15]].T, rtol=0, atol=1e-14)


def test_wave_energy_matches_naive_total_energy():
    b = masses(16, 0.3, 4)
    for v0, allow in [(0.05, False), (2.0, True)]:        # second case has open contacts
        vel = np.zeros(16)
        vel[0] = v0
        res = hertz_verlet(b, 0.0, vel, 0.005, 2000, 100, allow_opening=allow)
        ref_u, ref_v = naive_hertz_verlet(b, 0.0, vel, 0.005, 2000)
        kappa = contacts.hertz_stiffness(b)
        e_static = np.sum(0.4 * kappa * contacts.hertz_overlap(kappa) ** 2.5)
        e_naive = [hertz_energy(u, v, b, kappa) - e_static
                   for u, v in zip(ref_u[::100], ref_v[::100])]
        np.testing.assert_allclose(res.energy, e_naive, rtol=1e-9)
        assert res.energy[0] == pytest.approx(0.5 * b[0] * v0**2, rel=1e-14)


# (b) small-amplitude limit: linearized chain, Eq 2.14 / 3.10 ----------------------------------


def test_small_amplitude_matches_linearized_eigen_solution():
    b = masses(32, 0.2, 5)
    t = np.arange(0, 30.0001, 0.25)
    lin = linear_impulse(b, 1.0, t)
    for v0 in (1e-4, 1e-3):
        ds = hertz_impulse(b, v0, t, dt=0.002)
        rel = np.max(np.abs(ds.u.values / v0 - lin)) / np.max(np.abs(lin))
        assert rel < 0.5 * v0, (v0, rel)                  # observed 0.3 v0


def test_nonlinear_deviation_scales_with_v0():
    b = masses(32, 0.2, 6)
    t = np.arange(0, 30.0001, 0.25)
    dt = 0.01
    rels = []
    for v0 in (4e-3, 2e-3, 1e-3, 5e-4):
        ds = hertz_impulse(b, v0, t, dt=dt)
        lin = linear_impulse(b, 1.0, t, dt=ds.attrs["dt"])   # exact Verlet of the linear chain
        rels.append(np.max(np.abs(ds.u.values / v0 - lin)) / np.max(np.abs(lin)))
    ratios = np.array(rels[:-1]) / np.array(rels[1:])
    assert np.all(np.abs(ratios - 2.0) < 0.01), (rels, ratios)   # observed 2.00000
    assert rels[0] < 1e-2


def test_fig_2_3_setting_nonlinear_close_to_linear():
    """Sect. 2.3.1 / Fig 2.3: at v0 = 0.05 the Hertz response is close to Eq 2.14's.

    "Coincide" holds to the eye only: the Hertz peak is a few per cent higher (this chain:
    3.6 % at particle 50, 5.1 % at particle 100), a difference proportional to v0.
    """
    b = masses(128, 0.1, 7)
    t = np.arange(0, 100.0001, 0.125)
    ds = hertz_impulse(b, 0.05, t, dt=0.005, particles=[50, 100])
    lin = linear_impulse(b, 0.05, t)[[49, 99]]
    rel = np.max(np.abs(ds.u.values - lin), axis=1) / np.max(np.abs(lin), axis=1)
    assert np.all(rel < 0.1), rel


# (c) energy conservation ---------------------------------------------------------------------


def test_energy_drift_small_and_second_order():
    b = masses(32, 0.3, 8)
    t = np.arange(0, 40.0001, 0.2)
    drift = [hertz_impulse(b, 0.05, t, dt=dt).attrs["energy_drift"] for dt in (0.02, 0.01, 0.005)]
    assert drift[0] < 1e-3
    ratios = np.array(drift[:-1]) / np.array(drift[1:])
    assert np.all(np.abs(ratios - 4.0) < 0.1), (drift, ratios)   # observed 4.002, 4.0005


# (d) contact opening -------------------------------------------------------------------------


def test_contact_opening_raises_with_location():
    b = masses(32, 0.2, 9)
    t = np.arange(0, 10.0001, 0.1)
    with pytest.raises(ContactOpenedError, match=r"contact between particles 0 and 1 opened at "
                       r"step \d+ \(t = [0-9.e-]+\), overlap -[0-9.e-]+; pass allow_opening=True"):
        hertz_impulse(b, 2.0, t, dt=0.005)
    try:
        hertz_impulse(b, 2.0, t, dt=0.005)
    except ContactOpenedError as err:
        step, contact, overlap = err.step, err.contact, err.overlap
    # the naive twin agrees: contact open after `step` steps, all closed one step before
    vel = np.zeros(32)
    vel[0] = 2.0
    dt = 0.1 / int(np.ceil(0.1 / 0.005))
    ref_u, _ = naive_hertz_verlet(b, 0.0, vel, dt, step)
    def delta(u):
        return contacts.hertz_overlap(contacts.hertz_stiffness(b)) - np.diff(
            np.concatenate(([0.0], u, [0.0])))
    assert np.all(delta(ref_u[-2]) > 0)
    assert delta(ref_u[-1])[contact] == pytest.approx(overlap, rel=1e-8)
    assert overlap <= 0


def test_allow_opening_runs_and_conserves_energy():
    b = masses(32, 0.2, 9)
    t = np.arange(0, 10.0001, 0.1)
    ds = hertz_impulse(b, 2.0, t, dt=0.001, allow_opening=True)
    assert ds.attrs["opened"] == 1 and ds.attrs["allow_opening"] == 1
    assert np.isfinite(ds.u.values).all() and 0 < float(ds.opening_time) < 1.0
    assert ds.attrs["energy_drift"] < 1e-4
    quiet = hertz_impulse(b, 0.01, t, dt=0.01)
    assert quiet.attrs["opened"] == 0 and np.isnan(float(quiet.opening_time))


def test_opening_in_batch_names_realization():
    b = masses(32, 0.2, 10, r=3)
    t = np.arange(0, 5.0001, 0.1)
    with pytest.raises(ContactOpenedError, match=r"^realization \d: contact between particles"):
        hertz_impulse(b, 2.0, t, dt=0.005)
    steps = []
    for r in range(3):                                     # the earliest opening is reported
        with pytest.raises(ContactOpenedError) as single:
            hertz_impulse(b[r], 2.0, t, dt=0.005)
        assert str(single.value).startswith("contact between")
        steps.append(single.value.step)
    with pytest.raises(ContactOpenedError) as batch:
        hertz_impulse(b, 2.0, t, dt=0.005)
    assert batch.value.realization == int(np.argmin(steps)) and batch.value.step == min(steps)


# (e) batches and threads ---------------------------------------------------------------------


def test_batch_bit_identical_to_single_runs_and_threads():
    b = masses(40, 0.35, 11, r=5)
    t = np.arange(0, 20.0001, 0.25)
    kw = dict(dt=0.01, particles=[1, 7, 40])
    batch = hertz_impulse(b, 0.05, t, **kw)
    assert batch.u.dims == ("realization", "particle", "time")
    for r in range(5):
        single = hertz_impulse(b[r], 0.05, t, **kw)
        assert np.array_equal(batch.u.values[r], single.u.values)
        assert np.array_equal(batch.v.values[r], single.v.values)
        assert np.array_equal(batch.energy.values[r], single.energy.values)
    one = hertz_impulse(b, 0.05, t, workers=1, **kw)
    two = hertz_impulse(b, 0.05, t, workers=2, **kw)
    assert np.array_equal(one.u.values, two.u.values) and np.array_equal(one.v.values,
                                                                         two.v.values)
    assert np.array_equal(one.u.values, batch.u.values)



def _whole_chain_verlet(b, u0, v0, dt, n_steps, n_sub, form="B7"):
    """Twin of ``_verlet_kernel`` for one chain with every pass over the whole chain (the
    production passes stop where the chain is still at rest): the same kernel functions, called
    step by step from Python."""
    from granwave_core.chain import integrate as I

    kap = contacts.hertz_stiffness(b, form)
    dlt = contacts.hertz_overlap(kap)
    sq = np.sqrt(dlt)
    fs = kap * dlt * sq
    hb = 0.5 * dt / b
    u, v, g = u0.astype(float).copy(), v0.astype(float).copy(), np.empty(b.size + 1)
    I._force_pass(u, kap, dlt, fs, g)
    us, vs, es = [u.copy()], [v.copy()], [I._wave_energy(b, u, v, kap, dlt, sq)]
    for _ in range(n_steps // n_sub):
        for s in range(n_sub):
            I._kick_drift_force(u, v, g, hb, kap, dlt, fs, dt, 0.0 if s == 0 else 1.0, b.size)
        I._half_kick(v, g, hb)
        us.append(u.copy())
        vs.append(v.copy())
        es.append(I._wave_energy(b, u, v, kap, dlt, sq))
    return np.array(us).T, np.array(vs).T, np.array(es)


@pytest.mark.parametrize("case", ["impulse", "reaches_far_wall", "moving_middle", "at_rest"])
def test_front_tracking_bit_identical_to_whole_chain_passes(case):
    """The pass stops where the chain is exactly at rest (ahead of an impulse's front); every
    recorded state and energy is bit-identical to passes over the whole chain: the impulse on
    particle 1 (front inside the chain), the same run long enough to reflect from the far wall,
    an initial velocity in the middle of the chain (at rest on both sides) and a chain at rest."""
    n = 60
    b = masses(n, 0.35, 21)
    u0, v0 = np.zeros(n), np.zeros(n)
    dt, n_sub, n_steps = 1.0 / 64, 16, 16 * 40
    if case == "impulse":
        v0[0] = 0.05
    elif case == "reaches_far_wall":
        v0[0], n_steps = 0.05, 16 * 400  # t = 100, past the reflection
    elif case == "moving_middle":
        v0[25:30] = 0.02 * np.arange(1, 6)
    res = hertz_verlet(b, u0, v0, dt, n_steps, n_sub)
    u, v, e = _whole_chain_verlet(b, u0, v0, dt, n_steps, n_sub)
    assert np.array_equal(res.u, u) and np.array_equal(res.v, v)
    assert np.array_equal(res.energy, e)
    if case == "reaches_far_wall":
        assert np.abs(u[-1]).max() > 1e-3  # the front did reach particle N
    if case == "at_rest":
        assert not np.any(u) and not np.any(v)
    else:
        assert np.abs(u[:, -1]).max() > 0

# (f) bad inputs -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(t=[0.0, 0.1, 0.25, 0.3]), r"t must be a uniform grid \(expected t\[2\] = 0\.2"),
        (dict(t=[0.1, 0.2, 0.3]), r"t must start at 0, got t\[0\] = 0\.1"),
        (dict(t=[0.0, 0.2, 0.1]), r"t must be strictly increasing"),
        (dict(dt=0.0), r"dt must be > 0.0, got 0\.0"),
        (dict(dt=-0.01), r"dt must be > 0.0, got -0\.01"),
        (dict(dt=np.nan), r"dt must be finite"),
        (dict(v0=np.inf), r"v0 must be finite, got inf"),
        (dict(masses=-np.ones(8)), r"masses must be > 0 everywhere, got (np\.float64\()?-1\.0"),
        (dict(masses=np.array([1.0, np.nan, 1.0])), r"masses must be finite"),
        (dict(masses=np.ones((2, 2, 2))), r"masses must be a 1-D \(N,\) or 2-D"),
        (dict(dt=0.5), r"dt = 0\.5 is unstable for these masses: need dt < 0\.2"),
        (dict(source=9), r"source must lie in 1\.\.8"),
        (dict(particles=[0, 3]), r"particles must lie in 1\.\.8|record must lie in 1\.\.8"),
        (dict(form="hertz"), r"form must be one of"),
        (dict(workers=0), r"workers must be an integer >= 1, got 0"),
        (dict(workers=10**6), r"workers must be <= \d+"),
    ],
)
def test_bad_inputs(kwargs, match):
    args = dict(masses=np.ones(8), v0=0.01, t=np.arange(0, 2.0001, 0.5), dt=0.01)
    args.update(kwargs)
    m, v0, t = args.pop("masses"), args.pop("v0"), args.pop("t")
    with pytest.raises(ValueError, match=match):
        hertz_impulse(m, v0, t, **args)


def test_unsafe_dt_override_and_stable_dt():
    b = np.ones(8)
    dt_max = max_stable_dt(b)
    assert dt_max == pytest.approx(0.5 / np.sqrt(6.0))    # omega_bound^2 = 2 (1.5 + 1.5) / 1
    hertz_impulse(b, 0.01, [0.0, dt_max], dt=dt_max)
    with pytest.raises(ValueError, match="unstable"):
        hertz_impulse(b, 0.01, [0.0, 1.01 * dt_max], dt=1.01 * dt_max)
    hertz_impulse(b, 0.01, [0.0, 1.01 * dt_max], dt=1.01 * dt_max, unsafe_dt=True)


def test_hertz_verlet_bad_inputs():
    b = np.ones(8)
    with pytest.raises(ValueError, match=r"n_steps must be a multiple of n_sub = 3, got 10"):
        hertz_verlet(b, 0.0, 0.0, 0.01, 10, 3)
    with pytest.raises(ValueError, match=r"u0 must have shape \(8,\)"):
        hertz_verlet(b, np.zeros(5), 0.0, 0.01, 10, 1)
    with pytest.raises(ValueError, match=r"v0 must be finite"):
        hertz_verlet(b, 0.0, np.full(8, np.nan), 0.01, 10, 1)


# (g) static equilibrium ----------------------------------------------------------------------


@pytest.mark.parametrize("form", ["B7", "3.6"])
def test_static_equilibrium_is_exact(form):
    b = masses(64, 0.5, 12, r=2)
    ds = hertz_impulse(b, 0.0, np.arange(0, 50.0001, 0.5), dt=0.01, form=form)
    assert np.all(ds.u.values == 0.0) and np.all(ds.v.values == 0.0)
    assert np.all(ds.energy.values == 0.0) and ds.attrs["energy_drift"] == 0.0
    # the naive twin (no static-force subtraction) stays at rounding level
    ref_u, _ = naive_hertz_verlet(b[0], 0.0, 0.0, 0.01, 5000, form=form)
    assert np.max(np.abs(ref_u)) < 1e-9


def test_small_amplitude_matches_modes_impulse_response():
    """Cross-check with the eigenmode module's linearized Hertz chain (Eq 3.10, exact b_n)."""
    from granwave_core.chain.modes import impulse_response

    b = masses(32, 0.2, 13)
    t = np.arange(0, 30.0001, 0.25)
    lin = impulse_response(b, 1e-4, t, source=2, particles=[1, 10, 32], stiffness="hertz")
    ds = hertz_impulse(b, 1e-4, t, dt=0.002, source=2, particles=[1, 10, 32])
    err = np.max(np.abs(ds.u.values - lin.u.values)) / np.max(np.abs(lin.u.values))
    assert err < 2e-3, err


@pytest.mark.parametrize("form", ["B7", "3.6"])
def test_contact_forces_static_state_and_hertz_law(form):
    """Eq 3.1 with fixed walls: u = 0 is the static state (force 1 on every contact, Eq B.8);
    a displacement field gives kappa max(delta, 0)^(3/2) with delta = Delta - (u_{c+1} - u_c),
    and the batch form (trailing time axis) equals the per-column one."""
    m = np.array([1.6, 0.1, 1.6, 0.1, 1.6, 0.1])
    f, ratio = contacts.contact_forces(m, np.zeros((6, 3)), form)
    assert f.shape == ratio.shape == (7, 3)
    np.testing.assert_allclose(f, 1.0, rtol=1e-14)
    assert np.all(ratio == 1.0)
    u = np.array([0.1, -0.05, 2.0, 0.0, -0.3, 0.05])
    kappa = contacts.hertz_stiffness(m, form)
    delta0 = contacts.hertz_overlap(kappa)
    delta = delta0 - np.diff(np.concatenate([[0.0], u, [0.0]]))
    f1, r1 = contacts.contact_forces(m, u, form)
    expect = [k * contacts.hertz_force(d) for k, d in zip(kappa, delta)]
    np.testing.assert_allclose(f1, expect, rtol=1e-14)
    np.testing.assert_allclose(r1, delta / delta0, rtol=1e-14)
    assert (delta <= 0).sum() == 1 and f1[delta <= 0] == 0   # the open contact carries 0
    both = contacts.contact_forces(m, np.stack([u, 0.5 * u], axis=1), form)[0]
    np.testing.assert_array_equal(both[:, 0], f1)
    np.testing.assert_array_equal(both[:, 1], contacts.contact_forces(m, 0.5 * u, form)[0])
    with pytest.raises(ValueError, match="u must have N = 6 rows"):
        contacts.contact_forces(m, np.zeros(5))
