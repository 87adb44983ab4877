"""The data catalogue: every declared dataset described from its spec and its file.

:func:`entry` reads one dataset's file (:func:`granwave_core.store.probe`, then
:func:`~granwave_core.store.open_checked`: whole file, sha256 and fletcher32 checked) and
collects what the book's page "The data" shows: what the dataset holds, its path and size,
dimensions, realizations, seed, when and from which commit it was made, its compute time, the
thesis figures and tables it feeds, its variables with their CF metadata and the parameters a
user may set. Nothing is typed in: a number on the page is a number in a file or a spec. A
missing or damaged file is reported as such, never a crash; a variable without ``long_name``
or ``units`` (in the file or in ``spec.variables``) is listed as undescribed
(:attr:`Entry.undescribed`).

The ``*_markdown`` functions render entries as MyST Markdown for the article column (few
columns; the variables and the parameters of a dataset in collapsible ``<details>``); every
table cell goes through :func:`escape`.
"""

from __future__ import annotations

import datetime as _dt
import html
import re
from dataclasses import dataclass, field
from pathlib import Path

from granwave_core import datasets
from granwave_core.store import CHECKSUM_ATTR, ENCODING, CorruptDataError

__all__ = ["Variable", "Entry", "escape", "entry", "entries", "entry_markdown",
           "chapter_markdown", "summary_markdown", "variables_markdown", "parameters_markdown",
           "figure_links", "symbol_markdown", "REPO"]

#: The repository root: paths on the page are shown relative to it.
REPO = Path(__file__).resolve().parent.parent

#: Metadata of a variable the page shows; ``long_name`` and ``units`` are required (CF).
META = ("long_name", "units", "symbol", "reference")
REQUIRED = ("long_name", "units")
UNDESCRIBED = "*undescribed*"


@dataclass(frozen=True)
class Variable:
    """A data variable or coordinate of a dataset with its metadata (file first, then
    ``spec.variables``); a missing item is ``""``."""

    name: str
    coordinate: bool
    dims: tuple
    size: int
    long_name: str = ""
    units: str = ""
    symbol: str = ""
    reference: str = ""

    @property
    def described(self) -> bool:
        return all(getattr(self, k) for k in REQUIRED)


@dataclass(frozen=True)
class Entry:
    """What the catalogue knows of one dataset at one profile.

    ``state`` is ``"fresh"`` (intact, and its key is the spec's), ``"stale"`` (intact, computed
    for other parameters or another model version), ``"damaged"`` (unreadable or a checksum
    mismatch; ``reason`` says which) or ``"missing"``; only a fresh or stale file fills the
    file's fields (None otherwise).
    """

    name: str
    chapter: int
    description: str
    profile: str
    path: Path
    state: str
    reason: str = ""
    size: int | None = None
    dims: dict = field(default_factory=dict)
    realizations: int | None = None
    seed: int | None = None
    created: str | None = None
    git_commit: str | None = None
    git_dirty: str | None = None
    compute_seconds: float | None = None
    attrs: dict = field(default_factory=dict)
    figures: tuple = ()
    variables: tuple = ()
    parameters: tuple = ()   # (name, Param, {profile: default})

    @property
    def undescribed(self) -> list[str]:
        """Variables and coordinates without ``long_name`` or ``units``."""
        return [v.name for v in self.variables if not v.described]

    @property
    def relpath(self) -> str:
        """The path relative to the repository (absolute if the file lies elsewhere)."""
        try:
            return str(self.path.resolve().relative_to(REPO))
        except ValueError:
            return str(self.path)


# ------------------------------------------------------------------------------------------
# reading

_MD_SPECIAL = re.compile(r"([\\`*_\[\]$|])")
_DOT = re.compile(r"(?<=\w)\.(?=\w)")


def escape(text) -> str:
    """``text`` safe in a Markdown table cell: HTML special characters as entities, Markdown
    and math punctuation (``\\ ` * _ [ ] $ |``) backslash-escaped, newlines folded, and a dot
    inside a word escaped too (else the linkify extension makes ``packing.py`` a web link)."""
    text = " ".join(str(text).split())
    text = text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    return _DOT.sub(r"\\.", _MD_SPECIAL.sub(r"\\\1", text))


def _int_or_none(value):
    """An attribute that is an integer (seed, realizations), or None ("none", absent)."""
    try:
        return int(value)
    except (TypeError, ValueError):
        return None


def _variables(spec, ds) -> tuple:
    out = []
    for coordinate, names in ((True, list(ds.coords)), (False, list(ds.data_vars))):
        for name in names:
            var = ds[name]
            declared = spec.variables.get(str(name), {})
            meta = {k: str(var.attrs.get(k) or declared.get(k) or "") for k in META}
            out.append(Variable(str(name), coordinate, tuple(map(str, var.dims)), int(var.size),
                                **meta))
    return tuple(out)


def _declared_variables(spec) -> tuple:
    """The variables ``spec.variables`` declares (for a dataset without a readable file)."""
    return tuple(Variable(str(name), False, (), 0, **{k: str(meta.get(k) or "") for k in META})
                 for name, meta in spec.variables.items())


def entry(name, profile: str = "thesis", root=None) -> Entry:
    """The catalogue entry of the dataset ``name`` (a name or a DatasetSpec) at ``profile``
    (default ``"thesis"``, the committed files), its file read from the data root ``root``."""
    spec = name if isinstance(name, datasets.DatasetSpec) else datasets.get_spec(name)
    spec.params(profile)  # ValueError naming the profiles
    path = datasets.data_path(spec.name, profile, root)
    defaults = {p: spec.profiles[p] for p in spec.profiles}
    params = tuple((k, par, {p: v.get(k) for p, v in defaults.items()})
                   for k, par in spec.parameters.items())
    base = dict(name=spec.name, chapter=int(spec.chapter), description=spec.description,
                profile=profile, path=path, figures=tuple(spec.figures), parameters=params)
    if not path.is_file():
        return Entry(**base, state="missing", reason=f"no file at {path}",
                     variables=_declared_variables(spec))
    try:
        # in a child process first, as the engine does: a damaged file cannot hang us
        ds = datasets.read_checked(path)
    except CorruptDataError as exc:
        return Entry(**base, state="damaged", reason=str(exc), size=path.stat().st_size,
                     variables=_declared_variables(spec))
    a = ds.attrs
    fresh = a.get("key") == spec.key(profile)
    seconds = a.get("compute_seconds")
    return Entry(
        **base, state="fresh" if fresh else "stale",
        reason="" if fresh else f"key {a.get('key')} != {spec.key(profile)} (other parameters "
                                f"or model version; recomputed on next use)",
        size=path.stat().st_size, dims={str(k): int(v) for k, v in ds.sizes.items()},
        realizations=_int_or_none(a.get("realizations")), seed=_int_or_none(a.get("seed")),
        created=a.get("created"), git_commit=a.get("git_commit"), git_dirty=a.get("git_dirty"),
        compute_seconds=None if seconds is None else float(seconds), attrs=dict(a),
        variables=_variables(spec, ds))


def entries(profile: str = "thesis", root=None, chapter: int | None = None) -> list[Entry]:
    """:func:`entry` of every declared spec with ``profile`` (or those of ``chapter``), by
    chapter then name."""
    return [entry(s, profile, root) for s in datasets.specs()
            if profile in s.profiles and (chapter is None or s.chapter == chapter)]


# ------------------------------------------------------------------------------------------
# formatting

def _size(n: int) -> str:
    return f"{n / 1e6:.2f} MB" if n >= 1e6 else f"{n / 1e3:.0f} kB"


def _duration(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.1f} s"
    if seconds < 7200:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


def _when(created) -> str:
    try:
        t = _dt.datetime.fromisoformat(str(created)).astimezone(_dt.timezone.utc)
    except ValueError:
        return str(created)
    return t.strftime("%Y-%m-%d %H:%M UTC")


def _value(v) -> str:
    """A parameter value for a table cell (lists as ``0.1, 0.2``; floats as ``%g``)."""
    if isinstance(v, (list, tuple)):
        return ", ".join(_value(x) for x in v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:g}"
    return "—" if v is None else str(v)


_TEX = re.compile(r"\\[A-Za-z]|[\^_{}]|^[A-Za-z]$")
_ITEM = re.compile(r"^(Figs?|Figures?|Tables?|Sects?|Eqs?)\.?\s*(\d+)\.\d+")


def symbol_markdown(symbol: str) -> str:
    """A thesis symbol for a table cell: TeX (a backslash command, ``^``, ``_`` or braces, a
    single Latin letter, or text already in ``$...$``) as inline math, anything else (``ξ``)
    escaped text; ``""`` -> "—"."""
    s = str(symbol).strip()
    if not s:
        return "—"
    dollars = len(s) > 2 and s[0] == s[-1] == "$"
    tex = s[1:-1] if dollars else s
    if not (dollars or _TEX.search(tex)):
        return escape(s)
    tex = tex.replace("|", r"\vert ").replace("<", r"\lt ").replace(">", r"\gt ")
    return f"${' '.join(tex.split())}$"


def figure_links(figures, book: Path | None = None) -> str:
    """Thesis items (``"Fig 2.5"``, ``"Table 2.4"``, ``"Sect 1.1"``) as links to the section
    of the chapter page that shows them (the chapter page if no heading names them; plain
    text without a chapter page); "—" for none."""
    from granwave_core.scorecard import BOOK, source_link

    book = BOOK if book is None else Path(book)
    out = []
    for item in figures:
        m = _ITEM.match(str(item))
        if m and (book / f"ch{m.group(2)}.md").exists():
            href = source_link(int(m.group(2)), str(item), book)
            out.append(f'<a href="{href}">{escape(item)}</a>')
        else:
            out.append(escape(item))
    return ", ".join(out) or "—"


def variables_markdown(e: Entry) -> str:
    """The variables and coordinates of ``e`` as a table (name with its dimensions, long name,
    units, symbol, reference) in a collapsible ``<details>``."""
    if not e.variables:
        return ""
    n_bad = len(e.undescribed)
    head = f"Variables and coordinates ({len(e.variables)}" + \
        (f", {n_bad} undescribed)" if n_bad else ")")
    rows = ["| name | long name | units | symbol | reference |", "|---|---|---|---|---|"]
    for v in e.variables:
        where = (f"coordinate, {v.size} values" if v.coordinate else
                 " × ".join(v.dims) or "scalar")
        if not v.dims and not v.size:
            where = "declared in the spec"
        rows.append(f"| `{v.name}`<br>{escape(where)} | {escape(v.long_name) or UNDESCRIBED} | "
                    f"{escape(v.units) or UNDESCRIBED} | {symbol_markdown(v.symbol)} | "
                    f"{escape(v.reference) or '—'} |")
    return "\n".join([f"<details><summary>{html.escape(head)}</summary>", "", *rows, "",
                      "</details>"])


def parameters_markdown(e: Entry) -> str:
    """The user-settable parameters of ``e`` (``spec.parameters``): name, meaning and units,
    the default (one value if every profile has it, else each profile's), the allowed values
    (:meth:`Param.allowed`)."""
    if not e.parameters:
        return ("No user-settable parameters are declared for this dataset "
                f"(`granwave params {e.name}`).")
    rows = ["| parameter | meaning | default | allowed |", "|---|---|---|---|"]
    for key, par, defaults in e.parameters:
        meaning = escape(par.meaning) + (f" ({escape(par.units)})" if par.units != "1" else "")
        values = {p: escape(_value(v)) for p, v in defaults.items()}
        default = next(iter(values.values())) if len(set(values.values())) == 1 else \
            "<br>".join(f"{p}: {v}" for p, v in values.items())
        rows.append(f"| `{key}` | {meaning} | {default} | {escape(par.allowed())} |")
    return "\n".join([f"<details><summary>Parameters you can set ({len(e.parameters)}; "
                      f"<code>granwave params {html.escape(e.name)}</code>)</summary>", "",
                      *rows, "", "</details>"])


def _facts(e: Entry) -> list[tuple[str, str]]:
    state = {"fresh": "intact and fresh", "stale": "intact but stale",
             "damaged": "damaged", "missing": "missing"}[e.state]
    file = f"`{e.relpath}`" + (f", {_size(e.size)}" if e.size is not None else "") + \
        f" ({state})"
    used = ("used by", figure_links(e.figures))
    if e.state not in ("fresh", "stale"):
        return [("file", file), used, ("problem", escape(e.reason))]
    made = escape(_when(e.created)) if e.created else "—"
    if e.git_commit:
        made += f", commit `{escape(str(e.git_commit)[:10])}`" + \
            (" with uncommitted changes" if e.git_dirty == "true" else "")
    facts = [("file", file), used]
    if e.state == "stale":
        facts.append(("problem", escape(e.reason)))
    facts += [
        ("dimensions", escape(", ".join(f"{k} {v}" for k, v in e.dims.items()) or "none")),
        ("realizations", str(e.realizations) if e.realizations is not None else
         "none (one deterministic calculation)"),
        ("seed", str(e.seed) if e.seed is not None else "none"),
        ("created", made),
        ("compute time", _duration(e.compute_seconds) if e.compute_seconds is not None else
         "not recorded"),
    ]
    return facts


def _first_variable(e: Entry) -> str | None:
    names = [v.name for v in e.variables if not v.coordinate and v.dims]
    plain = [n for n in names if not n.startswith("fp_")]
    return (plain or names or [None])[0]


def entry_markdown(e: Entry) -> str:
    """One dataset: its name and description, a table of facts (file, dimensions,
    realizations, seed, created, compute time, figures), its variables and parameters, how to
    open it with plain xarray and the commands that recompute and check it."""
    facts = _facts(e)
    # a heading in a cell's output is a rubric with an anchor (data.html#ch2-traces)
    lines = [f"### `{e.name}`", "", escape(e.description), ""]
    # the first fact (the file) is the header row: a table without an empty header band
    lines += [f"| {k} | {v} |" for k, v in facts[:1]] + ["|---|---|"]
    lines += [f"| {k} | {v} |" for k, v in facts[1:]]
    for part in (variables_markdown(e), parameters_markdown(e)):
        if part:
            lines += ["", part]
    var = _first_variable(e)
    opened = ["import xarray as xr",
              f'ds = xr.open_dataset("{e.relpath}",',
              '                     engine="h5netcdf")',
              f'ds["{var}"]' if var else "ds"]
    verify = "" if e.profile == "thesis" else f" --profile {e.profile}"
    lines += ["", "```python", *opened, "```", "", "```bash",
              "# compute it if the file is missing or stale (--recompute: in any case)",
              f"granwave compute {e.name} --profile {e.profile}",
              "# recompute a few realizations from their seeds and compare with the file",
              f"granwave verify {e.name}{verify}", "```"]
    return "\n".join(lines)


def chapter_markdown(found: list[Entry], chapter: int) -> str:
    """The entries of ``found`` (:func:`entries`) that belong to ``chapter``
    (:func:`entry_markdown`), separated by rules."""
    mine = [e for e in found if e.chapter == chapter]
    if not mine:
        raise ValueError(f"chapter must be one with datasets among the entries "
                         f"{sorted({e.chapter for e in found})}, got {chapter!r}")
    return "\n\n----\n\n".join(entry_markdown(e) for e in mine)


def summary_markdown(found: list[Entry]) -> str:
    """What the files of ``found`` have in common, counted: how many are present and fresh,
    their total size, the integrity checks, the provenance attributes every file carries, and
    how many declare CF conventions, record their compute time and describe every variable."""
    present = [e for e in found if e.state in ("fresh", "stale")]
    states = {s: sum(e.state == s for e in found) for s in ("fresh", "stale", "damaged",
                                                            "missing")}
    total = sum(e.size or 0 for e in found)
    common = sorted(set.intersection(*(set(e.attrs) for e in present))) if present else []
    n_vars = sum(len(e.variables) for e in present)
    n_bad = sum(len(e.undescribed) for e in present)
    cf = sum("Conventions" in e.attrs for e in present)
    timed = sum(e.compute_seconds is not None for e in present)
    filters = ", ".join(k for k, v in ENCODING.items() if v is True)
    counts = ", ".join(f"{n} {s}" for s, n in states.items() if n)
    return "\n".join([
        f"**{len(found)} datasets** ({counts}), {_size(total)} in all, written with the HDF5 "
        f"filters {escape(filters)} and the sha256 `{CHECKSUM_ATTR}`.",
        "",
        "Attributes every file carries: " + (", ".join(f"`{k}`" for k in common) or "none")
        + ".",
        "",
        f"CF conventions (`Conventions`, `title`, `source`, `references`) declared by {cf} of "
        f"{len(present)} files; compute time (`compute_seconds`) recorded in {timed} of "
        f"{len(present)}; {n_vars - n_bad} of {n_vars} variables and coordinates carry a "
        f"long name and units (the others are marked {UNDESCRIBED}).",
    ])
