"""A crossing of a multi-span structure: a train, a structure, a speed and a step rule."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from railbridge.errors import InputError
from railbridge.model._checks import non_negative, positive
from railbridge.model.integration import GeneralizedAlpha
from railbridge.model.scenario import MAX_SPEED, MIN_SPEED, STANDARD_GRAVITY
from railbridge.model.structure import Structure
from railbridge.model.train import Train


def _default_rule() -> GeneralizedAlpha:
    return GeneralizedAlpha.from_spectral_radius(0.8)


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
        Wheel–rail contact spring (N/m); ``None``: Hertz's law linearised at each wheel's
        static load (:mod:`railbridge.assembly.coupled`).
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
    """

    structure: Structure
    train: Train
    speed: float
    time_step: float = 5e-4
    integrator: GeneralizedAlpha = field(default_factory=_default_rule)
    gravity: float = STANDARD_GRAVITY
    contact_stiffness: float | None = None
    run_out: float = 0.0
    initial: Literal["rest", "static"] = "rest"

    def __post_init__(self) -> None:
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
