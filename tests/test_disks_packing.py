"""Tests of the FIRE disk packings (granwave_core.disks.packing, thesis Sect. 4.2)."""

import numpy as np
import pytest

from granwave_core.disks import (
    Packing,
    bidisperse_diameters,
    box_length,
    contacts,
    find_rattlers,
    fire_minimize,
    make_packing,
)
from granwave_core.disks import packing as P
from naive_disks import naive_contacts, naive_fire, naive_forces

N_SMALL = 48


@pytest.fixture(scope="module")
def small():
    return make_packing(N_SMALL, phi=0.9, seed=3)


def start(n, phi=0.9, seed=3):
    d = bidisperse_diameters(n)
    box = box_length(d, phi)
    x = np.random.default_rng(seed).uniform(0.0, box, (n, 2))
    return x, d, box


def test_diameters_and_box():
    d = bidisperse_diameters(10)
    assert np.allclose(d[:5], 2 / 2.4) and np.allclose(d[5:], 1.4 * 2 / 2.4)
    assert np.isclose(d.mean(), 1.0)
    assert np.isclose(d[5] / d[0], 1.4)
    box = box_length(d, 0.8)
    assert np.isclose(np.sum(np.pi * d**2 / 4) / box**2, 0.8)


def test_forces_match_all_pairs():
    x, d, box = start(64, phi=0.9)
    acc = P.overlap_forces(x, d, box)
    ref, e_ref = naive_forces(x, d, box)
    assert np.allclose(acc, ref, atol=1e-13)
    assert np.isclose(P.overlap_energy(x, d, box), e_ref, rtol=1e-13)
    assert abs(acc.sum(axis=0)).max() < 1e-12          # Newton's third law


def test_fire_trajectory_matches_naive_twin():
    x, d, box = start(N_SMALL)
    for steps in (1, 7, 60, 200):
        st = fire_minimize(x, d, box, max_iter=steps)
        xn, vn, an, _, it, conv = naive_fire(x, d, box, steps)
        assert st.n_iter == it == steps and not st.converged and not conv
        dx = st.pos - xn
        dx -= box * np.round(dx / box)
        assert abs(dx).max() < 1e-10
        assert np.allclose(st.vel, vn, atol=1e-10)
        assert np.allclose(st.acc, an, atol=1e-10)


def test_fire_final_state_matches_naive_twin(small):
    x, d, box = start(N_SMALL)
    xn, _, an, energies, it, conv = naive_fire(x, d, box, 100_000)
    assert conv and it == small.n_iter
    dx = small.pos - np.mod(xn, box)
    dx -= box * np.round(dx / box)
    assert abs(dx).max() < 1e-8
    # energy decreases: the relaxed state is the lowest energy met along the way
    assert energies[-1] < 0.05 * energies[0]
    assert energies[-1] <= energies.min() * (1 + 1e-9)
    assert np.all(energies[-100:] <= energies[-101] * (1 + 1e-9))


def test_equilibrium(small):
    acc, e = naive_forces(small.pos, small.diam, small.box)
    res = np.linalg.norm(acc, axis=1).max()
    assert res < 1e-6 and np.isclose(res, small.residual, rtol=1e-6)
    assert abs(acc.sum(axis=0)).max() < 1e-12
    assert np.all((small.pos >= 0) & (small.pos < small.box))
    # a local minimum: random small displacements raise the energy
    rng = np.random.default_rng(1)
    for _ in range(5):
        dx = 1e-4 * rng.standard_normal(small.pos.shape)
        dx -= dx.mean(axis=0)
        assert naive_forces(small.pos + dx, small.diam, small.box)[1] > e


def test_deterministic_and_seeded():
    a = make_packing(32, seed=5)
    b = make_packing(32, seed=5)
    c = make_packing(32, seed=6)
    assert np.array_equal(a.pos, b.pos) and a.n_iter == b.n_iter
    assert not np.allclose(a.pos, c.pos)


def test_contacts_match_double_loop(small):
    i, j, n, r, xi = small.contacts()
    ref = naive_contacts(small.pos, small.diam, small.box)
    assert [(a, b) for a, b, *_ in ref] == list(zip(i.tolist(), j.tolist()))
    assert np.all(i < j) and np.all(xi > 0)
    assert np.allclose(n, [c[2] for c in ref], atol=1e-14)
    assert np.allclose(r, [c[3] for c in ref], atol=1e-14)
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0)
    # n points from j to i (minimum image)
    dr = small.pos[i] - small.pos[j]
    dr -= small.box * np.round(dr / small.box)
    assert np.allclose(dr, n * r[:, None])
    # shifting everything by a lattice vector or wrapping does not change the list
    i2, j2, *_ = contacts(small.pos + small.box * np.array([1.0, -2.0]), small.diam, small.box)
    assert np.array_equal(i, i2) and np.array_equal(j, j2)


def test_diagnostics(small):
    i, j, n, r, xi = small.contacts()
    assert np.isclose(small.pressure, np.sum(xi * r) / (2 * small.box**2))
    ratt = small.rattlers
    live = ~(ratt[i] | ratt[j])
    z = np.bincount(i[live], minlength=small.n) + np.bincount(j[live], minlength=small.n)
    assert np.all(z[~ratt] >= 3)
    assert np.isclose(small.z_mean, z[~ratt].mean())
    assert small.z_mean > 4.0        # above isostaticity 2d = 4 at phi = 0.9
    assert small.pressure > 0 and small.n == N_SMALL


def test_find_rattlers_iterative():
    # a triangle 0-1-2 each with 2 contacts, plus 3 touching 0 only: all rattle
    assert find_rattlers(4, [0, 0, 1, 0], [1, 2, 2, 3]).all()
    # K4 (3 contacts each) with a pendant 4 on 0 and a free disk 5
    i = [0, 0, 0, 1, 1, 2, 0]
    j = [1, 2, 3, 2, 3, 3, 4]
    assert find_rattlers(6, i, j).tolist() == [False] * 4 + [True, True]
    # chain of removals: 5 hangs on 4 with 3 contacts only while 4 stays
    i = [0, 0, 0, 1, 1, 2, 4, 4, 4, 5, 5]
    j = [1, 2, 3, 2, 3, 3, 5, 6, 0, 6, 0]
    # 4: contacts 5, 6, 0 (3); 5: 4, 6, 0 (3); 6: 4, 5 (2) -> 6 goes, then 4 and 5 drop to 2
    assert find_rattlers(7, i, j).tolist() == [False] * 4 + [True] * 3


def test_progress_bar_runs():
    p = make_packing(16, seed=0, progress=True)
    assert p.residual < 1e-6


@pytest.mark.parametrize("kw, match", [
    (dict(n=32, phi=1.2), "phi must be < 1.0, got 1.2"),
    (dict(n=32, phi=0.0), "phi must be > 0.0, got 0.0"),
    (dict(n=33), "n must be even"),
    (dict(n=1), "n must be an integer >= 2, got 1"),
    (dict(n=8), "use more disks"),
    (dict(n=32, ratio=-1.0), "ratio must be > 0.0, got -1.0"),
    (dict(n=32, seed=-1), "seed must be an integer >= 0"),
    (dict(n=32, tol=0.0), "tol must be > 0.0"),
])
def test_bad_input(kw, match):
    with pytest.raises(ValueError, match=match):
        make_packing(**kw)


def test_bad_input_lowlevel():
    x, d, box = start(32)
    with pytest.raises(ValueError, match=r"pos must have shape \(32, 2\), got \(31, 2\)"):
        contacts(x[:-1], d, box)
    with pytest.raises(ValueError, match="box must be >= "):
        contacts(x, d, 1.5)
    with pytest.raises(ValueError, match="FIRE parameters must be among"):
        fire_minimize(x, d, box, dt=0.1)
    with pytest.raises(ValueError, match=r"pos must have shape \(32, 2\)"):
        Packing(pos=x[:3], diam=d, box=box, phi=0.9, seed=0, pressure=0.0, z_mean=4.0,
                rattlers=np.zeros(32, bool), residual=0.0, n_iter=0)


def test_high_phi_warns_and_nonconvergence_raises():
    with pytest.warns(UserWarning, match="phi = 0.97"):
        make_packing(32, phi=0.97, seed=0)
    with pytest.raises(RuntimeError, match="FIRE did not converge"):
        make_packing(32, seed=0, max_iter=10)
