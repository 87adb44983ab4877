"""Chapter 5 claims: width exponents, the effect of v0, peak velocities."""

from __future__ import annotations

import json

import numpy as np

from granwave_core.analysis import ch2 as A2
from granwave_core.analysis import ch5 as A
from granwave_core.claims import ClaimResult, trend, trend_paired

CHAPTER = 5
LAWS = (-2 / 3, -1 / 2)
PARTICLES = (100, 200, 400)


def thesis_scalars() -> dict:
    with open(A2.THESIS_DIR / "ch5_claims.json") as f:
        return {c["id"]: c for c in json.load(f)["claims"]}


def _u(se, syst):
    return float(np.hypot(se, syst))


def claims(get) -> list[ClaimResult]:
    th = thesis_scalars()
    fr = get("ch5_fronts")
    q, se, syst = A.width_exponent(fr)
    lo, hi = A.FIT_RANGE
    rng_txt = (f"slope of log W vs log i for {lo} <= i <= {hi}; uncertainty = jackknife SE "
               f"(+) the largest change for fit ranges {list(A.ALT_RANGES)}")
    out = []

    def qv(xi, v0=0.1):
        c = A.case_name(xi, v0)
        return float(q.sel(case=c)), _u(float(se.sel(case=c)), float(syst.sel(case=c)))

    # -- which law: -2/3 (ordered and weak disorder) -----------------------------------------
    for xi, cid in ((0.0, "ch5.W_exp.xi0"), (0.1, "ch5.W_exp.xi0.1"), (0.2, "ch5.W_exp.xi0.2")):
        val, unc = qv(xi)
        d23, d12 = abs(val - LAWS[0]), abs(val - LAWS[1])
        ok = d23 + 3 * unc < d12
        out.append(ClaimResult(
            id=cid, chapter=CHAPTER, source="Fig 5.8",
            description=(f"W ~ i^q with q = -2/3 at xi = {xi:g}, v0 = 0.1 ({rng_txt}); rule: q "
                         "closer to -2/3 than to -1/2 by more than 3 uncertainties; "
                         f"q + 2/3 = {val + 2 / 3:+.4f}"),
            thesis=-2 / 3, ours=val, uncertainty=unc,
            tolerance="|q + 2/3| + 3 u < |q + 1/2|", status="agrees" if ok else "disagrees",
            errata=None if ok else "errata-ch5-width"))
    val, unc = qv(0.5)
    ok = LAWS[0] - 3 * unc < val < LAWS[1] + 3 * unc
    out.append(ClaimResult(
        id="ch5.W_exp.xi0.5", chapter=CHAPTER, source="Fig 5.8",
        description=f"at xi = 0.5 the exponent lies between -2/3 and -1/2 ({rng_txt})",
        thesis=th["ch5.W_exp.range"]["value"], ours=val, uncertainty=unc,
        tolerance="-2/3 - 3u < q < -1/2 + 3u", status="agrees" if ok else "disagrees",
        errata=None if ok else "errata-ch5-width"))
    xis = (0.0, 0.1, 0.2, 0.5)
    vals = [qv(x)[0] for x in xis]
    ses = [float(se.sel(case=A.case_name(x, 0.1))) for x in xis]
    ok, why = trend(vals, ses, "increasing")
    out.append(ClaimResult(
        id="ch5.W_exp_trend", chapter=CHAPTER, source="Fig 5.8, Sect 5.6",
        description="the width exponent increases towards -1/2 as xi grows (v0 = 0.1)",
        thesis="increasing towards -1/2", ours={f"xi={x:g}": v for x, v in zip(xis, vals)},
        uncertainty={f"xi={x:g}": s for x, s in zip(xis, ses)}, tolerance="trend rule: " + why,
        status="agrees" if ok else "disagrees", errata=None if ok else "errata-ch5-width"))
    # -- v0 has no effect on W ----------------------------------------------------------------
    for xi in (0.0, 0.2):
        rows = [(v0, *qv(xi, v0)) for v0 in (0.001, 0.01, 0.1)]
        spread = max(r[1] for r in rows) - min(r[1] for r in rows)
        unc = float(np.sqrt(sum(r[2] ** 2 for r in rows)))
        ok = spread <= 3 * unc
        out.append(ClaimResult(
            id=f"ch5.W_v0_independent.xi{xi:g}", chapter=CHAPTER, source="Fig 5.9",
            description=(f"v0 has no effect on W: exponents for v0 = 0.001, 0.01, 0.1 at "
                         f"xi = {xi:g} (same chains for every v0); spread {spread:.4f}"),
            thesis=th["ch5.W_v0_independent"]["value"], ours={f"v0={r[0]:g}": r[1] for r in rows},
            uncertainty={f"v0={r[0]:g}": r[2] for r in rows},
            tolerance="spread <= 3 (quadrature sum of uncertainties)",
            status="agrees" if ok else "disagrees", errata=None if ok else "errata-ch5-v0"))
    # -- peak velocity -------------------------------------------------------------------------
    v, vjk = A.peak_velocity_replicates(fr)

    def vals_reps(cs, p):
        return ([float(v.sel(case=c, particle=p)) for c in cs],
                np.stack([vjk.sel(case=c, particle=p).values for c in cs], axis=1))

    res, allok = {}, True
    for p in PARTICLES:
        cs = [A.case_name(x, 0.1) for x in xis]
        ok, _ = trend_paired(*vals_reps(cs, p), "decreasing")
        res[f"i={p}"] = [round(float(v.sel(case=c, particle=p)), 5) for c in cs]
        allok &= ok
    out.append(ClaimResult(
        id="ch5.vpeak_decreases_xi", chapter=CHAPTER, source="Fig 5.10",
        description="v_peak = i / t_peak decreases with xi (xi = 0, 0.1, 0.2, 0.5; v0 = 0.1) at "
                    "particles 100, 200, 400",
        thesis="decreasing", ours=res, uncertainty="jackknife SE of paired differences",
        tolerance="trend rule on paired differences (same chains at every xi)",
        status="agrees" if allok else "disagrees",
        errata=None if allok else "errata-ch5-vpeak"))
    res, allok = {}, True
    for xi in (0.0, 0.2):
        for p in PARTICLES:
            cs = [A.case_name(xi, v0) for v0 in (0.001, 0.01, 0.1)]
            vals, reps = vals_reps(cs, p)
            ok, _ = trend_paired(vals, reps, "decreasing")
            res[f"xi={xi:g}, i={p}"] = f"{(vals[-1] / vals[0] - 1) * 100:+.3f} %"
            allok &= ok
    out.append(ClaimResult(
        id="ch5.vpeak_decreases_v0", chapter=CHAPTER, source="Fig 5.11",
        description="v_peak decreases slightly as v0 grows from 0.001 to 0.1 (relative change "
                    "shown) at xi = 0 and 0.2, particles 100, 200, 400",
        thesis=th["ch5.vpeak_decreases_v0"]["value"], ours=res,
        uncertainty="jackknife SE of paired differences",
        tolerance="trend rule on paired differences (same chains for every v0)",
        status="agrees" if allok else "disagrees",
        errata=None if allok else "errata-ch5-vpeak"))
    res, allok = {}, True
    for c in fr["case"].values:
        vv = [float(v.sel(case=c, particle=p)) for p in (8, 48, 200)]
        res[str(c)] = [round(x, 4) for x in vv]
        allok &= vv[0] < vv[1] < vv[2]
    out.append(ClaimResult(
        id="ch5.acceleration", chapter=CHAPTER, source="Figs 5.10, 5.11",
        description="the peak accelerates away from the source: v_peak(8) < v_peak(48) < "
                    "v_peak(200) in every case",
        thesis=th["ch5.acceleration"]["value"], ours=res, uncertainty=None,
        tolerance="strict order", status="agrees" if allok else "disagrees",
        errata=None if allok else "errata-ch5-vpeak"))
    return out
