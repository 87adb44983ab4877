"""Reliability: kill-and-resume of ``granwave compute``, corrupted files, committed data.

* A ``granwave compute`` subprocess is SIGKILLed in the middle of a build (while a block is
  running, after two blocks were checkpointed); the restarted command loads the two finished
  blocks, computes the others and writes a file bit-identical to an uninterrupted build, with
  every realization present exactly once.
* A dataset file with a flipped byte inside an HDF5 data chunk is detected by ``datasets.get``,
  moved aside (bytes kept) and recomputed to the identical result.
* Every registered spec with a thesis profile has its file committed (unless it says
  ``committed=False``), every committed file belongs to a spec, and ``granwave verify`` checks
  them all.

The kill is made deterministic without timing assumptions: the block function of the test-only
spec below waits at a *gate* (a file that the test never creates) once it reaches block 2, when
``$GRANWAVE_TEST_GATE`` is set; the test polls for checkpoint files and for the block's
"waiting" marker, then kills the process group. The subprocess is this file run as a script
(``granwave``'s ``main`` without the chapters' specs); its engine collects the test spec from
``SPECS`` here through ``$GRANWAVE_PLUGINS=test_resume`` (``tests/`` on ``PYTHONPATH``).
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
import uuid
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from granwave_core import chapters, cli, datasets
from granwave_core.datasets import DatasetSpec, Run, VerifyResult, data_path, registered
from granwave_core.ensemble import realization_rng

try:
    import _toy_blocks as toy
except ImportError:  # tests/ imported as a package
    from tests import _toy_blocks as toy

REPO = Path(__file__).resolve().parent.parent
NAME = "toy_resume"
GATE_ENV = "GRANWAVE_TEST_GATE"    # directory: blocks from ``hold_from`` on wait for <dir>/open
MARK_ENV = "GRANWAVE_TEST_MARKS"   # directory: every block call leaves call-<start>-<uuid>
PARAMS = dict(seed=17, realizations=12, block_size=2, n=40, hold_from=4)
BUILDS: list[int] = []
QUIET = Run(progress=False)


def resume_block(realizations, *, seed, n, hold_from):
    """Eigenvalues of a random symmetric (n, n) matrix per realization, and the realization
    numbers themselves (so that the final file shows which realizations it contains)."""
    realizations = list(realizations)
    start = realizations[0]
    marks = os.environ.get(MARK_ENV)
    if marks:
        Path(marks, f"call-{start:05d}-{uuid.uuid4().hex}").touch()
    gate = os.environ.get(GATE_ENV)
    if gate and start >= hold_from:
        Path(gate, f"waiting-{start}").touch()
        while not Path(gate, "open").exists():  # never created: the test kills us here
            time.sleep(0.02)
    ev = np.empty((len(realizations), n))
    for i, r in enumerate(realizations):
        a = realization_rng(seed, r).normal(size=(n, n))
        ev[i] = np.linalg.eigvalsh(a + a.T)
    return {"fp_ev": ev, "fp_r": np.array(realizations, dtype=np.int64),
            "sum": ev.sum(axis=0, keepdims=True), "count": np.array([len(realizations)])}


def resume_arguments(p):
    return dict(seed=p["seed"], n=p["n"], hold_from=p["hold_from"])


def resume_reduce(p, res):
    BUILDS.append(1)
    return xr.Dataset(
        {"mean_ev": (("k",), res["sum"].sum(axis=0) / res["count"].sum()),
         "fp_ev": (("realization", "k"), res["fp_ev"]),
         "fp_r": (("realization",), res["fp_r"])},
        coords={"realization": np.arange(p["realizations"]), "k": np.arange(p["n"])},
        attrs={"realizations": int(p["realizations"])},
    )


SPEC = DatasetSpec(name=NAME, chapter=9, description="test-only: kill-and-resume",
                   model_version="resume-1", profiles={"quick": PARAMS}, reduce=resume_reduce,
                   block=resume_block, arguments=resume_arguments,
                   fingerprint=("fp_ev", "fp_r"))

#: collected by the engine of a ``granwave`` subprocess run with $GRANWAVE_PLUGINS=test_resume
SPECS = [SPEC]


@pytest.fixture
def no_chapters(monkeypatch):
    """Only the toy specs (the chapters' are not needed)."""
    monkeypatch.setattr(chapters, "modules", lambda kind: [])


# ------------------------------------------------------------------------------------------


def _same_data(a: xr.Dataset, b: xr.Dataset) -> None:
    assert sorted(a.variables) == sorted(b.variables)
    for v in a.variables:
        assert a[v].dtype == b[v].dtype and a[v].values.tobytes() == b[v].values.tobytes(), v
    assert a.attrs["key"] == b.attrs["key"]


def _calls(marks: Path) -> dict[int, int]:
    out: dict[int, int] = {}
    for f in os.listdir(marks):
        s = int(f.split("-")[1])
        out[s] = out.get(s, 0) + 1
    return out


def _granwave(root: Path) -> list[str]:
    """``granwave compute`` of the toy spec in a subprocess: this file run as a script is the
    ``granwave`` command without the chapters' specs (see the end of the file)."""
    return [sys.executable, str(Path(__file__).resolve()), "--data-root", str(root), "compute",
            NAME, "--profile", "quick", "--no-progress"]


def _env(**extra) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in (GATE_ENV, MARK_ENV)}
    env["GRANWAVE_PLUGINS"] = "test_resume"
    env["PYTHONPATH"] = os.pathsep.join([str(REPO / "tests"), str(REPO),
                                         env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    env.update(extra)
    return env


def _wait_for(cond, timeout: float, proc) -> None:
    deadline = time.monotonic() + timeout
    while not cond():
        if proc.poll() is not None:
            raise AssertionError(f"granwave exited early with {proc.returncode}: "
                                 f"{proc.stderr.read().decode(errors='replace')}")
        if time.monotonic() > deadline:
            raise AssertionError(f"condition not reached within {timeout} s")
        time.sleep(0.05)


def test_sigkill_mid_build_then_resume_is_identical(tmp_path, no_chapters):
    root, gate, marks = tmp_path / "data", tmp_path / "gate", tmp_path / "marks"
    gate.mkdir()
    marks.mkdir()
    with registered(SPEC):
        ckpt = datasets.checkpoint_path(NAME, "quick", root)
        path = data_path(NAME, "quick", root)
        ref = datasets.get(NAME, "quick", QUIET, root=tmp_path / "ref")

    proc = subprocess.Popen(_granwave(root), cwd=REPO, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE,
                            env=_env(**{GATE_ENV: str(gate), MARK_ENV: str(marks)}),
                            start_new_session=True)
    try:
        # blocks 0 and 1 are checkpointed before block 2 (realizations 4, 5) starts and waits
        _wait_for(lambda: (gate / "waiting-4").exists(), 120, proc)
        assert proc.poll() is None
        os.killpg(proc.pid, signal.SIGKILL)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
        proc.stdout.close()
        proc.stderr.close()
    assert proc.returncode == -signal.SIGKILL
    assert not path.exists()  # unfinished: no dataset file
    assert sorted(os.listdir(ckpt)) == ["block-00000.npz", "block-00001.npz"]  # no temp files
    assert _calls(marks) == {0: 1, 2: 1, 4: 1}

    out = subprocess.run(_granwave(root), cwd=REPO, capture_output=True, text=True,
                         env=_env(**{MARK_ENV: str(marks)}), timeout=180)
    assert out.returncode == 0, out.stderr
    assert f"{NAME}: computed" in out.stdout and "resuming, 2 of 6 blocks loaded" in out.stderr
    # finished blocks were loaded, not recomputed; the killed block ran again; the rest once
    assert _calls(marks) == {0: 1, 2: 1, 4: 2, 6: 1, 8: 1, 10: 1}
    assert not ckpt.exists()
    with registered(SPEC):
        got = datasets.get(NAME, "quick", QUIET, root=root)
        assert datasets.verify(NAME, "quick", n_check=4, root=root).ok
    _same_data(got, ref)
    # every realization exactly once, in order
    assert got["fp_r"].values.tolist() == list(range(PARAMS["realizations"]))
    assert got["realization"].values.tolist() == list(range(PARAMS["realizations"]))
    assert len({row.tobytes() for row in got["fp_ev"].values}) == PARAMS["realizations"]


def test_flipped_chunk_byte_is_moved_aside_and_recomputed_by_get(tmp_path, no_chapters):
    BUILDS.clear()
    with registered(SPEC):
        first = datasets.get(NAME, "quick", QUIET, root=tmp_path)
        path = data_path(NAME, "quick", tmp_path)
        toy.flip_in_chunk(path, "fp_ev")
        corrupted = path.read_bytes()
        assert datasets.status(NAME, "quick", root=tmp_path) == "damaged"
        assert datasets.verify(NAME, "quick", root=tmp_path).message.startswith("damaged")
        again = datasets.get(NAME, "quick", QUIET, root=tmp_path)
    assert len(BUILDS) == 2  # recomputed, not read
    aside = sorted(path.parent.glob(f"{NAME}.nc.corrupt-*"))
    assert len(aside) == 1 and aside[0].read_bytes() == corrupted  # kept, untouched
    _same_data(again, first)


def test_truncated_file_is_moved_aside_and_recomputed_by_get(tmp_path, no_chapters):
    BUILDS.clear()
    with registered(SPEC):
        first = datasets.get(NAME, "quick", QUIET, root=tmp_path)
        path = data_path(NAME, "quick", tmp_path)
        raw = path.read_bytes()
        path.write_bytes(raw[: len(raw) * 3 // 4])
        again = datasets.get(NAME, "quick", QUIET, root=tmp_path)
    assert len(BUILDS) == 2
    aside = sorted(path.parent.glob(f"{NAME}.nc.corrupt-*"))
    assert len(aside) == 1 and aside[0].read_bytes() == raw[: len(raw) * 3 // 4]
    _same_data(again, first)


# ------------------------------------------------------------------------------------------
# committed thesis-profile data


def _committed_files() -> set[str] | None:
    """Paths (relative to the repository) of the files git tracks under data/computed/thesis;
    None when this is not a git checkout."""
    if not (REPO / ".git").exists() or shutil.which("git") is None:
        return None
    out = subprocess.run(["git", "ls-files", "data/computed/thesis"], cwd=REPO,
                         capture_output=True, text=True, timeout=60)
    if out.returncode != 0:
        return None
    return set(out.stdout.split())


@pytest.fixture
def repo_data(monkeypatch):
    monkeypatch.delenv("GRANWAVE_DATA", raising=False)
    root = datasets.data_root()
    assert root == REPO / "data" / "computed"
    return root


def test_every_thesis_spec_has_a_committed_file(repo_data):
    tracked = _committed_files()
    missing = []
    for spec in datasets.specs():
        if "thesis" not in spec.profiles or not spec.committed:
            continue
        path = data_path(spec.name, "thesis", repo_data)
        rel = path.relative_to(REPO).as_posix()
        if not path.exists() or (tracked is not None and rel not in tracked):
            missing.append(rel)
    assert not missing, (f"thesis-profile datasets without a committed file: {missing}; "
                         "compute them (granwave compute NAME --profile thesis) and commit "
                         "them, or mark the spec committed=False")


def test_every_committed_file_belongs_to_a_spec(repo_data):
    files = sorted((repo_data / "thesis").glob("ch*/*.nc"))
    assert files
    expected = {data_path(s.name, "thesis", repo_data) for s in datasets.specs()
                if "thesis" in s.profiles}
    orphans = [f.relative_to(REPO).as_posix() for f in files if f not in expected]
    assert not orphans, f"committed files that no registered spec produces: {orphans}"


def test_verify_lists_every_thesis_spec(repo_data, monkeypatch, capsys):
    seen = []

    def fake_verify(name, profile="thesis", n_check=3, *, root=None, params=None):
        seen.append(name)
        return VerifyResult(True, "stub", {}, name=name, profile=profile)

    monkeypatch.setattr(datasets, "verify", fake_verify)
    code = cli.main(["verify"])
    out = capsys.readouterr().out
    thesis = {s.name for s in datasets.specs() if "thesis" in s.profiles}
    present = {n for n in thesis if data_path(n, "thesis", repo_data).exists()}
    assert set(seen) == present  # every committed file is checked
    rows = {line.split()[0] for line in out.splitlines()[2:] if line.strip()
            and not line.startswith(tuple("0123456789"))}
    assert thesis <= rows  # and every thesis spec is listed (missing ones as FAIL)
    assert code == (0 if present == thesis else 1)


def test_uncommitted_spec_is_skipped_not_failed(tmp_path, no_chapters):
    import dataclasses

    spec = dataclasses.replace(SPEC, name="toy_uncommitted", profiles={"thesis": PARAMS},
                               committed=False)
    with registered(spec, dataclasses.replace(spec, name="toy_committed", committed=True)):
        res = {r.name: r for r in datasets.verify_all(
            "thesis", names=["toy_uncommitted", "toy_committed"], root=tmp_path)}
    assert res["toy_uncommitted"].ok and res["toy_uncommitted"].skipped
    assert "not committed" in res["toy_uncommitted"].message
    assert not res["toy_committed"].ok and res["toy_committed"].message.startswith("missing")
    with pytest.raises(ValueError, match="spec.committed must be a bool, got 'no'"):
        with registered(dataclasses.replace(spec, committed="no")):
            pass


if __name__ == "__main__":  # the ``granwave`` command of the subprocesses above
    chapters.modules = lambda kind: []
    sys.exit(cli.main(sys.argv[1:]))
