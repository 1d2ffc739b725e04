"""The coupled train-span system (thesis Section 4.4-4.5, Eq. 4.16-4.28).

Degrees of freedom ``z = [u; y]``: the ``2n`` node displacements of the span (chord 1, then
chord 2; downward positive), then ``(bounce, pitch, roll)`` of each vehicle about its static
equilibrium. For wheel ``i`` of vehicle ``r`` with interpolation vector ``N_i`` and lever
vector ``a_i``, the suspension compression is ``s_i = a_iᵀ y_r - N_iᵀ u`` and the wheel-rail
load is (Eq. 4.12, with damping)

    F_i = (M_s + M_u) g + k_i s_i + c_i ṡ_i - M_u N_iᵀ ü.

The equations of motion ``M z̈ + C ż + K z = f`` then have

* mass: the span's lumped masses plus ``Σ M_u N_i N_iᵀ`` (Eq. 4.17-4.25), and the bodies'
  ``diag(M_b, I_b, J_b)`` (Eq. 4.3);
* stiffness: ``K_c + Σ k_i N_i N_iᵀ`` (span), ``-Σ k_i N_i a_iᵀ`` (coupling, Section
  4.4.4.3 items 2-4) and ``Σ k_i a_i a_iᵀ`` (bodies: ``8k``, ``8k(ℓ_t² + ℓ_w²)``, ``8k d_c²``
  for the thesis's vehicle, item 5);
* damping: the same pattern with ``c_i``, plus the chords' ``2 ξ ω₁ M_c`` (Section 4.3.2.3);
* load: ``Σ (M_s + M_u) g N_i`` on the span (Section 4.4.4.3 item 1).

Everything that changes in time comes from the wheels on the span; the rest is built once here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.assembly.span import (
    chord_flexibility,
    chord_stiffness,
    fundamental_circular_frequency,
    interpolation_weights,
    node_mass,
    two_chord,
)
from railbridge.assembly.wheels import WheelTable, wheel_table
from railbridge.model.scenario import Scenario
from railbridge.model.span import Span
from railbridge.model.vehicle import Vehicle


@dataclass(frozen=True)
class System:
    """The constant part of the coupled system, built once per run.

    Attributes
    ----------
    span:
        The span.
    span_dofs:
        ``2n``: the number of span degrees of freedom (vehicle ``r`` starts at
        ``span_dofs + 3 r``).
    mass:
        ``(dof,)``: the diagonal constant mass matrix (nodes, then bodies).
    damping, stiffness:
        ``(dof, dof)``: the constant damping and stiffness matrices.
    flexibility:
        ``(2n, 2n)``: the two-chord flexibility matrix (for static displacements).
    circular_frequency:
        ``ω₁`` of one chord (rad/s).
    wheels:
        The wheel table.
    gravity:
        ``g``.
    """

    span: Span
    span_dofs: int
    mass: NDArray[np.float64]
    damping: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    flexibility: NDArray[np.float64]
    circular_frequency: float
    wheels: WheelTable
    gravity: float

    @property
    def dofs(self) -> int:
        """Total number of degrees of freedom."""
        return int(self.mass.size)

    @property
    def vehicle_count(self) -> int:
        """Number of vehicles."""
        return (self.dofs - self.span_dofs) // 3

    def wheel_dofs(self) -> NDArray[np.int_]:
        """``(wheels, 3)``: the body degrees of freedom each wheel's lever vector acts on."""
        first = self.span_dofs + 3 * self.wheels.vehicle
        return first[:, None] + np.arange(3)[None, :]


def vehicle_blocks(
    vehicle: Vehicle, levers: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Mass, stiffness and damping of one body on rigid track (Eq. 4.3 with damping)."""
    mass = np.array([vehicle.body_mass, vehicle.pitch_inertia, vehicle.roll_inertia])
    outer = levers.T @ levers
    return mass, vehicle.wheel_stiffness * outer, vehicle.wheel_damping * outer


def build_system(scenario: Scenario) -> System:
    """Assemble the constant matrices of ``scenario``'s train-span system."""
    span = scenario.span
    gravity = scenario.gravity
    wheels = wheel_table(scenario.train)
    n2 = 2 * span.nodes_per_chord
    dofs = n2 + 3 * len(scenario.train.vehicles)
    mass = np.empty(dofs)
    stiffness = np.zeros((dofs, dofs))
    damping = np.zeros((dofs, dofs))

    nodal = node_mass(span, gravity)
    omega = fundamental_circular_frequency(span, gravity)
    mass[:n2] = nodal
    stiffness[:n2, :n2] = two_chord(chord_stiffness(span))
    damping[:n2, :n2] = np.diag(np.full(n2, 2.0 * span.damping_ratio * omega * nodal))
    for index, vehicle in enumerate(scenario.train.rigid_cars):
        body = slice(n2 + 3 * index, n2 + 3 * index + 3)
        block_mass, block_stiffness, block_damping = vehicle_blocks(
            vehicle, wheels.lever[wheels.vehicle == index]
        )
        mass[body] = block_mass
        stiffness[body, body] = block_stiffness
        damping[body, body] = block_damping
    return System(
        span=span,
        span_dofs=n2,
        mass=mass,
        damping=damping,
        stiffness=stiffness,
        flexibility=two_chord(chord_flexibility(span)),
        circular_frequency=omega,
        wheels=wheels,
        gravity=gravity,
    )


@dataclass(frozen=True)
class Contact:
    """The wheels on the span at one instant and how they attach to it.

    Attributes
    ----------
    wheels:
        Indices (into the wheel table) of the wheels on the span.
    interpolation:
        ``(2n, w)``: column ``i`` is ``N_i`` of wheel ``wheels[i]``.
    levers:
        ``(vehicle dofs, w)``: column ``i`` is ``a_i`` placed at its vehicle's degrees of
        freedom.
    nodes, weights:
        ``(w, 4)``: the span degrees of freedom and weights that make up each ``N_i``, in the
        order chord-1 left node, chord-1 right node, chord-2 left node, chord-2 right node.
    """

    wheels: NDArray[np.int_]
    interpolation: NDArray[np.float64]
    levers: NDArray[np.float64]
    nodes: NDArray[np.int_]
    weights: NDArray[np.float64]


def contact(system: System, positions: NDArray[np.float64]) -> Contact:
    """Which wheels are on the span at ``positions``, with their ``N_i`` and ``a_i``."""
    span = system.span
    on = np.flatnonzero((positions >= 0.0) & (positions <= span.length))
    nodes, weights = interpolation_weights(span, positions[on], system.wheels.rail[on])
    interpolation = np.zeros((system.span_dofs, on.size))
    columns = np.broadcast_to(np.arange(on.size)[:, None], nodes.shape)
    np.add.at(interpolation, (nodes, columns), weights)
    levers = np.zeros((system.dofs - system.span_dofs, on.size))
    body = 3 * system.wheels.vehicle[on][:, None] + np.arange(3)[None, :]
    levers[body, np.arange(on.size)[:, None]] = system.wheels.lever[on]
    return Contact(
        wheels=on, interpolation=interpolation, levers=levers, nodes=nodes, weights=weights
    )


@dataclass(frozen=True)
class StepMatrices:
    """``M``, ``C``, ``K`` and ``f`` of the coupled system at one instant (Eq. 4.28)."""

    mass: NDArray[np.float64]
    damping: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    load: NDArray[np.float64]


def step_matrices(
    system: System, where: Contact, coupling: NDArray[np.float64] | None = None
) -> StepMatrices:
    """The constant matrices plus the contributions of the wheels on the span.

    ``coupling`` replaces the span-vehicle stiffness block ``-Σ k_i N_i a_iᵀ`` (and, by
    symmetry, its transpose) when given: the legacy mode uses this to reproduce the original
    program's coupling.
    """
    s = system.span_dofs
    wheels = system.wheels
    on = where.wheels
    n_mat = where.interpolation
    a_mat = where.levers
    k = wheels.stiffness[on]
    c = wheels.damping[on]
    mu = wheels.unsprung_mass[on]

    mass = np.diag(system.mass)
    mass[:s, :s] += (n_mat * mu) @ n_mat.T
    stiffness = system.stiffness.copy()
    stiffness[:s, :s] += (n_mat * k) @ n_mat.T
    upper = -(n_mat * k) @ a_mat.T if coupling is None else coupling
    stiffness[:s, s:] += upper
    stiffness[s:, :s] += upper.T
    damping = system.damping.copy()
    if np.any(c):
        damping[:s, :s] += (n_mat * c) @ n_mat.T
        damp_coupling = -(n_mat * c) @ a_mat.T
        damping[:s, s:] += damp_coupling
        damping[s:, :s] += damp_coupling.T
    load = np.zeros(system.dofs)
    load[:s] = n_mat @ wheels.static_loads(system.gravity)[on]
    return StepMatrices(mass=mass, damping=damping, stiffness=stiffness, load=load)
