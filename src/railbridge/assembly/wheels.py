"""Wheels of a train: where each one is, what it carries, how it levers its vehicle body."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.model.train import Train


@dataclass(frozen=True)
class WheelTable:
    """One row per wheel, ordered vehicle by vehicle, axle by axle (front first), rail 1
    before rail 2 (the order of the original program's wheels: odd on rail 1, even on rail 2).

    Attributes
    ----------
    vehicle, axle, rail:
        Vehicle index (0-based, front first), axle index within its vehicle, rail (1 or 2).
    distance:
        Distance behind the train's first axle (Eq. 4.29-4.30): at time ``t`` the wheel is at
        ``x = V t - distance`` along the span.
    lever:
        ``(wheels, 3)``: the lever vector ``a_i = [1, ℓ_i, ±d_c]`` that maps the body's
        ``(bounce, pitch, roll)`` to the vertical motion of the top of the wheel's spring.
    stiffness, damping, sprung_mass, unsprung_mass:
        ``k_i``, ``c_i``, ``M_s``, ``M_u`` of each wheel.
    axle_offset:
        ``ℓ_i``, the signed longitudinal offset of the wheel's axle from its body's centre.
    truck_offset:
        Signed offset of the wheel's truck centre (zero for vehicles not built from trucks).
    """

    vehicle: NDArray[np.int_]
    axle: NDArray[np.int_]
    rail: NDArray[np.int_]
    distance: NDArray[np.float64]
    lever: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    damping: NDArray[np.float64]
    sprung_mass: NDArray[np.float64]
    unsprung_mass: NDArray[np.float64]
    axle_offset: NDArray[np.float64]
    truck_offset: NDArray[np.float64]

    @property
    def count(self) -> int:
        """Number of wheels."""
        return int(self.vehicle.size)

    def positions(self, time: float, speed: float) -> NDArray[np.float64]:
        """``x_i(t) = V t - distance_i``."""
        return speed * time - self.distance

    def static_loads(self, gravity: float) -> NDArray[np.float64]:
        """``(M_s + M_u) g`` of each wheel: its load on a rigid rail at rest."""
        return (self.sprung_mass + self.unsprung_mass) * gravity


def wheel_table(train: Train) -> WheelTable:
    """The wheels of ``train``, with their positions in the train and their lever vectors."""
    rows: dict[str, list[float]] = {
        key: []
        for key in (
            "vehicle",
            "axle",
            "rail",
            "distance",
            "stiffness",
            "damping",
            "sprung",
            "unsprung",
            "offset",
            "truck",
        )
    }
    levers: list[list[float]] = []
    first_axles = train.first_axle_distances()
    for index, vehicle in enumerate(train.rigid_cars):
        front = vehicle.axle_offsets[0]
        for axle, offset in enumerate(vehicle.axle_offsets):
            truck = np.sign(offset) * vehicle.truck_half_spacing
            for rail, side in ((1, 1.0), (2, -1.0)):
                rows["vehicle"].append(index)
                rows["axle"].append(axle)
                rows["rail"].append(rail)
                rows["distance"].append(first_axles[index] + front - offset)
                rows["stiffness"].append(vehicle.wheel_stiffness)
                rows["damping"].append(vehicle.wheel_damping)
                rows["sprung"].append(vehicle.sprung_mass_per_wheel)
                rows["unsprung"].append(vehicle.unsprung_mass_per_wheel)
                rows["offset"].append(offset)
                rows["truck"].append(float(truck))
                levers.append([1.0, offset, side * vehicle.contact_half_gauge])
    return WheelTable(
        vehicle=np.asarray(rows["vehicle"], dtype=int),
        axle=np.asarray(rows["axle"], dtype=int),
        rail=np.asarray(rows["rail"], dtype=int),
        distance=np.asarray(rows["distance"], dtype=float),
        lever=np.asarray(levers, dtype=float),
        stiffness=np.asarray(rows["stiffness"], dtype=float),
        damping=np.asarray(rows["damping"], dtype=float),
        sprung_mass=np.asarray(rows["sprung"], dtype=float),
        unsprung_mass=np.asarray(rows["unsprung"], dtype=float),
        axle_offset=np.asarray(rows["offset"], dtype=float),
        truck_offset=np.asarray(rows["truck"], dtype=float),
    )
