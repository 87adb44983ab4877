"""Scale-out: a real dataset computed on a dask cluster is bit-identical to the serial build.

The cluster path is the one ``granwave compute --scheduler`` takes: ``datasets.fetch(...,
Run(scheduler=client))`` -> the engine's :func:`granwave_core.ensemble.run_blocks` call with that
``Run`` -> ``client.submit`` per block. The dataset is ``ch2_traces_10000`` at the quick profile
(40 realizations of the Fig 2.6 ensemble in 4 blocks, about a second); only Chapter 2's specs
are collected (``granwave_core.chapters.modules`` is narrowed to ``ch2.data``).
"""

from __future__ import annotations

import importlib
import logging

import numpy as np
import pytest

from granwave_core import chapters, cli, datasets
from granwave_core.ensemble import Run, dask_client, run_blocks

try:
    import _toy_blocks as toy
except ImportError:  # tests/ imported as a package
    from tests import _toy_blocks as toy

distributed = pytest.importorskip("distributed")

NAME = "ch2_traces_10000"
#: attributes that record when and where a file was made, not what it holds (the commit can
#: change between two builds of one test run in a shared working tree)
#: attributes that record when and how long, not what: they differ between two runs (and with
#: them the checksum over all attributes; the data-only checksum must not)
VOLATILE_ATTRS = ("created", "machine", "git_commit", "git_dirty", "compute_seconds", "history",
                  "granwave_sha256")


def _assert_bit_identical(a, b):
    """Every variable, coordinate and attribute (except :data:`VOLATILE_ATTRS`) bit for bit."""
    assert sorted(a.variables) == sorted(b.variables)
    for v in a.variables:
        x, y = a[v].values, b[v].values
        assert x.dtype == y.dtype and x.shape == y.shape, v
        if x.dtype.kind == "O":  # strings
            assert x.tolist() == y.tolist(), f"{v} differs"
        else:
            assert x.tobytes() == y.tobytes(), f"{v} differs"
        assert a[v].attrs == b[v].attrs, v
    keys = set(a.attrs) | set(b.attrs)
    for k in sorted(keys - set(VOLATILE_ATTRS)):
        assert np.array_equal(a.attrs.get(k), b.attrs.get(k)), k


@pytest.fixture(scope="module", autouse=True)
def chapter2_only():
    """The specs of Chapter 2 only (the other chapters are not needed here)."""
    ch2 = importlib.import_module("granwave_core.chapters.ch2.data")
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(chapters, "modules", lambda kind: [ch2] if kind == "data" else [])
        mp.delenv("GRANWAVE_PLUGINS", raising=False)
        yield


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as c:
        yield c


@pytest.fixture
def fresh_log(monkeypatch):
    """Drop the CLI's log handler, so that main() binds a new one to this test's stderr."""
    monkeypatch.setattr(logging.getLogger("granwave"), "handlers", [])


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    root = tmp_path_factory.mktemp("serial")
    return datasets.get(NAME, "quick", Run(progress=False), root=root)


def test_dask_build_is_bit_identical_to_serial(cluster, serial, tmp_path):
    with distributed.Client(cluster) as client:
        ds, action, _ = datasets.fetch(NAME, "quick", Run(scheduler=client, progress=False),
                                       root=tmp_path)
        n_workers = len(client.scheduler_info()["workers"])
    assert action == "computed" and n_workers == 2
    assert ds.attrs["realizations"] == 40 and ds.sizes["block"] == 4
    _assert_bit_identical(ds, serial)
    assert not any(datasets.checkpoint_path(NAME, "quick", tmp_path).parent.glob("*/*.npz"))
    assert datasets.verify(NAME, "quick", root=tmp_path).ok  # the serial fingerprint


def test_two_workers_build_is_bit_identical_to_serial(serial, tmp_path):
    ds = datasets.get(NAME, "quick", Run(workers=2, progress=False), root=tmp_path)
    _assert_bit_identical(ds, serial)


def test_cli_scheduler_address_is_bit_identical(cluster, serial, tmp_path, capsys,
                                                 fresh_log):
    code = cli.main(["--data-root", str(tmp_path), "compute", NAME, "--profile", "quick",
                     "--scheduler", cluster.scheduler_address, "--no-progress"])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert f"{NAME}: computed" in out and cluster.scheduler_address in err
    _assert_bit_identical(datasets.get(NAME, "quick", Run(progress=False), root=tmp_path),
                          serial)


def test_cli_local_cluster_is_bit_identical(serial, tmp_path, capsys, fresh_log):
    code = cli.main(["--data-root", str(tmp_path), "compute", NAME, "--profile", "quick",
                     "--scheduler", "local:2", "--no-progress"])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert "(2 workers)" in err
    _assert_bit_identical(datasets.get(NAME, "quick", Run(progress=False), root=tmp_path),
                          serial)


def test_run_scheduler_reaches_run_blocks(cluster):
    kw = dict(block_size=2, seed=3, n=4)
    ref = run_blocks(toy.toy_block, 6, run=Run(progress=False), **kw)
    with distributed.Client(cluster) as client, distributed.get_task_stream(client) as ts:
        got = run_blocks(toy.toy_block, 6, run=Run(scheduler=client, progress=False), **kw)
        serial = run_blocks(toy.toy_block, 6, run=Run(scheduler="serial", progress=False), **kw)
    ran = [t["key"] for t in ts.data if "granwave-block" in str(t["key"])]
    assert len(ran) == 3  # the three blocks ran on the cluster, and only those of `got`
    for k in ref:
        assert ref[k].tobytes() == got[k].tobytes() == serial[k].tobytes(), k
    with pytest.raises(ValueError, match="scheduler must be .* got 3"):
        Run(scheduler=3)  # refused when the Run is made, not inside a build


@pytest.mark.parametrize("address, match", [
    ("foo", "must be 'tcp://host:port' or 'local:N', got 'foo'"),
    ("tcp:/x", "got 'tcp:/x'"),
    ("local:0", "N >= 1 worker processes, got 'local:0'"),
    ("local:two", "integer N >= 1, got 'local:two'"),
    (3, "must be a str"),
])
def test_dask_client_rejects_malformed_addresses(address, match):
    with pytest.raises(ValueError, match=match):
        with dask_client(address):
            pass


def test_dask_client_unreachable_scheduler():
    with pytest.raises(ValueError, match=r"cannot connect to the dask scheduler at "
                                         r"'tcp://127.0.0.1:9' within 0.5 s"):
        with dask_client("tcp://127.0.0.1:9", timeout=0.5):
            pass
    with pytest.raises(ValueError, match="timeout must be a finite number > 0, got 0"):
        with dask_client("tcp://127.0.0.1:9", timeout=0):
            pass
