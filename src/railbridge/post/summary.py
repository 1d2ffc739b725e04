"""Engineering numbers of one run: maxima at midspan, DLF and DDF (thesis Section 4.5.3 j).

* ``DDF = D_d / D_s``: the largest dynamic midspan displacement over the largest static one,
  the latter from the influence line of the lumped span under the rolling wheel weights.
* ``DLF = L_d / L_s``: the largest wheel-rail load of a wheel next to midspan over the largest
  static wheel load ``(M_s + M_u) g``.

Values come in pairs, ``[chord or rail 1, chord or rail 2]``. Rail 1 lies over chord 1 and is
the thesis's *left rail* (its first printed column, ``DDISP(5)``, ``CON FOR(5)``).

A *single beam* (both rails on one chord, as :func:`railbridge.model.loads.single_beam` poses
it) has one value each instead: the loaded chord's displacements and accelerations, and the
load of a whole axle (its two wheels act at the same point of the beam). Reporting a second,
unloaded chord would give zeros and a DDF of 0/0.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from railbridge.post.guards import lift_off_events
from railbridge.post.midspan import loaded_chord, midspan_segment_mask, midspan_weights

if TYPE_CHECKING:
    from railbridge.results.response import Response

#: One value per chord or rail (two), or one for a single beam.
Values = tuple[float, ...]

Array = NDArray[np.float64]


def _values(values: Array) -> Values:
    return tuple(float(value) for value in values)


@dataclass(frozen=True)
class Summary:
    """The JSON summary of a run, in SI units (see :func:`summarize`).

    Every :data:`Values` field holds ``[chord or rail 1, chord or rail 2]``, or one value when
    ``single_beam`` is true. ``notes`` says why a value is NaN (``null`` in JSON), if one is.
    """

    fundamental_frequency_hz: float
    midspan_displacement_max_m: Values
    midspan_static_displacement_max_m: Values
    midspan_acceleration_max_m_s2: Values
    midspan_acceleration_min_m_s2: Values
    midspan_wheel_load_max_n: Values
    static_wheel_load_max_n: Values
    dynamic_displacement_factor: Values
    dynamic_load_factor: Values
    fidelity: str
    steps: int
    warnings: tuple[str, ...] = ()
    lift_off: tuple[str, ...] = ()
    single_beam: bool = False
    notes: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, object]:
        """A JSON-ready dictionary; tuples become lists, NaN becomes None."""

        def clean(value: object) -> object:
            if isinstance(value, float) and math.isnan(value):
                return None
            return value

        return {
            key: [clean(item) for item in value] if isinstance(value, tuple) else clean(value)
            for key, value in asdict(self).items()
        }


def midspan_wheel_loads(response: Response) -> tuple[Array, Array]:
    """Per instant, the largest wheel-rail load next to midspan, and the static loads.

    Returns ``(loads, static)``: ``loads`` is ``(steps + 1, 2)``, per rail, or
    ``(steps + 1, 1)`` on a single beam, where the load is that of a whole axle (both wheels
    act at one point of the beam); NaN at an instant with no wheel next to midspan.
    ``static`` holds the largest static load ``(M_s + M_u) g`` per rail (or axle).

    "Next to midspan" is :func:`~railbridge.post.midspan.midspan_segment_mask` with the
    distance a wheel moves in one step, so that a fine mesh cannot miss every wheel. In the
    ``dytmopn-1990`` fidelity on two chords the recorded loads are the original program's
    CONFOR values (``Response.midspan_wheel_load``) and are used as they are.
    """
    scenario = response.scenario
    span = scenario.span
    wheels = response.wheels
    static_loads = wheels.static_loads(scenario.gravity)
    single = loaded_chord(span) is not None
    if scenario.fidelity == "dytmopn-1990" and not single:
        static = np.array([static_loads[wheels.rail == rail].max() for rail in (1, 2)])
        return response.midspan_wheel_load, static
    near = midspan_segment_mask(span, response.wheel_position, scenario.speed * scenario.time_step)
    if single:
        # The wheel table lists each axle's rail-1 wheel, then its rail-2 wheel.
        first = np.flatnonzero(wheels.rail == 1)
        second = np.flatnonzero(wheels.rail == 2)
        groups = [np.arange(first.size)]
        loads = response.wheel_load[:, first] + response.wheel_load[:, second]
        static_per = static_loads[first] + static_loads[second]
        near = near[:, first]
    else:
        groups = [np.flatnonzero(wheels.rail == rail) for rail in (1, 2)]
        loads = response.wheel_load
        static_per = static_loads
    out = np.full((loads.shape[0], len(groups)), np.nan)
    for column, members in enumerate(groups):
        chosen = near[:, members]
        masked = np.where(chosen, loads[:, members], -np.inf)
        best = masked.max(axis=1)
        out[:, column] = np.where(chosen.any(axis=1), best, np.nan)
    static = np.array([static_per[members].max() for members in groups])
    return out, static


def summarize(response: Response) -> Summary:
    """Midspan maxima, DLF and DDF of ``response``."""
    span = response.scenario.span
    weights = midspan_weights(span)
    chord = loaded_chord(span)
    if chord is not None:
        weights = weights[chord : chord + 1]
    stride = response.report_stride
    displacement = response.displacement[::stride] @ weights.T
    acceleration = response.acceleration[::stride] @ weights.T
    static = response.static_displacement @ weights.T
    dynamic_max = displacement.max(axis=0)
    static_max = static.max(axis=0)
    loads, static_wheel = midspan_wheel_loads(response)
    finite = [bool(np.isfinite(loads[:, k]).any()) for k in range(loads.shape[1])]
    load_max = np.array(
        [np.nanmax(loads[:, k]) if finite[k] else np.nan for k in range(loads.shape[1])]
    )
    notes = []
    if not all(finite):
        notes.append(
            "wheel-rail load and DLF: no wheel was on a segment next to midspan at any "
            "recorded step"
        )
    with np.errstate(divide="ignore", invalid="ignore"):
        ddf = dynamic_max / static_max
    return Summary(
        fundamental_frequency_hz=response.fundamental_frequency,
        midspan_displacement_max_m=_values(dynamic_max),
        midspan_static_displacement_max_m=_values(static_max),
        midspan_acceleration_max_m_s2=_values(acceleration.max(axis=0)),
        midspan_acceleration_min_m_s2=_values(acceleration.min(axis=0)),
        midspan_wheel_load_max_n=_values(load_max),
        static_wheel_load_max_n=_values(static_wheel),
        dynamic_displacement_factor=_values(ddf),
        dynamic_load_factor=_values(load_max / static_wheel),
        fidelity=response.scenario.fidelity,
        steps=int(response.time.size - 1),
        warnings=response.warnings,
        lift_off=tuple(event.describe() for event in lift_off_events(response)),
        single_beam=chord is not None,
        notes=tuple(notes),
    )
