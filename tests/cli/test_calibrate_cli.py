"""``railbridge field calibrate``: bad input in one line before any run, and a small fit.

Every bad option must exit 2 with one line on standard error naming the option, and start no
model run (the cases are refused before the model is built, so each takes milliseconds).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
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
    (["--bridge", "s2", "--screen", "-1"], "--screen"),
    (["--bridge", "s2", "--workers", "0"], "--workers"),
    (["--bridge", "s2", "--starts", "2"], "--starts"),
    (["--bridge", "s2", "--screen", "4", "--starts", "5"], "--starts"),
    (["--bridge", "s2", "--screen", "4", "--starts", "two"], "--starts"),
    (
        ["--bridge", "s2", "--fit", "irregularity", "--irregularity-class", "7"],
        "--irregularity-class",
    ),
    (["--bridge", "s2", "--irregularity-class", "six"], "--irregularity-class"),
    (["--bridge", "s2", "--irregularity-seed", "1.5"], "--irregularity-seed"),
    (["--bridge", "s2", "--fit", "bent_play", "--bounds", "bent_play=-1:2"], "from 0"),
    (["--bridge", "s2", "--fit", "damping", "--bounds", "damping=0:2"], "above 0"),
    (["--bridge", "s2", "--fit", "fixity", "--bounds", "fixity=0:2"], "from 0 to 1"),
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


def test_measured_crawl_rows_are_read_at_crawl_speed(tmp_path: Path) -> None:
    """``--measured`` rows of the crawl quantities (``rbm``, ``peak``, in m) are rows at 1 mph
    whatever their speed column says (the standing ``calib`` at 0), and only the chosen
    quantities are kept; a quantity that is none of them is refused naming the row and
    listing them all."""
    from railbridge.cli.calibrate_command import read_measured
    from railbridge.errors import InputError
    from railbridge.studies.calibrate import Row

    path = tmp_path / "rows.csv"
    path.write_text(
        "quantity,side,speed_mph,value\npeak,left,1,0.0063\nrbm,right,0,0.0025\n"
        "ddf,left,30,1.30\nddf,left,50,1.43\ncalib,left,7,0.00268\n",
        encoding="utf-8",
    )
    rows = read_measured(str(path), "s2", ["peak", "ddf", "calib"], (30,))
    assert [(m.row, m.measured) for m in rows] == [
        (Row("s2", "peak", "left", 1), 0.0063),
        (Row("s2", "ddf", "left", 30), 1.30),
        (Row("s2", "calib", "left", 0), 0.00268),
    ]
    path.write_text("quantity,side,speed_mph,value\nstress,left,1,2.0\n", encoding="utf-8")
    with pytest.raises(InputError, match="dlf/ddf/trough/calib/rbm/peak"):
        read_measured(str(path), "s2", ["peak"], (30,))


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
    assert document["model"]["time_step_s"] == pytest.approx(2e-3)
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
    assert all(p["after_standard_error"] > 0.0 for p in calibration["predicted"])
    assert all(p["after_standard_error"] is None for p in calibration["fitted_on"])
    assert set(calibration["mae_predicted_percent"]) == {"S3 5.7A", "S3 5.8A"}
    # the predicted rows' covariance, and the standard error of each table's MAE it implies:
    # 100 sqrt(gᵀPg)/n over the table's rows, g = sign(after/measured - 1)/measured
    covariance = np.array(calibration["prediction_covariance"], dtype=float)
    spread = calibration["mae_predicted_standard_error_percent"]
    assert set(spread) == {"S3 5.7A", "S3 5.8A"}
    for table in spread:
        rows = [i for i, p in enumerate(calibration["predicted"]) if p["table"] == table[3:]]
        chosen = [calibration["predicted"][i] for i in rows]
        g = np.array([np.sign(p["after"] / p["measured"] - 1) / p["measured"] for p in chosen])
        by_hand = 100.0 * float(np.sqrt(g @ covariance[np.ix_(rows, rows)] @ g)) / len(rows)
        assert spread[table] == pytest.approx(by_hand, rel=1e-9) and by_hand > 0.0
    assert (tmp_path / "out" / "calibration.json").is_file()
    assert (tmp_path / "out" / "predictions.csv").read_text().count("\n") == 2 + 4 + 1


MPH = 0.44704


def _reduced(
    folder: Path,
    mph: float,
    left: list[float],
    right: list[float],
    net: tuple[float | None, float | None],
    rigid: tuple[float, float] = (0.0, 0.0),
    extra: list[dict[str, object]] | None = None,
) -> str:
    """A folder as ``railbridge field reduce --out`` writes it, with only what calibrate
    reads: the speed used, a load channel per rail with its wheel loads, and a displacement
    channel per rail (``None``: the reduction wrote no net displacement, ``null``)."""
    folder.mkdir()
    channels: list[dict[str, object]] = [
        {"channel": "load_L", "location": "S2-L", "quantity": "load"},
        {"channel": "load_R", "location": "S2-R", "quantity": "load"},
    ]
    channels += [
        {"channel": f"disp_{side}", "location": f"S2-{side}", "quantity": "displacement",
         "net_displacement_m": n, "rigid_body_movement_m": r,
         "maximum_m": None if n is None else n + r}
        for side, n, r in (("L", net[0], rigid[0]), ("R", net[1], rigid[1]))
    ]  # fmt: skip
    channels += extra or []
    document = {"passage": {"used_speed_m_s": mph * MPH}, "channels": channels}
    (folder / "channels.json").write_text(json.dumps(document), encoding="utf-8")
    lines = ["channel,vehicle,axle,rail,time_s,load_n,static_n,dlf,impact_percent"]
    for name, rail, loads in (("load_L", 1, left), ("load_R", 2, right)):
        lines += [f"{name},1,{k + 1},{rail},0.0,{v},1.0,1.0,0.0" for k, v in enumerate(loads)]
    (folder / "wheels.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return str(folder)


def test_reduced_records_make_the_tables_rows(tmp_path: Path) -> None:
    """Rows from ``field reduce`` folders (studies.calibrate.reduced_rows), made as Tables
    5.7A, 5.8A and 5.4 are: per rail the largest wheel load and the net displacement over the
    crawl record's, the run's own rigid-body movement (the trough, where it is not zero),
    and the crawl's rigid-body movement and largest displacement; each row at its record's
    speed (to 0.01 mph). The expected values are the ratios of the numbers written here
    (exact to round-off). A rail whose net displacement the reduction left out (null) gives
    no DDF."""
    from railbridge.studies.calibrate import reduced_rows

    crawl = _reduced(tmp_path / "c", 1.0, [100.0, 110.0], [90.0, 95.0], (4e-3, 5e-3), (1e-3, 2e-3))
    run = _reduced(tmp_path / "r", 27.4, [120.0, 132.0], [99.0, 98.0], (5e-3, None), (0.8e-3, 0.0))
    rows = {m.row.label(): m.measured for m in reduced_rows("s2", [run, crawl])}
    assert rows == pytest.approx(
        {
            "S2 RBM left 1 mph": 1e-3,
            "S2 RBM right 1 mph": 2e-3,
            "S2 PEAK left 1 mph": 5e-3,
            "S2 PEAK right 1 mph": 7e-3,
            "S2 DLF left 27.4 mph": 132.0 / 110.0,
            "S2 DDF left 27.4 mph": 5e-3 / 4e-3,
            "S2 DLF right 27.4 mph": 99.0 / 95.0,
            "S2 TROUGH left 27.4 mph": 0.8e-3,
        },
        rel=1e-12,
    )


def test_records_location_chooses_among_channels_under_one_rail(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """An approach gauge under the left rail beside the span's: refused without
    ``--records-location`` (naming both), read with it (the span's channels only)."""
    from railbridge.studies.calibrate import reduced_rows

    approach = [{"channel": "disp_A", "location": "A-L", "quantity": "displacement",
                 "net_displacement_m": 9e-3, "rigid_body_movement_m": 0.0}]  # fmt: skip
    crawl = _reduced(tmp_path / "c", 1.0, [100.0], [100.0], (4e-3, 4e-3), extra=approach)
    run = _reduced(tmp_path / "r", 30.0, [100.0], [100.0], (5e-3, 4e-3), extra=approach)
    code = main(["field", "calibrate", "--bridge", "s2", "--records", crawl, run, "--on", "30"])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "--records-location" in err, err
    assert "disp_L (S2-L)" in err and "disp_A (A-L)" in err
    rows = {m.row.label(): m.measured for m in reduced_rows("s2", [crawl, run], location="S2")}
    assert rows["S2 DDF left 30 mph"] == pytest.approx(5e-3 / 4e-3, rel=1e-12)


@pytest.mark.parametrize(
    ("speeds", "on", "named"),
    [
        ((10.0, 30.0), "30", "a crawl record"),  # the slowest is not a crawl run
        ((1.0, 20.0), "10", "--on"),  # no record at the fitted speed
        ((1.0, 10.0, 20.0), "10", "each at an --on or --predict speed"),  # 20: neither
        ((1.0, 30.2, 29.9), "30", "one record at each whole mph"),  # two at 30 mph
    ],
)
def test_bad_records_are_one_line(
    tmp_path: Path,
    speeds: tuple[float, ...],
    on: str,
    named: str,
    capsys: pytest.CaptureFixture[str],
) -> None:
    folders = [
        _reduced(tmp_path / f"r{k}", v, [100.0], [100.0], (4e-3, 4e-3))
        for k, v in enumerate(speeds)
    ]
    code = main(["field", "calibrate", "--bridge", "s2", "--records", *folders, "--on", on])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and named in err, err
    assert "run 1" not in err


def test_records_that_are_not_reduce_output_are_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    crawl = _reduced(tmp_path / "c", 1.0, [100.0], [100.0], (4e-3, 4e-3))
    broken = _reduced(tmp_path / "b", 30.0, [float("inf")], [100.0], (4e-3, 4e-3))
    text = tmp_path / "t"
    text.mkdir()
    (text / "channels.json").write_text('{"passage": {"used_speed_m_s": 1}, "channels": [1]}')
    (text / "wheels.csv").write_text("channel,rail,load_n\n")
    for options in (
        ["--records", crawl, str(tmp_path / "missing")],
        ["--records", crawl, broken],  # a wheel load that is not finite
        ["--records", crawl, str(text)],  # a channel that is not an object
        ["--records", crawl, "--measured", "rows.csv"],
        ["--records", crawl, "--protocol", "a"],
        ["--records-location", "S2"],  # without --records
    ):
        code = main(["field", "calibrate", "--bridge", "s2", "--on", "30", *options])
        err = capsys.readouterr().err
        assert code == 2 and err.count("\n") == 1 and "--records" in err, (options, err)


def test_a_fit_to_reduced_records_predicts_a_recorded_speed(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """S2's damping fitted to the DDF rows of a 10 mph record, the 30 mph record's rows
    predicted (DLF and DDF, as from the tables): they are the records' own ratios, with no
    thesis value beside them."""
    crawl = _reduced(tmp_path / "c", 1.0, [100.0], [100.0], (4e-3, 4e-3))
    ten = _reduced(tmp_path / "t", 10.0, [103.0], [102.0], (4.1e-3, 4.08e-3))
    thirty = _reduced(tmp_path / "h", 30.0, [106.0], [104.0], (4.2e-3, 4.16e-3))
    code = main(
        ["field", "calibrate", "--bridge", "s2", "--fit", "damping", "--records", crawl, ten,
         thirty, "--on", "10 mph", "--predict", "30 mph", "--quantities", "ddf",
         "--time-step", "2 ms", "--max-evaluations", "2", "--json"]
    )  # fmt: skip
    captured = capsys.readouterr()
    assert code == 0, captured.err
    (calibration,) = json.loads(captured.out)["calibrations"]
    fitted = {p["row"]: p for p in calibration["fitted_on"]}
    predicted = {p["row"]: p for p in calibration["predicted"]}
    assert set(fitted) == {"S2 DDF left 10 mph", "S2 DDF right 10 mph"}
    assert fitted["S2 DDF left 10 mph"]["measured"] == pytest.approx(4.1 / 4.0, rel=1e-12)
    assert predicted["S2 DDF right 30 mph"]["measured"] == pytest.approx(4.16 / 4.0, rel=1e-12)
    assert predicted["S2 DLF left 30 mph"]["measured"] == pytest.approx(1.06, rel=1e-12)
    assert predicted["S2 DDF right 30 mph"]["thesis"] is None


def test_records_have_no_calibration_test(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A record holds no calibration test (Table 3.2 is the thesis's bridges' own): asking
    for ``calib`` with ``--records`` is refused in one line naming ``--quantities``."""
    crawl = _reduced(tmp_path / "c", 1.0, [100.0, 110.0], [90.0, 95.0], (4e-3, 5e-3), (1e-3, 2e-3))
    run = _reduced(tmp_path / "r", 30.0, [120.0, 132.0], [99.0, 98.0], (5e-3, 6e-3))
    code = main(
        ["field", "calibrate", "--bridge", "s2", "--fit", "damping", "--records", crawl, run,
         "--on", "30 mph", "--quantities", "ddf,calib"]
    )  # fmt: skip
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "--quantities" in err[0] and "calib" in err[0]


def test_a_run_again_with_the_same_out_resumes_from_its_model_runs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """``--out`` keeps every model run in runs.jsonl; the same command again reads them all
    back (it builds no model) and gives the same document, to the last digit (the model is
    deterministic and the descent replays), and the document records what the model was run
    with. Static rows only, so the fit takes a second."""
    from railbridge.studies.calibrate import TrestleModel

    arguments = [
        "field", "calibrate", "--bridge", "s2", "--fit", "chord_ei", "bent_stiffness",
        "--quantities", "calib,peak", "--out", str(tmp_path), "--json",
    ]  # fmt: skip
    assert main(arguments) == 0
    first = capsys.readouterr()
    assert (tmp_path / "runs.jsonl").stat().st_size > 0

    def not_again(*args: object) -> None:
        raise AssertionError("computed again, not read back")

    monkeypatch.setattr(TrestleModel, "_built", not_again)
    assert main(arguments) == 0
    second = capsys.readouterr()
    assert second.out == first.out
    assert "earlier model runs from" in second.err
    # the document says what the model was run with: no --time-step, the default step
    from railbridge import __version__
    from railbridge.studies.calibrate import DEFAULT_TIME_STEP, model_revision

    assert json.loads(first.out)["model"] == {
        "model": "pile",
        "time_step_s": DEFAULT_TIME_STEP,
        "seats": "held",
        "irregularity_class": 6,
        "irregularity_seed": 1,
        "railbridge": __version__,
        "revision": model_revision(),
    }
    assert DEFAULT_TIME_STEP == 5e-4


def test_a_stopped_run_says_where_its_model_runs_are(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from railbridge.studies import calibrate as module

    def stop(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(module, "calibrate", stop)
    code = main(["field", "calibrate", "--bridge", "s2", "--out", str(tmp_path)])
    assert code == 130
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert str(tmp_path / "runs.jsonl") in err and "resumes" in err


def test_the_pooled_leave_one_out_error_is_given_and_printed(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Protocol (c)'s pooled MAE gets the standard error of the pooled rows' joint
    covariance (the fits share rows): in the JSON, recomputed here by the delta method over
    ``pooled_covariance`` (1e-9, rounding), and printed after the pooled MAE. The protocol's
    fits are stood in for by those of a line (``tests/unit/test_calibrate_fit.py``), so that
    no trestle runs."""
    import railbridge.studies.calibrate as calibrate_module
    from tests.unit.test_calibrate_fit import _left_out

    calibrations = _left_out(np.random.default_rng(37), 0.01)
    monkeypatch.setattr(calibrate_module, "validation_protocol", lambda *a, **k: calibrations)
    assert main(["field", "calibrate", "--protocol", "c", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    (error,) = document["leave_one_speed_out_standard_error_percent"]["S2"].values()
    rows = [p for c in calibrations for p in c.predicted]
    g = np.array([np.sign(p.after / p.measured - 1) / p.measured for p in rows])
    matrix = calibrate_module.pooled_covariance(calibrations)
    assert error == pytest.approx(100.0 * float(np.sqrt(g @ matrix @ g)) / len(rows), rel=1e-9)
    assert error > 0.0
    assert main(["field", "calibrate", "--protocol", "c"]) == 0
    (line,) = [x for x in capsys.readouterr().out.splitlines() if x.startswith("  S2 5.8A")]
    assert line.endswith(f"+/- {error:.2f}")


def test_the_model_revision_digests_the_whole_package(monkeypatch: pytest.MonkeyPatch) -> None:
    """A stored model run is reused only by the same code and data, so the digest must read
    every file of the package, not only the calibration's own: the solver's and the presets'
    too (the calibration lives two levels down, in ``studies/calibrate/``)."""
    import railbridge
    from railbridge.studies.calibrate import model_revision

    read: list[Path] = []
    original = Path.read_bytes

    def recording(self: Path) -> bytes:
        read.append(self.resolve())
        return original(self)

    monkeypatch.setattr(Path, "read_bytes", recording)
    model_revision.__wrapped__()
    root = Path(railbridge.__file__).resolve().parent
    assert root / "__init__.py" in read
    assert any(root / "solve" in p.parents for p in read)
    assert any(root / "presets" / "data" in p.parents for p in read)
    assert all(root in p.parents for p in read)


def test_the_model_revision_leaves_out_caches(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """A cache inside the package (``__pycache__``, or a hidden folder such as the
    ``.mypy_cache`` a type checker leaves) is not code: it must not change the digest and
    throw away the stored runs, while any change to a file of the package must."""
    import railbridge
    from railbridge.studies.calibrate import model_revision

    (tmp_path / "solve").mkdir()
    (tmp_path / "__init__.py").write_text("")
    (tmp_path / "solve" / "step.py").write_text("STEP = 1\n")
    monkeypatch.setattr(railbridge, "__file__", str(tmp_path / "__init__.py"))
    clean = model_revision.__wrapped__()
    for cache in ("__pycache__", ".mypy_cache", "solve/.ruff_cache"):
        (tmp_path / cache).mkdir()
        (tmp_path / cache / "entry.json").write_text("{}")
    assert model_revision.__wrapped__() == clean
    (tmp_path / "solve" / "step.py").write_text("STEP = 2\n")
    assert model_revision.__wrapped__() != clean


def test_the_module_refuses_an_unknown_case_in_one_line() -> None:
    """``python -m railbridge.studies.calibrate`` takes the protocol's cases a, b and c;
    another is refused in one line naming it, before any model runs."""
    import subprocess
    import sys

    completed = subprocess.run(
        [sys.executable, "-m", "railbridge.studies.calibrate", "a", "d"],
        capture_output=True,
        text=True,
        check=False,
        timeout=120,
    )
    assert completed.returncode == 2
    assert completed.stdout == ""
    assert completed.stderr.strip() == "railbridge: error: case: got 'd'; expected a, b or c"
