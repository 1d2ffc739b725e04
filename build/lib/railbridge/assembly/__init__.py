"""Assembly: pure functions from the model to matrices."""

from railbridge.assembly.span import (
    chord_flexibility,
    chord_stiffness,
    fundamental_circular_frequency,
    interpolation_weights,
    node_mass,
    node_positions,
)
from railbridge.assembly.system import (
    Contact,
    StepMatrices,
    System,
    build_system,
    contact,
    step_matrices,
)
from railbridge.assembly.wheels import WheelTable, wheel_table

__all__ = [
    "Contact",
    "StepMatrices",
    "System",
    "WheelTable",
    "build_system",
    "chord_flexibility",
    "chord_stiffness",
    "contact",
    "fundamental_circular_frequency",
    "interpolation_weights",
    "node_mass",
    "node_positions",
    "step_matrices",
    "wheel_table",
]
