"""benchmarks/bench_data.py: the comparison of a regenerated dataset with the committed one,
and the --commit guard (profile thesis, clean tree)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("bench_data", ROOT / "benchmarks" / "bench_data.py")
bench_data = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bench_data)


def _ds(a, b, flag=(1, 2)):
    return xr.Dataset({"a": ("i", np.asarray(a, float)), "b": ("i", np.asarray(b, float)),
                       "flag": ("i", np.asarray(flag))}, coords={"i": [0, 1]})


def test_bit_identical_including_nan():
    x = _ds([1.0, np.nan], [2.0, 3.0])
    assert bench_data.compare(x, x.copy(deep=True)) == (True, 0.0, None)


def test_worst_variable_relative_to_its_own_scale():
    old, new = _ds([1.0, 2.0], [1e-7, 1e-7]), _ds([1.0, 2.0 + 2e-14], [1e-7, 1e-7 + 1e-16])
    same, rel, var = bench_data.compare(old, new)
    assert not same and var == "b" and abs(rel - 1e-9) < 1e-12  # 1e-16 on a scale of 1e-7


def test_integer_or_shape_change_is_infinite():
    assert bench_data.compare(_ds([1, 2], [3, 4]), _ds([1, 2], [3, 4], flag=(1, 3)))[1:] == \
        (float("inf"), "flag")
    assert bench_data.compare(_ds([1, 2], [3, 4]), _ds([1, 2], [3, 4]).drop_vars("b"))[1] == \
        float("inf")


def test_commit_needs_the_thesis_profile(monkeypatch, capsys):
    monkeypatch.setattr("sys.argv", ["bench_data.py", "--commit", "--profile", "quick"])
    assert bench_data.main() == 2
    err = capsys.readouterr().err
    assert err.startswith("error: --commit needs --profile thesis") and "'quick'" in err
    assert len(err.strip().splitlines()) == 1
