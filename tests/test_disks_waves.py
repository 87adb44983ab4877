"""Standing waves, Chebyshev VAFs and spectra, Verlet check, Eq. 4.3 fits (disks.waves)."""

import importlib.util

import numpy as np
import pytest
import scipy.sparse as sp

from granwave_core.disks.spectral import mass_normalized, spectral_bounds
from granwave_core.disks.waves import (
    average_responses,
    chebyshev_moments,
    fit_damped_cosine,
    mass_weight,
    mode_response,
    moments_for_time,
    response_from_moments,
    spectrum_chebyshev,
    standing_wave,
    vaf_chebyshev,
    vaf_verlet,
)

# --- synthetic systems -----------------------------------------------------------------------


def square_lattice(L, k_rot=0.5, onsite=1.0):
    """Square lattice (spacing 1, unit masses, d = 1 so I = 1/8), DOFs (x, y, theta) per site.

    x couples to x along x-bonds, y to y along y-bonds (central unit springs), theta to its four
    neighbours by springs k_rot plus an on-site spring. Exact plane waves:
    L mode omega = 2 sin(k / 2); TR mode omega = 0; RT mode omega^2 = 8 (onsite + 4 k_rot
    sin^2(k / 2)).
    """
    n = L * L
    idx = np.arange(n).reshape(L, L)  # idx[iy, ix]
    pos = np.stack(np.meshgrid(np.arange(L) + 0.5, np.arange(L) + 0.5), axis=-1).reshape(-1, 2)
    rows, cols, vals = [], [], []

    def spring(i, j, k):
        rows.extend([i, j, i, j])
        cols.extend([j, i, i, j])
        vals.extend([-k, -k, k, k])

    ex = np.roll(idx, -1, axis=1).ravel()  # neighbour in +x
    ey = np.roll(idx, -1, axis=0).ravel()  # neighbour in +y
    i = idx.ravel()
    ones = np.ones(n)
    spring(3 * i, 3 * ex, ones)
    spring(3 * i + 1, 3 * ey + 1, ones)
    spring(3 * i + 2, 3 * ex + 2, k_rot * ones)
    spring(3 * i + 2, 3 * ey + 2, k_rot * ones)
    rows.append(3 * i + 2)
    cols.append(3 * i + 2)
    vals.append(onsite * ones)
    D = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(3 * n, 3 * n))
    mass = np.tile([1.0, 1.0, 1.0 / 8.0], n)
    return D, mass, pos, np.ones(n), float(L)


def random_psd(n, seed, shift=0.0):
    """Random sparse symmetric PSD matrix: weighted graph Laplacian (+ shift I)."""
    rng = np.random.default_rng(seed)
    i = rng.integers(0, n, 6 * n)
    j = rng.integers(0, n, 6 * n)
    w = rng.uniform(0.1, 1.0, 6 * n) * (i != j)
    W = sp.csr_matrix((w, (i, j)), shape=(n, n))
    W = W + W.T
    Lap = sp.diags(np.asarray(W.sum(axis=1)).ravel()) - W
    return sp.csr_matrix(Lap + shift * sp.eye(n))


def exact_vaf(A, w0, P, t):
    """Slow twin: cos(sqrt(A) t) by dense diagonalisation."""
    lam, U = np.linalg.eigh(A.toarray())
    om = np.sqrt(np.maximum(lam, 0))
    wq = U.T @ w0
    pq = U.T @ P  # (n, q)
    g0 = P.T @ w0
    weights = (pq * wq[:, None]) @ g0
    return np.cos(np.multiply.outer(t, om)) @ weights / np.sum(g0 ** 2)


# --- analytic plane waves --------------------------------------------------------------------


@pytest.mark.parametrize("direction", ["x", "y"])
@pytest.mark.parametrize("n_k", [1, 3])
def test_square_lattice_modes_are_exact(direction, n_k):
    D, mass, pos, diam, L = square_lattice(12)
    A = mass_normalized(D, mass)
    t = np.linspace(0, 40, 401)
    k = 2 * np.pi * n_k / L
    for mode, omega in [("L", 2 * np.sin(k / 2)), ("TR", 0.0),
                        ("RT", np.sqrt(8 * (1 + 4 * 0.5 * np.sin(k / 2) ** 2)))]:
        wave = standing_wave(pos, diam, L, mode, direction, n_k)
        w0, P = mass_weight(wave.v0, wave.obs, mass)
        C = vaf_chebyshev(A, w0, P, t)
        np.testing.assert_allclose(C, np.cos(omega * t), atol=1e-10, err_msg=mode)


def test_mode_response_averages_both_directions():
    D, mass, pos, diam, L = square_lattice(10)
    A = mass_normalized(D, mass)
    t = np.linspace(0, 20, 201)
    r = mode_response(A, mass, pos, diam, L, "L", 2, t=t)
    np.testing.assert_allclose(r.C, np.cos(2 * np.sin(np.pi * 2 / 10) * t), atol=1e-10)
    # numerator and denominator are sums over the two rows of Table 4.1
    rx = mode_response(A, mass, pos, diam, L, "L", 2, t=t, directions=("x",))
    ry = mode_response(A, mass, pos, diam, L, "L", 2, t=t, directions=("y",))
    assert r.den == pytest.approx(rx.den + ry.den)
    np.testing.assert_allclose(r.num, rx.num + ry.num, atol=1e-12)
    avg = average_responses([rx, ry])
    assert avg.den == rx.den + ry.den
    np.testing.assert_array_equal(avg.num, rx.num + ry.num)
    np.testing.assert_allclose(avg.C, r.C, atol=1e-12)


def test_average_responses_of_one_recurrence_columns():
    """The chapter's use: each direction's column of one blocked recurrence on its own, then
    the thesis's < > (num, spec, den summed) equals evaluating both columns together."""
    D, mass, pos, diam, L = square_lattice(8, k_rot=0.3)
    A = mass_normalized(D, mass)
    b = spectral_bounds(A)
    waves = [standing_wave(pos, diam, L, "RT", d, 1) for d in ("x", "y")]
    w0, P = mass_weight(np.stack([w.v0 for w in waves], 1), np.stack([w.obs for w in waves], 1),
                        mass)
    mu = chebyshev_moments(A, w0, P, 256, bounds=b)
    t, om = np.linspace(0, 10, 101), np.linspace(0, 4, 81)
    both = response_from_moments(mu, b, t=t, omega=om)
    avg = average_responses([response_from_moments(mu[:, [c]], b, t=t, omega=om)
                             for c in (0, 1)])
    np.testing.assert_allclose(avg.C, both.C, atol=1e-12)
    np.testing.assert_allclose(avg.S, both.S, atol=1e-12)
    assert avg.n_moments == 256 and avg.t is t and avg.omega is om
    with pytest.raises(ValueError, match="non-empty sequence of WaveResponse"):
        average_responses([])


def test_standing_wave_table_4_1():
    rng = np.random.default_rng(0)
    pos = rng.uniform(0, 10, (20, 2))
    diam = np.ones(20)
    for mode, direction, dof in [("L", "x", 0), ("L", "y", 1), ("TR", "x", 1), ("TR", "y", 0),
                                 ("RT", "x", 2), ("RT", "y", 2)]:
        w = standing_wave(pos, diam, 10.0, mode, direction, 2)
        axis = 0 if direction == "x" else 1
        kr = 2 * np.pi * 2 / 10 * pos[:, axis]
        np.testing.assert_allclose(w.v0[dof::3], 1e-3 * np.sin(kr))
        assert np.count_nonzero(w.v0) == np.count_nonzero(w.v0[dof::3])
        np.testing.assert_allclose(w.obs[dof::3, 0] - 1j * w.obs[dof::3, 1], np.exp(1j * kr))
    keep = np.array([0, 3, 7])
    w = standing_wave(pos, diam, 10.0, "L", "x", 1, keep=keep)
    assert w.v0.shape == (9,) and w.obs.shape == (9, 2)
    np.testing.assert_allclose(w.v0[0::3], 1e-3 * np.sin(2 * np.pi / 10 * pos[keep, 0]))


# --- Chebyshev against the dense twin; convergence; Verlet ------------------------------------


def test_chebyshev_moments_match_dense_recurrence():
    A = random_psd(60, 1)
    b = spectral_bounds(A)
    rng = np.random.default_rng(2)
    w0, P = rng.standard_normal(60), rng.standard_normal((60, 3))
    mu = chebyshev_moments(A, w0, P, 12, bounds=b)
    X = (A.toarray() - b.b * np.eye(60)) / b.a
    t0, t1 = w0, X @ w0
    ref = [P.T @ t0, P.T @ t1]
    for _ in range(10):
        t0, t1 = t1, 2 * X @ t1 - t0
        ref.append(P.T @ t1)
    np.testing.assert_allclose(mu[:, 0, :], np.array(ref), rtol=1e-10, atol=1e-10)


def _structured_obs(n, m, seed):
    """Observation vectors living on one DOF kind each (x, y or theta rows), as Table 4.1's, plus
    a dense column and an all-zero one: several column groups of :func:`chebyshev_moments`."""
    rng = np.random.default_rng(seed)
    P = np.zeros((n, m, 2))
    for c in range(m - 2):
        P[c % 3::3, c] = rng.standard_normal((len(range(c % 3, n, 3)), 2))
    P[:, m - 2] = rng.standard_normal((n, 2))
    return rng.standard_normal((n, m)), P


@pytest.mark.parametrize("system", ["random", "lattice", "packing", "packing_rho0"])
def test_chebyshev_moments_bit_identical_to_plain_recurrence(system):
    """The stored layout (reverse Cuthill-McKee rows, 3 x 3 block kernel, column groups projected
    on their non-zero rows) reorders memory, not arithmetic: bit-identical to the naive twin."""
    from granwave_core.disks import waves
    from granwave_core.disks.spectral import _cheb_step, _cheb_step_blocks3
    from tests.naive_disks import plain_chebyshev_moments

    if system == "random":
        A, kernel = random_psd(90, 11), _cheb_step
    elif system == "lattice":
        D, mass, *_ = square_lattice(6)
        A, kernel = mass_normalized(D, mass), _cheb_step  # x, y, theta blocks are not full
    else:
        from granwave_core.disks.dynmat import dynamical_matrix
        from granwave_core.disks.packing import make_packing

        dm = dynamical_matrix(make_packing(48, phi=0.9, seed=3), 0.0 if system == "packing_rho0"
                              else 0.7)
        A = mass_normalized(dm.D, dm.mass)
        kernel = _cheb_step if system == "packing_rho0" else _cheb_step_blocks3
    assert waves._stored_layout(A)[1] is kernel  # the path this case is meant to exercise
    w0, P = _structured_obs(A.shape[0], 8, 12)
    b = spectral_bounds(A)
    mu = chebyshev_moments(A, w0, P, 9, bounds=b)
    ref = plain_chebyshev_moments(A, w0, P, 9, b)
    assert np.array_equal(mu, ref)
    assert np.abs(ref).max() > 0 and np.all(ref[:, 7] == 0)  # the all-zero column stays zero
    # the twin can tell: one rounding-level change to A is visible in the bits
    A2 = A.copy()
    A2.data[0] = np.nextafter(A2.data[0], np.inf)
    A2.data[A2.indices.size - 1] = np.nextafter(A2.data[-1], np.inf)
    assert not np.array_equal(chebyshev_moments(A2, w0, P, 9, bounds=b), mu)


def test_vaf_chebyshev_matches_dense_and_is_converged():
    A = random_psd(300, 3)
    rng = np.random.default_rng(4)
    w0, P = rng.standard_normal(300), rng.standard_normal((300, 2))
    t = np.linspace(0, 200, 2001)
    b = spectral_bounds(A)
    r = vaf_chebyshev(A, w0, P, t, bounds=b, return_parts=True)
    assert r.n_moments == moments_for_time(200, b)
    np.testing.assert_allclose(r.C, exact_vaf(A, w0, P, t), atol=1e-10)
    more = vaf_chebyshev(A, w0, P, t, bounds=b, n_moments=r.n_moments + 100)
    np.testing.assert_allclose(more, r.C, atol=1e-11)
    # too few moments is visibly wrong at late times (the test can fail)
    few = vaf_chebyshev(A, w0, P, t, bounds=b, n_moments=r.n_moments // 2)
    assert np.abs(few - r.C)[t > 150].max() > 1e-2


def test_verlet_converges_as_dt_squared():
    A = random_psd(200, 5)
    rng = np.random.default_rng(6)
    w0, P = rng.standard_normal(200), rng.standard_normal((200, 2))
    t = np.linspace(0, 50, 101)
    ref = vaf_chebyshev(A, w0, P, t)
    e1 = np.abs(vaf_verlet(A, w0, P, t, 0.02) - ref).max()
    e2 = np.abs(vaf_verlet(A, w0, P, t, 0.01) - ref).max()
    assert e1 < 0.2
    assert 3.3 < e1 / e2 < 4.7


def test_spectrum_normalised_and_fourier_pair():
    """int S d omega = 1 and int S(omega) cos(omega t) d omega = C(t) (Jackson width small)."""
    A = random_psd(400, 7, shift=0.3)  # no zero mode
    rng = np.random.default_rng(8)
    w0 = rng.standard_normal(400)
    P = np.stack([w0 + 0.3 * rng.standard_normal(400), rng.standard_normal(400)], axis=1)
    om = np.linspace(0, 6, 6001)
    b = spectral_bounds(A)
    assert np.sqrt(b.hi) < 6
    S = spectrum_chebyshev(A, w0, P, om, bounds=b, n_moments=2048)
    assert np.trapezoid(S, om) == pytest.approx(1.0, abs=2e-3)
    t = np.array([0.0, 0.5, 1.0, 2.0])
    C = vaf_chebyshev(A, w0, P, t, bounds=b)
    CS = np.trapezoid(S[None, :] * np.cos(np.multiply.outer(t, om)), om, axis=1)
    np.testing.assert_allclose(CS, C, atol=5e-3)


def test_deterministic():
    A = random_psd(500, 9)
    rng = np.random.default_rng(1)
    w0, P = rng.standard_normal(500), rng.standard_normal((500, 2))
    t = np.linspace(0, 30, 31)
    assert np.array_equal(vaf_chebyshev(A, w0, P, t), vaf_chebyshev(A, w0, P, t))


# --- Eq. 4.3 fit -------------------------------------------------------------------------------


def test_fit_exact_recovery():
    t = np.linspace(0, 100, 2001)
    f = fit_damped_cosine(t, np.exp(-0.04 * t) * np.cos(1.7 * t))
    assert f.omega == pytest.approx(1.7, rel=1e-8)
    assert f.gamma == pytest.approx(0.04, rel=1e-6)
    assert f.rms < 1e-8
    assert f.t_window == pytest.approx(3 / 0.04, rel=1e-6)  # envelope down to e^-3


def test_fit_min_periods_window_and_noise():
    rng = np.random.default_rng(3)
    t = np.linspace(0, 60, 1201)
    C = np.exp(-0.8 * t) * np.cos(2.0 * t)
    f = fit_damped_cosine(t, C + 0.01 * rng.standard_normal(t.size))
    assert f.t_window == pytest.approx(3 * 2 * np.pi / 2.0, rel=1e-3)  # >= 3 periods
    assert f.omega == pytest.approx(2.0, rel=0.02)
    assert f.gamma == pytest.approx(0.8, rel=0.05)
    assert 0.007 < f.rms < 0.013
    assert abs(f.omega - 2.0) < 4 * f.se_omega + 1e-3


def test_fit_flags_two_branches():
    t = np.linspace(0, 100, 2001)
    C = 0.5 * np.exp(-0.05 * t) * (np.cos(1.0 * t) + np.cos(3.1 * t))
    good = fit_damped_cosine(t, np.exp(-0.05 * t) * np.cos(t))
    bad = fit_damped_cosine(t, C)
    assert bad.rms > 0.05 > 1e3 * good.rms


def test_fit_bad_input():
    t = np.linspace(0, 10, 100)
    with pytest.raises(ValueError, match="strictly increasing"):
        fit_damped_cosine(t[::-1], np.cos(t))
    with pytest.raises(ValueError, match="length of t"):
        fit_damped_cosine(t, np.cos(t[:-1]))
    with pytest.raises(ValueError, match="finite"):
        fit_damped_cosine(t, np.full(100, np.nan))
    with pytest.raises(ValueError, match="zero crossing"):
        fit_damped_cosine(t, np.exp(-t))
    with pytest.raises(ValueError, match="at least 8"):
        fit_damped_cosine(t[:5], np.cos(t[:5]))


# --- bad input of the wave functions ---------------------------------------------------------


def test_wave_bad_input():
    D, mass, pos, diam, L = square_lattice(4)
    A = mass_normalized(D, mass)
    with pytest.raises(ValueError, match="mode must be one of"):
        standing_wave(pos, diam, L, "T", "x", 1)
    with pytest.raises(ValueError, match="direction must be one of"):
        standing_wave(pos, diam, L, "L", "z", 1)
    with pytest.raises(ValueError, match=r"n_k must be in 1\.\.4"):
        standing_wave(pos, diam, L, "L", "x", 5)
    with pytest.raises(ValueError, match="n_k must be an integer >= 1"):
        standing_wave(pos, diam, L, "L", "x", 0)
    w = standing_wave(pos, diam, L, "L", "x", 1)
    w0, P = mass_weight(w.v0, w.obs, mass)
    with pytest.raises(ValueError, match="must have 48 rows"):
        vaf_chebyshev(A, w0[:-3], P[:-3], [0, 1])
    with pytest.raises(ValueError, match="strictly increasing"):
        vaf_chebyshev(A, w0, P, [0, 2, 1])
    with pytest.raises(ValueError, match="finite"):
        vaf_chebyshev(A, np.full_like(w0, np.inf), P, [0, 1])
    with pytest.raises(ValueError, match="square"):
        vaf_chebyshev(sp.csr_matrix(np.ones((48, 47))), w0, P, [0, 1])
    with pytest.raises(ValueError, match="symmetric"):
        vaf_chebyshev(sp.csr_matrix(np.triu(np.ones((48, 48)))), w0, P, [0, 1])
    with pytest.raises(ValueError, match="multiples of dt"):
        vaf_verlet(A, w0, P, [0, 0.015], 0.01)
    with pytest.raises(ValueError, match="orthogonal"):
        vaf_chebyshev(A, w0, np.zeros_like(P), [0, 1])
    with pytest.raises(ValueError, match="spectrum of A"):
        vaf_chebyshev(A, w0, P, [0, 1], bounds=(0.0, 1.0), n_moments=64)


# --- integration: a real packing (H1's modules) -------------------------------------------------

_HAVE_DYNMAT = importlib.util.find_spec("granwave_core.disks.dynmat") is not None


@pytest.mark.skipif(not _HAVE_DYNMAT, reason="granwave_core.disks.dynmat not written yet")
def test_real_packing_kpm_and_vaf():
    from granwave_core.disks.dynmat import dynamical_matrix
    from granwave_core.disks.packing import make_packing
    from granwave_core.disks.spectral import vdos

    pk = make_packing(128, phi=0.9, seed=1)
    dm = dynamical_matrix(pk, 1.0)
    A = mass_normalized(dm.D, dm.mass)
    edges = np.arange(0, 7.01, 0.25)
    gd = vdos(A, edges, method="dense", n_zero=dm.n_zero)
    gk = vdos(A, edges, n_moments=256, n_vectors=32, rng=0, n_zero=dm.n_zero)
    assert np.abs(gk - gd).sum() * 0.25 < 0.15
    t = np.linspace(0, 30, 301)
    wave = standing_wave(pk.pos, pk.diam, pk.box, "L", "x", 1, keep=dm.keep)
    w0, P = mass_weight(wave.v0, wave.obs, dm.mass)
    C = vaf_chebyshev(A, w0, P, t)
    np.testing.assert_allclose(C, exact_vaf(A, w0, P, t), atol=1e-9)
    assert C[0] == pytest.approx(1.0)
