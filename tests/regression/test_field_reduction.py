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
from railbridge.field.reduce import reduce_record
from railbridge.field.synthetic import SyntheticRecord, synthetic_record, write_synthetic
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
    assert right["maximum_m"] == pytest.approx(left["maximum_m"], rel=0.03)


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
    # Exit 1: a mapped channel (disp_L) could not be reduced; the others are written.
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
        == 1
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert any("'disp_L'" in line and "not in the record" in line for line in err)
    assert any("'acc_X'" in line and "not in the channel map" in line for line in err)
    assert all(line.startswith("railbridge: warning: ") for line in err)
    wheels = list(csv.DictReader((out / "wheels.csv").read_text().splitlines()))
    assert len(wheels) == 32  # the sound load channels are still reduced
    assert "disp_L" in (out / "problems.txt").read_text()
    import json

    # disp_L dropped, acc_L renamed away, acc_R dead (the fixture): the three failed channels
    assert json.loads((out / "channels.json").read_text())["failed"] == ["disp_L", "acc_L", "acc_R"]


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
    err = capsys.readouterr().err
    assert "RECORD line" in err and ".time" in err and "uniform sampling" in err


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


def test_displacement_factors_rigid_body_and_stress(
    synthetic: SyntheticRecord, open_deck: Span, train2: Train
) -> None:
    # DDF_computed: the record's peak over D_compu, the rolling static deflection of the
    # simply supported chord (influence lines). The simulator's own DDF (truth) divides by
    # the static deflection of its 10-segment lumped model, in which a wheel between nodes is
    # split between the two nodes: that static maximum is 1.1 % below the continuous beam's
    # (measured here: 3.910 against 3.952 mm), and the peak carries 0.3 % noise; 2 % bounds
    # both. DDF_calibration and the stress are exact ratios (Section 3.7.3.1, Table 5.6).
    lbf_in2 = 4.4482216152605 / 0.0254**2
    calibration, stress = 2.68e-3, 691.11 * lbf_in2  # Table 5.6, S2
    result = reduce_record(
        synthetic.record,
        synthetic.channels,
        train2,
        30 * MPH,
        9.80665,
        open_deck.length,
        span=open_deck,
        calibration_displacement=calibration,
        static_stress=stress,
    )
    for index, name in enumerate(("disp_L", "disp_R")):
        channel = next(c for c in result.channels if c["channel"] == name)
        assert channel["ddf_computed"] == pytest.approx(synthetic.truth["ddf"][index], rel=0.02)
        assert channel["computed_static_displacement_m"] == pytest.approx(
            synthetic.truth["static_displacement_max_mm"][index] * 1e-3, rel=0.015
        )
        assert channel["ddf_calibration"] == pytest.approx(channel["maximum_m"] / calibration)
        # The model has no rigid-body movement: the span rises above its rest position
        # between cars (the trace's minimum while the train passes is negative), so none.
        assert channel["rigid_body_movement_m"] == 0.0
        assert channel["net_displacement_m"] == channel["maximum_m"]
        assert channel["bending_stress_pa"] == pytest.approx(
            stress * channel["net_displacement_m"] / calibration
        )
    loads = [c for c in result.channels if c["quantity"] == "load"]
    assert all(c["share_below_30_percent_impact_percent"] == 100.0 for c in loads)
    for wheel in result.wheels:
        assert wheel["impact_percent"] == pytest.approx((wheel["dlf"] - 1.0) * 100.0)


def test_a_rigid_body_movement_is_separated(
    synthetic: SyntheticRecord, open_deck: Span, train2: Train
) -> None:
    # Settle the span by r (a plateau over the whole passage, as play and support
    # settlement would) in two copies of the record, r = 1.0 and 1.5 mm: the rigid-body
    # movement must differ by exactly 0.5 mm and the net displacement not at all (same
    # noise, same samples; 1e-9 m is round-off of the mV conversion).
    import dataclasses

    import numpy as np

    from railbridge.assembly.wheels import wheel_table

    wheels = wheel_table(train2)
    speed = 30 * MPH
    time = synthetic.record.time
    middle = 0.5 * open_deck.length
    passing = (time > (middle + wheels.distance.min()) / speed - 0.05) & (
        time < (middle + wheels.distance.max()) / speed + 0.05
    )
    channel = next(c for c in synthetic.channels if c.name == "disp_L")
    numbers = []
    for settlement in (1.0, 1.5):
        channels = dict(synthetic.record.channels)
        channels["disp_L"] = channels["disp_L"] + np.where(
            passing, settlement * channel.sensitivity, 0.0
        )
        record = dataclasses.replace(synthetic.record, channels=channels)
        result = reduce_record(record, synthetic.channels, train2, speed, 9.80665, middle * 2)
        numbers.append(next(c for c in result.channels if c["channel"] == "disp_L"))
    assert numbers[0]["rigid_body_movement_m"] > 0.5e-3
    assert numbers[1]["rigid_body_movement_m"] - numbers[0]["rigid_body_movement_m"] == (
        pytest.approx(0.5e-3, abs=1e-9)
    )
    assert numbers[1]["net_displacement_m"] == pytest.approx(
        numbers[0]["net_displacement_m"], abs=1e-9
    )


def test_cli_reduce_with_static_references(
    synthetic: SyntheticRecord, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # The displacement numbers reach channels.json, and a stress without its calibration
    # displacement is refused in one line naming the option.
    import json

    record, channels = _write(synthetic, tmp_path / "in")
    arguments = [
        "field",
        "reduce",
        str(record),
        "--channels",
        str(channels),
        "--train",
        "uppal1990-test-train-2",
        "--speed",
        "30 mph",
        "--static",
        "model",
        "--out",
        str(tmp_path / "out"),
    ]
    code = main([*arguments, "--calibration", "2.68 mm", "--static-stress", "691.11 psi"])
    assert code == 1  # the fixture's dead accelerometer acc_R failed; the rest is written
    summary = json.loads((tmp_path / "out" / "channels.json").read_text())["channels"]
    displacement = next(c for c in summary if c["channel"] == "disp_L")
    for key in ("ddf_computed", "ddf_calibration", "net_displacement_m", "bending_stress_pa"):
        assert key in displacement
    assert (tmp_path / "out" / "displacements.png").stat().st_size > 0
    capsys.readouterr()
    assert main([*arguments, "--static-stress", "691.11 psi"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--static-stress" in err and "--calibration" in err
