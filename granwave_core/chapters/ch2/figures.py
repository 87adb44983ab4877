"""Chapter 2 figures (thesis Figs 2.3-2.13). Each function takes datasets, returns a Figure.

Every figure is drawn for the book's article column (``style.COLUMN_WIDTH_IN`` wide at most),
with its legend outside the data, and, where the thesis prints the number a figure shows, that
number overlaid as "thesis" (read through :mod:`granwave_core.thesis_data`).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

from granwave_core.chain import group_velocity_curve
from granwave_core.chapters.ch2 import analysis as A
from granwave_core.stats import jackknife_se
from granwave_core.style import COLUMN_WIDTH_IN, DIST_STYLES, label_panels, styled, xi_color
from granwave_core.thesis_data import load_csv, load_json

W = COLUMN_WIDTH_IN
PARTICLES = (130, 150, 200, 220)  # the particles of Fig 2.7 and Table 2.4
THESIS_MARK = dict(marker="x", ls="none", ms=5, mew=1.2)  # how a thesis value is drawn


def _xi_label(xi):
    return rf"$\xi$ = {float(xi):g}"


def _se(replicates):
    """Jackknife SE over the leading ``block`` axis of a DataArray of replicates."""
    return jackknife_se(replicates.transpose("block", ...).values, axis=0)


def _band(ax, x, m, s, color):
    ax.fill_between(x, m - s, m + s, color=color, alpha=0.25, lw=0)


def _legend_below(fig, handles, ncol):
    fig.legend(handles=handles, loc="outside lower center", ncol=ncol, frameon=False)


@styled
def fig2_3(hertz):
    """Nonlinear Hertz (Eq 3.5) vs linearized (Eq 2.14) displacement, one realization."""
    fig, axes = plt.subplots(1, 2, figsize=(W, 2.9), layout="constrained")
    t = hertz["time"].values
    for ax, case in zip(axes, hertz["case"].values):
        c = hertz.sel(case=case)
        ax.plot(t, c["u_hertz"], color="#d95f02", lw=2.2, label="nonlinear Hertz (Verlet)")
        ax.plot(t, c["u_linear"], color="k", lw=0.9, ls="--", label="linearized (eigenmodes)")
        ax.set_title(f"particle {int(c['case_particle'])}, " + _xi_label(c["case_xi"]))
        ax.set_xlabel("t")
        ax.set_ylabel("u")
    _legend_below(fig, axes[0].get_legend_handles_labels()[0], 2)
    label_panels(axes)
    return fig


@styled
def fig2_4(hertz):
    """u_diff = u_peak(Hertz) - u_peak(linear) vs v0, several particles and xi (log-log);
    the dotted line is the thesis's v0 (the dataset's v0 of Fig 2.3)."""
    xis = hertz["scan_xi"].values
    fig, axes = plt.subplots(1, len(xis), figsize=(W, 2.9), layout="constrained", sharey=True)
    axes = np.atleast_1d(axes)
    v0 = hertz["v0"].values
    for ax, xi in zip(axes, xis):
        for q in hertz["scan_particle"].values:
            d = (hertz["peak_hertz"] - hertz["peak_linear"]).sel(scan_xi=xi, scan_particle=q)
            ax.loglog(v0, np.abs(d), marker="o", ms=3, label=f"particle {q}")
        opened = hertz["opened"].sel(scan_xi=xi).values
        if opened.any():
            ax.axvspan(v0[opened].min(), v0.max(), color="0.85", zorder=0,
                       label="contacts open")
        ax.axvline(hertz.attrs["v0"], color="k", ls=":", lw=1,
                   label=rf"$v_0$ = {hertz.attrs['v0']:g} (Fig 2.3, thesis)")
        ax.set_title(_xi_label(xi))
        ax.set_xlabel(r"$v_0$")
    axes[0].set_ylabel(r"$|u_\mathrm{diff}|$")
    handles = {}
    for ax in axes:  # union of the panels' entries (not every panel has open contacts)
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    fig.legend(handles.values(), handles.keys(), loc="outside lower center", ncol=3,
               frameon=False)
    label_panels(axes)
    return fig


@styled
def fig2_5(traces):
    """Ensemble-mean u(t) of particles 150 and 220 for three distributions, xi = 0.1 and 0.5."""
    fig, axes = plt.subplots(2, 2, figsize=(W, 5.4), layout="constrained")
    t = traces["time"].values
    n = traces.attrs.get("realizations")
    for row, xi in enumerate((0.1, 0.5)):
        for col, q in enumerate((150, 220)):
            ax = axes[row, col]
            for d in traces["distribution"].values:
                ax.plot(t, traces["u_mean"].sel(distribution=d, xi=xi, trace_particle=q),
                        label=f"{d} ({n} realizations)", **DIST_STYLES[str(d)])
            ax.plot(t, traces["u_single"].sel(xi=xi, trace_particle=q), color="r", lw=0.7,
                    alpha=0.8, label="single realization (normal)")
            ax.set_xlim(q * 0.85 - 20, min(t[-1], q * 1.1 + 40))
            ax.set_title(f"particle {q}, " + _xi_label(xi))
            ax.set_xlabel("t")
            ax.set_ylabel(r"$\langle u \rangle$")
    _legend_below(fig, axes[0, 0].get_legend_handles_labels()[0], 2)
    label_panels(axes)
    return fig


@styled
def fig2_6(traces, big):
    """(a, b) single, first and all realizations of ``big`` at xi = 0.5; (c, d) the
    ensemble of ``traces`` for every xi."""
    fig, axes = plt.subplots(2, 2, figsize=(W, 5.6), layout="constrained")
    t = traces["time"].values
    xi_big = 0.5
    for col, q in enumerate((150, 220)):
        ax = axes[0, col]
        ax.plot(t, traces["u_single"].sel(xi=xi_big, trace_particle=q), color="r", lw=0.7,
                label="single realization")
        ax.plot(t, big["u_mean_first"].sel(particle=q), color="k", lw=1.6,
                label=f"{big.attrs['first']} realizations")
        ax.plot(t, big["u_mean"].sel(particle=q), color="#e6ab02", lw=1.0, ls="--",
                label=f"{big.attrs['realizations']} realizations")
        ax.set_title(f"particle {q}, " + _xi_label(xi_big))
        ax = axes[1, col]
        for xi in traces["xi"].values:
            ax.plot(t, traces["u_mean"].sel(distribution="normal", xi=xi, trace_particle=q),
                    color=xi_color(xi), label=_xi_label(xi))
        ax.set_title(f"particle {q}, {traces.attrs.get('realizations')} realizations")
        for ax in axes[:, col]:
            ax.set_xlim(q * 0.85 - 20, min(t[-1], q * 1.1 + 40))
            ax.set_xlabel("t")
            ax.set_ylabel(r"$\langle u \rangle$")
    for row in (0, 1):
        axes[row, 1].legend(loc="upper left", bbox_to_anchor=(1.02, 1), borderaxespad=0)
    label_panels(axes)
    return fig


@styled
def fig2_7(traces, peaks, method="interp"):
    """Velocity picking vs xi for particles 130, 150, 200, 220 (ours: lines with one-SE error
    bars; Table 2.4: crosses) and v_peak at every particle (f)."""
    v, se = A.trace_velocity(traces, method)
    v, se = v.sel(distribution="normal"), se.sel(distribution="normal")
    th = load_csv("table2_4_scaled_velocity_picking.csv")
    fig, axes = plt.subplots(3, 2, figsize=(W, 8.0), layout="constrained")
    panels = [("5%",), ("10%",), ("70%", "90%"), ("peak",), ("zero",)]
    xi = traces["xi"].values
    colors = {q: f"C{i}" for i, q in enumerate(PARTICLES)}
    for ax, markers in zip(axes.flat, panels):
        for mk in markers:
            ls, m = ("--", "s") if mk == "90%" else ("-", "o")
            for q in PARTICLES:
                ax.errorbar(xi, v.sel(marker=mk, particle=q), yerr=se.sel(marker=mk, particle=q),
                            marker=m, ms=3, capsize=2, ls=ls, color=colors[q])
                rows = th[th["particle"] == q]
                ax.plot(rows["xi"], rows[mk], color=colors[q], **THESIS_MARK)
        ax.set_title("marker: " + ", ".join(markers))
        ax.set_xlabel(r"$\xi$")
        ax.set_ylabel("velocity p / t")
    ax = axes[2, 1]
    vp, _ = A.peak_velocity_all(peaks, method)
    for x in peaks["xi"].values:
        ax.plot(peaks["particle"], vp.sel(xi=x), color=xi_color(x), lw=0.9)
    ax.set_ylim(0.9, 1.02)
    ax.set_xlabel("particle p")
    ax.set_ylabel(r"$v_\mathrm{peak} = p / t_\mathrm{peak}$")
    ax.set_title("peak velocity, all particles")
    handles = ([Line2D([], [], color=c, marker="o", ms=3, label=f"particle {q}")
                for q, c in colors.items()]
               + [Line2D([], [], color="0.3", ls="--", marker="s", ms=3, label="90% (panel c)"),
                  Line2D([], [], color="0.3", label="thesis, Table 2.4", **THESIS_MARK)]
               + [Line2D([], [], color=xi_color(x), label=_xi_label(x) + " (f)")
                  for x in peaks["xi"].values])
    _legend_below(fig, handles, 4)
    label_panels(axes)
    return fig


@styled
def fig2_8(traces, method="interp"):
    """Common-distance velocity 7 / (t_{p+7} - t_p) vs xi for the four pairs (ours: lines with
    one-SE error bars; Table 2.6: crosses)."""
    v, se = A.trace_pair_velocity(traces, method)
    v, se = v.sel(distribution="normal"), se.sel(distribution="normal")
    th = load_csv("table2_6_common_distance_velocity.csv")
    fig, axes = plt.subplots(2, 2, figsize=(W, 5.6), layout="constrained", sharey=True)
    xi = traces["xi"].values
    for ax, pair in zip(axes.flat, v["pair"].values):
        rows = th[th["particles"] == pair]
        for i, mk in enumerate(v["marker"].values):
            ax.errorbar(xi, v.sel(pair=pair, marker=mk), yerr=se.sel(pair=pair, marker=mk),
                        marker="o", ms=3, capsize=2, color=f"C{i}", label=str(mk))
            ax.plot(rows["xi"], rows[str(mk)], color=f"C{i}", **THESIS_MARK)
        ax.set_title(f"particles {pair}")
        ax.set_xlabel(r"$\xi$")
    for ax in axes[:, 0]:
        ax.set_ylabel("velocity 7 / Δt")
    handles = axes[0, 0].get_legend_handles_labels()[0]
    handles.append(Line2D([], [], color="0.3", label="thesis, Table 2.6", **THESIS_MARK))
    _legend_below(fig, handles, 7)
    label_panels(axes)
    return fig


def _img(ax, x, y, z, **kw):
    """log10 |FFT| with the colour range set by percentiles (robust to the DC spike)."""
    z = np.log10(np.asarray(z, dtype=float) + 1e-12)
    lo, hi = np.nanpercentile(z, [20, 99.5])
    return ax.pcolormesh(x, y, z, shading="auto", cmap="viridis", vmin=lo, vmax=hi,
                         rasterized=True, **kw)


@styled
def fig2_9(fft, spectral):
    """Temporal FFT vs particle (a, c) and 2D FFT (b, d) of single realizations."""
    fig, axes = plt.subplots(2, 2, figsize=(W, 5.8), layout="constrained")
    tmax = 256.0
    for row, (xi_t, xi_2) in enumerate(((0.01, 0.0), (0.35, 0.35))):
        ax = axes[row, 0]
        _img(ax, fft["particle"], fft["omega"], fft["tfft"].sel(xi=xi_t).T)
        p = fft["particle"].values
        ax.plot(p, group_velocity_curve(p, tmax), color="r", lw=1.2,
                label="wave front, group velocity (Eq 2.47)")
        ax.set_xlabel("particle p")
        ax.set_ylabel(r"$\omega$")
        ax.set_title("temporal FFT, " + _xi_label(xi_t))
        ax = axes[row, 1]
        _img(ax, fft["k"], fft["omega2"], fft["fft2d"].sel(xi=xi_2).T)
        k = fft["k"].values
        ax.plot(k, 2 * np.sin(k / 2), color="r", lw=1.0, ls="--",
                label=r"ordered chain $2\sin(k/2)$ (Eq 2.40)")
        if xi_2 > 0:
            ax.plot(spectral["k"], spectral["omega_k"].sel(xi=xi_2), color="w", lw=1.3,
                    label=rf"$\langle\Omega(k)\rangle$, {spectral.attrs['realizations']} "
                          "realizations (Eq 2.43)")
        ax.set_xlabel("k")
        ax.set_ylabel(r"$\omega$")
        ax.set_title("2D FFT, " + _xi_label(xi_2))
    handles = (axes[0, 0].get_legend_handles_labels()[0]
               + axes[1, 1].get_legend_handles_labels()[0])
    # keys on the white legend: the white line of (d) gets a grey key
    _legend_below(fig, [Line2D([], [], color="0.5" if h.get_color() == "w" else h.get_color(),
                               ls=h.get_linestyle(), lw=h.get_linewidth(), label=h.get_label())
                        for h in handles], 2)
    label_panels(axes)
    return fig


@styled
def fig2_10(spectral):
    """<Omega(k)> (Eq 2.43) for every xi, one-SE bands, with the ordered-chain 2 sin(k/2)."""
    fig, ax = plt.subplots(figsize=(5.4, 3.4), layout="constrained")
    k = spectral["k"].values
    ax.plot(k, 2 * np.sin(k / 2), color="k", ls=":", lw=1, label=r"$2\sin(k/2)$")
    for xi in spectral["xi"].values:
        if xi == 0:
            continue
        m = spectral["omega_k"].sel(xi=xi)
        _band(ax, k, m, spectral["omega_k_se"].sel(xi=xi), xi_color(xi))
        ax.plot(k, m, color=xi_color(xi), label=_xi_label(xi))
    ax.set_xlabel("k")
    ax.set_ylabel(r"$\langle\Omega(k)\rangle$")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1), borderaxespad=0)
    return fig


@styled
def fig2_11(spectral):
    """Binned <P> = <L> vs omega for every xi (Eq 2.35), one-SE bands, with L_max (ours and
    the thesis's printed value) and an omega^-2 guide."""
    fig, ax = plt.subplots(figsize=(W, 3.8), layout="constrained")
    lmax = A.lmax_ordered()
    om = spectral["omega"].values
    for xi in spectral["xi"].values:
        if xi == 0:
            continue
        ok = spectral["mode_count"].sel(xi=xi) >= 50
        y = spectral["p_mean"].sel(xi=xi).where(ok)
        s = np.where(ok, _se(spectral["p_mean_jk"].sel(xi=xi)), np.nan)
        _band(ax, om, y, s, xi_color(xi))
        ax.loglog(om, y, marker=".", ms=3, color=xi_color(xi), label=_xi_label(xi))
    ax.axhline(lmax, color="k", ls=":", lw=1, label=rf"$L_{{max}}$ = 2(N+1)/3 = {lmax:.2f}")
    lmax_thesis = float(next(c["value"] for c in load_json("ch2_claims.json")["claims"]
                             if c["id"] == "ch2.Lmax"))
    ax.plot([0.065], [lmax_thesis], color="k", label=rf"thesis $L_{{max}}$ = {lmax_thesis:g}",
            **THESIS_MARK)
    ax.axhline(lmax / 2, color="0.5", ls="--", lw=0.8, label=r"$L_{max}/2$")
    ax.axvspan(1.0, 2.0, color="0.9", zorder=0, label=r"fit window for $q$")
    g = np.array([0.6, 2.0])
    ax.loglog(g, 60 * g**-2.0, color="0.3", lw=0.8, ls="-", label=r"$\omega^{-2}$ guide")
    ax.set_xlim(0.05, 3.5)
    ax.set_ylim(1, 300)
    ax.set_xlabel(r"$\omega$")
    ax.set_ylabel(r"$\langle L \rangle = \langle P \rangle$")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1), borderaxespad=0)
    return fig


@styled
def fig2_12(spectral):
    """(a) omega_pass(1/2) vs xi; (b) <L>(omega = 1) / L_max vs xi (one-SE error bars)."""
    fig, axes = plt.subplots(1, 2, figsize=(W, 2.9), layout="constrained")
    wp, wps = A.omega_pass_half(spectral)
    l1, l1s = A.l_at_omega(spectral, 1.0)
    sel = spectral["xi"] > 0
    axes[0].errorbar(spectral["xi"][sel], wp[sel], yerr=wps[sel], marker="o", capsize=2)
    axes[0].set_ylabel(r"$\omega_{pass(1/2)}$")
    axes[1].errorbar(spectral["xi"][sel], l1[sel], yerr=l1s[sel], marker="o", capsize=2)
    axes[1].set_ylabel(r"$\langle L\rangle(\omega=1) / L_{max}$")
    for ax in axes:
        ax.set_xlabel(r"$\xi$")
    label_panels(axes)
    return fig


@styled
def fig2_13(spectral):
    """(a) density of states; (b) binned eigenmode energy of the impulse (Eq A.5), summed per
    bin; (c) the same energy per eigenmode, with one-SE bands (the thesis does not say which
    of (b) and (c) it plotted)."""
    fig, axes = plt.subplots(2, 2, figsize=(W, 5.4), layout="constrained")
    om = spectral["omega"].values
    per_mode, per_mode_jk = A.energy_per_mode(spectral)
    panels = axes.flat[:3]
    for xi in spectral["xi"].values:
        if xi == 0:
            continue
        kw = dict(color=xi_color(xi), label=_xi_label(xi), drawstyle="steps-mid")
        panels[0].plot(om, spectral["dos"].sel(xi=xi), **kw)
        panels[1].plot(om, spectral["energy"].sel(xi=xi), **kw)
        m = per_mode.sel(xi=xi)
        panels[2].fill_between(om, m - (s := _se(per_mode_jk.sel(xi=xi))), m + s,
                               color=xi_color(xi), alpha=0.25, lw=0, step="mid")
        panels[2].plot(om, m, **kw)
    panels[0].set_ylabel(r"$g(\omega)$")
    panels[1].set_ylabel(r"$\langle E \rangle$ summed per bin")
    panels[2].set_ylabel(r"$\langle E_j \rangle$ per mode")
    for ax in panels:
        ax.set_xlim(0, 3.5)
        ax.set_xlabel(r"$\omega$")
    axes[1, 1].axis("off")
    axes[1, 1].legend(*panels[0].get_legend_handles_labels(), loc="center", frameon=False)
    label_panels(panels)
    return fig


# figure id -> (function, dataset names in argument order)
FIGURES = {
    "fig2_3": (fig2_3, ("ch2_hertz",)),
    "fig2_4": (fig2_4, ("ch2_hertz",)),
    "fig2_5": (fig2_5, ("ch2_traces",)),
    "fig2_6": (fig2_6, ("ch2_traces", "ch2_traces_10000")),
    "fig2_7": (fig2_7, ("ch2_traces", "ch2_peaks")),
    "fig2_8": (fig2_8, ("ch2_traces",)),
    "fig2_9": (fig2_9, ("ch2_fft", "ch2_spectral")),
    "fig2_10": (fig2_10, ("ch2_spectral",)),
    "fig2_11": (fig2_11, ("ch2_spectral",)),
    "fig2_12": (fig2_12, ("ch2_spectral",)),
    "fig2_13": (fig2_13, ("ch2_spectral",)),
}
