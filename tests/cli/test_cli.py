"""The command line, called through main([...])."""

from __future__ import annotations

import json
import shlex
from pathlib import Path

import pytest

from railbridge.cli.main import main
from railbridge.model import THESIS_GRAVITY
from railbridge.results.describe import railbridge_version

ROOT = Path(__file__).resolve().parents[2]


def test_presets_lists_the_four_thesis_presets(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["presets"]) == 0
    out = capsys.readouterr().out
    for name in (
        "uppal1990-test-train-1",
        "uppal1990-test-train-2",
        "uppal1990-ballast-deck-s3",
        "uppal1990-open-deck-s2",
    ):
        assert name in out


def test_run_json_has_the_summary_keys(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(
        [
            "run",
            "--bridge",
            "uppal1990-open-deck-s2",
            "--train",
            "uppal1990-test-train-2",
            "--speed",
            "50 mph",
            "--json",
        ]
    )
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    for key in (
        "midspan_displacement_max_m",
        "midspan_static_displacement_max_m",
        "midspan_acceleration_max_m_s2",
        "midspan_acceleration_min_m_s2",
        "midspan_wheel_load_max_n",
        "dynamic_displacement_factor",
        "dynamic_load_factor",
    ):
        assert len(data[key]) == 2
    # Eq. 4.10 for the card values (10 lumped segments) with the presets' g = 386.4 in/s^2:
    # f1 = 28.73 Hz for one chord (docs/errata.md); 0.01 Hz is the rounding of that value.
    assert data["fundamental_frequency_hz"] == pytest.approx(28.73, abs=0.01)
    assert 1.0 < data["dynamic_displacement_factor"][0] < 1.3
    # The scenario echoed as run. The mile is 1609.344 m exactly, so 50 mph is 22.352 m/s
    # exactly, and pint's conversion of "50 mph" gives that double (a measured fact; 1e-15
    # allows one rounding of the mph value computed back from it).
    scenario = data["scenario"]
    assert scenario["speed_m_s"] == 22.352
    assert scenario["speed_mph"] == pytest.approx(50.0, rel=1e-15)
    assert scenario["bridge"]["name"] == "uppal1990-open-deck-s2"
    assert scenario["bridge"]["description"].startswith("Open-deck timber trestle span S2")
    assert scenario["bridge"]["single_beam"] is False
    assert scenario["train"]["name"] == "uppal1990-test-train-2"
    assert (scenario["train"]["vehicles"], scenario["train"]["axles"]) == (4, 16)
    # The defaults of the scenario format (docs/scenario-format.md): 1 ms, Newmark's average
    # acceleration (beta 1/4, gamma 1/2), the thesis presets' g (386.4 in/s^2, thesis
    # Appendix data cards), the preset's ten segments.
    assert scenario["time_step_s"] == 0.001
    assert scenario["segments"] == 10
    assert scenario["integrator"] == {"method": "newmark", "beta": 0.25, "gamma": 0.5}
    assert scenario["fidelity"] == "physical"
    assert scenario["gravity_m_s2"] == pytest.approx(THESIS_GRAVITY, rel=1e-15)
    assert scenario["solver"] == "fast"
    assert scenario["steps"] == data["steps"]
    assert data["railbridge_version"] == railbridge_version()
    assert data["written"] == []


def test_run_legacy_options(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(
        [
            "run",
            "--speed",
            "50 mph",
            "--vehicles",
            "1",
            "--fidelity",
            "dytmopn-1990",
            "--gravity",
            "386.4 in/s^2",
            "--json",
        ]
    )
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    # Table 4.4 (i), locomotive alone at 50 mph: 4.04 / 4.05 mm.
    assert data["midspan_displacement_max_m"][0] * 1000 == pytest.approx(4.04, rel=0.01)


def test_run_example_scenario_file(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    plot = tmp_path / "run.png"
    code = main(["run", str(ROOT / "examples" / "open-deck-50mph.toml"), "--plot", str(plot)])
    assert code == 0
    assert "max displacement" in capsys.readouterr().out
    assert plot.stat().st_size > 1000


@pytest.mark.parametrize(
    ("arguments", "field"),
    [
        (["run", "--speed", "0 mph"], "run.speed"),
        (["run", "--speed", "50 kg"], "run.speed"),
        (["run", "--speed", "50"], "run.speed"),
        (["run", "--speed", "50 mph", "--bridge", "no-such-span"], "bridge"),
        (
            ["run", "--speed", "50 mph", "--segments", "40", "--fidelity", "dytmopn-1990"],
            "span.segments",
        ),
        (["run", "--speed", "50 mph", "--vehicles", "9"], "train.vehicles"),
        (["run", "--speed", "50 mph", "--damping", "-0.1"], "bridge.damping_ratio"),
    ],
)
def test_bad_input_is_one_line_naming_the_field(
    capsys: pytest.CaptureFixture[str], arguments: list[str], field: str
) -> None:
    assert main(arguments) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert field in err
    assert "Traceback" not in err


@pytest.mark.parametrize(
    ("arguments", "named"),
    [
        (["run", "--integrator", "euler"], "--integrator"),
        (["run", "--speed"], "--speed"),
        (["field", "calibrate", "--max-evaluations", "x"], "--max-evaluations"),
        (["field", "calibrate", "--seats", "loose"], "--seats"),
        (["field"], "ACTION"),
        (["no-such-command"], "COMMAND"),
    ],
)
def test_usage_errors_are_one_line_naming_the_option(
    capsys: pytest.CaptureFixture[str], arguments: list[str], named: str
) -> None:
    """argparse's own errors (a bad choice, a missing value) are one line like railbridge's,
    naming the option and where to read the usage, not the usage block."""
    assert main(arguments) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert named in err and "--help" in err
    assert not err.startswith("usage")


def test_reproduce_json_rows(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert (
        main(["reproduce", "--tables", "4.8", "--json", "--workers", "1", "--out", str(tmp_path)])
        == 0
    )
    rows = json.loads(capsys.readouterr().out)["rows"]
    assert {row["table"] for row in rows} == {"4.8"}
    assert set(rows[0]) == {
        "table",
        "case",
        "column",
        "quantity",
        "unit",
        "thesis",
        "dytmopn_1990",
        "physical",
    }
    newmark = next(
        r
        for r in rows
        if r["case"] == "Newmark beta"
        and r["column"] == "left rail"
        and r["quantity"] == "maximum midspan displacement"
    )
    # Table 4.8 (b): 5.20 mm for the left rail with Newmark's method.
    assert newmark["dytmopn_1990"] == pytest.approx(5.20, rel=0.01)
    assert (tmp_path / "table-4.8.csv").exists()
    assert len(list(tmp_path.glob("*.png"))) == 4


def test_twelve_vehicles_forty_segments_with_suspension_damping(
    capsys: pytest.CaptureFixture[str],
) -> None:
    example = ROOT / "examples" / "twelve-vehicle-train-40-segments.toml"
    assert main(["run", str(example), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["steps"] > 9000
    # 40 lumped segments: f1 within 0.1 % of beam theory (see test_span_matrices) and above
    # the 10-segment value of 28.72 Hz.
    assert 28.72 < data["fundamental_frequency_hz"] < 29.0
    # The run must be dynamic but sane (DDF and DLF between 1 and 1.5; with the undamped
    # average-acceleration rule this case diverges, see the example's comment).
    for key in ("dynamic_displacement_factor", "dynamic_load_factor"):
        assert all(1.0 < value < 1.5 for value in data[key]), (key, data[key])


def test_field_reproduce_json_and_out(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # The JSON contract, every table its "done when" names among the regenerated
    # rows, Table 3.12's other values among the compared ones, and the CSV files.
    import csv

    out = tmp_path / "tables"
    assert main(["field", "reproduce", "--json", "--out", str(out)]) == 0
    document = json.loads(capsys.readouterr().out)
    keys = {"table", "case", "column", "quantity", "unit", "thesis", "railbridge"}
    assert all(set(row) == keys for row in document["rows"] + document["compared"])
    regenerated = {row["table"] for row in document["rows"]}
    assert {"3.2", "3.9", "3.12", "3.13", "3.14", "5.1", "5.3", "5.6"} <= regenerated
    assert {row["table"] for row in document["compared"]} == {"3.12"}
    assert "5.2" in document["not_regenerated"]
    written = list(csv.DictReader((out / "regenerated.csv").read_text().splitlines()))
    assert len(written) == len(document["rows"])
    assert (out / "compared.csv").exists() and (out / "not-regenerated.csv").exists()


def test_field_static_single_wheel_closed_form(capsys: pytest.CaptureFixture[str]) -> None:
    # Train 2 on a simple 11'-3" span: the largest midspan moment is that of its heaviest
    # wheel alone at midspan (the next axle is 9 ft behind), P L / 4 with P = 126,900 lb / 4
    # (Table 3.1): 31,725 lb x 135 in / 4 (exact: the envelope places each wheel at the
    # section).
    lbf, inch = 4.4482216152605, 0.0254
    code = main(
        [
            "field",
            "static",
            "--spans",
            "135 in",
            "--modulus",
            "1.75e6 psi",
            "--inertia",
            "10095.04 in^4",
            "--json",
        ]
    )
    assert code == 0
    result = json.loads(capsys.readouterr().out)
    p, length = 31725 * lbf, 135 * inch
    assert result["moment_n_m"][1] == pytest.approx(p * length / 4, rel=1e-9)
    rigidity = 1.75e6 * lbf / inch**2 * 10095.04 * inch**4
    # The largest deflection is under hopper CN 090151's trailing truck (103,760 lb / 4 per
    # wheel, axles 68 in apart) straddling midspan: 2 P b (3 L² - 4 b²) / (48 E I) with
    # b = (135 - 68) / 2 in; 1e-5 covers the 2.5 mm step (a second-order error at the top).
    hopper, b = 25940 * lbf, (135 - 68) / 2 * inch
    straddle = 2 * hopper * b * (3 * length**2 - 4 * b**2) / (48 * rigidity)
    assert straddle > p * length**3 / (48 * rigidity)
    assert result["deflection_m"][1] == pytest.approx(straddle, rel=1e-5)
    assert main(["field", "static", "--spans", "12 ft", "--joints", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "joints" in err


SINGLE_BEAM = ROOT / "examples" / "moving-force-single-beam.toml"


def test_single_beam_reports_one_beam_and_the_whole_force(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # The example's 100 kN force is prescribed (no vehicle dynamics), so the largest load next
    # to midspan is 100 kN and DLF = 1; 1e-12 covers the force carried as two wheel weights
    # F/(2g) times g. Both rails lie on the one beam: one value per quantity, no chord of
    # zeros, and a DDF that is a number.
    assert main(["run", str(SINGLE_BEAM), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["single_beam"] is True
    assert data["scenario"]["bridge"]["single_beam"] is True
    assert data["midspan_wheel_load_max_n"] == [pytest.approx(100e3, rel=1e-12)]
    assert data["static_wheel_load_max_n"] == [pytest.approx(100e3, rel=1e-12)]
    assert data["dynamic_load_factor"] == [pytest.approx(1.0, rel=1e-12)]
    # Fryba's series at speed parameter 0.5: dynamic amplification 1.7054 (the example's
    # comment, docs/verification.md); 0.2 % covers the 80-segment, 1.1 ms discretisation
    # (measured 0.04 % off).
    assert data["dynamic_displacement_factor"] == [pytest.approx(1.7054, rel=2e-3)]
    for key in ("midspan_displacement_max_m", "midspan_acceleration_max_m_s2"):
        assert len(data[key]) == 1
    assert main(["run", str(SINGLE_BEAM), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "chord 2" not in text and "nan" not in text
    assert "max axle load                100.00 kN" in text


def test_a_wheel_crossing_the_midspan_window_between_steps_is_still_recorded(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # With 14.422 ms steps the force (x = V k dt) is never within one segment (0.3125 m) of
    # midspan at a step, the nearest sample being 0.364 m away: the rule "on a segment next to
    # midspan" alone recorded nothing and printed nan, as a 2000-segment mesh did. The window
    # is at least V dt / 2 = 0.404 m, so the 100 kN force is recorded (exact, as above).
    import numpy as np

    from railbridge.io.scenario_file import read_scenario_file, scenario_from_document
    from railbridge.post.midspan import midspan_segment_mask

    document = read_scenario_file(str(SINGLE_BEAM))
    document["run"]["time_step"] = "14.422 ms"
    scenario = scenario_from_document(document)
    x = scenario.speed * scenario.time_step * np.arange(scenario.step_count + 1)
    assert not midspan_segment_mask(scenario.span, x).any()
    assert main(["run", str(SINGLE_BEAM), "--time-step", "14.422 ms", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["midspan_wheel_load_max_n"] == [pytest.approx(100e3, rel=1e-12)]
    assert data["notes"] == []


def test_histories_files_have_every_history_with_units(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    import pandas as pd

    csv = tmp_path / "histories.csv"
    arguments = ["run", "--speed", "50 mph", "--vehicles", "1", "--histories", str(csv)]
    assert main([*arguments, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["written"] == [str(csv)]
    frame = pd.read_csv(csv)
    # One row per instant (steps + 1). Columns: time; 9 interior nodes x 2 chords x 4
    # quantities; 1 vehicle x 3 body freedoms x 3 quantities; 4 axles x 2 wheels; 2 midspan.
    assert len(frame) == data["steps"] + 1
    assert frame.shape[1] == 1 + 9 * 2 * 4 + 3 * 3 + 8 + 2
    for column in (
        "time_s",
        "chord1_node5_displacement_m",
        "chord2_node9_acceleration_m_s2",
        "chord1_node5_static_displacement_m",
        "vehicle1_bounce_m",
        "vehicle1_pitch_velocity_rad_s",
        "vehicle1_roll_acceleration_rad_s2",
        "vehicle1_axle4_rail2_load_n",
        "midspan_rail1_wheel_load_n",
    ):
        assert column in frame.columns
    # Node 5 of 10 segments is midspan: its largest displacement is the summary's, written
    # and read back as decimal text (1e-12: pandas writes 17 significant digits).
    peak = frame["chord1_node5_displacement_m"].max()
    assert peak == pytest.approx(data["midspan_displacement_max_m"][0], rel=1e-12)
    assert frame["time_s"].iloc[-1] == pytest.approx(data["steps"] * 0.001, rel=1e-12)

    parquet = tmp_path / "histories.parquet"
    assert main(["run", "--speed", "50 mph", "--vehicles", "1", "--histories", str(parquet)]) == 0
    captured = capsys.readouterr()
    assert f"histories written to {parquet} ({data['steps'] + 1} rows)" in captured.out
    # Not a terminal: progress comes as whole lines, never a carriage return.
    assert "\r" not in captured.err and "running: 100 %" in captured.err
    import pyarrow.parquet as pq

    table = pq.read_table(parquet)
    assert table.num_rows == data["steps"] + 1 and table.column_names == list(frame.columns)
    stored = json.loads(table.schema.metadata[b"railbridge"])
    assert stored["speed_m_s"] == 22.352 and stored["train"]["vehicles"] == 1


def test_parquet_without_pyarrow_is_one_line(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    import railbridge.results.describe as describe

    monkeypatch.setattr(describe, "find_spec", lambda name: None)
    path = tmp_path / "h.parquet"
    assert main(["run", "--speed", "50 mph", "--histories", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "pip install pyarrow" in err and "--histories" in err


def test_progress_off_a_terminal_is_a_line_every_tenth(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from railbridge.cli.progress import Progress

    # The reference loop reports every 2 % of the steps (steps // 50) and then 1.0; capsys's
    # stderr is not a terminal.
    progress = Progress("running")
    for step in range(1, 51):
        progress(step / 50)
    progress(1.0)
    lines = capsys.readouterr().err.splitlines()
    assert lines == [f"running: {percent:3d} %" for percent in range(10, 101, 10)]
    counter = Progress("reproduce")
    for done in range(1, 21):
        counter.count(done, 20)
    lines = capsys.readouterr().err.splitlines()
    assert lines == [f"reproduce: {done}/20 runs" for done in range(2, 21, 2)]


def test_history_plot_shows_both_chords(tmp_path: Path) -> None:
    from railbridge.io.scenario_file import scenario_from_document
    from railbridge.plotting.histories import plot_midspan
    from railbridge.solve.simulate import simulate

    document = {
        "bridge": {"preset": "uppal1990-open-deck-s2"},
        "train": {"preset": "uppal1990-test-train-2", "vehicles": 1},
        "run": {"speed": "50 mph"},
    }
    figure = plot_midspan(simulate(scenario_from_document(document)))
    top, bottom = figure.axes
    for axes in (top, bottom):
        chords = [line for line in axes.get_lines() if line.get_label().startswith("chord")]
        assert len(chords) == 2
        # Chord 1 solid below chord 2 dashed: chord 1 shows between the dashes.
        assert chords[0].get_linestyle() == "-" and chords[1].get_linestyle() != "-"
        assert chords[0].get_zorder() < chords[1].get_zorder()
        assert axes.get_legend() is not None


def test_run_plot_reports_the_file_written(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    plot = tmp_path / "beam.png"
    assert main(["run", str(SINGLE_BEAM), "--quiet", "--plot", str(plot)]) == 0
    assert f"plot written to {plot}" in capsys.readouterr().out
    assert plot.stat().st_size > 1000


BAD_OPTIONS = [
    line.split("|", 1)
    for line in (ROOT / "tests" / "data" / "bad_options" / "outputs.txt").read_text().splitlines()
    if line.strip() and not line.startswith("#")
]


@pytest.mark.parametrize(("option", "command"), BAD_OPTIONS, ids=[c for _, c in BAD_OPTIONS])
def test_bad_output_options_are_one_line_before_any_run(
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    option: str,
    command: str,
) -> None:
    existing = tmp_path / "table.csv"
    existing.write_text("not a folder")
    folder = tmp_path / "histories.csv"
    folder.mkdir()
    places = {"file": existing, "missing": tmp_path / "missing", "folder": folder}
    monkeypatch.chdir(tmp_path)
    arguments = shlex.split(command.format(**places))
    assert main(arguments) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0, err
    assert err.startswith(f"railbridge: error: {option.strip()}: ")
    assert "Traceback" not in err


def test_reproduce_unknown_table_names_the_allowed_ones(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["reproduce", "--tables", "4.9"]) == 2
    err = capsys.readouterr().err.strip()
    assert "'4.9'" in err and "4.3, 4.3A, 4.4, 4.5, 4.6, 4.7, 4.8" in err


def test_presets_show_prints_values_units_and_source(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["presets", "show", "uppal1990-test-train-2"]) == 0
    out = capsys.readouterr().out
    assert "source       Uppal (1990), Table 4.2, Table 3.1 and DYTMOPN data cards 2-3" in out
    assert "Locomotive CN 5608" in out
    # The card value of the locomotive's sprung mass per wheel, and its SI value:
    # 70.72 lbf s^2/in = 70.72 x 4.4482216 N / 0.0254 m = 12385.0 kg.
    assert "sprung_mass_per_wheel    70.72 lbf*s^2/in" in out
    assert "= 12385 kg" in out
    # Train 2's locomotive: 8 wheels x (70.72 + 11.05) lbf s^2/in x 386.4 in/s^2 = 252,767 lb,
    # its scale weight of 252,760 lb (Table 3.1) to the two decimals of the card masses.
    assert "Locomotive CN 5608 (1124.4 kN, 252.77 kips)" in out
    assert main(["presets", "show", "uppal1990-test-train-2-table-4.2"]) == 0
    out = capsys.readouterr().out
    assert "variant of   uppal1990-test-train-2" in out
    assert "(base preset: 70.72 lbf*s^2/in)" in out
    assert main(["presets", "show", "uppal1990-open-deck-s2", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["values"]["length"] == "138.00 in"
    assert document["values_si"]["length"] == pytest.approx(138 * 0.0254, rel=1e-15)


def test_presets_listing_tells_the_two_trains_apart(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["presets", "--json"]) == 0
    listing = {entry["name"]: entry for entry in json.loads(capsys.readouterr().out)}
    one = listing["uppal1990-test-train-1"]["summary"]
    two = listing["uppal1990-test-train-2"]["summary"]
    assert one["vehicles"] == two["vehicles"] == 4
    assert one["weight_n"] != two["weight_n"]
