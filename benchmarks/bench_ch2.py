"""Benchmark: the Chapter 2 picking ensemble (issue 15 target: 10000 realizations in <= 30 s).

N = 256, t = linspace(0, 256, 8192), displacement u at the picking particles 130, 137, 150, 157,
200, 220, 227, 240, 247 (Tables 2.4-2.6), normal masses scaled by their mean, xi = 0.35 and 0.5,
impulse v0 = 0.05 on particle 1 (Eq 2.31). Three implementations on the same chains:

* ours: ``impulse_fields`` as the datasets call it (eigenvalues and only the eigenvector rows
  used, sin tables from rotation recurrences, negligible modes left out, BLAS products);
* previous: the production synthesis before issue 15 (``tests/naive.py:table_impulse_u``:
  full sign-fixed eigenvectors, two exact trig calls per block of 64 samples, every mode);
* baseline: dense ``numpy.linalg.eig`` of A = -M^-1 K (Eq 2.18), full space-time synthesis
  ``u = S diag(a) sin(omega t)`` of all particles, then selecting (a few chains only).

Measured: CPU seconds per realization in this process (robust on a busy machine; times 10000 / 2
it estimates the ensemble on an idle 2-core machine), and the wall time of an ensemble of
``BENCH_REALIZATIONS`` (default 2000) realizations summed by 2 worker processes (as
``granwave compute --workers 2`` runs it), scaled to 10000 realizations. The
agreement with the previous code is checked first. Run: ``python benchmarks/bench_ch2.py``;
results go to benchmarks/results/bench_ch2.json.

BLAS threads: ensembles are parallelized over processes, so BLAS is single-threaded
(``OPENBLAS_NUM_THREADS=1`` etc., unless already set in the environment).
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # before numpy is imported

import multiprocessing as mp  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from granwave_core.benchmarks import write_result  # noqa: E402
from granwave_core.chain import impulse_fields, sample_masses  # noqa: E402
from granwave_core.ensemble import realization_rng  # noqa: E402
from naive import table_impulse_u  # noqa: E402

N, V0, XIS, SEED = 256, 0.05, (0.35, 0.5), 2018
T = np.linspace(0.0, 256.0, 8192)
PARTICLES = np.array([130, 137, 150, 157, 200, 220, 227, 240, 247])
N_REAL = int(os.environ.get("BENCH_REALIZATIONS", 2000))
TARGET = dict(realizations=10000, seconds=30.0, workers=2)


def masses(xi, r):
    return sample_masses(N, xi, "normal", realization_rng(SEED, r), scale=True)


def ours(b):
    return impulse_fields(b, V0, T, particles=PARTICLES, velocity=False)[0]  # Eq 2.31


def previous(b):
    return table_impulse_u(b, V0, T, PARTICLES)


def baseline(b):
    k = np.ones(b.size + 1)
    K = -np.diag(k[:-1] + k[1:]) + np.diag(k[1:-1], 1) + np.diag(k[1:-1], -1)
    w2, S = np.linalg.eig(-K / b[:, None])
    w2, S = w2.real, S.real
    order = np.argsort(w2)
    w2, S = w2[order], S[:, order]
    S = S / np.sqrt(np.einsum("ij,i,ij->j", S, b, S))
    omega = np.sqrt(w2)
    a = S[0] * b[0] * V0 / omega  # a = H^-1 S^-1 v0, S^-1 = S^T M (Eq 2.29)
    u = S @ (a[:, None] * np.sin(np.outer(omega, T)))  # all particles (Eq 2.30)
    return u[PARTICLES - 1]


IMPLEMENTATIONS = {"ours": ours, "previous": previous, "baseline": baseline}


def cpu_per_realization(func, xi, n):
    func(masses(xi, 0))  # compile / warm up
    t0 = time.process_time()
    for r in range(n):
        func(masses(xi, r))
    return (time.process_time() - t0) / n


def _block(args):
    name, xi, lo, hi = args
    func = IMPLEMENTATIONS[name]
    acc = np.zeros((PARTICLES.size, T.size))
    for r in range(lo, hi):
        acc += func(masses(xi, r))
    return acc


def _warm_worker():
    """Pool initializer: every worker loads the numba caches and BLAS of every implementation
    before any timed block (a map of warm-up tasks may hand them all to one worker)."""
    for xi in XIS:
        for name in ("ours", "previous"):
            IMPLEMENTATIONS[name](masses(xi, 0))


def ensemble_wall(pool, name, xi, n, block=100):
    pool.map(_block, [(name, xi, 0, 2)] * 2)  # warm caches (each worker warmed at start too)
    t0 = time.perf_counter()
    parts = pool.map(_block, [(name, xi, lo, min(lo + block, n)) for lo in range(0, n, block)])
    return time.perf_counter() - t0, sum(parts) / n


def main():
    res = {"benchmark": "ch2 picking ensemble (9 particles, 8192 times, N = 256)", "n": N,
           "time_samples": T.size, "particles": PARTICLES.tolist(), "realizations": N_REAL,
           "target": TARGET, "baseline": "dense numpy.linalg.eig of -M^-1 K, synthesis of every "
           "particle", "cases": {}}
    print(f"{'xi':>5} {'implementation':>14} {'CPU ms/realization':>19}")
    ctx = mp.get_context("spawn")
    with ctx.Pool(TARGET["workers"], initializer=_warm_worker) as pool:
        for xi in XIS:
            case = {}
            diff = 0.0
            for r in range(5):  # agreement with the previous code, relative to each peak
                b = masses(xi, r)
                new, old = ours(b), previous(b)
                diff = max(diff, float(np.max(np.max(np.abs(new - old), axis=1)
                                              / np.max(np.abs(old), axis=1))))
                np.testing.assert_allclose(new, baseline(b), rtol=0, atol=1e-11)
            case["max_rel_difference_vs_previous"] = diff
            for name, n in (("ours", 200), ("previous", 200), ("baseline", 5)):
                cpu = cpu_per_realization(IMPLEMENTATIONS[name], xi, n)
                case[f"{name}_cpu_seconds_per_realization"] = cpu
                print(f"{xi:5.2f} {name:>14} {1e3 * cpu:19.2f}", flush=True)
            means = {}
            for name in ("ours", "previous"):
                wall, means[name] = ensemble_wall(pool, name, xi, N_REAL)
                projected = wall * TARGET["realizations"] / N_REAL
                case[f"{name}_ensemble_seconds"] = wall
                case[f"{name}_projected_10000_seconds"] = projected
                print(f"{xi:5.2f} {name:>14} ensemble of {N_REAL}: {wall:.1f} s wall with "
                      f"{TARGET['workers']} workers -> {projected:.1f} s for 10000", flush=True)
            case["ensemble_mean_max_rel_difference"] = float(
                np.max(np.abs(means["ours"] - means["previous"]))
                / np.max(np.abs(means["previous"])))
            case["speedup_vs_previous"] = case["previous_ensemble_seconds"] / case[
                "ours_ensemble_seconds"]
            case["speedup_vs_baseline_cpu"] = (case["baseline_cpu_seconds_per_realization"]
                                               / case["ours_cpu_seconds_per_realization"])
            for name in ("ours", "previous"):  # what an idle 2-core machine would take
                case[f"{name}_cpu_estimate_10000_seconds"] = (
                    case[f"{name}_cpu_seconds_per_realization"] * TARGET["realizations"]
                    / TARGET["workers"])
            case["passes"] = case["ours_projected_10000_seconds"] <= TARGET["seconds"]
            case["passes_cpu_estimate"] = (case["ours_cpu_estimate_10000_seconds"]
                                           <= TARGET["seconds"])
            res["cases"][f"xi={xi:g}"] = case
            print(f"xi {xi:g}: x{case['speedup_vs_previous']:.2f} vs previous, "
                  f"max rel difference {diff:.1e}; target 10000 in {TARGET['seconds']:.0f} s: "
                  + ("PASS" if case["passes"] else "fail") + " (wall), "
                  + ("PASS" if case["passes_cpu_estimate"] else "fail")
                  + f" (CPU estimate {case['ours_cpu_estimate_10000_seconds']:.1f} s)",
                  flush=True)
    worst = max(res["cases"].values(), key=lambda c: c["ours_projected_10000_seconds"])
    res.update(ours_seconds=worst["ours_projected_10000_seconds"],
               previous_seconds=worst["previous_projected_10000_seconds"],
               ours_cpu_estimate_seconds=worst["ours_cpu_estimate_10000_seconds"],
               previous_cpu_estimate_seconds=worst["previous_cpu_estimate_10000_seconds"],
               speedup=worst["speedup_vs_previous"],
               ours_realizations_per_second=TARGET["realizations"]
               / worst["ours_projected_10000_seconds"])
    print(f"wrote {write_result('bench_ch2', res)}")


if __name__ == "__main__":
    main()
