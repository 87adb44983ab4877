"""Chapter 2 reductions of stored datasets: velocities, tables, localization numbers.

Figures and claims both call these, so every number the book shows is computed in one place.
The velocities themselves are the core's (:func:`granwave_core.chain.picking_velocity`,
``p / t``, Table 2.4; :func:`granwave_core.chain.common_distance_velocity`,
``d / (t_far - t_near)``, Table 2.6), applied here to the stored picks.
Uncertainties are jackknife standard errors over the fixed realization blocks of each dataset.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from granwave_core.chain import (
    common_distance_velocity,
    ordered_chain_modes,
    participation_ratio,
    picking_velocity,
)
from granwave_core.claims import printed_precision, tolerance
from granwave_core.stats import jackknife_se
from granwave_core.thesis_data import load_csv, load_json

PAIRS = ((130, 137), (150, 157), (220, 227), (240, 247))
MARKER_COLUMNS = ("5%", "10%", "70%", "90%", "peak", "zero")


def printed(key: str) -> float:
    """Half a unit of the last digit the thesis printed for ``key`` ("Table 2.4", "ch2.Lmax"),
    from the printed strings in ``data/thesis/ch2_claims.json`` (the CSVs store floats, which
    lose trailing zeros)."""
    return printed_precision(load_json("ch2_claims.json")["printed"][key])


def _velocity(particle, times):
    """:func:`~granwave_core.chain.picking_velocity` on labelled arrays (dims broadcast)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return xr.apply_ufunc(picking_velocity, particle, times)


def _pair_velocity(near, far, distance):
    """:func:`~granwave_core.chain.common_distance_velocity` on labelled arrays (inf where a
    realization's two picks fall on the same sample, as xarray arithmetic gives silently)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return xr.apply_ufunc(common_distance_velocity, near, far,
                              kwargs={"distance": distance})


def _se_over_blocks(replicates):
    return xr.apply_ufunc(jackknife_se, replicates, input_core_dims=[["block"]],
                          kwargs={"axis": -1})


def _pairs(f):
    """``f(a, b)`` for the thesis's four particle pairs, along a new dim ``pair``."""
    pair = xr.DataArray([f"{a}-{b}" for a, b in PAIRS], dims="pair", name="pair")
    return xr.concat([f(a, b).drop_vars("particle", errors="ignore") for a, b in PAIRS], dim=pair)


def trace_velocity(traces: xr.Dataset, method: str = "sample"):
    """Velocity p / t_marker on the ensemble-mean trace and its jackknife SE (Table 2.4)."""
    p = traces["particle"]
    v = _velocity(p, traces["pick"].sel(rule=method))
    se = _se_over_blocks(_velocity(p, traces["pick_jk"].sel(rule=method)))
    return v, se


def trace_pair_velocity(traces: xr.Dataset, method: str = "sample"):
    """7 / (t_{p+7} - t_p) for the thesis's four pairs (Table 2.6), with jackknife SE."""
    pick, pick_jk = traces["pick"].sel(rule=method), traces["pick_jk"].sel(rule=method)
    v = _pairs(lambda a, b: _pair_velocity(pick.sel(particle=a), pick.sel(particle=b), b - a))
    se = _pairs(lambda a, b: _se_over_blocks(
        _pair_velocity(pick_jk.sel(particle=a), pick_jk.sel(particle=b), b - a)))
    return v, se


def small_ensemble(moments: xr.Dataset) -> int:
    """The ensemble size of Tables 2.1/2.2 (500 in the thesis profile): the smaller one."""
    return int(moments["ensemble"].min())


def mean_mass(moments: xr.Dataset, ensemble: int | None = None) -> xr.DataArray:
    """Ensemble mean of the unscaled first moment <M1> (Table 2.2)."""
    ensemble = small_ensemble(moments) if ensemble is None else ensemble
    return moments["raw_mean"].sel(ensemble=ensemble, moment=1)


def peak_velocity_all(peaks: xr.Dataset, method: str = "interp"):
    """v_peak(p) = p / t_peak for every particle (Fig 2.7 f) and its jackknife SE."""
    v = _velocity(peaks["particle"], peaks["t_peak"].sel(rule=method))
    se = _se_over_blocks(_velocity(peaks["particle"], peaks["t_peak_jk"].sel(rule=method)))
    return v, se


# ---------------------------------------------------------------------------------------------
# tables with thesis values side by side


def _side_by_side(ours, se, thesis: pd.DataFrame, key: str, keyvals, tol_fn,
                  step_fn=None) -> pd.DataFrame:
    rows = []
    for _, row in thesis.iterrows():
        kv = row[key]
        xi = float(row["xi"])
        for col in MARKER_COLUMNS:
            th = row[col]
            sel = {keyvals: kv, "xi": xi, "marker": "zero" if col == "zero" else col}
            o = float(ours.sel(sel))
            s = float(se.sel(sel))
            tol = tol_fn(o, s, kv, xi)
            status = ("no thesis value" if pd.isna(th) else
                      "agrees" if abs(o - th) <= tol else "disagrees")
            rows.append({key: kv, "xi": xi, "marker": col, "thesis": th, "ours": o, "se": s,
                         "step": step_fn(o, kv) if step_fn else np.nan,
                         "tolerance": tol, "status": status})
    return pd.DataFrame(rows)


def quantization(v: float, particle: float, dt: float) -> float:
    """Velocity change caused by one output step in the arrival time, ``v^2 dt / p``."""
    return v * v * dt / particle


def velocity_tolerance(o, s, xi, step, table="Table 2.4") -> dict:
    """The protocol's tolerance (:func:`granwave_core.claims.tolerance`) of one velocity cell,
    plus the pick's quantization.

    Ordered chain (xi = 0, deterministic, same grid): the printed precision alone (5e-5).
    Disordered: 3 sqrt(SE^2 + SE_thesis^2) + one quantization step, never finer than the printed
    digit. SE is the jackknife SE of the *interpolated* picks (the first-sample picks are
    quantized, so their own jackknife SE is 0 or one step and says little); SE_thesis = SE (the
    thesis's 500 realizations carry the same sampling noise as ours). The step is added, not
    combined in quadrature: both sides pick the first sample past a level on the same grid, so
    two true arrival times that differ by d give picks that differ by at most d + one sample.
    """
    p = printed(table)
    if xi == 0:
        return {**tolerance(0.0, precision=p), "quantization_step": 0.0}
    if not (np.isfinite(s) and np.isfinite(step)):  # no pick (the thesis's '---')
        return {**tolerance(0.0, precision=p), "set_by": "no pick: precision only",
                "quantization_step": 0.0}
    t = tolerance(s, thesis_se=s, precision=p)
    noise = t["k"] * float(np.hypot(s, s))
    value = max(noise + step, p)
    return {**t, "value": value, "quantization_step": float(step),
            "set_by": "uncertainty + quantization step" if value > p else "precision"}


def _velocity_table(v, se, th, key, dim, step_fn, table):
    def tol(o, s, kv, xi):
        return velocity_tolerance(o, s, xi, step_fn(o, kv), table)["value"]

    return _side_by_side(v, se, th, key, dim, tol, step_fn)


def table2_4(traces: xr.Dataset, method: str = "sample") -> pd.DataFrame:
    """Our Table 2.4 (scaled picking velocities p / t) beside the thesis's (see
    :func:`_velocity_tolerance` for the tolerance)."""
    v, _ = trace_velocity(traces, method)
    _, se = trace_velocity(traces, "interp")
    dt = float(traces["time"][1] - traces["time"][0])
    return _velocity_table(v.sel(distribution="normal"), se.sel(distribution="normal"),
                           load_csv("table2_4_scaled_velocity_picking.csv"), "particle",
                           "particle", lambda o, p: quantization(o, p, dt), "Table 2.4")


def table2_5(traces: xr.Dataset, moments: xr.Dataset, method: str = "sample") -> pd.DataFrame:
    """Table 2.5 as the unit conversion the thesis evidently used: Table 2.4 / sqrt(<M1>).

    The SE combines the picking SE with that of our sampled <M1> (first-order propagation).
    """
    v, _ = trace_velocity(traces, method)
    _, se = trace_velocity(traces, "interp")
    e = small_ensemble(moments)
    m1 = mean_mass(moments).sel(distribution="normal")
    m1_se = moments["raw_se"].sel(ensemble=e, moment=1, distribution="normal")
    v = v.sel(distribution="normal")
    se = np.sqrt((se.sel(distribution="normal") / np.sqrt(m1)) ** 2
                 + (v * m1_se / (2 * m1**1.5)) ** 2)
    dt = float(traces["time"][1] - traces["time"][0])
    return _velocity_table(v / np.sqrt(m1), se,
                           load_csv("table2_5_unscaled_velocity_picking.csv"), "particle",
                           "particle", lambda o, p: quantization(o, p, dt), "Table 2.5")


def table2_6(traces: xr.Dataset, method: str = "sample") -> pd.DataFrame:
    """Our Table 2.6 (common-distance velocities 7 / (t_far - t_near)) beside the thesis's.

    One quantization step here is the change of 7 / (n dt) by one step in n, ``v^2 dt / 7``.
    """
    v, _ = trace_pair_velocity(traces, method)
    _, se = trace_pair_velocity(traces, "interp")
    dt = float(traces["time"][1] - traces["time"][0])
    return _velocity_table(v.sel(distribution="normal"), se.sel(distribution="normal"),
                           load_csv("table2_6_common_distance_velocity.csv"), "particles",
                           "pair", lambda o, pair: o * o * dt / 7.0, "Table 2.6")


def table2_2(moments: xr.Dataset, ensemble: int | None = None) -> pd.DataFrame:
    """Our unscaled moments (Table 2.2) beside the thesis's: the protocol's tolerance
    3 sqrt(SE^2 + SE_thesis^2) (SE_thesis = SE: the thesis's 500 chains), never finer than the
    printed 5e-5. The thesis's column "Xi^2" is compared with the mean scaled variance
    <(Xi_r / M1_r)^2>, which is what it holds (it is not the square of its Xi column)."""
    th = load_csv("table2_2_unscaled_moments.csv")
    ensemble = small_ensemble(moments) if ensemble is None else ensemble
    rows = []
    for _, row in th.iterrows():
        sel = dict(ensemble=ensemble, distribution=row["distribution"], xi=float(row["xi"]))
        mean = moments["raw_mean"].sel(sel)
        se = moments["raw_se"].sel(sel)
        for n in range(1, 6):
            rows.append(_row_status(row, f"M{n}", float(mean.sel(moment=n)),
                                    float(se.sel(moment=n))))
        rows.append(_row_status(row, "Xi", float(moments["xi_raw"].sel(sel)),
                                float(moments["xi_raw_se"].sel(sel))))
        rows.append(_row_status(row, "Xi2", float(moments["xi2_scaled"].sel(sel)),
                                float(moments["xi2_scaled_se"].sel(sel))))
    return pd.DataFrame(rows)


def _row_status(row, col, o, s):
    th = row[col]
    tol = tolerance(s, thesis_se=s, precision=printed("Table 2.2"))["value"] if np.isfinite(s) \
        else printed("Table 2.2")
    if pd.isna(th) and not np.isfinite(o):
        status = "undefined (both)"
    elif pd.isna(th) or not np.isfinite(o):
        status = "disagrees"
    else:
        status = "agrees" if abs(o - th) <= tol else "disagrees"
    return {"distribution": row["distribution"], "xi": float(row["xi"]), "quantity": col,
            "thesis": th, "ours": o, "se": s, "tolerance": tol, "status": status}


def moments_table(moments: xr.Dataset, which: str, ensemble: int) -> pd.DataFrame:
    """Tables 2.1 / 2.3 (scaled) and 2.2 (unscaled) as wide tables of our values.

    Xi is the mean per-chain standard deviation (unscaled) or the root of the mean scaled
    variance (scaled); the last column is the mean scaled variance <(Xi_r / M1_r)^2>."""
    key = "scaled" if which == "scaled" else "raw"
    mean = moments[f"{key}_mean"].sel(ensemble=ensemble)
    xi_raw = moments["xi_raw"].sel(ensemble=ensemble)
    var_scaled = moments["xi2_scaled"].sel(ensemble=ensemble)
    rows = []
    for d in moments["distribution"].values:
        for xi in moments["xi"].values:
            r = {"distribution": d, "xi": float(xi)}
            for n in range(1, 6):
                r[f"⟨M{n}⟩"] = float(mean.sel(distribution=d, xi=xi, moment=n))
            v = float(var_scaled.sel(distribution=d, xi=xi))
            r["Xi"] = float(xi_raw.sel(distribution=d, xi=xi)) if key == "raw" else np.sqrt(v)
            r["⟨(Ξ/M1)²⟩"] = v
            rows.append(r)
    return pd.DataFrame(rows)


# ---------------------------------------------------------------------------------------------
# localization and spectra


def lmax_ordered(n: int = 256) -> float:
    """Participation ratio of the ordered chain's lowest mode, 2 (N + 1) / 3 (from the code)."""
    _, S = ordered_chain_modes(n)
    return float(participation_ratio(S)[0])


def _crossing(x, y, level):
    """First x where y falls below ``level`` (linear interpolation), NaN if never."""
    below = np.nonzero(np.isfinite(y) & (y < level))[0]
    if below.size == 0 or below[0] == 0:
        return np.nan
    i = below[0]
    return float(np.interp(level, [y[i], y[i - 1]], [x[i], x[i - 1]]))


def omega_pass_half(spectral: xr.Dataset, lmax: float | None = None):
    """omega_pass(1/2): first frequency where <L>(omega) = L_max / 2 (Fig 2.12 a), with SE."""
    lmax = lmax_ordered() if lmax is None else lmax
    om = spectral["omega"].values
    vals, ses = [], []
    for xi in spectral["xi"].values:
        y = spectral["p_mean"].sel(xi=xi).values
        vals.append(_crossing(om, y, lmax / 2))
        rep = [_crossing(om, spectral["p_mean_jk"].sel(xi=xi, block=b).values, lmax / 2)
               for b in spectral["block"].values]
        ses.append(float(jackknife_se(np.asarray(rep))))
    xi = spectral["xi"]
    return (xr.DataArray(vals, coords={"xi": xi}, dims="xi"),
            xr.DataArray(ses, coords={"xi": xi}, dims="xi"))


def l_at_omega(spectral: xr.Dataset, omega: float = 1.0, lmax: float | None = None):
    """<L>(omega) / L_max at ``omega`` (Fig 2.12 b), linear interpolation between bins, with SE."""
    lmax = lmax_ordered() if lmax is None else lmax
    om = spectral["omega"].values

    def f(y):
        ok = np.isfinite(y)
        return float(np.interp(omega, om[ok], y[ok])) / lmax

    vals = [f(spectral["p_mean"].sel(xi=xi).values) for xi in spectral["xi"].values]
    ses = [float(jackknife_se(np.asarray([f(spectral["p_mean_jk"].sel(xi=xi, block=b).values)
                                          for b in spectral["block"].values])))
           for xi in spectral["xi"].values]
    xi = spectral["xi"]
    return (xr.DataArray(vals, coords={"xi": xi}, dims="xi"),
            xr.DataArray(ses, coords={"xi": xi}, dims="xi"))


Q_WINDOWS = ((1.0, 2.0), (1.0, 1.9), (0.8, 1.8), (1.2, 2.0))


def localization_exponent(spectral: xr.Dataset, omega_range=(1.0, 2.0), min_count: int = 50,
                          replicates: bool = False):
    """Exponent q of <L> ~ omega^-q (Fig 2.11), a least-squares line in log-log over the bins
    with centres in ``omega_range`` (default: the upper half of the pass band, the thesis's
    "higher frequencies"; a dict ``{xi: (lo, hi)}`` gives each xi its own window) and at least
    ``min_count`` modes. Returns (q, jackknife SE) per xi, and with ``replicates`` also the
    jackknife replicates (block, xi) for paired differences between xi.
    """
    om = spectral["omega"].values

    def fit(y, cnt, lo, hi):
        ok = np.isfinite(y) & (om >= lo) & (om < hi) & (cnt >= min_count) & (y > 0)
        if ok.sum() < 3:
            return np.nan
        return float(-np.polyfit(np.log(om[ok]), np.log(y[ok]), 1)[0])

    qs, reps = [], []
    for xi in spectral["xi"].values:
        lo, hi = (omega_range.get(float(xi), (np.nan, np.nan)) if isinstance(omega_range, dict)
                  else omega_range)
        cnt = spectral["mode_count"].sel(xi=xi).values
        qs.append(fit(spectral["p_mean"].sel(xi=xi).values, cnt, lo, hi))
        reps.append([fit(spectral["p_mean_jk"].sel(xi=xi, block=b).values, cnt, lo, hi)
                     for b in spectral["block"].values])
    xi = spectral["xi"]
    rep = xr.DataArray(np.asarray(reps).T, coords={"block": spectral["block"], "xi": xi},
                       dims=("block", "xi"))
    q = xr.DataArray(qs, coords={"xi": xi}, dims="xi")
    se = xr.DataArray(jackknife_se(rep.values, axis=0), coords={"xi": xi}, dims="xi")
    return (q, se, rep) if replicates else (q, se)


def off_plateau_windows(spectral: xr.Dataset, hi: float = 2.0) -> dict:
    """Per-xi fit windows [omega_pass(1/2), hi): from where <L> has fallen to L_max / 2, i.e.
    off the finite-size plateau L = L_max on which no power law can hold (E16)."""
    wp, _ = omega_pass_half(spectral)
    return {float(x): (float(wp.sel(xi=x)), hi) for x in spectral["xi"].values
            if np.isfinite(float(wp.sel(xi=x)))}


def replicates_per_xi(spectral: xr.Dataset, f, var: str = "p_mean"):
    """``f(curve)`` of ``var`` per xi and of its jackknife replicates ``var_jk``: (values (xi),
    replicates (block, xi)), for SEs of differences between xi that share realizations."""
    xi = spectral["xi"]
    vals = [f(spectral[var].sel(xi=x).values) for x in xi.values]
    jk = spectral[f"{var}_jk"]
    reps = [[f(jk.sel(xi=x, block=b).values) for x in xi.values] for b in spectral["block"].values]
    return (xr.DataArray(vals, coords={"xi": xi}, dims="xi"),
            xr.DataArray(np.asarray(reps, float), coords={"block": spectral["block"], "xi": xi},
                         dims=("block", "xi")))


def localization_exponent_windows(spectral: xr.Dataset, windows=Q_WINDOWS) -> pd.DataFrame:
    """q (± SE) for several fit windows: how much the exponent depends on the choice."""
    rows = []
    for w in windows:
        q, se = localization_exponent(spectral, w)
        row = {"omega window": f"[{w[0]:g}, {w[1]:g})"}
        for x in spectral["xi"].values:
            if x > 0:
                row[f"xi = {x:g}"] = f"{float(q.sel(xi=x)):.2f} ± {float(se.sel(xi=x)):.2f}"
        rows.append(row)
    return pd.DataFrame(rows)


def crossover_frequencies(spectral: xr.Dataset, xis=(0.1, 0.2, 0.35, 0.5, 0.8),
                          omega_min: float = 0.3) -> dict:
    """Frequencies where <L> curves of successive xi cross (above ``omega_min``)."""
    om = spectral["omega"].values
    out = {}
    for a, b in zip(xis[:-1], xis[1:]):
        d = (spectral["p_mean"].sel(xi=b) - spectral["p_mean"].sel(xi=a)).values
        ok = np.isfinite(d) & (om > omega_min)
        idx = np.nonzero(ok[:-1] & ok[1:] & (np.sign(d[:-1]) != np.sign(d[1:])) & (d[:-1] < 0))[0]
        out[(a, b)] = float(np.interp(0, [d[idx[0]], d[idx[0] + 1]], [om[idx[0]], om[idx[0] + 1]])
                            ) if idx.size else np.nan
    return out


def omega_pi(spectral: xr.Dataset):
    """<Omega(k)> at the largest wavenumber k = N pi / (N + 1) (Fig 2.10), with its SE."""
    kmax = spectral["k"].values[-1]
    return (spectral["omega_k"].sel(k=kmax), spectral["omega_k_se"].sel(k=kmax))


def long_wave_speed(spectral: xr.Dataset, kmax: float = 0.5):
    """Slope of <Omega(k)> through the origin for k <= kmax (the low-k wave speed)."""
    k = spectral["k"].where(spectral["k"] <= kmax, drop=True)
    om = spectral["omega_k"].sel(k=k)
    se = spectral["omega_k_se"].sel(k=k)
    kk = k.values
    slope = (om * k).sum("k") / float((kk**2).sum())
    slope_se = np.sqrt(((se * k) ** 2).sum("k")) / float((kk**2).sum())
    return slope, slope_se


def dos_peak(spectral: xr.Dataset, var: str = "dos"):
    """Height and location of the maximum of the binned DOS (or energy) per xi (Fig 2.13)."""
    da = spectral[var]
    return da.max("omega"), da["omega"][da.argmax(dim="omega")]


def energy_per_mode(spectral: xr.Dataset, min_count: int = 50):
    """Mean eigenmode energy per mode in each bin, <E_j> (alternative reading of Fig 2.13 b),
    with its jackknife replicates; bins with fewer than ``min_count`` modes are NaN."""
    ok = spectral["mode_count"] >= min_count
    mean = (spectral["energy"] * spectral.attrs["realizations"] / spectral["mode_count"])
    jk = spectral["e_mode_jk"]
    return mean.where(ok), jk.where(ok)


# ---------------------------------------------------------------------------------------------
# which averaging did the thesis use? (Tables 2.4 and 2.6 from its own numbers)


def averaging_variants(traces: xr.Dataset) -> dict:
    """Table 2.4 / 2.6 velocities (xi, particle|pair, marker) under several averaging rules.

    "mean trace": pick the ensemble-mean trace (our default); "mean of p/t": average each
    realization's own velocity; "p / mean t": average each realization's arrival time.
    Each with the first-sample ("sample") or interpolated ("interp") arrival.
    """
    out = {}
    real = traces["pick_real"].astype(float)
    p = traces["particle"]
    for rule in ("sample", "interp"):
        mt = traces["pick"].sel(distribution="normal", rule=rule)
        rt = real.sel(rule=rule)
        out[f"mean trace, {rule}"] = (_velocity(p, mt), _pairs(
            lambda a, b: _pair_velocity(mt.sel(particle=a), mt.sel(particle=b), b - a)))
        out[f"mean of p/t, {rule}"] = (_velocity(p, rt).mean("realization"), _pairs(
            lambda a, b: _pair_velocity(rt.sel(particle=a), rt.sel(particle=b), b - a).where(
                lambda x: np.isfinite(x)).mean("realization")))
        # distance over the mean travel time across the pair, d / <t_far - t_near>
        out[f"p / mean t, {rule}"] = (_velocity(p, rt.mean("realization")), _pairs(
            lambda a, b: _pair_velocity(0.0, (rt.sel(particle=b) - rt.sel(particle=a)).mean(
                "realization"), b - a)))
    return out


def averaging_scores(traces: xr.Dataset) -> pd.DataFrame:
    """RMS deviation from the thesis (disordered rows, xi > 0) of each averaging rule."""
    t24 = load_csv("table2_4_scaled_velocity_picking.csv")
    t26 = load_csv("table2_6_common_distance_velocity.csv")
    rows = []
    for name, (v24, v26) in averaging_variants(traces).items():
        for label, th, v, key, dim in (("Table 2.4", t24, v24, "particle", "particle"),
                                       ("Table 2.6", t26, v26, "particles", "pair")):
            d = []
            for _, r in th[th["xi"] > 0].iterrows():
                for col in MARKER_COLUMNS:
                    if pd.isna(r[col]):
                        continue
                    o = float(v.sel({dim: r[key], "xi": float(r["xi"]), "marker": col}))
                    if np.isfinite(o):
                        d.append(o - r[col])
            d = np.asarray(d)
            rows.append({"averaging": name, "table": label, "entries": d.size,
                         "rms deviation": float(np.sqrt(np.mean(d**2))),
                         "mean deviation": float(np.mean(d)),
                         "within 0.001": float(np.mean(np.abs(d) <= 0.001))})
    return pd.DataFrame(rows)


#: Thesis tables -> the function producing the book's version (collected by the scorecard).
TABLES = {
    "Table 2.1": moments_table,
    "Table 2.2": table2_2,
    "Table 2.3": moments_table,
    "Table 2.4": table2_4,
    "Table 2.5": table2_5,
    "Table 2.6": table2_6,
}


def hertz_vs_linear_text(results, hertz: xr.Dataset) -> dict[str, str]:
    """The numbers the Sect. 2.3 prose and erratum E17 quote (Figs 2.3, 2.4), formatted for
    ``myst_nb.glue``: the Hertz peak's excess over the linearized one in % (claim
    ``ch2.hertz_linear_coincide``), the log-log slopes of the difference against v0
    (``ch2.udiff_nonlinear``), the largest energy drift of ``hertz`` (``ch2_hertz``), its v0 and
    the v0 of a 1 % excess (the relative excess grows as v0: the absolute one as v0^2)."""
    import json

    by_id = {r.id: r for r in results}
    excess = [100 * x for x in by_id["ch2.hertz_linear_coincide"].ours.values()]
    slopes = list(by_id["ch2.udiff_nonlinear"].ours.values())
    v0 = json.loads(hertz.attrs["params"])["v0"]
    return {
        "hz_excess": f"{min(excess):.1f} to {max(excess):.1f}",
        "hz_slopes": f"{min(slopes):.3f} to {max(slopes):.3f}",
        "hz_drift": f"{float(np.max(np.abs(hertz['energy_drift'].values))):.0e}",
        "hz_v0": f"{v0:g}",
        "hz_v0_1pct": f"{v0 / max(excess):.2f}",
    }
