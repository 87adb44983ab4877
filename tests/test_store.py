"""Tests of granwave_core.store (checked netCDF files) and granwave_core.provenance."""

from __future__ import annotations

import json
import os
from collections import OrderedDict

import h5py
import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

from granwave_core import provenance as prov
from granwave_core.store import (
    CHECKSUM_ATTR,
    CorruptDataError,
    StaleDataError,
    atomic_path,
    atomic_write_netcdf,
    check_fresh,
    move_aside,
    open_checked,
    open_fresh,
)


def _dataset(n=200, m=500):
    rng = np.random.default_rng(0)
    return xr.Dataset(
        {"a": (("realization", "x"), rng.normal(size=(n, m))),  # incompressible: fills the file
         "b": (("x",), np.arange(m, dtype=np.int32)),
         "s": ((), 3.25),
         "ok": (("realization",), rng.random(n) > 0.5),
         "label": (("realization",), np.array([f"r{i}-ξ" for i in range(n)]))},
        coords={"realization": np.arange(n), "x": np.linspace(0, 1, m)},
        attrs={"params": json.dumps({"a": 1}), "n": 5, "f": 1.5, "flag": True,
               "nested": {"b": [1, 2], "a": "x"}, "none": None, "vec": [1.0, 2.0]},
    )


def _flip(path, offset, n=4):
    with open(path, "r+b") as f:
        f.seek(offset)
        b = bytearray(f.read(n))
        f.seek(offset)
        f.write(bytes(x ^ 0xFF for x in b))


def test_roundtrip_values_attrs_and_filters(tmp_path):
    ds = _dataset(20, 30)
    p = atomic_write_netcdf(ds, tmp_path / "sub" / "d.nc")
    assert p == tmp_path / "sub" / "d.nc" and os.listdir(p.parent) == ["d.nc"]  # no temp file
    got = open_checked(p)
    for v in ds.variables:
        assert np.array_equal(got[v].values, ds[v].values), v
        assert got[v].dtype == ds[v].dtype or ds[v].dtype.kind == "U", v
    assert got.attrs["n"] == 5 and type(got.attrs["n"]) is int
    assert got.attrs["f"] == 1.5 and got.attrs["flag"] == 1 and got.attrs["none"] == "none"
    assert json.loads(got.attrs["nested"]) == {"a": "x", "b": [1, 2]}
    assert list(got.attrs["vec"]) == [1.0, 2.0]
    assert got.attrs[CHECKSUM_ATTR].startswith("v2:") and len(got.attrs[CHECKSUM_ATTR]) == 67
    with h5py.File(p) as f:  # fletcher32 + gzip on every variable with a dimension
        for name in ("a", "b", "ok", "label", "realization", "x"):
            assert f[name].fletcher32, name
            assert f[name].compression == "gzip" and f[name].compression_opts == 4, name
        assert f["s"].shape == ()  # HDF5 cannot filter scalars: covered by the sha256
    # writing a loaded dataset again works (stale storage encodings are dropped)
    atomic_write_netcdf(got, tmp_path / "again.nc")
    again = open_checked(tmp_path / "again.nc")
    assert again.drop_attrs().identical(got.drop_attrs())
    assert again.attrs["nested"] == got.attrs["nested"] and again.attrs["n"] == 5


def test_file_is_closed_after_open_checked(tmp_path):
    p = atomic_write_netcdf(_dataset(5, 5), tmp_path / "d.nc")
    ds = open_checked(p)
    os.replace(p, tmp_path / "moved.nc")  # data stays usable, nothing holds the file
    assert float(ds["a"].sum()) == pytest.approx(float(_dataset(5, 5)["a"].sum()))
    with h5py.File(tmp_path / "moved.nc", "r+"):  # no other open handle blocks writing
        pass


def test_flipped_byte_in_chunk_is_detected_by_fletcher32(tmp_path):
    p = atomic_write_netcdf(_dataset(), tmp_path / "d.nc")
    with h5py.File(p) as f:
        info = f["a"].id.get_chunk_info(0)
    _flip(p, info.byte_offset + info.size // 2)
    with pytest.raises(CorruptDataError, match=str(p)) as exc:
        open_checked(p)
    assert "cannot be read" in str(exc.value)


def test_flipped_bytes_in_middle_of_file_are_detected(tmp_path):
    p = atomic_write_netcdf(_dataset(), tmp_path / "d.nc")
    size = p.stat().st_size
    assert size > 500_000
    _flip(p, size // 2)
    with pytest.raises(CorruptDataError, match="d.nc"):
        open_checked(p)


def test_flipped_byte_in_unfiltered_scalar_is_detected_by_sha256(tmp_path):
    ds = xr.Dataset({"s": ((), 123.456), "t": ((), 7.0)})
    p = atomic_write_netcdf(ds, tmp_path / "d.nc")
    with h5py.File(p) as f:
        off = f["s"].id.get_offset()
    assert off is not None  # contiguous storage outside the object header
    raw = p.read_bytes()
    assert raw[off:off + 8] == np.float64(123.456).tobytes()
    _flip(p, off + 2, 1)
    with pytest.raises(CorruptDataError, match="checksum mismatch"):
        open_checked(p)


@pytest.mark.parametrize("fraction", [0.1, 0.5, 0.9, 0.999])
def test_truncated_file_is_detected(tmp_path, fraction):
    p = atomic_write_netcdf(_dataset(50, 100), tmp_path / "d.nc")
    raw = p.read_bytes()
    p.write_bytes(raw[: int(len(raw) * fraction)])
    with pytest.raises(CorruptDataError, match="d.nc"):
        open_checked(p)


@pytest.mark.parametrize("content", [b"", b"garbage" * 100, b"\x89HDF\r\n\x1a\n" + b"\0" * 64])
def test_garbage_is_corrupt_and_missing_is_not_found(tmp_path, content):
    p = tmp_path / "bad.nc"
    p.write_bytes(content)
    with pytest.raises(CorruptDataError, match="bad.nc"):
        open_checked(p)
    with pytest.raises(FileNotFoundError):
        open_checked(tmp_path / "absent.nc")


def test_foreign_file_without_checksum(tmp_path):
    p = tmp_path / "foreign.nc"
    _dataset(4, 4).drop_attrs().to_netcdf(p, engine="h5netcdf")
    with pytest.raises(CorruptDataError, match=CHECKSUM_ATTR):
        open_checked(p)
    assert open_checked(p, require_checksum=False)["a"].shape == (4, 4)


def test_failed_write_leaves_old_file_and_no_temp(tmp_path, monkeypatch):
    p = atomic_write_netcdf(_dataset(4, 4), tmp_path / "d.nc")
    before = p.read_bytes()

    def boom(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr("granwave_core.store.raw_checksum", boom)
    with pytest.raises(KeyboardInterrupt):
        atomic_write_netcdf(_dataset(6, 6), p)
    assert p.read_bytes() == before and os.listdir(tmp_path) == ["d.nc"]
    with pytest.raises(ValueError, match="xarray.Dataset"):
        atomic_write_netcdf({"a": 1}, p)


def test_atomic_path_replaces_on_success_only(tmp_path):
    target = tmp_path / "sub" / "f.bin"
    with atomic_path(target) as tmp:
        assert tmp.parent == target.parent and tmp.name.startswith(".f.bin.tmp-")
        tmp.write_bytes(b"new")
        assert not target.exists()  # nothing visible until the body succeeded
    assert target.read_bytes() == b"new" and os.listdir(target.parent) == ["f.bin"]
    with pytest.raises(KeyboardInterrupt):
        with atomic_path(target) as tmp:
            tmp.write_bytes(b"partial")
            raise KeyboardInterrupt
    assert target.read_bytes() == b"new" and os.listdir(target.parent) == ["f.bin"]


def test_checkpoints_are_written_through_atomic_path(tmp_path, monkeypatch):
    """The block checkpoints of granwave_core.ensemble use the same atomic write: an
    interrupted write leaves no block file and no temporary file."""
    from granwave_core import ensemble

    def interrupted_savez(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(np, "savez", interrupted_savez)
    with pytest.raises(KeyboardInterrupt):
        ensemble._save_block(tmp_path / "block-00000.npz", {"a": np.zeros(2)}, range(0, 2), "s")
    assert os.listdir(tmp_path) == []
    monkeypatch.undo()
    ensemble._save_block(tmp_path / "block-00000.npz", {"a": np.ones(2)}, range(0, 2), "s")
    assert os.listdir(tmp_path) == ["block-00000.npz"]
    got = ensemble._load_block(tmp_path / "block-00000.npz", range(0, 2), "s")
    assert got is not None and got["a"].tolist() == [1.0, 1.0]


def test_check_fresh_and_move_aside(tmp_path):
    params = {"seed": 1, "n": 3}
    ds = xr.Dataset({"a": (("i",), np.zeros(3))},
                    attrs=prov.provenance("toy", params, 1, "v1", 3))
    p = atomic_write_netcdf(ds, tmp_path / "toy.nc")
    key = prov.dataset_key("toy", params, "v1")
    assert open_fresh(p, key).attrs["key"] == key
    with pytest.raises(StaleDataError, match=r"params changed: n: 3 -> 4"):
        check_fresh(ds, prov.dataset_key("toy", {"seed": 1, "n": 4}, "v1"),
                    params_json=prov.canonical_json({"seed": 1, "n": 4}))
    with pytest.raises(StaleDataError, match="model_version 'v1' -> 'v2'"):
        open_fresh(p, prov.dataset_key("toy", params, "v2"), model_version="v2")
    with pytest.raises(StaleDataError, match="no provenance key"):
        check_fresh(xr.Dataset(), key)
    aside = move_aside(p)
    assert not p.exists() and aside.name.startswith("toy.nc.corrupt-") and aside.exists()


# ------------------------------------------------------------------------------------------
# provenance


def test_provenance_attrs_are_netcdf_compatible():
    params = {"seed": 3, "xi": (0.1, 0.35), "n": np.int64(4), "w": np.float64(0.5)}
    a = prov.provenance("toy", params, 3, "v2", 10)
    assert set(a) == {"dataset", "params", "seed", "model_version", "key", "package_version",
                      "git_commit", "git_dirty", "library_versions", "created", "realizations",
                      "machine"}
    assert all(isinstance(v, (str, int, float)) for v in a.values())
    assert json.loads(a["params"]) == {"n": 4, "seed": 3, "w": 0.5, "xi": [0.1, 0.35]}
    assert a["key"] == prov.dataset_key("toy", params, "v2") and len(a["key"]) == 16
    libs = json.loads(a["library_versions"])
    assert {"python", "numpy", "scipy", "numba", "xarray", "h5netcdf", "h5py"} <= set(libs)
    assert a["git_dirty"] in ("true", "false", "unknown") and a["realizations"] == 10
    assert prov.provenance("toy", {}, None, "v", None)["seed"] == "none"


def test_dataset_key_canonicalization():
    k = prov.dataset_key("d", {"a": 1, "b": (0.1, 2)}, "v1")
    assert k == prov.dataset_key("d", OrderedDict([("b", [0.1, 2]), ("a", 1)]), "v1")
    assert k == prov.dataset_key("d", {"b": np.array([0.1, 2.0]).tolist()[:1] + [2], "a": 1},
                                 "v1")
    assert k == prov.dataset_key("d", {"a": np.int32(1), "b": (np.float64(0.1), np.int8(2))},
                                 "v1")
    assert k != prov.dataset_key("d", {"a": 1, "b": (0.1, 2)}, "v2")
    assert k != prov.dataset_key("e", {"a": 1, "b": (0.1, 2)}, "v1")
    assert k != prov.dataset_key("d", {"a": 1, "b": (0.1000000001, 2)}, "v1")
    with pytest.raises(ValueError, match="keys must be str"):
        prov.dataset_key("d", {1: 2}, "v1")
    with pytest.raises(ValueError, match="unsupported|must be str, bool"):
        prov.dataset_key("d", {"a": object()}, "v1")


_json = st.recursive(
    st.none() | st.booleans() | st.integers(-10**6, 10**6)
    | st.floats(allow_nan=False, allow_infinity=False) | st.text(max_size=5),
    lambda c: st.lists(c, max_size=3) | st.dictionaries(st.text(max_size=3), c, max_size=3),
    max_leaves=10,
)


@settings(max_examples=30, deadline=None)
@given(st.dictionaries(st.text(max_size=4), _json, max_size=5))
def test_key_ignores_dict_order_and_tuple_vs_list(params):
    def reorder(x):
        if isinstance(x, dict):
            return {k: reorder(x[k]) for k in reversed(list(x))}
        if isinstance(x, list):
            return tuple(reorder(v) for v in x)
        return x

    assert prov.dataset_key("d", params, "v") == prov.dataset_key("d", reorder(params), "v")
    assert json.loads(prov.canonical_json(params)) == json.loads(json.dumps(params))
