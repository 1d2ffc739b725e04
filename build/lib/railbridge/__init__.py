"""railbridge: dynamic response of railway bridges to trains crossing them.

An implementation of the vehicle-bridge interaction model and field-test reductions of
A. S. Uppal, *Dynamic Response of Timber Railroad Bridges*, PhD thesis, University of Manitoba,
1990, and beyond.
"""

from railbridge.errors import InputError, RailbridgeError, SimulationError
from railbridge.model import (
    InitialConditions,
    Integrator,
    Scenario,
    Span,
    Train,
    Vehicle,
    VehicleState,
)
from railbridge.results import Response
from railbridge.solve import simulate

__version__ = "0.1.0"

__all__ = [
    "InitialConditions",
    "InputError",
    "Integrator",
    "RailbridgeError",
    "Response",
    "Scenario",
    "SimulationError",
    "Span",
    "Train",
    "Vehicle",
    "VehicleState",
    "__version__",
    "simulate",
]
