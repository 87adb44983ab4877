"""Read the committed benchmark results (benchmarks/results/*.json) for the performance page.

Nothing here runs a benchmark: ``make bench`` (benchmarks/bench_*.py) writes the JSON files and
book/performance.md only reads them. A missing file is reported as not yet measured (None).
"""

from __future__ import annotations

import datetime as _dt
import json
import os
from pathlib import Path

__all__ = ["KERNEL_BENCHMARKS", "BASELINES", "results_dir", "load", "kernel_rows",
           "target_rows", "dataset_file_times", "machine", "write_result"]

# benchmark file stem -> what it measures (the page lists every one, measured or not)
KERNEL_BENCHMARKS = {
    "bench_ch2": "Chapter 2 ensemble impulse response (eigen solution + synthesis)",
    "bench_ch3": "Chapter 3 energy evolution of one chain",
    "bench_hertz": "Hertz-chain velocity-Verlet kernel (Chapters 2, 3, 5)",
    "bench_ch4_packing": "Chapter 4 frictional disk packing",
    "bench_ch4_spectral": "Chapter 4 disk-packing spectra",
}
# baselines whose result file does not describe them (see each script's docstring)
BASELINES = {
    "bench_ch2": "dense numpy.linalg.eig of -M^-1 K, synthesis of every particle",
    "bench_ch3": "synthesis of u, v at every particle and sample (O(N^2 T))",
}


def results_dir(root: str | os.PathLike | None = None) -> Path:
    """``benchmarks/results`` of the repository (or under ``root``)."""
    base = Path(root) if root is not None else Path(__file__).resolve().parent.parent
    return base / "benchmarks" / "results"


def machine() -> dict:
    """The machine a benchmark ran on: platform, CPU model and count, load average, the
    versions of Python and the numerical libraries, and the git commit."""
    import platform

    from granwave_core.provenance import git_info, library_versions

    cpu = platform.processor() or "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next((ln.split(":", 1)[1].strip() for ln in f if ln.startswith("model name")),
                       cpu)
    except OSError:
        pass
    commit, dirty = git_info()
    threads = {v: os.environ.get(v) for v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS",
                                              "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")}
    return {"platform": platform.platform(), "cpu_model": cpu, "cpu_count": os.cpu_count(),
            "thread_settings": threads,
            "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
            "python": platform.python_version(), "versions": library_versions(),
            "git_commit": commit, "git_dirty": dirty}


def write_result(name: str, result: dict, root: str | os.PathLike | None = None) -> Path:
    """The shared tail of every ``benchmarks/bench_*.py``: add :func:`machine` (unless the
    result has its own ``"machine"``) and write ``benchmarks/results/<name>.json``
    atomically; returns the path."""
    from granwave_core.store import atomic_path

    out = dict(result)
    out.setdefault("machine", machine())
    path = results_dir(root) / f"{name}.json"
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(out, indent=2) + "\n")
    return path


def load(name: str, root: str | os.PathLike | None = None) -> dict | None:
    """The parsed ``benchmarks/results/<name>.json``, or None if it does not exist yet."""
    path = results_dir(root) / f"{name}.json"
    if not path.is_file():
        return None
    return json.loads(path.read_text())


def _seconds_key(res: dict, words: tuple[str, ...]) -> str | None:
    for key, value in res.items():
        k = key.lower()
        if ("second" in k and any(w in k for w in words)
                and isinstance(value, (int, float))):
            return key
    return None


def _seconds(res: dict, words: tuple[str, ...]) -> float | None:
    key = _seconds_key(res, words)
    return None if key is None else float(res[key])


def kernel_rows(name: str, res: dict | None) -> list[dict]:
    """Rows ``{benchmark, kernel, baseline, ours_s, baseline_s, ratio}`` of one result file.

    ``ratio`` is baseline time / our time as measured in the same run (for rates, our rate /
    the baseline's rate). A missing file gives one row marked "not yet measured".
    """
    what = KERNEL_BENCHMARKS.get(name, name)
    if res is None:
        return [{"benchmark": name, "kernel": what, "baseline": "not yet measured",
                 "ours_s": None, "baseline_s": None, "ratio": None}]
    if name == "bench_hertz":
        results = res["results"]
        best = max((k for k in results if k.startswith("numba")),
                   key=lambda k: results[k]["rate"])
        return [{"benchmark": name, "kernel": f"{best} ({res['R']} chains x N = {res['N']})",
                 "baseline": base, "ours_s": None, "baseline_s": None,
                 "ratio": float(ratio), "note": "ratio of particle-steps per second"}
                for base, ratio in res.get("speedup_vs", {}).items()]
    if name == "bench_ch4_spectral" and "vdos" in res and "vaf" in res:
        return _ch4_spectral_rows(name, res)
    if name == "bench_ch2" and "cases" in res:
        return _ch2_rows(name, res)
    if isinstance(res.get("results"), dict):  # sections of runs, e.g. bench_ch4_packing
        rows = []
        for section, runs in res["results"].items():
            for run in runs if isinstance(runs, list) else [runs]:
                if not isinstance(run, dict):
                    continue
                size = ", ".join(f"{k} = {run[k]}" for k in ("n", "N", "R") if k in run)
                row = _flat_row(name, f"{section} ({size})" if size else section, run)
                row["baseline"] = row["baseline"] if row["baseline_s"] else "(timing only)"
                rows.append(row)
        if rows:
            return rows
    return [_flat_row(name, res.get("benchmark", what), res)]


def _ch2_rows(name: str, res: dict) -> list[dict]:
    """bench_ch2 (issue 15): the ensemble against the previous synthesis (same run, 2 workers,
    scaled to 10000 realizations) and one realization against the dense baseline (CPU)."""
    rows = []
    for case, c in res["cases"].items():
        rows.append({"benchmark": name, "kernel": f"10000-realization ensemble, {case}",
                     "baseline": "previous synthesis (before issue 15)",
                     "ours_s": c["ours_projected_10000_seconds"],
                     "baseline_s": c["previous_projected_10000_seconds"],
                     "ratio": c["speedup_vs_previous"]})
        rows.append({"benchmark": name, "kernel": f"one realization (CPU), {case}",
                     "baseline": BASELINES[name],
                     "ours_s": c["ours_cpu_seconds_per_realization"],
                     "baseline_s": c["baseline_cpu_seconds_per_realization"],
                     "ratio": c["speedup_vs_baseline_cpu"]})
    return rows


def _ch4_spectral_rows(name: str, res: dict) -> list[dict]:
    """KPM vDOS against dense eigvalsh, Chebyshev VAF against Verlet (bench_ch4_spectral)."""
    vdos, vaf = res["vdos"], res["vaf"]
    kpm = next((k for k in vdos["kpm"] if (k.get("n_moments"), k.get("n_vectors")) == (1024, 16)),
               vdos["kpm"][0])
    dense = next((c for c in vdos["per_config"] if c.get("seed") == kpm.get("seed")
                  and c.get("rho") == kpm.get("rho")), vdos["per_config"][0])
    rows = [{"benchmark": name,
             "kernel": f"KPM vDOS ({kpm['n_moments']} moments, {kpm['n_vectors']} vectors, "
                       f"N = {vdos['N']})",
             "baseline": "dense eigvalsh", "ours_s": kpm["seconds"],
             "baseline_s": dense["dense_seconds"], "ratio": kpm.get("speedup")}]
    for dt, run in sorted(vaf.get("verlet", {}).items(), key=lambda kv: float(kv[0])):
        rows.append({"benchmark": name, "kernel": f"Chebyshev VAF (N = {vaf['N']})",
                     "baseline": f"Verlet, dt = {dt}", "ours_s": vaf["chebyshev_seconds"],
                     "baseline_s": run["seconds"], "ratio": run.get("cost_ratio")})
    wv = res.get("waves")
    if wv and "current_projected_seconds" in wv:
        same = all(r.get("identical", True) for r in wv["rhos"])
        rows.append({"benchmark": name,
                     "kernel": f"ch4_waves Chebyshev moments, all {len(wv['rhos'])} rho, "
                               f"N = {wv['N']} (one core, projected)",
                     "baseline": "previous layout (before issue 15)"
                                 + ("; bit-identical" if same else "; RESULTS DIFFER"),
                     "ours_s": wv["current_projected_seconds"],
                     "baseline_s": wv["previous_projected_seconds"], "ratio": wv["speedup"]})
    return rows


def target_rows(results: dict) -> list[dict]:
    """The issue 15 targets: ``{target, goal, measured, current, passes, note}`` per target,
    ``measured`` and ``current`` (the code before issue 15) from the same run of one benchmark
    (``results``: file stem -> parsed JSON or None); a missing file is not yet measured."""
    rows = []
    hz = results.get("bench_hertz")
    if hz:
        rate = hz["best_kernel_rate"]
        series = hz.get("series_experiment", {}).get("rates_cpu_1_thread", {})
        rows.append(dict(
            target="Hertz chain, particle-steps/s (2 cores)", goal=f"{hz['targets']['rate']:.2g}",
            measured=f"{rate:.3g}", current=f"{rate:.3g} (kernel unchanged)",
            passes=bool(rate >= hz["targets"]["rate"]),
            note=((f"ceiling: sqrt throughput {hz['ceilings']['sqrt_2_threads']:.3g}/s on 2 idle "
                   "cores; one chain per CPU-second: " + ", ".join(
                       f"{k} {v:.3g}" for k, v in series.items())) if "ceilings" in hz else "")
            + (f"; fewer particle-steps instead: front tracking takes "
               f"{hz['front_tracking']['speedup']:.2f}x less CPU on Chapter 5's impulse"
               if "front_tracking" in hz else "")))
    ch2 = results.get("bench_ch2")
    if ch2 and "cases" in ch2:
        est = ch2.get("ours_cpu_estimate_seconds")
        rows.append(dict(
            target="Ch. 2 picking ensemble, 10000 realizations (2 workers)",
            goal=f"<= {ch2['target']['seconds']:.0f} s",
            measured=f"{ch2['ours_seconds']:.1f} s wall"
                     + (f"; {est:.1f} s CPU / 2 cores" if est else ""),
            current=f"{ch2['previous_seconds']:.1f} s wall"
                    + (f"; {ch2['previous_cpu_estimate_seconds']:.1f} s CPU / 2 cores"
                       if est else ""),
            passes=bool(ch2["ours_seconds"] <= ch2["target"]["seconds"]),
            note="worst xi; " + ", ".join(
                f"{k}: max rel. difference {c['max_rel_difference_vs_previous']:.1e}"
                for k, c in ch2["cases"].items())))
    sp = results.get("bench_ch4_spectral")
    vd = (sp or {}).get("vdos", {})
    if vd.get("mean") and "target" in vd:
        rhos = [f"rho={r:g}" for r in vd["rhos"]]
        best = [m for m in vd["mean"] if m["passes"]] or vd["mean"]
        m = min(best, key=lambda m: max(m[r]["l1_of_mean"] for r in rhos))
        cur = next((x for x in vd["mean"] if (x["n_moments"], x["n_vectors"]) == (1024, 8)), None)

        def fmt(x):
            return (f"{x['n_moments']} x {x['n_vectors']}: L1 "
                    + "/".join(f"{x[r]['l1_of_mean']:.3f}" for r in rhos)
                    + ", " + "/".join(f"{x[r]['speedup']:.0f}x" for r in rhos))
        rows.append(dict(
            target=f"vDOS, mean of {m['configurations']} packings, rho = "
                   + " and ".join(f"{r:g}" for r in vd["rhos"]),
            goal=f"L1 <= {vd['target']['l1_of_mean']}, >= {vd['target']['speedup']:.0f}x dense",
            measured=fmt(m),
            current=fmt(cur) + " (as ch4_vdos)" if cur else "1024 x 8 (as ch4_vdos) not run",
            passes=bool(m["passes"]), note=""))
    data = results.get("bench_data")
    note = ""
    if data:
        ds = data["datasets"]
        same = sum(d["identical_to_committed"] is True for d in ds)
        moved = [d for d in ds if d["identical_to_committed"] is False]
        worst = max((d["max_rel_difference"] or 0.0 for d in moved), default=0.0)
        note = (f"{same} of {len(ds)} bit-identical to the committed files, {len(moved)} "
                f"differ (largest relative difference {worst:.1e}), "
                f"{sum(bool(d.get('recommitted')) for d in ds)} re-committed")
    prev = results.get("bench_data_previous")
    current = ("75-90 min (issue 15, from the committed files' created stamps; not re-run)")
    if prev:
        current += (f"; the previous run of bench_data.py, at "
                    f"{prev['machine']['git_commit'][:7]}: {prev['total_seconds'] / 60:.1f} min")
    rows.append(dict(target="whole thesis regenerated (bench_data.py, 2 workers)",
                     goal="<= 30 min", measured=(f"{data['total_seconds'] / 60:.1f} min"
                                                 if data else "not yet measured"),
                     current=current,
                     passes=bool(data and data["total_seconds"] <= 1800), note=note))
    return rows


_BASELINE_WORDS = ("baseline", "direct", "naive", "reference", "dense", "scipy", "numpy")


def _flat_row(name: str, kernel: str, res: dict) -> dict:
    base = _seconds(res, _BASELINE_WORDS)
    ours = _seconds(res, ("ours",))
    if ours is None:  # the one seconds entry that is not a baseline
        ours = next((float(v) for k, v in res.items() if "second" in k.lower()
                     and not any(w in k.lower() for w in _BASELINE_WORDS)
                     and isinstance(v, (int, float))), None)
    ratio = next((float(v) for k, v in res.items()
                  if any(w in k.lower() for w in ("speedup", "ratio"))
                  and isinstance(v, (int, float))), None)
    if ratio is None and ours and base:
        ratio = base / ours
    key = _seconds_key(res, _BASELINE_WORDS)
    label = (key or "").lower().replace("seconds", "").strip("_").replace("_", " ")
    if name in BASELINES:
        label = BASELINES[name]
    elif label in ("", "baseline"):
        label = f"see benchmarks/{name}.py"
    return {"benchmark": name, "kernel": kernel, "baseline": res.get("baseline", label),
            "ours_s": ours, "baseline_s": base, "ratio": ratio}


def committed_provenance(name: str, profile: str = "thesis",
                         data_root: str | os.PathLike | None = None) -> dict:
    """``git_commit``, ``git_dirty`` and ``created`` of the committed file of ``name``."""
    from granwave_core import datasets

    ds = datasets.read_checked(datasets.data_path(name, profile, datasets.data_root(data_root)))
    return {k: ds.attrs.get(k) for k in ("git_commit", "git_dirty", "created")}


def dataset_file_times(profile: str = "thesis", data_root: str | os.PathLike | None = None,
                       max_gap_s: float = 1200.0) -> list[dict]:
    """Per-dataset compute-time estimates from the ``created`` stamps of the committed files.

    Datasets of one chapter are computed one after the other by ``granwave compute``, so the
    time between a file's ``created`` stamp and the previous file's of the same chapter
    estimates that dataset's compute time. The first file of a chapter (and one more than
    ``max_gap_s`` after the previous, i.e. from another run) has no estimate (``seconds`` None).
    Exact, per-dataset times are written by benchmarks/bench_data.py (bench_data.json).
    """
    import xarray as xr

    from granwave_core import datasets

    base = datasets.data_root(data_root) / profile
    rows = []
    for path in sorted(base.glob("*/*.nc")):
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            created = ds.attrs.get("created")
        if created:
            rows.append({"chapter": path.parent.name, "dataset": path.stem,
                         "created": _dt.datetime.fromisoformat(created)})
    rows.sort(key=lambda r: (r["chapter"], r["created"]))
    previous: dict[str, _dt.datetime] = {}
    for row in rows:
        before = previous.get(row["chapter"])
        gap = (row["created"] - before).total_seconds() if before else None
        row["seconds"] = gap if gap is not None and gap <= max_gap_s else None
        previous[row["chapter"]] = row["created"]
    return rows
