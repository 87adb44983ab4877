"""How `make book` executes its pages: several notebooks at once (granwave_core._sphinx_html),
and the claims each page reads computed once per build (claims.evaluate(cache=True)).

A failing cell must fail naming the page and the cell; concurrent pages must compute a chapter's
claims once, and the cached claims must be the claims.
"""

from __future__ import annotations

import json
import multiprocessing
import time
import types

import nbformat
import pytest

from granwave_core import claims as C
from granwave_core._sphinx_html import book_workers, execute_pages


def _notebook(*sources):
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(s) for s in sources])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    return nb


@pytest.mark.slow
def test_pages_run_at_once_and_a_failing_cell_names_page_and_cell(tmp_path):
    (tmp_path / "a.md").write_text("")
    good = _notebook("import os, time\nt0 = time.time()", "print(os.getcwd(), t0)")
    bad = _notebook("import time", "x = 1",
                    "raise ValueError('expected a failure')", "print('never')")
    config = types.SimpleNamespace(execution_timeout=60, execution_allow_errors=False)
    outcome = execute_pages([("a.md", tmp_path / "a.md", good),
                             ("errata/b.md", tmp_path / "b.md", bad)], config, workers=2)
    assert outcome["a.md"][1] is None
    failure = outcome["errata/b.md"][1]
    assert failure.startswith("errata/b.md: code cell 3 failed: ValueError: expected a failure")
    assert "raise ValueError('expected a failure')" in failure
    assert not bad.cells[3].get("outputs")  # execution stopped at the failing cell
    cwd, _ = good.cells[1].outputs[0]["text"].split()
    assert cwd == str(tmp_path)  # each page runs in its own directory, as MyST-NB runs it


@pytest.mark.slow
def test_two_pages_overlap(tmp_path):
    """Two pages of 2 s each take well under 4 s with two kernels."""
    nbs = [_notebook("import time\nt0 = time.time(); time.sleep(2); t1 = time.time()",
                     "print(t0, t1)") for _ in range(2)]
    config = types.SimpleNamespace(execution_timeout=60, execution_allow_errors=False)
    outcome = execute_pages([(f"p{i}.md", tmp_path / f"p{i}.md", nb)
                             for i, nb in enumerate(nbs)], config, workers=2)
    assert [f for _, f in outcome.values()] == [None, None]
    (a0, a1), (b0, b1) = ([float(x) for x in nb.cells[1].outputs[0]["text"].split()]
                          for nb in nbs)
    assert a0 < b1 and b0 < a1, "the two pages did not run at the same time"


def test_book_workers(monkeypatch):
    monkeypatch.setenv("GRANWAVE_BOOK_WORKERS", "3")
    assert book_workers() == 3
    monkeypatch.delenv("GRANWAVE_BOOK_WORKERS")
    assert book_workers() >= 1
    monkeypatch.setenv("GRANWAVE_BOOK_WORKERS", "0")
    with pytest.raises(ValueError, match="GRANWAVE_BOOK_WORKERS must be an integer >= 1"):
        book_workers()


def _compute_once(path, log, delay):
    def compute():
        with open(log, "a") as f:
            f.write("computed\n")
        time.sleep(delay)
        return [1, 2, 3]
    return C._cached(path, compute)


def test_concurrent_processes_compute_a_cached_result_once(tmp_path):
    path, log = tmp_path / ".cache" / "claims-x.pkl", tmp_path / "log"
    ctx = multiprocessing.get_context("fork")
    with ctx.Pool(3) as pool:
        out = pool.starmap(_compute_once, [(path, log, 1.0)] * 3)
    assert out == [[1, 2, 3]] * 3
    assert log.read_text() == "computed\n"
    assert _compute_once(path, log, 0.0) == [1, 2, 3] and log.read_text() == "computed\n"
    path.write_bytes(b"not a pickle")  # an unreadable cache is recomputed
    assert _compute_once(path, log, 0.0) == [1, 2, 3] and log.read_text().count("computed") == 2


def _fake_chapter(n, calls):
    def claims(get):
        calls.append(n)
        return [C.ClaimResult(id=f"ch{n}.c{i}", chapter=n, source="Eq 1", description="d",
                              thesis=1.0, ours=1.0 + i, uncertainty=0.1, tolerance=0.3,
                              status="disagrees") for i in range(2)]
    return types.SimpleNamespace(CHAPTER=n, claims=claims)


def test_cached_claims_equal_the_claims(tmp_path, monkeypatch):
    from granwave_core import chapters

    calls: list[int] = []
    mods = [_fake_chapter(2, calls), _fake_chapter(3, calls)]
    monkeypatch.setattr(chapters, "modules", lambda kind: mods)

    def records(results):
        return json.dumps(C.to_records(results, digits=None))

    direct = C.evaluate("quick", root=tmp_path)
    assert calls == [2, 3]
    assert records(C.evaluate("quick", [3], root=tmp_path, cache=True)) == \
        records([r for r in direct if r.chapter == 3])
    assert records(C.evaluate("quick", root=tmp_path, cache=True)) == records(direct)
    assert records(C.evaluate("quick", [2], root=tmp_path, cache=True)) == \
        records([r for r in direct if r.chapter == 2])
    assert calls == [2, 3, 3, 2], "each chapter computed once through the cache"
    assert records(C.evaluate("quick", root=tmp_path, cache=True)) == records(direct)
    assert calls == [2, 3, 3, 2]
