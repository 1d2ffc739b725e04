"""The fast solver against the reference solver (the listing's re-form-and-solve loop).

Both solve the same equations with the same step rules; the fast solver only orders the work
differently (banded span with rotations, vehicles by Schur complement; or the dense legacy
system with constant parts formed once), so they differ by round-off alone.

The bound is derived, not chosen. Each step solves ``A z = b`` with the effective matrix
``A = K + M/(βΔt²) + γC/(βΔt)``; two backward-stable solvers of it agree to about ``ε κ(A)``
relative (Higham 2002, *Accuracy and Stability of Numerical Algorithms*, Thm. 7.2), and a
stable one-step recurrence adds the local errors of ``N`` steps at most linearly. So every
history must agree to ``N ε κ(A)`` of its largest value, with ``κ`` the 2-norm condition number
of ``A`` at ``t = 0``. Measured: the worst case (40 segments, damped suspensions, γ = 0.6) uses
5 % of that bound, the others under 2 %; the bound itself is 5e-9 to 2e-8 relative, so any
error of substance (a term missing from one solver) cannot hide under it. The former bare
bound of 1e-9 was exceeded by round-off alone (1.03e-9) with SciPy 1.17.1; 1.16.3 passed.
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
from railbridge.solve.simulate import formulation_for, open_run, simulate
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


def round_off_bound(scenario: Scenario) -> float:
    """``N ε κ(A)``: the relative disagreement round-off alone can cause (module docstring)."""
    form = formulation_for(scenario)
    matrices = open_run(form).matrices
    dt = scenario.time_step
    spec = scenario.integrator
    beta, gamma = (spec.beta, spec.gamma) if spec.method == "newmark" else (0.25, 0.5)
    effective = (
        matrices.stiffness
        + matrices.mass / (beta * dt * dt)
        + form.damping(matrices) * gamma / (beta * dt)
    )
    condition = float(np.linalg.cond(effective))
    return form.step_count() * np.finfo(float).eps * condition


def assert_same(scenario: Scenario) -> None:
    fast = simulate(scenario, solver="fast")
    reference = simulate(scenario, solver="reference")
    bound = round_off_bound(scenario)
    for name in HISTORIES:
        a = getattr(fast, name)
        b = getattr(reference, name)
        np.testing.assert_array_equal(np.isnan(a), np.isnan(b))
        scale = np.nanmax(np.abs(b))
        assert np.nanmax(np.abs(a - b)) <= bound * scale, name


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
