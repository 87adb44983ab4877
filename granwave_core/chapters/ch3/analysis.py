"""Chapter 3 reductions: peaks, power laws, diffusion exponents, symmetry, Q fits, Master equation.

Every function takes stored datasets (``granwave_core.chapters.ch3.data``) and returns numbers with
uncertainties from the delete-one-block jackknife replicates stored beside the means.
"""

from __future__ import annotations

import numpy as np

from granwave_core.chain import (
    bin_of_mode,
    fit_procedure1,
    integrate_master,
    master_distance,
    procedure2_column,
    q_matrices,
)
from granwave_core.chapters.ch3.data import Q_MODES
from granwave_core.stats import jackknife_se

#: Thesis values of Figs 3.13-3.14: (agitated mode, agitated bin, receiving bin) -> numbers.
FEATURED = {85: dict(bin=22, recv=18), 70: dict(bin=18, recv=22)}


def _fit_loglog(x, y):
    lx, ly = np.log(x), np.log(y)
    a = np.polyfit(lx, ly, 1)
    return a[0], a[1]


# --------------------------------------------------------------------------------------------
# first-particle impulse


def coarse(te, w=8):
    """Energy summed over consecutive groups of ``w`` particles (last axis). The matrix split
    gives single particles small negative energies where the field is weak; group sums are
    dominated by the spring energies inside the group and are positive."""
    te = np.asarray(te, float)
    n = te.shape[-1] // w * w
    return te[..., :n].reshape(te.shape[:-1] + (-1, w)).sum(-1)


def peak_ratios(te, w=8, lookback=8, edge_frac=1e-4):
    """(source / valley, front / valley) of the coarse-grained profile (groups of ``w``).

    The front is the largest group within ``lookback`` groups behind the leading edge (the last
    group above ``edge_frac`` times the maximum); the valley is the smallest group between the
    first group and the front. Both ratios > 1: two peaks; source / valley < 1: only the front.
    """
    c = coarse(te, w)
    edge = int(np.nonzero(c > edge_frac * c.max())[0][-1])
    lo = max(1, edge - lookback)
    front = int(np.argmax(c[lo:edge + 1])) + lo
    valley = float(np.min(c[1:front])) if front > 1 else np.nan
    return float(c[0] / valley), float(c[front] / valley)


def two_peaks(impulse, snap_target=500.0, w=8):
    """Per xi: (source/valley, front/valley) of <TE_p> at one snapshot, with jackknife SEs of
    their logarithms (two peaks if both ratios are > 1)."""
    s = int(np.argmin(np.abs(impulse["snap_target"].values - snap_target)))
    out = {}
    for x, xi in enumerate(impulse["xi"].values):
        val = peak_ratios(impulse["te_mean"].values[x, s], w)
        jk = np.log(np.abs(np.array([peak_ratios(impulse["te_jk"].values[b, x, s], w)
                                     for b in range(impulse.sizes["block"])])))
        se = jackknife_se(jk) if np.all(np.isfinite(jk)) else np.full(2, np.nan)
        out[float(xi)] = dict(source=val[0], front=val[1], se_log_source=float(se[0]),
                              se_log_front=float(se[1]))
    return out


def log_bins(n, p_range=(2, 800), n_bins=24):
    """Log-spaced particle groups [lo, hi) (1-based) covering p_range."""
    edges = np.unique(np.round(np.geomspace(p_range[0], p_range[1] + 1, n_bins + 1)).astype(int))
    return list(zip(edges[:-1], edges[1:]))


def _binned_profile(te, groups):
    """Mean TE over each particle group and the groups' geometric-mean particle."""
    y = np.array([te[lo - 1:hi - 1].mean() for lo, hi in groups])
    x = np.array([np.sqrt(lo * (hi - 1)) for lo, hi in groups])
    return x, y


def _alpha(te, groups):
    x, y = _binned_profile(te, groups)
    ok = y > 0
    return -_fit_loglog(x[ok], y[ok])[0]


def decay_exponents(impulse, snap_target=875.0, p_range=(2, 800)):
    """Power-law exponent alpha of <TE_p> ~ p^-alpha at t ~ 875 for p in p_range (Fig 3.4):
    least squares on log-log of the mean over 24 log-spaced particle groups (equal weight per
    decade, and group means are positive where single-particle energies of the matrix split
    are not). Returns {xi: (alpha, se, jackknife replicates)}."""
    s = int(np.argmin(np.abs(impulse["snap_target"].values - snap_target)))
    groups = log_bins(impulse.sizes["particle"], p_range)
    out = {}
    for x, xi in enumerate(impulse["xi"].values):
        if xi == 0:
            continue
        a = _alpha(impulse["te_mean"].values[x, s], groups)
        jk = np.array([_alpha(impulse["te_jk"].values[b, x, s], groups)
                       for b in range(impulse.sizes["block"])])
        out[float(xi)] = (float(a), float(jackknife_se(jk)), jk)
    return out


def residual_exponent(residual, key="te1_win", xi_range=(0.0, 1.0), norm="raw"):
    """Exponent of <TE_1(t ~ 500)> ~ xi^gamma (Fig 3.5b) with a block-jackknife SE; ``norm="e0"``
    divides each realization's TE_1 by its initial energy b_1 v0^2 / 2 first."""
    xi = residual["xi"].values
    sel = (xi > xi_range[0]) & (xi <= xi_range[1])
    v = residual[key].values[:, sel]
    if norm == "e0":
        v = v / residual["e0"].values[:, sel]
    elif norm != "raw":
        raise ValueError(f"norm must be 'raw' or 'e0', got {norm!r}")
    bs = int(residual.attrs.get("block_size", 10))
    n = v.shape[0]
    nb = n // bs
    g = _fit_loglog(xi[sel], v.mean(0))
    reps = []
    for b in range(nb):
        keep = np.ones(n, bool)
        keep[b * bs:(b + 1) * bs] = False
        reps.append(_fit_loglog(xi[sel], v[keep].mean(0))[0])
    se = float(jackknife_se(np.array(reps))) if nb > 1 else np.nan
    means = v.mean(0)
    ses = v.std(0, ddof=1) / np.sqrt(n)
    return float(g[0]), se, xi[sel], means, ses


def _windowed_slopes(impulse, mean, reps, windows, slope):
    """``slope(t, y)`` of ``impulse[mean]`` in each time window, per xi, with the jackknife SE
    from the block replicates ``impulse[reps]``: {xi: [(value, se), ...]}."""
    t = impulse["time_r"].values
    out = {}
    for x, xi in enumerate(impulse["xi"].values):
        rows = []
        for lo, hi in windows:
            sel = (t >= lo) & (t <= hi)
            a = slope(t[sel], impulse[mean].values[x, sel])
            jk = np.array([slope(t[sel], impulse[reps].values[b, x, sel])
                           for b in range(impulse.sizes["block"])])
            rows.append((float(a), float(jackknife_se(jk))))
        out[float(xi)] = rows
    return windows, out


def local_exponents(impulse, windows=((2, 8), (10, 30), (30, 100), (100, 300), (300, 800))):
    """Slope of log <r^2> vs log t in each time window, per xi, with jackknife SE."""
    return _windowed_slopes(impulse, "r2_mean", "r2_jk", windows,
                            lambda t, y: _fit_loglog(t, y)[0])


def r_speed(impulse, windows=((50, 150), (600, 800))):
    """Speed d<R>/dt (linear fit) in an early and a late window, per xi, with jackknife SE."""
    return _windowed_slopes(impulse, "R_mean", "R_jk", windows,
                            lambda t, y: np.polyfit(t, y, 1)[0])


def front_arrival_ordered(c=np.sqrt(1.5), n=1024):
    """Time at which a front at the ordered-chain sound speed reaches particle N."""
    return n / c


# --------------------------------------------------------------------------------------------
# centre impulse


def asymmetry(te, src, w=8):
    """sum |E_right - E_left| / sum (E_right + E_left) over groups of ``w`` particles at equal
    distance from the source (source excluded); 0 for a mirror-symmetric profile."""
    te = np.asarray(te)
    s = src - 1
    right = coarse(te[s + 1:], w)
    left = coarse(te[:s][::-1], w)
    m = min(right.size, left.size)
    a, b = right[:m], left[:m]
    return float(np.abs(a - b).sum() / (a + b).sum())


def imbalance(te, src):
    """(E_right - E_left) / (E_right + E_left), source excluded: signed, unbiased by noise."""
    te = np.asarray(te)
    right, left = te[src:].sum(), te[:src - 1].sum()
    return float((right - left) / (right + left))


def centre_symmetry(centre, snap=750.0, measure=imbalance):
    """Per xi: (value, jackknife SE) of ``measure`` (``imbalance`` or ``asymmetry``; the latter
    is biased upwards by sampling noise because of the absolute value)."""
    s = int(np.argmin(np.abs(centre["snap"].values - snap)))
    src = int(centre.attrs["source_particle"])
    out = {}
    for x, xi in enumerate(centre["xi"].values):
        val = measure(centre["te_mean"].values[x, s], src)
        jk = np.array([measure(centre["te_jk"].values[b, x, s], src)
                       for b in range(centre.sizes["block"])])
        out[float(xi)] = (val, float(jackknife_se(jk)))
    return out


# --------------------------------------------------------------------------------------------
# standing waves and Q


def featured_fits(standing, dt_q=None, n_steps=80, t_fit2=40.0, decay_form="printed"):
    """Procedure 1 and 2 numbers of Figs 3.13-3.14 (agitated modes 85 and 70) with jackknife SEs.

    Returns {mode: dict(QRR, Qrs, x1, y1, x2, y2) of (value, se)}; Procedure 1 uses output step
    ``dt_q`` (default the dataset's) and its first ``n_steps`` samples; Procedure 2 uses
    t <= t_fit2 at step 0.125.
    """
    tf = standing["time_fine"].values
    dtf = tf[1] - tf[0]
    dt_q = standing.attrs["dt_q"] if dt_q is None else dt_q
    step = max(int(round(dt_q / dtf)), 1)
    sel2 = tf <= t_fit2 + 1e-9
    step2 = max(int(round(0.125 / dtf)), 1)
    out = {}
    for f, mode in enumerate(standing["featured"].values):
        mode = int(mode)
        r = bin_of_mode(mode, 256)
        s = FEATURED[mode]["recv"] - 1

        def numbers(e):
            c1, _ = fit_procedure1(tf[::step], e[:, ::step], r, n_steps)
            _, par = procedure2_column(tf[sel2][::step2], e[:, sel2][:, ::step2], r, decay_form,
                                       rows=(r, s))
            return np.array([-c1[r], c1[s], par[r, 0], par[r, 1], par[s, 0], par[s, 1]])

        val = numbers(standing["e_fine"].values[list(standing["mode"].values).index(mode)])
        jk = np.stack([numbers(standing["e_fine_jk_featured"].values[b, f])
                       for b in range(standing.sizes["block"])])
        se = jackknife_se(jk)
        out[mode] = {k: (float(val[i]), float(se[i]))
                     for i, k in enumerate(("QRR", "Qrs", "x1", "y1", "x2", "y2"))}
    return out


def dt_sensitivity(standing, steps=(0.0625, 0.125, 0.25, 0.5)):
    """Procedure-1 Q_RR and Q_rs of the featured modes for several output steps."""
    return {dt: featured_fits(standing, dt_q=dt) for dt in steps}


def q_diagonal(standing, which="q1"):
    """-Q_RR per bin (1..32) with jackknife SE for Procedure 1."""
    q = standing[which].values
    d = -np.diag(q)
    se = jackknife_se(-np.diagonal(standing["q1_jk"].values, axis1=1, axis2=2)) \
        if which == "q1" else np.full(d.size, np.nan)
    return d, se


def qrr_shape(d):
    """Bins (1-based) of the maximum of -Q_RR in bins 1-16 and of the minimum in bins 17-32."""
    return int(np.argmax(d[:16]) + 1), int(np.argmin(d[16:]) + 17)


def antisymmetry(q):
    """||Q + Q^T|| / ||Q - Q^T|| over the off-diagonal part (0: antisymmetric, large:
    symmetric)."""
    off = q - np.diag(np.diag(q))
    return float(np.linalg.norm(off + off.T) / np.linalg.norm(off - off.T))


def _e_long(standing, mode):
    i = list(standing["mode"].values).index(mode)
    return standing["e_long"].values[i].astype(float)


def master_comparison(standing, bins=(22, 7), which=("q1", "q2"), t_max=256.0):
    """Master-equation prediction vs simulated <ê(t)> for the Q-mode agitating each bin.

    Returns {procedure: {bin: dict(rms_bin, rms_all, pred, sim)}} on the long time grid; the
    prediction starts from the simulated ê(0) (which includes the DFT leakage of the mode).
    """
    tl = standing["time_long"].values
    sel = tl <= t_max
    modes = list(standing["mode"].values)
    out = {}
    for w in which:
        q = np.nan_to_num(standing[w].values, nan=0.0)
        res = {}
        for b in bins:
            mode = Q_MODES[b - 1]
            sim = _e_long(standing, mode)[:, sel]
            pred = integrate_master(q, sim[:, 0], tl[sel])
            per, _ = master_distance(pred, sim, [b - 1])
            _, tot = master_distance(pred, sim)
            res[b] = dict(rms_bin=float(per[0]), rms_all=tot, pred=pred, sim=sim, mode=mode)
        # all agitated bins
        allb = []
        for b in range(1, 33):
            mode = Q_MODES[b - 1]
            if mode not in modes:
                continue
            sim = _e_long(standing, mode)[:, sel]
            pred = integrate_master(q, sim[:, 0], tl[sel])
            allb.append(master_distance(pred, sim)[1])
        res["all"] = float(np.sqrt(np.mean(np.square(allb))))
        out[w] = res
    return out


# --------------------------------------------------------------------------------------------
# readings of the method the thesis leaves open (the re-judging of issue 11)


def residual_readings(residual):
    """Exponent gamma of <TE_1> ~ xi^gamma (Fig 3.5b) under every reading the thesis leaves open:
    the quantity (mean over 475 <= t <= 525, or the single sample at t ~ 500), the
    normalisation (raw TE_1, or TE_1 / (b_1 v0^2 / 2), the fraction of the source's own initial
    energy, averaged per realization) and the xi range. Returns [(name, description, gamma,
    se)], primary first."""
    xi = residual["xi"].values
    ranges = {"all": (0.0, 1.0), "xi<=0.2": (0.0, 0.2), "xi<=0.35": (0.0, 0.35),
              "xi>=0.1": (0.09, 1.0)}
    out = []
    for key, kdesc in (("te1_win", "mean over 475 <= t <= 525"), ("te1_500", "sample t ~ 500")):
        for norm, ndesc in (("raw", "TE_1"), ("e0", "TE_1 / (b_1 v0^2/2)")):
            for rname, rng in ranges.items():
                g, se = residual_exponent(residual, key, rng, norm=norm)[:2]
                lo, hi = xi[(xi > rng[0]) & (xi <= rng[1])][[0, -1]]
                out.append((f"{key}, {norm}, {rname}",
                            f"{ndesc}, {kdesc}, xi {lo:g}-{hi:g}", g, se))
    return out


def speed_ratio(impulse, early=(50, 150), late=(600, 800)):
    """Per xi: late / early speed of <R(t)> (1 ballistic, -> 0 confined) with its jackknife SE
    and replicates: {xi: (ratio, se, replicates)}."""
    t = impulse["time_r"].values
    e, la = ((t >= lo) & (t <= hi) for lo, hi in (early, late))

    def ratio(y):
        return np.polyfit(t[la], y[la], 1)[0] / np.polyfit(t[e], y[e], 1)[0]

    out = {}
    for x, xi in enumerate(impulse["xi"].values):
        v = ratio(impulse["R_mean"].values[x])
        jk = np.array([ratio(impulse["R_jk"].values[b, x]) for b in range(impulse.sizes["block"])])
        out[float(xi)] = (float(v), float(jackknife_se(jk)), jk)
    return out


def local_exponent(impulse, window):
    """Per xi: slope of log <r^2> vs log t in ``window`` with jackknife SE and replicates."""
    t = impulse["time_r"].values
    sel = (t >= window[0]) & (t <= window[1])
    out = {}
    for x, xi in enumerate(impulse["xi"].values):
        v = _fit_loglog(t[sel], impulse["r2_mean"].values[x, sel])[0]
        jk = np.array([_fit_loglog(t[sel], impulse["r2_jk"].values[b, x, sel])[0]
                       for b in range(impulse.sizes["block"])])
        out[float(xi)] = (float(v), float(jackknife_se(jk)), jk)
    return out


def _p1_numbers(t, e, r, s, n_steps, form):
    """Procedure 1 (Q_RR, Q_rs) of one response under a reading of its fit: ``"origin"`` (the
    printed 1 - Q t and Q t), ``"leakage"`` (from the response's own e(0): e_r(0) - Q t and
    e_s(0) + Q t; the mode's e_r(0) < 1 by DFT leakage) or ``"free"`` (a straight line with a
    free intercept)."""
    if form == "origin":
        c, _ = fit_procedure1(t, e, r, n_steps)
        return -c[r], c[s]
    t, e = t[:n_steps], e[:, :n_steps]
    if form == "leakage":
        def slope(y):
            return float(np.dot(t, y - y[0]) / np.dot(t, t))
    elif form == "free":
        def slope(y):
            return float(np.polyfit(t, y, 1)[0])
    else:
        raise ValueError(f"form must be origin, leakage or free, got {form!r}")
    return -slope(e[r]), slope(e[s])


def q_readings(standing, mode, recv):
    """Procedure 1 and 2 numbers of one featured fit under every reading the thesis leaves open,
    with jackknife SEs. Returns {reading name: dict(description, procedure, values={key: (value,
    se)})}: Procedure 1 (keys QRR, Qrs) for output steps 0.0625-0.5 (the window of 80 steps is
    t <= 5-40) and three fit forms; Procedure 2 (keys x1, y1, x2, y2) for the printed and the
    consistent decay form (t <= 40) and fit windows t <= 10, 20, 40 (printed form). The primary
    readings (step 0.125, printed forms, t <= 40) come first."""
    tf = standing["time_fine"].values
    dtf = tf[1] - tf[0]
    r, s = bin_of_mode(mode, 256), recv - 1
    f = list(standing["featured"].values).index(mode)
    e_mean = standing["e_fine"].values[list(standing["mode"].values).index(mode)].astype(float)
    e_jk = standing["e_fine_jk_featured"].values[:, f].astype(float)
    out = {}

    def with_se(fn):
        val = np.asarray(fn(e_mean), float)
        jk = np.stack([np.asarray(fn(e_jk[b]), float) for b in range(e_jk.shape[0])])
        return val, jackknife_se(jk)

    p1 = [(0.125, "origin")] + [(0.0625 * j, "origin") for j in (1, 3, 4, 5, 6, 7, 8)] + \
        [(0.125, "leakage"), (0.125, "free")]
    forms = {"origin": "1 - Q_RR t and Q_rs t (as printed)",
             "leakage": "e_r(0) - Q_RR t and e_s(0) + Q_rs t (own intercept, DFT leakage)",
             "free": "straight lines with free intercepts"}
    for dt, form in p1:
        step = max(int(round(dt / dtf)), 1)
        val, se = with_se(lambda e: _p1_numbers(tf[::step], e[:, ::step], r, s, 80, form))
        name = f"P1 step {dt:g}, {form}"
        out[name] = dict(procedure=1, description=f"output step {dt:g} (80 steps: t <= "
                         f"{80 * dt:g}), {forms[form]}",
                         values={"QRR": (val[0], se[0]), "Qrs": (val[1], se[1])})
    step2 = max(int(round(0.125 / dtf)), 1)
    for form, t2 in (("printed", 40.0), ("consistent", 40.0), ("printed", 20.0),
                     ("printed", 10.0)):
        sel = tf <= t2 + 1e-9

        def p2(e, form=form, sel=sel):
            _, par = procedure2_column(tf[sel][::step2], e[:, sel][:, ::step2], r, form,
                                       rows=(r, s))
            return [par[r, 0], par[r, 1], par[s, 0], par[s, 1]]

        val, se = with_se(p2)
        dform = "e^(-x1 t) + y1 (printed)" if form == "printed" else \
            "(1 - y1) e^(-x1 t) + y1 (starts at 1)"
        out[f"P2 {form}, t <= {t2:g}"] = dict(
            procedure=2, description=f"decay {dform}, rise x2 (1 - e^(-t/y2)), fit t <= {t2:g}",
            values={k: (val[i], se[i]) for i, k in enumerate(("x1", "y1", "x2", "y2"))})
    return out


def q_diagonal_readings(standing):
    """-Q_RR per bin (Procedure 1) for output steps 0.0625-0.5 and the Procedure-2 diagonal:
    {name: (description, -Q_RR (32,))}; the primary reading (step 0.125) first."""
    tf = standing["time_fine"].values
    dtf = tf[1] - tf[0]
    modes = list(standing["mode"].values)
    qm = [i for i, m in enumerate(modes) if m in Q_MODES]
    e = standing["e_fine"].values[qm].astype(float)
    out = {}
    for dt in (0.125, 0.0625, 0.1875, 0.25, 0.5):
        step = max(int(round(dt / dtf)), 1)
        q = q_matrices(e, tf, [modes[i] for i in qm], 256, step, proc2=False)[0]
        out[f"P1 step {dt:g}"] = (f"Procedure 1, output step {dt:g} (80 steps: t <= "
                                  f"{80 * dt:g})", -np.diag(q))
    out["P2 printed, t <= 40"] = ("Procedure 2 (Fig 3.17b), printed decay form, t <= 40",
                                  -np.diag(standing["q2"].values))
    return out


def qrr_shape_test(d, se=None):
    """Shape of -Q_RR (Fig 3.16a): (max bin in 1-16, min bin in 17-32, fall from that maximum to
    that minimum, final rise d[32] - d[min])."""
    mx, mn = qrr_shape(d)
    return mx, mn, float(d[mx - 1] - d[mn - 1]), float(d[-1] - d[mn - 1])


def master_test(master, standing, mode, which="q1", t_max=256.0, bins=None):
    """The Master equation (Eq 3.42) with a constant Q against the simulated <ê(t)> of ``mode``
    (from ``ch3_master``), started from the simulated ê(0).

    Returns dict(d=RMS distance of the prediction, d_frozen=RMS distance of the null 'no
    transfer' (ê frozen at ê(0)), d_noise=RMS of the simulation's own SE over the same bins and
    times, and jackknife SEs: se_d, se_skill (paired SE of d - d_frozen), pred, sim, t). The
    replicates pair block b of the simulation with block b of Q (same realizations) for
    Procedure 1; Procedure 2's Q has no replicates and is held fixed."""
    tl = master["time_long"].values
    sel = tl <= t_max + 1e-9
    t = tl[sel]
    m = list(master["mode"].values).index(mode)
    rows = slice(None) if bins is None else [b - 1 for b in bins]

    def dists(sim, q):
        pred = integrate_master(np.nan_to_num(q, nan=0.0), sim[:, 0], t)
        frozen = np.repeat(sim[:, :1], t.size, axis=1)
        return (master_distance(pred[rows], sim[rows])[1],
                master_distance(frozen[rows], sim[rows])[1], pred)

    sim = master["e_long"].values[m][:, sel].astype(float)
    q = standing[which].values
    d, d0, pred = dists(sim, q)
    jk_sim = master["e_long_jk"].values[:, m][:, :, sel].astype(float)
    reps = []
    for b in range(jk_sim.shape[0]):
        qb = standing["q1_jk"].values[b] if which == "q1" else q
        reps.append(dists(jk_sim[b], qb)[:2])
    reps = np.array(reps)
    sim_se = jackknife_se(jk_sim[:, rows], axis=0)
    return dict(d=float(d), d_frozen=float(d0), se_d=float(jackknife_se(reps[:, 0])),
                se_skill=float(jackknife_se(reps[:, 0] - reps[:, 1])),
                d_noise=float(np.sqrt(np.mean(np.square(sim_se)))), pred=pred, sim=sim, t=t)
