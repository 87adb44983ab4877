"""The claims registry on the committed thesis-profile data, every chapter.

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
    return C.evaluate("thesis")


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


def test_claim_ids_are_unique(results):
    ids = [r.id for r in results]
    assert len(ids) == len(set(ids))


def test_claims_json_has_the_documented_fields(results):
    recs = json.loads(C.to_json(results))
    for rec in recs:
        for key in ("id", "chapter", "source", "description", "thesis", "ours", "uncertainty",
                    "tolerance", "status"):
            assert key in rec
        assert rec["status"] in ("agrees", "disagrees", "not reproducible")
