"""Reduce a train-pass record to the thesis's engineering numbers (Section 3.7).

Per load channel, the load of each wheel is the peak of the channel within the window in
which that wheel is nearest the gauge (the train's axle layout and speed give each wheel's
passing time); its DLF is that peak over the wheel's static load (Section 3.7.2.1). Per
displacement channel: the maximum and minimum (the minimum before the train arrives is the
zero; a rigid-body movement shows as a residual after it leaves). Per acceleration channel:
the damping ratio by logarithmic decrement (Eq. 3.4) and the dominant frequency of the free
vibration after the train has left. A channel that is missing, dead, holds a non-finite value
or cannot be reduced is reported in one line, listed in :attr:`Reduction.failed`, and the
others are still reduced; a column of the record that the map does not name is reported too.

Every number in the outputs is SI and its key ends in its unit (``_n``, ``_m``, ``_m_s2``,
``_s``, ``_hz``, ``_pa``, ``_percent``; DLFs, DDFs and damping ratios are ratios), and
``channels.json`` is strict JSON (a value that is not finite is written ``null``).

Displacement channels also give the rigid-body movement, "the minimum value of displacement
from the vertical displacement versus time plots" (Section 5.1.3) while the train passes
over the gauge, the net displacement (maximum less rigid-body movement, Table 5.8), the
dynamic displacement factors of Section 3.7.3.1 against whichever static references are
known (``D_compu`` is computed from the span and the static wheel loads by influence lines,
:func:`railbridge.field.static.chord_static_displacement`; ``D_calib`` and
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
from railbridge.field.damping import dominant_frequency, fundamental_damping
from railbridge.field.design import bending_stress_from_displacement, impact_percent
from railbridge.field.records import CIRCUIT_HALF_WIDTH, Channel, Record
from railbridge.field.static import chord_static_displacement
from railbridge.field.statistics import dynamic_displacement_factors, share_below_impact
from railbridge.model.span import Span
from railbridge.model.train import Train
from railbridge.results.factors import net_displacement

#: Table 5.2's impact threshold (%).
IMPACT_THRESHOLD_PERCENT = 30.0
#: The free vibration reduced for damping: at most this long after the train has left (s),
#: 10 s being 6 cycles and their filter start-up down to about 1 Hz, so that a long quiet
#: tail of noise neither swamps the spectrum nor costs an FFT of the whole record.
FREE_VIBRATION_WINDOW = 10.0
#: What channels.json says of its units.
UNITS = (
    "SI; each key ends in its unit: _n N, _m m, _m_s2 m/s^2, _s s, _hz Hz, _pa Pa, _mph mph, "
    "_percent %; dlf, ddf and damping_ratio are ratios"
)
#: The unit suffix of a channel's maximum and minimum, by quantity.
SUFFIX = {"load": "n", "displacement": "m", "acceleration": "m_s2"}
#: Errors of one channel's reduction that leave the other channels to be reduced.
CHANNEL_ERRORS = (RailbridgeError, ValueError, ArithmeticError, np.linalg.LinAlgError)


@dataclass
class Reduction:
    """What a record gave: per-wheel loads, per-channel numbers and per-channel problems."""

    wheels: list[dict[str, Any]] = field(default_factory=list)
    channels: list[dict[str, Any]] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    #: mapped channels that could not be reduced (each also has a line in ``problems``)
    failed: list[str] = field(default_factory=list)
    #: the speed given, the speed the record's axle passages give and the one used
    passage: dict[str, Any] = field(default_factory=dict)
    time: np.ndarray | None = None
    #: the zeroed displacement traces (m, downward positive), for the plot
    displacements: dict[str, np.ndarray] = field(default_factory=dict)
    #: the plot's time span (s): from 1 s before the train to 2 s after it
    plot_window: tuple[float, float] = (-np.inf, np.inf)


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
    circuit_half_width: float = CIRCUIT_HALF_WIDTH,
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
        ("speed", speed),
        ("gravity", gravity),
        ("span_length", span_length),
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
    if not np.isfinite(entry_time):
        raise InputError("entry_time", entry_time, "a finite time")
    mapped = {channel.name for channel in channels}
    if not mapped & set(record.channels):
        raise InputError(
            "--channels",
            ", ".join(sorted(mapped)),
            f"a channel map naming at least one of the record's columns "
            f"({', '.join(record.channels)})",
        )
    result = Reduction()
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
    result.plot_window = (entry_time - 1.0, exit_time + 2.0)
    spacing = np.diff(np.unique(wheels.distance))
    half_window = 0.45 * float(spacing.min()) / speed if spacing.size else 0.05
    context = _Context(
        record.time,
        record.time_step,
        wheels,
        static,
        speed,
        entry_time,
        exit_time,
        half_window,
        circuit_half_width / speed,
        span,
        span_length,
        calibration_displacement,
        crawl_displacement,
        static_stress,
    )
    for channel in channels:
        problem = _unusable(record, channel)
        if problem is None:
            try:
                summary, rows = _reduce_channel(channel, record.channels[channel.name], context)
            except CHANNEL_ERRORS as error:
                problem = f"channel {channel.name!r} ({channel.location}) failed: {error}"
            else:
                result.channels.append(summary)
                result.wheels.extend(rows)
                if channel.quantity == "displacement":
                    result.time = record.time
                    result.displacements[channel.name] = summary.pop("_trace")
                for note in summary.pop("_problems"):
                    result.problems.append(note)
                continue
        result.problems.append(problem)
        result.failed.append(channel.name)
    return result


@dataclass(frozen=True)
class _Context:
    """What every channel's reduction needs from the record, the train and the span."""

    time: np.ndarray
    dt: float
    wheels: Any
    static: np.ndarray
    speed: float
    entry_time: float
    exit_time: float
    half_window: float
    circuit_width: float
    span: Span | None
    span_length: float
    calibration: float | None
    crawl: float | None
    static_stress: float | None


def _unusable(record: Record, channel: Channel) -> str | None:
    """Why a mapped channel cannot be reduced at all, or None."""
    where = f"channel {channel.name!r} ({channel.location})"
    if channel.name not in record.channels:
        return f"{where} is not in the record; left out"
    raw = record.channels[channel.name]
    finite = np.isfinite(raw)
    if not finite.all():
        line = int(np.argmin(finite)) + 2
        return (
            f"{where} has {int(raw.size - finite.sum())} values that are not finite numbers "
            f"(the first on record line {line}); left out"
        )
    if np.ptp(raw) <= 1e-9 * max(1.0, float(np.max(np.abs(raw)))):
        return f"{where} is dead (constant); left out"
    return None


def _reduce_channel(
    channel: Channel, raw: np.ndarray, c: _Context
) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """One channel's summary (with its trace under ``_trace`` for a displacement channel and
    its notes under ``_problems``) and, for a load channel, its wheels."""
    time = c.time
    values = channel.to_si(raw)
    quiet_after = c.exit_time + 0.6 * (time[-1] - c.exit_time)
    values = values - _baseline(time, values, c.entry_time, quiet_after)
    suffix = SUFFIX[channel.quantity]
    summary: dict[str, Any] = {
        "channel": channel.name,
        "location": channel.location,
        "quantity": channel.quantity,
        f"maximum_{suffix}": float(values.max()),
        f"minimum_{suffix}": float(values.min()),
        "_problems": [],
    }
    rows: list[dict[str, Any]] = []
    wheels, static = c.wheels, c.static
    if channel.quantity == "load":
        if channel.position is None:
            summary["_problems"].append(
                f"channel {channel.name!r} has no gauge position; its wheels cannot be told apart"
            )
        else:
            rail = 1 if channel.location.upper().endswith("L") else 2
            for wheel in np.flatnonzero(wheels.rail == rail):
                passing = c.entry_time + (channel.position + wheels.distance[wheel]) / c.speed
                window = np.flatnonzero(np.abs(time - passing) <= c.half_window)
                if window.size == 0:
                    continue
                peak = _circuit_peak(time[window], values[window], c.circuit_width)
                rows.append(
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
            if rows:
                summary["dlf_max"] = max(w["dlf"] for w in rows)
                summary["share_below_30_percent_impact_percent"] = share_below_impact(
                    [w["load_n"] for w in rows],
                    [w["static_n"] for w in rows],
                    IMPACT_THRESHOLD_PERCENT,
                )
            else:
                summary["_problems"].append(
                    f"channel {channel.name!r}: no wheel passes its gauge within the record"
                )
    if channel.quantity == "displacement":
        summary["_trace"] = values
        summary.update(
            _displacement_numbers(
                channel,
                time,
                values,
                wheels,
                static,
                c.speed,
                c.entry_time,
                c.span,
                c.span_length,
                c.calibration,
                c.crawl,
                c.static_stress,
            )
        )
    if channel.quantity == "acceleration":
        free = values[(time > c.exit_time) & (time <= c.exit_time + FREE_VIBRATION_WINDOW)]
        try:
            ratio, frequency = fundamental_damping(free, c.dt)
            summary["damping_ratio"] = ratio
            summary["frequency_hz"] = frequency
            summary["spectrum_frequency_hz"] = dominant_frequency(free, c.dt, 60.0)
        except InputError as error:
            summary["_problems"].append(
                f"channel {channel.name!r}: no free vibration to reduce ({error})"
            )
    return summary, rows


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
    reduced = net_displacement(values, passing)
    if reduced is not None:
        numbers["rigid_body_movement_m"] = reduced.rigid_body_movement
        numbers["net_displacement_m"] = reduced.net
    computed = None
    if span is not None:
        rail = 1 if channel.location.upper().endswith("L") else 2
        chord = 1 if span.rail_offsets[rail - 1] <= 0.5 * span.chord_spacing else 2
        computed = chord_static_displacement(span, wheels, static, chord=chord, section=gauge)
        numbers["computed_static_displacement_m"] = computed
    factors = dynamic_displacement_factors(peak, calibration, computed, crawl)
    numbers.update({f"ddf_{name}": value for name, value in factors.items()})
    if static_stress is not None and calibration is not None and "net_displacement_m" in numbers:
        numbers["bending_stress_pa"] = bending_stress_from_displacement(
            numbers["net_displacement_m"], calibration, static_stress
        )
    return numbers


def _circuit_peak(time: np.ndarray, values: np.ndarray, half_width: float) -> float:
    """The amplitude of the circuit's triangular influence that best fits ``values``, its
    centre searched over the window's samples and then to a sixteenth of a sample about the
    best one (least squares: ``A = Σ y h / Σ h²``; a centre off by half a sample would bias
    the amplitude by up to half a sample over the half-width, 3 % at 30 mph and 500 Hz)."""
    step = float(time[1] - time[0]) if time.size > 1 else half_width

    def fit(centres: np.ndarray) -> tuple[float, float]:
        best_score, best_amplitude, best_centre = -np.inf, float(values.max()), float(time[0])
        for centre in centres:
            shape = np.clip(1.0 - np.abs(time - centre) / half_width, 0.0, None)
            norm = float(shape @ shape)
            if norm == 0.0:
                continue
            score = float(values @ shape) / np.sqrt(norm)
            if score > best_score:
                best_score, best_amplitude = score, float(values @ shape) / norm
                best_centre = float(centre)
        return best_amplitude, best_centre

    _, centre = fit(time)
    amplitude, _ = fit(centre + step * np.linspace(-1.0, 1.0, 33))
    return amplitude


def _strict(value: Any) -> Any:
    """``value`` with every float that is not finite replaced by None (JSON's ``null``: the
    JSON grammar has no NaN or infinity)."""
    if isinstance(value, dict):
        return {key: _strict(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_strict(item) for item in value]
    if isinstance(value, float | np.floating) and not np.isfinite(value):
        return None
    if isinstance(value, np.generic):
        return value.item()
    return value


def write_reduction(result: Reduction, folder: Path) -> list[Path]:
    """``wheels.csv``, ``channels.json`` (``{"units", "passage", "channels", "failed",
    "problems"}``) and ``problems.txt`` (and, if matplotlib is installed, ``dlf.png`` and
    ``displacements.png``) in ``folder``."""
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
    document = {
        "units": UNITS,
        "passage": result.passage,
        "channels": result.channels,
        "failed": result.failed,
        "problems": result.problems,
    }
    path.write_text(json.dumps(_strict(document), indent=1, allow_nan=False), encoding="utf-8")
    written.append(path)
    path = folder / "problems.txt"
    path.write_text("".join(f"{line}\n" for line in result.problems), encoding="utf-8")
    written.append(path)
    try:
        from railbridge.plotting.field import plot_displacements, plot_wheel_dlf

        if result.wheels:
            path = folder / "dlf.png"
            plot_wheel_dlf(result.wheels, path)
            written.append(path)
        if result.displacements and result.time is not None:
            path = folder / "displacements.png"
            start, end = np.searchsorted(result.time, result.plot_window)
            traces = {name: trace[start:end] for name, trace in result.displacements.items()}
            plot_displacements(result.time[start:end], traces, result.channels, path)
            written.append(path)
    except (ImportError, RailbridgeError):
        pass
    return written


@dataclass(frozen=True)
class ReducedRecord:
    """What :func:`write_reduction` wrote for one record, read back
    (:func:`read_reduction`): its folder, the speed the reduction used (m/s), and per
    channel its location, quantity and numbers (``None`` where the reduction wrote none),
    with each load channel's wheel loads (N) from ``wheels.csv``."""

    folder: Path
    speed: float
    channels: list[dict[str, Any]]
    wheel_loads: dict[str, list[float]]

    def channel(
        self, quantity: str, rail: int, location: str | None, field_name: str
    ) -> dict[str, Any] | None:
        """The one ``quantity`` channel under ``rail`` (1 left: a location ending in L, as
        :func:`reduce_record` tells the rails apart; 2 right: any other), of those whose
        location starts with ``location`` if given; None if there is none; one line naming
        ``field_name`` if there are several."""
        found = [
            c
            for c in self.channels
            if c["quantity"] == quantity
            and (1 if c["location"].upper().endswith("L") else 2) == rail
            and (location is None or c["location"].upper().startswith(location.upper()))
        ]
        if len(found) > 1:
            names = ", ".join(f"{c['channel']} ({c['location']})" for c in found)
            raise InputError(
                field_name,
                f"{self.folder}: {names}",
                f"one {quantity} channel per rail (--records-location chooses by location)",
            )
        return found[0] if found else None


def _number(value: Any) -> float | None:
    """A finite number, or None for a value the reduction left out (``null``)."""
    if value is None:
        return None
    number = float(value)
    if not np.isfinite(number):
        raise ValueError(value)
    return number


def read_reduction(folder: str | Path, field_name: str = "folder") -> ReducedRecord:
    """The output of ``railbridge field reduce --out FOLDER`` (:func:`write_reduction`): one
    line naming ``field_name`` if its ``channels.json`` or ``wheels.csv`` is missing or not
    what that command writes (a channel without a name, location or quantity, a number that
    is not finite, a speed that is not positive)."""
    path = Path(folder)
    what = "a folder written by railbridge field reduce (channels.json and wheels.csv)"
    try:
        document = json.loads((path / "channels.json").read_text(encoding="utf-8"))
        with (path / "wheels.csv").open(newline="", encoding="utf-8") as stream:
            wheels = list(csv.DictReader(stream))
        speed = _number(document["passage"]["used_speed_m_s"])
        channels = []
        for entry in document["channels"]:
            channel: dict[str, Any] = {
                k: str(entry[k]) for k in ("channel", "location", "quantity")
            }
            for key in ("rigid_body_movement_m", "net_displacement_m", "maximum_m"):
                channel[key] = _number(entry.get(key))
            channels.append(channel)
        loads: dict[str, list[float]] = {}
        for wheel in wheels:
            load = _number(wheel["load_n"])
            if load is None:
                raise ValueError(wheel)
            loads.setdefault(str(wheel["channel"]), []).append(load)
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        raise InputError(field_name, str(folder), what) from None
    if speed is None or speed <= 0.0:
        raise InputError(field_name, str(folder), f"{what}, with a positive speed")
    return ReducedRecord(path, speed, channels, loads)
