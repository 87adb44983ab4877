"""Tests of the ``granwave`` command (granwave_core.cli)."""

from __future__ import annotations

import json
import subprocess
import sys
import types
from pathlib import Path

import pytest

from granwave_core import chapters, cli
from granwave_core import claims as claims_module
from granwave_core.datasets import data_path, registered
from granwave_core.store import atomic_write_netcdf, open_checked

try:
    import _toy_blocks as toy
except ImportError:  # tests/ imported as a package
    from tests import _toy_blocks as toy

PARAMS = dict(seed=2, realizations=5, block_size=2, n=3)
SPEC = toy.toy_spec(name="toy_cli", chapter=8, description="toy for the CLI",
                    model_version="cli-1", profiles={"quick": PARAMS, "thesis": PARAMS},
                    figures=("Fig 8.1", "Table 8.2"))


@pytest.fixture
def root(tmp_path, monkeypatch):
    """$GRANWAVE_DATA = tmp_path, no $GRANWAVE_PROFILE; the toy spec and no chapter."""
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


RECORDS = [
    {"id": "ch8.A", "chapter": 8, "source": "Table 8.2", "description": "a speed",
     "thesis": 0.93, "ours": 0.9312, "uncertainty": 0.0004, "tolerance": 0.01,
     "status": "agrees", "errata": None, "reason": None},
    {"id": "ch8.B", "chapter": 8, "source": "Fig 8.1", "description": "a list",
     "thesis": [1, 2.5], "ours": [1.01, 2.49], "uncertainty": None, "tolerance": 0.05,
     "status": "disagrees", "errata": "E1", "reason": None},
    {"id": "ch8.C", "chapter": 8, "source": "Eq 8.3", "description": "text",
     "thesis": "localized", "ours": None, "uncertainty": None, "tolerance": None,
     "status": "not reproducible", "errata": None, "reason": "data not given"},
    {"id": "ch8.D", "chapter": 8, "source": "Sec 8.4", "description": "a yes/no",
     "thesis": True, "ours": False, "uncertainty": None, "tolerance": None,
     "status": "disagrees", "errata": None, "reason": None},
]


@pytest.fixture
def fake_claims(monkeypatch):
    """claims.evaluate replaced by one returning :data:`RECORDS`; the calls are recorded."""
    seen = []

    def evaluate(profile=None, chapters=None, *, root=None):
        seen.append(dict(profile=profile, root=root))
        return [dict(r, profile=profile) for r in RECORDS]

    monkeypatch.setattr(claims_module, "evaluate", evaluate)
    monkeypatch.setattr(claims_module, "to_records", lambda results: [dict(r) for r in results])
    return seen


def test_claims_table_and_json(root, capsys, fake_claims):
    code, out, _ = run(capsys, "claims", "--json", "--profile", "quick")
    recs = json.loads(out)
    assert code == 0 and [r["id"] for r in recs] == ["ch8.A", "ch8.B", "ch8.C", "ch8.D"]
    assert recs[0]["profile"] == "quick" and recs[1]["thesis"] == [1, 2.5]
    code, out, _ = run(capsys, "claims")
    lines = out.splitlines()
    assert code == 0 and lines[0].split()[:3] == ["id", "source", "thesis"]
    assert "0.9312 ± 0.0004" in out and "not reproducible" in out
    # the one terminal formatter (granwave_core._format.fmt, significant digits)
    row = {line.split()[0]: line for line in lines if line.startswith("ch8.")}
    assert "1, 2.5" in row["ch8.B"] and "1.01, 2.49" in row["ch8.B"] and "[" not in out
    assert row["ch8.C"].split()[3:5] == ["localized", "-"]  # None (source "Eq 8.3")
    assert row["ch8.D"].split()[3:5] == ["yes", "no"]  # booleans
    header = lines[0]
    assert row["ch8.A"].index("Table 8.2") == header.index("source")  # aligned columns
    assert row["ch8.A"].index("agrees") == header.index("status")
    assert "1 agrees, 2 disagrees, 1 not reproducible (thesis)" in out
    assert [c["profile"] for c in fake_claims] == ["quick", "thesis"]


def test_claims_honour_data_root(root, capsys, fake_claims, tmp_path):
    other = tmp_path / "other"
    code, _, _ = run(capsys, "--data-root", str(other), "claims", "--profile", "quick")
    assert code == 0 and fake_claims[-1] == dict(profile="quick", root=str(other))
    code, _, _ = run(capsys, "claims", "--json")
    assert code == 0 and fake_claims[-1] == dict(profile="thesis", root=None)  # $GRANWAVE_DATA


@pytest.fixture
def toy_figures(monkeypatch):
    """A chapter whose only figure draws the toy dataset; the figures drawn are recorded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    drawn = []

    def fig_toy(ds):
        drawn.append(ds)
        fig, ax = plt.subplots()
        ax.plot(ds["mean"].values)
        ax.set_title(ds.attrs["dataset"])
        return fig

    mod = types.ModuleType("fake_ch8_figures")
    mod.FIGURES = {"fig8_1": (fig_toy, ("toy_cli",))}
    monkeypatch.setattr(chapters, "modules", lambda kind: [mod] if kind == "figures" else [])
    return drawn


def test_figures(root, capsys, toy_figures, tmp_path):
    figs = tmp_path / "figs"
    code, out, _ = run(capsys, "figures", "--out", str(figs), "--profile", "quick")
    assert code == 0 and (figs / "fig8_1.png").stat().st_size > 0 and "fig8_1:" in out
    assert len(toy_figures) == 1 and toy_figures[0].attrs["dataset"] == "toy_cli"
    assert data_path("toy_cli", "quick", root).exists()  # the dataset came from the data root
    code, _, _ = run(capsys, "figures", "--out", str(figs), "--format", "svg")  # thesis
    assert code == 0 and (figs / "fig8_1.svg").read_text().lstrip().startswith("<?xml")
    code, _, err = run(capsys, "figures", "--out", str(figs), "--only", "nope")
    assert code == 2 and "unknown figures ['nope']; known: ['fig8_1']" in err


def test_figures_honour_data_root(root, capsys, toy_figures, tmp_path):
    other = tmp_path / "other"
    code, _, _ = run(capsys, "--data-root", str(other), "figures", "--out",
                     str(tmp_path / "figs"), "--profile", "quick")
    assert code == 0 and len(toy_figures) == 1
    assert (other / "quick" / "ch8" / "toy_cli.nc").exists()
    assert not data_path("toy_cli", "quick", root).exists()


def test_figures_bad_format_exits_2_before_rendering(root, capsys, toy_figures, tmp_path):
    figs = tmp_path / "figs"
    code, out, err = run(capsys, "figures", "--out", str(figs), "--format", "bogus")
    assert code == 2 and "invalid choice: 'bogus'" in err and out == ""
    assert not toy_figures and not figs.exists()  # nothing drawn, nothing written
    assert not any(root.rglob("*.nc"))  # no dataset computed either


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
    assert _row(out, "toy_cli")[-1] == "damaged"
    code, out, err = run(capsys, "compute", "toy_cli", "--no-progress")
    assert code == 0 and "toy_cli: computed" in out and "damaged" in err
    aside = list(path.parent.glob("toy_cli.nc.corrupt-*"))
    assert len(aside) == 1 and aside[0].read_bytes() == damaged
    again = open_checked(path)
    assert again.drop_attrs().identical(good.drop_attrs())
    code, out, _ = run(capsys, "verify", "toy_cli")
    assert code == 0 and _row(out, "toy_cli")[1] == "ok"


# ------------------------------------------------------------------------------------------
# bad input and faults: one line, the right exit code, nothing written


def test_data_root_that_is_a_file_is_a_usage_error(root, capsys, tmp_path):
    f = tmp_path / "a-file"
    f.write_text("x")
    for cmd in (["list"], ["compute", "toy_cli"], ["claims"], ["figures", "--out", "o"]):
        code, out, err = run(capsys, "--data-root", str(f), *cmd)
        assert code == 2 and "must be a directory" in err and str(f) in err, (cmd, err)
        assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert f.read_text() == "x"


def test_missing_data_root_is_created_for_compute_refused_for_list(root, capsys, tmp_path):
    new = tmp_path / "new-root"
    code, _, err = run(capsys, "--data-root", str(new), "list")
    assert code == 2 and "does not exist" in err and not new.exists()
    code, out, _ = run(capsys, "--data-root", str(new), "compute", "toy_cli", "--no-progress")
    assert code == 0 and data_path("toy_cli", "thesis", new).exists()


@pytest.mark.skipif(__import__("os").geteuid() == 0, reason="root can write anywhere")
def test_unwritable_data_root_is_refused_before_computing(root, capsys, tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        code, _, err = run(capsys, "--data-root", str(ro), "compute", "toy_cli")
        assert code == 2 and "writable" in err
    finally:
        ro.chmod(0o700)


def test_bad_plugin_is_one_line_exit_2(root, capsys, monkeypatch):
    monkeypatch.setenv("GRANWAVE_PLUGINS", "no_such_module_xyz")
    code, _, err = run(capsys, "list")
    assert code == 2 and "GRANWAVE_PLUGINS" in err and "no_such_module_xyz" in err
    assert "Traceback" not in err


def test_a_live_lock_is_exit_3_naming_the_pid_and_a_stale_one_is_taken_over(root, capsys):
    path = data_path("toy_cli", "thesis", root)
    path.parent.mkdir(parents=True, exist_ok=True)
    lock = path.with_name(path.name + ".lock")
    holder = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        lock.write_text(str(holder.pid))
        code, _, err = run(capsys, "compute", "toy_cli", "--no-progress")
        assert code == 3 and f"pid {holder.pid}" in err and not path.exists()
        assert lock.read_text() == str(holder.pid)  # another process's lock is left alone
    finally:
        holder.kill()
        holder.wait()
    # the holder is dead now: its lock is stale and taken over
    code, out, _ = run(capsys, "compute", "toy_cli", "--no-progress")
    assert code == 0 and "computed" in out and path.exists() and not lock.exists()
