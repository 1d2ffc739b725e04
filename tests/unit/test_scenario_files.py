"""Scenario files: the shipped examples load, and bad files fail with a one-line error."""

from __future__ import annotations

import argparse
import shlex
import time
from pathlib import Path

import pytest

from railbridge.cli.main import build_parser, main
from railbridge.cli.run_command import default_notes, print_default_notes, scenario_from_arguments
from railbridge.errors import InputError
from railbridge.io.scenario_file import load_scenario, read_scenario_file, scenario_from_document
from railbridge.io.units import to_si
from railbridge.model import STANDARD_GRAVITY, THESIS_GRAVITY
from railbridge.presets import preset_gravity, span_table

ROOT = Path(__file__).resolve().parents[2]
BAD = sorted((ROOT / "tests" / "data" / "bad_scenarios").glob("*.toml"))


def test_units_are_converted_to_si() -> None:
    assert to_si("speed", "50 mph", "speed") == pytest.approx(22.352)
    assert to_si("length", "138 in", "length") == pytest.approx(3.5052)
    assert to_si("pressure", "1.65e6 psi", "pressure") == pytest.approx(1.137635e10, rel=1e-6)
    with pytest.raises(InputError, match="speed"):
        to_si("speed", "50 kg", "speed")


def test_examples_load() -> None:
    fifty = load_scenario(ROOT / "examples" / "open-deck-50mph.toml")
    assert fifty.speed == pytest.approx(22.352)
    assert fifty.span.name == "uppal1990-open-deck-s2"
    twelve = load_scenario(ROOT / "examples" / "twelve-vehicle-train-40-segments.toml")
    assert len(twelve.train.vehicles) == 12
    assert twelve.span.segments == 40
    # Eq. 4.1: two 6648 lbf/in springs in series give the table's 3324 lbf/in.
    assert twelve.train.vehicles[0].wheel_stiffness == pytest.approx(3324 * 175.126835, rel=1e-6)
    assert all(v.wheel_damping > 0 for v in twelve.train.vehicles)


def _header(path: Path) -> tuple[str, list[str]]:
    """The ``# expect:`` text of a corpus file and the options of its ``# args:`` line.

    Read as bytes: some corpus files are not UTF-8 on purpose.
    """
    lines = path.read_bytes().decode("utf-8", "replace").splitlines()
    expected = lines[0].removeprefix("# expect: ").strip()
    options = lines[1].removeprefix("# args:") if lines[1].startswith("# args:") else ""
    arguments = shlex.split(options)
    return expected, arguments


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.stem)
def test_bad_scenario_gets_one_line_naming_the_field(
    path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    expected, arguments = _header(path)
    started = time.monotonic()
    assert main(["run", str(path), "--quiet", *arguments]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("railbridge: error: ")
    assert err.count("\n") == 0
    assert "Traceback" not in err
    assert expected in err, err
    # Refused before any long work: the slowest case (a 1000-vehicle train built and
    # rejected) takes well under a second; 20 s allows for a loaded CI machine.
    assert time.monotonic() - started < 20.0


def _run_arguments(*argv: str) -> argparse.Namespace:
    return build_parser().parse_args(["run", *argv])


def test_bridge_and_train_options_replace_the_presets_and_keep_the_file_overrides(
    tmp_path: Path,
) -> None:
    file = tmp_path / "s.toml"
    file.write_text(
        '[bridge]\npreset = "uppal1990-open-deck-s2"\nsegments = 20\ndamping_ratio = 0.03\n'
        '[train]\npreset = "uppal1990-test-train-2"\nvehicles = 2\n[run]\nspeed = "30 mph"\n'
    )
    arguments = _run_arguments(
        str(file), "--bridge", "uppal1990-ballast-deck-s3", "--train", "uppal1990-test-train-1"
    )
    scenario = scenario_from_arguments(arguments)
    # S3's 144 in span (Table 4.1) with the file's 20 segments and 3 % damping ...
    assert scenario.span.length == pytest.approx(144 * 0.0254, rel=1e-12)
    assert (scenario.span.segments, scenario.span.damping_ratio) == (20, 0.03)
    # ... and the first two vehicles of train 1 (the file's vehicles = 2).
    assert [v.name for v in scenario.train.vehicles] == [
        "Locomotive CN 5516",
        "Open-top hopper car CN 090151",
    ]
    assert default_notes(arguments) == []


def test_defaults_are_announced(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    file = tmp_path / "speed-only.toml"
    file.write_text('[run]\nspeed = "50 mph"\n')
    arguments = _run_arguments(str(file))
    assert default_notes(arguments) == [
        "no [bridge] given; using the preset uppal1990-open-deck-s2",
        "no [train] given; using the preset uppal1990-test-train-2",
    ]
    print_default_notes(arguments)
    assert capsys.readouterr().err.splitlines() == [
        "railbridge: note: no [bridge] given; using the preset uppal1990-open-deck-s2",
        "railbridge: note: no [train] given; using the preset uppal1990-test-train-2",
    ]
    only_train = _run_arguments("--train", "uppal1990-test-train-1", "--speed", "10 mph")
    assert default_notes(only_train) == [
        "no [bridge] given; using the preset uppal1990-open-deck-s2"
    ]


def test_vehicles_option_keeps_the_first_of_a_files_own_train() -> None:
    arguments = _run_arguments(
        str(ROOT / "examples" / "twelve-vehicle-train-40-segments.toml"), "--vehicles", "3"
    )
    assert len(scenario_from_arguments(arguments).train.vehicles) == 3
    with pytest.raises(InputError, match="--vehicles"):
        scenario_from_arguments(
            _run_arguments(
                str(ROOT / "examples" / "twelve-vehicle-train-40-segments.toml"), "--vehicles", "13"
            )
        )


PRESETS = {
    "bridge": {"preset": "uppal1990-open-deck-s2"},
    "train": {"preset": "uppal1990-test-train-2"},
    "run": {"speed": "50 mph"},
}
BEAM = {
    "bridge": {
        "type": "single-beam",
        "length": "25 m",
        "flexural_rigidity": "8e9 N*m^2",
        "mass_per_length": "10000 kg/m",
    },
    "train": {"type": "moving-forces", "forces": ["100 kN"]},
    "run": {"speed": "50 m/s"},
}


def test_thesis_presets_run_with_the_thesis_gravity() -> None:
    # The presets state g = 386.4 in/s^2 (the thesis's program), exactly THESIS_GRAVITY; the
    # relative tolerance of 1e-15 is the rounding of pint's 386.4 * 0.0254.
    assert scenario_from_document(PRESETS).gravity == pytest.approx(THESIS_GRAVITY, rel=1e-15)
    # A bridge preset alone decides it too (its deck load is a weight: w/g is its mass).
    own_train = {**PRESETS, "train": {"type": "sprung-mass", "mass": "20 t", "stiffness": "3 MN/m"}}
    assert scenario_from_document(own_train).gravity == pytest.approx(THESIS_GRAVITY, rel=1e-15)
    # Without presets: standard gravity; run.gravity always wins.
    assert scenario_from_document(BEAM).gravity == STANDARD_GRAVITY
    given = {**PRESETS, "run": {"speed": "50 mph", "gravity": "9.81 m/s^2"}}
    assert scenario_from_document(given).gravity == 9.81


def test_preset_tables_do_not_carry_gravity_as_a_field() -> None:
    # gravity is the preset's metadata, not a span or train field: a scenario cannot set it
    # in [bridge], and the preset's table (used to build it) does not hold it.
    assert "gravity" not in span_table("uppal1990-open-deck-s2")
    assert preset_gravity("uppal1990-open-deck-s2", "bridge") == "386.4 in/s^2"
    assert preset_gravity("uppal1990-test-train-2-table-4.2", "train") == "386.4 in/s^2"
    assert preset_gravity("no-such-preset", "train") == ""
    with pytest.raises(InputError, match=r"bridge\.gravity"):
        scenario_from_document({**PRESETS, "bridge": {**PRESETS["bridge"], "gravity": "1 m/s^2"}})


def test_a_byte_order_mark_is_allowed(tmp_path: Path) -> None:
    file = tmp_path / "bom.toml"
    file.write_bytes(b"\xef\xbb\xbf" + b'[run]\nspeed = "50 mph"\n')
    assert read_scenario_file(file) == {"run": {"speed": "50 mph"}}
