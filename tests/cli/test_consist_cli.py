"""Vehicle presets and consists on the command line: ``railbridge presets`` lists them,
``railbridge run FILE --train CONSIST`` runs a crossing with one, bad input is one line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from railbridge.cli.main import main
from railbridge.cli.run_command import structure_train
from railbridge.errors import InputError
from railbridge.io.units import KIP

CROSSING = """[structure]
preset = "uppal1990-open-deck-trestle"
[train]
preset = "uppal1990-test-train-2"
vehicles = 2
[run]
speed = "60 mph"
time_step = "2 ms"
"""


def test_presets_lists_the_vehicles_with_axles_weight_and_source(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["presets"]) == 0
    lines = capsys.readouterr().out.splitlines()
    at = next(i for i, line in enumerate(lines) if line.split()[:1] == ["freight-286k-loaded"])
    # 286,000 lb in kips of force with the standard g the preset is written with
    assert "4 axles" in lines[at + 1] and "(286.0 kips)" in lines[at + 1]
    assert lines[at + 2].split()[0] == "source:" and "AAR" in lines[at + 2]
    assert any(line.split()[:1] == ["uppal1990-train2-cn5608-locomotive"] for line in lines)


def test_presets_json_gives_each_vehicles_weight(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["presets", "--json"]) == 0
    listed = {entry["name"]: entry for entry in json.loads(capsys.readouterr().out)}
    loco = listed["loco-6axle"]
    assert loco["kind"] == "vehicle" and loco["summary"]["axles"] == 6
    # 6 x 72 kip; the body mass is written to 0.01 kg: 1e-6
    assert loco["summary"]["weight_n"] == pytest.approx(432 * KIP, rel=1e-6)


def test_presets_show_prints_a_vehicles_values_with_their_sources(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["presets", "show", "freight-286k-loaded"]) == 0
    out = capsys.readouterr().out
    assert "vehicle.trucks[0].wedges.friction_coefficient" in out
    assert "assumed (no public data for this car's body)" in out
    assert main(["presets", "show", "cooper-e80", "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert "not part of this preset" in shown["sources"]["vehicle.axle_loads"]


def test_run_takes_a_consist_for_a_crossing_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    file = tmp_path / "crossing.toml"
    file.write_text(CROSSING, encoding="utf-8")
    code = main(["run", str(file), "--train", "cooper-e80 + 2 x cooper-e80", "--json", "--quiet"])
    assert code == 0
    record = json.loads(capsys.readouterr().out)["scenario"]
    # the consist replaced the file's preset, and the file's vehicles = 2 still applies
    assert record["train"] == "cooper-e80 + 2 x cooper-e80 (first 2)"
    assert record["vehicles"] == 2


def test_the_train_option_replaces_preset_or_consist_and_keeps_vehicles() -> None:
    table = {"preset": "uppal1990-test-train-2", "vehicles": 2}
    assert structure_train("loco-6axle + 2 x freight-286k-loaded", table) == {
        "vehicles": 2,
        "consist": "loco-6axle + 2 x freight-286k-loaded",
    }
    assert structure_train("uppal1990-test-train-1", {"consist": "loco-6axle"}) == {
        "preset": "uppal1990-test-train-1"
    }
    with pytest.raises(InputError, match="--train"):
        structure_train("loco-6axle", {"vehicles": [{"kind": "moving-force"}]})


@pytest.mark.parametrize(
    ("value", "says"),
    [
        ("loco-6axle + 3 x freight-999k", "--train: got 'freight-999k'; expected a train preset"),
        ("0 x loco-6axle", "--train: got '0 x loco-6axle'; expected a train preset"),
        ("", "--train: got ''"),
    ],
)
def test_a_bad_train_option_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], value: str, says: str
) -> None:
    file = tmp_path / "crossing.toml"
    file.write_text(CROSSING, encoding="utf-8")
    assert main(["run", str(file), "--train", value, "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("railbridge: error: ") and "\n" not in err
    assert says in err, err


def test_a_vehicle_preset_on_the_thesis_span_says_where_it_runs(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """The thesis's span model takes its train presets only; naming a vehicle preset there
    gets one line that also says where vehicle presets run."""
    code = main(["run", "--bridge", "uppal1990-open-deck-s2", "--train", "loco-6axle"])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1
    assert "vehicle presets and consists run over a [structure]" in err
