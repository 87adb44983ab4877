"""Key numbers of the appendix pages (book/appA.md .. appD.md), with the functions they use."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import ndtr

from granwave_core.chain import (
    distribution_moments,
    eigenmode_energy_impulse,
    eigenmodes,
    energy_moments,
    hertz_force,
    hertz_overlap,
    hertz_stiffness,
    impulse_response,
    linearized_stiffness,
    particle_energies,
    sample_masses,
    spring_constants,
    stiffness_force,
)

N, V0 = 256, 0.05
T = np.linspace(0.0, 256.0, 257)
EPS = np.finfo(float).eps


def _energies(b, stiffness="unit", coefficients="exact", t=T):
    r = impulse_response(b, V0, t, stiffness=stiffness, coefficients=coefficients)
    ke, pe, te = particle_energies(b, r["u"].values, r["v"].values, stiffness=stiffness)
    return ke.sum(0), pe.sum(0), te.sum(0)


# -- Appendix A ---------------------------------------------------------------------------------
@pytest.mark.parametrize("xi", [0.0, 0.35])
@pytest.mark.parametrize("stiffness", ["unit", "hertz"])
def test_a5_total_energy_is_constant_and_equals_the_modal_sum(xi, stiffness):
    b = sample_masses(N, xi, "normal", 7, scale=True)
    omega, S = eigenmodes(b, stiffness)
    e_modes = eigenmode_energy_impulse(omega, S, b, V0)
    ke, pe, e = _energies(b, stiffness)
    e0 = 0.5 * b[0] * V0**2
    assert e_modes.sum() == pytest.approx(e0, rel=50 * EPS)
    assert np.max(np.abs(e - e_modes.sum())) / e0 < 100 * EPS
    # A.2 / A.4 swapped (erratum E5): KE carries cos^2, PE sin^2
    cos2 = np.cos(np.outer(omega, T)) ** 2
    assert np.max(np.abs(ke - e_modes @ cos2)) / e0 < 1e-12
    assert np.max(np.abs(pe - e_modes @ (1 - cos2))) / e0 < 1e-12
    if xi > 0:
        assert np.max(np.abs(ke - e_modes @ (1 - cos2))) / e0 > 0.5   # printed A.2 fails


def test_printed_impulse_coefficient_misses_the_imparted_energy_by_1_over_b_squared():
    for seed in range(4):
        b = sample_masses(N, 0.35, "normal", seed, scale=True)
        _, _, e = _energies(b, coefficients="thesis", t=T[:9])
        e0 = 0.5 * b[0] * V0**2
        assert np.max(np.abs(e - e[0])) / e0 < 100 * EPS            # its own energy is constant
        assert e.mean() / e0 - 1 == pytest.approx(1 / b[0] ** 2 - 1, abs=1e-12)
        assert abs(b[0] - 1) > 1e-3                                  # so the error is visible
    ones = np.ones(N)
    _, _, e = _energies(ones, coefficients="thesis", t=T[:9])
    assert np.max(np.abs(e / (0.5 * V0**2) - 1)) < 100 * EPS          # identical for b_n = 1


# -- Appendix B ---------------------------------------------------------------------------------
def test_b7_b8_and_the_linearized_spring():
    b = sample_masses(N, 0.35, "normal", 3)
    bp = np.concatenate(([1.0], b, [1.0]))
    bi, bj = bp[:-1], bp[1:]
    kappa = hertz_stiffness(b)
    b7 = np.sqrt(2 / (bi ** (1 / 3) + bj ** (1 / 3))) * (bi * bj) ** (1 / 6)
    r = bp ** (1 / 3)
    b1 = np.sqrt(r[:-1] * r[1:] / (r[:-1] + r[1:])) / np.sqrt(0.5)
    np.testing.assert_allclose(kappa, b7, rtol=1e-14)
    np.testing.assert_allclose(b7, b1, rtol=1e-14)
    delta = hertz_overlap(kappa)
    np.testing.assert_allclose(kappa * delta**1.5, 1.0, rtol=1e-14)
    h = 1e-6
    fd = np.array([k * (hertz_force(d + h) - hertz_force(d - h)) / (2 * h)
                   for k, d in zip(kappa, delta)])
    np.testing.assert_allclose(fd, linearized_stiffness(kappa), rtol=1e-8)
    eq36 = np.sqrt(2 / (bi + bj)) * (bi * bj) ** (1 / 6)
    assert np.max(np.abs(eq36 / b7 - 1)) > 0.05                       # the E4 discrepancy
    eq212 = np.sqrt(2 / (bi ** (1 / 3) + bj ** (1 / 3)) * (bi * bj) ** (1 / 6))  # as typeset
    assert np.max(np.abs(eq212 / b7 - 1)) > 0.01
    assert np.sqrt(2 / (2 * 8.0 ** (1 / 3)) * 64.0 ** (1 / 6)) == pytest.approx(1.0)


@pytest.mark.parametrize("bb", [0.125, 0.5, 2.0, 8.0])
def test_equal_mass_limit(bb):
    assert hertz_stiffness(np.full(3, bb))[1] == pytest.approx(bb ** (1 / 6), rel=1e-14)
    assert hertz_stiffness(np.full(3, bb), form="3.6")[1] == pytest.approx(bb ** (-1 / 6),
                                                                            rel=1e-14)
    assert hertz_stiffness(np.ones(3))[1] == hertz_stiffness(np.ones(3), form="3.6")[1] == 1.0


def test_b4_b6_follow_from_b1_b3():
    E, nu, rho, r0, F0 = 6.3e10, 0.23, 2500.0, 0.002, 1.0
    m0 = 4 / 3 * np.pi * rho * r0**3
    Y = 1 / (1.5 * (1 - nu**2) / E)
    k_b1 = Y * np.sqrt(r0 * r0 / (2 * r0))
    k_b4 = E / (1 - nu**2) * (2 * m0 / (243 * np.pi * rho)) ** (1 / 6)
    d0 = (F0 / k_b4) ** (2 / 3)
    t_b6 = d0**-0.25 * np.sqrt((1 - nu**2) / E) * (243 * np.pi * rho * m0**5 / 2) ** (1 / 12)
    assert k_b4 == pytest.approx(k_b1, rel=1e-13)
    assert t_b6 == pytest.approx(np.sqrt(m0 / (k_b4 * d0**0.5)), rel=1e-13)


def test_stiffness_form_changes_the_disordered_sound_speed_only_slightly():
    """appB: the Eq 3.6 form raises the linear speed of a disordered chain by < 1 % and leaves
    the ordered chain unchanged."""
    for xi in (0.1, 0.5):
        chains = np.array([sample_masses(N, xi, "normal", s, scale=True) for s in range(16)])
        c = {}
        for name in ("hertz", "hertz-3.6"):
            k = np.array([spring_constants(m, name) for m in chains])
            c[name] = np.sqrt(1 / np.mean(1 / k, axis=1) / chains.mean(axis=1))
        d = c["hertz-3.6"] / c["hertz"] - 1
        assert 0 < d.mean() < 0.01
        assert d.mean() > 5 * d.std(ddof=1) / np.sqrt(d.size)
    for name in ("hertz", "hertz-3.6"):
        np.testing.assert_allclose(spring_constants(np.ones(8), name), 1.5, rtol=1e-14)


def test_stiffness_form_moves_the_centre_of_energy():
    """appB: at xi = 0.35 the Eq 3.6 springs move <R(t = 200)> (Eq 3.34) outward."""
    t = np.array([100.0, 200.0])
    dr = []
    for s in range(12):
        m = sample_masses(N, 0.35, "normal", s, scale=True)
        r = {}
        for name in ("hertz", "hertz-3.6"):
            rr = impulse_response(m, 0.01, t, stiffness=name)
            te = particle_energies(m, rr["u"].values, rr["v"].values, stiffness=name)[2]
            r[name] = energy_moments(te)[1][-1]
        dr.append(r["hertz-3.6"] - r["hertz"])
    dr = np.array(dr)
    assert dr.mean() > 2 * dr.std(ddof=1) / np.sqrt(dr.size)


# -- Appendix C ---------------------------------------------------------------------------------
@pytest.mark.parametrize("dist,xi", [("normal", 0.1), ("normal", 0.5), ("normal", 0.8),
                                     ("uniform", 0.35), ("uniform", 0.5), ("binary", 0.8)])
def test_sampled_moments_match_the_analytic_ones(dist, xi):
    n, blocks = 200_000, 40
    x = sample_masses(n, xi, dist, 2018).reshape(blocks, -1)
    m = distribution_moments(xi, dist)
    se_m = x.mean(axis=1).std(ddof=1) / np.sqrt(blocks)
    se_v = x.var(axis=1, ddof=1).std(ddof=1) / np.sqrt(blocks)
    assert abs(x.mean() - m[0]) < 4 * se_m
    assert abs(x.var(ddof=1) - (m[1] - m[0] ** 2)) < 4 * se_v
    if dist != "normal" or xi <= 0.2:
        assert m[0] == pytest.approx(1.0, abs=1e-6)
        assert m[1] == pytest.approx(1 + xi**2, abs=1e-6)     # Eqs C.7, C.11, C.16


def test_truncation_shifts_the_normal_moments_for_large_xi():
    for xi, lo, hi in ((0.35, 0.002, 0.003), (0.5, 0.027, 0.028), (0.8, 0.16, 0.17)):
        m = distribution_moments(xi, "normal")
        assert lo < m[0] - 1 < hi
        assert np.sqrt(m[1] - m[0] ** 2) < xi
    m = distribution_moments(0.8, "normal")
    assert np.sqrt(m[1] - m[0] ** 2) / m[0] == pytest.approx(0.5766, abs=1e-3)
    assert ndtr(-1 / 0.5) == pytest.approx(0.02275, abs=1e-5)
    untr = distribution_moments(0.8, "normal", truncated=False)
    assert untr[:2] == pytest.approx([1.0, 1.64])


def test_uniform_ends_at_one_over_sqrt3():
    sample_masses(4, 0.577, "uniform", 0)
    for xi in (1 / np.sqrt(3), 0.8):
        with pytest.raises(ValueError, match="1/sqrt"):
            sample_masses(4, xi, "uniform", 0)
    with pytest.raises(ValueError, match="xi < 1"):
        sample_masses(4, 1.0, "binary", 0)


# -- Appendix D ---------------------------------------------------------------------------------
def test_matrix_and_spring_splits():
    b = sample_masses(N, 0.35, "normal", 11, scale=True)
    t = np.array([20.0, 60.0, 120.0])
    r = impulse_response(b, 0.01, t, stiffness="hertz")
    u, v = r["u"].values, r["v"].values
    ke, pe_m, te_m = particle_energies(b, u, v, stiffness="hertz", split="matrix")
    _, pe_s, te_s = particle_energies(b, u, v, stiffness="hertz", split="spring")
    K = np.column_stack([stiffness_force(spring_constants(b, "hertz"), e) for e in np.eye(N)])
    e_total = 0.5 * b @ v**2 - 0.5 * np.einsum("it,ij,jt->t", u, K, u)
    scale = e_total.max()
    k23 = hertz_stiffness(b) ** (2 / 3)
    up = np.vstack([np.zeros((1, t.size)), u, np.zeros((1, t.size))])
    d8 = -0.75 * (k23[:-1, None] * up[:-2] * up[1:-1]
                  - (k23[:-1, None] + k23[1:, None]) * up[1:-1] ** 2
                  + k23[1:, None] * up[2:] * up[1:-1])
    assert np.max(np.abs(d8 - pe_m)) / scale < 1e-14                              # D.8
    assert np.max(np.abs(np.diag(-0.5 * K @ np.outer(u[:, -1], u[:, -1])) - pe_m[:, -1])) \
        / scale < 1e-14                                                          # D.7
    assert np.max(np.abs(te_m.sum(0) - e_total)) / scale < 1e-13
    assert np.max(np.abs(te_s.sum(0) - e_total)) / scale < 1e-13
    assert e_total == pytest.approx(0.5 * b[0] * 0.01**2, rel=1e-12)
    assert np.max(np.abs(pe_m - pe_s)) / scale > 1e-3      # the splits differ per particle
    assert (pe_s >= -1e-18).all() and (pe_m < -1e-15 * scale).any()


@pytest.mark.parametrize("rel", [1e-3, 1e-2, 0.1])
def test_d5_expansion_error_is_delta_over_6_delta(rel):
    kap = 1.7
    dlt = kap ** (-2 / 3)
    d = rel * dlt
    exact = 0.4 * kap * ((dlt + d) ** 2.5 - dlt**2.5) - kap * dlt**1.5 * d
    quad = 0.75 * kap ** (2 / 3) * d**2
    assert exact / quad - 1 == pytest.approx(rel / 6, rel=0.1)
