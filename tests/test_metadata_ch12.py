"""Self-description of the Chapter 1 and 2 datasets (issue 13): every stored variable and
coordinate has CF metadata, every settable parameter a valid Param that both profiles satisfy,
and each spec's ``check`` accepts the profiles and refuses a bad combination."""

from __future__ import annotations

import numbers

import pytest
import xarray as xr

from granwave_core import datasets
from granwave_core.chapters.ch1.data import SPECS as CH1
from granwave_core.chapters.ch2.data import SPECS as CH2
from granwave_core.datasets import PARAM_KINDS, PROFILES

SPECS = {s.name: s for s in CH1 + CH2}

#: Per spec with a ``check``: combinations whose single values are allowed but which the check
#: must refuse (applied to the thesis profile).
BAD = {
    "ch2_moments": [{"realizations": 100, "ensembles": [50, 500]}, {"xi": [0.5, 1.0]}],
    "ch2_traces": [{"trace_particles": [100]}, {"xi": [0.5, 1.0]}],
    "ch2_far_pairs": [{"realizations": 250}],                    # one block: no jackknife
    "ch2_traces_10000": [{"first": 300}],                        # not a multiple of 250
    "ch2_traces_100000": [{"first": 1500}, {"first": 20000, "realizations": 10000}],
    "ch2_peaks": [{"block_size": 500}],
    "ch2_spectral": [{"realizations": 100_000, "n": 1024}],      # ~1e7 chain solutions
    "ch2_spectral_2000": [{"block_size": 2000}],
    "ch2_hertz": [{"dt": 1e-5, "t_max": 4096.0},                  # 4e8 steps per run
                  {"dt": 1e-5, "t_max": 1024.0, "v0_scan": [0.01] * 64}],  # 2e10 steps in all
}


def _satisfies(param, value) -> bool:
    """Whether a Python value is allowed by ``param`` (kind, bounds, choices, length)."""
    def number(x):
        if isinstance(x, bool) or not isinstance(x, numbers.Real):
            return False
        if param.kind in ("int", "ints") and not isinstance(x, numbers.Integral):
            return False
        return (param.lo is None or x >= param.lo) and (param.hi is None or x <= param.hi)

    if param.kind in ("ints", "floats"):
        ok = isinstance(value, (list, tuple)) and len(value) > 0 \
            and all(number(x) for x in value) \
            and (param.min_len is None or len(value) >= param.min_len) \
            and (param.max_len is None or len(value) <= param.max_len)
    elif param.kind == "strs":
        return isinstance(value, (list, tuple)) and len(value) > 0 \
            and all(isinstance(x, str) and (not param.choices or x in param.choices)
                    for x in value) \
            and (param.min_len is None or len(value) >= param.min_len) \
            and (param.max_len is None or len(value) <= param.max_len)
    elif param.kind == "bool":
        ok = isinstance(value, bool)
    elif param.kind == "str":
        ok = isinstance(value, str)
    else:
        ok = number(value)
    return ok and (not param.choices or value in param.choices)


def test_local_checker_refuses():
    """The checker used below is not vacuous."""
    p = datasets.Param("x", "ints", lo=1, hi=10, min_len=1, max_len=2)
    assert _satisfies(p, [1, 10])
    assert not any(_satisfies(p, v) for v in ([0], [1, 2, 3], [], [1.5], 3, [True]))
    assert not _satisfies(datasets.Param("x", "float", lo=0.0), -1.0)


@pytest.mark.parametrize("name", sorted(SPECS))
def test_variables_cover_committed_file(name):
    spec = SPECS[name]
    with xr.open_dataset(datasets.data_path(name, "thesis")) as ds:
        stored = set(map(str, ds.data_vars)) | set(map(str, ds.coords))
    described = set(spec.variables)
    assert stored - described == set(), f"{name}: variables without metadata"
    assert described - stored == set(), f"{name}: metadata for variables the file lacks"
    for var, meta in spec.variables.items():
        assert set(meta) <= {"long_name", "units", "symbol", "reference"}, (name, var)
        for key in ("long_name", "units", "reference"):
            assert isinstance(meta.get(key), str) and meta[key].strip(), (name, var, key)


@pytest.mark.parametrize("name", sorted(SPECS))
def test_parameters_valid_in_both_profiles(name):
    spec = SPECS[name]
    assert spec.parameters, f"{name} declares no settable parameter"
    for profile in PROFILES:
        params = spec.params(profile)
        for key, param in spec.parameters.items():
            assert param.kind in PARAM_KINDS, (name, key, param.kind)
            assert param.meaning.strip() and param.units.strip(), (name, key)
            assert key in params, f"{name}: {key!r} is not a parameter of {profile!r}"
            assert _satisfies(param, params[key]), (name, profile, key, params[key])
        if spec.check is not None:
            spec.check(params)
        # the engine's parser accepts the profile's own values and changes nothing
        same = {key: params[key] for key in spec.parameters}
        assert datasets.check_params(spec, same, profile) == params


@pytest.mark.parametrize("name", sorted(SPECS))
def test_check_refuses_bad_combination(name):
    spec = SPECS[name]
    if spec.check is None:
        assert name not in BAD
        return
    assert name in BAD, f"{name} has a check but no bad combination to test it"
    params = spec.params("thesis")
    for bad in BAD[name]:
        for key, value in bad.items():  # each value alone is allowed ...
            assert _satisfies(spec.parameters[key], value), (name, key, value)
        with pytest.raises(ValueError):  # ... the combination is not
            spec.check({**params, **bad})
        with pytest.raises(ValueError):
            datasets.check_params(spec, bad, "thesis")
