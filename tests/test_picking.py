"""Arrival-time picking (granwave_core.chain.picking; Sect. 2.3.4, Tables 2.4 and 2.6)."""

import numpy as np
import pytest

from granwave_core.chain import (
    MARKERS,
    common_distance_velocity,
    impulse_response,
    pick_markers,
    picking_velocity,
)
from naive import naive_pick_markers

T256 = np.linspace(0.0, 256.0, 8192)  # dt = 256/8191 = 0.031254 ("0.0312", Sect. 2.3)
PARTICLES = [130, 137, 150, 157, 200, 220, 227, 240, 247]

# Table 2.4, thesis p. (Chapter 2): xi = 0 rows, columns 5%, 10%, 70%, 90%, peak, zero crossing
TABLE_2_4_XI0 = {
    150: [1.0402, 1.0317, 0.9990, 0.9910, 0.9825, 0.9597],
    200: [1.0330, 1.0258, 0.9991, 0.9924, 0.9856, 0.9665],
    220: [1.0308, 1.0242, 0.9992, 0.9930, 0.9864, 0.9685],
}
# Table 2.4, thesis p. (Chapter 2): particle 130, rows xi = 0 and xi = 0.1 as printed
TABLE_2_4_P130 = {0.0: [1.0462, 1.0365, 1.0002, 0.9911, 0.9808, 0.9560],
                  0.1: [1.0462, 1.0365, 1.0002, 0.9911, 0.9817, 0.9560]}
# Table 2.6, thesis p. (Chapter 2): xi = 0 rows, 7 / (t_{p+7} - t_p)
TABLE_2_6_XI0 = {
    130: [1.0135, 1.0089, 0.9999, 0.9954, 0.9954, 0.9867],
    150: [1.0135, 1.0089, 0.9999, 0.9954, 0.9954, 0.9867],
    220: [1.0135, 1.0089, 0.9999, 0.9954, 0.9954, 0.9910],
    240: [1.0089, 1.0089, 0.9999, 0.9999, 0.9954, 0.9910],
}


@pytest.fixture(scope="module")
def ordered_markers():
    ds = impulse_response(np.ones(256), 0.05, T256, particles=PARTICLES)
    return {m: dict(zip(PARTICLES, pick_markers(T256, ds.u.values, method=m)))
            for m in ("sample", "interp")}


def test_markers_names():
    assert MARKERS == ("5%", "10%", "70%", "90%", "peak", "zero")


def test_table_2_4_ordered_chain(ordered_markers):
    """Ordered chain, thesis rule (first sample at/above threshold, no interpolation): the xi = 0
    rows of Table 2.4 at particles 150, 200, 220 come out to all 4 printed decimals."""
    for p, row in TABLE_2_4_XI0.items():
        v = picking_velocity(p, ordered_markers["sample"][p])
        np.testing.assert_allclose(v, row, atol=5e-5 + 1e-12)


def test_table_2_4_particle_130_row(ordered_markers):
    """Only the peak of the printed xi = 0 row at particle 130 matches the ordered chain; the
    other five entries are those of the printed xi = 0.1 row (a copying slip in Table 2.4)."""
    v = picking_velocity(130, ordered_markers["sample"][130])
    np.testing.assert_allclose(v, [1.0446, 1.0350, 0.9989, 0.9901, 0.9808, 0.9558], atol=5e-5)
    th0, th1 = np.array(TABLE_2_4_P130[0.0]), np.array(TABLE_2_4_P130[0.1])
    assert abs(v[4] - th0[4]) < 5e-5
    assert np.all(np.abs(v[[0, 1, 2, 3, 5]] - th0[[0, 1, 2, 3, 5]]) > 1.5e-4)
    np.testing.assert_array_equal(np.delete(th0, 4), np.delete(th1, 4))


def test_table_2_6_ordered_chain(ordered_markers):
    """Ordered chain, common distance 7: all four xi = 0 rows of Table 2.6 to 4 decimals."""
    for p, row in TABLE_2_6_XI0.items():
        near, far = ordered_markers["sample"][p], ordered_markers["sample"][p + 7]
        np.testing.assert_allclose(common_distance_velocity(near, far), row, atol=5e-5 + 1e-12)


def test_table_2_6_is_quantized_by_the_grid(ordered_markers):
    """Sample-rule differences are whole numbers of dt: 7 / (n dt), dt = 256 / 8191."""
    dt = 256 / 8191
    for p in TABLE_2_6_XI0:
        n = (ordered_markers["sample"][p + 7] - ordered_markers["sample"][p]) / dt
        np.testing.assert_allclose(n, np.round(n), atol=1e-9)


def test_interp_close_to_sample(ordered_markers):
    dt = T256[1]
    for p in PARTICLES:
        d = ordered_markers["interp"][p] - ordered_markers["sample"][p]
        cross = d[[0, 1, 2, 3, 5]]  # refined crossings lie within the sample step before it
        assert np.all(cross <= 1e-12) and np.all(cross > -dt)
        assert abs(d[4]) <= dt / 2  # the parabolic peak moves by less than half a step


def test_pick_markers_vs_naive():
    rng = np.random.default_rng(1)
    t = np.cumsum(rng.uniform(0.5, 1.5, 300))  # non-uniform grid
    envelope = np.exp(-(((t - 150) / 60) ** 2))
    u = np.array([np.sin(t / 20.0 + ph) * envelope + 0.05 * rng.normal(size=300)
                  for ph in rng.uniform(0, 6, 20)])
    for interp in (False, True):
        got = pick_markers(t, u, method="interp" if interp else "sample")
        ref = np.array([naive_pick_markers(t, x, interp=interp) for x in u])
        np.testing.assert_allclose(got, ref, rtol=1e-10, equal_nan=True)
    got = pick_markers(t, u.reshape(4, 5, 300), method="sample", fractions=(0.5,))
    assert got.shape == (4, 5, 3)
    np.testing.assert_allclose(got.reshape(20, 3)[:, 0],
                               [naive_pick_markers(t, x, fractions=(0.5,))[0] for x in u])


def test_pick_markers_exact_cases():
    t = np.arange(11.0)
    u = np.array([0, 1, 2, 3, 4, 3, 2, 1, 0, -1, -2], dtype=float)
    s = pick_markers(t, u, method="sample", fractions=(0.5, 0.9))
    np.testing.assert_array_equal(s, [2.0, 4.0, 4.0, 8.0])  # 0.5*4 = 2 reached at t = 2 (>=)
    i = pick_markers(t, u, method="interp", fractions=(0.3, 0.9))
    np.testing.assert_allclose(i, [1.2, 3.6, 4.0, 8.0])
    # parabolic peak of a sampled parabola is exact
    tt = np.linspace(0, 1, 11)
    uu = 1 - (tt - 0.537) ** 2
    assert pick_markers(tt, uu)[4] == pytest.approx(0.537, abs=1e-12)
    # zero crossing interpolation
    assert pick_markers(t, u - 0.5)[5] == pytest.approx(7.5)


def test_pick_markers_missing():
    t = np.arange(5.0)
    out = pick_markers(t, np.array([0.0, 1.0, 2.0, 3.0, 4.0]))  # no zero after the peak
    assert np.isnan(out[5]) and not np.isnan(out[4])
    assert np.all(np.isnan(pick_markers(t, -np.ones(5))))  # no positive peak


def test_velocities():
    assert picking_velocity(150, 144.0) == pytest.approx(150 / 144)
    np.testing.assert_allclose(picking_velocity(np.array([1, 2])[:, None], np.ones((2, 3))),
                               [[1, 1, 1], [2, 2, 2]])
    assert common_distance_velocity(10.0, 17.0) == pytest.approx(1.0)
    assert common_distance_velocity(10.0, 12.0, distance=3) == pytest.approx(1.5)


def test_bad_input():
    t = np.arange(5.0)
    msg = r"u must have shape \(..., T\) with T = len\(t\) = 5, got \(4,\)"
    with pytest.raises(ValueError, match=msg):
        pick_markers(t, np.ones(4))
    with pytest.raises(ValueError, match=r"method must be one of .*got 'cubic'"):
        pick_markers(t, np.ones(5), method="cubic")
    msg = r"fractions must be a non-empty list of numbers in \(0, 1\), got \(1.2,\)"
    with pytest.raises(ValueError, match=msg):
        pick_markers(t, np.ones(5), fractions=(1.2,))
    with pytest.raises(ValueError, match="t must be strictly increasing"):
        pick_markers(t[::-1], np.ones(5))
    with pytest.raises(ValueError, match="distance must be > 0.0, got 0.0"):
        common_distance_velocity(1.0, 2.0, distance=0)


# --- Chapter 5 front markers (both sides of the peak) ------------------------------------------

def _pulse(t, t0=40.0, w=3.0):
    return np.exp(-0.5 * ((t - t0) / w) ** 2) - 0.3 * np.exp(-0.5 * ((t - t0 - 9) / w) ** 2)


@pytest.mark.parametrize("method", ["sample", "interp"])
def test_front_markers_match_naive_twin(method):
    from granwave_core.chain import front_markers
    from naive import naive_front_markers

    t = np.linspace(0, 100, 2001)
    rng = np.random.default_rng(5)
    us = np.stack([_pulse(t, 30 + 10 * rng.random(), 2 + rng.random()) for _ in range(5)])
    got = front_markers(t, us, method=method)
    for row, u in zip(got, us):
        np.testing.assert_allclose(row, naive_front_markers(t, u, interp=method == "interp"),
                                   rtol=1e-12, atol=1e-12)


def test_front_markers_gaussian_half_width():
    """For a Gaussian exp(-(t-t0)^2 / 2w^2) the 50 % points sit at t0 -+ w sqrt(2 ln 2)."""
    from granwave_core.chain import FRONT_MARKERS, front_markers, front_width

    t = np.linspace(0, 100, 20001)
    u = np.exp(-0.5 * ((t - 50.0) / 4.0) ** 2)
    m = dict(zip(FRONT_MARKERS, front_markers(t, u[None])[0]))
    h = 4.0 * np.sqrt(2 * np.log(2))
    assert m["50%L"] == pytest.approx(50 - h, abs=1e-6)
    assert m["50%R"] == pytest.approx(50 + h, abs=1e-6)
    assert m["10%R"] - m["10%L"] == pytest.approx(2 * 4.0 * np.sqrt(2 * np.log(10)), abs=1e-5)
    assert np.isnan(m["ZC"])  # never crosses zero
    assert front_width(m["peak"], m["50%L"]) == pytest.approx(h / 50, rel=1e-6)


def test_front_markers_bad_levels():
    from granwave_core.chain import front_markers

    t = np.linspace(0, 1, 11)
    with pytest.raises(ValueError, match="falling must be"):
        front_markers(t, np.sin(t), falling=(1.5,))


def test_front_markers_window_ignores_a_later_larger_pulse():
    """With t_end before a second, larger pulse, the first pulse's markers are returned."""
    from granwave_core.chain import front_markers

    t = np.linspace(0, 100, 2001)
    u = _pulse(t, 30.0, 2.0) + 2.0 * _pulse(t, 70.0, 2.0)
    whole = front_markers(t, u[None])[0]
    first = front_markers(t, u[None], t_end=50.0)[0]
    assert whole[2] == pytest.approx(70.0, abs=0.05)
    assert first[2] == pytest.approx(30.0, abs=0.05)
    assert np.isnan(front_markers(t, u[None], t_end=20.0)[0][2])  # no peak before t = 20
