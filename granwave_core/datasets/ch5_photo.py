"""Chapter 5, Sect. 5.4-5.5: a SIMULATION in place of the photoelastic experiments.

The thesis's photoelastic chain (12 discs of Clear Flex 50 in an acrylic container, a plunger
tap, a 10000 fps camera; Figs 5.12-5.18) measured the peak contact force along the chain and
fitted ``F_p = a exp(-b p)``. The photographs and measured forces are not public, so those
numbers cannot be recomputed (``data/thesis/ch5_photoelastic.json`` holds them as thesis
values). This module computes the closest thing the thesis's own model allows, and it is
labelled as a simulation wherever it is shown:

* the 1D nonlinear Hertz chain of Chapter 5 (Eq 5.3; stiffness Eq B.7 with radius ~ b^(1/3),
  overlap Delta = kappa^(-2/3), so every contact carries the static force 1), integrated by
  velocity Verlet (:func:`granwave_core.chain.hertz_impulse`) with the Chapter 5 step 1/1024;
  the experiment used 2D discs (a disc's mass scales as r^2 and its Hertz-like contact law
  differs), the model uses spheres;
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
contact of particle 12 is the wall contact, where the reflected pulse doubles the force).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from granwave_core.chain import hertz_impulse, hertz_overlap, hertz_stiffness
from granwave_core.datasets import DatasetSpec, register

MODEL_VERSION = "ch5photo-1"
CHAINS = ("mono", "bi")
FIT_PMAX = (10, 11, 12)
CLAIM_PMAX = 11


def chain_masses(kind: str, n: int, radius_ratio: float) -> np.ndarray:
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


def time_grid(t_max: float, n_t: int) -> np.ndarray:
    return np.linspace(0.0, t_max, n_t)


def contact_forces(masses, u) -> tuple[np.ndarray, np.ndarray]:
    """Contact forces (N + 1, T) and overlaps from displacements ``u`` (N, T) of all particles.

    ``F_c = kappa_c max(Delta_c - (u_{c+1} - u_c), 0)^(3/2)`` (Eq 3.1) with fixed walls
    ``u_0 = u_{N+1} = 0``; contact c lies between particles c and c + 1.
    """
    kappa = hertz_stiffness(masses)
    delta0 = hertz_overlap(kappa)
    zero = np.zeros((1, u.shape[1]))
    up = np.vstack([zero, u, zero])
    delta = delta0[:, None] - (up[1:] - up[:-1])
    return kappa[:, None] * np.maximum(delta, 0.0) ** 1.5, delta / delta0[:, None]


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


def _run(p, kind, n):
    """Hertz impulse response of one arrangement: time, forces (N + 1, T), overlap ratio, attrs."""
    m = chain_masses(kind, n, p["radius_ratio"])
    t = time_grid(p["t_max"], p["n_t"])
    res = hertz_impulse(m, p["v0"], t, dt=p["dt"])   # raises ContactOpenedError if one opens
    force, ratio = contact_forces(m, res["u"].values)
    return t, force, ratio, res.attrs, m


def _peaks(p, force, n_peaks):
    dyn = force - 1.0                              # dynamic force: static force is 1 (Eq B.8)
    thr = p["lobe_fraction"] * dyn[1:].max()
    idx = [first_lobe_peak(dyn[c], thr) for c in range(1, n_peaks + 1)]
    return dyn, thr, np.array([dyn[c, i[0]] for c, i in zip(range(1, n_peaks + 1), idx)]), idx


def _sim_fingerprint(p, realizations):
    rows = []
    for kind in CHAINS:
        _, force, *_ = _run(p, kind, p["n"])
        rows.append(_peaks(p, force, p["n"])[2])
    return {"fp_peak": np.stack([np.asarray(rows) for _ in realizations])}


def build_sim(p, *, workers=1, checkpoint_dir=None, progress=True):
    """Contact forces, first-lobe peak forces and exponential fits of the two 12-particle chains."""
    n = int(p["n"])
    forces, peaks, tpk, lobe, thr, drift, ratio_min, masses, peak_long = ([] for _ in range(9))
    fits = {key: [] for key in ("a", "b", "b_se", "a_se", "rms_log_residual")}
    for kind in CHAINS:
        t, force, ratio, attrs, m = _run(p, kind, n)
        dyn, th, pk, idx = _peaks(p, force, n)
        forces.append(dyn)
        peaks.append(pk)
        tpk.append([t[i[0]] for i in idx])
        lobe.append([[t[i[1]], t[min(i[2], t.size - 1)]] for i in idx])
        thr.append(th)
        drift.append(attrs["energy_drift"])
        dt_eff = float(attrs["dt"])
        ratio_min.append(ratio.min())
        masses.append(m)
        row = {key: [] for key in fits}
        pnum = np.arange(1, n + 1)
        for pmax in FIT_PMAX:
            fr = exp_fit(pnum[:pmax], pk[:pmax])
            for key in fits:
                row[key].append(fr[key])
        for key in fits:
            fits[key].append(row[key])
        # reference without the far-wall reflection: the same arrangement, 64 particles
        _, force_l, *_ = _run(p, kind, p["n_long"])
        dyn_l = force_l - 1.0
        peak_long.append([dyn_l[c, first_lobe_peak(dyn_l[c], th)[0]] for c in range(1, n + 1)])
    pk = np.asarray(peaks)
    ds = xr.Dataset(
        {
            "force": (("chain", "contact", "time"), np.asarray(forces).astype(np.float32),
                      {"long_name": "dynamic contact force F_c - 1 (static force 1)"}),
            "masses": (("chain", "particle"), np.asarray(masses)),
            "peak": (("chain", "particle"), pk,
                     {"long_name": "first-lobe peak of F_c - 1 on the far-side contact c = p"}),
            "peak_time": (("chain", "particle"), np.asarray(tpk)),
            "lobe": (("chain", "particle", "edge"), np.asarray(lobe)),
            "peak_long": (("chain", "particle"), np.asarray(peak_long),
                          {"long_name": f"same, chain continued to {p['n_long']} particles"}),
            "threshold": (("chain",), np.asarray(thr)),
            "fit_a": (("chain", "pmax"), np.asarray(fits["a"])),
            "fit_a_se": (("chain", "pmax"), np.asarray(fits["a_se"])),
            "fit_b": (("chain", "pmax"), np.asarray(fits["b"])),
            "fit_b_se": (("chain", "pmax"), np.asarray(fits["b_se"])),
            "fit_rms_log_residual": (("chain", "pmax"), np.asarray(fits["rms_log_residual"])),
            "energy_drift": (("chain",), np.asarray(drift, dtype=float),
                             {"long_name": "relative energy drift of the Verlet run"}),
            "min_overlap_ratio": (("chain",), np.asarray(ratio_min),
                                  {"long_name": "min over contacts and time of delta / Delta"}),
            "fp_peak": (("realization", "chain", "particle"), pk[None]),
        },
        coords=dict(chain=list(CHAINS), contact=np.arange(n + 1), particle=np.arange(1, n + 1),
                    time=t, pmax=list(FIT_PMAX), edge=["start", "end"], realization=[0]),
        attrs={"realizations": 1, "v0": p["v0"], "radius_ratio": p["radius_ratio"],
               "claim_pmax": CLAIM_PMAX, "n_long": int(p["n_long"]),
               "energy_drift": float(max(drift)), "opened": 0, "dt": dt_eff,
               "description": "SIMULATION (1D Hertz chain) in place of the photoelastic "
                              "experiments of Sect. 5.4-5.5; not the experiment"},
    )
    return ds


SPECS = [
    DatasetSpec(
        name="ch5_photo_sim", chapter=5, model_version=MODEL_VERSION,
        description="Simulated 12-particle Hertz chains, mono vs bidisperse (stand-in for "
                    "Figs 5.17-5.18; not the experiment)",
        profiles={prof: dict(seed=0, n=12, n_long=64, radius_ratio=0.4, v0=0.05, dt=1.0 / 1024,
                             t_max=32.0, n_t=4097, lobe_fraction=0.1)
                  for prof in ("quick", "thesis")},
        build=build_sim, fingerprint=_sim_fingerprint, figures=("Fig 5.17", "Fig 5.18"),
    ),
]

for _spec in SPECS:
    register(_spec, replace=True)
