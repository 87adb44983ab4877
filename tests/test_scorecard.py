"""The scorecard accounts for every figure and table of the thesis (granwave_core.scorecard)."""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd
import pytest

from granwave_core import scorecard as S
from granwave_core.figures import FIGURES

THESIS_TEXT = Path(os.environ.get("GRANWAVE_THESIS_TEXT",
                                  "/work/shared/thesis/shrivastava-2018-thesis.txt"))
# captions lost in the text copy; the thesis text names them (Sect. 2.2.6)
LOST_CAPTIONS = {"Table 2.1", "Table 2.3"}


@pytest.fixture(scope="module")
def inventory():
    return S.read_inventory()


@pytest.fixture(scope="module")
def table():
    return S.items()


@pytest.mark.skipif(not THESIS_TEXT.exists(), reason=f"thesis text not found at {THESIS_TEXT} "
                    "(set GRANWAVE_THESIS_TEXT)")
def test_inventory_matches_thesis_captions(inventory):
    text = THESIS_TEXT.read_text()
    captions = S.thesis_captions(text)
    assert len(captions) == len(set(captions)), "a caption appears twice in the thesis text"
    ids = set(inventory["id"])
    assert set(captions) - ids == set(), "thesis captions without an inventory row"
    assert ids - set(captions) == LOST_CAPTIONS, "inventory rows without a thesis caption"
    for item in LOST_CAPTIONS:
        assert item in text  # mentioned in the text although the caption was lost


def test_caption_parser_finds_figures_tables_and_appendix_items():
    text = ("Figure 1.1: Modes.\nsome text Figure 2.5: not a caption\n  Table 2.2: Unscaled\n"
            "Figure D.1: Particle chain\nTable 4.1 : no colon directly\n")
    assert S.thesis_captions(text) == ["Figure 1.1", "Table 2.2", "Figure D.1"]


def test_inventory_rows_are_well_formed(inventory):
    assert list(inventory.columns) == ["id", "chapter", "caption", "same_as", "status", "reason"]
    assert inventory["id"].is_unique
    assert set(inventory["status"]) <= set(S.INVENTORY_STATUSES)
    for r in inventory.itertuples(index=False):
        assert r.id.split(" ")[1].split(".")[0] == r.chapter, r.id
        assert r.caption.strip(), r.id
        assert r.caption.count("$") % 2 == 0, f"{r.id}: unbalanced math in the short caption"
        assert bool(r.status) == bool(r.reason.strip()), f"{r.id}: status and reason go together"
        if r.same_as:
            assert r.same_as in set(inventory["id"]), r.id


def test_every_registered_figure_is_in_the_inventory(inventory):
    ids = set(inventory["id"])
    for fig_id in FIGURES:
        drawn = S.figure_items(fig_id)
        if not drawn:
            assert fig_id in S.BOOK_ONLY_FIGURES, f"{fig_id} draws no thesis figure"
        assert set(drawn) <= ids, fig_id
    for item in S.TABLES:
        assert item in ids, item


def test_figure_ids_parse():
    assert S.figure_items("fig2_5") == ["Figure 2.5"]
    assert S.figure_items("fig5_17_18_sim") == ["Figure 5.17", "Figure 5.18"]
    assert S.figure_items("fig1_dispersion") == []


def test_no_problems_and_every_non_regenerated_item_has_a_reason(table):
    assert S.problems() == []
    assert set(table["status"]) <= set(S.STATUSES)
    for r in table.itertuples(index=False):
        if r.status != "regenerated":
            assert r.reason.strip(), r.id
        else:
            assert r.made_by and r.page, r.id


def test_counts_add_up(table, inventory):
    c = S.counts(table)
    assert list(c) == list(S.STATUSES)
    assert sum(c.values()) == len(inventory) == len(table)
    for status in S.STATUSES:
        assert c[status] == int((table["status"] == status).sum())


def test_status_is_derived_from_the_code(inventory):
    """Removing a figure from the registry turns its item into an error, registering a planned
    item makes it regenerated, and a partly-regenerated item keeps its reason."""
    figs = {k: v for k, v in FIGURES.items() if k != "fig2_5"}
    tab = S.items(figures=figs).set_index("id")
    assert tab.loc["Figure 2.5", "status"] == "missing"
    assert any("Figure 2.5" in p for p in S.problems(figures=figs))
    more = dict(FIGURES, fig4_1=(lambda *a: None, ()))
    tab = S.items(figures=more).set_index("id")
    assert tab.loc["Figure 4.1", "status"] == "regenerated"
    assert tab.loc["Figure 4.2", "status"] == "not yet regenerated"
    # fig4_1 is registered but no book page calls it yet: reported
    assert any("Figure 4.1" in p and "no book page" in p for p in S.problems(figures=more))
    tab = S.items().set_index("id")
    assert tab.loc["Figure 5.17", "status"] == "partly regenerated"
    assert "unpublished" in tab.loc["Figure 5.17", "reason"]
    assert tab.loc["Figure 1.3", "status"] == "regenerated"  # same as Figure 5.1
    assert tab.loc["Figure 1.3", "page"].split(", ")[0] == "ch1"


def test_book_pages_only_count_calls_in_code_cells(tmp_path):
    (tmp_path / "a.md").write_text("text fig2_5( here\n```{code-cell} python\nx = 1\n```\n")
    (tmp_path / "b.md").write_text("```{code-cell} python\nF.fig2_5(ds);\n```\n")
    (tmp_path / "c.md").write_text("```{code-cell} python\nF.fig2_50(ds);\n```\n")
    assert S.book_pages("fig2_5", tmp_path) == ["b"]


def test_bad_inventory_status_is_reported(inventory):
    bad = inventory.copy()
    bad.loc[bad["id"] == "Figure 1.1", "status"] = "lost"
    assert any("inventory status" in p for p in S.problems(inventory=bad))
    blank = inventory.copy()
    blank.loc[blank["id"] == "Figure 1.1", ["status", "reason"]] = ""
    assert any(p.startswith("Figure 1.1") for p in S.problems(inventory=blank))
    assert isinstance(S.items(inventory=blank), pd.DataFrame)
