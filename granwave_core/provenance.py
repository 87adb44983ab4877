"""Provenance of computed datasets: canonical parameters, dataset keys and attributes.

Every dataset written by :mod:`granwave_core.store` carries the attributes returned by
:func:`provenance`: what was computed (dataset name, parameters, seed, model version), by which
code (package version, git commit, dirty flag, library versions) and when and where.

The *key* of a dataset is a hash of ``(name, canonical parameters, model version)``; the store
uses it to decide whether a file on disk is still what the code would compute (fresh) or not
(stale). Canonical parameters make the key independent of dict order and of the container types
used to write the parameters down:

* mapping keys are sorted (they must be strings);
* tuples, lists and numpy arrays become lists;
* numpy scalars become Python ``bool`` / ``int`` / ``float``; floats are written with ``repr``
  (the shortest string that round-trips, which is what :func:`json.dumps` does);
* ``int`` and ``float`` stay distinct (``1`` and ``1.0`` give different keys).

All attribute values are netCDF-compatible: ``str``, ``int`` or ``float``. Structured values
(``params``, ``library_versions``) are stored as JSON strings.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import math
import numbers
import platform
import subprocess
import sys
from functools import lru_cache
from importlib import metadata
from pathlib import Path

import numpy as np

__all__ = [
    "canonical_params",
    "canonical_json",
    "dataset_key",
    "library_versions",
    "git_info",
    "provenance",
    "KEY_LENGTH",
    "LIBRARIES",
]

#: Number of hex characters of the sha256 digest used as dataset key.
KEY_LENGTH = 16

#: Libraries whose versions are recorded in every dataset.
LIBRARIES = ("numpy", "scipy", "numba", "xarray", "h5netcdf", "h5py")

_PACKAGE_DIR = Path(__file__).resolve().parent


def canonical_params(params, _path: str = "params"):
    """Return ``params`` as a canonical JSON-compatible structure.

    Parameters
    ----------
    params : mapping, sequence, numpy array or scalar
        Dataset parameters (nested dicts / lists / tuples / arrays of str, bool, int, float,
        None).

    Returns
    -------
    object
        The same content built from ``dict`` (sorted string keys), ``list``, ``str``,
        ``bool``, ``int``, ``float`` and ``None`` only.

    Raises
    ------
    ValueError
        If a mapping key is not a string or a value has an unsupported type.
    """
    if params is None or isinstance(params, (str, bool)):
        return params
    if isinstance(params, np.bool_):
        return bool(params)
    if isinstance(params, (numbers.Integral, np.integer)):
        return int(params)
    if isinstance(params, (numbers.Real, np.floating)):
        return float(params)
    if isinstance(params, dict) or hasattr(params, "items") and hasattr(params, "keys"):
        out = {}
        for k in params.keys():
            if not isinstance(k, str):
                raise ValueError(f"{_path} keys must be str, got {k!r} ({type(k).__name__})")
            out[k] = canonical_params(params[k], f"{_path}[{k!r}]")
        return {k: out[k] for k in sorted(out)}
    if isinstance(params, np.ndarray):
        if params.ndim == 0:
            return canonical_params(params.item(), _path)
        if params.dtype.kind not in "biufU":
            raise ValueError(f"{_path} must be a numeric or string array, got dtype {params.dtype}")
        return [canonical_params(x, f"{_path}[{i}]") for i, x in enumerate(params.tolist())]
    if isinstance(params, (list, tuple)):
        return [canonical_params(x, f"{_path}[{i}]") for i, x in enumerate(params)]
    raise ValueError(
        f"{_path} must be str, bool, int, float, None, list, tuple, dict or numpy array, "
        f"got {type(params).__name__}: {params!r}"
    )


def canonical_json(params) -> str:
    """Canonical JSON text of ``params`` (sorted keys, no whitespace; see module docstring)."""
    return json.dumps(canonical_params(params), sort_keys=True, separators=(",", ":"),
                      allow_nan=True, ensure_ascii=True)


def dataset_key(name: str, params, model_version: str) -> str:
    """Key of a dataset: first 16 hex digits of sha256 of its canonical definition.

    Parameters
    ----------
    name : str
        Dataset name.
    params : dict
        Parameters (canonicalized, see :func:`canonical_params`).
    model_version : str
        Version of the model code that computes the dataset; bump it when the physics changes.

    Returns
    -------
    str
        16 lowercase hex characters.
    """
    if not isinstance(name, str) or not name:
        raise ValueError(f"name must be a non-empty str, got {name!r}")
    if not isinstance(model_version, str):
        raise ValueError(f"model_version must be a str, got {model_version!r}")
    text = json.dumps(
        {"dataset": name, "model_version": model_version, "params": canonical_params(params)},
        sort_keys=True, separators=(",", ":"), allow_nan=True, ensure_ascii=True,
    )
    return hashlib.sha256(text.encode("ascii")).hexdigest()[:KEY_LENGTH]


def _version(dist: str) -> str:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        mod = sys.modules.get(dist)
        return str(getattr(mod, "__version__", "not installed"))


@lru_cache(maxsize=1)
def library_versions() -> dict:
    """Versions of Python and of the numerical libraries (:data:`LIBRARIES`)."""
    out = {"python": platform.python_version()}
    for lib in LIBRARIES:
        out[lib] = _version(lib)
    return out


def _git(*args: str) -> str | None:
    try:
        res = subprocess.run(
            ["git", "-C", str(_PACKAGE_DIR.parent), *args],
            capture_output=True, text=True, timeout=10, check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    if res.returncode != 0:
        return None
    return res.stdout


def git_info() -> tuple[str, str]:
    """Git commit of the working tree holding ``granwave_core`` and whether its code is dirty.

    Returns
    -------
    (commit, dirty) : tuple of str
        ``commit`` is the full hash of HEAD or ``"unknown"`` (no git, not a repository, no
        commit yet). ``dirty`` is ``"true"`` if files under ``granwave_core/`` differ from HEAD
        (or are untracked), ``"false"`` if not, ``"unknown"`` if it cannot be told.
    """
    head = _git("rev-parse", "--verify", "--quiet", "HEAD")
    commit = head.strip() if head and head.strip() else "unknown"
    status = _git("status", "--porcelain", "--", str(_PACKAGE_DIR))
    if status is None:
        dirty = "unknown"
    else:
        dirty = "true" if status.strip() else "false"
    return commit, dirty


def _package_version() -> str:
    try:
        from granwave_core import __version__
    except ImportError:  # pragma: no cover
        return "unknown"
    return str(__version__)


def _attr_scalar(name: str, x):
    """An int / str attribute value (None -> "none")."""
    if x is None:
        return "none"
    if isinstance(x, (bool, np.bool_)):
        return int(x)
    if isinstance(x, (numbers.Integral, np.integer)):
        return int(x)
    if isinstance(x, (numbers.Real, np.floating)):
        v = float(x)
        if math.isfinite(v) and v == int(v):
            return int(v)
        raise ValueError(f"{name} must be an integer or None, got {x!r}")
    if isinstance(x, str):
        return x
    raise ValueError(f"{name} must be an integer, str or None, got {x!r}")


def provenance(name: str, params, seed, model_version: str, realizations) -> dict:
    """Provenance attributes of a dataset (all values ``str``, ``int`` or ``float``).

    Parameters
    ----------
    name : str
        Dataset name.
    params : dict
        Parameters the dataset was computed with.
    seed : int or None
        Root seed of the per-realization streams (``"none"`` if None).
    model_version : str
        Model version of the dataset definition.
    realizations : int or None
        Number of realizations in the ensemble (``"none"`` if None or not given).

    Returns
    -------
    dict
        ``dataset, params (canonical JSON), seed, model_version, key, package_version,
        git_commit, git_dirty, library_versions (JSON), created (UTC ISO 8601), realizations,
        machine``.
    """
    commit, dirty = git_info()
    return {
        "dataset": str(name),
        "params": canonical_json(params),
        "seed": _attr_scalar("seed", seed),
        "model_version": str(model_version),
        "key": dataset_key(name, params, model_version),
        "package_version": _package_version(),
        "git_commit": commit,
        "git_dirty": dirty,
        "library_versions": json.dumps(library_versions(), sort_keys=True),
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "realizations": _attr_scalar("realizations", realizations),
        "machine": platform.platform(),
    }
