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

Units are the thesis's scaled ones (Sect. 2.2.1, Eqs 2.2-2.6): masses in m0 = the mean mass
M1 (the unscaled masses have nominal mean 1; scaled masses are in units of their own chain's
mean), displacements in Delta0 = the static equilibrium overlap (the length scale of Eq 2.4,
Delta_o = 1), time in t0 = t_c = sqrt(M1 / (kappa_o Delta0^beta)) (Eq 2.5), so frequencies in
1/t0, particle velocities in Delta0/t0 and energies in m0 Delta0^2/t0^2. Particle numbers and
wavenumbers count the particle spacing d0 (Sects. 2.2.7-2.2.8: k is scaled by d, L = P d), so
picking velocities p / t are in d0/t0 (particles per t0).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from granwave_core.chain import (
    DISTRIBUTIONS,
    MARKERS,
    dominant_frequency,
    eigenmode_energy_impulse,
    eigenmodes,
    fft2d,
    frequency_bins,
    hertz_impulse,
    impulse_fields,
    participation_ratio,
    pick_markers,
    sample_masses,
    temporal_fft,
)
from granwave_core.datasets import DatasetSpec, Param, profiles
from granwave_core.ensemble import realization_rng
from granwave_core.stats import jackknife_blocks

MODEL_VERSION = "ch2-1"
N = 256
V0 = 0.05
T_MAX = 256.0
N_T = 8192
XI = (0.0, 0.1, 0.2, 0.35, 0.5, 0.8)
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


def _picks(t, u):
    """Picks (..., method, marker) of traces (..., T); NaN for undefined (NaN) traces."""
    flat = u.reshape(-1, u.shape[-1])
    ok = np.all(np.isfinite(flat), axis=1)
    out = np.full((flat.shape[0], 2, len(MARKERS)), np.nan)
    if ok.any():
        for i, method in enumerate(("sample", "interp")):
            out[ok, i] = pick_markers(t, flat[ok], method=method)
    return out.reshape(u.shape[:-1] + (2, len(MARKERS)))


def _trace_arguments(p):
    """Block arguments shared by the impulse-response ensembles."""
    return dict(seed=p["seed"], t_max=p["t_max"], n_t=p["n_t"], v0=p["v0"])


# --------------------------------------------------------------------------------------------
# ch2_traces: ensemble-averaged impulse responses at the picking particles (Figs 2.5-2.8,
# Tables 2.4-2.6)


def traces_block(realizations, *, seed, distributions, xis, particles, t_max, n_t, v0):
    """Sum of u(t) (Eq 2.31, scaled masses) over ``realizations`` at the picking particles for
    every distribution and xi; per realization <M1>, peak u of the first particle and (normal
    masses) the picks of its own trace."""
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
                u = impulse_fields(raw / raw.mean(), v0, t, particles=particles,
                                   velocity=False)[0]
                s[0, d, x] += u
                m1[i, d, x] = raw.mean()
                umax[i, d, x] = u[0].max()
                if dist == "normal":
                    picks[i, x] = _picks(t, u)
    return {"sum_u": s, "count": np.array([len(realizations)]), "fp_m1": m1, "fp_umax": umax,
            "picks_real": picks}


def traces_arguments(p):
    return dict(_trace_arguments(p), distributions=tuple(p["distributions"]),
                xis=tuple(p["xi"]), particles=tuple(p["particles"]))


def traces_reduce(p, res):
    """Ensemble-mean u(t) at the picking particles, picks on it, jackknife replicates."""
    t = time_grid(p["t_max"], p["n_t"])
    sums, counts = res["sum_u"], res["count"]
    mean = sums.sum(axis=0) / counts.sum()
    jk = jackknife_blocks(sums, counts)
    picks = _picks(t, mean)                       # (D, X, P, method, marker)
    picks_jk = _picks(t, jk)                      # (B, D, X, P, method, marker)
    trace_idx = [list(p["particles"]).index(q) for q in p["trace_particles"]]
    # one realization (normal, realization 0) for the "single realization" curves
    single = np.stack([impulse_fields(chain_masses(p["seed"], 0, "normal", xi), p["v0"], t,
                                      particles=p["trace_particles"], velocity=False)[0]
                       for xi in p["xi"]])
    coords = dict(distribution=list(p["distributions"]), xi=list(p["xi"]),
                  particle=list(p["particles"]), trace_particle=list(p["trace_particles"]),
                  rule=["sample", "interp"], marker=list(MARKERS), time=t,
                  block=np.arange(len(counts)), realization=np.arange(p["realizations"]))
    return xr.Dataset(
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


# --------------------------------------------------------------------------------------------
# ch2_traces_10000 (Fig 2.6 a, b) and ch2_traces_100000: xi = 0.5, normal masses


def big_block(realizations, *, seed, xi, particles, t_max, n_t, v0):
    """Sum of u(t) (Eq 2.31) over ``realizations`` of normal masses at one xi; peak u of the
    first particle per realization."""
    t = time_grid(t_max, n_t)
    s = np.zeros((1, len(particles), n_t))
    umax = np.empty(len(realizations))
    for i, r in enumerate(realizations):
        u = impulse_fields(chain_masses(seed, r, "normal", xi), v0, t, particles=particles,
                           velocity=False)[0]
        s[0] += u
        umax[i] = u[0].max()
    return {"sum_u": s, "count": np.array([len(realizations)]), "fp_umax": umax}


def big_arguments(p):
    return dict(_trace_arguments(p), xi=p["xi"], particles=tuple(p["particles"]))


def big_reduce(p, res):
    """Mean u(t) of ``realizations`` realizations (10000 for Fig 2.6, 100000 for the larger
    ensemble); the first ``first`` realizations are kept separately."""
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


def peaks_block(realizations, *, seed, xis, n, t_max, n_t, v0):
    """Sum of u(t) (Eq 2.31) at every particle over ``realizations`` for each xi; peak u of
    the middle particle per realization."""
    t = time_grid(t_max, n_t)
    s = np.zeros((1, len(xis), n, n_t))
    umax = np.empty((len(realizations), len(xis)))
    for x, xi in enumerate(xis):
        for i, r in enumerate(realizations):
            u = impulse_fields(chain_masses(seed, r, "normal", xi, n=n), v0, t,
                               velocity=False)[0]
            s[0, x] += u
            umax[i, x] = u[n // 2].max()
    return {"sum_u": s, "count": np.array([len(realizations)]), "fp_umax": umax}


def peaks_arguments(p):
    return dict(_trace_arguments(p), xis=tuple(p["xi"]), n=p["n"])


def peaks_reduce(p, res):
    """Peak time (both picking methods) of the mean trace of every particle, with jackknife."""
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


def spectral_block(realizations, *, seed, xis, n, v0, width, omega_max):
    """Binned sums of modes, participation ratio (Eq 2.35) and impulse energy (Eq A.5), and
    sums of <Omega(k)> (Eq 2.43) and its square, over ``realizations``."""
    edges = frequency_bins(width, omega_max)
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


def spectral_arguments(p):
    return dict(seed=p["seed"], xis=tuple(p["xi"]), n=p["n"], v0=p["v0"], width=p["bin_width"],
                omega_max=p["omega_max"])


def spectral_reduce(p, res):
    """Binned participation ratio, DOS and impulse energy; <Omega(k)> (Eqs 2.35, 2.43, A.5)."""
    edges = frequency_bins(p["bin_width"], p["omega_max"])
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


def fft_block(realizations, *, seed, xis, skip, omega_max, t_max, n_t, v0):
    """|FFT_t u_p| (particles after ``skip``) and |FFT_{x,t} u| of realization r of normal
    masses for each xi (Eq 2.31 at every particle); the peak u of particle 150 as fingerprint."""
    t = time_grid(t_max, n_t)
    dt = t[1] - t[0]
    out = {"tfft": [], "fft2d": [], "fp_umax": []}
    for r in realizations:
        rows = []
        for xi in xis:
            u = impulse_fields(chain_masses(seed, r, "normal", xi), v0, t, velocity=False)[0]
            om, tf = temporal_fft(u[skip:], dt, omega_max=omega_max)
            k, om2, f2 = fft2d(u, dt, omega_max=omega_max)
            rows.append((tf, f2, u[149].max()))
        for i, key in enumerate(out):
            out[key].append(np.stack([row[i] for row in rows]))
    out = {key: np.stack(v) for key, v in out.items()}
    out.update(omega=om[None], k=k[None], omega2=om2[None])
    return out


def fft_arguments(p):
    return dict(_trace_arguments(p), xis=tuple(p["xi"]), skip=p["skip"],
                omega_max=p["omega_max"])


def fft_reduce(p, res):
    """|FFT_t u_p| and |FFT_{x,t} u| of one realization for each xi (Fig 2.9)."""
    return xr.Dataset(
        {
            "tfft": (("xi", "particle", "omega"), res["tfft"][0].astype(np.float32)),
            "fft2d": (("xi", "k", "omega2"), res["fft2d"][0].astype(np.float32)),
            "fp_umax": (("realization", "xi"), res["fp_umax"]),
        },
        coords=dict(xi=list(p["xi"]), particle=np.arange(p["skip"] + 1, N + 1),
                    omega=res["omega"][0], k=res["k"][0], omega2=res["omega2"][0],
                    realization=[0]),
        attrs={"realizations": 1, "description": "FFTs of single realizations (realization 0)"},
    )


# --------------------------------------------------------------------------------------------
# ch2_hertz: nonlinear Hertz vs linearized chain (Figs 2.3, 2.4)


def hertz_block(realizations, *, seed, cases, dt, t_max, n_t, v0):
    """Fig 2.3: nonlinear Hertz (Eq 3.5, Verlet) and linearized (Eq 2.31 with the Hertz
    springs of Eq 3.10) u(t) of realization r of normal masses for each case (xi, particle)."""
    t = time_grid(t_max, n_t)
    out = {"u_hertz": [], "u_linear": [], "energy_drift": []}
    for r in realizations:
        for key in out:
            out[key].append([])
        for xi, particle in cases:
            m = chain_masses(seed, r, "normal", xi)
            nl = hertz_impulse(m, v0, t, dt=dt, particles=[particle], fit_dt=True)
            out["u_hertz"][-1].append(nl["u"].values[0])
            out["u_linear"][-1].append(impulse_fields(m, v0, t, particles=[particle],
                                                      stiffness="hertz", velocity=False)[0][0])
            out["energy_drift"][-1].append(nl.attrs.get("energy_drift", np.nan))
    out = {key: np.asarray(v, dtype=float) for key, v in out.items()}
    out["fp_umax"] = out["u_hertz"].max(axis=-1)
    return out


def hertz_arguments(p):
    return dict(seed=p["seed"], cases=tuple(tuple(c) for c in p["cases"]), dt=p["dt"],
                t_max=p["t_max"], n_t=p["n_t"], v0=p["v0"])


def hertz_reduce(p, res):
    """Fig 2.3 traces (the block) and Fig 2.4 peak differences u_peak(Hertz) - u_peak(linear)
    of realization 0 over the v0 scan (computed here: one deterministic chain per xi).

    The v0 scan lets contacts open (sonic-vacuum regime at large v0) and records where they did.
    """
    t = time_grid(p["t_max"], p["n_t"])
    cases = p["cases"]
    v0s = np.asarray(p["v0_scan"])
    parts = list(p["scan_particles"])
    peak_nl = np.empty((len(p["scan_xi"]), v0s.size, len(parts)))
    peak_lin = np.empty_like(peak_nl)
    opened = np.zeros((len(p["scan_xi"]), v0s.size), dtype=bool)
    for x, xi in enumerate(p["scan_xi"]):
        m = chain_masses(p["seed"], 0, "normal", xi)
        base = impulse_fields(m, 1.0, t, particles=parts, stiffness="hertz",
                              velocity=False)[0].max(axis=1)
        for j, v0 in enumerate(v0s):
            run = hertz_impulse(m, v0, t, dt=p["dt"], particles=parts, allow_opening=True,
                               fit_dt=True)
            peak_nl[x, j] = run["u"].values.max(axis=1)
            peak_lin[x, j] = base * v0  # the linear response is proportional to v0
            opened[x, j] = bool(run.attrs.get("opened", False))
    return xr.Dataset(
        {
            "u_hertz": (("case", "time"), res["u_hertz"][0].astype(np.float32)),
            "u_linear": (("case", "time"), res["u_linear"][0].astype(np.float32)),
            "energy_drift": (("case",), res["energy_drift"][0]),
            "peak_hertz": (("scan_xi", "v0", "scan_particle"), peak_nl),
            "peak_linear": (("scan_xi", "v0", "scan_particle"), peak_lin),
            "opened": (("scan_xi", "v0"), opened),
            "fp_umax": (("realization", "case"), res["fp_umax"]),
        },
        coords=dict(case=[f"xi={xi}, particle {q}" for xi, q in cases],
                    case_xi=("case", [c[0] for c in cases]),
                    case_particle=("case", [c[1] for c in cases]),
                    time=t, scan_xi=list(p["scan_xi"]), v0=v0s, scan_particle=parts,
                    realization=[0]),
        attrs={"realizations": 1, "v0": p["v0"], "dt_requested": p["dt"],
               "description": "Nonlinear Hertz (Eq 3.5) vs linearized (Eq 2.14) chain"},
    )


# --------------------------------------------------------------------------------------------
# ch2_moments: moments of the mass distributions (Tables 2.1-2.3)


def moments_block(realizations, *, seed, distributions, xis, n):
    """Raw moments M1..M5 and standard deviations of each realization's masses, unscaled and
    scaled by their own mean (App. C)."""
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
    return {"raw": raw, "scaled": scaled, "std": std, "fp_m1": raw[..., 0]}


def moments_arguments(p):
    return dict(seed=p["seed"], distributions=tuple(p["distributions"]), xis=tuple(p["xi"]),
                n=p["n"])


def moments_reduce(p, res):
    """Ensemble-averaged raw moments M1..M5 and standard deviation, scaled and unscaled."""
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
            "fp_m1": (("realization", "distribution", "xi"), res["fp_m1"]),
        },
        coords=dict(ensemble=ens, distribution=list(p["distributions"]), xi=list(p["xi"]),
                    moment=np.arange(1, 6), realization=np.arange(p["realizations"])),
        attrs={"realizations": int(p["realizations"]),
               "description": "Sample moments of the mass distributions, averaged over chains"},
    )


# --------------------------------------------------------------------------------------------
# metadata of the stored variables (units: see the module docstring) and settable parameters


def _var(long_name, units, reference, symbol=""):
    return dict(long_name=long_name, units=units, symbol=symbol, reference=reference)


_XI = _var("disorder parameter: standard deviation of the (unscaled) mass distribution",
           "1", "Sect 2.2.6; Eq 2.34", "\\xi")
_TIME = _var("time", "t0", "Sect 2.3 (output grid t = linspace(0, t_max, n_t))", "t")
_PARTICLE = _var("particle number p (1 = the particle given the impulse, next to the left wall)",
                 "1", "Sect 2.2; Eq 2.28", "p")
_REALIZATION = _var("realization number r (its masses come from the random stream (seed, r))",
                    "1", "Sect 2.2.6")
_BLOCK = _var("block of consecutive realizations, the unit of the delete-one-block jackknife",
              "1", "Sect 2.3 (our uncertainty estimate)")
_BLOCK_COUNT = _var("number of realizations in the block", "1", "Sect 2.3")
_DISTRIBUTION = _var("mass distribution (normal, uniform or binary; first two moments matched)",
                     "1", "Sect 2.2.6; App. C")
_RULE = _var("picking rule: 'sample' = first output sample past the threshold (the thesis's "
             "rule), 'interp' = linear interpolation between samples (parabola vertex for the "
             "peak)", "1", "Sect 2.3.4")
_MARKER = _var("reference point of the coherent front: first time at 5 %, 10 %, 70 %, 90 % of "
               "the peak (rising side), the peak, the first zero crossing after the peak", "1",
               "Sect 2.3.4; Table 2.4")


def _jk(of, units, reference, symbol=""):
    return _var(f"delete-one-block jackknife replicates of {of} (block b left out)", units,
                reference, symbol)


_TRACES_VARIABLES = {
    "distribution": _DISTRIBUTION, "xi": _XI, "particle": _PARTICLE,
    "trace_particle": _var("particle whose displacement is stored (a subset of particle)", "1",
                           "Figs 2.5, 2.6", "p"),
    "rule": _RULE, "marker": _MARKER, "time": _TIME, "block": _BLOCK,
    "realization": _REALIZATION,
    "u_mean": _var("ensemble-averaged displacement of the particle (masses scaled by each "
                   "chain's own mean)", "Delta0", "Eq 2.31; Figs 2.5, 2.6",
                   "\\langle u^{(p)} \\rangle"),
    "u_single": _var("displacement of one chain (realization 0, normal masses)", "Delta0",
                     "Eq 2.31; Figs 2.5, 2.6 (red curves)", "u^{(p)}"),
    "pick": _var("arrival time of each front marker on the ensemble-averaged displacement",
                 "t0", "Sect 2.3.4; Tables 2.4-2.6; Figs 2.7, 2.8", "t_p"),
    "pick_jk": _jk("pick", "t0", "Tables 2.4-2.6", "t_p"),
    "pick_real": _var("arrival time of each front marker on each normal-mass chain's own "
                      "displacement (to compare averaging orders)", "t0",
                      "Sect 2.3.4; Tables 2.4, 2.6", "t_p"),
    "block_count": _BLOCK_COUNT,
    "fp_m1": _var("verification fingerprint: sample mean of the unscaled masses of each chain",
                  "m0", "Table 2.2", "\\tilde M_1"),
    "fp_umax": _var("verification fingerprint: peak displacement of the first picking particle "
                    "in each chain", "Delta0", "Eq 2.31"),
}

_BIG_VARIABLES = {
    "particle": _PARTICLE, "time": _TIME, "rule": _RULE, "marker": _MARKER, "block": _BLOCK,
    "realization": _REALIZATION,
    "u_mean": _var("ensemble-averaged displacement over all realizations (normal masses scaled "
                   "by each chain's mean)", "Delta0", "Eq 2.31; Fig 2.6(a, b)",
                   "\\langle u^{(p)} \\rangle"),
    "u_mean_first": _var("ensemble-averaged displacement over the first `first` realizations "
                         "(the smaller ensemble of Fig 2.6)", "Delta0", "Eq 2.31; Fig 2.6(a, b)",
                         "\\langle u^{(p)} \\rangle"),
    "pick": _var("arrival time of each front marker on the ensemble-averaged displacement",
                 "t0", "Sect 2.3.4; Fig 2.6", "t_p"),
    "pick_jk": _jk("pick", "t0", "Sect 2.3.4", "t_p"),
    "block_count": _BLOCK_COUNT,
    "fp_umax": _var("verification fingerprint: peak displacement of the first particle in each "
                    "chain", "Delta0", "Eq 2.31"),
}

_PEAKS_VARIABLES = {
    "xi": _XI, "particle": _PARTICLE, "rule": _RULE, "block": _BLOCK,
    "realization": _REALIZATION,
    "t_peak": _var("arrival time of the peak of the ensemble-averaged displacement (normal "
                   "masses) at every particle; the picking velocity is p / t_peak", "t0",
                   "Sect 2.3.4; Fig 2.7(f)", "t_p"),
    "t_peak_jk": _jk("t_peak", "t0", "Fig 2.7(f)", "t_p"),
    "block_count": _BLOCK_COUNT,
    "fp_umax": _var("verification fingerprint: peak displacement of the middle particle "
                    "(N // 2 + 1) in each chain", "Delta0", "Eq 2.31"),
}

_SPECTRAL_VARIABLES = {
    "xi": _XI,
    "omega": _var("centre of the frequency bin", "1/t0", "Sects 2.3.7-2.3.8 (bin width 0.0781)",
                  "\\omega"),
    "omega_edge": _var("edges of the frequency bins (the last bin also holds every mode above "
                       "the last edge)", "1/t0", "Sects 2.3.7-2.3.8", "\\omega"),
    "k": _var("wavenumber of the sinusoidal initial velocity sin(k i), k = n pi / (N + 1)",
              "1/d0", "Eqs 2.32, 2.43", "k"),
    "block": _BLOCK, "realization": _REALIZATION,
    "dos": _var("density of states: modes per bin divided by realizations x N x bin width "
                "(unit integral)", "t0", "Sect 2.3.8; Fig 2.13(a)", "DOS"),
    "mode_count": _var("number of eigenmodes in the bin, summed over realizations (the last bin "
                       "includes the modes above omega_max)", "1", "Sect 2.3.8"),
    "p_mean": _var("mean participation ratio of the eigenmodes in the bin, i.e. the "
                   "localization length L = P d0 in particle spacings", "1",
                   "Eq 2.35; Sect 2.3.7; Figs 2.11, 2.12", "\\langle P \\rangle"),
    "p_mean_jk": _jk("p_mean", "1", "Figs 2.11, 2.12", "\\langle P \\rangle"),
    "energy": _var("impulse energy of the eigenmodes in the bin, summed over the bin's modes and "
                   "averaged over realizations", "m0 Delta0^2/t0^2",
                   "Eq A.5; Sect 2.3.8; Fig 2.13(b)", "\\langle E_{tot} \\rangle"),
    "e_mode_jk": _jk("the mean impulse energy per eigenmode in the bin (bin energy / mode count)",
                     "m0 Delta0^2/t0^2", "Eq A.5; Fig 2.13(b)", "E_{tot}"),
    "omega_k": _var("ensemble mean of the dominant frequency Omega(k): first moment over "
                    "frequency of the eigenmode energies of the initial velocity sin(k i)",
                    "1/t0", "Eqs 2.42-2.43; Figs 2.9(b), 2.10", "\\langle \\Omega(k) \\rangle"),
    "omega_k_se": _var("standard error of omega_k (sample standard deviation over realizations "
                       "/ sqrt(realizations))", "1/t0", "Eq 2.43; Fig 2.10"),
    "fp_p1": _var("verification fingerprint: participation ratio of the lowest eigenmode of each "
                  "chain", "1", "Eq 2.35", "P_1"),
    "fp_omega_max": _var("verification fingerprint: highest eigenfrequency of each chain",
                         "1/t0", "Eq 2.20", "\\omega_N"),
}

_FFT_VARIABLES = {
    "xi": _XI,
    "particle": _var("particle number p (the first `skip` particles, near the source, are left "
                     "out)", "1", "Sect 2.3.5", "p"),
    "omega": _var("angular frequency of the temporal Fourier transform", "1/t0",
                  "Sect 2.3.5; Fig 2.9(a, c)", "\\omega"),
    "k": _var("wavenumber of the spatial Fourier transform, 2 pi m / N", "1/d0",
              "Fig 2.9(b, d)", "k"),
    "omega2": _var("angular frequency of the space-time (2D) Fourier transform", "1/t0",
                   "Fig 2.9(b, d)", "\\omega"),
    "realization": _REALIZATION,
    "tfft": _var("amplitude of the temporal Fourier transform of each particle's displacement, "
                 "dt |FFT_t u_p|, one chain (realization 0, normal masses)", "Delta0 t0",
                 "Sect 2.3.5; Fig 2.9(a, c)"),
    "fft2d": _var("amplitude of the space-time Fourier transform of the displacement, "
                  "|U(k, omega)| (particle spacing d0), one chain (realization 0)",
                  "Delta0 d0 t0", "Eq 2.19; Sect 2.3.5; Fig 2.9(b, d)", "|\\mathcal{U}|"),
    "fp_umax": _var("verification fingerprint: peak displacement of particle 150 in each chain",
                    "Delta0", "Eq 2.31"),
}

_HERTZ_VARIABLES = {
    "case": _var("Fig 2.3 case: disorder and recorded particle", "1", "Fig 2.3"),
    "case_xi": _var("disorder parameter of the case", "1", "Fig 2.3", "\\xi"),
    "case_particle": _var("particle recorded in the case", "1", "Fig 2.3", "p"),
    "time": _TIME,
    "scan_xi": _var("disorder parameter of the impulse scan", "1", "Fig 2.4", "\\xi"),
    "v0": _var("initial velocity of particle 1 in the impulse scan", "Delta0/t0",
               "Eq 2.28; Fig 2.4", "v_o"),
    "scan_particle": _var("particle of the impulse scan", "1", "Fig 2.4", "p"),
    "realization": _REALIZATION,
    "u_hertz": _var("displacement of the nonlinear Hertz chain (velocity Verlet), one chain "
                    "(realization 0, normal masses)", "Delta0",
                    "Eq 3.5 with Eqs 2.12-2.13; Sect 2.3.1; Fig 2.3", "u^{(p)}"),
    "u_linear": _var("displacement of the same chain linearized about the pre-compressed state",
                     "Delta0", "Eqs 2.14, 2.31; Fig 2.3", "u^{(p)}"),
    "energy_drift": _var("largest relative change of the total energy of the Hertz run, "
                         "max_t |E(t) - E(0)| / (E(0) - E_static)", "1",
                         "Sect 2.3.1 (integration check)"),
    "peak_hertz": _var("peak displacement of the nonlinear Hertz chain in the time window",
                       "Delta0", "Sect 2.3.1; Fig 2.4", "u^{(p)}_{peak(hertz)}"),
    "peak_linear": _var("peak displacement of the linearized chain in the time window (v0 times "
                        "that of a unit impulse)", "Delta0", "Sect 2.3.1; Fig 2.4",
                        "u^{(p)}_{peak(linear)}"),
    "opened": _var("whether a contact opened (overlap <= 0, sonic vacuum) during the run", "1",
                   "Sect 2.2.5; Fig 2.4"),
    "fp_umax": _var("verification fingerprint: peak of u_hertz of each case", "Delta0",
                    "Eq 3.5"),
}

_MOMENTS_VARIABLES = {
    "ensemble": _var("ensemble size: the first this many realizations are averaged", "1",
                     "Tables 2.1-2.3"),
    "distribution": _DISTRIBUTION, "xi": _XI,
    "moment": _var("order n of the raw sample moment M_n = (1/N) sum_i m_i^n", "1",
                   "App. C; Eq C.1", "n"),
    "realization": _REALIZATION,
    # the n-th raw moment is in m0^n, n the moment coordinate: one units string cannot say it,
    # so units are "1" (numbers in the unit m0^n) and the long name says which power
    "raw_mean": _var("ensemble mean of the raw sample moment M_n of the unscaled masses, in "
                     "units of m0^n for moment n", "1", "Table 2.2; App. C",
                     "\\langle \\tilde M_n \\rangle"),
    "raw_se": _var("standard error of raw_mean over the ensemble, in units of m0^n for moment n",
                   "1", "Table 2.2"),
    "scaled_mean": _var("ensemble mean of the raw sample moment M_n of the masses scaled by each "
                        "chain's own mean", "1", "Tables 2.1, 2.3; App. C",
                        "\\langle M_n \\rangle"),
    "scaled_se": _var("standard error of scaled_mean over the ensemble", "1", "Tables 2.1, 2.3"),
    "xi_raw": _var("ensemble mean of each chain's sample standard deviation of the unscaled "
                   "masses (ddof = 1)", "m0", "Table 2.2", "\\tilde \\Xi"),
    "xi_raw_se": _var("standard error of xi_raw over the ensemble", "m0", "Table 2.2"),
    "xi2_scaled": _var("ensemble mean of each chain's sample variance of the scaled masses "
                       "(ddof = 1), the thesis's column Xi^2", "1", "Table 2.2", "\\Xi^2"),
    "xi2_scaled_se": _var("standard error of xi2_scaled over the ensemble", "1", "Table 2.2"),
    "fp_m1": _var("verification fingerprint: sample mean of the unscaled masses of each chain",
                  "m0", "Table 2.2", "\\tilde M_1"),
}


#: Limits of a custom dataset on the reference machine (2 cores, 24 GiB).
MAX_SOLVES = 1_000_000  # chain solutions of the thesis's size (N = 256, n_t = 8192): 0.1-0.2 s
MAX_FLOATS = 500_000_000  # float64 block sums (4 GB; the jackknife needs as much again)
MAX_VERLET_STEPS = 10_000_000_000  # Hertz time steps of N = 256 particles, all runs (~1 h)
MAX_RUN_STEPS = 200_000_000  # of one run (the default max_steps of hertz_impulse)


def _limit(what: str, found: float, limit: float) -> None:
    if found > limit:
        raise ValueError(f"{what} must be <= {limit:.3g} on 2 cores / 24 GiB, got {found:.3g}")


def _feasible(p, solves, floats) -> None:
    """Refuse a dataset needing more than MAX_SOLVES chain solutions (``solves`` of N particles
    and n_t times, scaled to the thesis's N = 256, n_t = 8192) or MAX_FLOATS block sums."""
    scale = (p.get("n", N) / N) ** 2 * max(1.0, p.get("n_t", N_T) / N_T)
    _limit("chain solutions (scaled to N = 256, n_t = 8192)", solves * scale, MAX_SOLVES)
    _limit("float64 block sums", floats, MAX_FLOATS)


def _blocks(p) -> int:
    """Number of blocks; the delete-one-block jackknife needs at least two."""
    r, bs = p["realizations"], p["block_size"]
    if r <= bs:
        raise ValueError(f"realizations must exceed block_size (at least 2 blocks for the "
                         f"jackknife), got realizations = {r}, block_size = {bs}")
    return -(-r // bs)


def _check_masses(p) -> None:
    """Binary masses 1 +- xi need xi < 1 (uniform ones beyond 1/sqrt 3 are stored as NaN)."""
    if "binary" in p["distributions"] and max(p["xi"]) >= 1.0:
        raise ValueError(f"binary masses need every xi < 1, got xi = {p['xi']}")


def _check_moments(p) -> None:
    _check_masses(p)
    big = [e for e in p["ensembles"] if e > p["realizations"]]
    if big:
        raise ValueError(f"ensembles must be <= realizations = {p['realizations']}, got {big}")


def _check_traces(p) -> None:
    _check_masses(p)
    missing = [q for q in p["trace_particles"] if q not in p["particles"]]
    if missing:
        raise ValueError(f"trace_particles must be among particles = {p['particles']}, "
                         f"got {missing}")
    d, x, q = len(p["distributions"]), len(p["xi"]), len(p["particles"])
    _feasible(p, p["realizations"] * d * x,
              _blocks(p) * d * x * q * p["n_t"] + p["realizations"] * x * q * 2 * len(MARKERS))


def _check_big(p) -> None:
    bs, first, r = p["block_size"], p["first"], p["realizations"]
    if first % bs or not bs <= first <= r:
        raise ValueError(f"first must be a multiple of block_size = {bs} in [{bs}, "
                         f"realizations = {r}], got {first}")
    _feasible(p, r, _blocks(p) * len(p["particles"]) * p["n_t"])


def _check_peaks(p) -> None:
    x = len(p["xi"])
    _feasible(p, p["realizations"] * x, _blocks(p) * x * p["n"] * p["n_t"])


def _check_spectral(p) -> None:
    x, bins = len(p["xi"]), frequency_bins(p["bin_width"], p["omega_max"]).size - 1
    _feasible(p, p["realizations"] * x, _blocks(p) * x * (3 * bins + 2 * p["n"]))


def _check_hertz(p) -> None:
    steps = p["t_max"] / p["dt"]
    runs = len(p["cases"]) + len(p["scan_xi"]) * len(p["v0_scan"])
    _limit("Hertz time steps of one run (t_max / dt)", steps, MAX_RUN_STEPS)
    _limit("Hertz time steps of all runs (runs x t_max / dt)", runs * steps, MAX_VERLET_STEPS)


_SEED = Param("root seed of the ensemble: realization r of distribution d draws its masses from "
              "SeedSequence(seed, spawn_key=(r, d)) (Sect 2.2.6)", "int", lo=0)
_XIS = Param("disorder parameters xi, the standard deviation of the masses (Sect 2.2.6, Eq 2.34; "
             "thesis 0-0.8; normal masses are truncated to b > 0, uniform ones exist only for "
             "xi < 1/sqrt 3, binary ones for xi < 1)", "floats", lo=0.0, hi=1.0, min_len=1,
             max_len=12)
_REALIZATIONS = Param("number of chains in the ensemble, the thesis's 'ensembles' (Sect 2.2.6)",
                      "int", lo=2, hi=100_000)
_BLOCK_SIZE = Param("realizations per block of the delete-one-block jackknife (our choice; part "
                    "of the dataset's definition)", "int", lo=1, hi=100_000)
_N = Param("chain length N, the number of moving particles between the fixed walls "
           "(Sect 2.3: N = 256)", "int", lo=2, hi=1024)
_V0 = Param("impulse v_o: initial velocity of particle 1 (Eq 2.28; thesis 0.05; the linear "
            "response is proportional to it)", "float", lo=1e-6, hi=1.0, units="Delta0/t0")
_T_MAX = Param("end of the time window t_max (Sect 2.3: 256, when the pulse reaches particle "
               "256)", "float", lo=1.0, hi=4096.0, units="t0")
_N_T = Param("number of output times in [0, t_max] (8192: the thesis's dt = 0.0312)", "int",
             lo=64, hi=65_536)
_PARTICLES = Param("particles p at which the displacement is picked (Sect 2.3.4: 130 ... 247)",
                   "ints", lo=1, hi=N, min_len=1, max_len=32)
_TRACE_PARTICLES = Param("particles whose ensemble-averaged displacement is stored (Figs 2.5, "
                         "2.6: 150 and 220); must be among the particles", "ints", lo=1, hi=N,
                         min_len=1, max_len=8)

_DISTRIBUTIONS = Param("mass distributions (Sect 2.2: normal, uniform, binary)", "strs",
                       choices=DISTRIBUTIONS, min_len=1, max_len=3)
_TRACES_PARAMETERS = dict(
    seed=_SEED, xi=_XIS, particles=_PARTICLES, trace_particles=_TRACE_PARTICLES, t_max=_T_MAX,
    n_t=_N_T, v0=_V0, realizations=_REALIZATIONS, block_size=_BLOCK_SIZE,
    distributions=_DISTRIBUTIONS)
_BIG_PARAMETERS = dict(
    seed=_SEED, t_max=_T_MAX, n_t=_N_T, v0=_V0, block_size=_BLOCK_SIZE,
    particles=Param("particles whose displacement is averaged and picked (Fig 2.6: 150, 220)",
                    "ints", lo=1, hi=N, min_len=1, max_len=8),
    xi=Param("disorder parameter xi of the normal masses (Fig 2.6(a, b): 0.5)", "float",
             lo=0.0, hi=1.0),
    realizations=Param("number of chains in the ensemble (Fig 2.6: 10000)", "int", lo=2,
                       hi=1_000_000),
    first=Param("size of the smaller ensemble kept separately, the first realizations "
                "(Fig 2.6: 500); a multiple of block_size", "int", lo=1, hi=1_000_000))
_PEAKS_PARAMETERS = dict(seed=_SEED, xi=_XIS, n=_N, t_max=_T_MAX, n_t=_N_T, v0=_V0,
                         realizations=_REALIZATIONS, block_size=_BLOCK_SIZE)
_SPECTRAL_PARAMETERS = dict(
    seed=_SEED, xi=_XIS, n=_N, v0=_V0, realizations=_REALIZATIONS, block_size=_BLOCK_SIZE,
    bin_width=Param("width of the frequency bins (Sects 2.3.7-2.3.8: 0.0781)", "float",
                    lo=0.001, hi=1.0, units="1/t0"),
    omega_max=Param("upper end of the frequency bins; modes above it are counted in the last "
                    "bin (the highest eigenfrequency grows as the lightest mass shrinks)",
                    "float", lo=0.5, hi=100.0, units="1/t0"))
_FFT_PARAMETERS = dict(
    seed=_SEED, xi=_XIS, t_max=_T_MAX, n_t=_N_T, v0=_V0,
    skip=Param("particles next to the source left out of the temporal FFT (Sect 2.3.5: 5)",
               "int", lo=0, hi=N - 1),
    omega_max=Param("highest angular frequency kept (Fig 2.9: 3; the Nyquist frequency is "
                    "pi / dt)", "float", lo=0.1, hi=1000.0, units="1/t0"))
_HERTZ_PARAMETERS = dict(
    seed=_SEED, t_max=_T_MAX, n_t=_N_T,
    v0=Param("impulse v_o of the Fig 2.3 runs (Eq 2.28; thesis 0.05); a run whose contacts "
             "open stops with an error", "float", lo=1e-6, hi=1.0, units="Delta0/t0"),
    dt=Param("time step of the velocity-Verlet integration of the Hertz chain (Sect 2.3.1: "
             "0.00038147); the step used is the largest one <= dt that divides the output "
             "spacing; steps above the stability limit are refused", "float", lo=1e-5,
             hi=0.005, units="t0"),
    scan_xi=Param("disorder parameters of the impulse scan (Fig 2.4: 0.1, 0.35, 0.5)", "floats",
                  lo=0.0, hi=1.0, min_len=1, max_len=12),
    scan_particles=Param("particles of the impulse scan (Fig 2.4)", "ints", lo=1, hi=N,
                         min_len=1, max_len=32),
    v0_scan=Param("impulses v_o of the scan of Fig 2.4 (contacts may open)", "floats",
                  lo=1e-6, hi=1.0, min_len=1, max_len=64, units="Delta0/t0"))
_MOMENTS_PARAMETERS = dict(
    seed=_SEED, xi=_XIS, block_size=_BLOCK_SIZE, distributions=_DISTRIBUTIONS,
    n=Param("chain length N: masses per chain (Sect 2.3: 256)", "int", lo=2, hi=100_000),
    realizations=Param("number of chains (Tables 2.2, 2.3: 500 and 10000)", "int", lo=2,
                       hi=200_000),
    ensembles=Param("ensemble sizes averaged (the first realizations; Tables 2.1-2.3: 500, "
                    "10000), each <= realizations", "ints", lo=2, hi=200_000, min_len=1,
                    max_len=8))


# --------------------------------------------------------------------------------------------
# declarations

_COMMON = dict(t_max=T_MAX, n_t=N_T, v0=V0)


SPECS = [
    DatasetSpec(
        name="ch2_moments", chapter=2, model_version=MODEL_VERSION,
        description="Moments of the three mass distributions (Tables 2.1-2.3)",
        profiles=profiles(dict(realizations=40, ensembles=[20, 40], block_size=20),
                           dict(realizations=10000, ensembles=[500, 10000], block_size=1000),
                           seed=20180, n=N, distributions=list(DISTRIBUTIONS), xi=list(XI)),
        block=moments_block, arguments=moments_arguments, reduce=moments_reduce,
        fingerprint=("fp_m1",), figures=("Table 2.1", "Table 2.2", "Table 2.3"),
        variables=_MOMENTS_VARIABLES, parameters=_MOMENTS_PARAMETERS, check=_check_moments,
    ),
    DatasetSpec(
        name="ch2_traces", chapter=2, model_version=MODEL_VERSION,
        description="Ensemble-mean impulse responses and velocity picking",
        profiles=profiles(dict(realizations=20, block_size=5),
                           dict(realizations=500, block_size=25),
                           seed=20180, distributions=list(DISTRIBUTIONS), xi=list(XI),
                           particles=list(PICK_PARTICLES), trace_particles=list(TRACE_PARTICLES),
                           **_COMMON),
        block=traces_block, arguments=traces_arguments, reduce=traces_reduce,
        fingerprint=("fp_m1", "fp_umax"),
        figures=("Fig 2.5", "Fig 2.6", "Fig 2.7", "Fig 2.8", "Table 2.4", "Table 2.5", "Table 2.6"),
        variables=_TRACES_VARIABLES, parameters=_TRACES_PARAMETERS, check=_check_traces,
    ),
    DatasetSpec(
        name="ch2_traces_10000", chapter=2, model_version=MODEL_VERSION,
        description="10000-realization mean response, xi = 0.5 (Fig 2.6 a, b)",
        profiles=profiles(dict(realizations=40, first=20, block_size=10),
                           dict(realizations=10000, first=500, block_size=250),
                           seed=20180, xi=0.5, particles=list(TRACE_PARTICLES), **_COMMON),
        block=big_block, arguments=big_arguments, reduce=big_reduce, fingerprint=("fp_umax",),
        figures=("Fig 2.6",),
        variables=_BIG_VARIABLES, parameters=_BIG_PARAMETERS, check=_check_big,
    ),
    # Beyond the thesis: ten times the Fig 2.6 ensemble with the same seed, so realizations
    # 0..9999 (``u_mean_first``) are exactly those of ch2_traces_10000.
    DatasetSpec(
        name="ch2_traces_100000", chapter=2, model_version=MODEL_VERSION,
        description="100000-realization mean response, xi = 0.5 (Fig 2.6 beyond the thesis)",
        profiles=profiles(dict(realizations=400, first=40, block_size=40),
                           dict(realizations=100000, first=10000, block_size=1000),
                           seed=20180, xi=0.5, particles=list(TRACE_PARTICLES), **_COMMON),
        block=big_block, arguments=big_arguments, reduce=big_reduce, fingerprint=("fp_umax",),
        figures=("Fig 2.6",),
        variables=_BIG_VARIABLES, parameters=_BIG_PARAMETERS, check=_check_big,
    ),
    # Beyond the thesis: ten times the Table 2.6 ensemble at the far pair only (E15), at the
    # end points of the disordered range (the end-to-end change; xi = 0 is deterministic and in
    # ch2_traces), same seed, so realizations 0..499 are exactly those of ch2_traces.
    DatasetSpec(
        name="ch2_far_pairs", chapter=2, model_version=MODEL_VERSION,
        description="Picks at particles 240 and 247, xi = 0.1 and 0.8, 5000 realizations (E15)",
        profiles=profiles(dict(realizations=40, block_size=10),
                           dict(realizations=5000, block_size=250),
                           seed=20180, distributions=["normal"], xi=[0.1, 0.8],
                           particles=[240, 247], trace_particles=[240, 247], **_COMMON),
        block=traces_block, arguments=traces_arguments, reduce=traces_reduce,
        fingerprint=("fp_m1", "fp_umax"), figures=("Table 2.6",),
        variables=_TRACES_VARIABLES, parameters=_TRACES_PARAMETERS, check=_check_traces,
    ),
    DatasetSpec(
        name="ch2_peaks", chapter=2, model_version=MODEL_VERSION,
        description="Peak arrival at every particle (Fig 2.7 f)",
        profiles=profiles(dict(realizations=10, block_size=5),
                           dict(realizations=500, block_size=100),
                           seed=20180, xi=list(XI), n=N, **_COMMON),
        block=peaks_block, arguments=peaks_arguments, reduce=peaks_reduce,
        fingerprint=("fp_umax",), figures=("Fig 2.7",),
        variables=_PEAKS_VARIABLES, parameters=_PEAKS_PARAMETERS, check=_check_peaks,
    ),
    DatasetSpec(
        name="ch2_spectral", chapter=2, model_version=MODEL_VERSION,
        description="Participation ratio, DOS, eigenmode energy, <Omega(k)>",
        profiles=profiles(dict(realizations=20, block_size=5),
                           dict(realizations=500, block_size=25),
                           seed=20180, xi=list(XI), n=N, v0=V0, bin_width=2.5 / 32,
                           omega_max=10.0),
        block=spectral_block, arguments=spectral_arguments, reduce=spectral_reduce,
        fingerprint=("fp_p1", "fp_omega_max"),
        figures=("Fig 2.9", "Fig 2.10", "Fig 2.11", "Fig 2.12", "Fig 2.13"),
        variables=_SPECTRAL_VARIABLES, parameters=_SPECTRAL_PARAMETERS, check=_check_spectral,
    ),
    # Beyond the thesis: four times the Fig 2.13 ensemble (the energy-peak trend is within 3 SE
    # at 500), same seed, so realizations 0..499 are exactly those of ch2_spectral.
    DatasetSpec(
        name="ch2_spectral_2000", chapter=2, model_version=MODEL_VERSION,
        description="ch2_spectral with 2000 realizations (Fig 2.13 b trend)",
        profiles=profiles(dict(realizations=20, block_size=5),
                           dict(realizations=2000, block_size=100),
                           seed=20180, xi=list(XI), n=N, v0=V0, bin_width=2.5 / 32,
                           omega_max=10.0),
        block=spectral_block, arguments=spectral_arguments, reduce=spectral_reduce,
        fingerprint=("fp_p1", "fp_omega_max"), figures=("Fig 2.13",),
        variables=_SPECTRAL_VARIABLES, parameters=_SPECTRAL_PARAMETERS, check=_check_spectral,
    ),
    DatasetSpec(
        name="ch2_fft", chapter=2, model_version=MODEL_VERSION,
        description="Temporal and 2D FFT of single realizations (Fig 2.9)",
        profiles=profiles({}, {}, seed=20180, xi=[0.0, 0.01, 0.35], skip=5, omega_max=3.0,
                           **_COMMON),
        block=fft_block, arguments=fft_arguments, reduce=fft_reduce, count=1, block_size=1,
        fingerprint=("fp_umax",), figures=("Fig 2.9",),
        variables=_FFT_VARIABLES, parameters=_FFT_PARAMETERS,
    ),
    DatasetSpec(
        name="ch2_hertz", chapter=2, model_version=MODEL_VERSION,
        description="Nonlinear Hertz vs linearized chain (Figs 2.3, 2.4)",
        profiles=profiles(
            dict(v0_scan=list(np.round(np.logspace(-3, 0, 7), 6))),
            dict(v0_scan=list(np.round(np.logspace(-3, 0, 16), 6))),
            seed=20180, dt=0.00038147, cases=[[0.1, 100], [0.35, 130]],
            scan_xi=[0.1, 0.35, 0.5], scan_particles=[50, 100, 130, 200], **_COMMON),
        block=hertz_block, arguments=hertz_arguments, reduce=hertz_reduce, count=1,
        block_size=1, fingerprint=("fp_umax",), figures=("Fig 2.3", "Fig 2.4"),
        variables=_HERTZ_VARIABLES, parameters=_HERTZ_PARAMETERS, check=_check_hertz,
    ),
]
