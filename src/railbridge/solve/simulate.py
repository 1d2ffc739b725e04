"""The time loop: move the train, add the wheels to the matrices, step, record.

``simulate(scenario)`` runs either fidelity level. The physical model (Chapter 4 as intended)
is :class:`PhysicalFormulation`; the original program's numbers come from
:class:`railbridge.solve.legacy.Dytmopn1990Formulation`, which changes only what the listing
does differently (coupling, damping layout, initial state, wheel-load routine, step limit).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from railbridge.assembly.span import highest_circular_frequency, node_positions
from railbridge.assembly.system import (
    Contact,
    StepMatrices,
    System,
    build_system,
    contact,
    step_matrices,
)
from railbridge.errors import InputError, SimulationError
from railbridge.model.irregularity import RailProfile
from railbridge.model.scenario import Scenario
from railbridge.post.guards import time_step_warnings
from railbridge.post.midspan import midspan_segment_mask
from railbridge.results.response import Response
from railbridge.solve.budget import check_budget
from railbridge.solve.integrators import Houbolt, NewmarkBeta, State, StepRule, WilsonTheta

Array = NDArray[np.float64]
Progress = Callable[[float], None]


def profile_terms(
    system: System, where: Contact, positions: Array, speed: float, profile: RailProfile
) -> tuple[Array, Array]:
    """The load a rail profile puts on the system, and each wheel's ``k r + c V r'``.

    With ``s_i = a_iᵀ y - N_iᵀ u - r(x_i)``, the known part ``k_i r + c_i V r'`` acts on the
    wheel's vehicle through ``a_i`` and, with the opposite sign, on the span through ``N_i``.
    """
    wheels = system.wheels
    kr = wheels.stiffness * profile.elevation(positions)
    kr += wheels.damping * speed * profile.slope(positions)
    load = np.zeros(system.dofs)
    np.add.at(load, system.wheel_dofs(), wheels.lever * kr[:, None])
    load[: system.span_dofs] -= where.interpolation @ kr[where.wheels]
    return load, kr


def wheel_loads(
    system: System, where: Contact, state: State, profile_force: Array | None = None
) -> Array:
    """Every wheel's wheel-rail load, Eq. 4.12 with damping.

    ``F_i = (M_s + M_u) g + k_i s_i + c_i ṡ_i - M_u N_iᵀ ü`` with ``s_i = a_iᵀ y - N_iᵀ u``
    (less ``r(x_i)`` on an irregular rail, whose ``k r + c V r'`` is ``profile_force``); a
    wheel off the span rides on rigid track (``N_i = 0``).
    """
    wheels = system.wheels
    s = system.span_dofs
    dofs = system.wheel_dofs()
    compression = np.einsum("ij,ij->i", wheels.lever, state.displacement[dofs])
    rate = np.einsum("ij,ij->i", wheels.lever, state.velocity[dofs])
    on = where.wheels
    compression[on] -= where.interpolation.T @ state.displacement[:s]
    rate[on] -= where.interpolation.T @ state.velocity[:s]
    loads = wheels.static_loads(system.gravity) + wheels.stiffness * compression
    loads += wheels.damping * rate
    loads[on] -= wheels.unsprung_mass[on] * (where.interpolation.T @ state.acceleration[:s])
    if profile_force is not None:
        loads -= profile_force
    return np.asarray(loads, dtype=float)


@dataclass
class PhysicalFormulation:
    """The Chapter 4 model as intended, consistent throughout."""

    scenario: Scenario
    system: System
    report_stride: int = 1

    def step_count(self) -> int:
        """Steps until the last axle is ``run_out`` span lengths past the span."""
        return self.scenario.step_count

    def damping(self, matrices: StepMatrices) -> Array:
        """The damping matrix of this step: constant part plus the wheels' dampers."""
        return matrices.damping

    def coupling(self, where: Contact) -> Array | None:
        """``None``: the span-vehicle coupling of Eq. 4.28 as derived."""
        return None

    def initial_state(self) -> State:
        """The scenario's initial conditions; vehicles default to static equilibrium."""
        system, initial = self.system, self.scenario.initial
        u = np.zeros(system.dofs)
        v = np.zeros(system.dofs)
        s = system.span_dofs
        if initial.span_displacement:
            u[:s] = initial.span_displacement
        if initial.span_velocity:
            v[:s] = initial.span_velocity
        for index, vehicle in enumerate(initial.vehicles):
            body = slice(s + 3 * index, s + 3 * index + 3)
            u[body] = vehicle.displacement
            v[body] = vehicle.velocity
        return State(u, v, np.zeros(system.dofs))

    def initial_acceleration(self, state: State, matrices: StepMatrices) -> Array:
        """``M a₀ = f₀ - C v₀ - K u₀``: equilibrium at the start."""
        rhs = (
            matrices.load
            - self.damping(matrices) @ state.velocity
            - matrices.stiffness @ state.displacement
        )
        return np.asarray(np.linalg.solve(matrices.mass, rhs), dtype=float)

    def integrator(self) -> StepRule:
        """The step rule the scenario asks for."""
        spec = self.scenario.integrator
        dt = self.scenario.time_step
        if spec.method == "newmark":
            return NewmarkBeta(dt, spec.beta, spec.gamma)
        if spec.method == "houbolt":
            return Houbolt(dt, starting="taylor")
        return WilsonTheta(dt, spec.theta)

    def midspan_loads(self, where: Contact, positions: Array, state: State, loads: Array) -> Array:
        """Per rail, the largest load of a wheel on a segment next to midspan (NaN if none)."""
        near = midspan_segment_mask(self.system.span, positions)
        out = np.full(2, np.nan)
        for rail in (1, 2):
            chosen = near & (self.system.wheels.rail == rail)
            if np.any(chosen):
                out[rail - 1] = float(np.max(loads[chosen]))
        return out


Formulation = PhysicalFormulation


def formulation_for(scenario: Scenario) -> Formulation:
    """The formulation of ``scenario.fidelity``."""
    system = build_system(scenario)
    if scenario.fidelity == "dytmopn-1990":
        from railbridge.solve.legacy import Dytmopn1990Formulation

        return Dytmopn1990Formulation(scenario, system)
    return PhysicalFormulation(scenario, system)


Solver = Literal["fast", "reference"]


def simulate(
    scenario: Scenario, progress: Progress | None = None, solver: Solver = "fast"
) -> Response:
    """Run ``scenario`` and return its :class:`~railbridge.results.Response`.

    ``progress``, if given, is called with the fraction done (0 to 1) as the run goes.
    ``solver="reference"`` re-forms and solves the full matrices densely at every step, as
    the original program did; the default ``"fast"`` solver (:mod:`railbridge.solve.fast`)
    gives the same numbers in a fraction of the time.
    """
    if solver not in ("fast", "reference"):
        raise InputError("solver", solver, "'fast' or 'reference'")
    check_budget(scenario, solver)  # before any allocation: one line if it cannot fit
    form = formulation_for(scenario)
    warnings = time_step_warnings(
        scenario,
        form.system.circular_frequency,
        highest_circular_frequency(scenario.span, scenario.gravity),
    )
    if solver == "reference":
        response = run_formulation(form, progress)
    else:
        from railbridge.solve.fast import run_fast

        response = run_fast(form, progress)
    return replace(response, warnings=tuple(warnings)) if warnings else response


@dataclass
class Opening:
    """The state of a run at ``t = 0``, as every solver starts it: the formulation's initial
    state with its initial acceleration, the wheels' contact, the matrices and the rail
    profile's load at ``t = 0``, and the step rule, started."""

    state: State
    positions: Array
    where: Contact
    matrices: StepMatrices
    extra: Array
    force: Array
    rule: StepRule


def open_run(form: Formulation) -> Opening:
    """Start ``form`` at ``t = 0`` (shared by the reference loop and the compiled ones)."""
    scenario, system = form.scenario, form.system
    speed = scenario.speed
    state = form.initial_state()
    positions = system.wheels.positions(0.0, speed)
    where = contact(system, positions)
    matrices = step_matrices(system, where, form.coupling(where))
    extra, force = profile_terms(system, where, positions, speed, scenario.rail_profile)
    state.acceleration = form.initial_acceleration(
        state, replace(matrices, load=matrices.load + extra)
    )
    rule = form.integrator()
    rule.start(state, matrices.load + extra)
    return Opening(state, positions, where, matrices, extra, force, rule)


def run_formulation(
    form: Formulation, progress: Progress | None = None, steps: int | None = None
) -> Response:
    """The time loop of :func:`simulate` for a given formulation (the reference solver).

    ``steps`` stops the run early (the benchmarks time the reference on a prefix of a long
    run).
    """
    scenario = form.scenario
    system = form.system
    wheels = system.wheels
    s = system.span_dofs
    steps = form.step_count() if steps is None else min(steps, form.step_count())
    dt = scenario.time_step
    speed = scenario.speed

    z = np.empty((steps + 1, system.dofs))
    zdot = np.empty_like(z)
    zddot = np.empty_like(z)
    loads = np.empty((steps + 1, wheels.count))
    static = np.empty((steps + 1, s))
    midspan = np.empty((steps + 1, 2))

    profile = scenario.rail_profile
    opening = open_run(form)
    state, rule, force = opening.state, opening.rule, opening.force
    positions, where, matrices = opening.positions, opening.where, opening.matrices

    def record(step: int, where: Contact, positions: Array, load_vector: Array) -> None:
        z[step], zdot[step], zddot[step] = state.displacement, state.velocity, state.acceleration
        loads[step] = wheel_loads(system, where, state, force)
        static[step] = system.flexibility @ load_vector[:s]
        midspan[step] = form.midspan_loads(where, positions, state, loads[step])

    record(0, where, positions, matrices.load)
    report_every = max(1, steps // 50)
    for step in range(1, steps + 1):
        positions = wheels.positions(step * dt, speed)
        where = contact(system, positions)
        matrices = step_matrices(system, where, form.coupling(where))
        extra, force = profile_terms(system, where, positions, speed, profile)
        state = rule.step(
            state,
            matrices.mass,
            form.damping(matrices),
            matrices.stiffness,
            matrices.load + extra,
        )
        if not np.all(np.isfinite(state.displacement)):
            bad = int(np.flatnonzero(~np.isfinite(state.displacement))[0])
            raise SimulationError(
                f"the solution became non-finite at t = {step * dt:.6g} s in degree of freedom "
                f"{bad}; reduce the time step or check the input"
            )
        record(step, where, positions, matrices.load)
        if progress is not None and step % report_every == 0:
            progress(step / steps)
    if progress is not None:
        progress(1.0)

    return response_from_histories(form, z, zdot, zddot, static, loads, midspan)


def response_from_histories(
    form: Formulation,
    z: Array,
    zdot: Array,
    zddot: Array,
    static: Array,
    loads: Array,
    midspan: Array,
) -> Response:
    """The :class:`Response` of a run from its histories of ``z = [u; y]`` (rows: steps)."""
    system = form.system
    s = system.span_dofs
    steps = z.shape[0] - 1
    vehicles = system.vehicle_count
    return Response(
        scenario=form.scenario,
        time=np.arange(steps + 1, dtype=float) * form.scenario.time_step,
        node_positions=node_positions(system.span),
        displacement=z[:, :s],
        velocity=zdot[:, :s],
        acceleration=zddot[:, :s],
        vehicle_displacement=z[:, s:].reshape(steps + 1, vehicles, 3),
        vehicle_velocity=zdot[:, s:].reshape(steps + 1, vehicles, 3),
        vehicle_acceleration=zddot[:, s:].reshape(steps + 1, vehicles, 3),
        wheel_load=loads,
        static_displacement=static,
        midspan_wheel_load=midspan,
        fundamental_frequency=system.circular_frequency / (2.0 * np.pi),
        wheels=system.wheels,
        report_stride=form.report_stride,
    )
