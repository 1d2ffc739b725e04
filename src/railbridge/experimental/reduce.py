"""Reduce a train-pass record to the thesis's engineering numbers (Section 3.7).

Per load channel, the load of each wheel is the peak of the channel within the window in
which that wheel is nearest the gauge (the train's axle layout and speed give each wheel's
passing time); its DLF is that peak over the wheel's static load (Section 3.7.2.1). Per
displacement channel: the maximum and minimum (the minimum before the train arrives is the
zero; a rigid-body movement shows as a residual after it leaves). Per acceleration channel:
the damping ratio by logarithmic decrement (Eq. 3.4) and the dominant frequency of the free
vibration after the train has left. A channel that is missing, unmapped or dead is reported
in one line and the others are still reduced.

Displacement channels also give the rigid-body movement, "the minimum value of displacement
from the vertical displacement versus time plots" (Section 5.1.3) while the train passes
over the gauge, the net displacement (maximum less rigid-body movement, Table 5.8), the
dynamic displacement factors of Section 3.7.3.1 against whichever static references are
known (``D_compu`` is computed from the span and the static wheel loads by influence lines,
:func:`railbridge.experimental.static.chord_static_displacement`; ``D_calib`` and
``D_crawl`` are given), and the bending stress from the net displacement (Table 5.6) when
the calibrated static stress is given. Load channels give each wheel's impact (Eq. 5.10)
and the share of wheels under 30 % impact (Table 5.2).
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from railbridge.assembly.wheels import wheel_table
from railbridge.errors import InputError, RailbridgeError
from railbridge.experimental.damping import dominant_frequency, fundamental_damping
from railbridge.experimental.design import bending_stress_from_displacement, impact_percent
from railbridge.experimental.records import Channel, Record
from railbridge.experimental.static import chord_static_displacement
from railbridge.experimental.statistics import dynamic_displacement_factors, share_below_impact
from railbridge.model.span import Span
from railbridge.model.train import Train

#: Table 5.2's impact threshold (%).
IMPACT_THRESHOLD_PERCENT = 30.0


@dataclass
class Reduction:
    """What a record gave: per-wheel loads, per-channel numbers and per-channel problems."""

    wheels: list[dict[str, Any]] = field(default_factory=list)
    channels: list[dict[str, Any]] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    time: np.ndarray | None = None
    #: the zeroed displacement traces (m, downward positive), for the plot
    displacements: dict[str, np.ndarray] = field(default_factory=dict)


def _baseline(
    time: np.ndarray, values: np.ndarray, quiet_before: float, quiet_after: float
) -> np.ndarray:
    """Zero offset (median before the train) and, if the record runs on long enough after
    it, a linear drift between the quiet windows before and after."""
    before = time < quiet_before
    after = time > quiet_after
    start = float(np.median(values[before])) if before.any() else 0.0
    if after.sum() > 10:
        end = float(np.median(values[after]))
        t0, t1 = float(np.median(time[before])), float(np.median(time[after]))
        return start + (end - start) * (time - t0) / (t1 - t0)
    return np.full_like(values, start)


def reduce_record(
    record: Record,
    channels: list[Channel],
    train: Train,
    speed: float,
    gravity: float,
    span_length: float,
    entry_time: float = 0.0,
    circuit_half_width: float = 4 * 0.0254,
    static_loads: list[float] | None = None,
    span: Span | None = None,
    calibration_displacement: float | None = None,
    crawl_displacement: float | None = None,
    static_stress: float | None = None,
) -> Reduction:
    """Reduce ``record`` (see the module docstring).

    ``entry_time`` is when the train's first axle reaches the span's entry support;
    ``circuit_half_width`` is the half-width of a shear-load circuit's triangular influence
    zone (Section 3.4.1: "a few inches"), used to read each wheel's load as the amplitude of
    the best-fitting triangle rather than as one noisy sample. ``static_loads`` (N, one per
    wheel) are the scale weights the DLFs refer to (Section 3.7.2.1; Table 3.1 for the test
    trains); by default the train's ``(M_s + M_u) g``. With ``span`` (its length then replaces
    ``span_length``) the displacement channels get ``D_compu`` and ``DDF_computed``;
    ``calibration_displacement`` (m, the static calibration displacement under the heaviest
    wheel, Table 3.2) gives ``DDF_calibration`` and, with ``static_stress`` (Pa, the bending
    stress at that displacement), the bending stress; ``crawl_displacement`` (m, the maximum
    at crawl speed) gives ``DDF_crawl``.
    """
    if span is not None:
        span_length = span.length
    for name, value in (
        ("calibration_displacement", calibration_displacement),
        ("crawl_displacement", crawl_displacement),
        ("static_stress", static_stress),
    ):
        if value is not None and not (np.isfinite(value) and value > 0.0):
            raise InputError(name, value, "a positive value")
    if static_stress is not None and calibration_displacement is None:
        raise InputError(
            "static_stress", static_stress, "given together with the calibration displacement"
        )
    result = Reduction()
    mapped = {channel.name for channel in channels}
    for name in record.channels:
        if name not in mapped:
            result.problems.append(
                f"channel {name!r} of the record is not in the channel map; left out"
            )
    wheels = wheel_table(train)
    static = wheels.static_loads(gravity)
    if static_loads is not None:
        if len(static_loads) != wheels.count:
            raise InputError("static_loads", len(static_loads), f"{wheels.count} wheel loads")
        static = np.asarray(static_loads, dtype=float)
    exit_time = entry_time + (span_length + train.length) / speed
    spacing = np.diff(np.unique(wheels.distance))
    half_window = 0.45 * float(spacing.min()) / speed if spacing.size else 0.05
    time = record.time
    dt = record.time_step
    for channel in channels:
        if channel.name not in record.channels:
            result.problems.append(
                f"channel {channel.name!r} ({channel.location}) is not in the record; left out"
            )
            continue
        raw = record.channels[channel.name]
        if np.ptp(raw) <= 1e-9 * max(1.0, float(np.max(np.abs(raw)))):
            result.problems.append(
                f"channel {channel.name!r} ({channel.location}) is dead (constant); left out"
            )
            continue
        try:
            values = channel.to_si(raw)
        except RailbridgeError as error:
            result.problems.append(f"channel {channel.name!r}: {error}")
            continue
        quiet_after = exit_time + 0.6 * (time[-1] - exit_time)
        values = values - _baseline(time, values, entry_time, quiet_after)
        summary: dict[str, Any] = {
            "channel": channel.name,
            "location": channel.location,
            "quantity": channel.quantity,
            "maximum": float(values.max()),
            "minimum": float(values.min()),
        }
        if channel.quantity == "load":
            if channel.position is None:
                result.problems.append(
                    f"channel {channel.name!r} has no gauge position; its "
                    "wheels cannot be told apart"
                )
            else:
                rail = 1 if channel.location.upper().endswith("L") else 2
                width = circuit_half_width / speed
                for wheel in np.flatnonzero(wheels.rail == rail):
                    passing = entry_time + (channel.position + wheels.distance[wheel]) / speed
                    window = np.flatnonzero(np.abs(time - passing) <= half_window)
                    if window.size == 0:
                        continue
                    peak = _circuit_peak(time[window], values[window], width)
                    result.wheels.append(
                        {
                            "channel": channel.name,
                            "vehicle": int(wheels.vehicle[wheel]) + 1,
                            "axle": int(wheels.axle[wheel]) + 1,
                            "rail": rail,
                            "time_s": passing,
                            "load_n": peak,
                            "static_n": float(static[wheel]),
                            "dlf": peak / float(static[wheel]),
                            "impact_percent": impact_percent(peak, float(static[wheel])),
                        }
                    )
                mine = [w for w in result.wheels if w["channel"] == channel.name]
                if mine:
                    summary["dlf_max"] = max(w["dlf"] for w in mine)
                    summary["share_below_30_percent_impact"] = share_below_impact(
                        [w["load_n"] for w in mine],
                        [w["static_n"] for w in mine],
                        IMPACT_THRESHOLD_PERCENT,
                    )
        if channel.quantity == "displacement":
            result.time = time
            result.displacements[channel.name] = values
            summary.update(
                _displacement_numbers(
                    channel,
                    time,
                    values,
                    wheels,
                    static,
                    speed,
                    entry_time,
                    span,
                    span_length,
                    calibration_displacement,
                    crawl_displacement,
                    static_stress,
                )
            )
        if channel.quantity == "acceleration":
            free = values[time > exit_time]
            try:
                ratio, frequency = fundamental_damping(free, dt)
                summary["damping_ratio"] = ratio
                summary["frequency_hz"] = frequency
                summary["spectrum_frequency_hz"] = dominant_frequency(free, dt, 60.0)
            except InputError as error:
                result.problems.append(
                    f"channel {channel.name!r}: no free vibration to reduce ({error})"
                )
        result.channels.append(summary)
    return result


def _displacement_numbers(
    channel: Channel,
    time: np.ndarray,
    values: np.ndarray,
    wheels: Any,
    static: np.ndarray,
    speed: float,
    entry_time: float,
    span: Span | None,
    span_length: float,
    calibration: float | None,
    crawl: float | None,
    static_stress: float | None,
) -> dict[str, Any]:
    """Rigid-body movement, net displacement, DDFs and bending stress of one displacement
    channel (downward positive, zeroed)."""
    gauge = 0.5 * span_length if channel.position is None else channel.position
    first = entry_time + (gauge + float(wheels.distance.min())) / speed
    last = entry_time + (gauge + float(wheels.distance.max())) / speed
    passing = (time >= first) & (time <= last)
    peak = float(values.max())
    numbers: dict[str, Any] = {}
    if passing.any():
        rigid = max(0.0, float(values[passing].min()))
        numbers["rigid_body_movement"] = rigid
        numbers["net_displacement"] = peak - rigid
    computed = None
    if span is not None:
        rail = 1 if channel.location.upper().endswith("L") else 2
        chord = 1 if span.rail_offsets[rail - 1] <= 0.5 * span.chord_spacing else 2
        computed = chord_static_displacement(span, wheels, static, chord=chord, section=gauge)
        numbers["computed_static_displacement"] = computed
    factors = dynamic_displacement_factors(peak, calibration, computed, crawl)
    numbers.update({f"ddf_{name}": value for name, value in factors.items()})
    if static_stress is not None and calibration is not None and "net_displacement" in numbers:
        numbers["bending_stress_pa"] = bending_stress_from_displacement(
            numbers["net_displacement"], calibration, static_stress
        )
    return numbers


def _circuit_peak(time: np.ndarray, values: np.ndarray, half_width: float) -> float:
    """The amplitude of the circuit's triangular influence that best fits ``values``, its
    centre searched over the window (least squares: ``A = Σ y h / Σ h²``)."""
    best_score, best_amplitude = -np.inf, float(values.max())
    for centre in time:
        shape = np.clip(1.0 - np.abs(time - centre) / half_width, 0.0, None)
        norm = float(shape @ shape)
        if norm == 0.0:
            continue
        score = float(values @ shape) / np.sqrt(norm)
        if score > best_score:
            best_score, best_amplitude = score, float(values @ shape) / norm
    return best_amplitude


def write_reduction(result: Reduction, folder: Path) -> list[Path]:
    """``wheels.csv``, ``channels.json`` and ``problems.txt`` (and, if matplotlib is
    installed, ``dlf.png`` and ``displacements.png``) in ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    path = folder / "wheels.csv"
    with path.open("w", newline="", encoding="utf-8") as stream:
        names = [
            "channel",
            "vehicle",
            "axle",
            "rail",
            "time_s",
            "load_n",
            "static_n",
            "dlf",
            "impact_percent",
        ]
        writer = csv.DictWriter(stream, fieldnames=names)
        writer.writeheader()
        writer.writerows(result.wheels)
    written.append(path)
    path = folder / "channels.json"
    path.write_text(json.dumps(result.channels, indent=1), encoding="utf-8")
    written.append(path)
    path = folder / "problems.txt"
    path.write_text("".join(f"{line}\n" for line in result.problems), encoding="utf-8")
    written.append(path)
    try:
        from railbridge.plotting.field import plot_displacements, plot_wheel_dlf

        path = folder / "dlf.png"
        plot_wheel_dlf(result.wheels, path)
        written.append(path)
        if result.displacements and result.time is not None:
            path = folder / "displacements.png"
            plot_displacements(result.time, result.displacements, result.channels, path)
            written.append(path)
    except (ImportError, RailbridgeError):
        pass
    return written
