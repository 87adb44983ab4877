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
    q_matrices,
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


def test_procedure2_rows_fit_only_those_bins_bit_for_bit():
    t = np.linspace(0, 30, 241)
    rates = [0.2, 0.3, 0.5]
    e = np.stack([np.exp(-0.3 * t) + 0.2] + [x * (1 - np.exp(-t / (2 + x))) for x in rates])
    col, par = procedure2_column(t, e, 0)
    col2, par2 = procedure2_column(t, e, 0, rows=(0, 2))
    assert np.array_equal(col2[[0, 2]], col[[0, 2]]) and np.array_equal(par2[[0, 2]], par[[0, 2]])
    assert np.isnan(col2[[1, 3]]).all() and np.isnan(par2[[1, 3]]).all()


def test_master_distance():
    a = np.zeros((2, 4))
    b = np.ones((2, 4))
    per, tot = master_distance(a, b, bins=[1])
    assert np.allclose(per, [1.0]) and tot == 1.0


def _transfer_matrix(n_bins=32, rate=1e-4, seed=0):
    """Random gains Q[s, r] >= 0 off the diagonal; columns sum to 0 (energy conserved)."""
    q = np.random.default_rng(seed).uniform(0.0, rate, (n_bins, n_bins))
    np.fill_diagonal(q, 0.0)
    return q - np.diag(q.sum(0))


def test_q_matrices_procedure1_recovers_q():
    """Oracle: responses e(t) = expm(Q t) e_r (Eq 3.42) to one mode per bin give back Q."""
    q = _transfer_matrix()
    modes = list(range(2, 127, 4))               # bin r is agitated by mode 2 + 4 r (N = 256)
    t = np.arange(0.0, 40.0 + 1e-9, 0.0625)
    e = np.stack([integrate_master(q, np.eye(32)[r], t) for r in range(32)])
    q1, q1_se, q2, par2 = q_matrices(e, t, modes, 256, step=2, proc2=False)
    assert np.allclose(q1, q, rtol=0.02, atol=2e-6)
    assert np.allclose(q1.sum(0), 0.0, atol=1e-12)
    assert np.all(q1_se < 1e-5)
    assert np.isnan(q2).all() and np.isnan(par2).all()
    # a bin that no mode agitates keeps a NaN column
    q1b = q_matrices(e[1:], t, modes[1:], 256, step=2, proc2=False)[0]
    assert np.isnan(q1b[:, 0]).all() and np.allclose(q1b[:, 1:], q1[:, 1:])


def test_q_matrices_procedure2_exact_forms():
    """Oracle: the printed Procedure-2 forms give Q[r, r] = -x1 and Q[s, r] = x2 / y2."""
    t = np.arange(0.0, 40.0 + 1e-9, 0.0625)
    x1, y1 = 0.3, 0.2
    x2 = np.linspace(0.01, 0.05, 32)
    y2 = np.linspace(1.0, 4.0, 32)
    e = x2[:, None] * (1.0 - np.exp(-t[None] / y2[:, None]))
    r = 21                                       # mode 85 of N = 256
    e[r] = np.exp(-x1 * t) + y1
    q1, _, q2, par2 = q_matrices(e[None], t, [85], 256, step=2)
    want = x2 / y2
    want[r] = -x1
    assert np.allclose(q2[:, r], want, rtol=1e-4)
    assert np.allclose(par2[r, r], [x1, y1], rtol=1e-4)
    assert np.isnan(q2[:, :r]).all() and np.isfinite(q1[:, r]).all()
