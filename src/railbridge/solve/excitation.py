"""Prescribed kinematics, tabulated before the time loop.

Where each wheel is, which structure degrees of freedom the rail under it moves with and with
what weights, depend only on time (the train moves at constant speed). They are computed here
for a block of steps at once, vectorised, so that the time loop only integrates: for the
coupled multi-span system (:func:`tabulate`) and for the thesis's single span
(:func:`tabulate_span`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit
from numpy.typing import NDArray

from railbridge.assembly.coupled import CoupledSystem
from railbridge.assembly.system import System
from railbridge.model.irregularity import RailProfile
from railbridge.profiles.irregularity import Irregularity

Array = NDArray[np.float64]
IndexArray = NDArray[np.int64]


@dataclass(frozen=True)
class Excitation:
    """The wheels' kinematics over steps ``first .. first + len(time) - 1``.

    Attributes
    ----------
    first:
        The first step tabulated.
    time:
        ``(steps,)`` times (s).
    positions:
        ``(steps, wheels)``: ``x_i`` (m).
    index, weight:
        ``(steps, wheels, p)``: the structure degrees of freedom under each wheel and their
        weights ``N_i`` (all weights 0 for a wheel off the structure).
    elevation:
        ``(steps, wheels)``: the irregularity ``r_i`` each wheel rolls over (m, downward
        positive; zeros on a smooth track).
    irregular_load:
        ``(steps, wheels)``: ``q_i = k_c r_i + c_c ṙ_i``, what it does through the contact.
    irregular_static:
        ``(steps, wheels)``: its static part ``k_c r_i`` alone (for a static solution).
    elevation_rate:
        ``(steps, wheels)``: ``ṙ_i = V dr/dx`` (m/s).
    """

    first: int
    time: Array
    positions: Array
    index: IndexArray
    weight: Array
    elevation: Array
    irregular_load: Array
    irregular_static: Array
    elevation_rate: Array


def tabulate(
    system: CoupledSystem, speed: float, time_step: float, first: int, count: int
) -> Excitation:
    """The kinematics of steps ``first`` to ``first + count - 1``."""
    time = np.asarray(np.arange(first, first + count) * time_step, dtype=np.float64)
    positions = system.wheels.positions(time, speed)
    wheels = system.wheels.count
    rails = np.broadcast_to(system.wheels.rail, (count, wheels)).ravel()
    index, weight = system.structure.wheel_weights(positions.ravel(), rails)
    width = index.shape[1]
    elevation = np.zeros((count, wheels))
    load = np.zeros((count, wheels))
    static = np.zeros((count, wheels))
    rate = np.zeros((count, wheels))
    irregularity = system.irregularity
    if not irregularity.is_smooth:
        table = system.wheels
        elevation, slope = irregularity.seen(
            positions, speed * time, table.vehicle, table.axle, table.rail
        )
        static = table.contact_stiffness * elevation
        rate = speed * slope
        load = static + table.contact_damping * rate
    return Excitation(
        first=first,
        time=time,
        positions=positions,
        index=index.reshape(count, wheels, width),
        weight=weight.reshape(count, wheels, width),
        elevation=elevation,
        irregular_load=load,
        irregular_static=static,
        elevation_rate=rate,
    )


class SpanKinematics(NamedTuple):
    """The wheels' kinematics on a thesis span (:class:`~railbridge.assembly.system.System`)
    over steps ``first .. first + rows - 1``, as the thesis solvers read them; every table is
    ``(rows, wheels, ...)`` in wheel order.

    Attributes
    ----------
    first:
        The first step tabulated.
    on:
        Whether the wheel is on the span (``0 ≤ x ≤ L``).
    x:
        Its position ``x = V t - distance`` (m).
    nodes, weights:
        ``(rows, wheels, 4)``: Eq. 4.14's response-layout nodes (``-1`` at a support) and
        weights, ordered chord-1 left, chord-1 right, chord-2 left, chord-2 right (set only
        where ``on``: a long train has most of its wheels off the span).
    profile:
        ``k r + c ṙ``, the load the irregularity ``r`` the wheel rolls over puts through its
        suspension (zero on a smooth rail).
    elevation:
        ``r``: the irregularity the wheel sees (the rail profile under it and any flat on
        its tread; :mod:`railbridge.profiles.irregularity`).
    irregular:
        Whether there is any irregularity.
    """

    first: int
    on: NDArray[np.bool_]
    x: Array
    nodes: IndexArray
    weights: Array
    profile: Array
    elevation: Array
    irregular: bool


def tabulate_span(
    system: System,
    speed: float,
    time_step: float,
    profile: RailProfile,
    first: int,
    rows: int,
    irregularity: Irregularity | None = None,
) -> SpanKinematics:
    """The :class:`SpanKinematics` of steps ``first .. first + rows - 1``.

    Each number is computed as the thesis loops once computed it inside the step loop
    (``x = (V·step)·Δt - distance``; Eq. 4.14 with ``α = x/ℓ_s - j`` clipped to the span;
    a piecewise-linear profile evaluated on the segment whose left point is the last one at or
    before ``x``), so moving the work here changed no digit of any result. It is compiled: a
    slow crossing tabulates millions of wheel positions. ``irregularity`` (track profiles per
    rail, wheel flats) adds its ``r`` and ``k r + c V r'`` on top of ``profile``'s.
    """
    span = system.span
    wheels = system.wheels
    count = wheels.count
    tables = SpanKinematics(
        first=first,
        on=np.empty((rows, count), dtype=np.bool_),
        x=np.empty((rows, count)),
        nodes=np.empty((rows, count, 4), dtype=np.int64),
        weights=np.empty((rows, count, 4)),
        profile=np.zeros((rows, count)),
        elevation=np.zeros((rows, count)),
        irregular=len(profile.positions) >= 2
        or (irregularity is not None and not irregularity.is_smooth),
    )
    _fill_span_tables(
        np.array(
            [speed, time_step, span.segment_length, span.length, span.chord_share(1),
             span.chord_share(2)]
        ),
        np.array([span.segments, span.nodes_per_chord], dtype=np.int64),
        wheels.distance, wheels.rail.astype(np.int64), wheels.stiffness, wheels.damping,
        np.asarray(profile.positions, dtype=float), np.asarray(profile.elevations, dtype=float),
        tables,
    )  # fmt: skip
    if irregularity is not None and not irregularity.is_smooth:
        rolled = np.asarray(speed * np.arange(first, first + rows) * time_step, dtype=np.float64)
        r, slope = irregularity.seen(tables.x, rolled, wheels.vehicle, wheels.axle, wheels.rail)
        tables.elevation[:] += r
        tables.profile[:] += wheels.stiffness * r + wheels.damping * speed * slope
    return tables


@njit(cache=True, error_model="numpy")
def _fill_span_tables(
    scalars: Array,
    sizes: IndexArray,
    distance: Array,
    rail: IndexArray,
    stiffness: Array,
    damping: Array,
    points: Array,
    heights: Array,
    tables: SpanKinematics,
) -> None:  # pragma: no cover - compiled
    """Fill ``tables`` (see :func:`tabulate_span`); ``scalars`` are ``V, Δt, ℓ_s, L, γ₁, γ₂``
    and ``sizes`` the segments and nodes per chord."""
    speed, dt, ls, length = scalars[0], scalars[1], scalars[2], scalars[3]
    segments, n = sizes[0], sizes[1]
    for row in range(tables.x.shape[0]):
        speed_t = speed * (tables.first + row) * dt
        for i in range(distance.size):
            x = speed_t - distance[i]
            tables.x[row, i] = x
            on = x >= 0.0 and x <= length
            tables.on[row, i] = on
            if points.size >= 2:
                height, slope = _profile_at(x, points, heights)
                tables.profile[row, i] = stiffness[i] * height + damping[i] * speed * slope
                tables.elevation[row, i] = height
            if not on:
                continue  # only the wheels on the span have nodes (a long train: most are off)
            scaled = min(max(x / ls, 0.0), float(segments))
            segment = min(math.floor(scaled), segments - 1)
            alpha = scaled - segment
            gamma = scalars[4 + rail[i] - 1]
            weights = tables.weights[row, i]
            weights[0] = (1.0 - gamma) * (1.0 - alpha)
            weights[1] = (1.0 - gamma) * alpha
            weights[2] = gamma * (1.0 - alpha)
            weights[3] = gamma * alpha
            nodes = tables.nodes[row, i]
            left_ok = segment >= 1
            right_ok = segment + 1 <= n
            nodes[0] = segment - 1 if left_ok else -1
            nodes[1] = segment if right_ok else -1
            nodes[2] = n + segment - 1 if left_ok else -1
            nodes[3] = n + segment if right_ok else -1


@njit(cache=True, error_model="numpy")
def _profile_at(x: float, positions: Array, elevations: Array) -> tuple[float, float]:
    """``r(x)`` and ``r'(x)`` of a piecewise-linear profile, zero outside its points."""
    count = positions.size
    if count < 2 or x < positions[0] or x > positions[count - 1]:
        return 0.0, 0.0
    low = 0
    high = count - 1
    while high - low > 1:
        middle = (low + high) // 2
        if positions[middle] <= x:
            low = middle
        else:
            high = middle
    slope = (elevations[high] - elevations[low]) / (positions[high] - positions[low])
    return elevations[low] + slope * (x - positions[low]), slope
