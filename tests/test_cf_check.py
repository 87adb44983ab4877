"""The rule of the CF check (tests/cf_check.py, `make cf-check`) on synthetic findings: only
"units not recognized by UDUNITS" for the thesis's scaled units is allowed. Runs in the main
environment, without the compliance-checker installed."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import NamedTuple

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

import cf_check  # noqa: E402
from cf_check import Finding, allowed, parse_units  # noqa: E402

# Every units string of the committed datasets that is built from the vocabulary.
COMMITTED_UNITS = ["1", "t0", "1/t0", "Delta0", "m0 d0^2/t0^2", "m0", "m0 d0/t0^2", "d0", "d0/t0",
                   "1/d0", "m0 Delta0^2/t0^2", "m0/t0^2", "Delta0 t0", "Delta0 d0 t0", "Delta0/t0",
                   "d0/t0^2"]
BAD_UNITS = ["t00", "meter", "metr", "m", "s", "", " t0", "t0 ", "t0  d0", "1/1", "d0^0", "t0^-1",
             "t0//d0", "d0/t0/t0", "t0*d0", "T0", "m0^n (n = moment)",
             "x1: 1/t0, y1: 1, x2: 1, y2: t0"]


def udunits(var: str, units: str) -> Finding:
    return Finding("x.nc", var, "error", "§3.1 Units",
                   f'units for {var}, "{units}" are not recognized by UDUNITS')


class Result(NamedTuple):  # the fields of compliance_checker.base.Result that the script reads
    weight: int
    value: tuple
    name: str
    msgs: list
    children: list = []


def test_the_rule_is_importable_without_the_checker():
    assert "compliance_checker" not in sys.modules


@pytest.mark.parametrize("units", COMMITTED_UNITS)
def test_scaled_units_parse_and_their_udunits_finding_is_allowed(units):
    parse_units(units)
    assert allowed(udunits("v", units))


def test_parse_units_gives_the_exponents():
    assert parse_units("m0 d0^2/t0^2") == {"m0": 1, "d0": 2, "t0": -2}
    assert parse_units("1/t0") == {"t0": -1}
    assert parse_units("1") == {}


@pytest.mark.parametrize("units", BAD_UNITS)
def test_anything_else_is_rejected(units):
    with pytest.raises(ValueError, match=r"expected .* found"):
        parse_units(units)
    assert not allowed(udunits("v", units))
    assert not allowed(cf_check.vocabulary_findings("x.nc", {"v": units})[0])


def test_a_typo_fails():
    assert not allowed(udunits("tfft", "Delta0 t00"))
    # UDUNITS itself accepts "t00" (tonne^0): only the vocabulary pass sees it.
    (f,) = cf_check.vocabulary_findings("x.nc", {"time": "t0", "tfft": "t00", "xi": "1"})
    assert (f.variable, allowed(f)) == ("tfft", False)


def test_a_missing_long_name_fails():
    f = Finding("x.nc", "omega", "error", "§3.3 Standard Name",
                "Attribute long_name or/and standard_name is highly recommended for variable omega")
    assert not allowed(f)


def test_a_global_attribute_finding_fails():
    f = Finding("x.nc", "-", "warning", "§2.6 Attributes",
                "§2.6.2 global attribute history should exist and be a non-empty string")
    assert not allowed(f)


def test_other_findings_fail_even_with_scaled_units_in_them():
    for message in ["The coordinate variable 'time' must not have the _FillValue attribute.",
                    'units for v, "t0" are not recognized by UDUNITS (and more)',
                    "Coordinate variable 'time' should have standard_name='time', found: 'None'"]:
        assert not allowed(Finding("x.nc", "time", "error", "§", message))


def test_findings_from_results_counts_failed_errors_and_warnings_only():
    results = [
        Result(3, (2, 3), "§2.5.1", ["The coordinate variable 'k' must not have the _FillValue"]),
        Result(2, (0, 1), "§2.6", ["§2.6.2 global attribute title should exist"]),
        Result(1, (0, 1), "§2.7.1", ["a LOW ('info') finding is not counted"]),
        Result(3, (0, 0), "§2.7.1", ["/u: 'k' found in same group"]),  # a note on a pass
        Result(3, (1, 2), "§9", [], [Result(3, (0, 1), "child", ["units for u, \"s\" are ..."])]),
    ]
    got = cf_check.findings_from_results("x.nc", results, {"k", "u"},
                                         {"check_x": (RuntimeError("boom"), None)})
    assert [(f.variable, f.level, f.section) for f in got] == [
        ("k", "error", "§2.5.1"), ("-", "warning", "§2.6"), ("u", "error", "§9"),
        ("-", "error", "check_x")]
    assert not any(allowed(f) for f in got)


def test_check_file_combines_checker_and_vocabulary_findings():
    results = [Result(3, (0, 2), "§3.1 Units", ['units for u, "Delta0" are not recognized by '
                                                 'UDUNITS', 'units for w, "Delta00" are not '
                                                 'recognized by UDUNITS']),
               Result(3, (0, 1), "§3.1 Units", ['units for u, "Delta0" are not recognized by '
                                                 'UDUNITS'])]  # the same finding twice: one line
    got = cf_check.check_file("x.nc", results, {}, {"u": "Delta0", "w": "Delta00"}, {"u", "w"})
    assert [(f.variable, allowed(f)) for f in got] == [("u", True), ("w", False), ("w", False)]


def test_a_missing_path_exits_2_and_no_file_exits_1(tmp_path, capsys):
    assert cf_check.main([str(tmp_path / "nope.nc")]) == 2
    assert "found" in capsys.readouterr().err
    assert cf_check.main([str(tmp_path)]) == 1


@pytest.mark.parametrize("units, code", [("Delta0 t0", 0), ("Delta0 t00", 1)])
def test_main_exits_1_on_a_disallowed_finding_and_prints_it(tmp_path, monkeypatch, capsys,
                                                             units, code):
    (tmp_path / "a.nc").write_bytes(b"")
    results = [Result(3, (0, 1), "§3.1 Units",
                      [f'units for u, "{units}" are not recognized by UDUNITS'])]
    monkeypatch.setattr(cf_check, "run_checker", lambda path: (results, {}, {"u": units}, {"u"}))
    assert cf_check.main([str(tmp_path)]) == code
    out = capsys.readouterr().out
    assert (f"a.nc | u | units for u, \"{units}\"" in out) == bool(code)
    assert ("CF check passed" in out) == (not code)


def test_time_axis_finding_allowed_only_for_a_scaled_time():
    msg = "Coordinate variable 'time' should have standard_name='time', found: 'None'"
    f = cf_check.Finding("x.nc", "time", "error", "§5.1", msg)
    assert allowed(f, {"time": "t0"})
    assert not allowed(f, {"time": "d0"})  # not a time
    assert not allowed(f, {"time": "seconds"})
    assert not allowed(f)


def test_documented_deviation_is_narrow():
    msg = 'Coordinate variable "mode" must be strictly monotonic'
    assert allowed(cf_check.Finding("data/computed/thesis/ch3/ch3_standing.nc", "mode", "error",
                                    "§1.2", msg))
    assert not allowed(cf_check.Finding("data/computed/thesis/ch3/ch3_impulse.nc", "mode",
                                        "error", "§1.2", msg))
    assert not allowed(cf_check.Finding("data/computed/thesis/ch3/ch3_standing.nc", "bin",
                                        "error", "§1.2", msg.replace("mode", "bin")))
