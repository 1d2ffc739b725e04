"""Scenario files: the shipped examples load, and bad files fail with a one-line error."""

from __future__ import annotations

from pathlib import Path

import pytest

from railbridge.cli.main import main
from railbridge.errors import InputError
from railbridge.io.scenario_file import load_scenario
from railbridge.io.units import to_si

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


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.stem)
def test_bad_scenario_gets_one_line_naming_the_field(
    path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    expected = path.read_text().splitlines()[0].removeprefix("# expect: ").strip()
    assert main(["run", str(path), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("railbridge: error: ")
    assert err.count("\n") == 0
    assert expected in err, err
