"""Chapter 4 spectral estimators: KPM vDOS vs dense eigvalsh, Chebyshev VAF vs velocity Verlet.

Run as ``python benchmarks/bench_ch4_spectral.py [--sections vdos,vaf,large,waves]``; prints tables
and writes ``benchmarks/results/bench_ch4_spectral.json`` (sections not run are kept from the
previous file, each with the machine and time it was measured on). All ratios are measured in
the same run.

1. vDOS (issue 15 target): 10 packings of N = 2048 disks (3N ~ 6144, phi = 0.9) at rho = 0 and
   rho = 1: dense ``numpy.linalg.eigvalsh`` against the KPM estimator
   (:func:`granwave_core.disks.spectral.vdos`) for a grid of (n_moments, n_vectors): time
   (bounds included), L1 distance of the binned g(omega) (d omega = 0.05 on 0..7) per packing,
   and -- the target -- L1 between the ensemble means over the 10 packings and the speed-up
   (total dense time / total KPM time). Target: L1 <= 0.02 at both rho and >= 20x.
2. VAF of the L mode at rho = 1, k d0 ~ 0.38 pi on an N = 2048 packing (both k directions):
   Chebyshev expansion against velocity Verlet with dt = 0.01 and 0.005 on t in [0, 100].
3. Cost at the thesis size N = 32768: a 4 x 4 periodic tiling of an N = 2048 packing (same
   local structure and nnz per row as a fresh N = 32768 packing; used only for timing).
4. The ``ch4_waves`` recurrence (issue 15, whole thesis): on the thesis's own N = 32768 packing
   and all of its standing waves (2 directions x 84 k x 3 modes; 2 modes at rho = 0), the
   Chebyshev moments by the code before issue 15 (CSR kernel on the rows as built, projection on
   every row; kept here as ``previous_moments``) and by :func:`chebyshev_moments` (stored
   layout), same run, bit-identity checked. Each is timed at ``STEPS`` = 8 and 32 moments; the
   difference gives the time per moment, the rest the set-up (the new layout's reordering and
   copies), and both are projected onto the thesis profile's recurrence lengths (one per rho).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from granwave_core.benchmarks import load, machine, write_result  # noqa: E402
from granwave_core.disks.dynmat import dynamical_matrix  # noqa: E402
from granwave_core.disks.packing import make_packing  # noqa: E402
from granwave_core.disks.spectral import (  # noqa: E402
    _cheb_first,
    _cheb_step,
    mass_normalized,
    spectral_bounds,
    vdos,
)
from granwave_core.disks.waves import (  # noqa: E402
    chebyshev_moments,
    fit_damped_cosine,
    mass_weight,
    mode_response,
    standing_wave,
    vaf_chebyshev,
    vaf_verlet,
)

N = 2048
SEEDS = tuple(range(int(os.environ.get("BENCH_VDOS_CONFIGS", 10))))  # the target: 10
RHOS = (0.0, 1.0)
RHO = 1.0  # the VAF and large-system sections
EDGES = np.round(np.arange(0.0, 7.0 + 1e-9, 0.05), 10)
#: (n_moments, n_vectors); ch4_vdos was computed with (1024, 8), VDOS_DEFAULTS are (1024, 16)
GRID = [(256, 8), (512, 8), (512, 16), (1024, 8), (1024, 16), (2048, 16)]
TARGET = dict(l1_of_mean=0.02, speedup=20.0)
KD0 = 0.38 * np.pi


def peak_and_cutoff(g):
    """Centre of the highest bin; upper edge of the last bin with g > 1% of the maximum."""
    centres = 0.5 * (EDGES[1:] + EDGES[:-1])
    above = np.nonzero(g > 0.01 * g.max())[0]
    return float(centres[np.argmax(g)]), float(EDGES[above[-1] + 1])


def bench_vdos():
    per_config, rows = [], []
    dense = {rho: [] for rho in RHOS}
    kpm = {(rho, c): [] for rho in RHOS for c in GRID}
    t_dense = {rho: 0.0 for rho in RHOS}
    t_kpm = {(rho, c): 0.0 for rho in RHOS for c in GRID}
    for seed in SEEDS:
        pk = make_packing(N, phi=0.9, seed=seed)
        for rho in RHOS:
            dm = dynamical_matrix(pk, rho)
            A = mass_normalized(dm.D, dm.mass)
            t0 = time.perf_counter()
            gd = vdos(A, EDGES, method="dense", n_zero=dm.n_zero)
            sec_dense = time.perf_counter() - t0
            dense[rho].append(gd)
            t_dense[rho] += sec_dense
            t0 = time.perf_counter()
            bounds = spectral_bounds(A)
            t_bounds = time.perf_counter() - t0
            pd, cd = peak_and_cutoff(gd)
            per_config.append(dict(seed=seed, rho=rho, dim=A.shape[0], nnz=int(A.nnz),
                                   n_zero=dm.n_zero, dense_seconds=sec_dense,
                                   bounds_seconds=t_bounds, bounds=list(bounds),
                                   dense_peak=pd, dense_cutoff=cd))
            for nm, nv in GRID:
                t0 = time.perf_counter()
                gk = vdos(A, EDGES, n_moments=nm, n_vectors=nv,
                          rng=np.random.default_rng(seed), n_zero=dm.n_zero, bounds=bounds)
                sec = time.perf_counter() - t0 + t_bounds
                kpm[(rho, (nm, nv))].append(gk)
                t_kpm[(rho, (nm, nv))] += sec
                pk_, ck = peak_and_cutoff(gk)
                rows.append(dict(seed=seed, rho=rho, n_moments=nm, n_vectors=nv, seconds=sec,
                                 speedup=sec_dense / sec, l1=float(np.abs(gk - gd).sum() * 0.05),
                                 peak=pk_, cutoff=ck, dense_peak=pd, dense_cutoff=cd))
                print(f"seed {seed} rho {rho:g} KPM {nm:5d} x {nv:3d}: {sec:6.2f} s (dense "
                      f"{sec_dense:6.1f} s, x{sec_dense / sec:5.1f}), L1 {rows[-1]['l1']:.4f}",
                      flush=True)
    mean_rows = []
    for c in GRID:
        row = dict(n_moments=c[0], n_vectors=c[1], configurations=len(SEEDS))
        for rho in RHOS:
            gm, gk = np.mean(dense[rho], axis=0), np.mean(kpm[(rho, c)], axis=0)
            p, cut = peak_and_cutoff(gk)
            row[f"rho={rho:g}"] = dict(
                l1_of_mean=float(np.abs(gk - gm).sum() * 0.05), peak=p, cutoff=cut,
                dense_peak=peak_and_cutoff(gm)[0], dense_seconds=t_dense[rho],
                kpm_seconds=t_kpm[(rho, c)], speedup=t_dense[rho] / t_kpm[(rho, c)])
        row["passes"] = all(row[f"rho={r:g}"]["l1_of_mean"] <= TARGET["l1_of_mean"]
                            and row[f"rho={r:g}"]["speedup"] >= TARGET["speedup"] for r in RHOS)
        mean_rows.append(row)
        print(f"mean of {len(SEEDS)} packings, KPM {c[0]} x {c[1]}: " + ", ".join(
            f"rho {r:g}: L1 {row[f'rho={r:g}']['l1_of_mean']:.4f}, "
            f"x{row[f'rho={r:g}']['speedup']:.1f}" for r in RHOS)
            + ("  PASS" if row["passes"] else "  fail"))
    l1_dense_pair = float(np.abs(dense[RHO][0] - dense[RHO][1]).sum() * 0.05)
    print(f"dense vs dense (two packings, rho {RHO:g}): L1 {l1_dense_pair:.4f}")
    return dict(per_config=per_config, kpm=rows, mean=mean_rows, target=TARGET,
                l1_dense_between_packings=l1_dense_pair, bin_width=0.05, rhos=list(RHOS), N=N,
                seeds=list(SEEDS), machine=machine())


def bench_vaf(pk):
    dm = dynamical_matrix(pk, RHO)
    A = mass_normalized(dm.D, dm.mass)
    n_k = int(round(KD0 * pk.box / (2 * np.pi)))
    waves = [standing_wave(pk.pos, pk.diam, pk.box, "L", d, n_k, keep=dm.keep) for d in "xy"]
    w0, P = mass_weight(np.stack([w.v0 for w in waves], 1), np.stack([w.obs for w in waves], 1),
                        dm.mass)
    t = np.round(np.arange(0.0, 100.0 + 1e-9, 0.1), 10)
    t0 = time.perf_counter()
    bounds = spectral_bounds(A)
    r = vaf_chebyshev(A, w0, P, t, bounds=bounds, return_parts=True)
    t_cheb = time.perf_counter() - t0
    r2 = vaf_chebyshev(A, w0, P, t, bounds=bounds, n_moments=r.n_moments + 200)
    out = dict(N=pk.n, dim=A.shape[0], nnz=int(A.nnz), n_k=n_k,
               k_d0_over_pi=2 * n_k / pk.box, rho=RHO, mode="L", directions="x,y",
               t_max=100.0, n_moments=r.n_moments, chebyshev_seconds=t_cheb,
               chebyshev_vs_200_more_moments=float(np.abs(r.C - r2).max()), verlet={})
    for dt in (0.01, 0.005):
        t0 = time.perf_counter()
        cv = vaf_verlet(A, w0, P, t, dt)
        sec = time.perf_counter() - t0
        out["verlet"][str(dt)] = dict(seconds=sec, max_abs_diff=float(np.abs(cv - r.C).max()),
                                      cost_ratio=sec / t_cheb)
        print(f"VAF N={pk.n}: Verlet dt={dt}: {sec:.2f} s (Chebyshev {t_cheb:.2f} s, "
              f"x{sec / t_cheb:.0f}); max|C_cheb - C_verlet| = "
              f"{out['verlet'][str(dt)]['max_abs_diff']:.2e}")
    e = [out["verlet"][k]["max_abs_diff"] for k in ("0.01", "0.005")]
    out["error_ratio_dt_halved"] = e[0] / e[1]
    f = fit_damped_cosine(t, r.C)
    out["fit"] = f._asdict()
    print(f"  n_k = {n_k} (k d0 = {out['k_d0_over_pi']:.3f} pi), Eq 4.3 fit: omega = "
          f"{f.omega:.4f}, gamma = {f.gamma:.4f}, rms {f.rms:.3f}; error ratio {e[0] / e[1]:.2f}")
    return out


def tile(pk, m):
    """m x m periodic copies of a periodic packing (an equilibrated packing of m^2 N disks)."""
    shifts = np.array([(i, j) for i in range(m) for j in range(m)], float) * pk.box
    pos = (pk.pos[None, :, :] + shifts[:, None, :]).reshape(-1, 2)
    return dataclasses.replace(pk, pos=pos, diam=np.tile(pk.diam, m * m), box=pk.box * m,
                               rattlers=np.tile(pk.rattlers, m * m), seed=None)


def bench_large(pk2048):
    pk = tile(pk2048, 4)
    t0 = time.perf_counter()
    dm = dynamical_matrix(pk, RHO)
    A = mass_normalized(dm.D, dm.mass)
    t_build = time.perf_counter() - t0
    t0 = time.perf_counter()
    bounds = spectral_bounds(A)
    t_bounds = time.perf_counter() - t0
    out = dict(N=pk.n, dim=A.shape[0], nnz=int(A.nnz), build_seconds=t_build,
               bounds_seconds=t_bounds, omega_max=float(np.sqrt(bounds.hi)), runs=[])
    n_k = int(round(KD0 * pk.box / (2 * np.pi)))
    for t_max in (100.0, 200.0):
        t = np.linspace(0.0, t_max, int(t_max * 10) + 1)
        for mode, dirs in (("L", ("x",)), ("RT", ("x",)), ("L", ("x", "y"))):
            t0 = time.perf_counter()
            r = mode_response(A, dm.mass, pk.pos, pk.diam, pk.box, mode, n_k, t=t,
                              keep=dm.keep, directions=dirs, bounds=bounds)
            sec = time.perf_counter() - t0
            out["runs"].append(dict(mode=mode, directions=",".join(dirs), t_max=t_max,
                                    n_moments=r.n_moments, seconds=sec,
                                    seconds_per_direction=sec / len(dirs)))
            print(f"N={pk.n} (nnz {A.nnz:.2e}) {mode} dirs={dirs} t_max={t_max:.0f}: "
                  f"{r.n_moments} moments, {sec:.2f} s")
    # the spectrum from the same kind of recurrence (1024 Jackson-damped moments)
    om = np.linspace(0.0, 7.0, 1401)
    t0 = time.perf_counter()
    mode_response(A, dm.mass, pk.pos, pk.diam, pk.box, "RT", n_k, omega=om, keep=dm.keep,
                  directions=("x",), bounds=bounds, n_moments=1024)
    out["spectrum_1024_moments_seconds"] = time.perf_counter() - t0
    return out


STEPS = (8, 32)


@njit(cache=False)
def _previous_project(Pm, T, out):
    n, M, J = Pm.shape
    for m in range(M):
        for j in range(J):
            out[m, j] = 0.0
    for i in range(n):
        for m in range(M):
            x = T[i, m]
            for j in range(J):
                out[m, j] += Pm[i, m, j] * x


def previous_moments(A, w0, P, n_moments, bounds):
    """The moments as computed before issue 15: the CSR kernel on ``A``'s rows as built and a
    projection over every row (the baseline of section 4; same bits, checked)."""
    mu = np.empty((n_moments, w0.shape[1], P.shape[2]))
    t_prev = w0.copy()
    _previous_project(P, t_prev, mu[0])
    t_cur = np.ascontiguousarray(_cheb_first(A, bounds, w0))
    _previous_project(P, t_cur, mu[1])
    for n in range(2, n_moments):
        _cheb_step(A.indptr, A.indices, A.data, 1.0 / bounds.a, bounds.b, t_cur, t_prev)
        t_prev, t_cur = t_cur, t_prev
        _previous_project(P, t_cur, mu[n])
    return mu


def bench_waves():
    from granwave_core.chapters.ch4 import data as D
    from granwave_core.datasets import check_params, get_spec
    from granwave_core.disks.waves import moments_for_time

    p = check_params(get_spec("ch4_waves"), {}, "thesis")
    t0 = time.perf_counter()
    pk = D.packing(p, 0)
    out = dict(N=pk.n, packing_seconds=time.perf_counter() - t0, steps=STEPS, rhos=[])
    pk_small = make_packing(64, phi=0.9, seed=5)
    for rho in (0.0, 1.0):
        dms = dynamical_matrix(pk_small, rho)
        _, _, w0, P = D.wave_cases(pk_small, dms, rho, (1, 2))
        A = mass_normalized(dms.D, dms.mass)
        b = spectral_bounds(A)
        previous_moments(A, w0, P, 4, b)  # JIT warm-up of both paths
        chebyshev_moments(A, w0, P, 4, bounds=b)
    for rho in p["rhos"]:
        dm = dynamical_matrix(pk, rho, prestress=p["prestress"])
        A = dm.mass_weighted()
        bounds = spectral_bounds(A)
        n_mom = moments_for_time(p["t_max"], bounds)
        row = dict(rho=rho, n_moments=n_mom, dim=A.shape[0])
        if rho in (0.0, 1.0):  # rho = 0: translations only; every rho > 0 has this structure
            _, cases, w0, P = D.wave_cases(pk, dm, rho, p["n_ks"])
            row["columns"] = len(cases)
            for key, fn in (("previous", previous_moments), ("current", chebyshev_moments)):
                sec = []
                for steps in STEPS:
                    t0 = time.perf_counter()
                    mu = (fn(A, w0, P, steps, bounds) if key == "previous"
                          else fn(A, w0, P, steps, bounds=bounds))
                    sec.append(time.perf_counter() - t0)
                    if key == "previous":
                        ref = mu
                per = (sec[1] - sec[0]) / (STEPS[1] - STEPS[0])
                row[key] = dict(seconds=sec, per_moment=per, setup=sec[0] - STEPS[0] * per)
            row["identical"] = bool(np.array_equal(mu, ref))
            del ref, mu, w0, P
            print(f"waves rho={rho}: {len(cases)} columns; per moment previous "
                  f"{row['previous']['per_moment']:.3f} s, current "
                  f"{row['current']['per_moment']:.3f} s; set-up "
                  f"{row['previous']['setup']:.1f} / {row['current']['setup']:.1f} s; "
                  f"identical {row['identical']}", flush=True)
        out["rhos"].append(row)
    per = {r["rho"]: r for r in out["rhos"] if "previous" in r}
    for key in ("previous", "current"):
        out[f"{key}_projected_seconds"] = sum(
            m["setup"] + r["n_moments"] * m["per_moment"]
            for r in out["rhos"] for m in [per[0.0 if r["rho"] == 0 else 1.0][key]])
    out["speedup"] = out["previous_projected_seconds"] / out["current_projected_seconds"]
    print(f"ch4_waves recurrences, all rhos (one core): previous "
          f"{out['previous_projected_seconds']:.0f} s, current "
          f"{out['current_projected_seconds']:.0f} s ({out['speedup']:.2f}x)")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sections", default="vdos,vaf,large,waves")
    sections = set(ap.parse_args().sections.split(","))
    # JIT warm-up of the Chebyshev kernel on a tiny system
    pk_small = make_packing(64, phi=0.9, seed=5)
    dm = dynamical_matrix(pk_small, RHO)
    w = standing_wave(pk_small.pos, pk_small.diam, pk_small.box, "L", "x", 1, keep=dm.keep)
    w0, P = mass_weight(w.v0, w.obs, dm.mass)
    vaf_chebyshev(mass_normalized(dm.D, dm.mass), w0, P, [0.0, 1.0])
    vdos(mass_normalized(dm.D, dm.mass), EDGES, n_moments=16, n_vectors=2, n_zero=dm.n_zero)

    out = load("bench_ch4_spectral") or {}
    out.update(benchmark="bench_ch4_spectral",
               targets=dict(vdos=TARGET, large_vaf_seconds_per_direction="a few"))
    if "vdos" in sections:
        out["vdos"] = bench_vdos()
    if sections & {"vaf", "large"}:
        t0 = time.perf_counter()
        pk0 = make_packing(N, phi=0.9, seed=SEEDS[0])
        out["packing_seconds_N2048"] = time.perf_counter() - t0
        if "vaf" in sections:
            out["vaf"] = dict(bench_vaf(pk0), machine=machine())
        if "large" in sections:
            out["large"] = dict(bench_large(pk0), machine=machine())
    if "waves" in sections:
        out["waves"] = dict(bench_waves(), machine=machine())
    out["machine"] = machine()
    print(f"wrote {write_result('bench_ch4_spectral', out)}")


if __name__ == "__main__":
    main()
