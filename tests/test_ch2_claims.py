"""Chapter 2 key numbers on the committed thesis-profile data: P0 and the ordered-chain rows of
Tables 2.4 and 2.6 (the deterministic checks of the method). The generic claim checks (status
baseline, errata anchors) are in tests/test_claims.py."""

from __future__ import annotations

import pytest

from granwave_core import claims as C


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
