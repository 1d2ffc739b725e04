"""The vehicles' entry state of a crossing (``CrossingScenario.vehicle_states``) and the
calibration parameters that set it and the track irregularity (``entry_pitch``,
``irregularity``): each lands on the degrees of freedom and the profile it names."""

from __future__ import annotations

import numpy as np
import pytest

from railbridge.errors import InputError
from railbridge.model import THESIS_GRAVITY
from railbridge.model.crossing import CrossingScenario
from railbridge.model.scenario import VehicleState
from railbridge.presets import load_train
from railbridge.presets.structures import load_structure
from railbridge.presets.vehicles import consist_train
from railbridge.solve.crossing import coupled_system, entry_state
from railbridge.solve.legacy import LISTING_INITIAL_PITCH
from railbridge.studies.calibrate import ModelOptions, entry_states, irregularity_of

TRESTLE = "uppal1990-open-deck-trestle"
TRAIN = "uppal1990-test-train-2"


def scenario(train_name: str = TRAIN, **extra: object) -> CrossingScenario:
    train = load_train(train_name) if "+" not in train_name else consist_train(train_name)
    return CrossingScenario(
        load_structure(TRESTLE), train, 10.0, time_step=2e-3, gravity=THESIS_GRAVITY, **extra
    )  # type: ignore[arg-type]


def test_entry_state_lands_on_each_body() -> None:
    """A rigid car's bounce/pitch/roll, and a car on trucks' body's, get the given values and
    rates; nothing else moves."""
    states = (VehicleState(bounce=1e-3, pitch=-2e-3, roll_rate=0.01), VehicleState(pitch=5e-4))
    system = coupled_system(scenario())
    u, v = entry_state(system, states)
    first = system.dofs.block("vehicle1")
    second = system.dofs.block("vehicle2")
    assert u[first.offset + first.labels.index("vehicle1/bounce")] == 1e-3
    assert u[first.offset + first.labels.index("vehicle1/pitch")] == -2e-3
    assert v[first.offset + first.labels.index("vehicle1/roll")] == 0.01
    assert u[second.offset + second.labels.index("vehicle2/pitch")] == 5e-4
    assert np.count_nonzero(u) == 3 and np.count_nonzero(v) == 1
    trucks = coupled_system(scenario("freight-286k-loaded + freight-286k-loaded"))
    u, _ = entry_state(trucks, (VehicleState(pitch=1e-3),))
    block = trucks.dofs.block("vehicle1")
    assert u[block.offset + block.labels.index("vehicle1/body/pitch")] == 1e-3
    assert np.count_nonzero(u) == 1


def test_a_crossing_starts_in_its_entry_state() -> None:
    from railbridge.solve.crossing import simulate_crossing

    crossing = simulate_crossing(scenario(vehicle_states=(VehicleState(pitch=1e-3),), run_out=0.0))
    label = crossing.system.dofs.index("vehicle1/pitch")
    assert crossing.histories.displacement[0, label] == 1e-3
    # the suspension pulls the pitched body back: its first acceleration is against it
    assert crossing.histories.acceleration[0, label] < 0.0


def test_bad_entry_states_are_refused() -> None:
    with pytest.raises(InputError, match="vehicle_states"):
        scenario(vehicle_states=(VehicleState(),) * 5)  # train 2 has four vehicles
    with pytest.raises(InputError, match=r"vehicle_states\[0\]"):
        scenario(vehicle_states=((0.0, 1e-3),))


def test_entry_pitch_is_a_multiple_of_the_listing_initial_pitch() -> None:
    """``entry_pitch`` scales ``UO(20)`` ... ``UO(29)`` of the thesis's listing, turned into
    railbridge's front-down sign (docs/errata.md (d))."""
    states = entry_states({"entry_pitch": 2.0})
    assert [s.pitch for s in states] == pytest.approx([-2.0 * p for p in LISTING_INITIAL_PITCH])
    assert entry_states({}) == ()


def test_irregularity_is_one_realisation_scaled() -> None:
    structure = load_structure(TRESTLE)
    train = load_train(TRAIN)
    options = ModelOptions()
    assert irregularity_of(structure, train, options, 0.0).is_smooth
    full = irregularity_of(structure, train, options, 1.0).track
    half = irregularity_of(structure, train, options, 0.5).track
    assert full is not None and half is not None
    np.testing.assert_allclose(half.rail1, 0.5 * full.rail1, rtol=1e-15)
    np.testing.assert_allclose(half.rail2, 0.5 * full.rail2, rtol=1e-15)
    # smooth where the train starts (at rest on the approach), tapered in from the
    # structure's start, and as far as the front axle runs (no step under any wheel)
    assert full.start == 0.0 and full.rail1[0] == 0.0 and full.rail2[0] == 0.0
    assert full.end >= structure.length + train.length
    assert np.max(np.abs(full.rail1)) > 0.0
    other = irregularity_of(structure, train, ModelOptions(irregularity_seed=2), 1.0).track
    assert other is not None and not np.allclose(other.rail1, full.rail1)
    with pytest.raises(InputError, match="irregularity_class"):
        ModelOptions(irregularity_class=7)


def test_the_irregular_run_starts_in_equilibrium() -> None:
    """With the irregularity on, the train still starts at rest in equilibrium: every wheel's
    contact force at t = 0 is its static load (the rail under it is smooth there)."""
    from dataclasses import replace

    from railbridge.solve.crossing import simulate_crossing

    structure = load_structure(TRESTLE)
    train = load_train(TRAIN)
    irregular = replace(
        scenario(), irregularity=irregularity_of(structure, train, ModelOptions(), 1.0)
    )
    crossing = simulate_crossing(irregular)
    static = crossing.system.wheels.static_load
    np.testing.assert_allclose(crossing.contact_force()[0], static, rtol=1e-9)
    assert np.max(crossing.contact_force() / static) > 1.05  # and the rail is not smooth
