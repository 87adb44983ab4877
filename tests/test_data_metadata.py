"""Every committed dataset describes itself: each variable and coordinate carries the CF
metadata its spec declares (long_name, units, reference; symbol where the thesis has one), the
file carries the CF global attributes beside the provenance, and the checksum covers it all."""

from __future__ import annotations

import pytest

from granwave_core import datasets, store

COMMITTED = [s for s in datasets.specs() if s.committed and "thesis" in s.profiles]
GLOBAL = ("Conventions", "title", "source", "references", "history", "comment")
PROVENANCE = ("dataset", "params", "seed", "model_version", "key", "git_commit", "created")


_OPENED: dict = {}


def _open(name):
    if name not in _OPENED:
        path = datasets.data_path(name, "thesis")
        _OPENED[name] = store.open_checked(path) if path.exists() else None
    return _OPENED[name]


@pytest.mark.parametrize("spec", COMMITTED, ids=lambda s: s.name)
def test_every_variable_is_described_as_its_spec_says(spec):
    ds = _open(spec.name)
    assert ds is not None, f"{spec.name}: no committed thesis file"
    names = {str(v) for v in ds.variables}
    assert names == set(spec.variables), (
        f"{spec.name}: undescribed {sorted(names - set(spec.variables))}, described but "
        f"absent {sorted(set(spec.variables) - names)}")
    for name in sorted(names):
        attrs = ds[name].attrs
        for k in ("long_name", "units", "reference"):
            assert str(attrs.get(k, "")).strip(), f"{spec.name}.{name} has no {k}"
        for k, v in spec.variables[name].items():
            if v not in (None, ""):
                assert attrs.get(k) == v, (f"{spec.name}.{name}.{k} is {attrs.get(k)!r} in the "
                                           f"file, {v!r} in the spec: run datasets.redescribe")


@pytest.mark.parametrize("spec", COMMITTED, ids=lambda s: s.name)
def test_cf_global_attributes_and_provenance(spec):
    ds = _open(spec.name)
    assert ds is not None
    for k in GLOBAL + PROVENANCE:
        assert str(ds.attrs.get(k, "")).strip(), f"{spec.name} has no global attribute {k}"
    assert ds.attrs["Conventions"].startswith("CF-")
    assert ds.attrs["title"].startswith(spec.name)
    assert "doi:10.3990/1.9789036546171" in ds.attrs["references"]
    assert f"granwave compute {spec.name} --profile thesis" in ds.attrs["history"]
    assert str(ds.attrs[store.CHECKSUM_ATTR]).startswith(f"{store.CHECKSUM_SCHEME}:")
