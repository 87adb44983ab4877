"""Stand-in for thesis Figs 5.17-5.18 (photoelastic chains): a SIMULATION, not the experiment.

The measured force traces are not public; this figure shows the thesis's 1D Hertz model of the
same two arrangements (dataset ``ch5_photo_sim``) and says so in its title.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import matplotlib.ticker as mticker
import numpy as np

from granwave_core.figures.ch2 import styled
from granwave_core.figures.style import label_panels

CHAIN_STYLE = {"mono": dict(color="#1b9e77", marker="o", label="monodisperse"),
               "bi": dict(color="#d95f02", marker="s", label="alternating big / small")}
TITLE = "simulation (1D Hertz chain), not the photoelastic experiment"


def _stack(ax, sim, chain, t_max):
    """Force at every contact, offset by contact number (contact c = far side of particle c)."""
    s = sim.sel(chain=chain)
    t = sim["time"].values
    keep = t <= t_max
    scale = 1.2 * float(np.abs(s["force"].sel(contact=slice(1, None))).max())
    n = sim.sizes["particle"]
    cmap = plt.get_cmap("viridis")
    for p in range(1, n + 1):
        f = s["force"].sel(contact=p).values[keep] / scale
        ax.plot(t[keep], p + f, color=cmap((p - 1) / max(n - 1, 1)), lw=0.9)
        ax.plot(float(s["peak_time"].sel(particle=p)),
                p + float(s["peak"].sel(particle=p)) / scale, "k.", ms=4)
    ax.set_xlim(0, t_max)
    ax.set_ylim(0.2, n + 1.0)
    ax.set_yticks(range(1, n + 1, 1 if n <= 12 else 2))
    ax.set_xlabel("t")
    ax.set_ylabel("particle p: force on its contact (p, p+1)")
    ax.set_title(f"{CHAIN_STYLE[chain]['label']}: $F_c - 1$ (offset p, {scale:.3g} per unit);"
                 "\n• first-lobe peak", fontsize=8)


@styled
def fig5_17_18_sim(sim, t_max: float = 24.0):
    """(a, b) simulated contact forces of the mono and alternating chains; (c) peak force vs p
    with the exponential fits. Thesis counterparts: Figs 5.17 and 5.18 (experiment)."""
    fig, axes = plt.subplots(1, 3, figsize=(11, 4.2), layout="constrained")
    for ax, chain in zip(axes[:2], ("mono", "bi")):
        _stack(ax, sim, chain, t_max)
    ax = axes[2]
    p = sim["particle"].values
    pmax = int(sim.attrs["claim_pmax"])
    fit_p = p[p <= pmax]
    for chain, st in CHAIN_STYLE.items():
        s = sim.sel(chain=chain)
        pk = s["peak"].values
        used = p <= pmax
        ax.semilogy(p[used], pk[used], ls="none", marker=st["marker"], color=st["color"], ms=5,
                    label=st["label"])
        ax.semilogy(p[~used], pk[~used], ls="none", marker=st["marker"], mfc="none",
                    color=st["color"], ms=5)
        ax.semilogy(p, s["peak_long"].values, ls="none", marker="x", color=st["color"], ms=4,
                    alpha=0.7)
        fr = s.sel(pmax=pmax)
        a, b, se = float(fr["fit_a"]), float(fr["fit_b"]), float(fr["fit_b_se"])
        ax.semilogy(fit_p, a * np.exp(-b * fit_p), color=st["color"], lw=1.1,
                    label=f"fit: a = {a:.4f}, b = {b:.3f} ± {se:.3f}")
    ax.plot([], [], "kx", ms=4, label=f"same chain continued to {sim.attrs['n_long']} "
            "particles (no wall reflection)")
    ax.plot([], [], "ko", mfc="none", ms=5, label=f"p > {pmax}: not fitted (wall contact)")
    ax.set_xlabel("particle p")
    ax.set_ylabel(r"first-lobe peak of $F_c - 1$, contact (p, p+1)")
    ax.set_xticks(p)
    ax.yaxis.set_major_locator(mticker.LogLocator(subs=(1.0, 2.0, 3.0, 5.0)))
    ax.yaxis.set_major_formatter(mticker.FormatStrFormatter("%.3g"))
    ax.yaxis.set_minor_formatter(mticker.NullFormatter())
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi * 1.25)
    ax.set_title(f"peak force, fit $a\\,e^{{-bp}}$ over p = 1..{pmax}", fontsize=8)
    ax.legend(loc="upper right", fontsize=6)
    label_panels(axes)
    fig.suptitle(TITLE, fontsize=10, fontweight="bold")
    return fig


FIGURES = {"fig5_17_18_sim": (fig5_17_18_sim, ("ch5_photo_sim",))}
