"""Numerical guards and wheel lift-off."""

from __future__ import annotations

from dataclasses import replace

import pytest

from railbridge.errors import InputError, SimulationError
from railbridge.model import InitialConditions, Integrator, Span, Train, VehicleState
from railbridge.solve.simulate import simulate
from tests.conftest import thesis_scenario


def test_lift_off_is_reported(open_deck: Span, train2: Train) -> None:
    # A 5 in low spot on every vehicle at 50 mph: the hopper cars' stiff springs (11,020
    # lbf/in) unload their wheels by more than their 25.6 kips static load.
    bounce = InitialConditions(vehicles=tuple(VehicleState(bounce=5 * 0.0254) for _ in range(4)))
    summary = simulate(thesis_scenario(open_deck, train2, 50.0, initial=bounce)).summary()
    assert summary.lift_off
    assert "vehicle 2" in summary.lift_off[0] and "tensile" in summary.lift_off[0]


def test_no_lift_off_in_the_thesis_case(open_deck: Span, train2: Train) -> None:
    assert simulate(thesis_scenario(open_deck, train2, 50.0)).summary().lift_off == ()


def test_coarse_time_step_is_warned(open_deck: Span, train2: Train) -> None:
    # f1 = 28.7 Hz: T1/20 = 1.74 ms; 5 ms is coarser.
    response = simulate(thesis_scenario(open_deck, train2, 50.0, time_step=0.005))
    assert any("coarser than T1/20" in warning for warning in response.warnings)


def test_conditionally_stable_newmark_is_refused(open_deck: Span, train2: Train) -> None:
    # Linear acceleration (beta = 1/6, gamma = 1/2) is stable for omega_max dt <= 2*sqrt(3)
    # (Bathe, Sec. 9.4); the ten-segment span's highest mode is 1,921 Hz (omega_max =
    # 12,070 rad/s), so dt must stay below 0.287 ms.
    scenario = thesis_scenario(open_deck, train2, 50.0, integrator=Integrator(beta=1 / 6))
    with pytest.raises(InputError, match=r"at most 0\.000287 s"):
        simulate(scenario)
    simulate(replace(scenario, time_step=0.00025))


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_divergence_stops_with_time_and_dof(open_deck: Span, train2: Train) -> None:
    # Wheel weights that overflow (g = 1e306 m/s^2) make the solution infinite as soon as a
    # wheel loads a node; the run must stop there with when and where, for both solvers.
    scenario = replace(thesis_scenario(open_deck, train2, 50.0), gravity=1e306)
    for solver in ("fast", "reference"):
        with pytest.raises(SimulationError, match=r"non-finite at t = .* degree of freedom 0"):
            simulate(scenario, solver=solver)
