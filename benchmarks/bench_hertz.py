"""Throughput of the batched Hertz-chain Verlet kernel against numpy and scipy baselines, and
the machine's ceilings for it (issue 15 target: 3e9 particle-steps/s on 2 cores).

Run as ``python benchmarks/bench_hertz.py``; prints a table and writes
``benchmarks/results/bench_hertz.json``. The figure of merit is particle-steps per second
(N particles advanced by one time step = N particle-steps). For ``solve_ivp``, which chooses its
own steps, the equivalent count ``N * t_end / dt`` at the Verlet time step is used.

Ceilings (numba, fastmath off as in the kernels, L1-resident arrays of 512 doubles):

* ``sqrt``: ``out[i] = sqrt(x[i])`` -- the kernel takes one square root per particle-step;
* ``mul_add``: four dependent ``x = x * a + b`` per element, independent across elements
  (vectorized) -- the floating-point throughput without FMA contraction (fastmath off).

The sqrt-free alternative (issue 15's suggestion) is measured too: the same fused step with
the square root replaced by a series update of the previous step's ``1/sqrt(delta / Delta)``
(``series_step`` below; exact to rounding for the small per-step changes), one chain, CPU time,
beside the production step, and its final state after ``STEPS`` steps against the production's.

Lanes innermost (issue 15's other suggestion): the same step with the chains of a block of
``L`` realizations side by side (arrays (N, L), ``lanes_step``), so that every particle's update
is an L-wide vector operation with no dependence between lanes; 2 threads over the R chains,
wall time, for several L, beside the production kernel run the same way.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numba
import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from granwave_core.benchmarks import write_result  # noqa: E402
from granwave_core.chain.contacts import hertz_overlap, hertz_stiffness  # noqa: E402
from granwave_core.chain.integrate import (  # noqa: E402
    _advance_front,
    _first_at_rest,
    _kick_drift_force,
    hertz_verlet,
)

R, N, STEPS, N_SUB, DT, V0, XI = 64, 512, 20480, 1024, 1.0 / 1024, 0.1, 0.2
RECORD = [1, 100, 256, 512]
TARGET_RATE = 3e9  # particle-steps/s on 2 cores (issue 15)


@numba.njit(parallel=True, cache=False)
def _sqrt_probe(x, out, sweeps):
    for r in numba.prange(x.shape[0]):
        xr = x[r].copy()
        o = out[r]
        for s in range(sweeps):
            for i in range(xr.size):
                o[i] = math.sqrt(xr[i])
            xr[0] += 1e-20


def sqrt_ceiling(workers, sweeps=100_000, clock=time.perf_counter):
    """Square roots per second the machine delivers (the kernel needs one per particle-step);
    ``clock=time.process_time`` with one worker: per CPU-second of one core."""
    x = np.ones((64, N))
    out = np.empty_like(x)
    previous = numba.get_num_threads()
    numba.set_num_threads(workers)
    try:
        _sqrt_probe(x[:workers], out[:workers], 10)
        t0 = clock()
        _sqrt_probe(x[:workers], out[:workers], sweeps)
        return workers * N * sweeps / (clock() - t0)
    finally:
        numba.set_num_threads(previous)


@numba.njit(cache=False)
def _mul_add_probe(x, a, b, sweeps):
    for _ in range(sweeps):
        for i in range(x.size):
            xi = x[i]
            x[i] = (((xi * a + b) * a + b) * a + b) * a + b


def mul_add_ceiling(sweeps=100_000):
    """Floating-point operations (a mul or an add) per second of one thread, CPU time."""
    x = np.full(N, 0.5)
    _mul_add_probe(x, 0.999, 1e-4, 10)
    t0 = time.process_time()
    _mul_add_probe(x, 0.999, 1e-4, sweeps)
    return 8 * N * sweeps / (time.process_time() - t0)


@numba.njit(cache=False)
def _series_force(r, y):
    rp = max(r, 0.0)
    e = 1.0 - rp * y * y
    y = y + (y * e) * (0.5 + e * (0.375 + e * (0.3125 + e * 0.2734375)))
    return rp * (rp * y) - 1.0, y, not abs(e) <= 5e-4


@numba.njit(cache=False)
def series_step(u, v, g, y, hb, inv_dlt, dt, second):
    """The production fused step with forces ``g = r^(3/2) - 1`` (r = delta / Delta) from the
    series ``1/sqrt(r) = y (1 + e/2 + 3e^2/8 + 5e^3/16 + 35e^4/128)``, ``e = 1 - r y^2``, y the
    previous step's value (exact to rounding for |e| <= 5e-4); returns the contacts with a
    larger |e|, which would need a square-root pass (none in this benchmark)."""
    n = u.size
    n_bad = 0
    u_prev = 0.0
    for i in range(n):
        w = hb[i] * (g[i] - g[i + 1])
        vi = (v[i] + w) + second * w
        ui = u[i] + dt * vi
        v[i] = vi
        u[i] = ui
        g[i], y[i], bad = _series_force(1.0 + (u_prev - ui) * inv_dlt[i], y[i])
        n_bad += bad
        u_prev = ui
    g[n], y[n], bad = _series_force(1.0 + u_prev * inv_dlt[n], y[n])
    return n_bad + bad


@numba.njit(cache=False)
def _run_series(u, v, g, y, hb, inv_dlt, dt, steps):
    bad = 0
    for s in range(steps):
        bad += series_step(u, v, g, y, hb, inv_dlt, dt, 0.0 if s == 0 else 1.0)
    return bad


@numba.njit(cache=False)
def _run_sqrt(u, v, g, hb, kap, dlt, fs, dt, steps):
    for s in range(steps):
        _kick_drift_force(u, v, g, hb, kap, dlt, fs, dt, 0.0 if s == 0 else 1.0, u.size)


def bench_series(m1, steps=STEPS, repeat=3):
    """CPU-time rates of the production step and the sqrt-free series step on one chain."""
    kap = hertz_stiffness(m1)
    dlt = hertz_overlap(kap)
    fs = kap * dlt * np.sqrt(dlt)
    hb = 0.5 * DT / m1

    def start():
        v = np.zeros(m1.size)
        v[0] = V0
        return np.zeros(m1.size), v

    rates, ends = {}, {}
    for name in ("production (sqrt)", "series update"):
        best = 0.0
        for _ in range(repeat):
            u, v = start()
            if name == "series update":
                g, y = np.zeros(m1.size + 1), np.ones(m1.size + 1)
                _run_series(u, v, g, y, hb, 1.0 / dlt, DT, 2)
                u, v = start()
                g, y = np.zeros(m1.size + 1), np.ones(m1.size + 1)
                t0 = time.process_time()
                bad = _run_series(u, v, g, y, hb, 1.0 / dlt, DT, steps)
            else:
                g = np.zeros(m1.size + 1)
                _run_sqrt(u, v, g, hb, kap, dlt, fs, DT, 2)
                u, v = start()
                g = np.zeros(m1.size + 1)
                t0 = time.process_time()
                _run_sqrt(u, v, g, hb, kap, dlt, fs, DT, steps)
            best = max(best, m1.size * steps / (time.process_time() - t0))
        rates[name], ends[name] = best, u
    diff = float(np.max(np.abs(ends["series update"] - ends["production (sqrt)"]))
                 / np.max(np.abs(ends["production (sqrt)"])))
    return dict(rates_cpu_1_thread=rates, max_rel_difference_u_end=diff,
                contacts_needing_sqrt=int(bad), steps=steps, N=int(m1.size))


@numba.njit(cache=False)
def lanes_step(u, v, g, hb, kap, dlt, fs, dt, second, up):
    """The production fused step (``_kick_drift_force``) on (N, L) arrays, lanes innermost."""
    n, n_lanes = u.shape
    for k in range(n_lanes):
        up[k] = 0.0
    for i in range(n):
        ur, vr, gr, gn = u[i], v[i], g[i], g[i + 1]
        hr, dr, kr, fr = hb[i], dlt[i], kap[i], fs[i]
        for k in range(n_lanes):
            w = hr[k] * (gr[k] - gn[k])
            vi = (vr[k] + w) + second * w
            ui = ur[k] + dt * vi
            vr[k] = vi
            ur[k] = ui
            d = max(dr[k] - (ui - up[k]), 0.0)
            gr[k] = kr[k] * d * math.sqrt(d) - fr[k]
            up[k] = ui
    for k in range(n_lanes):
        d = max(dlt[n, k] + up[k], 0.0)
        g[n, k] = kap[n, k] * d * math.sqrt(d) - fs[n, k]


@numba.njit(parallel=True, cache=False)
def _run_lanes(u, v, g, hb, kap, dlt, fs, dt, steps, up):
    for c in numba.prange(u.shape[0]):
        for s in range(steps):
            lanes_step(u[c], v[c], g[c], hb[c], kap[c], dlt[c], fs[c], dt,
                       0.0 if s == 0 else 1.0, up[c])


@numba.njit(parallel=True, cache=False)
def _run_rows(u, v, g, hb, kap, dlt, fs, dt, steps):
    for r in numba.prange(u.shape[0]):
        for s in range(steps):
            _kick_drift_force(u[r], v[r], g[r], hb[r], kap[r], dlt[r], fs[r], dt,
                              0.0 if s == 0 else 1.0, u.shape[1])


def bench_lanes(m, lanes=(4, 8, 16), steps=STEPS // 4, repeat=3):
    """Wall rates (2 threads) of the production step, one chain per row, and of
    ``lanes_step`` for each L in ``lanes``; final u against the production's."""
    r_n, n = m.shape
    kap = np.stack([hertz_stiffness(x) for x in m])
    dlt = hertz_overlap(kap.ravel()).reshape(kap.shape)
    fs = kap * dlt * np.sqrt(dlt)
    hb = 0.5 * DT / m

    def to_lanes(a, L):  # (R, X) -> (R / L, X, L)
        return np.ascontiguousarray(a.reshape(r_n // L, L, -1).transpose(0, 2, 1))

    def rows_run(k):
        u, v = np.zeros((r_n, n)), initial_velocity(m)
        _run_rows(u, v, np.zeros((r_n, n + 1)), hb, kap, dlt, fs, DT, k)
        return u

    def lanes_run(k, L):
        u, v = to_lanes(np.zeros((r_n, n)), L), to_lanes(initial_velocity(m), L)
        _run_lanes(u, v, np.zeros((r_n // L, n + 1, L)), to_lanes(hb, L), to_lanes(kap, L),
                   to_lanes(dlt, L), to_lanes(fs, L), DT, k, np.zeros((r_n // L, L)))
        return u.transpose(0, 2, 1).reshape(r_n, n)

    def best_of(f):
        f(2)
        best, out = np.inf, None
        for _ in range(repeat):
            t0 = time.perf_counter()
            out = f(steps)
            best = min(best, time.perf_counter() - t0)
        return r_n * n * steps / best, out

    rate, ref = best_of(rows_run)
    rows = {"production, one chain per row": dict(rate=rate, max_rel_difference_u_end=0.0)}
    for L in lanes:
        rate, u = best_of(lambda k, L=L: lanes_run(k, L))
        diff = float(np.max(np.abs(u - ref)) / np.max(np.abs(ref)))
        rows[f"lanes innermost, L = {L}"] = dict(
            rate=rate, max_rel_difference_u_end=diff,
            working_set_bytes=int(7 * 8 * (n + 1) * L))
    return dict(rates_wall_threads=rows, steps=steps, R=r_n, N=n,
                threads=numba.get_num_threads())


def chains(r, n, seed=0):
    rng = np.random.default_rng(seed)
    return np.clip(rng.normal(1.0, XI, (r, n)), 0.2, None)


def initial_velocity(m):
    """Every particle moving (a smooth velocity profile of amplitude V0), so that every pass of
    the kernel covers the whole chain: from an impulse on particle 1 the production pass stops
    where the chain is still at rest, and counting those particles would inflate the rate
    (``bench_front`` measures that saving on its own)."""
    n = m.shape[-1]
    return np.broadcast_to(V0 * (0.75 + 0.25 * np.cos(2 * np.pi * np.arange(n) / n)),
                           m.shape).copy()


@numba.njit(cache=False)
def _run_front(u, v, g, hb, kap, dlt, fs, dt, steps, track):
    """The production pass for ``steps`` steps; ``track``: stop each pass where the chain is
    still at rest (as ``hertz_verlet`` does), else the whole chain every step."""
    n = u.size
    active = _first_at_rest(u, v) if track else n
    for s in range(steps):
        _kick_drift_force(u, v, g, hb, kap, dlt, fs, dt, 0.0 if s == 0 else 1.0, active)
        if track:
            active = _advance_front(u, v, active)


def bench_front(m1, t_end=512.0, repeat=3):
    """Chapter 5's problem on one chain (impulse V0 on particle 1 at rest, t = 0..512 with the
    Verlet step DT): CPU time of whole-chain passes and of front-tracking passes, same run;
    the final states must be bit-identical."""
    kap = hertz_stiffness(m1)
    dlt = hertz_overlap(kap)
    fs = kap * dlt * np.sqrt(dlt)
    hb = 0.5 * DT / m1
    steps = int(round(t_end / DT))
    out = {}
    for name, track in (("whole chain", False), ("front tracking", True)):
        best = np.inf
        for _ in range(repeat):
            u, v, g = np.zeros(m1.size), np.zeros(m1.size), np.zeros(m1.size + 1)
            v[0] = V0
            _run_front(u, v, g, hb, kap, dlt, fs, DT, 2 if best == np.inf else 0, track)
            u, v, g = np.zeros(m1.size), np.zeros(m1.size), np.zeros(m1.size + 1)
            v[0] = V0
            t0 = time.process_time()
            _run_front(u, v, g, hb, kap, dlt, fs, DT, steps, track)
            best = min(best, time.process_time() - t0)
        out[name] = dict(cpu_seconds=best, u_end=u)
    same = bool(np.array_equal(out["whole chain"]["u_end"], out["front tracking"]["u_end"]))
    return dict(N=int(m1.size), t_end=t_end, steps=steps, v0=V0,
                whole_chain_cpu_seconds=out["whole chain"]["cpu_seconds"],
                front_tracking_cpu_seconds=out["front tracking"]["cpu_seconds"],
                speedup=out["whole chain"]["cpu_seconds"] / out["front tracking"]["cpu_seconds"],
                identical=same)


def bench_kernel(m, workers, repeat=3):
    v = initial_velocity(m)
    hertz_verlet(m[:2], 0.0, v[:2], DT, N_SUB, N_SUB, RECORD, workers=workers)  # JIT warm-up
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        hertz_verlet(m, 0.0, v, DT, STEPS, N_SUB, RECORD, workers=workers)
        best = min(best, time.perf_counter() - t0)
    return m.shape[0] * m.shape[1] * STEPS / best, best


def numpy_verlet(m, steps):
    """Velocity Verlet vectorized over (realization, particle) arrays."""
    kappa = np.stack([hertz_stiffness(x) for x in m])
    delta0 = hertz_overlap(kappa.ravel()).reshape(kappa.shape)
    u = np.zeros_like(m)
    v = initial_velocity(m)
    up = np.zeros((m.shape[0], m.shape[1] + 2))

    def acc(u):
        up[:, 1:-1] = u
        d = np.maximum(delta0 - np.diff(up, axis=1), 0.0)
        f = kappa * d * np.sqrt(d)
        return (f[:, :-1] - f[:, 1:]) / m

    a = acc(u)
    for _ in range(steps):
        v += 0.5 * DT * a
        u += DT * v
        a = acc(u)
        v += 0.5 * DT * a
    return u


def bench_numpy(m, steps=400):
    numpy_verlet(m, 5)
    t0 = time.perf_counter()
    numpy_verlet(m, steps)
    dt = time.perf_counter() - t0
    return m.shape[0] * m.shape[1] * steps / dt, dt


def bench_solve_ivp(m1, t_end=32.0):
    kappa = hertz_stiffness(m1)
    delta0 = hertz_overlap(kappa)
    n = m1.size

    def rhs(_t, y):
        u, v = y[:n], y[n:]
        d = np.maximum(delta0 - np.diff(np.concatenate(([0.0], u, [0.0]))), 0.0)
        f = kappa * d * np.sqrt(d)
        return np.concatenate((v, (f[:-1] - f[1:]) / m1))

    y0 = np.concatenate((np.zeros(n), initial_velocity(m1)))
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, t_end), y0, method="RK45", rtol=1e-8, atol=1e-12)
    dt = time.perf_counter() - t0
    return n * (t_end / DT) / dt, dt, int(sol.nfev)


def main():
    m = chains(R, N)
    rows = {}
    for w in sorted({1, numba.config.NUMBA_NUM_THREADS}):
        rate, sec = bench_kernel(m, w)
        rows[f"numba kernel, {w} thread(s)"] = dict(rate=rate, seconds=sec, R=R, N=N, steps=STEPS)
    rate, sec = bench_numpy(m)
    rows["numpy vectorized Verlet"] = dict(rate=rate, seconds=sec, R=R, N=N, steps=400)
    rate, sec, nfev = bench_solve_ivp(m[0])
    rows["scipy solve_ivp RK45 rtol=1e-8 (1 chain)"] = dict(
        rate=rate, seconds=sec, R=1, N=N, t_end=32.0, nfev=nfev,
        note="rate counts N * t_end / dt equivalent Verlet particle-steps")

    ceiling = {w: sqrt_ceiling(w) for w in sorted({1, numba.config.NUMBA_NUM_THREADS})}
    flops = mul_add_ceiling()
    sqrt_cpu = sqrt_ceiling(1, clock=time.process_time)
    series = bench_series(m[0])
    lanes = bench_lanes(m)
    front = bench_front(m[0])
    print(f"Chapter 5 impulse, one chain to t = {front['t_end']:g}: whole-chain passes "
          f"{front['whole_chain_cpu_seconds']:.2f} s, front tracking "
          f"{front['front_tracking_cpu_seconds']:.2f} s CPU ({front['speedup']:.2f}x), "
          f"bit-identical {front['identical']}")
    best = max(v["rate"] for k, v in rows.items() if k.startswith("numba"))
    ratios = {k: best / v["rate"] for k, v in rows.items() if not k.startswith("numba")}
    print(f"{'method':45s} {'particle-steps/s':>18s} {'seconds':>9s}")
    for k, v in rows.items():
        print(f"{k:45s} {v['rate']:18.3e} {v['seconds']:9.3f}")
    for k, r in ratios.items():
        print(f"kernel / {k}: {r:,.1f}x")
    for w, c in ceiling.items():
        print(f"sqrt throughput, {w} thread(s): {c:.3e}/s (ceiling: one sqrt per particle-step)")
    print(f"best kernel rate = {best / max(ceiling.values()):.0%} of the sqrt ceiling")
    print(f"mul/add throughput, 1 thread: {flops:.3e} flop/s (CPU time)")
    for k, r in series["rates_cpu_1_thread"].items():
        print(f"one chain, {k:20s}: {r:.3e} particle-steps per CPU second")
    print(f"series vs production after {series['steps']} steps: max rel difference of u "
          f"{series['max_rel_difference_u_end']:.1e}")
    for k, r in lanes["rates_wall_threads"].items():
        print(f"{k:32s}: {r['rate']:.3e} particle-steps/s ({lanes['threads']} threads), "
              f"max rel difference of u {r['max_rel_difference_u_end']:.1e}")
    print(f"sqrt per CPU-second of one core: {sqrt_cpu:.3e} -> {2 * sqrt_cpu:.3e} on 2 idle "
          f"cores, the kernel's ceiling (target {TARGET_RATE:.1e})")
    out = dict(
        benchmark="bench_hertz", R=R, N=N, steps=STEPS, n_sub=N_SUB, dt=DT, v0=V0, xi=XI,
        record=RECORD, results=rows, speedup_vs=ratios, best_kernel_rate=best,
        sqrt_per_second={str(w): c for w, c in ceiling.items()},
        mul_add_flops_per_second_1_thread=flops, series_experiment=series,
        lanes_experiment=lanes, front_tracking=front,
        ceilings=dict(sqrt_2_threads=2 * sqrt_cpu, sqrt_cpu_1_core=sqrt_cpu,
                      note="one square root per particle-step: the kernel cannot exceed the "
                           "sqrt throughput (2 x per CPU-second of one core: an idle 2-core "
                           "machine); the sqrt-free series step is latency-bound"),
        targets=dict(rate=TARGET_RATE, speedup_vs_numpy=20.0),
        passes=bool(best >= TARGET_RATE),
    )
    print(f"wrote {write_result('bench_hertz', out)}")


if __name__ == "__main__":
    main()
