"""Chapter 4 claims under the verdict protocol (``book/protocol.md``): vDOS peaks and cutoffs,
VAF frequencies and decay, attenuation exponents, the lattice-model parameters and the band
edges. Every claim names its null, states its tolerance from both sides (our SE, the thesis's
SE, its printed or figure-reading precision from ``data/thesis/ch4_claims.json``) and evaluates
the readings of the method the thesis leaves open."""

from __future__ import annotations

import math

import numpy as np

from granwave_core import claims as C
from granwave_core.chapters.ch4 import analysis as A
from granwave_core.chapters.ch4.data import case_name
from granwave_core.disks.lattice import band_edges, lattice_dispersion
from granwave_core.stats import jackknife_se, paired_se
from granwave_core.thesis_data import load_json

CHAPTER = 4
#: Standard errors of a decision (protocol: k = 3).
K = 3.0
#: No thesis SE where the thesis gives no ensemble (the waves: one packing, count not stated).
NO_THESIS_SE = "the thesis states no ensemble for the standing waves: thesis SE 0"

ERRATA = [
    C.Erratum(19, "errata-rho", "Sect. 4.4: rho < 1.0 and rho > 1.0 swapped", 4,
              "printing slip", False,
              "Two inequality signs are swapped in one sentence; the rest of Sects. 4.4-4.5 "
              "states the same result with the signs the right way round."),
    C.Erratum(31, "errata-ch4-eq47", "Eq. 4.7: the cos^2(kl) coefficient is 399 rho, not "
              "300 rho", 4, "printing slip", False,
              "With the printed coefficient the TR branch is not acoustic and the stated band "
              "edges do not follow; with 399 rho every stated edge holds, and the thesis's "
              "c_r = 0.73 is reproduced only with 399 rho (the printed form gives about 0.75): "
              "the thesis computed with the corrected equation.",
              claims=("ch4.c_r", "ch4.l", "ch4.band_edges")),
    C.Erratum(32, "errata-ch4-fig47", "Fig. 4.7: caption and text swap crosses and triangles",
              4, "printing slip", False,
              "Only which symbol is which; the book follows the caption.",
              claims=("ch4.omega_c_above_r0",)),
    C.Erratum(34, "errata-ch4-vdos", "Frictionless vDOS: one '2.3' for both the peak and the "
              "cutoff", 4, "inconsistent numbers", False,
              "The thesis's single 2.3 cannot tell the frictionless peak from the cutoff; at its "
              "reading precision neither verdict is decisive. The growth of the cutoff to 6.6 "
              "holds; the peak shift holds only for the main peak, not the highest one.",
              claims=("ch4.vdos_peak_frictionless", "ch4.cutoff_frictionless",
                      "ch4.cutoff_growth", "ch4.peak_shift")),
    C.Erratum(35, "errata-ch4-band", "The RT band at rho = 1: 2.5 to 4.7 (Sect. 4.3) or 3 to "
              "4.6 (Sect. 4.4)", 4, "inconsistent numbers", False,
              "The thesis gives two ranges for the same high-frequency band; the fitted RT "
              "branch matches the Sect. 4.4 range, not the Sect. 4.3 arrow.",
              claims=("ch4.rt_band", "ch4.shoulder_rotational")),
    C.Erratum(36, "errata-ch4-lattice", "After the drop at small rho, RT is on Eq. 4.4 only "
              "with a c_t the TR branch does not have", 4, "not reproduced, method unknown",
              False,
              "The drop to an acoustic branch ~ sqrt(10 rho) holds; 'well explained by Eq. 4.4' "
              "holds only for a c_t about 0.8, which the thesis never states and which does not "
              "describe its own TR branch (c_t about 0.55).",
              claims=("ch4.rt_drop", "ch4.rt_drop_eq44", "ch4.lower_edge_acoustic",
                      "ch4.c_t")),
]


def thesis_scalars() -> dict:
    return {c["id"]: c for c in load_json("ch4_claims.json")["claims"]}


def figure_precision(fig: str) -> float:
    """The reading precision declared for a thesis figure (``figure_reading`` in
    data/thesis/ch4_claims.json, with its derivation)."""
    return float(load_json("ch4_claims.json")["figure_reading"][fig]["precision"])


def printed(entry: dict, i: int | None = None) -> float:
    """Half a unit of the last digit of a thesis value as printed (``printed`` field)."""
    text = entry["printed"] if i is None else entry["printed"][i]
    return C.printed_precision(text)











def claims(get) -> list[C.ClaimResult]:
    th = thesis_scalars()
    vd, waves, modes = get("ch4_vdos"), get("ch4_waves"), get("ch4_modes")
    out = []

    def add(cid, source, desc, thesis, ours, unc, tol, status, **kw):
        out.append(C.ClaimResult(id=cid, chapter=CHAPTER, source=source, description=desc,
                                 thesis=thesis, ours=ours, uncertainty=unc, tolerance=tol,
                                 status=status, **kw))

    vrhos = [float(r) for r in vd["rho"].values]
    nconf = vd.attrs["realizations"]
    p41 = figure_precision("Fig 4.1")
    same_ensemble = (f"thesis SE = ours: the thesis averaged the same ensemble size ({nconf} "
                     f"configurations of N = {vd.attrs['n']})")
    # -- vDOS: the frictionless peak and cutoff (E34) ------------------------------------------
    f0 = case_name(0.0)
    wc0, sc0 = A.cutoff(vd, f0)
    wp0, sp0 = (float(x) for x in A.vdos_peak(vd, f0))
    t_peak = th["ch4.vdos_peak_frictionless"]["value"]
    readings, parts = [], None
    for name, smooth in ((f"running mean over {A.PEAK_SMOOTH_BINS} bins", A.PEAK_SMOOTH_BINS),
                         ("raw bins", 1), ("running mean over 5 bins", 5)):
        w, s = (float(x) for x in A.vdos_peak(vd, f0, smooth=smooth))
        t = C.tolerance(s, thesis_se=s, precision=max(p41, printed(
            th["ch4.vdos_peak_frictionless"])))
        st, rej, why = C.edge_verdict(w, t_peak, t["value"], wc0, math.hypot(s, s), sc0)
        readings.append(C.reading(f"peak, {name}", "highest maximum of the averaged vDOS, "
                                "parabolic vertex; " + why, w, s, st))
        parts = parts or (t, rej)
    t, rej = parts
    add("ch4.vdos_peak_frictionless", "Fig 4.1, Sect 4.3",
        f"highest peak of the frictionless vDOS (N = {vd.attrs['n']}, {nconf} configurations; "
        f"SE: jackknife over {A.N_JK_BLOCKS} blocks of configurations). Tolerance: the Fig 4.1 "
        f"reading precision {p41:g} (data/thesis); {same_ensemble}",
        t_peak, wp0, sp0, t["value"], C.combine_readings(readings),
        null=("the vDOS peaks at its own cutoff: our frictionless omega_c, which the thesis "
              "also reads as 2.3"), null_value=wc0, null_rejected=rej, readings=readings,
        tolerance_parts=t, errata="errata-ch4-vdos",
        reason=("the thesis's 2.3 read to 0.1 lies midway between our peak and our cutoff: "
                "neither can be told from the other at that precision; more configurations "
                "cannot resolve it (the thesis's own SE is as large as the margin)"),
        history=[{"rule": "|ours - 2.3| <= 0.05 (one printed decimal) + half a bin 0.025 + 3 SE",
                  "result": "disagrees",
                  "reason": "issue 11: a value read off a figure is judged at the figure's "
                            "declared reading precision, with the cutoff as its null"}])
    t_cut0, t_cut1 = th["ch4.cutoff_growth"]["value"]
    wce, sce = A.cutoff_end(vd, f0)
    readings, parts = [], None
    for name, (w, s) in (("mean largest eigenfrequency", (wc0, sc0)),
                         ("end of the averaged vDOS (largest of any configuration)", (wce, sce))):
        t = C.tolerance(s, thesis_se=s, precision=max(p41, printed(th["ch4.cutoff_growth"], 0)))
        st, rej, why = C.edge_verdict(w, t_cut0, t["value"], wp0, math.hypot(s, s), sp0)
        readings.append(C.reading(name, why, w, s, st))
        parts = parts or (t, rej)
    t, rej = parts
    add("ch4.cutoff_frictionless", "Fig 4.1, Sect 4.3",
        "cutoff omega_c of the frictionless vDOS: configuration mean of the largest "
        f"eigenfrequency (Lanczos). Tolerance: Fig 4.1 reading precision {p41:g}; "
        + same_ensemble, t_cut0, wc0, sc0, t["value"], C.combine_readings(readings),
        null="the cutoff lies at the vDOS peak (our frictionless peak, also read as 2.3)",
        null_value=wp0, null_rejected=rej, readings=readings, tolerance_parts=t,
        errata="errata-ch4-vdos",
        reason="the thesis's 2.3 read to 0.1 cannot tell the cutoff from the peak",
        history=[{"rule": "|ours - 2.3| <= 0.05 (one printed decimal) + 3 SE",
                  "result": "disagrees",
                  "reason": "issue 11: judged at the declared Fig 4.1 reading precision, with "
                            "the peak as its null"}])
    rmax = max(vrhos)
    fm = case_name(rmax)
    wc1, sc1 = A.cutoff(vd, fm)
    readings, parts = [], None
    for name, (w, s) in (("mean largest eigenfrequency", (wc1, sc1)),
                         ("end of the averaged vDOS (largest of any configuration)",
                          A.cutoff_end(vd, fm))):
        t = C.tolerance(s, thesis_se=s, precision=max(p41, printed(th["ch4.cutoff_growth"], 1)))
        st, rej, why = C.edge_verdict(w, t_cut1, t["value"], wc0, math.hypot(s, s), sc0)
        readings.append(C.reading(name, why, w, s, st))
        parts = parts or (t, rej)
    t, rej = parts
    add("ch4.cutoff_growth", "Fig 4.1, Sect 4.3",
        f"cutoff omega_c at the largest stiffness ratio (rho = {rmax:g}); it grows from the "
        f"frictionless {wc0:.3f}. Tolerance: Fig 4.1 reading precision {p41:g}; "
        + same_ensemble, t_cut1, wc1, sc1, t["value"], C.combine_readings(readings),
        null="no growth: the frictionless cutoff", null_value=wc0, null_rejected=rej,
        readings=readings, tolerance_parts=t,
        history=[{"rule": "|ours - 6.6| <= 0.05 + 3 SE", "result": "agrees",
                  "reason": "issue 11: Fig 4.1 reading precision, null, both cutoff readings"}])
    # -- the peak shift: the rule changed after the numbers were seen --------------------------
    cases = [case_name(r) for r in vrhos]
    wmin = A.MAIN_PEAK_OMEGA_MIN
    readings, main = [], None
    for name, desc, om_min in (
            ("highest peak", "the highest maximum of the averaged vDOS at any omega (the "
             "thesis's words, the original rule)", 0.0),
            ("main peak", f"the highest maximum at omega >= {wmin:g}, where the frictionless "
             "peak lies (the rule adopted after the numbers were seen)", wmin)):
        vals, rep = A.vdos_peaks_paired(vd, cases, om_min)
        st, why = C.trend_end_to_end(vals, rep, "increasing")
        ses = jackknife_se(rep, axis=0)
        readings.append(C.reading(name, f"{desc}; {why}",
                                {f"rho={r:g}": float(v) for r, v in zip(vrhos, vals)},
                                {f"rho={r:g}": float(s) for r, s in zip(vrhos, ses)}, st))
        if om_min == 0.0:
            old = (vals, st)
        else:
            main = (vals, ses, rep, st)
    vals, ses, rep, st_main = main
    change = float(vals[-1] - vals[0])
    change_se = float(paired_se(rep[:, -1], rep[:, 0]))
    add("ch4.peak_shift", "Fig 4.1, Sect 4.3",
        "the highest vDOS peak moves up as rho grows (rho = " + ", ".join(f"{r:g}" for r in vrhos)
        + "): paired jackknife (the rho cases share the configurations); a step the other way "
        "by more than 3 paired SE disagrees. Readings: the highest peak (the thesis's words) "
        "and the main peak at omega >= 2 (at rho <= 0.2 a rotational peak at lower frequency "
        "is higher)", th["ch4.peak_shift"]["value"], readings[0]["ours"],
        readings[0]["uncertainty"],
        f"paired trend rule, k = {K:g}", C.combine_readings(readings),
        null="no shift: zero end-to-end change", null_value=0.0,
        null_rejected=bool(change > K * change_se), readings=readings, errata="errata-ch4-vdos",
        reason=("agrees for the main peak, disagrees for the highest peak: at rho = "
                + ", ".join(f"{r:g}: {v:.3f}" for r, v in zip(vrhos, old[0]) if v < old[0][0])
                + " the highest peak lies below the frictionless one"),
        history=[{"rule": "highest maximum at any omega; trend rule (every step up or within 2 SE, "
                          "end-to-end up by more than 2 SE, unpaired SEs)",
                  "result": f"disagrees ({old[1]} under the paired rule)",
                  "reason": "changed to the highest maximum at omega >= 2 (commit bb66063) after "
                            "the numbers were seen; now both rules are readings"},
                 {"rule": "highest maximum at omega >= 2; unpaired trend rule, k = 2",
                  "result": "agrees",
                  "reason": "issue 11: paired SEs and k = 3; both peak rules as readings"}])
    if 0.4 in vrhos:
        readings = []
        for name, smooth in ((f"running mean over {A.PEAK_SMOOTH_BINS} bins",
                              A.PEAK_SMOOTH_BINS), ("raw bins", 1)):
            g = vd["g"].sel(case=case_name(0.4)).values
            om = vd["omega"].values
            mean, se = A.jackknife(lambda idx: A._smooth(g[idx].mean(0), smooth), g.shape[0])
            idx, props = A.find_peaks(mean, prominence=0.0)
            order = np.argsort(props["prominences"])[::-1]
            i2 = order[1] if order.size > 1 else order[0]
            prom, pse = float(props["prominences"][i2]), float(se[idx][i2])
            st, why = C.exceeds_verdict(prom, pse) if order.size > 1 else ("disagrees", "one "
                                                                           "maximum")
            readings.append(C.reading(name, f"second most prominent maximum at omega = "
                                    f"{om[idx][i2]:.3f} (first at {om[idx][order[0]]:.3f}); "
                                    f"prominence {why}", prom, pse, st))
        add("ch4.second_peak", "Fig 4.1, Fig 4.6(b)",
            "the rho = 0.4 vDOS has a second maximum: the prominence of its second most "
            "prominent local maximum against the jackknife SE of g there",
            "second peak at rho = 0.4", readings[0]["ours"], readings[0]["uncertainty"],
            f"prominence > {K:g} SE", C.combine_readings(readings),
            null="a single maximum: zero prominence", null_value=0.0,
            null_rejected=readings[0]["status"] == "agrees", readings=readings)
    # -- VAFs at k d0 ~ 0.38 pi ----------------------------------------------------------------
    k42 = A.nearest_k(waves, A.K_FIG42)
    ki = int(np.argmin(np.abs(waves["k"].values - k42)))

    def fv(mode, rho, var):
        b = A.branch(waves, mode, rho)
        return float(b[var][ki]), float(b[var + "_unc"][ki])

    src = f"k d0 = {k42:.3f} = {k42 / np.pi:.3f} pi (thesis: ~0.38 pi)"
    wl1, wt1, wr1 = (fv(m, 1.0, "omega") for m in ("L", "TR", "RT"))
    gl1, gt1, gr1 = (fv(m, 1.0, "gamma") for m in ("L", "TR", "RT"))
    wl0, wt0 = fv("L", 0.0, "omega"), fv("TR", 0.0, "omega")
    gl0, gt0 = fv("L", 0.0, "gamma"), fv("TR", 0.0, "gamma")
    unc_note = ("uncertainty: fit SE (+) half the x-y difference, combined unpaired (the cases "
                "share one packing, so this overstates the SE of a difference); " + NO_THESIS_SE)

    def inequality(cid, source, desc, thesis, pairs, ours, unc):
        """``pairs``: (label, a, b) with a > b stated; a, b = (value, uncertainty)."""
        sts, whys = [], []
        for label, a, b in pairs:
            st, why = C.exceeds_verdict(a[0] - b[0], math.hypot(a[1], b[1]))
            sts.append(st)
            whys.append(f"{label}: {why}")
        st = C.all_of(sts)
        add(cid, source, f"{desc} ({src}); " + "; ".join(whys) + "; " + unc_note, thesis, ours,
            unc, f"each difference > {K:g} combined SE", st,
            null="no difference (each a - b = 0)", null_value=0.0,
            null_rejected=st == "agrees",
            tolerance_parts=C.tolerance(max(math.hypot(a[1], b[1]) for _, a, b in pairs)))

    both = ({"rho=0": [wl0[0], wt0[0]], "rho=1": [wl1[0], wt1[0]]},
            {"rho=0": [wl0[1], wt0[1]], "rho=1": [wl1[1], wt1[1]]})
    inequality("ch4.L_faster_than_TR", "Fig 4.2, Sect 4.3",
               "L oscillates faster than TR, frictionless and rho = 1",
               th["ch4.L_faster_than_TR"]["value"],
               [("rho=0", wl0, wt0), ("rho=1", wl1, wt1)], *both)
    inequality("ch4.friction_faster", "Fig 4.2, Sect 4.3",
               "L and TR oscillate faster with friction (rho = 1) than without; [L, TR]",
               th["ch4.friction_faster"]["value"], [("L", wl1, wl0), ("TR", wt1, wt0)], *both)
    inequality("ch4.friction_slower_decay", "Fig 4.2, Sect 4.3",
               "the L and TR VAFs decay more slowly with friction; [L, TR] gamma",
               th["ch4.friction_slower_decay"]["value"], [("L", gl0, gl1), ("TR", gt0, gt1)],
               {"rho=0": [gl0[0], gt0[0]], "rho=1": [gl1[0], gt1[0]]},
               {"rho=0": [gl0[1], gt0[1]], "rho=1": [gl1[1], gt1[1]]})
    inequality("ch4.rt_fastest", "Fig 4.2(c), Sect 4.3",
               "RT oscillates much faster than L and TR (rho = 1); [L, TR, RT] omega",
               th["ch4.rt_fastest"]["value"], [("RT-L", wr1, wl1), ("RT-TR", wr1, wt1)],
               [wl1[0], wt1[0], wr1[0]], [wl1[1], wt1[1], wr1[1]])
    inequality("ch4.rt_decays_faster", "Fig 4.2(c), Sect 4.3",
               "the RT VAF decays faster than the L and TR ones (rho = 1); [L, TR, RT] gamma",
               th["ch4.rt_decays_faster"]["value"], [("RT-L", gr1, gl1), ("RT-TR", gr1, gt1)],
               [gl1[0], gt1[0], gr1[0]], [gl1[1], gt1[1], gr1[1]])
    # -- the RT band at rho = 1 (Fig 4.3c, E35) ------------------------------------------------
    b = A.branch(waves, "RT", 1.0)
    ilo, ihi = int(np.nanargmin(b["omega"])), int(np.nanargmax(b["omega"]))
    lo, hi = float(b["omega"][ilo]), float(b["omega"][ihi])
    ulo, uhi = float(b["omega_unc"][ilo]), float(b["omega_unc"][ihi])
    glo, ghi = float(b["gamma"][ilo]), float(b["gamma"][ihi])
    wc_r1 = A.cutoff(vd, case_name(1.0))[0] if case_name(1.0) in vd["case"].values else hi
    null_band = (0.0, 0.0)
    band43, band44 = th["ch4.rt_band"], th["ch4.shoulder_rotational"]
    p43, p46 = figure_precision("Fig 4.3"), figure_precision("Fig 4.6")
    readings, t_parts = [], []
    for tname, entry, pfig in (("Sect 4.3 arrow 2.5-4.7 (Fig 4.3c)", band43, p43),
                               ("Sect 4.4 shoulder 3-4.6 (Fig 4.6a)", band44, p46)):
        for oname, edges in (("central frequencies", (lo, hi)),
                             ("widened by the half-widths gamma", (lo - glo, hi + ghi))):
            sts, whys, rejs = [], [], []
            for i, (w, u) in enumerate(zip(edges, (ulo, uhi))):
                t = C.tolerance(u, precision=max(pfig, printed(entry, i)))
                t_parts.append(t)
                st, rej, why = C.edge_verdict(w, entry["value"][i], t["value"], null_band[i], u)
                sts.append(st)
                rejs.append(rej)
                whys.append(f"{'lower' if i == 0 else 'upper'} edge: {why}")
            readings.append(C.reading(f"{tname}, {oname}",
                                    f"thesis {entry['value']}; " + "; ".join(whys),
                                    list(edges), [ulo, uhi], C.all_of(sts)))
    add("ch4.rt_band", "Fig 4.3(c), Sect 4.3; Fig 4.6(a), Sect 4.4",
        "range of the fitted RT frequencies omega_r(k) over k d0 = "
        f"{b['k'][0]:.3f} ... {b['k'][-1]:.3f} at rho = 1 (the optical-like band). The thesis "
        "states the band twice (Sect. 4.3: 2.5 to 4.7; Sect. 4.4: 3 to 4.6) and does not say "
        "how its arrow was placed: both statements, with central and linewidth-widened edges, "
        "are readings. Tolerance per edge: max(3 u, the printed digit, the figure's reading "
        f"precision); {NO_THESIS_SE}", band43["value"], [lo, hi], [ulo, uhi],
        "per edge, see readings", C.combine_readings(readings),
        null=("no optical-like band: an acoustic RT branch starting at omega = 0 (vDOS cutoff "
              f"at rho = 1: {wc_r1:.3f})"), null_value=list(null_band), null_rejected=True,
        readings=readings, tolerance_parts=t_parts[0], errata="errata-ch4-band",
        history=[{"rule": "each edge of [2.5, 4.7] within 0.05 + 3 u, central frequencies only",
                  "result": "disagrees",
                  "reason": "issue 11 (E35): the Sect. 4.4 range and the widened edges are "
                            "readings too"}])
    # -- long-wave sound speeds ----------------------------------------------------------------
    k0 = float(waves["k"].values[0])
    sts, ours_c, unc_c = [], {}, {}
    for r in (0.0, 1.0):
        bl, bt = A.branch(waves, "L", r), A.branch(waves, "TR", r)
        cl, ct = bl["omega"][0] / k0, bt["omega"][0] / k0
        ucl, uct = bl["omega_unc"][0] / k0, bt["omega_unc"][0] / k0
        sts.append(C.exceeds_verdict(cl - ct, math.hypot(ucl, uct))[0])
        ours_c[f"rho={r:g}"] = [float(cl), float(ct)]
        unc_c[f"rho={r:g}"] = [float(ucl), float(uct)]
    st = C.all_of(sts)
    add("ch4.sound_speeds", "Fig 4.3, Sect 4.3",
        f"c = omega/k at the smallest k (k d0 = {k0:.4f}): L faster than TR; [c_l, c_t]; "
        + unc_note, th["ch4.sound_speeds"]["value"], ours_c, unc_c,
        f"c_l - c_t > {K:g} combined SE", st, null="c_l = c_t", null_value=0.0,
        null_rejected=st == "agrees")
    # -- attenuation exponents -----------------------------------------------------------------
    p_exp = printed(th["ch4.gamma_exponent"])
    ranges = (A.GAMMA_FIT_K, *A.GAMMA_ALT_K)
    for mode, cid in (("L", "ch4.gamma_exponent_l"), ("TR", "ch4.gamma_exponent_t")):
        a, se_a, syst, n = A.attenuation_exponent(waves, mode, 1.0)
        u = float(np.hypot(se_a, syst))
        t = C.tolerance(u, precision=p_exp)
        readings = []
        for rng in ranges:
            f = A.fit_table(waves, mode, 1.0)
            ar, sr, nr = A.power_law(f["k"], f["gamma_fit"], f["gamma_unc"], rng)
            ur = u if rng == A.GAMMA_FIT_K else sr
            st, rej, why = C.edge_verdict(ar, 3.0, C.tolerance(ur, precision=p_exp)["value"], 4.0,
                                        ur)
            readings.append(C.reading(f"k d0 in [{rng[0]:g}, {rng[1]:g}]", f"{nr} points; " + why,
                                    float(ar), float(ur), st))
        add(cid, "Sect 4.4",
            f"exponent of gamma_{mode}(k) ~ k^a at rho = 1: weighted slope of log gamma vs log k "
            f"for {A.GAMMA_FIT_K[0]} <= k d0 <= {A.GAMMA_FIT_K[1]} ({n} wavenumbers); "
            f"u = fit SE (+) the largest change for the ranges {list(A.GAMMA_ALT_K)}. "
            f"Tolerance: the printed integer exponent (k^3: {p_exp:g}) or 3 u; {NO_THESIS_SE}",
            th["ch4.gamma_exponent"]["value"], a, u, t["value"], C.combine_readings(readings),
            null="the rival integer law k^4 (Rayleigh scattering in 3D; k^2 lies as far on the "
                 "other side)", null_value=4.0, null_rejected=True, readings=readings,
            tolerance_parts=t)
    readings = []
    for rng in ranges:
        vals, sts = [], []
        for mode in ("L", "TR"):
            f = A.fit_table(waves, mode, 0.0)
            ar, sr, _ = A.power_law(f["k"], f["gamma_fit"], f["gamma_unc"], rng)
            if rng == A.GAMMA_FIT_K:
                _, _, syst, _ = A.attenuation_exponent(waves, mode, 0.0)
                sr = float(np.hypot(sr, syst))
            tol = C.tolerance(sr, precision=p_exp)["value"]
            # the statement is "a is not 3": it holds when 3 is *not* within the tolerance
            st_in, _, _ = C.edge_verdict(ar, 3.0, tol, None, sr)
            st = {"disagrees": "agrees", "not decisive": "not decisive"}.get(st_in, "disagrees")
            if C.within(ar, 3.0, tol):
                st = "disagrees" if abs(abs(ar - 3.0) - tol) > K * sr else "not decisive"
            vals.append((float(ar), float(sr)))
            sts.append(st)
        readings.append(C.reading(f"k d0 in [{rng[0]:g}, {rng[1]:g}]", "[L, TR]",
                                [v[0] for v in vals], [v[1] for v in vals], C.all_of(sts)))
    add("ch4.gamma_exponent_frictionless", "Sect 4.4",
        "frictionless disks do not follow gamma ~ k^3 (same fits at rho = 0): for L and for TR, "
        f"|a - 3| beyond the tolerance max(3 u, {p_exp:g}); [L, TR]", "not k^3",
        readings[0]["ours"], readings[0]["uncertainty"], f"|a - 3| > max(3 u, {p_exp:g})",
        C.combine_readings(readings), null="k^3 holds without friction (a = 3)",
        null_value=3.0, null_rejected=True, readings=readings)
    # -- lattice model parameters (E31) --------------------------------------------------------
    fit = A.lattice_fit(waves)
    fits = [("primary", f"all k for rho >= {A.RHO_FULL_FIT:g}, k d0 <= pi/2 for every rho", fit),
            ("long waves only", "k d0 <= pi/2 for every rho", A.lattice_fit(waves, rho_full=99.0)),
            ("rho >= 1 only", "every k, rho >= 1", A.lattice_fit(waves, k_long=-1.0)),
            ("Eq 4.7 as printed", "primary points, the printed 300 rho coefficient",
             A.lattice_fit(waves, form="printed"))]
    desc_fit = (f"least squares of Eq 4.5 (corrected Eq 4.7) to {fit['n_rt']} fitted RT "
                f"frequencies: all k for rho >= {A.RHO_FULL_FIT:g}, k d0 <= pi/2 for every rho; "
                "the thesis does not say which points it fitted (readings); thesis SE 0: the "
                "thesis gives no fit uncertainty")
    for key, cid, null, null_words in (
            ("c_r", "ch4.c_r", 1.0, "no disorder prefactor: c_r = 1 (the lattice)"),
            ("l", "ch4.l", 0.5, "the Brillouin-zone estimate l = d0/2 the thesis starts from")):
        p = printed(th[cid])
        t = C.tolerance(fit["se_" + key], precision=p)
        readings = []
        for name, desc, ft in fits:
            tr = C.tolerance(ft["se_" + key], precision=p)["value"]
            st, rej, why = C.edge_verdict(ft[key], th[cid]["value"], tr, null, ft["se_" + key])
            readings.append(C.reading(name, f"{desc}; {why}", ft[key], ft["se_" + key], st))
        st0, rej0 = C.verdict(fit[key], th[cid]["value"], t["value"], null)
        add(cid, "Fig 4.4, Sect 4.4", desc_fit + f"; tolerance max(3 SE, printed {p:g})",
            th[cid]["value"], fit[key], fit["se_" + key], t["value"],
            C.combine_readings(readings), null=null_words, null_value=null, null_rejected=rej0,
            readings=readings, tolerance_parts=t, errata="errata-ch4-eq47")
    out.append(C.ClaimResult(
        id="ch4.c_t", chapter=CHAPTER, source="Figs 4.5, 4.7, Eq 4.4",
        description=(f"c_t of Eq 4.4 fitted to {fit['n_tr']} TR frequencies with k d0 <= pi/2 "
                     "(l fixed at the RT fit); the thesis gives no value"),
        thesis=None, ours=fit["c_t"], uncertainty=fit["se_c_t"], tolerance=None,
        status="not reproducible", reason="the thesis does not state c_t",
        null="none: there is no thesis value to test"))
    # -- model vs data (Fig 4.4) -----------------------------------------------------------------
    p44 = figure_precision("Fig 4.4")

    def long_wave_dev(c_r, ell):
        devs, tols, sts, null_ok = {}, {}, [], []
        for rho in A.rhos(waves):
            br = A.branch(waves, "RT", rho)
            m = (br["k"] <= A.K_LONG) & np.isfinite(br["omega"])
            model = lattice_dispersion(br["k"][m], rho, c_t=1.0, c_r=c_r, l=ell)[1]
            crystal = lattice_dispersion(br["k"][m], rho, c_t=1.0, c_r=1.0, l=ell)[1]
            d = np.abs(br["omega"][m] - model)
            i = int(np.argmax(d))
            tol = C.tolerance(float(br["omega_unc"][m][i]), precision=p44)["value"]
            st, _, _ = C.edge_verdict(float(d[i]), 0.0, tol, None, float(br["omega_unc"][m][i]))
            rej = not C.within(float(np.max(np.abs(br["omega"][m] - crystal))), 0.0, tol)
            devs[f"rho={rho:g}"], tols[f"rho={rho:g}"] = float(d[i]), tol
            sts.append(st)
            null_ok.append(rej)
        return devs, tols, C.all_of(sts), any(null_ok)

    devs, tols, st1, rej = long_wave_dev(fit["c_r"], fit["l"])
    devs2, _, st2, _ = long_wave_dev(th["ch4.c_r"]["value"], th["ch4.l"]["value"])
    readings = [C.reading("our fit", f"c_r = {fit['c_r']:.4f}, l = {fit['l']:.4f}", devs, None,
                          st1),
                C.reading("the thesis's parameters", "c_r = 0.73, l = 0.446 (the Fig 4.4 lines)",
                          devs2, None, st2)]
    add("ch4.long_wave_model", "Fig 4.4, Sect 4.4",
        "largest absolute deviation (1/t0) of the fitted RT frequencies from Eq 4.5 for "
        f"k d0 <= pi/2, per rho; tolerance max(3 u, Fig 4.4 reading precision {p44:g}); "
        + NO_THESIS_SE, th["ch4.long_wave_model"]["value"], devs, None, tols,
        C.combine_readings(readings),
        null="the lattice model without the disorder prefactor (c_r = 1)", null_value=None,
        null_rejected=rej, readings=readings,
        history=[{"rule": "every relative deviation <= 5 % (hand-set)", "result": "agrees",
                  "reason": "issue 11: absolute deviations against the Fig 4.4 reading "
                            "precision, with a null"}])
    # -- the drop at rho = 0.2 (Fig 4.5, E36) ----------------------------------------------------
    p45 = figure_precision("Fig 4.5")
    if 0.2 in A.rhos(waves):
        br = A.branch(waves, "RT", 0.2)
        steps = np.diff(br["omega"])
        ic = int(np.nanargmin(steps)) + 1  # first point after the largest drop: k > k_c
        kd, wd, ud = br["k"][ic:], br["omega"][ic:], br["omega_unc"][ic:]
        eq44_1 = lattice_dispersion(kd, 0.2, c_t=1.0, c_r=fit["c_r"], l=fit["l"])[0]
        eq45 = lattice_dispersion(kd, 0.2, c_t=fit["c_t"], c_r=fit["c_r"], l=fit["l"])[1]
        readings = []
        for j in range(len(kd) - 1, -1, -1):
            tol = C.tolerance(float(ud[j]), precision=p45)["value"]
            dropped = not C.within(wd[j], eq45[j], tol) and wd[j] < eq45[j]
            closer = abs(wd[j] - fit["c_t"] * eq44_1[j]) < abs(wd[j] - eq45[j])
            readings.append(C.reading(
                f"k d0 = {kd[j]:.3f}", f"Eq 4.4 {fit['c_t'] * eq44_1[j]:.4f}, Eq 4.5 "
                f"{eq45[j]:.4f}; below Eq 4.5 by {eq45[j] - wd[j]:.4g} (tolerance {tol:.3g})",
                [float(wd[j]), float(fit["c_t"] * eq44_1[j]), float(eq45[j])], float(ud[j]),
                "agrees" if dropped and closer else "disagrees"))
        add("ch4.rt_drop", "Fig 4.5, Sect 4.4",
            f"at rho = 0.2 the RT branch leaves Eq 4.5 and drops towards Eq 4.4 beyond k_c "
            f"(after the largest downward step, k d0 > {br['k'][ic - 1]:.3f}): each point "
            f"below Eq 4.5 by more than max(3 u, Fig 4.5 reading precision {p45:g}) and closer "
            "to Eq 4.4 (our c_t, c_r, l); [ours, Eq 4.4, Eq 4.5]",
            th["ch4.rt_drop"]["value"], readings[0]["ours"], readings[0]["uncertainty"],
            f"max(3 u, {p45:g})", C.combine_readings(readings),
            null="no drop: the RT branch stays on Eq 4.5", null_value=float(eq45[-1]),
            null_rejected=True, readings=readings, errata="errata-ch4-lattice")
        # which c_t? every value the thesis or the data allow
        t_tr = A.branch(waves, "TR", 0.2)
        m = (t_tr["k"] <= A.K_LONG) & np.isfinite(t_tr["omega"])
        ct02 = A.fit_tr_model(t_tr["k"][m], t_tr["omega"][m], t_tr["omega_unc"][m],
                              [0.2] * int(m.sum()), l=fit["l"])
        w8 = 1.0 / ud ** 2
        ct_drop = float((w8 * eq44_1 * wd).sum() / (w8 * eq44_1 ** 2).sum())
        c_ts = [("TR fit, every rho", "c_t fitted to the long-wave TR branch, k d0 <= pi/2, "
                 "every rho (primary)", fit["c_t"]),
                ("TR fit, rho = 0.2", "c_t fitted to the long-wave TR branch at rho = 0.2",
                 ct02[0]),
                ("c_t = c_r", "the one prefactor the thesis states (our c_r)", fit["c_r"]),
                ("c_t = 1", "no disorder prefactor (c_alpha <= 1 is the bound)", 1.0),
                ("fitted to the dropped RT points", "the c_t the dotted line of Fig 4.5(b) "
                 f"needs: one parameter fitted to the {len(kd)} points beyond k_c", ct_drop)]
        readings, parts = [], None
        null_dev = float(np.max(np.abs(eq45 - fit["c_t"] * eq44_1)))
        for name, desc, ct in c_ts:
            dev = np.abs(wd - ct * eq44_1)
            j = int(np.argmax(dev))
            t = C.tolerance(float(ud[j]), precision=p45)
            nd = float(np.max(np.abs(eq45 - ct * eq44_1)))
            st, rej, why = C.edge_verdict(float(dev[j]), 0.0, t["value"], nd, float(ud[j]))
            readings.append(C.reading(name, f"{desc}: c_t = {ct:.4f}; {why}", float(dev[j]),
                                    float(ud[j]), st))
            parts = parts or (t, rej)
        t, rej = parts
        add("ch4.rt_drop_eq44", "Fig 4.5, Sect 4.4",
            "after the drop the RT branch is 'well explained by' Eq 4.4: largest absolute "
            "deviation (1/t0) of the fitted omega_r beyond k_c (k d0 = "
            + ", ".join(f"{x:.3f}" for x in kd) + ") at rho = 0.2 from Eq 4.4; the thesis gives "
            f"no c_t, so every c_t the thesis or the data allow is a reading; tolerance max(3 u, "
            f"Fig 4.5 reading precision {p45:g}); " + NO_THESIS_SE,
            "well explained by Eq 4.4", readings[0]["ours"], readings[0]["uncertainty"],
            t["value"], C.combine_readings(readings),
            null="no drop: the RT branch stays on Eq 4.5", null_value=null_dev,
            null_rejected=rej, readings=readings, tolerance_parts=t, errata="errata-ch4-lattice",
            history=[{"rule": "relative deviation from Eq 4.4 with the TR c_t <= 5 % (hand-set), "
                              "largest k only", "result": "disagrees",
                      "reason": "issue 11 (E36): every c_t the thesis or the data allow as "
                                "readings, at the Fig 4.5 reading precision"}])
    # -- band edges (Fig 4.7) --------------------------------------------------------------------
    p47 = figure_precision("Fig 4.7")
    edges = A.band_edges_numerical(waves, vd)
    readings, null_rej = [], False
    for name, c_r in (("our c_r", fit["c_r"]), ("the thesis's c_r = 0.73", th["ch4.c_r"]["value"])):
        model0 = c_r * np.sqrt(40 * edges["rho"])
        printed0 = np.array([lattice_dispersion(0.0, r, c_t=1.0, c_r=c_r, l=fit["l"],
                                                form="printed")[1] for r in edges["rho"]])
        sts, devs = [], {}
        for r, w, u, m0, mp in zip(edges["rho"], edges["omega_r0"], edges["omega_r0_unc"],
                                   model0, printed0):
            tol = C.tolerance(float(u), precision=p47)["value"]
            st, _, _ = C.edge_verdict(float(w), float(m0), tol, None, float(u))
            st_null, _, _ = C.edge_verdict(float(mp), float(m0), tol, None, float(u))
            sts.append(st)
            devs[f"rho={r:g}"] = float(w - m0)
            null_rej = null_rej or (st_null == "disagrees" and name == "our c_r")
        readings.append(C.reading(name, "omega_r(smallest k) - c_r sqrt(40 rho) per rho", devs,
                                None, C.all_of(sts)))
    add("ch4.band_edges", "Fig 4.7, Sect 4.4",
        f"omega_r at the smallest k (k d0 = {waves['k'].values[0]:.4f}) against the model edge "
        f"c_r sqrt(40 rho), every rho: differences (1/t0); tolerance max(3 u, Fig 4.7 reading "
        f"precision {p47:g}); " + NO_THESIS_SE, th["ch4.band_edges"]["value"],
        readings[0]["ours"], None, f"max(3 u, {p47:g})", C.combine_readings(readings),
        null="the upper edge of Eq 4.7 as printed, c_r sqrt(37.35 rho): rejected where it "
             "misses at some rho", null_value=None, null_rejected=null_rej, readings=readings,
        history=[{"rule": "every relative deviation <= 5 % (hand-set)", "result": "agrees",
                  "reason": "issue 11: Fig 4.7 reading precision and a null"}])
    has_c = np.isfinite(edges["omega_c"])
    sts, whys = [], []
    for r, c, sc, w, u in zip(edges["rho"][has_c], edges["omega_c"][has_c],
                              edges["omega_c_unc"][has_c], edges["omega_r0"][has_c],
                              edges["omega_r0_unc"][has_c]):
        st, why = C.exceeds_verdict(c - w, math.hypot(sc, u))
        sts.append(st)
        whys.append(f"rho={r:g}: {why}")
    st = C.all_of(sts) if sts else "not reproducible"
    add("ch4.omega_c_above_r0", "Fig 4.7, Sect 4.4",
        "the vDOS cutoff omega_c lies above the numerical omega_r(0) at every rho, by more than "
        "3 combined SE (independent datasets); [omega_c, omega_r(0)]; " + "; ".join(whys),
        th["ch4.omega_c_above_r0"]["value"],
        {f"rho={r:g}": [float(c), float(w)] for r, c, w, h in
         zip(edges["rho"], edges["omega_c"], edges["omega_r0"], has_c) if h}, None,
        f"omega_c - omega_r(0) > {K:g} SE", st, null="omega_c = omega_r(0)", null_value=0.0,
        null_rejected=st == "agrees", reason=None if sts else "no vDOS at these rho",
        history=[{"rule": "omega_c + 3 SE > omega_r(0)", "result": "agrees",
                  "reason": "issue 11: that rule passed its own null (omega_c = omega_r(0))"}])
    sts = [C.exceeds_verdict(a - c, math.hypot(ua, uc))[0] for a, c, ua, uc in
           zip(edges["omega_r0"], edges["omega_r_kmax"], edges["omega_r0_unc"],
               edges["omega_r_kmax_unc"])]
    st = C.all_of(sts)
    add("ch4.no_crossing", "Fig 4.7, Sect 4.4",
        "the numerical RT edges never swap: omega_r at the smallest k stays above omega_r at the "
        "largest k for every rho, also below rho = 1/7 where the model's edges cross; "
        "[smallest k, largest k]", th["ch4.no_crossing"]["value"],
        {f"rho={r:g}": [float(a), float(c)] for r, a, c in
         zip(edges["rho"], edges["omega_r0"], edges["omega_r_kmax"])}, None,
        f"difference > {K:g} combined SE at every rho", st,
        null="the edges meet (zero difference) at some rho", null_value=0.0,
        null_rejected=st == "agrees")
    small = edges["rho"] < 1
    r_s, w_s, u_s = edges["rho"][small], edges["omega_r_kmax"][small], \
        edges["omega_r_kmax_unc"][small]
    a, se_a, _ = A.power_law(r_s, w_s, u_s, (0.0, 1.0 - 1e-9))
    model = band_edges(r_s, c_t=1.0, c_r=1.0)["omega_r_kmax"]
    a_model = float(np.polyfit(np.log(r_s), np.log(model), 1)[0]) if r_s.size >= 2 else np.nan
    # a slope read off the log-log inset: the Fig 4.7 reading precision at both ends
    # (no slope, and no precision, with fewer than two rho below 1: a small quick profile)
    p_slope = ((p47 / w_s[0] + p47 / w_s[-1]) / np.log(r_s[-1] / r_s[0])
               if r_s.size >= 2 else 0.0)
    t = C.tolerance(se_a, precision=float(p_slope))
    st, rej, why = C.edge_verdict(a, 0.5, t["value"], a_model, se_a)
    add("ch4.lower_edge_acoustic", "Fig 4.7, Sect 4.4",
        "for rho < 1 the lower RT edge (omega_r at the largest k) follows the acoustic law "
        "~ sqrt(10 rho) rather than the model's 2 c_r sqrt(3 rho + 1): weighted log-log slope "
        "over rho = " + ", ".join(f"{r:g}" for r in r_s) + f" (the model's lower edge has "
        f"slope {a_model:.3f} there); tolerance max(3 SE, the slope precision of a reading of "
        f"Fig 4.7 to {p47:g} at both ends, {p_slope:.3f}); {why}", 0.5, a, se_a, t["value"], st,
        null="the model's lower edge 2 c_r sqrt(3 rho + 1)", null_value=a_model,
        null_rejected=rej, tolerance_parts=t,
        history=[{"rule": "|a - 1/2| <= 0.05 (hand-set), closer to 1/2 than to the model",
                  "result": "agrees", "reason": "issue 11: a slope SE and the Fig 4.7 "
                                                "reading precision"}])
    # -- eigenvector energies (Fig 4.6a) ---------------------------------------------------------
    sel = modes.sel(case=case_name(1.0))
    cnt, ksum, qsum = (sel[v].values for v in ("count", "K_sum", "Q_sum"))  # (realization, bin)
    om = modes["omega"].values
    nr = cnt.shape[0]

    def ratio(mask, idx):
        return qsum[idx][:, mask].sum() / ksum[idx][:, mask].sum()

    def ratio_se(mask):
        reps = [ratio(mask, np.setdiff1d(np.arange(nr), [i])) for i in range(nr)]
        return float(jackknife_se(np.array(reps))) if nr > 1 else np.nan

    low = om < 1.5
    r_low, s_low = ratio(low, np.arange(nr)), ratio_se(low)
    readings = []
    for name, entry in (("Sect 4.4 shoulder 3-4.6", band44), ("Sect 4.3 RT band 2.5-4.7", band43)):
        lo_b, hi_b = entry["value"]
        band = (om >= lo_b) & (om <= hi_b)
        r_b, s_b = ratio(band, np.arange(nr)), ratio_se(band)
        st1, w1 = C.exceeds_verdict(r_b - 1.0, s_b)
        st2, w2 = C.exceeds_verdict(1.0 - r_low, s_low)
        readings.append(C.reading(name, f"Q/K - 1 in the band: {w1}; 1 - Q/K below 1.5: {w2}",
                                [float(r_b), float(r_low)], [s_b, s_low], C.all_of([st1, st2])))
    add("ch4.shoulder_rotational", "Fig 4.6(a), Sect 4.4",
        f"rho = 1, {modes.attrs['realizations']} configurations: Q/K (rotational over "
        "translational energy, summed over the modes) in the shoulder and below omega = 1.5; "
        "SE: delete-one-configuration jackknife; [Q/K in the shoulder, Q/K below 1.5]",
        band44["value"], readings[0]["ours"], readings[0]["uncertainty"],
        f"Q/K - 1 > {K:g} SE in the shoulder, 1 - Q/K > {K:g} SE below 1.5",
        C.combine_readings(readings), null="Q = K (no owner): Q/K = 1", null_value=1.0,
        null_rejected=readings[0]["status"] == "agrees", readings=readings)
    return out
