"""Tests of the dataset engine (granwave_core.datasets): declared specs, their collection,
fetch / get / verify flows and the derived build and fingerprint.

The chapters are kept out (``granwave_core.chapters.modules`` returns fake modules or none):
every spec here is a toy of ``_toy_blocks``.
"""

from __future__ import annotations

import dataclasses
import logging
import os
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest

from granwave_core import chapters, datasets
from granwave_core.datasets import (
    DatasetSpec,
    Run,
    data_path,
    fetch,
    get,
    get_spec,
    registered,
    resolve_profile,
    status,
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
RUN = Run(progress=False)


def toy_spec(**changes) -> DatasetSpec:
    return toy.toy_spec(**{"profiles": {"quick": QUICK, "thesis": THESIS}, **changes})


def direct_x(params, realizations) -> np.ndarray:
    """``x`` of each realization computed on its own, without the engine."""
    return np.array([toy.toy_block(range(r, r + 1), seed=params["seed"], n=params["n"])["x"][0]
                     for r in realizations])


def fake_module(name: str, *specs_) -> types.ModuleType:
    mod = types.ModuleType(name)
    mod.SPECS = list(specs_)
    return mod


@pytest.fixture(autouse=True)
def no_chapters(monkeypatch):
    """No chapter's specs (tests that want some replace ``modules`` again)."""
    monkeypatch.setattr(chapters, "modules", lambda kind: [])
    monkeypatch.delenv("GRANWAVE_PLUGINS", raising=False)
    toy.BUILD_CALLS.clear()


@pytest.fixture
def spec():
    with registered(toy_spec()) as s:
        yield s


def test_get_computes_stores_and_then_loads(spec, tmp_path, caplog):
    caplog.set_level(logging.INFO, logger="granwave")
    ds, action, reason = fetch("toy_ensemble", "quick", RUN, root=tmp_path)
    path = tmp_path / "quick" / "ch9" / "toy_ensemble.nc"
    assert path.exists() and data_path("toy_ensemble", "quick", tmp_path) == path
    assert action == "computed" and "does not exist" in reason
    assert len(toy.BUILD_CALLS) == 1 and "does not exist" in caplog.text
    a = ds.attrs
    assert a["dataset"] == "toy_ensemble" and a["model_version"] == "toy-1" and a["seed"] == 5
    assert a["key"] == dataset_key("toy_ensemble", QUICK, "toy-1") and a["realizations"] == 7
    assert a["note"] == "toy" and a["flag"] == 1  # reduction's attrs kept (bool stored as int)
    assert np.array_equal(ds["fp_x"].values, direct_x(QUICK, range(7)))
    assert not (tmp_path / ".checkpoints").exists() or not os.listdir(tmp_path / ".checkpoints")
    again, action, reason = fetch("toy_ensemble", "quick", RUN, root=tmp_path)
    assert action == "loaded" and reason == "fresh"
    assert len(toy.BUILD_CALLS) == 1  # loaded, not rebuilt
    assert again.identical(ds)  # computed and loaded datasets are the same object content
    assert get("toy_ensemble", "quick", root=tmp_path).identical(ds)  # default Run()
    assert status("toy_ensemble", "quick", root=tmp_path) == "fresh"
    assert status("toy_ensemble", "thesis", root=tmp_path) == "missing"


def test_parameter_change_is_stale(spec, tmp_path, caplog):
    get("toy_ensemble", "quick", RUN, root=tmp_path)
    changed = toy_spec(profiles={"quick": {**QUICK, "n": 5}, "thesis": THESIS})
    with registered(changed):
        assert status("toy_ensemble", "quick", root=tmp_path) == "stale"
        caplog.set_level(logging.INFO, logger="granwave")
        ds = get("toy_ensemble", "quick", RUN, root=tmp_path)
        assert "params changed: n: 4 -> 5" in caplog.text
        assert ds.sizes["k"] == 5 and len(toy.BUILD_CALLS) == 2


def test_model_version_change_is_stale(spec, tmp_path, caplog):
    get("toy_ensemble", "quick", RUN, root=tmp_path)
    with registered(toy_spec(model_version="toy-2")):
        caplog.set_level(logging.INFO, logger="granwave")
        ds = get("toy_ensemble", "quick", RUN, root=tmp_path)
    assert "model_version 'toy-1' -> 'toy-2'" in caplog.text
    assert ds.attrs["model_version"] == "toy-2" and len(toy.BUILD_CALLS) == 2


def test_corrupt_file_is_moved_aside_and_recomputed(spec, tmp_path, caplog):
    ds = get("toy_ensemble", "quick", RUN, root=tmp_path)
    path = data_path("toy_ensemble", "quick", tmp_path)
    raw = path.read_bytes()
    path.write_bytes(raw[: len(raw) // 2])  # truncated
    assert status("toy_ensemble", "quick", root=tmp_path) == "damaged"
    again, action, _ = fetch("toy_ensemble", "quick", RUN, root=tmp_path)
    assert action == "computed" and len(toy.BUILD_CALLS) == 2 and "damaged" in caplog.text
    aside = [f for f in os.listdir(path.parent) if f.startswith("toy_ensemble.nc.corrupt-")]
    assert len(aside) == 1 and (path.parent / aside[0]).read_bytes() == raw[: len(raw) // 2]
    assert again["fp_x"].equals(ds["fp_x"])


def test_recompute_forces_a_build(spec, tmp_path):
    get("toy_ensemble", "quick", RUN, root=tmp_path)
    _, action, reason = fetch("toy_ensemble", "quick", RUN, recompute=True, root=tmp_path)
    assert len(toy.BUILD_CALLS) == 2 and action == "computed" and reason == "recompute requested"


def test_interrupted_build_resumes_from_checkpoints(tmp_path):
    marks = tmp_path / "marks"
    marks.mkdir()
    params = {**QUICK, "marker_dir": str(marks), "fail_start": 3}
    with registered(toy_spec(profiles={"quick": params})):
        with pytest.raises(KeyboardInterrupt):
            get("toy_ensemble", "quick", RUN, root=tmp_path)
        assert not data_path("toy_ensemble", "quick", tmp_path).exists()
        ckpt = datasets.checkpoint_path("toy_ensemble", "quick", tmp_path)
        assert os.listdir(ckpt) == ["block-00000.npz"]
        ds = get("toy_ensemble", "quick", RUN, root=tmp_path)
        assert toy.calls(marks) == {0: 1, 3: 2, 6: 1}
        assert not ckpt.exists()  # removed after the final file is written
    assert np.array_equal(ds["fp_x"].values, direct_x(QUICK, range(7)))


def test_workers_give_identical_files(spec, tmp_path):
    a = get("toy_ensemble", "quick", RUN, root=tmp_path / "a")
    b = get("toy_ensemble", "quick", Run(workers=2, progress=False), root=tmp_path / "b")
    assert a.drop_attrs().identical(b.drop_attrs())
    assert a.attrs["key"] == b.attrs["key"]


def test_environment_variables(spec, tmp_path, monkeypatch):
    monkeypatch.setenv("GRANWAVE_DATA", str(tmp_path / "env"))
    get("toy_ensemble", "quick", RUN)
    assert (tmp_path / "env" / "quick" / "ch9" / "toy_ensemble.nc").exists()
    monkeypatch.delenv("GRANWAVE_PROFILE", raising=False)
    assert resolve_profile(None) == resolve_profile() == "thesis"
    monkeypatch.setenv("GRANWAVE_PROFILE", "quick")
    assert resolve_profile(None) == "quick"
    assert resolve_profile("thesis") == "thesis"  # an explicit profile wins
    get("toy_ensemble", None, RUN)  # profile None -> $GRANWAVE_PROFILE
    assert status("toy_ensemble", None) == "fresh" and len(toy.BUILD_CALLS) == 1
    assert data_path("toy_ensemble") == tmp_path / "env" / "quick" / "ch9" / "toy_ensemble.nc"
    monkeypatch.setenv("GRANWAVE_PROFILE", "huge")
    with pytest.raises(ValueError, match=r"GRANWAVE_PROFILE must be one of \['quick', 'thesis'\]"
                                         r", got 'huge'"):
        resolve_profile(None)
    with pytest.raises(ValueError, match="GRANWAVE_PROFILE"):
        get("toy_ensemble", None, RUN)
    with pytest.raises(ValueError, match="profile must be one of"):
        resolve_profile("bad name/x")


def test_default_data_root_is_the_repository_s_whatever_the_cwd(tmp_path, monkeypatch):
    monkeypatch.delenv("GRANWAVE_DATA", raising=False)
    monkeypatch.chdir(tmp_path)
    repo = Path(__file__).resolve().parent.parent
    assert datasets.data_root() == repo / "data" / "computed"
    assert datasets.data_root(tmp_path / "x") == tmp_path / "x"


def test_unknown_names_and_profiles(spec, tmp_path):
    with pytest.raises(ValueError,
                       match=r"unknown dataset 'nope'; known datasets: \[.*toy_ensemble"):
        get("nope", root=tmp_path)
    with registered(toy_spec(profiles={"quick": QUICK})):
        with pytest.raises(ValueError,
                           match=r"no profile 'thesis'; available profiles: \['quick'\]"):
            get("toy_ensemble", "thesis", root=tmp_path)
    assert not any(tmp_path.rglob("*"))


@pytest.mark.parametrize("changes, match", [
    (dict(name="bad name/x"), "spec.name"),
    (dict(profiles={"quick": {1: 2}}), "keys must be str"),
    (dict(profiles={}), "spec.profiles must be a non-empty dict"),
    (dict(model_version=""), "spec.model_version"),
    (dict(chapter=-1), "spec.chapter"),
    (dict(reduce=None), "spec.reduce must be callable"),
    (dict(block=3), "spec.block must be callable or None"),
    (dict(arguments="seed"), "spec.arguments must be callable or None"),
    (dict(fingerprint="x"), "spec.fingerprint must be a tuple of block-result keys"),
    (dict(block=None), r"spec.fingerprint names block results \('fp_first', 'x'\)"),
    (dict(committed="no"), "spec.committed must be a bool, got 'no'"),
])
def test_spec_validation(changes, match):
    with pytest.raises(ValueError, match=match):
        with registered(toy_spec(**changes)):
            pass
    assert "toy_ensemble" not in {s.name for s in datasets.specs()}


def test_registered_shadows_and_restores(monkeypatch):
    chapter_spec = toy_spec(description="chapter")
    monkeypatch.setattr(chapters, "modules",
                        lambda kind: [fake_module("fake_ch9_data", chapter_spec)]
                        if kind == "data" else [])
    assert get_spec("toy_ensemble") is chapter_spec
    with registered(toy_spec(description="outer"), toy.plain_spec()) as (outer, plain):
        assert get_spec("toy_ensemble") is outer and get_spec("toy_plain") is plain
        with registered(toy_spec(description="inner")):
            assert get_spec("toy_ensemble").description == "inner"
        assert get_spec("toy_ensemble").description == "outer"
        assert [s.name for s in datasets.specs()] == ["toy_ensemble", "toy_plain"]
    assert get_spec("toy_ensemble") is chapter_spec  # the chapter's spec again
    assert [s.name for s in datasets.specs()] == ["toy_ensemble"]
    with pytest.raises(RuntimeError):  # restored even when the body fails
        with registered(toy.plain_spec()):
            raise RuntimeError
    assert "toy_plain" not in {s.name for s in datasets.specs()}


def test_collect_refuses_a_name_declared_twice(monkeypatch):
    a = toy_spec(description="in ch8")
    mods = [fake_module("fake_ch8_data", a), fake_module("fake_ch9_data", toy_spec())]
    monkeypatch.setattr(chapters, "modules", lambda kind: mods if kind == "data" else [])
    with pytest.raises(ValueError, match=r"dataset 'toy_ensemble' is declared twice "
                                         r"\(in fake_ch9_data"):
        datasets._collect()
    with pytest.raises(ValueError, match="declared twice"):
        datasets.specs()
    mods[1] = fake_module("fake_ch9_data", a)  # the very same object twice: one spec
    assert datasets._collect() == {"toy_ensemble": a}
    mods[1] = fake_module("fake_ch9_data", {"name": "not a spec"})
    with pytest.raises(ValueError, match="spec must be a DatasetSpec, got dict"):
        datasets._collect()
    mods[1] = fake_module("fake_ch9_data", toy_spec(name="bad name/x"))
    with pytest.raises(ValueError, match="spec.name"):
        datasets._collect()


def test_plugin_modules_specs_are_collected(monkeypatch, tmp_path):
    plugin = fake_module("granwave_toy_plugin", toy.plain_spec(chapter=3),
                         toy_spec(name="toy_b", chapter=3))
    monkeypatch.setitem(sys.modules, "granwave_toy_plugin", plugin)
    monkeypatch.setattr(chapters, "modules",
                        lambda kind: [fake_module("fake_ch9_data", toy_spec())]
                        if kind == "data" else [])
    assert [s.name for s in datasets.specs()] == ["toy_ensemble"]
    monkeypatch.setenv("GRANWAVE_PLUGINS", " granwave_toy_plugin ,")
    assert [(s.chapter, s.name) for s in datasets.specs()] == [
        (3, "toy_b"), (3, "toy_plain"), (9, "toy_ensemble")]  # by chapter, then name
    ds = get("toy_plain", "quick", RUN, root=tmp_path)
    assert ds["y"].values.tolist() == [0.0, 2.0, 4.0]
    monkeypatch.setenv("GRANWAVE_PLUGINS", "granwave_no_such_plugin_module")
    with pytest.raises(ValueError, match="GRANWAVE_PLUGINS must name importable modules, got "
                                         "'granwave_no_such_plugin_module'"):
        datasets.specs()


def test_reduce_cannot_change_the_spec(tmp_path):
    with registered(toy_spec(reduce=toy.toy_reduce_mutating)) as s:
        get("toy_ensemble", "quick", RUN, root=tmp_path)
        assert s.profiles["quick"] == QUICK
        assert status("toy_ensemble", "quick", root=tmp_path) == "fresh"


def test_reduce_must_store_fingerprints(tmp_path):
    params = {"seed": 1, "realizations": 3, "block_size": 2, "n": 3, "scale": 2.0}
    with registered(toy_spec(reduce=toy.toy_reduce_plain, profiles={"quick": params})):
        with pytest.raises(ValueError, match="no fp_"):
            get("toy_ensemble", "quick", RUN, root=tmp_path)
    assert not (tmp_path / "quick" / "ch9").exists()  # nothing stored


def test_reduce_must_return_a_dataset(tmp_path):
    with registered(toy.plain_spec(reduce=lambda params, res: {"y": 1})):
        with pytest.raises(ValueError, match="must return an xarray.Dataset, got dict"):
            get("toy_plain", "quick", RUN, root=tmp_path)


def test_plain_dataset_without_block(tmp_path):
    seen = []

    def reduce(params, res):
        seen.append(res)
        return toy.toy_reduce_plain(params, res)

    with registered(toy.plain_spec(reduce=reduce)):
        ds, action, _ = fetch("toy_plain", "thesis", RUN, root=tmp_path)
        assert action == "computed" and seen == [None]  # no blocks: reduce gets None
        assert ds["y"].values.tolist() == [0.0, 2.0, 4.0, 6.0, 8.0]
        assert fetch("toy_plain", "thesis", RUN, root=tmp_path)[1] == "loaded"
        assert len(seen) == 1
        res = verify("toy_plain", root=tmp_path)  # $GRANWAVE_PROFILE unset: thesis
        assert res.ok and "no fingerprint" in res.message


def test_derived_build_and_fingerprint_are_the_blocks(spec, tmp_path):
    ds = get("toy_ensemble", "thesis", RUN, root=tmp_path)
    built = datasets.build(spec, THESIS, RUN)  # in memory, no provenance
    assert built.drop_attrs().identical(ds.drop_attrs())
    # the fingerprint of a realization is the block's output for that realization alone
    fp = datasets.fingerprint(spec, THESIS, [0, 5, 11])
    assert sorted(fp) == ["fp_first", "fp_x"]
    assert np.array_equal(fp["fp_x"], direct_x(THESIS, [0, 5, 11]))
    assert np.array_equal(fp["fp_first"], direct_x(THESIS, [0, 5, 11])[:, 0])
    for k, v in fp.items():
        assert v.tobytes() == ds[k].values[[0, 5, 11]].tobytes(), k


def test_count_and_block_size_forms(tmp_path):
    ref = datasets.build(toy_spec(), QUICK, RUN)
    params = {"seed": 5, "realizations": 7, "n": 4}  # no block_size key
    for count, block_size in [(lambda p: p["realizations"], 3), (7, lambda p: 3),
                              ("realizations", 3)]:
        s = toy_spec(count=count, block_size=block_size, profiles={"quick": params})
        got = datasets.build(s, params, RUN)
        assert got.drop_attrs().identical(ref.drop_attrs())
    assert toy_spec().n_units(QUICK) == 7 and toy_spec().n_per_block(QUICK) == 3
    other = datasets.build(toy_spec(block_size=2), QUICK, RUN)  # 4 blocks instead of 3
    assert other["fp_x"].equals(ref["fp_x"]) and np.allclose(other["mean"], ref["mean"])


# ------------------------------------------------------------------------------------------
# verify


def test_verify_ok_mismatch_missing_stale(spec, tmp_path):
    res = verify("toy_ensemble", "thesis", root=tmp_path)
    assert not res.ok and res.message.startswith("missing")
    get("toy_ensemble", "thesis", RUN, root=tmp_path)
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
    assert status("toy_ensemble", "thesis", root=tmp_path) == "fresh"
    res = verify("toy_ensemble", "thesis", root=tmp_path)
    assert not res.ok and "fp_x" in res.message and "fp_first" not in res.message
    with registered(toy_spec(model_version="toy-9")):
        res = verify("toy_ensemble", "thesis", root=tmp_path)
        assert not res.ok and res.message.startswith("stale")


def test_verify_catches_a_changed_block(spec, tmp_path):
    """Code that no longer computes what is stored (same key) fails verification."""
    get("toy_ensemble", "thesis", RUN, root=tmp_path)
    changed = toy_spec(arguments=lambda p: {**toy.toy_arguments(p), "seed": p["seed"] + 1})
    with registered(changed):
        assert status("toy_ensemble", "thesis", root=tmp_path) == "fresh"
        res = verify("toy_ensemble", "thesis", root=tmp_path)
    assert not res.ok and res.message.startswith("mismatch") and "fp_x" in res.message


def test_verify_with_a_callable_fingerprint(tmp_path):
    with registered(toy_spec(fingerprint=toy.toy_fingerprint)):
        get("toy_ensemble", "thesis", RUN, root=tmp_path)
        res = verify("toy_ensemble", "thesis", n_check=4, root=tmp_path)
    assert res.ok, res.message
    assert set(res.details["max_abs_diff"]) == {"fp_first", "fp_x"}


def test_verify_without_fingerprint(tmp_path):
    params = {"seed": 1, "realizations": 3, "block_size": 2, "n": 3, "scale": 2.0}
    with registered(toy_spec(reduce=toy.toy_reduce_plain, fingerprint=(),
                             profiles={"thesis": params})):
        get("toy_ensemble", "thesis", RUN, root=tmp_path)
        res = verify("toy_ensemble", root=tmp_path)
        assert res.ok and "no fingerprint" in res.message


def test_verify_all(spec, tmp_path):
    by_name = {r.name: r for r in verify_all("thesis", names=["toy_ensemble"], root=tmp_path)}
    assert not by_name["toy_ensemble"].ok  # thesis files must be committed
    quick = {r.name: r for r in verify_all("quick", root=tmp_path)}
    assert quick["toy_ensemble"].ok and quick["toy_ensemble"].skipped
    get("toy_ensemble", "quick", RUN, root=tmp_path)
    quick = {r.name: r for r in verify_all("quick", root=tmp_path)}
    assert quick["toy_ensemble"].ok and not quick["toy_ensemble"].skipped
    with registered(toy_spec(profiles={"thesis": THESIS})):
        (res,) = verify_all("quick", root=tmp_path)
        assert res.ok and res.skipped and "no profile 'quick'" in res.message


def test_a_crashing_fingerprint_is_a_failure_in_verify_all(tmp_path):
    def crash(params, realizations):
        raise RuntimeError("boom")

    with registered(toy_spec(fingerprint=crash)):
        get("toy_ensemble", "quick", RUN, root=tmp_path)
        (res,) = verify_all("quick", root=tmp_path)
    assert not res.ok and res.message == "error: RuntimeError: boom"


def test_importing_the_engine_imports_no_chapter():
    code = ("import sys, granwave_core.datasets, granwave_core.ensemble, granwave_core.cli; "
            "bad = [m for m in sys.modules if m.startswith('granwave_core.chapters.')]; "
            "assert not bad, bad")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=Path(__file__).resolve().parent.parent, timeout=60)
    assert out.returncode == 0, out.stderr


def test_spec_dataclass_is_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        toy_spec().name = "x"
