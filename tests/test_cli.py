"""Tests of the ``granwave`` command (granwave_core.cli)."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
import types
from pathlib import Path

import pytest

from granwave_core import cli
from granwave_core.datasets import DatasetSpec, data_path, registered
from granwave_core.store import atomic_write_netcdf, open_checked

try:
    import _toy_blocks as toy
except ImportError:  # tests/ imported as a package
    from tests import _toy_blocks as toy

PARAMS = dict(seed=2, realizations=5, block_size=2, n=3)
SPEC = DatasetSpec(name="toy_cli", chapter=8, description="toy for the CLI",
                   model_version="cli-1", profiles={"quick": PARAMS, "thesis": PARAMS},
                   build=toy.toy_build, fingerprint=toy.toy_fingerprint,
                   figures=("Fig 8.1", "Table 8.2"))


@pytest.fixture
def root(tmp_path, monkeypatch):
    monkeypatch.setenv("GRANWAVE_DATA", str(tmp_path))
    monkeypatch.delenv("GRANWAVE_PROFILE", raising=False)
    with registered(SPEC):
        yield tmp_path


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _row(out: str, name: str) -> list[str]:
    return next(line.split() for line in out.splitlines() if line.startswith(name + " "))


def test_list_compute_verify(root, capsys):
    code, out, _ = run(capsys, "list")
    assert code == 0 and "name" in out.splitlines()[0]
    assert _row(out, "toy_cli")[:2] == ["toy_cli", "8"] and _row(out, "toy_cli")[-1] == "missing"
    assert "Fig 8.1, Table 8.2" in out
    code, out, _ = run(capsys, "compute", "toy_cli", "--no-progress")
    assert code == 0 and "toy_cli: computed" in out
    assert data_path("toy_cli", "thesis", root).exists()
    code, out, _ = run(capsys, "compute", "toy_cli", "--no-progress")
    assert code == 0 and "toy_cli: loaded" in out
    code, out, _ = run(capsys, "list")
    assert _row(out, "toy_cli")[-1] == "fresh"
    code, out, _ = run(capsys, "verify", "toy_cli")
    assert code == 0 and _row(out, "toy_cli")[1] == "ok"
    # a stored fingerprint that the code does not reproduce -> exit 1
    path = data_path("toy_cli", "thesis", root)
    ds = open_checked(path)
    ds["fp_first"][0] = ds["fp_first"][0] * 2 + 1
    atomic_write_netcdf(ds, path)
    code, out, _ = run(capsys, "verify", "toy_cli")
    assert code == 1 and _row(out, "toy_cli")[1] == "FAIL" and "mismatch" in out


def test_compute_profile_workers_recompute(root, capsys):
    code, out, _ = run(capsys, "compute", "toy_cli", "--profile", "quick", "--workers", "2",
                       "--no-progress")
    assert code == 0 and data_path("toy_cli", "quick", root).exists()
    code, out, _ = run(capsys, "compute", "toy_cli", "--profile", "quick", "--recompute",
                       "--no-progress")
    assert code == 0 and "computed" in out and "recompute requested" in out


def test_data_root_option(root, tmp_path, capsys):
    other = tmp_path / "other"
    code, _, _ = run(capsys, "--data-root", str(other), "compute", "toy_cli", "--no-progress")
    assert code == 0 and (other / "thesis" / "ch8" / "toy_cli.nc").exists()


@pytest.mark.parametrize("argv", [
    ["compute", "no_such_dataset"],
    ["compute", "all", "toy_cli"],
    ["compute", "toy_cli", "--workers", "-1"],
    ["compute", "toy_cli", "--profile", "huge"],
    ["verify", "no_such_dataset"],
    ["frobnicate"],
    [],
])
def test_usage_errors_exit_2(root, capsys, argv):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert "error" in err or "usage" in err


def test_unknown_dataset_message_lists_known(root, capsys):
    _, _, err = run(capsys, "compute", "no_such_dataset")
    assert "known datasets" in err and "toy_cli" in err


def _fake_claims():
    mod = types.ModuleType("granwave_core.claims")
    recs = [
        {"id": "ch8.A", "chapter": 8, "source": "Table 8.2", "description": "a speed",
         "thesis": 0.93, "ours": 0.9312, "uncertainty": 0.0004, "tolerance": 0.01,
         "status": "agrees", "errata": None, "reason": None},
        {"id": "ch8.B", "chapter": 8, "source": "Fig 8.1", "description": "a list",
         "thesis": [1, 2.5], "ours": [1.01, 2.49], "uncertainty": None, "tolerance": 0.05,
         "status": "disagrees", "errata": "E1", "reason": None},
        {"id": "ch8.C", "chapter": 8, "source": "Eq 8.3", "description": "text",
         "thesis": "localized", "ours": None, "uncertainty": None, "tolerance": None,
         "status": "not reproducible", "errata": None, "reason": "data not given"},
    ]
    mod.evaluate = lambda profile="thesis": [dict(r, profile=profile) for r in recs]
    mod.to_records = lambda results: [dict(r) for r in results]
    return mod


def test_claims_table_and_json(root, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "granwave_core.claims", _fake_claims())
    code, out, _ = run(capsys, "claims", "--json", "--profile", "quick")
    recs = json.loads(out)
    assert code == 0 and [r["id"] for r in recs] == ["ch8.A", "ch8.B", "ch8.C"]
    assert recs[0]["profile"] == "quick" and recs[1]["thesis"] == [1, 2.5]
    code, out, _ = run(capsys, "claims")
    lines = out.splitlines()
    assert code == 0 and lines[0].split()[:3] == ["id", "source", "thesis"]
    assert "0.9312 ± 0.0004" in out and "[1.01, 2.49]" in out and "not reproducible" in out
    header = lines[0]
    row_a = next(line for line in lines if line.startswith("ch8.A"))
    assert row_a.index("Table 8.2") == header.index("source")  # aligned columns
    assert row_a.index("agrees") == header.index("status")


def test_claims_module_missing(root, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "granwave_core.claims", None)
    code, out, err = run(capsys, "claims")
    assert code == 1 and "claims are not available" in err


def test_figures(root, capsys, monkeypatch, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def fig_toy(profile):
        fig, ax = plt.subplots()
        ax.set_title(profile)
        return fig

    mod = types.ModuleType("granwave_core.figures")
    mod.FIGURES = {"fig8_1": (fig_toy, ())}
    mod.render = lambda fig_id, profile, **kw: mod.FIGURES[fig_id][0](profile)
    monkeypatch.setitem(sys.modules, "granwave_core.figures", mod)
    code, out, _ = run(capsys, "figures", "--out", str(tmp_path / "figs"), "--profile", "quick")
    assert code == 0 and (tmp_path / "figs" / "fig8_1.png").stat().st_size > 0
    code, _, err = run(capsys, "figures", "--out", str(tmp_path / "figs"), "--only", "nope")
    assert code == 2 and "unknown figures" in err


def test_profile_from_environment(root, capsys, monkeypatch):
    monkeypatch.setenv("GRANWAVE_PROFILE", "quick")
    code, out, _ = run(capsys, "compute", "toy_cli", "--no-progress")
    assert code == 0 and data_path("toy_cli", "quick", root).exists()
    monkeypatch.setenv("GRANWAVE_PROFILE", "huge")
    code, _, err = run(capsys, "list")
    assert code == 2 and "GRANWAVE_PROFILE" in err


def test_python_dash_m_entry_point():
    out = subprocess.run([sys.executable, "-m", "granwave_core", "--help"], capture_output=True,
                         text=True, cwd=Path(__file__).resolve().parent.parent, timeout=60)
    assert out.returncode == 0 and "compute" in out.stdout and "claims" in out.stdout
    bad = subprocess.run([sys.executable, "-m", "granwave_core", "compute"], capture_output=True,
                         text=True, cwd=Path(__file__).resolve().parent.parent, timeout=60)
    assert bad.returncode == 2


def test_spec_dataclass_is_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        SPEC.name = "x"


# ------------------------------------------------------------------------------------------
# --scheduler (the dask path itself is tested in test_scaleout.py)


@pytest.mark.parametrize("address, message", [
    ("tcp://127.0.0.1:9", "cannot connect to the dask scheduler at 'tcp://127.0.0.1:9'"),
    ("nonsense", "must be 'tcp://host:port' or 'local:N', got 'nonsense'"),
    ("local:0", "got 'local:0'"),
])
def test_compute_bad_scheduler_exit_2_and_no_file(root, capsys, address, message):
    pytest.importorskip("distributed")
    path = data_path("toy_cli", "thesis", root)
    code, out, err = run(capsys, "compute", "toy_cli", "--scheduler", address,
                         "--connect-timeout", "0.5", "--no-progress")
    assert code == 2 and message in err and "granwave compute: error: --scheduler" in err
    assert not path.exists() and not [p for p in root.rglob("*") if p.is_file()]
    # an existing file is left alone by a failed --recompute
    assert run(capsys, "compute", "toy_cli", "--no-progress")[0] == 0
    before = path.read_bytes()
    code, _, _ = run(capsys, "compute", "toy_cli", "--recompute", "--scheduler", address,
                     "--connect-timeout", "0.5", "--no-progress")
    assert code == 2 and path.read_bytes() == before


def test_compute_workers_and_scheduler_are_exclusive(root, capsys):
    code, _, err = run(capsys, "compute", "toy_cli", "--workers", "2", "--scheduler", "local:2")
    assert code == 2 and "not allowed with" in err


def test_compute_help_documents_the_engines(capsys):
    code, out, _ = run(capsys, "compute", "--help")
    assert code == 0
    for text in ("--scheduler", "tcp://HOST:PORT", "local:N", "dask worker", "--workers N",
                 "bit-identical"):
        assert text in out, text


# ------------------------------------------------------------------------------------------
# corrupted files through `granwave compute`


@pytest.mark.parametrize("damage", ["flip", "truncate"])
def test_compute_moves_a_corrupt_file_aside_and_recomputes(root, capsys, damage, monkeypatch):
    import logging

    monkeypatch.setattr(logging.getLogger("granwave"), "handlers", [])  # log to this stderr
    assert run(capsys, "compute", "toy_cli", "--no-progress")[0] == 0
    path = data_path("toy_cli", "thesis", root)
    good = open_checked(path)
    if damage == "flip":
        toy.flip_in_chunk(path, "fp_x")
    else:
        path.write_bytes(path.read_bytes()[:-200])
    damaged = path.read_bytes()
    code, out, err = run(capsys, "list")
    assert _row(out, "toy_cli")[-1] == "corrupt"
    code, out, err = run(capsys, "compute", "toy_cli", "--no-progress")
    assert code == 0 and "toy_cli: computed" in out and "corrupt" in err
    aside = list(path.parent.glob("toy_cli.nc.corrupt-*"))
    assert len(aside) == 1 and aside[0].read_bytes() == damaged
    again = open_checked(path)
    assert again.attrs["granwave_sha256"] == good.attrs["granwave_sha256"]
    assert again.drop_attrs().identical(good.drop_attrs())
    code, out, _ = run(capsys, "verify", "toy_cli")
    assert code == 0 and _row(out, "toy_cli")[1] == "ok"
