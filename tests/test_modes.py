"""Eigenmode solution of the linear chain (granwave_core.chain.modes; Eqs 2.17-2.33, 3.11-3.25)."""

import numpy as np
import pytest
from scipy.special import jv

from granwave_core.chain import (
    cos_sin_table,
    eigenmodes,
    impulse_fields,
    impulse_response,
    modal_coefficients,
    ordered_chain_modes,
    sample_masses,
    standing_wave,
    synthesize,
)
from naive import (
    exact_cos_sin_fill,
    naive_eig_A,
    naive_eigenmodes,
    naive_impulse_full,
    naive_synthesize,
    stiffness_matrix,
    table_impulse_u,
)

T256 = np.linspace(0.0, 256.0, 8192)  # the thesis's output grid (dt = 256/8191 = 0.0312)


def same_up_to_sign(a, b, atol):
    sign = np.sign(np.sum(a * b, axis=0))
    np.testing.assert_allclose(a * sign, b, atol=atol)


# --- eigenmodes -----------------------------------------------------------------------------


@pytest.mark.parametrize("n", [1, 2, 7, 256])
def test_ordered_chain_closed_form(n):
    omega, S = eigenmodes(np.ones(n))
    w_ref, S_ref = ordered_chain_modes(n)
    np.testing.assert_allclose(omega, w_ref, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(omega, 2 * np.sin(np.arange(1, n + 1) * np.pi / (2 * (n + 1))),
                               rtol=1e-12)
    same_up_to_sign(S, S_ref, atol=1e-12)
    np.testing.assert_allclose(S, S_ref, atol=1e-12)  # same sign convention, too


def test_thesis_printed_ordered_eigenvalues_are_wrong():
    """Sect. 2.2.7 prints omega_j^2 = 2 sin^2(j pi / N): not the eigenvalues of Eq 2.36."""
    n = 256
    omega, _ = eigenmodes(np.ones(n))
    printed = np.sqrt(2) * np.abs(np.sin(np.arange(1, n + 1) * np.pi / n))
    assert omega.max() == pytest.approx(2.0, abs=1e-3)  # Eq 2.40 cut-off
    assert printed.max() == pytest.approx(np.sqrt(2.0), abs=1e-3)
    assert not np.allclose(np.sort(printed), omega, atol=1e-2)


@pytest.mark.parametrize("stiffness", ["unit", "hertz", "hertz-3.6"])
def test_m_orthonormal_and_vs_dense_generalized(stiffness):
    b = sample_masses(120, 0.5, rng=1)
    omega, S = eigenmodes(b, stiffness)
    np.testing.assert_allclose(S.T @ (b[:, None] * S), np.eye(b.size), atol=1e-12)
    assert np.all(np.diff(omega) > 0)
    w_ref, S_ref = naive_eigenmodes(b, stiffness)
    np.testing.assert_allclose(omega, w_ref, rtol=1e-11)
    same_up_to_sign(S, S_ref, atol=1e-9)
    # A s = omega^2 s (Eq 2.20)
    A = -stiffness_matrix(b, stiffness) / b[:, None]
    np.testing.assert_allclose(A @ S, S * omega**2, atol=1e-11)


def test_eigenmodes_vs_dense_eig_of_A():
    b = sample_masses(60, 0.35, "binary", rng=2)
    omega, S = eigenmodes(b)
    w_ref, S_ref = naive_eig_A(b)
    np.testing.assert_allclose(omega, w_ref, rtol=1e-10)
    same_up_to_sign(S, S_ref, atol=1e-8)


def test_sign_convention_deterministic():
    b = sample_masses(64, 0.35, rng=3)
    _, S = eigenmodes(b)
    a = np.abs(S)
    first = np.argmax(a >= (1 - 1e-8) * a.max(axis=0), axis=0)
    assert np.all(S[first, np.arange(64)] > 0)
    np.testing.assert_array_equal(S, eigenmodes(b.copy())[1])


def test_explicit_springs_match_unit():
    b = sample_masses(30, 0.2, rng=4)
    for x, y in zip(eigenmodes(b, np.ones(31)), eigenmodes(b)):
        np.testing.assert_array_equal(x, y)


# --- synthesis ------------------------------------------------------------------------------


def test_cos_sin_table_vs_numpy():
    omega = np.sort(np.random.default_rng(5).uniform(0.01, 3.0, 50))
    irregular = np.sort(np.random.default_rng(6).uniform(0, 9, 300))
    for t in (T256, np.linspace(-3.0, 10.0, 1001), irregular):
        C, S = cos_sin_table(omega, t)
        x = np.outer(omega, t)
        np.testing.assert_allclose(C, np.cos(x), atol=1e-12)
        np.testing.assert_allclose(S, np.sin(x), atol=1e-12)


def test_cos_sin_recurrence_as_accurate_as_exact_trig():
    """The rotation recurrences add at most 4e-14 to the error of exact trig per sample (the
    previous tables, tests/naive.py), which is dominated by the rounding of omega t itself;
    against a long-double reference, also over many re-seeds."""
    omega = np.sort(np.random.default_rng(5).uniform(0.005, 4.0, 64))
    for t in (T256, np.linspace(0.0, 4096.0, 2**17 + 1)):
        dt = (t[-1] - t[0]) / (t.size - 1)
        C, S = cos_sin_table(omega, t)
        x = np.outer(omega.astype(np.longdouble),
                     t[0] + np.arange(t.size, dtype=np.longdouble) * np.longdouble(dt))
        C_old, S_old = np.empty((64, t.size)), np.empty((64, t.size))
        exact_cos_sin_fill(omega, t[0], dt, 64, C_old, S_old)
        for new, old, exact in ((C, C_old, np.cos(x)), (S, S_old, np.sin(x))):
            assert np.max(np.abs(new - exact)) <= np.max(np.abs(old - exact)) + 4e-14


@pytest.mark.parametrize("xi", [0.0, 0.35, 0.8])
def test_impulse_fields_match_previous_synthesis(xi):
    """Issue 15: eigenvector rows only, recurrence tables and dropped negligible modes give the
    Chapter 2 traces within 1e-13 of each particle's peak of the previous synthesis (exact
    angle-addition tables, every mode), which tests/naive.py keeps."""
    b = sample_masses(256, xi, rng=11, scale=True)
    p = [1, 130, 157, 247, 256]
    u = impulse_fields(b, 0.05, T256, particles=p, velocity=False)[0]
    ref = table_impulse_u(b, 0.05, T256, p)
    assert np.all(np.max(np.abs(u - ref), axis=1) < 1e-13 * np.max(np.abs(ref), axis=1))


def test_dropped_modes_within_their_bound():
    """A strongly disordered chain: modes localized far from both the source and the recorded
    particle are left out, and u moves by less than the stated bound
    (1e-16 sum_j |a_pj| for every particle)."""
    b = sample_masses(256, 0.8, rng=12, scale=True)
    omega, S = eigenmodes(b)
    p = [40, 200]
    a = S[np.array(p) - 1] * (S[0] * b[0] * 0.05 / omega)
    size = np.abs(a)
    dropped = ~np.any(size > 1e-16 / 256 * size.sum(axis=1, keepdims=True), axis=0)
    assert dropped.sum() > 50                      # the test exercises the pruning
    t = np.linspace(0.0, 300.0, 3001)
    u = impulse_fields(b, 0.05, t, particles=p, velocity=False)[0]
    ref = naive_synthesize(omega, S, np.zeros(256), S[0] * b[0] * 0.05, t, p)[0]
    bound = 1e-16 * size.sum(axis=1) + 1e-14 * np.max(np.abs(ref), axis=1)  # + table rounding
    assert np.all(np.max(np.abs(u - ref), axis=1) < bound)


def test_synthesize_vs_naive():
    b = sample_masses(80, 0.35, rng=7)
    omega, S = eigenmodes(b)
    rng = np.random.default_rng(8)
    z0, w0 = modal_coefficients(b, S, u0=rng.normal(size=80), v0=rng.normal(size=80))
    t = np.linspace(0.0, 50.0, 2500)  # > one chunk, not a multiple of it
    p = [1, 17, 80]
    u, v = synthesize(omega, S, z0, w0, t, p)
    u_ref, v_ref = naive_synthesize(omega, S, z0, w0, t, p)
    np.testing.assert_allclose(u, u_ref, atol=1e-12)
    np.testing.assert_allclose(v, v_ref, atol=1e-12)
    u_only, none = synthesize(omega, S, z0, w0, t, p, velocity=False)
    assert none is None
    np.testing.assert_array_equal(u_only, u)
    # initial conditions are reproduced
    ua, va = synthesize(omega, S, z0, w0, np.array([0.0, 1.0]))
    np.testing.assert_allclose(ua[:, 0], S @ z0, atol=1e-12)
    np.testing.assert_allclose(va[:, 0], S @ w0, atol=1e-12)


def test_modal_coefficients_invert_S():
    b = sample_masses(40, 0.5, rng=9)
    _, S = eigenmodes(b)
    u0 = np.random.default_rng(1).normal(size=40)
    z0, w0 = modal_coefficients(b, S, u0=u0)
    np.testing.assert_allclose(S @ z0, u0, atol=1e-12)
    np.testing.assert_array_equal(w0, np.zeros(40))
    np.testing.assert_allclose(z0, np.linalg.solve(S, u0), atol=1e-10)


# --- impulse response -----------------------------------------------------------------------


def semi_infinite_impulse(p, t, v0):
    """Ordered semi-infinite chain, fixed wall at 0, impulse v0 on particle 1.

    Infinite-chain Green's function (velocity): v_n = J_{2n}(2t). Method of images for the
    fixed wall (antisymmetric): v_p = v0 [J_{2(p-1)}(2t) - J_{2(p+1)}(2t)], and with
    J_{m-1} - J_{m+1} = 2 J_m', u_p = v0 [J_{2p-1}(2t) + J_{2p+1}(2t)] = v0 (2p/t) J_{2p}(2t)."""
    p = np.asarray(p)[:, None]
    return (v0 * (jv(2 * p - 1, 2 * t) + jv(2 * p + 1, 2 * t)),
            v0 * (jv(2 * p - 2, 2 * t) - jv(2 * p + 2, 2 * t)))


def finite_chain_images(p, t, v0, n, m_max=3):
    """Exact ordered finite chain: images of the source at 1 + 2m(N+1) (+) and -1 + 2m(N+1) (-)."""
    p = np.asarray(p)[:, None]
    u = v = 0.0
    for m in range(-m_max, m_max + 1):
        q = p - 1 - 2 * m * (n + 1)
        u = u + jv(2 * q + 1, 2 * t) + jv(2 * q + 3, 2 * t)
        v = v + jv(2 * q, 2 * t) - jv(2 * q + 4, 2 * t)
    return v0 * u, v0 * v


def test_bessel_derivation_against_long_chain():
    """Check the closed form itself on a long chain (N = 2000) long before any reflection."""
    t = np.linspace(0.0, 150.0, 1501)
    p = [1, 2, 3, 10, 100]
    ds = impulse_response(np.ones(2000), 0.05, t, particles=p)
    u, v = semi_infinite_impulse(p, t, 0.05)
    np.testing.assert_allclose(ds.u.values, u, atol=1e-14)
    np.testing.assert_allclose(ds.v.values, v, atol=1e-14)
    # small-t limit u_1 ~ v0 t
    assert ds.u.sel(particle=1).values[1] == pytest.approx(0.05 * t[1], rel=5e-3)


def test_impulse_vs_bessel_before_reflection_n256():
    n, v0 = 256, 0.05
    p = np.array([1, 50, 130, 150, 200])
    ds = impulse_response(np.ones(n), v0, T256, particles=p)
    u, v = semi_infinite_impulse(p, T256, v0)
    for i, pp in enumerate(p):
        before = T256 < (2 * n + 1 - pp) - 40  # well before the far-wall reflection reaches p
        np.testing.assert_allclose(ds.u.values[i, before], u[i, before], atol=1e-13)
        np.testing.assert_allclose(ds.v.values[i, before], v[i, before], atol=1e-13)


def test_impulse_vs_image_sum_with_reflections():
    n, v0 = 256, 0.05
    t = np.linspace(0.0, 800.0, 3001)
    p = [1, 100, 256]
    ds = impulse_response(np.ones(n), v0, t, particles=p)
    u, v = finite_chain_images(p, t, v0, n)
    np.testing.assert_allclose(ds.u.values, u, atol=1e-13)
    np.testing.assert_allclose(ds.v.values, v, atol=1e-13)


def test_impulse_vs_naive_full_synthesis():
    b = sample_masses(64, 0.5, rng=10)
    t = np.linspace(0, 64, 700)
    ds = impulse_response(b, 0.05, t, source=3)
    u, v = naive_impulse_full(b, 0.05, t, source=3)
    np.testing.assert_allclose(ds.u.values, u, atol=1e-12)
    np.testing.assert_allclose(ds.v.values, v, atol=1e-12)
    assert ds.u.dims == ("particle", "time")
    np.testing.assert_array_equal(ds.particle.values, np.arange(1, 65))
    assert ds.attrs["source"] == 3 and ds.attrs["coefficients"] == "exact"


def test_chebyshev_fields_vs_image_sum_with_reflections():
    """method="chebyshev" (no eigen-decomposition) against the exact image sum of the ordered
    chain, through two far-wall reflections, source at the end and in the middle."""
    n, v0 = 256, 0.05
    t = np.array([0.0, 1.0, 100.0, 450.0, 800.0])
    u, v = impulse_fields(np.ones(n), v0, t, particles=[1, 100, 256], method="chebyshev")
    ue, ve = finite_chain_images([1, 100, 256], t, v0, n)
    np.testing.assert_allclose(u, ue, atol=1e-13)
    np.testing.assert_allclose(v, ve, atol=1e-13)
    assert np.all(u[:, 0] == 0) and v[0, 0] == pytest.approx(v0, abs=1e-15)


@pytest.mark.parametrize("coefficients", ["exact", "thesis"])
def test_chebyshev_fields_match_modes_disordered(coefficients):
    """A disordered Hertz chain (light masses: a wide spectrum, a long series) at the Fig 3.8
    kind of times: the Chebyshev expansion agrees with the eigenmode sum. Measured here: v to
    2e-13 of its peak, u to 1.3e-11 (shifting D by half its spectral width costs the slowest
    modes relative accuracy; at N = 2049, t = 750 against a float128 recurrence: u off by 2e-12
    absolute, 3e-10 of its peak, where the eigenmode sum is at 5e-14); asserted 1e-11, 1e-9."""
    b = sample_masses(301, 0.35, rng=4)
    t = np.array([0.0, 37.5, 250.0, 400.0])
    kw = dict(source=151, stiffness="hertz", coefficients=coefficients)
    u1, v1 = impulse_fields(b, 0.01, t, **kw)
    u2, v2 = impulse_fields(b, 0.01, t, method="chebyshev", **kw)
    assert np.abs(u2 - u1).max() < 1e-9 * np.abs(u1).max()
    assert np.abs(v2 - v1).max() < 1e-11 * np.abs(v1).max()
    # a subset of particles, one time, no velocity
    u3, v3 = impulse_fields(b, 0.01, 250.0, particles=[1, 151, 300], velocity=False,
                            method="chebyshev", **kw)
    assert v3 is None and u3.shape == (3, 1)
    # (a shorter series: t_max is 250 here, not 400)
    np.testing.assert_allclose(u3[:, 0], u2[[0, 150, 299], 2], rtol=0,
                               atol=1e-9 * np.abs(u1).max())
    with pytest.raises(ValueError, match="method"):
        impulse_fields(b, 0.01, t, method="lanczos")


def energies(b, u, v, stiffness="unit"):
    K = stiffness_matrix(b, stiffness)
    ke = 0.5 * np.sum(b[:, None] * v**2, axis=0)
    pe = -0.5 * np.einsum("it,ij,jt->t", u, K, u)
    return ke + pe


@pytest.mark.parametrize("stiffness", ["unit", "hertz"])
def test_energy_conservation(stiffness):
    """App. A: E_kin + E_pot = sum_j a_j^2 omega_j^2 / 2 = b_n v0^2 / 2 at every time."""
    b = sample_masses(128, 0.5, rng=11)
    t = np.array([0.0, 3.3, 41.0, 127.9, 500.0])
    for source in (1, 64):
        ds = impulse_response(b, 0.05, t, source=source, stiffness=stiffness)
        e = energies(b, ds.u.values, ds.v.values, stiffness)
        np.testing.assert_allclose(e, b[source - 1] * 0.05**2 / 2, rtol=1e-10)
        np.testing.assert_allclose(ds.v.values[:, 0], np.eye(128)[source - 1] * 0.05, atol=1e-12)


def test_thesis_coefficients_erratum():
    """Eq 2.31 as printed (S_nj v0) is the exact response divided by b_n: the source starts with
    v0 / b_n and the energy is v0^2 / (2 b_n) instead of b_n v0^2 / 2."""
    b = sample_masses(64, 0.5, rng=12)
    t = np.array([0.0, 10.0, 30.0])
    ex = impulse_response(b, 0.05, t)
    th = impulse_response(b, 0.05, t, coefficients="thesis")
    np.testing.assert_allclose(th.u.values * b[0], ex.u.values, atol=1e-15)
    np.testing.assert_allclose(th.v.values[0, 0], 0.05 / b[0])  # the source's v(0) is wrong
    np.testing.assert_allclose(energies(b, th.u.values, th.v.values), 0.05**2 / (2 * b[0]),
                               rtol=1e-10)
    u1 = impulse_response(np.ones(64), 0.05, t)
    u2 = impulse_response(np.ones(64), 0.05, t, coefficients="thesis")
    np.testing.assert_array_equal(u1.u.values, u2.u.values)


# --- standing wave --------------------------------------------------------------------------


def test_standing_wave_ordered_is_a_mode():
    """Ordered chain: sin(mode 2 pi i / (N + 1)) is eigenvector j = 2 mode, u = u(0) cos(w t)."""
    n, mode = 256, 5
    t = np.linspace(0, 50, 400)
    ds = standing_wave(np.ones(n), mode, 0.01, t)
    i = np.arange(1, n + 1)
    w = 2 * np.sin(2 * mode * np.pi / (2 * (n + 1)))
    expected = 0.01 * np.sin(mode * 2 * np.pi * i / (n + 1))[:, None] * np.cos(w * t)
    np.testing.assert_allclose(ds.u.values, expected, atol=1e-13)


def test_standing_wave_disordered_energy():
    b = sample_masses(100, 0.35, rng=13)
    t = np.array([0.0, 7.0, 70.0])
    ds = standing_wave(b, 3, 0.01, t, stiffness="hertz")
    i = np.arange(1, 101)
    np.testing.assert_allclose(ds.u.values[:, 0], 0.01 * np.sin(3 * 2 * np.pi * i / 101),
                               atol=1e-14)
    e = energies(b, ds.u.values, ds.v.values, "hertz")
    np.testing.assert_allclose(e, e[0], rtol=1e-10)


# --- bad input ------------------------------------------------------------------------------


def test_bad_input():
    b = np.ones(10)
    with pytest.raises(ValueError, match=r"masses must be > 0 everywhere, got .*-1.0"):
        eigenmodes(np.array([1.0, -1.0]))
    with pytest.raises(ValueError, match=r"source must lie in 1..10 .*got 11"):
        impulse_response(b, 0.05, T256, source=11)
    with pytest.raises(ValueError, match=r"particles must lie in 1..10 .*got 0"):
        impulse_response(b, 0.05, T256, particles=[0, 3])
    with pytest.raises(ValueError, match=r"t must be strictly increasing"):
        impulse_response(b, 0.05, [0.0, 2.0, 1.0])
    with pytest.raises(ValueError, match=r"v0 must be finite, got nan"):
        impulse_response(b, float("nan"), T256)
    with pytest.raises(ValueError, match=r"coefficients must be one of .*got 'printed'"):
        impulse_response(b, 0.05, T256, coefficients="printed")
    with pytest.raises(ValueError, match=r"stiffness must be one of .*got 'linear'"):
        eigenmodes(b, "linear")
    with pytest.raises(ValueError, match=r"S must have shape \(N, N\) = \(10, 10\), got \(9, 9\)"):
        modal_coefficients(b, np.eye(9))
    with pytest.raises(ValueError, match=r"u0 must have N = 10 entries, got 3"):
        modal_coefficients(b, np.eye(10), u0=np.ones(3))
    with pytest.raises(ValueError, match=r"omega must be > 0 everywhere, got .*0.0"):
        synthesize(np.zeros(10), np.eye(10), np.ones(10), np.ones(10), T256)
    with pytest.raises(ValueError, match=r"mode must be an integer >= 1, got 0"):
        standing_wave(b, 0, 0.01, T256)


def test_kinetic_potential_split_app_a():
    """E_kin = sum_j E_j cos^2(omega_j t), E_pot = sum_j E_j sin^2(omega_j t) for the impulse
    (v = S C2 H a with C2 = cos). Eqs A.2 and A.4 print sin^2 and cos^2 the other way round."""
    b = sample_masses(96, 0.35, rng=14)
    omega, S = eigenmodes(b)
    t = np.array([0.0, 1.7, 23.0, 96.5])
    ds = impulse_response(b, 0.05, t)
    E = 0.5 * (b[0] * S[0] * 0.05) ** 2
    ke = 0.5 * np.sum(b[:, None] * ds.v.values**2, axis=0)
    np.testing.assert_allclose(ke, np.cos(np.outer(t, omega)) ** 2 @ E, rtol=1e-10)
    pe = energies(b, ds.u.values, ds.v.values) - ke
    np.testing.assert_allclose(pe, np.sin(np.outer(t, omega)) ** 2 @ E, rtol=1e-9, atol=1e-18)
