"""Every scenario file in examples/ builds its scenario (a sweep file: every case of its grid).

The README and the documentation point users at these files; a file that no longer parses
after a change of the format would fail here rather than in a user's hands. Building the
scenario runs every check of the model, but no simulation, so this takes well under a second.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from railbridge.io.crossing_file import crossing_from_document
from railbridge.io.scenario_file import read_scenario_file, scenario_from_document
from railbridge.model import Scenario
from railbridge.solve.crossing import check_mesh
from railbridge.studies.sweep import case_document, grid_cases

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))


def test_there_are_example_files() -> None:
    assert EXAMPLES, "examples/*.toml is empty"


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda path: path.stem)
def test_example_file_builds_its_scenarios(path: Path) -> None:
    document = read_scenario_file(path)
    if "structure" in document:  # a multi-span crossing (docs/structures.md)
        scenario = crossing_from_document(document)
        check_mesh(scenario)
        return
    grid = document.pop("grid", None)
    if grid is None:
        assert isinstance(scenario_from_document(document), Scenario)
        return
    cases = grid_cases(grid)
    assert cases, f"{path.name}: the grid has no case"
    for case in cases:
        assert isinstance(scenario_from_document(case_document(document, case)), Scenario)
