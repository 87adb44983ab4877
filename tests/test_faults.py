"""Faults end cleanly (issue 14, process side): kills, signals and dead dask workers.

* ``kill -9`` of a ``granwave compute --workers 2`` leaves no process behind: its workers (even
  while they hold the GIL in a long C call) and resource tracker end within seconds.
* SIGINT / SIGTERM of a ``--workers 2`` run stop it: exit 130 / 143, one line "interrupted; 2 of
  6 blocks checkpointed, rerun to resume", no process left, the two finished blocks kept; the
  rerun loads them, computes only the other four, and gives the bits of an uninterrupted run.
  Once through the driver in ``_fault_blocks.py`` (``signals_as_interrupt`` + ``run_blocks``),
  once through ``python -m granwave_core.cli compute``.
* A dask run whose only worker is killed fails after ``Run.worker_timeout`` seconds with a
  one-line ValueError instead of waiting forever; ``dask_client("local:N")`` listens on
  127.0.0.1 only and removes its scratch space.

The processes are made to wait without timing assumptions: the block function of the toy
dataset waits at a *gate* (``_fault_blocks.py``) from block 2 on; a test waits until both
workers sit at the gate and two blocks are checkpointed, then strikes. Every subprocess carries a
per-test token in its environment, so that the test finds (and its teardown kills) every
process it started, also after a parent's death has re-parented its children.
"""

from __future__ import annotations

import contextlib
import os
import re
import signal
import subprocess
import sys
import threading
import time
import uuid
from pathlib import Path

import psutil
import pytest

from granwave_core import chapters, cli, datasets
from granwave_core.ensemble import Interrupted, Run, dask_client, run_blocks, signals_as_interrupt

try:
    import _fault_blocks as fb
    import _toy_blocks as toy
except ImportError:  # tests/ imported as a package
    from tests import _fault_blocks as fb
    from tests import _toy_blocks as toy

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"),
                                reason="parent-death signal and /proc are Linux features")

REPO = Path(__file__).resolve().parent.parent
TOKEN_ENV = "GRANWAVE_FAULT_TOKEN"
N_BLOCKS = fb.PARAMS["realizations"] // fb.PARAMS["block_size"]  # 6
MESSAGE = f"{fb.NAME}: interrupted; 2 of {N_BLOCKS} blocks checkpointed, rerun to resume"
#: block starts called by an interrupted run (0, 2 done; 4, 6 at the gate) plus its rerun
RESUMED_CALLS = {0: 1, 2: 1, 4: 2, 6: 2, 8: 1, 10: 1}


class Procs:
    """The subprocesses of one test. Each gets ``$GRANWAVE_FAULT_TOKEN`` (inherited by its
    workers and resource tracker); :meth:`alive` finds them all by it and
    :meth:`cleanup` kills them, whatever happened in the test."""

    def __init__(self, tmp: Path):
        self.tmp, self.token, self.popens = tmp, uuid.uuid4().hex, []
        self.seen: dict[int, psutil.Process] = {}

    def env(self, **extra) -> dict:
        env = {k: v for k, v in os.environ.items()
               if k not in (fb.GATE_ENV, fb.MARK_ENV, "GRANWAVE_PROFILE", "GRANWAVE_DATA")}
        env["PYTHONPATH"] = os.pathsep.join([str(REPO / "tests"), str(REPO),
                                             env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
        env["GRANWAVE_PLUGINS"] = "_fault_blocks"
        env[TOKEN_ENV] = self.token
        env.update({k: str(v) for k, v in extra.items()})
        return env

    def start(self, argv: list[str], **env) -> subprocess.Popen:
        log = self.tmp / f"proc-{len(self.popens)}"
        proc = subprocess.Popen(argv, cwd=REPO, env=self.env(**env), start_new_session=True,
                                stdout=open(f"{log}.out", "w"), stderr=open(f"{log}.err", "w"))
        proc.log = log
        self.popens.append(proc)
        return proc

    @staticmethod
    def output(proc) -> tuple[str, str]:
        return Path(f"{proc.log}.out").read_text(), Path(f"{proc.log}.err").read_text()

    def alive(self) -> list[psutil.Process]:
        """Every live (not zombie) process carrying this test's token, or seen carrying it
        before. A process in the middle of exiting has already released its memory, so its
        environment reads empty while it is not yet a zombie: remembering the processes seen
        keeps such a one counted until it is really gone."""
        for p in psutil.process_iter():
            try:
                if p.environ().get(TOKEN_ENV) == self.token:
                    self.seen.setdefault(p.pid, p)
            except psutil.Error:
                pass
        out = []
        for p in self.seen.values():
            try:
                if p.is_running() and p.status() != psutil.STATUS_ZOMBIE:
                    out.append(p)
            except psutil.Error:  # gone between the two calls
                pass
        return out

    def wait_gone(self, timeout: float) -> list[psutil.Process]:
        """The processes still alive after up to ``timeout`` seconds of waiting."""
        deadline = time.monotonic() + timeout
        while (left := self.alive()) and time.monotonic() < deadline:
            time.sleep(0.05)
        return left

    def cleanup(self) -> None:
        for p in self.alive():
            with _quiet():
                p.kill()
        for proc in self.popens:
            if proc.poll() is None:
                with _quiet():
                    os.killpg(proc.pid, signal.SIGKILL)
            with _quiet():
                proc.wait(timeout=10)
            for f in (proc.stdout, proc.stderr):
                if f is not None:
                    f.close()


def _quiet():
    """Ignore the errors of killing or asking what may already be gone."""
    return contextlib.suppress(OSError, psutil.Error, subprocess.TimeoutExpired)


@pytest.fixture
def procs(tmp_path):
    p = Procs(tmp_path)
    try:
        yield p
    finally:
        p.cleanup()


@pytest.fixture
def dirs(tmp_path):
    """gate, marks, data root and checkpoint directory of one test."""
    out = {k: tmp_path / k for k in ("gate", "marks", "root", "ckpt")}
    out["gate"].mkdir()
    out["marks"].mkdir()
    return out


def _wait_for(cond, proc, timeout: float = 120) -> None:
    deadline = time.monotonic() + timeout
    while not cond():
        if proc is not None and proc.poll() is not None:
            out, err = Procs.output(proc)
            raise AssertionError(f"exited early with {proc.returncode}: {err[-2000:]}")
        if time.monotonic() > deadline:
            raise AssertionError(f"condition not reached within {timeout} s")
        time.sleep(0.05)


def _blocks(ckpt: Path) -> list[str]:
    return sorted(os.listdir(ckpt)) if ckpt.exists() else []


def _at_gate(d: dict, ckpt: Path):
    """Both workers wait at the gate (blocks 2 and 3) and blocks 0 and 1 are checkpointed."""
    return lambda: ((d["gate"] / "waiting-4").exists() and (d["gate"] / "waiting-6").exists()
                    and _blocks(ckpt) == ["block-00000.npz", "block-00001.npz"])


def _same(a: dict, b: dict) -> None:
    assert sorted(a) == sorted(b)
    for k in a:
        assert a[k].dtype == b[k].dtype and a[k].tobytes() == b[k].tobytes(), k


def _driver(ckpt: Path, workers: int) -> list[str]:
    return [sys.executable, str(REPO / "tests" / "_fault_blocks.py"), str(ckpt), str(workers)]


def _compute(root: Path, *extra: str) -> list[str]:
    """The arguments of ``granwave compute`` of the toy dataset."""
    return ["--data-root", str(root), "compute", fb.NAME, "--profile", "quick", "--no-progress",
            *extra]


def _granwave(root: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "granwave_core.cli", *_compute(root, *extra)]


def _describe(p: psutil.Process) -> str:
    try:
        return f"{p.pid} [{p.status()}] {' '.join(p.cmdline())[:80]}"
    except psutil.Error as exc:
        return f"{p.pid} ({type(exc).__name__})"


def _ckpt_of(root: Path) -> Path:
    with datasets.registered(fb.SPEC):
        return datasets.checkpoint_path(fb.NAME, "quick", root)


# ------------------------------------------------------------------------------------------
# 1. workers die with their parent


def test_sigkill_of_compute_leaves_no_process(procs, dirs):
    root = dirs["root"]
    proc = procs.start(_granwave(root, "--workers", "2"),  # workers spin, holding the GIL
                       **{fb.GATE_ENV: dirs["gate"], fb.MARK_ENV: dirs["marks"],
                          fb.SPIN_ENV: 1})
    _wait_for(_at_gate(dirs, _ckpt_of(root)), proc)
    family = psutil.Process(proc.pid).children(recursive=True)
    # two workers at the gate and the resource tracker
    assert len(family) >= 3, family
    assert len(procs.alive()) == len(family) + 1
    os.kill(proc.pid, signal.SIGKILL)  # the parent only: its children must follow by themselves
    proc.wait(timeout=10)
    t0 = time.monotonic()
    left = procs.wait_gone(5.0)
    assert not left, f"still running {time.monotonic() - t0:.1f} s after the kill: " + \
        ", ".join(_describe(p) for p in left)
    assert not [p for p in family if p.pid not in procs.seen], "a child never carried the token"


# ------------------------------------------------------------------------------------------
# 2. SIGINT / SIGTERM: stop, terminate the workers, keep the checkpoints, resume


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_driver_signal_stops_workers_and_resumes(procs, dirs, monkeypatch, sig):
    ckpt = dirs["ckpt"]
    proc = procs.start(_driver(ckpt, 2),
                       **{fb.GATE_ENV: dirs["gate"], fb.MARK_ENV: dirs["marks"]})
    _wait_for(_at_gate(dirs, ckpt), proc)
    assert len(procs.alive()) >= 4  # driver, two workers, resource tracker
    proc.send_signal(sig)
    proc.wait(timeout=20)
    _, err = procs.output(proc)
    assert proc.returncode == 128 + sig, err
    assert err.splitlines()[-1] == f"_fault_blocks.py: {MESSAGE}", err
    assert not procs.wait_gone(5.0)
    assert _blocks(ckpt) == ["block-00000.npz", "block-00001.npz"]

    ref = fb.run(None, 1)  # uninterrupted
    monkeypatch.setenv(fb.MARK_ENV, str(dirs["marks"]))
    _same(fb.run(ckpt, 1), ref)  # the rerun (in this process: same block function)
    assert toy.calls(dirs["marks"]) == RESUMED_CALLS  # blocks 0, 1 loaded, not recomputed


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_cli_signal_stops_workers_and_resumes(procs, dirs, tmp_path, monkeypatch, capsys, sig):
    """Needs ``cli.main`` to run its command under ``signals_as_interrupt()`` and to return the
    ``exit_code`` of the interrupt with its message (else SIGTERM kills the process: -15)."""
    root = dirs["root"]
    ckpt = _ckpt_of(root)
    proc = procs.start(_granwave(root, "--workers", "2"),
                       **{fb.GATE_ENV: dirs["gate"], fb.MARK_ENV: dirs["marks"]})
    _wait_for(_at_gate(dirs, ckpt), proc)
    proc.send_signal(sig)
    proc.wait(timeout=20)
    _, err = procs.output(proc)
    assert proc.returncode == 128 + sig, err
    assert MESSAGE in err.splitlines()[-1] and "Traceback" not in err, err
    assert not procs.wait_gone(5.0)
    assert _blocks(ckpt) == ["block-00000.npz", "block-00001.npz"]
    files = sorted(p.relative_to(ckpt).as_posix() for p in root.rglob("*") if p.is_file())
    assert files == ["block-00000.npz", "block-00001.npz"]  # no dataset, lock or temp file

    # the rerun: the same command in this process (only the toy spec, serial)
    monkeypatch.setattr(chapters, "modules", lambda kind: [])
    monkeypatch.setenv(fb.MARK_ENV, str(dirs["marks"]))
    with datasets.registered(fb.SPEC):
        assert cli.main(_compute(root)) == 0
        assert f"{fb.NAME}: computed" in capsys.readouterr().out
        assert toy.calls(dirs["marks"]) == RESUMED_CALLS  # blocks 0, 1 loaded, not recomputed
        assert not ckpt.exists()
        got = datasets.get(fb.NAME, "quick", Run(progress=False), root=root)
        monkeypatch.delenv(fb.MARK_ENV)
        ref = datasets.get(fb.NAME, "quick", Run(progress=False), root=tmp_path / "ref")
    assert got.attrs["key"] == ref.attrs["key"] and sorted(got.variables) == sorted(ref.variables)
    for v in ref.variables:
        assert got[v].values.tobytes() == ref[v].values.tobytes(), v


def test_signals_as_interrupt_raises_then_restores():
    before, before_int = signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGINT)
    with pytest.raises(Interrupted) as info:
        with signals_as_interrupt():
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(5)  # interrupted long before
    assert isinstance(info.value, KeyboardInterrupt)
    assert (info.value.signum, info.value.exit_code) == (signal.SIGTERM, 143)
    assert signal.getsignal(signal.SIGTERM) is before
    with pytest.raises(Interrupted, match="interrupted by SIGINT") as info:
        with signals_as_interrupt():
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(5)
    assert info.value.exit_code == 130 and signal.getsignal(signal.SIGINT) is before_int


def test_signals_as_interrupt_keeps_an_ignored_signal_ignored():
    old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with signals_as_interrupt():
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.1)  # nothing raised
            assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, old)


def test_signals_as_interrupt_outside_the_main_thread_changes_nothing():
    seen = []

    def body():
        with signals_as_interrupt():
            seen.append(signal.getsignal(signal.SIGTERM))

    t = threading.Thread(target=body)
    t.start()
    t.join(10)
    assert seen == [signal.getsignal(signal.SIGTERM)]


def test_interrupted_run_blocks_says_what_is_kept(tmp_path):
    marks = tmp_path / "marks"
    marks.mkdir()
    kw = dict(block_size=2, seed=3, n=2, marker_dir=marks, fail_start=4, desc="toyint")
    with pytest.raises(Interrupted, match=r"^toyint: interrupted; 2 of 4 blocks checkpointed, "
                                          r"rerun to resume$") as info:
        run_blocks(toy.toy_block, 8, run=Run(progress=False, checkpoint_dir=tmp_path / "ck"),
                   **kw)
    assert info.value.exit_code == 130
    with pytest.raises(Interrupted, match=r"^x: interrupted; 3 of 4 blocks were done, none "
                                          r"kept \(no checkpoint directory\)$"):
        run_blocks(toy.toy_block, 8, run=Run(progress=False), **{**kw, "fail_start": 6,
                                                                 "desc": "x"})


@pytest.mark.parametrize("bad", [0, -1.0, float("nan"), float("inf"), True, "5", None])
def test_run_validates_worker_timeout(bad):
    with pytest.raises(ValueError, match=re.escape(
            f"worker_timeout must be a finite number > 0, got {bad!r}")):
        Run(worker_timeout=bad)
    assert Run(worker_timeout=2).worker_timeout == 2 and Run().worker_timeout == 60.0


# ------------------------------------------------------------------------------------------
# 3. dask


def _listening(pids) -> list[tuple[int, str, int]]:
    out = []
    for pid in pids:
        with _quiet():
            for c in psutil.Process(pid).net_connections(kind="inet"):
                if c.status == psutil.CONN_LISTEN:
                    out.append((pid, c.laddr.ip, c.laddr.port))
    return out


def test_local_cluster_listens_on_loopback_and_removes_its_scratch(tmp_path, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.chdir(tmp_path)
    me = psutil.Process()
    before = set(_listening([me.pid]))
    with dask_client("local:1", timeout=30) as client:
        address = client.scheduler.address
        scratch = [Path(d) for d in client.run(lambda dask_worker: dask_worker.local_directory)
                   .values()]
        workers = [p.pid for p in me.children(recursive=True)]
        new = [s for s in _listening([me.pid, *workers]) if s not in before]
        tops = {next(p for p in d.parents if p.name.startswith("granwave-dask-"))
                for d in scratch}  # the workers' scratch is in our temporary directory
        assert len(scratch) == 1 and all(t.is_dir() for t in tops)
    assert address.startswith("tcp://127.0.0.1:")
    assert int(address.rsplit(":", 1)[1]) in {port for _, _, port in new}
    assert len(new) >= 2 and {ip for _, ip, _ in new} == {"127.0.0.1"}, new  # + the worker
    assert not any(t.exists() for t in tops)  # removed on exit
    assert os.listdir(tmp_path) == []  # no dask-scratch-space in the working directory


@pytest.mark.parametrize("lose_result", [False, True], ids=["at_gate", "result_lost"])
def test_dask_run_with_no_live_worker_fails_and_cancels(procs, dirs, monkeypatch, lose_result):
    """The only worker is killed while block 2 runs: with blocks 0 and 1 saved, or with the
    result of block 1 not yet fetched (lost with the worker: the run must not wait for it)."""
    distributed = pytest.importorskip("distributed")
    from granwave_core import ensemble

    ckpt, saving, killed = dirs["ckpt"], threading.Event(), threading.Event()
    if lose_result:  # hold the saving of block 0 (fetched) until the worker is dead
        save = ensemble._save_block

        def slow_save(path, res, blk, sig):
            if blk.start == 0:
                saving.set()
                killed.wait(60)
            save(path, res, blk, sig)

        monkeypatch.setattr(ensemble, "_save_block", slow_save)
    saved = ["block-00000.npz"] if lose_result else ["block-00000.npz", "block-00001.npz"]
    with distributed.LocalCluster(n_workers=0, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        worker = procs.start([sys.executable, "-m", "distributed.cli.dask_worker",
                              cluster.scheduler_address, "--no-nanny", "--nthreads", "1",
                              "--host", "127.0.0.1", "--local-directory", str(dirs["root"]),
                              "--no-dashboard"],
                             **{fb.GATE_ENV: dirs["gate"], fb.MARK_ENV: dirs["marks"]})
        client.wait_for_workers(1, timeout=60)
        kill_time = []

        def kill_at_gate():  # block 2 waits at the gate: kill the only worker
            try:
                _wait_for(lambda: (dirs["gate"] / "waiting-4").exists() and (
                    saving.is_set() if lose_result else len(_blocks(ckpt)) == 2), worker, 60)
            finally:  # whatever happened: the run below must not wait at the gate forever
                worker.kill()
                worker.wait(10)
                kill_time.append(time.monotonic())
                killed.set()

        killer = threading.Thread(target=kill_at_gate, daemon=True)
        killer.start()
        p = fb.PARAMS
        with pytest.raises(ValueError, match=r"^no live dask worker at tcp://127\.0\.0\.1:\d+ "
                                             r"for 1 s \(expected >= 1 worker, found 0\)$"):
            run_blocks(fb.fault_block, p["realizations"], block_size=p["block_size"],
                       run=Run(scheduler=client, worker_timeout=1.0, progress=False,
                               checkpoint_dir=ckpt), **fb.fault_arguments(p))
        failed = time.monotonic()
        killer.join(10)
        assert kill_time and 1.0 <= failed - kill_time[0] < 6.0
        assert _blocks(ckpt) == saved
        deadline = time.monotonic() + 5  # the futures were cancelled: the scheduler forgets
        while any("granwave-block" in str(k) for k in cluster.scheduler.tasks) \
                and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not [k for k in cluster.scheduler.tasks if "granwave-block" in str(k)]
    assert not procs.wait_gone(5.0)


# ------------------------------------------------------------------------------------------
# flipped bytes: never a hang, never a wrong value called fresh


def test_flipped_bytes_of_a_committed_file_never_hang(tmp_path, monkeypatch):
    """A copy of a committed file with one byte inverted, at every 32nd offset of its first
    6 KiB (superblock, object headers, attributes: where a flip made HDF5 loop before reads
    were bounded) and at 40 seeded random offsets: ``status`` answers within the time limit,
    "damaged" or -- for a flip in bytes nothing reads (padding, free space) -- "fresh" with
    values equal to the committed file's; the committed file is unchanged."""
    import numpy as np

    from granwave_core import store

    monkeypatch.setenv("GRANWAVE_OPEN_TIMEOUT", "3")
    name = "ch2_peaks"
    src = datasets.data_path(name, "thesis")
    orig = src.read_bytes()
    ref = store.open_checked(src)
    dst = datasets.data_path(name, "thesis", tmp_path)
    dst.parent.mkdir(parents=True)
    rng = np.random.default_rng(14)
    offsets = sorted(set(range(0, min(6144, len(orig)), 32))
                     | set(rng.integers(0, len(orig), 40).tolist()))
    seen: dict[str, int] = {}
    for off in offsets:
        b = bytearray(orig)
        b[off] ^= 0xFF
        dst.write_bytes(bytes(b))
        t0 = time.monotonic()
        state = datasets.status(name, "thesis", root=tmp_path)
        took = time.monotonic() - t0
        assert took < 3 + 5, f"offset {off}: status took {took:.1f} s"
        assert state in ("damaged", "fresh"), (off, state)
        if state == "fresh":  # nothing that is read changed
            got = store.open_checked(dst)
            for v in ref.variables:
                assert np.array_equal(got[v].values, ref[v].values), (off, v)
        seen[state] = seen.get(state, 0) + 1
    assert seen.get("damaged", 0) > len(offsets) // 2  # the check is not vacuous
    assert src.read_bytes() == orig
