"""Tests of the dataset registry and cache (granwave_core.datasets): get / verify flows."""

from __future__ import annotations

import dataclasses
import logging
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from granwave_core import datasets
from granwave_core.datasets import (
    DatasetSpec,
    data_path,
    default_profile,
    get,
    get_spec,
    register,
    registered,
    status,
    unregister,
    verify,
    verify_all,
)
from granwave_core.provenance import dataset_key
from granwave_core.store import atomic_write_netcdf, open_checked

try:
    import _toy_blocks as toy
except ImportError:  # tests/ imported as a package
    from tests import _toy_blocks as toy

QUICK = dict(seed=5, realizations=7, block_size=3, n=4)
THESIS = dict(seed=5, realizations=12, block_size=4, n=4)


def toy_spec(**changes) -> DatasetSpec:
    spec = DatasetSpec(name="toy_ensemble", chapter=9, description="toy ensemble",
                       model_version="toy-1", profiles={"quick": QUICK, "thesis": THESIS},
                       build=toy.toy_build, fingerprint=toy.toy_fingerprint,
                       figures=("Fig 9.1",))
    return dataclasses.replace(spec, **changes)


@pytest.fixture
def spec():
    toy.BUILD_CALLS.clear()
    with registered(toy_spec()) as s:
        yield s


def test_get_computes_stores_and_then_loads(spec, tmp_path, caplog):
    caplog.set_level(logging.INFO, logger="granwave")
    ds = get("toy_ensemble", "quick", root=tmp_path, progress=False)
    path = tmp_path / "quick" / "ch9" / "toy_ensemble.nc"
    assert path.exists() and data_path("toy_ensemble", "quick", tmp_path) == path
    assert len(toy.BUILD_CALLS) == 1 and "does not exist" in caplog.text
    a = ds.attrs
    assert a["dataset"] == "toy_ensemble" and a["model_version"] == "toy-1" and a["seed"] == 5
    assert a["key"] == dataset_key("toy_ensemble", QUICK, "toy-1") and a["realizations"] == 7
    assert a["note"] == "toy" and a["flag"] == 1  # builder attrs kept (bool stored as int)
    direct = np.array([toy.toy_block([r], seed=5, n=4)["x"][0] for r in range(7)])
    assert np.array_equal(ds["fp_x"].values, direct)
    assert not (tmp_path / ".checkpoints").exists() or not os.listdir(tmp_path / ".checkpoints")
    again = get("toy_ensemble", "quick", root=tmp_path, progress=False)
    assert len(toy.BUILD_CALLS) == 1  # loaded, not rebuilt
    assert again.identical(ds)  # computed and loaded datasets are the same object content
    assert status("toy_ensemble", "quick", root=tmp_path) == "fresh"
    assert status("toy_ensemble", "thesis", root=tmp_path) == "missing"


def test_parameter_change_is_stale(spec, tmp_path, caplog):
    get("toy_ensemble", "quick", root=tmp_path, progress=False)
    changed = toy_spec(profiles={"quick": {**QUICK, "n": 5}, "thesis": THESIS})
    with registered(changed):
        assert status("toy_ensemble", "quick", root=tmp_path) == "stale"
        caplog.set_level(logging.INFO, logger="granwave")
        ds = get("toy_ensemble", "quick", root=tmp_path, progress=False)
        assert "params changed: n: 4 -> 5" in caplog.text
        assert ds.sizes["k"] == 5 and len(toy.BUILD_CALLS) == 2


def test_model_version_change_is_stale(spec, tmp_path, caplog):
    get("toy_ensemble", "quick", root=tmp_path, progress=False)
    with registered(toy_spec(model_version="toy-2")):
        caplog.set_level(logging.INFO, logger="granwave")
        ds = get("toy_ensemble", "quick", root=tmp_path, progress=False)
    assert "model_version 'toy-1' -> 'toy-2'" in caplog.text
    assert ds.attrs["model_version"] == "toy-2" and len(toy.BUILD_CALLS) == 2


def test_corrupt_file_is_moved_aside_and_recomputed(spec, tmp_path, caplog):
    ds = get("toy_ensemble", "quick", root=tmp_path, progress=False)
    path = data_path("toy_ensemble", "quick", tmp_path)
    raw = path.read_bytes()
    path.write_bytes(raw[: len(raw) // 2])  # truncated
    assert status("toy_ensemble", "quick", root=tmp_path) == "corrupt"
    again = get("toy_ensemble", "quick", root=tmp_path, progress=False)
    assert len(toy.BUILD_CALLS) == 2 and "corrupt" in caplog.text
    aside = [f for f in os.listdir(path.parent) if f.startswith("toy_ensemble.nc.corrupt-")]
    assert len(aside) == 1 and (path.parent / aside[0]).read_bytes() == raw[: len(raw) // 2]
    assert again["fp_x"].equals(ds["fp_x"])


def test_recompute_forces_a_build(spec, tmp_path):
    get("toy_ensemble", "quick", root=tmp_path, progress=False)
    get("toy_ensemble", "quick", root=tmp_path, progress=False, recompute=True)
    assert len(toy.BUILD_CALLS) == 2


def test_interrupted_build_resumes_from_checkpoints(tmp_path):
    marks = tmp_path / "marks"
    marks.mkdir()
    params = {**QUICK, "marker_dir": str(marks), "fail_start": 3}
    toy.BUILD_CALLS.clear()
    with registered(toy_spec(profiles={"quick": params})):
        with pytest.raises(KeyboardInterrupt):
            get("toy_ensemble", "quick", root=tmp_path, progress=False)
        assert not data_path("toy_ensemble", "quick", tmp_path).exists()
        ckpt = datasets.checkpoint_path("toy_ensemble", "quick", tmp_path)
        assert os.listdir(ckpt) == ["block-00000.npz"]
        ds = get("toy_ensemble", "quick", root=tmp_path, progress=False)
        assert toy.calls(marks) == {0: 1, 3: 2, 6: 1}
        assert not ckpt.exists()  # removed after the final file is written
    ref = np.array([toy.toy_block([r], seed=5, n=4)["x"][0] for r in range(7)])
    assert np.array_equal(ds["fp_x"].values, ref)


def test_workers_give_identical_files(spec, tmp_path):
    a = get("toy_ensemble", "quick", root=tmp_path / "a", progress=False)
    b = get("toy_ensemble", "quick", root=tmp_path / "b", progress=False, workers=2)
    assert a.drop_attrs().identical(b.drop_attrs())
    assert a.attrs["key"] == b.attrs["key"]


def test_environment_variables(spec, tmp_path, monkeypatch):
    monkeypatch.setenv("GRANWAVE_DATA", str(tmp_path / "env"))
    get("toy_ensemble", "quick", progress=False)
    assert (tmp_path / "env" / "quick" / "ch9" / "toy_ensemble.nc").exists()
    monkeypatch.delenv("GRANWAVE_PROFILE", raising=False)
    assert default_profile() == "thesis"
    monkeypatch.setenv("GRANWAVE_PROFILE", "quick")
    assert default_profile() == "quick"
    get("toy_ensemble", None, progress=False)  # profile None -> $GRANWAVE_PROFILE
    assert status("toy_ensemble", None) == "fresh" and len(toy.BUILD_CALLS) == 1
    monkeypatch.setenv("GRANWAVE_PROFILE", "huge")
    with pytest.raises(ValueError, match=r"GRANWAVE_PROFILE must be one of \['quick', 'thesis'\]"):
        default_profile()


def test_unknown_names_and_profiles(spec, tmp_path):
    with pytest.raises(ValueError,
                       match=r"unknown dataset 'nope'; known datasets: \[.*toy_ensemble"):
        get("nope", root=tmp_path)
    with registered(toy_spec(profiles={"quick": QUICK})):
        with pytest.raises(ValueError,
                           match=r"no profile 'thesis'; available profiles: \['quick'\]"):
            get("toy_ensemble", "thesis", root=tmp_path)


def test_register_rules():
    s = toy_spec(name="toy_rules")
    try:
        register(s)
        register(s)  # the same object again: fine
        register(dataclasses.replace(s, description="re-imported"))  # same builder: fine
        with pytest.raises(ValueError, match="already registered"):
            register(dataclasses.replace(s, build=toy.toy_build_plain))
        register(dataclasses.replace(s, build=toy.toy_build_plain), replace=True)
        assert get_spec("toy_rules").build is toy.toy_build_plain
    finally:
        unregister("toy_rules")
    assert "toy_rules" not in datasets.REGISTRY
    with pytest.raises(ValueError, match="spec.name"):
        register(toy_spec(name="bad name/x"))
    with pytest.raises(ValueError, match="keys must be str"):
        register(toy_spec(profiles={"quick": {1: 2}}))
    with pytest.raises(ValueError, match="spec.build must be callable"):
        register(toy_spec(build=None))


def test_registered_restores_previous_spec():
    with registered(toy_spec(description="outer")):
        with registered(toy_spec(description="inner")):
            assert get_spec("toy_ensemble").description == "inner"
        assert get_spec("toy_ensemble").description == "outer"
    assert "toy_ensemble" not in datasets.REGISTRY


def test_builder_cannot_change_the_spec(tmp_path):
    with registered(toy_spec(build=toy.toy_build_mutating)) as s:
        get("toy_ensemble", "quick", root=tmp_path, progress=False)
        assert s.profiles["quick"] == QUICK
        assert status("toy_ensemble", "quick", root=tmp_path) == "fresh"


def test_builder_must_store_fingerprints(tmp_path):
    with registered(toy_spec(build=toy.toy_build_plain,
                             profiles={"quick": {"seed": 1, "n": 3, "scale": 2.0}})):
        with pytest.raises(ValueError, match="no fp_"):
            get("toy_ensemble", "quick", root=tmp_path, progress=False)


# ------------------------------------------------------------------------------------------
# verify


def test_verify_ok_mismatch_missing_stale(spec, tmp_path):
    res = verify("toy_ensemble", "thesis", root=tmp_path)
    assert not res.ok and res.message.startswith("missing")
    get("toy_ensemble", "thesis", root=tmp_path, progress=False)
    res = verify("toy_ensemble", "thesis", root=tmp_path)
    assert res.ok, res.message
    assert res.details["realizations"][0] == 0 and res.details["realizations"][-1] == 11
    assert len(res.details["realizations"]) == 3
    assert set(res.details["max_abs_diff"]) == {"fp_first", "fp_x"}
    assert verify("toy_ensemble", "thesis", n_check=6, root=tmp_path).details[
        "realizations"] == verify("toy_ensemble", "thesis", n_check=6, root=tmp_path).details[
        "realizations"]  # seeded choice
    # tamper with a stored fingerprint (file stays intact and fresh)
    path = data_path("toy_ensemble", "thesis", tmp_path)
    ds = open_checked(path)
    ds["fp_x"][-1, 0] = ds["fp_x"][-1, 0] + 1e-6
    atomic_write_netcdf(ds, path)
    res = verify("toy_ensemble", "thesis", root=tmp_path)
    assert not res.ok and "fp_x" in res.message and "fp_first" not in res.message
    with registered(toy_spec(model_version="toy-9")):
        res = verify("toy_ensemble", "thesis", root=tmp_path)
        assert not res.ok and res.message.startswith("stale")


def test_verify_without_fingerprint(tmp_path):
    with registered(toy_spec(build=toy.toy_build_plain, fingerprint=None,
                             profiles={"thesis": {"seed": 1, "n": 3, "scale": 2.0}})):
        get("toy_ensemble", "thesis", root=tmp_path, progress=False)
        res = verify("toy_ensemble", root=tmp_path)
        assert res.ok and "no fingerprint" in res.message


def test_verify_all(spec, tmp_path):
    by_name = {r.name: r for r in verify_all("thesis", names=["toy_ensemble"], root=tmp_path)}
    assert not by_name["toy_ensemble"].ok  # thesis files must be committed
    quick = {r.name: r for r in verify_all("quick", root=tmp_path)}
    assert quick["toy_ensemble"].ok and quick["toy_ensemble"].skipped
    get("toy_ensemble", "quick", root=tmp_path, progress=False)
    quick = {r.name: r for r in verify_all("quick", root=tmp_path)}
    assert quick["toy_ensemble"].ok and not quick["toy_ensemble"].skipped


def test_chapter_modules_are_loaded_lazily():
    code = ("import sys, granwave_core.datasets as d; "
            "assert not [m for m in sys.modules if m.startswith('granwave_core.datasets.')]; "
            "print(len(d.REGISTRY))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=Path(__file__).resolve().parent.parent, timeout=60)
    assert out.returncode == 0, out.stderr
    datasets._load_all()  # absent chapters are skipped; present ones register
    assert all(isinstance(s, DatasetSpec) for s in datasets.specs())
