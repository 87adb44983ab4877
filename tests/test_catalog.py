"""The data catalogue (granwave_core.catalog, the page "The data") and the API reference page
(book/api.md): entries read from the committed thesis files, missing and damaged files reported
rather than raised, escaped table cells, and every public function of the physics core citing
the thesis equation, section, figure or table it implements and shown on the API page.
"""

from __future__ import annotations

import importlib
import inspect
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from granwave_core import catalog, datasets
from granwave_core.datasets import DatasetSpec
from granwave_core.store import atomic_write_netcdf

ROOT = Path(__file__).resolve().parents[1]
API_PAGE = ROOT / "book" / "api.md"


# ------------------------------------------------------------------------------------------
# the committed thesis files

@pytest.fixture(scope="module")
def thesis_entries():
    return catalog.entries("thesis")


def _plain(path: Path) -> xr.Dataset:
    """The file opened with plain xarray (no granwave checks): what a reader of the page does."""
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()


def test_every_thesis_spec_has_an_entry_read_from_its_file(thesis_entries):
    expected = [s.name for s in datasets.specs() if "thesis" in s.profiles]
    assert [e.name for e in thesis_entries] == expected
    for e in thesis_entries:
        spec = datasets.get_spec(e.name)
        if not spec.committed and e.state == "missing":
            continue
        assert e.state in ("fresh", "stale"), f"{e.name}: {e.state}: {e.reason}"
        plain = _plain(e.path)
        assert e.size == e.path.stat().st_size
        assert e.dims == {str(k): int(v) for k, v in plain.sizes.items()}
        stored = plain.attrs.get("realizations")
        assert e.realizations == (None if str(stored) == "none" else int(stored)), e.name
        assert e.seed == (None if str(plain.attrs["seed"]) == "none" else int(plain.attrs["seed"]))
        assert {v.name for v in e.variables} == {str(n) for n in plain.variables}
        # every variable is either described or reported, never silently dropped
        assert set(e.undescribed) == {v.name for v in e.variables if not v.described}


def test_entries_render_without_crashing_and_show_the_file_numbers(thesis_entries):
    for ch in sorted({e.chapter for e in thesis_entries}):
        text = catalog.chapter_markdown(thesis_entries, ch)
        for e in (x for x in thesis_entries if x.chapter == ch):
            assert f"### `{e.name}`" in text
            assert e.relpath in text
            if e.realizations is not None:
                assert f"| realizations | {e.realizations} |" in text
    with pytest.raises(ValueError, match="one with datasets"):
        catalog.chapter_markdown(thesis_entries, 99)


# ------------------------------------------------------------------------------------------
# toy datasets: missing, damaged, undescribed

TOY_VARIABLES = {"a": {"long_name": "declared long name", "units": "t0", "symbol": r"\omega_j",
                       "reference": "Eq 2.20"}}


def _toy_spec(**changes) -> DatasetSpec:
    spec = dict(name="toy_catalog", chapter=2, description="a toy | with <b>markup</b>",
                model_version="t1", profiles={"quick": {"seed": 3, "n": 4},
                                              "thesis": {"seed": 3, "n": 8}},
                reduce=lambda params, results: xr.Dataset(), figures=("Fig 2.5", "Sect 9.1"),
                variables=TOY_VARIABLES,
                parameters={"seed": datasets.Param("root seed", "int", lo=0),
                            "n": datasets.Param("chain length N", "int", lo=2, hi=64)})
    return DatasetSpec(**{**spec, **changes})


def _write_toy(spec: DatasetSpec, root: Path) -> Path:
    ds = xr.Dataset({"a": ("x", np.arange(3.0)), "b": ("x", np.ones(3))},
                    coords={"x": [10, 20, 30]})
    ds["b"].attrs.update(long_name="from | the <file>", units="d0")  # file wins over spec
    ds["a"].attrs.update(units="m0")
    ds.attrs.update(key=spec.key("thesis"), realizations=4, seed=3, created="2026-01-02T03:04:05"
                    "+00:00", git_commit="0123456789abcdef", git_dirty="false",
                    compute_seconds=125.0)
    path = datasets.data_path(spec.name, "thesis", root)
    atomic_write_netcdf(ds, path)
    return path


def test_a_missing_file_is_reported_not_raised(tmp_path):
    spec = _toy_spec()
    with datasets.registered(spec):
        e = catalog.entry(spec.name, "thesis", root=tmp_path)
        text = catalog.entry_markdown(e)
    assert e.state == "missing" and e.size is None and e.realizations is None
    assert "missing" in text and str(e.path) in e.reason
    assert [v.name for v in e.variables] == ["a"]   # what the spec declares


def test_a_damaged_file_is_reported_not_raised(tmp_path):
    spec = _toy_spec()
    with datasets.registered(spec):
        path = datasets.data_path(spec.name, "thesis", tmp_path)
        path.parent.mkdir(parents=True)
        path.write_bytes(b"not an HDF5 file")
        e = catalog.entry(spec.name, "thesis", root=tmp_path)
        text = catalog.entry_markdown(e)
    assert e.state == "damaged" and e.size == 16 and e.reason
    assert "(damaged)" in text and "| problem |" in text


def test_undescribed_variables_are_reported_not_crashed(tmp_path):
    """Metadata may be missing (the spec's ``variables`` are being filled): the entry lists the
    variables without long_name or units as undescribed instead of failing."""
    spec = _toy_spec()
    with datasets.registered(spec):
        _write_toy(spec, tmp_path)
        e = catalog.entry(spec.name, "thesis", root=tmp_path)
        text = catalog.entry_markdown(e)
    assert e.state == "fresh" and e.realizations == 4 and e.seed == 3
    assert e.undescribed == ["x"]          # coordinates first; a and b are described
    var = {v.name: v for v in e.variables}
    assert var["a"].long_name == "declared long name"   # from spec.variables
    assert var["a"].units == "m0"                       # the file's attribute wins
    assert var["b"].long_name == "from | the <file>"
    assert "1 undescribed" in text and catalog.UNDESCRIBED in text
    assert "2.1 min" in text and "2026-01-02 03:04 UTC" in text and "0123456789" in text
    assert r"$\omega_j$" in text            # a TeX symbol as math
    assert "| `seed` | root seed | 3 | an integer &gt;= 0 |" in text   # same in both profiles
    assert r"| `n` | chain length N | quick: 4<br>thesis: 8 | an integer in \[2, 64\] |" in text


def test_every_cell_is_escaped(tmp_path):
    assert catalog.escape("a|b<c>&d") == r"a\|b&lt;c&gt;&amp;d"
    assert catalog.escape("x*y_z [l] $m$ `c`\nnext") == r"x\*y\_z \[l\] \$m\$ \`c\` next"
    assert catalog.escape("see packing.py, 0.9.") == r"see packing\.py, 0\.9."  # no web link
    spec = _toy_spec()
    with datasets.registered(spec):
        _write_toy(spec, tmp_path)
        text = catalog.entry_markdown(catalog.entry(spec.name, "thesis", root=tmp_path))
    assert "<b>" not in text and "<file>" not in text
    row = next(line for line in text.splitlines() if line.startswith("| `b`"))
    assert len(re.findall(r"(?<!\\)\|", row)) == 6      # 5 columns: the cell's | is escaped
    assert r"from \| the &lt;file&gt;" in row


def test_symbols_and_figure_links():
    assert catalog.symbol_markdown(r"\langle u \rangle") == r"$\langle u \rangle$"
    assert catalog.symbol_markdown("$a|b$") == r"$a\vert b$"
    assert catalog.symbol_markdown("t") == "$t$"
    assert catalog.symbol_markdown("ξ") == "ξ"
    assert catalog.symbol_markdown("") == "—"
    links = catalog.figure_links(("Fig 2.5", "Sect 9.1"))
    assert '<a href="ch2.html' in links and r">Fig 2\.5</a>" in links
    assert links.endswith(r", Sect 9\.1")                 # no chapter page: plain text
    assert catalog.figure_links(()) == "—"


# ------------------------------------------------------------------------------------------
# the API reference: every public function of the core cites the thesis and is on the page

CORE_MODULES = (
    "granwave_core.chain.masses", "granwave_core.chain.contacts", "granwave_core.chain.modes",
    "granwave_core.chain.integrate", "granwave_core.chain.picking",
    "granwave_core.chain.spectral", "granwave_core.chain.energy", "granwave_core.chain.master",
    "granwave_core.disks.packing", "granwave_core.disks.dynmat", "granwave_core.disks.spectral",
    "granwave_core.disks.waves", "granwave_core.disks.lattice", "granwave_core.stats",
)

#: An equation, section, figure, table or appendix of the thesis ("Eq 2.31", "Eqs. 3.26-3.41",
#: "Sect. 4.2", "Fig 2.9(b)", "Table 4.1", "App. D", "(2.31)"), or a literature reference
#: (a section of a book, Rev. Mod. Phys.).
MARKER = re.compile(r"\b(?:Eqs?|Sects?|Sections?|Figs?|Figures?|Tables?|App|Appendix)\.?\s*\(?"
                    r"[0-9A-D]|\(\d+\.\d+\)|\bRMP\b|Rev\. Mod\. Phys\.")

#: Pure helpers: no equation of their own (keep this list as small as possible).
PURE_HELPERS = {
    # a table of cos / sin values on a time grid: arithmetic behind Eq 2.31, not an equation
    "granwave_core.chain.modes.cos_sin_table",
    # sqrt(sum se_i^2), the error of a sum of independent estimates
    "granwave_core.stats.combined_se",
}

#: Public functions whose docstring still lacks its reference, in files this change does not
#: edit. The test fails once one of them gains a reference, so the list can only shrink.
MISSING_REFERENCE = {
    "granwave_core.chain.masses.truncated_normal_moments",   # Table 2.2 / App. C
    "granwave_core.disks.spectral.vdos_dense",               # the vDOS of Fig 4.1
    "granwave_core.disks.spectral.binned_vdos",              # the vDOS of Fig 4.1
}

#: Functions the API page leaves out (``:exclude-members:``) because their docstrings are not
#: valid reST (``|U|`` outside a literal is read as a substitution): a warning, hence an error,
#: of the -W build. None now; an entry here must fail the test below once it is fixed, so that
#: it goes back on the page.
NOT_RENDERED: set[str] = set()


def _is_function(obj) -> bool:
    return inspect.isfunction(obj) or hasattr(obj, "py_func")   # numba dispatchers too


def public_functions(module: str) -> dict[str, object]:
    """``"module.name" -> function`` for the functions in ``__all__`` of ``module`` (its own
    public functions if it has no ``__all__``)."""
    mod = importlib.import_module(module)
    names = getattr(mod, "__all__", None)
    if names is None:
        names = [n for n, o in vars(mod).items()
                 if not n.startswith("_") and getattr(o, "__module__", None) == module]
    return {f"{module}.{n}": getattr(mod, n) for n in names if _is_function(getattr(mod, n))}


def _all_core_functions() -> dict[str, object]:
    out: dict[str, object] = {}
    for m in CORE_MODULES:
        out.update(public_functions(m))
    return out


def test_the_marker_pattern_accepts_references_and_rejects_shapes():
    for text in ("Eq 2.31", "Eqs. 3.26-3.41", "Sect. 4.2", "Fig 2.9(b)", "Figs 4.2-4.5",
                 "Table 4.1", "App. D", "Appendix C", "(2.31)", "Weisse et al., RMP 78"):
        assert MARKER.search(text), text
    for text in ("shape (N, 2)", "Apply the (1 - y1) factor", "Equal to 3", "a table of 3",
                 "section of the chain"):
        assert not MARKER.search(text), text


def test_every_core_function_cites_the_thesis():
    functions = _all_core_functions()
    assert len(functions) > 80
    lacking = {k for k, f in functions.items() if not MARKER.search(inspect.getdoc(f) or "")}
    for name in PURE_HELPERS | MISSING_REFERENCE:
        assert name in functions, f"{name} is not a public core function (remove it)"
    assert not lacking - PURE_HELPERS - MISSING_REFERENCE, \
        f"docstrings without an equation, section, figure or table: {sorted(lacking)}"
    fixed = MISSING_REFERENCE - lacking
    assert not fixed, f"{sorted(fixed)} now cite the thesis: remove them from MISSING_REFERENCE"


def _directives(text: str):
    """(directive, target, {option: value}) of every autodoc directive of the page."""
    out = []
    for m in re.finditer(r"^\.\. (auto\w+):: (\S+)\n((?:   :[\w-]+:.*\n)*)", text, re.M):
        opts = dict(re.findall(r"^   :([\w-]+):[ \t]*(.*)$", m.group(3), re.M))
        out.append((m.group(1), m.group(2), opts))
    return out


def test_the_api_page_shows_every_core_function_and_the_entry_points():
    directives = _directives(API_PAGE.read_text())
    shown, excluded = set(), set()
    for kind, target, opts in directives:
        if kind == "automodule" and "members" in opts:
            skip = {f"{target}.{n.strip()}" for n in opts.get("exclude-members", "").split(",")
                    if n.strip()}
            functions = set(public_functions(target))
            excluded |= skip & functions          # (other names: fields of a NamedTuple)
            shown |= functions - skip
        elif kind == "autofunction":
            shown.add(target)
    missing = set(_all_core_functions()) - shown - NOT_RENDERED
    assert not missing, f"public core functions not on book/api.md: {sorted(missing)}"
    assert excluded == NOT_RENDERED
    targets = {t for _, t, _ in directives}
    for name in ("granwave_core.datasets.get", "granwave_core.datasets.fetch",
                 "granwave_core.datasets.verify", "granwave_core.datasets.DatasetSpec",
                 "granwave_core.datasets.Param", "granwave_core.claims.ClaimResult",
                 "granwave_core.ensemble.Run", "granwave_core.ensemble.run_blocks",
                 "granwave_core.chain", "granwave_core.disks"):
        assert name in targets, f"{name} is not on book/api.md"


def test_the_functions_left_off_the_api_page_are_still_broken():
    functions = _all_core_functions()
    substitution = re.compile(r"(?<![`\w])\|[^|`\s][^|`]*\|(?![`\w])")
    for name in NOT_RENDERED:
        doc = re.sub(r"``.*?``", "", inspect.getdoc(functions[name]) or "", flags=re.S)
        assert substitution.search(doc), \
            f"{name}: its docstring is valid now; remove it from NOT_RENDERED and from the " \
            ":exclude-members: of book/api.md"
