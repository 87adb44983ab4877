"""The dataset engine: registry, cache, build and verify of named datasets.

A :class:`DatasetSpec` declares a dataset once: its parameters per profile, the *block*
function that computes a block of realizations, the *arguments* it takes from the parameters,
and the *reduction* that turns the concatenated block results into an ``xarray.Dataset``. The
build (:func:`build`) and the verification fingerprint (:func:`fingerprint`) are derived from
that declaration, so the code that makes the data is the code that verifies it.

Each chapter package declares ``SPECS`` in ``granwave_core/chapters/chN/data.py``;
:func:`specs` collects them (and the ``SPECS`` of the modules named in ``$GRANWAVE_PLUGINS``,
comma-separated) without any registration side effect. :func:`registered` adds specs for the
body of a ``with`` block (tests).

:func:`fetch` is the one way the book, the figures, the claims and the CLI obtain data::

    path = <root>/<profile>/ch<chapter>/<name>.nc

* present, intact and fresh (``attrs["key"] == dataset_key(name, params, model_version)``)
  -> loaded;
* missing or stale (other parameters or model version) -> recomputed (the reason says why);
* corrupt or truncated (read error, HDF5 fletcher32 or sha256 mismatch) -> moved aside as
  ``<name>.nc.corrupt-<time>`` (never deleted, never read as data) and recomputed.

How a computation runs (workers, dask scheduler, progress bar) is one explicit
:class:`~granwave_core.ensemble.Run`; the engine adds the checkpoint directory
``<root>/.checkpoints/<name>-<profile>-<key>/`` so an interrupted build resumes. Results get
provenance attributes (:mod:`granwave_core.provenance`), are written atomically
(:func:`granwave_core.store.atomic_write_netcdf`) and the returned Dataset is always the one
read back from the file, so a fresh computation and a cached load give identical objects.

Profiles: :data:`PROFILES`; ``profile=None`` means :func:`resolve_profile` everywhere
(``$GRANWAVE_PROFILE``, default ``"thesis"``). The data root is ``root`` if given, else
``$GRANWAVE_DATA``, else ``<repository>/data/computed``.
"""

from __future__ import annotations

import contextlib
import copy
import functools
import importlib
import logging
import os
import re
import shutil
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from granwave_core.ensemble import Run, blas_single_thread, run_blocks
from granwave_core.provenance import canonical_json, canonical_params, dataset_key, provenance
from granwave_core.store import (
    CorruptDataError,
    StaleDataError,
    _pid_alive,
    atomic_write_netcdf,
    check_fresh,
    move_aside,
    open_checked,
    probe,
)

__all__ = [
    "DatasetSpec",
    "Param",
    "PARAM_KINDS",
    "CUSTOM",
    "check_params",
    "parse_setting",
    "describe",
    "redescribe",
    "read_checked",
    "custom_files",
    "CustomFile",
    "using",
    "DatasetBusyError",
    "VerifyResult",
    "Run",
    "PROFILES",
    "profiles",
    "registered",
    "get_spec",
    "specs",
    "build",
    "fingerprint",
    "fetch",
    "get",
    "status",
    "verify",
    "verify_all",
    "data_root",
    "data_path",
    "checkpoint_path",
    "resolve_profile",
]

log = logging.getLogger("granwave")

#: The profiles every dataset defines: ``quick`` (small ensembles, recomputed on demand) and
#: ``thesis`` (the thesis's sizes, committed).
PROFILES = ("quick", "thesis")

#: Label (and directory under the data root) of datasets computed with user parameters.
CUSTOM = "custom"

#: Specs added for the body of :func:`registered` (tests), by name.
_EXTRA: dict[str, DatasetSpec] = {}

_NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


#: Kinds of a user-settable parameter (:class:`Param`) and how ``--set key=value`` is read.
PARAM_KINDS = ("int", "float", "bool", "str", "ints", "floats", "strs")


@dataclass(frozen=True)
class Param:
    """A parameter of a dataset that a user may set (``granwave compute NAME --set key=value``,
    ``datasets.get(NAME, params={key: value})``); listed by ``granwave params NAME``.

    Attributes
    ----------
    meaning : str
        What the parameter is, in the thesis's words, with its symbol and section
        (e.g. ``"chain length N (Sect. 2.2)"``).
    kind : str
        One of :data:`PARAM_KINDS`: ``int``, ``float``, ``bool``, ``str``, or a list
        ``ints`` / ``floats`` / ``strs`` (written ``0.2,0.4,0.8`` on the command line).
    lo, hi : float, optional
        Inclusive bounds of a number (of every element of a list).
    choices : tuple, optional
        Allowed values of a ``str`` (of every element of a ``strs``; or of any kind).
    units : str
        The thesis's scaled units (``t0``, ``d0``, ``m0``, ``"1"`` ...).
    min_len, max_len : int, optional
        Allowed lengths of a list.
    """

    meaning: str
    kind: str
    lo: float | None = None
    hi: float | None = None
    choices: tuple = ()
    units: str = "1"
    min_len: int | None = None
    max_len: int | None = None

    def allowed(self) -> str:
        """The allowed values in words (for ``granwave params`` and error messages)."""
        lengths = ""
        if self.kind in ("ints", "floats", "strs") and (self.min_len or self.max_len):
            lengths = f", {self.min_len or 1} to {self.max_len or 'any number of'} values"
        if self.choices:
            if self.kind == "strs":
                return "a list of " + ", ".join(map(repr, self.choices)) + lengths
            return "one of " + ", ".join(map(repr, self.choices))
        what = {"int": "an integer", "float": "a number", "bool": "true or false",
                "str": "a string", "ints": "a list of integers",
                "floats": "a list of numbers", "strs": "a list of strings"}[self.kind]
        lo = None if self.lo is None else _num(self.lo)
        hi = None if self.hi is None else _num(self.hi)
        if lo is not None and hi is not None:
            what += f" in [{lo}, {hi}]"
        elif lo is not None:
            what += f" >= {lo}"
        elif hi is not None:
            what += f" <= {hi}"
        return what + lengths


def _num(x) -> str:
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else repr(float(x))


@dataclass(frozen=True)
class DatasetSpec:
    """Declaration of a named dataset: what it is and how it is computed.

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
    reduce : callable
        ``reduce(params, results) -> xarray.Dataset``: ``results`` are the block results
        concatenated in block order (:func:`granwave_core.ensemble.run_blocks`), or None for a
        dataset without ``block``.
    block : callable, optional
        ``block(realizations, **arguments(params)) -> dict[str, array]``, a module-level
        function computing the realizations ``realizations`` (a range). None: the dataset is
        computed by ``reduce`` alone (a deterministic calculation, no ensemble).
    arguments : callable, optional
        ``arguments(params) -> dict`` of keyword arguments of ``block`` (default: none).
    count : str, int or callable
        Number of realizations (units the blocks cover): a params key (default
        ``"realizations"``), a number or ``count(params)``.
    block_size : str, int or callable
        Realizations per block: a params key (default ``"block_size"``), a number or
        ``block_size(params)``. Part of the definition: reductions over blocks depend on it.
    fingerprint : tuple of str, or callable
        Keys of the block result, each with leading axis ``realization`` and stored by
        ``reduce`` as the variable ``fp_<key>`` (keys may carry the ``fp_`` prefix already):
        :func:`verify` recomputes them for a few realizations with ``block`` and compares. A
        callable ``fingerprint(params, realizations) -> dict`` is accepted for a dataset whose
        check is not a block result (say why in its docstring).
    figures : tuple of str
        Thesis figures and tables fed by the dataset, e.g. ``("Fig 2.5", "Table 2.4")``.
    committed : bool
        Whether the thesis-profile file is committed to the repository (default True). A spec
        with ``committed=False`` is skipped by :func:`verify_all` when its thesis file is
        missing instead of failing.
    parameters : dict of str -> Param
        The parameters a user may override (custom datasets, ``granwave params NAME``); every
        key must be a parameter of both profiles. Empty: the dataset has no custom form.
    check : callable, optional
        ``check(params) -> None`` raising ValueError (expected vs found) for combinations the
        single-parameter ranges cannot express (e.g. realizations a multiple of block_size).
    block_cost : callable, optional
        ``block_cost(params, realizations) -> float``: the relative run time of a block, when
        blocks differ much (:func:`~granwave_core.ensemble.run_blocks` starts the longest
        first). Changes the start order only, never a result.
    variables : dict of str -> dict
        CF metadata of every data variable and coordinate the reduction stores:
        ``{"long_name": ..., "units": ..., "symbol": ..., "reference": ...}`` (``units`` in the
        thesis's scaled units ``t0``, ``d0``, ``m0`` ... or ``"1"``; ``symbol`` the thesis's
        symbol when it has one; ``reference`` the equation, section or figure). The engine sets
        them on the reduced dataset (:func:`describe`).
    """

    name: str
    chapter: int
    description: str
    model_version: str
    profiles: dict
    reduce: Callable[..., xr.Dataset]
    block: Callable | None = None
    arguments: Callable[[dict], dict] | None = None
    count: str | int | Callable = "realizations"
    block_size: str | int | Callable = "block_size"
    fingerprint: Sequence[str] | Callable = ()
    figures: tuple = ()
    committed: bool = True
    parameters: dict = field(default_factory=dict)
    check: Callable[[dict], None] | None = None
    variables: dict = field(default_factory=dict)
    block_cost: Callable[[dict, range], float] | None = None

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

    def block_kwargs(self, params: dict) -> dict:
        """Keyword arguments of :attr:`block` for ``params``."""
        return {} if self.arguments is None else dict(self.arguments(params))

    def _resolve(self, what, params: dict) -> int:
        if callable(what):
            return int(what(params))
        if isinstance(what, str):
            return int(params[what])
        return int(what)

    def n_units(self, params: dict) -> int:
        """Number of realizations the blocks cover."""
        return self._resolve(self.count, params)

    def n_per_block(self, params: dict) -> int:
        """Realizations per block."""
        return self._resolve(self.block_size, params)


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


def _plugin_modules() -> list:
    out = []
    for mod in os.environ.get("GRANWAVE_PLUGINS", "").split(","):
        if mod.strip():
            try:
                out.append(importlib.import_module(mod.strip()))
            except ImportError as exc:
                raise ValueError(f"GRANWAVE_PLUGINS must name importable modules, got "
                                 f"{mod.strip()!r} ({exc})") from None
    return out


def _collect() -> dict[str, DatasetSpec]:
    """Every chapter's ``SPECS`` and the plugins', validated, by name (duplicates refused)."""
    from granwave_core import chapters

    found: dict[str, DatasetSpec] = {}
    for mod in chapters.modules("data") + _plugin_modules():
        for spec in getattr(mod, "SPECS", ()):
            _validate_spec(spec)
            if spec.name in found and found[spec.name] is not spec:
                raise ValueError(f"dataset {spec.name!r} is declared twice "
                                 f"(in {mod.__name__} and before it)")
            found[spec.name] = spec
    return found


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
    if not callable(spec.reduce):
        raise ValueError(f"spec.reduce must be callable, got {spec.reduce!r}")
    if spec.block is not None and not callable(spec.block):
        raise ValueError(f"spec.block must be callable or None, got {spec.block!r}")
    if spec.arguments is not None and not callable(spec.arguments):
        raise ValueError(f"spec.arguments must be callable or None, got {spec.arguments!r}")
    fp = spec.fingerprint
    if not callable(fp):
        if isinstance(fp, str) or not all(isinstance(k, str) for k in fp):
            raise ValueError(f"spec.fingerprint must be a tuple of block-result keys or a "
                             f"callable, got {fp!r}")
        if fp and spec.block is None:
            raise ValueError(f"spec.fingerprint names block results {tuple(fp)} but "
                             f"{spec.name!r} has no block")
    if not isinstance(spec.committed, bool):
        raise ValueError(f"spec.committed must be a bool, got {spec.committed!r}")


def profiles(quick: dict, thesis: dict, **common) -> dict:
    """The ``profiles`` of a DatasetSpec: parameters shared by both profiles plus each one's."""
    return {"quick": {**common, **quick}, "thesis": {**common, **thesis}}


@contextlib.contextmanager
def registered(*extra: DatasetSpec):
    """Context manager adding ``extra`` specs for its body (tests); a spec with the name of a
    chapter's spec shadows it there. The previous extras are restored afterwards."""
    saved = dict(_EXTRA)
    try:
        for s in extra:
            _validate_spec(s)
            _EXTRA[s.name] = s
        yield extra[0] if len(extra) == 1 else extra
    finally:
        _EXTRA.clear()
        _EXTRA.update(saved)


def _all() -> dict[str, DatasetSpec]:
    return {**_collect(), **_EXTRA}


def get_spec(name: str) -> DatasetSpec:
    """The declared spec ``name`` (ValueError listing the known names)."""
    every = _all()
    try:
        return every[name]
    except KeyError:
        raise ValueError(f"unknown dataset {name!r}; known datasets: {sorted(every)}") from None


def specs() -> list[DatasetSpec]:
    """All declared specs, by chapter then name."""
    return sorted(_all().values(), key=lambda s: (s.chapter, s.name))


# ------------------------------------------------------------------------------------------
# user parameters (custom datasets)

_TRUE, _FALSE = ("true", "yes", "1", "on"), ("false", "no", "0", "off")


def _parse_number(spec_name: str, key: str, param: Param, raw, integer: bool):
    what = f"{spec_name}.{key} must be {param.allowed()}"
    if isinstance(raw, str):
        text = raw.strip()
        try:
            x = int(text) if integer else float(text)
        except ValueError:
            raise ValueError(f"{what}, got {raw!r}") from None
    elif isinstance(raw, (bool, np.bool_)) or not isinstance(raw, (int, float, np.integer,
                                                                    np.floating)):
        raise ValueError(f"{what}, got {raw!r}")
    elif integer:
        if isinstance(raw, (float, np.floating)) and not float(raw).is_integer():
            raise ValueError(f"{what}, got {raw!r}")
        x = int(raw)
    else:
        x = float(raw)
    if not np.isfinite(x):
        raise ValueError(f"{what}, got {raw!r}")
    if (param.lo is not None and x < param.lo) or (param.hi is not None and x > param.hi):
        raise ValueError(f"{what}, got {raw!r}")
    return x


def _parse_value(spec_name: str, key: str, param: Param, raw):
    """One value of ``key`` from a command-line string or a Python value, checked."""
    kind = param.kind
    what = f"{spec_name}.{key} must be {param.allowed()}"
    if kind in ("int", "float"):
        value = _parse_number(spec_name, key, param, raw, kind == "int")
    elif kind == "bool":
        if isinstance(raw, (bool, np.bool_)):
            value = bool(raw)
        elif isinstance(raw, str) and raw.strip().lower() in _TRUE + _FALSE:
            value = raw.strip().lower() in _TRUE
        else:
            raise ValueError(f"{what}, got {raw!r}")
    elif kind == "str":
        if not isinstance(raw, str):
            raise ValueError(f"{what}, got {raw!r}")
        value = raw.strip()
    else:  # ints / floats / strs
        if isinstance(raw, str):
            text = raw.strip().strip("[]()")
            items = [x.strip() for x in text.split(",") if x.strip()]
        elif isinstance(raw, (list, tuple, np.ndarray)):
            items = list(np.asarray(raw, dtype=object).ravel())
        else:
            raise ValueError(f"{what}, got {raw!r}")
        if kind == "strs":
            if not all(isinstance(x, str) for x in items) or (
                    param.choices and not all(x in param.choices for x in items)):
                raise ValueError(f"{what}, got {raw!r}")
            value = list(items)
        else:
            value = [_parse_number(spec_name, key, param, x, kind == "ints") for x in items]
        if not value or (param.min_len and len(value) < param.min_len) or \
                (param.max_len and len(value) > param.max_len):
            raise ValueError(f"{what}, got {raw!r} ({len(value)} values)")
        return value
    if param.choices and value not in param.choices:
        raise ValueError(f"{what}, got {raw!r}")
    return value


def parse_setting(text: str) -> tuple[str, str]:
    """``"key=value"`` -> ``(key, value)`` (the value still a string)."""
    if not isinstance(text, str) or "=" not in text or not text.partition("=")[0].strip():
        raise ValueError(f"a setting must be written key=value, got {text!r}")
    key, _, value = text.partition("=")
    return key.strip(), value.strip()


def check_params(spec: DatasetSpec, overrides: Mapping, profile: str | None = None) -> dict:
    """The parameters of ``spec`` with ``overrides`` applied to ``profile`` (default
    :func:`resolve_profile`), every overridden value parsed and checked against its
    :class:`Param` and the result against ``spec.check``.

    Raises ValueError naming the settable keys (unknown key) or the allowed values (bad value);
    nothing is computed or written.
    """
    profile = resolve_profile(profile)
    base = spec.params(profile)
    if not isinstance(overrides, Mapping):
        raise ValueError(f"params must be a dict of parameter values, got "
                         f"{type(overrides).__name__}")
    if overrides and not spec.parameters:
        raise ValueError(f"dataset {spec.name!r} has no settable parameters (expected none, "
                         f"got {sorted(overrides)})")
    out = copy.deepcopy(base)
    for key, raw in overrides.items():
        if key not in spec.parameters:
            raise ValueError(f"dataset {spec.name!r} has no settable parameter {key!r}; "
                             f"settable: {', '.join(sorted(spec.parameters))}")
        out[key] = _parse_value(spec.name, key, spec.parameters[key], raw)
    if spec.check is not None:
        spec.check(out)
    canonical_params(out, f"{spec.name} params")
    return out


@dataclass(frozen=True)
class _Target:
    """Where one dataset (a profile, or custom parameters) lives and how it is keyed."""

    spec: DatasetSpec
    label: str          # the profile name, or CUSTOM
    params: dict
    key: str
    path: Path
    checkpoint: Path
    overrides: dict
    base: str           # the profile the overrides apply to


#: Overrides active for the body of :func:`using`, by dataset name.
_USING: dict[str, dict] = {}


@contextlib.contextmanager
def using(overrides: Mapping[str, Mapping]):
    """For the body of a ``with`` block, :func:`get` / :func:`fetch` of a dataset named in
    ``overrides`` (``{name: {key: value}}``) without explicit ``params`` use those parameters:
    this is how figures and claims are drawn and judged on a custom dataset."""
    saved = dict(_USING)
    try:
        for name, ov in overrides.items():
            check_params(get_spec(name), ov)  # fail before the body
            _USING[name] = dict(ov)
        yield
    finally:
        _USING.clear()
        _USING.update(saved)


def _target(name: str, profile: str | None, params: Mapping | None, root) -> _Target:
    profile = resolve_profile(profile)
    spec = get_spec(name)
    base = spec.params(profile)
    overrides = dict(_USING.get(name, {}) if params is None else params)
    full = check_params(spec, overrides, profile) if overrides else base
    if canonical_json(full) == canonical_json(base):
        label, key = profile, spec.key(profile)
        path = data_root(root) / profile / f"ch{spec.chapter}" / f"{name}.nc"
        overrides = {}
    else:
        overrides = {k: full[k] for k in overrides}  # parsed: 1024, not "1024"
        label, key = CUSTOM, dataset_key(spec.name, full, spec.model_version)
        path = data_root(root) / CUSTOM / f"ch{spec.chapter}" / f"{name}-{key}.nc"
    ckpt = data_root(root) / ".checkpoints" / f"{name}-{label}-{key}"
    return _Target(spec, label, full, key, path, ckpt, overrides, profile)


# ------------------------------------------------------------------------------------------
# paths


def resolve_profile(profile: str | None = None) -> str:
    """The profile meant by ``profile``: itself if given, else ``$GRANWAVE_PROFILE``, else
    ``"thesis"``; the one rule for ``None`` in the engine, the figures, the claims and the CLI.

    A profile named by ``$GRANWAVE_PROFILE`` must be one of :data:`PROFILES`; a profile given
    explicitly is checked against the spec that uses it (test specs may define others).
    """
    if profile is not None:
        if not isinstance(profile, str) or not _NAME_RE.match(profile):
            raise ValueError(f"profile must be one of {list(PROFILES)}, got {profile!r}")
        return profile
    prof = os.environ.get("GRANWAVE_PROFILE") or "thesis"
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
    repo = Path(__file__).resolve().parent.parent
    if (repo / "pyproject.toml").exists() or (repo / ".git").exists():
        return repo / "data" / "computed"
    return Path.cwd() / "data" / "computed"


def data_path(name: str, profile: str | None = None, root=None, *, params=None) -> Path:
    """``<root>/<profile>/ch<chapter>/<name>.nc`` (``profile=None``: :func:`resolve_profile`);
    with ``params`` (overrides of that profile) ``<root>/custom/ch<chapter>/<name>-<key>.nc``,
    keyed by the content of the full parameters, so a custom dataset never shadows a profile's
    file (parameters equal to the profile's are the profile's file)."""
    return _target(name, profile, params, root).path


def checkpoint_path(name: str, profile: str | None = None, root=None, *, params=None) -> Path:
    """``<root>/.checkpoints/<name>-<profile or custom>-<key>/``."""
    return _target(name, profile, params, root).checkpoint


# ------------------------------------------------------------------------------------------
# get


#: Files read in this process: (path, size, mtime, inode, crc of the first and last 64 KiB) ->
#: Dataset, so that a book page and its claims read each file once; a write changes the key.
_READ: dict[tuple, xr.Dataset] = {}


def read_checked(path: Path) -> xr.Dataset:
    """:func:`~granwave_core.store.probe` then :func:`~granwave_core.store.open_checked`, once
    per file version per process (a deep copy each time: callers may change what they get);
    raises :class:`~granwave_core.store.CorruptDataError` for a damaged file."""
    import zlib

    st = path.stat()
    with open(path, "rb") as f:  # + the head and tail bytes: timestamps are coarse (ms)
        head = f.read(65536)
        f.seek(max(st.st_size - 65536, 0))
        tail = f.read(65536)
    key = (str(path.resolve()), st.st_size, st.st_mtime_ns, st.st_ino, zlib.crc32(head),
           zlib.crc32(tail))
    ds = _READ.get(key)
    if ds is None:
        ds = open_checked(path, digest=probe(path))
        if len(_READ) >= 64:
            _READ.pop(next(iter(_READ)))
        _READ[key] = ds
    return ds.copy(deep=True)


def _check(spec: DatasetSpec, params: dict, path: Path):
    """(state, dataset or None, reason); state in missing / damaged / stale / fresh. The file
    is probed in a child process first (:func:`granwave_core.store.probe`), so a damaged file
    cannot hang the caller."""
    if not path.exists():
        return "missing", None, f"{path} does not exist"
    try:
        ds = read_checked(path)
    except CorruptDataError as exc:
        return "damaged", None, str(exc)
    try:
        check_fresh(ds, dataset_key(spec.name, params, spec.model_version),
                    model_version=spec.model_version, params_json=canonical_json(params),
                    path=path)
    except StaleDataError as exc:
        return "stale", ds, str(exc)
    return "fresh", ds, "fresh"


def status(name: str, profile: str | None = None, *, root=None, params=None,
           reason: bool = False):
    """State of the file of ``name``: ``"fresh"``, ``"stale"``, ``"damaged"`` or
    ``"missing"`` (reads the file, changes nothing); ``reason=True``: ``(state, reason)``."""
    t = _target(name, profile, params, root)
    state, _, why = _check(t.spec, t.params, t.path)
    return (state, why) if reason else state


def _fp_name(key: str) -> str:
    return key if key.startswith("fp_") else f"fp_{key}"


def _check_run(run) -> Run:
    if run is None:
        return Run()
    if not isinstance(run, Run):
        raise ValueError(f"run must be a granwave_core.ensemble.Run, got {type(run).__name__}")
    return run


def build(spec: DatasetSpec, params: dict, run: Run | None = None) -> xr.Dataset:
    """Compute ``spec`` at ``params`` (in memory, no provenance): the blocks through
    :func:`~granwave_core.ensemble.run_blocks` with ``run``, then ``spec.reduce``."""
    run = _check_run(run)
    params = copy.deepcopy(params)  # whatever the builder does cannot change the spec or key
    if spec.block is None:
        ds = spec.reduce(params, None)
    else:
        cost = None if spec.block_cost is None else functools.partial(spec.block_cost, params)
        res = run_blocks(spec.block, spec.n_units(params), block_size=spec.n_per_block(params),
                         run=run, desc=spec.name, cost=cost, **spec.block_kwargs(params))
        ds = spec.reduce(params, res)
    if not isinstance(ds, xr.Dataset):
        raise ValueError(f"reduce of {spec.name!r} must return an xarray.Dataset, "
                         f"got {type(ds).__name__}")
    if spec.fingerprint and not any(str(v).startswith("fp_") for v in ds.data_vars):
        raise ValueError(f"dataset {spec.name!r} declares a fingerprint but its reduction "
                         "stored no fp_* variables")
    return ds


def fingerprint(spec: DatasetSpec, params: dict, realizations) -> dict[str, np.ndarray]:
    """Recompute the fingerprint variables (``fp_*``) of ``realizations`` only: each one's
    block result (``block(range(r, r + 1), ...)``) for the keys ``spec.fingerprint`` names, with
    single-threaded BLAS as the blocks ran."""
    params = copy.deepcopy(params)
    with blas_single_thread():
        if callable(spec.fingerprint):
            got = spec.fingerprint(params, list(realizations))
            return {_fp_name(k): np.asarray(v) for k, v in got.items()}
        kwargs = spec.block_kwargs(params)
        parts: dict[str, list] = {_fp_name(k): [] for k in spec.fingerprint}
        for r in realizations:
            res = spec.block(range(int(r), int(r) + 1), **kwargs)
            for k in spec.fingerprint:
                parts[_fp_name(k)].append(np.asarray(res[k])[0])
    return {k: np.stack(v) for k, v in parts.items()}


class DatasetBusyError(RuntimeError):
    """Another live process is computing the same dataset file (its lock file names it)."""


@contextlib.contextmanager
def _lock(path: Path):
    """``<file>.lock`` holding this process's pid while ``path`` is computed: a second process
    computing the same file gets :class:`DatasetBusyError`; a lock left by a dead process is
    taken over."""
    lock = path.with_name(path.name + ".lock")
    made = [d for d in (path.parent, *path.parent.parents) if not d.exists()]
    lock.parent.mkdir(parents=True, exist_ok=True)
    for _ in range(2):
        try:
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            try:
                pid = int(lock.read_text().strip() or 0)
            except (OSError, ValueError):
                pid = 0
            if pid and pid != os.getpid() and _pid_alive(pid):
                raise DatasetBusyError(f"{path.name} is already being computed by pid {pid} "
                                       f"(lock {lock})") from None
            log.warning("taking over the stale lock %s (pid %s is gone)", lock, pid or "?")
            lock.unlink(missing_ok=True)
            continue
        with os.fdopen(fd, "w") as f:
            f.write(str(os.getpid()))
        break
    try:
        yield
    finally:
        lock.unlink(missing_ok=True)
        for d in made:  # directories made only for the lock of a build that wrote nothing
            with contextlib.suppress(OSError):
                d.rmdir()


def _command(t: _Target) -> str:
    """The command that computes the target (for the ``history`` attribute)."""
    if t.label != CUSTOM:
        return f"granwave compute {t.spec.name} --profile {t.label}"
    sets = " ".join(f"--set {k}={_setting_text(v)}" for k, v in sorted(t.overrides.items()))
    return f"granwave compute {t.spec.name} --profile {t.base} {sets}".rstrip()


def _setting_text(v) -> str:
    if isinstance(v, (list, tuple)):
        return ",".join(map(_setting_text, v))
    if isinstance(v, bool):
        return str(v).lower()
    return str(v)


#: Global attributes :func:`describe` writes (CF 2.6.2): a reduction must not use these names.
CF_GLOBAL = ("Conventions", "title", "source", "references", "comment", "history")


def describe(spec: DatasetSpec, ds: xr.Dataset, *, history: str = "") -> xr.Dataset:
    """``ds`` with the CF metadata of ``spec``: each variable's and coordinate's
    ``spec.variables`` entry (long_name, units, symbol, reference) as attributes, and the
    CF global attributes ``Conventions``, ``title``, ``source``, ``references``, ``comment``
    and (if given) ``history`` beside the provenance (shallow copy; values untouched)."""
    from granwave_core.thesis_data import THESIS_REFERENCE

    out = ds.copy(deep=False)
    for name, var in out.variables.items():
        meta = spec.variables.get(str(name))
        if meta:
            var.attrs = {**var.attrs, **{k: v for k, v in meta.items() if v not in (None, "")}}
    out.attrs = {
        **out.attrs,
        "Conventions": "CF-1.10",
        "title": f"{spec.name}: {spec.description}",
        "source": f"granwave_core, dataset {spec.name} "
                  f"(granwave_core/chapters/ch{spec.chapter}/data.py, model {spec.model_version})",
        "references": THESIS_REFERENCE,
        "comment": "Quantities are in the thesis's scaled units (the units attribute of each "
                   "variable: t0, d0, m0 and their combinations; 1 = dimensionless); "
                   "provenance in the attributes dataset, params, seed, key, git_commit.",
    }
    if history:
        out.attrs["history"] = history
    return out


def _collect_checkpoints(t: _Target) -> None:
    """Remove checkpoint directories of the same dataset and label with another key (left by
    an interrupted build under parameters or a model version that no longer exist)."""
    parent = t.checkpoint.parent
    if not parent.is_dir():
        return
    for d in parent.glob(f"{t.spec.name}-{t.label}-*"):
        if d != t.checkpoint and d.is_dir() and len(d.name) == len(t.checkpoint.name):
            log.info("removing the superseded checkpoint directory %s", d)
            shutil.rmtree(d, ignore_errors=True)


def _build_and_store(t: _Target, run: Run) -> None:
    spec, params = t.spec, t.params
    with _lock(t.path):
        if t.label != CUSTOM:
            _collect_checkpoints(t)
        start = time.monotonic()
        ds = build(spec, params, run.replace(checkpoint_dir=t.checkpoint))
        seconds = time.monotonic() - start
        taken = sorted(set(CF_GLOBAL) & set(ds.attrs))
        if taken:
            raise ValueError(f"reduce of {spec.name!r} sets the CF global attributes {taken}, "
                             f"which the engine writes (expected none of {list(CF_GLOBAL)})")
        prov = provenance(spec.name, params, params.get("seed"), spec.model_version,
                          ds.attrs.get("realizations"))
        prov["compute_seconds"] = round(seconds, 3)
        prov["profile"] = t.label
        if t.label == CUSTOM:
            prov["overrides"] = canonical_json(t.overrides)
            prov["base_profile"] = t.base
        ds = describe(spec, ds, history=f"{prov['created']} {_command(t)} "
                                         f"({seconds:.1f} s)")
        ds.attrs = {**ds.attrs, **prov}
        atomic_write_netcdf(ds, t.path)
        shutil.rmtree(t.checkpoint, ignore_errors=True)


def fetch(name: str, profile: str | None = None, run: Run | None = None, *,
          recompute: bool = False, root=None, params=None) -> tuple[xr.Dataset, str, str]:
    """The dataset ``name`` at ``profile``, loaded if fresh, else (re)computed and stored.

    Parameters
    ----------
    name : str
        Declared dataset name.
    profile : str or None
        ``"quick"`` or ``"thesis"`` (any profile the spec defines); None:
        :func:`resolve_profile`.
    run : Run, optional
        Workers, scheduler (a ``distributed.Client`` or ``"tcp://host:port"``) and progress bar
        of a computation (default ``Run()``). The result does not depend on it.
    recompute : bool
        Recompute even if a fresh file exists.
    root : path, optional
        Data root (default :func:`data_root`).
    params : dict, optional
        Overrides of the profile's parameters (keys of ``spec.parameters``, checked by
        :func:`check_params`): a custom dataset, stored under ``<root>/custom/`` keyed by its
        content (:func:`data_path`). Default: the overrides of an enclosing :func:`using`.

    Returns
    -------
    (xarray.Dataset, action, reason)
        The dataset in memory, read back from the file, with provenance attributes; action is
        ``"loaded"`` or ``"computed"``; reason says why (``"fresh"``, the file is missing,
        stale, damaged, or a recompute was requested).
    """
    run = _check_run(run)
    t = _target(name, profile, params, root)
    spec, path, label = t.spec, t.path, t.label
    if recompute:
        state, reason = "forced", "recompute requested"
        if path.exists():
            st, _, why = _check(spec, t.params, path)
            if st == "damaged":
                log.warning("%s", why)
                move_aside(path)
    else:
        state, ds, reason = _check(spec, t.params, path)
        if state == "fresh":
            log.debug("%s [%s]: loaded fresh %s", name, label, path)
            return ds, "loaded", reason
        if state == "damaged":
            log.warning("%s [%s]: damaged file, moved aside and recomputing: %s", name, label,
                        reason)
            move_aside(path)
        elif state == "stale":
            log.info("%s [%s]: recomputing, %s", name, label, reason)
        else:
            log.info("%s [%s]: computing, %s", name, label, reason)
    if state == "forced":
        log.info("%s [%s]: recomputing (%s)", name, label, reason)
    _build_and_store(t, run)
    return open_checked(path), "computed", reason


def redescribe(name: str, profile: str | None = None, *, root=None) -> Path:
    """Rewrite the stored file of ``name`` with the current CF metadata of its spec
    (:func:`describe`) and the current checksum scheme: attributes only -- values, provenance
    and key are unchanged, and ``history`` records the step. The file must be intact (under the
    current scheme or the data-only scheme of older files) and fresh; the values read back are
    checked equal to those read before."""
    from granwave_core.provenance import git_info
    from granwave_core.store import check_fresh as _fresh

    t = _target(name, profile, None, root)
    with _lock(t.path):
        ds = open_checked(t.path, legacy=True)
        _fresh(ds, t.key, model_version=t.spec.model_version,
               params_json=canonical_json(t.params), path=t.path)
        commit, dirty = git_info()
        now = time.strftime("%Y-%m-%dT%H:%M:%S+00:00", time.gmtime())
        old = ds.attrs.get("history") or (
            f"{ds.attrs.get('created', '?')} granwave compute {name} --profile {t.label} "
            f"(git {str(ds.attrs.get('git_commit', '?'))[:12]})")
        step = (f"{now} metadata re-described, checksum re-stamped; values unchanged "
                f"(granwave_core git {commit[:12]}{' dirty' if dirty == 'true' else ''})")
        new = describe(t.spec, ds, history=f"{old}\n{step}")
        atomic_write_netcdf(new, t.path)
        back = open_checked(t.path)
        xr.testing.assert_identical(back.drop_attrs(deep=True), ds.drop_attrs(deep=True))
    return t.path


@dataclass(frozen=True)
class CustomFile:
    """One file under ``<root>/custom/`` (:func:`custom_files`)."""

    name: str
    path: Path
    state: str      # fresh / stale / damaged / unknown dataset
    settings: str   # the --set options that made it, or ""
    params: dict
    overrides: dict = field(default_factory=dict)
    base: str = ""  # the profile the overrides apply to


def custom_files(root=None) -> list[CustomFile]:
    """The custom datasets stored under ``<root>/custom/``, each with its state: fresh when
    its key is what the current code gives its stored parameters (and the file name)."""
    base = data_root(root) / CUSTOM
    out: list[CustomFile] = []
    if not base.is_dir():
        return out
    every = _all()
    for path in sorted(base.glob("ch*/*.nc")):
        name = path.name[: -len(".nc")].rsplit("-", 1)[0]
        spec, params, settings = every.get(name), {}, ""
        try:
            ds = read_checked(path)
        except CorruptDataError:
            out.append(CustomFile(name, path, "damaged", "", {}))
            continue
        try:
            import json

            params = json.loads(ds.attrs.get("params", "{}"))
        except ValueError:
            params = {}
        try:
            overrides = json.loads(ds.attrs.get("overrides", "{}"))
        except ValueError:
            overrides = {}
        settings = " ".join(f"--set {k}={_setting_text(v)}" for k, v in sorted(overrides.items()))
        base_profile = str(ds.attrs.get("base_profile", ""))
        if spec is None:
            state = "unknown dataset"
        else:
            key = dataset_key(name, params, spec.model_version)
            state = "fresh" if key == ds.attrs.get("key") and path.name == f"{name}-{key}.nc" \
                else "stale"
        out.append(CustomFile(name, path, state, settings, params, overrides, base_profile))
    return out


def get(name: str, profile: str | None = None, run: Run | None = None, *,
        recompute: bool = False, root=None, params=None) -> xr.Dataset:
    """:func:`fetch` returning only the dataset."""
    return fetch(name, profile, run, recompute=recompute, root=root, params=params)[0]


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


def verify(name: str, profile: str | None = None, n_check: int = 3, *,
           root=None, params=None) -> VerifyResult:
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
    t = _target(name, profile, params, root)
    spec, path = t.spec, t.path
    res = dict(name=name, profile=t.label)
    state, ds, reason = _check(spec, t.params, path)
    if state != "fresh":
        return VerifyResult(False, f"{state}: {reason}", {"path": str(path)}, **res)
    if not spec.fingerprint:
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
    pos = _pick_realizations(n, n_check, t.key)
    realizations = [numbers_[p] for p in pos]
    got = fingerprint(spec, t.params, realizations)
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


def verify_all(profile: str | None = None, n_check: int = 3, *, names=None,
               root=None) -> list[VerifyResult]:
    """:func:`verify` every registered spec (or ``names``).

    A missing file is a failure for the thesis profile (its files are committed) unless the spec
    says ``committed=False``, and skipped otherwise; specs without a fingerprint are checked
    for integrity and freshness only; specs without ``profile`` are skipped.
    """
    profile = resolve_profile(profile)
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
