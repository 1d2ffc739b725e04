"""Run a :class:`~railbridge.model.crossing.CrossingScenario`: assemble, couple, integrate."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from railbridge._threads import one_blas_thread
from railbridge.assembly.coupled import CoupledSystem, couple
from railbridge.assembly.structure import build_structure
from railbridge.assembly.vehicles import vehicle_blocks
from railbridge.errors import InputError
from railbridge.model.crossing import CrossingScenario
from railbridge.model.scenario import VehicleState
from railbridge.model.vehicle import VEHICLE_DOFS
from railbridge.results.crossing import Crossing
from railbridge.solve.coupled_fast import integrate_fast
from railbridge.solve.coupled_loop import Progress, integrate, static_start
from railbridge.solve.coupled_nonlinear import integrate_nonlinear, static_start_nonlinear

Array = NDArray[np.float64]

#: The solvers of a crossing, by name and by whether the system is nonlinear (a contact that
#: can separate, friction wedges, a support's play): each pair consumes the same coupled
#: system.
SOLVERS = {
    ("fast", False): integrate_fast,
    ("reference", False): integrate,
    ("fast", True): integrate_fast,
    ("reference", True): integrate_nonlinear,
}
#: The static start of each kind of system.
STATIC_STARTS = {False: static_start, True: static_start_nonlinear}


def check_mesh(scenario: CrossingScenario) -> None:
    """Refuse elements longer than the shortest axle spacing of the train: two axles in one
    element would be spread by one cubic, which cannot show the span between them."""
    structure = scenario.structure
    spacings = [
        a - b
        for vehicle in scenario.train.vehicles
        for a, b in zip(vehicle.axle_offsets, vehicle.axle_offsets[1:], strict=False)
    ]
    if not spacings:
        return
    shortest = min(spacings)
    for index, (length, count) in enumerate(
        zip(structure.spans, structure.elements_per_span, strict=True)
    ):
        if length / count > shortest:
            needed = math.ceil(length / shortest)
            raise InputError(
                f"structure.elements_per_span[{index}]",
                count,
                f"at least {needed}: elements no longer than the train's shortest axle "
                f"spacing ({shortest:.3f} m)",
            )


def coupled_system(scenario: CrossingScenario) -> CoupledSystem:
    """The coupled system of ``scenario``, its wheels placed so the first axle is at
    :attr:`~railbridge.model.crossing.CrossingScenario.start` at ``t = 0``."""
    check_mesh(scenario)
    system = couple(
        build_structure(scenario.structure),
        vehicle_blocks(scenario.train, scenario.gravity),
        scenario.contact_stiffness,
        scenario.contact_damping,
        scenario.contact,
    )
    wheels = replace(system.wheels, distance=system.wheels.distance - scenario.start)
    return replace(system, wheels=wheels, irregularity=scenario.irregularity)


def simulate_crossing(
    scenario: CrossingScenario, progress: Progress | None = None, solver: str = "fast"
) -> Crossing:
    """The crossing of ``scenario``.

    ``solver="fast"`` (:mod:`railbridge.solve.coupled_fast`: one factorization, wheels as a
    low-rank update) or ``"reference"`` (:mod:`railbridge.solve.coupled_loop`: the full sparse
    matrix factorized every step); they agree to round-off.
    """
    if solver not in ("fast", "reference"):
        raise InputError("solver", solver, "one of fast, reference")
    with one_blas_thread():  # the same bits from Python as from the command line
        return _simulate_crossing(scenario, progress, solver)


def entry_state(
    system: CoupledSystem,
    states: tuple[VehicleState, ...],
    initial: tuple[Array, Array] | None = None,
) -> tuple[Array, Array]:
    """``initial`` (the state at rest when None) with each vehicle's body displaced and
    moving as ``states`` says (front vehicle first): its ``bounce``, ``pitch`` and ``roll``
    degrees of freedom (a car on trucks: its body's)."""
    n = system.size
    u, v = (np.zeros(n), np.zeros(n)) if initial is None else (initial[0].copy(), initial[1].copy())
    for index, state in enumerate(states):
        block = system.dofs.block(f"vehicle{index + 1}")
        for name, value, rate in zip(VEHICLE_DOFS, state.displacement, state.velocity, strict=True):
            if value == 0.0 and rate == 0.0:
                continue
            labels = (f"{block.name}/{name}", f"{block.name}/body/{name}")
            found = [label for label in labels if label in block.labels]
            if not found:
                raise InputError(
                    f"vehicle_states[{index}].{name}",
                    value,
                    f"0: vehicle {index + 1} has no {name} degree of freedom",
                )
            dof = block.offset + block.labels.index(found[0])
            u[dof] += value
            v[dof] += rate
    return u, v


def _simulate_crossing(
    scenario: CrossingScenario, progress: Progress | None, solver: str
) -> Crossing:
    system = coupled_system(scenario)
    initial = None
    if scenario.initial == "static":
        initial = STATIC_STARTS[system.nonlinear](system, scenario.speed, scenario.time_step)
    if scenario.vehicle_states:
        initial = entry_state(system, scenario.vehicle_states, initial)
    histories = SOLVERS[solver, system.nonlinear](
        system,
        scenario.speed,
        scenario.time_step,
        scenario.step_count,
        scenario.integrator,
        progress,
        initial,
    )
    return Crossing(
        system, scenario.speed, scenario.time_step, histories, sections=scenario.report_sections
    )
