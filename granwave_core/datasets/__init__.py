"""Registry of named datasets, and the cache that computes, stores and verifies them.

A :class:`DatasetSpec` says what a dataset is (name, chapter, model version, the parameters of
each profile, the builder) and which thesis figures and tables it feeds. Chapter modules
(``granwave_core.datasets.ch2``, ``ch3``, ...) create their specs and :func:`register` them on
import; this module imports them lazily (:func:`_load_all`) so that they can import it.

:func:`get` is the only way the book, the figures and the claims obtain data::

    path = <root>/<profile>/ch<chapter>/<name>.nc

* present, intact and fresh (``attrs["key"] == dataset_key(name, params, model_version)``)
  -> loaded;
* missing or stale (other parameters or model version) -> recomputed (the log says why);
* corrupt or truncated (read error, HDF5 fletcher32 or sha256 mismatch) -> moved aside as
  ``<name>.nc.corrupt-<time>`` (never deleted, never read as data) and recomputed.

Builds checkpoint finished blocks under ``<root>/.checkpoints/<name>-<profile>-<key>/`` (so an
interrupted build resumes), get provenance attributes (:mod:`granwave_core.provenance`), are
written atomically (:func:`granwave_core.store.atomic_write_netcdf`) and the checkpoints are
removed afterwards. The returned Dataset is always the one read back from the file, so a fresh
computation and a cached load give identical objects.

``get(..., scheduler=...)`` runs the builder's blocks on a dask cluster (a ``distributed.Client``
or an address, see :func:`granwave_core.ensemble.use_scheduler`); the result is bit-identical to
a serial build.

Besides the chapter modules, the modules named in ``$GRANWAVE_PLUGINS`` (comma-separated,
importable) are imported by :func:`_load_all`, so that extra specs (tests, experiments) are
registered in a ``granwave`` subprocess too.

The data root is ``$GRANWAVE_DATA`` if set, else ``<repository>/data`` (the directory holding
``granwave_core`` when it has a ``pyproject.toml`` or ``.git``), else ``./data``.
"""

from __future__ import annotations

import contextlib
import copy
import importlib
import logging
import os
import re
import shutil
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from granwave_core.provenance import canonical_json, canonical_params, dataset_key, provenance
from granwave_core.store import (
    CorruptDataError,
    StaleDataError,
    atomic_write_netcdf,
    check_fresh,
    move_aside,
    open_checked,
)

__all__ = [
    "DatasetSpec",
    "VerifyResult",
    "REGISTRY",
    "PROFILES",
    "register",
    "unregister",
    "registered",
    "get_spec",
    "specs",
    "get",
    "status",
    "verify",
    "verify_all",
    "data_root",
    "data_path",
    "checkpoint_path",
    "default_profile",
]

log = logging.getLogger("granwave")

#: The profiles the book knows.
PROFILES = ("quick", "thesis")

#: Registered specs by name.
REGISTRY: dict[str, DatasetSpec] = {}

def chapter_modules(package: str) -> list[str]:
    """Names of the chapter modules (``ch*``) of a sub-package, sorted: one discovery rule for
    datasets, figures and claims, so a new chapter module needs no registration elsewhere."""
    import pkgutil

    pkg = importlib.import_module(package)
    return sorted(m.name for m in pkgutil.iter_modules(pkg.__path__) if m.name.startswith("ch"))
_NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


@dataclass(frozen=True)
class DatasetSpec:
    """Definition of a named dataset.

    Attributes
    ----------
    name : str
        Unique name, also the file name (``<name>.nc``).
    chapter : int
        Thesis chapter; files live under ``ch<chapter>/``.
    description : str
        One line for ``granwave list``.
    model_version : str
        Bump when the computation changes; files with another version are stale.
    profiles : dict
        ``{"quick": params, "thesis": params}``; params are JSON-like and include ``"seed"``.
    build : callable
        ``build(params, *, workers, checkpoint_dir, progress) -> xarray.Dataset``.
    fingerprint : callable, optional
        ``fingerprint(params, realizations: list[int]) -> dict[str, array]``: recomputes, for
        the given realizations only, quantities the built Dataset stores as variables
        ``fp_<key>`` (keys may already carry the ``fp_`` prefix) with leading dimension
        ``realization``.
    figures : tuple of str
        Thesis figures and tables fed by the dataset, e.g. ``("Fig 2.5", "Table 2.4")``.
    committed : bool
        Whether the thesis-profile file is committed to the repository (default True). A spec
        with ``committed=False`` is skipped by :func:`verify_all` when its thesis file is
        missing instead of failing; ``tests/test_resume.py`` checks that every other spec with
        a thesis profile has its file in git.
    """

    name: str
    chapter: int
    description: str
    model_version: str
    profiles: dict
    build: Callable[..., xr.Dataset]
    fingerprint: Callable | None = None
    figures: tuple = ()
    committed: bool = True

    def params(self, profile: str) -> dict:
        """Parameters of ``profile`` (ValueError naming the available profiles)."""
        if profile not in self.profiles:
            raise ValueError(
                f"dataset {self.name!r} has no profile {profile!r}; available profiles: "
                f"{sorted(self.profiles)}")
        return self.profiles[profile]

    def key(self, profile: str) -> str:
        """Dataset key of ``profile``."""
        return dataset_key(self.name, self.params(profile), self.model_version)


@dataclass
class VerifyResult:
    """Outcome of :func:`verify`."""

    ok: bool
    message: str
    details: dict = field(default_factory=dict)
    name: str = ""
    profile: str = ""
    skipped: bool = False

    def __bool__(self) -> bool:
        return self.ok


# ------------------------------------------------------------------------------------------
# registry


def _load_all() -> None:
    """Import the chapter modules (they register their specs); absent chapters are skipped."""
    for mod in chapter_modules(__name__):
        importlib.import_module(f"{__name__}.{mod}")
    for mod in os.environ.get("GRANWAVE_PLUGINS", "").split(","):
        if mod.strip():
            importlib.import_module(mod.strip())


def _same_source(a: DatasetSpec, b: DatasetSpec) -> bool:
    fa, fb = a.build, b.build
    return (getattr(fa, "__module__", None), getattr(fa, "__qualname__", None)) == \
        (getattr(fb, "__module__", None), getattr(fb, "__qualname__", None))


def _validate_spec(spec: DatasetSpec) -> None:
    if not isinstance(spec, DatasetSpec):
        raise ValueError(f"spec must be a DatasetSpec, got {type(spec).__name__}")
    if not isinstance(spec.name, str) or not _NAME_RE.match(spec.name):
        raise ValueError(f"spec.name must be letters, digits, '_', '-', '.', got {spec.name!r}")
    if isinstance(spec.chapter, bool) or not isinstance(spec.chapter, (int, np.integer)) \
            or spec.chapter < 0:
        raise ValueError(f"spec.chapter must be an integer >= 0, got {spec.chapter!r}")
    if not isinstance(spec.model_version, str) or not spec.model_version:
        raise ValueError(f"spec.model_version must be a non-empty str, got {spec.model_version!r}")
    if not isinstance(spec.profiles, dict) or not spec.profiles:
        raise ValueError(f"spec.profiles must be a non-empty dict, got {spec.profiles!r}")
    for prof, params in spec.profiles.items():
        if not isinstance(prof, str) or not _NAME_RE.match(prof):
            raise ValueError(f"profile names must be simple strings, got {prof!r}")
        if not isinstance(params, dict):
            raise ValueError(f"spec.profiles[{prof!r}] must be a dict, got {type(params).__name__}")
        canonical_params(params, f"{spec.name}.profiles[{prof!r}]")
    if not callable(spec.build):
        raise ValueError(f"spec.build must be callable, got {spec.build!r}")
    if spec.fingerprint is not None and not callable(spec.fingerprint):
        raise ValueError(f"spec.fingerprint must be callable or None, got {spec.fingerprint!r}")
    if not isinstance(spec.committed, bool):
        raise ValueError(f"spec.committed must be a bool, got {spec.committed!r}")


def profiles(quick: dict, thesis: dict, **common) -> dict:
    """The ``profiles`` of a DatasetSpec: parameters shared by both profiles plus each one's."""
    return {"quick": {**common, **quick}, "thesis": {**common, **thesis}}


def register(spec: DatasetSpec, replace: bool = False) -> DatasetSpec:
    """Add ``spec`` to :data:`REGISTRY`.

    A second spec with the same name raises ``ValueError`` unless ``replace=True`` or it comes
    from the same builder (a module imported again).
    """
    _validate_spec(spec)
    old = REGISTRY.get(spec.name)
    if old is not None and old is not spec and not replace and not _same_source(old, spec):
        raise ValueError(f"dataset {spec.name!r} is already registered "
                         f"(by {getattr(old.build, '__module__', '?')}); use replace=True")
    REGISTRY[spec.name] = spec
    return spec


def unregister(name: str) -> DatasetSpec | None:
    """Remove a spec from the registry; return it (None if absent)."""
    return REGISTRY.pop(name, None)


@contextlib.contextmanager
def registered(*specs: DatasetSpec):
    """Context manager registering ``specs`` for its body (tests), then restoring the registry."""
    _load_all()
    saved = {s.name: REGISTRY.get(s.name) for s in specs}
    try:
        for s in specs:
            register(s, replace=True)
        yield specs[0] if len(specs) == 1 else specs
    finally:
        for name, old in saved.items():
            if old is None:
                REGISTRY.pop(name, None)
            else:
                REGISTRY[name] = old


def get_spec(name: str) -> DatasetSpec:
    """The registered spec ``name`` (ValueError listing the known names)."""
    _load_all()
    try:
        return REGISTRY[name]
    except KeyError:
        raise ValueError(f"unknown dataset {name!r}; known datasets: {sorted(REGISTRY)}") from None


def specs() -> list[DatasetSpec]:
    """All registered specs, by chapter then name."""
    _load_all()
    return sorted(REGISTRY.values(), key=lambda s: (s.chapter, s.name))


# ------------------------------------------------------------------------------------------
# paths


def default_profile() -> str:
    """``$GRANWAVE_PROFILE`` (default ``"thesis"``), checked to be one of :data:`PROFILES`."""
    prof = os.environ.get("GRANWAVE_PROFILE", "thesis")
    if prof not in PROFILES:
        raise ValueError(f"GRANWAVE_PROFILE must be one of {list(PROFILES)}, got {prof!r}")
    return prof


def data_root(root: str | os.PathLike | None = None) -> Path:
    """The data directory: ``root`` if given, else ``$GRANWAVE_DATA``, else the repository's
    ``data/computed/`` (or ``./data/computed``); ``data/thesis/`` holds transcribed thesis
    values, never computed data."""
    if root is not None:
        return Path(root)
    env = os.environ.get("GRANWAVE_DATA")
    if env:
        return Path(env)
    repo = Path(__file__).resolve().parent.parent.parent
    if (repo / "pyproject.toml").exists() or (repo / ".git").exists():
        return repo / "data" / "computed"
    return Path.cwd() / "data" / "computed"


def _profile(profile: str | None) -> str:
    return default_profile() if profile is None else profile


def data_path(name: str, profile: str | None = "thesis", root=None) -> Path:
    """``<root>/<profile>/ch<chapter>/<name>.nc`` (``profile=None``: :func:`default_profile`)."""
    profile = _profile(profile)
    spec = get_spec(name)
    spec.params(profile)
    return data_root(root) / profile / f"ch{spec.chapter}" / f"{name}.nc"


def checkpoint_path(name: str, profile: str | None = "thesis", root=None) -> Path:
    """``<root>/.checkpoints/<name>-<profile>-<key>/``."""
    profile = _profile(profile)
    spec = get_spec(name)
    return data_root(root) / ".checkpoints" / f"{name}-{profile}-{spec.key(profile)}"


# ------------------------------------------------------------------------------------------
# get


def _check(spec: DatasetSpec, profile: str, path: Path):
    """(state, dataset or None, reason); state in missing / corrupt / stale / fresh."""
    if not path.exists():
        return "missing", None, f"{path} does not exist"
    params = spec.params(profile)
    try:
        ds = open_checked(path)
    except CorruptDataError as exc:
        return "corrupt", None, str(exc)
    try:
        check_fresh(ds, dataset_key(spec.name, params, spec.model_version),
                    model_version=spec.model_version, params_json=canonical_json(params),
                    path=path)
    except StaleDataError as exc:
        return "stale", ds, str(exc)
    return "fresh", ds, "fresh"


def status(name: str, profile: str | None = "thesis", *, root=None) -> str:
    """State of the file of ``name``: ``"fresh"``, ``"stale"``, ``"corrupt"`` or
    ``"missing"`` (reads the file, changes nothing)."""
    profile = _profile(profile)
    spec = get_spec(name)
    return _check(spec, profile, data_path(name, profile, root))[0]


def _fp_name(key: str) -> str:
    return key if key.startswith("fp_") else f"fp_{key}"


def _build(spec: DatasetSpec, profile: str, path: Path, *, workers, progress, root,
           scheduler=None) -> None:
    from granwave_core.ensemble import use_scheduler

    params = spec.params(profile)
    ckpt = checkpoint_path(spec.name, profile, root)
    # the builder gets a copy: whatever it does to it cannot change the spec or the key
    with use_scheduler(scheduler):  # the builder's run_blocks calls run there
        ds = spec.build(copy.deepcopy(params), workers=workers, checkpoint_dir=ckpt,
                        progress=progress)
    if not isinstance(ds, xr.Dataset):
        raise ValueError(f"builder of {spec.name!r} must return an xarray.Dataset, "
                         f"got {type(ds).__name__}")
    if spec.fingerprint is not None and not any(str(v).startswith("fp_") for v in ds.data_vars):
        raise ValueError(f"dataset {spec.name!r} declares a fingerprint but its builder stored "
                         "no fp_* variables")
    ds = ds.copy(deep=False)
    ds.attrs = {**ds.attrs, **provenance(spec.name, params, params.get("seed"),
                                         spec.model_version, ds.attrs.get("realizations"))}
    atomic_write_netcdf(ds, path)
    shutil.rmtree(ckpt, ignore_errors=True)


def get(name: str, profile: str | None = "thesis", *, workers: int = 1, recompute: bool = False,
        progress: bool = True, root=None, scheduler=None) -> xr.Dataset:
    """The dataset ``name`` at ``profile``: loaded if fresh, else (re)computed and stored.

    Parameters
    ----------
    name : str
        Registered dataset name.
    profile : str or None
        ``"quick"`` or ``"thesis"`` (any profile the spec defines); None:
        :func:`default_profile` (``$GRANWAVE_PROFILE``).
    workers : int
        Worker processes for a computation.
    recompute : bool
        Recompute even if a fresh file exists.
    progress : bool
        Progress bar during a computation.
    root : path, optional
        Data root (default :func:`data_root`).
    scheduler : None, "serial", "processes", str or distributed.Client
        Where the blocks of a computation run (see :func:`granwave_core.ensemble.run_blocks`):
        None -> in this process or ``workers`` local processes; a ``distributed.Client`` or a
        scheduler address ``"tcp://host:port"`` -> that dask cluster. The result does not
        depend on it. (``granwave compute --scheduler`` also accepts ``"local:N"``, see
        :func:`granwave_core.ensemble.dask_client`.)

    Returns
    -------
    xarray.Dataset
        In memory, read back from the file, with provenance attributes.
    """
    return _get(name, profile, workers=workers, recompute=recompute, progress=progress,
                root=root, scheduler=scheduler)[0]


def _get(name, profile="thesis", *, workers=1, recompute=False, progress=True, root=None,
         scheduler=None):
    """:func:`get` returning ``(dataset, action, reason)``; action "loaded" or "computed"."""
    profile = _profile(profile)
    spec = get_spec(name)
    spec.params(profile)
    path = data_path(name, profile, root)
    if recompute:
        state, reason = "forced", "recompute requested"
        if path.exists():
            st, _, why = _check(spec, profile, path)
            if st == "corrupt":
                log.warning("%s", why)
                move_aside(path)
    else:
        state, ds, reason = _check(spec, profile, path)
        if state == "fresh":
            log.debug("%s [%s]: loaded fresh %s", name, profile, path)
            return ds, "loaded", reason
        if state == "corrupt":
            log.warning("%s [%s]: corrupt file, recomputing: %s", name, profile, reason)
            move_aside(path)
        elif state == "stale":
            log.info("%s [%s]: recomputing, %s", name, profile, reason)
        else:
            log.info("%s [%s]: computing, %s", name, profile, reason)
    if state == "forced":
        log.info("%s [%s]: recomputing (%s)", name, profile, reason)
    _build(spec, profile, path, workers=workers, progress=progress, root=root,
           scheduler=scheduler)
    return open_checked(path), "computed", reason


# ------------------------------------------------------------------------------------------
# verify


def _pick_realizations(n: int, n_check: int, key: str) -> list[int]:
    """First, last and seeded random picks among positions 0..n-1 (distinct, sorted)."""
    if isinstance(n_check, bool) or not isinstance(n_check, (int, np.integer)) or n_check < 1:
        raise ValueError(f"n_check must be an integer >= 1, got {n_check!r}")
    picks = [0, n - 1][: max(n_check, 0)]
    rest = [i for i in range(1, n - 1)]
    extra = max(n_check - 2, 0)
    if extra and rest:
        rng = np.random.default_rng(int(key, 16))
        picks += rng.choice(rest, size=min(extra, len(rest)), replace=False).tolist()
    return sorted(set(int(p) for p in picks))


def verify(name: str, profile: str | None = "thesis", n_check: int = 3, *,
           root=None) -> VerifyResult:
    """Check that the stored file of ``name`` is what the code computes.

    The file must exist, be intact and fresh. Then ``n_check`` realizations (the first, the
    last and seeded random ones) are recomputed with ``spec.fingerprint`` and compared with
    the stored ``fp_*`` variables (``rtol=1e-10, atol=1e-12``).

    Returns
    -------
    VerifyResult
        ``ok``, a one-line ``message`` and ``details`` (realizations checked, max abs
        difference per variable).
    """
    profile = _profile(profile)
    spec = get_spec(name)
    spec.params(profile)
    path = data_path(name, profile, root)
    res = dict(name=name, profile=profile)
    state, ds, reason = _check(spec, profile, path)
    if state != "fresh":
        return VerifyResult(False, f"{state}: {reason}", {"path": str(path)}, **res)
    if spec.fingerprint is None:
        return VerifyResult(True, "intact and fresh; no fingerprint", {"path": str(path)}, **res)
    fp_vars = [str(v) for v in ds.data_vars if str(v).startswith("fp_")]
    if not fp_vars:
        return VerifyResult(False, "spec has a fingerprint but the file has no fp_* variables",
                            {"path": str(path)}, **res)
    n = None
    for v in fp_vars:
        if ds[v].dims[:1] != ("realization",):
            return VerifyResult(False, f"{v} has dims {ds[v].dims}, expected leading "
                                "'realization'", {"path": str(path)}, **res)
        n = ds.sizes["realization"]
    if "realization" in ds.coords:
        numbers_ = [int(x) for x in ds["realization"].values]
    else:
        numbers_ = list(range(n))
    pos = _pick_realizations(n, n_check, spec.key(profile))
    realizations = [numbers_[p] for p in pos]
    params = spec.params(profile)
    from granwave_core.ensemble import blas_single_thread

    with blas_single_thread():  # as the blocks ran
        got = spec.fingerprint(copy.deepcopy(params), list(realizations))
    details = {"path": str(path), "realizations": realizations, "max_abs_diff": {}}
    problems = []
    for k, value in got.items():
        v = _fp_name(k)
        if v not in ds:
            problems.append(f"{v} not stored")
            continue
        stored = ds[v].values[pos]
        value = np.asarray(value)
        if value.shape != stored.shape:
            problems.append(f"{v}: shape {value.shape} != stored {stored.shape}")
            continue
        diff = np.abs(value.astype(float) - stored.astype(float))
        details["max_abs_diff"][v] = float(np.nanmax(diff)) if diff.size else 0.0
        if not np.allclose(value, stored, rtol=1e-10, atol=1e-12, equal_nan=True):
            problems.append(f"{v}: max |diff| {details['max_abs_diff'][v]:.3g}")
    missing = sorted(set(fp_vars) - {_fp_name(k) for k in got})
    if missing:
        problems.append(f"fingerprint does not recompute {missing}")
    if problems:
        return VerifyResult(False, "mismatch: " + "; ".join(problems), details, **res)
    return VerifyResult(True, f"{len(realizations)} realizations {realizations} match",
                        details, **res)


def verify_all(profile: str | None = "thesis", n_check: int = 3, *, names=None,
               root=None) -> list[VerifyResult]:
    """:func:`verify` every registered spec (or ``names``).

    A missing file is a failure for the thesis profile (its files are committed) unless the spec
    says ``committed=False``, and skipped otherwise; specs without a fingerprint are checked
    for integrity and freshness only; specs without ``profile`` are skipped.
    """
    profile = _profile(profile)
    out = []
    selected = [get_spec(n) for n in names] if names else specs()
    for spec in selected:
        base = dict(name=spec.name, profile=profile)
        if profile not in spec.profiles:
            out.append(VerifyResult(True, f"skipped: no profile {profile!r}", {}, skipped=True,
                                    **base))
            continue
        path = data_path(spec.name, profile, root)
        if not path.exists():
            if profile == "thesis" and spec.committed:
                out.append(VerifyResult(False, f"missing: {path}", {"path": str(path)}, **base))
            else:
                why = "not committed" if profile == "thesis" else "not computed"
                out.append(VerifyResult(True, f"skipped: {why} ({path})",
                                        {"path": str(path)}, skipped=True, **base))
            continue
        try:
            out.append(verify(spec.name, profile, n_check, root=root))
        except Exception as exc:  # a fingerprint that crashes is a failure, not a crash
            out.append(VerifyResult(False, f"error: {type(exc).__name__}: {exc}", {}, **base))
    return out
