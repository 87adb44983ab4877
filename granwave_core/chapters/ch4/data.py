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

from granwave_core.datasets import DatasetSpec, profiles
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


def _diag_vars(diag):
    names = ("pressure", "z_mean", "n_rattlers", "residual", "fire_steps")
    long = ("virial pressure (k_n)", "mean contact number of non-rattlers",
            "rattlers (fewer than 3 contacts, recursive)", "final max |a| (k_n d0/m)",
            "FIRE steps")
    return {nm: xr.Variable(("realization",), diag[:, k], attrs={"long_name": ln})
            for k, (nm, ln) in enumerate(zip(names, long))}


def _vdos_reduce(p, res):
    """KPM vDOS and largest eigenfrequency per configuration and rho (Fig 4.1)."""
    edges = omega_edges(p)
    ds = xr.Dataset(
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
    ds["g"].attrs["long_name"] = "vDOS g(omega) per bin (KPM, Jackson kernel), normalised over " \
        "the non-zero modes"
    ds["omega_max"].attrs["long_name"] = "largest eigenfrequency (Lanczos), 1/t0"
    return ds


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
    ds = xr.Dataset(
        {"count": (dims, res["count"]), "K_sum": (dims, res["K_sum"]),
         "Q_sum": (dims, res["Q_sum"]), "g_dense": (dims, res["g_dense"]),
         "fp_pressure": (("realization",), res["pressure"])},
        coords=dict(realization=np.arange(p["realizations"]), **_case_coords(p),
                    omega=0.5 * (edges[1:] + edges[:-1])),
        attrs={"realizations": int(p["realizations"]), "n": int(p["n"]),
               "description": "Dense eigenvectors: translational K and rotational Q energy "
                              "per frequency bin (Chapter 4, Fig 4.6)"},
    )
    ds["K_sum"].attrs["long_name"] = "sum over the modes in the bin of K = (K_x + K_y)/2"
    ds["Q_sum"].attrs["long_name"] = "sum over the modes in the bin of Q"
    ds["g_dense"].attrs["long_name"] = "vDOS from dense eigenvalues (numpy.linalg.eigh)"
    return ds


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
        modes = [m for m in W.MODES if rho > 0 or m != "RT"]  # RT needs k_t > 0
        cases = [(m, kk, d) for m in modes for kk in n_ks for d in W.DIRECTIONS]
        sw = [W.standing_wave(pk.pos, pk.diam, pk.box, m, d, kk, keep=dm.keep)
              for m, kk, d in cases]
        w0, P = W.mass_weight(np.stack([s.v0 for s in sw], 1), np.stack([s.obs for s in sw], 1),
                              dm.mass)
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
    ds = xr.Dataset(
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
    ds["C"].attrs["long_name"] = "normalised VAF, both k directions averaged (Sect. 4.3)"
    ds["S"].attrs["long_name"] = "power spectrum: int S cos(omega t) d omega = C(t)"
    ds["omega_unc"].attrs["long_name"] = ("fit SE (+) half the difference of the x and y "
                                          "direction fits")
    return ds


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
        reduce=_waves_reduce, fingerprint=_waves_fingerprint,
        figures=("Fig 4.2", "Fig 4.3", "Fig 4.4", "Fig 4.5", "Fig 4.7", "Table 4.1"),
    ),
    DatasetSpec(
        name="ch4_vaf_check", chapter=4, model_version=MODEL_VERSION,
        description="Chebyshev VAF against velocity-Verlet integration (method check)",
        profiles=profiles(
            quick=dict(n=512, n_k=4, t_max=30.0),
            thesis=dict(n=32768, n_k=33, t_max=60.0),
            rho=1.0, mode="L", dts=[0.02, 0.01], dt_out=0.1, **COMMON),
        reduce=_vaf_check_reduce, fingerprint=_vaf_check_fingerprint, figures=(),
    ),
]
