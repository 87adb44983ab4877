"""Chapter 4 datasets: rotational sound in disordered frictional disks.

Model (thesis Sect. 4.2): 50:50 bidisperse disks of equal mass, d_L/d_S = 1.4, periodic box,
area fraction phi = 0.9, frictionless harmonic overlaps minimized with FIRE until
max |a| < 1e-6 k_n d0/m (:func:`granwave_core.disks.make_packing`); tangential springs k_t =
rho k_n are then switched on unstressed, and the dynamical matrix of Eq 4.2 governs small
vibrations (:func:`granwave_core.disks.dynamical_matrix`). Units k_n = m = d0 = t0 = 1.

* ``ch4_vdos`` (Fig 4.1, the cutoffs of Fig 4.7): per configuration (N = 2048) and rho, the
  vDOS by the kernel polynomial method and the largest eigenfrequency (Lanczos).
* ``ch4_modes`` (Fig 4.6, and the dense check of the KPM vDOS): dense eigenvectors of the first
  configurations of ``ch4_vdos`` (same packings), their translational and rotational energies.
* ``ch4_waves`` (Figs 4.2-4.5, 4.7, Table 4.1): one N = 32768 packing; for every rho, mode and
  wavenumber the VAF C(k, t) and the spectrum S(k, omega) by Chebyshev expansion (both k
  directions of Table 4.1), their Eq 4.3 fits, and a velocity-Verlet check of one case.

Configuration r of every dataset uses the packing seed :func:`packing_seed`, so ``ch4_modes``
configuration r is ``ch4_vdos`` configuration r. Rattlers (fewer than 3 contacts, removed
recursively) are left out of the dynamical matrix; the frictionless case uses only the
translational degrees of freedom (with rho = 0 the rotations decouple as N zero modes).
"""

from __future__ import annotations

import functools

import numpy as np
import xarray as xr

from granwave_core.datasets import DatasetSpec, Param, profiles
from granwave_core.disks import (
    bidisperse_diameters,
    binned_vdos,
    box_length,
    dynamical_matrix,
    make_packing,
    max_frequency,
    normal_modes,
    spectral_bounds,
    vdos,
)
from granwave_core.disks import waves as W
from granwave_core.ensemble import realization_rng

MODEL_VERSION = "ch4-1"
PHI = 0.9
RATIO = 1.4
TOL = 1e-6
OMEGA_EDGES = (0.0, 7.5, 0.05)  # start, stop, width of the vDOS bins
RHOS = (0.0, 0.1, 0.2, 0.4, 0.6, 1.0, 2.0)
#: Wavenumbers k = 2 pi n / L of the standing waves, every integer n from 2 to 85 (evenly spaced,
#: so Fig 4.3's spectra are drawn on 84 k; N = 32768: L = 171.4 d0, so n = 33 is k d0 = 0.385 pi,
#: the k of Fig 4.2, and n = 85 is k d0 = 0.99 pi). The cost is linear in the number of k.
N_KS = tuple(range(2, 86))


def packing_seed(seed: int, r: int) -> int:
    """Seed of configuration r: an integer drawn from the realization stream (seed, r)."""
    return int(realization_rng(seed, r, 0).integers(2 ** 31))


def omega_edges(p) -> np.ndarray:
    lo, hi, w = p["omega_edges"]
    return lo + w * np.arange(int(round((hi - lo) / w)) + 1)


def case_name(rho: float) -> str:
    """Coordinate label of a rho case ("rho=0" is the frictionless packing)."""
    return f"rho={rho:g}"


def packing(p, r):
    """Configuration r of the parameters ``p`` (n, phi, seed, ratio, tol)."""
    return _packing(int(p["n"]), float(p["phi"]), packing_seed(p["seed"], r), float(p["ratio"]),
                    float(p["tol"]))


@functools.lru_cache(maxsize=2)
def _packing(n, phi, seed, ratio, tol):
    # the N = 32768 packing takes about a minute: reused by every rho task of a worker
    return make_packing(n, phi, seed, ratio=ratio, tol=tol)


def system(pk, rho, prestress=True):
    """Dynamical matrix of a packing at rho: frictionless (rho = 0) without rotations."""
    return dynamical_matrix(pk, rho, prestress=prestress, rotations=rho > 0)


def _packing_arguments(p) -> dict:
    return dict(seed=p["seed"], n=p["n"], phi=p["phi"], ratio=p["ratio"], tol=p["tol"],
                rhos=tuple(p["rhos"]), prestress=p["prestress"])


def _case_coords(p) -> dict:
    return dict(case=[case_name(r) for r in p["rhos"]], rho=("case", list(map(float, p["rhos"]))))


# ------------------------------------------------------------------------------------------
# ch4_vdos


def _vdos_block(realizations, *, seed, n, phi, ratio, tol, rhos, omega_edges, n_moments,
                n_vectors, prestress):
    p = dict(seed=seed, n=n, phi=phi, ratio=ratio, tol=tol)
    edges = np.asarray(omega_edges)
    R, C = len(realizations), len(rhos)
    g = np.empty((R, C, edges.size - 1))
    wmax = np.empty((R, C))
    diag = np.empty((R, 5))
    for a, r in enumerate(realizations):
        pk = packing(p, r)
        diag[a] = (pk.pressure, pk.z_mean, pk.rattlers.sum(), pk.residual, pk.n_iter)
        for c, rho in enumerate(rhos):
            dm = system(pk, rho, prestress)
            A = dm.mass_weighted()
            g[a, c] = vdos(A, edges, method="kpm", n_moments=n_moments, n_vectors=n_vectors,
                           rng=realization_rng(seed, r, 1, c), n_zero=dm.n_zero)
            wmax[a, c] = max_frequency(A)
    return {"g": g, "omega_max": wmax, "diag": diag}


def _vdos_arguments(p):
    return dict(_packing_arguments(p), omega_edges=tuple(omega_edges(p)),
                n_moments=p["n_moments"], n_vectors=p["n_vectors"])


_DIAG_NAMES = ("pressure", "z_mean", "n_rattlers", "residual", "fire_steps")


def _diag_vars(diag):
    return {nm: (("realization",), diag[:, k]) for k, nm in enumerate(_DIAG_NAMES)}


def _vdos_reduce(p, res):
    """KPM vDOS and largest eigenfrequency per configuration and rho (Fig 4.1)."""
    edges = omega_edges(p)
    return xr.Dataset(
        {"g": (("realization", "case", "omega"), res["g"]),
         "omega_max": (("realization", "case"), res["omega_max"]),
         "fp_omega_max": (("realization", "case"), res["omega_max"]),
         **_diag_vars(res["diag"])},
        coords=dict(realization=np.arange(p["realizations"]), **_case_coords(p),
                    omega=0.5 * (edges[1:] + edges[:-1]),
                    omega_lo=("omega", edges[:-1]), omega_hi=("omega", edges[1:])),
        attrs={"realizations": int(p["realizations"]), "n": int(p["n"]),
               "n_moments": int(p["n_moments"]), "n_vectors": int(p["n_vectors"]),
               "description": "vDOS of disordered frictional disks (Chapter 4, Fig 4.1)"},
    )


# ------------------------------------------------------------------------------------------
# ch4_modes: dense eigenvectors (Fig 4.6) and the dense check of the KPM vDOS


def _bin_sums(omega, values, edges):
    """Number of modes per bin and the sums of ``values`` over them (bins [e_i, e_i+1))."""
    idx = np.digitize(omega, edges) - 1
    ok = (idx >= 0) & (idx < edges.size - 1)
    cnt = np.bincount(idx[ok], minlength=edges.size - 1).astype(float)
    out = [np.bincount(idx[ok], weights=v[ok], minlength=edges.size - 1) for v in values]
    return cnt, out


def _modes_block(realizations, *, seed, n, phi, ratio, tol, rhos, omega_edges, prestress):
    p = dict(seed=seed, n=n, phi=phi, ratio=ratio, tol=tol)
    edges = np.asarray(omega_edges)
    R, C, B = len(realizations), len(rhos), edges.size - 1
    count = np.zeros((R, C, B))
    ksum = np.zeros((R, C, B))
    qsum = np.zeros((R, C, B))
    g = np.zeros((R, C, B))
    pressure = np.zeros(R)
    for a, r in enumerate(realizations):
        pk = packing(p, r)
        pressure[a] = pk.pressure
        for c, rho in enumerate(rhos):
            dm = system(pk, rho, prestress)
            nm = normal_modes(dm.mass_weighted(), dof=dm.dof, n_zero=dm.n_zero)
            count[a, c], (ksum[a, c], qsum[a, c]) = _bin_sums(nm.omega, (nm.K, nm.Q), edges)
            g[a, c] = binned_vdos(nm.omega, edges)
    return {"count": count, "K_sum": ksum, "Q_sum": qsum, "g_dense": g, "pressure": pressure}


def _modes_arguments(p):
    return dict(_packing_arguments(p), omega_edges=tuple(omega_edges(p)))


def _modes_fingerprint(p, realizations):
    """The packings' pressures, without the block's dense eigen-decompositions (minutes per
    N = 2048 packing): those are a deterministic function of the packing, and ``ch4_vdos``
    checks the spectra of the same packings."""
    return {"fp_pressure": np.array([packing(p, r).pressure for r in realizations])}


def _modes_reduce(p, res):
    """Dense eigen-decomposition of the first configurations: K and Q per omega bin, and the
    dense vDOS of the same configurations as ``ch4_vdos`` (Fig 4.6, KPM check)."""
    edges = omega_edges(p)
    dims = ("realization", "case", "omega")
    return xr.Dataset(
        {"count": (dims, res["count"]), "K_sum": (dims, res["K_sum"]),
         "Q_sum": (dims, res["Q_sum"]), "g_dense": (dims, res["g_dense"]),
         "fp_pressure": (("realization",), res["pressure"])},
        coords=dict(realization=np.arange(p["realizations"]), **_case_coords(p),
                    omega=0.5 * (edges[1:] + edges[:-1])),
        attrs={"realizations": int(p["realizations"]), "n": int(p["n"]),
               "description": "Dense eigenvectors: translational K and rotational Q energy "
                              "per frequency bin (Chapter 4, Fig 4.6)"},
    )


# ------------------------------------------------------------------------------------------
# ch4_waves: VAFs, spectra and Eq 4.3 fits on one large packing, one block per rho


def time_grid(p) -> np.ndarray:
    return np.round(np.arange(0.0, p["t_max"] + p["dt_out"] / 2, p["dt_out"]), 10)


def omega_grid(p) -> np.ndarray:
    lo, hi, w = p["omega_grid"]
    return lo + w * np.arange(int(round((hi - lo) / w)) + 1)


def make_box(p) -> float:
    """Side L of the periodic box of ``n`` disks at ``phi``."""
    return box_length(bidisperse_diameters(p["n"], p["ratio"]), p["phi"])


def _fit(t, C, S, omega):
    """Eq 4.3 fit started at the spectral peak; NaNs when the fit fails."""
    try:
        f = W.fit_damped_cosine(t, C, omega0=float(omega[np.argmax(S)]) or None)
        return (f.omega, f.gamma, f.se_omega, f.se_gamma, f.rms, f.t_window)
    except (RuntimeError, ValueError):
        return (np.nan,) * 6


def wave_cases(pk, dm, rho, n_ks):
    """``(modes, cases, w0, P)`` of one rho: the modes (no RT at rho = 0: it needs k_t > 0), the
    ``(mode, n_k, direction)`` cases of Table 4.1 and their mass-weighted initial and
    observation vectors (columns in the order of ``cases``)."""
    modes = [m for m in W.MODES if rho > 0 or m != "RT"]
    cases = [(m, kk, d) for m in modes for kk in n_ks for d in W.DIRECTIONS]
    sw = [W.standing_wave(pk.pos, pk.diam, pk.box, m, d, kk, keep=dm.keep)
          for m, kk, d in cases]
    w0, P = W.mass_weight(np.stack([s.v0 for s in sw], 1), np.stack([s.obs for s in sw], 1),
                          dm.mass)
    return modes, cases, w0, P


def _waves_block(realizations, *, seed, n, phi, ratio, tol, rhos, n_ks, t_max, dt_out,
                 omega_grid, prestress):
    """Realization r is the rho case ``rhos[r]`` of the one packing (configuration 0)."""
    p = dict(seed=seed, n=n, phi=phi, ratio=ratio, tol=tol, t_max=t_max, dt_out=dt_out)
    pk = packing(p, 0)
    t = time_grid(p)
    om = np.asarray(omega_grid)
    R, M, K = len(realizations), len(W.MODES), len(n_ks)
    C = np.full((R, M, K, t.size), np.nan)
    S = np.full((R, M, K, om.size), np.nan)
    fit = np.full((R, M, K, 6), np.nan)
    fit_dir = np.full((R, M, K, 2, 6), np.nan)
    n_mom = np.zeros(R, dtype=np.int64)
    for a, r in enumerate(realizations):
        rho = rhos[r]
        dm = dynamical_matrix(pk, rho, prestress=prestress)
        A = dm.mass_weighted()
        bounds = spectral_bounds(A)
        N = W.moments_for_time(t_max, bounds)
        n_mom[a] = N
        modes, cases, w0, P = wave_cases(pk, dm, rho, n_ks)
        mu = W.chebyshev_moments(A, w0, P, N, bounds=bounds)
        for mi, m in enumerate(W.MODES):
            if m not in modes:
                continue
            for ki, kk in enumerate(n_ks):
                parts = [W.response_from_moments(mu[:, [cases.index((m, kk, d))]], bounds,
                                                 t=t, omega=om) for d in W.DIRECTIONS]
                avg = W.average_responses(parts)
                C[a, mi, ki], S[a, mi, ki] = avg.C, avg.S
                fit[a, mi, ki] = _fit(t, avg.C, avg.S, om)
                for di, q in enumerate(parts):
                    fit_dir[a, mi, ki, di] = _fit(t, q.C, q.S, om)
    fp = C[:, 0, 0, :: max(1, t.size // 8)]
    return {"C": C, "S": S, "fit": fit, "fit_dir": fit_dir, "n_moments": n_mom,
            "fp_C": fp, "diag": np.tile([pk.pressure, pk.z_mean, pk.rattlers.sum(),
                                         pk.residual, pk.n_iter], (R, 1))}


def _waves_arguments(p):
    return dict(_packing_arguments(p), n_ks=tuple(p["n_ks"]), t_max=p["t_max"],
                dt_out=p["dt_out"], omega_grid=tuple(omega_grid(p)))


def _n_rhos(p) -> int:
    return len(p["rhos"])


def _waves_cost(p, realizations) -> float:
    """Relative run time of rho cases (started longest first): the Chebyshev recurrence is
    longer the higher the rotational band, i.e. the larger rho (290 to 728 moments from rho = 0
    to 2 on the thesis packing), and rho = 0 has no rotational DOFs at all."""
    return float(sum(p["rhos"][r] for r in realizations))


def _waves_fingerprint(p, realizations):
    """``fp_C`` (the L-mode VAF at the smallest k, 9 times) of the given rho cases, by the
    block restricted to that one k: the same recurrence for its two initial vectors instead of
    all 2 x 3 x len(n_ks) (the full N = 32768 block takes minutes per rho)."""
    kw = _waves_arguments(dict(p, n_ks=p["n_ks"][:1]))
    return {"fp_C": np.concatenate([_waves_block(range(r, r + 1), **kw)["fp_C"]
                                    for r in realizations])}


FIT_FIELDS = ("omega", "gamma", "se_omega", "se_gamma", "rms", "t_window")


def _waves_reduce(p, res):
    """VAFs C_alpha(k, t), spectra S_alpha(k, omega) and their Eq 4.3 fits for every rho, mode
    (L, TR, RT) and k of one packing; both k directions of Table 4.1 averaged."""
    t, om = time_grid(p), omega_grid(p)
    pk_diag = res["diag"][0]
    box = float(make_box(p))
    k = 2 * np.pi * np.asarray(p["n_ks"], dtype=float) / box
    f, fd = res["fit"], res["fit_dir"]
    spread = 0.5 * np.abs(fd[..., 0, :] - fd[..., 1, :])  # half the x-y difference
    dims = ("realization", "mode", "k")
    return xr.Dataset(
        {"C": (dims + ("time",), res["C"].astype(np.float32)),
         "S": (dims + ("omega",), res["S"].astype(np.float32)),
         "omega_fit": (dims, f[..., 0]), "gamma_fit": (dims, f[..., 1]),
         "omega_unc": (dims, np.hypot(f[..., 2], spread[..., 0])),
         "gamma_unc": (dims, np.hypot(f[..., 3], spread[..., 1])),
         "fit_rms": (dims, f[..., 4]), "fit_window": (dims, f[..., 5]),
         "fit_dir": (dims + ("direction", "field"), fd),
         "n_moments": (("realization",), res["n_moments"]),
         "fp_C": (("realization", "fp_time"), res["fp_C"])},
        coords=dict(realization=np.arange(_n_rhos(p)),
                    rho=("realization", list(map(float, p["rhos"]))),
                    mode=list(W.MODES), k=k, n_k=("k", list(p["n_ks"])), time=t, omega=om,
                    direction=list(W.DIRECTIONS), field=list(FIT_FIELDS),
                    fp_time=np.arange(res["fp_C"].shape[1])),
        attrs={"n": int(p["n"]), "box": box, "pressure": float(pk_diag[0]),
               "z_mean": float(pk_diag[1]), "n_rattlers": int(pk_diag[2]),
               "residual": float(pk_diag[3]), "fire_steps": int(pk_diag[4]),
               "description": "VAFs, spectra and damped-cosine fits of standing waves "
                              "(Chapter 4, Figs 4.2-4.5, 4.7)"},
    )


# ------------------------------------------------------------------------------------------
# ch4_vaf_check: Chebyshev against velocity Verlet (one calculation, no ensemble)


def _vaf_check_case(p):
    """The checked VAF (rho, mode, k along x) of packing 0: (packing, A, bounds, w0, P, t)."""
    pk = packing(p, 0)
    dm = dynamical_matrix(pk, p["rho"], prestress=p["prestress"])
    A = dm.mass_weighted()
    sw = W.standing_wave(pk.pos, pk.diam, pk.box, p["mode"], "x", p["n_k"], keep=dm.keep)
    w0, P = W.mass_weight(sw.v0[:, None], sw.obs[:, None, :], dm.mass)
    return pk, A, spectral_bounds(A), w0, P, time_grid(p)


def _vaf_check_fingerprint(p, realizations):
    """The Chebyshev VAF (not the Verlet runs); the dataset has no block to derive it from."""
    _, A, bounds, w0, P, t = _vaf_check_case(p)
    return {"fp_C": W.vaf_chebyshev(A, w0, P, t, bounds=bounds)[None]}


def _vaf_check_reduce(p, res):
    """One VAF (rho, mode, k, direction x) by Chebyshev expansion and by velocity Verlet at
    several time steps."""
    pk, A, bounds, w0, P, t = _vaf_check_case(p)
    cheb = W.vaf_chebyshev(A, w0, P, t, bounds=bounds)
    ver = np.stack([W.vaf_verlet(A, w0, P, t, dt) for dt in p["dts"]])
    return xr.Dataset(
        {"C_chebyshev": (("time",), cheb), "C_verlet": (("dt", "time"), ver),
         "fp_C": (("realization", "time"), cheb[None])},
        coords=dict(time=t, dt=list(p["dts"]), realization=[0]),
        attrs={"rho": p["rho"], "mode": p["mode"], "n_k": p["n_k"], "n": p["n"],
               "k": 2 * np.pi * p["n_k"] / pk.box,
               "n_moments": W.moments_for_time(t[-1], bounds),
               "description": "Chebyshev VAF against velocity Verlet (Chapter 4 method check)"},
    )


# ------------------------------------------------------------------------------------------
# metadata (CF attributes of every stored variable) and the parameters a user may set
#
# Units (Sect. 4.2-4.3): k_n = m = d0 = t0 = 1 with m0 = m the mass of every disk, d0 = (d_L +
# d_S)/2 the mean diameter and t0 = sqrt(m/k_n); frequencies in 1/t0, wavenumbers in 1/d0, a
# 2D pressure (force per length) in k_n = m0/t0^2.

_CONFIG = dict(long_name="configuration (packing) number r, placed at random with a seed drawn "
                         "from SeedSequence(seed, spawn_key=(r, 0)) and relaxed by FIRE",
               units="1", symbol="", reference="Sect. 4.2")
_CASE = dict(long_name="label of the stiffness-ratio case, 'rho=<value>' (rho=0: frictionless "
                       "packing without rotations)", units="1", symbol="",
             reference="Sect. 4.3; Fig 4.1")
_RHO = dict(long_name="stiffness ratio k_t/k_n of the tangential springs", units="1",
            symbol="\\rho", reference="Sect. 4.3")
_OMEGA_BIN = dict(long_name="centre of the frequency bin", units="1/t0", symbol="\\omega",
                  reference="Figs 4.1, 4.6")
_G = dict(long_name="vDOS g(omega) per bin: probability density per unit omega, normalised over "
                    "the non-zero modes", units="t0", symbol="g(\\omega)",
          reference="Sect. 4.3; Fig 4.1")
_PRESSURE = dict(long_name="virial pressure of the packing (k_n)", units="m0/t0^2", symbol="P",
                 reference="Sect. 4.2")
_DIAG_META = {
    "pressure": _PRESSURE,
    "z_mean": dict(long_name="mean contact number of non-rattlers", units="1", symbol="z",
                   reference="Sect. 4.2"),
    "n_rattlers": dict(long_name="rattlers (fewer than 3 contacts, recursive), left out of the "
                                 "dynamical matrix", units="1", symbol="",
                       reference="Sect. 4.2"),
    "residual": dict(long_name="final max |a| of the FIRE minimization (k_n d0/m)",
                     units="d0/t0^2", symbol="", reference="Sect. 4.2"),
    "fire_steps": dict(long_name="FIRE steps of the minimization", units="1", symbol="",
                       reference="Sect. 4.2"),
}
_OMEGA_MAX = dict(long_name="largest eigenfrequency (Lanczos), the end omega_c of the vDOS",
                  units="1/t0", symbol="\\omega_c", reference="Sect. 4.3; Figs 4.1, 4.7")

_VDOS_VARIABLES = {
    "g": {**_G, "long_name": _G["long_name"].replace("per bin", "per bin of each configuration "
                                                     "and rho by the kernel polynomial method "
                                                     "(KPM, Jackson kernel)")},
    "omega_max": _OMEGA_MAX,
    "fp_omega_max": {**_OMEGA_MAX, "long_name": "verification fingerprint: omega_max"},
    **_DIAG_META,
    "realization": _CONFIG, "case": _CASE, "rho": _RHO, "omega": _OMEGA_BIN,
    "omega_lo": {**_OMEGA_BIN, "long_name": "lower edge of the frequency bin"},
    "omega_hi": {**_OMEGA_BIN, "long_name": "upper edge of the frequency bin"},
}

_MODE_ENERGY = ("the energy of a unit-normalised eigenvector taken as a velocity, 2 K + Q = "
                "1/(2N) for every mode")
_MODES_VARIABLES = {
    "count": dict(long_name="number of normal modes in the frequency bin (dense "
                            "eigen-decomposition)", units="1", symbol="", reference="Fig 4.6"),
    "K_sum": dict(long_name="sum over the modes in the bin of K = (K_x + K_y)/2, the "
                            "translational part of " + _MODE_ENERGY, units="1", symbol="K",
                  reference="Sect. 4.4; Fig 4.6"),
    "Q_sum": dict(long_name="sum over the modes in the bin of Q, the rotational part of "
                  + _MODE_ENERGY, units="1", symbol="Q", reference="Sect. 4.4; Fig 4.6"),
    "g_dense": {**_G, "long_name": "vDOS from dense eigenvalues (numpy.linalg.eigh) of the same "
                                   "configurations as ch4_vdos: " + _G["long_name"],
                "reference": "Sect. 4.3; Figs 4.1, 4.6"},
    "fp_pressure": {**_PRESSURE, "long_name": "verification fingerprint: " +
                    _PRESSURE["long_name"]},
    "realization": _CONFIG, "case": _CASE, "rho": _RHO, "omega": _OMEGA_BIN,
}

#: the six fit fields have different units, which one CF units string cannot express: units
#: "1" (numbers in each field's unit) and the fields' units in their own attribute
_FIT_UNITS = "omega, gamma, se_omega, se_gamma: 1/t0; rms: 1; t_window: t0"
_VAF = dict(long_name="normalised velocity autocorrelation function (VAF) of the standing wave",
            units="1", symbol="C_\\alpha(k, t)", reference="Sect. 4.3; Fig 4.2")
_WAVES_VARIABLES = {
    "C": {**_VAF, "long_name": "normalised VAF, both k directions averaged (float32)"},
    "S": dict(long_name="power spectrum of the mode, normalised so that int S cos(omega t) d "
                        "omega = C(t); both k directions averaged (float32)",
              units="t0", symbol="S_\\alpha(k, \\omega)", reference="Sect. 4.3; Figs 4.3, 4.5a"),
    "omega_fit": dict(long_name="frequency of the damped cosine exp(-gamma t) cos(omega t) "
                                "fitted to C", units="1/t0", symbol="\\omega_\\alpha(k)",
                      reference="Eq 4.3; Figs 4.4, 4.5b, 4.7"),
    "gamma_fit": dict(long_name="attenuation coefficient of the damped cosine fitted to C",
                      units="1/t0", symbol="\\gamma_\\alpha(k)", reference="Eq 4.3; Sect. 4.4"),
    "omega_unc": dict(long_name="uncertainty of omega_fit: fit SE (+) half the difference of "
                                "the x and y direction fits", units="1/t0", symbol="",
                      reference="Eq 4.3"),
    "gamma_unc": dict(long_name="uncertainty of gamma_fit: fit SE (+) half the difference of "
                                "the x and y direction fits", units="1/t0", symbol="",
                      reference="Eq 4.3"),
    "fit_rms": dict(long_name="rms residual of the fit of Eq 4.3 to C", units="1", symbol="",
                    reference="Eq 4.3"),
    "fit_window": dict(long_name="length of the time window of the fit of Eq 4.3", units="t0",
                       symbol="", reference="Eq 4.3"),
    "fit_dir": dict(long_name="the fit of Eq 4.3 to each k direction alone, one value per field",
                    units="1", component_units=_FIT_UNITS, symbol="",
                    reference="Eq 4.3; Table 4.1"),
    "n_moments": dict(long_name="number of Chebyshev moments of the expansion of cos(t sqrt(A)) "
                                "of the rho case", units="1", symbol="", reference="Sect. 4.3"),
    "fp_C": {**_VAF, "long_name": "verification fingerprint: the L-mode VAF at the smallest k at "
                                  "9 times"},
    "realization": dict(long_name="rho case number (the blocks' unit); every case is the same "
                                  "packing, configuration 0", units="1", symbol="",
                        reference="Sect. 4.3"),
    "rho": {**_RHO, "long_name": _RHO["long_name"] + " of the case"},
    "mode": dict(long_name="elastic wave: L longitudinal, TR transverse, RT rotational",
                 units="1", symbol="\\alpha", reference="Table 4.1"),
    "k": dict(long_name="wavenumber |k| = 2 pi n_k / L of the standing wave (L the box side)",
              units="1/d0", symbol="k", reference="Table 4.1; Figs 4.3-4.5"),
    "n_k": dict(long_name="integer n_k of k = 2 pi n_k / L", units="1", symbol="",
                reference="Table 4.1"),
    "time": dict(long_name="time of C", units="t0", symbol="t", reference="Fig 4.2"),
    "omega": dict(long_name="frequency of S", units="1/t0", symbol="\\omega",
                  reference="Figs 4.3, 4.5a"),
    "direction": dict(long_name="direction of the wave vector k (the two rows of each mode in "
                                "Table 4.1)", units="1", symbol="", reference="Table 4.1"),
    "field": dict(long_name="quantity of fit_dir: omega, gamma, their SEs, rms residual, time "
                            "window", units="1", symbol="", reference="Eq 4.3"),
    "fp_time": dict(long_name="index of the fingerprint sample (every (number of times // 8)-th "
                              "time)", units="1", symbol="", reference="Sect. 4.3"),
}

_VAF_CHECK_VARIABLES = {
    "C_chebyshev": {**_VAF, "long_name": "normalised VAF of one case (rho, mode, n_k, k along x) "
                                         "of packing 0 by Chebyshev expansion of cos(t sqrt(A))",
                    "reference": "Eq 4.1; Sect. 4.3"},
    "C_verlet": {**_VAF, "long_name": "the same VAF by velocity-Verlet integration of Eq 4.1 "
                                      "with time step dt", "reference": "Eq 4.1; Sect. 4.3"},
    "fp_C": {**_VAF, "long_name": "verification fingerprint: C_chebyshev",
             "reference": "Eq 4.1; Sect. 4.3"},
    "time": dict(long_name="time of the VAF", units="t0", symbol="t", reference="Sect. 4.3"),
    "dt": dict(long_name="velocity-Verlet time step", units="t0", symbol="\\Delta t",
               reference="Eq 4.1"),
    "realization": dict(long_name="realization number (only 0: one calculation)", units="1",
                        symbol="", reference="Sect. 4.3"),
}

_SEED = Param("seed of the packings: configuration r is placed at random with a seed drawn from "
              "SeedSequence(seed, spawn_key=(r, 0)) and relaxed by FIRE (Sect. 4.2)", "int",
              lo=0)
_PHI = Param("area fraction phi (Sect. 4.2; thesis 0.9): above jamming (~0.84 for this mixture) "
             "and at most 0.95, above which overlaps stretch the harmonic model (packing.py)",
             "float", lo=0.85, hi=0.95)
_RATIO = Param("size ratio d_L/d_S of the 50:50 mixture (Sect. 4.2; thesis 1.4, against "
               "crystallization: near 1 the packing may order)", "float", lo=1.0, hi=2.0)
_TOL = Param("FIRE stops once max |a| < tol (Sect. 4.2; thesis 1e-6 k_n d0/m); FIRE fails "
             "loudly if it cannot reach it in 200000 steps", "float", lo=1e-9, hi=1e-4,
             units="d0/t0^2")
_PRESTRESS = Param("keep the prestress term -(k_n xi/r)(I - n n^T) of the normal contacts in the "
                   "dynamical matrix of Eq 4.2 (the thesis does not say; a ~3 % correction at "
                   "phi = 0.9, dynmat.py)", "bool")
_RHO_RANGE = ("rho = 0 is the frictionless packing without rotations; at most 2 (the thesis's "
              "range: omega_c ~ 6.6/t0 at rho = 2, the vDOS bins end at 7.5/t0 and the spectra "
              "at 8/t0)")
_RHO_MEANING = "stiffness ratio rho = k_t/k_n (Sect. 4.3); " + _RHO_RANGE
_RHOS = Param("stiffness ratios rho = k_t/k_n in increasing order, one case each (Sect. 4.3); "
              + _RHO_RANGE, "floats", lo=0.0, hi=2.0, min_len=1, max_len=10)
_PACKING_PARAMETERS = dict(seed=_SEED, phi=_PHI, ratio=_RATIO, tol=_TOL, prestress=_PRESTRESS)

_VDOS_PARAMETERS = {
    **_PACKING_PARAMETERS, "rhos": _RHOS,
    "n": Param("number of disks N of each configuration, even (50:50 mixture; Sect. 4.3, thesis "
               "2048)", "int", lo=64, hi=8192),
    "realizations": Param("number of configurations averaged (Sect. 4.3; thesis 100)", "int",
                          lo=2, hi=500),
    "block_size": Param("configurations per block (the checkpoint unit; values do not depend "
                        "on it)", "int", lo=1, hi=100),
    "n_moments": Param("Chebyshev moments of the kernel polynomial method (frequency resolution "
                       "~ pi omega_max / n_moments; not stated in the thesis)", "int", lo=128,
                       hi=8192),
    "n_vectors": Param("random vectors of the stochastic trace of the kernel polynomial method",
                       "int", lo=1, hi=64),
}
_MODES_PARAMETERS = {
    **_PACKING_PARAMETERS, "rhos": _RHOS,
    "n": Param("number of disks N, even (Sect. 4.4; thesis 2048); dense eigen-decomposition of "
               "a 3N x 3N matrix: N = 4096 takes 1.2 GB and minutes per case", "int", lo=64,
               hi=4096),
    "realizations": Param("number of configurations decomposed (Fig 4.6; the first ones of "
                          "ch4_vdos for the same seed, n and packing parameters)", "int", lo=1,
                          hi=10),
}
_WAVES_PARAMETERS = {
    **_PACKING_PARAMETERS,
    "rhos": Param(_RHOS.meaning + "; must include 0, 0.2 and 1, the cases Figs 4.2, 4.3 and 4.5 "
                  "draw", "floats", lo=0.0, hi=2.0, min_len=3, max_len=10),
    "n": Param("number of disks N of the one packing, even (Sect. 4.3; thesis 32768)", "int",
               lo=64, hi=65536),
    "n_ks": Param("wavenumbers k = 2 pi n_k / L of the standing waves (Table 4.1), increasing "
                  "integers up to L/(2 d0), i.e. k d0 <= pi, the zone boundary of Sect. 4.4 "
                  "(N = 32768: L = 171.4 d0, n_k <= 85); the cost is linear in their number",
                  "ints", lo=1, min_len=2),
    "t_max": Param("time span of the VAFs C(k, t) and of the fits of Eq 4.3 (thesis profile "
                   "200); the number of Chebyshev moments grows linearly with it", "float",
                   lo=20.0, hi=1000.0, units="t0"),
}
_VAF_CHECK_PARAMETERS = {
    **_PACKING_PARAMETERS,
    "n": Param("number of disks N of packing 0, even (Sect. 4.3; thesis 32768)", "int", lo=64,
               hi=65536),
    "n_k": Param("wavenumber k = 2 pi n_k / L of the checked VAF, at most L/(2 d0) (k d0 <= "
                 "pi); thesis profile 33, the k d0 ~ 0.38 pi of Fig 4.2", "int", lo=1),
    "rho": Param(_RHO_MEANING, "float", lo=0.0, hi=2.0),
    "mode": Param("elastic wave of the checked VAF (Table 4.1); RT needs rho > 0", "str",
                  choices=tuple(W.MODES)),
    "dts": Param("velocity-Verlet time steps compared with the Chebyshev VAF, each dividing the "
                 "output step 0.1 (stable below 2/omega_max ~ 0.3 at rho = 2)", "floats",
                 lo=0.001, hi=0.1, min_len=1, max_len=4, units="t0"),
    "t_max": Param("time span of the checked VAF (Verlet cost ~ t_max / dt)", "float", lo=5.0,
                   hi=200.0, units="t0"),
}


def _check_n(p):
    """An even number of disks (the 50:50 mixture, packing.bidisperse_diameters)."""
    if p["n"] % 2:
        raise ValueError(f"n must be even (a 50:50 mixture), got {p['n']}")


def _check_increasing(name, values):
    """A coordinate list must hold distinct values in increasing order."""
    if any(b <= a for a, b in zip(values, values[1:])):
        raise ValueError(f"{name} must be strictly increasing (one coordinate value each), "
                         f"got {list(values)}")


def _n_k_max(p) -> int:
    """Largest n_k with k d0 = 2 pi n_k / L <= pi (the zone boundary, Sect. 4.4)."""
    return int(np.floor(make_box(p) / 2))


def _check_configs(p):
    """ch4_vdos, ch4_modes: even n, distinct increasing rhos (the case coordinate)."""
    _check_n(p)
    _check_increasing("rhos", p["rhos"])


def _check_waves(p):
    """ch4_waves: even n; distinct rhos with the figures' 0, 0.2 and 1; increasing n_ks within
    the zone boundary."""
    _check_configs(p)
    missing = sorted({0.0, 0.2, 1.0} - set(map(float, p["rhos"])))
    if missing:
        raise ValueError(f"rhos must include 0, 0.2 and 1 (Figs 4.2, 4.3, 4.5), got "
                         f"{p['rhos']} (missing {missing})")
    _check_increasing("n_ks", p["n_ks"])
    if max(p["n_ks"]) > _n_k_max(p):
        raise ValueError(f"n_ks must be <= {_n_k_max(p)} (k d0 <= pi for n = {p['n']}, L = "
                         f"{make_box(p):.4g}), got max {max(p['n_ks'])}")


def _check_vaf(p):
    """ch4_vaf_check: even n, n_k within the zone boundary, RT with rho > 0, Verlet steps that
    divide the output step."""
    _check_n(p)
    if p["n_k"] > _n_k_max(p):
        raise ValueError(f"n_k must be <= {_n_k_max(p)} (k d0 <= pi for n = {p['n']}), got "
                         f"{p['n_k']}")
    if p["mode"] == "RT" and p["rho"] <= 0:
        raise ValueError(f"rho must be > 0 for mode RT (no tangential springs, no rotational "
                         f"wave), got rho = {p['rho']}")
    for dt in p["dts"]:
        if abs(p["dt_out"] / dt - round(p["dt_out"] / dt)) > 1e-9:
            raise ValueError(f"every dts entry must divide the output step {p['dt_out']}, got "
                             f"{dt}")


# ------------------------------------------------------------------------------------------
# specs

COMMON = dict(seed=20184, phi=PHI, ratio=RATIO, tol=TOL, omega_edges=list(OMEGA_EDGES),
              prestress=True)

SPECS = [
    DatasetSpec(
        name="ch4_vdos", chapter=4, model_version=MODEL_VERSION,
        description="vDOS of frictional disk packings, KPM, several rho (Fig 4.1, Fig 4.7)",
        profiles=profiles(
            quick=dict(n=512, realizations=4, block_size=2, rhos=[0.0, 0.4, 1.0],
                       n_moments=512, n_vectors=8),
            thesis=dict(n=2048, realizations=100, block_size=5, rhos=list(RHOS),
                        n_moments=1024, n_vectors=8),
            **COMMON),
        block=_vdos_block, arguments=_vdos_arguments, reduce=_vdos_reduce,
        fingerprint=("omega_max",), figures=("Fig 4.1", "Fig 4.7"),
        variables=_VDOS_VARIABLES, parameters=_VDOS_PARAMETERS, check=_check_configs,
    ),
    DatasetSpec(
        name="ch4_modes", chapter=4, model_version=MODEL_VERSION,
        description="dense eigenvectors: K and Q energies per frequency (Fig 4.6)",
        profiles=profiles(
            quick=dict(n=512, realizations=2, rhos=[0.0, 0.4, 1.0]),
            thesis=dict(n=2048, realizations=2, rhos=[0.0, 0.4, 1.0]),
            **COMMON),
        block=_modes_block, arguments=_modes_arguments, block_size=1, reduce=_modes_reduce,
        fingerprint=_modes_fingerprint, figures=("Fig 4.6",),
        variables=_MODES_VARIABLES, parameters=_MODES_PARAMETERS, check=_check_configs,
    ),
    DatasetSpec(
        name="ch4_waves", chapter=4, model_version=MODEL_VERSION,
        description="standing waves: VAFs, spectra, Eq 4.3 fits, N = 32768 (Figs 4.2-4.5, 4.7)",
        profiles=profiles(
            quick=dict(n=512, rhos=[0.0, 0.2, 1.0], n_ks=list(range(1, 11)),
                       t_max=60.0),
            thesis=dict(n=32768, rhos=list(RHOS), n_ks=list(N_KS), t_max=200.0),
            dt_out=0.1, omega_grid=[0.0, 8.0, 0.02], **COMMON),
        block=_waves_block, arguments=_waves_arguments, count=_n_rhos, block_size=1,
        block_cost=_waves_cost, reduce=_waves_reduce, fingerprint=_waves_fingerprint,
        figures=("Fig 4.2", "Fig 4.3", "Fig 4.4", "Fig 4.5", "Fig 4.7", "Table 4.1"),
        variables=_WAVES_VARIABLES, parameters=_WAVES_PARAMETERS, check=_check_waves,
    ),
    DatasetSpec(
        name="ch4_vaf_check", chapter=4, model_version=MODEL_VERSION,
        description="Chebyshev VAF against velocity-Verlet integration (method check)",
        profiles=profiles(
            quick=dict(n=512, n_k=4, t_max=30.0),
            thesis=dict(n=32768, n_k=33, t_max=60.0),
            rho=1.0, mode="L", dts=[0.02, 0.01], dt_out=0.1, **COMMON),
        reduce=_vaf_check_reduce, fingerprint=_vaf_check_fingerprint, figures=(),
        variables=_VAF_CHECK_VARIABLES, parameters=_VAF_CHECK_PARAMETERS, check=_check_vaf,
    ),
]
