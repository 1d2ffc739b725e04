"""The train's speed and entry time read from a record's axle passages, as test engineers do.

A shear-load circuit reads a wheel only while the wheel is within a few inches of it
(Section 3.4.1), so a load channel is a row of short pulses, one per wheel of its rail. The
peak of each pulse is when that wheel passes the gauge: ``t_i = t_0 + (p + d_i) / V`` with
``p`` the gauge's distance from the span's entry support, ``d_i`` the wheel's distance behind
the first axle (the train's axle layout) and ``t_0`` the time the first axle reaches the
support. The passage times are matched against the layout (every pair of pulses against
every pair of axles proposes a speed and an entry time; the proposal that puts a pulse
nearest to the most axles wins), and the matched pairs of all load channels are fitted by
least squares for ``1/V`` and ``t_0``.

The match also checks the train: with the right train every axle finds its pulse and the
pulses lie on one straight line of time against axle distance; with the wrong train's
layout axles go unmatched or lie off the line by more than :data:`POSITION_TOLERANCE`. A
train whose speed changes during the passage bends the line (a least-squares line is ``a T²/12``
off it at the ends): more than about 0.55 % over a 30 mph passage also fails, and needs ``--force``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.assembly.wheels import wheel_table
from railbridge.errors import InputError
from railbridge.field.records import CIRCUIT_HALF_WIDTH, Channel, Record
from railbridge.model.train import Train

#: How far (m) a matched axle may lie off the fitted constant-speed line before the layout is
#: called a mismatch: one inch, a quarter of a load circuit's half-width (Section 3.4.1: "a few
#: inches"), or one sample's travel if that is longer. Test trains run at constant speed; the
#: two thesis trains differ by 5 in in one car's truck spacing, which this tells apart.
POSITION_TOLERANCE = 0.0254
#: Share of the layout's axles that must each find a pulse.
MATCHED_SHARE = 0.9
#: An axle matches a pulse within this share of the closest axles' passing interval.
MATCH_WINDOW = 0.25
#: The speeds a record is searched over (m/s): walking pace to 150 mph.
SPEED_RANGE = (0.2, 67.0)
#: How far (relative) the given speed may be from the record's before it is refused: half the
#: smallest relative gap between the nominal speeds of the thesis's test runs (10 mph steps,
#: 40 to 50 mph being 20 %), so a record filed under a neighbouring speed is refused, while a
#: driver holding the nominal speed within a few mph is accepted. The record's own speed is
#: what the reduction then uses (a 1 % error would already misplace the last wheels' windows).
SPEED_TOLERANCE = 0.10


@dataclass(frozen=True)
class Passage:
    """The constant-speed passage that best fits a record's axle pulses."""

    speed: float  # m/s
    speed_uncertainty: float  # m/s, two standard errors of the fit
    entry_time: float  # s, first axle at the span's entry support
    matched: int  # axles (over all load channels) that found a pulse
    expected: int  # axles the layout puts on the load channels' rails
    worst_offset: float  # m, the largest distance of a matched axle off the fitted line
    tolerance: float  # m, the largest distance allowed
    channels: tuple[str, ...]

    @property
    def fits(self) -> bool:
        """Whether the train's layout fits the record (see the module docstring)."""
        return self.matched >= MATCHED_SHARE * self.expected and (
            self.worst_offset <= self.tolerance
        )

    def as_dict(self) -> dict[str, object]:
        """The numbers with units in their keys, for the outputs."""
        return {
            "speed_m_s": self.speed,
            "speed_mph": self.speed / MPH,
            "speed_uncertainty_m_s": self.speed_uncertainty,
            "entry_time_s": self.entry_time,
            "axles_matched": self.matched,
            "axles_expected": self.expected,
            "worst_axle_offset_m": self.worst_offset,
            "axle_offset_tolerance_m": self.tolerance,
            "load_channels": list(self.channels),
        }


MPH = 0.44704  # m/s


def pulse_times(
    values: NDArray[np.float64], time_step: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Times (from the record's start, s) and heights of the pulses of one load channel.

    A pulse is a run of samples above ``max(6σ, 10 % of the largest)`` (``σ`` the noise, from
    the median absolute deviation: the circuit reads nothing most of the time); runs closer
    than the shorter one's length are one pulse; its time is the parabola through the
    largest sample and its neighbours. The pulses' sign is that of the larger excursion from
    the median (a circuit wired either way). No pulse if the largest value is within 10 σ.
    """
    x = values - np.median(values)
    if -float(x.min()) > float(x.max()):
        x = -x
    sigma = 1.4826 * float(np.median(np.abs(x)))
    peak = float(x.max())
    if not peak > 10.0 * sigma:
        return np.zeros(0), np.zeros(0)
    above = (x > max(6.0 * sigma, 0.1 * peak)).view(np.int8)
    edges = np.diff(np.concatenate(([0], above, [0])).astype(np.int8))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    runs: list[list[int]] = []
    for start, end in zip(starts.tolist(), ends.tolist(), strict=True):
        if runs and start - runs[-1][1] <= min(end - start, runs[-1][1] - runs[-1][0]):
            runs[-1][1] = end
        else:
            runs.append([start, end])
    times, heights = [], []
    for start, end in runs:
        index = start + int(np.argmax(x[start:end]))
        shift = 0.0
        if 0 < index < x.size - 1:
            left, middle, right = x[index - 1], x[index], x[index + 1]
            curvature = left - 2.0 * middle + right
            if curvature < 0.0:
                shift = float(np.clip(0.5 * (left - right) / curvature, -0.5, 0.5))
        times.append((index + shift) * time_step)
        heights.append(float(x[index]))
    return np.asarray(times), np.asarray(heights)


def estimate_passage(record: Record, channels: list[Channel], train: Train) -> Passage | None:
    """The speed and entry time from the record's load channels with a gauge position (None
    if it has none, or no channel has pulses)."""
    wheels = wheel_table(train)
    dt = record.time_step
    start = float(record.time[0])
    problems: list[tuple[str, NDArray[np.float64], NDArray[np.float64]]] = []
    heights: dict[str, NDArray[np.float64]] = {}
    for channel in channels:
        raw = record.channels.get(channel.name)
        if channel.quantity != "load" or channel.position is None or raw is None:
            continue
        if not np.isfinite(raw).all():
            continue
        rail = 1 if channel.location.upper().endswith("L") else 2
        distances = np.sort(channel.position + wheels.distance[wheels.rail == rail])
        pulses, heights[channel.name] = pulse_times(raw, dt)
        if distances.size >= 2 and pulses.size >= 2:
            problems.append((channel.name, pulses, distances))
    if not problems:
        return None
    closest = min(float(np.diff(d).min()) for _, _, d in problems)
    # The proposal from the channel with the most pulses, then all channels fitted together.
    name, pulses, distances = max(problems, key=lambda item: item[1].size)
    expected = int(sum(d.size for _, _, d in problems))
    names = tuple(item[0] for item in problems)
    proposal = _best_proposal(pulses, heights[name], distances, closest)
    if proposal is None:  # no two pulses a train could make
        return Passage(
            math.nan, math.nan, math.nan, 0, expected, math.inf, POSITION_TOLERANCE, names
        )
    slope, intercept = proposal
    times = where = np.zeros(0)
    for _ in range(3):
        pairs = [_matches(p, d, slope, intercept, closest) for _, p, d in problems]
        times = np.concatenate([t for t, _ in pairs])
        where = np.concatenate([d for _, d in pairs])
        if times.size < 2:
            break
        slope, intercept = np.polyfit(where, times, 1)
    if times.size < 2:
        return Passage(
            math.nan, math.nan, math.nan, 0, expected, math.inf, POSITION_TOLERANCE, names
        )
    residual = times - (intercept + slope * where)
    speed = 1.0 / float(slope)
    spread = float(np.sum((where - where.mean()) ** 2))
    scatter = math.sqrt(float(residual @ residual) / max(1, times.size - 2))
    scatter = max(scatter, dt / math.sqrt(12.0))  # a sample's quantization at the least
    slope_error = scatter / math.sqrt(spread) if spread > 0.0 else math.inf
    return Passage(
        speed=speed,
        speed_uncertainty=2.0 * slope_error * speed**2,
        entry_time=start + float(intercept),
        matched=int(times.size),
        expected=expected,
        worst_offset=float(np.max(np.abs(residual))) * speed,
        tolerance=max(POSITION_TOLERANCE, speed * dt),
        channels=names,
    )


def _best_proposal(
    pulses: NDArray[np.float64],
    heights: NDArray[np.float64],
    distances: NDArray[np.float64],
    closest: float,
) -> tuple[float, float] | None:
    """The ``(1/V, t_0)`` proposed by a pair of pulses and a pair of axles that puts a pulse
    nearest to the most axles (ties: the smaller sum of squared misses), None if no pair gives
    a speed in :data:`SPEED_RANGE`. Only the largest ``3 n`` pulses propose (``n`` axles), so
    that noise cannot make the search slow."""
    if pulses.size > 3 * distances.size:
        pulses = np.sort(pulses[np.argsort(heights)[-3 * distances.size :]])
    first, second = np.triu_indices(pulses.size, 1)
    axle_a, axle_b = np.triu_indices(distances.size, 1)
    slope = (pulses[second][:, None] - pulses[first][:, None]) / (
        distances[axle_b][None, :] - distances[axle_a][None, :]
    )
    intercept = pulses[first][:, None] - slope * distances[axle_a][None, :]
    slope, intercept = slope.ravel(), intercept.ravel()
    keep = (slope > 1.0 / SPEED_RANGE[1]) & (slope < 1.0 / SPEED_RANGE[0])
    slope, intercept = slope[keep], intercept[keep]
    if slope.size == 0:
        return None
    best_score, best = -math.inf, (float(slope[0]), float(intercept[0]))
    for chunk in range(0, slope.size, 20000):
        b = slope[chunk : chunk + 20000, None]
        a = intercept[chunk : chunk + 20000, None]
        predicted = a + b * distances[None, :]
        miss = _nearest_miss(pulses, predicted)
        window = MATCH_WINDOW * closest * b
        matched = miss <= window
        score = matched.sum(axis=1) - (np.where(matched, miss / window, 0.0) ** 2).sum(axis=1) / (
            distances.size + 1
        )
        index = int(np.argmax(score))
        if score[index] > best_score:
            best_score = float(score[index])
            best = (float(b[index, 0]), float(a[index, 0]))
    return best


def _nearest_miss(pulses: NDArray[np.float64], predicted: NDArray[np.float64]) -> np.ndarray:
    """``|predicted - nearest pulse|`` for every predicted time."""
    right = np.clip(np.searchsorted(pulses, predicted), 0, pulses.size - 1)
    left = np.clip(right - 1, 0, pulses.size - 1)
    return np.minimum(np.abs(pulses[right] - predicted), np.abs(pulses[left] - predicted))


def _matches(
    pulses: NDArray[np.float64],
    distances: NDArray[np.float64],
    slope: float,
    intercept: float,
    closest: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The pulse time and the axle distance of every axle that has a pulse within the match
    window of its predicted time, each pulse used once."""
    predicted = intercept + slope * distances
    right = np.clip(np.searchsorted(pulses, predicted), 0, pulses.size - 1)
    left = np.clip(right - 1, 0, pulses.size - 1)
    nearest = np.where(
        np.abs(pulses[right] - predicted) < np.abs(pulses[left] - predicted), right, left
    )
    good = np.abs(pulses[nearest] - predicted) <= MATCH_WINDOW * closest * slope
    _, first = np.unique(nearest[good], return_index=True)
    chosen = np.flatnonzero(good)[first]
    return pulses[nearest[chosen]], distances[chosen]


def check_sampling(record: Record, channels: list[Channel], train: Train, speed: float) -> None:
    """Refuse a record sampled too coarsely for the train at ``speed`` (m/s): a load channel
    needs 3 samples across a wheel's pulse (the circuit's width at that speed), any channel
    4 samples between the closest axles' passages. A time column in ms instead of s fails
    this by a factor of 1000 and is named as the likely cause."""
    dt = record.time_step
    wheels = wheel_table(train)
    spacing = np.diff(np.unique(wheels.distance))
    closest = float(spacing.min()) if spacing.size else 1.0
    if any(c.quantity == "load" and c.name in record.channels for c in channels):
        limit = 2.0 * CIRCUIT_HALF_WIDTH / speed / 3.0
        reason = "3 samples across a wheel's pulse on a load circuit"
    else:
        limit = closest / speed / 4.0
        reason = "4 samples between the closest axles"
    if dt > limit:
        hint = "; is the time column in ms?" if dt * 1e-3 <= limit else ""
        raise InputError(
            "RECORD.time",
            f"a sample interval of {dt:.6g} s",
            f"at most {limit:.3g} s at {speed / MPH:.4g} mph, for {reason}{hint}",
        )


def check_duration(record: Record, train: Train, speed: float) -> None:
    """Refuse a record too short for every axle of the train to pass one gauge at
    ``speed``."""
    wheels = wheel_table(train)
    needed = float(np.ptp(wheels.distance)) / speed
    have = float(record.time[-1] - record.time[0])
    if have < needed:
        raise InputError(
            "RECORD",
            f"{have:.4g} s of samples",
            f"at least the {needed:.4g} s the train's axles take to pass a gauge at "
            f"{speed / MPH:.4g} mph",
        )


def checked_passage(
    passage: Passage | None,
    speed: float,
    speed_text: str,
    train_name: str,
    force: bool,
) -> tuple[float, list[str]]:
    """The speed (m/s) to reduce with and the notes to print.

    The record's own speed when its axle passages fit the train and the given ``speed`` is
    within :data:`SPEED_TOLERANCE` of it; otherwise one line naming ``--train`` (the layout
    does not fit) or ``--speed`` (it disagrees), unless ``force``: then the given speed, with
    a note. Without a load channel to read, the given speed, with a note.
    """
    if passage is None:
        return speed, [
            "--speed not checked: the record has no load channel with a gauge position and "
            "axle pulses"
        ]
    estimate = passage.speed / MPH
    uncertainty = passage.speed_uncertainty / MPH
    if not passage.fits:
        found = (
            f"{passage.matched} of {passage.expected} axles found, the worst "
            f"{1e3 * passage.worst_offset:.0f} mm off, {1e3 * passage.tolerance:.0f} mm allowed"
            if passage.matched
            else f"no two of the record's load pulses fit {SPEED_RANGE[0]}-{SPEED_RANGE[1]} m/s"
        )
        allowed = (
            f"a train whose axle layout fits the record's axle passages at one speed "
            f"({found}); check --train, or pass --force"
        )
        if not force:
            raise InputError("--train", train_name, allowed)
        return speed, [f"--force: --train {train_name!r} kept, although it is not {allowed}"]
    if abs(speed - passage.speed) > SPEED_TOLERANCE * passage.speed:
        allowed = (
            f"within {100 * SPEED_TOLERANCE:.0f} % of the {estimate:.2f} mph (+/- "
            f"{uncertainty:.2g}) the record's axle passages give; pass --speed "
            f'"{estimate:.2f} mph", or --force'
        )
        if not force:
            raise InputError("--speed", speed_text, allowed)
        return speed, [f"--force: reduced at --speed {speed_text}, not {allowed.split(';')[0]}"]
    return passage.speed, []
