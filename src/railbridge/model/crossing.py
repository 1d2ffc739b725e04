"""A crossing of a multi-span structure: a train, a structure, a speed and a step rule, and
the named sections at which its outputs are reported."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Literal

from railbridge.errors import InputError
from railbridge.model._checks import finite, non_negative, positive
from railbridge.model.integration import GeneralizedAlpha
from railbridge.model.scenario import MAX_SPEED, MIN_SPEED, STANDARD_GRAVITY, VehicleState
from railbridge.model.structure import Structure
from railbridge.model.train import Train
from railbridge.profiles.irregularity import Irregularity


def _default_rule() -> GeneralizedAlpha:
    return GeneralizedAlpha.from_spectral_radius(0.8)


ContactLaw = Literal["linear", "linear-unilateral", "hertz"]
#: The wheel–rail contact laws (see :class:`CrossingScenario`).
CONTACT_LAWS: tuple[ContactLaw, ...] = ("linear", "linear-unilateral", "hertz")

#: What a section's name may be: it heads a row of the report and names history columns.
SECTION_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,39}")


@dataclass(frozen=True)
class Section:
    """A named section of a structure, at which a crossing's histories and peaks are reported.

    Attributes
    ----------
    name:
        A label unique in the scenario: a letter or digit, then letters, digits, ``_``,
        ``-`` or ``.``, at most 40 characters (it names the report's row and the history
        columns, e.g. ``span2-mid/chord1/moment_n_m``).
    position:
        ``x`` (m) from the structure's start, 0 to its length.
    chords:
        The chords reported there (1, 2 or both).
    rails:
        The rails reported there (1, 2, both, or none); only for a structure with a track.
    """

    name: str
    position: float
    chords: tuple[int, ...] = (1, 2)
    rails: tuple[int, ...] = ()


def check_sections(sections: tuple[Section, ...], structure: Structure) -> None:
    """Refuse, in one line naming ``sections[i].<field>``, a section off the structure, an
    empty, malformed or repeated name, a chord or rail other than 1 and 2, or a rail of a
    structure without a track."""
    seen: set[str] = set()
    length = structure.length
    for index, section in enumerate(sections):
        where = f"sections[{index}]"
        if not isinstance(section.name, str) or not SECTION_NAME.fullmatch(section.name):
            raise InputError(
                f"{where}.name",
                section.name,
                "a name of 1 to 40 letters, digits, '_', '-' or '.', starting with a letter "
                "or digit",
            )
        if section.name in seen:
            raise InputError(f"{where}.name", section.name, "a name no other section has")
        seen.add(section.name)
        position = finite(f"{where}.at", section.position)
        if not 0.0 <= position <= length * (1.0 + 1e-12):
            raise InputError(
                f"{where}.at", position, f"a section on the structure, 0 to {length:g} m"
            )
        if not section.chords or any(c not in (1, 2) for c in section.chords):
            raise InputError(f"{where}.chord", list(section.chords), "1 or 2 (omit: both)")
        if any(r not in (1, 2) for r in section.rails):
            raise InputError(f"{where}.rail", list(section.rails), "1 or 2 (omit: both)")
        if section.rails and structure.track is None:
            raise InputError(
                f"{where}.rail", list(section.rails), "no rail: the structure has no track"
            )


def midspan_sections(structure: Structure) -> tuple[Section, ...]:
    """The default sections: the midspan of every span, ``span1-mid``, ``span2-mid``, ...,
    both chords and (with a track) both rails."""
    supports = structure.support_positions
    rails = (1, 2) if structure.track is not None else ()
    return tuple(
        Section(f"span{k + 1}-mid", 0.5 * (supports[k] + supports[k + 1]), (1, 2), rails)
        for k in range(len(structure.spans))
    )


@dataclass(frozen=True)
class CrossingScenario:
    """One train crossing one structure (SI units).

    Attributes
    ----------
    structure, train:
        What is crossed and what crosses it.
    speed:
        Train speed (m/s).
    time_step:
        ``Δt`` (s).
    integrator:
        The generalized-α rule (default ``ρ∞ = 0.8``: second order, the unresolved high
        frequencies of a refined mesh damped).
    gravity:
        ``g`` (m/s²).
    contact_stiffness:
        Wheel–rail contact spring (N/m) of the linear laws; ``None``: Hertz's law linearised
        at each wheel's static load (:mod:`railbridge.assembly.coupled`).
    contact:
        The contact law (:data:`CONTACT_LAWS`): ``"linear"``, a spring that holds every wheel
        on the rail (it may pull: a negative force is reported as a separation, not
        simulated); ``"linear-unilateral"``, the same spring but a wheel leaves the rail when
        its force would go negative; ``"hertz"``, Hertz's law ``P = (δ/G)^{3/2}``, unilateral.
    contact_damping:
        A viscous contact damper (N s/m) in parallel with the law, acting only in contact.
    run_out:
        How far past the structure's far end the last axle runs (m).
    initial:
        ``"rest"``: the train starts with its first axle at the near end (``x = 0``, or the
        far end of the left approach when the structure has a track), at rest in static
        equilibrium on rigid track. ``"static"`` (a structure with a track whose left
        approach is longer than the train by 2 m): the whole train starts on the approach,
        its first axle 1 m before the bridge, in static equilibrium on the track and moving
        with it, so that nothing is excited before the bridge (the thesis's cars have no
        suspension damping, so an entry transient would last the whole crossing).
    sections:
        The named sections at which the outputs are reported (:class:`Section`); empty: the
        midspan of every span (:attr:`report_sections`).
    irregularity:
        What the wheels roll over: track profiles per rail and wheel flats
        (:mod:`railbridge.profiles`; smooth by default).
    vehicle_states:
        The vehicles' entry state: each one's body bounce, pitch and roll and their rates
        about its equilibrium at the start (:class:`~railbridge.model.scenario.VehicleState`,
        front vehicle first; vehicles beyond the tuple start as :attr:`initial` says), added
        to the state :attr:`initial` gives. The thesis's program starts every car pitched
        (``UO(20)`` ... ``UO(29)`` of its listing); a car that has bounced over the approach
        enters moving.
    """

    structure: Structure
    train: Train
    speed: float
    time_step: float = 5e-4
    integrator: GeneralizedAlpha = field(default_factory=_default_rule)
    gravity: float = STANDARD_GRAVITY
    contact_stiffness: float | None = None
    contact: ContactLaw = "linear"
    contact_damping: float = 0.0
    run_out: float = 0.0
    initial: Literal["rest", "static"] = "rest"
    sections: tuple[Section, ...] = ()
    irregularity: Irregularity = field(default_factory=Irregularity)
    vehicle_states: tuple[VehicleState, ...] = ()

    @property
    def rail_steps_at_ends(self) -> bool:
        """Whether the rail steps where the wheels come onto and leave the structure: no track
        over approaches, and an end support that moves (a spring or a bent). The wheels ride
        on rigid ground off the structure, so they meet the support's settlement as a step;
        a contact that separates takes it as an impact."""
        supports = self.structure.supports
        return self.structure.track is None and any(
            support.kind != "rigid" for support in (supports[0], supports[-1])
        )

    def __post_init__(self) -> None:
        if not isinstance(self.irregularity, Irregularity):
            raise InputError("irregularity", self.irregularity, "an Irregularity")
        for index, flat in enumerate(self.irregularity.flats):
            vehicles = self.train.vehicles
            if flat.vehicle > len(vehicles) or flat.axle > vehicles[flat.vehicle - 1].axle_count:
                raise InputError(
                    f"irregularity.flats[{index}]",
                    f"vehicle {flat.vehicle} axle {flat.axle}",
                    f"a wheel of the train ({len(vehicles)} vehicles)",
                )
        speed = positive("speed", self.speed)
        if not MIN_SPEED <= speed <= MAX_SPEED:
            raise InputError(
                "speed", self.speed, f"a speed from {MIN_SPEED:g} to {MAX_SPEED:g} m/s (358 mph)"
            )
        positive("time_step", self.time_step)
        positive("gravity", self.gravity)
        non_negative("run_out", self.run_out)
        if self.contact_stiffness is not None:
            positive("contact_stiffness", self.contact_stiffness)
        if self.contact not in CONTACT_LAWS:
            raise InputError("contact", self.contact, f"one of {', '.join(CONTACT_LAWS)}")
        if self.contact == "hertz" and self.contact_stiffness is not None:
            raise InputError(
                "contact_stiffness",
                self.contact_stiffness,
                "no contact_stiffness with contact 'hertz' (its stiffness follows the load)",
            )
        non_negative("contact_damping", self.contact_damping)
        check_sections(self.sections, self.structure)
        if len(self.vehicle_states) > len(self.train.vehicles):
            raise InputError(
                "vehicle_states",
                f"{len(self.vehicle_states)} states",
                f"at most one per vehicle ({len(self.train.vehicles)})",
            )
        for index, state in enumerate(self.vehicle_states):
            if not isinstance(state, VehicleState):
                raise InputError(f"vehicle_states[{index}]", state, "a VehicleState")
        if self.initial not in ("rest", "static"):
            raise InputError("initial", self.initial, "'rest' or 'static'")
        if self.initial == "static":
            track = self.structure.track
            needed = self.train.length + 2.0
            if track is None:
                raise InputError("initial", self.initial, "'rest' for a structure without track")
            if track.approach_lengths[0] < needed:
                raise InputError(
                    "structure.track.approach_lengths[0]",
                    track.approach_lengths[0],
                    f"at least the train's length + 2 m ({needed:.1f} m) for initial = 'static'",
                )

    @property
    def report_sections(self) -> tuple[Section, ...]:
        """The sections reported: :attr:`sections`, or the midspans (:func:`midspan_sections`)."""
        return self.sections or midspan_sections(self.structure)

    @property
    def start(self) -> float:
        """``x`` of the first axle at ``t = 0``."""
        track = self.structure.track
        if self.initial == "static":
            return -1.0
        return -track.approach_lengths[0] if track is not None else 0.0

    @property
    def end(self) -> float:
        """``x`` of the far end of what is modelled."""
        track = self.structure.track
        return self.structure.length + (track.approach_lengths[1] if track is not None else 0.0)

    @property
    def step_count(self) -> int:
        """Steps until the last axle is ``run_out`` past the structure's far end."""
        travel = self.structure.length - self.start + self.train.length + self.run_out
        return max(1, round(travel / self.speed / self.time_step))
