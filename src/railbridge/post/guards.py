"""Checks on a run: wheels that would lift off the rail, and time steps that are too coarse.

The thesis assumes that every wheel stays on the rail (Section 4.4.1). When a computed
wheel-rail load goes negative the contact would be in tension; :func:`lift_off_events` says
which wheel, when and by how much, so that such a load is not reported as if it were real.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from railbridge.errors import InputError
from railbridge.model.scenario import Scenario

if TYPE_CHECKING:
    from railbridge.results.response import Response

#: Steps per period of the span's fundamental mode below which results are inaccurate.
STEPS_PER_PERIOD_WARNING = 20


@dataclass(frozen=True)
class LiftOff:
    """A wheel whose computed load went negative while on the span."""

    vehicle: int
    axle: int
    rail: int
    start_time: float
    end_time: float
    minimum_load: float

    def describe(self) -> str:
        """One line for a report."""
        return (
            f"wheel of vehicle {self.vehicle + 1}, axle {self.axle + 1}, rail {self.rail}: "
            f"tensile contact force down to {self.minimum_load / 1000:.2f} kN between "
            f"t = {self.start_time:.4f} s and {self.end_time:.4f} s (it would lift off; "
            "the model keeps it on the rail)"
        )


def lift_off_events(response: Response) -> list[LiftOff]:
    """Every interval in which a wheel on the span has a negative wheel-rail load."""
    positions = response.wheel_position
    length = response.scenario.span.length
    on_span = (positions >= 0.0) & (positions <= length)
    negative = (response.wheel_load < 0.0) & on_span
    events = []
    wheels = response.wheels
    for wheel in np.flatnonzero(negative.any(axis=0)):
        steps = np.flatnonzero(negative[:, wheel])
        breaks = np.flatnonzero(np.diff(steps) > 1)
        for run in np.split(steps, breaks + 1):
            events.append(
                LiftOff(
                    vehicle=int(wheels.vehicle[wheel]),
                    axle=int(wheels.axle[wheel]),
                    rail=int(wheels.rail[wheel]),
                    start_time=float(response.time[run[0]]),
                    end_time=float(response.time[run[-1]]),
                    minimum_load=float(response.wheel_load[run, wheel].min()),
                )
            )
    return events


def time_step_warnings(
    scenario: Scenario, circular_frequency: float, highest_frequency: float
) -> list[str]:
    """Warnings about the time step, and an error for an unstable one.

    * fewer than 20 steps per period of the span's fundamental mode: inaccurate (warned);
    * Newmark with ``γ < 1/2`` has negative numerical damping and grows: refused;
    * Newmark with ``β < γ/2`` is only conditionally stable: refused when ``ω_max Δt``
      exceeds ``1/√(γ/2 - β)`` (Newmark 1959; Bathe, *Finite Element Procedures*, Sec. 9.4);
    * Wilson-θ below θ = 1.37 is only conditionally stable: warned.
    """
    dt = scenario.time_step
    spec = scenario.integrator
    warnings = []
    period = 2.0 * math.pi / circular_frequency
    if dt > period / STEPS_PER_PERIOD_WARNING:
        warnings.append(
            f"time_step {dt:g} s is coarser than T1/{STEPS_PER_PERIOD_WARNING} = "
            f"{period / STEPS_PER_PERIOD_WARNING:.3g} s for the span's fundamental mode "
            f"({1.0 / period:.2f} Hz); results will be inaccurate"
        )
    if spec.method == "newmark":
        if spec.gamma < 0.5:
            raise InputError(
                "run.gamma", spec.gamma, "0.5 or more (Newmark with gamma < 1/2 is unstable)"
            )
        if spec.beta < spec.gamma / 2.0:
            limit = 1.0 / math.sqrt(spec.gamma / 2.0 - spec.beta)
            if highest_frequency * dt > limit:
                raise InputError(
                    "run.time_step",
                    dt,
                    f"at most {limit / highest_frequency:.3g} s: Newmark with beta = "
                    f"{spec.beta:g} < gamma/2 is only conditionally stable and the span's "
                    f"highest mode ({highest_frequency / (2 * math.pi):.3g} Hz) needs "
                    f"omega_max dt <= {limit:.3g}",
                )
    if spec.method == "wilson" and spec.theta < 1.37:
        warnings.append(f"Wilson theta = {spec.theta:g} < 1.37 is only conditionally stable")
    return warnings
