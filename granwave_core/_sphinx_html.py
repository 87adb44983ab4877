"""Small fixes to the HTML the book's theme stack emits, and the parallel execution of its
notebook pages (a Sphinx extension, book/_config.yml).

- sphinx-thebe 0.3.1 adds its inline configuration script (``const THEBE_JS_URL = ...``) with
  ``app.add_js_file(None, body=...)`` after the HTML builder is initialised; Sphinx 7.4 then lists
  it twice on every page, and the second copy throws "Identifier 'THEBE_JS_URL' has already been
  declared" in the reader's browser. Identical scripts are kept once.

- Every page that is a notebook (MyST Markdown with a kernelspec) is also written, unexecuted,
  as ``notebooks/<page>.ipynb`` beside the HTML, so a reader can download it and run it in any
  Jupyter front end (the "Re-run this chapter" box of each chapter page links to it).

- With ``execute_notebooks: cache`` every notebook page Sphinx is about to read is executed
  first, several at a time (``$GRANWAVE_BOOK_WORKERS`` kernels, default: the CPUs available),
  longest page first, into a jupyter-cache emptied at the start of every build; MyST-NB then
  takes each page's outputs from there. So every page is executed on every build, as with
  ``force``, in a fraction of the time; a failing cell fails the build, naming the page and the
  cell (with ``raise_on_error: false`` MyST-NB executes such a page again and reports it).

tests/test_browser.py (``make test``) opens every page in Chromium and fails on such errors;
tests/test_book_build.py checks that every chapter's notebook is there.
"""

from __future__ import annotations

import os
import time
from pathlib import Path, PurePosixPath


def _dedupe_scripts(app, pagename, templatename, context, doctree):
    scripts = context.get("script_files")
    if not scripts:
        return
    seen, unique = set(), []
    for js in scripts:
        attrs = getattr(js, "attributes", {}) or {}
        key = (getattr(js, "filename", js) or "", tuple(sorted(attrs.items())))
        if key not in seen:
            seen.add(key)
            unique.append(js)
    scripts[:] = unique


def _write_notebooks(app, exception):
    if exception is not None or app.builder.format != "html":
        return
    import jupytext

    out = Path(app.outdir) / "notebooks"
    for docname in sorted(app.env.found_docs):
        src = Path(app.srcdir) / f"{docname}.md"
        if not src.is_file() or "kernelspec:" not in src.read_text(encoding="utf-8")[:800]:
            continue
        target = out / f"{docname}.ipynb"
        target.parent.mkdir(parents=True, exist_ok=True)
        jupytext.write(jupytext.read(src, fmt="md:myst"), target, fmt="ipynb")


def book_workers() -> int:
    """Notebooks executed at once: ``$GRANWAVE_BOOK_WORKERS``, else the CPUs available."""
    env = os.environ.get("GRANWAVE_BOOK_WORKERS")
    if env is None:
        return max(len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                   else os.cpu_count() or 1, 1)
    if not env.isdigit() or int(env) < 1:
        raise ValueError(f"GRANWAVE_BOOK_WORKERS must be an integer >= 1, got {env!r}")
    return int(env)


def execute_pages(pages, config, workers: int) -> dict[str, tuple[float, str | None]]:
    """Execute ``pages`` (``(name, path, notebook)``, each run in its own directory as MyST-NB
    runs it) on ``workers`` kernels at once, in the order given; each notebook gets its outputs
    in place. Returns ``{page: (seconds, None or what failed: the page, code cell and error)}``."""
    from concurrent.futures import ThreadPoolExecutor

    from jupyter_cache.executors.utils import single_nb_execution

    def run(page):
        name, path, nb = page
        start = time.perf_counter()
        try:
            result = single_nb_execution(nb, cwd=str(Path(path).parent.resolve()),
                                         timeout=config.execution_timeout,
                                         allow_errors=config.execution_allow_errors)
            err, tb = result.err, result.exc_string
        except Exception as exc:  # a dead kernel, for instance
            err, tb = exc, f"{type(exc).__name__}: {exc}"
        return (time.perf_counter() - start,
                None if err is None else _failure(name, nb, err, tb))

    with ThreadPoolExecutor(max(int(workers), 1)) as pool:  # the kernels do the work
        return dict(zip((page[0] for page in pages), pool.map(run, pages)))


def _failure(name: str, nb, err, tb: str) -> str:
    """``"<page>: code cell N failed: <error>"`` with the traceback: N is the first code cell
    with an error output, else the first one that did not run (a timeout, a dead kernel)."""
    code = [c for c in nb.cells if c.cell_type == "code"]
    bad = next((i for i, c in enumerate(code)
                if any(o.get("output_type") == "error" for o in c.get("outputs", []))), None)
    if bad is None:
        bad = next((i for i, c in enumerate(code) if not c.get("execution_count")), len(code) - 1)
    what = (f"{getattr(err, 'ename', '')}: {getattr(err, 'evalue', '')}"
            if getattr(err, "ename", None) else f"{type(err).__name__}: {err}")
    head = "\n".join(code[bad].source.splitlines()[:5]) if code else ""
    return f"{name}: code cell {bad + 1} failed: {what}\n--- cell ---\n{head}\n--- error ---\n{tb}"


def _execute_notebooks(app, env, docnames):
    """Before Sphinx reads ``docnames``: execute their notebooks into a fresh jupyter-cache."""
    import shutil

    from jupyter_cache import get_cache
    from jupyter_cache.base import CacheBundleIn
    from myst_nb.core.read import create_nb_reader
    from sphinx.errors import SphinxError
    from sphinx.util import logging

    config = env.mystnb_config
    if config.execution_mode != "cache":
        return
    cache_dir = Path(config.execution_cache_path)
    shutil.rmtree(cache_dir, ignore_errors=True)  # no output of an earlier build survives
    pages = []
    for name in docnames:
        path = Path(env.doc2path(name))
        text = path.read_text(encoding="utf-8")
        reader = create_nb_reader(str(path), env.myst_config, config, text)  # as MyST-NB reads
        excluded = any(PurePosixPath(path.as_posix()).match(p)
                       for p in config.execution_excludepatterns)
        if reader is not None and not excluded:
            pages.append((str(path.relative_to(app.srcdir)), path, reader.read(text)))
    if not pages:
        return
    pages.sort(key=lambda p: -p[1].stat().st_size)  # longest first: the source's size as cost
    workers = book_workers()
    log = logging.getLogger(__name__)
    log.info(f"executing {len(pages)} notebook pages, {workers} at a time")
    start = time.perf_counter()
    outcome = execute_pages(pages, config, workers)
    cache = get_cache(str(cache_dir))
    for name, path, nb in pages:
        seconds, failure = outcome[name]
        log.info(f"{name}: {'failed' if failure else 'executed'} in {seconds:.1f} s")
        if failure is None:
            cache.cache_notebook_bundle(
                CacheBundleIn(nb, str(path), data={"execution_seconds": seconds}),
                check_validity=False, overwrite=True)
    failures = {name: f for name, (_, f) in outcome.items() if f is not None}
    log.info(f"executed {len(pages)} notebook pages in {time.perf_counter() - start:.1f} s")
    if failures and config.execution_raise_on_error:
        raise SphinxError(f"{len(failures)} notebook page(s) failed:\n\n"
                          + "\n\n".join(failures.values()))


def setup(app):
    app.connect("html-page-context", _dedupe_scripts, priority=900)
    app.connect("build-finished", _write_notebooks)
    app.connect("env-before-read-docs", _execute_notebooks)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
