"""Lattice model of Sect. 4.4 (Eqs 4.4-4.7): the band edges the text states, the acoustic
requirement, and the printed coefficient that violates both (erratum)."""

import numpy as np
import pytest

from granwave_core.disks.lattice import (
    K_MAX_L,
    band_edges,
    lattice_dispersion,
    lattice_f,
    lattice_g,
)

L = 0.446
RHOS = [0.05, 0.1, 1 / 7, 0.2, 0.4, 1.0, 2.0, 5.0]


@pytest.mark.parametrize("rho", RHOS)
def test_corrected_form_gives_the_four_stated_band_edges(rho):
    c_t, c_r = 0.8, 0.73
    edges = band_edges(rho, c_t=c_t, c_r=c_r)
    k = np.array([0.0, K_MAX_L / L])
    om_t, om_r = lattice_dispersion(k, rho, c_t=c_t, c_r=c_r, l=L)
    assert om_t[0] == pytest.approx(0.0, abs=1e-7)  # acoustic branch
    assert om_r[0] == pytest.approx(edges["omega_r0"], rel=1e-12)
    assert om_r[1] == pytest.approx(edges["omega_r_kmax"], rel=1e-12)
    assert om_t[1] == pytest.approx(edges["omega_t_kmax"], rel=1e-12)


def test_band_edges_cross_at_one_seventh():
    e = band_edges(1 / 7, c_t=1.0, c_r=1.0)
    assert e["omega_r0"] == pytest.approx(e["omega_r_kmax"], rel=1e-14)
    both = band_edges([0.1, 0.2], c_t=1.0, c_r=1.0)
    # below 1/7 the k = 0 edge is the lower one, above it the upper one
    assert both["omega_r0"][0] < both["omega_r_kmax"][0]
    assert both["omega_r0"][1] > both["omega_r_kmax"][1]


@pytest.mark.parametrize("rho", [0.1, 0.4, 1.0, 2.0])
def test_printed_form_is_not_acoustic_and_misses_omega_r0(rho):
    om_t, om_r = lattice_dispersion(np.array([0.0]), rho, c_t=1.0, c_r=1.0, l=L, form="printed")
    assert om_t[0] == pytest.approx(np.sqrt((20 - np.sqrt(301)) * rho), rel=1e-12)
    assert om_t[0] > 0.5 * np.sqrt(rho)
    assert om_r[0] == pytest.approx(np.sqrt((20 + np.sqrt(301)) * rho), rel=1e-12)
    assert abs(om_r[0] - np.sqrt(40 * rho)) > 0.05 * np.sqrt(rho)
    # at k_max both forms agree (cos(kl) = 0 there)
    k = np.array([K_MAX_L / L])
    assert np.allclose(lattice_dispersion(k, rho, c_t=1, c_r=1, l=L, form="printed"),
                       lattice_dispersion(k, rho, c_t=1, c_r=1, l=L))


def test_corrected_form_is_the_two_by_two_eigenproblem():
    k = np.linspace(0, K_MAX_L / L, 41)
    for rho in RHOS:
        kl = k * L
        a = (2 + 6 * rho) * np.sin(kl) ** 2
        c = 5 * rho * (1 + 3 * np.cos(kl) ** 2)
        b = np.sqrt(20.0) * rho * np.sin(2 * kl)
        ev = np.linalg.eigvalsh(np.stack([np.stack([a, b], -1), np.stack([b, c], -1)], -2))
        assert np.allclose(lattice_f(k, rho, L), ev.sum(-1), atol=1e-12)
        assert np.allclose(np.sqrt(np.maximum(lattice_g(k, rho, L), 0)), ev[:, 1] - ev[:, 0],
                           atol=1e-6)
        om_t, om_r = lattice_dispersion(k, rho, c_t=1, c_r=1, l=L)
        assert np.allclose(om_t ** 2, 2 * ev[:, 0], atol=1e-9)
        assert np.allclose(om_r ** 2, 2 * ev[:, 1], atol=1e-9)


def test_bad_input():
    with pytest.raises(ValueError, match="rho"):
        lattice_dispersion([0.1], -0.1, c_t=1, c_r=1, l=L)
    with pytest.raises(ValueError, match="l "):
        lattice_dispersion([0.1], 0.1, c_t=1, c_r=1, l=0.0)
    with pytest.raises(ValueError, match="form"):
        lattice_dispersion([0.1], 0.1, c_t=1, c_r=1, l=L, form="typo")
    with pytest.raises(ValueError, match="rho"):
        band_edges([0.1, np.nan], c_t=1, c_r=1)
