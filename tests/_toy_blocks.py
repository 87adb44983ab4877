"""Toy block functions and dataset builders for the framework tests (module level: picklable),
and the file-damage helper of the corruption tests."""

from __future__ import annotations

import os
import uuid
from pathlib import Path

import numpy as np
import xarray as xr

from granwave_core.ensemble import realization_rng, run_blocks

#: builder calls in this process (tests reset it)
BUILD_CALLS: list[dict] = []


def toy_block(realizations, *, seed, n, marker_dir=None, fail_start=None,
              fail_with="KeyboardInterrupt", blas=False):
    """Per-realization normal vectors plus a per-block sum.

    ``marker_dir``: every call leaves a file ``call-<start>-<uuid>`` there. ``fail_start``: the
    first call of the block starting there raises ``fail_with`` (a marker file remembers it).
    ``blas``: also return eigenvalues of a random symmetric matrix (LAPACK / BLAS).
    """
    realizations = list(realizations)
    start = realizations[0]
    if marker_dir is not None:
        Path(marker_dir, f"call-{start:05d}-{uuid.uuid4().hex}").touch()
        flag = Path(marker_dir, f"failed-{start}")
        if fail_start == start and not flag.exists():
            flag.touch()
            raise {"KeyboardInterrupt": KeyboardInterrupt, "RuntimeError": RuntimeError}[
                fail_with](f"simulated failure in block starting at {start}")
    x = np.empty((len(realizations), n))
    ev = np.empty((len(realizations), 24))
    for i, r in enumerate(realizations):
        rng = realization_rng(seed, r)
        x[i] = rng.normal(size=n)
        if blas:
            a = rng.normal(size=(24, 24))
            ev[i] = np.linalg.eigvalsh(a @ a.T + np.eye(24))
    out = {"x": x, "sum": x.sum(axis=0, keepdims=True), "count": np.array([len(realizations)])}
    if blas:
        out["ev"] = ev
    return out


def calls(marker_dir) -> dict[int, int]:
    """Number of calls per block start recorded in ``marker_dir``."""
    out: dict[int, int] = {}
    for f in os.listdir(marker_dir):
        if f.startswith("call-"):
            s = int(f.split("-")[1])
            out[s] = out.get(s, 0) + 1
    return out


def toy_build(params, *, workers, checkpoint_dir, progress):
    """Builder of a toy dataset: ensemble mean, and fingerprints of every realization."""
    BUILD_CALLS.append(dict(params))
    res = run_blocks(toy_block, params["realizations"], block_size=params["block_size"],
                     workers=workers, checkpoint_dir=checkpoint_dir, progress=progress,
                     seed=params["seed"], n=params["n"], marker_dir=params.get("marker_dir"),
                     fail_start=params.get("fail_start"))
    r = params["realizations"]
    return xr.Dataset(
        {"mean": (("k",), res["sum"].sum(axis=0) / res["count"].sum()),
         "total": ((), float(res["count"].sum())),
         "fp_first": (("realization",), res["x"][:, 0]),
         "fp_x": (("realization", "k"), res["x"])},
        coords={"realization": np.arange(r), "k": np.arange(params["n"]) + 1},
        attrs={"realizations": int(r), "note": "toy", "flag": True},
    )


def toy_fingerprint(params, realizations):
    """The fp_ variables of :func:`toy_build`, for the given realizations only."""
    res = toy_block(realizations, seed=params["seed"], n=params["n"])
    # one key with the prefix, one without: both spellings are accepted
    return {"fp_first": res["x"][:, 0], "x": res["x"]}


def toy_build_plain(params, *, workers, checkpoint_dir, progress):
    """Builder without fingerprints or realizations."""
    BUILD_CALLS.append(dict(params))
    return xr.Dataset({"y": (("i",), np.arange(params["n"], dtype=float) * params["scale"])})


def toy_build_mutating(params, *, workers, checkpoint_dir, progress):
    """A careless builder that empties its params dict."""
    ds = toy_build(params, workers=workers, checkpoint_dir=checkpoint_dir, progress=progress)
    params.clear()
    return ds


def flip_in_chunk(path, var: str) -> None:
    """Invert two bytes in the middle of the first HDF5 chunk of ``var`` (a silent bit rot that
    only a checksum can detect)."""
    import h5py

    with h5py.File(path) as f:
        info = f[var].id.get_chunk_info(0)
    with open(path, "r+b") as fh:
        fh.seek(info.byte_offset + info.size // 2)
        b = fh.read(2)
        fh.seek(info.byte_offset + info.size // 2)
        fh.write(bytes(x ^ 0xFF for x in b))
