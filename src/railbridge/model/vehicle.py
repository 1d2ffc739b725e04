"""Rigid railway vehicles on linear suspensions (thesis Section 4.2, Eq. 4.1-4.3).

A vehicle is a rigid body with three degrees of freedom about its centre of mass: bounce
(vertical translation, positive downward), pitch (rotation about the transverse axis, positive
when the front goes down) and roll (rotation about the longitudinal axis, positive when the
rail-1 side goes down). It rests on any number of axles; each axle carries two wheels, one on
each rail, and each wheel is joined to the body by a linear spring (and, beyond the thesis, a
viscous damper). Each wheel carries a share of the body as its *sprung mass* and its own
*unsprung mass* (wheel and half axle), which stays in contact with the rail.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from railbridge.errors import InputError
from railbridge.model._checks import finite, non_negative, positive

#: Names of a vehicle's degrees of freedom, in the order used by the solver.
VEHICLE_DOFS: tuple[str, str, str] = ("bounce", "pitch", "roll")

#: Allowed range of ``M_b / (wheels × M_s)`` for a body on springs. The body is what the
#: springs carry, so its mass is about the sum of the sprung masses its wheels put on the rail
#: (the thesis's vehicles, Table 4.2: 1.08 to 1.30). Far outside, the body's bounce frequency
#: and the wheel loads describe two different vehicles (a 1 lb body on 34,000 lb wheels).
BODY_TO_SPRUNG_MASS = (0.5, 2.0)


def series_stiffness(primary: float, secondary: float) -> float:
    """Equivalent stiffness of the primary and secondary springs acting in series (Eq. 4.1).

    ``k_y = 1 / (1/k_yp + 1/k_ys)``.
    """
    kp = positive("primary_stiffness", primary)
    ks = positive("secondary_stiffness", secondary)
    return 1.0 / (1.0 / kp + 1.0 / ks)


@dataclass(frozen=True)
class Vehicle:
    """A rigid vehicle body on axles (SI units: kg, kg m², m, N/m, N s/m).

    Attributes
    ----------
    name:
        A label, e.g. ``"CN 5608 locomotive"``.
    body_mass:
        ``M_b``, the mass of the body that bounces (Eq. 4.2).
    pitch_inertia:
        ``I_b``, the body's moment of inertia about its transverse axis.
    roll_inertia:
        ``J_b``, the body's moment of inertia about its longitudinal axis.
    axle_offsets:
        Longitudinal position of each axle relative to the centre of mass, positive toward the
        front of the vehicle, listed from the front axle to the rear axle (``±ℓ_r^i``).
    contact_half_gauge:
        ``d_c``, half the distance between the two wheel-rail contact points of an axle.
    wheel_stiffness:
        ``k_y``, equivalent vertical suspension stiffness of each wheel.
    sprung_mass_per_wheel:
        ``M_s``, the share of the body mass that each wheel carries.
    unsprung_mass_per_wheel:
        ``M_u``, the mass of each wheel (wheel and half axle) below the suspension.
    wheel_damping:
        ``c_y``, viscous suspension damping of each wheel (zero in the thesis).
    """

    name: str
    body_mass: float
    pitch_inertia: float
    roll_inertia: float
    axle_offsets: tuple[float, ...]
    contact_half_gauge: float
    wheel_stiffness: float
    sprung_mass_per_wheel: float
    unsprung_mass_per_wheel: float
    wheel_damping: float = 0.0
    truck_half_spacing: float = field(default=0.0, compare=False)
    """Half the distance between truck centres, when the vehicle was built from truck geometry;
    the original program's wheel-load routine uses it (see the errata). Zero otherwise."""

    def __post_init__(self) -> None:
        positive("body_mass", self.body_mass)
        positive("pitch_inertia", self.pitch_inertia)
        positive("roll_inertia", self.roll_inertia)
        positive("contact_half_gauge", self.contact_half_gauge)
        non_negative("wheel_stiffness", self.wheel_stiffness)
        non_negative("sprung_mass_per_wheel", self.sprung_mass_per_wheel)
        non_negative("unsprung_mass_per_wheel", self.unsprung_mass_per_wheel)
        non_negative("wheel_damping", self.wheel_damping)
        non_negative("truck_half_spacing", self.truck_half_spacing)
        offsets = tuple(self.axle_offsets)
        if len(offsets) == 0:
            raise InputError("axle_offsets", offsets, "at least one axle")
        for index, offset in enumerate(offsets):
            finite(f"axle_offsets[{index}]", offset)
        for index in range(1, len(offsets)):
            if not offsets[index] < offsets[index - 1]:
                raise InputError(
                    "axle_offsets",
                    offsets,
                    "axle positions listed from front to rear, strictly decreasing",
                )
        object.__setattr__(self, "axle_offsets", tuple(float(x) for x in offsets))
        if self.wheel_stiffness > 0.0 or self.wheel_damping > 0.0:
            self._check_body_carried()

    def _check_body_carried(self) -> None:
        """The body's mass against the sprung masses of its wheels (BODY_TO_SPRUNG_MASS).

        Only for a body on springs: a moving force (no spring, no damper) has a nominal body
        that nothing couples to the span.
        """
        low, high = BODY_TO_SPRUNG_MASS
        carried = self.wheel_count * self.sprung_mass_per_wheel
        if not low * carried <= self.body_mass <= high * carried:
            raise InputError(
                "body_mass",
                self.body_mass,
                f"{low:g} to {high:g} times the sprung mass its {self.wheel_count} wheels carry "
                f"({self.wheel_count} x sprung_mass_per_wheel = {carried:.6g} kg), "
                f"i.e. {low * carried:.6g} to {high * carried:.6g} kg",
            )

    @classmethod
    def four_axle(
        cls,
        *,
        name: str,
        body_mass: float,
        pitch_inertia: float,
        roll_inertia: float,
        truck_half_spacing: float,
        axle_half_spacing: float,
        contact_half_gauge: float,
        wheel_stiffness: float,
        sprung_mass_per_wheel: float,
        unsprung_mass_per_wheel: float,
        wheel_damping: float = 0.0,
    ) -> Vehicle:
        """The thesis's vehicle: two two-axle trucks symmetric about the centre of mass.

        Axles sit at ``±(ℓ_t ± ℓ_w)`` from the centre of mass (Section 4.2.2: ``ℓ = ℓ_t + ℓ_w``
        for the outer axles, ``ℓ_t - ℓ_w`` for the inner ones), where ``ℓ_t`` is
        ``truck_half_spacing`` and ``ℓ_w`` is ``axle_half_spacing``.
        """
        lt = positive("truck_half_spacing", truck_half_spacing)
        lw = non_negative("axle_half_spacing", axle_half_spacing)
        if not lw < lt:
            raise InputError(
                "axle_half_spacing", axle_half_spacing, f"less than truck_half_spacing ({lt})"
            )
        return cls(
            name=name,
            body_mass=body_mass,
            pitch_inertia=pitch_inertia,
            roll_inertia=roll_inertia,
            axle_offsets=(lt + lw, lt - lw, -(lt - lw), -(lt + lw)),
            contact_half_gauge=contact_half_gauge,
            wheel_stiffness=wheel_stiffness,
            sprung_mass_per_wheel=sprung_mass_per_wheel,
            unsprung_mass_per_wheel=unsprung_mass_per_wheel,
            wheel_damping=wheel_damping,
            truck_half_spacing=lt,
        )

    @property
    def axle_count(self) -> int:
        """Number of axles."""
        return len(self.axle_offsets)

    @property
    def wheel_count(self) -> int:
        """Number of wheels (two per axle)."""
        return 2 * len(self.axle_offsets)

    @property
    def wheelbase(self) -> float:
        """Distance from the front axle to the rear axle."""
        return self.axle_offsets[0] - self.axle_offsets[-1]

    @property
    def static_wheel_load_mass(self) -> float:
        """``M_s + M_u``: the mass whose weight one wheel puts on the rail at rest."""
        return self.sprung_mass_per_wheel + self.unsprung_mass_per_wheel
