"""``railbridge field reduce`` and ``field synthesize`` on bad and awkward input.

Every case of ``tests/data/bad_records/cases.toml`` must exit 2 with one line on standard
error naming what is wrong, and no traceback. The awkward but sound records (a byte-order
mark, float32 timestamps) must give the numbers the sound record gives.

``passage.csv`` (``make_corpus.py``) is test train no. 2 at exactly 30 mph, 500 Hz, one load
channel on which each wheel reads exactly its ``(M_s + M_u) g``: every DLF is 1 and the speed
30 mph by construction.
"""

from __future__ import annotations

import csv
import json
import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from railbridge.cli.main import main
from railbridge.field.reduce import Reduction, write_reduction

ROOT = Path(__file__).resolve().parents[2]
CORPUS = ROOT / "tests" / "data" / "bad_records"
CASES: dict[str, dict[str, Any]] = tomllib.loads((CORPUS / "cases.toml").read_text())


def _reduce(record: str, channels: str, out: Path, *options: str) -> int:
    """``railbridge field reduce`` of a corpus record (or any absolute path) with train 2 at
    30 mph."""
    return main(
        [
            "field",
            "reduce",
            str(CORPUS / record),
            "--channels",
            str(CORPUS / channels),
            "--train",
            "uppal1990-test-train-2",
            "--speed",
            "30 mph",
            "--static",
            "model",
            "--out",
            str(out),
            *options,
        ]
    )


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_record_is_one_line(
    name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    case = CASES[name]
    options = [str(CORPUS / o) if o.endswith(".csv") else o for o in case.get("options", [])]
    code = _reduce(
        case.get("record", "passage.csv"),
        case.get("channels", "channels.csv"),
        tmp_path / "out",
        *options,
    )
    captured = capsys.readouterr()
    assert code == 2, captured.err
    assert "Traceback" not in captured.err
    assert captured.err.count("\n") == 1, captured.err
    assert captured.err.startswith("railbridge: error: ")
    assert case["expect"] in captured.err


@pytest.mark.parametrize(
    ("record", "channels"),
    [
        ("passage.csv", "channels.csv"),
        ("passage-bom.csv", "channels-bom.csv"),  # Excel's "CSV UTF-8": a byte-order mark
        ("passage-float32.csv", "channels.csv"),  # times stored as float32, 7-8 digits
    ],
)
def test_sound_records_give_the_true_numbers(
    record: str, channels: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # The truth is exact (make_corpus.py): DLF 1, 30 mph, first axle at the span at 0 s.
    # DLF within 0.5 %: the circuit's triangle sampled every 2 ms at 13.4 m/s is read to
    # 0.2 % (observed: 0.9983 to 1.0012). The speed within one sample's time (2 ms) over the
    # 4.07 s the axles take to pass the gauge: 5e-4 relative; the entry time within 1 ms.
    out = tmp_path / "out"
    assert _reduce(record, channels, out) == 0
    stdout = capsys.readouterr().out
    assert "speed from the record's axle passages: 30.00 mph" in stdout
    wheels = list(csv.DictReader((out / "wheels.csv").read_text().splitlines()))
    assert len(wheels) == 16  # the left rail's wheels
    for row in wheels:
        assert float(row["dlf"]) == pytest.approx(1.0, abs=0.005), row
    document = json.loads((out / "channels.json").read_text())
    passage = document["passage"]["record"]
    assert passage["speed_mph"] == pytest.approx(30.0, rel=5e-4)
    assert passage["entry_time_s"] == pytest.approx(0.0, abs=1e-3)
    assert passage["axles_matched"] == passage["axles_expected"] == 16
    assert document["failed"] == []


def test_a_failing_channel_leaves_the_others(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # A second load channel with one NaN sample: it is left out and listed (exit 1), the
    # sound channel is reduced and written, and channels.json is strict JSON with units.
    rows = list(csv.reader((CORPUS / "passage.csv").read_text().splitlines()))
    record = tmp_path / "record.csv"
    with record.open("w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow([*rows[0], "load_R"])
        for number, row in enumerate(rows[1:], start=2):
            writer.writerow([*row, "nan" if number == 100 else row[1]])
    channels = tmp_path / "channels.csv"
    text = (CORPUS / "channels.csv").read_text()
    channels.write_text(text + text.splitlines()[1].replace("load_L,S-L", "load_R,S-R") + "\n")
    out = tmp_path / "out"
    code = _reduce(str(record), str(channels), out)  # absolute paths: CORPUS / p is p
    captured = capsys.readouterr()
    assert code == 1
    assert "Traceback" not in captured.err
    (line,) = captured.err.strip().splitlines()
    assert "'load_R'" in line and "record line 100" in line and line.startswith("railbridge: ")
    document = json.loads(
        (out / "channels.json").read_text(), parse_constant=lambda name: pytest.fail(name)
    )
    assert document["failed"] == ["load_R"]
    (channel,) = document["channels"]
    assert channel["channel"] == "load_L" and "maximum_n" in channel
    assert "units" in document
    wheels = list(csv.DictReader((out / "wheels.csv").read_text().splitlines()))
    assert len(wheels) == 16 and {row["channel"] for row in wheels} == {"load_L"}


def test_channels_json_is_strict_json(tmp_path: Path) -> None:
    # JSON has no NaN or infinity: a value that is not finite is written null.
    result = Reduction(channels=[{"channel": "x", "maximum_m": math.nan, "ddf": np.inf}])
    write_reduction(result, tmp_path)
    text = (tmp_path / "channels.json").read_text()
    document = json.loads(text, parse_constant=lambda name: pytest.fail(name))
    assert document["channels"] == [{"channel": "x", "maximum_m": None, "ddf": None}]


@pytest.mark.parametrize(
    ("options", "expect"),
    [
        (["--noise", "-1"], "--noise: got -1.0; expected a fraction of full scale from 0 to 1"),
        (["--noise", "nan"], "--noise: got nan"),
        (["--noise", "2"], "--noise: got 2.0"),
        (["--offset", "inf"], "--offset: got inf; expected a finite zero offset"),
        (["--drift", "disp_X"], "--drift: got 'disp_X'; expected one of the channels"),
        (["--dead", "acc"], "--dead: got 'acc'"),
        (["--speed", "0 mph"], "--speed: got '0 mph'"),
        (["--out", str(CORPUS / "passage.csv")], "--out: got"),
    ],
)
def test_synthesize_refuses_bad_options(
    options: list[str], expect: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["field", "synthesize", "--out", str(tmp_path / "out"), *options])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and expect in err and "Traceback" not in err


def test_reproduce_out_naming_a_file_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    existing = tmp_path / "table.csv"
    existing.write_text("x\n")
    assert main(["field", "reproduce", "--out", str(existing)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--out" in err and "existing file" in err


def test_without_a_load_channel_the_speed_is_said_unchecked(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # The same record read as an LVDT: no load circuit to read the axles from, so the
    # given speed is used, with one warning saying it was not checked.
    code = _reduce("passage.csv", "map-displacement-only.csv", tmp_path / "out")
    captured = capsys.readouterr()
    assert code == 0
    assert captured.err.strip().splitlines() == [
        "railbridge: warning: --speed not checked: the record has no load channel with a "
        "gauge position and axle pulses"
    ]
    document = json.loads((tmp_path / "out" / "channels.json").read_text())
    assert document["passage"]["record"] is None
    assert document["passage"]["used_speed_m_s"] == pytest.approx(30 * 0.44704)


def test_a_given_entry_time_that_disagrees_is_said(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # The first axle reaches the span at t = 0 (make_corpus.py); 0.3 s given is 150 samples
    # off: reduced with the record's, and said.
    assert _reduce("passage.csv", "channels.csv", tmp_path / "out", "--entry-time", "0.3 s") == 0
    err = capsys.readouterr().err
    assert "--entry-time: 0.3 s given" in err and "at 0.0000 s; reduced with that" in err
    document = json.loads((tmp_path / "out" / "channels.json").read_text())
    assert document["passage"]["used_entry_time_s"] == pytest.approx(0.0, abs=1e-3)
