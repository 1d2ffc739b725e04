"""Vehicles as components that declare their degrees of freedom.

A :class:`VehicleBlock` is what a vehicle gives the coupled system: the labels of its degrees
of freedom, its constant mass, damping and stiffness matrices, and one :class:`WheelRow` per
wheel saying which of its degrees of freedom touches the rail (the wheel's own, unsprung
mass), where in the train the wheel is and what it weighs.

The thesis's rigid car (Section 4.2) becomes a body with ``(bounce, pitch, roll)`` and one
degree of freedom per wheel: the wheel's vertical displacement ``z_w`` carrying its unsprung
mass ``M_u``, joined to the body's lever point ``a_iᵀ y`` by the suspension spring ``k_i``
and damper ``c_i``. Each wheel presses on the rail through a contact spring (see
:mod:`railbridge.assembly.coupled`), so the wheel's mass belongs to the vehicle and never
enters the structure's mass matrix. A wheel with neither spring nor unsprung mass is a moving
force: it has no degree of freedom and gives the structure its weight only.

Displacements are measured from static equilibrium on rigid, level track, so gravity does not
appear inside a vehicle; each wheel's static load ``(M_s + M_u) g`` acts on the structure.

The vehicles of :mod:`railbridge.model.rolling_stock` are built by one assembler
(:class:`_Assembler`): each names its degrees of freedom with their masses, and joins points
of its bodies by springs and dampers (``k a aᵀ`` with ``a`` the lever row of the upper point
minus that of the lower one). Their static state on rigid track (every wheel held, gravity
on every mass) gives each wheel's static load and each spring's static force, which the
friction wedges' normal forces start from (:class:`WedgeRow`). A builder per vehicle type is
found in :data:`BUILDERS`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from railbridge.errors import InputError
from railbridge.model.rolling_stock import (
    FREIGHT_WHEEL_RADIUS,
    Bogie,
    CarOnTrucks,
    FrictionWedges,
    MovingForce,
    MovingOscillator,
    Suspension,
    ThreePieceTruck,
)
from railbridge.model.train import RollingStock, Train
from railbridge.model.vehicle import VEHICLE_DOFS, Vehicle

Array = NDArray[np.float64]


@dataclass(frozen=True)
class WheelRow:
    """One wheel of a vehicle block.

    Attributes
    ----------
    contact_dof:
        The block-local degree of freedom of the wheel's unsprung mass, ``-1`` for a moving
        force (a wheel without spring or mass).
    rail:
        1 or 2.
    distance:
        Distance behind the train's first axle (m): the wheel is at ``x = V t - distance``.
    static_load:
        ``(M_s + M_u) g`` (N): the wheel's load on rigid track at rest.
    unsprung_mass:
        ``M_u`` (kg).
    vehicle, axle:
        Vehicle index in the train and axle index in the vehicle (front first).
    radius:
        The wheel's rolling radius (m), for its Hertz contact.
    """

    contact_dof: int
    rail: int
    distance: float
    static_load: float
    unsprung_mass: float
    vehicle: int
    axle: int
    radius: float = FREIGHT_WHEEL_RADIUS


@dataclass(frozen=True)
class WedgeRow:
    """The friction wedges of one side of a three-piece truck, as a force element between
    the body (bolster) and a side frame (:class:`~railbridge.model.rolling_stock.FrictionWedges`).

    Attributes
    ----------
    label:
        E.g. ``"vehicle3/truck1/side2/wedges"``.
    dofs, lever:
        The stroke ``s = Σ lever_k q[dofs_k]`` (block-local), compression positive.
    control_force:
        ``F_w0``, the control springs' static force (N).
    control_stiffness:
        ``k_w`` (N/m); 0 for constant control (the force stays ``F_w0``).
    compression_ratio, extension_ratio:
        ``F_c / F_w`` and ``F_e / F_w``.
    stick_stiffness:
        ``k_s`` of the stick phase (N/m).
    """

    label: str
    dofs: tuple[int, ...]
    lever: tuple[float, ...]
    control_force: float
    control_stiffness: float
    compression_ratio: float
    extension_ratio: float
    stick_stiffness: float


@dataclass(frozen=True)
class VehicleBlock:
    """One vehicle's degrees of freedom, constant matrices and wheels (see the module)."""

    name: str
    labels: tuple[str, ...]
    mass: Array
    damping: Array
    stiffness: Array
    wheels: tuple[WheelRow, ...]
    wedges: tuple[WedgeRow, ...] = ()
    springs: tuple[SpringRow, ...] = field(default=(), compare=False)
    """The suspension's springs and dampers with their static forces, for the strokes and
    forces reported after a run (the thesis's car: none listed)."""

    @property
    def size(self) -> int:
        """The number of the vehicle's degrees of freedom."""
        return len(self.labels)


@dataclass(frozen=True)
class SpringRow:
    """One spring and damper of a vehicle's suspension: ``s = Σ lever_k q[dofs_k]`` is its
    stroke (compression positive), ``F = static + k s + c ṡ`` its force."""

    label: str
    dofs: tuple[int, ...]
    lever: tuple[float, ...]
    stiffness: float
    damping: float
    static: float


def is_moving_force(vehicle: Vehicle) -> bool:
    """A vehicle whose wheels have neither spring nor unsprung mass only applies forces."""
    return vehicle.wheel_stiffness == 0.0 and vehicle.unsprung_mass_per_wheel == 0.0


def rigid_car(
    vehicle: Vehicle, index: int, first_axle_distance: float, gravity: float
) -> VehicleBlock:
    """The block of the thesis's rigid car, with one degree of freedom per wheel.

    Suspension of wheel ``i`` (lever vector ``a_i = [1, ℓ_i, ±d_c]``, Eq. 4.12): the energy
    ``½ k_i (a_iᵀ y - z_i)²`` gives ``k_i a_i a_iᵀ`` on the body, ``-k_i a_i`` between body
    and wheel and ``k_i`` on the wheel; the damper gives the same pattern with ``c_i``.
    """
    prefix = f"vehicle{index + 1}"
    wheels: list[WheelRow] = []
    levers: list[list[float]] = []
    labels = [f"{prefix}/{name}" for name in VEHICLE_DOFS]
    force_only = is_moving_force(vehicle)
    front = vehicle.axle_offsets[0]
    for axle, offset in enumerate(vehicle.axle_offsets):
        for rail, side in ((1, 1.0), (2, -1.0)):
            dof = -1
            if not force_only:
                dof = len(labels)
                labels.append(f"{prefix}/axle{axle + 1}/rail{rail}/wheel")
            levers.append([1.0, offset, side * vehicle.contact_half_gauge])
            wheels.append(
                WheelRow(
                    contact_dof=dof,
                    rail=rail,
                    distance=first_axle_distance + front - offset,
                    static_load=vehicle.static_wheel_load_mass * gravity,
                    unsprung_mass=vehicle.unsprung_mass_per_wheel,
                    vehicle=index,
                    axle=axle,
                )
            )
    size = len(labels)
    mass = np.zeros((size, size))
    stiffness = np.zeros((size, size))
    damping = np.zeros((size, size))
    mass[:3, :3] = np.diag([vehicle.body_mass, vehicle.pitch_inertia, vehicle.roll_inertia])
    if force_only:
        # A force train's body is not coupled to anything: hold it still.
        stiffness[:3, :3] = np.eye(3)
    for lever, wheel in zip(levers, wheels, strict=True):
        if wheel.contact_dof < 0:
            continue
        a = np.zeros(size)
        a[:3] = lever
        a[wheel.contact_dof] = -1.0
        stiffness += vehicle.wheel_stiffness * np.outer(a, a)
        damping += vehicle.wheel_damping * np.outer(a, a)
        mass[wheel.contact_dof, wheel.contact_dof] = vehicle.unsprung_mass_per_wheel
    return VehicleBlock(
        name=vehicle.name,
        labels=tuple(labels),
        mass=mass,
        damping=damping,
        stiffness=stiffness,
        wheels=tuple(wheels),
    )


Point = dict[int, float]


class _Assembler:
    """Degrees of freedom with diagonal masses, springs between points, wheels and wedges
    (see the module docstring)."""

    def __init__(self, prefix: str, index: int, distance: float, gravity: float) -> None:
        self.prefix = prefix
        self.index = index
        self.distance = distance
        self.gravity = gravity
        self.labels: list[str] = []
        self.masses: list[float] = []
        self.weights: list[float] = []
        self.springs: list[tuple[str, Point, Suspension]] = []
        self.wheels: list[tuple[int, int, float, float, int, float]] = []
        self.wedges: list[tuple[str, Point, FrictionWedges, float]] = []

    def dof(self, name: str, mass: float, translation: bool) -> int:
        """A new degree of freedom; ``translation``: gravity pulls its mass."""
        self.labels.append(f"{self.prefix}/{name}")
        self.masses.append(mass)
        self.weights.append(mass * self.gravity if translation else 0.0)
        return len(self.labels) - 1

    def body(self, name: str, mass: float, pitch: float, roll: float | None) -> tuple[int, ...]:
        """Bounce, pitch and (unless ``roll`` is None) roll of a rigid body."""
        dofs = [self.dof(f"{name}bounce", mass, True), self.dof(f"{name}pitch", pitch, False)]
        if roll is not None:
            dofs.append(self.dof(f"{name}roll", roll, False))
        return tuple(dofs)

    @staticmethod
    def point(dofs: tuple[int, ...], x: float, y: float) -> Point:
        """The vertical displacement at ``(x, y)`` of a body with ``dofs`` (bounce, pitch,
        roll): ``z + x θ + y φ`` (pitch front-down, roll rail-1-down, y toward rail 1)."""
        point = {dofs[0]: 1.0, dofs[1]: x}
        if len(dofs) > 2:
            point[dofs[2]] = y
        return point

    def spring(self, label: str, upper: Point, lower: Point, suspension: Suspension) -> Point:
        """A spring and damper compressed when ``upper`` moves down relative to ``lower``."""
        lever = dict(upper)
        for dof, value in lower.items():
            lever[dof] = lever.get(dof, 0.0) - value
        self.springs.append((label, lever, suspension))
        return lever

    def wheel(self, axle: int, rail: int, offset: float, mass: float, radius: float) -> int:
        """A wheel's degree of freedom (mass ``mass``) at axle ``axle`` on ``rail``."""
        dof = self.dof(f"axle{axle + 1}/rail{rail}/wheel", mass, True)
        self.wheels.append((dof, rail, offset, mass, axle, radius))
        return dof

    def block(self, name: str, front: float) -> VehicleBlock:
        """The vehicle block, its static state solved on rigid track."""
        size = len(self.labels)
        mass = np.diag(np.asarray(self.masses, dtype=float))
        stiffness = np.zeros((size, size))
        damping = np.zeros((size, size))
        levers = []
        for _, lever, suspension in self.springs:
            a = np.zeros(size)
            for dof, value in lever.items():
                a[dof] += value
            levers.append(a)
            stiffness += suspension.stiffness * np.outer(a, a)
            damping += suspension.damping * np.outer(a, a)
        # static state with every wheel held on rigid track
        held = np.array([w[0] for w in self.wheels], dtype=int)
        free = np.setdiff1d(np.arange(size), held)
        load = np.asarray(self.weights, dtype=float)
        q = np.zeros(size)
        block = stiffness[np.ix_(free, free)]
        if np.linalg.matrix_rank(block) < free.size:
            raise InputError(
                f"vehicles[{self.index}]", name, "a suspension that holds every body up"
            )
        q[free] = np.linalg.solve(block, load[free])
        reactions = load - stiffness @ q
        springs = []
        for (label, lever, suspension), a in zip(self.springs, levers, strict=True):
            stroke = float(a @ q)
            if stroke > suspension.travel:
                raise InputError(
                    f"vehicles[{self.index}].{label}.travel",
                    suspension.travel,
                    f"more than the static compression ({stroke:.4g} m) under the vehicle's "
                    "weight: this suspension cannot carry it",
                )
            dofs = tuple(lever)
            springs.append(
                SpringRow(
                    label=f"{self.prefix}/{label}",
                    dofs=dofs,
                    lever=tuple(lever[d] for d in dofs),
                    stiffness=suspension.stiffness,
                    damping=suspension.damping,
                    static=suspension.stiffness * stroke,
                )
            )
        wheels = []
        for dof, rail, offset, wheel_mass, axle, radius in self.wheels:
            load_on_rail = float(reactions[dof])
            if not load_on_rail > 0.0:
                raise InputError(
                    f"vehicles[{self.index}]",
                    name,
                    f"a vehicle whose every wheel carries weight (axle {axle + 1} rail {rail} "
                    f"would carry {load_on_rail:.4g} N)",
                )
            wheels.append(
                WheelRow(
                    contact_dof=dof,
                    rail=rail,
                    distance=self.distance + front - offset,
                    static_load=load_on_rail,
                    unsprung_mass=wheel_mass,
                    vehicle=self.index,
                    axle=axle,
                    radius=radius,
                )
            )
        wedges = []
        for label, lever, wedge, nest in self.wedges:
            a = np.zeros(size)
            for dof, value in lever.items():
                a[dof] += value
            stroke = float(a @ q)
            stick = wedge.stick_stiffness or 20.0 * nest
            dofs = tuple(lever)
            wedges.append(
                WedgeRow(
                    label=f"{self.prefix}/{label}",
                    dofs=dofs,
                    lever=tuple(lever[d] for d in dofs),
                    control_force=wedge.spring_stiffness * stroke,
                    control_stiffness=(
                        wedge.spring_stiffness if wedge.control == "variable" else 0.0
                    ),
                    compression_ratio=wedge.compression_ratio,
                    extension_ratio=wedge.extension_ratio,
                    stick_stiffness=stick,
                )
            )
        return VehicleBlock(
            name=name,
            labels=tuple(self.labels),
            mass=mass,
            damping=damping,
            stiffness=stiffness,
            wheels=tuple(wheels),
            wedges=tuple(wedges),
            springs=tuple(springs),
        )


def _bogie(
    assembler: _Assembler, truck: Bogie, number: int, centre: float, body: tuple[int, ...],
    half_gauge: float, first_axle: int,
) -> None:  # fmt: skip
    """A bogie's frame, wheels, primary springs per wheel and secondary springs per side."""
    name = f"truck{number}/"
    frame = assembler.body(
        name, truck.frame_mass, truck.frame_pitch_inertia, truck.frame_roll_inertia
    )
    d = truck.secondary_half_spacing
    for side, y in ((1, d), (2, -d)):
        assembler.spring(
            f"truck{number}/side{side}/secondary",
            assembler.point(body, centre, y),
            assembler.point(frame, 0.0, y),
            truck.secondary,
        )
    for axle, offset in enumerate(truck.axle_offsets):
        for rail, y in ((1, half_gauge), (2, -half_gauge)):
            wheel = assembler.wheel(
                first_axle + axle, rail, centre + offset, 0.5 * truck.wheelset_mass,
                truck.wheel_radius,
            )  # fmt: skip
            assembler.spring(
                f"truck{number}/axle{first_axle + axle + 1}/rail{rail}/primary",
                assembler.point(frame, offset, y),
                {wheel: 1.0},
                truck.primary,
            )


def _three_piece(
    assembler: _Assembler, truck: ThreePieceTruck, number: int, centre: float,
    body: tuple[int, ...], half_gauge: float, first_axle: int,
) -> None:  # fmt: skip
    """Two side frames on adapters, the spring nest and friction wedges of each side.

    A side frame sits over its rail, so its wheels are the rail's (``half_gauge`` is not
    needed: the side frame's own lateral position carries no roll)."""
    del half_gauge
    d = truck.nest_half_spacing
    for side, (rail, y) in enumerate(((1, d), (2, -d)), start=1):
        frame = assembler.body(
            f"truck{number}/sideframe{side}/",
            truck.side_frame_mass,
            truck.side_frame_pitch_inertia,
            None,
        )
        upper = assembler.point(body, centre, y)
        lower = assembler.point(frame, 0.0, 0.0)
        lever = assembler.spring(f"truck{number}/side{side}/nest", upper, lower, truck.spring_nest)
        if truck.wedges is not None:
            assembler.wedges.append(
                (f"truck{number}/side{side}/wedges", lever, truck.wedges,
                 truck.spring_nest.stiffness)
            )  # fmt: skip
        for axle, offset in enumerate(truck.axle_offsets):
            wheel = assembler.wheel(
                first_axle + axle, rail, centre + offset, 0.5 * truck.wheelset_mass,
                truck.wheel_radius,
            )  # fmt: skip
            assembler.spring(
                f"truck{number}/axle{first_axle + axle + 1}/rail{rail}/adapter",
                assembler.point(frame, offset, 0.0),
                {wheel: 1.0},
                truck.adapter,
            )


def car_on_trucks(
    vehicle: CarOnTrucks, index: int, first_axle_distance: float, gravity: float
) -> VehicleBlock:
    """A car body (bounce, pitch, roll; a three-piece truck's bolster added to it) on its
    trucks (see :mod:`railbridge.model.rolling_stock`)."""
    assembler = _Assembler(f"vehicle{index + 1}", index, first_axle_distance, gravity)
    bolsters = sum(
        truck.bolster_mass for truck in vehicle.trucks if isinstance(truck, ThreePieceTruck)
    )
    body = assembler.body(
        "body/", vehicle.body_mass + bolsters, vehicle.body_pitch_inertia, vehicle.body_roll_inertia
    )
    axle = 0
    for number, (centre, truck) in enumerate(
        zip(vehicle.truck_offsets, vehicle.trucks, strict=True), start=1
    ):
        build = _bogie if isinstance(truck, Bogie) else _three_piece
        build(assembler, truck, number, centre, body, vehicle.contact_half_gauge, axle)  # type: ignore[arg-type]
        axle += len(truck.axle_offsets)
    return assembler.block(vehicle.name, vehicle.axle_offsets[0])


def moving_oscillator(
    vehicle: MovingOscillator, index: int, first_axle_distance: float, gravity: float
) -> VehicleBlock:
    """A sprung mass (bounce) on half the spring and damper per wheel, over two wheels of
    half the unsprung mass each; without a sprung mass, a moving mass."""
    assembler = _Assembler(f"vehicle{index + 1}", index, first_axle_distance, gravity)
    body = assembler.dof("bounce", vehicle.sprung_mass, True) if vehicle.sprung_mass else -1
    half = Suspension(0.5 * vehicle.stiffness, 0.5 * vehicle.damping) if body >= 0 else None
    for rail in (1, 2):
        wheel = assembler.wheel(0, rail, 0.0, 0.5 * vehicle.unsprung_mass, FREIGHT_WHEEL_RADIUS)
        if half is not None:
            assembler.spring(f"rail{rail}/spring", {body: 1.0}, {wheel: 1.0}, half)
    return assembler.block(vehicle.name, 0.0)


def moving_force(
    vehicle: MovingForce, index: int, first_axle_distance: float, gravity: float
) -> VehicleBlock:
    """Axles of constant force, half on each rail: no degree of freedom."""
    del gravity
    front = vehicle.axle_offsets[0]
    wheels = tuple(
        WheelRow(
            contact_dof=-1,
            rail=rail,
            distance=first_axle_distance + front - offset,
            static_load=0.5 * load,
            unsprung_mass=0.0,
            vehicle=index,
            axle=axle,
        )
        for axle, (offset, load) in enumerate(
            zip(vehicle.axle_offsets, vehicle.axle_loads, strict=True)
        )
        for rail in (1, 2)
    )
    empty = np.zeros((0, 0))
    return VehicleBlock(vehicle.name, (), empty, empty, empty, wheels)


Builder = Callable[[RollingStock, int, float, float], VehicleBlock]

#: The block builder of each vehicle type.
BUILDERS: dict[type, Builder] = {
    Vehicle: rigid_car,  # type: ignore[dict-item]
    CarOnTrucks: car_on_trucks,  # type: ignore[dict-item]
    MovingOscillator: moving_oscillator,  # type: ignore[dict-item]
    MovingForce: moving_force,  # type: ignore[dict-item]
}


def vehicle_blocks(train: Train, gravity: float) -> tuple[VehicleBlock, ...]:
    """Every vehicle of ``train`` as a block, front first."""
    distances = train.first_axle_distances()
    blocks = []
    for index, vehicle in enumerate(train.vehicles):
        try:
            block = BUILDERS[type(vehicle)](vehicle, index, float(distances[index]), gravity)
        except InputError as error:
            if error.field.startswith("vehicles["):
                raise error.within("train") from None
            raise error.within(f"train.vehicles[{index}]") from None
        blocks.append(block)
    return tuple(blocks)


def vehicle_frequencies(block: VehicleBlock) -> Array:
    """The natural frequencies (Hz) of a vehicle on rigid track (every wheel held), lowest
    first: ``K_ff φ = ω² M_ff φ`` over its other degrees of freedom."""
    held = {row.contact_dof for row in block.wheels}
    free = np.array([i for i in range(block.size) if i not in held], dtype=int)
    values = np.asarray(
        scipy.linalg.eigh(
            block.stiffness[np.ix_(free, free)], block.mass[np.ix_(free, free)], eigvals_only=True
        ),
        dtype=float,
    )
    return np.asarray(np.sqrt(np.maximum(values, 0.0)) / (2.0 * math.pi), dtype=float)
