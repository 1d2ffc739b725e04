"""Prescribed kinematics, tabulated before the time loop.

Where each wheel is, which structure degrees of freedom the rail under it moves with and with
what weights, depend only on time (the train moves at constant speed). They are computed here
for a block of steps at once, vectorised, so that the time loop only integrates.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.assembly.coupled import CoupledSystem

Array = NDArray[np.float64]
IndexArray = NDArray[np.int_]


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
    """

    first: int
    time: Array
    positions: Array
    index: IndexArray
    weight: Array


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
    return Excitation(
        first=first,
        time=time,
        positions=positions,
        index=index.reshape(count, wheels, width),
        weight=weight.reshape(count, wheels, width),
    )
