"""Dataset files: atomic netCDF writes and checked reads.

Files are netCDF-4 (HDF5) written through xarray's ``h5netcdf`` engine. Two independent
integrity checks make a corrupted or truncated file fail loudly instead of being read:

1. HDF5 filters on every variable with at least one dimension: ``zlib`` (gzip level 4) and the
   ``fletcher32`` checksum of every chunk (xarray's h5netcdf backend passes the netCDF4-style
   encoding ``{"zlib": True, "complevel": 4, "fletcher32": True}`` to ``h5py``). Strings are
   stored as character arrays (``dtype="S1"``) so that they can be filtered too. HDF5 cannot
   filter 0-d (scalar) variables.
2. A sha256 (``granwave_sha256``) of everything stored that changes what is read: the raw
   contents of every HDF5 dataset (name, dtype, shape, bytes), every attribute of every
   dataset and of the file (``params``, ``seed``, ``scale_factor``, ``_FillValue``, units,
   ...), and the dimension scales attached to each dataset (dims and coordinates), read back
   with ``h5py`` right after writing (:func:`raw_checksum`). It covers what the filters
   cannot: scalars, dimension variables and attributes edited in place.

Reading is bounded (:func:`probe`): the integrity check runs first in a forked child process
with a time limit, so a damaged HDF5 header that would make the library loop is reported as
damaged instead of hanging the reader.

:func:`atomic_write_netcdf` writes to a temporary file in the target directory, adds the
checksum, fsyncs and renames it over the target (``os.replace``), so a reader sees the old file
or the new one, never a partial one. :func:`open_checked` loads the whole file into memory,
closes it and turns *any* failure (``OSError``, ``ValueError``, ``KeyError``, h5py errors,
checksum mismatch) into :class:`CorruptDataError`.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import hashlib
import json
import logging
import numbers
import os
import uuid
from pathlib import Path

import numpy as np
import xarray as xr

__all__ = [
    "StoreError",
    "CorruptDataError",
    "StaleDataError",
    "ENCODING",
    "CHECKSUM_ATTR",
    "atomic_write_netcdf",
    "open_checked",
    "check_fresh",
    "open_fresh",
    "move_aside",
    "raw_checksum",
    "data_checksum",
    "probe",
    "remove_stale_temporaries",
    "CHECKSUM_SCHEME",
]

log = logging.getLogger("granwave")

#: HDF5 filters applied to every variable with at least one dimension.
ENCODING = {"zlib": True, "complevel": 4, "fletcher32": True}

#: Global attribute holding the sha256 of the raw stored data and attributes.
CHECKSUM_ATTR = "granwave_sha256"

#: Prefix of the checksum value: which contents it covers (v2: data, attributes, dimensions).
CHECKSUM_SCHEME = "v2"

#: Seconds a file may take to open and check in :func:`probe` (``$GRANWAVE_OPEN_TIMEOUT``).
OPEN_TIMEOUT = 30.0

# encoding keys that carry meaning (kept from a variable's own encoding); storage-layout keys
# such as chunksizes / contiguous / source from a previously opened file are dropped.
_KEEP_ENCODING = ("_FillValue", "dtype", "units", "calendar", "scale_factor", "add_offset")


class StoreError(Exception):
    """Base class of dataset store errors."""


class CorruptDataError(StoreError):
    """A dataset file cannot be read, or its checksums do not match (never use its data)."""


class StaleDataError(StoreError):
    """A dataset file is intact but was computed for other parameters or model version."""


# ------------------------------------------------------------------------------------------
# writing


def _nc_attr(name: str, value):
    """A netCDF-compatible attribute value (str, number or 1-D numeric array)."""
    if isinstance(value, (str, bytes)):
        return value
    if value is None:
        return "none"
    if isinstance(value, (bool, np.bool_)):
        return int(value)
    if isinstance(value, (numbers.Number, np.number)):
        if isinstance(value, (complex, np.complexfloating)):
            return repr(complex(value))
        return value
    if isinstance(value, (list, tuple, np.ndarray)):
        arr = np.asarray(value)
        if arr.ndim == 1 and arr.size and arr.dtype.kind in "iuf":
            return arr
    from granwave_core.provenance import canonical_json

    try:
        return canonical_json(value)
    except ValueError:
        return json.dumps(value, default=str, sort_keys=True)


def _var_encoding(var: xr.Variable) -> dict:
    enc = {k: var.encoding[k] for k in _KEEP_ENCODING if k in var.encoding}
    if var.ndim == 0:
        return enc
    kind = var.dtype.kind
    if kind in "USO":
        if kind == "O" and not all(isinstance(x, (str, bytes)) for x in var.values.ravel()):
            return enc
        enc["dtype"] = "S1"  # character array: filterable, unlike variable-length strings
        enc.pop("_FillValue", None)
    elif kind not in "biufMm":
        return enc
    enc.update(ENCODING)
    return enc


def _canonical_bytes(a: np.ndarray) -> bytes:
    if a.dtype.hasobject:
        parts = []
        for x in a.ravel():
            b = x if isinstance(x, bytes) else str(x).encode("utf-8")
            parts.append(len(b).to_bytes(8, "little") + b)
        return b"".join(parts)
    if a.dtype.byteorder == ">":
        a = a.astype(a.dtype.newbyteorder("<"))
    return np.ascontiguousarray(a).tobytes()


def _feed_attrs(h, where: str, attrs) -> None:
    """Every attribute of one HDF5 object, sorted by name, except the checksum itself and the
    object references of the dimension-scale bookkeeping (covered by the scale names)."""
    for k in sorted(attrs.keys()):
        if k in (CHECKSUM_ATTR, "DIMENSION_LIST", "REFERENCE_LIST"):
            continue
        a = np.asarray(attrs[k])
        if a.dtype.kind == "O" and a.size and not isinstance(a.ravel()[0], (str, bytes)):
            continue  # other object references
        h.update(f"@{where}|{k}|{a.dtype.kind}{a.dtype.itemsize}|{a.shape}|".encode())
        h.update(_canonical_bytes(a))


def raw_checksum(path: str | os.PathLike) -> str:
    """``"v2:" +`` sha256 (hex) of the raw stored contents, attributes and dimension scales of
    every HDF5 dataset in the file at ``path``, and of the file's own attributes.

    Reading every dataset also runs the HDF5 filters, so a fletcher32 mismatch raises here.
    """
    import h5py

    h = hashlib.sha256(f"granwave-checksum-{CHECKSUM_SCHEME}\n".encode())
    with h5py.File(path, "r") as f:
        _feed_attrs(h, "/", f.attrs)
        names: list[str] = []
        f.visititems(lambda n, obj: names.append(n) if isinstance(obj, h5py.Dataset) else None)
        for n in sorted(names):
            d = f[n]
            a = d[()] if d.shape != () else np.asarray(d[()])
            a = np.asarray(a)
            h.update(f"{n}|{a.dtype.kind}{a.dtype.itemsize}|{a.shape}|".encode())
            h.update(_canonical_bytes(a))
            _feed_attrs(h, n, d.attrs)
            scales = [[s.name for s in dim.values()] for dim in d.dims]
            h.update(f"dims|{n}|{scales}|".encode())
    return f"{CHECKSUM_SCHEME}:{h.hexdigest()}"


def _fsync_dir(directory: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(directory, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike):
    """The one atomic write: yield a temporary path beside ``path`` to write; when the body
    succeeds, fsync it and rename it over ``path`` (readers see the old file or the new one,
    never a part); the temporary file is removed whatever happens."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}")
    try:
        yield tmp
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
        _fsync_dir(path.parent)
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)


def atomic_write_netcdf(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write ``ds`` to ``path`` atomically as checksummed, compressed netCDF-4.

    Parameters
    ----------
    ds : xarray.Dataset
        Dataset to write. Attribute values that netCDF cannot hold are converted: ``bool`` ->
        int, ``None`` -> ``"none"``, dicts and nested lists -> canonical JSON strings.
    path : path
        Target file; its directory is created if needed.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    import h5netcdf

    if not isinstance(ds, xr.Dataset):
        raise ValueError(f"ds must be an xarray.Dataset, got {type(ds).__name__}")
    path = Path(path)
    out = ds.copy(deep=False)
    out.attrs = {k: _nc_attr(k, v) for k, v in ds.attrs.items() if k != CHECKSUM_ATTR}
    for name, var in out.variables.items():
        var.attrs = {k: _nc_attr(f"{name}.{k}", v) for k, v in var.attrs.items()}
    encoding = {name: _var_encoding(var) for name, var in out.variables.items()}
    for d in out.dims:  # CF 2.5.1: no _FillValue on a coordinate variable
        if d in encoding and out[d].dtype.kind in "fc":
            encoding[d]["_FillValue"] = None
    remove_stale_temporaries(path)
    _check_free_space(path, out)
    try:
        with atomic_path(path) as tmp:
            out.to_netcdf(tmp, engine="h5netcdf", encoding=encoding)
            digest = raw_checksum(tmp)
            with h5netcdf.File(tmp, "a") as f:
                f.attrs[CHECKSUM_ATTR] = digest
    except OSError as exc:
        raise _write_error(path, out, exc) from None
    except Exception as exc:  # h5py reports a full disk as its own error types
        if _disk_full(exc):
            raise _write_error(path, out, exc) from None
        raise
    return path


def _free_bytes(path: Path) -> int | None:
    """Free bytes on the file system that will hold ``path`` (None if unknown)."""
    import shutil

    where = next((d for d in (path.parent, *path.parents) if d.exists()), Path.cwd())
    try:
        return shutil.disk_usage(where).free
    except OSError:
        return None


def _no_space(path: Path, need: int, free: int | None) -> OSError:
    import errno

    have = "unknown" if free is None else f"{free / 1e6:.1f} MB"
    return OSError(errno.ENOSPC, f"cannot write {path}: no space left on the device (need up to "
                                 f"{need / 1e6:.1f} MB, free {have}); the previous file, if any, "
                                 "is unchanged")


def _disk_full(exc: BaseException) -> bool:
    """Whether ``exc`` reports a full disk (an OSError's errno, or h5py's own wording)."""
    import errno

    return getattr(exc, "errno", None) == errno.ENOSPC or "space" in str(exc).lower() \
        or "errno = 28" in str(exc)


def _check_free_space(path: Path, ds: xr.Dataset) -> None:
    """Refuse a write the file system cannot hold before HDF5 starts it (the library may crash
    on a full disk instead of reporting it): free space must exceed the uncompressed size of
    the data plus 1 MB."""
    need = int(sum(v.nbytes for v in ds.variables.values())) + 2**20
    free = _free_bytes(path)
    if free is not None and free < need:
        raise _no_space(path, need, free)


def _write_error(path: Path, ds: xr.Dataset, exc: BaseException) -> OSError:
    """One-line OSError for a failed write: the path, the cause, and for a full disk the free
    space there against the (uncompressed) size of the data."""
    import errno

    if _disk_full(exc):
        return _no_space(path, int(sum(v.nbytes for v in ds.variables.values())),
                         _free_bytes(path))
    why = getattr(exc, "strerror", None) or str(exc).splitlines()[0]
    return OSError(getattr(exc, "errno", None) or errno.EIO,
                   f"cannot write {path}: {why}; the previous file, if any, is unchanged")


_TMP_RE = None


def remove_stale_temporaries(path: str | os.PathLike) -> list[Path]:
    """Remove the temporary files ``.<name>.tmp-<pid>-<hex>`` beside ``path`` left by a
    process that is gone (killed during a write); a live writer's file is kept."""
    import re

    global _TMP_RE
    if _TMP_RE is None:
        _TMP_RE = re.compile(r"^\.(?P<name>.+)\.tmp-(?P<pid>\d+)-[0-9a-f]{8}$")
    path = Path(path)
    removed = []
    if not path.parent.is_dir():
        return removed
    for f in path.parent.iterdir():
        m = _TMP_RE.match(f.name)
        if not m or m.group("name") != path.name:
            continue
        pid = int(m.group("pid"))
        if pid != os.getpid() and not _pid_alive(pid):
            with contextlib.suppress(OSError):
                f.unlink()
                removed.append(f)
                log.info("removed %s, left by the dead process %d", f.name, pid)
    return removed


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True
    return True


# ------------------------------------------------------------------------------------------
# reading


def _py_attr(v):
    if isinstance(v, np.generic):
        return v.item()
    return v


def data_checksum(path) -> str:
    """sha256 (hex) of the stored arrays only (name, dtype, shape, bytes): equal for two files
    that hold the same values whatever their attributes (creation time, history), so it is
    what comparisons of recomputed data use. It was also the whole checksum of files written
    before attributes were covered (read by :func:`open_checked` with ``legacy=True``)."""
    import h5py

    h = hashlib.sha256()
    with h5py.File(path, "r") as f:
        names: list[str] = []
        f.visititems(lambda n, obj: names.append(n) if isinstance(obj, h5py.Dataset) else None)
        for n in sorted(names):
            a = np.asarray(f[n][()])
            h.update(f"{n}|{a.dtype.kind}{a.dtype.itemsize}|{a.shape}|".encode())
            h.update(_canonical_bytes(a))
    return h.hexdigest()


def open_checked(path: str | os.PathLike, *, require_checksum: bool = True,
                 legacy: bool = False, digest: str | None = None) -> xr.Dataset:
    """Open a dataset file, load it completely into memory, close it, check its integrity.

    Parameters
    ----------
    path : path
        File written by :func:`atomic_write_netcdf`.
    require_checksum : bool
        Treat a file without the ``granwave_sha256`` attribute as corrupt (default).
    legacy : bool
        Also accept the data-only checksum of files written before attributes were covered
        (to re-stamp them, :func:`granwave_core.datasets.redescribe`); never for reading data.
    digest : str, optional
        The file's checksum as :func:`probe` just computed it (not recomputed here).

    Returns
    -------
    xarray.Dataset
        In memory (no open file handle). Numpy scalar attributes are returned as Python
        numbers.

    Raises
    ------
    FileNotFoundError
        If there is no file at ``path``.
    CorruptDataError
        On any read, decode or checksum failure; the message names the file.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no dataset file at {path}")
    try:
        with xr.open_dataset(path, engine="h5netcdf", cache=False) as ds:
            ds.load()
        stored = ds.attrs.get(CHECKSUM_ATTR)
        if stored is None:
            if require_checksum:
                raise CorruptDataError(f"{path}: no {CHECKSUM_ATTR} attribute (not written by "
                                       "granwave_core.store, or damaged)")
        else:
            actual = digest or raw_checksum(path)
            if legacy and ":" not in str(stored):
                actual = data_checksum(path)
            elif not str(stored).startswith(f"{CHECKSUM_SCHEME}:"):
                raise CorruptDataError(
                    f"{path}: checksum of another scheme (expected {CHECKSUM_SCHEME}: data, "
                    f"attributes and dimensions; found {str(stored)[:12]}...)")
            if str(stored) != actual:
                raise CorruptDataError(
                    f"{path}: data checksum mismatch (stored {stored}, computed {actual})")
    except CorruptDataError:
        raise
    except Exception as exc:
        raise CorruptDataError(f"{path}: cannot be read ({type(exc).__name__}: {exc})") from exc
    ds.attrs = {k: _py_attr(v) for k, v in ds.attrs.items()}
    for var in ds.variables.values():
        var.attrs = {k: _py_attr(v) for k, v in var.attrs.items()}
    return ds


def _open_timeout() -> float:
    env = os.environ.get("GRANWAVE_OPEN_TIMEOUT")
    if env:
        try:
            t = float(env)
        except ValueError:
            raise ValueError(f"GRANWAVE_OPEN_TIMEOUT must be a number of seconds > 0, got "
                             f"{env!r}") from None
        if not t > 0:
            raise ValueError(f"GRANWAVE_OPEN_TIMEOUT must be > 0, got {env!r}")
        return t
    return OPEN_TIMEOUT


def probe(path: str | os.PathLike, timeout: float | None = None) -> str | None:
    """Read every HDF5 object, attribute and chunk of ``path`` (:func:`raw_checksum`) within
    ``timeout`` seconds in a forked child process, so a damaged file that makes HDF5 loop
    cannot hang this process; return the checksum the child computed (pass it to
    :func:`open_checked` as ``digest`` to skip computing it twice).

    Raises :class:`CorruptDataError` (with the child's reason, or "did not finish within
    T s") or FileNotFoundError. Where ``fork`` is unavailable nothing is checked (None).
    """
    import select
    import signal

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no dataset file at {path}")
    timeout = _open_timeout() if timeout is None else float(timeout)
    if not hasattr(os, "fork"):  # pragma: no cover
        return None
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # child: check, report, exit without running the parent's cleanup
        code = 0
        try:
            os.close(r)
            try:
                msg = b"ok:" + raw_checksum(path).encode()
            except BaseException as exc:  # noqa: BLE001 - reported to the parent
                msg = (f"{path}: cannot be read ({type(exc).__name__}: {exc})".encode(
                    "utf-8", "replace")[:4000])
                code = 1
            os.write(w, msg)
        finally:
            os._exit(code)
    os.close(w)
    try:
        chunks = []
        deadline = _monotonic() + timeout
        while True:
            left = deadline - _monotonic()
            if left <= 0:
                with contextlib.suppress(ProcessLookupError):
                    os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
                raise CorruptDataError(f"{path}: reading did not finish within {timeout:g} s "
                                       "(a damaged HDF5 structure; expected a readable file)")
            ready, _, _ = select.select([r], [], [], min(left, 1.0))
            if ready:
                b = os.read(r, 65536)
                if not b:
                    break
                chunks.append(b)
        _, status = os.waitpid(pid, 0)
    finally:
        os.close(r)
    msg = b"".join(chunks).decode("utf-8", "replace")
    if os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0 and msg.startswith("ok:"):
        return msg[3:]
    if msg:
        raise CorruptDataError(msg if msg.startswith(str(path)) else f"{path}: {msg}")
    raise CorruptDataError(f"{path}: the reader died ({_status_text(status)})")


def _monotonic() -> float:
    import time

    return time.monotonic()


def _status_text(status: int) -> str:
    if os.WIFSIGNALED(status):
        return f"signal {os.WTERMSIG(status)}"
    return f"exit {os.WEXITSTATUS(status)}"


def check_fresh(ds: xr.Dataset, key: str, *, model_version: str | None = None,
                params_json: str | None = None, path=None) -> None:
    """Raise :class:`StaleDataError` unless ``ds.attrs["key"] == key``.

    The message says why: model version changed, parameters changed (naming the differing
    top-level parameters when ``params_json`` is given), or no key at all.
    """
    where = f"{path}: " if path is not None else ""
    found = ds.attrs.get("key")
    if found == key:
        return
    if found is None:
        raise StaleDataError(f"{where}no provenance key in attrs")
    reasons = []
    old_mv = ds.attrs.get("model_version")
    if model_version is not None and old_mv != model_version:
        reasons.append(f"model_version {old_mv!r} -> {model_version!r}")
    if params_json is not None and ds.attrs.get("params") != params_json:
        try:
            old = json.loads(ds.attrs.get("params", "{}"))
            new = json.loads(params_json)
            changed = sorted(k for k in set(old) | set(new) if old.get(k) != new.get(k))
            reasons.append("params changed: " + ", ".join(
                f"{k}: {old.get(k, '<absent>')!r} -> {new.get(k, '<absent>')!r}"
                for k in changed))
        except (ValueError, TypeError, AttributeError):
            reasons.append("params changed")
    if not reasons:
        reasons.append("dataset definition changed")
    raise StaleDataError(f"{where}stale (key {found} != {key}; {'; '.join(reasons)})")


def open_fresh(path, key: str, **kwargs) -> xr.Dataset:
    """:func:`open_checked` then :func:`check_fresh` (keyword arguments go to the latter)."""
    ds = open_checked(path)
    check_fresh(ds, key, path=path, **kwargs)
    return ds


def move_aside(path: str | os.PathLike) -> Path:
    """Rename a bad file to ``<name>.corrupt-<UTC time>`` (never delete it) and return the
    new path."""
    path = Path(path)
    stamp = _dt.datetime.now(_dt.timezone.utc).strftime("%Y%m%dT%H%M%S%fZ")
    target = path.with_name(f"{path.name}.corrupt-{stamp}")
    os.replace(path, target)
    log.warning("moved corrupt dataset file %s aside to %s", path, target.name)
    return target
