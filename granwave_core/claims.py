"""The thesis's quantitative claims against our values (``granwave claims``).

Each chapter's ``claims.py`` (``granwave_core/chapters/chN/claims.py``) defines ``CHAPTER`` and
``claims(get)`` returning :class:`ClaimResult` objects, where ``get(name)`` loads a dataset of
the chosen profile; :func:`evaluate` runs them all and this module holds the rules they share.
Thesis values come only from ``data/thesis``; our values only from stored datasets and the
code.

Regression: ``tests/claims_values.json`` (:data:`PIN_FILE`) pins every claim at full precision:
every number (ours, uncertainty, tolerance, thesis, and whatever else a claim reports) and every
word (status, errata). ``tests/test_claims.py`` recomputes the claims from the committed data and
fails on any change beyond round-off, printing a table of what moved (:func:`moves`,
:func:`moves_table`); accepting a change is the explicit command ``granwave claims --accept``,
whose diff of the pin file shows in review.

Status rules: "agrees" when ours is within the stated tolerance of the thesis value (the
tolerance comes from the ensemble's own statistics and is stated beside each number);
"disagrees" carries an errata reference (an anchor on the book's errata page); "not
reproducible" carries the reason.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np

from granwave_core.stats import jackknife_se

#: The protocol's rule that an agreement must reject its null (switched on once every claim was
#: re-judged under it; see :meth:`ClaimResult.__post_init__`).
REQUIRE_NULL = True

#: Every verdict a claim can carry, in the order the book lists them.
STATUSES = ("agrees", "depends on the reading", "disagrees", "not decisive", "not reproducible")


@dataclasses.dataclass
class ClaimResult:
    """One claim: the thesis's statement, our number, and the verdict under the protocol
    (``book/protocol.md``).

    Attributes
    ----------
    id, chapter, source, description
        Identity: ``"ch2.P0"``, the thesis chapter, the thesis's place (``"Eq 2.37"``) and the
        statement in words.
    thesis, ours, uncertainty, tolerance
        The thesis's value (from ``data/thesis/``), ours, our standard error (jackknife, paired
        where cases share realizations) and the tolerance used (a number or the rule in words).
    status
        One of :data:`STATUSES`.
    errata, reason
        The errata anchor of a disagreement; the reason of a "not reproducible" or "not
        decisive" verdict.
    kind
        ``"statement"`` (a stated number, trend or law) or ``"cell"`` (one row of a thesis
        table); default: ``"cell"`` for a source starting with "Table" and an id with a row key,
        else ``"statement"``.
    null, null_value, null_rejected
        The nearest outcome that would make the statement false (words, and its value where it
        is a number), and whether the claim's test rejects it. An "agrees" whose null is not
        shown rejected is recorded as "not decisive" (:meth:`__post_init__`).
    readings
        The readings of the thesis's method that the claim evaluated, each a dict ``{"name",
        "description", "ours", "uncertainty", "status"}``; the first is the primary reading.
    tolerance_parts
        :func:`tolerance`'s parts (k, our SE, the thesis's SE, its precision).
    history
        Earlier rules and their results (``{"rule", "result", "reason"}``), for a rule changed
        after its numbers were seen.
    """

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
    kind: str | None = None
    null: str | None = None
    null_value: Any = None
    null_rejected: bool | None = None
    readings: list = dataclasses.field(default_factory=list)
    tolerance_parts: dict | None = None
    history: list = dataclasses.field(default_factory=list)

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES}, got {self.status!r}")
        if self.kind is None:
            self.kind = "cell" if _is_table_row(self.source, self.id) else "statement"
        if self.kind not in ("statement", "cell"):
            raise ValueError(f"kind must be 'statement' or 'cell', got {self.kind!r}")
        for r in self.readings:
            if not isinstance(r, dict) or "name" not in r or r.get("status") not in STATUSES:
                raise ValueError(f"{self.id}: each reading must be a dict with a name and a "
                                 f"status among {STATUSES}, got {r!r}")
        if REQUIRE_NULL and self.status == "agrees" and self.null_rejected is not True:
            # the protocol: an agreement must be able to fail
            self.history = list(self.history) + [{
                "rule": "agreement within the tolerance, no null tested (before the protocol)",
                "result": "agrees",
                "reason": "an agreement whose null is not shown rejected is not decisive"}]
            self.status = "not decisive"
            if not self.reason:
                self.reason = ("no null outcome has been shown to fail this test yet"
                               if self.null is None else
                               f"the null ({self.null}) is not rejected by the test")


def _is_table_row(source: str, cid: str) -> bool:
    """A claim about one row of a thesis table (its id carries the row: ``ch2.T2.4.130.xi0.2``)."""
    return str(source).startswith("Table") and bool(re.search(r"\.xi[0-9.]+$|\.T\d", cid))


#: Significant digits of the numbers in ``granwave claims --json`` (the pin file keeps all 17).
JSON_DIGITS = 10


def _jsonable(x, digits: int | None = JSON_DIGITS):
    """JSON-able copy: numpy scalars and arrays to Python, NaN to None, infinities to "inf" /
    "-inf", floats rounded to ``digits`` significant digits (None: exact)."""
    if isinstance(x, dict):
        return {str(k): _jsonable(v, digits) for k, v in x.items()}
    if isinstance(x, (list, tuple, np.ndarray)):
        return [_jsonable(v, digits) for v in np.asarray(x, dtype=object).tolist()]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (np.floating, float)):
        v = float(x)
        if math.isnan(v):
            return None
        if math.isinf(v):  # JSON has no infinity: written as the string "inf" / "-inf"
            return "inf" if v > 0 else "-inf"
        return v if digits is None else float(f"{v:.{digits}g}")
    if isinstance(x, (np.integer,)):
        return int(x)
    return x


def to_records(results, digits: int | None = JSON_DIGITS) -> list[dict]:
    """JSON-able dicts, one per claim (numbers to ``digits`` significant digits)."""
    return [_jsonable(dataclasses.asdict(r), digits) for r in results]


def to_json(results) -> str:
    return json.dumps(to_records(results), indent=1)


# ------------------------------------------------------------------------------------------
# pinned values


#: The committed file of every claim's values at full precision.
PIN_FILE = Path(__file__).resolve().parent.parent / "tests" / "claims_values.json"
#: What counts as round-off when a pinned number is recomputed (BLAS and libm may differ in
#: the last bits between machines); anything larger is a moved number.
PIN_RTOL, PIN_ATOL = 1e-9, 1e-12


def pin_records(results) -> dict[str, dict]:
    """``{claim id: record}`` at full precision, as the pin file holds them."""
    return {r["id"]: r for r in to_records(results, digits=None)}


def write_pins(results, path: str | Path = PIN_FILE) -> Path:
    """Write the pin file (atomically), claims sorted by id."""
    from granwave_core.store import atomic_path

    recs = pin_records(results)
    with atomic_path(path) as tmp:
        Path(tmp).write_text(json.dumps({k: recs[k] for k in sorted(recs)}, indent=1,
                                        allow_nan=False) + "\n")
    return Path(path)


def read_pins(path: str | Path = PIN_FILE) -> dict[str, dict]:
    """The pin file (empty if it does not exist)."""
    path = Path(path)
    return json.loads(path.read_text()) if path.is_file() else {}


def _leaves(x, prefix: str = ""):
    """``(path, value)`` for every scalar in a nested record (paths like ``ours[3]`` or
    ``ours.xi=0.1``)."""
    if isinstance(x, dict):
        for k, v in x.items():
            yield from _leaves(v, f"{prefix}.{k}" if prefix else str(k))
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from _leaves(v, f"{prefix}[{i}]")
    else:
        yield prefix, x


def _same(a, b, rtol: float, atol: float) -> bool:
    num = (int, float)
    if isinstance(a, num) and isinstance(b, num) and not isinstance(a, bool) \
            and not isinstance(b, bool):
        return math.isclose(float(a), float(b), rel_tol=rtol, abs_tol=atol) or a == b
    return a == b


def moves(old: dict[str, dict], new: dict[str, dict], rtol: float = PIN_RTOL,
          atol: float = PIN_ATOL) -> list[dict]:
    """Every value that differs between two pin sets beyond round-off.

    Returns rows ``{"claim", "field", "old", "new", "in_se"}``; ``in_se`` is the change in units
    of the claim's own uncertainty at the same place (``ours[3]`` -> ``uncertainty[3]``) when
    there is one. A claim or field present on one side only is a row too.
    """
    rows = []
    for cid in sorted(set(old) | set(new)):
        if cid not in old or cid not in new:
            rows.append(dict(claim=cid, field="(claim)", old="present" if cid in old else
                             "absent", new="present" if cid in new else "absent", in_se=None))
            continue
        a, b = dict(_leaves(old[cid])), dict(_leaves(new[cid]))
        for field in sorted(set(a) | set(b), key=str):
            va, vb = a.get(field, "absent"), b.get(field, "absent")
            if _same(va, vb, rtol, atol):
                continue
            in_se = None
            if field.startswith("ours"):
                se = b.get("uncertainty" + field[len("ours"):])
                num = isinstance(va, (int, float)) and isinstance(vb, (int, float))
                if num and isinstance(se, (int, float)) and se and math.isfinite(se):
                    in_se = (float(vb) - float(va)) / abs(float(se))
            rows.append(dict(claim=cid, field=field, old=va, new=vb, in_se=in_se))
    return rows


def moves_table(rows: list[dict], limit: int = 60) -> str:
    """The rows of :func:`moves` as a plain-text table (at most ``limit`` rows shown)."""
    if not rows:
        return "no claim value moved"

    def cell(v):
        return f"{v:.10g}" if isinstance(v, float) else str(v)

    lines = [f"{len(rows)} pinned value(s) moved (claim, field, pinned, now, change in SE):"]
    for r in rows[:limit]:
        se = "" if r["in_se"] is None else f"{r['in_se']:+.3g} SE"
        lines.append(f"  {r['claim']:<34} {r['field']:<22} {cell(r['old']):>16} -> "
                     f"{cell(r['new']):<16} {se}")
    if len(rows) > limit:
        lines.append(f"  ... and {len(rows) - limit} more")
    lines.append("accept deliberately with: granwave claims --accept (and review the diff of "
                 "tests/claims_values.json)")
    return "\n".join(lines)


def to_frame(results):
    """A pandas DataFrame of the claims (for the scorecard page)."""
    import pandas as pd

    cols = ["id", "chapter", "kind", "source", "description", "thesis", "ours", "uncertainty",
            "tolerance", "status", "errata", "reason", "null", "null_rejected"]
    recs = to_records(results)
    return pd.DataFrame([{c: r.get(c) for c in cols} for r in recs], columns=cols)


def evaluate(profile: str | None = None, chapters=None, *, root=None,
             cache: bool = False) -> list[ClaimResult]:
    """Evaluate every claim (or those of ``chapters``) on the datasets of ``profile``
    (:func:`granwave_core.datasets.resolve_profile` for None) under data root ``root``.

    ``cache=True`` (the book pages, which evaluate the same claims several times, in parallel
    kernels) keeps the results of each chapter, and of all chapters, in
    ``<data root>/.cache/claims-<key>.pkl``, keyed by everything they depend on (the package's
    source, ``data/thesis/``, the size and modification time of every dataset file of the
    profile, the library versions, the profile and the chapter), so a later page reads them
    instead of recomputing; one process at a time computes a file (a lock file beside it), so
    concurrent pages compute each chapter once. The tests always recompute.
    """
    from granwave_core import chapters as chapter_pkgs
    from granwave_core import datasets

    profile = datasets.resolve_profile(profile)
    loaded: dict[str, Any] = {}
    run = datasets.Run(progress=False)

    def get(name):
        if name not in loaded:
            loaded[name] = datasets.get(name, profile, run, root=root)
        return loaded[name]

    def compute(wanted):
        return [r for mod in chapter_pkgs.modules("claims") if wanted(mod.CHAPTER)
                for r in mod.claims(get)]

    if not cache:
        return compute(lambda ch: chapters is None or ch in chapters)
    path = _cache_paths(profile, root)

    def chapter(ch):
        return _cached(path(ch), lambda: compute(lambda c: c == ch))

    if chapters is None:  # the chapter modules are imported only to compute
        return _cached(path("all"), lambda: [r for mod in chapter_pkgs.modules("claims")
                                             for r in chapter(mod.CHAPTER)])
    return [r for ch in sorted(set(chapters)) for r in chapter(ch)]


def _cached(path: Path, compute) -> list:
    """The pickled list at ``path``, else ``compute()`` stored there; the computation holds an
    exclusive lock (``<path>.lock``), so a second process waits for the first and reads its
    result. An unreadable file is recomputed; the newest few files are kept."""
    import fcntl
    import pickle

    from granwave_core.store import atomic_path

    def read():
        try:
            with open(path, "rb") as f:
                return pickle.load(f)
        except Exception:  # missing or unreadable: recomputed
            return None

    out = read()
    if out is not None:
        return out
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_name(path.name + ".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes (or the process dies)
        out = read()
        if out is None:
            out = compute()
            with atomic_path(path) as tmp, open(tmp, "wb") as f:
                pickle.dump(out, f)
    old = sorted(path.parent.glob("claims-*.pkl"), key=lambda q: q.stat().st_mtime)
    for q in old[:-24]:  # keep the newest few (a build's chapters, for a few builds)
        q.unlink(missing_ok=True)
        q.with_name(q.name + ".lock").unlink(missing_ok=True)
    return out


def _cache_paths(profile: str, root):
    """``path(chapter)``: the cache file of one chapter's claims (``"all"``: of every chapter)
    for :func:`evaluate`."""
    import hashlib

    from granwave_core import datasets
    from granwave_core.provenance import library_versions
    from granwave_core.thesis_data import THESIS_DIR

    h = hashlib.sha256(repr((profile, library_versions())).encode())
    pkg = Path(__file__).resolve().parent
    for f in sorted([*pkg.rglob("*.py"), *THESIS_DIR.glob("*")]):
        h.update(str(f.relative_to(pkg.parent)).encode() + f.read_bytes())
    base = datasets.data_root(root)
    for f in sorted((base / profile).rglob("*.nc")):
        st = f.stat()
        h.update(f"{f.relative_to(base)}:{st.st_size}:{st.st_mtime_ns}".encode())

    def path(chapter) -> Path:
        c = h.copy()
        c.update(f"chapter {chapter}".encode())
        return base / ".cache" / f"claims-{c.hexdigest()[:20]}.pkl"

    return path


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


# ------------------------------------------------------------------------------------------
# the verdict protocol (book/protocol.md): tolerance from both sides, a null that must fail,
# readings of the method, statuses


def printed_precision(text: str) -> float:
    """Half a unit in the last digit the thesis printed: ``"0.947"`` -> 0.0005, ``"171"`` ->
    0.5, ``"1.2e-3"`` -> 5e-5. A value read off a figure has its reading precision declared
    instead (the claim says so)."""
    t = str(text).strip().lower()
    if not t:
        raise ValueError("printed_precision needs the printed number, got an empty string")
    mant, _, exp = t.partition("e")
    float(t)  # ValueError naming the text if it is no number
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    return 0.5 * 10.0 ** (-decimals) * 10.0 ** (int(exp) if exp else 0)


def tolerance(ours_se: float = 0.0, *, thesis_se: float = 0.0, precision: float = 0.0,
              k: float = 3.0) -> dict:
    """The tolerance of a comparison and its parts: ``k`` combined standard errors (ours and the
    thesis's own sampling noise, independent ensembles) but never finer than the thesis's
    precision (half a unit of its last printed digit, or its figure-reading precision)::

        value = max(k * sqrt(ours_se^2 + thesis_se^2), precision)
    """
    for name, x in (("ours_se", ours_se), ("thesis_se", thesis_se), ("precision", precision),
                    ("k", k)):
        number = isinstance(x, (int, float, np.floating, np.integer))
        unknown = number and name.endswith("_se") and math.isnan(x)  # e.g. one realization
        if not (number and (unknown or (math.isfinite(x) and x >= 0))):
            raise ValueError(f"{name} must be a finite number >= 0 (an SE may be NaN: "
                             f"unknown), got {x!r}")
    noise = k * math.hypot(float(ours_se), float(thesis_se))
    if math.isnan(noise):  # an unknown SE: no tolerance can be stated, no verdict reached
        return {"value": math.nan, "k": float(k), "ours_se": float(ours_se),
                "thesis_se": float(thesis_se), "precision": float(precision),
                "set_by": "unknown uncertainty"}
    return {"value": max(noise, float(precision)), "k": float(k), "ours_se": float(ours_se),
            "thesis_se": float(thesis_se), "precision": float(precision),
            "set_by": "precision" if float(precision) >= noise else "uncertainty"}


def within(value: float, target: float, tol: float) -> bool:
    """``|value - target| <= tol`` (False for NaN)."""
    return bool(abs(float(value) - float(target)) <= float(tol))


def verdict(ours: float, thesis: float, tol: float, null: float | None) -> tuple[str, bool | None]:
    """Judge a number: ``(status, null_rejected)``.

    The same comparison is applied to the *null* (the nearest outcome that would make the
    thesis's statement false, e.g. the ordered chain's value for a disorder effect): if the null
    also passes, the test cannot tell the statement from its negation and the verdict is
    "not decisive"; without a null it is "not decisive" too, and so it is when the tolerance
    or our value is unknown (NaN, e.g. a one-realization quick profile). Otherwise "agrees" or
    "disagrees".
    """
    if math.isnan(float(tol)) or math.isnan(float(ours)):  # no tolerance or no value to judge
        return "not decisive", None
    ok = within(ours, thesis, tol)
    if null is None:
        return ("not decisive" if ok else "disagrees"), None
    rejected = not within(null, thesis, tol)
    if ok:
        return ("agrees" if rejected else "not decisive"), rejected
    return "disagrees", rejected


def trend_verdict(change: float, se: float, direction: str, k: float = 2.0) -> tuple[str, str]:
    """Judge a stated trend from its end-to-end change and the SE of that change (paired when the
    cases share realizations). Null: no change. ``"agrees"`` when the change goes the stated way
    by more than ``k`` SE, ``"disagrees"`` when it goes the *other* way by more than ``k`` SE,
    else ``"not decisive"`` (zero change is not rejected: enlarge the ensemble)."""
    if direction not in ("increasing", "decreasing"):
        raise ValueError(f"direction must be 'increasing' or 'decreasing', got {direction!r}")
    sign = 1.0 if direction == "increasing" else -1.0
    if change == 0:  # no change at all (e.g. picks on the same sample): the null itself
        z = 0.0
    else:
        z = sign * float(change) / float(se) if se > 0 else math.copysign(math.inf,
                                                                           sign * change)
    if z > k:
        status = "agrees"
    elif z < -k:
        status = "disagrees"
    else:
        status = "not decisive"
    return status, f"change {change:+.4g} = {z:+.3g} SE ({direction} stated; |z| > {k} decides)"


def reading(name: str, description: str, ours, uncertainty, status: str, **extra) -> dict:
    """One reading of the method, as :attr:`ClaimResult.readings` holds it."""
    return {"name": name, "description": description, "ours": ours,
            "uncertainty": uncertainty, "status": status, **extra}


def combine_readings(readings: list[dict]) -> str:
    """The verdict over the readings of the method the thesis leaves open (each a dict with a
    ``status``): all agree -> "agrees"; some but not all agree -> "depends on the reading"
    (the claim names which); all disagree -> "disagrees"; otherwise "not decisive" (no
    reading agrees and at least one cannot decide)."""
    statuses = [r["status"] for r in readings]
    if not statuses:
        raise ValueError("combine_readings needs at least one reading")
    bad = sorted(set(statuses) - set(STATUSES))
    if bad:
        raise ValueError(f"reading statuses must be among {STATUSES}, got {bad}")
    if all(s == "agrees" for s in statuses):
        return "agrees"
    if "agrees" in statuses:
        return "depends on the reading"
    if all(s == "disagrees" for s in statuses):
        return "disagrees"
    return "not decisive"


# ------------------------------------------------------------------------------------------
# errata: each chapter's claims module declares ERRATA; the errata pages render them


#: The classes of an erratum, from a slip of the pen to a difference in reading the method.
ERRATUM_CLASSES = ("printing slip", "formula error", "inconsistent numbers",
                   "not reproduced, method unknown", "our reading differs")


@dataclasses.dataclass(frozen=True)
class Erratum:
    """One entry of the errata pages (the prose lives on ``book/errata/<chapter>.md`` under the
    anchor; this record carries what the summary table and the checks need).

    Attributes
    ----------
    number : int
        E-number, never reused.
    anchor : str
        ``errata-...``, the label on the page and the ``errata`` field of the claims.
    title : str
        One line.
    chapter : int
        Thesis chapter (0 for the appendices).
    cls : str
        One of :data:`ERRATUM_CLASSES`.
    changes_conclusion : bool
        Whether it changes a conclusion of the thesis.
    consequence : str
        What follows for the thesis's conclusions, in one or two sentences.
    claims : tuple of str
        The claims that show it (their readings make the table of readings tried).
    """

    number: int
    anchor: str
    title: str
    chapter: int
    cls: str
    changes_conclusion: bool
    consequence: str
    claims: tuple = ()

    def __post_init__(self):
        if self.cls not in ERRATUM_CLASSES:
            raise ValueError(f"{self.anchor}: cls must be one of {ERRATUM_CLASSES}, "
                             f"got {self.cls!r}")
        if not re.fullmatch(r"errata-[a-z0-9-]+", self.anchor):
            raise ValueError(f"anchor must look like 'errata-name', got {self.anchor!r}")
        if not isinstance(self.changes_conclusion, bool):
            raise ValueError(f"{self.anchor}: changes_conclusion must be a bool, got "
                             f"{self.changes_conclusion!r}")


def errata() -> list[Erratum]:
    """Every chapter's ``ERRATA`` (a list of :class:`Erratum`), by number; numbers and anchors
    are unique."""
    from granwave_core import chapters as chapter_pkgs

    out: list[Erratum] = []
    for mod in chapter_pkgs.modules("claims"):
        out.extend(getattr(mod, "ERRATA", ()))
    for attr in ("number", "anchor"):
        seen = [getattr(e, attr) for e in out]
        dup = sorted({x for x in seen if seen.count(x) > 1})
        if dup:
            raise ValueError(f"errata {attr}s must be unique, repeated: {dup}")
    return sorted(out, key=lambda e: e.number)


# ------------------------------------------------------------------------------------------
# composite rules (each chapter's claims use these; tests/test_judge.py covers each both ways)


def edge_verdict(ours: float, thesis: float, tol: float, null: float | None, se: float,
                 null_se: float = 0.0, k: float = 3.0) -> tuple[str, bool | None, str]:
    """:func:`verdict`, made "not decisive" when the tolerance is set by the thesis's precision
    and ``ours`` (or the null) lies within ``k`` SE of its edge: the verdict would then turn on
    noise. With ``null=None`` the comparison is one part of a claim whose null is tested at the
    claim level ("agrees" when within). Returns ``(status, null_rejected, why)``."""
    status, rejected = verdict(ours, thesis, tol, null)
    if null is None and status == "not decisive":
        status = "agrees"
    edge = tol > k * se * (1 + 1e-9) and abs(abs(ours - thesis) - tol) <= k * se
    edge_null = (null is not None and tol > k * null_se * (1 + 1e-9)
                 and abs(abs(null - thesis) - tol) <= k * null_se)
    why = (f"|ours - thesis| = {abs(ours - thesis):.4g} against tolerance {tol:.4g}"
           + ("" if null is None else f"; |null - thesis| = {abs(null - thesis):.4g}"))
    if edge or edge_null:
        status = "not decisive"
        why += (f"; {'ours' if edge else 'the null'} lies within {k:g} SE of the tolerance's "
                "edge, so the verdict turns on noise")
    return status, rejected, why


def between_verdict(ours: float, lo: float, hi: float, tol: float,
                    null: float | None) -> tuple[str, bool | None]:
    """"The value lies between ``lo`` and ``hi``": "agrees" when it is inside by more than
    ``tol`` at both ends and the ``null`` is not, "disagrees" when it is outside by more than
    ``tol``, else "not decisive". Returns ``(status, null_rejected)``."""
    def inside(x):
        return bool(x - lo > tol and hi - x > tol)

    rejected = None if null is None else not inside(null)
    if inside(ours):
        return ("agrees" if rejected else "not decisive"), rejected
    if ours < lo - tol or ours > hi + tol:
        return "disagrees", rejected
    return "not decisive", rejected


def exceeds_verdict(value: float, se: float, bound: float = 0.0,
                    k: float = 3.0) -> tuple[str, str]:
    """"The value exceeds ``bound``" (``q > 2``, ``a > b`` as ``a - b > 0``): :func:`trend_verdict`
    on ``value - bound`` (null: the value equals the bound)."""
    return trend_verdict(float(value) - float(bound), float(se), "increasing", k)


def trend_end_to_end(values, replicates, direction: str, k: float = 3.0) -> tuple[str, str]:
    """A stated monotonic trend over cases that share realizations, read as "from the first
    case to the last": :func:`trend_verdict` on the end-to-end change with its paired SE, and
    "disagrees" when any step goes the other way by more than ``k`` paired SE.
    ``replicates``: jackknife replicates (blocks, n)."""
    v = np.asarray(values, dtype=float)
    rep = np.asarray(replicates, dtype=float)
    sign = 1.0 if direction == "increasing" else -1.0
    status, why = trend_verdict(v[-1] - v[0], float(jackknife_se(rep[:, -1] - rep[:, 0])),
                                direction, k)
    with np.errstate(divide="ignore", invalid="ignore"):  # a step with zero SE: +-inf, or 0
        step_z = np.nan_to_num(sign * np.diff(v) / jackknife_se(np.diff(rep, axis=1), axis=0),
                               nan=0.0, posinf=np.inf, neginf=-np.inf)
    if np.any(step_z < -k):
        status = "disagrees"
    return status, why + f"; steps in paired SE: {', '.join(f'{z:+.3g}' for z in step_z)}"


def trend_every_step(values, replicates, direction: str, k: float = 3.0) -> tuple[str, str]:
    """A stated monotonic trend read as "at every step": each step judged by
    :func:`trend_verdict` on its paired SE; "agrees" when every step agrees, "disagrees" when
    some step goes the other way by more than ``k`` SE, else "not decisive"."""
    v = np.asarray(values, dtype=float)
    rep = np.asarray(replicates, dtype=float)
    steps = [trend_verdict(float(d), float(jackknife_se(r)), direction, k)
             for d, r in zip(np.diff(v), np.diff(rep, axis=1).T)]
    status = ("agrees" if all(st == "agrees" for st, _ in steps) else
              "disagrees" if any(st == "disagrees" for st, _ in steps) else "not decisive")
    return status, "; ".join(why for _, why in steps)


def all_of(statuses) -> str:
    """The verdict on a conjunction of parts: all agree -> agrees, any disagrees -> disagrees,
    else not decisive."""
    statuses = list(statuses)
    if not statuses:
        raise ValueError("all_of needs at least one status")
    if all(s == "agrees" for s in statuses):
        return "agrees"
    return "disagrees" if "disagrees" in statuses else "not decisive"
