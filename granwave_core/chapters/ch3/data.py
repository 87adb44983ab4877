"""Chapter 3 datasets: energy propagation with distance and across wavenumbers (Sect. 3.4).

Model: linearized Hertz chain (Eq 3.10) with kappa from Eq B.7 / 2.12 (the Hertz form with
radius ~ b^(1/3); ``stiffness="hertz-3.6"`` gives the Eq 3.6 form), normal masses scaled by each
realization's own mean, fixed walls, exact eigenmode solution with the source-mass factor
(see ``chain.modes``). Energies: ``chain.energy`` (matrix split, Eq 3.33).

Choices where the thesis is silent (also stated in the book):

* Time grids follow Chapter 2's ``linspace(0, t_max, 2^k)``: ``linspace(0, 1024, 8192)``
  (dt = 0.125015, printed "0.1250") for the first-particle impulse and ``linspace(0, 1024,
  4096)`` (dt = 0.250061, printed "0.2501"; an exact 0.25 would print 0.2500) for the centre
  impulse. A snapshot "t ~ 875" is the grid sample nearest to 875.
* Only the time samples a figure needs are synthesized: all 8192 samples for the source
  particle (Fig 3.5a; two particles are needed for its force), every 8th sample plus the first
  64 for R(t) and r^2(t) (Figs 3.6, 3.7), and the snapshot times of Figs 3.2-3.4 for <TE_p>.
  ``benchmarks/bench_ch3.py`` compares this with synthesizing every particle at every sample.
* The ordered chain (xi = 0) is one deterministic chain: it is computed once.
* Common random numbers: realization r uses the stream ``SeedSequence(seed, spawn_key=(r, 0))``
  for every xi.
* Standing waves: output step 0.125 on t <= 40 (stored at 1/16 for the sensitivity study) and
  0.5 on t <= 256 for the long-time evolution and the Master-equation comparison.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from granwave_core.chain import (
    N_BINS,
    STIFFNESS_NAMES,
    bin_energy,
    bin_of_mode,
    eigenmodes,
    energy_moments,
    impulse_fields,
    normalized_bins,
    particle_energies,
    procedure2_column,
    q_matrices,
    sample_masses,
    source_energy,
    spring_constants,
    standing_wave,
    wavenumber_energy,
    wavenumber_grid,
)
from granwave_core.datasets import DatasetSpec, Param, profiles
from granwave_core.ensemble import realization_rng
from granwave_core.stats import jackknife_blocks

MODEL_VERSION = "ch3-1"
STIFFNESS = "hertz"
V0 = 0.01
U0 = 0.01
SNAP_TIMES = (125.0, 250.0, 375.0, 500.0, 625.0, 750.0, 875.0, 1000.0)
RESID_WINDOW = (475.0, 525.0)
Q_MODES = tuple(range(2, 127, 4))           # one standing-wave mode per bin, n = 2, 6, ..., 126
EXTRA_MODES = (85,)   # Figs 3.11-3.13 (k = 2.0781); mode 38 (k = 0.9290) is one of Q_MODES


def chain_masses(seed, r, xi, n):
    """Normal masses of realization r, scaled by their own mean (common random numbers)."""
    return sample_masses(n, xi, "normal", realization_rng(seed, r, 0), scale=True)


def nearest(t, targets):
    """Indices of the grid samples nearest to ``targets``."""
    t = np.asarray(t)
    return np.array([int(np.argmin(np.abs(t - x))) for x in targets])


def impulse_grids(t_max, n_t, stride, n_early):
    """The full grid ``linspace(0, t_max, n_t)`` and the R(t), r^2(t) grid (its first
    ``n_early`` samples and every ``stride``-th)."""
    t = np.linspace(0.0, t_max, n_t)
    t_r = np.unique(np.concatenate([t[:n_early], t[::stride]]))
    return t, t_r


# --------------------------------------------------------------------------------------------
# ch3_impulse: first-particle impulse, N = 1024 (Figs 3.2-3.7)


def impulse_one(b, p):
    """One chain after an impulse on particle 1 (Eq 3.22 with the source mass): <TE_p> at the
    snapshots (S, N), R(t) and r^2(t) on the R grid (Eqs 3.34-3.35) and TE_1(t) (Eq 3.33)."""
    t, t_r = impulse_grids(p["t_max"], p["n_t"], p["stride"], p["n_early"])
    k = spring_constants(b, p["stiffness"])
    modes = eigenmodes(b, p["stiffness"])

    def fields(tt, particles=None):
        return impulse_fields(b, p["v0"], tt, source=1, particles=particles, modes=modes)

    u, v = fields(t[nearest(t, p["snap_times"])])
    te_snap = particle_energies(b, u, v, k)[2].T                     # (S, N)
    out_r, out_r2 = [], []
    for tt in np.array_split(t_r, max(1, t_r.size // 256)):
        u, v = fields(tt)
        _, r, r2 = energy_moments(particle_energies(b, u, v, k)[2])
        out_r.append(r)
        out_r2.append(r2)
    u12, v12 = fields(t, particles=[1, 2])
    return te_snap, np.concatenate(out_r), np.concatenate(out_r2), source_energy(b, u12, v12, k)


def impulse_block(realizations, **p):
    """Per-block sums of <TE_p> snapshots, R, r^2 and TE_1 per xi; per realization the mean
    TE_1 over the residual window and the fingerprint (total energy at the first snapshot)."""
    t, t_r = impulse_grids(p["t_max"], p["n_t"], p["stride"], p["n_early"])
    X, n, S = len(p["xis"]), p["n"], len(p["snap_times"])
    out = {"sum_te": np.zeros((1, X, S, n)), "sum_R": np.zeros((1, X, t_r.size)),
           "sum_r2": np.zeros((1, X, t_r.size)), "sum_te1": np.zeros((1, X, t.size)),
           "count": np.array([len(realizations)]),
           "te1_resid": np.empty((len(realizations), X)), "fp_e": np.empty((len(realizations), X))}
    win = (t >= RESID_WINDOW[0]) & (t <= RESID_WINDOW[1])
    for x, xi in enumerate(p["xis"]):
        cache = None
        for i, r in enumerate(realizations):
            b = chain_masses(p["seed"], r, xi, n)
            if xi == 0.0 and cache is not None:
                res = cache       # the ordered chain is one deterministic chain
            else:
                res = impulse_one(b, p)
                cache = res if xi == 0.0 else None
            te_snap, rr, rr2, te1 = res
            out["sum_te"][0, x] += te_snap
            out["sum_R"][0, x] += rr
            out["sum_r2"][0, x] += rr2
            out["sum_te1"][0, x] += te1
            out["te1_resid"][i, x] = te1[win].mean()
            out["fp_e"][i, x] = te_snap[0].sum()
    return out


def impulse_arguments(p):
    keys = ("seed", "n", "v0", "t_max", "n_t", "stride", "n_early", "stiffness")
    return {**{k: p[k] for k in keys}, "xis": tuple(p["xi"]), "snap_times": tuple(p["snap_times"])}


def impulse_reduce(p, res):
    """<TE_p> snapshots, <TE_1(t)>, <R(t)>, <r^2(t)> with jackknife replicates."""
    t, t_r = impulse_grids(p["t_max"], p["n_t"], p["stride"], p["n_early"])
    counts = res["count"]
    R = p["realizations"]
    data = {}
    for key, dims in (("te", ("xi", "snap", "particle")), ("R", ("xi", "time_r")),
                      ("r2", ("xi", "time_r")), ("te1", ("xi", "time"))):
        s = res[f"sum_{key}"]
        data[f"{key}_mean"] = (dims, s.sum(0) / counts.sum())
        data[f"{key}_jk"] = (("block",) + dims, jackknife_blocks(s, counts).astype(np.float32))
    data["te1_mean"] = (("xi", "time"), data["te1_mean"][1].astype(np.float32))
    data["te1_resid"] = (("realization", "xi"), res["te1_resid"])
    data["fp_e"] = (("realization", "xi"), res["fp_e"])
    data["block_count"] = (("block",), counts)
    snap = t[nearest(t, p["snap_times"])]
    return xr.Dataset(
        data,
        coords=dict(xi=list(p["xi"]), snap=snap, snap_target=("snap", list(p["snap_times"])),
                    particle=np.arange(1, p["n"] + 1), time=t, time_r=t_r,
                    block=np.arange(counts.size), realization=np.arange(R)),
        attrs={"realizations": int(R), "source_particle": 1, "v0": p["v0"],
               "dt": float(t[1] - t[0]),
               "stiffness": p["stiffness"], "resid_window": list(RESID_WINDOW),
               "description": "First-particle impulse, N = 1024: energies, R(t), r^2(t)"},
    )


# --------------------------------------------------------------------------------------------
# ch3_residual: residual source energy at t ~ 500 vs xi (Fig 3.5 b)


def residual_block(realizations, *, seed, n, v0, xis, t_max, n_t, stiffness):
    """Per realization and xi: TE_1 (Eq 3.33) averaged over 475 <= t <= 525 (also the
    fingerprint ``fp_te1``), at t ~ 500, and the initial energy b_1 v0^2 / 2."""
    t = np.linspace(0.0, t_max, n_t)
    win = (t >= RESID_WINDOW[0]) & (t <= RESID_WINDOW[1])
    tw = t[win]
    i500 = int(np.argmin(np.abs(tw - 500.0)))
    out = {"te1_win": np.empty((len(realizations), len(xis))),
           "te1_500": np.empty((len(realizations), len(xis))),
           "e0": np.empty((len(realizations), len(xis)))}
    for x, xi in enumerate(xis):
        for i, r in enumerate(realizations):
            b = chain_masses(seed, r, xi, n)
            k = spring_constants(b, stiffness)
            u12, v12 = impulse_fields(b, v0, tw, source=1, particles=[1, 2], stiffness=stiffness)
            te1 = source_energy(b, u12, v12, k)
            out["te1_win"][i, x] = te1.mean()
            out["te1_500"][i, x] = te1[i500]
            out["e0"][i, x] = 0.5 * b[0] * v0**2
    out["fp_te1"] = out["te1_win"]
    return out


def residual_arguments(p):
    return dict(seed=p["seed"], n=p["n"], v0=p["v0"], xis=tuple(p["xi"]), t_max=p["t_max"],
                n_t=p["n_t"], stiffness=p["stiffness"])


def residual_reduce(p, res):
    """Per-realization residual source energy (mean over 475 <= t <= 525 and at t ~ 500)."""
    return xr.Dataset(
        {"te1_win": (("realization", "xi"), res["te1_win"]),
         "te1_500": (("realization", "xi"), res["te1_500"]),
         "e0": (("realization", "xi"), res["e0"]),
         "fp_te1": (("realization", "xi"), res["fp_te1"])},
        coords=dict(xi=list(p["xi"]), realization=np.arange(p["realizations"])),
        attrs={"realizations": int(p["realizations"]), "window": list(RESID_WINDOW),
               "block_size": int(p["block_size"]),
               "description": "Residual energy of the source particle at t ~ 500 (Fig 3.5b)"},
    )


# --------------------------------------------------------------------------------------------
# ch3_centre: centre impulse, N = 2049 (Fig 3.8)


def centre_block(realizations, *, seed, n, v0, xis, t_max, n_t, snap_times, stiffness,
                 method="modes"):
    """Per-block sums of TE_p at the snapshots after an impulse on the centre particle.

    ``method`` of :func:`~granwave_core.chain.modes.impulse_fields`: the thesis profile uses
    "chebyshev" (two output times of a 2049-particle chain: no eigen-decomposition)."""
    t = np.linspace(0.0, t_max, n_t)
    snap = t[nearest(t, snap_times)]
    src = (n + 1) // 2
    out = {"sum_te": np.zeros((1, len(xis), len(snap), n)),
           "count": np.array([len(realizations)]),
           "fp_e": np.empty((len(realizations), len(xis)))}
    for x, xi in enumerate(xis):
        for i, r in enumerate(realizations):
            b = chain_masses(seed, r, xi, n)
            u, v = impulse_fields(b, v0, snap, source=src, stiffness=stiffness, method=method)
            te = particle_energies(b, u, v, stiffness)[2].T
            out["sum_te"][0, x] += te
            out["fp_e"][i, x] = te[0].sum()
    return out


def centre_arguments(p):
    return dict(seed=p["seed"], n=p["n"], v0=p["v0"], xis=tuple(p["xi"]), t_max=p["t_max"],
                n_t=p["n_t"], snap_times=tuple(p["snap_times"]), stiffness=p["stiffness"],
                method=p["method"])


def centre_reduce(p, res):
    """<TE_p> at the snapshots with jackknife replicates."""
    t = np.linspace(0.0, p["t_max"], p["n_t"])
    s, c = res["sum_te"], res["count"]
    return xr.Dataset(
        {"te_mean": (("xi", "snap", "particle"), s.sum(0) / c.sum()),
         "te_jk": (("block", "xi", "snap", "particle"), jackknife_blocks(s, c).astype(np.float32)),
         "block_count": (("block",), c),
         "fp_e": (("realization", "xi"), res["fp_e"])},
        coords=dict(xi=list(p["xi"]), snap=t[nearest(t, p["snap_times"])],
                    particle=np.arange(1, p["n"] + 1), block=np.arange(c.size),
                    realization=np.arange(p["realizations"])),
        attrs={"realizations": int(p["realizations"]), "source_particle": (p["n"] + 1) // 2,
               "dt": float(t[1] - t[0]), "description": "Centre impulse, N = 2049 (Fig 3.8)"},
    )


# --------------------------------------------------------------------------------------------
# ch3_standing: standing waves, binned spectral energy and the Q matrix (Figs 3.11-3.18)


def standing_grids(p):
    """The fine grid (t <= t_fine, step dt_fine) and the long grid (t <= t_long, dt_long)."""
    tf = np.linspace(0.0, p["t_fine"], int(round(p["t_fine"] / p["dt_fine"])) + 1)
    tl = np.linspace(0.0, p["t_long"], int(round(p["t_long"] / p["dt_long"])) + 1)
    return tf, tl


def _standing_fields(b, mode, u0, t, stiffness):
    """u, v (N, T) of the standing wave ``mode`` (Eqs 3.23-3.25)."""
    ds = standing_wave(b, mode, u0, t, stiffness=stiffness)
    return ds["u"].values, ds["v"].values


def standing_block(realizations, **p):
    """Per-block sums of the normalized binned energy ê(t) (Eqs 3.39-3.41) for every mode."""
    tf, tl = standing_grids(p)
    t = np.concatenate([tf, tl[tl > tf[-1]]])
    n, modes = p["n"], p["modes"]
    k = wavenumber_grid(n)
    M = len(modes)
    out = {"sum_e": np.zeros((1, M, N_BINS, t.size)), "count": np.array([len(realizations)]),
           "fp_e": np.empty((len(realizations), M))}
    for j, r in enumerate(realizations):
        b = chain_masses(p["seed"], r, p["xi"], n)
        for m, mode in enumerate(modes):
            u, v = _standing_fields(b, mode, p["u0"], t, p["stiffness"])
            e = bin_energy(wavenumber_energy(b, u, v, p["stiffness"]), k)
            out["sum_e"][0, m] += normalized_bins(e)
            out["fp_e"][j, m] = e[:, 0].sum()
    return out


def standing_arguments(p):
    keys = ("seed", "n", "xi", "u0", "t_fine", "dt_fine", "t_long", "dt_long", "stiffness")
    return {**{k: p[k] for k in keys}, "modes": tuple(p["modes"])}


def _procedure2_params(tf, e, r, t_fit2=40.0):
    """Procedure-2 parameters (B, 2) of one response on t <= t_fit2 at step 2 dt_fine."""
    sel = tf <= t_fit2 + 1e-9
    return procedure2_column(tf[sel][::2], e[:, sel][:, ::2], r)[1]


def standing_reduce(p, res):
    """Ensemble-mean normalized binned energy ⟨ê^(s)(t)⟩ for every agitated mode; Q matrices
    (Procedures 1 and 2) with jackknife replicates of Procedure 1 and of the featured fits."""
    tf, tl = standing_grids(p)
    t = np.concatenate([tf, tl[tl > tf[-1]]])
    s, c = res["sum_e"], res["count"]
    mean = s.sum(0) / c.sum()
    jk = jackknife_blocks(s, c)
    nf = tf.size
    il = np.array([int(np.argmin(np.abs(t - x))) for x in tl])
    modes = list(p["modes"])
    qm = [i for i, m in enumerate(modes) if m in Q_MODES]
    step = int(round(p["dt_q"] / p["dt_fine"]))
    e_fine = mean[:, :, :nf]
    q1, q1_se, q2, par2 = q_matrices(e_fine[qm], tf, [modes[i] for i in qm], p["n"], step)
    # jackknife of Procedure 1 (all columns) and of Procedure 2 for the featured modes
    q1_jk = np.stack([q_matrices(jk[b][qm][:, :, :nf], tf, [modes[i] for i in qm], p["n"],
                                 step, proc2=False)[0] for b in range(c.size)]) \
        if c.size > 1 else np.full((1, N_BINS, N_BINS), np.nan)
    feat = [modes.index(m) for m in p["featured_modes"]]
    par2_feat_jk = np.full((c.size, len(feat), N_BINS, 2), np.nan)
    for b in range(c.size if c.size > 1 else 0):
        for f, m in enumerate(feat):
            par2_feat_jk[b, f] = _procedure2_params(tf, jk[b, m][:, :nf],
                                                    bin_of_mode(modes[m], p["n"]))
    par2_feat = np.stack([_procedure2_params(tf, e_fine[m], bin_of_mode(modes[m], p["n"]))
                          for m in feat])
    return xr.Dataset(
        {"e_fine": (("mode", "bin", "time_fine"), e_fine.astype(np.float32)),
         "e_long": (("mode", "bin", "time_long"), mean[:, :, il].astype(np.float32)),
         "e_fine_jk_featured": (("block", "featured", "bin", "time_fine"),
                                jk[:, feat][:, :, :, :nf].astype(np.float32)),
         "q1": (("bin_to", "bin_from"), q1), "q1_se": (("bin_to", "bin_from"), q1_se),
         "q1_jk": (("block", "bin_to", "bin_from"), q1_jk),
         "q2": (("bin_to", "bin_from"), q2),
         "par2": (("bin_to", "bin_from", "param"), par2),
         "par2_featured": (("featured", "bin", "param"), par2_feat),
         "par2_featured_jk": (("block", "featured", "bin", "param"), par2_feat_jk),
         "block_count": (("block",), c),
         "fp_e": (("realization", "mode"), res["fp_e"])},
        coords=dict(mode=modes, mode_bin=("mode", [bin_of_mode(m, p["n"]) + 1 for m in modes]),
                    bin=np.arange(1, N_BINS + 1), bin_to=np.arange(1, N_BINS + 1),
                    bin_from=np.arange(1, N_BINS + 1), time_fine=tf, time_long=tl,
                    featured=list(p["featured_modes"]), param=["a", "b"],
                    block=np.arange(c.size), realization=np.arange(p["realizations"])),
        attrs={"realizations": int(p["realizations"]), "xi": p["xi"], "dt_q": p["dt_q"],
               "n_steps_q1": 80, "t_fit2": 40.0, "u0": p["u0"],
               "description": "Standing waves N = 256: binned normalized spectral energy, Q"},
    )


# --------------------------------------------------------------------------------------------
# ch3_standing_single: single realizations (Figs 3.9-3.12 a)


def standing_single_block(realizations, *, seed, n, xi, u0, mode, t_max, n_t, spec_xi,
                          spec_modes, t_spec, n_spec, stiffness):
    """One chain per xi (realization r, in practice 0): u and TE_p of standing wave ``mode``;
    TE^(k) and ê(t) (Eqs 3.37-3.41) of the ``spec_modes`` at ``spec_xi``; the masses of the
    last xi; fingerprint max_p u_p at the last sample per xi."""
    t = np.linspace(0.0, t_max, n_t)
    ts = np.linspace(0.0, t_spec, n_spec)
    kgrid = wavenumber_grid(n)
    out = {key: [] for key in ("u", "te", "masses", "tek", "e_hat", "fp_u")}
    for r in realizations:
        us, tes = [], []
        for x in xi:
            b = chain_masses(seed, r, x, n)
            u, v = _standing_fields(b, mode, u0, t, stiffness)
            us.append(u)
            tes.append(particle_energies(b, u, v, stiffness)[2])
        b = chain_masses(seed, r, spec_xi, n)
        tek, eh = [], []
        for m in spec_modes:
            u, v = _standing_fields(b, m, u0, ts, stiffness)
            tk = wavenumber_energy(b, u, v, stiffness)
            tek.append(tk)
            eh.append(normalized_bins(bin_energy(tk, kgrid)))
        for key, val in (("u", us), ("te", tes), ("tek", tek), ("e_hat", eh)):
            out[key].append(np.asarray(val))
        out["masses"].append(chain_masses(seed, r, xi[-1], n))
        out["fp_u"].append(np.asarray(us)[:, :, -1].max(axis=1))
    return {key: np.stack(val) for key, val in out.items()}


def standing_single_arguments(p):
    keys = ("seed", "n", "u0", "mode", "t_max", "n_t", "spec_xi", "t_spec", "n_spec",
            "stiffness")
    return {**{k: p[k] for k in keys}, "xi": tuple(p["xi"]), "spec_modes": tuple(p["spec_modes"])}


def standing_single_reduce(p, res):
    """The single realization 0 as stored arrays (float32 fields)."""
    n = p["n"]
    return xr.Dataset(
        {"u": (("xi", "particle", "time"), res["u"][0].astype(np.float32)),
         "te": (("xi", "particle", "time"), res["te"][0].astype(np.float32)),
         "masses": (("particle",), res["masses"][0]),
         "tek": (("spec_mode", "k", "time_spec"), res["tek"][0].astype(np.float32)),
         "e_hat": (("spec_mode", "bin", "time_spec"), res["e_hat"][0].astype(np.float32)),
         "fp_u": (("realization", "xi"), res["fp_u"])},
        coords=dict(xi=list(p["xi"]), particle=np.arange(1, n + 1),
                    time=np.linspace(0.0, p["t_max"], p["n_t"]), spec_mode=list(p["spec_modes"]),
                    k=wavenumber_grid(n), time_spec=np.linspace(0.0, p["t_spec"], p["n_spec"]),
                    bin=np.arange(1, N_BINS + 1), realization=[0]),
        attrs={"realizations": 1, "mode": p["mode"], "spec_xi": p["spec_xi"],
               "description": "Single standing-wave realizations (Figs 3.9-3.12a)"},
    )


# --------------------------------------------------------------------------------------------
# ch3_master: long-time responses of the Fig 3.18 modes with jackknife replicates (the Master-
# equation test; same seed, realizations and blocks as ch3_standing, so its Q replicates pair)

MASTER_MODES = (86, 85, 26)   # bin 22 as Q's column (Fig 3.18), bin 22 as Figs 3.11-3.13, bin 7


def master_reduce(p, res):
    """<ê(t)> on the long grid (t <= t_long, step dt_long) of the Fig 3.18 modes with the
    delete-one-block replicates (blocks aligned with ch3_standing's)."""
    tf, tl = standing_grids(p)
    t = np.concatenate([tf, tl[tl > tf[-1]]])
    il = np.array([int(np.argmin(np.abs(t - x))) for x in tl])
    s, c = res["sum_e"], res["count"]
    mean = s.sum(0) / c.sum()
    jk = jackknife_blocks(s, c)
    modes = list(p["modes"])
    return xr.Dataset(
        {"e_long": (("mode", "bin", "time_long"), mean[:, :, il]),
         "e_long_jk": (("block", "mode", "bin", "time_long"), jk[:, :, :, il].astype(np.float32)),
         "block_count": (("block",), c),
         "fp_e": (("realization", "mode"), res["fp_e"])},
        coords=dict(mode=modes, mode_bin=("mode", [bin_of_mode(m, p["n"]) + 1 for m in modes]),
                    bin=np.arange(1, N_BINS + 1), time_long=tl, block=np.arange(c.size),
                    realization=np.arange(p["realizations"])),
        attrs={"realizations": int(p["realizations"]), "xi": p["xi"], "u0": p["u0"],
               "description": "Standing waves N = 256, xi = 0.35, modes of Fig 3.18: <ê(t)> "
                              "to t = 256 with jackknife replicates"},
    )


# --------------------------------------------------------------------------------------------
# metadata (CF attributes of every stored variable) and the parameters a user may set
#
# Units (Sect. 3.2, Eqs 3.3-3.4): mass m0 = the chain's own mean mass (b = m / m0), length d0 =
# the characteristic static overlap Delta_o (u = u~ / Delta_o), time t0 = t_c of Eq 3.3;
# energies in m0 d0^2/t0^2, relative to the pre-compressed state (Sect. 3.3). Particle numbers,
# R(t), r^2(t) and wavenumbers (radians per particle) are counted along the chain: "1".

_ENERGY = "m0 d0^2/t0^2"


def _replicates(name, meta):
    """Metadata of the delete-one-block jackknife replicates of the variable ``name``."""
    return {**meta, "long_name": f"delete-one-block jackknife replicates of {name} (the "
                                 f"ensemble mean without block b): {meta['long_name']}"}


_XI = dict(long_name="disorder parameter: standard deviation of the normal mass distribution "
                     "(truncated to b > 0, each chain scaled by its own mean)",
           units="1", symbol="\\xi", reference="Sect. 3.2.4")
_PARTICLE = dict(long_name="particle number p (1 = next to the left wall)", units="1",
                 symbol="p", reference="Sect. 3.2")
_REALIZATION = dict(long_name="realization number r (masses from the stream "
                              "SeedSequence(seed, spawn_key=(r, 0)), the same for every xi)",
                    units="1", symbol="", reference="Sect. 3.2.4")
_BLOCK = dict(long_name="block number b (realizations b*block_size .. (b+1)*block_size - 1), "
                        "the unit of the delete-one-block jackknife",
              units="1", symbol="", reference="Sect. 3.2.4")
_BLOCK_COUNT = dict(long_name="number of realizations in each block", units="1", symbol="",
                    reference="Sect. 3.2.4")
_SNAP = dict(long_name="time of each snapshot: the grid sample nearest to the requested time",
             units="t0", symbol="t", reference="Sect. 3.4.1")
_TE_P = dict(long_name="ensemble-mean total energy (kinetic + potential, matrix split) of "
                       "particle p at the snapshot times",
             units=_ENERGY, symbol="\\langle TE^{(p)}(t) \\rangle", reference="Eq 3.33")
_R = dict(long_name="ensemble mean of the centre of total energy R(t) = sum_p p TE_p / "
                    "sum_p TE_p, in particle numbers",
          units="1", symbol="\\langle R(t) \\rangle", reference="Eq 3.34; Fig 3.6")
_R2 = dict(long_name="ensemble mean of the mean squared width of the total energy about R(t), "
                     "in particle numbers squared",
           units="1", symbol="\\langle r^2(t) \\rangle", reference="Eq 3.35; Fig 3.7")
_TE1 = dict(long_name="ensemble-mean total energy of the source particle p = 1 (float32)",
            units=_ENERGY, symbol="\\langle TE^{(1)}(t) \\rangle", reference="Eq 3.33; Fig 3.5a")
_FP_TE = dict(long_name="verification fingerprint: total energy sum_p TE_p of each realization "
                        "at the first snapshot",
              units=_ENERGY, symbol="", reference="Eq 3.33")

_IMPULSE_VARIABLES = {
    "te_mean": {**_TE_P, "reference": "Eq 3.33; Figs 3.2-3.4"},
    "te_jk": _replicates("te_mean", {**_TE_P, "reference": "Eq 3.33; Figs 3.2-3.4"}),
    "R_mean": _R, "R_jk": _replicates("R_mean", _R),
    "r2_mean": _R2, "r2_jk": _replicates("r2_mean", _R2),
    "te1_mean": _TE1, "te1_jk": _replicates("te1_mean", _TE1),
    "te1_resid": dict(long_name="total energy of the source particle p = 1 of each realization "
                                "averaged over 475 <= t <= 525 (its residual energy)",
                      units=_ENERGY, symbol="TE^{(1)}", reference="Eq 3.33; Fig 3.5b"),
    "fp_e": _FP_TE,
    "block_count": _BLOCK_COUNT,
    "xi": _XI,
    "snap": {**_SNAP, "reference": "Figs 3.2-3.4"},
    "snap_target": dict(long_name="requested snapshot time", units="t0", symbol="t",
                        reference="Figs 3.2-3.4"),
    "particle": _PARTICLE,
    "time": dict(long_name="time on the full grid linspace(0, t_max, n_t)", units="t0",
                 symbol="t", reference="Sect. 3.4.1; Fig 3.5a"),
    "time_r": dict(long_name="times of R(t) and r^2(t): the first n_early samples of the full "
                             "grid and every stride-th one",
                   units="t0", symbol="t", reference="Figs 3.6-3.7"),
    "block": _BLOCK,
    "realization": _REALIZATION,
}

_RESID = dict(units=_ENERGY, reference="Eq 3.33; Fig 3.5b")
_RESIDUAL_VARIABLES = {
    "te1_win": dict(long_name="total energy of the source particle p = 1 of each realization "
                              "averaged over 475 <= t <= 525", symbol="TE^{(1)}(t \\approx 500)",
                    **_RESID),
    "te1_500": dict(long_name="total energy of the source particle p = 1 of each realization at "
                              "the grid sample nearest t = 500", symbol="TE^{(1)}(500)", **_RESID),
    "e0": dict(long_name="initial energy b_1 v0^2 / 2 of the source particle of each "
                         "realization", units=_ENERGY, symbol="b^{(1)} v_o^2 / 2",
               reference="Eq 3.19"),
    "fp_te1": dict(long_name="verification fingerprint: te1_win of each realization",
                   symbol="", **_RESID),
    "xi": _XI,
    "realization": _REALIZATION,
}

_TE_CENTRE = {**_TE_P, "long_name": _TE_P["long_name"] + ", impulse on the centre particle "
                                                         "(N + 1)/2",
              "reference": "Eq 3.33; Fig 3.8"}
_CENTRE_VARIABLES = {
    "te_mean": _TE_CENTRE, "te_jk": _replicates("te_mean", _TE_CENTRE),
    "block_count": _BLOCK_COUNT, "fp_e": _FP_TE, "xi": _XI,
    "snap": {**_SNAP, "reference": "Fig 3.8"}, "particle": _PARTICLE, "block": _BLOCK,
    "realization": _REALIZATION,
}

_E_HAT = dict(long_name="ensemble-mean normalised binned spectral energy of bin r (e^(r) / "
                        "sum_r e^(r)) after a standing wave of the mode",
              units="1", symbol="\\langle \\hat{e}^{(r)}(t) \\rangle", reference="Eq 3.41")
_E_FINE = {**_E_HAT, "long_name": _E_HAT["long_name"] + ", on the fine grid (float32)",
           "reference": "Eq 3.41; Figs 3.12b-3.14, 3.16b"}
_E_LONG = {**_E_HAT, "long_name": _E_HAT["long_name"] + ", on the long grid",
           "reference": "Eq 3.41; Figs 3.16b, 3.18"}
#: the four fit parameters have different units, which one CF units string cannot express:
#: units "1" (numbers in the component's unit) and the components' units in their own attribute
_PAR2_UNITS = "1"
_PAR2_COMPONENT_UNITS = "x1: 1/t0, y1: 1, x2: 1, y2: t0"
_PAR2 = dict(long_name="Procedure-2 fit parameters of each (receiving bin, agitated bin): (x1, "
                       "y1) of exp(-x1 t) + y1 on the diagonal, (x2, y2) of x2 (1 - exp(-t/y2)) "
                       "off it (fits on t <= 40)",
             units=_PAR2_UNITS, component_units=_PAR2_COMPONENT_UNITS,
             symbol="x_1, y_1, x_2, y_2", reference="Sect. 3.3.2; Fig 3.17")
_PAR2_FEAT = dict(long_name="Procedure-2 fit parameters of the featured modes per bin: (x1, y1) "
                            "in the agitated bin, (x2, y2) in the others (fits on t <= 40)",
                  units=_PAR2_UNITS, component_units=_PAR2_COMPONENT_UNITS,
                  symbol="x_1, y_1, x_2, y_2", reference="Sect. 3.3.2; Figs 3.13-3.14")
_Q1 = dict(long_name="transfer matrix of the Master equation by Procedure 1 (1 - Q_RR t and "
                     "Q_rs t fitted to the first 80 samples at step dt_q): Q[s, r] is the rate "
                     "at which bin s gains energy from the agitated bin r",
           units="1/t0", symbol="Q", reference="Eqs 3.38, 3.42; Figs 3.15, 3.16a")
_STANDING_COORDS = {
    "mode": dict(long_name="standing-wave mode number: initial displacement u0 sin(mode 2 pi i "
                           "/ (N + 1))", units="1", symbol="\\mathcal{N}", reference="Eq 3.23"),
    "mode_bin": dict(long_name="wavenumber bin (1-based) of the mode's wavenumber 2 pi mode / "
                               "(N + 1)", units="1", symbol="r", reference="Eq 3.39"),
    "bin": dict(long_name="wavenumber bin r = 1..32 of width pi/32 = 0.0982 (bin r holds (r - "
                          "1) pi/32 <= k < r pi/32)", units="1", symbol="r",
                reference="Eq 3.39; Sect. 3.4.2"),
    "time_long": dict(long_name="time on the long grid t <= t_long, step dt_long", units="t0",
                      symbol="t", reference="Figs 3.16b, 3.18"),
    "block": _BLOCK,
    "realization": _REALIZATION,
}
_FP_STANDING = dict(long_name="verification fingerprint: binned spectral energy summed over the "
                              "bins at t = 0, per realization and mode",
                    units=_ENERGY, symbol="", reference="Eq 3.40")

_STANDING_VARIABLES = {
    "e_fine": _E_FINE,
    "e_long": {**_E_LONG, "long_name": _E_LONG["long_name"] + " (float32)"},
    "e_fine_jk_featured": _replicates("e_fine for the featured modes", _E_FINE),
    "q1": _Q1,
    "q1_se": dict(long_name="least-squares standard error of each entry of q1", units="1/t0",
                  symbol="", reference="Sect. 3.3.2; Fig 3.15"),
    "q1_jk": {**_replicates("q1", _Q1), "long_name": "delete-one-block jackknife replicates of "
                                                      "q1 (Procedure 1 on the ensemble mean "
                                                      "without block b)"},
    "q2": dict(long_name="transfer matrix of the Master equation by Procedure 2: Q[r, r] = -x1, "
                         "Q[s, r] = x2 / y2", units="1/t0", symbol="Q",
               reference="Sect. 3.3.2; Fig 3.17"),
    "par2": _PAR2,
    "par2_featured": _PAR2_FEAT,
    "par2_featured_jk": {**_PAR2_FEAT, "long_name": "delete-one-block jackknife replicates of "
                                                    "par2_featured"},
    "block_count": _BLOCK_COUNT,
    "fp_e": _FP_STANDING,
    **_STANDING_COORDS,
    "bin_to": dict(long_name="receiving bin s (row of Q)", units="1", symbol="s",
                   reference="Eq 3.42; Sect. 3.3.2"),
    "bin_from": dict(long_name="agitated (source) bin r (column of Q)", units="1", symbol="r",
                     reference="Eq 3.42; Sect. 3.3.2"),
    "time_fine": dict(long_name="time on the fine grid t <= t_fine, step dt_fine", units="t0",
                      symbol="t", reference="Figs 3.12b-3.14"),
    "featured": dict(long_name="modes whose fits Figs 3.13-3.14 show (jackknife replicates "
                               "stored)", units="1", symbol="\\mathcal{N}",
                     reference="Figs 3.13-3.14"),
    "param": dict(long_name="Procedure-2 parameter: a = x1 or x2, b = y1 or y2", units="1",
                  symbol="", reference="Sect. 3.3.2"),
}

_MASTER_VARIABLES = {
    "e_long": {**_E_LONG, "long_name": _E_LONG["long_name"] + " (float64), the modes of Fig "
                                                              "3.18"},
    "e_long_jk": _replicates("e_long", _E_LONG),
    "block_count": _BLOCK_COUNT,
    "fp_e": _FP_STANDING,
    **_STANDING_COORDS,
}

_STANDING_SINGLE_VARIABLES = {
    "u": dict(long_name="displacement of each particle of realization 0 after the standing-wave "
                        "initial condition (float32)", units="d0", symbol="u^{(p)}(t)",
              reference="Eq 3.25; Fig 3.9"),
    "te": dict(long_name="total energy of each particle of realization 0 (float32)",
               units=_ENERGY, symbol="TE^{(p)}(t)", reference="Eq 3.33; Fig 3.10"),
    "masses": dict(long_name="scaled masses of realization 0 at the last xi (its lightest "
                             "particles are marked in Fig 3.10b)", units="m0", symbol="b^{(p)}",
                   reference="Sect. 3.2.4; Fig 3.10"),
    "tek": dict(long_name="total energy per wavenumber (diagonal of F TE F^-1, k and -k folded) "
                          "of realization 0 at spec_xi (float32)", units=_ENERGY,
                symbol="TE^{(k)}(t)", reference="Eqs 3.36-3.37; Fig 3.11"),
    "e_hat": dict(long_name="normalised binned spectral energy of realization 0 at spec_xi "
                            "(float32)", units="1", symbol="\\hat{e}^{(r)}(t)",
                  reference="Eq 3.41; Fig 3.12a"),
    "fp_u": dict(long_name="verification fingerprint: max_p u_p at the last time sample, per xi",
                 units="d0", symbol="", reference="Eq 3.25"),
    "xi": _XI,
    "particle": _PARTICLE,
    "time": dict(long_name="time of u and te", units="t0", symbol="t",
                 reference="Figs 3.9-3.10"),
    "spec_mode": dict(long_name="standing-wave modes of tek and e_hat", units="1",
                      symbol="\\mathcal{N}", reference="Figs 3.11-3.12"),
    "k": dict(long_name="wavenumber k_m = 2 pi m / N, m = 0..N/2 (radians per particle)",
              units="1", symbol="k", reference="Eq 3.37; Fig 3.11"),
    "time_spec": dict(long_name="time of tek and e_hat", units="t0", symbol="t",
                      reference="Figs 3.11-3.12"),
    "bin": _STANDING_COORDS["bin"],
    "realization": {**_REALIZATION, "long_name": "realization number (only realization 0)"},
}

#: Largest number of blocks of an ensemble (the block sums are kept in memory).
_MAX_BLOCKS = 200

_SEED = Param("seed of the random masses: realization r draws from SeedSequence(seed, "
             "spawn_key=(r, 0)), the same variates for every xi (Sect. 3.2.4)", "int", lo=0)
_XI_LIST = Param("disorder parameters xi, increasing: standard deviations of the normal mass "
            "distribution (Sect. 3.2.4); masses are truncated to b > 0 (chain.masses), so above "
            "xi ~ 0.3 the spread of b falls below xi", "floats", lo=0.0, hi=1.0, min_len=1,
            max_len=8)
_XI_ONE = Param("disorder parameter xi of the normal masses (Sect. 3.2.4; thesis 0.35)", "float",
           lo=0.0, hi=1.0)
_STIFFNESS_PARAM = Param("contact stiffness of the linearized chain (Eq 3.10): 'hertz' = Eq B.7 "
                        "(radius ~ b^(1/3)), 'hertz-3.6' = Eq 3.6 as printed (errata), 'unit' = "
                        "all springs 1 (Chapter 2)", "str", choices=STIFFNESS_NAMES)
_V0_PARAM = Param("impulse velocity v_o of the source particle (Eq 3.19; v_o << Delta_o = 1 keeps "
                 "the linearization valid); the model is linear, energies scale as v_o^2",
                 "float", lo=1e-6, hi=0.1, units="d0/t0")
_U0_PARAM = Param("amplitude u_o of the standing wave (Eq 3.23; u_o << Delta_o = 1); the model is "
                 "linear, the normalised energies do not depend on it", "float", lo=1e-6,
                 hi=0.1, units="d0")
_REALIZATIONS = Param("number of realizations of the ensemble average < > (Sect. 3.2.4)", "int",
                     lo=2, hi=2000)
_BLOCK_SIZE = Param("realizations per block of the delete-one-block jackknife (realizations "
                   "must be a multiple of it, 2 to 200 blocks)", "int", lo=1, hi=1000)
_ENSEMBLE = dict(seed=_SEED, stiffness=_STIFFNESS_PARAM, realizations=_REALIZATIONS,
                 block_size=_BLOCK_SIZE)


def _check_blocks(p):
    """Equal blocks for the jackknife (``stats.jackknife_se`` weighs the blocks equally):
    realizations a multiple of block_size, 2 to _MAX_BLOCKS blocks."""
    r, b = p["realizations"], p["block_size"]
    if r % b or not 2 <= r // b <= _MAX_BLOCKS:
        raise ValueError(f"realizations must be a multiple of block_size = {b} giving 2 to "
                         f"{_MAX_BLOCKS} blocks, got realizations = {r} ({r / b:g} blocks)")


def _check_increasing(name, values):
    """A coordinate list must hold distinct values in increasing order."""
    if any(b <= a for a, b in zip(values, values[1:])):
        raise ValueError(f"{name} must be strictly increasing (one coordinate value each), "
                         f"got {list(values)}")


def _check_impulse(p):
    """ch3_impulse: equal blocks, distinct xi, snapshots and the residual window inside t_max."""
    _check_blocks(p)
    _check_increasing("xi", p["xi"])
    last = max(max(p["snap_times"]), RESID_WINDOW[1])
    if p["t_max"] < last:
        raise ValueError(f"t_max must be >= {last:g} (the last snapshot and the residual window "
                         f"{RESID_WINDOW}), got {p['t_max']}")


def _check_residual(p):
    """ch3_residual: equal blocks, distinct xi, two xi > 0 for the power law of Fig 3.5b."""
    _check_blocks(p)
    _check_increasing("xi", p["xi"])
    if sum(x > 0 for x in p["xi"]) < 2:
        raise ValueError(f"xi must hold at least 2 values > 0 (the power law of Fig 3.5b), "
                         f"got {p['xi']}")


def _check_centre(p):
    """ch3_centre: equal blocks, distinct xi, an odd N so that (N + 1)/2 is the centre."""
    _check_blocks(p)
    _check_increasing("xi", p["xi"])
    if p["n"] % 2 == 0:
        raise ValueError(f"n must be odd (the source (N + 1)/2 is the centre particle), got "
                         f"{p['n']}")


def _check_single(p):
    """ch3_standing_single: distinct xi."""
    _check_increasing("xi", p["xi"])


_IMPULSE_PARAMETERS = {
    **_ENSEMBLE, "xi": _XI_LIST, "v0": _V0_PARAM,
    "n": Param("chain length N (Sect. 3.4.1; thesis 1024); at least 801 since Fig 3.4's power "
               "law is fitted on p = 2..800; the cost grows as N^2 per realization", "int",
               lo=801, hi=2048),
    "t_max": Param("time span t_max (Sect. 3.4.1; thesis 1024) on n_t = 8192 samples, so dt = "
                   "t_max / 8191; at least the last snapshot t = 1000", "float", lo=1000.0,
                   hi=4096.0, units="t0"),
}
_RESIDUAL_PARAMETERS = {
    **_ENSEMBLE, "xi": Param(_XI_LIST.meaning + "; the power law of Fig 3.5b needs two xi > 0",
                             "floats", lo=0.0, hi=1.0, min_len=2, max_len=16),
    "v0": _V0_PARAM,
    "n": Param("chain length N (Sect. 3.4.1; thesis 1024)", "int", lo=2, hi=4096),
}
_CENTRE_PARAMETERS = {
    **_ENSEMBLE, "xi": Param(_XI_LIST.meaning + "; Fig 3.8 has a panel for each of at most two",
                             "floats", lo=0.0, hi=1.0, min_len=1, max_len=2),
    "v0": _V0_PARAM,
    "n": Param("chain length N, odd, impulse on the centre particle (N + 1)/2 (Sect. 3.4.1; "
               "thesis 2049)", "int", lo=3, hi=4097),
}
_STANDING_PARAMETERS = {**_ENSEMBLE, "xi": _XI_ONE, "u0": _U0_PARAM}
_MASTER_PARAMETERS = {
    **_ENSEMBLE,
    "xi": Param(_XI_ONE.meaning + "; the Master-equation test pairs it with ch3_standing: set both "
                "alike", "float", lo=0.0, hi=1.0),
    "u0": _U0_PARAM,
}
_STANDING_SINGLE_PARAMETERS = {
    "seed": _SEED, "stiffness": _STIFFNESS_PARAM, "u0": _U0_PARAM,
    "xi": Param(_XI_LIST.meaning + "; Figs 3.9-3.10 have a panel for each of at most two", "floats",
                lo=0.0, hi=1.0, min_len=1, max_len=2),
    "spec_xi": Param("disorder parameter xi of the chain of tek and e_hat (Figs 3.11-3.12a; "
                     "thesis 0.35)", "float", lo=0.0, hi=1.0),
    "mode": Param("mode number of the standing wave of u and te (Eq 3.23, Figs 3.9-3.10; thesis "
                  "1); up to N/2 = 128, higher modes alias", "int", lo=1, hi=128),
}


# --------------------------------------------------------------------------------------------
# declarations


SPECS = [
    DatasetSpec(
        name="ch3_impulse", chapter=3, model_version=MODEL_VERSION,
        description="First-particle impulse N = 1024: <TE_p>, <TE_1(t)>, <R(t)>, <r^2(t)>",
        profiles=profiles(dict(realizations=4, block_size=2),
                          dict(realizations=500, block_size=25),
                          seed=20183, n=1024, v0=V0, xi=[0.0, 0.05, 0.1, 0.35], t_max=1024.0,
                          n_t=8192, stride=8, n_early=64, snap_times=list(SNAP_TIMES),
                          stiffness=STIFFNESS),
        block=impulse_block, arguments=impulse_arguments, reduce=impulse_reduce,
        fingerprint=("fp_e",),
        figures=("Fig 3.2", "Fig 3.3", "Fig 3.4", "Fig 3.5", "Fig 3.6", "Fig 3.7"),
        variables=_IMPULSE_VARIABLES, parameters=_IMPULSE_PARAMETERS, check=_check_impulse,
    ),
    DatasetSpec(
        name="ch3_residual", chapter=3, model_version=MODEL_VERSION,
        description="Residual source energy at t ~ 500 vs xi (Fig 3.5b)",
        profiles=profiles(dict(realizations=4, block_size=2),
                          dict(realizations=100, block_size=10),
                          seed=20183, n=1024, v0=V0,
                          xi=[0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.35, 0.5],
                          t_max=1024.0, n_t=8192, stiffness=STIFFNESS),
        block=residual_block, arguments=residual_arguments, reduce=residual_reduce,
        fingerprint=("fp_te1",), figures=("Fig 3.5",),
        variables=_RESIDUAL_VARIABLES, parameters=_RESIDUAL_PARAMETERS, check=_check_residual,
    ),
    DatasetSpec(
        name="ch3_centre", chapter=3, model_version=MODEL_VERSION,
        description="Centre impulse N = 2049: <TE_p> at t ~ 750 (Fig 3.8)",
        profiles=profiles(dict(realizations=2, block_size=1),
                          dict(realizations=500, block_size=25),
                          seed=20183, n=2049, v0=V0, xi=[0.1, 0.35], t_max=1024.0, n_t=4096,
                          snap_times=[500.0, 750.0], stiffness=STIFFNESS, method="chebyshev"),
        block=centre_block, arguments=centre_arguments, reduce=centre_reduce,
        fingerprint=("fp_e",), figures=("Fig 3.8",),
        variables=_CENTRE_VARIABLES, parameters=_CENTRE_PARAMETERS, check=_check_centre,
    ),
    DatasetSpec(
        name="ch3_standing", chapter=3, model_version=MODEL_VERSION,
        description="Standing waves N = 256, xi = 0.35: binned spectral energy and Q",
        profiles=profiles(dict(realizations=4, block_size=2),
                          dict(realizations=100, block_size=10),
                          seed=20183, n=256, xi=0.35, u0=U0,
                          modes=list(Q_MODES) + list(EXTRA_MODES), featured_modes=[85, 70],
                          t_fine=40.0, dt_fine=0.0625, t_long=256.0, dt_long=0.5, dt_q=0.125,
                          stiffness=STIFFNESS),
        block=standing_block, arguments=standing_arguments, reduce=standing_reduce,
        fingerprint=("fp_e",),
        figures=("Fig 3.12", "Fig 3.13", "Fig 3.14", "Fig 3.15", "Fig 3.16", "Fig 3.17",
                 "Fig 3.18"),
        variables=_STANDING_VARIABLES, parameters=_STANDING_PARAMETERS, check=_check_blocks,
    ),
    DatasetSpec(
        name="ch3_standing_single", chapter=3, model_version=MODEL_VERSION,
        description="Single standing-wave realizations (Figs 3.9-3.12a)",
        profiles=profiles({}, {}, seed=20183, n=256, xi=[0.0, 0.35], u0=U0, mode=1,
                          t_max=512.0, n_t=513, spec_xi=0.35, spec_modes=[85, 38],
                          t_spec=64.0, n_spec=257, stiffness=STIFFNESS),
        block=standing_single_block, arguments=standing_single_arguments,
        reduce=standing_single_reduce, count=1, block_size=1, fingerprint=("fp_u",),
        figures=("Fig 3.9", "Fig 3.10", "Fig 3.11", "Fig 3.12"),
        variables=_STANDING_SINGLE_VARIABLES, parameters=_STANDING_SINGLE_PARAMETERS,
        check=_check_single,
    ),
    DatasetSpec(
        name="ch3_master", chapter=3, model_version=MODEL_VERSION,
        description="Standing waves N = 256, xi = 0.35, modes 86, 85, 26: <ê(t)> to t = 256 with "
                    "jackknife replicates (Master-equation test, Fig 3.18)",
        profiles=profiles(dict(realizations=4, block_size=2),
                          dict(realizations=100, block_size=10),
                          seed=20183, n=256, xi=0.35, u0=U0, modes=list(MASTER_MODES),
                          t_fine=40.0, dt_fine=0.0625, t_long=256.0, dt_long=0.5,
                          stiffness=STIFFNESS),
        block=standing_block, arguments=standing_arguments, reduce=master_reduce,
        fingerprint=("fp_e",), figures=(),
        variables=_MASTER_VARIABLES, parameters=_MASTER_PARAMETERS, check=_check_blocks,
    ),
]
