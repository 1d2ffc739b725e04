"""The reference time loop of a coupled system with nonlinear force elements.

A wheel whose contact can separate (a unilateral spring, Hertz's law), the friction wedges
of three-piece trucks and the play of a support make each step a nonlinear equation. Their
forces act along directions ``g_e`` (a wheel: ``e_w - N_i``, so that ``g_eᵀ z - r_i`` is its
compression; a wedge: the lever of its stroke between body and side frame; a support's play:
its spring's degree of freedom); collected as the columns of ``G``, the
generalized-α step (:mod:`railbridge.model.integration`) for ``z_{n+1}`` reads

    A₀ z + (1-α_f) G φ(Gᵀ z - r, Gᵀ ż(z) - ṙ) = b,    ż(z) = γ/(βΔt) z - h,

with ``A₀ = c_m M + c_c C₀ + c_k K₀`` over the constant matrices without the contact
springs (the elements carry them), ``b`` the step's right-hand side and ``h`` the part of
Newmark's velocity from step ``n``. It is solved by Newton's method with the elements'
tangents (:mod:`railbridge.assembly.laws`), ``A₀ + (1-α_f) G D Gᵀ``, factorized sparse each
iteration: slow, simple, and independent of the compiled loop it checks
(:mod:`railbridge.solve.coupled_fast`).

A wheel that leaves the rail flies under its weight and its suspension (its force is 0, so
``F - P = -P`` acts on it) and lands when its compression turns positive again: the contact
is *simulated*, and the step's Newton iteration finds where within the step the force law
changes. Landing is resolved to the step: halving ``Δt`` halves the error of the landing time
(``railbridge verify`` shows it against free flight).
"""

from __future__ import annotations

from dataclasses import replace
from typing import NamedTuple

import numpy as np
import scipy.sparse
import scipy.sparse.linalg
from numpy.typing import NDArray

from railbridge.assembly.coupled import CoupledSystem, Wedges
from railbridge.assembly.laws import evaluate
from railbridge.assembly.structure import Sparse
from railbridge.errors import SimulationError
from railbridge.model.integration import GeneralizedAlpha
from railbridge.solve.coupled_loop import (
    CHUNK,
    AlphaStep,
    Histories,
    Progress,
    check_finite,
    initial_acceleration,
    step_matrices,
    wheel_load,
)
from railbridge.solve.excitation import Excitation, tabulate

Array = NDArray[np.float64]

#: Newton's iteration stops when its correction is below this many metres (radians, for a
#: rotation) times ``max(1, |z|∞)``: a picometre against wheel compressions of 0.1 mm and
#: deflections of millimetres, a contact force within about 2 mN. Flights amplify the
#: difference the iteration leaves: at 1e-10 the fast and the reference solvers differed by
#: 9e-5 of the peak contact force over a joint, at 1e-13 by 4e-8.
TOLERANCE = 1e-12
#: Most iterations in one step before the run is stopped as not converging.
MAX_ITERATIONS = 60
#: The fraction of a wheel's linearised contact stiffness that the static state's Newton
#: tangent keeps where the wheel carries no load (:func:`static_state`).
REGULAR = 1e-6


class Linear(NamedTuple):
    """The constant matrices without the contact springs: ``M``, ``C₀``, ``K₀``."""

    mass: Sparse
    damping: Sparse
    stiffness: Sparse


def linear_part(system: CoupledSystem) -> Linear:
    """``M``, ``C₀`` and ``K₀``: the system's matrices less the wheels' constant contact
    terms ``k_c e_w e_wᵀ`` and ``c_c e_w e_wᵀ`` (the elements carry all of the contact)."""
    wheels = system.wheels
    on = wheels.dof >= 0
    n = system.size
    dof = wheels.dof[on]

    def diagonal(values: Array) -> Sparse:
        return scipy.sparse.coo_matrix((values, (dof, dof)), shape=(n, n)).tocsr()

    return Linear(
        system.mass.tocsr(),
        (system.damping - diagonal(wheels.contact_damping[on])).tocsr(),
        (system.stiffness - diagonal(wheels.contact_stiffness[on])).tocsr(),
    )


def directions(system: CoupledSystem, index: NDArray[np.int_], weight: Array) -> Sparse:
    """``G`` (``n × m``) at one step: the coupled wheels' ``e_w - N_i``, then the wedges'
    levers, then the supports' play (a unit column on each one's degree of freedom;
    :class:`~railbridge.assembly.structure.Seats`) (module docstring)."""
    wheels = system.wheels
    on = np.flatnonzero(wheels.dof >= 0)
    width = index.shape[1]
    rows = [wheels.dof[on], index[on].ravel()]
    cols = [np.arange(on.size), np.repeat(np.arange(on.size), width)]
    values = [np.ones(on.size), -weight[on].ravel()]
    wedges = system.wedges
    if wedges.count:
        rows.append(wedges.dofs.ravel())
        cols.append(on.size + np.repeat(np.arange(wedges.count), wedges.dofs.shape[1]))
        values.append(wedges.lever.ravel())
    seats = system.structure.seats
    if seats.count:
        rows.append(seats.dof)
        cols.append(on.size + wedges.count + np.arange(seats.count))
        values.append(np.ones(seats.count))
    return scipy.sparse.coo_matrix(
        (np.concatenate(values), (np.concatenate(rows), np.concatenate(cols))),
        shape=(system.size, system.element_count),
    ).tocsr()


def irregularity_of(system: CoupledSystem, table: Excitation, row: int) -> tuple[Array, Array]:
    """``(r, ṙ)`` of every element at one tabulated step (zero for the wedges)."""
    on = system.wheels.dof >= 0
    r = np.zeros(system.element_count)
    rate = np.zeros(system.element_count)
    count = int(np.count_nonzero(on))
    r[:count] = table.elevation[row][on]
    rate[:count] = table.elevation_rate[row][on]
    return r, rate


def static_loads(system: CoupledSystem, table: Excitation, row: int) -> Array:
    """``Σ_i P_i N_i``: every wheel's static load on the structure."""
    load = np.zeros(system.size)
    np.add.at(
        load,
        table.index[row],
        table.weight[row] * system.wheels.static_load[:, None],
    )
    return load


class ElementState(NamedTuple):
    """The elements' forces ``φ`` and tangents at a state, and their memory after it (the
    wedges' slips, then the play each support has taken up)."""

    force: Array
    tangent: Array
    slip: Array


def element_forces(
    system: CoupledSystem, stroke: Array, rate: Array, rate_factor: float, slip: Array
) -> ElementState:
    """Every element's ``φ`` and tangent at compressions ``stroke`` and rates ``rate``
    (:func:`railbridge.assembly.laws.evaluate`), ``slip`` their memory before."""
    m = system.element_count
    if np.size(stroke) != m or np.size(rate) != m:
        raise ValueError(f"{np.size(stroke)} strokes and {np.size(rate)} rates for {m} elements")
    if np.size(slip) != system.memory_count:
        raise ValueError(f"a memory of {np.size(slip)} for {system.memory_count} elements")
    force = np.zeros(m)
    tangent = np.zeros(m)
    after = np.zeros(system.memory_count)
    evaluate(
        system.element_laws(),
        np.ascontiguousarray(stroke, dtype=np.float64),
        np.ascontiguousarray(rate, dtype=np.float64),
        float(rate_factor),
        np.ascontiguousarray(slip, dtype=np.float64),
        force,
        tangent,
        after,
    )
    return ElementState(force, tangent, after)


def static_state(
    system: CoupledSystem,
    table: Excitation,
    row: int,
    start: Array | None = None,
    taken: Array | None = None,
) -> Array:
    """The static solution ``K₀ z + G φ(Gᵀ z - r) = Σ P N`` at one tabulated step (the
    wedges carry no friction in a static state; the supports' play is taken up as far as
    the load presses it).

    Newton's method from ``start``, or from the solution with every contact linearised at
    its static load (:func:`railbridge.solve.coupled_loop.static_start`'s), with a backtracking
    line search on the residual: on an irregular rail some wheels may carry no load, where
    the law's tangent is 0; a wheel off the rail keeps a stiffness of :data:`REGULAR` times
    its linearised contact in the tangent (not in the residual), so that the iteration has
    a direction while the rest of its vehicle holds it up. ``taken``: the play each support
    has taken up before this state (none: the load's first state)."""
    linear = linear_part(system)
    g = directions(system, table.index[row], table.weight[row])
    r, _ = irregularity_of(system, table, row)
    wheels = int(np.count_nonzero(system.wheels.dof >= 0))
    seats = system.structure.seats.count
    kept = np.r_[np.arange(wheels), system.element_count - seats + np.arange(seats)]
    g = g[:, kept]
    r = r[kept]
    load = static_loads(system, table, row)
    if start is None:
        stiffness, _, _ = step_matrices(system, table, row)
        start = scipy.sparse.linalg.spsolve(
            stiffness.tocsc(), wheel_load(system, table, row, static=True)
        )
    z = np.asarray(start, dtype=np.float64).copy()
    none = np.zeros(seats) if taken is None else np.asarray(taken, dtype=np.float64)
    friction_free = system_without_wedges(system)
    floor = np.r_[
        REGULAR * system.wheels.contact_stiffness[system.wheels.dof >= 0], np.zeros(seats)
    ]

    def residual_of(z: Array) -> tuple[Array, ElementState]:
        state = element_forces(friction_free, g.T @ z - r, np.zeros(kept.size), 0.0, none)
        return linear.stiffness @ z + g @ state.force - load, state

    residual, state = residual_of(z)
    for _ in range(MAX_ITERATIONS):
        held = scipy.sparse.diags(np.maximum(state.tangent, floor))
        tangent = linear.stiffness + g @ held @ g.T
        step = scipy.sparse.linalg.spsolve(tangent.tocsc(), -residual)
        size = float(np.max(np.abs(residual)))
        fraction = 1.0
        for _ in range(30):  # halve the step until the residual falls
            trial, trial_state = residual_of(z + fraction * step)
            if float(np.max(np.abs(trial))) < size or fraction < 1e-6:
                break
            fraction *= 0.5
        z = z + fraction * step
        residual, state = trial, trial_state
        if fraction * np.max(np.abs(step)) <= TOLERANCE * max(1.0, float(np.max(np.abs(z)))):
            return np.asarray(z, dtype=np.float64)
    raise SimulationError(
        "the static state under the train did not converge: a vehicle may have no wheel on "
        "the rail (check the irregularity under the train at the start and the vehicles' "
        "static wheel loads)"
    )


def initial_memory(system: CoupledSystem, strokes: Array) -> Array:
    """The elements' memory at a starting state of element strokes ``strokes`` (``Gᵀ z``):
    the wedges' slips set so that they start without friction, and the play each held seat
    has taken up to get there (:meth:`~railbridge.assembly.structure.Seats.taken_after`)."""
    seats = system.structure.seats
    at_seats = strokes[system.element_count - seats.count :]
    return np.ascontiguousarray(
        np.r_[strokes[wedge_slice(system)], seats.taken_after(at_seats)], dtype=np.float64
    )


def wedge_slice(system: CoupledSystem) -> slice:
    """Where the wedges are among the elements (after the coupled wheels)."""
    wheels = int(np.count_nonzero(system.wheels.dof >= 0))
    return slice(wheels, wheels + system.wedges.count)


def system_without_wedges(system: CoupledSystem) -> CoupledSystem:
    """``system`` with its wedges left out (a static state has no friction)."""
    return replace(system, wedges=Wedges.of((), []))


def static_start_nonlinear(
    system: CoupledSystem, speed: float, time_step: float
) -> tuple[Array, Array]:
    """As :func:`railbridge.solve.coupled_loop.static_start`, under the nonlinear contact:
    the static states at ``t = 0`` and ``t = Δt`` and their difference quotient."""
    table = tabulate(system, speed, time_step, 0, 2)
    z0 = static_state(system, table, 0)
    seats = system.structure.seats
    g = directions(system, table.index[0], table.weight[0])
    taken = seats.taken_after((g.T @ z0)[system.element_count - seats.count :])
    z1 = static_state(system, table, 1, z0, taken)
    return z0, np.asarray((z1 - z0) / time_step, dtype=np.float64)


def integrate_nonlinear(
    system: CoupledSystem,
    speed: float,
    time_step: float,
    steps: int,
    rule: GeneralizedAlpha,
    progress: Progress | None = None,
    initial: tuple[Array, Array] | None = None,
) -> Histories:
    """Integrate ``steps`` steps by Newton's method in each (module docstring)."""
    n = system.size
    dt = time_step
    alpha = AlphaStep(rule, dt)
    cm, cc, ck = alpha.coefficients
    af, beta, gamma = rule.alpha_f, rule.beta, rule.gamma
    c1 = gamma / (beta * dt)
    linear = linear_part(system)
    a0 = (cm * linear.mass + cc * linear.damping + ck * linear.stiffness).tocsr()
    z = np.zeros((steps + 1, n))
    zdot = np.zeros_like(z)
    zddot = np.zeros_like(z)

    table = tabulate(system, speed, dt, 0, min(CHUNK, steps + 1))
    u, v = (np.zeros(n), np.zeros(n)) if initial is None else (initial[0].copy(), initial[1].copy())
    g = directions(system, table.index[0], table.weight[0])
    r, rate = irregularity_of(system, table, 0)
    slip = initial_memory(system, g.T @ u)
    state = element_forces(system, g.T @ u - r, g.T @ v - rate, 0.0, slip)
    load = static_loads(system, table, 0)
    internal = linear.stiffness @ u + linear.damping @ v + g @ state.force
    a = initial_acceleration(linear.mass, load - internal)
    z[0], zdot[0], zddot[0] = u, v, a
    limit = 0.1 * system.structure.structure.length
    report_every = max(1, steps // 50)
    iterations = 0
    for step in range(1, steps + 1):
        row = step - table.first
        if row >= table.time.size:
            table = tabulate(system, speed, dt, step, min(CHUNK, steps + 1 - step))
            row = 0
        g = directions(system, table.index[row], table.weight[row])
        r, rate = irregularity_of(system, table, row)
        new_load = static_loads(system, table, row)
        previous = (u, v, a)
        rhs = alpha.rhs(linear.mass.dot, linear.damping.dot, previous, (load, new_load), internal)
        history = c1 * u + (gamma / beta - 1.0) * v + dt * (0.5 * gamma / beta - 1.0) * a
        g_history = g.T @ history
        x = u.copy()
        for _ in range(MAX_ITERATIONS):
            iterations += 1
            y = g.T @ x
            state = element_forces(system, y - r, c1 * y - g_history - rate, c1, slip)
            residual = a0 @ x + (1.0 - af) * (g @ state.force) - rhs
            tangent = a0 + (1.0 - af) * (g @ scipy.sparse.diags(state.tangent) @ g.T)
            correction = scipy.sparse.linalg.splu(tangent.tocsc()).solve(-residual)
            x = x + correction
            if np.max(np.abs(correction)) <= TOLERANCE * max(1.0, float(np.max(np.abs(x)))):
                break
        else:
            raise SimulationError(
                f"the contact and friction forces did not converge at t = {step * dt:.6g} s; "
                "reduce the time step"
            )
        y = g.T @ x
        v_new, a_new = alpha.update(x, previous)
        state = element_forces(system, y - r, g.T @ v_new - rate, c1, slip)
        slip = state.slip
        u, v, a, load = x, v_new, a_new, new_load
        internal = linear.stiffness @ u + linear.damping @ v + g @ state.force
        check_finite(system, u, step * dt, limit)
        z[step], zdot[step], zddot[step] = u, v, a
        if progress is not None and step % report_every == 0:
            progress(step / steps)
    time = np.asarray(np.arange(steps + 1) * dt, dtype=np.float64)
    return Histories(time, z, zdot, zddot, iterations)
