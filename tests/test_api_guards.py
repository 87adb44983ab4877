"""API guards of the physics core (issue 14): input that cannot be honoured is refused before
any work with one ValueError naming the limit, the estimate and how to override it; nothing is
changed silently."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import scipy.sparse as sp

from granwave_core.chain import (
    distribution_moments,
    eigenmodes,
    frequency_bins,
    hertz_impulse,
    hertz_verlet,
    impulse_response,
    ordered_chain_modes,
    participation_ratio,
    sample_masses,
    truncated_normal_moments,
)
from granwave_core.chain.modes import cos_sin_table
from granwave_core.disks.lattice import band_edges, lattice_dispersion, lattice_f, lattice_g
from granwave_core.disks.spectral import kpm_moments, normal_modes, vdos, vdos_dense

T5 = np.linspace(0.0, 1.0, 5)  # output spacing 0.25


def one_line_error(fn, *words) -> str:
    with pytest.raises(ValueError) as exc:
        fn()
    msg = str(exc.value)
    assert "\n" not in msg
    for w in words:
        assert w in msg, f"{w!r} not in {msg!r}"
    return msg


# --- hertz_impulse / hertz_verlet: steps, dt, memory -------------------------------------------


@pytest.mark.parametrize("dt", [1e-12, 1e-300, 5e-324])
def test_tiny_dt_refused_before_running(dt):
    msg = one_line_error(lambda: hertz_impulse(np.ones(4), 0.05, T5, dt=dt), "max_steps",
                         "time steps")
    assert f"{4 * 0.25 / dt:.4g}" in msg


def test_max_steps_is_the_limit():
    t = np.linspace(0.0, 1.0, 11)                         # 10 intervals of 0.1, dt 0.01: 100
    assert hertz_impulse(np.ones(4), 0.05, t, dt=0.01, max_steps=100).attrs["n_sub"] == 10
    one_line_error(lambda: hertz_impulse(np.ones(4), 0.05, t, dt=0.01, max_steps=99),
                   "100 time steps", "max_steps = 99")
    one_line_error(lambda: hertz_verlet(np.ones(4), 0.0, 0.01, 0.01, 100, 10, max_steps=99),
                   "100 time steps")
    for bad in (0, -1, np.nan, "many"):
        one_line_error(lambda: hertz_impulse(np.ones(4), 0.05, t, dt=0.01, max_steps=bad),
                       "max_steps")


def test_dt_that_fits_is_honoured_exactly():
    with warnings.catch_warnings():
        warnings.simplefilter("error")                     # no warning either
        ds = hertz_impulse(np.ones(4), 0.05, T5, dt=1 / 64)
    assert ds.attrs["dt"] == 1 / 64 and ds.attrs["n_sub"] == 16


def test_dt_that_does_not_fit_warns_refuses_or_fits():
    with pytest.warns(UserWarning, match=r"not a multiple of dt = 0\.03.*using dt = 0\.02777"):
        ds = hertz_impulse(np.ones(4), 0.05, T5, dt=0.03)
    assert ds.attrs["dt"] == 0.25 / 9 and ds.attrs["dt_requested"] == 0.03
    msg = one_line_error(lambda: hertz_impulse(np.ones(4), 0.05, T5, dt=0.03, fit_dt=False),
                         "0.02777777778 (9 per output interval)", "0.03125 (8)", "fit_dt=True")
    assert "dt" in msg
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        same = hertz_impulse(np.ones(4), 0.05, T5, dt=0.03, fit_dt=True)
    np.testing.assert_array_equal(same.u.values, ds.u.values)
    one_line_error(lambda: hertz_impulse(np.ones(4), 0.05, T5, dt=0.03, fit_dt="yes"), "fit_dt")


def test_chapter2_step_is_fitted_as_before():
    """ch2_hertz asks for the thesis's dt = 0.00038147 on linspace(0, 256, 8192): the step used
    stays dt_out / ceil(dt_out / dt) = dt_out / 82 (the committed data were made with it)."""
    t = np.linspace(0.0, 256.0, 8192)[:3]
    with pytest.warns(UserWarning):
        ds = hertz_impulse(np.ones(8), 0.05, t, dt=0.00038147)
    assert ds.attrs["n_sub"] == 82 and ds.attrs["dt"] == (256.0 / 8191) / 82


def test_recorded_arrays_bounded():
    one_line_error(lambda: hertz_verlet(np.ones((3, 4)), 0.0, 0.01, 0.01, 10, 1,
                                        max_bytes=1000), "bytes", "max_bytes")


def test_source_must_be_one_particle():
    one_line_error(lambda: hertz_impulse(np.ones(4), 0.05, T5, dt=1 / 64, source=[1, 2]),
                   "source", "[1, 2]")
    one_line_error(lambda: impulse_response(np.ones(4), 0.05, T5, source=[1, 2]), "source")


# --- masses ---------------------------------------------------------------------------------


@pytest.mark.parametrize("xi", [1e308, 1.5e100])
def test_huge_normal_disorder_refused_with_range(xi):
    one_line_error(lambda: sample_masses(8, xi, "normal", 0), "0 <= xi <= 1e+100", repr(xi))


def test_largest_allowed_disorder_gives_finite_positive_masses():
    b = sample_masses(10_000, 1e100, "normal", 1, scale=True)
    assert np.all(np.isfinite(b)) and np.all(b > 0)


@pytest.mark.parametrize("fn", [lambda: distribution_moments(1e100, "normal"),
                                lambda: distribution_moments(1e80, "normal", truncated=False),
                                lambda: truncated_normal_moments(1e70, n_max=5)])
def test_overflowing_moments_refused(fn):
    one_line_error(fn, "overflow", "xi")


# --- eigenmodes and other dense allocations --------------------------------------------------


def test_eigenmodes_memory_limit_names_bytes():
    one_line_error(lambda: eigenmodes(np.ones(30_000)), "15,300,000,000 bytes", "max_bytes")
    one_line_error(lambda: eigenmodes(np.ones(100), max_bytes=169_999), "170,000 bytes")
    assert eigenmodes(np.ones(100), max_bytes=170_000)[0].size == 100
    one_line_error(lambda: eigenmodes(np.ones(10), max_bytes=-1), "max_bytes")
    one_line_error(lambda: ordered_chain_modes(20_000), "bytes", "max_bytes")
    one_line_error(lambda: cos_sin_table(np.ones(10**5), np.arange(10**5.0)), "bytes")


def test_frequency_bins_bounded():
    one_line_error(lambda: frequency_bins(1e-300), "bins", "max_bins")


# --- participation ratio ----------------------------------------------------------------------


@pytest.mark.parametrize("scale", [1e-200, 1e-300, 1e200, 1e300, 2.0**-1000, 2.0**1000])
def test_participation_ratio_scale_invariant(scale):
    rng = np.random.default_rng(3)
    S = rng.standard_normal((64, 5)) * np.exp(-np.arange(64) / 8.0)[:, None]
    p = participation_ratio(S)
    q = participation_ratio(S * scale)
    if np.log2(scale).is_integer():
        np.testing.assert_array_equal(q, p)  # power-of-2 scalings are exact
    else:
        np.testing.assert_allclose(q, p, rtol=4e-15)


# --- lattice model and vDOS -------------------------------------------------------------------


@pytest.mark.parametrize("k", [np.nan, np.inf, [0.1, -np.inf]])
def test_lattice_refuses_non_finite_wavevector(k):
    for fn in (lambda: lattice_dispersion(k, 1.0, c_t=1.0, c_r=0.73, l=0.446),
               lambda: lattice_f(k, 1.0, 0.446), lambda: lattice_g(k, 1.0, 0.446)):
        one_line_error(fn, "k must be finite")
    one_line_error(lambda: band_edges(1.0, c_t=np.nan, c_r=1.0), "c_t")


def _spd(n=40, seed=0):
    a = sp.random(n, n, density=0.2, random_state=seed)
    return (a + a.T + sp.eye(n) * 5).tocsr()


@pytest.mark.parametrize("complexify", [lambda A: A.astype(complex),
                                        lambda A: A.toarray() * (1 + 1e-3j)])
def test_vdos_refuses_complex_matrix(complexify):
    A = complexify(_spd())
    edges = np.linspace(0, 4, 9)
    for fn in (lambda: vdos(A, edges), lambda: vdos_dense(A, edges),
               lambda: vdos(A, edges, method="dense"), lambda: kpm_moments(A, 8, n_vectors=2,
                                                                          rng=0)):
        one_line_error(fn, "A must be a real symmetric matrix", "complex128")


def test_dense_spectral_paths_bounded():
    A = _spd()
    edges = np.linspace(0, 4, 9)
    one_line_error(lambda: vdos_dense(A, edges, max_bytes=16 * 40**2 - 1), "25,600 bytes")
    assert vdos_dense(A, edges, max_bytes=16 * 40**2).shape == (8,)
    one_line_error(lambda: normal_modes(A, dof=2, max_bytes=1000), "51,200 bytes")
    one_line_error(lambda: vdos(A, edges, n_vectors=10**9), "KPM", "max_bytes")
