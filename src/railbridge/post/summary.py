"""Engineering numbers of one run: maxima at midspan, DLF and DDF (thesis Section 4.5.3 j).

* ``DDF = D_d / D_s``: the largest dynamic midspan displacement over the largest static one,
  the latter from the influence line of the lumped span under the rolling wheel weights.
* ``DLF = L_d / L_s``: the largest wheel-rail load of a wheel next to midspan over the largest
  static wheel load ``(M_s + M_u) g``.

Values come in pairs, ``[chord or rail 1, chord or rail 2]``. Rail 1 lies over chord 1 and is
the thesis's *left rail* (its first printed column, ``DDISP(5)``, ``CON FOR(5)``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING

import numpy as np

from railbridge.post.guards import lift_off_events
from railbridge.post.midspan import midspan_weights

if TYPE_CHECKING:
    from railbridge.results.response import Response

Pair = tuple[float, float]


def _pair(values: np.ndarray) -> Pair:
    return (float(values[0]), float(values[1]))


@dataclass(frozen=True)
class Summary:
    """The JSON summary of a run, in SI units (see :func:`summarize`)."""

    fundamental_frequency_hz: float
    midspan_displacement_max_m: Pair
    midspan_static_displacement_max_m: Pair
    midspan_acceleration_max_m_s2: Pair
    midspan_acceleration_min_m_s2: Pair
    midspan_wheel_load_max_n: Pair
    static_wheel_load_max_n: Pair
    dynamic_displacement_factor: Pair
    dynamic_load_factor: Pair
    fidelity: str
    steps: int
    warnings: tuple[str, ...] = ()
    lift_off: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, object]:
        """A JSON-ready dictionary; pairs become two-element lists, NaN becomes None (e.g. a
        factor of the unloaded chord of a single beam)."""

        def clean(value: object) -> object:
            if isinstance(value, float) and math.isnan(value):
                return None
            return value

        return {
            key: [clean(item) for item in value] if isinstance(value, tuple) else clean(value)
            for key, value in asdict(self).items()
        }


def summarize(response: Response) -> Summary:
    """Midspan maxima, DLF and DDF of ``response``."""
    span = response.scenario.span
    weights = midspan_weights(span)
    stride = response.report_stride
    displacement = response.displacement[::stride] @ weights.T
    acceleration = response.acceleration[::stride] @ weights.T
    static = response.static_displacement @ weights.T
    dynamic_max = displacement.max(axis=0)
    static_max = static.max(axis=0)
    loads = response.midspan_wheel_load
    load_max = np.array(
        [
            np.nanmax(loads[:, rail]) if np.any(np.isfinite(loads[:, rail])) else np.nan
            for rail in (0, 1)
        ]
    )
    static_loads = response.wheels.static_loads(response.scenario.gravity)
    static_wheel = np.array([static_loads[response.wheels.rail == rail].max() for rail in (1, 2)])
    with np.errstate(divide="ignore", invalid="ignore"):
        ddf = dynamic_max / static_max
    return Summary(
        fundamental_frequency_hz=response.fundamental_frequency,
        midspan_displacement_max_m=_pair(dynamic_max),
        midspan_static_displacement_max_m=_pair(static_max),
        midspan_acceleration_max_m_s2=_pair(acceleration.max(axis=0)),
        midspan_acceleration_min_m_s2=_pair(acceleration.min(axis=0)),
        midspan_wheel_load_max_n=_pair(load_max),
        static_wheel_load_max_n=_pair(static_wheel),
        dynamic_displacement_factor=_pair(ddf),
        dynamic_load_factor=_pair(load_max / static_wheel),
        fidelity=response.scenario.fidelity,
        steps=int(response.time.size - 1),
        warnings=response.warnings,
        lift_off=tuple(event.describe() for event in lift_off_events(response)),
    )
