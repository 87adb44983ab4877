"""Benchmark: how the cost grows with system size and with the number of realizations.

Three measurements, written to benchmarks/results/bench_scaling.json (book/performance.md plots
them):

* ``eigen``: one chain's eigen solution against N. Ours: ``chain.eigenmodes`` (the symmetric
  tridiagonal M^-1/2 K M^-1/2 by ``scipy.linalg.eigh_tridiagonal``, Eqs 2.20-2.21); baseline:
  dense ``numpy.linalg.eig`` of A = -M^-1 K (Eq 2.18), as in benchmarks/bench_ch2.py. Both in
  the same run; the baseline only up to N = 2048 (it is O(N^3)).
* ``verlet``: the Hertz-chain velocity-Verlet kernel (``chain.integrate.hertz_verlet``, Eq 3.5)
  for R = 8 chains against N, 1 numba thread, a fixed number of steps, every particle moving
  (an impulse's passes stop ahead of its front, see bench_hertz).
* ``ensemble``: wall time of ``ensemble.run_blocks`` (blocks of 10 realizations of the Chapter 2
  impulse response at 9 particles, N = 256, 8192 samples) against the number of realizations,
  with 1 worker (in process) and 2 worker processes (including their start-up).

Best of a few repeats (the machine is shared). Run from the repository root:
``python benchmarks/bench_scaling.py`` (about 2-3 minutes on 2 cores).

``--book`` also times one full book build (``jupyter-book build book --all -W --keep-going``
with ``GRANWAVE_PROFILE=thesis``, as ``make book``, into a temporary directory or
``--book-output DIR``; about 2 minutes) and records it as ``book_build``; ``--book-only``
times only that. Without them a previously recorded ``book_build`` entry is kept.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # before numpy is imported; as in bench_ch2.py

import argparse  # noqa: E402
import json  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numba  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from granwave_core.benchmarks import machine, write_result  # noqa: E402
from granwave_core.chain import eigenmodes, impulse_fields, sample_masses  # noqa: E402
from granwave_core.chain.integrate import hertz_verlet  # noqa: E402
from granwave_core.ensemble import Run, realization_rng, run_blocks  # noqa: E402
from granwave_core.provenance import git_info  # noqa: E402

EIGEN_N = [64, 128, 256, 512, 1024, 2048, 4096]
EIGEN_BASELINE_MAX_N = 2048
VERLET_N = [128, 256, 512, 1024, 2048, 4096]
VERLET_R, VERLET_STEPS, VERLET_DT, VERLET_V0, VERLET_XI = 8, 4096, 1.0 / 1024, 0.1, 0.2
ENSEMBLE_REALIZATIONS = [20, 50, 100, 200, 400]
ENSEMBLE_BLOCK = 10
CH2_N, CH2_XI, CH2_V0, CH2_SEED = 256, 0.35, 0.05, 2018
CH2_T = np.linspace(0.0, 256.0, 8192)
CH2_PARTICLES = np.array([130, 137, 150, 157, 200, 220, 227, 240, 247])


def best_of(func, repeat):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        best = min(best, time.perf_counter() - t0)
    return best


def dense_eig(b):
    """Baseline: dense eigen solution of A = -M^-1 K (Eq 2.18)."""
    n = b.size
    K = -2.0 * np.eye(n) + np.eye(n, k=1) + np.eye(n, k=-1)
    w2, S = np.linalg.eig(-K / b[:, None])
    return np.sqrt(np.sort(w2.real))


def bench_eigen():
    rows = []
    rng = np.random.default_rng(1)
    for n in EIGEN_N:
        b = sample_masses(n, CH2_XI, "normal", rng)
        repeat = 5 if n <= 1024 else 2
        ours = best_of(lambda: eigenmodes(b), repeat)
        row = {"N": n, "ours_seconds": ours, "baseline_seconds": None, "ratio": None}
        if n <= EIGEN_BASELINE_MAX_N:
            np.testing.assert_allclose(eigenmodes(b)[0], dense_eig(b), rtol=1e-8, atol=1e-10)
            base = best_of(lambda: dense_eig(b), 3 if n <= 512 else 1)
            row.update(baseline_seconds=base, ratio=base / ours)
        rows.append(row)
        print(f"eigen    N={n:5d}  ours {ours:9.4f} s  baseline {row['baseline_seconds']}",
              flush=True)
    return rows


def bench_verlet():
    rows = []
    previous = numba.get_num_threads()
    try:
        for n in VERLET_N:
            rng = np.random.default_rng(2)
            m = np.clip(rng.normal(1.0, VERLET_XI, (VERLET_R, n)), 0.2, None)
            # every particle moving, so that every pass covers the whole chain (from an
            # impulse the pass stops where the chain is still at rest: cost not ~ N)
            v = VERLET_V0 * (0.75 + 0.25 * np.cos(2 * np.pi * np.arange(n) / n)) + 0 * m
            rec = [1, n // 2, n]
            hertz_verlet(m[:1], 0.0, v[:1], VERLET_DT, 256, 256, rec, workers=1)  # JIT warm-up
            sec = best_of(lambda: hertz_verlet(m, 0.0, v, VERLET_DT, VERLET_STEPS, 1024, rec,
                                               workers=1), 2)
            rate = VERLET_R * n * VERLET_STEPS / sec
            rows.append({"N": n, "R": VERLET_R, "steps": VERLET_STEPS, "seconds": sec,
                         "particle_steps_per_second": rate})
            print(f"verlet   N={n:5d}  {sec:8.3f} s  {rate:.3e} particle-steps/s", flush=True)
    finally:
        numba.set_num_threads(previous)
    return rows


def ch2_block(realizations):
    """Sum over a block of the Chapter 2 impulse response u at the 9 picking particles."""
    acc = np.zeros((1, CH2_PARTICLES.size, CH2_T.size))
    for r in realizations:
        b = sample_masses(CH2_N, CH2_XI, "normal", realization_rng(CH2_SEED, r))
        acc[0] += impulse_fields(b, CH2_V0, CH2_T, particles=CH2_PARTICLES, velocity=False)[0]
    return {"sum": acc}


def bench_ensemble():
    rows = []
    ch2_block(range(1))  # JIT warm-up in this process
    for workers in (1, 2):
        for n in ENSEMBLE_REALIZATIONS:
            results = []

            def once():
                results.append(run_blocks(ch2_block, n, block_size=ENSEMBLE_BLOCK,
                                          run=Run(workers=workers, progress=False)
                                          )["sum"].sum(axis=0))

            sec = best_of(once, 2 if n <= 100 else 1)
            rows.append({"realizations": n, "workers": workers, "seconds": sec,
                         "realizations_per_second": n / sec})
            print(f"ensemble R={n:4d}  workers={workers}  {sec:7.2f} s", flush=True)
    # the result does not depend on the number of workers
    one = run_blocks(ch2_block, 40, block_size=ENSEMBLE_BLOCK, run=Run(workers=1, progress=False))
    two = run_blocks(ch2_block, 40, block_size=ENSEMBLE_BLOCK, run=Run(workers=2, progress=False))
    assert np.array_equal(one["sum"], two["sum"]), "1 and 2 workers differ"
    return rows


def bench_book(output: str | None = None) -> dict:
    """Wall time of one full thesis-profile book build (notebooks executed).

    The build goes to a temporary directory, or to ``output`` (kept) if given.
    """
    jb = Path(sys.executable).parent / "jupyter-book"
    env = dict(os.environ, GRANWAVE_PROFILE="thesis", PYTHONHASHSEED="0", MPLBACKEND="Agg",
               PATH=os.pathsep.join([str(jb.parent), os.environ.get("PATH", "")]))
    with tempfile.TemporaryDirectory(prefix="granwave-book-") as tmp:
        tmp = output or tmp
        t0 = time.perf_counter()
        proc = subprocess.run([str(jb), "build", "book", "--all", "-W", "--keep-going",
                               "--path-output", tmp], cwd=ROOT, env=env, text=True,
                              capture_output=True)
        sec = time.perf_counter() - t0
        pages = len(list(Path(tmp, "_build", "html").glob("*.html")))
    row = {"seconds": sec, "returncode": proc.returncode, "html_pages": pages,
           "git_commit": git_info()[0][:7], "load_average": list(os.getloadavg()),
           "command": "GRANWAVE_PROFILE=thesis jupyter-book build book --all -W --keep-going"}
    print(f"book     {sec:7.1f} s  (exit {proc.returncode}, {pages} pages)", flush=True)
    if proc.returncode != 0:
        print(proc.stdout[-3000:], proc.stderr[-3000:], sep="\n", file=sys.stderr)
    return row


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--book", action="store_true", help="also time a full book build")
    ap.add_argument("--book-only", action="store_true", help="only time a full book build")
    ap.add_argument("--book-output", help="keep the timed book build in this directory")
    args = ap.parse_args()
    path = ROOT / "benchmarks" / "results" / "bench_scaling.json"
    previous = json.loads(path.read_text()) if path.is_file() else {}
    t0 = time.perf_counter()
    if args.book_only:
        out = dict(previous, benchmark="bench_scaling")
    else:
        out = {"benchmark": "bench_scaling", "eigen": bench_eigen(), "verlet": bench_verlet(),
               "ensemble": bench_ensemble()}
        out["total_seconds"] = time.perf_counter() - t0
        out["git_commit"] = git_info()[0][:7]
    if args.book or args.book_only:
        out["book_build"] = bench_book(args.book_output)
    elif "book_build" in previous:
        out["book_build"] = previous["book_build"]
    if args.book_only and "machine" in previous:
        out["book_build"]["machine"] = machine()
        print(f"wrote {write_result('bench_scaling', out)}")
        return 0 if out["book_build"]["returncode"] == 0 else 1
    out["machine"] = machine()
    print(f"total {time.perf_counter() - t0:.0f} s; wrote {write_result('bench_scaling', out)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
