"""Reducing synthetic train-pass records made by railbridge's own simulator.

The record of test train no. 2 at 30 mph over S2 carries white noise of 0.3 % of each
channel's full scale, a 0.3 mV zero offset on every channel, a linear drift on one LVDT and a
dead accelerometer. With 0.3 % noise the fitted load of the lightest wheel (the caboose,
about a quarter of the locomotive's) has a standard error of about 0.4 %, so the issue's 2 %
on every per-wheel DLF is a five-sigma bound; the damping ratio by logarithmic decrement over
six band-passed cycles must be within 10 % and the frequency within 2 %.
"""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from railbridge.cli.main import main
from railbridge.experimental.reduce import reduce_record
from railbridge.experimental.synthetic import SyntheticRecord, synthetic_record, write_synthetic
from railbridge.model import Scenario, Span, Train
from tests.conftest import MPH


@pytest.fixture(scope="module")
def synthetic(open_deck: Span, train2: Train) -> SyntheticRecord:
    scenario = Scenario(span=open_deck, train=train2, speed=30 * MPH)
    gauge = 0.5 * open_deck.length - 0.5 * open_deck.segment_length
    return synthetic_record(
        scenario, gauge, noise=0.003, offset_mv=0.3, drift_channel="disp_R", dead_channel="acc_R"
    )


def test_per_wheel_dlf_and_damping_are_recovered(
    synthetic: SyntheticRecord, open_deck: Span, train2: Train
) -> None:
    result = reduce_record(
        synthetic.record, synthetic.channels, train2, 30 * MPH, 9.80665, open_deck.length
    )
    truth = {
        (w["vehicle"] + 1, w["axle"] + 1, w["rail"]): w["dlf"] for w in synthetic.truth["wheels"]
    }
    assert len(result.wheels) == 32
    for row in result.wheels:
        expected = truth[(row["vehicle"], row["axle"], row["rail"])]
        assert row["dlf"] == pytest.approx(expected, rel=0.02), row
    (accelerometer,) = [c for c in result.channels if c["channel"] == "acc_L"]
    assert accelerometer["damping_ratio"] == pytest.approx(
        synthetic.truth["damping_ratio"], rel=0.10
    )
    assert accelerometer["frequency_hz"] == pytest.approx(
        synthetic.truth["damped_frequency_hz"], rel=0.02
    )
    assert any("acc_R" in line and "dead" in line for line in result.problems)
    # The drifting LVDT is levelled by its quiet windows: both chords read the same maximum.
    left, right = (
        next(c for c in result.channels if c["channel"] == name) for name in ("disp_L", "disp_R")
    )
    assert right["maximum"] == pytest.approx(left["maximum"], rel=0.03)


def _write(synthetic: SyntheticRecord, folder: Path) -> tuple[Path, Path]:
    paths = write_synthetic(synthetic, folder)
    return paths[0], paths[1]


def test_cli_reduce_with_a_missing_and_an_unmapped_channel(
    synthetic: SyntheticRecord, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    record, channels = _write(synthetic, tmp_path / "in")
    rows = list(csv.reader(record.read_text().splitlines()))
    header = rows[0]
    drop = header.index("disp_L")
    rename = header.index("acc_L")
    header[rename] = "acc_X"
    with record.open("w", newline="") as stream:
        writer = csv.writer(stream)
        for row in rows:
            writer.writerow([value for index, value in enumerate(row) if index != drop])
    out = tmp_path / "out"
    assert (
        main(
            [
                "field",
                "reduce",
                str(record),
                "--channels",
                str(channels),
                "--train",
                "uppal1990-test-train-2",
                "--speed",
                "30 mph",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert any("'disp_L'" in line and "not in the record" in line for line in err)
    assert any("'acc_X'" in line and "not in the channel map" in line for line in err)
    assert all(line.startswith("railbridge: warning: ") for line in err)
    wheels = list(csv.DictReader((out / "wheels.csv").read_text().splitlines()))
    assert len(wheels) == 32  # the sound load channels are still reduced
    assert "disp_L" in (out / "problems.txt").read_text()


def test_wrong_sampling_rate_is_one_line(
    synthetic: SyntheticRecord, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    record, channels = _write(synthetic, tmp_path / "in")
    code = main(
        [
            "field",
            "reduce",
            str(record),
            "--channels",
            str(channels),
            "--train",
            "uppal1990-test-train-2",
            "--speed",
            "30 mph",
            "--rate",
            "500",
            "--out",
            str(tmp_path / "out"),
        ]
    )
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--rate" in err and "1000" in err


def test_non_uniform_time_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "bad.csv"
    path.write_text("time,load_L\n0,1\n0.001,2\n0.003,3\n")
    channels = tmp_path / "map.csv"
    channels.write_text(
        "channel,location,quantity,unit,sensitivity,position\nload_L,S-L,load,kips,0.1,1.6 m\n"
    )
    assert (
        main(
            [
                "field",
                "reduce",
                str(path),
                "--channels",
                str(channels),
                "--train",
                "uppal1990-test-train-2",
                "--speed",
                "30 mph",
            ]
        )
        == 2
    )
    assert "RECORD.time" in capsys.readouterr().err


def test_bad_channel_map_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    channels = tmp_path / "map.csv"
    channels.write_text(
        "channel,location,quantity,unit,sensitivity\nload_L,S-L,load,furlongs,0.1\n"
    )
    assert (
        main(
            [
                "field",
                "reduce",
                str(tmp_path / "x.csv"),
                "--channels",
                str(channels),
                "--train",
                "uppal1990-test-train-2",
                "--speed",
                "30 mph",
            ]
        )
        == 2
    )
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "channel load_L.unit" in err
