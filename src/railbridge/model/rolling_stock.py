"""Vehicles beyond the thesis's rigid car: moving forces and oscillators, cars on trucks.

Every vehicle here is a frozen description in SI units (kg, kg m², m, N/m, N s/m, N, rad);
:mod:`railbridge.assembly.vehicles` turns each into the degrees of freedom and matrices it
gives the coupled system. A train may mix them with the thesis's
:class:`~railbridge.model.vehicle.Vehicle`.

Sign conventions are the thesis's (Section 4.2): vertical displacements positive downward,
pitch positive when the front goes down, roll positive when the rail-1 side goes down;
longitudinal positions positive toward the front, lateral positions positive toward rail 1.

* :class:`MovingForce`: axles of constant force, no dynamics (Frýba's moving force).
* :class:`MovingOscillator`: one axle, a sprung mass on a spring and damper over an unsprung
  mass (the classic moving oscillator; with no spring, a moving mass).
* :class:`CarOnTrucks`: a car body (bounce, pitch, roll) on trucks, each either a
  :class:`Bogie` (a rigid frame with bounce, pitch and roll, on primary springs and dampers
  per wheel, under secondary springs and dampers per side: locomotives and passenger cars)
  or a :class:`ThreePieceTruck` (two side frames with bounce and pitch each, carrying the
  wheelsets through stiff adapters, and a bolster on a spring nest per side with
  :class:`FrictionWedges`: North American freight cars).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

from railbridge.errors import InputError
from railbridge.model._checks import finite, non_negative, positive

if TYPE_CHECKING:
    from railbridge.model.vehicle import Vehicle

#: Half the width of AAR Plate C (10 ft 8 in, 3.25 m), the widest car the North American
#: clearance diagrams allow: no suspension sits further from the track centre (m).
MAX_HALF_WIDTH = 1.626
#: Range of ``d_c``, half the distance between the contact points of a wheelset (m): metre
#: gauge (1000 mm, contact points about 1.06 m apart) to broad gauge (1676 mm, about 1.74 m).
CONTACT_HALF_GAUGE_RANGE = (0.5, 0.9)
#: Nominal half distance between the wheel–rail contact points of standard gauge (1435 mm
#: track, contact points 1.5 m apart; the thesis's cars use 30 in).
STANDARD_CONTACT_HALF_GAUGE = 0.75
#: Radius of a 36 in freight wheel (m).
FREIGHT_WHEEL_RADIUS = 0.4572


def _check_gauge(value: float) -> float:
    d = positive("contact_half_gauge", value)
    low, high = CONTACT_HALF_GAUGE_RANGE
    if not low <= d <= high:
        raise InputError(
            "contact_half_gauge",
            value,
            f"half the contact-point distance of a wheelset, {low:g} to {high:g} m "
            "(standard gauge: 0.75 m)",
        )
    return d


def _check_axles(offsets: tuple[float, ...], field_name: str, diameter: float) -> tuple[float, ...]:
    """Axle positions listed front to rear, strictly decreasing and at least a wheel diameter
    apart (two wheels cannot overlap on one rail)."""
    values = tuple(offsets)
    if not values:
        raise InputError(field_name, values, "at least one axle")
    out = tuple(finite(f"{field_name}[{i}]", x) for i, x in enumerate(values))
    for i in range(1, len(out)):
        if not out[i - 1] - out[i] >= diameter:
            raise InputError(
                field_name,
                values,
                f"positions front to rear, each at least a wheel diameter ({diameter:.4g} m) "
                "behind the one ahead",
            )
    return out


def _check_truck_axles(truck: Bogie | ThreePieceTruck) -> None:
    """A truck's wheel radius, and its axles front to rear at least a wheel diameter apart
    (stored as floats)."""
    positive("wheel_radius", truck.wheel_radius)
    axles = _check_axles(truck.axle_offsets, "axle_offsets", 2.0 * truck.wheel_radius)
    object.__setattr__(truck, "axle_offsets", axles)


@dataclass(frozen=True)
class Suspension:
    """A vertical spring and viscous damper (N/m, N s/m).

    ``travel`` (m) is how far the spring can compress from its free length before it goes
    solid; ``inf`` when not given. A vehicle whose weight would compress a spring further is
    refused (it cannot carry its weight).
    """

    stiffness: float
    damping: float = 0.0
    travel: float = math.inf

    def __post_init__(self) -> None:
        positive("stiffness", self.stiffness)
        non_negative("damping", self.damping)
        if not (isinstance(self.travel, int | float) and self.travel > 0.0):
            raise InputError("travel", self.travel, "a spring travel above 0 m (or omit it)")


@dataclass(frozen=True)
class FrictionWedges:
    """The friction wedges of one side of a three-piece truck.

    Each wedge rides on a sloped face of the bolster and rubs on the vertical column of the
    side frame; a control spring under it pushes it up with the force ``F_w``. A free body
    of the wedge (mass neglected, no friction on the sloped face; the face at ``α`` from the
    column) gives the column's normal force and the friction force on the bolster

        compression (bolster moving down):  F_c = μ F_w / (tan α - μ),
        extension   (bolster moving up):    F_e = μ F_w / (tan α + μ),

    so the wedges damp more in compression, and lock when ``tan α ≤ μ``. With ``control =
    "variable"`` (e.g. Barber S-2 trucks) ``F_w`` follows the control springs, ``F_w = F_w0 +
    k_w s`` with ``s`` the stroke from static equilibrium and ``F_w0`` their static force;
    with ``"constant"`` (ride-control trucks) it is the static force ``F_w0`` throughout.

    The slider sticks until the force reaches its limit (a Jenkins element: a stiff spring
    ``stick_stiffness`` in series with a Coulomb slider), which makes the stick–slip loop of a
    wedge under a harmonic stroke a parallelogram of area ``(F_c + F_e)(2X - (F_c + F_e)/k_s)``.

    Attributes
    ----------
    friction_coefficient:
        ``μ`` on the column face, 0 to below 1.
    angle:
        ``α``, the bolster face from the column face (rad), with ``tan α > μ``.
    spring_stiffness:
        ``k_w``, the control springs of the side (N/m); part of the side's spring nest.
    control:
        ``"variable"`` or ``"constant"`` (see above).
    stick_stiffness:
        ``k_s`` of the stick phase (N/m); 0 takes 20 times the side's spring nest.
    """

    friction_coefficient: float
    angle: float
    spring_stiffness: float
    control: Literal["variable", "constant"] = "variable"
    stick_stiffness: float = 0.0

    def __post_init__(self) -> None:
        mu = finite("friction_coefficient", self.friction_coefficient)
        if not 0.0 <= mu < 1.0:
            raise InputError("friction_coefficient", self.friction_coefficient, "0 to below 1")
        angle = finite("angle", self.angle)
        if not 0.0 < angle < 0.5 * math.pi:
            raise InputError("angle", self.angle, "an angle between 0 and 90 degrees")
        if not math.tan(angle) > mu:
            raise InputError(
                "angle",
                self.angle,
                f"an angle whose tangent exceeds the friction coefficient {mu:g} (above "
                f"{math.degrees(math.atan(mu)):.4g} degrees), or the wedges lock",
            )
        positive("spring_stiffness", self.spring_stiffness)
        if self.control not in ("variable", "constant"):
            raise InputError("control", self.control, "'variable' or 'constant'")
        non_negative("stick_stiffness", self.stick_stiffness)

    @property
    def compression_ratio(self) -> float:
        """``F_c / F_w = μ / (tan α - μ)``."""
        mu = self.friction_coefficient
        return mu / (math.tan(self.angle) - mu)

    @property
    def extension_ratio(self) -> float:
        """``F_e / F_w = μ / (tan α + μ)``."""
        mu = self.friction_coefficient
        return mu / (math.tan(self.angle) + mu)


@dataclass(frozen=True)
class Bogie:
    """A truck with a rigid frame (bounce, pitch, roll): locomotives and passenger cars.

    Attributes
    ----------
    axle_offsets:
        Axle positions from the truck centre, front first (two or three axles, usually).
    frame_mass, frame_pitch_inertia, frame_roll_inertia:
        The frame with everything sprung on the primary suspension (traction motors hung
        from it count half here and half in the wheelset, by custom).
    wheelset_mass:
        A wheelset with its axle boxes; each of its two wheels carries half.
    primary:
        Spring and damper of one wheel (between the frame and the wheel).
    secondary:
        Spring and damper of one side (between the body and the frame at the truck centre).
    secondary_half_spacing:
        Lateral distance of each side's secondary suspension from the track centre.
    """

    axle_offsets: tuple[float, ...]
    frame_mass: float
    frame_pitch_inertia: float
    frame_roll_inertia: float
    wheelset_mass: float
    primary: Suspension
    secondary: Suspension
    secondary_half_spacing: float
    wheel_radius: float = FREIGHT_WHEEL_RADIUS

    def __post_init__(self) -> None:
        _check_truck_axles(self)
        positive("frame_mass", self.frame_mass)
        positive("frame_pitch_inertia", self.frame_pitch_inertia)
        positive("frame_roll_inertia", self.frame_roll_inertia)
        positive("wheelset_mass", self.wheelset_mass)
        _check_half_width("secondary_half_spacing", self.secondary_half_spacing)
        for name in ("primary", "secondary"):
            if not isinstance(getattr(self, name), Suspension):
                raise InputError(name, getattr(self, name), "a Suspension")

    @property
    def total_mass(self) -> float:
        """The truck's mass: frame and wheelsets."""
        return self.frame_mass + len(self.axle_offsets) * self.wheelset_mass


@dataclass(frozen=True)
class ThreePieceTruck:
    """A North American three-piece freight truck.

    Two side frames (bounce and pitch each) carry the wheelsets through adapters (stiff
    springs, per wheel); the bolster rests on a spring nest in each side frame, with
    :class:`FrictionWedges` beside the springs. The body sits on the bolster's centre plate
    and side bearings; both are taken as rigid vertically, so the bolster's mass is added to
    the car body's and the spring nests join the body (at the truck centre, at
    ``± nest_half_spacing``) to the side frames.

    Attributes
    ----------
    axle_offsets:
        Axle positions from the truck centre, front first (two axles).
    side_frame_mass, side_frame_pitch_inertia:
        One side frame.
    bolster_mass:
        The bolster (moves with the body; see above).
    wheelset_mass:
        A wheelset with its bearings and adapters; each wheel carries half.
    spring_nest:
        The vertical springs of one side, control springs included (and any viscous
        damping, usually none: the wedges damp).
    wedges:
        The friction wedges of one side, or ``None`` (an undamped nest).
    adapter:
        The stiff spring between a side frame and one wheel (bearing adapter and pad).
    nest_half_spacing:
        Lateral distance of each side's spring nest (side frame) from the track centre.
    """

    axle_offsets: tuple[float, ...]
    side_frame_mass: float
    side_frame_pitch_inertia: float
    bolster_mass: float
    wheelset_mass: float
    spring_nest: Suspension
    wedges: FrictionWedges | None
    adapter: Suspension
    nest_half_spacing: float
    wheel_radius: float = FREIGHT_WHEEL_RADIUS

    def __post_init__(self) -> None:
        _check_truck_axles(self)
        positive("side_frame_mass", self.side_frame_mass)
        positive("side_frame_pitch_inertia", self.side_frame_pitch_inertia)
        non_negative("bolster_mass", self.bolster_mass)
        positive("wheelset_mass", self.wheelset_mass)
        _check_half_width("nest_half_spacing", self.nest_half_spacing)
        if not isinstance(self.spring_nest, Suspension):
            raise InputError("spring_nest", self.spring_nest, "a Suspension")
        if not isinstance(self.adapter, Suspension):
            raise InputError("adapter", self.adapter, "a Suspension")
        if self.wedges is not None:
            if not isinstance(self.wedges, FrictionWedges):
                raise InputError("wedges", self.wedges, "FrictionWedges or none")
            if not self.wedges.spring_stiffness <= self.spring_nest.stiffness:
                raise InputError(
                    "wedges.spring_stiffness",
                    self.wedges.spring_stiffness,
                    f"at most the side's spring nest ({self.spring_nest.stiffness:.6g} N/m), "
                    "of which the control springs are a part",
                )

    @property
    def total_mass(self) -> float:
        """The truck's mass: two side frames, the bolster and the wheelsets."""
        return (
            2.0 * self.side_frame_mass
            + self.bolster_mass
            + len(self.axle_offsets) * self.wheelset_mass
        )


Truck = Bogie | ThreePieceTruck


def _check_half_width(name: str, value: float) -> float:
    d = positive(name, value)
    if d > MAX_HALF_WIDTH:
        raise InputError(
            name,
            value,
            f"a lateral distance up to {MAX_HALF_WIDTH} m from the track centre (half the "
            "width of AAR Plate C): a truck no wider than the gauge and clearances allow",
        )
    return d


class AxleLayout:
    """What a vehicle's axle positions (``axle_offsets``, front first) give: the counts of
    axles and wheels, and the wheelbase."""

    if TYPE_CHECKING:  # a field or a property of each vehicle

        @property
        def axle_offsets(self) -> tuple[float, ...]: ...

    @property
    def axle_count(self) -> int:
        """Number of axles."""
        return len(self.axle_offsets)

    @property
    def wheel_count(self) -> int:
        """Number of wheels (two per axle)."""
        return 2 * self.axle_count

    @property
    def wheelbase(self) -> float:
        """Distance from the front axle to the rear axle."""
        return self.axle_offsets[0] - self.axle_offsets[-1]


@dataclass(frozen=True)
class CarOnTrucks(AxleLayout):
    """A car body (bounce, pitch, roll) on two or more trucks.

    Attributes
    ----------
    name:
        A label.
    body_mass, body_pitch_inertia, body_roll_inertia:
        The body with its load, about its centre of mass.
    truck_offsets:
        Truck centres from the body's centre of mass, front first.
    trucks:
        One truck per centre (:class:`Bogie` or :class:`ThreePieceTruck`).
    contact_half_gauge:
        ``d_c``, half the distance between a wheelset's contact points.
    """

    name: str
    body_mass: float
    body_pitch_inertia: float
    body_roll_inertia: float
    truck_offsets: tuple[float, ...]
    trucks: tuple[Truck, ...]
    contact_half_gauge: float = STANDARD_CONTACT_HALF_GAUGE
    kind: str = field(default="car", compare=False)
    """What the vehicle is, for reports (``"freight car"``, ``"locomotive"``)."""

    def __post_init__(self) -> None:
        positive("body_mass", self.body_mass)
        positive("body_pitch_inertia", self.body_pitch_inertia)
        positive("body_roll_inertia", self.body_roll_inertia)
        _check_gauge(self.contact_half_gauge)
        trucks = tuple(self.trucks)
        offsets = tuple(self.truck_offsets)
        if not trucks:
            raise InputError("trucks", trucks, "at least one truck")
        for index, truck in enumerate(trucks):
            if not isinstance(truck, Bogie | ThreePieceTruck):
                raise InputError(f"trucks[{index}]", truck, "a Bogie or a ThreePieceTruck")
        if len(offsets) != len(trucks):
            raise InputError("truck_offsets", offsets, f"{len(trucks)} truck centres")
        for index in range(1, len(offsets)):
            if not offsets[index] < offsets[index - 1]:
                raise InputError("truck_offsets", offsets, "truck centres front to rear")
        object.__setattr__(self, "trucks", trucks)
        object.__setattr__(self, "truck_offsets", tuple(float(x) for x in offsets))
        diameter = 2.0 * max(truck.wheel_radius for truck in trucks)
        _check_axles(self.axle_offsets, "truck_offsets", diameter)
        if len(trucks) == 1 and len(trucks[0].axle_offsets) == 1:
            raise InputError("trucks", trucks, "trucks that hold the body up: two or more axles")

    @property
    def axle_offsets(self) -> tuple[float, ...]:
        """Every axle's position from the body's centre of mass, front first."""
        return tuple(
            centre + offset
            for centre, truck in zip(self.truck_offsets, self.trucks, strict=True)
            for offset in truck.axle_offsets
        )

    @property
    def total_mass(self) -> float:
        """The whole vehicle's mass."""
        return self.body_mass + sum(truck.total_mass for truck in self.trucks)


@dataclass(frozen=True)
class MovingForce(AxleLayout):
    """Axles of constant vertical force (N each, half on each rail), no dynamics."""

    name: str
    axle_loads: tuple[float, ...]
    axle_offsets: tuple[float, ...]

    def __post_init__(self) -> None:
        loads = tuple(positive(f"axle_loads[{i}]", x) for i, x in enumerate(self.axle_loads))
        offsets = _check_axles(self.axle_offsets, "axle_offsets", 0.0)
        if len(loads) != len(offsets):
            raise InputError("axle_loads", loads, f"{len(offsets)} loads, one per axle")
        object.__setattr__(self, "axle_loads", loads)
        object.__setattr__(self, "axle_offsets", offsets)


@dataclass(frozen=True)
class MovingOscillator(AxleLayout):
    """One axle: a sprung mass (bounce only) on a spring and damper per wheel, over the two
    wheels' unsprung masses. ``stiffness = 0`` with ``sprung_mass = 0`` is a moving mass.

    Attributes
    ----------
    sprung_mass:
        The mass on the springs (kg).
    unsprung_mass:
        The axle's mass below the springs (kg), half per wheel.
    stiffness, damping:
        The axle's spring and damper (both wheels together: half per wheel).
    """

    name: str
    sprung_mass: float
    unsprung_mass: float
    stiffness: float
    damping: float = 0.0
    contact_half_gauge: float = STANDARD_CONTACT_HALF_GAUGE

    def __post_init__(self) -> None:
        ms = non_negative("sprung_mass", self.sprung_mass)
        non_negative("unsprung_mass", self.unsprung_mass)
        k = non_negative("stiffness", self.stiffness)
        non_negative("damping", self.damping)
        _check_gauge(self.contact_half_gauge)
        if ms > 0.0 and k == 0.0:
            raise InputError(
                "stiffness", self.stiffness, "a spring above 0 N/m to carry the sprung mass"
            )
        if self.unsprung_mass == 0.0:
            raise InputError(
                "unsprung_mass",
                self.unsprung_mass,
                "an unsprung mass above 0 kg (a massless axle is a MovingForce)",
            )

    @property
    def axle_offsets(self) -> tuple[float, ...]:
        """One axle at the centre."""
        return (0.0,)


def rigid_car_of(car: CarOnTrucks) -> Vehicle:
    """The thesis's rigid car (Section 4.2, Eq. 4.1) nearest to ``car``: the same axles,
    weights and inertias, with each wheel's springs in series.

    Per wheel of a :class:`ThreePieceTruck`, the side's spring nest shared by the side
    frame's wheels in series with the adapter, and the side frame (which rides on the stiff
    adapters) added to the wheel's unsprung mass; of a :class:`Bogie`, the side's secondary
    suspension shared by its wheels in series with the primary, and the frame added to the
    body (the thesis's cars neglect it). Dampers in series are not a damper of one wheel:
    the rigid car gets the primary's (bogie) or none (three-piece; the wedges are friction).
    It lets a study ask what a truck changes against the thesis's vehicle model.
    """
    from railbridge.model.vehicle import Vehicle

    wheels = car.wheel_count
    body = car.body_mass
    unsprung = 0.0
    stiffness = 0.0
    damping = 0.0
    for truck in car.trucks:
        per_side = len(truck.axle_offsets)
        if isinstance(truck, ThreePieceTruck):
            body += truck.bolster_mass
            unsprung += 2.0 * truck.side_frame_mass + per_side * truck.wheelset_mass
            spring = 1.0 / (per_side / truck.spring_nest.stiffness + 1.0 / truck.adapter.stiffness)
        else:
            body += truck.frame_mass
            unsprung += per_side * truck.wheelset_mass
            spring = 1.0 / (per_side / truck.secondary.stiffness + 1.0 / truck.primary.stiffness)
            damping += 2.0 * per_side * truck.primary.damping / wheels
        stiffness += 2.0 * per_side * spring / wheels
    return Vehicle(
        name=f"{car.name} (rigid car)",
        body_mass=body,
        pitch_inertia=car.body_pitch_inertia,
        roll_inertia=car.body_roll_inertia,
        axle_offsets=car.axle_offsets,
        contact_half_gauge=car.contact_half_gauge,
        wheel_stiffness=stiffness,
        sprung_mass_per_wheel=body / wheels,
        unsprung_mass_per_wheel=unsprung / wheels,
        wheel_damping=damping,
    )
