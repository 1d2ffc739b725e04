"""The model: frozen descriptions of vehicles, trains, spans and scenarios. No numerics, no I/O."""

from railbridge.model.irregularity import RailProfile
from railbridge.model.scenario import (
    STANDARD_GRAVITY,
    THESIS_GRAVITY,
    InitialConditions,
    Integrator,
    Scenario,
    VehicleState,
)
from railbridge.model.span import Span
from railbridge.model.train import Train
from railbridge.model.vehicle import VEHICLE_DOFS, Vehicle, series_stiffness

__all__ = [
    "STANDARD_GRAVITY",
    "THESIS_GRAVITY",
    "VEHICLE_DOFS",
    "InitialConditions",
    "Integrator",
    "RailProfile",
    "Scenario",
    "Span",
    "Train",
    "Vehicle",
    "VehicleState",
    "series_stiffness",
]
