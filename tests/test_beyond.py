"""The "Beyond the thesis" page (book/beyond.md): its committed custom datasets exist, are fresh
and have the parameters the page states; the commands the page shows remake them; and the
page's numbers are the chapters' analysis of those files (recomputed here independently)."""

from __future__ import annotations

import json
import shlex
from pathlib import Path

import jupytext
import matplotlib
import numpy as np
import pytest

from granwave_core import datasets
from granwave_core.chain import front_width
from granwave_core.chapters.ch2 import analysis as A2
from granwave_core.chapters.ch5 import analysis as A5
from granwave_core.stats import jackknife_se

matplotlib.use("Agg")
PAGE = Path(__file__).resolve().parent.parent / "book" / "beyond.md"


@pytest.fixture(scope="module")
def page():
    """The namespace of the page's first code cell: its parameters, loaders and shared
    functions, with the custom files loaded (IPython magics left out)."""
    cell = next(c for c in jupytext.read(PAGE).cells if c.cell_type == "code")
    source = "\n".join(line for line in cell.source.splitlines()
                       if not line.lstrip().startswith("%"))
    ns: dict = {}
    exec(compile(source, str(PAGE), "exec"), ns)
    return ns


def _requested(page):
    """(name, overrides) of every custom dataset the page loads."""
    return ([("ch5_fronts", p) for p in page["CH5"].values()]
            + [("ch5_fronts", page["CH5_DT"]), ("ch2_traces", page["CH2"])])


def test_custom_files_exist_fresh_with_the_pages_parameters(page):
    found = {cf.path: cf for cf in datasets.custom_files()}
    for name, overrides in _requested(page):
        path = datasets.data_path(name, "thesis", params=overrides)
        assert path.parent.parent.name == datasets.CUSTOM, path
        assert path in found, f"missing custom file {path}"
        cf = found[path]
        assert cf.state == "fresh", (path, cf.state)
        full = datasets.check_params(datasets.get_spec(name), overrides, "thesis")
        assert cf.params == full
        for key, value in overrides.items():
            assert cf.params[key] == value, (path, key)


def test_shown_commands_remake_exactly_these_files(page):
    """The command the page shows (from each file's history) names the base profile and
    --set options whose parameters are the file's and whose path is the file."""
    for label, ds in page["CUSTOM"].items():
        words = shlex.split(page["command"](ds))
        assert words[:2] == ["granwave", "compute"], words
        name = words[2]
        profile = words[words.index("--profile") + 1]
        sets = dict(datasets.parse_setting(words[k + 1])
                    for k, w in enumerate(words) if w == "--set")
        params = datasets.check_params(datasets.get_spec(name), sets, profile)
        assert params == json.loads(ds.attrs["params"]), label
        assert datasets.data_path(name, profile, params=sets).name == \
            f"{name}-{ds.attrs['key']}.nc"
        assert float(ds.attrs["compute_seconds"]) > 0


def test_a_missing_file_stops_the_page_naming_the_command(page, tmp_path, monkeypatch):
    monkeypatch.setenv("GRANWAVE_DATA", str(tmp_path))
    with pytest.raises(RuntimeError, match="granwave compute ch5_fronts --profile thesis "
                                           "--set block_size=1 .*--set n=1024"):
        page["load"]("ch5_fronts", page["CH5"][1024])
    assert not any(tmp_path.rglob("*.nc"))


def test_page_exponent_is_the_chapters_at_the_fixed_window(page):
    fr = page["FR"][512]
    q, _, se, syst = page["exponent"](fr, 1)
    q_c, se_c, syst_c = A5.width_exponent(fr)
    np.testing.assert_allclose(q.values, q_c.values, rtol=0, atol=1e-14)
    np.testing.assert_allclose(se.values, se_c.values, rtol=0, atol=1e-14)
    np.testing.assert_allclose(syst.values, syst_c.values, rtol=0, atol=1e-14)


def _naive_exponent(fr, case, lo, hi, markers="markers", block=None):
    """Slope of log W against log i over lo..hi straight from the stored markers (Eq 5.16)."""
    m = fr[markers].sel(case=case, rule="interp")
    if block is not None:
        m = m.sel(block=block)
    w = front_width(m.sel(marker="peak").values, m.sel(marker="50%L").values)
    i = fr["particle"].values.astype(float)
    ok = (i >= lo) & (i <= hi) & np.isfinite(w) & (w > 0)
    return np.polyfit(np.log(i[ok]), np.log(w[ok]), 1)[0]


def test_grown_window_exponent_and_its_se_recomputed_from_the_markers(page):
    n = max(page["NS"])
    fr = page["FR"][n]
    q, _, se, _ = page["GROWN"][n]
    hi = A5.FIT_RANGE[1] * n // 512
    for case in page["CASES"].values():
        assert float(q.sel(case=case)) == pytest.approx(
            _naive_exponent(fr, case, A5.FIT_RANGE[0], hi), abs=1e-12)
        reps = [_naive_exponent(fr, case, A5.FIT_RANGE[0], hi, "markers_jk", b)
                for b in fr["block"].values]
        assert float(se.sel(case=case)) == pytest.approx(float(jackknife_se(reps)), abs=1e-12)


def test_chain_length_does_not_change_the_ordered_front(page):
    """Before the far-wall reflection the ordered front does not know N: W at every particle
    recorded in all chains (up to 480, where the 512-chain has markers) is the same in every
    chain of the same step, as the page states; the fixed-window exponents then differ only
    through the recorded particles (40 log-spaced ones up to N), by less than 1e-4."""
    case = page["CASES"]["ξ = 0, v0 = 0.1"]
    ws = {n: A5.width(page["FR"][n])[0].sel(case=case).to_series() for n in page["NS"]}
    common = sorted(set.intersection(*(set(w.index) for w in ws.values())))
    common = [i for i in common if i <= 480]
    assert len(common) > 50
    for n in page["NS"]:
        np.testing.assert_array_equal(ws[n][common].values, ws[max(page["NS"])][common].values)
    qs = [float(page["FIXED"][n][0].sel(case=case)) for n in page["NS"]]
    assert max(qs) - min(qs) < 1e-4


def test_example_1_statements_follow_from_the_data(page):
    v = page["ch5_verdicts"](page["GROWN"]).set_index("case")
    law = page["LAW"]
    # ordered, v0 = 0.001: approaches -2/3 (local exponent and grown window), not there yet
    q_l, _ = page["local_exponents"](page["FR"][max(page["NS"])])
    lin = q_l.sel(case=page["CASES"]["ξ = 0, v0 = 0.001"]).values
    assert abs(lin[-1] - law) < abs(lin[0] - law)
    assert v.loc["ξ = 0, v0 = 0.001", "trend towards −2/3"] == "agrees"
    assert v.loc["ξ = 0, v0 = 0.001", "−2/3 within 3u, −1/2 not"] == "disagrees"
    # ordered, v0 = 0.1: about 0.01 from -2/3, local exponent within -0.652..-0.658
    nl = q_l.sel(case=page["CASES"]["ξ = 0, v0 = 0.1"]).values
    assert np.all((nl > -0.658) & (nl < -0.652))
    assert 0.008 < float(v.loc["ξ = 0, v0 = 0.1", "q (N = 2048)"]) - law < 0.012
    # disordered: exponents rise with N; xi = 0.5 within 3u of -1/2 and not of -2/3
    for label in ("ξ = 0.2, v0 = 0.1", "ξ = 0.5, v0 = 0.1"):
        assert v.loc[label, "change from N = 512"] > 0
        assert v.loc[label, "trend towards −2/3"] == "not decisive"
    assert abs(v.loc["ξ = 0.5, v0 = 0.1", "(q + 1/2) / u"]) < 3
    assert v.loc["ξ = 0.5, v0 = 0.1", "−2/3 within 3u, −1/2 not"] == "disagrees"
    # the shortcuts: step effect < 1e-4; 4 vs 500 realizations about 0.6 and 2 SE
    costs = page["shortcut_costs"](page["FR"][512], page["FR_DT"], page["FR_THESIS"])
    assert np.all(np.abs(costs["step effect"]) < 1e-4)
    z = costs.set_index("case")["in SE of 4"]
    assert 0.3 < z["ξ = 0.2, v0 = 0.1"] < 1.0 and 1.5 < z["ξ = 0.5, v0 = 0.1"] < 3.0


def test_ch2_velocities_are_the_chapters_and_repeat_the_thesis_profile(page):
    tr, th = page["TR"], page["TR_THESIS"]
    v, v_jk = page["velocity"](tr)
    v_c, se_c = A2.trace_velocity(tr, "interp")
    np.testing.assert_array_equal(v.values, v_c.sel(distribution="normal").values)
    np.testing.assert_allclose(v_jk.reduce(jackknife_se, dim="block").values,
                               se_c.sel(distribution="normal").values, rtol=0, atol=1e-15)
    pv, _ = page["pair_velocity"](tr, 240, 247)
    pv_c, _ = A2.trace_pair_velocity(tr, "interp")
    np.testing.assert_array_equal(pv.values,
                                  pv_c.sel(distribution="normal", pair="240-247").values)
    # xi <= 0.8: the same chains as the thesis profile (masses identical, picks to round-off)
    shared = dict(xi=[x for x in tr["xi"].values if x <= 0.8], distribution="normal")
    np.testing.assert_array_equal(tr["fp_m1"].sel(**shared), th["fp_m1"].sel(**shared))
    np.testing.assert_allclose(tr["pick"].sel(**shared), th["pick"].sel(**shared), rtol=0,
                               atol=1e-9)


def test_example_2_statements_follow_from_the_data(page):
    tab = page["ch2_verdicts"](page["TR"]).set_index(["velocity", "marker"])["continues to ξ = 1"]
    for p in (130, 220):
        for mk in ("5%", "10%", "70%"):
            assert tab[(f"p / t, particle {p}", mk)] == "agrees"
        assert tab[(f"p / t, particle {p}", "peak")] == "not decisive"
    assert tab[("p / t, particle 130", "90%")] == "agrees"
    assert tab[("p / t, particle 220", "zero")] == "agrees"
    assert set(tab.loc["7 / Δt, 240 → 247"]) == {"not decisive"}
    spread = dict(zip(page["TR"]["xi"].values, page["mass_spread"](page["TR"])))
    assert 0 < spread[1.0] - spread[0.8] < 0.05
    assert spread[1.0] < 0.65
