"""Chapter 5 datasets: the long-wavelength coherent pulse in nonlinear Hertz chains.

Model (thesis Sect. 5.2): N = 512 moving particles between fixed walls, Hertz contacts
(Eq 5.3) with stiffness from Eq B.7 (the thesis's Eq 5.4 prints the form without the 1/3 powers,
see the errata; ``form`` is a parameter), static overlap Delta = kappa^(-2/3) (Eq 5.6), impulse
v0 on particle 1, velocity Verlet with dt = 1/1024 (the thesis's 9.7656e-4) up to t = 512.

Choices the thesis leaves open (stated in the book):

* output every 64 steps (dt_out = 1/16); the front markers are refined by interpolation;
* normal masses truncated at b > 0 and scaled by each chain's own mean (as in Chapter 2);
* realization r has the same masses in every case of the same xi (common random numbers), so
  the v0 comparison at fixed xi is paired;
* the ordered chain is deterministic: one realization per v0;
* markers are searched only before the reflection from the far wall can arrive
  (:func:`reflection_time`), so particles near the wall have no markers;
* markers are picked on the ensemble-mean displacement (the coherent front); uncertainties are
  delete-one-block jackknife errors.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from granwave_core.chain import FRONT_MARKERS, front_markers, hertz_impulse, sample_masses
from granwave_core.datasets import DatasetSpec, register
from granwave_core.datasets.ch2 import jackknife_blocks
from granwave_core.ensemble import realization_rng, run_blocks

MODEL_VERSION = "ch5-1"
N = 512
DT = 1.0 / 1024
T_MAX = 512.0
N_SUB = 64  # output every 64 steps: dt_out = 1/16
TRACE_PARTICLES = (100, 150)
EDGE_SPEED = 1.3  # above every front speed seen (the linear sound speed is sqrt(3/2) = 1.22)
CASES = ((0.0, 0.001), (0.0, 0.01), (0.0, 0.1), (0.1, 0.1), (0.2, 0.1), (0.5, 0.1),
         (0.2, 0.001), (0.2, 0.01))


def record_particles(n: int = N, trace=TRACE_PARTICLES) -> list[int]:
    """Particles whose displacement is recorded: 40 log-spaced, every 8th, and the traces."""
    logs = np.unique(np.round(np.logspace(0, np.log10(n), 40)).astype(int))
    return sorted(set(logs.tolist()) | set(range(8, n + 1, 8)) | set(trace))


def time_grid(t_max: float = T_MAX, dt: float = DT, n_sub: int = N_SUB) -> np.ndarray:
    """Output grid ``0, n_sub dt, 2 n_sub dt, ..., t_max``."""
    step = n_sub * dt
    return np.arange(0.0, t_max + step / 2, step)


def reflection_time(particles, n: int = N, speed: float = EDGE_SPEED) -> np.ndarray:
    """Earliest time the pulse reflected by the far wall can reach each particle,
    ``(2 (N + 1) - i) / speed``: the front markers are searched before it."""
    return (2.0 * (n + 1) - np.asarray(particles, dtype=float)) / speed


def chain_masses(seed: int, r: int, xi: float, n: int = N) -> np.ndarray:
    """Scaled normal masses of realization ``r`` (same variates for every xi)."""
    return sample_masses(n, xi, "normal", realization_rng(seed, r, 0), scale=True)


def _cases(p):
    return [(float(x), float(v)) for x, v in p["cases"]]


def _fronts_block(realizations, *, seed, cases, n, dt, t_max, n_sub, particles, form):
    t = time_grid(t_max, dt, n_sub)
    C, P = len(cases), len(particles)
    s = np.zeros((1, C, P, t.size))
    umax = np.full((len(realizations), C), np.nan)
    drift = np.full((len(realizations), C), np.nan)
    i100 = len(particles) // 2  # fingerprint: the peak of a mid-chain particle
    for c, (xi, v0) in enumerate(cases):
        if xi == 0:
            continue  # deterministic: computed once by the builder
        m = np.stack([chain_masses(seed, r, xi, n) for r in realizations])
        res = hertz_impulse(m, v0, t, dt=dt, particles=list(particles), form=form)
        u = res["u"].values  # (R, P, T)
        s[0, c] = u.sum(axis=0)
        umax[:, c] = u[:, i100].max(axis=1)
        drift[:, c] = np.abs(res["energy"].values - res["energy"].values[:, :1]).max(axis=1) \
            / res["energy"].values[:, 0]
    return {"sum_u": s, "count": np.array([len(realizations)]), "fp_umax": umax,
            "drift": drift}


def _kwargs(p):
    return dict(seed=p["seed"], cases=_cases(p), n=p["n"], dt=p["dt"], t_max=p["t_max"],
                n_sub=p["n_sub"], particles=tuple(record_particles(p["n"], p["trace_particles"])),
                form=p["form"])


def _ordered(p, v0, t, particles):
    """The ordered chain (unit masses): one run, u of shape (P, T), and its energy drift."""
    res = hertz_impulse(np.ones(p["n"]), v0, t, dt=p["dt"], particles=list(particles),
                        form=p["form"])
    return res["u"].values, res.attrs["energy_drift"]


def _fingerprint(p, realizations):
    return {"fp_umax": np.concatenate([_fronts_block([r], **_kwargs(p))["fp_umax"]
                                       for r in realizations])}


def build_fronts(p, *, workers=1, checkpoint_dir=None, progress=True):
    """Ensemble-mean u(t) of the recorded particles for each (xi, v0) case; front markers on it,
    with jackknife replicates; single realizations; energy drift."""
    kw = _kwargs(p)
    particles = kw["particles"]
    cases = kw["cases"]
    t = time_grid(p["t_max"], p["dt"], p["n_sub"])
    res = run_blocks(_fronts_block, p["realizations"], block_size=p["block_size"],
                     workers=workers, checkpoint_dir=checkpoint_dir, progress=progress,
                     desc="ch5_fronts", **kw)
    sums, counts = res["sum_u"], res["count"]
    mean = sums.sum(0) / counts.sum()
    jk = jackknife_blocks(sums, counts)
    drift = res["drift"].max(axis=0)  # NaN for the ordered cases, filled below
    single = np.empty((len(cases), len(particles), t.size))
    for c, (xi, v0) in enumerate(cases):
        if xi == 0:
            u, d = _ordered(p, v0, t, particles)
            mean[c] = u
            jk[:, c] = u
            single[c] = u
            drift[c] = d
        else:
            m = chain_masses(p["seed"], 0, xi, p["n"])
            single[c] = hertz_impulse(m, v0, t, dt=p["dt"], particles=list(particles),
                                      form=p["form"])["u"].values
    t_end = reflection_time(particles, p["n"])
    picks = np.stack([front_markers(t, mean, method=r, t_end=t_end)
                      for r in ("sample", "interp")], -2)
    picks_jk = np.stack([front_markers(t, jk, method=r, t_end=t_end)
                         for r in ("sample", "interp")], -2)
    tidx = [particles.index(q) for q in p["trace_particles"]]
    case_names = [f"xi={x:g}, v0={v:g}" for x, v in cases]
    ds = xr.Dataset(
        {
            "u_mean": (("case", "trace_particle", "time"), mean[:, tidx].astype(np.float32)),
            "u_single": (("case", "trace_particle", "time"), single[:, tidx].astype(np.float32)),
            "markers": (("case", "particle", "rule", "marker"), picks),
            "markers_jk": (("block", "case", "particle", "rule", "marker"), picks_jk),
            "realizations_used": (("case",), [1 if x == 0 else int(p["realizations"])
                                              for x, _ in cases]),
            "energy_drift": (("case",), drift),
            "block_count": (("block",), counts),
            "fp_umax": (("realization", "case"), res["fp_umax"]),
        },
        coords=dict(case=case_names, case_xi=("case", [x for x, _ in cases]),
                    case_v0=("case", [v for _, v in cases]), particle=list(particles),
                    trace_particle=list(p["trace_particles"]), rule=["sample", "interp"],
                    marker=list(FRONT_MARKERS), time=t, block=np.arange(counts.size),
                    realization=np.arange(p["realizations"])),
        attrs={"realizations": int(p["realizations"]), "dt": p["dt"],
               "energy_drift": float(np.max(drift)), "opened": 0,
               "description": "Coherent front of the nonlinear Hertz chain (Chapter 5)"},
    )
    ds["energy_drift"].attrs["long_name"] = "max relative drift of the wave energy (Verlet)"
    ds["markers"].attrs["long_name"] = "front markers of the ensemble-mean displacement"
    return ds


SPECS = [
    DatasetSpec(
        name="ch5_fronts", chapter=5, model_version=MODEL_VERSION,
        description="Coherent front of nonlinear Hertz chains, N = 512 (Figs 5.1, 5.3-5.11)",
        profiles={
            "quick": dict(seed=20185, n=N, dt=DT, t_max=T_MAX, n_sub=N_SUB, form="B7",
                          cases=[list(c) for c in CASES], realizations=8, block_size=4,
                          trace_particles=list(TRACE_PARTICLES)),
            "thesis": dict(seed=20185, n=N, dt=DT, t_max=T_MAX, n_sub=N_SUB, form="B7",
                           cases=[list(c) for c in CASES], realizations=500, block_size=25,
                           trace_particles=list(TRACE_PARTICLES)),
        },
        build=build_fronts, fingerprint=_fingerprint,
        figures=tuple(f"Fig 5.{k}" for k in (1, 3, 4, 5, 6, 7, 8, 9, 10, 11)) + ("Fig 1.3",),
    ),
]

for _spec in SPECS:
    register(_spec, replace=True)
