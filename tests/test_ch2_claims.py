"""Chapter 2 claims on the committed thesis-profile data.

A claim that regresses fails here: every claim's status must equal the status recorded in
``tests/claims_status.json`` (update that file only together with an errata entry or a fix),
and every disagreement must point at an anchor that exists on the errata page.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from granwave_core import claims as C

ROOT = Path(__file__).resolve().parents[1]
STATUS_FILE = Path(__file__).with_name("claims_status.json")


@pytest.fixture(scope="module")
def results():
    return C.evaluate("thesis", chapters=[2])


@pytest.fixture(scope="module")
def by_id(results):
    return {r.id: r for r in results}


def test_p0_from_the_code_beside_the_thesis(by_id):
    r = by_id["ch2.P0"]
    assert r.thesis == pytest.approx(170.667)
    assert r.ours == pytest.approx(2 * 257 / 3, abs=1e-3)  # 171.333: fixed walls, N = 256
    assert "2N/3" in r.description and r.errata == "errata-p0"


@pytest.mark.parametrize("particle", [150, 200, 220])
def test_ordered_chain_rows_of_table_2_4_within_0_0005(by_id, particle):
    r = by_id[f"ch2.T2.4.{particle}.xi0"]
    assert r.status == "agrees", (r.thesis, r.ours)
    assert max(abs(a - b) for a, b in zip(r.thesis, r.ours)) <= 0.0005


@pytest.mark.parametrize("pair", ["130-137", "150-157", "220-227", "240-247"])
def test_ordered_chain_rows_of_table_2_6(by_id, pair):
    r = by_id[f"ch2.T2.6.{pair}.xi0"]
    assert max(abs(a - b) for a, b in zip(r.thesis, r.ours)) <= 0.0005


def test_every_disagreement_has_an_erratum(results):
    text = (ROOT / "book" / "errata.md").read_text(encoding="utf-8")
    anchors = set(re.findall(r"^\((errata-[a-z0-9-]+)\)=", text, flags=re.M))
    for r in results:
        if r.status == "disagrees":
            assert r.errata in anchors, f"{r.id}: errata anchor {r.errata!r} missing"
        if r.status == "not reproducible":
            assert r.reason, r.id


def test_statuses_match_the_recorded_baseline(results):
    recorded = json.loads(STATUS_FILE.read_text())
    now = {r.id: r.status for r in results}
    changed = {k: (recorded.get(k), v) for k, v in now.items() if recorded.get(k) != v}
    missing = sorted(set(recorded) - set(now))
    assert not changed and not missing, f"changed (recorded, now): {changed}; missing: {missing}"


def test_claims_json_has_the_documented_fields(results):
    recs = json.loads(C.to_json(results))
    for rec in recs:
        for key in ("id", "chapter", "source", "description", "thesis", "ours", "uncertainty",
                    "tolerance", "status"):
            assert key in rec
        assert rec["status"] in ("agrees", "disagrees", "not reproducible")
