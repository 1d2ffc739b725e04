"""Every TOML example in docs/ is valid, and every whole scenario or sweep file among them
loads: a reader can copy it and run it. (A block that is a fragment, one table of a file,
is only checked to be TOML.)"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import pytest

from railbridge.io.crossing_file import crossing_from_document
from railbridge.io.scenario_file import scenario_from_document
from railbridge.studies.sweep import plan_sweep, split_sweep_document

DOCS = Path(__file__).resolve().parents[2] / "docs"
BLOCKS = [
    (path.name, index, match.group(1))
    for path in sorted(DOCS.glob("*.md"))
    for index, match in enumerate(
        re.finditer(r"```toml\n(.*?)```", path.read_text(encoding="utf-8"), re.S)
    )
]


@pytest.mark.parametrize(("page", "index", "block"), BLOCKS, ids=lambda v: str(v)[:20])
def test_toml_example_loads(page: str, index: int, block: str) -> None:
    document = tomllib.loads(block)
    if "grid" in document:
        base, grid = split_sweep_document(document)
        assert plan_sweep(base, grid).cases, f"{page} block {index}: a sweep with no case"
    elif "run" in document and "structure" in document:
        crossing_from_document(document)
    elif "run" in document:
        scenario_from_document(document)


def test_the_pages_have_examples() -> None:
    """The parametrised test above would pass on no blocks at all: there are some."""
    assert len(BLOCKS) >= 5
