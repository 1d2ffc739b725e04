"""Crossings with a contact that separates and friction wedges: the quantities derived after
the loop (contact forces from the law, wedge forces replayed along their strokes) satisfy
the equations of motion the loop enforced, and the command line reports them.

Expected values are balances of the generalized-α step (``railbridge.model.integration``):
every step enforces

    (1-α_m) M a_{n+1} + α_m M a_n + (1-α_f) g_{n+1} + α_f g_n = (1-α_f) f_{n+1} + α_f f_n,

so a vehicle's inertia forces, weighted so, balance the weighted sum of what acts on it. The
tolerances come from the Newton iteration, which stops when the elements' strokes are
within 1e-10 m: a contact force within about 1.6e9 N/m x 1e-10 m = 0.2 N per wheel.
"""

from __future__ import annotations

import json
import tomllib
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from railbridge.cli.main import main
from railbridge.io.crossing_file import crossing_from_document
from railbridge.model.integration import GeneralizedAlpha
from railbridge.model.rolling_stock import CarOnTrucks, ThreePieceTruck, rigid_car_of
from railbridge.presets.vehicles import consist_train, load_vehicle
from railbridge.profiles.defects import dipped_joint
from railbridge.profiles.irregularity import Irregularity
from railbridge.results.crossing import Crossing
from railbridge.solve.crossing import simulate_crossing

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "trestle-open-deck-four-span.toml"


@pytest.fixture(scope="module")
def over_a_joint() -> Crossing:
    """A six-axle locomotive and a loaded 286k car on three-piece trucks, Hertz contact, over
    a 5 mm dipped joint at the middle of the four-span trestle at 40 mph: wheels leave the
    rail and land, wedges stick and slip."""
    base = crossing_from_document(tomllib.loads(EXAMPLE.read_text(encoding="utf-8")))
    joint = dipped_joint(0.5 * base.structure.length, 0.005, 0.6)
    scenario = replace(
        base, train=consist_train("loco-6axle + freight-286k-loaded"), contact="hertz",
        irregularity=Irregularity(track=joint), sections=(),
    )  # fmt: skip
    return simulate_crossing(scenario)


def weighted(history: np.ndarray, weight: float) -> np.ndarray:
    """``(1 - w) h_{n+1} + w h_n`` for every step."""
    return np.asarray((1.0 - weight) * history[1:] + weight * history[:-1])


def test_the_joint_makes_wheels_fly_and_land(over_a_joint: Crossing) -> None:
    """The case exercises what it should: flights (zero force, simulated) and landings with
    impact forces above the static load."""
    flights = over_a_joint.separations()
    assert flights, "a 5 mm dip at 40 mph should unload a wheel completely"
    static = over_a_joint.system.wheels.static_load
    assert max(f.landing_force / static[f.wheel] for f in flights) > 1.5
    assert np.min(over_a_joint.contact_force()) == 0.0  # the contact never pulls


def test_each_vehicle_balances_its_contact_forces(over_a_joint: Crossing) -> None:
    """Σ m z̈ over a vehicle's vertical degrees of freedom, α_m-weighted, equals Σ (P_i - F_i)
    over its wheels, α_f-weighted: the forces derived from the law after the loop are the
    loop's (the suspension forces are internal to the vehicle and cancel)."""
    crossing = over_a_joint
    system = crossing.system
    alpha = GeneralizedAlpha.from_spectral_radius(0.8)  # the example's rule
    force = crossing.contact_force()
    wheels = system.wheels
    offsets = system.dofs
    for index, block in enumerate(system.vehicles):
        start = offsets.block(f"vehicle{index + 1}").offset
        masses = np.diag(block.mass)
        vertical = [
            k for k, label in enumerate(block.labels) if label.endswith(("bounce", "wheel"))
        ]
        inertia = (
            crossing.histories.acceleration[:, start + np.asarray(vertical)] @ masses[vertical]
        )
        mine = wheels.vehicle == index
        unbalanced = np.sum(wheels.static_load[mine] - force[:, mine], axis=1)
        lhs = weighted(inertia, alpha.alpha_m)
        rhs = weighted(unbalanced, alpha.alpha_f)
        weight = float(np.sum(wheels.static_load[mine]))
        assert np.max(np.abs(lhs - rhs)) / weight < 1e-6, block.name


def test_wedge_forces_replayed_after_the_loop_are_the_loops(over_a_joint: Crossing) -> None:
    """The freight car's body (its bolsters with it) carries only the spring nests and the
    wedges: M_b z̈_b balances -(k_n s + F_wedge) summed over its four nests, weighted as the
    step weights them, if and only if the friction replayed along the strokes is the friction
    the loop applied."""
    crossing = over_a_joint
    system = crossing.system
    alpha = GeneralizedAlpha.from_spectral_radius(0.8)
    car = system.vehicles[1]
    body = system.dofs.index("vehicle2/body/bounce")
    mass = float(np.diag(car.mass)[car.labels.index("vehicle2/body/bounce")])
    nests = [k for k, row in enumerate(system.springs) if row.label.endswith("/nest")
             and row.label.startswith("vehicle2/")]  # fmt: skip
    assert len(nests) == 4
    stiffness = np.array([system.springs[k].stiffness for k in nests])
    nest = crossing.spring_strokes()[:, nests] @ stiffness
    friction = np.sum(crossing.wedge_forces(), axis=1)  # the car's four sides
    assert np.max(np.abs(crossing.wedge_forces())) > 1e3  # the wedges do work here
    lhs = weighted(crossing.histories.acceleration[:, body] * mass, alpha.alpha_m)
    rhs = -weighted(nest + friction, alpha.alpha_f)
    weight = float(np.sum(system.wheels.static_load[system.wheels.vehicle == 1]))
    assert np.max(np.abs(lhs - rhs)) / weight < 1e-6


def test_rigid_car_of_a_freight_car_keeps_its_weight_and_axles() -> None:
    """The rigid car nearest a car on trucks has the same axles and total mass, and each
    wheel's spring is the side's nest shared by its two wheels in series with the adapter
    (Eq. 4.1): 1 / (2 / k_n + 1 / k_a)."""
    car = load_vehicle("freight-286k-loaded")
    assert isinstance(car, CarOnTrucks)
    rigid = rigid_car_of(car)
    truck = car.trucks[0]
    assert isinstance(truck, ThreePieceTruck)
    assert rigid.axle_offsets == car.axle_offsets
    assert rigid.wheel_count * rigid.static_wheel_load_mass == pytest.approx(
        car.total_mass, rel=1e-12
    )
    series = 1.0 / (2.0 / truck.spring_nest.stiffness + 1.0 / truck.adapter.stiffness)
    assert rigid.wheel_stiffness == pytest.approx(series, rel=1e-12)


def test_run_reports_vehicles_and_flights(capsys: pytest.CaptureFixture[str]) -> None:
    """``railbridge run`` on the freight example (Hertz contact) gives per-vehicle peaks and
    every flight with its wheel, times and landing force in the JSON."""
    code = main(["run", str(ROOT / "examples" / "trestle-freight-train.toml"), "--json"])
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    summary = out["summary"]
    assert out["scenario"]["contact"] == "hertz"
    assert summary["contact"] == "hertz"
    assert [row["name"] for row in summary["vehicles"]][:2] == [
        load_vehicle("loco-6axle").name,  # type: ignore[union-attr]
        load_vehicle("freight-286k-loaded").name,  # type: ignore[union-attr]
    ]
    for row in summary["vehicles"]:
        assert row["contact_force_n"] > 0.0
        assert row["least_load_ratio"] >= 0.0  # Hertz never pulls
    assert len(summary["separation_intervals"]) == summary["separations"]


def test_a_structure_without_track_on_bents_is_warned_of(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Without a track, the wheels ride on rigid ground off the structure, so the bents'
    settlement at its ends is a step in the rail: with a contact that separates, the run says
    so in one line."""
    path = tmp_path / "no-track.toml"
    path.write_text(
        '[structure]\npreset = "uppal1990-open-deck-trestle"\n'
        '[train]\npreset = "uppal1990-test-train-2"\nvehicles = 1\n'
        '[run]\nspeed = "30 mph"\ntime_step = "2 ms"\ncontact = "hertz"\n',
        encoding="utf-8",
    )
    assert main(["run", str(path)]) == 0
    err = capsys.readouterr().err
    assert "no track and an end support that moves" in err


def test_static_start_on_random_track_carries_the_train() -> None:
    """A static start on an FRA class 4 rail under Hertz contact: Newton's method from the
    linearised solution finds the static state (from zero it found none: on a rail dipping
    more than the 0.15 mm static compression a wheel starts with no contact and no tangent).
    In that state the wheels' contact forces carry the whole train: their sum is its weight
    (every wheel on the approach, no dynamics), to the iteration's 1e-12 m through 1.6e9 N/m,
    2 mN a wheel against 7.2 MN; 1e-9 relative."""
    from railbridge.profiles.irregularity import RandomTrack
    from railbridge.solve.coupled_nonlinear import (
        directions,
        element_forces,
        initial_memory,
        irregularity_of,
        static_start_nonlinear,
    )
    from railbridge.solve.crossing import coupled_system
    from railbridge.solve.excitation import tabulate

    base = crossing_from_document(tomllib.loads(EXAMPLE.read_text(encoding="utf-8")))
    track = RandomTrack("fra", seed=1, start=-70.0, end=90.0, track_class=4)
    scenario = replace(
        base, train=consist_train("loco-6axle + 3 x freight-286k-loaded"), contact="hertz",
        irregularity=Irregularity(random=track), sections=(),
    )  # fmt: skip
    system = coupled_system(scenario)
    z0, _ = static_start_nonlinear(system, scenario.speed, scenario.time_step)
    table = tabulate(system, scenario.speed, scenario.time_step, 0, 1)
    g = directions(system, table.index[0], table.weight[0])
    r, _ = irregularity_of(system, table, 0)
    strokes = g.T @ z0
    state = element_forces(
        system, strokes - r, np.zeros(r.size), 0.0, initial_memory(system, strokes)
    )
    on = system.wheels.dof >= 0
    weight = float(np.sum(system.wheels.static_load))
    carried = float(
        np.sum(state.force[: int(np.count_nonzero(on))] + system.wheels.static_load[on])
    )
    assert np.max(np.abs(r)) > 1e-3  # the rail is rough under the train
    assert carried == pytest.approx(weight, rel=1e-9)
