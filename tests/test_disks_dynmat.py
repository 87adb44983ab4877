"""Tests of the sparse dynamical matrix (granwave_core.disks.dynmat, thesis Eqs 4.1-4.2)."""

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp

from granwave_core.disks import DynMat, Packing, dynamical_matrix, make_packing
from naive_disks import naive_contacts, naive_dynmat, pair_energy_total

ZERO = 1e-8


@pytest.fixture(scope="module")
def pk():
    return make_packing(32, phi=0.9, seed=1)


@pytest.fixture(scope="module")
def pk_big():
    p = make_packing(128, phi=0.9, seed=6)
    assert p.rattlers.sum() == 1          # exercises the rattler removal
    return p


def fd_hessian(packing, rho, h=1e-4):
    """Central finite-difference Hessian of the total pair energy over (x, y, theta)."""
    n = packing.n
    pairs = [(i, j) for i, j, *_ in naive_contacts(packing.pos, packing.diam, packing.box)]
    nd = 3 * n

    def e(v):
        return pair_energy_total(packing, v.reshape(n, 3), rho, pairs=pairs)

    hess = np.zeros((nd, nd))
    eye = np.eye(nd) * h
    for a in range(nd):
        for b in range(a, nd):
            val = (e(eye[a] + eye[b]) - e(eye[a] - eye[b]) - e(-eye[a] + eye[b])
                   + e(-eye[a] - eye[b])) / (4 * h * h)
            hess[a, b] = hess[b, a] = val
    return hess


def test_u_perp_is_contact_point_displacement():
    # thesis u_perp = u_ij - (u_ij.n)n - theta_ij x n  ==  t [t.u_ij - (d_i th_i + d_j th_j)/2]
    rng = np.random.default_rng(0)
    for _ in range(5):
        n = rng.standard_normal(2)
        n /= np.linalg.norm(n)
        t = np.array([-n[1], n[0]])
        ui, uj = rng.standard_normal(2), rng.standard_normal(2)
        di, dj, thi, thj = *rng.uniform(0.5, 1.5, 2), *rng.standard_normal(2)
        uij = ui - uj
        theta = np.array([0.0, 0.0, 0.5 * (di * thi + dj * thj)])
        cross = np.cross(theta, np.array([n[0], n[1], 0.0]))[:2]
        thesis = uij - (uij @ n) * n - cross
        # contact point velocities: r_i - (d_i/2) n and r_j + (d_j/2) n, omega x arm
        ci = ui + np.cross([0, 0, thi], [*(-0.5 * di * n), 0])[:2]
        cj = uj + np.cross([0, 0, thj], [*(0.5 * dj * n), 0])[:2]
        rel = ci - cj
        assert np.allclose(thesis, t * (t @ uij - 0.5 * (di * thi + dj * thj)))
        assert np.allclose(thesis, rel - (rel @ n) * n)


@pytest.mark.parametrize("rho", [0.0, 0.7])
def test_matches_finite_difference_hessian(pk, rho):
    dm = dynamical_matrix(pk, rho, prestress=True, remove_rattlers=False)
    fd = fd_hessian(pk, rho)
    assert np.abs(dm.D.toarray() - fd).max() < 2e-6
    # without prestress the difference is exactly the normal-force term
    d0 = dynamical_matrix(pk, rho, prestress=False, remove_rattlers=False).D.toarray()
    assert np.abs(d0 - fd).max() > 1e-3


@pytest.mark.parametrize("prestress", [True, False])
@pytest.mark.parametrize("rotations", [True, False])
@pytest.mark.parametrize("remove_rattlers", [True, False])
def test_matches_dense_naive_twin(pk_big, prestress, rotations, remove_rattlers):
    for rho in (0.0, 0.3):
        dm = dynamical_matrix(pk_big, rho, prestress=prestress, rotations=rotations,
                              remove_rattlers=remove_rattlers)
        ref = naive_dynmat(pk_big, rho, prestress=prestress, rotations=rotations,
                           remove_rattlers=remove_rattlers)
        assert sp.isspmatrix_csr(dm.D) or isinstance(dm.D, sp.csr_array)
        assert np.allclose(dm.D.toarray(), ref, atol=1e-13)
        dof = 3 if rotations else 2
        assert dm.D.shape == (dof * dm.n, dof * dm.n) and dm.mass.size == dof * dm.n


def test_no_prestress_in_theta_blocks(pk_big):
    a = dynamical_matrix(pk_big, 0.5, prestress=True).D.toarray()
    b = dynamical_matrix(pk_big, 0.5, prestress=False).D.toarray()
    th = np.arange(a.shape[0]) % 3 == 2
    assert np.array_equal(a[th], b[th]) and np.array_equal(a[:, th], b[:, th])
    assert np.abs(a - b).max() > 1e-4


@pytest.mark.parametrize("prestress", [True, False])
def test_spectrum_psd_and_zero_modes(pk_big, prestress):
    assert pk_big.residual < 1e-6
    for rho, rotations in [(0.5, True), (2.0, True), (0.0, True), (0.0, False), (0.4, False)]:
        dm = dynamical_matrix(pk_big, rho, prestress=prestress, rotations=rotations)
        a = dm.mass_weighted().toarray()
        assert np.array_equal(a, a.T) and np.array_equal(dm.D.toarray(), dm.D.toarray().T)
        lam = np.linalg.eigvalsh(a)
        assert lam.min() > -ZERO
        assert int(np.sum(np.abs(lam) < ZERO)) == dm.n_zero
        expect = 2 + (dm.n if (rho == 0 and rotations) else 0)
        assert dm.n_zero == expect
        if rho == 0.5:        # mass weighting: eig(A) = eig(M^-1 D)
            lam2 = np.sort(np.linalg.eigvals(dm.D.toarray() / dm.mass[:, None]).real)
            assert np.allclose(lam, lam2, atol=1e-9)
    # with the rattler kept its floppy modes add to the count, which is then not predicted
    dm = dynamical_matrix(pk_big, 0.5, prestress=prestress, remove_rattlers=False)
    lam = np.linalg.eigvalsh(dm.mass_weighted().toarray())
    assert dm.n_zero is None and np.sum(np.abs(lam) < ZERO) > 2 and lam.min() > -ZERO


def test_translation_is_zero_mode(pk_big):
    for rotations in (True, False):
        dm = dynamical_matrix(pk_big, 1.3, rotations=rotations)
        dof = dm.dof
        for axis in (0, 1):
            u = np.zeros(dof * dm.n)
            u[axis::dof] = 1.0
            assert np.abs(dm.D @ u).max() < 1e-13
        # a uniform rotation of all disks is not a zero mode when rho > 0
        if rotations:
            u = np.zeros(dof * dm.n)
            u[2::3] = 1.0
            assert u @ (dm.D @ u) > 1e-2


def test_rattlers_removed(pk_big):
    dm = dynamical_matrix(pk_big, 0.2)
    assert np.array_equal(dm.keep, np.flatnonzero(~pk_big.rattlers))
    assert np.allclose(dm.mass[2::3], pk_big.diam[dm.keep] ** 2 / 8)
    assert np.all(dm.mass[0::3] == 1.0) and np.all(dm.mass[1::3] == 1.0)
    assert isinstance(dm, DynMat)


def test_bad_input(pk):
    for rho, match in [(-0.1, "rho must be >= 0.0, got -0.1"),
                       (np.inf, "rho must be finite, got inf"),
                       (np.nan, "rho must be finite"),
                       ([0.1, 0.2], "rho must be a real number")]:
        with pytest.raises(ValueError, match=match):
            dynamical_matrix(pk, rho)
    with pytest.raises(ValueError, match="packing must be a Packing, got dict"):
        dynamical_matrix({}, 0.1)
    with pytest.raises(ValueError, match=r"rattlers must have shape \(32,\), got \(31,\)"):
        dataclasses.replace(pk, rattlers=pk.rattlers[:-1])
    with pytest.raises(ValueError, match=r"pos must have shape \(32, 2\), got \(32, 3\)"):
        Packing(pos=np.zeros((32, 3)), diam=pk.diam, box=pk.box, phi=0.9, seed=0,
                pressure=0.0, z_mean=4.0, rattlers=pk.rattlers, residual=0.0, n_iter=0)


def test_unjammed_packing_refused():
    p = make_packing(32, phi=0.5, seed=0)          # below jamming: no contacts at all
    assert p.rattlers.all() and np.isnan(p.z_mean) and p.pressure == 0.0
    with pytest.raises(ValueError, match="must have >= 2 non-rattler disks, got 0"):
        dynamical_matrix(p, 0.1)
    dm = dynamical_matrix(p, 0.1, remove_rattlers=False)
    assert dm.D.nnz == 0 and dm.n_zero is None
