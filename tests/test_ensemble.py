"""Tests of granwave_core.ensemble: per-realization streams and blocked, resumable execution."""

from __future__ import annotations

import os
import time

import numpy as np
import pytest

from granwave_core.ensemble import (
    Run,
    _blas_controls,
    blas_single_thread,
    block_ranges,
    realization_rng,
    run_blocks,
)

try:
    import _toy_blocks as toy
except ImportError:  # tests/ imported as a package
    from tests import _toy_blocks as toy


QUIET = Run(progress=False)


def _same(a: dict, b: dict) -> None:
    assert list(a) == list(b)
    for k in a:
        assert a[k].dtype == b[k].dtype and a[k].shape == b[k].shape, k
        assert a[k].tobytes() == b[k].tobytes(), f"{k} differs bitwise"


# ------------------------------------------------------------------------------------------
# realization_rng


def test_realization_rng_is_the_documented_stream():
    got = realization_rng(7, 3, 2).random(5)
    ref = np.random.default_rng(np.random.SeedSequence(7, spawn_key=(3, 2))).random(5)
    assert np.array_equal(got, ref)


def test_realization_rng_streams_differ_and_repeat():
    a = realization_rng(1, 0).random(4)
    assert np.array_equal(a, realization_rng(1, 0).random(4))
    assert not np.array_equal(a, realization_rng(1, 1).random(4))
    assert not np.array_equal(a, realization_rng(2, 0).random(4))
    b, c = realization_rng(1, 0, 0).random(4), realization_rng(1, 0, 1).random(4)
    assert not np.array_equal(b, c)


@pytest.mark.parametrize("args, match", [((-1, 0), "seed must be an integer >= 0, got -1"),
                                         ((1, -2), "r must be an integer >= 0, got -2"),
                                         ((1.5, 0), "seed must be an integer"),
                                         ((1, 0, -1), "stream must be")])
def test_realization_rng_rejects_bad_input(args, match):
    with pytest.raises(ValueError, match=match):
        realization_rng(*args)


def test_block_ranges():
    assert block_ranges(7, 3) == [range(0, 3), range(3, 6), range(6, 7)]
    assert block_ranges(2, 5) == [range(0, 2)]
    with pytest.raises(ValueError, match="block_size must be an integer >= 1, got 0"):
        block_ranges(5, 0)
    with pytest.raises(ValueError, match="n_realizations must be an integer >= 1, got 0"):
        block_ranges(0, 5)


# ------------------------------------------------------------------------------------------
# run_blocks


def test_serial_matches_direct_computation():
    res = run_blocks(toy.toy_block, 7, block_size=3, run=QUIET, seed=5, n=4)
    assert res["x"].shape == (7, 4)
    assert res["sum"].shape == (3, 4)  # one row per block
    assert res["count"].tolist() == [3, 3, 1]
    direct = np.array([realization_rng(5, r).normal(size=4) for r in range(7)])
    assert np.array_equal(res["x"], direct)


def test_workers_and_restarts_are_bit_identical(tmp_path):
    kw = dict(block_size=4, seed=11, n=6, blas=True)
    serial = run_blocks(toy.toy_block, 10, run=QUIET, **kw)
    parallel = run_blocks(toy.toy_block, 10, run=Run(workers=2, progress=False), **kw)
    _same(serial, parallel)
    ck = tmp_path / "ck"
    first = run_blocks(toy.toy_block, 10,
                       run=Run(workers=2, checkpoint_dir=ck, progress=False), **kw)
    assert sorted(os.listdir(ck)) == ["block-00000.npz", "block-00001.npz", "block-00002.npz"]
    again = run_blocks(toy.toy_block, 10, run=QUIET.replace(checkpoint_dir=ck),
                       **kw)  # all from checkpoints
    _same(serial, first)
    _same(serial, again)
    # a fixed-order reduction is identical too
    assert serial["sum"].sum(axis=0).tobytes() == parallel["sum"].sum(axis=0).tobytes()


def test_block_cost_orders_starts_not_results(tmp_path):
    """``cost`` starts the longest blocks first; the results are those of block order, bit for
    bit, serially and with workers (the marker files record the start order)."""
    kw = dict(block_size=3, seed=11, n=5, blas=True)
    plain = run_blocks(toy.toy_block, 10, run=QUIET, **kw)
    cost = lambda blk: blk.start % 5  # noqa: E731  blocks start at 0, 3, 6, 9: costs 0, 3, 1, 4
    marks = tmp_path / "serial"
    marks.mkdir()
    ordered = run_blocks(toy.toy_block, 10, run=QUIET, cost=cost, marker_dir=str(marks), **kw)
    _same(plain, ordered)
    started = [int(f.name.split("-")[1]) for f in sorted(marks.iterdir(),
                                                          key=lambda f: f.stat().st_mtime_ns)]
    assert started == [9, 3, 6, 0]
    _same(plain, run_blocks(toy.toy_block, 10, run=Run(workers=2, progress=False), cost=cost,
                            **kw))
    with pytest.raises(ValueError, match="finite"):
        run_blocks(toy.toy_block, 10, run=QUIET, cost=lambda blk: float("nan"), **kw)


def test_keyboard_interrupt_keeps_finished_blocks_and_resumes(tmp_path):
    ref = run_blocks(toy.toy_block, 11, block_size=2, run=QUIET, seed=3, n=5)
    marks, ck = tmp_path / "marks", tmp_path / "ck"
    marks.mkdir()
    kw = dict(block_size=2, run=QUIET.replace(checkpoint_dir=ck), seed=3, n=5,
              marker_dir=marks, fail_start=6)  # block 3 = realizations [6, 8)
    with pytest.raises(KeyboardInterrupt):
        run_blocks(toy.toy_block, 11, **kw)
    assert sorted(os.listdir(ck)) == [f"block-{i:05d}.npz" for i in range(3)]  # no partial file
    assert toy.calls(marks) == {0: 1, 2: 1, 4: 1, 6: 1}
    res = run_blocks(toy.toy_block, 11, **kw)
    # blocks 0-2 loaded from checkpoints, block 3 recomputed, the rest computed once
    assert toy.calls(marks) == {0: 1, 2: 1, 4: 1, 6: 2, 8: 1, 10: 1}
    _same(res, ref)


def test_worker_failure_keeps_finished_blocks(tmp_path):
    ref = run_blocks(toy.toy_block, 8, block_size=2, run=QUIET, seed=4, n=3)
    marks, ck = tmp_path / "marks", tmp_path / "ck"
    marks.mkdir()
    kw = dict(block_size=2, run=Run(workers=2, checkpoint_dir=ck, progress=False), seed=4, n=3,
              marker_dir=marks, fail_start=6, fail_with="RuntimeError")
    with pytest.raises(RuntimeError, match="simulated failure"):
        run_blocks(toy.toy_block, 8, **kw)
    saved = sorted(os.listdir(ck))
    assert "block-00003.npz" not in saved and not [f for f in saved if "tmp" in f]
    res = run_blocks(toy.toy_block, 8, **kw)
    counts = toy.calls(marks)
    assert counts[6] == 2  # failed once, then recomputed
    for f in saved:  # blocks saved before the failure were loaded, not recomputed
        assert counts[2 * int(f[6:11])] == 1
    _same(res, ref)


def test_checkpoints_of_another_definition_are_not_reused(tmp_path):
    ck = QUIET.replace(checkpoint_dir=tmp_path / "ck")
    run_blocks(toy.toy_block, 4, block_size=2, run=ck, seed=1, n=3)
    other = run_blocks(toy.toy_block, 4, block_size=2, run=ck, seed=2, n=3)
    _same(other, run_blocks(toy.toy_block, 4, block_size=2, run=QUIET, seed=2, n=3))
    # other block size: same file names, other ranges
    bs = run_blocks(toy.toy_block, 4, block_size=3, run=ck, seed=2, n=3)
    _same(bs, run_blocks(toy.toy_block, 4, block_size=3, run=QUIET, seed=2, n=3))


def test_corrupt_checkpoint_is_recomputed(tmp_path):
    ck = tmp_path / "ck"
    run = QUIET.replace(checkpoint_dir=ck)
    ref = run_blocks(toy.toy_block, 4, block_size=2, run=run, seed=1, n=3)
    (ck / "block-00001.npz").write_bytes(b"not a zip file")
    _same(ref, run_blocks(toy.toy_block, 4, block_size=2, run=run, seed=1, n=3))


def test_bad_block_functions():
    with pytest.raises(ValueError, match="module-level function"):
        run_blocks(lambda realizations: {"a": np.zeros(1)}, 2,
                   run=Run(workers=2, progress=False))
    with pytest.raises(ValueError, match="leading block axis"):
        run_blocks(lambda realizations: {"a": np.float64(1.0)}, 2, run=QUIET)
    with pytest.raises(TypeError, match="must return a dict"):
        run_blocks(lambda realizations: [1], 2, run=QUIET)
    with pytest.raises(ValueError, match="different trailing shapes"):
        run_blocks(lambda realizations: {"a": np.zeros((1, realizations.start + 1))}, 4,
                   block_size=2, run=QUIET)
    with pytest.raises(ValueError, match="returned keys"):
        run_blocks(lambda realizations: {f"a{realizations.start}": np.zeros(1)}, 4,
                   block_size=2, run=QUIET)
    with pytest.raises(ValueError, match="func must be callable"):
        run_blocks(3, 2, run=QUIET)


@pytest.mark.parametrize("kwargs, match", [
    (dict(workers=0), "workers must be an integer >= 1, got 0"),
    (dict(workers=-2), "workers must be an integer >= 1, got -2"),
    (dict(workers=1.5), "workers must be an integer >= 1, got 1.5"),
    (dict(workers=True), "workers must be an integer >= 1, got True"),
    (dict(scheduler=3), "scheduler must be .* got 3"),
    (dict(scheduler=object), "scheduler must be"),
])
def test_run_validates_workers_and_scheduler_up_front(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Run(**kwargs)
    with pytest.raises(ValueError, match=match):
        QUIET.replace(**kwargs)
    assert Run(workers=3).scheduler is None and Run(scheduler="serial", workers=2).workers == 2


def test_run_blocks_refuses_a_non_run(tmp_path):
    for bad in ({"workers": 2}, "serial", 2):
        with pytest.raises(ValueError, match="run must be a granwave_core.ensemble.Run, got"):
            run_blocks(toy.toy_block, 2, run=bad, seed=1, n=1)
    with pytest.raises(TypeError, match="workers"):  # the old loose keywords are gone
        run_blocks(toy.toy_block, 2, workers=2, seed=1, n=1)


def test_run_is_a_frozen_value():
    import dataclasses

    run = Run(workers=2, progress=False)
    with pytest.raises(dataclasses.FrozenInstanceError):
        run.workers = 3
    assert run.replace(progress=True) == Run(workers=2) and run == Run(2, None, None, False)


def test_progress_bar_goes_to_stderr(capsys):
    run_blocks(toy.toy_block, 4, block_size=2, desc="toyprogress", seed=1, n=2)  # Run()
    out, err = capsys.readouterr()
    assert "toyprogress" in err and out == ""
    run_blocks(toy.toy_block, 4, block_size=2, desc="toyprogress", run=QUIET, seed=1, n=2)
    assert "toyprogress" not in capsys.readouterr().err


def test_blas_single_thread_restores_thread_counts():
    before = [g() for _, g in _blas_controls()]
    with blas_single_thread():
        assert all(g() == 1 for _, g in _blas_controls())
    assert [g() for _, g in _blas_controls()][: len(before)] == before


def test_dask_scheduler_is_bit_identical(tmp_path):
    distributed = pytest.importorskip("distributed")
    t0 = time.perf_counter()
    kw = dict(block_size=3, seed=9, n=4, blas=True)
    ref = run_blocks(toy.toy_block, 8, run=QUIET, **kw)
    with distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        got = run_blocks(toy.toy_block, 8, run=Run(scheduler=client, progress=False,
                                                   checkpoint_dir=tmp_path / "ck"), **kw)
        by_address = run_blocks(toy.toy_block, 8, run=Run(
            scheduler=cluster.scheduler_address, progress=False), **kw)
    _same(ref, got)
    _same(ref, by_address)
    assert len(os.listdir(tmp_path / "ck")) == 3
    print(f"dask test took {time.perf_counter() - t0:.1f} s")
