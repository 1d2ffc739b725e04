"""A crossing of a multi-span structure: a train, a structure, a speed and a step rule."""

from __future__ import annotations

from dataclasses import dataclass, field

from railbridge.errors import InputError
from railbridge.model._checks import non_negative, positive
from railbridge.model.integration import GeneralizedAlpha
from railbridge.model.scenario import STANDARD_GRAVITY
from railbridge.model.structure import Structure
from railbridge.model.train import Train

#: The highest speed accepted (m/s), 150 m/s = 335 mph: above any train on a timber trestle.
SPEED_LIMIT = 150.0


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
        How far past the far end (of the structure, or of its right approach) the last axle
        runs (m).

    The train starts with its first axle at the near end: ``x = 0``, or the left end of the
    approach when the structure has a track.
    """

    structure: Structure
    train: Train
    speed: float
    time_step: float = 5e-4
    integrator: GeneralizedAlpha = field(default_factory=_default_rule)
    gravity: float = STANDARD_GRAVITY
    contact_stiffness: float | None = None
    run_out: float = 0.0

    def __post_init__(self) -> None:
        speed = positive("speed", self.speed)
        if speed > SPEED_LIMIT:
            raise InputError("speed", self.speed, f"a speed up to {SPEED_LIMIT} m/s (335 mph)")
        positive("time_step", self.time_step)
        positive("gravity", self.gravity)
        non_negative("run_out", self.run_out)
        if self.contact_stiffness is not None:
            positive("contact_stiffness", self.contact_stiffness)

    @property
    def start(self) -> float:
        """``x`` of the first axle at ``t = 0``."""
        track = self.structure.track
        return -track.approach_lengths[0] if track is not None else 0.0

    @property
    def end(self) -> float:
        """``x`` of the far end of what is modelled."""
        track = self.structure.track
        return self.structure.length + (track.approach_lengths[1] if track is not None else 0.0)

    @property
    def step_count(self) -> int:
        """Steps until the last axle is ``run_out`` past :attr:`end`."""
        travel = self.end - self.start + self.train.length + self.run_out
        return max(1, round(travel / self.speed / self.time_step))
