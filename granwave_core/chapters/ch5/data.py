"""Chapter 5 datasets: the long-wavelength coherent pulse in nonlinear Hertz chains, and a
simulation in place of the photoelastic experiments.

``ch5_fronts``
--------------
Model (thesis Sect. 5.2): N = 512 moving particles between fixed walls, Hertz contacts
(Eq 5.3) with stiffness from Eq B.7 (the thesis's Eq 5.4 prints the form without the 1/3 powers,
see the errata; ``form`` is a parameter), static overlap Delta = kappa^(-2/3) (Eq 5.6), impulse
v0 on particle 1, velocity Verlet with dt = 1/1024 (the thesis's 9.7656e-4) up to t = 512.

Choices the thesis leaves open (stated in the book):

* output every 64 steps (dt_out = 1/16); the front markers are refined by interpolation;
* normal masses truncated at b > 0 and scaled by each chain's own mean (as in Chapter 2);
* realization r has the same masses in every case of the same xi (common random numbers), so
  the v0 comparison at fixed xi is paired;
* the ordered chain is deterministic: one realization per v0 (computed by the reduction);
* markers are searched only before the reflection from the far wall can arrive
  (:func:`reflection_time`), so particles near the wall have no markers;
* markers are picked on the ensemble-mean displacement (the coherent front); uncertainties are
  delete-one-block jackknife errors.

``ch5_photo_sim`` (Sect. 5.4-5.5, a SIMULATION, not the experiment)
-------------------------------------------------------------------
The thesis's photoelastic chain (12 discs of Clear Flex 50 in an acrylic container, a plunger
tap, a 10000 fps camera; Figs 5.12-5.18) measured the peak contact force along the chain and
fitted ``F_p = a exp(-b p)``. The photographs and measured forces are not public, so those
numbers cannot be recomputed (``data/thesis/ch5_photoelastic.json`` holds them as thesis
values). This dataset computes the closest thing the thesis's own model allows, and it is
labelled as a simulation wherever it is shown:

* the 1D nonlinear Hertz chain of Chapter 5 (Eq 5.3; stiffness Eq B.7 with radius ~ b^(1/3),
  overlap Delta = kappa^(-2/3), so every contact carries the static force 1), integrated by
  velocity Verlet (:func:`granwave_core.chain.hertz_impulse`) with the Chapter 5 step 1/1024;
  the contact forces (Eq 3.1) are :func:`granwave_core.chain.contact_forces`; the experiment
  used 2D discs (a disc's mass scales as r^2 and its Hertz-like contact law differs), the
  model uses spheres;
* N = 12 particles between fixed walls (the walls enter the stiffness as particles of mass 1,
  ``contacts.WALL_MASS``); an impulse v0 on particle 1 (the plunger side);
* ``mono``: all masses 1; ``bi``: alternating big / small starting with a big particle, radius
  ratio 0.4 (0.8 cm / 2 cm), masses b ~ r^3 normalized to mean 1;
* v0 = 0.05, small enough that no contact opens (checked: the run raises otherwise).

Peak force of particle p (p = 1..12): the dynamic force ``F_c - 1`` on its far-side contact
c = p (between p and p + 1; c = 12 is the contact with the right wall), maximized over its
*first compressive lobe*: the first time interval in which ``F_c - 1`` exceeds 10 % of the
largest dynamic force at any contact (the first coherent peak of Fig 5.17a). A plain maximum
over time would pick up later oscillations and the reflection from the far wall. The same
arrangement continued to 64 particles (``peak_long``) shows which of the 12 contacts the far-wall
reflection reaches within the first lobe. ``F_p = a exp(-b p)`` is fitted by least squares on
``log F_p`` over p = 1..p_max for p_max = 10, 11, 12; the claim uses p_max = 11 (the far-side
contact of particle 12 is the wall contact, where the reflected pulse doubles the force). The
arrangement is deterministic: one "realization", whose block computes both chains.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from granwave_core.chain import (
    FRONT_MARKERS,
    STIFFNESS_FORMS,
    contact_forces,
    front_markers,
    hertz_impulse,
    sample_masses,
)
from granwave_core.datasets import DatasetSpec, Param
from granwave_core.ensemble import realization_rng
from granwave_core.stats import jackknife_blocks

MODEL_VERSION = "ch5-1"
N = 512
DT = 1.0 / 1024
T_MAX = 512.0
N_SUB = 64  # output every 64 steps: dt_out = 1/16
TRACE_PARTICLES = (100, 150)
EDGE_SPEED = 1.3  # above every front speed seen (the linear sound speed is sqrt(3/2) = 1.22)
CASES = ((0.0, 0.001), (0.0, 0.01), (0.0, 0.1), (0.1, 0.1), (0.2, 0.1), (0.5, 0.1),
         (0.2, 0.001), (0.2, 0.01))

PHOTO_MODEL_VERSION = "ch5photo-1"
CHAINS = ("mono", "bi")
FIT_PMAX = (10, 11, 12)
CLAIM_PMAX = 11
FIT_KEYS = ("a", "b", "b_se", "a_se", "rms_log_residual")


# ------------------------------------------------------------------------------------------
# ch5_fronts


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


def fronts_arguments(p) -> dict:
    """Keyword arguments of :func:`fronts_block` from the parameters."""
    return dict(seed=p["seed"], cases=[(float(x), float(v)) for x, v in p["cases"]], n=p["n"],
                dt=p["dt"], t_max=p["t_max"], n_sub=p["n_sub"],
                particles=tuple(record_particles(p["n"], p["trace_particles"])), form=p["form"])


def fronts_block(realizations, *, seed, cases, n, dt, t_max, n_sub, particles, form):
    """Disordered cases of a block of realizations: the block sum of u(t) of the recorded
    particles (1, case, particle, time), the peak of a mid-chain particle (fingerprint) and the
    energy drift per realization (NaN for the ordered cases, which the reduction computes)."""
    t = time_grid(t_max, dt, n_sub)
    C, P = len(cases), len(particles)
    s = np.zeros((1, C, P, t.size))
    umax = np.full((len(realizations), C), np.nan)
    drift = np.full((len(realizations), C), np.nan)
    i100 = len(particles) // 2  # fingerprint: the peak of a mid-chain particle
    for c, (xi, v0) in enumerate(cases):
        if xi == 0:
            continue  # deterministic: computed once by the reduction
        m = np.stack([chain_masses(seed, r, xi, n) for r in realizations])
        res = hertz_impulse(m, v0, t, dt=dt, particles=list(particles), form=form)
        u = res["u"].values  # (R, P, T)
        s[0, c] = u.sum(axis=0)
        umax[:, c] = u[:, i100].max(axis=1)
        drift[:, c] = np.abs(res["energy"].values - res["energy"].values[:, :1]).max(axis=1) \
            / res["energy"].values[:, 0]
    return {"sum_u": s, "count": np.array([len(realizations)]), "fp_umax": umax,
            "drift": drift}


def fronts_reduce(p, res):
    """Ensemble-mean u(t) of the recorded particles for each (xi, v0) case; front markers on it,
    with jackknife replicates; single realizations; energy drift. The ordered cases (xi = 0)
    are one deterministic run each, done here."""
    kw = fronts_arguments(p)
    particles, cases = kw["particles"], kw["cases"]
    t = time_grid(p["t_max"], p["dt"], p["n_sub"])
    sums, counts = res["sum_u"], res["count"]
    mean = sums.sum(0) / counts.sum()
    jk = jackknife_blocks(sums, counts)
    drift = res["drift"].max(axis=0)  # NaN for the ordered cases, filled below
    single = np.empty((len(cases), len(particles), t.size))
    for c, (xi, v0) in enumerate(cases):
        if xi == 0:
            run = hertz_impulse(np.ones(p["n"]), v0, t, dt=p["dt"], particles=list(particles),
                                form=p["form"])
            u = run["u"].values
            mean[c] = u
            jk[:, c] = u
            single[c] = u
            drift[c] = run.attrs["energy_drift"]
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
    return xr.Dataset(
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


# ------------------------------------------------------------------------------------------
# ch5_photo_sim


def photo_masses(kind: str, n: int, radius_ratio: float) -> np.ndarray:
    """Masses of the simulated chain: all 1 (``mono``) or alternating big / small (``bi``).

    ``bi`` starts with a big particle; masses scale as r^3 (spheres, the thesis's 1D model) and
    are normalized to mean 1, so the mean mass and the time unit are those of ``mono``.
    """
    if kind == "mono":
        return np.ones(n)
    if kind != "bi":
        raise ValueError(f"kind must be 'mono' or 'bi', got {kind!r}")
    if not 0.0 < radius_ratio <= 1.0:
        raise ValueError(f"radius_ratio must be in (0, 1], got {radius_ratio!r}")
    m = np.where(np.arange(n) % 2 == 0, 1.0, radius_ratio**3)
    return m / m.mean()


def first_lobe_peak(f: np.ndarray, threshold: float) -> tuple[int, int, int]:
    """Index of the maximum of ``f`` over its first interval above ``threshold``.

    Returns ``(i_peak, i_start, i_end)`` (``i_end`` exclusive); ValueError if ``f`` never exceeds
    the threshold.
    """
    above = f > threshold
    if not above.any():
        raise ValueError(f"force never exceeds the threshold {threshold:.3g}")
    i0 = int(np.argmax(above))
    below = np.flatnonzero(~above[i0:])
    i1 = i0 + int(below[0]) if below.size else f.size
    return i0 + int(np.argmax(f[i0:i1])), i0, i1


def exp_fit(p: np.ndarray, f: np.ndarray) -> dict:
    """Least-squares fit of ``log f = log a - b p``; a, b and their standard errors.

    The standard errors come from the residual variance (p.size - 2 degrees of freedom): the
    arrangement is deterministic, so they measure how well an exponential describes the decay,
    not sampling noise.
    """
    p = np.asarray(p, dtype=float)
    y = np.log(np.asarray(f, dtype=float))
    A = np.column_stack([np.ones_like(p), -p])
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    r = y - A @ coef
    dof = p.size - 2
    s2 = float(r @ r) / dof
    cov = s2 * np.linalg.inv(A.T @ A)
    a = float(np.exp(coef[0]))
    return {"a": a, "b": float(coef[1]), "b_se": float(np.sqrt(cov[1, 1])),
            "a_se": a * float(np.sqrt(cov[0, 0])),
            "rms_log_residual": float(np.sqrt(r @ r / p.size))}


def _dynamic_forces(kind, n, *, radius_ratio, v0, dt, t):
    """Hertz impulse response of one arrangement: dynamic forces ``F_c - 1`` (N + 1, T), the
    overlap ratio, the run's attrs and the masses."""
    m = photo_masses(kind, n, radius_ratio)
    res = hertz_impulse(m, v0, t, dt=dt)   # raises ContactOpenedError if a contact opens
    force, ratio = contact_forces(m, res["u"].values)
    return force - 1.0, ratio, res.attrs, m   # the static force is 1 (Eq B.8)


def photo_block(realizations, *, n, n_long, radius_ratio, v0, dt, t_max, n_t, lobe_fraction):
    """Both arrangements (``CHAINS``), deterministic, for each of ``realizations`` (one): their
    dynamic contact forces, the first-lobe peak force of each particle's far-side contact
    (``fp_peak``, the fingerprint), its time and lobe, and the same peaks in the arrangement
    continued to ``n_long`` particles (no far-wall reflection within the first lobes)."""
    t = np.linspace(0.0, t_max, n_t)
    kw = dict(radius_ratio=radius_ratio, v0=v0, dt=dt, t=t)
    out = {k: [] for k in ("force", "fp_peak", "peak_time", "lobe", "peak_long", "threshold",
                           "energy_drift", "min_overlap_ratio", "masses", "dt")}
    for kind in CHAINS:
        dyn, ratio, attrs, m = _dynamic_forces(kind, n, **kw)
        thr = lobe_fraction * dyn[1:].max()
        idx = [first_lobe_peak(dyn[c], thr) for c in range(1, n + 1)]
        dyn_long = _dynamic_forces(kind, n_long, **kw)[0]
        out["force"].append(dyn)
        out["fp_peak"].append([dyn[c, i[0]] for c, i in zip(range(1, n + 1), idx)])
        out["peak_time"].append([t[i[0]] for i in idx])
        out["lobe"].append([[t[i[1]], t[min(i[2], t.size - 1)]] for i in idx])
        out["peak_long"].append([dyn_long[c, first_lobe_peak(dyn_long[c], thr)[0]]
                                 for c in range(1, n + 1)])
        out["threshold"].append(thr)
        out["energy_drift"].append(attrs["energy_drift"])
        out["min_overlap_ratio"].append(ratio.min())
        out["masses"].append(m)
        out["dt"].append(float(attrs["dt"]))
    one = {k: np.asarray(v, dtype=float) for k, v in out.items()}
    return {k: np.stack([v for _ in realizations]) for k, v in one.items()}


def photo_reduce(p, res):
    """Contact forces, first-lobe peak forces and exponential fits of the two 12-particle
    chains (realization 0 of :func:`photo_block`)."""
    n = int(p["n"])
    r = {k: v[0] for k, v in res.items()}
    pnum = np.arange(1, n + 1)
    rows = [[exp_fit(pnum[:pmax], pk[:pmax]) for pmax in FIT_PMAX] for pk in r["fp_peak"]]
    fits = {key: [[f[key] for f in row] for row in rows] for key in FIT_KEYS}
    t = np.linspace(0.0, p["t_max"], p["n_t"])
    return xr.Dataset(
        {
            "force": (("chain", "contact", "time"), r["force"].astype(np.float32)),
            "masses": (("chain", "particle"), r["masses"]),
            "peak": (("chain", "particle"), r["fp_peak"]),
            "peak_time": (("chain", "particle"), r["peak_time"]),
            "lobe": (("chain", "particle", "edge"), r["lobe"]),
            "peak_long": (("chain", "particle"), r["peak_long"]),
            "threshold": (("chain",), r["threshold"]),
            "fit_a": (("chain", "pmax"), np.asarray(fits["a"])),
            "fit_a_se": (("chain", "pmax"), np.asarray(fits["a_se"])),
            "fit_b": (("chain", "pmax"), np.asarray(fits["b"])),
            "fit_b_se": (("chain", "pmax"), np.asarray(fits["b_se"])),
            "fit_rms_log_residual": (("chain", "pmax"), np.asarray(fits["rms_log_residual"])),
            "energy_drift": (("chain",), r["energy_drift"]),
            "min_overlap_ratio": (("chain",), r["min_overlap_ratio"]),
            "fp_peak": (("realization", "chain", "particle"), res["fp_peak"]),
        },
        coords=dict(chain=list(CHAINS), contact=np.arange(n + 1), particle=pnum,
                    time=t, pmax=list(FIT_PMAX), edge=["start", "end"], realization=[0]),
        attrs={"realizations": 1, "v0": p["v0"], "radius_ratio": p["radius_ratio"],
               "claim_pmax": CLAIM_PMAX, "n_long": int(p["n_long"]),
               "energy_drift": float(r["energy_drift"].max()), "opened": 0,
               "dt": float(r["dt"][-1]),
               "description": "SIMULATION (1D Hertz chain) in place of the photoelastic "
                              "experiments of Sect. 5.4-5.5; not the experiment"},
    )


# ------------------------------------------------------------------------------------------
# metadata (CF attributes of every stored variable) and the parameters a user may set
#
# Units (Sect. 5.2.1): mass m0 = the mean mass (b = m / m0), length d0 = the characteristic
# static overlap Delta_o (u = u~ / Delta_o), time t0 = t_c; forces in m0 d0/t0^2, which is the
# static contact force (every contact carries the force 1 at rest, Eq 5.6).

_FORCE = "m0 d0/t0^2"

_BLOCK = dict(long_name="block number b (realizations b*block_size .. (b+1)*block_size - 1), "
                        "the unit of the delete-one-block jackknife", units="1", symbol="",
              reference="Sect. 5.2.5")
_MARKERS = ("front markers of the ensemble-mean displacement of each recorded particle: the "
            "times of 10 % and 50 % of the peak before it, of the peak, of 50 % and 10 % after "
            "it and of the first zero crossing after it (NaN: not found before the far-wall "
            "reflection can arrive)")
_FRONTS_VARIABLES = {
    "u_mean": dict(long_name="ensemble-mean displacement of the traced particles (float32; the "
                             "ordered cases are one deterministic run)", units="d0",
                   symbol="\\langle u^{(i)}(t) \\rangle", reference="Eq 5.3; Figs 5.3-5.7"),
    "u_single": dict(long_name="displacement of the traced particles in realization 0 (float32)",
                     units="d0", symbol="u^{(i)}(t)", reference="Eq 5.3; Figs 5.1, 5.3"),
    "markers": dict(long_name=_MARKERS, units="t0", symbol="t_{peak}, t_{50\\%}",
                    reference="Sect. 5.3.1; Fig 5.4; Eq 5.16"),
    "markers_jk": dict(long_name="delete-one-block jackknife replicates of markers (picked on "
                                 "the ensemble mean without block b; the ordered cases repeat "
                                 "their one run)", units="t0", symbol="t_{peak}, t_{50\\%}",
                       reference="Sect. 5.3.1; Fig 5.4"),
    "realizations_used": dict(long_name="realizations averaged in each case (1: the "
                                        "deterministic ordered chain)", units="1", symbol="",
                              reference="Sect. 5.2.5"),
    "energy_drift": dict(long_name="max relative drift of the wave energy (Verlet) in each case",
                         units="1", symbol="", reference="Sect. 5.2.3"),
    "block_count": dict(long_name="number of realizations in each block", units="1", symbol="",
                        reference="Sect. 5.2.5"),
    "fp_umax": dict(long_name="verification fingerprint: peak displacement of the middle "
                              "recorded particle per realization and case (NaN for the ordered "
                              "cases, which the reduction computes)", units="d0", symbol="",
                    reference="Eq 5.3"),
    "case": dict(long_name="label 'xi=<xi>, v0=<v0>' of the (disorder, impulse) case", units="1",
                 symbol="", reference="Sect. 5.3"),
    "case_xi": dict(long_name="disorder parameter of the case: standard deviation of the normal "
                              "mass distribution (truncated to b > 0, each chain scaled by its "
                              "own mean)", units="1", symbol="\\xi", reference="Eq 5.15"),
    "case_v0": dict(long_name="impulse velocity of particle 1 in the case", units="d0/t0",
                    symbol="v_o", reference="Sect. 5.3; Figs 5.6, 5.9, 5.11"),
    "particle": dict(long_name="recorded particle number i (40 log-spaced, every 8th and the "
                               "traced ones)", units="1", symbol="i",
                     reference="Figs 5.8-5.11"),
    "trace_particle": dict(long_name="particle number i whose whole u(t) is stored", units="1",
                           symbol="i", reference="Figs 5.1, 5.3-5.7"),
    "rule": dict(long_name="marker refinement: sample = the grid sample, interp = interpolated "
                           "between samples", units="1", symbol="", reference="Sect. 5.3.1"),
    "marker": dict(long_name="front marker: 10%L, 50%L (rising side), peak, 50%R, 10%R (falling "
                             "side), ZC (first zero crossing after the peak)", units="1",
                   symbol="", reference="Fig 5.4"),
    "time": dict(long_name="output time, every n_sub Verlet steps", units="t0", symbol="t",
                 reference="Sect. 5.3"),
    "block": _BLOCK,
    "realization": dict(long_name="realization number r (masses from SeedSequence(seed, "
                                  "spawn_key=(r, 0)), the same for every case of a xi)",
                        units="1", symbol="", reference="Sect. 5.2.5"),
}

_SIM = "Sect. 5.5; Figs 5.17-5.18 (simulated)"
_FIT = "least-squares fit log F_p = log a - b p over p = 1..pmax"
_PHOTO_VARIABLES = {
    "force": dict(long_name="dynamic contact force F_c - 1 (static force 1) of contact c, "
                            "between particles c and c + 1 (float32)", units=_FORCE,
                  symbol="F_c - 1", reference="Eq 3.1; Figs 5.17a, 5.18a (simulated)"),
    "masses": dict(long_name="scaled masses (mono: all 1; bi: alternating big / small, b ~ r^3, "
                             "mean 1)", units="m0", symbol="b^{(p)}", reference="Sect. 5.5"),
    "peak": dict(long_name="first-lobe peak of F_c - 1 on the far-side contact c = p",
                 units=_FORCE, symbol="F_p", reference=_SIM),
    "peak_time": dict(long_name="time of the first-lobe peak", units="t0", symbol="",
                      reference=_SIM),
    "lobe": dict(long_name="start and end time of the first compressive lobe (F_c - 1 above the "
                           "threshold)", units="t0", symbol="", reference=_SIM),
    "peak_long": dict(long_name="same, chain continued to n_long particles (attribute n_long): "
                                "the first-lobe peak without the far-wall reflection",
                      units=_FORCE, symbol="F_p", reference=_SIM),
    "threshold": dict(long_name="lobe threshold: lobe_fraction times the largest dynamic force "
                                "at any contact", units=_FORCE, symbol="", reference=_SIM),
    "fit_a": dict(long_name=f"amplitude a of the {_FIT}", units=_FORCE, symbol="a",
                  reference=_SIM),
    "fit_a_se": dict(long_name="standard error of fit_a from the residual variance (a "
                               "deterministic chain: the quality of the exponential, not noise)",
                     units=_FORCE, symbol="", reference=_SIM),
    "fit_b": dict(long_name=f"decay rate b per particle of the {_FIT}", units="1", symbol="b",
                  reference=_SIM),
    "fit_b_se": dict(long_name="standard error of fit_b from the residual variance", units="1",
                     symbol="", reference=_SIM),
    "fit_rms_log_residual": dict(long_name="rms residual of log F_p about the fit", units="1",
                                 symbol="", reference=_SIM),
    "energy_drift": dict(long_name="relative energy drift of the Verlet run", units="1",
                         symbol="", reference="Sect. 5.2.3"),
    "min_overlap_ratio": dict(long_name="min over contacts and time of delta / Delta (> 0: no "
                                        "contact opened)", units="1", symbol="\\delta/\\Delta",
                              reference="Eq 5.6"),
    "fp_peak": dict(long_name="verification fingerprint: peak", units=_FORCE, symbol="F_p",
                    reference=_SIM),
    "chain": dict(long_name="arrangement: mono (equal masses) or bi (alternating big / small, "
                            "radius ratio radius_ratio)", units="1", symbol="",
                  reference="Sect. 5.5"),
    "contact": dict(long_name="contact number c = 0..N between particles c and c + 1 (0 and "
                              "N + 1 are the walls)", units="1", symbol="c",
                    reference="Eq 3.1"),
    "particle": dict(long_name="particle number p (1 = the plunger side)", units="1",
                     symbol="p", reference="Sect. 5.5"),
    "time": dict(long_name="output time", units="t0", symbol="t", reference=_SIM),
    "pmax": dict(long_name="last particle p of the exponential fit", units="1", symbol="",
                 reference=_SIM),
    "edge": dict(long_name="start or end of the first lobe", units="1", symbol="",
                 reference=_SIM),
    "realization": dict(long_name="realization number (only 0: the arrangement is "
                                  "deterministic)", units="1", symbol="", reference=_SIM),
}

#: Largest number of blocks, and of bytes the block sums and one block's run may take.
_MAX_BLOCKS = 200
_MAX_BYTES = 12 * 2**30

_DT = Param("velocity-Verlet time step (Sect. 5.3: 9.7656e-4 = 1/1024); a run raises if it "
            "exceeds the stability bound of its chain (integrate.max_stable_dt)", "float",
            lo=2.0**-14, hi=2.0**-7, units="t0")
_FRONTS_PARAMETERS = {
    "seed": Param("seed of the random masses: realization r draws from SeedSequence(seed, "
                  "spawn_key=(r, 0)), the same variates for every case (Sect. 5.2.5)", "int",
                  lo=0),
    "n": Param("chain length N (Sect. 5.3; thesis 512); at least 400: the width exponent is "
               "fitted over particles 32-400 (analysis.FIT_RANGE)", "int", lo=400, hi=4096),
    "t_max": Param("time span (Sect. 5.3: 512 units); the front passes particle 400, the end of "
                   "the width fit, near t ~ 330-400", "float", lo=512.0, hi=4096.0, units="t0"),
    "dt": _DT,
    "form": Param("Hertz stiffness: B7 = Eq B.7 (radius ~ b^(1/3)), 3.6 = Eqs 3.6 / 5.4 as "
                  "printed (errata)", "str", choices=STIFFNESS_FORMS),
    "trace_particles": Param("particles whose whole u(t) is stored, increasing, <= N (Figs 5.1, "
                             "5.3-5.7 draw 100 and 150)", "ints", lo=1, min_len=1, max_len=8),
    "realizations": Param("number of realizations of the ensemble average < > (Sect. 5.2.5; "
                          "thesis 500)", "int", lo=2, hi=2000),
    "block_size": Param("realizations per block of the delete-one-block jackknife (realizations "
                        "must be a multiple of it, 2 to 200 blocks)", "int", lo=1, hi=1000),
}
_PHOTO_PARAMETERS = {
    "n": Param("particles of the simulated chain (Sect. 5.4: 12 discs); at least 12, the fits "
               "use p = 1..10, 11 and 12", "int", lo=12, hi=64),
    "n_long": Param("the same arrangement continued to n_long > n particles, whose first lobes "
                    "no far-wall reflection reaches", "int", lo=16, hi=1024),
    "radius_ratio": Param("radius ratio small / big of the bidisperse chain (Sect. 5.5: 0.8 cm / "
                          "2 cm = 0.4)", "float", lo=0.1, hi=1.0),
    "v0": Param("impulse velocity of particle 1, the plunger side; the run raises if a contact "
                "opens", "float", lo=1e-4, hi=0.2, units="d0/t0"),
    "dt": _DT,
    "t_max": Param("time span of the run, at least 2 n so that the first lobe of the last "
                   "contact is complete", "float", lo=16.0, hi=512.0, units="t0"),
    "lobe_fraction": Param("the first lobe of a contact is its first interval with F_c - 1 above "
                           "lobe_fraction times the largest dynamic force at any contact",
                           "float", lo=0.01, hi=0.5),
}


def _check_fronts(p):
    """ch5_fronts: equal blocks (``stats.jackknife_se`` weighs blocks equally), traced particles
    in the chain, and the block sums and one block's run within _MAX_BYTES."""
    r, b = p["realizations"], p["block_size"]
    if r % b or not 2 <= r // b <= _MAX_BLOCKS:
        raise ValueError(f"realizations must be a multiple of block_size = {b} giving 2 to "
                         f"{_MAX_BLOCKS} blocks, got realizations = {r} ({r / b:g} blocks)")
    tr = list(p["trace_particles"])
    if any(q2 <= q1 for q1, q2 in zip(tr, tr[1:])) or max(tr) > p["n"]:
        raise ValueError(f"trace_particles must be increasing particle numbers <= n = {p['n']}, "
                         f"got {tr}")
    n_p = len(record_particles(p["n"], tr))
    n_t = time_grid(p["t_max"], p["dt"], p["n_sub"]).size
    need = 8 * n_p * n_t * (2 * (r // b) * len(p["cases"]) + 2 * b)
    if need > _MAX_BYTES:
        raise ValueError(f"the block sums and a block's run need {need / 2**30:.1f} GiB, expected "
                         f"<= {_MAX_BYTES / 2**30:g} GiB: fewer blocks, a smaller n or t_max")


def _check_photo(p):
    """ch5_photo_sim: a continued chain longer than the chain, and a run long enough for every
    first lobe."""
    if p["n_long"] <= p["n"]:
        raise ValueError(f"n_long must be > n = {p['n']}, got {p['n_long']}")
    if p["t_max"] < 2 * p["n"]:
        raise ValueError(f"t_max must be >= 2 n = {2 * p['n']} (the first lobes), got "
                         f"{p['t_max']}")


PHOTO_ARGUMENTS = ("n", "n_long", "radius_ratio", "v0", "dt", "t_max", "n_t", "lobe_fraction")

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
        block=fronts_block, arguments=fronts_arguments, reduce=fronts_reduce,
        fingerprint=("fp_umax",),
        figures=tuple(f"Fig 5.{k}" for k in (1, 3, 4, 5, 6, 7, 8, 9, 10, 11)) + ("Fig 1.3",),
        variables=_FRONTS_VARIABLES, parameters=_FRONTS_PARAMETERS, check=_check_fronts,
    ),
    DatasetSpec(
        name="ch5_photo_sim", chapter=5, model_version=PHOTO_MODEL_VERSION,
        description="Simulated 12-particle Hertz chains, mono vs bidisperse (stand-in for "
                    "Figs 5.17-5.18; not the experiment)",
        profiles={prof: dict(seed=0, n=12, n_long=64, radius_ratio=0.4, v0=0.05, dt=1.0 / 1024,
                             t_max=32.0, n_t=4097, lobe_fraction=0.1)
                  for prof in ("quick", "thesis")},
        block=photo_block, arguments=lambda p: {k: p[k] for k in PHOTO_ARGUMENTS},
        count=1, block_size=1, reduce=photo_reduce, fingerprint=("fp_peak",),
        figures=("Fig 5.17", "Fig 5.18"),
        variables=_PHOTO_VARIABLES, parameters=_PHOTO_PARAMETERS, check=_check_photo,
    ),
]
