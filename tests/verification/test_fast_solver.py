"""The fast solver against the reference solver (the listing's re-form-and-solve loop).

Both solve the same equations with the same step rules; the fast solver only orders the work
differently (banded span with rotations, vehicles by Schur complement; or the dense legacy
system with constant parts formed once). They must agree to 1e-9 relative to each history's
largest value (round-off of the different factorizations is ~1e-11 here).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from railbridge.model import (
    InitialConditions,
    Integrator,
    RailProfile,
    Scenario,
    Span,
    Train,
    VehicleState,
)
from railbridge.solve.simulate import simulate
from tests.conftest import thesis_scenario

HISTORIES = (
    "displacement",
    "velocity",
    "acceleration",
    "vehicle_displacement",
    "vehicle_acceleration",
    "wheel_load",
    "static_displacement",
    "midspan_wheel_load",
)


def assert_same(scenario: Scenario) -> None:
    fast = simulate(scenario, solver="fast")
    reference = simulate(scenario, solver="reference")
    for name in HISTORIES:
        a = getattr(fast, name)
        b = getattr(reference, name)
        np.testing.assert_array_equal(np.isnan(a), np.isnan(b))
        scale = np.nanmax(np.abs(b))
        assert np.nanmax(np.abs(a - b)) <= 1e-9 * scale, name


def cases(span: Span, train: Train) -> list[tuple[str, Scenario]]:
    base = thesis_scenario(span, train, 50.0)
    damped = replace(train.vehicles[1], wheel_damping=5000.0)
    mixed = replace(train, vehicles=(train.vehicles[0], damped, damped, train.vehicles[3]))
    moving = InitialConditions(
        vehicles=tuple(VehicleState(bounce=0.0254, pitch=1e-3, roll_rate=0.01) for _ in range(4))
    )
    return [
        ("physical newmark", base),
        ("physical houbolt", replace(base, integrator=Integrator("houbolt"))),
        ("physical wilson", replace(base, integrator=Integrator("wilson"))),
        ("physical initial state", replace(base, initial=moving)),
        (
            "physical damped suspensions, 40 segments",
            replace(
                base,
                train=mixed,
                span=replace(span, segments=40),
                integrator=Integrator(beta=0.3025, gamma=0.6),
            ),
        ),
        ("physical odd segments", replace(base, span=replace(span, segments=7))),
        ("legacy newmark", replace(base, fidelity="dytmopn-1990")),
        ("legacy one vehicle", replace(base, fidelity="dytmopn-1990", train=train.leading(1))),
        (
            "legacy houbolt",
            replace(base, fidelity="dytmopn-1990", integrator=Integrator("houbolt")),
        ),
        ("legacy low spot", replace(base, fidelity="dytmopn-1990", initial=moving)),
        (
            "physical, a 10 mm dip at the approach, damped suspensions, Wilson",
            replace(
                base,
                train=mixed,
                integrator=Integrator("wilson"),
                rail_profile=RailProfile(
                    positions=(-5.0, -1.0, 0.5, 2.0), elevations=(0.0, 0.01, 0.01, 0.0)
                ),
            ),
        ),
    ]


@pytest.mark.parametrize("index", range(11))
def test_fast_equals_reference(open_deck: Span, train2: Train, index: int) -> None:
    _, scenario = cases(open_deck, train2)[index]
    assert_same(scenario)
