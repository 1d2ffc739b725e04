"""``railbridge field calibrate``: bad input in one line before any run, and a small fit.

Every bad option must exit 2 with one line on standard error naming the option, and start no
model run (the cases are refused before the model is built, so each takes milliseconds).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from railbridge.cli.main import main

BAD = [
    (["--bridge", "s2", "--fit", "stiffness"], "--fit"),
    (["--bridge", "s2", "--fit", "damping", "damping"], "each parameter once"),
    (["--bridge", "s2", "--fit", "track_modulus"], "--model track"),
    (["--bridge", "s2", "--on", "20 mph"], "--on"),
    (["--bridge", "s2", "--on", "ten mph"], "--on"),
    (["--bridge", "s2", "--on", "10,30 mph", "--predict", "30 mph"], "--predict"),
    (["--bridge", "s2", "--fit", "damping", "--bounds", "damping=2:3"], "--bounds damping"),
    (["--bridge", "s2", "--fit", "damping", "--bounds", "damping=3:2"], "--bounds damping"),
    (["--bridge", "s2", "--bounds", "damping"], "--bounds"),
    (["--bridge", "s2", "--start", "damping=x"], "--start damping"),
    (["--bridge", "s2", "--start", "mass=1"], "--start"),
    (["--bridge", "s2", "--quantities", "dlf,stress"], "--quantities"),
    (["--bridge", "s2", "--time-step", "1 s"], "--time-step"),
    (["--bridge", "s2", "--max-evaluations", "0"], "--max-evaluations"),
    (["--protocol", "a,d"], "--protocol"),
    (["--fit", "damping"], "--bridge"),
    (["--bridge", "s2", "--measured", "no-such-file.csv"], "--measured"),
]


@pytest.mark.parametrize(("options", "named"), BAD)
def test_bad_input_is_one_line(
    options: list[str], named: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["field", "calibrate", *options])
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.startswith("railbridge: error: ") and err.count("\n") == 1, err
    assert named in err
    assert "run 1" not in err  # refused before any model run


def test_bad_measured_rows_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "rows.csv"
    path.write_text("quantity,side,speed_mph,value\nddf,middle,30,1.1\n", encoding="utf-8")
    code = main(["field", "calibrate", "--bridge", "s3", "--measured", str(path)])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "--measured row 2" in err, err


def test_a_small_fit_reports_parameters_rows_and_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """S3's span damping fitted to two DDF rows of a ``--measured`` file (30 mph), 50 mph
    predicted from the tables: the report has the fitted value with an uncertainty, the
    fitted and predicted rows with the thesis's values beside them (Table 5.8: 5.22 / 4.42
    is S2's; S3's right rail at 50 mph is 4.50 / 3.76), and the files of ``--out``."""
    rows = tmp_path / "rows.csv"
    rows.write_text(
        "quantity,side,speed_mph,value\nddf,left,30,1.03\nddf,right,30,1.04\n", encoding="utf-8"
    )
    code = main(
        [
            "field",
            "calibrate",
            "--bridge",
            "s3",
            "--fit",
            "damping",
            "--measured",
            str(rows),
            "--on",
            "30 mph",
            "--predict",
            "50 mph",
            "--quantities",
            "ddf",
            "--time-step",
            "2 ms",
            "--max-evaluations",
            "4",
            "--json",
            "--out",
            str(tmp_path / "out"),
        ]
    )
    captured = capsys.readouterr()
    assert code == 0, captured.err
    document = json.loads(captured.out)
    (calibration,) = document["calibrations"]
    assert calibration["name"] == "S3: fit 30 mph; predict S3 50 mph"
    (parameter,) = calibration["fit"]["parameters"]
    assert parameter["name"] == "damping" and parameter["standard_error"] is not None
    assert [p["row"] for p in calibration["fitted_on"]] == [
        "S3 DDF left 30 mph",
        "S3 DDF right 30 mph",
    ]
    predicted = {p["row"]: p for p in calibration["predicted"]}
    assert predicted["S3 DDF right 50 mph"]["thesis"] == pytest.approx(4.50 / 3.76)
    assert set(calibration["mae_predicted_percent"]) == {"S3 5.7A", "S3 5.8A"}
    assert (tmp_path / "out" / "calibration.json").is_file()
    assert (tmp_path / "out" / "predictions.csv").read_text().count("\n") == 2 + 4 + 1
