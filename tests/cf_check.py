"""CF-conventions check of the committed datasets (issue 13) with the IOOS compliance-checker.

``make cf-check`` runs it from an environment of its own, ``.venv-cf`` (pins in
``constraints-cf.txt``); the checker bundles the CF standard-name table and needs no network::

    .venv-cf/bin/python tests/cf_check.py [PATH ...]

checks every ``*.nc`` under ``data/computed/thesis/`` (or under the PATHs given: files or
directories) against suite ``cf:1.10``, prints one line per disallowed finding (file, variable,
message) and a summary table, and exits 1 if there is any (2 on a path that does not exist).

The rule. A finding at the checker's error or warning level (HIGH and MEDIUM priority; LOW,
"info", is not counted) fails, with one deliberate exception: "units ... are not recognized by
UDUNITS" for a variable whose units are built from the thesis's scaled units (SCALED_UNITS), which
issue 13 asks for. UDUNITS reads t0, d0 and m0 as zeroth powers of tonne, day and metre, so it
also accepts typos such as "t00": the units attribute of every variable is therefore parsed here
too, and one outside the vocabulary fails. Everything down to :func:`check_file` is pure and
imports nothing from the checker, so ``tests/test_cf_check.py`` tests it in the main environment.
"""

from __future__ import annotations

import re
import sys
import time
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parent.parent
COMMITTED = ROOT / "data" / "computed" / "thesis"
SUITE = "cf:1.10"

# The scale of each scaled unit (thesis Sect 2.2.1 and App. B: mass m0, length Delta0 = the static
# overlap, time t0 = t_c; Chapter 4, Table 4.1: time t0 = sqrt(m/k_n), length d0).
SCALED_UNITS = {"t0": "time", "d0": "length (particle spacing, disk diameter)", "m0": "mass",
                "Delta0": "length (static overlap, displacement)"}
# The checker's priorities that count (compliance_checker.base.BaseCheck HIGH, MEDIUM).
LEVELS = {3: "error", 2: "warning"}
UDUNITS = re.compile(r'units for (\S+), "(.*)" are not recognized by UDUNITS')
_FACTOR = re.compile(r"(%s)(?:\^([1-9][0-9]*))?" % "|".join(SCALED_UNITS))


class Finding(NamedTuple):
    file: str
    variable: str  # "-" for a finding about the file or its global attributes
    level: str
    section: str
    message: str

    def line(self) -> str:
        return f"{self.file} | {self.variable} | {self.message} ({self.level}, {self.section})"


def parse_units(units: str) -> dict[str, int]:
    """Exponents of the scaled units in ``units``, e.g. ``"m0 d0^2/t0^2"`` -> ``{"m0": 1, "d0": 2,
    "t0": -2}``; ``"1"`` -> ``{}``. Grammar: ``"1"``, or ``NUM`` or ``NUM/DEN`` where ``NUM`` is
    ``"1"`` or a product and ``DEN`` a product of factors ``U`` or ``U^n`` (U in SCALED_UNITS, n a
    positive integer) separated by single spaces. Anything else raises ValueError."""
    parts = units.split("/")
    if len(parts) > 2 or not all(parts):
        raise ValueError(f"expected units '1', 'A B' or 'A/B' built from "
                         f"{', '.join(SCALED_UNITS)}, found {units!r}")
    exponents: dict[str, int] = {}
    for sign, part in zip((1, -1), parts):
        if part == "1" and sign == 1:
            continue
        for factor in part.split(" "):
            m = _FACTOR.fullmatch(factor)
            if m is None:
                raise ValueError(f"expected a factor U or U^n with U in "
                                 f"{', '.join(SCALED_UNITS)}, found {factor!r} in {units!r}")
            exponents[m[1]] = exponents.get(m[1], 0) + sign * int(m[2] or 1)
    return exponents


def is_scaled(units: str) -> bool:
    """Whether ``units`` parses with :func:`parse_units`."""
    try:
        parse_units(units)
    except ValueError:
        return False
    return True


#: A coordinate named ``time`` is taken by the checker as a CF time axis (standard_name
#: "time", units "<unit> since <epoch>"); ours is in the scaled unit t0, the same deviation.
TIME_AXIS = re.compile(r"Coordinate variable '(\w+)' should have standard_name='time', "
                       r"found: 'None'")

#: Documented deviations of single files: (file name, variable, message start) -> why.
DEVIATIONS = {
    ("ch3_standing.nc", "mode", 'Coordinate variable "mode" must be strictly monotonic'):
        "the mode axis lists the resolved modes 2, 6, ..., 126 and then the featured mode 85 "
        "(Figs 3.13, 3.18), an order the analysis indexes by position; sorting it means "
        "recomputing the dataset",
}


def allowed(finding: Finding, units: dict | None = None) -> bool:
    """The deliberate deviations: UDUNITS does not know the units and they are scaled units; a
    coordinate ``time`` whose units are scaled (``units``: variable -> units) is not a CF time
    axis; and the single-file :data:`DEVIATIONS`."""
    m = UDUNITS.fullmatch(finding.message)
    if m is not None:
        return is_scaled(m[2])
    m = TIME_AXIS.fullmatch(finding.message)
    if m is not None:
        return units is not None and m[1] in units and is_scaled(units[m[1]]) \
            and "t0" in parse_units(units[m[1]])
    return any(Path(finding.file).name == f and finding.variable == v
               and finding.message.startswith(msg) for f, v, msg in DEVIATIONS)


def variable_of(message: str, variables) -> str:
    """The variable a message is about: the first quoted word, word after "for " or "variable ",
    or other word of the message that names one of ``variables``; "-" if none does."""
    words = (re.findall(r"['\"](\w+)['\"]", message)
             + re.findall(r"\b(?:for|variable) (\w+)", message) + re.findall(r"\w+", message))
    return next((w for w in words if w in variables), "-")


def findings_from_results(file: str, results, variables, errors=None) -> list[Finding]:
    """Findings at the counted LEVELS in the checker's grouped results (objects with ``weight``,
    ``value`` = (score, out of), ``name``, ``msgs``, ``children``): the messages of each result
    that scored below its maximum, as in the checker's own report (some checks attach notes to a
    passing result), plus one per check that raised (``errors``: name -> (exception, traceback))."""
    out = []

    def walk(nodes, section=None):
        for r in nodes:
            name = section or (r.name if isinstance(r.name, str) else " ".join(r.name))
            if r.weight in LEVELS and r.value[0] < r.value[1]:
                out.extend(Finding(file, variable_of(m, variables), LEVELS[r.weight], name, m)
                           for m in r.msgs)
            walk(r.children or (), name)

    walk(results)
    out.extend(Finding(file, "-", "error", check, f"the checker raised {exc!r}")
               for check, (exc, _tb) in (errors or {}).items())
    return out


def vocabulary_findings(file: str, units: dict[str, str]) -> list[Finding]:
    """One finding per variable whose units attribute (``units``: variable -> units) is not built
    from SCALED_UNITS (UDUNITS accepts some such typos, e.g. "t00", so the checker cannot)."""
    out = []
    for var, u in sorted(units.items()):
        try:
            parse_units(u)
        except ValueError as e:
            out.append(Finding(file, var, "error", "scaled units", str(e)))
    return out


def check_file(file: str, results, errors, units: dict[str, str], variables) -> list[Finding]:
    """All distinct findings of one file, sorted: the checker's and the vocabulary's."""
    return sorted(set(findings_from_results(file, results, variables, errors)
                      + vocabulary_findings(file, units)))


def run_checker(path: Path):
    """(grouped results, errors, units of each variable, variable names) of SUITE on ``path``."""
    from compliance_checker.suite import CheckSuite

    CheckSuite.load_all_available_checkers()
    suite = CheckSuite()
    ds = suite.load_dataset(str(path))
    try:
        units = {name: str(v.units) for name, v in ds.variables.items() if "units" in v.ncattrs()}
        names = set(ds.variables)
        (results, errors), = suite.run_all(ds, [SUITE], skip_checks=[]).values()
    finally:
        ds.close()
    return results, errors, units, names


def files(paths: list[str]) -> list[Path]:
    """Every netCDF file under ``paths`` (files or directories); default: the committed data."""
    out = []
    for p in map(Path, paths or [COMMITTED]):
        if not p.exists():
            raise FileNotFoundError(f"expected an existing file or directory, found {str(p)!r}")
        out.extend(sorted(p.rglob("*.nc")) if p.is_dir() else [p])
    return out


def main(argv: list[str]) -> int:
    try:
        paths = files(argv)
    except FileNotFoundError as e:
        print(f"cf_check: {e}", file=sys.stderr)
        return 2
    if not paths:
        print(f"cf_check: no *.nc files under {argv or [str(COMMITTED)]}", file=sys.stderr)
        return 1
    start = time.monotonic()
    rows, bad = [], []
    for path in paths:
        full = path.resolve()
        name = str(full.relative_to(ROOT)) if full.is_relative_to(ROOT) else str(path)
        units: dict = {}
        try:
            results, errors, units, variables = run_checker(full)
            found = check_file(name, results, errors, units, variables)
        except Exception as e:  # an unreadable file is a finding, not a crash of the whole check
            found = [Finding(name, "-", "error", "read", f"cannot be checked: {e!r}")]
        rejected = [f for f in found if not allowed(f, units)]
        bad.extend(rejected)
        rows.append((name, len(found), len(found) - len(rejected), len(rejected)))
    for f in bad:
        print(f.line())
    width = max(len(r[0]) for r in rows)
    print(f"\n{'file':<{width}}  findings  allowed (scaled units)  disallowed")
    for name, n, ok, no in rows:
        print(f"{name:<{width}}  {n:>8}  {ok:>21}  {no:>10}")
    print(f"{len(rows)} files checked against {SUITE} in {time.monotonic() - start:.1f} s: "
          f"{len(bad)} disallowed finding(s)" + ("" if bad else ", CF check passed"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
