"""Trains: vehicles in a row with the gaps between them (thesis Eq. 4.29-4.30)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.errors import InputError
from railbridge.model._checks import non_negative
from railbridge.model.rolling_stock import CarOnTrucks, MovingForce, MovingOscillator
from railbridge.model.vehicle import Vehicle

#: Every kind of vehicle a train may hold: the thesis's rigid car and the vehicles of
#: :mod:`railbridge.model.rolling_stock`.
RollingStock = Vehicle | CarOnTrucks | MovingForce | MovingOscillator

#: Most vehicles in one train: more than the longest trains run (about 700 cars, 7 km).
MAX_VEHICLES = 1000


@dataclass(frozen=True)
class Train:
    """Any number of vehicles, front first.

    Attributes
    ----------
    name:
        A label.
    vehicles:
        The vehicles, the leading one first.
    gaps:
        ``ℓ_v``: for each vehicle after the first, the distance from the last axle of the
        vehicle ahead of it to its own first axle (Eq. 4.30). One fewer than the vehicles.
    """

    name: str
    vehicles: tuple[RollingStock, ...]
    gaps: tuple[float, ...]

    def __post_init__(self) -> None:
        vehicles = tuple(self.vehicles)
        gaps = tuple(float(g) for g in self.gaps)
        if not 1 <= len(vehicles) <= MAX_VEHICLES:
            raise InputError(
                "vehicles", f"{len(vehicles)} vehicles", f"1 to {MAX_VEHICLES} vehicles"
            )
        for index, vehicle in enumerate(vehicles):
            if not isinstance(vehicle, Vehicle | CarOnTrucks | MovingForce | MovingOscillator):
                raise InputError(
                    f"vehicles[{index}]",
                    vehicle,
                    "a Vehicle, CarOnTrucks, MovingForce or MovingOscillator",
                )
        if len(gaps) != len(vehicles) - 1:
            raise InputError(
                "gaps", gaps, f"{len(vehicles) - 1} gap(s), one between each pair of vehicles"
            )
        for index, gap in enumerate(gaps):
            non_negative(f"gaps[{index}]", gap)
        object.__setattr__(self, "vehicles", vehicles)
        object.__setattr__(self, "gaps", gaps)

    def leading(self, count: int) -> Train:
        """The first ``count`` vehicles of this train (the consists of thesis Table 4.4)."""
        if (
            isinstance(count, bool)
            or not isinstance(count, int)
            or not 1 <= count <= len(self.vehicles)
        ):
            raise InputError("vehicles", count, f"a whole number from 1 to {len(self.vehicles)}")
        return Train(
            name=self.name if count == len(self.vehicles) else f"{self.name} (first {count})",
            vehicles=self.vehicles[:count],
            gaps=self.gaps[: count - 1],
        )

    def first_axle_distances(self) -> NDArray[np.float64]:
        """Distance of each vehicle's first axle behind the train's first axle (Eq. 4.30)."""
        distances = np.zeros(len(self.vehicles))
        for index in range(1, len(self.vehicles)):
            previous = self.vehicles[index - 1]
            distances[index] = distances[index - 1] + previous.wheelbase + self.gaps[index - 1]
        return distances

    @property
    def length(self) -> float:
        """Distance from the first axle to the last axle of the train."""
        return float(self.first_axle_distances()[-1] + self.vehicles[-1].wheelbase)

    @property
    def rigid_cars(self) -> tuple[Vehicle, ...]:
        """The vehicles as the thesis's rigid cars (for the thesis's model), or an error."""
        cars = tuple(v for v in self.vehicles if isinstance(v, Vehicle))
        if len(cars) != len(self.vehicles):
            raise InputError(
                "train", self.name, "a train of the thesis's rigid cars for the thesis's model"
            )
        return cars

    @property
    def is_thesis(self) -> bool:
        """Whether every vehicle is the thesis's rigid car (what the thesis's model takes)."""
        return all(isinstance(vehicle, Vehicle) for vehicle in self.vehicles)

    @property
    def wheel_count(self) -> int:
        """Total number of wheels."""
        return sum(vehicle.wheel_count for vehicle in self.vehicles)
