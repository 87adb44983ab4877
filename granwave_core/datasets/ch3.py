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
    bin_energy,
    eigenmodes,
    energy_moments,
    modal_coefficients,
    normalized_bins,
    particle_energies,
    sample_masses,
    spring_constants,
    synthesize,
    wavenumber_energy,
    wavenumber_grid,
)
from granwave_core.chain.master import fit_procedure1, procedure2_column
from granwave_core.datasets import DatasetSpec, profiles, register
from granwave_core.datasets.ch2 import jackknife_blocks
from granwave_core.ensemble import realization_rng, run_blocks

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


def impulse_fields(b, source, v0, t, particles=None, stiffness=STIFFNESS, modes=None):
    """u, v (P, T) after an impulse v0 on the 1-based ``source`` (exact coefficients)."""
    omega, S = modes if modes is not None else eigenmodes(b, stiffness)
    w0 = S[source - 1] * v0 * b[source - 1]
    t = np.asarray(t, float)
    if t.size == 1:   # synthesize needs a grid of >= 2 samples
        u, v = synthesize(omega, S, np.zeros(b.size), w0, np.array([t[0], t[0] + 1.0]), particles)
        return u[:, :1], v[:, :1]
    return synthesize(omega, S, np.zeros(b.size), w0, t, particles)


def source_energy(b, k, u12, v12):
    """TE of particle 1 from u, v of particles 1 and 2 (rows) (Eq 3.33)."""
    f1 = k[1] * (u12[1] - u12[0]) - k[0] * u12[0]
    return 0.5 * b[0] * v12[0] ** 2 - 0.5 * f1 * u12[0]


def impulse_grids(t_max, n_t, stride, n_early):
    t = np.linspace(0.0, t_max, n_t)
    t_r = np.unique(np.concatenate([t[:n_early], t[::stride]]))
    return t, t_r


# --------------------------------------------------------------------------------------------
# ch3_impulse: first-particle impulse, N = 1024 (Figs 3.2-3.7)


def _impulse_one(b, p):
    t, t_r = impulse_grids(p["t_max"], p["n_t"], p["stride"], p["n_early"])
    k = spring_constants(b, p["stiffness"])
    modes = eigenmodes(b, p["stiffness"])
    snap = t[nearest(t, p["snap_times"])]
    u, v = impulse_fields(b, 1, p["v0"], snap, stiffness=p["stiffness"], modes=modes)
    te_snap = particle_energies(b, u, v, k)[2].T                     # (S, N)
    out_r, out_r2 = [], []
    for tt in np.array_split(t_r, max(1, t_r.size // 256)):
        u, v = impulse_fields(b, 1, p["v0"], tt, stiffness=p["stiffness"], modes=modes)
        _, r, r2 = energy_moments(particle_energies(b, u, v, k)[2])
        out_r.append(r)
        out_r2.append(r2)
    u12, v12 = impulse_fields(b, 1, p["v0"], t, particles=[1, 2], stiffness=p["stiffness"],
                              modes=modes)
    te1 = source_energy(b, k, u12, v12)
    return te_snap, np.concatenate(out_r), np.concatenate(out_r2), te1


def _impulse_block(realizations, **p):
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
                res = cache
            else:
                res = _impulse_one(b, p)
                cache = res if xi == 0.0 else None
            te_snap, rr, rr2, te1 = res
            out["sum_te"][0, x] += te_snap
            out["sum_R"][0, x] += rr
            out["sum_r2"][0, x] += rr2
            out["sum_te1"][0, x] += te1
            out["te1_resid"][i, x] = te1[win].mean()
            out["fp_e"][i, x] = te_snap[0].sum()
    return out


def _impulse_kwargs(p):
    keys = ("seed", "n", "v0", "t_max", "n_t", "stride", "n_early", "snap_times", "stiffness")
    return {**{k: p[k] for k in keys}, "xis": tuple(p["xi"]), "snap_times": tuple(p["snap_times"])}


def _impulse_fingerprint(p, realizations):
    kw = _impulse_kwargs(p)
    return {"fp_e": np.concatenate([_impulse_block([r], **kw)["fp_e"] for r in realizations])}


def build_impulse(p, *, workers=1, checkpoint_dir=None, progress=True):
    """<TE_p> snapshots, <TE_1(t)>, <R(t)>, <r^2(t)> with jackknife replicates."""
    res = run_blocks(_impulse_block, p["realizations"], block_size=p["block_size"],
                     workers=workers, checkpoint_dir=checkpoint_dir, progress=progress,
                     desc="ch3_impulse", **_impulse_kwargs(p))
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
        attrs={"realizations": int(R), "source": 1, "v0": p["v0"], "dt": float(t[1] - t[0]),
               "stiffness": p["stiffness"], "resid_window": list(RESID_WINDOW),
               "description": "First-particle impulse, N = 1024: energies, R(t), r^2(t)"},
    )


# --------------------------------------------------------------------------------------------
# ch3_residual: residual source energy at t ~ 500 vs xi (Fig 3.5 b)


def _residual_block(realizations, *, seed, n, v0, xis, t_max, n_t, stiffness):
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
            u12, v12 = impulse_fields(b, 1, v0, tw, particles=[1, 2], stiffness=stiffness)
            te1 = source_energy(b, k, u12, v12)
            out["te1_win"][i, x] = te1.mean()
            out["te1_500"][i, x] = te1[i500]
            out["e0"][i, x] = 0.5 * b[0] * v0**2
    return out


def _residual_kwargs(p):
    return dict(seed=p["seed"], n=p["n"], v0=p["v0"], xis=tuple(p["xi"]), t_max=p["t_max"],
                n_t=p["n_t"], stiffness=p["stiffness"])


def _residual_fingerprint(p, realizations):
    kw = _residual_kwargs(p)
    return {"fp_te1": np.concatenate([_residual_block([r], **kw)["te1_win"]
                                      for r in realizations])}


def build_residual(p, *, workers=1, checkpoint_dir=None, progress=True):
    """Per-realization residual source energy (mean over 475 <= t <= 525 and at t ~ 500)."""
    res = run_blocks(_residual_block, p["realizations"], block_size=p["block_size"],
                     workers=workers, checkpoint_dir=checkpoint_dir, progress=progress,
                     desc="ch3_residual", **_residual_kwargs(p))
    return xr.Dataset(
        {"te1_win": (("realization", "xi"), res["te1_win"]),
         "te1_500": (("realization", "xi"), res["te1_500"]),
         "e0": (("realization", "xi"), res["e0"]),
         "fp_te1": (("realization", "xi"), res["te1_win"])},
        coords=dict(xi=list(p["xi"]), realization=np.arange(p["realizations"])),
        attrs={"realizations": int(p["realizations"]), "window": list(RESID_WINDOW),
               "block_size": int(p["block_size"]),
               "description": "Residual energy of the source particle at t ~ 500 (Fig 3.5b)"},
    )


# --------------------------------------------------------------------------------------------
# ch3_centre: centre impulse, N = 2049 (Fig 3.8)


def _centre_block(realizations, *, seed, n, v0, xis, t_max, n_t, snap_times, stiffness):
    t = np.linspace(0.0, t_max, n_t)
    snap = t[nearest(t, snap_times)]
    src = (n + 1) // 2
    out = {"sum_te": np.zeros((1, len(xis), len(snap), n)),
           "count": np.array([len(realizations)]),
           "fp_e": np.empty((len(realizations), len(xis)))}
    for x, xi in enumerate(xis):
        for i, r in enumerate(realizations):
            b = chain_masses(seed, r, xi, n)
            u, v = impulse_fields(b, src, v0, snap, stiffness=stiffness)
            te = particle_energies(b, u, v, stiffness)[2].T
            out["sum_te"][0, x] += te
            out["fp_e"][i, x] = te[0].sum()
    return out


def _centre_kwargs(p):
    return dict(seed=p["seed"], n=p["n"], v0=p["v0"], xis=tuple(p["xi"]), t_max=p["t_max"],
                n_t=p["n_t"], snap_times=tuple(p["snap_times"]), stiffness=p["stiffness"])


def _centre_fingerprint(p, realizations):
    kw = _centre_kwargs(p)
    return {"fp_e": np.concatenate([_centre_block([r], **kw)["fp_e"] for r in realizations])}


def build_centre(p, *, workers=1, checkpoint_dir=None, progress=True):
    res = run_blocks(_centre_block, p["realizations"], block_size=p["block_size"],
                     workers=workers, checkpoint_dir=checkpoint_dir, progress=progress,
                     desc="ch3_centre", **_centre_kwargs(p))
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
        attrs={"realizations": int(p["realizations"]), "source": (p["n"] + 1) // 2,
               "dt": float(t[1] - t[0]), "description": "Centre impulse, N = 2049 (Fig 3.8)"},
    )


# --------------------------------------------------------------------------------------------
# ch3_standing: standing waves, binned spectral energy and the Q matrix (Figs 3.11-3.18)


def standing_grids(p):
    tf = np.linspace(0.0, p["t_fine"], int(round(p["t_fine"] / p["dt_fine"])) + 1)
    tl = np.linspace(0.0, p["t_long"], int(round(p["t_long"] / p["dt_long"])) + 1)
    return tf, tl


def _standing_block(realizations, **p):
    tf, tl = standing_grids(p)
    t = np.concatenate([tf, tl[tl > tf[-1]]])
    n, modes = p["n"], p["modes"]
    k = wavenumber_grid(n)
    i = np.arange(1, n + 1)
    M = len(modes)
    out = {"sum_e": np.zeros((1, M, N_BINS, t.size)), "count": np.array([len(realizations)]),
           "fp_e": np.empty((len(realizations), M))}
    for j, r in enumerate(realizations):
        b = chain_masses(p["seed"], r, p["xi"], n)
        omega, S = eigenmodes(b, p["stiffness"])
        for m, mode in enumerate(modes):
            z0, w0 = modal_coefficients(b, S, u0=p["u0"] * np.sin(mode * 2 * np.pi * i / (n + 1)))
            u, v = synthesize(omega, S, z0, w0, t)
            e = bin_energy(wavenumber_energy(b, u, v, p["stiffness"]), k)
            out["sum_e"][0, m] += normalized_bins(e)
            out["fp_e"][j, m] = e[:, 0].sum()
    return out


def _standing_kwargs(p):
    keys = ("seed", "n", "xi", "u0", "t_fine", "dt_fine", "t_long", "dt_long", "stiffness")
    return {**{k: p[k] for k in keys}, "modes": tuple(p["modes"])}


def _standing_fingerprint(p, realizations):
    kw = _standing_kwargs(p)
    return {"fp_e": np.concatenate([_standing_block([r], **kw)["fp_e"] for r in realizations])}


def bin_of_mode(mode, n):
    """0-based bin of the wavenumber 2 pi mode / (N + 1) of a standing-wave mode."""
    from granwave_core.chain import bin_index

    return int(bin_index(2 * np.pi * mode / (n + 1)))


def q_matrices(e_fine, t_fine, modes, n, step, n_steps=80, t_fit2=40.0, decay_form="printed",
               proc2=True):
    """Q (Procedure 1 and 2) and fit parameters from ensemble means ê (M, B, T_fine).

    Procedure 1 uses every ``step``-th sample of the fine grid (output step step * dt_fine)."""
    q1 = np.full((N_BINS, N_BINS), np.nan)
    q1_se = np.full((N_BINS, N_BINS), np.nan)
    q2 = np.full((N_BINS, N_BINS), np.nan)
    par2 = np.full((N_BINS, N_BINS, 2), np.nan)
    sel2 = t_fine <= t_fit2 + 1e-9
    for m, mode in enumerate(modes):
        r = bin_of_mode(mode, n)
        col, se = fit_procedure1(t_fine[::step], e_fine[m][:, ::step], r, n_steps)
        q1[:, r], q1_se[:, r] = col, se
        if not proc2:
            continue
        c2, pr = procedure2_column(t_fine[sel2][::2], e_fine[m][:, sel2][:, ::2], r, decay_form)
        q2[:, r], par2[:, r] = c2, pr
    return q1, q1_se, q2, par2


def build_standing(p, *, workers=1, checkpoint_dir=None, progress=True):
    """Ensemble-mean normalized binned energy ⟨ê^(s)(t)⟩ for every agitated mode; Q matrices."""
    res = run_blocks(_standing_block, p["realizations"], block_size=p["block_size"],
                     workers=workers, checkpoint_dir=checkpoint_dir, progress=progress,
                     desc="ch3_standing", **_standing_kwargs(p))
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
            r = bin_of_mode(modes[m], p["n"])
            sel = tf <= 40.0 + 1e-9
            par2_feat_jk[b, f] = procedure2_column(tf[sel][::2], jk[b, m][:, :nf][:, sel][:, ::2],
                                                   r)[1]
    par2_feat = np.stack([procedure2_column(tf[tf <= 40.0 + 1e-9][::2],
                                            e_fine[m][:, tf <= 40.0 + 1e-9][:, ::2],
                                            bin_of_mode(modes[m], p["n"]))[1] for m in feat])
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


def build_standing_single(p, *, workers=1, checkpoint_dir=None, progress=True):
    n = p["n"]
    i = np.arange(1, n + 1)
    t = np.linspace(0.0, p["t_max"], p["n_t"])
    ts = np.linspace(0.0, p["t_spec"], p["n_spec"])
    kgrid = wavenumber_grid(n)
    us, tes = [], []
    for xi in p["xi"]:
        b = chain_masses(p["seed"], 0, xi, n)
        omega, S = eigenmodes(b, p["stiffness"])
        z0, w0 = modal_coefficients(b, S, u0=p["u0"] * np.sin(p["mode"] * 2 * np.pi * i / (n + 1)))
        u, v = synthesize(omega, S, z0, w0, t)
        us.append(u)
        tes.append(particle_energies(b, u, v, p["stiffness"])[2])
    b = chain_masses(p["seed"], 0, p["spec_xi"], n)
    omega, S = eigenmodes(b, p["stiffness"])
    tek, eh = [], []
    for mode in p["spec_modes"]:
        z0, w0 = modal_coefficients(b, S, u0=p["u0"] * np.sin(mode * 2 * np.pi * i / (n + 1)))
        u, v = synthesize(omega, S, z0, w0, ts)
        tk = wavenumber_energy(b, u, v, p["stiffness"])
        tek.append(tk)
        eh.append(normalized_bins(bin_energy(tk, kgrid)))
    masses0 = chain_masses(p["seed"], 0, p["xi"][-1], n)
    return xr.Dataset(
        {"u": (("xi", "particle", "time"), np.asarray(us).astype(np.float32)),
         "te": (("xi", "particle", "time"), np.asarray(tes).astype(np.float32)),
         "masses": (("particle",), masses0),
         "tek": (("spec_mode", "k", "time_spec"), np.asarray(tek).astype(np.float32)),
         "e_hat": (("spec_mode", "bin", "time_spec"), np.asarray(eh).astype(np.float32)),
         "fp_u": (("realization", "xi"), np.asarray(us)[:, :, -1].max(axis=1)[None])},
        coords=dict(xi=list(p["xi"]), particle=i, time=t, spec_mode=list(p["spec_modes"]),
                    k=kgrid, time_spec=ts, bin=np.arange(1, N_BINS + 1), realization=[0]),
        attrs={"realizations": 1, "mode": p["mode"], "spec_xi": p["spec_xi"],
               "description": "Single standing-wave realizations (Figs 3.9-3.12a)"},
    )


def _single_fingerprint(p, realizations):
    ds = build_standing_single(p)
    return {"fp_u": np.repeat(ds["fp_u"].values, len(realizations), axis=0)}


# --------------------------------------------------------------------------------------------
# registry


SPECS = [
    DatasetSpec(
        name="ch3_impulse", chapter=3, model_version=MODEL_VERSION,
        description="First-particle impulse N = 1024: <TE_p>, <TE_1(t)>, <R(t)>, <r^2(t)>",
        profiles=profiles(dict(realizations=4, block_size=2),
                           dict(realizations=500, block_size=25),
                           seed=20183, n=1024, v0=V0, xi=[0.0, 0.05, 0.1, 0.35], t_max=1024.0,
                           n_t=8192, stride=8, n_early=64, snap_times=list(SNAP_TIMES),
                           stiffness=STIFFNESS),
        build=build_impulse, fingerprint=_impulse_fingerprint,
        figures=("Fig 3.2", "Fig 3.3", "Fig 3.4", "Fig 3.5", "Fig 3.6", "Fig 3.7"),
    ),
    DatasetSpec(
        name="ch3_residual", chapter=3, model_version=MODEL_VERSION,
        description="Residual source energy at t ~ 500 vs xi (Fig 3.5b)",
        profiles=profiles(dict(realizations=4, block_size=2),
                           dict(realizations=100, block_size=10),
                           seed=20183, n=1024, v0=V0,
                           xi=[0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.35, 0.5],
                           t_max=1024.0, n_t=8192, stiffness=STIFFNESS),
        build=build_residual, fingerprint=_residual_fingerprint, figures=("Fig 3.5",),
    ),
    DatasetSpec(
        name="ch3_centre", chapter=3, model_version=MODEL_VERSION,
        description="Centre impulse N = 2049: <TE_p> at t ~ 750 (Fig 3.8)",
        profiles=profiles(dict(realizations=2, block_size=1),
                           dict(realizations=500, block_size=25),
                           seed=20183, n=2049, v0=V0, xi=[0.1, 0.35], t_max=1024.0, n_t=4096,
                           snap_times=[500.0, 750.0], stiffness=STIFFNESS),
        build=build_centre, fingerprint=_centre_fingerprint, figures=("Fig 3.8",),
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
        build=build_standing, fingerprint=_standing_fingerprint,
        figures=("Fig 3.12", "Fig 3.13", "Fig 3.14", "Fig 3.15", "Fig 3.16", "Fig 3.17",
                 "Fig 3.18"),
    ),
    DatasetSpec(
        name="ch3_standing_single", chapter=3, model_version=MODEL_VERSION,
        description="Single standing-wave realizations (Figs 3.9-3.12a)",
        profiles=profiles({}, {}, seed=20183, n=256, xi=[0.0, 0.35], u0=U0, mode=1,
                           t_max=512.0, n_t=513, spec_xi=0.35, spec_modes=[85, 38],
                           t_spec=64.0, n_spec=257, stiffness=STIFFNESS),
        build=build_standing_single, fingerprint=_single_fingerprint,
        figures=("Fig 3.9", "Fig 3.10", "Fig 3.11", "Fig 3.12"),
    ),
]

for _spec in SPECS:
    register(_spec, replace=True)
