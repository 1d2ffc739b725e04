"""Multi-span scenario documents: the examples parse, every bad input is one line naming
its field (railbridge.io.crossing_file, railbridge.io.structure_file)."""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path
from typing import Any

import pytest

from railbridge.errors import InputError
from railbridge.io.crossing_file import crossing_from_document
from railbridge.solve.crossing import check_mesh

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
BASE = {
    "structure": {"preset": "uppal1990-open-deck-trestle"},
    "train": {"preset": "uppal1990-test-train-2"},
    "run": {"speed": "30 mph"},
}


@pytest.mark.parametrize("name", ["trestle-open-deck-four-span.toml", "trestle-ballast-deck.toml"])
def test_examples_parse(name: str) -> None:
    document = tomllib.loads((EXAMPLES / name).read_text(encoding="utf-8"))
    scenario = crossing_from_document(document)
    assert scenario.structure.track is not None
    check_mesh(scenario)


def test_preset_overrides_merge_key_by_key() -> None:
    document = copy.deepcopy(BASE)
    document["structure"]["bents"] = {"stiffness": "2e8 N/m"}
    scenario = crossing_from_document(document)
    bent = scenario.structure.supports[1]
    assert bent.stiffness == pytest.approx(2e8)
    assert bent.cap_mass == pytest.approx(200.0)  # the preset's, kept


def change(path: str, value: Any) -> dict[str, Any]:
    document = copy.deepcopy(BASE)
    target = document
    keys = path.split(".")
    for key in keys[:-1]:
        target = target.setdefault(key, {})
    target[keys[-1]] = value
    return document


TRACK = {
    "rail_flexural_rigidity": "5.46e6 N*m^2",
    "rail_mass_per_length": "60 kg/m",
    "deck_stiffness": "3e8 N/m^2",
    "approach_modulus": ["1124 psi", "1124 psi"],
    "approach_lengths": ["10 m", "10 m"],
}

CASES = [
    (change("bridge", {}), "scenario.bridge"),
    (change("run.sped", "30 mph"), "run.sped"),
    ({**BASE, "run": {}}, "run.speed"),
    (change("run.spectral_radius", 1.5), "spectral_radius"),
    (change("run.initial", "moving"), "initial"),
    (change("run.initial", "static"), "initial"),
    (
        change("structure.track", TRACK) | {"run": {"speed": "30 mph", "initial": "static"}},
        "approach_lengths[0]",
    ),
    (change("structure.chord", {"layot": "lapped"}), "structure.chord.layot"),
    (change("structure.chord.layout", "zigzag"), "structure.chord.layout"),
    (change("structure.bents.kind", "pier"), "structure.bents.kind"),
    (change("structure.bents.stiffness", "-1 N/m"), "stiffness"),
    (change("structure.spans", ["14 ft", "-3 ft"]), "structure.spans[1]"),
    (change("structure.preset", "no-such-bridge"), "structure"),
    (change("structure.track", {**TRACK, "approach_modulus": ["1 psi"]}), "approach_modulus"),
    (change("structure.elements_per_span", 0), "elements_per_span"),
    (change("train.vehicles", 9), "train.vehicles"),
    (change("train.preset", "no-such-train"), "train"),
    (change("run.speed", "5000 mph"), "speed"),
    (change("run.time_step", "-1 ms"), "time_step"),
]


@pytest.mark.parametrize(("document", "field"), CASES, ids=[field for _, field in CASES])
def test_bad_input_is_one_line(document: dict[str, Any], field: str) -> None:
    with pytest.raises(InputError) as caught:
        crossing_from_document(document)
    message = str(caught.value)
    assert field in message
    assert "\n" not in message


def test_a_mesh_coarser_than_the_axles_is_refused() -> None:
    # Train 2's shortest axle spacing is a truck's wheelbase; one element per 11.5 ft span
    # is longer than that.
    scenario = crossing_from_document(change("structure.elements_per_span", 1))
    with pytest.raises(InputError, match=r"elements_per_span\[0\].*shortest axle spacing"):
        check_mesh(scenario)
