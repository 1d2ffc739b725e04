"""The command line, called through main([...])."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from railbridge.cli.main import main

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
