"""The speed and the train read from a record's axle passages (``railbridge field reduce``).

Records from railbridge's own simulator (``synthetic_record``: shear-load circuits at the
gauge, 1 kHz, 0.5 % noise of full scale, the CLI's default). Tolerance of the speed: one
sample (1 ms) over the time the train's axles take to pass the gauge (4.07 s at 30 mph,
2.44 s at 50 mph), i.e. every pulse time off by up to a whole sample in the worst
direction; 0.5 % noise moves a pulse's peak by about 0.5 % of its 7.6 ms half-width
(0.04 ms), far less.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from railbridge.assembly.wheels import wheel_table
from railbridge.cli.main import main
from railbridge.field.passage import SPEED_TOLERANCE, estimate_passage
from railbridge.field.synthetic import SyntheticRecord, synthetic_record, write_synthetic
from railbridge.model import Scenario, Span, Train
from railbridge.presets import load_train
from tests.conftest import MPH

TRAIN1 = "uppal1990-test-train-1"
TRAIN2 = "uppal1990-test-train-2"


def _synthetic(span: Span, train: Train, mph: float) -> SyntheticRecord:
    scenario = Scenario(span=span, train=train, speed=mph * MPH)
    return synthetic_record(scenario, 0.5 * span.length - 0.5 * span.segment_length)


@pytest.fixture(scope="module")
def train2_30(open_deck: Span, train2: Train) -> SyntheticRecord:
    return _synthetic(open_deck, train2, 30.0)


@pytest.fixture(scope="module")
def train1_50(open_deck: Span) -> SyntheticRecord:
    return _synthetic(open_deck, load_train(TRAIN1), 50.0)


def _bound(train: Train, mph: float) -> float:
    """One sample over the axles' passing time, relative."""
    return 1e-3 / (float(wheel_table(train).distance.max()) / (mph * MPH))


@pytest.mark.parametrize(
    ("which", "name", "mph"), [("train2_30", TRAIN2, 30.0), ("train1_50", TRAIN1, 50.0)]
)
def test_the_speed_is_read_from_the_axle_passages(
    which: str, name: str, mph: float, request: pytest.FixtureRequest
) -> None:
    synthetic: SyntheticRecord = request.getfixturevalue(which)
    train = load_train(name)
    passage = estimate_passage(synthetic.record, synthetic.channels, train)
    assert passage is not None and passage.fits
    assert passage.matched == passage.expected == 32
    assert passage.speed == pytest.approx(mph * MPH, rel=_bound(train, mph))
    assert passage.speed_uncertainty < _bound(train, mph) * passage.speed
    # The first axle reaches the span at t = 0 in the simulator; within one sample.
    assert passage.entry_time == pytest.approx(0.0, abs=1e-3)


def _reduce(synthetic: SyntheticRecord, folder: Path, train: str, speed: str, *more: str) -> int:
    paths = write_synthetic(synthetic, folder / "in")
    arguments = [
        "field",
        "reduce",
        str(paths[0]),
        "--channels",
        str(paths[1]),
        "--train",
        train,
        "--speed",
        speed,
        "--static",
        "model",
        "--out",
        str(folder / "out"),
    ]
    return main([*arguments, *more])


def test_the_right_speed_and_a_near_one_are_accepted(
    train2_30: SyntheticRecord, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # 32 mph is 6.7 % off, inside the 10 % tolerance: accepted, and reduced at the record's
    # speed (the per-wheel windows need it to about 1 %).
    assert SPEED_TOLERANCE == 0.10
    assert _reduce(train2_30, tmp_path, TRAIN2, "32 mph") == 0
    out = capsys.readouterr().out
    assert "speed from the record's axle passages: 30.00 mph" in out and "given 32 mph" in out
    document = json.loads((tmp_path / "out" / "channels.json").read_text())
    assert document["passage"]["used_speed_m_s"] == pytest.approx(30 * MPH, rel=1e-4)
    assert document["passage"]["given_speed_mph"] == pytest.approx(32.0)


@pytest.mark.parametrize("speed", ["50 mph", "34 mph", "10 mph"])
def test_a_wrong_speed_is_refused(
    speed: str, train2_30: SyntheticRecord, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert _reduce(train2_30, tmp_path, TRAIN2, speed) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert f"--speed: got '{speed}'; expected within 10 % of the 30.00 mph" in err
    assert 'pass --speed "30.00 mph", or --force' in err


def test_force_keeps_the_given_speed(
    train2_30: SyntheticRecord, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert _reduce(train2_30, tmp_path, TRAIN2, "50 mph", "--force") == 0
    err = capsys.readouterr().err
    assert "--force: reduced at --speed 50 mph" in err
    document = json.loads((tmp_path / "out" / "channels.json").read_text())
    assert document["passage"]["used_speed_m_s"] == pytest.approx(50 * MPH)


@pytest.mark.parametrize(
    ("which", "given", "speed"), [("train2_30", TRAIN1, "30 mph"), ("train1_50", TRAIN2, "50 mph")]
)
def test_the_wrong_train_is_refused(
    which: str,
    given: str,
    speed: str,
    request: pytest.FixtureRequest,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    # The two test trains differ only in one car's truck centres (5 in): every axle finds a
    # pulse, but the last six lie 60 mm off the constant-speed line (25 mm allowed).
    synthetic: SyntheticRecord = request.getfixturevalue(which)
    assert _reduce(synthetic, tmp_path, given, speed) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert f"--train: got '{given}'; expected a train whose axle layout fits" in err
