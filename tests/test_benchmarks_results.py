"""granwave_core.benchmarks reads the committed benchmark JSON files for book/performance.md."""

from __future__ import annotations

import json

import pytest

from granwave_core import benchmarks as gb


def test_missing_file_is_not_yet_measured(tmp_path):
    assert gb.load("bench_ch4_spectral", root=tmp_path) is None
    (row,) = gb.kernel_rows("bench_ch4_spectral", None)
    assert row["baseline"] == "not yet measured" and row["ratio"] is None


def test_load_reads_results_dir(tmp_path):
    (tmp_path / "benchmarks" / "results").mkdir(parents=True)
    (tmp_path / "benchmarks" / "results" / "bench_x.json").write_text(json.dumps({"a": 1}))
    assert gb.load("bench_x", root=tmp_path) == {"a": 1}


def test_flat_result_ratio_is_baseline_over_ours():
    (row,) = gb.kernel_rows("bench_y", {"benchmark": "y", "seconds_ours": 0.5,
                                        "seconds_direct": 2.0})
    assert row["ours_s"] == 0.5 and row["baseline_s"] == 2.0
    assert row["ratio"] == pytest.approx(4.0)
    assert row["baseline"] == "direct"


def test_recorded_speedup_wins_over_recomputed_ratio():
    (row,) = gb.kernel_rows("bench_ch2", {"benchmark": "ch2", "ours_seconds": 1.0,
                                          "baseline_seconds": 3.0, "speedup": 2.9})
    assert row["ratio"] == 2.9 and row["baseline"] == gb.BASELINES["bench_ch2"]


def test_sectioned_results_give_one_row_per_run():
    res = {"results": {"packing": [{"n": 8, "seconds": 1.0}],
                       "forces": [{"n": 8, "seconds_numba_list": 0.1,
                                   "seconds_naive_all_pairs": 5.0, "speedup": 50.0}]}}
    rows = gb.kernel_rows("bench_z", res)
    assert [r["kernel"] for r in rows] == ["packing (n = 8)", "forces (n = 8)"]
    assert rows[0]["baseline"] == "(timing only)" and rows[0]["ours_s"] == 1.0
    assert rows[1]["ours_s"] == 0.1 and rows[1]["baseline_s"] == 5.0
    assert rows[1]["ratio"] == 50.0 and rows[1]["baseline"] == "naive all pairs"


def test_hertz_rows_use_rate_ratios():
    res = {"R": 4, "N": 16, "results": {"numba kernel, 1 thread(s)": {"rate": 1.0},
                                        "numba kernel, 2 thread(s)": {"rate": 2.0}},
           "speedup_vs": {"numpy": 20.0}}
    (row,) = gb.kernel_rows("bench_hertz", res)
    assert row["kernel"].startswith("numba kernel, 2 thread(s)") and row["ratio"] == 20.0


def test_dataset_file_times_from_created_stamps(tmp_path):
    xr = pytest.importorskip("xarray")
    d = tmp_path / "thesis" / "ch9"
    d.mkdir(parents=True)
    for name, stamp in [("ch9_a", "2026-01-01T00:00:00+00:00"),
                        ("ch9_b", "2026-01-01T00:01:40+00:00"),
                        ("ch9_c", "2026-01-01T05:00:00+00:00")]:
        xr.Dataset({"x": ("i", [1.0])}, attrs={"created": stamp}).to_netcdf(
            d / f"{name}.nc", engine="h5netcdf")
    rows = gb.dataset_file_times("thesis", data_root=tmp_path)
    assert [(r["dataset"], r["seconds"]) for r in rows] == [
        ("ch9_a", None), ("ch9_b", 100.0), ("ch9_c", None)]


def test_ch4_spectral_rows():
    res = {"vdos": {"N": 64, "per_config": [{"seed": 0, "dense_seconds": 10.0}],
                    "kpm": [{"seed": 0, "n_moments": 256, "n_vectors": 8, "seconds": 0.5,
                             "speedup": 20.0}]},
           "vaf": {"N": 64, "chebyshev_seconds": 1.0,
                   "verlet": {"0.01": {"seconds": 3.0, "cost_ratio": 3.0}}}}
    kpm, vaf = gb.kernel_rows("bench_ch4_spectral", res)
    assert (kpm["ours_s"], kpm["baseline_s"], kpm["ratio"]) == (0.5, 10.0, 20.0)
    assert vaf["baseline"] == "Verlet, dt = 0.01" and vaf["ratio"] == 3.0
    res["waves"] = {"N": 32768, "rhos": [{"rho": 0.0, "identical": True}, {"rho": 1.0}],
                    "previous_projected_seconds": 100.0, "current_projected_seconds": 60.0,
                    "speedup": 100.0 / 60.0}
    *_, waves = gb.kernel_rows("bench_ch4_spectral", res)
    assert (waves["ours_s"], waves["baseline_s"]) == (60.0, 100.0)
    assert waves["baseline"].endswith("bit-identical") and "all 2 rho" in waves["kernel"]
    res["waves"]["rhos"][1]["identical"] = False
    assert "DIFFER" in gb.kernel_rows("bench_ch4_spectral", res)[-1]["baseline"]


def test_target_rows_pass_and_fail():
    res = {
        "bench_hertz": {"best_kernel_rate": 1.5e9, "targets": {"rate": 3e9},
                        "ceilings": {"sqrt_2_threads": 2.6e9},
                        "series_experiment": {"rates_cpu_1_thread": {"series": 6e8}}},
        "bench_ch2": {"ours_seconds": 25.0, "previous_seconds": 50.0,
                      "target": {"seconds": 30.0},
                      "cases": {"xi=0.5": {"max_rel_difference_vs_previous": 1e-14}}},
        "bench_ch4_spectral": {"vdos": {
            "rhos": [0.0, 1.0], "target": {"l1_of_mean": 0.02, "speedup": 20.0},
            "mean": [{"n_moments": m, "n_vectors": v, "configurations": 10, "passes": ok,
                      "rho=0": {"l1_of_mean": l1, "speedup": 30.0},
                      "rho=1": {"l1_of_mean": l1, "speedup": 30.0}}
                     for m, v, ok, l1 in ((512, 16, True, 0.01), (1024, 8, False, 0.03))]}},
        "bench_data": None,
    }
    hertz, ch2, vd, data = gb.target_rows(res)
    assert not hertz["passes"] and "2.6e+09/s on 2 idle cores" in hertz["note"]
    assert "front tracking" not in hertz["note"]
    res["bench_hertz"]["front_tracking"] = {"speedup": 1.6}
    assert gb.target_rows(res)[0]["note"].endswith("1.60x less CPU on Chapter 5's impulse")
    assert ch2["passes"] and ch2["measured"].startswith("25.0 s")
    assert vd["passes"] and vd["measured"].startswith("512 x 16")
    assert vd["current"].startswith("1024 x 8: L1 0.030/0.030")
    assert not data["passes"] and data["measured"] == "not yet measured" and data["note"] == ""
    res["bench_data"] = {"total_seconds": 1700.0, "datasets": [
        {"identical_to_committed": True, "max_rel_difference": 0.0},
        {"identical_to_committed": False, "max_rel_difference": 2e-14, "recommitted": True}]}
    data = gb.target_rows(res)[-1]
    assert data["passes"] and data["measured"] == "28.3 min"
    assert data["note"].startswith("1 of 2 bit-identical")
    assert "2.0e-14), 1 re-committed" in data["note"]
    assert "previous run" not in data["current"]
    res["bench_data_previous"] = {"total_seconds": 3186.0,
                                  "machine": {"git_commit": "e649c4c3a9a5a3ec"}}
    assert gb.target_rows(res)[-1]["current"].endswith("previous run of bench_data.py, at "
                                                       "e649c4c: 53.1 min")


def test_ch2_rows_per_case():
    case = {"ours_projected_10000_seconds": 20.0, "previous_projected_10000_seconds": 40.0,
            "speedup_vs_previous": 2.0, "ours_cpu_seconds_per_realization": 0.005,
            "baseline_cpu_seconds_per_realization": 0.1, "speedup_vs_baseline_cpu": 20.0}
    ens, one = gb.kernel_rows("bench_ch2", {"cases": {"xi=0.5": case}})
    assert (ens["ours_s"], ens["baseline_s"], ens["ratio"]) == (20.0, 40.0, 2.0)
    assert one["baseline"] == gb.BASELINES["bench_ch2"] and one["ratio"] == 20.0


def test_review_covers_exactly_what_the_run_left_alone():
    """Every dataset bench_data.py left alone (above 1e-10, not re-committed) is in the review
    file with the variables that moved, and its committed file now has clean provenance."""
    review = gb.load("bench_data_review") or {"reviewed": {}, "run": "bench_data.json"}
    data = gb.load(review["run"].removesuffix(".json"))  # the run the review is about
    if data is None:
        pytest.skip(f"{review['run']} not measured")
    left = {d["dataset"] for d in data["datasets"]
            if d["identical_to_committed"] is False and not d.get("recommitted")}
    assert set(review["reviewed"]) == left
    for name, entry in review["reviewed"].items():
        assert entry["variables"] and entry["reason"]
        attrs = gb.committed_provenance(name)
        assert attrs["git_dirty"] == "false" and len(attrs["git_commit"]) == 40, (name, attrs)
