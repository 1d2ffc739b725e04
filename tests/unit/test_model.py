"""Model construction, train geometry and input validation."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from railbridge.assembly.wheels import wheel_table
from railbridge.errors import InputError
from railbridge.model import Scenario, Span, Train, Vehicle, series_stiffness
from railbridge.model.loads import moving_forces, sprung_mass
from railbridge.model.train import MAX_VEHICLES

INCH = 0.0254


def test_series_springs_eq_4_1() -> None:
    # k = 1 / (1/kp + 1/ks): two equal springs in series halve the stiffness.
    assert series_stiffness(2000.0, 2000.0) == pytest.approx(1000.0)
    assert series_stiffness(1.0, 3.0) == pytest.approx(0.75)


def test_four_axle_layout(train2: Train) -> None:
    loco = train2.vehicles[0]
    # Section 4.2.2: outer axles at lt + lw = 258 in, inner at lt - lw = 150 in.
    np.testing.assert_allclose(np.array(loco.axle_offsets) / INCH, [258, 150, -150, -258])
    assert loco.wheelbase / INCH == pytest.approx(516.0)


def test_axle_distances_eq_4_29_4_30(train2: Train) -> None:
    # Eq. 4.29-4.30 with Table 4.2 (card values): the first axle of car r is behind the train's
    # first axle by the sum of the wheelbases 2(lt + lw) and gaps lv ahead of it.
    firsts = train2.first_axle_distances() / INCH
    np.testing.assert_allclose(
        firsts,
        [
            0.0,
            516 + 138.25,
            516 + 138.25 + 448.5 + 82.5,
            516 + 138.25 + 448.5 + 82.5 + 448.5 + 118.5,
        ],
    )
    wheels = wheel_table(train2)
    assert wheels.count == 32
    # Wheels come in pairs on one axle, rail 1 first (odd wheels of the listing).
    np.testing.assert_array_equal(wheels.rail[:4], [1, 2, 1, 2])
    np.testing.assert_allclose(wheels.distance[:8] / INCH, [0, 0, 108, 108, 408, 408, 516, 516])


def test_static_wheel_loads_match_scale_weights(train2: Train) -> None:
    # Table 3.1: locomotive CN 5608 weighed 252,760 lb. 8 (Ms + Mu) g with the card's 70.72:
    # 8 * 81.77 * 386.4 = 252,765 lb, within the 0.01 lb-s^2/in rounding of the masses (0.01 %).
    wheels = wheel_table(train2)
    g = 386.4 * INCH
    loco_lb = wheels.static_loads(g)[wheels.vehicle == 0].sum() / 4.4482216152605
    assert loco_lb == pytest.approx(252_760, rel=1e-4)


def test_leading_vehicles(train2: Train) -> None:
    two = train2.leading(2)
    assert len(two.vehicles) == 2 and len(two.gaps) == 1
    with pytest.raises(InputError, match="vehicles"):
        train2.leading(5)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("body_mass", -1.0),
        ("wheel_stiffness", -1.0),
        ("unsprung_mass_per_wheel", float("nan")),
        ("wheel_damping", -3.0),
    ],
)
def test_bad_vehicle_values_name_the_field(train2: Train, field: str, value: float) -> None:
    with pytest.raises(InputError) as raised:
        replace(train2.vehicles[0], **{field: value})
    assert raised.value.field == field
    assert "\n" not in str(raised.value)


def test_axles_must_run_front_to_rear() -> None:
    with pytest.raises(InputError, match="axle_offsets"):
        Vehicle(
            name="x",
            body_mass=1,
            pitch_inertia=1,
            roll_inertia=1,
            axle_offsets=(1, 2),
            contact_half_gauge=1,
            wheel_stiffness=1,
            sprung_mass_per_wheel=1,
            unsprung_mass_per_wheel=1,
        )


def test_speed_is_bounded(open_deck: Span, train2: Train) -> None:
    # MAX_SPEED = 160 m/s, just above the wheeled-train record of 574.8 km/h (159.7 m/s).
    Scenario(span=open_deck, train=train2, speed=159.7)
    with pytest.raises(InputError) as raised:
        Scenario(span=open_deck, train=train2, speed=5000 * 0.44704)  # "5000 mph"
    assert raised.value.field == "speed" and "160 m/s" in str(raised.value)


def test_body_mass_must_be_carried_by_its_wheels(train2: Train) -> None:
    loco = train2.vehicles[0]
    carried = loco.wheel_count * loco.sprung_mass_per_wheel
    # The thesis's locomotive: 654.14 / (8 x 70.72) = 1.16, inside 0.5-2.
    assert 0.5 < loco.body_mass / carried < 2.0
    for factor in (0.5, 2.0):
        replace(loco, body_mass=factor * carried)
    for factor in (0.49, 2.01, 1e-5):  # 1e-5: a 1 lb body on 34,000 lb wheels
        with pytest.raises(InputError) as raised:
            replace(loco, body_mass=factor * carried)
        assert raised.value.field == "body_mass" and "0.5 to 2 times" in str(raised.value)
    # Without springs and dampers nothing couples the body: a moving force's 1 kg body is fine.
    replace(loco, body_mass=1.0, wheel_stiffness=0.0, wheel_damping=0.0)


def test_load_models_still_build() -> None:
    # The verification cases' load models: moving forces (1 kg bodies, no springs) and a
    # sprung mass whose two half-wheels carry exactly its mass.
    forces = moving_forces([1e5, 1e5], [5.0], 9.81)
    assert len(forces.vehicles) == 2
    oscillator = sprung_mass(2e4, 3e6, 1e4).vehicles[0]
    assert oscillator.body_mass == oscillator.wheel_count * oscillator.sprung_mass_per_wheel


def test_train_size_is_bounded(train2: Train) -> None:
    car = train2.vehicles[1]
    Train(name="longest", vehicles=(car,) * MAX_VEHICLES, gaps=(1.0,) * (MAX_VEHICLES - 1))
    with pytest.raises(InputError, match="1 to 1000 vehicles"):
        Train(name="x", vehicles=(car,) * (MAX_VEHICLES + 1), gaps=(1.0,) * MAX_VEHICLES)


def test_the_thesis_span_model_takes_rigid_cars_only() -> None:
    """A car on trucks in a thesis scenario is refused in one line naming the train: the
    thesis's span model (Chapter 4) has rigid cars only; cars on trucks run in crossings."""
    from railbridge.presets import load_span
    from railbridge.presets.vehicles import consist_train

    train = consist_train("freight-286k-loaded")
    with pytest.raises(InputError, match=r"^train: .*rigid cars"):
        Scenario(span=load_span("uppal1990-open-deck-s2"), train=train, speed=10.0)
