"""Synthetic train-pass records made by railbridge's own simulator, with known truth.

The record imitates the thesis's instrumentation at one span: a shear-load circuit under each
rail at a gauge position (it reads the load of a wheel only while the wheel is within a few
inches of it), an LVDT and an accelerometer under each chord at midspan. Channels are written
in millivolts with the sensitivities of Appendix A2, a quiet pre-roll before the train
arrives, and optional noise, offsets, a drifting channel and a dead channel.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from railbridge.errors import InputError
from railbridge.field.records import CIRCUIT_HALF_WIDTH, Channel, Record
from railbridge.io.units import KIP, MM
from railbridge.io.units import STANDARD_GRAVITY as G0
from railbridge.model.scenario import Scenario
from railbridge.post.midspan import midspan_weights
from railbridge.solve.simulate import simulate

#: The channels of a synthetic record.
CHANNEL_NAMES = ("load_L", "load_R", "disp_L", "disp_R", "acc_L", "acc_R")
#: The largest noise (a fraction of each channel's full scale): noise as large as the signal.
NOISE_MAX = 1.0


def check_options(
    noise: float,
    offset_mv: float,
    drift_channel: str | None,
    dead_channel: str | None,
    names: tuple[str, str, str, str] = ("noise", "offset_mv", "drift_channel", "dead_channel"),
) -> None:
    """Refuse, in one line naming ``names[i]``, a noise outside ``[0, NOISE_MAX]``, an offset
    that is not finite, or a drifting or dead channel the record does not have."""
    if not (np.isfinite(noise) and 0.0 <= noise <= NOISE_MAX):
        raise InputError(names[0], noise, f"a fraction of full scale from 0 to {NOISE_MAX:g}")
    if not np.isfinite(offset_mv):
        raise InputError(names[1], offset_mv, "a finite zero offset (mV)")
    for name, channel in zip(names[2:], (drift_channel, dead_channel), strict=True):
        if channel is not None and channel not in CHANNEL_NAMES:
            raise InputError(name, channel, f"one of the channels {', '.join(CHANNEL_NAMES)}")


@dataclass(frozen=True)
class SyntheticRecord:
    """A record, its channel map and the values that made it."""

    record: Record
    channels: list[Channel]
    truth: dict[str, Any]


def synthetic_record(
    scenario: Scenario,
    gauge_position: float,
    noise: float = 0.005,
    offset_mv: float = 0.0,
    drift_channel: str | None = None,
    dead_channel: str | None = None,
    pre_roll: float = 0.5,
    seed: int = 1990,
) -> SyntheticRecord:
    """Simulate ``scenario`` and write what the field instruments would have recorded.

    ``noise`` is the standard deviation of white noise as a fraction of each channel's
    largest value. The truth holds each wheel's load as it passes the gauge, its static load
    and DLF, the span's damping ratio and damped fundamental frequency, and the midspan
    displacement maxima (dynamic and static) with their ratio, the run's DDF.
    """
    check_options(noise, offset_mv, drift_channel, dead_channel)
    scenario = replace(scenario, run_out=max(scenario.run_out, 4.0))
    response = simulate(scenario)
    dt = scenario.time_step
    span = scenario.span
    weights = midspan_weights(span)
    positions = response.wheel_position
    loads = response.wheel_load
    wheels = response.wheels
    signals: dict[str, np.ndarray] = {}
    channels: list[Channel] = []
    for rail, side in ((1, "L"), (2, "R")):
        on_rail = wheels.rail == rail
        hat = np.clip(1.0 - np.abs(positions - gauge_position) / CIRCUIT_HALF_WIDTH, 0.0, None)
        signals[f"load_{side}"] = (loads * hat)[:, on_rail].sum(axis=1) / KIP
        channels.append(Channel(f"load_{side}", f"S-{side}", "load", "kips", 0.10, gauge_position))
    signals["disp_L"] = response.displacement @ weights[0] / MM
    signals["disp_R"] = response.displacement @ weights[1] / MM
    signals["acc_L"] = response.acceleration @ weights[0] / G0
    signals["acc_R"] = response.acceleration @ weights[1] / G0
    for name, unit, sensitivity in (
        ("disp_L", "mm", 0.14),
        ("disp_R", "mm", 0.18),
        ("acc_L", "g", 0.11),
        ("acc_R", "g", 0.13),
    ):
        channels.append(
            Channel(
                name,
                f"S-{name[-1]}",
                "displacement" if unit == "mm" else "acceleration",
                unit,
                sensitivity,
                None,
            )
        )
    pre = round(pre_roll / dt)
    time = np.arange(-pre, response.time.size, dtype=np.float64) * dt
    rng = np.random.default_rng(seed)
    record: dict[str, np.ndarray] = {}
    for channel in channels:
        engineering = np.concatenate([np.zeros(pre), signals[channel.name]])
        scale = np.max(np.abs(engineering))
        engineering = engineering + noise * scale * rng.standard_normal(engineering.size)
        millivolts = engineering * channel.sensitivity + offset_mv
        if channel.name == drift_channel:
            millivolts = millivolts + 0.2 * channel.sensitivity * scale * (time - time[0]) / (
                time[-1] - time[0]
            )
        if channel.name == dead_channel:
            millivolts = np.full_like(millivolts, offset_mv)
        record[channel.name] = millivolts
    # Each wheel's load as it crosses the gauge (linear in time between steps).
    passing = []
    static = wheels.static_loads(scenario.gravity)
    for wheel in range(wheels.count):
        crossing = (gauge_position + wheels.distance[wheel]) / scenario.speed
        load = float(np.interp(crossing, response.time, loads[:, wheel]))
        passing.append(
            {
                "wheel": wheel,
                "vehicle": int(wheels.vehicle[wheel]),
                "axle": int(wheels.axle[wheel]),
                "rail": int(wheels.rail[wheel]),
                "time_s": crossing,
                "load_n": load,
                "static_n": float(static[wheel]),
                "dlf": load / float(static[wheel]),
            }
        )
    dynamic_max = (response.displacement @ weights.T).max(axis=0)
    static_max = (response.static_displacement @ weights.T).max(axis=0)
    omega = 2 * np.pi * response.fundamental_frequency
    truth = {
        "wheels": passing,
        "damping_ratio": span.damping_ratio,
        "damped_frequency_hz": float(omega * np.sqrt(1 - span.damping_ratio**2) / (2 * np.pi)),
        "train_exit_time_s": (span.length + scenario.train.length) / scenario.speed,
        # midspan of chord 1 (disp_L) and chord 2 (disp_R): the dynamic maximum, the static
        # maximum of the same run (Section 4.5.3 j) and their ratio, the run's DDF
        "displacement_max_mm": (dynamic_max / MM).tolist(),
        "static_displacement_max_mm": (static_max / MM).tolist(),
        "ddf": (dynamic_max / static_max).tolist(),
    }
    return SyntheticRecord(Record(time=time, channels=record), channels, truth)


def write_synthetic(synthetic: SyntheticRecord, folder: Path) -> list[Path]:
    """``record.csv`` (time, channels in mV), ``channels.csv`` and ``truth.json``."""
    folder.mkdir(parents=True, exist_ok=True)
    record = synthetic.record
    names = list(record.channels)
    rows = np.column_stack([record.time, *(record.channels[name] for name in names)])
    path_record = folder / "record.csv"
    np.savetxt(
        path_record, rows, delimiter=",", header=",".join(["time", *names]), comments="", fmt="%.9g"
    )
    path_map = folder / "channels.csv"
    with path_map.open("w", encoding="utf-8") as stream:
        stream.write("channel,location,quantity,unit,sensitivity,position\n")
        for channel in synthetic.channels:
            position = "" if channel.position is None else f"{channel.position:.6f} m"
            stream.write(
                f"{channel.name},{channel.location},{channel.quantity},"
                f"{channel.unit},{channel.sensitivity},{position}\n"
            )
    path_truth = folder / "truth.json"
    path_truth.write_text(json.dumps(synthetic.truth, indent=1), encoding="utf-8")
    return [path_record, path_map, path_truth]
