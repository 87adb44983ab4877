"""The thesis's quantitative claims against our values (``granwave claims``).

Each chapter module defines ``claims(get)`` returning :class:`ClaimResult` objects, where
``get(name)`` loads a dataset of the chosen profile. Thesis values come only from
``data/thesis``; our values only from stored datasets and the code.

Regression: ``tests/claims_status.json`` records every claim's status; a change fails the
tests until the file is updated together with an erratum or a fix.

Status rules: "agrees" when ours is within the stated tolerance of the thesis value (the
tolerance comes from the ensemble's own statistics and is stated beside each number);
"disagrees" carries an errata reference (an anchor on the book's errata page); "not
reproducible" carries the reason.
"""

from __future__ import annotations

import dataclasses
import json
import math
from typing import Any

import numpy as np


@dataclasses.dataclass
class ClaimResult:
    """One claim: the thesis's value, ours, and whether they agree."""

    id: str
    chapter: int
    source: str
    description: str
    thesis: Any
    ours: Any
    uncertainty: Any
    tolerance: Any
    status: str
    errata: str | None = None
    reason: str | None = None

    def __post_init__(self):
        if self.status not in ("agrees", "disagrees", "not reproducible"):
            raise ValueError(
                f"status must be 'agrees', 'disagrees' or 'not reproducible', got {self.status!r}"
            )


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple, np.ndarray)):
        return [_jsonable(v) for v in np.asarray(x, dtype=object).tolist()]
    if isinstance(x, (np.floating, float)):
        v = float(x)
        return None if math.isnan(v) else round(v, 6)
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


def to_records(results) -> list[dict]:
    """JSON-able dicts, one per claim."""
    return [_jsonable(dataclasses.asdict(r)) for r in results]


def to_json(results) -> str:
    return json.dumps(to_records(results), indent=1)


def to_frame(results):
    """A pandas DataFrame of the claims (for the scorecard page)."""
    import pandas as pd

    cols = ["id", "chapter", "source", "description", "thesis", "ours", "uncertainty",
            "tolerance", "status", "errata", "reason"]
    recs = to_records(results)
    return pd.DataFrame([{c: r.get(c) for c in cols} for r in recs], columns=cols)


def evaluate(profile: str | None = None, chapters=None) -> list[ClaimResult]:
    """Evaluate every claim on the datasets of ``profile`` (default GRANWAVE_PROFILE/thesis)."""
    import importlib

    from granwave_core import datasets

    profile = profile or datasets.default_profile()
    cache: dict[str, Any] = {}

    def get(name):
        if name not in cache:
            cache[name] = datasets.get(name, profile, progress=False)
        return cache[name]

    out: list[ClaimResult] = []
    for name in datasets.chapter_modules(__name__):
        mod = importlib.import_module(f"{__name__}.{name}")
        if chapters is None or mod.CHAPTER in chapters:
            out.extend(mod.claims(get))
    return out


def trend(values, ses, direction: str, k: float = 2.0) -> tuple[bool, str]:
    """Check a monotonic trend: every step goes the stated way or is within k SE of zero,
    and the end-to-end change goes that way by more than k SE. Returns (ok, explanation)."""
    v = np.asarray(values, dtype=float)
    s = np.asarray(ses, dtype=float)
    sign = -1.0 if direction == "decreasing" else 1.0
    steps = np.diff(v) * sign
    step_se = np.sqrt(s[1:] ** 2 + s[:-1] ** 2)
    steps_ok = bool(np.all((steps > 0) | (np.abs(steps) <= k * step_se)))
    total = (v[-1] - v[0]) * sign
    total_ok = bool(total > k * math.hypot(s[0], s[-1]))
    why = (f"steps {'all' if steps_ok else 'not all'} {direction} (within {k} SE); "
           f"end-to-end change {sign * total:+.4g} (SE {math.hypot(s[0], s[-1]):.2g})")
    return steps_ok and total_ok, why


def trend_paired(values, replicates, direction: str, k: float = 2.0) -> tuple[bool, str]:
    """:func:`trend` for values computed on the same realizations (common random numbers):
    the SE of each step comes from the jackknife replicates of the step itself (``replicates``
    of shape (blocks, n)), which is much smaller than the SEs of the values when they are
    correlated."""
    from granwave_core.datasets.ch2 import jackknife_se

    v = np.asarray(values, dtype=float)
    rep = np.asarray(replicates, dtype=float)
    sign = -1.0 if direction == "decreasing" else 1.0
    steps = np.diff(v) * sign
    step_se = jackknife_se(np.diff(rep, axis=1), axis=0)
    steps_ok = bool(np.all((steps > 0) | (np.abs(steps) <= k * step_se)))
    total = (v[-1] - v[0]) * sign
    total_se = float(jackknife_se(rep[:, -1] - rep[:, 0]))
    total_ok = bool(total > k * total_se)
    why = (f"steps {'all' if steps_ok else 'not all'} {direction} (within {k} SE of the paired "
           f"differences); end-to-end change {sign * total:+.4g} (paired SE {total_se:.2g})")
    return steps_ok and total_ok, why
