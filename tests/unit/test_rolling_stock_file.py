"""Vehicle tables of every kind (railbridge.io.rolling_stock_file), consists
(railbridge.presets.vehicles) and a crossing's [train] (railbridge.io.crossing_file.train_of):
what they build, and one line naming the TOML path for every bad input."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest

from railbridge.errors import InputError
from railbridge.io.crossing_file import crossing_from_document, train_of
from railbridge.io.rolling_stock_file import rolling_stock_from_table
from railbridge.io.scenario_file import read_scenario_file
from railbridge.io.units import FOOT, KIP
from railbridge.model.rolling_stock import (
    Bogie,
    CarOnTrucks,
    MovingForce,
    MovingOscillator,
    ThreePieceTruck,
)
from railbridge.model.train import MAX_VEHICLES
from railbridge.model.vehicle import Vehicle
from railbridge.presets import train_table
from railbridge.presets.vehicles import (
    consist_train,
    load_vehicle,
    parse_consist,
    vehicle_preset,
)


def car(trucks: int = 2) -> dict[str, Any]:
    """The 286k car's table, with one [[trucks]] table per centre when ``trucks`` is 2."""
    table = copy.deepcopy(vehicle_preset("freight-286k-loaded").table["vehicle"])
    table["trucks"] = [copy.deepcopy(table["trucks"][0]) for _ in range(trucks)]
    return table


def test_one_truck_table_or_one_per_centre_give_the_same_car() -> None:
    assert rolling_stock_from_table(car(2), "v") == rolling_stock_from_table(car(1), "v")
    built = rolling_stock_from_table(car(2), "v")
    assert isinstance(built, CarOnTrucks) and isinstance(built.trucks[1], ThreePieceTruck)
    wedges = built.trucks[1].wedges
    assert wedges is not None
    # "36.3 deg" in radians; the conversion is exact to rounding: 1e-12
    assert wedges.angle == pytest.approx(36.3 * 3.141592653589793 / 180, rel=1e-12)


def test_the_other_kinds_build() -> None:
    oscillator = rolling_stock_from_table(
        {"kind": "moving-oscillator", "sprung_mass": "10 t", "unsprung_mass": "1 t",
         "stiffness": "1e6 N/m", "damping": "1e4 N*s/m"}, "v")  # fmt: skip
    assert isinstance(oscillator, MovingOscillator) and oscillator.sprung_mass == 10_000.0
    force = rolling_stock_from_table(
        {"kind": "moving-force", "axle_loads": ["10 kN", "20 kN"], "axle_offsets": ["1 m", "-1 m"]},
        "v",
    )
    assert isinstance(force, MovingForce) and force.axle_offsets == (1.0, -1.0)
    rigid = rolling_stock_from_table(train_table("uppal1990-test-train-2")["vehicles"][0], "v")
    assert isinstance(rigid, Vehicle)
    bogie = load_vehicle("loco-6axle")
    assert isinstance(bogie, CarOnTrucks) and isinstance(bogie.trucks[0], Bogie)


def _with(table: dict[str, Any], path: str, value: Any) -> dict[str, Any]:
    target: Any = table
    parts = path.replace("]", "").replace("[", ".").split(".")
    for part in parts[:-1]:
        target = target[int(part)] if part.isdigit() else target[part]
    target[parts[-1]] = value
    return table


@pytest.mark.parametrize(
    ("path", "value", "expected"),
    [
        # misspelt keys at every depth
        ("body_mas", "1 kg", "v.body_mas"),
        ("trucks.1.spring_nst", {}, "v.trucks[1].spring_nst"),
        ("trucks.1.wedges.frictoin_coefficient", 0.3, "v.trucks[1].wedges.frictoin_coefficient"),
        ("trucks.0.adapter.stifness", "1 N/m", "v.trucks[0].adapter.stifness"),
        ("trucks.0.kind", "four-piece", "v.trucks[0].kind"),
        ("kind", "car-on-truck", "v.kind"),
        # what the model classes refuse, re-addressed to the path
        ("trucks.1.wedges.friction_coefficient", 1.0, "v.trucks[1].wedges.friction_coefficient"),
        ("trucks.1.wedges.friction_coefficient", -0.1, "v.trucks[1].wedges.friction_coefficient"),
        ("trucks.1.wedges.friction_coefficient", "0.4", "v.trucks[1].wedges.friction_coefficient"),
        ("trucks.0.wedges.angle", "15 deg", "v.trucks[0].wedges.angle"),  # tan 15 < 0.4: locks
        ("trucks.0.nest_half_spacing", "2 m", "v.trucks[0].nest_half_spacing"),  # wider than C
        ("trucks.1.axle_offsets", ["0.4 m", "-0.4 m"], "v.trucks[1].axle_offsets"),  # < 36 in
        ("trucks.0.spring_nest.stiffness", "-1 N/m", "v.trucks[0].spring_nest.stiffness"),
        ("trucks.0.wedges.spring_stiffness", "1e7 N/m", "v.trucks[0].wedges.spring_stiffness"),
        ("body_mass", "12 m", "v.body_mass"),
        ("truck_offsets", ["1 m"], "v.trucks"),
        # a nest that goes solid under the car's weight (static stroke ~6 cm): cannot carry it
        ("trucks.1.spring_nest.travel", "1 cm", "v.trucks[1].spring_nest.travel"),
    ],
)
def test_bad_vehicle_tables_name_their_path(path: str, value: Any, expected: str) -> None:
    with pytest.raises(InputError) as caught:
        rolling_stock_from_table(_with(car(), path, value), "v")
    assert caught.value.field == expected
    assert "\n" not in str(caught.value)


def test_a_spring_that_goes_solid_names_the_shared_truck_table() -> None:
    # one [[trucks]] table for both centres: the error names that table
    table = _with(car(1), "trucks.0.spring_nest.travel", "1 cm")
    with pytest.raises(InputError, match="cannot carry it") as caught:
        rolling_stock_from_table(table, "train.vehicles[0]")
    assert caught.value.field == "train.vehicles[0].trucks[0].spring_nest.travel"


def test_moving_force_takes_offsets_or_spacings_not_both() -> None:
    table = {"kind": "moving-force", "axle_loads": ["1 kN", "1 kN"],
             "axle_offsets": ["0 m", "-1 m"], "axle_spacings": ["1 m"]}  # fmt: skip
    with pytest.raises(InputError, match=r"v\.axle_offsets"):
        rolling_stock_from_table(table, "v")
    del table["axle_offsets"]
    table["axle_spacings"] = ["1 m", "2 m"]
    with pytest.raises(InputError, match=r"v\.axle_spacings"):
        rolling_stock_from_table(table, "v")


def test_consists_ignore_whitespace_and_take_x_or_star() -> None:
    expected = [(2, "loco-4axle"), (5, "freight-286k-empty"), (5, "freight-286k-loaded")]
    for text in (
        "2 x loco-4axle + 5 x freight-286k-empty + 5 x freight-286k-loaded",
        "2x loco-4axle+5*freight-286k-empty   +5 X freight-286k-loaded",
        "  2 *loco-4axle +5 x freight-286k-empty+ 5x freight-286k-loaded ",
    ):
        assert parse_consist(text) == expected


def test_consist_gaps_come_from_the_coupling_lengths() -> None:
    train = consist_train("loco-6axle + 3 x freight-286k-loaded")
    assert len(train.vehicles) == 4
    # locomotive's rear (13.75 / 2 ft) plus car's front (6.67 / 2 ft), then car to car 6.67 ft
    # (the axle diagrams); sums of feet: 1e-12
    assert train.gaps == pytest.approx(
        [(13.75 / 2 + 6.67 / 2) * FOOT, 6.67 * FOOT, 6.67 * FOOT], rel=1e-12
    )
    assert train.name == "loco-6axle + 3 x freight-286k-loaded"
    e80 = consist_train("2 x cooper-e80")
    # AREMA's two engines: 8 ft from the first tender's last axle to the second pilot axle
    assert e80.gaps == pytest.approx([8 * FOOT], rel=1e-12)
    assert e80.length == pytest.approx((2 * 48 + 8) * FOOT, rel=1e-12)
    assert sum(sum(v.axle_loads) for v in e80.vehicles if isinstance(v, MovingForce)) == (
        pytest.approx(2 * 568 * KIP, rel=1e-12)
    )


@pytest.mark.parametrize(
    ("text", "says"),
    [
        ("loco-8axle + 2 x freight-286k-loaded", "one of the vehicle presets (cooper-e80, "),
        ("0 x loco-6axle", "a count from 1"),
        ("-3 x loco-6axle", "a count from 1"),
        ("1e9 x loco-6axle", "a count from 1"),
        ("", "vehicle presets joined by '+'"),
        ("   ", "vehicle presets joined by '+'"),
        ("+ +", "vehicle presets joined by '+'"),
        ("loco-6axle +", "vehicle presets joined by '+'"),
        ("loco-6axle 3", "vehicle presets joined by '+'"),
        (f"{MAX_VEHICLES} x freight-286k-loaded + loco-6axle", f"at most {MAX_VEHICLES} vehicles"),
        (f"{MAX_VEHICLES + 1} x freight-286k-loaded", "a count from 1"),
        (["loco-6axle"], "vehicle presets joined by '+'"),
    ],
)
def test_bad_consists_are_one_line_naming_the_field(text: Any, says: str) -> None:
    with pytest.raises(InputError) as caught:
        consist_train(text, "train.consist")
    assert caught.value.field == "train.consist"
    assert says in str(caught.value)
    assert "\n" not in str(caught.value)


def test_a_crossing_train_from_a_consist_its_first_vehicles_or_its_own_tables() -> None:
    train = train_of({"train": {"consist": "loco-6axle + 10 x freight-286k-loaded"}})
    assert len(train.vehicles) == 11
    first = train_of({"train": {"consist": "loco-6axle + 10 x freight-286k-loaded",
                                "vehicles": 3}})  # fmt: skip
    assert first.vehicles == train.vehicles[:3] and first.gaps == train.gaps[:2]
    own = train_of({"train": {"name": "mine", "vehicles": [
        {**car(1), "count": 2, "gap": "6.67 ft"},
        {"kind": "moving-force", "gap": "3 m", "axle_loads": ["100 kN"], "axle_offsets": ["0 m"]},
    ]}})  # fmt: skip
    assert own.name == "mine" and len(own.vehicles) == 3
    assert isinstance(own.vehicles[2], MovingForce)
    assert own.gaps[1] == 3.0
    assert train_of({"train": {"preset": "uppal1990-test-train-2", "vehicles": 2}}).vehicles[
        1
    ].name == ("Open-top hopper car CN 090159")


@pytest.mark.parametrize(
    ("train", "field"),
    [
        ({"preset": "uppal1990-test-train-2", "consist": "loco-6axle"}, "train.consist"),
        ({}, "train.preset"),
        ({"consist": "loco-6axle", "vehicles": [car()]}, "train.consist"),
        ({"consist": "loco-6axle", "name": "x"}, "train.name"),
        ({"consist": "loco-6axle", "vehicles": 3}, "train.vehicles"),
        ({"consits": "loco-6axle"}, "train.consits"),
        ({"vehicles": [car(), {**car(), "gap": "1 m"}]}, "train.vehicles[1].gap"),
        ({"vehicles": [_with(car(), "trucks.1.wedges.friction_coefficient", 1.2)]},
         "train.vehicles[0].trucks[1].wedges.friction_coefficient"),
    ],
)  # fmt: skip
def test_bad_crossing_trains_name_their_path(train: dict[str, Any], field: str) -> None:
    if field.endswith("[1].gap"):  # a gap shorter than the couplers is allowed; a bad unit not
        train["vehicles"][1]["gap"] = "1 kg"
    with pytest.raises(InputError) as caught:
        train_of({"train": train})
    assert caught.value.field == field


def test_the_freight_train_example_parses() -> None:
    # Parsed only (the Hertz contact's solver is not part of this test): the consist, the
    # speed and the [run] choices the example states.
    path = Path(__file__).resolve().parents[2] / "examples" / "trestle-freight-train.toml"
    scenario = crossing_from_document(read_scenario_file(path))
    names = [vehicle.name for vehicle in scenario.train.vehicles]
    assert names == ["loco-6axle"] + 3 * ["freight-286k-loaded"]
    assert scenario.speed == pytest.approx(40 * 0.44704, rel=1e-12)  # 40 mph, exact in m/s
    assert scenario.contact == "hertz" and scenario.initial == "static"
    assert len(scenario.structure.spans) == 4
