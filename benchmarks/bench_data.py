"""Benchmark: regenerate every dataset of a profile from its seeds, timed per dataset.

Design (issue 15, "whole thesis in 30 minutes on 2 cores"): each registered dataset (or the
NAMEs given) is recomputed into a temporary data root -- the committed files are never touched
-- with ``--workers`` worker processes (default 2), one after the other, and compared with the
committed file of the same profile, variable by variable and coordinate by coordinate:
``identical`` (bit for bit, NaN = NaN), else the largest difference relative to each variable's
largest magnitude (a kernel that changed by rounding shows ~1e-14; the lead then re-commits
those files from a clean tree, since ``granwave verify`` needs fresh provenance). The table of
seconds per dataset, the total and the machine (with its load) go to
``benchmarks/results/bench_data.json`` for the thesis profile only (the performance page shows
it); ``--profile quick`` checks the script and the quick files in a few minutes.

Run from the repository root: ``python benchmarks/bench_data.py [--profile P] [--workers N]
[NAME ...]``. Exit status 1 if a dataset differs from its committed file by more than
``--rtol`` (default 1e-10, the tolerance of ``granwave verify``), 0 otherwise.

``--commit`` (thesis profile, clean git tree only) then replaces each committed file whose
values changed within ``--rtol`` by its regenerated file (``store.atomic_path``: a crash leaves
the old file or the new one, never half of either); bit-identical files are
left alone, so their provenance keeps the run that made them. Commit the replaced files with
``git add data/computed/thesis`` afterwards.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from granwave_core import datasets  # noqa: E402
from granwave_core.benchmarks import machine, write_result  # noqa: E402
from granwave_core.store import CorruptDataError, atomic_path, open_checked  # noqa: E402


def compare(old, new) -> tuple[bool, float, str | None]:
    """(bit-identical?, max relative difference, the variable where it is) over data variables
    and coordinates, each variable's difference relative to its own largest magnitude."""
    names = set(old.data_vars) | set(old.coords)
    if names != set(new.data_vars) | set(new.coords):
        return False, float("inf"), None
    same, worst, where = True, 0.0, None
    for v in sorted(names):
        a, b = old[v].values, new[v].values
        if a.shape != b.shape:
            return False, float("inf"), v
        if np.array_equal(a, b, equal_nan=a.dtype.kind in "fc"):
            continue
        same = False
        if a.dtype.kind not in "fc":
            return False, float("inf"), v
        scale = np.nanmax(np.abs(a)) if np.any(np.isfinite(a)) else 1.0
        with np.errstate(invalid="ignore"):
            rel = float(np.nanmax(np.abs(a - b)) / (scale or 1.0))
        if rel > worst or where is None:
            worst, where = max(worst, rel), v
    return same, worst, where


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*")
    ap.add_argument("--profile", default="thesis")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--rtol", type=float, default=1e-10)
    ap.add_argument("--commit", action="store_true",
                    help="replace committed files that changed within --rtol (clean tree only)")
    args = ap.parse_args()
    if args.commit:
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=ROOT, capture_output=True, text=True).stdout.strip()
        if args.profile != "thesis" or dirty:
            print("error: --commit needs --profile thesis and a clean git tree, found "
                  f"profile {args.profile!r} and {len(dirty.splitlines())} changed file(s)",
                  file=sys.stderr)
            return 2
    names = args.names or [s.name for s in datasets.specs()]
    run = datasets.Run(workers=args.workers, progress=False)
    committed_root = datasets.data_root()
    rows, ok_all = [], True
    load = os.getloadavg()
    at_start = machine()  # the commit and tree the datasets are computed from
    with tempfile.TemporaryDirectory() as tmp:
        total = time.perf_counter()
        for name in names:
            t0 = time.perf_counter()
            new = datasets.get(name, args.profile, run, recompute=True, root=tmp)
            dt = time.perf_counter() - t0
            old_path = datasets.data_path(name, args.profile, committed_root)
            try:  # legacy: files stamped before the checksum covered attributes compare too
                same, rel, var = compare(open_checked(old_path, legacy=True), new)
            except FileNotFoundError:
                same, rel, var = None, None, None
            except CorruptDataError as exc:
                same, rel, var = f"committed file damaged: {exc}", None, None
            within = same in (None, True) or (rel is not None and rel <= args.rtol)
            ok_all &= within
            recommitted = bool(args.commit and within and same is not True)
            if recommitted:
                with atomic_path(old_path) as part:  # the project's one atomic write
                    shutil.copy2(datasets.data_path(name, args.profile, tmp), part)
            rows.append({"dataset": name, "seconds": round(dt, 2), "identical_to_committed": same,
                         "max_rel_difference": rel, "variable": var, "recommitted": recommitted})
            print(f"{name:22s} {dt:8.1f} s   identical to committed: {same}"
                  + ("" if rel is None or same else f" (max rel. difference {rel:.2e} in {var})")
                  + (" -> re-committed" if recommitted else ""), flush=True)
        total = time.perf_counter() - total
    load_end = os.getloadavg()
    print(f"{'all':22s} {total:8.1f} s   ({args.workers} workers, {os.cpu_count()} cores, "
          f"load {load[0]:.1f} at the start)")
    if args.profile == "thesis" and not args.names:
        print("wrote " + str(write_result("bench_data", {
            "profile": args.profile, "workers": args.workers, "total_seconds": round(total, 2),
            "load_average_start": list(load), "load_average_end": list(load_end),
            "datasets": rows, "machine": dict(at_start, load_average=list(load_end))})))
    return 0 if ok_all else 1


if __name__ == "__main__":
    sys.exit(main())
