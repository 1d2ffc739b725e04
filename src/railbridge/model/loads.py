"""Load models beyond the thesis's rigid vehicles, for code load models and verification.

* :func:`moving_forces`: a train of constant axle forces with no vehicle dynamics. Each force
  is a one-axle "vehicle" whose wheels carry no spring and no unsprung mass, so its weight is
  the only thing it gives the span (Frýba's moving force).
* :func:`sprung_mass`: a single mass on a spring and damper (with an optional unsprung mass),
  the classic moving oscillator.
* :func:`single_beam`: one simply supported beam with uniform ``EI``, mass per length and
  damping ratio, posed as a two-chord :class:`Span` whose rails both sit on chord 1 (chord 2
  then carries nothing and stays at rest).
"""

from __future__ import annotations

from collections.abc import Sequence

from railbridge.errors import InputError
from railbridge.model._checks import non_negative, positive
from railbridge.model.span import Span
from railbridge.model.train import Train
from railbridge.model.vehicle import Vehicle

#: Body properties of a force "vehicle": irrelevant (it is not coupled), but must be positive.
_DUMMY = 1.0


def moving_forces(
    forces: Sequence[float], spacings: Sequence[float], gravity: float, name: str = "forces"
) -> Train:
    """Constant forces (N), the first leading, ``spacings[i]`` (m) behind force ``i``.

    ``gravity`` must be the scenario's ``g``: each force is carried as a weight ``F/g``.
    """
    forces = [positive(f"forces[{i}]", f) for i, f in enumerate(forces)]
    if len(spacings) != len(forces) - 1:
        raise InputError("spacings", list(spacings), f"{len(forces) - 1} distance(s)")
    gaps = tuple(non_negative(f"spacings[{i}]", s) for i, s in enumerate(spacings))
    g = positive("gravity", gravity)
    vehicles = tuple(
        Vehicle(
            name=f"force {index + 1}",
            body_mass=_DUMMY,
            pitch_inertia=_DUMMY,
            roll_inertia=_DUMMY,
            axle_offsets=(0.0,),
            contact_half_gauge=_DUMMY,
            wheel_stiffness=0.0,
            sprung_mass_per_wheel=force / (2.0 * g),
            unsprung_mass_per_wheel=0.0,
        )
        for index, force in enumerate(forces)
    )
    return Train(name=name, vehicles=vehicles, gaps=gaps)


def sprung_mass(
    mass: float,
    stiffness: float,
    damping: float = 0.0,
    unsprung_mass: float = 0.0,
    name: str = "sprung mass",
) -> Train:
    """One mass ``mass`` (kg) on a spring ``stiffness`` (N/m) and damper ``damping`` (N s/m),
    over an unsprung mass ``unsprung_mass`` (kg) that stays on the rail.

    Built as a one-axle vehicle whose two wheels each take half of everything; on a
    :func:`single_beam` both wheels act at the same point, so only the bounce is excited.
    """
    m = positive("mass", mass)
    k = positive("stiffness", stiffness)
    c = non_negative("damping", damping)
    mu = non_negative("unsprung_mass", unsprung_mass)
    vehicle = Vehicle(
        name=name,
        body_mass=m,
        pitch_inertia=_DUMMY,
        roll_inertia=_DUMMY,
        axle_offsets=(0.0,),
        contact_half_gauge=_DUMMY,
        wheel_stiffness=0.5 * k,
        sprung_mass_per_wheel=0.5 * m,
        unsprung_mass_per_wheel=0.5 * mu,
        wheel_damping=0.5 * c,
    )
    return Train(name=name, vehicles=(vehicle,), gaps=())


def single_beam(
    length: float,
    flexural_rigidity: float,
    mass_per_length: float,
    damping_ratio: float = 0.0,
    segments: int = 40,
    name: str = "single beam",
) -> Span:
    """A simply supported beam (SI units) as a two-chord span with both rails on chord 1.

    Results for the beam are those of chord 1 (``Response.displacement[:, :n]``).
    """
    return Span(
        name=name,
        length=length,
        segments=segments,
        elastic_modulus=positive("flexural_rigidity", flexural_rigidity),
        moment_of_inertia=1.0,
        area=1.0,
        density=positive("mass_per_length", mass_per_length),
        deck_load=0.0,
        damping_ratio=damping_ratio,
        chord_spacing=1.0,
        rail_offsets=(0.0, 0.0),
    )
