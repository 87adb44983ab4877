"""Chapter 3 datasets, reductions and claims on tiny parameters (fast)."""

import warnings

import numpy as np
import pytest

from granwave_core import datasets
from granwave_core.chain import bin_of_mode, impulse_response, particle_energies
from granwave_core.chapters.ch3 import analysis as A
from granwave_core.chapters.ch3 import data as D

SPECS = {s.name: s for s in D.SPECS}
QUIET = datasets.Run(progress=False)

TINY_IMPULSE = dict(seed=1, n=64, v0=0.01, xi=[0.0, 0.2], t_max=64.0, n_t=512, stride=8,
                    n_early=16, snap_times=[16.0, 32.0], stiffness="hertz", realizations=4,
                    block_size=2)


def build(name, params):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # e.g. the t ~ 500 window is empty
        return datasets.build(SPECS[name], dict(params), QUIET)


@pytest.fixture(scope="module")
def impulse():
    return build("ch3_impulse", TINY_IMPULSE)


def test_impulse_dataset(impulse):
    # exact coefficients: total energy b_1 v0^2 / 2 of each realization
    b1 = np.array([D.chain_masses(1, r, 0.2, 64)[0] for r in range(4)])
    assert np.allclose(impulse["fp_e"].sel(xi=0.2), 0.5 * b1 * 0.01**2)
    assert np.allclose(impulse["R_mean"].isel(time_r=0), 1.0)
    assert np.allclose(impulse["te1_mean"].isel(time=0), impulse["fp_e"].mean("realization"),
                       rtol=1e-5)
    # the ordered chain is deterministic: its jackknife replicates equal the mean
    assert np.allclose(impulse["R_jk"].sel(xi=0.0), impulse["R_mean"].sel(xi=0.0), rtol=1e-6)
    assert impulse.sizes["block"] == 2


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_impulse_fingerprint_is_the_block_result(impulse):
    fp = datasets.fingerprint(SPECS["ch3_impulse"], TINY_IMPULSE, [1, 3])
    assert np.array_equal(fp["fp_e"], impulse["fp_e"].values[[1, 3]])


def test_impulse_blocks_independent_of_grouping():
    p = dict(TINY_IMPULSE, realizations=2, block_size=1)
    a = build("ch3_impulse", p)
    b = build("ch3_impulse", dict(p, block_size=2))
    assert np.allclose(a["R_mean"], b["R_mean"], rtol=1e-12)


def test_snapshot_energy_matches_direct_synthesis():
    b = D.chain_masses(1, 0, 0.2, 64)
    t = np.linspace(0, 64.0, 512)
    i = int(D.nearest(t, [32.0])[0])
    ds = impulse_response(b, 0.01, t[i:i + 2], stiffness="hertz")
    te = particle_energies(b, ds.u.values, ds.v.values)[2][:, 0]
    te_snap, _, _, te1 = D.impulse_one(b, dict(TINY_IMPULSE))
    assert np.allclose(te_snap[1], te, rtol=1e-10, atol=1e-20)
    assert np.isclose(te1[i], te[0], rtol=1e-10, atol=1e-20)


def test_residual_dataset_and_fingerprint():
    p = dict(seed=1, n=64, v0=0.01, xi=[0.1, 0.3], t_max=600.0, n_t=1200,
             stiffness="hertz", realizations=2, block_size=1)
    ds = build("ch3_residual", p)
    assert np.array_equal(ds["fp_te1"], ds["te1_win"])
    assert np.all(ds["te1_win"] < ds["e0"]) and np.all(ds["te1_win"] > 0)
    fp = datasets.fingerprint(SPECS["ch3_residual"], p, [1])
    assert np.array_equal(fp["fp_te1"], ds["fp_te1"].values[[1]])


def test_centre_ordered_is_symmetric():
    p = dict(seed=1, n=65, v0=0.01, xi=[0.0, 0.3], t_max=30.0, n_t=64, snap_times=[20.0],
             stiffness="hertz", realizations=2, block_size=1, method="chebyshev")
    ds = build("ch3_centre", p)
    modes = build("ch3_centre", dict(p, method="modes"))  # the eigenmode sum: same energies
    np.testing.assert_allclose(ds["te_mean"].values, modes["te_mean"].values, rtol=0,
                               atol=1e-12 * float(np.abs(modes["te_mean"]).max()))
    assert A.asymmetry(ds["te_mean"].sel(xi=0.0).values[0], 33) < 1e-8
    assert A.asymmetry(ds["te_mean"].sel(xi=0.3).values[0], 33) > 1e-3


def test_standing_q_columns_conserve_energy():
    p = dict(seed=1, n=32, xi=0.35, u0=0.01, modes=[2, 6, 10], featured_modes=[6],
             t_fine=10.0, dt_fine=0.0625, t_long=20.0, dt_long=0.5, dt_q=0.125,
             stiffness="hertz", realizations=2, block_size=1)
    ds = build("ch3_standing", p)
    assert np.allclose(ds["e_fine"].sum("bin"), 1.0, atol=1e-5)
    q1 = ds["q1"].values
    for m in (2, 6, 10):
        r = bin_of_mode(m, 32)
        # e_r = 1 - Q t and sum_s e_s = 1: the fitted column sums to 0 (up to e(0) != 1)
        assert abs(np.nansum(q1[:, r])) < 1e-6
    assert np.isnan(q1[:, 31]).all()


def test_standing_single_dataset_and_fingerprint():
    p = dict(SPECS["ch3_standing_single"].params("quick"), n=32, t_max=20.0, n_t=41,
             spec_modes=[5, 9], t_spec=8.0, n_spec=17)
    ds = build("ch3_standing_single", p)
    assert ds.sizes["realization"] == 1 and ds["u"].shape == (2, 32, 41)
    assert np.allclose(ds["e_hat"].sum("bin"), 1.0, atol=1e-5)
    # energy conserved (Eq 3.33 summed over particles)
    e = ds["te"].values.sum(1)
    assert np.allclose(e, e[:, :1], rtol=1e-5)
    fp = datasets.fingerprint(SPECS["ch3_standing_single"], p, [0])
    assert np.array_equal(fp["fp_u"], ds["fp_u"].values)


def test_peak_ratio_and_power_law_helpers():
    p = np.arange(1, 1025)
    te = np.where(p < 920, p ** -1.5, 0.0) + np.exp(-((p - 900) / 10.0) ** 2) * 1e-3
    src, front = A.peak_ratios(te)
    assert src > 1 and front > 1
    groups = A.log_bins(1024)
    assert abs(A._alpha(p ** -1.3, groups) - 1.3) < 0.01  # group means vs centres


def test_specs_declared_and_quick_profiles():
    assert set(SPECS) == {"ch3_impulse", "ch3_residual", "ch3_centre", "ch3_standing",
                          "ch3_standing_single", "ch3_master"}
    names = {s.name for s in datasets.specs() if s.chapter == 3}
    assert set(SPECS) <= names
    sp = SPECS["ch3_impulse"]
    assert sp.params("thesis")["realizations"] == 500
    assert sp.params("quick")["realizations"] < 10


def test_thesis_values_transcribed():
    from granwave_core.chain import bin_index
    from granwave_core.chapters.ch3.claims import thesis_scalars

    th = thesis_scalars()
    assert th["ch3.Q.bin22.QRR"]["value"] == 0.0834
    assert th["ch3.Q.bin18to22.y2"]["value"] == 2.5488
    assert int(bin_index(2.0781)) + 1 == 22 and int(bin_index(1.7114)) + 1 == 18
    assert int(bin_index(1.3990)) + 1 == 15


TINY_STANDING = dict(seed=1, n=32, xi=0.35, u0=0.01, modes=[2, 6, 10], featured_modes=[6],
                     t_fine=10.0, dt_fine=0.0625, t_long=20.0, dt_long=0.5, dt_q=0.125,
                     stiffness="hertz", realizations=4, block_size=2)


def test_master_dataset_pairs_with_standing_and_master_test():
    st = build("ch3_standing", TINY_STANDING)
    p = {k: v for k, v in TINY_STANDING.items() if k not in ("featured_modes", "dt_q")}
    ms = build("ch3_master", dict(p, modes=[6, 10]))
    # same realizations and blocks: identical means, replicates aligned with Q's
    assert np.allclose(ms["e_long"].sel(mode=6), st["e_long"].sel(mode=6), atol=1e-6)
    assert ms.sizes["block"] == st.sizes["block"] == 2
    fp = datasets.fingerprint(SPECS["ch3_master"], dict(p, modes=[6, 10]), [2])
    assert np.array_equal(fp["fp_e"], ms["fp_e"].values[[2]])
    q = np.nan_to_num(st["q1"].values)
    st = st.assign(q1=(("bin_to", "bin_from"), q),
                   q1_jk=(("block", "bin_to", "bin_from"), np.nan_to_num(st["q1_jk"].values)))
    r = A.master_test(ms, st, 6, "q1", t_max=20.0)
    assert np.allclose(r["pred"][:, 0], r["sim"][:, 0])
    assert r["d"] >= 0 and r["se_skill"] >= 0 and r["d_noise"] > 0
    # Q = 0 is the null itself: the prediction is the frozen initial distribution
    z = st.assign(q1=st["q1"] * 0.0, q1_jk=st["q1_jk"] * 0.0)
    r0 = A.master_test(ms, z, 6, "q1", t_max=20.0)
    assert np.isclose(r0["d"], r0["d_frozen"]) and r0["se_skill"] < 1e-12


def test_procedure1_fit_forms():
    t = np.arange(80) * 0.125
    e = np.vstack([0.9 - 0.1 * t, 0.05 + 0.02 * t])
    for form in ("leakage", "free"):
        qrr, qrs = A._p1_numbers(t, e, 0, 1, 80, form)
        assert np.isclose(qrr, 0.1) and np.isclose(qrs, 0.02)
    qrr, qrs = A._p1_numbers(t, e, 0, 1, 80, "origin")   # through 1 and 0: biased upwards
    assert qrr > 0.1 and qrs > 0.02
    with pytest.raises(ValueError):
        A._p1_numbers(t, e, 0, 1, 80, "other")


def test_residual_readings_normalisation():
    p = dict(seed=1, n=64, v0=0.01, xi=[0.1, 0.2, 0.3], t_max=600.0, n_t=1200,
             stiffness="hertz", realizations=4, block_size=2)
    ds = build("ch3_residual", p)
    g_raw = A.residual_exponent(ds)[0]
    g_e0 = A.residual_exponent(ds, norm="e0")[0]
    assert np.isfinite(g_raw) and np.isfinite(g_e0) and g_raw != g_e0
    with pytest.raises(ValueError):
        A.residual_exponent(ds, norm="other")
    names = [r[0] for r in A.residual_readings(ds)]
    assert names[0] == "te1_win, raw, all" and len(names) == 16


def test_speed_ratio_and_local_exponent_replicates(impulse):
    sp = A.speed_ratio(impulse, early=(2, 10), late=(20, 40))
    le = A.local_exponent(impulse, (2, 20))
    for d in (sp, le):
        assert set(d) == {0.0, 0.2}
        v, se, jk = d[0.2]
        assert jk.shape == (impulse.sizes["block"],) and se >= 0


def test_centre_claim_is_not_decisive_by_construction():
    from granwave_core.chapters.ch3 import claims as K

    p = dict(seed=1, n=65, v0=0.01, xi=[0.1, 0.35], t_max=30.0, n_t=64, snap_times=[20.0],
             stiffness="hertz", realizations=2, block_size=1, method="chebyshev")
    cen = build("ch3_centre", p)
    cen = cen.assign_coords(snap=[750.0])
    r = K._centre(K.thesis_scalars(), cen)
    assert r.status == "not decisive" and r.null_rejected is False and "construction" in r.reason
