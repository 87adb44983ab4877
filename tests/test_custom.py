"""Custom datasets (``--set`` / ``params=``), CF description, and the integrity of everything
stored: attributes under the checksum, bounded opening, write errors, left-over files."""

from __future__ import annotations

import errno
import json
import os
import time

import h5netcdf
import numpy as np
import pytest
import xarray as xr

from granwave_core import chapters, cli, datasets, store
from granwave_core.datasets import CUSTOM, Param, check_params, data_path, registered
from granwave_core.store import CorruptDataError, atomic_write_netcdf, open_checked

try:
    import _toy_blocks as toy
except ImportError:  # tests/ imported as a package
    from tests import _toy_blocks as toy

PARAMS = dict(seed=2, realizations=6, block_size=2, n=3)
VARIABLES = {
    "mean": dict(long_name="mean over realizations", units="d0", symbol="\\bar x",
                 reference="toy Eq 1"),
    "total": dict(long_name="number of realizations", units="1", reference="toy"),
    "fp_first": dict(long_name="first component (fingerprint)", units="d0", reference="toy"),
    "fp_x": dict(long_name="vectors (fingerprint)", units="d0", reference="toy"),
    "realization": dict(long_name="realization index", units="1", reference="toy"),
    "k": dict(long_name="component", units="1", reference="toy"),
}


def _check_toy(p):
    if p["realizations"] % p["block_size"]:
        raise ValueError(f"realizations must be a multiple of block_size = {p['block_size']}, "
                         f"got {p['realizations']}")


SPEC = toy.toy_spec(
    name="toy_custom", chapter=8, model_version="custom-1",
    profiles={"quick": PARAMS, "thesis": dict(PARAMS, realizations=8)},
    parameters={"n": Param("vector length n", "int", lo=1, hi=50),
                "realizations": Param("ensemble size", "int", lo=2, hi=1000),
                "seed": Param("root seed", "int", lo=0)},
    check=_check_toy, variables=VARIABLES)


@pytest.fixture
def root(tmp_path, monkeypatch):
    monkeypatch.setenv("GRANWAVE_DATA", str(tmp_path))
    monkeypatch.delenv("GRANWAVE_PROFILE", raising=False)
    monkeypatch.delenv("GRANWAVE_PLUGINS", raising=False)
    monkeypatch.setattr(chapters, "modules", lambda kind: [])
    with registered(SPEC):
        yield tmp_path


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _files(root):
    return sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file())


# --- parameters ----------------------------------------------------------------------------


def test_check_params_parses_and_refuses(root):
    p = check_params(SPEC, {"n": "7", "realizations": 10}, "quick")
    assert p == dict(PARAMS, n=7, realizations=10)
    with pytest.raises(ValueError, match=r"no settable parameter 'm'; settable: n, "
                                         r"realizations, seed"):
        check_params(SPEC, {"m": 1})
    with pytest.raises(ValueError, match=r"toy_custom.n must be an integer in \[1, 50\], "
                                         r"got '500'"):
        check_params(SPEC, {"n": "500"})
    for bad in ("2.5", "x", "nan", True):
        with pytest.raises(ValueError, match="toy_custom.n must be an integer"):
            check_params(SPEC, {"n": bad})
    with pytest.raises(ValueError, match="multiple of block_size = 2, got 7"):
        check_params(SPEC, {"realizations": 7})
    plain = toy.plain_spec()
    with pytest.raises(ValueError, match="has no settable parameters"):
        check_params(plain, {"n": 2}, "quick")


def test_param_kinds_and_allowed():
    lst = Param("disorder list", "floats", lo=0, hi=0.9, min_len=1, max_len=4)
    spec = toy.toy_spec(name="toy_kinds", parameters={"xs": lst}, profiles={
        "quick": dict(PARAMS, xs=[0.1]), "thesis": dict(PARAMS, xs=[0.1])})
    assert check_params(spec, {"xs": "0.2, 0.4,0.8"}, "quick")["xs"] == [0.2, 0.4, 0.8]
    assert check_params(spec, {"xs": [0, 1 / 2]}, "quick")["xs"] == [0.0, 0.5]
    with pytest.raises(ValueError, match=r"in \[0, 0.9\], 1 to 4 values, got '0.95'"):
        check_params(spec, {"xs": "0.95"}, "quick")
    with pytest.raises(ValueError, match="5 values"):
        check_params(spec, {"xs": "0.1,0.2,0.3,0.4,0.5"}, "quick")
    assert Param("d", "str", choices=("normal", "uniform")).allowed() == \
        "one of 'normal', 'uniform'"
    assert Param("b", "bool").allowed() == "true or false"


# --- custom datasets -----------------------------------------------------------------------


def test_custom_dataset_is_content_keyed_and_never_shadows(root):
    ds = datasets.get("toy_custom", "quick", params={"n": 5})
    path = data_path("toy_custom", "quick", params={"n": 5})
    key = datasets.dataset_key("toy_custom", dict(PARAMS, n=5), "custom-1") \
        if hasattr(datasets, "dataset_key") else path.stem.rsplit("-", 1)[1]
    assert path == root / CUSTOM / "ch8" / f"toy_custom-{key}.nc" and path.exists()
    assert ds.sizes["k"] == 5 and ds.attrs["profile"] == CUSTOM
    assert json.loads(ds.attrs["overrides"]) == {"n": 5}
    assert "--set n=5" in ds.attrs["history"] and ds.attrs["compute_seconds"] >= 0
    assert not data_path("toy_custom", "quick").exists()  # the profile file is untouched
    assert datasets.status("toy_custom", "quick", params={"n": 5}) == "fresh"
    assert datasets.fetch("toy_custom", "quick", params={"n": 5})[1] == "loaded"
    assert datasets.verify("toy_custom", "quick", params={"n": 5}).ok
    # the same overrides on another base profile are another dataset
    assert data_path("toy_custom", "thesis", params={"n": 5}) != path
    # overrides equal to the profile are the profile's own file
    assert data_path("toy_custom", "quick", params={"n": 3}) == data_path("toy_custom", "quick")
    with datasets.using({"toy_custom": {"n": 5}}):
        assert datasets.get("toy_custom", "quick").sizes["k"] == 5
    assert datasets.get("toy_custom", "quick").sizes["k"] == 3
    (c,) = datasets.custom_files()
    assert (c.name, c.state, c.settings) == ("toy_custom", "fresh", "--set n=5")


def test_cli_set_params_and_bad_input(root, capsys):
    code, out, _ = run(capsys, "compute", "toy_custom", "--profile", "quick", "--set", "n=4",
                       "--set", "realizations=4", "--no-progress")
    assert code == 0 and "toy_custom: computed" in out and f"/{CUSTOM}/ch8/" in out
    before = _files(root)
    for argv, msg in [
        (["--set", "m=1"], "no settable parameter 'm'; settable: n, realizations, seed"),
        (["--set", "n=0"], "toy_custom.n must be an integer in [1, 50], got '0'"),
        (["--set", "n"], "key=value"),
        (["--set", "n=2", "--set", "n=3"], "given twice"),
        (["--set", "realizations=5"], "multiple of block_size"),
    ]:
        code, out, err = run(capsys, "compute", "toy_custom", "--no-progress", *argv)
        assert code == 2 and msg in err and len(err.strip().splitlines()) == 1, (argv, err)
    code, _, err = run(capsys, "compute", "toy_custom", "toy_custom", "--set", "n=2")
    assert code == 2 and "exactly one dataset" in err
    assert _files(root) == before  # nothing written by a refused command
    code, out, _ = run(capsys, "params", "toy_custom")
    assert code == 0 and "vector length n" in out and "an integer in [1, 50]" in out
    code, out, _ = run(capsys, "list")
    assert code == 0 and "custom datasets" in out and "--set n=4 --set realizations=4" in out
    assert run(capsys, "compute", "toy_custom", "--no-progress")[0] == 0  # the thesis file
    code, out, _ = run(capsys, "verify", "--custom")
    assert code == 0 and "2 ok, 0 failed" in out, out  # the thesis file and the custom one
    code, _, err = run(capsys, "figures", "--out", str(root / "f"), "--set", "n=3")
    assert code == 2 and "DATASET.KEY=VALUE" in err
    code, _, err = run(capsys, "claims", "--set", "nope.n=3")
    assert code == 2 and "unknown dataset 'nope'" in err


# --- CF description ------------------------------------------------------------------------


def test_describe_sets_variable_and_global_attributes(root):
    ds = datasets.get("toy_custom", "quick")
    for name, meta in VARIABLES.items():
        for k, v in meta.items():
            assert ds[name].attrs[k] == v
    assert ds.attrs["Conventions"].startswith("CF-")
    assert "Shrivastava" in ds.attrs["references"] and "toy_custom" in ds.attrs["title"]
    assert "granwave compute toy_custom --profile quick" in ds.attrs["history"]
    assert ds.attrs["dataset"] == "toy_custom"  # provenance kept beside CF


def _make_legacy(path):
    """Re-stamp a file with the data-only checksum of files written before attributes were
    covered (and drop its CF attributes), as the committed files were."""
    with h5netcdf.File(path, "a") as f:
        for k in ("Conventions", "history"):
            del f.attrs[k]
        f.attrs[store.CHECKSUM_ATTR] = store.data_checksum(path)


def test_redescribe_restamps_a_legacy_file_values_unchanged(root):
    ds0 = datasets.get("toy_custom", "thesis")
    path = data_path("toy_custom", "thesis")
    _make_legacy(path)
    assert datasets.status("toy_custom", "thesis") == "damaged"  # not silently accepted
    datasets.redescribe("toy_custom", "thesis")
    ds1 = open_checked(path)
    xr.testing.assert_identical(ds1.drop_attrs(deep=True), ds0.drop_attrs(deep=True))
    assert ds1.attrs["Conventions"].startswith("CF-") and ds1.attrs["key"] == ds0.attrs["key"]
    assert "re-described" in ds1.attrs["history"].splitlines()[-1]
    assert datasets.verify("toy_custom", "thesis").ok


# --- integrity of attributes ---------------------------------------------------------------


@pytest.mark.parametrize("edit", ["params", "seed", "scale_factor", "units", "coordinate_name"])
def test_attribute_edits_in_place_are_damage(root, edit, caplog):
    datasets.get("toy_custom", "quick")
    path = data_path("toy_custom", "quick")
    with h5netcdf.File(path, "a") as f:
        if edit == "params":
            f.attrs["params"] = f.attrs["params"].replace('"n":3', '"n":4')
        elif edit == "seed":
            f.attrs["seed"] = 99
        elif edit == "scale_factor":
            f.variables["mean"].attrs["scale_factor"] = 2.0
        elif edit == "units":
            f.variables["mean"].attrs["units"] = "t0"
        else:
            f.variables["k"].attrs["long_name"] = "something else"
    state, why = datasets.status("toy_custom", "quick", reason=True)
    assert state == "damaged" and "checksum mismatch" in why
    assert not datasets.verify("toy_custom", "quick").ok
    _, action, _ = datasets.fetch("toy_custom", "quick")
    assert action == "computed" and "moved aside" in caplog.text
    assert list(path.parent.glob("toy_custom.nc.corrupt-*"))  # kept, never deleted


def test_cli_list_and_verify_report_damage(root, capsys):
    datasets.get("toy_custom", "thesis")
    path = data_path("toy_custom", "thesis")
    with h5netcdf.File(path, "a") as f:
        f.attrs["seed"] = 7
    code, out, err = run(capsys, "list")
    assert code == 0 and "damaged" in out and "checksum mismatch" in err
    code, out, _ = run(capsys, "verify", "toy_custom")
    assert code == 1 and "damaged" in out


def test_probe_bounds_a_reader_that_hangs(root, monkeypatch):
    datasets.get("toy_custom", "quick")
    path = data_path("toy_custom", "quick")
    store.probe(path, timeout=20)  # an intact file passes
    monkeypatch.setattr(store, "raw_checksum", lambda p: time.sleep(60))  # inherited by the child
    t0 = time.monotonic()
    with pytest.raises(CorruptDataError, match="did not finish within 1 s"):
        store.probe(path, timeout=1)
    assert time.monotonic() - t0 < 10
    monkeypatch.setattr(store, "raw_checksum", lambda p: os._exit(9))
    with pytest.raises(CorruptDataError, match="the reader died"):
        store.probe(path, timeout=5)


def test_open_timeout_env_is_checked(monkeypatch):
    monkeypatch.setenv("GRANWAVE_OPEN_TIMEOUT", "soon")
    with pytest.raises(ValueError, match="GRANWAVE_OPEN_TIMEOUT must be a number"):
        store._open_timeout()


# --- write errors and left-overs -----------------------------------------------------------


def test_full_disk_is_one_line_and_keeps_the_old_file(root, monkeypatch):
    ds = datasets.get("toy_custom", "quick")
    path = data_path("toy_custom", "quick")
    before = path.read_bytes()

    def full(self, *a, **k):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", full)
    with pytest.raises(OSError, match=r"cannot write .*toy_custom.nc: no space left on the "
                                      r"device \(need up to .* MB, free .* MB\)") as exc:
        atomic_write_netcdf(ds, path)
    assert exc.value.errno == errno.ENOSPC and "\n" not in str(exc.value.strerror)
    assert path.read_bytes() == before
    assert [p.name for p in path.parent.iterdir()] == [path.name]


def test_too_little_free_space_is_refused_before_writing(root, monkeypatch):
    import shutil
    from collections import namedtuple

    ds = datasets.get("toy_custom", "quick")
    path = data_path("toy_custom", "quick")
    before = path.read_bytes()
    usage = namedtuple("usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda p: usage(10**9, 10**9 - 1000, 1000))
    with pytest.raises(OSError, match=r"no space left on the device \(need up to 1.0 MB, "
                                      r"free 0.0 MB\)"):
        atomic_write_netcdf(ds, path)
    assert path.read_bytes() == before and [p.name for p in path.parent.iterdir()] == [path.name]


def test_stale_temporaries_of_dead_writers_are_removed(root):
    datasets.get("toy_custom", "quick")
    path = data_path("toy_custom", "quick")
    dead = path.with_name(f".{path.name}.tmp-999999999-0123abcd")
    live = path.with_name(f".{path.name}.tmp-{os.getppid()}-0123abcd")
    other = path.with_name(".other.nc.tmp-999999999-0123abcd")
    for f in (dead, live, other):
        f.write_bytes(b"partial")
    datasets.fetch("toy_custom", "quick", recompute=True)
    assert not dead.exists() and live.exists() and other.exists()


def test_superseded_checkpoints_are_collected(root):
    ckpt = datasets.checkpoint_path("toy_custom", "quick")
    old = ckpt.with_name(f"toy_custom-quick-{'0' * 16}")
    keep = ckpt.with_name(f"toy_custom-thesis-{'0' * 16}")
    for d in (old, keep):
        d.mkdir(parents=True)
        (d / "block-00000.npz").write_bytes(b"x")
    datasets.get("toy_custom", "quick")
    assert not old.exists() and keep.exists() and not ckpt.exists()


def test_values_read_back_equal_what_was_written(root):
    ds = datasets.get("toy_custom", "quick")
    again = open_checked(data_path("toy_custom", "quick"))
    xr.testing.assert_identical(ds, again)
    assert np.isfinite(ds["mean"].values).all()


def test_figures_and_claims_take_a_custom_dataset(tmp_path, capsys, monkeypatch):
    """A real chapter figure drawn from a custom dataset (the cheap deterministic Chapter 1
    dispersion at N = 32): computed under custom/, the profile file untouched."""
    monkeypatch.delenv("GRANWAVE_PROFILE", raising=False)
    root = tmp_path / "data"
    code, out, err = run(capsys, "--data-root", str(root), "figures", "--out",
                         str(tmp_path / "fig"), "--only", "fig1_dispersion", "--profile",
                         "quick", "--set", "ch1_dispersion.n=32")
    assert code == 0, err
    assert (tmp_path / "fig" / "fig1_dispersion.png").stat().st_size > 1000
    (c,) = datasets.custom_files(root)
    assert (c.name, c.state, c.settings, c.base) == ("ch1_dispersion", "fresh", "--set n=32",
                                                      "quick")
    assert not (root / "quick" / "ch1").exists()  # (the figure also draws ch2_spectral)
    ds = open_checked(c.path)
    assert ds.attrs["history"].startswith(ds.attrs["created"]) and \
        "granwave compute ch1_dispersion --profile quick --set n=32" in ds.attrs["history"]
