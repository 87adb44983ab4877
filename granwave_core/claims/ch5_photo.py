"""Chapter 5, Sect. 5.4-5.5: the photoelastic experiments (thesis values) and a simulation.

The experimental numbers (fits ``F_p = a exp(-b p)`` of the measured peak forces, Figs 5.17b,
5.18b) come from unpublished photographs and force measurements: each is a claim with status
"not reproducible". Separately, and labelled as such, the thesis's own 1D Hertz model is run for
a 12-particle monodisperse and an alternating big / small chain (dataset ``ch5_photo_sim``) to
ask whether the model shows the steeper decay the experiment reports.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from granwave_core.claims import ClaimResult

CHAPTER = 5
THESIS_FILE = Path(__file__).resolve().parents[2] / "data" / "thesis" / "ch5_photoelastic.json"
SIM_CLAIM = "ch5.photo_sim.decay_steeper_bidisperse"
SIM_ERRATA = "errata-photo-sim"
K_SE = 2.0   # the difference must exceed K_SE combined fit standard errors
REASON = ("experimental: the photographs (Figs 5.12-5.16) and the measured contact forces "
          "(Figs 5.17a, 5.18a) of the photoelastic chains are not published, so the fit cannot "
          "be recomputed; the value is reported as the thesis gives it")


def thesis_values() -> dict:
    with open(THESIS_FILE) as f:
        return {c["id"]: c for c in json.load(f)["claims"]}


def sim_summary(sim, pmax: int | None = None) -> dict:
    """Fitted b (and SE, a) of the two simulated chains over p = 1..pmax, and the comparison."""
    pmax = int(sim.attrs["claim_pmax"]) if pmax is None else int(pmax)
    out = {}
    for chain in ("mono", "bi"):
        s = sim.sel(chain=chain, pmax=pmax)
        out[chain] = dict(a=float(s["fit_a"]), b=float(s["fit_b"]), b_se=float(s["fit_b_se"]))
    diff = out["bi"]["b"] - out["mono"]["b"]
    se = math.hypot(out["bi"]["b_se"], out["mono"]["b_se"])
    out.update(pmax=pmax, diff=diff, diff_se=se, steeper=bool(diff > K_SE * se))
    return out


def claims(get) -> list[ClaimResult]:
    th = thesis_values()
    out: list[ClaimResult] = []
    for cid in ("ch5.photo.mono_a", "ch5.photo.mono_b", "ch5.photo.bi_a", "ch5.photo.bi_b"):
        c = th[cid]
        out.append(ClaimResult(
            id=cid, chapter=CHAPTER, source=c["source"],
            description=(f"photoelastic experiment, {c['chain']} chain ({c['discs']}): "
                         f"coefficient {c['coefficient']} of the fit F_p = a exp(-b p) of the "
                         "peak force over 12 discs"),
            thesis=c["value"], ours=None, uncertainty=None, tolerance=None,
            status="not reproducible", reason=REASON))
    c = th["ch5.photo.decay_steeper_bidisperse"]
    out.append(ClaimResult(
        id=c["id"], chapter=CHAPTER, source=c["source"],
        description="photoelastic experiment: the exponential decay of the peak force is "
                    "steeper for the bidisperse chain than for the monodisperse one",
        thesis=c["value"], ours=None, uncertainty=None, tolerance=None,
        status="not reproducible", reason=REASON))
    # -- the simulation -------------------------------------------------------------------------
    sim = get("ch5_photo_sim")
    s = sim_summary(sim)
    out.append(ClaimResult(
        id=SIM_CLAIM, chapter=CHAPTER, source="Sect 5.5, Figs 5.17b, 5.18b",
        description=(
            "SIMULATION, not the experiment: in the thesis's 1D Hertz sphere model (Eq 5.3, "
            "stiffness Eq B.7; the experiment used 2D discs), 12 particles between fixed walls, "
            f"impulse v0 = {sim.attrs['v0']:g} on particle 1 (no contact opens), the decay rate "
            "b of the first-lobe peak dynamic force on each particle's far-side contact, fitted "
            f"as a exp(-b p) over p = 1..{s['pmax']}, is larger for the alternating big/small "
            f"chain (radius ratio {sim.attrs['radius_ratio']:g}, masses ~ r^3, mean 1) than "
            "for the monodisperse chain"),
        thesis={"b_mono": th["ch5.photo.mono_b"]["value"], "b_bi": th["ch5.photo.bi_b"]["value"]},
        ours={"b_mono": s["mono"]["b"], "b_bi": s["bi"]["b"], "b_bi - b_mono": s["diff"]},
        uncertainty={"b_mono": s["mono"]["b_se"], "b_bi": s["bi"]["b_se"],
                     "b_bi - b_mono": s["diff_se"]},
        tolerance=(f"b_bi - b_mono > {K_SE:g} combined fit SE (SE from the fit residuals: "
                   "misfit of the exponential, the runs are deterministic)"),
        status="agrees" if s["steeper"] else "disagrees",
        errata=None if s["steeper"] else SIM_ERRATA))
    return out
