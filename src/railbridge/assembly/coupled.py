"""The coupled structure–train system: one description that every solver consumes.

Degrees of freedom ``z = [u; q]``: the structure's (:mod:`railbridge.assembly.structure`),
then each vehicle's block (:mod:`railbridge.assembly.vehicles`), all named in one
:class:`~railbridge.assembly.dofs.DofMap`.

Each wheel with a degree of freedom ``z_w`` presses on the rail through a contact spring
``k_c`` (and dashpot ``c_c``). With ``N_i`` the weights of the rail under the wheel
(:meth:`~railbridge.assembly.structure.StructureSystem.weights`; zero off the structure,
where the wheel rides on rigid ground), the contact compression is
``δ_i = z_w - N_iᵀ u - r_i`` (``r_i`` a rail dip, downward positive) and the contact force
on the rail is

    F_i = P_i + k_c δ_i + c_c δ̇_i,       P_i = (M_s + M_u) g.

Moving ``u`` and ``z_w`` to the left, the wheel adds to the stiffness

    k_c [N_i N_iᵀ, -N_i e_wᵀ; -e_w N_iᵀ, e_w e_wᵀ]

and the same with ``c_c`` to the damping; the ``e_w e_wᵀ`` part is constant (a wheel is
always on a rail, the structure's or rigid ground) and is built here once, the rest changes
as the wheel moves and is added per step from tabulated ``N_i``
(:mod:`railbridge.solve.excitation`).
The structure's mass never changes: the wheels' masses are the vehicles'. A wheel without a
degree of freedom (a moving force) only loads the rail with ``P_i``.

The contact spring defaults to Hertz's law linearised at the static wheel load,
``k_c = (3/2) P^{1/3} / G`` from ``δ = G P^{2/3}`` with ``G = 4.57·10⁻⁸ R^{-0.149}``
m·N^{-2/3} for new conical treads of radius ``R`` (Jenkins et al., "The effect of track and
vehicle parameters on wheel/rail vertical dynamic forces", *Railway Engineering Journal* 3,
1974; Zhai, *Vehicle–Track Coupled Dynamics*, 2020, Eq. 2.68). With ``k_c → ∞`` the thesis's
rigid contact (Eq. 4.12) is recovered.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.sparse
from numpy.typing import NDArray

from railbridge.assembly.dofs import DofMap
from railbridge.assembly.laws import LINEAR, ElementLaws
from railbridge.assembly.structure import Sparse, StructureSystem, rail_shares
from railbridge.assembly.vehicles import SpringRow, VehicleBlock
from railbridge.errors import InputError
from railbridge.model.crossing import CONTACT_LAWS, ContactLaw
from railbridge.profiles.irregularity import Irregularity

Array = NDArray[np.float64]
IndexArray = NDArray[np.int_]

#: Radius of a 36 in freight wheel (m), the default for the Hertz contact stiffness.
FREIGHT_WHEEL_RADIUS = 0.4572


def hertz_coefficient(radius: float) -> float:
    """``G = 4.57·10⁻⁸ R^{-0.149}`` (m·N^{-2/3}) of a new conical tread of rolling radius
    ``radius`` (m) (Jenkins et al. 1974)."""
    return float(4.57e-8 * radius**-0.149)


def linearised_hertz_stiffness(static_load: Array, radius: float = FREIGHT_WHEEL_RADIUS) -> Array:
    """``dP/dδ = (3/2) P^{1/3} / G`` at the static load ``P`` (N/m)."""
    return np.asarray(1.5 * np.cbrt(static_load) / hertz_coefficient(radius), dtype=float)


@dataclass(frozen=True)
class Wheels:
    """The wheels of the train, one row each, in vehicle order (see :class:`WheelRow`).

    Attributes
    ----------
    dof:
        Global index of each wheel's degree of freedom, ``-1`` for a moving force.
    rail, distance, static_load, unsprung_mass, vehicle, axle:
        As in :class:`~railbridge.assembly.vehicles.WheelRow`.
    contact_stiffness, contact_damping:
        ``k_c`` and ``c_c`` of each wheel (0 for a moving force); under Hertz's law ``k_c``
        is its slope at the static load.
    shares:
        ``(wheels, 2)``: chord 1 and chord 2 shares of a load on the wheel's rail.
    law:
        The contact law of the wheels (:mod:`railbridge.assembly.laws` code).
    hertz:
        ``G`` of each wheel (m N^{-2/3}), from its radius.
    """

    dof: IndexArray
    rail: IndexArray
    distance: Array
    static_load: Array
    unsprung_mass: Array
    vehicle: IndexArray
    axle: IndexArray
    contact_stiffness: Array
    contact_damping: Array
    shares: Array
    law: int = LINEAR
    hertz: Array = field(default_factory=lambda: np.zeros(0))

    @property
    def count(self) -> int:
        """Number of wheels."""
        return int(self.dof.size)

    def positions(self, time: Array | float, speed: float) -> Array:
        """``x_i = V t - distance_i`` (rows: times)."""
        t = np.asarray(time, dtype=float)
        return np.asarray(speed * t[..., None] - self.distance, dtype=float)


@dataclass(frozen=True)
class Wedges:
    """The friction wedges of every vehicle as force elements (see
    :class:`~railbridge.assembly.vehicles.WedgeRow`), their strokes ``s = Σ lever q[dofs]``
    over global degrees of freedom (rows padded with index 0 and lever 0)."""

    labels: tuple[str, ...]
    dofs: IndexArray
    lever: Array
    control_force: Array
    control_stiffness: Array
    compression_ratio: Array
    extension_ratio: Array
    stick_stiffness: Array

    @property
    def count(self) -> int:
        """Number of wedge elements (two per three-piece truck)."""
        return len(self.labels)

    @classmethod
    def of(cls, vehicles: tuple[VehicleBlock, ...], offsets: list[int]) -> Wedges:
        """The wedges of ``vehicles`` whose blocks start at ``offsets``."""
        rows = [(o, w) for o, v in zip(offsets, vehicles, strict=True) for w in v.wedges]
        width = max((len(w.dofs) for _, w in rows), default=1)
        dofs = np.zeros((len(rows), width), dtype=int)
        lever = np.zeros((len(rows), width))
        for i, (offset, row) in enumerate(rows):
            dofs[i, : len(row.dofs)] = np.asarray(row.dofs) + offset
            lever[i, : len(row.lever)] = row.lever
        return cls(
            labels=tuple(w.label for _, w in rows),
            dofs=dofs,
            lever=lever,
            control_force=np.array([w.control_force for _, w in rows], dtype=float),
            control_stiffness=np.array([w.control_stiffness for _, w in rows], dtype=float),
            compression_ratio=np.array([w.compression_ratio for _, w in rows], dtype=float),
            extension_ratio=np.array([w.extension_ratio for _, w in rows], dtype=float),
            stick_stiffness=np.array([w.stick_stiffness for _, w in rows], dtype=float),
        )


@dataclass(frozen=True)
class CoupledSystem:
    """The constant part of the coupled system (see the module docstring).

    Attributes
    ----------
    dofs:
        Blocks ``chord1``, ``chord2``, ``caps`` (if any), then ``vehicle1`` ...
    structure:
        The assembled structure (its degrees of freedom come first).
    vehicles:
        The vehicle blocks.
    wheels:
        The wheel table.
    mass, damping, stiffness:
        Constant sparse matrices over all degrees of freedom.
    irregularity:
        What the wheels roll over (:mod:`railbridge.profiles.irregularity`): it enters each
        contact as ``δ_i = z_w - N_iᵀ u - r_i``, so the load gets ``q_i (e_w - N_i)`` with
        ``q_i = k_c r_i + c_c ṙ_i``, tabulated with the kinematics (under a nonlinear
        contact law ``r_i`` enters the law's compression instead).
    wedges:
        The friction wedges of the vehicles' three-piece trucks.
    springs:
        Every vehicle suspension spring over global degrees of freedom (label, dofs, lever,
        stiffness, damping, static force), for the strokes and forces derived after a run.
    """

    dofs: DofMap
    structure: StructureSystem
    vehicles: tuple[VehicleBlock, ...]
    wheels: Wheels
    mass: Sparse
    damping: Sparse
    stiffness: Sparse
    irregularity: Irregularity = field(default_factory=Irregularity)
    wedges: Wedges = field(default_factory=lambda: Wedges.of((), []))
    springs: tuple[SpringRow, ...] = ()

    @property
    def element_count(self) -> int:
        """The force elements of a nonlinear step: the wheels with a degree of freedom, then
        the wedges, then the supports' play (:class:`~railbridge.assembly.structure.Seats`)."""
        wheels = int(np.count_nonzero(self.wheels.dof >= 0))
        return wheels + self.wedges.count + self.structure.seats.count

    @property
    def memory_count(self) -> int:
        """What the elements carry from step to step: a slip per wedge, then the play taken
        up per support with play (:func:`railbridge.assembly.laws.evaluate`)."""
        return self.wedges.count + self.structure.seats.count

    def element_laws(self) -> ElementLaws:
        """The laws of the force elements (:mod:`railbridge.assembly.laws`), gathered once
        per system (the reference loop evaluates them every iteration)."""
        return self._laws

    @cached_property
    def _laws(self) -> ElementLaws:
        wheels, wedges = self.wheels, self.wedges
        on = wheels.dof >= 0
        return ElementLaws(
            law=wheels.law,
            stiffness=np.ascontiguousarray(wheels.contact_stiffness[on]),
            damping=np.ascontiguousarray(wheels.contact_damping[on]),
            hertz=np.ascontiguousarray(wheels.hertz[on]),
            static_load=np.ascontiguousarray(wheels.static_load[on]),
            control_force=wedges.control_force,
            control_stiffness=wedges.control_stiffness,
            compression_ratio=wedges.compression_ratio,
            extension_ratio=wedges.extension_ratio,
            stick_stiffness=wedges.stick_stiffness,
            seat_stiffness=np.ascontiguousarray(self.structure.seats.stiffness, dtype=float),
            seat_play=np.ascontiguousarray(self.structure.seats.play, dtype=float),
            seat_held=np.ascontiguousarray(self.structure.seats.held, dtype=np.bool_),
        )

    @property
    def nonlinear(self) -> bool:
        """Whether a step needs an iteration: a wheel with a degree of freedom on a contact
        that can separate, friction, or a support with play."""
        coupled = bool(np.any(self.wheels.dof >= 0))
        return (
            (coupled and self.wheels.law != LINEAR)
            or self.wedges.count > 0
            or self.structure.seats.count > 0
        )

    @property
    def size(self) -> int:
        """All degrees of freedom."""
        return self.dofs.size

    @property
    def structure_size(self) -> int:
        """The structure's degrees of freedom (the first ones)."""
        return self.structure.size


def couple(
    structure: StructureSystem,
    vehicles: tuple[VehicleBlock, ...],
    contact_stiffness: float | None = None,
    contact_damping: float = 0.0,
    contact: ContactLaw = "linear",
) -> CoupledSystem:
    """Put ``structure`` and ``vehicles`` into one system.

    ``contact_stiffness`` (N/m) applies to every wheel; ``None`` takes Hertz's law linearised
    at each wheel's static load (module docstring). ``contact`` is the law
    (:data:`~railbridge.model.crossing.CONTACT_LAWS`, :mod:`railbridge.assembly.laws`).
    """
    if contact not in CONTACT_LAWS:
        raise InputError("contact", contact, f"one of {', '.join(CONTACT_LAWS)}")
    if not vehicles:
        raise InputError("train", "no vehicles", "at least one vehicle")
    if contact_stiffness is not None and not contact_stiffness > 0.0:
        raise InputError("contact_stiffness", contact_stiffness, "a stiffness above 0 N/m")
    if not contact_damping >= 0.0:
        raise InputError("contact_damping", contact_damping, "a damping of 0 N*s/m or more")
    blocks = [(block.name, block.labels) for block in structure.dofs.blocks]
    offsets = []
    offset = structure.size
    for index, vehicle in enumerate(vehicles):
        blocks.append((f"vehicle{index + 1}", vehicle.labels))
        offsets.append(offset)
        offset += vehicle.size
    dofs = DofMap.of(blocks)
    rows = [row for vehicle in vehicles for row in vehicle.wheels]
    dof = np.array(
        [offsets[row.vehicle] + row.contact_dof if row.contact_dof >= 0 else -1 for row in rows],
        dtype=int,
    )
    static = np.array([row.static_load for row in rows], dtype=float)
    hertz = np.array([hertz_coefficient(row.radius) for row in rows], dtype=float)
    has_dof = dof >= 0
    if contact_stiffness is None:
        stiffness = np.where(has_dof, 1.5 * np.cbrt(static) / hertz, 0.0)
    else:
        stiffness = np.where(has_dof, contact_stiffness, 0.0)
    damping = np.where(has_dof, contact_damping, 0.0)
    rail = np.array([row.rail for row in rows], dtype=int)
    wheels = Wheels(
        dof=dof,
        rail=rail,
        distance=np.array([row.distance for row in rows], dtype=float),
        static_load=static,
        unsprung_mass=np.array([row.unsprung_mass for row in rows], dtype=float),
        vehicle=np.array([row.vehicle for row in rows], dtype=int),
        axle=np.array([row.axle for row in rows], dtype=int),
        contact_stiffness=stiffness,
        contact_damping=damping,
        shares=rail_shares(structure.structure, rail),
        law=CONTACT_LAWS.index(contact),
        hertz=hertz,
    )
    vehicle_mass = scipy.sparse.block_diag([v.mass for v in vehicles])
    vehicle_damping = scipy.sparse.block_diag([v.damping for v in vehicles])
    vehicle_stiffness = scipy.sparse.block_diag([v.stiffness for v in vehicles])
    contact = scipy.sparse.coo_matrix(
        (stiffness[has_dof], (dof[has_dof], dof[has_dof])), shape=(dofs.size, dofs.size)
    )
    contact_c = scipy.sparse.coo_matrix(
        (damping[has_dof], (dof[has_dof], dof[has_dof])), shape=(dofs.size, dofs.size)
    )
    springs = tuple(
        SpringRow(
            label=row.label,
            dofs=tuple(offsets[index] + d for d in row.dofs),
            lever=row.lever,
            stiffness=row.stiffness,
            damping=row.damping,
            static=row.static,
        )
        for index, vehicle in enumerate(vehicles)
        for row in vehicle.springs
    )
    return CoupledSystem(
        wedges=Wedges.of(vehicles, offsets),
        springs=springs,
        dofs=dofs,
        structure=structure,
        vehicles=vehicles,
        wheels=wheels,
        mass=scipy.sparse.block_diag([structure.mass, vehicle_mass], format="csr"),
        damping=(scipy.sparse.block_diag([structure.damping, vehicle_damping]) + contact_c).tocsr(),
        stiffness=(
            scipy.sparse.block_diag([structure.stiffness, vehicle_stiffness]) + contact
        ).tocsr(),
    )
