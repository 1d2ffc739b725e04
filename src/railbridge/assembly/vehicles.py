"""Vehicles as components that declare their degrees of freedom.

A :class:`VehicleBlock` is what a vehicle gives the coupled system: the labels of its degrees
of freedom, its constant mass, damping and stiffness matrices, and one :class:`WheelRow` per
wheel saying which of its degrees of freedom touches the rail (the wheel's own, unsprung
mass), where in the train the wheel is and what it weighs.

The thesis's rigid car (Section 4.2) becomes a body with ``(bounce, pitch, roll)`` and one
degree of freedom per wheel: the wheel's vertical displacement ``z_w`` carrying its unsprung
mass ``M_u``, joined to the body's lever point ``a_iᵀ y`` by the suspension spring ``k_i``
and damper ``c_i``. Each wheel presses on the rail through a contact spring (see
:mod:`railbridge.assembly.coupled`), so the wheel's mass belongs to the vehicle and never
enters the structure's mass matrix. A wheel with neither spring nor unsprung mass is a moving
force: it has no degree of freedom and gives the structure its weight only.

Displacements are measured from static equilibrium on rigid, level track, so gravity does not
appear inside a vehicle; each wheel's static load ``(M_s + M_u) g`` acts on the structure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.model.train import Train
from railbridge.model.vehicle import VEHICLE_DOFS, Vehicle

Array = NDArray[np.float64]


@dataclass(frozen=True)
class WheelRow:
    """One wheel of a vehicle block.

    Attributes
    ----------
    contact_dof:
        The block-local degree of freedom of the wheel's unsprung mass, ``-1`` for a moving
        force (a wheel without spring or mass).
    rail:
        1 or 2.
    distance:
        Distance behind the train's first axle (m): the wheel is at ``x = V t - distance``.
    static_load:
        ``(M_s + M_u) g`` (N): the wheel's load on rigid track at rest.
    unsprung_mass:
        ``M_u`` (kg).
    vehicle, axle:
        Vehicle index in the train and axle index in the vehicle (front first).
    """

    contact_dof: int
    rail: int
    distance: float
    static_load: float
    unsprung_mass: float
    vehicle: int
    axle: int


@dataclass(frozen=True)
class VehicleBlock:
    """One vehicle's degrees of freedom, constant matrices and wheels (see the module)."""

    name: str
    labels: tuple[str, ...]
    mass: Array
    damping: Array
    stiffness: Array
    wheels: tuple[WheelRow, ...]

    @property
    def size(self) -> int:
        """The number of the vehicle's degrees of freedom."""
        return len(self.labels)


def is_moving_force(vehicle: Vehicle) -> bool:
    """A vehicle whose wheels have neither spring nor unsprung mass only applies forces."""
    return vehicle.wheel_stiffness == 0.0 and vehicle.unsprung_mass_per_wheel == 0.0


def rigid_car(
    vehicle: Vehicle, index: int, first_axle_distance: float, gravity: float
) -> VehicleBlock:
    """The block of the thesis's rigid car, with one degree of freedom per wheel.

    Suspension of wheel ``i`` (lever vector ``a_i = [1, ℓ_i, ±d_c]``, Eq. 4.12): the energy
    ``½ k_i (a_iᵀ y - z_i)²`` gives ``k_i a_i a_iᵀ`` on the body, ``-k_i a_i`` between body
    and wheel and ``k_i`` on the wheel; the damper gives the same pattern with ``c_i``.
    """
    prefix = f"vehicle{index + 1}"
    wheels: list[WheelRow] = []
    levers: list[list[float]] = []
    labels = [f"{prefix}/{name}" for name in VEHICLE_DOFS]
    force_only = is_moving_force(vehicle)
    front = vehicle.axle_offsets[0]
    for axle, offset in enumerate(vehicle.axle_offsets):
        for rail, side in ((1, 1.0), (2, -1.0)):
            dof = -1
            if not force_only:
                dof = len(labels)
                labels.append(f"{prefix}/axle{axle + 1}/rail{rail}/wheel")
            levers.append([1.0, offset, side * vehicle.contact_half_gauge])
            wheels.append(
                WheelRow(
                    contact_dof=dof,
                    rail=rail,
                    distance=first_axle_distance + front - offset,
                    static_load=vehicle.static_wheel_load_mass * gravity,
                    unsprung_mass=vehicle.unsprung_mass_per_wheel,
                    vehicle=index,
                    axle=axle,
                )
            )
    size = len(labels)
    mass = np.zeros((size, size))
    stiffness = np.zeros((size, size))
    damping = np.zeros((size, size))
    mass[:3, :3] = np.diag([vehicle.body_mass, vehicle.pitch_inertia, vehicle.roll_inertia])
    if force_only:
        # A force train's body is not coupled to anything: hold it still.
        stiffness[:3, :3] = np.eye(3)
    for lever, wheel in zip(levers, wheels, strict=True):
        if wheel.contact_dof < 0:
            continue
        a = np.zeros(size)
        a[:3] = lever
        a[wheel.contact_dof] = -1.0
        stiffness += vehicle.wheel_stiffness * np.outer(a, a)
        damping += vehicle.wheel_damping * np.outer(a, a)
        mass[wheel.contact_dof, wheel.contact_dof] = vehicle.unsprung_mass_per_wheel
    return VehicleBlock(
        name=vehicle.name,
        labels=tuple(labels),
        mass=mass,
        damping=damping,
        stiffness=stiffness,
        wheels=tuple(wheels),
    )


def vehicle_blocks(train: Train, gravity: float) -> tuple[VehicleBlock, ...]:
    """Every vehicle of ``train`` as a block, front first."""
    distances = train.first_axle_distances()
    return tuple(
        rigid_car(vehicle, index, float(distances[index]), gravity)
        for index, vehicle in enumerate(train.vehicles)
    )
