"""Vehicle presets (railbridge.presets.vehicles): every one builds, has a source for every
number, weighs what its source says and rides at a plausible frequency on rigid track."""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from typing import Any

import pytest

from railbridge.assembly.vehicles import VehicleBlock, vehicle_blocks, vehicle_frequencies
from railbridge.io.units import FOOT, INCH, KIP, LBF, STANDARD_GRAVITY, to_si
from railbridge.model.rolling_stock import Bogie, CarOnTrucks, MovingForce, ThreePieceTruck
from railbridge.model.train import Train
from railbridge.presets import load_train
from railbridge.presets.vehicles import (
    consist_train,
    load_vehicle,
    vehicle_preset,
    vehicle_presets,
)

LB = LBF / STANDARD_GRAVITY  # kg: the pound mass (0.45359237 kg exactly)
NAMES = [preset.name for preset in vehicle_presets()]
NEW = [name for name in NAMES if not name.startswith("uppal1990-")]


def block(name: str) -> VehicleBlock:
    return vehicle_blocks(Train("t", (load_vehicle(name),), ()), STANDARD_GRAVITY)[0]


def test_the_presets_of_the_issue_are_there() -> None:
    for name in (
        "freight-286k-loaded",
        "freight-286k-empty",
        "freight-315k-loaded",
        "loco-6axle",
        "loco-4axle",
        "cooper-e80",
        "uppal1990-train2-cn5608-locomotive",
        "uppal1990-train1-cn79384-caboose",
    ):
        assert name in NAMES


@pytest.mark.parametrize("name", NAMES)
def test_every_preset_builds_and_states_its_source(name: str) -> None:
    preset = vehicle_preset(name)
    assert preset.description and preset.source
    assert block(name).wheels  # the block's static state solved: every wheel carries weight
    assert "coupling" in preset.sources


def _leaves(table: Mapping[str, Any], prefix: str) -> list[str]:
    """Every numeric leaf (a quantity string or a number) of a preset's table, by path."""
    found: list[str] = []
    for key, value in table.items():
        path = f"{prefix}.{key}"
        if isinstance(value, Mapping):
            found += _leaves(value, path)
        elif isinstance(value, list) and value and isinstance(value[0], Mapping):
            for index, item in enumerate(value):
                found += _leaves(item, f"{path}[{index}]")
        elif key not in ("kind", "name", "category"):
            found.append(path)
    return found


@pytest.mark.parametrize("name", NEW)
def test_every_number_has_a_source(name: str) -> None:
    preset = vehicle_preset(name)
    leaves = _leaves(preset.table["vehicle"], "vehicle")
    # every leaf but labels: numbers, quantities, lists of them and the wedges' control
    missing = [leaf for leaf in leaves if leaf not in preset.sources]
    assert not missing, missing
    assert all(text.strip() for text in preset.sources.values())


@pytest.mark.parametrize(
    ("name", "pounds"),
    [
        ("freight-286k-loaded", 286_000),  # AAR gross rail load
        ("freight-286k-empty", 64_000),  # the assumed tare
        ("freight-315k-loaded", 315_000),  # AAR gross rail load
        ("loco-6axle", 432_000),  # 6 x 72 kip
        ("loco-4axle", 280_000),  # 4 x 70 kip
    ],
)
def test_static_wheel_loads_sum_to_the_nominal_weight(name: str, pounds: float) -> None:
    # The wheel loads come from the block's static solve on rigid track, so they sum to the
    # whole vehicle's weight (body, bolsters, frames, wheelsets) only if the preset's masses
    # add up to it. The body masses are written to 0.01 kg (1e-7 of the weight): 1e-6.
    total = sum(row.static_load for row in block(name).wheels)
    assert total == pytest.approx(pounds * LB * STANDARD_GRAVITY, rel=1e-6)
    assert isinstance(load_vehicle(name), CarOnTrucks)
    assert load_vehicle(name).total_mass == pytest.approx(pounds * LB, rel=1e-6)


def test_cooper_e80_axles_and_spacings() -> None:
    # AREMA Manual, Ch. 8: 40, 4 x 80, 4 x 52 kip at 8, 5, 5, 5, 9, 5, 6, 5 ft (568 kip over
    # 48 ft). Unit conversions only: 1e-12.
    vehicle = load_vehicle("cooper-e80")
    assert isinstance(vehicle, MovingForce)
    assert sum(vehicle.axle_loads) == pytest.approx(568 * KIP, rel=1e-12)
    spacings = [a - b for a, b in itertools.pairwise(vehicle.axle_offsets)]
    assert spacings == pytest.approx([x * FOOT for x in (8, 5, 5, 5, 9, 5, 6, 5)], rel=1e-12)
    assert sum(row.static_load for row in block("cooper-e80").wheels) == pytest.approx(
        568 * KIP, rel=1e-12
    )


@pytest.mark.parametrize(
    ("name", "axles_ft"),
    [
        # AAR/AREMA axle diagrams: spacings between consecutive axles, front to rear.
        ("freight-286k-loaded", (5.67, 19.58, 5.67)),
        ("freight-315k-loaded", (6.0, 35.67, 6.0)),
        ("loco-6axle", (6.58, 6.58, 46.24 - 2 * 6.58, 6.58, 6.58)),
        ("loco-4axle", (9.0, 24.0, 9.0)),
    ],
)
def test_axle_spacings_are_the_diagrams(name: str, axles_ft: tuple[float, ...]) -> None:
    offsets = load_vehicle(name).axle_offsets
    spacings = [a - b for a, b in itertools.pairwise(offsets)]
    # the files give the same feet as the diagrams; conversion only: 1e-9
    assert spacings == pytest.approx([x * FOOT for x in axles_ft], rel=1e-9)


@pytest.mark.parametrize("name", ["freight-286k-loaded", "freight-315k-loaded"])
def test_loaded_freight_cars_ride_at_one_and_a_half_to_three_hertz(name: str) -> None:
    # A loaded freight car's body modes on its three-piece trucks (bounce, pitch, roll on the
    # spring nests) lie at about 1.5 to 3 Hz: the classic figure for loaded North American
    # cars, whose nests deflect some 5 to 7 cm statically (f = sqrt(g / d) / 2 pi: 1.9 to
    # 2.2 Hz for bounce). Outside this range the masses or springs would be wrong by a lot.
    frequencies = vehicle_frequencies(block(name))
    assert 1.5 <= frequencies[0] <= 3.0
    assert 1.5 <= frequencies[2] <= 3.0  # the three body modes


@pytest.mark.parametrize("name", ["freight-286k-loaded", "freight-286k-empty"])
def test_freight_bounce_is_the_nests_closed_form(name: str) -> None:
    # Body and bolsters (mass M) on four nests k_n, each over its side frame on two adapters
    # 2 k_a in series: f = sqrt(4 k / M) / 2 pi, k = 1 / (1/k_n + 1/(2 k_a)). The side frames
    # (630 kg on 3.5e8 N/m, ~119 Hz) are far above, so neglecting their mass shifts the
    # bounce by (2 / 119)^2 ~ 3e-4: tolerance 0.5 %.
    vehicle = load_vehicle(name)
    assert isinstance(vehicle, CarOnTrucks)
    truck = vehicle.trucks[0]
    assert isinstance(truck, ThreePieceTruck)
    mass = vehicle.body_mass + 2 * truck.bolster_mass
    k = 1 / (1 / truck.spring_nest.stiffness + 1 / (2 * truck.adapter.stiffness))
    bounce = math.sqrt(4 * k / mass) / (2 * math.pi)
    frequencies = vehicle_frequencies(block(name))
    assert min(abs(frequencies - bounce)) / bounce < 5e-3
    # an empty car bounces faster: the same nests carry a fifth of the mass
    if name.endswith("empty"):
        assert 4.0 <= bounce <= 6.0


@pytest.mark.parametrize(
    ("name", "length"),
    [
        # the box of each file's [sources]: L over the coupler faces, W = 3.25 m, H = 3.0 m
        ("freight-286k-loaded", (5.67 + 19.58 + 5.67 + 6.67) * FOOT),
        ("freight-286k-empty", (5.67 + 19.58 + 5.67 + 6.67) * FOOT),
        ("freight-315k-loaded", (6 + 35.67 + 6 + 7.5) * FOOT),
    ],
)
def test_assumed_body_inertias_are_the_stated_box(name: str, length: float) -> None:
    # I_pitch = m (L^2 + H^2) / 12 and I_roll = m (W^2 + H^2) / 12 of the box the file states;
    # the file writes them to 4 significant digits: 5e-4.
    vehicle = load_vehicle(name)
    assert isinstance(vehicle, CarOnTrucks)
    m = vehicle.body_mass
    assert vehicle.body_pitch_inertia == pytest.approx(m * (length**2 + 3.0**2) / 12, rel=5e-4)
    assert vehicle.body_roll_inertia == pytest.approx(m * (3.25**2 + 3.0**2) / 12, rel=5e-4)


@pytest.mark.parametrize(("name", "wheels"), [("loco-6axle", 12), ("loco-4axle", 8)])
def test_locomotive_springs_keep_the_source_static_deflections(name: str, wheels: int) -> None:
    # The source locomotive (Zhai 2020: body 72,452 kg, bogies 15,293 kg on 12 wheels;
    # secondary 2.679e6 N/m per side, primary 9.615e6 N/m per wheel) sags by
    # body g / 4 / k_s and (body + 2 frames) g / 12 / k_p; the presets scale the springs with
    # the weight they carry so that these stay. The files round the springs to 5 digits: 1e-4.
    source_secondary = 72_452 * STANDARD_GRAVITY / 4 / 2.679e6
    source_primary = (72_452 + 2 * 15_293) * STANDARD_GRAVITY / 12 / 9.615e6
    rows = block(name).springs
    secondary = [row.static / row.stiffness for row in rows if row.label.endswith("secondary")]
    primary = [row.static / row.stiffness for row in rows if row.label.endswith("primary")]
    assert len(secondary) == 4 and len(primary) == wheels
    assert secondary == pytest.approx([source_secondary] * 4, rel=1e-4)
    assert primary == pytest.approx([source_primary] * wheels, rel=1e-4)
    # so the body rides on its secondary springs at about the source's 1.2 to 2.2 Hz
    # (bounce, pitch, roll); the lowest must be a body mode of 1 to 2.5 Hz
    frequencies = vehicle_frequencies(block(name))
    assert 1.0 <= frequencies[0] <= 2.5
    vehicle = load_vehicle(name)
    assert isinstance(vehicle, CarOnTrucks) and isinstance(vehicle.trucks[0], Bogie)


@pytest.mark.parametrize("number", [1, 2])
def test_the_consist_of_a_thesis_trains_cars_is_that_train(number: int) -> None:
    # The thesis cars' coupling lengths were chosen to give Table 4.2's gaps back (97.00 +
    # 41.25, 2 x 41.25, 41.25 + 77.25 in); sums of inch values: 1e-12.
    train = load_train(f"uppal1990-test-train-{number}")
    cars = [p.name for p in vehicle_presets() if p.name.startswith(f"uppal1990-train{number}-")]
    order = ["locomotive", "hopper", "hopper", "caboose"]
    by_vehicle = {load_vehicle(name).name: name for name in cars}
    names = [by_vehicle[vehicle.name] for vehicle in train.vehicles]
    assert [name.rsplit("-", 1)[1] for name in names] == order
    built = consist_train(" + ".join(names))
    assert built.vehicles == train.vehicles
    assert built.gaps == pytest.approx(train.gaps, rel=1e-12)
    assert built.gaps == pytest.approx([138.25 * INCH, 82.50 * INCH, 118.50 * INCH], rel=1e-12)


def test_thesis_car_presets_carry_the_thesis_gravity() -> None:
    # The thesis's masses were derived from scale weights with g = 386.4 in/s^2.
    preset = vehicle_preset("uppal1990-train2-cn5608-locomotive")
    assert to_si("g", preset.gravity, "acceleration") == pytest.approx(386.4 * INCH)
