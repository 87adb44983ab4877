"""Chapter 4 figures (thesis Figs 4.1-4.7): rotational sound in disordered frictional disks."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from granwave_core.analysis import ch4 as A
from granwave_core.datasets.ch4 import case_name
from granwave_core.figures.ch2 import styled
from granwave_core.figures.style import label_panels


def rho_color(rho: float, rhos=(0.1, 0.2, 0.4, 0.6, 1.0, 2.0)) -> str:
    """One colour per stiffness ratio (frictionless: black)."""
    if rho == 0:
        return "k"
    cmap = plt.get_cmap("viridis")
    lr = np.log(np.asarray(rhos))
    x = (np.log(rho) - lr.min()) / max(lr.max() - lr.min(), 1e-12)
    return cmap(0.9 * float(np.clip(x, 0, 1)))


@styled
def fig4_1(vdos):
    """vDOS g(omega) for several rho (solid) and the frictionless packing (dotted)."""
    fig, ax = plt.subplots(figsize=(6.4, 4), layout="constrained")
    om = vdos["omega"].values
    rhos = [float(r) for r in vdos["rho"].values]
    for rho in rhos:
        g = A.vdos_mean(vdos, case_name(rho))
        if rho == 0:
            ax.plot(om, g, "k:", lw=1.6, label=r"$\rho = 0$ (frictionless)")
        else:
            ax.plot(om, g, color=rho_color(rho), lw=1.2, label=fr"$\rho = {rho:g}$")
    w0, _ = A.cutoff(vdos, case_name(0.0)) if 0.0 in rhos else (np.nan, None)
    wmax, _ = A.cutoff(vdos, case_name(max(rhos)))
    if np.isfinite(w0):
        ax.axvspan(w0, wmax, color="0.85", zorder=0, lw=0)
    ax.annotate(r"$\omega_c$", xy=(wmax, 0.0), xytext=(wmax, 0.12),
                arrowprops=dict(arrowstyle="->"), ha="center")
    if 0.4 in rhos:
        om2, _, _ = A.second_peak(vdos, case_name(0.4))
        main = A.vdos_peak(vdos, case_name(0.4))[0]
        extra = [w for w in om2 if abs(w - main) > 0.2]
        if extra:
            w2 = max(extra)
            y2 = float(np.interp(w2, om, A.vdos_mean(vdos, case_name(0.4))))
            ax.annotate("", xy=(w2, y2), xytext=(w2, y2 + 0.12),
                        arrowprops=dict(arrowstyle="->", color="green"))
    ax.set_xlabel(r"$\omega t_0$")
    ax.set_ylabel(r"$g(\omega)$")
    ax.set_xlim(0, om[-1])
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8, ncol=2)
    ax.set_title(fr"$N$ = {vdos.attrs['n']}, {vdos.attrs['realizations']} configurations, "
                 r"$\phi$ = 0.9")
    return fig


@styled
def fig4_6(modes):
    """Translational K (dotted), rotational Q (solid) energy per eigenvector, and g x 5e-3
    (dashed), rho = 1 and 0.4."""
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), layout="constrained", sharey=True)
    om = modes["omega"].values
    for ax, rho in zip(axes, (1.0, 0.4)):
        sel = modes.sel(case=case_name(rho))
        cnt = sel["count"].sum("realization").values
        with np.errstate(invalid="ignore", divide="ignore"):
            K = sel["K_sum"].sum("realization").values / cnt
            Q = sel["Q_sum"].sum("realization").values / cnt
        g = sel["g_dense"].mean("realization").values
        ax.semilogy(om, K, "b:", lw=1.5, label="K")
        ax.semilogy(om, Q, "r-", lw=1.2, label="Q")
        ax.semilogy(om, 5e-3 * np.where(g > 0, g, np.nan), "k--", lw=1, label=r"$5\times10^{-3} g$")
        ax.set_xlabel(r"$\omega t_0$")
        ax.set_title(fr"$\rho$ = {rho:g}")
        ax.set_xlim(0, om[-1])
    axes[0].set_ylabel("energy per eigenvector")
    axes[0].legend(fontsize=8)
    label_panels(axes)
    return fig


FIGURES = {
    "fig4_1": (fig4_1, ("ch4_vdos",)),
    "fig4_6": (fig4_6, ("ch4_modes",)),
}
