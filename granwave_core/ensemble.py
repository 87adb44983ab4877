"""Ensembles of random realizations: per-realization random streams and blocked execution.

Design convention 5: a seed goes in and realization ``r`` gets its own stream
``SeedSequence(seed, spawn_key=(r, *stream))``, so every realization can be recomputed on its
own (that is how CI checks committed data, see :func:`granwave_core.datasets.verify`) and
results do not depend on how realizations are grouped or scheduled.

:func:`run_blocks` splits realizations ``0 .. n-1`` into *fixed* blocks ``[0, bs), [bs, 2 bs),
...``. The block size belongs to the dataset definition, not to the scheduling: each block is
computed by the same function call whether it runs in this process, in a worker process or on
a dask cluster, and the per-block results are concatenated in block order. A caller that
reduces them in a fixed order (``res["sum"].sum(axis=0)``) therefore gets bit-identical
results for any number of workers and across interrupted and resumed runs.

Reproducibility guards:

* Every block runs with single-threaded BLAS (OpenBLAS / MKL / BLIS found in the process, via
  ``threadpoolctl`` when installed, else through the libraries' own ``*_set_num_threads``),
  because multi-threaded BLAS may sum in a thread-count dependent order.
* Worker processes are started with the ``spawn`` method: ``fork`` is unsafe in a process
  that already runs threads (numba, BLAS, tqdm), and unlike ``forkserver`` the workers are
  children of this process, so they can die with it (below). They run with
  ``OMP_NUM_THREADS = OPENBLAS_NUM_THREADS = MKL_NUM_THREADS = NUMBA_NUM_THREADS = 1`` (and
  ``numba.set_num_threads(1)`` when numba is already loaded), so ``workers`` processes use
  ``workers`` cores.

Faults end cleanly:

* Workers die with the process that started them: each one asks the kernel for SIGKILL when
  its parent exits (``prctl(PR_SET_PDEATHSIG)``, Linux; it works while the worker is inside a
  long numba or LAPACK call) and runs a watchdog thread that calls ``os._exit`` when the parent
  exits (``pidfd`` or polling; other systems), so a ``kill -9`` of the parent leaves no worker
  and no resource tracker behind.
* :func:`signals_as_interrupt` turns SIGTERM (and SIGINT) into :class:`Interrupted`, a
  ``KeyboardInterrupt``; :func:`run_blocks` then stops, terminates its workers, waits for them
  (bounded) and raises :class:`Interrupted` saying how many blocks are checkpointed, with
  ``exit_code`` 130 (SIGINT) or 143 (SIGTERM).
* A dask run fails with a ValueError when the cluster has had no live worker for
  ``Run.worker_timeout`` seconds (its futures are cancelled) instead of waiting forever;
  ``dask_client("local:N")`` listens on 127.0.0.1 only and keeps its scratch space in a
  temporary directory removed on exit.

Checkpoints: with ``checkpoint_dir`` each finished block is written atomically (temporary file
+ ``os.replace``) as ``block-00012.npz`` together with its realization range and a signature of
the function and its keyword arguments. A restarted run loads the blocks whose range and
signature match and computes only the others; a ``KeyboardInterrupt`` leaves the finished
blocks intact and no partial file behind.

Where and how blocks run is one explicit value, :class:`Run` (workers, scheduler, checkpoint
directory, progress bar), passed to :func:`run_blocks` by the dataset engine
(:func:`granwave_core.datasets.fetch`); nothing is taken from global or context state.
:func:`dask_client` connects to a running dask scheduler (``"tcp://host:port"``) or starts a
local dask cluster (``"local:N"``) for the duration of a ``with`` block.
"""

from __future__ import annotations

import contextlib
import ctypes
import dataclasses
import functools
import hashlib
import logging
import numbers
import os
import pickle
import re
import select
import signal
import sys
import tempfile
import threading
import time
import uuid
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np

__all__ = ["Run", "realization_rng", "block_ranges", "run_blocks", "blas_single_thread",
           "dask_client", "Interrupted", "signals_as_interrupt"]

log = logging.getLogger("granwave")

_RESERVED = ("__block__", "__signature__")
_THREAD_ENV = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
               "NUMBA_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "BLIS_NUM_THREADS")


def _nonneg_int(name: str, x) -> int:
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (numbers.Integral, np.integer)):
        raise ValueError(f"{name} must be an integer >= 0, got {x!r}")
    if int(x) < 0:
        raise ValueError(f"{name} must be an integer >= 0, got {int(x)}")
    return int(x)


def realization_rng(seed: int, r: int, *stream: int) -> np.random.Generator:
    """Random generator of realization ``r`` (and optional sub-streams).

    Parameters
    ----------
    seed : int
        Root seed of the ensemble (>= 0).
    r : int
        Realization number (>= 0).
    *stream : int
        Further indices selecting an independent sub-stream (e.g. the mass distribution).

    Returns
    -------
    numpy.random.Generator
        ``default_rng(SeedSequence(seed, spawn_key=(r, *stream)))``: the same numbers for the
        same ``(seed, r, *stream)`` whatever else is computed, in any process.
    """
    seed = _nonneg_int("seed", seed)
    key = (_nonneg_int("r", r), *(_nonneg_int("stream", s) for s in stream))
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=key))


def block_ranges(n_realizations: int, block_size: int) -> list[range]:
    """The fixed blocks ``[0, bs), [bs, 2 bs), ...`` covering realizations ``0 .. n-1``."""
    n = _nonneg_int("n_realizations", n_realizations)
    bs = _nonneg_int("block_size", block_size)
    if n < 1:
        raise ValueError(f"n_realizations must be an integer >= 1, got {n}")
    if bs < 1:
        raise ValueError(f"block_size must be an integer >= 1, got {bs}")
    return [range(s, min(s + bs, n)) for s in range(0, n, bs)]


# ------------------------------------------------------------------------------------------
# BLAS threads

_BLAS_SYMBOLS = (
    ("scipy_openblas_set_num_threads64_", "scipy_openblas_get_num_threads64_"),
    ("scipy_openblas_set_num_threads", "scipy_openblas_get_num_threads"),
    ("openblas_set_num_threads64_", "openblas_get_num_threads64_"),
    ("openblas_set_num_threads", "openblas_get_num_threads"),
    ("MKL_Set_Num_Threads", "MKL_Get_Max_Threads"),
    ("bli_thread_set_num_threads", "bli_thread_get_num_threads"),
)
_blas_cache: dict[str, tuple | None] = {}


def _blas_controls() -> list[tuple]:
    """(set, get) ctypes functions of every BLAS library loaded in this process (Linux)."""
    try:
        with open("/proc/self/maps") as f:
            paths = {line.split(None, 5)[-1].strip() for line in f if ".so" in line}
    except OSError:
        return []
    out, seen = [], set()
    for path in sorted(paths):
        low = os.path.basename(path).lower()
        if not any(s in low for s in ("blas", "mkl_rt", "blis")):
            continue
        if path not in _blas_cache:
            ctl = None
            try:
                lib = ctypes.CDLL(path)
            except OSError:
                lib = None
            if lib is not None:
                for set_name, get_name in _BLAS_SYMBOLS:
                    setter = getattr(lib, set_name, None)
                    getter = getattr(lib, get_name, None)
                    if setter is not None and getter is not None:
                        getter.restype = ctypes.c_int
                        setter.argtypes = [ctypes.c_int]
                        setter.restype = None
                        ctl = (setter, getter)
                        break
            _blas_cache[path] = ctl
        ctl = _blas_cache[path]
        if ctl is not None:
            addr = ctypes.cast(ctl[0], ctypes.c_void_p).value
            if addr not in seen:  # extension modules resolve to the library they link
                seen.add(addr)
                out.append(ctl)
    return out


@contextlib.contextmanager
def blas_single_thread():
    """Context manager: run the body with single-threaded BLAS, restoring the thread counts.

    Uses ``threadpoolctl`` if installed; otherwise calls the ``*_set_num_threads`` functions of
    the OpenBLAS / MKL / BLIS libraries loaded in the process (scipy's BLAS is loaded first so
    that the limit is the same for every block). Without either it does nothing.
    """
    with contextlib.suppress(ImportError):
        import scipy.linalg  # noqa: F401  (load scipy's BLAS now, not in the middle of a run)
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        threadpool_limits = None
    if threadpool_limits is not None:
        with threadpool_limits(limits=1, user_api="blas"):
            yield
        return
    saved = []
    for setter, getter in _blas_controls():
        try:
            saved.append((setter, int(getter())))
            setter(1)
        except Exception:  # pragma: no cover - exotic library builds
            pass
    try:
        yield
    finally:
        for setter, n in reversed(saved):
            with contextlib.suppress(Exception):
                setter(max(n, 1))


def _worker_init(parent: int | None = None) -> None:
    """Worker process initializer: parent handles Ctrl-C; one thread per worker; the worker
    dies with the process ``parent`` that started the pool (:func:`_die_with`)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for var in _THREAD_ENV:
        os.environ[var] = "1"
    if "numba" in sys.modules:
        with contextlib.suppress(Exception):
            sys.modules["numba"].set_num_threads(1)
    if parent is not None:
        _die_with(parent)


_PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


def _die_with(parent: int) -> None:
    """End this worker when the process ``parent`` that started it ends, even by ``kill -9``.

    Two guards: the kernel sends SIGKILL when the parent exits (``prctl(PR_SET_PDEATHSIG)``,
    Linux: effective even while the worker holds the GIL in a long C call); and a daemon thread
    waits for ``parent`` (:func:`_wait_for_exit`) and calls ``os._exit`` (other systems).
    A parent gone before the guard was set is seen by ``os.getppid() != parent``.
    """
    if sys.platform.startswith("linux"):
        with contextlib.suppress(Exception):
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL))
    if os.getppid() != parent:
        os._exit(1)
    threading.Thread(target=_exit_after, args=(parent,), name="granwave-parent-watch",
                     daemon=True).start()


def _exit_after(pid: int) -> None:
    _wait_for_exit(pid)
    os._exit(1)


def _wait_for_exit(pid: int, poll: float = 0.5) -> None:
    """Return when process ``pid`` has exited: a ``pidfd`` becomes readable (Linux >= 5.3, not
    fooled by pid reuse), else ``os.kill(pid, 0)`` every ``poll`` seconds."""
    try:
        fd = os.pidfd_open(pid)
    except ProcessLookupError:
        return
    except (AttributeError, OSError):
        fd = None
    if fd is not None:
        select.select([fd], [], [])
        os.close(fd)
        return
    while True:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return
        except PermissionError:
            pass
        time.sleep(poll)


# ------------------------------------------------------------------------------------------
# interrupts


class Interrupted(KeyboardInterrupt):
    """A run stopped by SIGINT or SIGTERM. A ``KeyboardInterrupt`` (``except
    KeyboardInterrupt`` catches it); ``signum`` is the signal and ``exit_code`` the shell's
    ``128 + signum`` (130 for SIGINT, 143 for SIGTERM). :func:`run_blocks` raises it with a
    one-line message saying how many blocks are checkpointed."""

    def __init__(self, signum: int = signal.SIGINT, message: str = ""):
        self.signum = int(signum)
        self.exit_code = 128 + self.signum
        super().__init__(message or f"interrupted by {signal.Signals(self.signum).name}")

    def __reduce__(self):
        return type(self), (self.signum, str(self))


@contextlib.contextmanager
def signals_as_interrupt():
    """Context manager: in the body, SIGTERM and SIGINT raise :class:`Interrupted` in the main
    thread (so ``finally`` clauses run, workers are stopped and checkpoints kept); the previous
    handlers are restored on exit.

    The first signal raises; a second one during the clean-up ends the process at once with
    the signal's default action (the workers die with it). A signal that was ignored
    (``SIG_IGN``, e.g. SIGINT of a background job) stays ignored. Outside the main thread the
    body runs unchanged (Python delivers signals to the main thread only).
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    fired: list[int] = []

    def handler(signum, frame):
        if fired:  # impatient second signal: give up the orderly stop
            signal.signal(signum, signal.SIG_DFL)
            os.kill(os.getpid(), signum)
            return
        fired.append(signum)
        raise Interrupted(signum)

    previous = {}
    for sig in (signal.SIGINT, signal.SIGTERM):
        if signal.getsignal(sig) is not signal.SIG_IGN:
            previous[sig] = signal.signal(sig, handler)
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)


def _interrupted(exc: KeyboardInterrupt, n_done: int, n_blocks: int, checkpointed: bool,
                 desc: str) -> Interrupted:
    """The :class:`Interrupted` that :func:`run_blocks` raises for ``exc``."""
    kept = (f"{n_done} of {n_blocks} blocks checkpointed, rerun to resume" if checkpointed
            else f"{n_done} of {n_blocks} blocks were done, none kept (no checkpoint directory)")
    return Interrupted(getattr(exc, "signum", signal.SIGINT), f"{desc}: interrupted; {kept}")


# ------------------------------------------------------------------------------------------
# calling a block


def _call_block(func: Callable, realizations: range, kwargs: dict) -> dict:
    """Run one block (in this process or a worker) and return its arrays."""
    with blas_single_thread():
        res = func(realizations=realizations, **kwargs)
    if not isinstance(res, Mapping):
        raise TypeError(
            f"block function {_func_name(func)} must return a dict of arrays, "
            f"got {type(res).__name__}")
    return {k: np.asarray(v) for k, v in res.items()}


def _call_block_dask(func: Callable, realizations: range, kwargs: dict) -> dict:
    """:func:`_call_block` on a dask worker: numba single-threaded as in our worker processes
    (dask workers are not started by :func:`_worker_init`)."""
    if "numba" in sys.modules:
        with contextlib.suppress(Exception):
            sys.modules["numba"].set_num_threads(1)
    return _call_block(func, realizations, kwargs)


def _check_block_result(res: dict, blk: range, func: Callable) -> None:
    name = _func_name(func)
    if not res:
        raise ValueError(f"block function {name} returned an empty dict for {blk}")
    for k, v in res.items():
        if not isinstance(k, str) or not k or k in _RESERVED or "/" in k:
            raise ValueError(f"block function {name} returned an invalid key {k!r}")
        if v.ndim < 1:
            raise ValueError(
                f"block function {name}: result {k!r} must have a leading block axis "
                f"(ndim >= 1), got a 0-d array for {blk}")
        if v.dtype.hasobject:
            raise ValueError(f"block function {name}: result {k!r} has object dtype")


def _func_name(func) -> str:
    if isinstance(func, functools.partial):
        return f"partial({_func_name(func.func)})"
    return f"{getattr(func, '__module__', '?')}.{getattr(func, '__qualname__', repr(func))}"


def _feed(h, obj) -> None:
    """Feed a deterministic description of ``obj`` into hash ``h``."""
    if obj is None or isinstance(obj, (bool, str, bytes, numbers.Number, np.generic, range)):
        h.update(f"{type(obj).__name__}:{obj!r};".encode())
    elif isinstance(obj, np.ndarray):
        a = np.ascontiguousarray(obj)
        h.update(f"ndarray:{a.dtype.str}:{a.shape};".encode())
        h.update(a.tobytes() if not a.dtype.hasobject else pickle.dumps(a.tolist()))
    elif isinstance(obj, Mapping):
        h.update(b"map{")
        for k in sorted(obj, key=repr):
            _feed(h, k)
            _feed(h, obj[k])
        h.update(b"}")
    elif isinstance(obj, (list, tuple)):
        h.update(f"{type(obj).__name__}[".encode())
        for x in obj:
            _feed(h, x)
        h.update(b"]")
    elif isinstance(obj, functools.partial):
        h.update(b"partial(")
        _feed(h, obj.func)
        _feed(h, obj.args)
        _feed(h, obj.keywords)
        h.update(b")")
    elif callable(obj) and hasattr(obj, "__qualname__"):
        h.update(f"callable:{_func_name(obj)};".encode())
    else:
        try:
            h.update(pickle.dumps(obj, protocol=4))
        except Exception:
            h.update(repr(obj).encode())


def _signature(func, block_size: int, kwargs: dict) -> str:
    h = hashlib.sha256()
    _feed(h, func)
    _feed(h, block_size)
    _feed(h, kwargs)
    return h.hexdigest()[:32]


# ------------------------------------------------------------------------------------------
# checkpoints


def _block_path(checkpoint_dir: Path, i: int) -> Path:
    return checkpoint_dir / f"block-{i:05d}.npz"


def _save_block(path: Path, res: dict, blk: range, sig: str) -> None:
    from granwave_core.store import atomic_path

    with atomic_path(path) as tmp, open(tmp, "wb") as f:
        np.savez(f, __block__=np.array([blk.start, blk.stop], dtype=np.int64),
                 __signature__=np.array(sig), **res)


def _load_block(path: Path, blk: range, sig: str) -> dict | None:
    if not path.exists():
        return None
    try:
        with np.load(path, allow_pickle=False) as z:
            b = z["__block__"]
            s = str(z["__signature__"])
            if b.tolist() != [blk.start, blk.stop] or s != sig:
                log.info("checkpoint %s is from another run definition; recomputing it", path)
                return None
            return {k: z[k] for k in z.files if k not in _RESERVED}
    except Exception as exc:  # truncated / corrupt checkpoint: recompute the block
        log.warning("checkpoint %s is unreadable (%s: %s); recomputing it",
                    path, type(exc).__name__, exc)
        return None


# ------------------------------------------------------------------------------------------
# schedulers


def _mp_context():
    import multiprocessing as mp

    return mp.get_context("spawn")  # workers are our children: they die with us (_die_with)


def _run_serial(func, todo, kwargs, on_done) -> None:
    for i, blk in todo:
        on_done(i, _call_block(func, blk, kwargs))


def _run_processes(func, todo, kwargs, workers, on_done) -> None:
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    try:
        pickle.dumps(func)
    except Exception as exc:
        raise ValueError(
            f"with workers > 1 the block function must be a module-level function, "
            f"got {func!r} ({type(exc).__name__}: {exc})") from None
    ex = ProcessPoolExecutor(max_workers=min(workers, len(todo)), mp_context=_mp_context(),
                             initializer=_worker_init, initargs=(os.getpid(),))
    interrupted = False
    try:
        pending = {ex.submit(_call_block, func, blk, kwargs): i for i, blk in todo}
        error = None
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for fut in sorted(done, key=pending.get):
                i = pending.pop(fut)
                if fut.cancelled():
                    continue
                exc = fut.exception()
                if exc is not None:
                    if error is None:
                        error = exc
                        for other in pending:
                            other.cancel()
                    continue
                on_done(i, fut.result())
        if error is not None:
            raise error
    except KeyboardInterrupt:
        interrupted = True
        _stop_workers(ex)
        raise
    finally:
        ex.shutdown(wait=not interrupted, cancel_futures=True)
        if interrupted:  # the manager thread ends once the workers are gone; bounded anyway
            manager = getattr(ex, "_executor_manager_thread", None)
            if manager is not None:
                manager.join(_STOP_TIMEOUT)


_STOP_TIMEOUT = 5.0  # seconds a worker gets to end after SIGTERM before SIGKILL


def _stop_workers(ex) -> None:
    """Terminate the worker processes of ``ex`` and wait for them (bounded): SIGTERM, up to
    :data:`_STOP_TIMEOUT` seconds, then SIGKILL."""
    procs = list((getattr(ex, "_processes", None) or {}).values())
    for proc in procs:
        with contextlib.suppress(Exception):
            proc.terminate()
    deadline = time.monotonic() + _STOP_TIMEOUT
    for proc in procs:
        with contextlib.suppress(Exception):
            proc.join(max(deadline - time.monotonic(), 0.0))
            if proc.is_alive():
                proc.kill()
                proc.join(1.0)


def _run_dask(func, todo, kwargs, scheduler, on_done, worker_timeout: float) -> None:
    try:
        import distributed
    except ImportError as exc:  # pragma: no cover
        raise ValueError("scheduler is a dask address or client, but distributed is not "
                         "installed") from exc
    own = False
    if isinstance(scheduler, str):
        if scheduler == "dask":
            client = distributed.get_client()
        else:
            client = distributed.Client(scheduler)
            own = True
    else:
        client = scheduler
    tag = uuid.uuid4().hex[:12]
    futures = []
    try:
        futures = [client.submit(_call_block_dask, func, blk, kwargs, pure=False,
                                 key=f"granwave-block-{tag}-{i:05d}") for i, blk in todo]
        index = {f.key: i for f, (i, _) in zip(futures, todo)}
        done = distributed.as_completed(futures)
        idle = _IdleWatch(client, worker_timeout)
        while not done.is_empty():
            batch = done.next_batch(block=False)
            for fut in batch:
                on_done(index[fut.key], idle.result(fut))
            if not batch:
                idle.check()
                time.sleep(0.05)
    except BaseException:
        with contextlib.suppress(Exception):
            client.cancel(futures)
        raise
    finally:
        if own:
            client.close()


class _IdleWatch:
    """Raises ValueError from :meth:`check` once the cluster of ``client`` has had no live
    worker for ``timeout`` seconds (asked of the scheduler at most every ``timeout / 4``,
    at most every second)."""

    def __init__(self, client, timeout: float):
        self.client, self.timeout = client, timeout
        self.every = min(1.0, timeout / 4)
        self.next = 0.0
        self.since = None  # when no worker was first seen

    def result(self, fut):
        """``fut.result()`` of a finished future. A result lost with a dead worker before it
        was fetched is computed again if there is a live worker, else :meth:`check` fails
        (after at most twice the timeout)."""
        while True:
            try:
                return fut.result(timeout=self.timeout)
            except TimeoutError:
                self.check()

    def check(self) -> None:
        now = time.monotonic()
        if now < self.next:
            return
        self.next = now + self.every
        if self.client.nthreads():
            self.since = None
        elif self.since is None:
            self.since = now
        elif now - self.since >= self.timeout:
            raise ValueError(f"no live dask worker at {self.client.scheduler.address} for "
                             f"{self.timeout:g} s (expected >= 1 worker, found 0)")


_LOCAL_RE = re.compile(r"^local:(\d+)$")


def _parse_address(address) -> tuple[str, int | None]:
    """("local", N) for ``"local:N"``, ("remote", None) for ``"proto://host:port"``."""
    if not isinstance(address, str):
        raise ValueError(f"scheduler address must be a str ('tcp://host:port' or 'local:N'), "
                         f"got {address!r}")
    m = _LOCAL_RE.match(address)
    if m:
        n = int(m.group(1))
        if n < 1:
            raise ValueError(f"scheduler 'local:N' needs N >= 1 worker processes, got {address!r}")
        return "local", n
    if address.startswith("local"):
        raise ValueError(f"scheduler 'local:N' needs an integer N >= 1, got {address!r}")
    proto, sep, rest = address.partition("://")
    if not sep or not proto or not rest or not re.match(r"^[A-Za-z][A-Za-z0-9+.-]*$", proto):
        raise ValueError(f"scheduler address must be 'tcp://host:port' or 'local:N', "
                         f"got {address!r}")
    return "remote", None


@contextlib.contextmanager
def dask_client(address: str, *, timeout: float = 10.0):
    """A ``distributed.Client`` for the body of a ``with`` block, closed (and its cluster shut
    down) on exit.

    Parameters
    ----------
    address : str
        ``"tcp://host:port"`` (any dask protocol ``proto://...``): connect to a running
        scheduler (``dask scheduler``, with workers started by ``dask worker tcp://...``).
        ``"local:N"``: start a ``distributed.LocalCluster`` of ``N`` worker processes with one
        thread each (and ``OMP/OPENBLAS/MKL/NUMBA_NUM_THREADS=1``); scheduler, workers and
        dashboard (a free port) listen on 127.0.0.1 only, and the workers' scratch space is a
        temporary directory removed on exit.
    timeout : float
        Seconds to wait for the connection (> 0).

    Yields
    ------
    distributed.Client

    Raises
    ------
    ValueError
        A malformed address, ``distributed`` not installed, or no scheduler reachable at
        ``address`` within ``timeout`` (the message names the address).
    """
    kind, n = _parse_address(address)
    timeout = _positive_seconds("timeout", timeout)
    try:
        import dask
        import distributed
    except ImportError as exc:  # pragma: no cover
        raise ValueError(f"scheduler {address!r} needs the 'distributed' package "
                         "(pip install granwave_core[dask])") from exc
    with contextlib.ExitStack() as stack:  # closed in reverse: client, cluster, scratch
        try:
            if kind == "local":
                scratch = stack.enter_context(tempfile.TemporaryDirectory(
                    prefix="granwave-dask-", ignore_cleanup_errors=True))
                stack.enter_context(dask.config.set({"temporary-directory": scratch}))
                cluster = stack.enter_context(_closing(distributed.LocalCluster(
                    n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                    dashboard_address="127.0.0.1:0", local_directory=scratch,
                    env={v: "1" for v in _THREAD_ENV})))
                client = stack.enter_context(_closing(distributed.Client(cluster,
                                                                         timeout=timeout)))
                client.wait_for_workers(n, timeout=max(timeout, 60.0))  # all N, not the first
            else:
                client = stack.enter_context(_closing(distributed.Client(address,
                                                                         timeout=timeout)))
        except (OSError, TimeoutError) as exc:
            raise ValueError(f"cannot connect to the dask scheduler at {address!r} within "
                             f"{timeout:g} s ({type(exc).__name__}: {exc})") from None
        yield client


@contextlib.contextmanager
def _closing(obj):
    """``obj`` for the body, then ``obj.close()`` (errors while closing are ignored)."""
    try:
        yield obj
    finally:
        with contextlib.suppress(Exception):
            obj.close()


def _positive_seconds(name: str, x) -> float:
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Real) \
            or not np.isfinite(x) or not x > 0:
        raise ValueError(f"{name} must be a finite number > 0, got {x!r}")
    return float(x)


def _resolve_scheduler(scheduler, workers: int):
    if scheduler is None:
        return "serial" if workers == 1 else "processes"
    if isinstance(scheduler, str):
        return scheduler if scheduler in ("serial", "processes") else "dask"
    if hasattr(scheduler, "submit") and hasattr(scheduler, "gather"):
        return "dask"
    raise ValueError(
        "scheduler must be None, 'serial', 'processes', 'dask', a dask.distributed address "
        f"or Client, got {scheduler!r}")


@dataclasses.dataclass(frozen=True)
class Run:
    """How the blocks of a computation run: one explicit value instead of loose keywords.

    Attributes
    ----------
    workers : int
        Local worker processes (1 = in this process).
    scheduler : None, "serial", "processes", "dask", str or distributed.Client
        None -> "serial" if ``workers == 1`` else "processes"; a dask scheduler address
        ``"tcp://host:port"`` or a ``distributed.Client`` -> that cluster. Results are
        bit-identical whatever it is.
    checkpoint_dir : path or None
        Where finished blocks are checkpointed (None: no checkpoints).
    progress : bool
        Show a tqdm progress bar over blocks (stderr).
    worker_timeout : float
        Seconds a dask run waits while its cluster has no live worker before it fails with a
        ValueError (its futures cancelled); finite and > 0. Not used by the local schedulers.
    """

    workers: int = 1
    scheduler: object = None
    checkpoint_dir: str | os.PathLike | None = None
    progress: bool = True
    worker_timeout: float = 60.0

    def __post_init__(self):
        w = self.workers
        if isinstance(w, bool) or not isinstance(w, (numbers.Integral, np.integer)) or int(w) < 1:
            raise ValueError(f"workers must be an integer >= 1, got {w!r}")
        _resolve_scheduler(self.scheduler, int(w))  # ValueError now, not inside a build
        _positive_seconds("worker_timeout", self.worker_timeout)

    def replace(self, **changes) -> Run:
        """A copy with ``changes`` applied."""
        return dataclasses.replace(self, **changes)


# ------------------------------------------------------------------------------------------


def run_blocks(func: Callable[..., Mapping], n_realizations: int, *, block_size: int = 50,
               run: Run | None = None, desc: str | None = None,
               cost: Callable[[range], float] | None = None,
               **kwargs) -> dict[str, np.ndarray]:
    """Compute an ensemble in fixed blocks of realizations and concatenate the results.

    Parameters
    ----------
    func : callable
        ``func(realizations=range(start, stop), **kwargs) -> dict[str, array]``. Every array
        has a leading axis: ``len(realizations)`` for per-realization values, 1 for per-block
        sums. All blocks must return the same keys with the same trailing shapes. With
        ``workers > 1`` it must be a module-level (picklable) function and ``kwargs`` must be
        picklable.
    n_realizations : int
        Number of realizations (>= 1); realizations are numbered ``0 .. n-1``.
    block_size : int
        Realizations per block. Part of the dataset definition: results reduced over blocks
        depend on it, they do not depend on ``workers`` or ``scheduler``.
    run : Run, optional
        Workers, scheduler, checkpoint directory and progress bar (default ``Run()``: serial,
        no checkpoints, progress bar). With a ``checkpoint_dir`` finished blocks are loaded, not
        recomputed; the directory is left in place (the engine removes it after the final
        dataset is written). Results do not depend on the workers or the scheduler.
    desc : str, optional
        Label of the progress bar.
    cost : callable, optional
        ``cost(realizations) -> float``, the relative run time of a block: blocks are started
        in order of decreasing cost (longest first, ties in block order), so that unequal
        blocks finish together on a few workers. Only the start order changes, never a
        result.
    **kwargs
        Passed to every call of ``func``.

    Notes
    -----
    Blocks run with single-threaded BLAS everywhere; worker processes also run numba
    single-threaded. A ``parallel=True`` numba kernel called by ``func`` must therefore give
    the same bits for any thread count (parallelise over independent realizations, never
    reduce across threads).

    Returns
    -------
    dict of str -> numpy.ndarray
        Per-block results concatenated along axis 0 in block order.

    Raises
    ------
    ValueError
        Bad arguments, or blocks returning inconsistent results.
    """
    blocks = block_ranges(n_realizations, block_size)
    run = Run() if run is None else run
    if not isinstance(run, Run):
        raise ValueError(f"run must be a granwave_core.ensemble.Run, got {type(run).__name__}")
    workers, scheduler, progress = int(run.workers), run.scheduler, run.progress
    if not callable(func):
        raise ValueError(f"func must be callable, got {func!r}")
    mode = _resolve_scheduler(scheduler, workers)

    ckpt = Path(run.checkpoint_dir) if run.checkpoint_dir is not None else None
    sig = _signature(func, int(block_size), kwargs)
    results: list[dict | None] = [None] * len(blocks)
    if ckpt is not None:
        ckpt.mkdir(parents=True, exist_ok=True)
        for i, blk in enumerate(blocks):
            results[i] = _load_block(_block_path(ckpt, i), blk, sig)
        n_loaded = sum(r is not None for r in results)
        if n_loaded:
            log.info("%s: resuming, %d of %d blocks loaded from %s",
                     desc or _func_name(func), n_loaded, len(blocks), ckpt)
    todo = [(i, blk) for i, blk in enumerate(blocks) if results[i] is None]
    if cost is not None:
        costs = [float(cost(blk)) for _, blk in todo]
        if not all(np.isfinite(c) for c in costs):
            raise ValueError(f"cost must return finite numbers, got {costs}")
        todo = [todo[k] for k in sorted(range(len(todo)), key=lambda k: -costs[k])]

    from tqdm import tqdm  # plain text bar on stderr (also in notebooks: no widgets needed)

    bar = tqdm(total=len(blocks), initial=len(blocks) - len(todo), desc=desc, unit="block",
               disable=not progress, file=sys.stderr, dynamic_ncols=True)

    def on_done(i: int, res: dict) -> None:
        res = {k: np.asarray(v) for k, v in res.items()}
        _check_block_result(res, blocks[i], func)
        if ckpt is not None:
            _save_block(_block_path(ckpt, i), res, blocks[i], sig)
        results[i] = res
        bar.update(1)

    try:
        if todo:
            if mode == "serial":
                _run_serial(func, todo, kwargs, on_done)
            elif mode == "processes":
                _run_processes(func, todo, kwargs, workers, on_done)
            else:
                _run_dask(func, todo, kwargs, scheduler, on_done, float(run.worker_timeout))
    except KeyboardInterrupt as exc:  # SIGINT, or SIGTERM under signals_as_interrupt()
        # what a rerun loads (a block saved just before the interrupt is on disk, not here)
        done = sum(r is not None or (ckpt is not None and _load_block(
            _block_path(ckpt, i), blocks[i], sig) is not None) for i, r in enumerate(results))
        raise _interrupted(exc, done, len(blocks), ckpt is not None,
                           desc or _func_name(func)) from exc
    finally:
        bar.close()
    return _concatenate(results, blocks, func)


def _concatenate(results: list[dict], blocks: list[range], func) -> dict[str, np.ndarray]:
    keys = list(results[0])
    out = {}
    for i, res in enumerate(results):
        if set(res) != set(keys):
            raise ValueError(
                f"block function {_func_name(func)} returned keys {sorted(res)} for block "
                f"{blocks[i]}, expected {sorted(keys)} as for block {blocks[0]}")
    for k in keys:
        parts = [res[k] for res in results]
        shapes = {p.shape[1:] for p in parts}
        if len(shapes) != 1:
            raise ValueError(
                f"block function {_func_name(func)}: result {k!r} has different trailing "
                f"shapes across blocks: {sorted(shapes)}")
        out[k] = np.concatenate(parts, axis=0)
    return out
