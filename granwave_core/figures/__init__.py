"""Thesis figures: one function per figure, Dataset(s) -> matplotlib Figure.

``FIGURES`` maps a figure id ("fig2_5") to ``(function, dataset names)``; :func:`render` loads
the datasets of a profile and calls the function, so tests and the book share one path.
"""

from __future__ import annotations

import importlib

from granwave_core.datasets import chapter_modules

FIGURES = {}
for _mod in chapter_modules(__name__):
    FIGURES.update(importlib.import_module(f"{__name__}.{_mod}").FIGURES)


def render(fig_id: str, profile: str | None = None, **kwargs):
    """Load the datasets ``fig_id`` needs (``profile`` or GRANWAVE_PROFILE) and draw it."""
    from granwave_core import datasets

    if fig_id not in FIGURES:
        raise ValueError(f"figure must be one of {sorted(FIGURES)}, got {fig_id!r}")
    func, names = FIGURES[fig_id]
    profile = profile or datasets.default_profile()
    return func(*(datasets.get(n, profile, **kwargs) for n in names))
