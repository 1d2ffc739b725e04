"""A scenario: one train crossing one span at one speed, and how to integrate it."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from railbridge.errors import InputError
from railbridge.model._checks import finite, non_negative, positive
from railbridge.model.irregularity import RailProfile
from railbridge.model.span import Span
from railbridge.model.train import Train
from railbridge.profiles.irregularity import Irregularity

Fidelity = Literal["physical", "dytmopn-1990"]
Method = Literal["newmark", "houbolt", "wilson"]

#: ``g`` used by the thesis and its program (386.4 in/s²), in m/s².
THESIS_GRAVITY = 386.4 * 0.0254
#: Standard gravity, in m/s².
STANDARD_GRAVITY = 9.80665
#: Highest train speed accepted (m/s): 576 km/h (358 mph), just above the fastest any wheeled
#: train has run (574.8 km/h, 2007). Faster is a unit slip (``5000 mph``), not a train.
MAX_SPEED = 160.0
#: Lowest train speed accepted (m/s), 0.01 m/s (0.02 mph, a fiftieth of the thesis's crawl
#: speed): slower, a run takes millions of steps; the crawl limit is the static analysis.
MIN_SPEED = 0.01


@dataclass(frozen=True)
class Integrator:
    """A step-by-step integration method and its parameters.

    ``newmark`` is Newmark's β-method (``beta``, ``gamma``; 1/4 and 1/2 are the average
    acceleration rule the program used), ``houbolt`` is Houbolt's backward-difference method,
    ``wilson`` is Wilson's θ-method (``theta``, 1.4 by default; unconditionally stable for
    θ ≥ 1.37).
    """

    method: Method = "newmark"
    beta: float = 0.25
    gamma: float = 0.5
    theta: float = 1.4

    def __post_init__(self) -> None:
        if self.method not in ("newmark", "houbolt", "wilson"):
            raise InputError("method", self.method, "'newmark', 'houbolt' or 'wilson'")
        positive("beta", self.beta)
        positive("gamma", self.gamma)
        theta = finite("theta", self.theta)
        if theta < 1.0:
            raise InputError("theta", self.theta, "a value of 1 or more")


@dataclass(frozen=True)
class VehicleState:
    """Initial displacement and velocity of one vehicle about its static equilibrium.

    Bounce is positive downward (m), pitch positive front-down (rad), roll positive
    rail-1-side-down (rad). A low spot at the bridge approach is an initial bounce
    (thesis Section 4.6.4, Table 4.6).
    """

    bounce: float = 0.0
    pitch: float = 0.0
    roll: float = 0.0
    bounce_rate: float = 0.0
    pitch_rate: float = 0.0
    roll_rate: float = 0.0

    def __post_init__(self) -> None:
        for name in ("bounce", "pitch", "roll", "bounce_rate", "pitch_rate", "roll_rate"):
            finite(name, getattr(self, name))

    @property
    def displacement(self) -> tuple[float, float, float]:
        """``(bounce, pitch, roll)``."""
        return (self.bounce, self.pitch, self.roll)

    @property
    def velocity(self) -> tuple[float, float, float]:
        """``(bounce_rate, pitch_rate, roll_rate)``."""
        return (self.bounce_rate, self.pitch_rate, self.roll_rate)


@dataclass(frozen=True)
class InitialConditions:
    """Initial state of vehicles and span. Anything not given starts at rest.

    ``vehicles`` holds one :class:`VehicleState` per vehicle, front first (fewer than the
    train has means the rest start at rest). ``span_displacement`` and ``span_velocity`` hold
    the ``2n`` node values (chord 1 then chord 2), or are empty for a span at rest.
    """

    vehicles: tuple[VehicleState, ...] = ()
    span_displacement: tuple[float, ...] = ()
    span_velocity: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        for index, state in enumerate(self.vehicles):
            if not isinstance(state, VehicleState):
                raise InputError(f"vehicles[{index}]", state, "a VehicleState")
        for name in ("span_displacement", "span_velocity"):
            for index, value in enumerate(getattr(self, name)):
                finite(f"{name}[{index}]", value)


@dataclass(frozen=True)
class Scenario:
    """Everything one run needs.

    Attributes
    ----------
    span, train:
        The bridge span and the train.
    speed:
        ``V``, the constant train speed (m/s).
    time_step:
        ``Δt`` (s).
    integrator:
        The integration method.
    fidelity:
        ``"physical"`` (the Chapter 4 model, consistent throughout) or ``"dytmopn-1990"``
        (the original program's numbers, quirks included; see the errata).
    initial:
        Initial conditions of vehicles and span.
    gravity:
        ``g`` (m/s²).
    run_out:
        How far the train keeps going after its last axle leaves the span, in span lengths
        (the original program ran on for half a span).
    rail_profile:
        Rail irregularity under both rails (smooth by default; physical fidelity only).
    irregularity:
        Track profiles per rail and wheel flats (:mod:`railbridge.profiles`), on top of
        ``rail_profile`` (smooth by default; physical fidelity only).
    """

    span: Span
    train: Train
    speed: float
    time_step: float = 0.001
    integrator: Integrator = field(default_factory=Integrator)
    fidelity: Fidelity = "physical"
    initial: InitialConditions = field(default_factory=InitialConditions)
    gravity: float = STANDARD_GRAVITY
    run_out: float = 0.5
    rail_profile: RailProfile = field(default_factory=RailProfile)
    irregularity: Irregularity = field(default_factory=Irregularity)

    def __post_init__(self) -> None:
        if not isinstance(self.span, Span):
            raise InputError("span", self.span, "a Span")
        if not isinstance(self.train, Train):
            raise InputError("train", self.train, "a Train")
        if not self.train.is_thesis:
            raise InputError(
                "train",
                self.train.name,
                "a train of the thesis's rigid cars for the thesis's span model; cars on "
                "trucks, moving forces and oscillators run in a crossing ([structure] file)",
            )
        if positive("speed", self.speed) > MAX_SPEED:
            raise InputError(
                "speed",
                self.speed,
                f"at most {MAX_SPEED:g} m/s (576 km/h, 358 mph: faster than any train has run)",
            )
        if self.speed < MIN_SPEED:
            raise InputError(
                "speed",
                self.speed,
                f"at least {MIN_SPEED:g} m/s (0.02 mph); the crawl limit is the static "
                "influence-line response (railbridge field static, Response.static_displacement)",
            )
        positive("time_step", self.time_step)
        positive("gravity", self.gravity)
        non_negative("run_out", self.run_out)
        if self.fidelity not in ("physical", "dytmopn-1990"):
            raise InputError("fidelity", self.fidelity, "'physical' or 'dytmopn-1990'")
        if self.fidelity == "dytmopn-1990" and not self.rail_profile.is_smooth:
            raise InputError(
                "rail_profile",
                "(given)",
                "a smooth rail in the dytmopn-1990 fidelity "
                "(the original program had no irregularities); use fidelity 'physical'",
            )
        if not isinstance(self.irregularity, Irregularity):
            raise InputError("irregularity", self.irregularity, "an Irregularity")
        if self.fidelity == "dytmopn-1990" and not self.irregularity.is_smooth:
            raise InputError(
                "irregularity",
                self.irregularity.description,
                "a smooth rail in the dytmopn-1990 fidelity "
                "(the original program had no irregularities); use fidelity 'physical'",
            )
        for index, flat in enumerate(self.irregularity.flats):
            vehicles = self.train.vehicles
            if flat.vehicle > len(vehicles) or flat.axle > vehicles[flat.vehicle - 1].axle_count:
                raise InputError(
                    f"irregularity.flats[{index}]",
                    f"vehicle {flat.vehicle} axle {flat.axle}",
                    f"a wheel of the train ({len(vehicles)} vehicles)",
                )
        if len(self.initial.vehicles) > len(self.train.vehicles):
            raise InputError(
                "initial.vehicles",
                len(self.initial.vehicles),
                f"at most one state per vehicle ({len(self.train.vehicles)})",
            )
        nodes = 2 * self.span.nodes_per_chord
        for name in ("span_displacement", "span_velocity"):
            values = getattr(self.initial, name)
            if values and len(values) != nodes:
                raise InputError(
                    f"initial.{name}", len(values), f"{nodes} node values (2 chords) or none"
                )

    @property
    def duration(self) -> float:
        """Time from the first axle entering until the run ends."""
        distance = self.train.length + (1.0 + self.run_out) * self.span.length
        return distance / self.speed

    @property
    def step_count(self) -> int:
        """Number of time steps of the run (the last one ends at or before :attr:`duration`)."""
        return max(1, math.floor(self.duration / self.time_step + 1e-9))
