"""One explicit matplotlib style for every figure, so figure regression is reproducible.

Only fonts shipped with matplotlib (DejaVu) are used; no TeX, no system fonts.
"""

from __future__ import annotations

import contextlib
import functools

import matplotlib

STYLE = {
    "figure.dpi": 100,
    "savefig.dpi": 100,
    "font.family": "DejaVu Sans",
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 7,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "lines.linewidth": 1.2,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.prop_cycle": matplotlib.cycler(
        color=["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02", "#a6761d",
               "#666666"]
    ),
    "text.usetex": False,
    "mathtext.fontset": "dejavusans",
    "svg.hashsalt": "granwave",
    "path.simplify": False,
}

#: Width of the book's article column at a 1280 px window (688 px) at the figures' 100 dpi:
#: a figure drawn no wider than this is shown at its own size, never shrunk.
COLUMN_WIDTH_IN = 6.8

#: Disorder values in order: black for the ordered chain, then a colour-blind-safe sequential
#: map (viridis, its pale yellow end left out), so that colour order is disorder order in
#: every figure.
XI_ORDER = (0.0, 0.01, 0.05, 0.1, 0.2, 0.35, 0.5, 0.8, 1.0)


def _sequential(i: int, n: int) -> str:
    from matplotlib import colormaps
    from matplotlib.colors import to_hex

    return to_hex(colormaps["viridis"](0.08 + 0.8 * i / max(n - 1, 1)))


XI_COLORS = {0.0: "#000000", **{x: _sequential(i, len(XI_ORDER) - 1)
                                for i, x in enumerate(XI_ORDER[1:])}}
DIST_STYLES = {"normal": dict(color="#1b9e77", ls="-"), "uniform": dict(color="#7570b3", ls="--"),
               "binary": dict(color="#d95f02", ls=":")}


def xi_color(xi: float) -> str:
    """Colour of a disorder value, the same in every figure (ordered, colour-blind safe)."""
    return XI_COLORS.get(round(float(xi), 3), "#333333")


def ordered_color(value: float, values) -> str:
    """Colour of ``value`` among the ordered ``values`` (e.g. the stiffness ratios rho of
    Chapter 4): the same colour-blind-safe sequential map as :func:`xi_color`."""
    order = sorted(float(v) for v in values)
    return _sequential(order.index(float(value)), len(order))


@contextlib.contextmanager
def style():
    """Context manager applying :data:`STYLE`.

    ``interactive`` is carried out of the context: the notebook (inline) backend switches it on
    when the first figure is drawn, and restoring the old value would stop every later figure
    of a page from being displayed.
    """
    inter = matplotlib.is_interactive()
    try:
        with matplotlib.rc_context(STYLE):
            yield
            inter = matplotlib.is_interactive()
    finally:
        matplotlib.interactive(inter)


def styled(func):
    """Decorator: run a figure function under :func:`style`."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with style():
            return func(*args, **kwargs)

    return wrapper


def label_panels(axes, start="a"):
    """Write (a), (b), ... in the top-left corner of each axis, on a white box so the label
    stays visible on images and dense curves alike."""
    for i, ax in enumerate(getattr(axes, "flat", axes)):
        ax.text(0.02, 0.96, f"({chr(ord(start) + i)})", transform=ax.transAxes, va="top",
                ha="left", fontsize=9, fontweight="bold",
                bbox=dict(facecolor="white", edgecolor="none", alpha=0.85, pad=1.5))
