"""The one way to reach ``data/thesis/``: values transcribed from the thesis, each file naming
its source (thesis page, table or figure) in its header or ``source`` field.

Nothing computed lives there; nothing outside this module builds its path.
"""

from __future__ import annotations

import json
from pathlib import Path

__all__ = ["THESIS_DIR", "THESIS_REFERENCE", "thesis_path", "load_json", "load_csv"]

#: The replicated thesis (as in CITATION.cff), for the ``references`` attribute of every dataset.
THESIS_REFERENCE = ("R.K. Shrivastava, Towards Stochastic and Deterministic Modeling of "
                    "Mechanical Waves in Disordered Media, PhD thesis, University of Twente "
                    "(2018), doi:10.3990/1.9789036546171")

#: ``<repository>/data/thesis`` (the package is used from its source tree).
THESIS_DIR = Path(__file__).resolve().parent.parent / "data" / "thesis"


def thesis_path(name: str) -> Path:
    """Path of the transcribed file ``name`` (ValueError listing the files if it is absent)."""
    path = THESIS_DIR / name
    if not path.is_file():
        known = sorted(p.name for p in THESIS_DIR.glob("*")) if THESIS_DIR.is_dir() else []
        raise ValueError(f"no transcribed thesis file {name!r} in {THESIS_DIR}; "
                         f"available: {known}")
    return path


def load_json(name: str):
    """A transcribed JSON file, parsed."""
    with open(thesis_path(name), encoding="utf-8") as f:
        return json.load(f)


def load_csv(name: str):
    """A transcribed CSV table as a pandas DataFrame (``#`` lines give its source)."""
    import pandas as pd

    return pd.read_csv(thesis_path(name), comment="#")
