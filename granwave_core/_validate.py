"""Input validation at the public boundary (design convention 6).

Every check raises ``ValueError`` whose message names what was expected and what was found.
"""

from __future__ import annotations

import numbers

import numpy as np


def finite_scalar(name: str, x, lo=None, hi=None, *, lo_open=False, hi_open=False) -> float:
    """Return ``x`` as float, checking it is a finite real number within [lo, hi]."""
    if isinstance(x, bool) or not isinstance(x, (numbers.Real, np.floating, np.integer)):
        if not (isinstance(x, np.ndarray) and x.ndim == 0):
            raise ValueError(f"{name} must be a real number, got {x!r}")
    v = float(x)
    if not np.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v!r}")
    if lo is not None and (v <= lo if lo_open else v < lo):
        raise ValueError(f"{name} must be {'>' if lo_open else '>='} {lo}, got {v!r}")
    if hi is not None and (v >= hi if hi_open else v > hi):
        raise ValueError(f"{name} must be {'<' if hi_open else '<='} {hi}, got {v!r}")
    return v


def positive_int(name: str, n, minimum: int = 1) -> int:
    """Return ``n`` as int, checking it is an integer >= ``minimum``."""
    if isinstance(n, bool) or not isinstance(n, (numbers.Integral, np.integer)):
        raise ValueError(f"{name} must be an integer >= {minimum}, got {n!r}")
    if int(n) < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {int(n)}")
    return int(n)


def real_array(name: str, a) -> np.ndarray:
    """``a`` as a float64 array; anything that is not real numbers is a ValueError naming it."""
    try:
        return np.asarray(a, dtype=float)
    except (TypeError, ValueError):
        text = repr(a)
        raise ValueError(f"{name} must be an array of real numbers, got "
                         f"{text if len(text) <= 60 else text[:57] + '...'}") from None


def positive_array(name: str, a, ndim: int = 1) -> np.ndarray:
    """Return ``a`` as a float64 array of ``ndim`` dimensions, non-empty, finite and > 0."""
    arr = real_array(name, a)
    if arr.ndim != ndim:
        raise ValueError(
            f"{name} must be a {ndim}-D array, got {arr.ndim}-D with shape {arr.shape}")
    if arr.size == 0:
        raise ValueError(f"{name} must be non-empty, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = arr[~np.isfinite(arr)].ravel()[0]
        raise ValueError(f"{name} must be finite, got {float(bad)!r}")
    if np.any(arr <= 0):
        bad = arr[arr <= 0].ravel()[0]
        raise ValueError(f"{name} must be > 0 everywhere, got {float(bad)!r}")
    return arr


def finite_array(name: str, a, ndim: int | None = None) -> np.ndarray:
    """Return ``a`` as a finite float64 array (optionally of ``ndim`` dimensions)."""
    arr = real_array(name, a)
    if ndim is not None and arr.ndim != ndim:
        raise ValueError(
            f"{name} must be a {ndim}-D array, got {arr.ndim}-D with shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got a non-finite entry")
    return arr


def increasing_grid(name: str, t) -> np.ndarray:
    """Return ``t`` as a 1-D float64 array, finite and strictly increasing, length >= 2."""
    arr = finite_array(name, t, ndim=1)
    if arr.size < 2:
        raise ValueError(f"{name} must have at least 2 points, got {arr.size}")
    d = np.diff(arr)
    if np.any(d <= 0):
        i = int(np.argmax(d <= 0))
        raise ValueError(
            f"{name} must be strictly increasing, got {name}[{i + 1}] = {arr[i + 1]!r} "
            f"after {name}[{i}] = {arr[i]!r}"
        )
    return arr


def choice(name: str, value, options) -> str:
    """Check ``value`` is one of ``options``."""
    if value not in options:
        raise ValueError(f"{name} must be one of {sorted(options)!r}, got {value!r}")
    return value


def particles(name: str, p, n: int) -> np.ndarray:
    """1-based particle numbers -> 0-based int array, checking 1 <= p <= n."""
    arr = np.atleast_1d(np.asarray(p))
    if arr.ndim != 1 or arr.size == 0 or not np.issubdtype(arr.dtype, np.integer):
        raise ValueError(f"{name} must be a non-empty list of integers in 1..{n}, got {p!r}")
    if arr.min() < 1 or arr.max() > n:
        bad = arr[(arr < 1) | (arr > n)][0]
        raise ValueError(f"{name} must lie in 1..{n} (1-based particle numbers), got {int(bad)}")
    return arr.astype(np.int64) - 1


def check_bytes(what: str, need: int, max_bytes) -> None:
    """Refuse (ValueError) an allocation of ``need`` bytes above ``max_bytes`` (validated),
    naming the estimate and how to allow it."""
    limit = finite_scalar("max_bytes", max_bytes, lo=0.0, lo_open=True)
    if need > limit:
        raise ValueError(f"{what} would need {need:,} bytes ({need / 2**30:.3g} GiB), more than "
                         f"max_bytes = {limit:,.0f}; pass a larger max_bytes= to allow it")
