"""Benchmark: energy evolution of the first-particle impulse (Chapter 3, N = 1024).

One realization, normal masses xi = 0.35, t = linspace(0, 1024, 8192) (dt = 0.125015):

* ours (what ``granwave_core.chapters.ch3.data`` does): synthesize u and v at all particles
  only at the samples the figures need (the 8 snapshots of Figs 3.2-3.4, every 8th sample plus
  the first 64 for R(t) and r^2(t) of Figs 3.6-3.7) and particles 1 and 2 at every sample for
  TE_1(t) (Fig 3.5), then energies (``chain.energy``);
* direct: synthesize u and v of every particle at every one of the 8192 samples (O(N^2 T)),
  then the same energies, R(t), r^2(t) and TE_1(t), and take the snapshots.

Both give the same R(t), r^2(t), TE_1(t) and snapshots (checked).

Second section (issue 15): the centre impulse of Fig 3.8 (N = 2049, the two snapshots of
``ch3_centre``, realizations of xi = 0.35): ``impulse_fields(method="chebyshev")`` (ours, what
the dataset does) against the eigenmode sum (``method="modes"``, the code before issue 15), CPU
time per realization in the same run, and their largest differences relative to each field's
peak. Run from the repository root:
``python benchmarks/bench_ch3.py``; results go to benchmarks/results/bench_ch3.json.
Single-threaded BLAS as in bench_ch2 (ensembles are parallelized over processes).
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # before numpy is imported

import json  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from granwave_core.benchmarks import write_result  # noqa: E402
from granwave_core.chain import (  # noqa: E402
    eigenmodes,
    energy_moments,
    impulse_fields,
    particle_energies,
    spring_constants,
)
from granwave_core.chapters.ch3 import data as D  # noqa: E402

P = dict(n=1024, v0=0.01, t_max=1024.0, n_t=8192, stride=8, n_early=64,
         snap_times=list(D.SNAP_TIMES), stiffness="hertz")


def ours(b):
    return D.impulse_one(b, P)


def direct(b, chunk=512):
    t, t_r = D.impulse_grids(P["t_max"], P["n_t"], P["stride"], P["n_early"])
    k = spring_constants(b, "hertz")
    modes = eigenmodes(b, "hertz")
    R = np.empty(t.size)
    R2 = np.empty(t.size)
    te1 = np.empty(t.size)
    snap_idx = D.nearest(t, P["snap_times"])
    snaps = np.empty((len(snap_idx), b.size))
    for s in range(0, t.size, chunk):
        tt = t[s:s + chunk]
        u, v = impulse_fields(b, P["v0"], tt, modes=modes)
        te = particle_energies(b, u, v, k)[2]
        _, R[s:s + chunk], R2[s:s + chunk] = energy_moments(te)
        te1[s:s + chunk] = te[0]
        for j, i in enumerate(snap_idx):
            if s <= i < s + chunk:
                snaps[j] = te[:, i - s]
    sel = np.searchsorted(t, t_r)
    return snaps, R[sel], R2[sel], te1


def centre(n_real=10):
    """Fig 3.8's snapshots of the centre impulse: Chebyshev fields against the eigenmode sum."""
    n, t = 2049, np.linspace(0.0, 1024.0, 4096)
    snap = t[D.nearest(t, [500.0, 750.0])]
    masses = [D.chain_masses(20183, r, 0.35, n) for r in range(n_real)]
    kw = dict(source=(n + 1) // 2, stiffness="hertz")
    out, sec = {}, {}
    for method in ("modes", "chebyshev"):
        impulse_fields(masses[0], 0.01, snap, method=method, **kw)  # warm-up (numba)
        t0 = time.process_time()
        out[method] = [impulse_fields(b, 0.01, snap, method=method, **kw) for b in masses]
        sec[method] = (time.process_time() - t0) / n_real
    diff = {f: max(float(np.abs(c[i] - m[i]).max() / np.abs(m[i]).max())
                   for c, m in zip(out["chebyshev"], out["modes"])) for i, f in enumerate("uv")}
    return dict(N=n, realizations=n_real, seconds_ours=round(sec["chebyshev"], 4),
                seconds_baseline=round(sec["modes"], 4),
                baseline="eigenmode sum (method='modes', before issue 15)",
                speedup=round(sec["modes"] / sec["chebyshev"], 1),
                max_rel_difference_u=diff["u"], max_rel_difference_v=diff["v"])


def main():
    b = D.chain_masses(20183, 0, 0.35, 1024)
    ours(b)  # warm-up (numba)
    t0 = time.perf_counter()
    a = ours(b)
    t_ours = time.perf_counter() - t0
    t0 = time.perf_counter()
    d = direct(b)
    t_direct = time.perf_counter() - t0
    for x, y in zip(a, d):
        assert np.allclose(x, y, rtol=1e-8, atol=1e-18), "ours and direct differ"
    impulse = dict(N=1024, seconds_ours=round(t_ours, 3), seconds_direct=round(t_direct, 3),
                   speedup=round(t_direct / t_ours, 2))
    res = dict(benchmark="ch3 energy evolution (N = 1024) and centre snapshots (N = 2049)",
               results={"impulse, one realization": impulse,
                        "centre snapshots, CPU per realization": centre()},
               blas_threads=1)
    print(json.dumps(res, indent=1))
    print(f"wrote {write_result('bench_ch3', res)}")


if __name__ == "__main__":
    main()
