"""Chapter 2 datasets: mass disorder and bulk sound speed (thesis Sect. 2.2-2.3).

Every dataset is an ensemble of linear chains (unit springs, Eq 2.16; Hertz for Figs 2.3-2.4)
with N = 256 moving particles between fixed walls, an impulse v0 = 0.05 on particle 1
(Eq 2.28) and the exact eigenmode solution (Eq 2.31 with the source-mass factor, see errata).

Choices where the thesis is silent (also stated in the book):

* Time grid ``t = linspace(0, 256, 8192)``: the thesis's "dt = 0.0312" is 256/8191, which Table 2.6
  reveals through its quantized values 7 / (n dt).
* Realization r of distribution d uses the stream ``SeedSequence(seed, spawn_key=(r, d))`` for
  every xi (common random numbers, as the thesis evidently did: its Table 2.2 binary means sit
  at 1 + 0.001 xi), so curves at different xi differ by disorder, not by sampling noise.
* Masses are scaled by each realization's own mean ("scaled", Tables 2.1 and 2.4).
* Picking is done on the ensemble-averaged displacement (the coherent wave). Uncertainties come
  from a delete-one-block jackknife over fixed blocks of realizations.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from granwave_core.chain import (
    MARKERS,
    dominant_frequency,
    eigenmode_energy_impulse,
    eigenmodes,
    fft2d,
    modal_coefficients,
    participation_ratio,
    pick_markers,
    sample_masses,
    synthesize,
    temporal_fft,
)
from granwave_core.datasets import DatasetSpec, profiles, register
from granwave_core.ensemble import realization_rng, run_blocks

MODEL_VERSION = "ch2-1"
N = 256
V0 = 0.05
T_MAX = 256.0
N_T = 8192
XI = (0.0, 0.1, 0.2, 0.35, 0.5, 0.8)
DISTRIBUTIONS = ("normal", "uniform", "binary")
PICK_PARTICLES = (130, 137, 150, 157, 200, 220, 227, 240, 247)
TRACE_PARTICLES = (150, 220)
UNIFORM_XI_MAX = 1.0 / np.sqrt(3.0)


def time_grid(t_max: float = T_MAX, n_t: int = N_T) -> np.ndarray:
    """Output grid of the thesis, ``linspace(0, t_max, n_t)`` (dt = 256/8191 = 0.031254)."""
    return np.linspace(0.0, t_max, n_t)


def defined(distribution: str, xi: float) -> bool:
    """Whether the distribution gives positive masses at this xi (uniform needs xi < 1/sqrt 3)."""
    return not (distribution == "uniform" and xi >= UNIFORM_XI_MAX)


def chain_masses(seed: int, r: int, distribution: str, xi: float, n: int = N, scale=True):
    """Masses of realization ``r``: the same underlying variates for every xi (see module doc)."""
    rng = realization_rng(seed, r, DISTRIBUTIONS.index(distribution))
    return sample_masses(n, xi, distribution, rng, scale=scale)


def impulse_u(masses, t, particles, v0=V0, stiffness="unit", source=1):
    """Displacement (P, T) of the 1-based ``particles`` after an impulse on ``source`` (Eq 2.31)."""
    omega, S = eigenmodes(masses, stiffness)
    vinit = np.zeros(masses.size)
    vinit[source - 1] = v0
    z0, w0 = modal_coefficients(masses, S, v0=vinit)
    u, _ = synthesize(omega, S, z0, w0, t, particles, velocity=False)
    return u


def jackknife_blocks(block_sums: np.ndarray, block_counts: np.ndarray) -> np.ndarray:
    """Delete-one-block means: ``(S - S_b) / (R - R_b)`` for every block b (axis 0)."""
    total = block_sums.sum(axis=0)
    rtot = block_counts.sum()
    shape = (-1,) + (1,) * (block_sums.ndim - 1)
    return (total[None] - block_sums) / (rtot - block_counts).reshape(shape)


def jackknife_se(replicates: np.ndarray, axis: int = 0) -> np.ndarray:
    """Jackknife standard error from delete-one replicates along ``axis``."""
    b = replicates.shape[axis]
    mean = np.mean(replicates, axis=axis, keepdims=True)
    return np.sqrt((b - 1) / b * np.sum((replicates - mean) ** 2, axis=axis))


def _picks(t, u):
    """Picks (..., method, marker) of traces (..., T); NaN for undefined (NaN) traces."""
    flat = u.reshape(-1, u.shape[-1])
    ok = np.all(np.isfinite(flat), axis=1)
    out = np.full((flat.shape[0], 2, len(MARKERS)), np.nan)
    if ok.any():
        for i, method in enumerate(("sample", "interp")):
            out[ok, i] = pick_markers(t, flat[ok], method=method)
    return out.reshape(u.shape[:-1] + (2, len(MARKERS)))


# --------------------------------------------------------------------------------------------
# ch2_traces: ensemble-averaged impulse responses at the picking particles (Figs 2.5-2.8,
# Tables 2.4-2.6)


def _traces_block(realizations, *, seed, distributions, xis, particles, t_max, n_t, v0):
    t = time_grid(t_max, n_t)
    D, X, P = len(distributions), len(xis), len(particles)
    s = np.zeros((1, D, X, P, n_t))
    m1 = np.full((len(realizations), D, X), np.nan)
    umax = np.full((len(realizations), D, X), np.nan)
    # per-realization picks of the normal chains: to test which averaging the thesis used
    picks = np.full((len(realizations), X, P, 2, len(MARKERS)), np.nan, dtype=np.float32)
    for d, dist in enumerate(distributions):
        for x, xi in enumerate(xis):
            if not defined(dist, xi):
                s[0, d, x] = np.nan
                continue
            for i, r in enumerate(realizations):
                raw = chain_masses(seed, r, dist, xi, scale=False)
                u = impulse_u(raw / raw.mean(), t, particles, v0)
                s[0, d, x] += u
                m1[i, d, x] = raw.mean()
                umax[i, d, x] = u[0].max()
                if dist == "normal":
                    picks[i, x] = _picks(t, u)
    return {"sum_u": s, "count": np.array([len(realizations)]), "fp_m1": m1, "fp_umax": umax,
            "picks_real": picks}


def _traces_fingerprint(p, realizations):
    out = {"fp_m1": [], "fp_umax": []}
    for r in realizations:
        res = _traces_block([r], **_traces_kwargs(p))
        out["fp_m1"].append(res["fp_m1"][0])
        out["fp_umax"].append(res["fp_umax"][0])
    return {k: np.asarray(v) for k, v in out.items()}


def _traces_kwargs(p):
    return dict(seed=p["seed"], distributions=tuple(p["distributions"]), xis=tuple(p["xi"]),
                particles=tuple(p["particles"]), t_max=p["t_max"], n_t=p["n_t"], v0=p["v0"])


def build_traces(p, *, workers=1, checkpoint_dir=None, progress=True):
    """Ensemble-mean u(t) at the picking particles, picks on it, jackknife replicates."""
    res = run_blocks(_traces_block, p["realizations"], block_size=p["block_size"],
                     workers=workers, checkpoint_dir=checkpoint_dir, progress=progress,
                     desc="ch2_traces", **_traces_kwargs(p))
    t = time_grid(p["t_max"], p["n_t"])
    sums, counts = res["sum_u"], res["count"]
    mean = sums.sum(axis=0) / counts.sum()
    jk = jackknife_blocks(sums, counts)
    picks = _picks(t, mean)                       # (D, X, P, method, marker)
    picks_jk = _picks(t, jk)                      # (B, D, X, P, method, marker)
    trace_idx = [list(p["particles"]).index(q) for q in p["trace_particles"]]
    # one realization (normal, realization 0) for the "single realization" curves
    single = np.stack([impulse_u(chain_masses(p["seed"], 0, "normal", xi), t,
                                 p["trace_particles"], p["v0"]) for xi in p["xi"]])
    coords = dict(distribution=list(p["distributions"]), xi=list(p["xi"]),
                  particle=list(p["particles"]), trace_particle=list(p["trace_particles"]),
                  rule=["sample", "interp"], marker=list(MARKERS), time=t,
                  block=np.arange(len(counts)), realization=np.arange(p["realizations"]))
    ds = xr.Dataset(
        {
            "u_mean": (("distribution", "xi", "trace_particle", "time"),
                       mean[:, :, trace_idx].astype(np.float32)),
            "u_single": (("xi", "trace_particle", "time"), single.astype(np.float32)),
            "pick": (("distribution", "xi", "particle", "rule", "marker"), picks),
            "pick_jk": (("block", "distribution", "xi", "particle", "rule", "marker"), picks_jk),
            "pick_real": (("realization", "xi", "particle", "rule", "marker"), res["picks_real"]),
            "block_count": (("block",), counts),
            "fp_m1": (("realization", "distribution", "xi"), res["fp_m1"]),
            "fp_umax": (("realization", "distribution", "xi"), res["fp_umax"]),
        },
        coords=coords,
        attrs={"realizations": int(p["realizations"]),
               "description": "Ensemble-mean impulse response at the picking particles"},
    )
    ds["u_mean"].attrs["long_name"] = "ensemble-mean displacement (scaled masses)"
    ds["pick"].attrs["long_name"] = "arrival time of each marker on the ensemble-mean trace"
    ds["pick_jk"].attrs["long_name"] = "delete-one-block jackknife replicates of pick"
    ds["pick_real"].attrs["long_name"] = "picks of each normal-mass realization's own trace"
    ds["fp_m1"].attrs["long_name"] = "unscaled sample mean mass of each realization"
    return ds


# --------------------------------------------------------------------------------------------
# ch2_traces_10000: xi = 0.5, 10000 realizations (Fig 2.6 a, b)


def _big_block(realizations, *, seed, xi, particles, t_max, n_t, v0):
    t = time_grid(t_max, n_t)
    s = np.zeros((1, len(particles), n_t))
    umax = np.empty(len(realizations))
    for i, r in enumerate(realizations):
        u = impulse_u(chain_masses(seed, r, "normal", xi), t, particles, v0)
        s[0] += u
        umax[i] = u[0].max()
    return {"sum_u": s, "count": np.array([len(realizations)]), "fp_umax": umax}


def _big_kwargs(p):
    return dict(seed=p["seed"], xi=p["xi"], particles=tuple(p["particles"]), t_max=p["t_max"],
                n_t=p["n_t"], v0=p["v0"])


def _big_fingerprint(p, realizations):
    return {"fp_umax": np.concatenate([_big_block([r], **_big_kwargs(p))["fp_umax"]
                                       for r in realizations])}


def build_big(p, *, workers=1, checkpoint_dir=None, progress=True):
    """Mean u(t) of ``realizations`` realizations (10000 for Fig 2.6, 100000 for the larger
    ensemble); the first ``first`` realizations are kept separately."""
    res = run_blocks(_big_block, p["realizations"], block_size=p["block_size"], workers=workers,
                     checkpoint_dir=checkpoint_dir, progress=progress,
                     desc=f"ch2_traces_{p['realizations']}",
                     **_big_kwargs(p))
    t = time_grid(p["t_max"], p["n_t"])
    sums, counts = res["sum_u"], res["count"]
    nfirst = p["first"] // p["block_size"]
    mean = sums.sum(0) / counts.sum()
    first = sums[:nfirst].sum(0) / counts[:nfirst].sum()
    picks = _picks(t, mean)
    picks_jk = _picks(t, jackknife_blocks(sums, counts))
    return xr.Dataset(
        {
            "u_mean": (("particle", "time"), mean.astype(np.float32)),
            "u_mean_first": (("particle", "time"), first.astype(np.float32)),
            "pick": (("particle", "rule", "marker"), picks),
            "pick_jk": (("block", "particle", "rule", "marker"), picks_jk),
            "block_count": (("block",), counts),
            "fp_umax": (("realization",), res["fp_umax"]),
        },
        coords=dict(particle=list(p["particles"]), time=t, rule=["sample", "interp"],
                    marker=list(MARKERS), block=np.arange(len(counts)),
                    realization=np.arange(p["realizations"])),
        attrs={"realizations": int(p["realizations"]), "first": int(p["first"]),
               "description": f"Mean impulse response, normal masses, xi = {p['xi']}"},
    )


# --------------------------------------------------------------------------------------------
# ch2_peaks: peak arrival of the mean trace at every particle (Fig 2.7 f)


def _peaks_block(realizations, *, seed, xis, n, t_max, n_t, v0):
    t = time_grid(t_max, n_t)
    s = np.zeros((1, len(xis), n, n_t))
    umax = np.empty((len(realizations), len(xis)))
    allp = np.arange(1, n + 1)
    for x, xi in enumerate(xis):
        for i, r in enumerate(realizations):
            u = impulse_u(chain_masses(seed, r, "normal", xi, n=n), t, allp, v0)
            s[0, x] += u
            umax[i, x] = u[n // 2].max()
    return {"sum_u": s, "count": np.array([len(realizations)]), "fp_umax": umax}


def _peaks_kwargs(p):
    return dict(seed=p["seed"], xis=tuple(p["xi"]), n=p["n"], t_max=p["t_max"], n_t=p["n_t"],
                v0=p["v0"])


def _peaks_fingerprint(p, realizations):
    return {"fp_umax": np.concatenate([_peaks_block([r], **_peaks_kwargs(p))["fp_umax"]
                                       for r in realizations])}


def build_peaks(p, *, workers=1, checkpoint_dir=None, progress=True):
    """Peak time (both picking methods) of the mean trace of every particle, with jackknife."""
    res = run_blocks(_peaks_block, p["realizations"], block_size=p["block_size"],
                     workers=workers, checkpoint_dir=checkpoint_dir, progress=progress,
                     desc="ch2_peaks", **_peaks_kwargs(p))
    t = time_grid(p["t_max"], p["n_t"])
    sums, counts = res["sum_u"], res["count"]
    k = MARKERS.index("peak")
    peak = _picks(t, sums.sum(0) / counts.sum())[..., k]
    peak_jk = _picks(t, jackknife_blocks(sums, counts))[..., k]
    return xr.Dataset(
        {
            "t_peak": (("xi", "particle", "rule"), peak),
            "t_peak_jk": (("block", "xi", "particle", "rule"), peak_jk),
            "block_count": (("block",), counts),
            "fp_umax": (("realization", "xi"), res["fp_umax"]),
        },
        coords=dict(xi=list(p["xi"]), particle=np.arange(1, p["n"] + 1),
                    rule=["sample", "interp"], block=np.arange(len(counts)),
                    realization=np.arange(p["realizations"])),
        attrs={"realizations": int(p["realizations"]),
               "description": "Peak arrival time of the ensemble-mean trace at every particle"},
    )


# --------------------------------------------------------------------------------------------
# ch2_spectral: eigenmode statistics (Figs 2.10-2.13)


def omega_edges(width: float, omega_max: float) -> np.ndarray:
    """Frequency bin edges ``0, width, 2 width, ...`` up to ``omega_max``."""
    return np.arange(0.0, omega_max + width / 2, width)


def _spectral_block(realizations, *, seed, xis, n, v0, width, omega_max):
    edges = omega_edges(width, omega_max)
    nb = edges.size - 1
    X = len(xis)
    k = np.arange(1, n + 1) * np.pi / (n + 1)
    out = {
        "count": np.zeros((1, X, nb)), "sum_p": np.zeros((1, X, nb)),
        "sum_e": np.zeros((1, X, nb)), "sum_omega_k": np.zeros((1, X, n)),
        "sum_omega_k2": np.zeros((1, X, n)), "n_real": np.array([len(realizations)]),
        "fp_p1": np.empty((len(realizations), X)), "fp_omega_max": np.empty((len(realizations), X)),
    }
    for x, xi in enumerate(xis):
        for i, r in enumerate(realizations):
            m = chain_masses(seed, r, "normal", xi, n=n)
            omega, S = eigenmodes(m)
            pr = participation_ratio(S)
            e = eigenmode_energy_impulse(omega, S, m, v0)
            idx = np.clip(np.searchsorted(edges, omega, side="right") - 1, 0, nb - 1)
            out["count"][0, x] += np.bincount(idx, minlength=nb)
            out["sum_p"][0, x] += np.bincount(idx, weights=pr, minlength=nb)
            out["sum_e"][0, x] += np.bincount(idx, weights=e, minlength=nb)
            om = dominant_frequency(omega, S, m, k)
            out["sum_omega_k"][0, x] += om
            out["sum_omega_k2"][0, x] += om**2
            out["fp_p1"][i, x] = pr[0]
            out["fp_omega_max"][i, x] = omega[-1]
    return out


def _spectral_kwargs(p):
    return dict(seed=p["seed"], xis=tuple(p["xi"]), n=p["n"], v0=p["v0"], width=p["bin_width"],
                omega_max=p["omega_max"])


def _spectral_fingerprint(p, realizations):
    res = [_spectral_block([r], **_spectral_kwargs(p)) for r in realizations]
    return {key: np.concatenate([x[key] for x in res]) for key in ("fp_p1", "fp_omega_max")}


def build_spectral(p, *, workers=1, checkpoint_dir=None, progress=True):
    """Binned participation ratio, DOS and impulse energy; <Omega(k)> (Eqs 2.35, 2.43, A.5)."""
    res = run_blocks(_spectral_block, p["realizations"], block_size=p["block_size"],
                     workers=workers, checkpoint_dir=checkpoint_dir, progress=progress,
                     desc="ch2_spectral", **_spectral_kwargs(p))
    edges = omega_edges(p["bin_width"], p["omega_max"])
    n, R = p["n"], p["realizations"]
    tot = {key: res[key].sum(0) for key in ("count", "sum_p", "sum_e", "sum_omega_k",
                                             "sum_omega_k2")}
    with np.errstate(invalid="ignore", divide="ignore"):
        p_mean = tot["sum_p"] / tot["count"]
        om_mean = tot["sum_omega_k"] / R
        om_se = np.sqrt(np.maximum(tot["sum_omega_k2"] / R - om_mean**2, 0) / (R - 1))
        # jackknife replicates of the binned mean participation ratio
        cnt_jk = tot["count"][None] - res["count"]
        p_jk = (tot["sum_p"][None] - res["sum_p"]) / cnt_jk
        e_jk = (tot["sum_e"][None] - res["sum_e"]) / cnt_jk
    k = np.arange(1, n + 1) * np.pi / (n + 1)
    centers = 0.5 * (edges[:-1] + edges[1:])
    return xr.Dataset(
        {
            "dos": (("xi", "omega"), tot["count"] / (R * n * p["bin_width"])),
            "mode_count": (("xi", "omega"), tot["count"]),
            "p_mean": (("xi", "omega"), p_mean),
            "p_mean_jk": (("block", "xi", "omega"), p_jk),
            "energy": (("xi", "omega"), tot["sum_e"] / R),
            "e_mode_jk": (("block", "xi", "omega"), e_jk),
            "omega_k": (("xi", "k"), om_mean),
            "omega_k_se": (("xi", "k"), om_se),
            "fp_p1": (("realization", "xi"), res["fp_p1"]),
            "fp_omega_max": (("realization", "xi"), res["fp_omega_max"]),
        },
        coords=dict(xi=list(p["xi"]), omega=centers, k=k, block=np.arange(res["n_real"].size),
                    realization=np.arange(R), omega_edge=edges),
        attrs={"realizations": int(R), "bin_width": p["bin_width"],
               "description": "Eigenmode statistics of normal-mass chains (scaled)"},
    )


# --------------------------------------------------------------------------------------------
# ch2_fft: single-realization temporal and 2D FFTs (Fig 2.9)


def _fft_data(p, xi):
    t = time_grid(p["t_max"], p["n_t"])
    m = chain_masses(p["seed"], 0, "normal", xi)
    u = impulse_u(m, t, np.arange(1, N + 1), p["v0"])
    dt = t[1] - t[0]
    om, tf = temporal_fft(u[p["skip"]:], dt, omega_max=p["omega_max"])
    k, om2, f2 = fft2d(u, dt, omega_max=p["omega_max"])
    return u, om, tf, k, om2, f2


def _fft_fingerprint(p, realizations):
    # single-realization dataset: the fingerprint is the peak displacement of particle 150
    vals = [[_fft_data(p, xi)[0][149].max() for xi in p["xi"]] for _ in realizations]
    return {"fp_umax": np.asarray(vals)}


def build_fft(p, *, workers=1, checkpoint_dir=None, progress=True):
    """|FFT_t u_p| and |FFT_{x,t} u| of one realization for each xi (Fig 2.9)."""
    rows = [_fft_data(p, xi) for xi in p["xi"]]
    om, k, om2 = rows[0][1], rows[0][3], rows[0][4]
    return xr.Dataset(
        {
            "tfft": (("xi", "particle", "omega"),
                     np.stack([r[2] for r in rows]).astype(np.float32)),
            "fft2d": (("xi", "k", "omega2"), np.stack([r[5] for r in rows]).astype(np.float32)),
            "fp_umax": (("realization", "xi"), np.array([[r[0][149].max() for r in rows]])),
        },
        coords=dict(xi=list(p["xi"]), particle=np.arange(p["skip"] + 1, N + 1), omega=om, k=k,
                    omega2=om2, realization=[0]),
        attrs={"realizations": 1, "description": "FFTs of single realizations (realization 0)"},
    )


# --------------------------------------------------------------------------------------------
# ch2_hertz: nonlinear Hertz vs linearized chain (Figs 2.3, 2.4)


def _hertz_case(p, xi, particle, v0, t):
    from granwave_core.chain import hertz_impulse

    m = chain_masses(p["seed"], 0, "normal", xi)
    nl = hertz_impulse(m, v0, t, dt=p["dt"], particles=[particle])
    lin = impulse_u(m, t, [particle], v0, stiffness="hertz")[0]
    return nl["u"].values[0], lin, nl.attrs


def build_hertz(p, *, workers=1, checkpoint_dir=None, progress=True):
    """Fig 2.3 traces and Fig 2.4 peak differences u_peak(Hertz) - u_peak(linear).

    The v0 scan lets contacts open (sonic-vacuum regime at large v0) and records where they did.
    """
    from granwave_core.chain import hertz_impulse

    t = time_grid(p["t_max"], p["n_t"])
    cases = p["cases"]
    nl, lin = [], []
    drift = []
    for xi, particle in cases:
        a, b, attrs = _hertz_case(p, xi, particle, p["v0"], t)
        nl.append(a)
        lin.append(b)
        drift.append(attrs.get("energy_drift", np.nan))
    v0s = np.asarray(p["v0_scan"])
    parts = list(p["scan_particles"])
    peak_nl = np.empty((len(p["scan_xi"]), v0s.size, len(parts)))
    peak_lin = np.empty_like(peak_nl)
    opened = np.zeros((len(p["scan_xi"]), v0s.size), dtype=bool)
    for x, xi in enumerate(p["scan_xi"]):
        m = chain_masses(p["seed"], 0, "normal", xi)
        base = impulse_u(m, t, parts, 1.0, stiffness="hertz").max(axis=1)
        for j, v0 in enumerate(v0s):
            res = hertz_impulse(m, v0, t, dt=p["dt"], particles=parts, allow_opening=True)
            peak_nl[x, j] = res["u"].values.max(axis=1)
            peak_lin[x, j] = base * v0  # the linear response is proportional to v0
            opened[x, j] = bool(res.attrs.get("opened", False))
    return xr.Dataset(
        {
            "u_hertz": (("case", "time"), np.asarray(nl).astype(np.float32)),
            "u_linear": (("case", "time"), np.asarray(lin).astype(np.float32)),
            "energy_drift": (("case",), np.asarray(drift, dtype=float)),
            "peak_hertz": (("scan_xi", "v0", "scan_particle"), peak_nl),
            "peak_linear": (("scan_xi", "v0", "scan_particle"), peak_lin),
            "opened": (("scan_xi", "v0"), opened),
            "fp_umax": (("realization", "case"), np.asarray(nl).max(axis=1)[None]),
        },
        coords=dict(case=[f"xi={xi}, particle {q}" for xi, q in cases],
                    case_xi=("case", [c[0] for c in cases]),
                    case_particle=("case", [c[1] for c in cases]),
                    time=t, scan_xi=list(p["scan_xi"]), v0=v0s, scan_particle=parts,
                    realization=[0]),
        attrs={"realizations": 1, "v0": p["v0"], "dt_requested": p["dt"],
               "description": "Nonlinear Hertz (Eq 3.5) vs linearized (Eq 2.14) chain"},
    )


def _hertz_fingerprint(p, realizations):
    t = time_grid(p["t_max"], p["n_t"])
    row = [_hertz_case(p, xi, q, p["v0"], t)[0].max() for xi, q in p["cases"]]
    return {"fp_umax": np.asarray([row for _ in realizations])}


# --------------------------------------------------------------------------------------------
# ch2_moments: moments of the mass distributions (Tables 2.1-2.3)


def _moments_block(realizations, *, seed, distributions, xis, n):
    D, X = len(distributions), len(xis)
    raw = np.full((len(realizations), D, X, 5), np.nan)
    scaled = np.full_like(raw, np.nan)
    std = np.full((len(realizations), D, X, 2), np.nan)
    powers = np.arange(1, 6)
    for d, dist in enumerate(distributions):
        for x, xi in enumerate(xis):
            if not defined(dist, xi):
                continue
            for i, r in enumerate(realizations):
                m = chain_masses(seed, r, dist, xi, n=n, scale=False)
                raw[i, d, x] = (m[:, None] ** powers).mean(0)
                b = m / m.mean()
                scaled[i, d, x] = (b[:, None] ** powers).mean(0)
                std[i, d, x] = m.std(ddof=1), b.std(ddof=1)  # ddof=1: see Table 2.2 notes
    return {"raw": raw, "scaled": scaled, "std": std}


def _moments_kwargs(p):
    return dict(seed=p["seed"], distributions=tuple(p["distributions"]), xis=tuple(p["xi"]),
                n=p["n"])


def _moments_fingerprint(p, realizations):
    res = _moments_block(list(realizations), **_moments_kwargs(p))
    return {"fp_m1": res["raw"][..., 0]}


def build_moments(p, *, workers=1, checkpoint_dir=None, progress=True):
    """Ensemble-averaged raw moments M1..M5 and standard deviation, scaled and unscaled."""
    res = run_blocks(_moments_block, p["realizations"], block_size=p["block_size"],
                     workers=workers, checkpoint_dir=checkpoint_dir, progress=progress,
                     desc="ch2_moments", **_moments_kwargs(p))
    ens = list(p["ensembles"])
    data = {}
    for key, arr in (("raw", res["raw"]), ("scaled", res["scaled"])):
        data[f"{key}_mean"] = np.stack([arr[:e].mean(0) for e in ens])
        data[f"{key}_se"] = np.stack([arr[:e].std(0, ddof=1) / np.sqrt(e) for e in ens])
    # per-chain spread: Xi (unscaled std) and the scaled variance (Xi_r / M1_r)^2, whose
    # ensemble mean is what the thesis's Table 2.2 column "Xi^2" holds
    spread = {"xi_raw": res["std"][..., 0], "xi2_scaled": res["std"][..., 1] ** 2}
    for key, arr in spread.items():
        data[key] = np.stack([arr[:e].mean(0) for e in ens])
        data[f"{key}_se"] = np.stack([arr[:e].std(0, ddof=1) / np.sqrt(e) for e in ens])
    dims = ("ensemble", "distribution", "xi", "moment")
    return xr.Dataset(
        {
            **{k: (dims if k.startswith(("raw", "scaled")) else dims[:3], v)
               for k, v in data.items()},
            "fp_m1": (("realization", "distribution", "xi"), res["raw"][..., 0]),
        },
        coords=dict(ensemble=ens, distribution=list(p["distributions"]), xi=list(p["xi"]),
                    moment=np.arange(1, 6), realization=np.arange(p["realizations"])),
        attrs={"realizations": int(p["realizations"]),
               "description": "Sample moments of the mass distributions, averaged over chains"},
    )


# --------------------------------------------------------------------------------------------
# registry

_COMMON = dict(t_max=T_MAX, n_t=N_T, v0=V0)


SPECS = [
    DatasetSpec(
        name="ch2_moments", chapter=2, model_version=MODEL_VERSION,
        description="Moments of the three mass distributions (Tables 2.1-2.3)",
        profiles=profiles(dict(realizations=40, ensembles=[20, 40], block_size=20),
                           dict(realizations=10000, ensembles=[500, 10000], block_size=1000),
                           seed=20180, n=N, distributions=list(DISTRIBUTIONS), xi=list(XI)),
        build=build_moments, fingerprint=_moments_fingerprint,
        figures=("Table 2.1", "Table 2.2", "Table 2.3"),
    ),
    DatasetSpec(
        name="ch2_traces", chapter=2, model_version=MODEL_VERSION,
        description="Ensemble-mean impulse responses and velocity picking",
        profiles=profiles(dict(realizations=20, block_size=5),
                           dict(realizations=500, block_size=25),
                           seed=20180, distributions=list(DISTRIBUTIONS), xi=list(XI),
                           particles=list(PICK_PARTICLES), trace_particles=list(TRACE_PARTICLES),
                           **_COMMON),
        build=build_traces, fingerprint=_traces_fingerprint,
        figures=("Fig 2.5", "Fig 2.6", "Fig 2.7", "Fig 2.8", "Table 2.4", "Table 2.5", "Table 2.6"),
    ),
    DatasetSpec(
        name="ch2_traces_10000", chapter=2, model_version=MODEL_VERSION,
        description="10000-realization mean response, xi = 0.5 (Fig 2.6 a, b)",
        profiles=profiles(dict(realizations=40, first=20, block_size=10),
                           dict(realizations=10000, first=500, block_size=250),
                           seed=20180, xi=0.5, particles=list(TRACE_PARTICLES), **_COMMON),
        build=build_big, fingerprint=_big_fingerprint, figures=("Fig 2.6",),
    ),
    # Beyond the thesis: ten times the Fig 2.6 ensemble with the same seed, so realizations
    # 0..9999 (``u_mean_first``) are exactly those of ch2_traces_10000.
    DatasetSpec(
        name="ch2_traces_100000", chapter=2, model_version=MODEL_VERSION,
        description="100000-realization mean response, xi = 0.5 (Fig 2.6 beyond the thesis)",
        profiles=profiles(dict(realizations=400, first=40, block_size=40),
                           dict(realizations=100000, first=10000, block_size=1000),
                           seed=20180, xi=0.5, particles=list(TRACE_PARTICLES), **_COMMON),
        build=build_big, fingerprint=_big_fingerprint, figures=("Fig 2.6",),
    ),
    DatasetSpec(
        name="ch2_peaks", chapter=2, model_version=MODEL_VERSION,
        description="Peak arrival at every particle (Fig 2.7 f)",
        profiles=profiles(dict(realizations=10, block_size=5),
                           dict(realizations=500, block_size=100),
                           seed=20180, xi=list(XI), n=N, **_COMMON),
        build=build_peaks, fingerprint=_peaks_fingerprint, figures=("Fig 2.7",),
    ),
    DatasetSpec(
        name="ch2_spectral", chapter=2, model_version=MODEL_VERSION,
        description="Participation ratio, DOS, eigenmode energy, <Omega(k)>",
        profiles=profiles(dict(realizations=20, block_size=5),
                           dict(realizations=500, block_size=25),
                           seed=20180, xi=list(XI), n=N, v0=V0, bin_width=2.5 / 32,
                           omega_max=10.0),
        build=build_spectral, fingerprint=_spectral_fingerprint,
        figures=("Fig 2.9", "Fig 2.10", "Fig 2.11", "Fig 2.12", "Fig 2.13"),
    ),
    DatasetSpec(
        name="ch2_fft", chapter=2, model_version=MODEL_VERSION,
        description="Temporal and 2D FFT of single realizations (Fig 2.9)",
        profiles=profiles({}, {}, seed=20180, xi=[0.0, 0.01, 0.35], skip=5, omega_max=3.0,
                           **_COMMON),
        build=build_fft, fingerprint=_fft_fingerprint, figures=("Fig 2.9",),
    ),
    DatasetSpec(
        name="ch2_hertz", chapter=2, model_version=MODEL_VERSION,
        description="Nonlinear Hertz vs linearized chain (Figs 2.3, 2.4)",
        profiles=profiles(
            dict(v0_scan=list(np.round(np.logspace(-3, 0, 7), 6))),
            dict(v0_scan=list(np.round(np.logspace(-3, 0, 16), 6))),
            seed=20180, dt=0.00038147, cases=[[0.1, 100], [0.35, 130]],
            scan_xi=[0.1, 0.35, 0.5], scan_particles=[50, 100, 130, 200], **_COMMON),
        build=build_hertz, fingerprint=_hertz_fingerprint, figures=("Fig 2.3", "Fig 2.4"),
    ),
]

for _spec in SPECS:
    register(_spec, replace=True)
