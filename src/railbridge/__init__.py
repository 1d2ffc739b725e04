"""railbridge: dynamic response of railway bridges to trains crossing them.

An implementation of the vehicle-bridge interaction model and field-test reductions of
A. S. Uppal, *Dynamic Response of Timber Railroad Bridges*, PhD thesis, University of Manitoba,
1990, and beyond.

The names below are imported when first used (PEP 562), so that importing a light part of the
package (the command line's ``--help``, :mod:`railbridge.errors`) does not import NumPy, SciPy
and numba.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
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
    from railbridge.solve.simulate import simulate

__version__ = "0.1.0"

#: Where each public name lives.
_LAZY: dict[str, str] = {
    "InputError": "railbridge.errors",
    "RailbridgeError": "railbridge.errors",
    "SimulationError": "railbridge.errors",
    "InitialConditions": "railbridge.model",
    "Integrator": "railbridge.model",
    "Scenario": "railbridge.model",
    "Span": "railbridge.model",
    "Train": "railbridge.model",
    "Vehicle": "railbridge.model",
    "VehicleState": "railbridge.model",
    "Response": "railbridge.results",
    "simulate": "railbridge.solve",
}


def __getattr__(name: str) -> Any:
    """Import a public name on first use."""
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'railbridge' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})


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
