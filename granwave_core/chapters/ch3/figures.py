"""Chapter 3 figures (thesis Figs 3.2-3.18; Fig 3.1 is a schematic). Dataset -> Figure.

Every figure is drawn for the book's article column (``style.COLUMN_WIDTH_IN``): legends sit
outside the data, ensemble curves carry a band of one jackknife SE where the dataset stores
replicates, and the thesis's own numbers (read from ``data/thesis`` through
:mod:`granwave_core.thesis_data`) are drawn grey and labelled "thesis".
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter

from granwave_core.chapters.ch3 import analysis as A
from granwave_core.chapters.ch3.data import Q_MODES
from granwave_core.stats import jackknife_se
from granwave_core.style import COLUMN_WIDTH_IN, label_panels, ordered_color, styled, xi_color
from granwave_core.thesis_data import load_json

W = COLUMN_WIDTH_IN
THESIS_GREY = "0.45"


def _xi_label(xi):
    return rf"$\xi$ = {float(xi):g}"


def _thesis(cid):
    """The thesis's value of claim ``cid`` (data/thesis/ch3_claims.json)."""
    for c in load_json("ch3_claims.json")["claims"]:
        if c["id"] == cid:
            return c["value"]
    raise KeyError(cid)


def _positive(y):
    """``y`` with non-positive values masked (a gap on a log axis, not a spike to the floor)."""
    y = np.asarray(y, float)
    return np.ma.masked_less_equal(y, 0.0)


def _band(ax, x, y, se, color):
    """One-SE band (alpha 0.25); on a log axis only where the lower edge stays positive."""
    lo, hi = y - se, y + se
    ok = np.isfinite(lo) & np.isfinite(hi)
    if ax.get_yscale() == "log":
        ok &= (lo > 0)
    ax.fill_between(x, np.where(ok, lo, np.nan), np.where(ok, hi, np.nan), color=color,
                    alpha=0.25, lw=0)


def _snapshots(ax, imp, xi):
    x = list(imp["xi"].values).index(xi)
    p = imp["particle"].values
    cmap = plt.get_cmap("viridis")
    ns = imp.sizes["snap"]
    ax.set_yscale("log")
    for s in range(ns):
        c = cmap(0.9 * s / max(ns - 1, 1))
        y = imp["te_mean"].values[x, s]
        _band(ax, p, y, jackknife_se(imp["te_jk"].values[:, x, s]), c)
        ax.plot(p, _positive(y), lw=0.8, color=c, label=f"t = {imp['snap'].values[s]:.0f}")
    ax.set_xlabel("particle p")
    ax.set_title(_xi_label(xi))
    ax.set_ylim(1e-13, None)


def _snapshot_pair(impulse, xis):
    fig, axes = plt.subplots(1, 2, figsize=(W, 3.2), layout="constrained", sharey=True)
    for ax, xi in zip(axes, xis):
        _snapshots(ax, impulse, xi)
    axes[0].set_ylabel(r"$\langle TE_p \rangle$")
    h, lab = axes[0].get_legend_handles_labels()
    fig.legend(h, lab, loc="outside lower center", ncol=len(lab), fontsize=7, handlelength=1.2,
               columnspacing=0.8)
    label_panels(axes)
    return fig


@styled
def fig3_2(impulse):
    """<TE_p> vs p at several times, xi = 0 (a) and 0.05 (b)."""
    return _snapshot_pair(impulse, (0.0, 0.05))


@styled
def fig3_3(impulse):
    """<TE_p> vs p at several times, xi = 0.1 (a) and 0.35 (b)."""
    return _snapshot_pair(impulse, (0.1, 0.35))


@styled
def fig3_4(impulse):
    """log-log <TE_p> at t ~ 875 for p <= 800 with power-law fits."""
    fig, ax = plt.subplots(figsize=(W, 3.2), layout="constrained")
    s = int(np.argmin(np.abs(impulse["snap_target"].values - 875.0)))
    fits = A.decay_exponents(impulse)
    groups = A.log_bins(impulse.sizes["particle"])
    for xi, (a, se, _) in fits.items():
        te = impulse.sel(xi=xi)["te_mean"].values[s]
        x, y = A._binned_profile(te, groups)
        ok = y > 0
        c = np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)
        ax.loglog(x[ok], y[ok], "o", ms=3, color=xi_color(xi))
        ax.loglog(x, np.exp(np.polyval(c, np.log(x))), color=xi_color(xi),
                  label=rf"{_xi_label(xi)}: $p^{{-{a:.2f} \pm {se:.2f}}}$")
    ax.set_xlabel("particle p")
    ax.set_ylabel(r"$\langle TE_p \rangle$ at t ≈ 875")
    ax.legend(loc="upper left", bbox_to_anchor=(1, 1), title="group means, fit")
    return fig


def _xi_ticks(ax, ticks):
    ax.xaxis.set_major_locator(FixedLocator(ticks))
    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.xaxis.set_minor_formatter(NullFormatter())


@styled
def fig3_5(impulse, residual):
    """(a) <TE_1(t)> of the source; (b) residual TE_1 at t ~ 500 vs xi with the power-law fit."""
    fig, axes = plt.subplots(1, 2, figsize=(W, 3.0), layout="constrained")
    t = impulse["time"].values
    ax = axes[0]
    ax.set_xscale("log")
    ax.set_yscale("log")
    for x, xi in enumerate(impulse["xi"].values):
        y = impulse["te1_mean"].values[x, 1:]
        _band(ax, t[1:], y, jackknife_se(impulse["te1_jk"].values[:, x, 1:]), xi_color(xi))
        ax.plot(t[1:], _positive(y), lw=0.7, color=xi_color(xi), label=_xi_label(xi))
    ax.set_xlabel("t")
    ax.set_ylabel(r"$\langle TE_1(t) \rangle$")
    ax.set_ylim(1e-10, None)
    ax.legend(loc="lower left")
    g, se, xi, m, s = A.residual_exponent(residual)
    ax = axes[1]
    ax.errorbar(xi, m, yerr=s, fmt="o", ms=3, color="k", label="ours")
    c = np.polyfit(np.log(xi), np.log(m), 1)
    ax.loglog(xi, np.exp(np.polyval(c, np.log(xi))), color="#d95f02",
              label=rf"fit $\xi^{{{g:.2f} \pm {se:.2f}}}$")
    gt = float(_thesis("ch3.residual_exponent"))
    ax.loglog(xi, m[-2] * (xi / xi[-2]) ** gt, ls="--", color=THESIS_GREY,
              label=rf"$\xi^{{{gt:g}}}$ (thesis)")
    _xi_ticks(ax, [t_ for t_ in (0.02, 0.05, 0.1, 0.2, 0.5, 1.0)
                   if xi.min() * 0.8 <= t_ <= xi.max() * 1.25])
    ax.set_xlabel(r"$\xi$")
    ax.set_ylabel(r"$\langle TE_1 \rangle$, 475 ≤ t ≤ 525")
    ax.legend(loc="lower right")
    label_panels(axes)
    return fig


def _xi_curves(ax, impulse, mean, jk, sel, **kw):
    t = impulse["time_r"].values[sel]
    for x, xi in enumerate(impulse["xi"].values):
        y = impulse[mean].values[x, sel]
        _band(ax, t, y, jackknife_se(impulse[jk].values[:, x, sel]), xi_color(xi))
        ax.plot(t, y, color=xi_color(xi), label=_xi_label(xi), **kw)


@styled
def fig3_6(impulse):
    """<R(t)> (a) and its early times (b, the thesis's inset)."""
    fig, axes = plt.subplots(1, 2, figsize=(W, 3.0), layout="constrained",
                             width_ratios=(1.5, 1))
    t = impulse["time_r"].values
    _xi_curves(axes[0], impulse, "R_mean", "R_jk", slice(None))
    axes[0].axvline(A.front_arrival_ordered(), color="0.6", ls=":", lw=0.8,
                    label="ordered front\nat the far wall")
    _xi_curves(axes[1], impulse, "R_mean", "R_jk", t <= 8)
    axes[1].set_title("early times (inset of the thesis)", fontsize=8)
    for ax in axes:
        ax.set_xlabel("t")
    axes[0].set_ylabel(r"$\langle R(t) \rangle$")
    axes[1].legend(*axes[0].get_legend_handles_labels(), loc="upper left",
                   bbox_to_anchor=(1, 1))
    label_panels(axes)
    return fig


@styled
def fig3_7(impulse):
    """<r^2(t)> log-log with t^2 and t guides."""
    fig, ax = plt.subplots(figsize=(W, 3.2), layout="constrained")
    t = impulse["time_r"].values
    sel = t > 0
    ax.set_xscale("log")
    ax.set_yscale("log")
    _xi_curves(ax, impulse, "r2_mean", "r2_jk", sel)
    ax.plot(t[sel], 0.3 * t[sel] ** 2, ls=":", color="0.5", label=r"$t^2$ (guide)")
    ax.plot(t[sel], 30 * t[sel], ls="--", color="0.5", label=r"$t$ (guide)")
    ax.axvline(A.front_arrival_ordered(), color="0.6", ls=":", lw=0.8,
               label="ordered front\nat the far wall")
    ax.set_xlabel("t")
    ax.set_ylabel(r"$\langle r^2(t) \rangle$")
    ax.legend(loc="upper left", bbox_to_anchor=(1, 1))
    return fig


def _centre_groups(src, n, w=8):
    """Index groups of ``w`` particles at equal distance left and right of the source index,
    with the source alone in the middle."""
    left = [np.arange(max(i - w, 0), i) for i in range(src, 0, -w)][::-1]
    right = [np.arange(i, min(i + w, n)) for i in range(src + 1, n, w)]
    return left + [np.array([src])] + right


@styled
def fig3_8(centre, w=8):
    """Centre excitation: <TE_p> at t ~ 750 (8-particle group means), xi = 0.1 (a), 0.35 (b)."""
    fig, axes = plt.subplots(1, 2, figsize=(W, 2.9), layout="constrained", sharey=True)
    s = int(np.argmin(np.abs(centre["snap"].values - 750.0)))
    p = centre["particle"].values
    src = int(np.argmin(np.abs(p - centre.attrs["source_particle"])))
    groups = _centre_groups(src, len(p), w)
    pc = np.array([p[g].mean() for g in groups])
    top = 0.0
    for x, (ax, xi) in enumerate(zip(axes, centre["xi"].values)):
        te = centre["te_mean"].values[x, s]
        jk = centre["te_jk"].values[:, x, s]
        y = np.array([te[g].mean() for g in groups])
        se = jackknife_se(np.stack([jk[:, g].mean(axis=1) for g in groups], axis=1))
        ax.set_yscale("log")
        _band(ax, pc, y, se, xi_color(xi))
        ax.plot(pc, _positive(y), lw=0.9, color=xi_color(xi))
        ax.axvline(centre.attrs["source_particle"], color="0.5", ls=":", lw=0.8)
        ax.set_title(f"{_xi_label(xi)}, t = {centre['snap'].values[s]:.1f}")
        ax.set_xlabel("particle p")
        # limits from the chain and the visible signal, not autoscaled from every TE > 0:
        # beyond the front TE is super-exponentially small (rounding noise, or exactly 0 by
        # the Chebyshev method), which would move both axes
        ax.set_xlim(pc[0] - 0.05 * (pc[-1] - pc[0]), pc[-1] + 0.05 * (pc[-1] - pc[0]))
        top = max(top, float(np.nanmax(y)))
    axes[0].set_ylim(1e-13, 3.0 * top)
    axes[0].set_ylabel(rf"$\langle TE_p \rangle$, mean of {w} particles")
    label_panels(axes)
    return fig


def _image(ax, z, extent, label, cmap="viridis", vmin=None, vmax=None):
    im = ax.imshow(np.asarray(z, float), aspect="auto", origin="lower", extent=extent,
                   cmap=cmap, vmin=vmin, vmax=vmax, interpolation="nearest")
    plt.colorbar(im, ax=ax, label=label)


@styled
def fig3_9(single):
    """Standing wave mode 1: u_p(t), xi = 0 (a) and 0.35 (b)."""
    fig, axes = plt.subplots(1, 2, figsize=(W, 2.9), layout="constrained")
    t = single["time"].values
    for ax, xi in zip(axes, single["xi"].values):
        u = single.sel(xi=xi)["u"].values.T
        lim = float(np.nanmax(np.abs(u)))
        _image(ax, u, [1, 256, t[0], t[-1]], "u", cmap="RdBu_r", vmin=-lim, vmax=lim)
        ax.set_xlabel("particle p")
        ax.set_ylabel("t")
        ax.set_title(_xi_label(xi))
    label_panels(axes)
    return fig


@styled
def fig3_10(single):
    """Standing wave mode 1: TE_p(t) on a linear colour scale, xi = 0 (a) and 0.35 (b);
    lightest particles marked."""
    fig, axes = plt.subplots(1, 2, figsize=(W, 2.9), layout="constrained")
    t = single["time"].values
    for ax, xi in zip(axes, single["xi"].values):
        te = single.sel(xi=xi)["te"].values.T
        _image(ax, te * 1e8, [1, 256, t[0], t[-1]], r"TE$_p$ / 10$^{-8}$", vmin=0.0,
               vmax=float(np.nanmax(te)) * 1e8)
        ax.set_xlabel("particle p")
        ax.set_ylabel("t")
        ax.set_title(_xi_label(xi))
    light = np.argsort(single["masses"].values)[:3] + 1
    for q in light:
        axes[1].axvline(q, color="w", ls=":", lw=0.8)
    label_panels(axes)
    return fig


#: time windows over which Fig 3.11's TE^(k) is averaged
SPEC_WINDOWS = ((0.0, 2.0), (8.0, 16.0), (48.0, 64.0))


@styled
def fig3_11(single):
    """TE^(k), xi = 0.35, modes 85 (a) and 38 (b): time averages over three windows, as lines."""
    fig, axes = plt.subplots(1, 2, figsize=(W, 3.0), layout="constrained", sharey=True)
    ts = single["time_spec"].values
    k = single["k"].values
    cmap = plt.get_cmap("viridis")
    for ax, mode in zip(axes, single["spec_mode"].values):
        z = single.sel(spec_mode=mode)["tek"].values
        ax.set_yscale("log")
        for j, (lo, hi) in enumerate(SPEC_WINDOWS):
            sel = (ts >= lo) & (ts <= hi)
            ax.plot(k, _positive(z[:, sel].mean(axis=1)), lw=0.9,
                    color=cmap(0.9 * j / (len(SPEC_WINDOWS) - 1)),
                    label=f"{lo:g} ≤ t ≤ {hi:g}")
        kin = 2 * np.pi * mode / 257
        ax.axvline(kin, color="0.5", ls=":", lw=0.8, label=r"$k_{ins}$")
        ax.set_xlabel("k")
        ax.set_title(f"mode {int(mode)}, k = {kin:.4f}")
    axes[0].set_ylabel(r"$TE^{(k)}$, time average")
    axes[1].legend(loc="upper left", bbox_to_anchor=(1, 1))
    label_panels(axes)
    return fig


@styled
def fig3_12(single, standing):
    """ê^(22)(t) of mode 85: one realization (a) and the ensemble mean (b)."""
    fig, axes = plt.subplots(1, 2, figsize=(W, 2.8), layout="constrained", sharey=True)
    axes[0].plot(single["time_spec"], single.sel(spec_mode=85)["e_hat"].sel(bin=22), color="k")
    i = list(standing["mode"].values).index(85)
    f = list(standing["featured"].values).index(85)
    tf = standing["time_fine"].values
    _band(axes[1], tf, standing["e_fine"].values[i, 21],
          jackknife_se(standing["e_fine_jk_featured"].values[:, f, 21]), "k")
    axes[1].plot(standing["time_long"], standing["e_long"].values[i, 21], color="k")
    titles = ("one realization", f"{standing.attrs['realizations']} realizations")
    for ax, title in zip(axes, titles):
        ax.set_xlabel("t")
        ax.set_title(title)
    axes[0].set_ylabel(r"$\hat e^{(22)}(t)$")
    axes[0].set_ylim(0, 1.1)  # head-room for the panel labels above e(0)
    label_panels(axes)
    return fig


def _fits(standing, mode, recv):
    fits = A.featured_fits(standing)[mode]
    i = list(standing["mode"].values).index(mode)
    f = list(standing["featured"].values).index(mode)
    tf = standing["time_fine"].values
    r = A.FEATURED[mode]["bin"]
    fig, axes = plt.subplots(1, 2, figsize=(W, 3.9), layout="constrained")
    step = int(round(standing.attrs["dt_q"] / (tf[1] - tf[0])))
    t80 = tf[::step][:80]
    for ax, b, kind in ((axes[0], r, "decay"), (axes[1], recv, "rise")):
        e = standing["e_fine"].values[i, b - 1]
        _band(ax, tf, e, jackknife_se(standing["e_fine_jk_featured"].values[:, f, b - 1]), "k")
        ax.plot(tf, e, color="k", lw=1.2, label=f"⟨ê({b})⟩ (band: 1 SE)")
        if kind == "decay":
            q, x1, y1 = fits["QRR"][0], fits["x1"][0], fits["y1"][0]
            qt, x1t, y1t = (float(_thesis(f"ch3.Q.bin{r}.{n}")) for n in ("QRR", "x1", "y1"))
            ax.plot(t80, 1 - q * t80, color="#1b9e77", label=f"P1: 1 - {q:.4f} t")
            ax.plot(tf, np.exp(-x1 * tf) + y1, color="#d95f02", ls="--",
                    label=f"P2: exp(-{x1:.4f} t) + {y1:.4f}")
            ax.plot(t80, 1 - qt * t80, color=THESIS_GREY, ls="-.", lw=1,
                    label=f"thesis P1: 1 - {qt:g} t")
            ax.plot(tf, np.exp(-x1t * tf) + y1t, color=THESIS_GREY, ls=":", lw=1.2,
                    label=f"thesis P2: exp(-{x1t:g} t) + {y1t:g}")
            ax.set_ylim(0, 1.4)
        else:
            q, x2, y2 = fits["Qrs"][0], fits["x2"][0], fits["y2"][0]
            pre = f"ch3.Q.bin{r}to{b}."
            qt, x2t, y2t = (float(_thesis(pre + n)) for n in ("Qrs", "x2", "y2"))
            ax.plot(t80, q * t80, color="#1b9e77", label=f"P1: {q:.4f} t")
            ax.plot(tf, x2 * (1 - np.exp(-tf / y2)), color="#d95f02", ls="--",
                    label=f"P2: {x2:.4f} (1 - exp(-t/{y2:.3f}))")
            ax.plot(t80, qt * t80, color=THESIS_GREY, ls="-.", lw=1,
                    label=f"thesis P1: {qt:g} t")
            ax.plot(tf, x2t * (1 - np.exp(-tf / y2t)), color=THESIS_GREY, ls=":", lw=1.2,
                    label=f"thesis P2: {x2t:g} (1 - exp(-t/{y2t:g}))")
            ax.set_ylim(0, 1.15 * max(x2t, 2 * float(np.max(e))))
        ax.set_xlim(tf[0], tf[-1])
        ax.set_xlabel("t")
        ax.set_title(f"bin {b}")
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), fontsize=7, ncol=1)
    label_panels(axes)
    return fig


@styled
def fig3_13(standing):
    """Fits of agitated bin 22 (mode 85) and receiving bin 18, Procedures 1 and 2."""
    return _fits(standing, 85, 18)


@styled
def fig3_14(standing):
    """Fits of agitated bin 18 (mode 70) and receiving bin 22, Procedures 1 and 2."""
    return _fits(standing, 70, 22)


def _qimage(ax, q, title):
    q = np.asarray(q, float)
    lim = np.nanmax(np.abs(q - np.diag(np.diag(q))))
    im = ax.imshow(q, origin="lower", cmap="RdBu_r", vmin=-lim, vmax=lim,
                   extent=[0.5, 32.5, 0.5, 32.5], interpolation="nearest")
    ax.set_xlabel("source bin r (agitated)")
    ax.set_ylabel("receiving bin s")
    ax.set_title(title)
    plt.colorbar(im, ax=ax, label="Q[s, r] (diagonal clipped)")


@styled
def fig3_15(standing):
    """Q matrix from Procedure 1."""
    fig, ax = plt.subplots(figsize=(4.5, 3.6), layout="constrained")
    _qimage(ax, standing["q1"].values, "Procedure 1")
    return fig


@styled
def fig3_16(standing):
    """(a) -Q_RR per bin (Procedure 1); (b) <ê^(r)(t)> of the agitated bin for low bins."""
    fig, axes = plt.subplots(1, 2, figsize=(W, 2.9), layout="constrained")
    d, se = A.q_diagonal(standing)
    b = np.arange(1, 33)
    axes[0].errorbar(b, d, yerr=se, fmt="o-", ms=3, color="k")
    axes[0].set_xlabel("bin r")
    axes[0].set_ylabel(r"$-Q_{RR}$ (Procedure 1)")
    t = standing["time_long"].values
    shown = (1, 3, 5, 7, 10, 22)
    for r in shown:
        i = list(standing["mode"].values).index(Q_MODES[r - 1])
        axes[1].plot(t, standing["e_long"].values[i, r - 1], color=ordered_color(r, shown),
                     label=f"bin {r}")
    axes[1].set_xlim(0, 64)
    axes[1].set_ylim(None, 1.12)  # head-room for the panel label above bin 1
    axes[1].set_xlabel("t")
    axes[1].set_ylabel(r"$\langle \hat e^{(r)}(t) \rangle$")
    axes[1].legend(loc="upper left", bbox_to_anchor=(1, 1))
    label_panels(axes)
    return fig


@styled
def fig3_17(standing):
    """(a) Q from Procedure 2; (b) its diagonal -Q_RR = x1 beside Procedure 1's, on a log axis."""
    fig, axes = plt.subplots(1, 2, figsize=(W, 3.3), layout="constrained")
    _qimage(axes[0], standing["q2"].values, "Procedure 2")
    d2, _ = A.q_diagonal(standing, "q2")
    d1, se1 = A.q_diagonal(standing)
    b = np.arange(1, 33)
    ax = axes[1]
    ax.set_yscale("log")
    ax.plot(b, _positive(d2), "o-", ms=3, color="#d95f02", label="Procedure 2")
    ax.errorbar(b, _positive(d1), yerr=se1, fmt="s-", ms=3, color="#1b9e77",
                label="Procedure 1")
    ax.set_xlabel("bin r")
    ax.set_ylabel(r"$-Q_{RR}$ (log scale)")
    ax.set_title("diagonal")
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi * 8)  # head-room for the panel label above Procedure 2's first bins
    ax.legend(loc="lower right")
    label_panels(axes)
    return fig


@styled
def fig3_18(standing):
    """Master equation (Eq 3.42) vs full model for bins 22 (a) and 7 (b), both procedures."""
    fig, axes = plt.subplots(1, 2, figsize=(W, 3.4), layout="constrained", sharey=True)
    cmp_ = A.master_comparison(standing)
    t = standing["time_long"].values
    for ax, b in zip(axes, (22, 7)):
        sim = cmp_["q1"][b]["sim"]
        tt = t[:sim.shape[1]]
        ax.plot(tt, sim[b - 1], color="k", lw=1.5, label="full model ⟨ê⟩")
        for w, c, ls in (("q1", "#1b9e77", "-"), ("q2", "#d95f02", "--")):
            ax.plot(tt, cmp_[w][b]["pred"][b - 1], color=c, ls=ls,
                    label=f"Master eq., Procedure {w[1]} (RMS {cmp_[w][b]['rms_bin']:.3f})")
        ax.set_xlabel("t")
        ax.set_title(f"bin {b} (mode {Q_MODES[b - 1]})")
        ax.set_xlim(0, 128)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), fontsize=7)
    axes[0].set_ylabel(r"$\hat e^{(r)}(t)$")
    label_panels(axes)
    return fig


FIGURES = {
    "fig3_2": (fig3_2, ("ch3_impulse",)),
    "fig3_3": (fig3_3, ("ch3_impulse",)),
    "fig3_4": (fig3_4, ("ch3_impulse",)),
    "fig3_5": (fig3_5, ("ch3_impulse", "ch3_residual")),
    "fig3_6": (fig3_6, ("ch3_impulse",)),
    "fig3_7": (fig3_7, ("ch3_impulse",)),
    "fig3_8": (fig3_8, ("ch3_centre",)),
    "fig3_9": (fig3_9, ("ch3_standing_single",)),
    "fig3_10": (fig3_10, ("ch3_standing_single",)),
    "fig3_11": (fig3_11, ("ch3_standing_single",)),
    "fig3_12": (fig3_12, ("ch3_standing_single", "ch3_standing")),
    "fig3_13": (fig3_13, ("ch3_standing",)),
    "fig3_14": (fig3_14, ("ch3_standing",)),
    "fig3_15": (fig3_15, ("ch3_standing",)),
    "fig3_16": (fig3_16, ("ch3_standing",)),
    "fig3_17": (fig3_17, ("ch3_standing",)),
    "fig3_18": (fig3_18, ("ch3_standing",)),
}
