"""Master equation (Eq 3.42) and the two Q fitting procedures (Sect. 3.3.2)."""

import numpy as np
import pytest

from granwave_core.chain import (
    assemble_q,
    fit_procedure1,
    fit_procedure2_decay,
    fit_procedure2_rise,
    integrate_master,
    master_distance,
    procedure2_column,
)


def _q3():
    q = np.array([[-0.3, 0.1, 0.05], [0.2, -0.2, 0.05], [0.1, 0.1, -0.1]])
    return q


def test_integrate_master_conserves_and_matches_expm():
    from scipy.linalg import expm

    q = _q3()
    t = np.linspace(0, 20, 41)
    e = integrate_master(q, [1, 0, 0], t)
    assert np.allclose(e.sum(0), 1.0)
    assert np.allclose(e[:, 10], expm(q * t[10]) @ [1, 0, 0])
    with pytest.raises(ValueError, match="finite"):
        integrate_master(np.full((2, 2), np.nan), [1, 0], t)


def test_procedure1_recovers_initial_rates():
    q = _q3()
    t = np.arange(200) * 0.001
    e = integrate_master(q, [1, 0, 0], t)
    col, se = fit_procedure1(t, e, 0, n_steps=80)
    assert np.allclose(col, q[:, 0], rtol=2e-2)
    assert np.all(se < 1e-3)
    Q = assemble_q({0: col}, 3)
    assert np.allclose(Q[:, 0], col) and np.isnan(Q[0, 1])


def test_procedure2_exact_forms():
    t = np.linspace(0, 30, 241)
    (x1, y1), _ = fit_procedure2_decay(t, np.exp(-0.3579 * t) + 0.3159)
    assert np.isclose(x1, 0.3579, rtol=1e-5) and np.isclose(y1, 0.3159, rtol=1e-5)
    (x1c, y1c), _ = fit_procedure2_decay(t, 0.7 * np.exp(-0.2 * t) + 0.3, "consistent")
    assert np.isclose(x1c, 0.2, rtol=1e-5) and np.isclose(y1c, 0.3, rtol=1e-5)
    (x2, y2), se = fit_procedure2_rise(t, 0.1215 * (1 - np.exp(-t / 2.364)))
    assert np.isclose(x2, 0.1215, rtol=1e-5) and np.isclose(y2, 2.364, rtol=1e-5)
    e = np.stack([np.exp(-0.3 * t) + 0.2, 0.1 * (1 - np.exp(-t / 2.0))])
    col, par = procedure2_column(t, e, 0)
    assert np.allclose(col, [-0.3, 0.05], rtol=1e-4)


def test_master_distance():
    a = np.zeros((2, 4))
    b = np.ones((2, 4))
    per, tot = master_distance(a, b, bins=[1])
    assert np.allclose(per, [1.0]) and tot == 1.0
