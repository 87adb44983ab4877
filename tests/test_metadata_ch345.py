"""Self-description of the Chapter 3-5 datasets (issue 13): CF metadata of every stored variable
and the parameters a user may set, checked against the committed thesis files and both
profiles."""

from __future__ import annotations

import pytest
import xarray as xr

from granwave_core import datasets
from granwave_core.provenance import canonical_json

SPECS = [s for s in datasets.specs() if s.chapter in (3, 4, 5)]
NAMES = [s.name for s in SPECS]

#: Per dataset, overrides whose single values are each allowed by their Param but whose
#: combination ``spec.check`` must refuse.
BAD = {
    "ch3_impulse": {"realizations": 500, "block_size": 30},      # 16.7 blocks
    "ch3_residual": {"xi": [0.0, 0.1]},                           # one xi > 0: no power law
    "ch3_centre": {"n": 2048},                                    # no centre particle
    "ch3_standing": {"realizations": 100, "block_size": 100},     # one block: no jackknife
    "ch3_master": {"realizations": 10, "block_size": 3},
    "ch3_standing_single": {"xi": [0.35, 0.0]},                   # coordinate not increasing
    "ch4_vdos": {"n": 2047},                                      # no 50:50 mixture
    "ch4_modes": {"rhos": [1.0, 0.4]},
    "ch4_waves": {"n_ks": list(range(2, 100))},                   # k d0 > pi at N = 32768
    "ch4_vaf_check": {"mode": "RT", "rho": 0.0},                  # no rotational wave
    "ch5_fronts": {"trace_particles": [100, 600]},                # beyond N = 512
    "ch5_photo_sim": {"n": 16, "n_long": 16},                     # not continued
}


def _allowed(param: datasets.Param, value) -> bool:
    """``value`` (a Python value of the param's kind) satisfies the single-value rules."""
    kind = param.kind
    if kind in ("ints", "floats"):
        if not isinstance(value, list) or not value:
            return False
        if (param.min_len and len(value) < param.min_len) or \
                (param.max_len and len(value) > param.max_len):
            return False
        items, kind = value, kind[:-1]
    else:
        items = [value]
    types = {"int": int, "float": (int, float), "bool": bool, "str": str}[kind]
    for x in items:
        if not isinstance(x, types) or (kind != "bool" and isinstance(x, bool)):
            return False
        if kind in ("int", "float") and ((param.lo is not None and x < param.lo)
                                         or (param.hi is not None and x > param.hi)):
            return False
    return not param.choices or value in param.choices


def test_every_spec_of_chapters_3_to_5_is_covered():
    assert set(NAMES) == set(BAD)


@pytest.mark.parametrize("name", NAMES)
def test_variables_describe_exactly_the_committed_file(name):
    spec = datasets.get_spec(name)
    with xr.open_dataset(datasets.data_path(name, "thesis")) as ds:
        stored = {str(v) for v in ds.variables}  # data variables and coordinates
    assert sorted(stored - set(spec.variables)) == [], "variables without metadata"
    assert sorted(set(spec.variables) - stored) == [], "metadata for variables the file lacks"
    for var, meta in spec.variables.items():
        assert set(meta) <= {"long_name", "units", "symbol", "reference", "component_units"}, var
        for key in ("long_name", "units", "reference"):
            assert isinstance(meta.get(key), str) and meta[key].strip(), (var, key)


@pytest.mark.parametrize("name", NAMES)
def test_parameters_hold_both_profiles(name):
    spec = datasets.get_spec(name)
    assert spec.parameters, "no settable parameters"
    for key, param in spec.parameters.items():
        assert param.kind in datasets.PARAM_KINDS, key
        assert param.meaning.strip(), key
        for profile in datasets.PROFILES:
            value = spec.params(profile)[key]
            assert _allowed(param, value), (key, profile, value, param.allowed())
    for profile in datasets.PROFILES:
        base = spec.params(profile)
        # each profile's values, given as overrides, parse back to that profile (same file)
        out = datasets.check_params(spec, {k: base[k] for k in spec.parameters}, profile)
        assert canonical_json(out) == canonical_json(base)
        spec.check(dict(base))


@pytest.mark.parametrize("name", NAMES)
def test_check_rejects_a_bad_combination(name):
    spec = datasets.get_spec(name)
    bad = BAD[name]
    for key, value in bad.items():
        assert _allowed(spec.parameters[key], value), (key, value)  # each value alone is fine
    params = {**spec.params("thesis"), **bad}
    with pytest.raises(ValueError, match=r"must .*got"):
        spec.check(params)
    with pytest.raises(ValueError):
        datasets.check_params(spec, bad, "thesis")
