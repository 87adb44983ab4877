"""Small fixes to the HTML the book's theme stack emits (a Sphinx extension, book/_config.yml).

- sphinx-thebe 0.3.1 adds its inline configuration script (``const THEBE_JS_URL = ...``) with
  ``app.add_js_file(None, body=...)`` after the HTML builder is initialised; Sphinx 7.4 then lists
  it twice on every page, and the second copy throws "Identifier 'THEBE_JS_URL' has already been
  declared" in the reader's browser. Identical scripts are kept once.

tests/test_browser.py (``make test``) opens every page in Chromium and fails on such errors.
"""

from __future__ import annotations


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


def setup(app):
    app.connect("html-page-context", _dedupe_scripts, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
