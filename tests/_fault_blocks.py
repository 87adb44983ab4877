"""Toy dataset and driver of the fault-injection tests (``tests/test_faults.py``).

:func:`fault_block` is :func:`_toy_blocks.toy_block` behind a *gate*: with
``$GRANWAVE_FAULT_GATE`` set, a block starting at ``hold_from`` or later leaves
``waiting-<start>`` in that directory and then sleeps until ``<dir>/open`` exists (the tests never
create it: they signal or kill the process while its workers wait there); with
``$GRANWAVE_FAULT_SPIN`` also set, it then spins in one endless C call that holds the GIL
instead (a catastrophic regular expression), as a long numba or LAPACK call would. With
``$GRANWAVE_FAULT_MARKS`` set every call leaves ``call-<start>-<uuid>`` there. Gate and marks are
environment variables, not block arguments, so an interrupted run and its rerun have the same
checkpoint signature.

``SPECS`` holds the dataset ``toy_faults`` for a ``granwave`` subprocess run with
``GRANWAVE_PLUGINS=_fault_blocks`` (``tests/`` on ``PYTHONPATH``). Run as a script, this file is
a tiny driver of :func:`~granwave_core.ensemble.run_blocks` under
:func:`~granwave_core.ensemble.signals_as_interrupt`::

    python tests/_fault_blocks.py CHECKPOINT_DIR WORKERS

which exits 0 when every block is checkpointed, or on SIGINT / SIGTERM prints the one-line
message of :class:`~granwave_core.ensemble.Interrupted` and exits with its code (130 / 143).
"""

from __future__ import annotations

import os
import re
import sys
import time
import uuid
from pathlib import Path

import numpy as np

try:
    import _toy_blocks as toy
except ImportError:  # tests/ imported as a package
    from tests import _toy_blocks as toy

NAME = "toy_faults"
GATE_ENV = "GRANWAVE_FAULT_GATE"
MARK_ENV = "GRANWAVE_FAULT_MARKS"
SPIN_ENV = "GRANWAVE_FAULT_SPIN"
#: 6 blocks of 2; with two workers blocks 0 and 1 finish, blocks 2 and 3 wait at the gate
PARAMS = dict(seed=23, realizations=12, block_size=2, n=5, hold_from=4)


def fault_block(realizations, *, seed, n, hold_from):
    """:func:`_toy_blocks.toy_block` (with its BLAS eigenvalues) behind the gate."""
    start = list(realizations)[0]
    marks = os.environ.get(MARK_ENV)
    if marks:
        Path(marks, f"call-{start:05d}-{uuid.uuid4().hex}").touch()
    gate = os.environ.get(GATE_ENV)
    if gate and start >= hold_from:
        Path(gate, f"waiting-{start}").touch()
        if os.environ.get(SPIN_ENV):  # 2**60 steps without releasing the GIL
            re.match(r"(a|aa)+$", "a" * 90 + "b")
        while not Path(gate, "open").exists():  # never created: the test signals us here
            time.sleep(0.02)
    return toy.toy_block(realizations, seed=seed, n=n, blas=True)


def fault_arguments(p) -> dict:
    return dict(seed=p["seed"], n=p["n"], hold_from=p["hold_from"])


SPEC = toy.toy_spec(name=NAME, chapter=9, description="test-only: faults end cleanly",
                    model_version="faults-1", profiles={"quick": PARAMS},
                    block=fault_block, arguments=fault_arguments)

#: collected by the engine of a ``granwave`` subprocess run with $GRANWAVE_PLUGINS=_fault_blocks
SPECS = [SPEC]


def run(checkpoint_dir, workers: int, progress: bool = False) -> dict[str, np.ndarray]:
    """The ``toy_faults`` ensemble through ``run_blocks`` (what the driver computes)."""
    from granwave_core.ensemble import Run, run_blocks

    p = PARAMS
    return run_blocks(fault_block, p["realizations"], block_size=p["block_size"],
                      run=Run(workers=workers, checkpoint_dir=checkpoint_dir,
                              progress=progress),
                      desc=NAME, **fault_arguments(p))


def main(argv: list[str]) -> int:
    from granwave_core.ensemble import signals_as_interrupt

    ckpt, workers = argv
    with signals_as_interrupt():
        try:
            run(ckpt, int(workers))
        except KeyboardInterrupt as exc:
            print(f"{Path(sys.argv[0]).name}: {exc}", file=sys.stderr)
            return getattr(exc, "exit_code", 130)
    return 0


if __name__ == "__main__":
    import _fault_blocks  # the block function pickled as _fault_blocks.fault_block

    sys.exit(_fault_blocks.main(sys.argv[1:]))
