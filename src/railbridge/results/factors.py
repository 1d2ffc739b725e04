"""Engineering numbers of a crossing: DDF, DLF and accelerations at every span's midspan.

For every span of the structure, at its midspan and for each chord:

* the largest dynamic deflection, and the largest quasi-static one: the same model's
  influence line under the static wheel loads, ``Σ P_i η(x_i(t))``, the crawl limit; their
  ratio is the dynamic displacement factor (thesis Section 4.5.3 j; Tables 5.8A, 5.11);
* the largest low-pass filtered vertical acceleration (the field accelerometers' band);

and for each rail, the largest low-pass filtered contact force of a wheel within a quarter
span of that midspan, and the largest ratio of a wheel's filtered force there to its static
load, the dynamic load factor (Tables 5.7A, 5.10). Deflections are totals (the bents'
settlement included), as the LVDTs under the chords measured them.

At every named section (:class:`~railbridge.model.crossing.Section`; by default the
midspans), for each chord and rail it names: the least and largest deflection, moment and
shear, the largest raw and low-pass filtered acceleration, and over a support the least and
largest load it carries (:meth:`~railbridge.results.crossing.Crossing.section_histories`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.assembly.structure import influence_line, static_sections
from railbridge.errors import InputError
from railbridge.model.crossing import CONTACT_LAWS, Section
from railbridge.results.crossing import DEFAULT_CUTOFF, FILTER, Crossing, Separation, lowpass

Array = NDArray[np.float64]


@dataclass(frozen=True)
class SpanFactors:
    """The numbers of one span (pairs: chord 1 and 2, or rail 1 and 2; SI units)."""

    span: int
    midspan_m: float
    deflection_m: tuple[float, float]
    static_deflection_m: tuple[float, float]
    ddf: tuple[float, float]
    wheel_load_n: tuple[float, float]
    dlf: tuple[float, float]
    acceleration_m_s2: tuple[float, float]
    moment_n_m: tuple[float, float] = (float("nan"), float("nan"))
    """The largest sagging bending moment at midspan per chord (N·m; from element
    equilibrium, :meth:`~railbridge.results.crossing.Crossing.section`)."""
    stress_pa: tuple[float, float] = (float("nan"), float("nan"))
    """The bending stress ``M / S`` there (Pa; NaN without a chord section modulus)."""


@dataclass(frozen=True)
class MemberPeaks:
    """The extremes of one chord or rail at a named section (pairs: least, largest; SI)."""

    member: str
    """``chord1``, ``chord2``, ``rail1`` or ``rail2``."""
    deflection_m: tuple[float, float]
    acceleration_m_s2: float
    """The largest absolute raw acceleration."""
    acceleration_filtered_m_s2: float
    """The largest absolute low-pass filtered acceleration (the summary's band)."""
    moment_n_m: tuple[float, float]
    shear_n: tuple[float, float]
    support_reaction_n: tuple[float, float] | None
    """For a chord over a support: the load the support carries from it; else ``None``."""


@dataclass(frozen=True)
class SectionPeaks:
    """The :class:`MemberPeaks` of one named section."""

    name: str
    position_m: float
    support: int | None
    """The support under the section (0 at the structure's start), or ``None``."""
    members: tuple[MemberPeaks, ...]


@dataclass(frozen=True)
class VehiclePeaks:
    """The extremes of one vehicle in a crossing (SI units)."""

    vehicle: int
    """1 for the leading vehicle."""
    name: str
    body_acceleration_m_s2: float
    """The largest absolute low-pass filtered vertical acceleration of the body's centre
    (0 for a vehicle without a body degree of freedom)."""
    truck_acceleration_m_s2: float
    """The same for its truck frames or side frames (0 without trucks)."""
    contact_force_n: float
    """The largest raw contact force of its wheels."""
    contact_force_filtered_n: float
    """The largest low-pass filtered contact force of its wheels."""
    least_load_ratio: float
    """The least ratio of a wheel's raw contact force to its static load (0: a wheel flew;
    negative: the linear contact pulled)."""
    separations: int
    """Intervals in which a wheel of the vehicle was off the rail."""
    flight_s: float
    """Their total duration (s)."""
    landing_force_n: float
    """The largest contact force just after a landing (0 without separations)."""
    spring_stroke_m: tuple[float, float]
    """The least and largest stroke (compression) of any of its suspension springs."""
    wedge_force_n: tuple[float, float]
    """The least and largest friction force of its wedges (0, 0 without wedges)."""


@dataclass(frozen=True)
class SeparationRecord:
    """One :class:`~railbridge.results.crossing.Separation`, its wheel named (SI units)."""

    wheel: int
    """1 for the train's first wheel, in the order of the histories' columns."""
    vehicle: int
    axle: int
    rail: int
    start_s: float
    end_s: float
    position_m: float
    """Where the wheel was when it left the rail (from the structure's start)."""
    least_force_n: float
    landing_force_n: float


@dataclass(frozen=True)
class CrossingSummary:
    """Every span's :class:`SpanFactors`, every named section's :class:`SectionPeaks` and
    the crossing's extremes."""

    spans: tuple[SpanFactors, ...]
    support_reaction_max_n: tuple[tuple[float, float], ...]
    """Per support (from the start of the structure), the largest load it carries from
    chord 1 and chord 2 (N; :meth:`~railbridge.results.crossing.Crossing.support_reaction`)."""
    cutoff_hz: float
    peak_contact_force_n: float
    separations: int
    sections: tuple[SectionPeaks, ...] = ()
    filter: str = FILTER
    """The low-pass filter of the filtered accelerations and wheel loads (at ``cutoff_hz``)."""
    contact: str = "linear"
    """The contact law (:data:`~railbridge.model.crossing.CONTACT_LAWS`)."""
    vehicles: tuple[VehiclePeaks, ...] = ()
    separation_intervals: tuple[SeparationRecord, ...] = ()
    """Every interval in which a wheel was off the rail."""

    def to_dict(self) -> dict[str, object]:
        """A JSON-ready dictionary (SI units, the unit in every key)."""
        return asdict(self)


def section_peaks(
    crossing: Crossing,
    sections: tuple[Section, ...],
    cutoff: float = DEFAULT_CUTOFF,
    columns: Mapping[str, Array] | None = None,
) -> tuple[SectionPeaks, ...]:
    """The :class:`SectionPeaks` of ``sections``: the extremes of
    :meth:`~railbridge.results.crossing.Crossing.section_histories`, or of ``columns``
    if they were computed already (with the same ``cutoff``)."""
    if columns is None:
        columns = crossing.section_histories(sections, cutoff)

    def span(key: str) -> tuple[float, float]:
        return float(np.min(columns[key])), float(np.max(columns[key]))

    found = []
    for section in sections:
        members = []
        names = [f"chord{c}" for c in section.chords] + [f"rail{r}" for r in section.rails]
        for member in names:
            key = f"{section.name}/{member}"
            reaction = f"{key}/support_reaction_n"
            members.append(
                MemberPeaks(
                    member=member,
                    deflection_m=span(f"{key}/deflection_m"),
                    acceleration_m_s2=float(np.max(np.abs(columns[f"{key}/acceleration_m_s2"]))),
                    acceleration_filtered_m_s2=float(
                        np.max(np.abs(columns[f"{key}/acceleration_{cutoff:g}hz_m_s2"]))
                    ),
                    moment_n_m=span(f"{key}/moment_n_m"),
                    shear_n=span(f"{key}/shear_n"),
                    support_reaction_n=span(reaction) if reaction in columns else None,
                )
            )
        found.append(
            SectionPeaks(
                name=section.name,
                position_m=section.position,
                support=crossing.support_at(section),
                members=tuple(members),
            )
        )
    return tuple(found)


def _grid(crossing: Crossing) -> Array:
    """The positions the influence lines are tabulated at: the rails' whole length, 1 cm."""
    structure = crossing.system.structure.structure
    track = structure.track
    start = -track.approach_lengths[0] if track else 0.0
    end = structure.length + (track.approach_lengths[1] if track else 0.0)
    return np.linspace(start, end, max(2001, int((end - start) / 0.01)))


def quasi_static_deflection(
    crossing: Crossing,
    position: float,
    chord: int,
    positions: Array | None = None,
    grid: Array | None = None,
) -> Array:
    """The quasi-static deflection (m) of ``chord`` at ``position`` at every time of
    ``crossing``: the same model's influence line under the static wheel loads,
    ``Σ P_i η(x_i(t))``, the crawl limit of its history. ``positions`` (wheel positions at
    every time) and ``grid`` (where the line is tabulated) reuse what the caller has. A
    structure whose supports have play has no influence line: its static state under the
    wheels at every time is solved instead
    (:func:`railbridge.assembly.structure.static_sections`; with held seats, in order, the
    train's static path from rest)."""
    return quasi_static_deflections(crossing, position, (chord,), positions, grid)[:, 0]


def quasi_static_deflections(
    crossing: Crossing,
    position: float,
    chords: Sequence[int] = (1, 2),
    positions: Array | None = None,
    grid: Array | None = None,
) -> Array:
    """:func:`quasi_static_deflection` of each of ``chords``, ``(times, chords)``: with play
    one static solution at each time gives them all."""
    system = crossing.system
    wheels = system.wheels
    if positions is None:
        positions = wheels.positions(crossing.time, crossing.speed)
    if system.structure.seats.count:
        return static_sections(
            system.structure,
            positions,
            wheels.rail,
            wheels.static_load,
            [(position, "deflection", chord) for chord in chords],
        )
    if grid is None:
        grid = _grid(crossing)
    quasi = np.zeros((crossing.time.size, len(chords)))
    for column, chord in enumerate(chords):
        for rail in (1, 2):
            line = influence_line(system.structure, position, "deflection", grid, rail, chord)
            chosen = wheels.rail == rail
            quasi[:, column] += np.sum(
                np.interp(positions[:, chosen], grid, line, left=0.0, right=0.0)
                * wheels.static_load[chosen],
                axis=1,
            )
    return quasi


@dataclass(frozen=True)
class NetDisplacement:
    """A displacement history (m, downward positive) reduced as the field tests reduced
    theirs: its largest value, the rigid-body movement and their difference, the net
    displacement (Table 5.8). The rigid-body movement is "the minimum value of displacement
    from the vertical displacement versus time plots" (Uppal 1990, Section 5.1.3), taken here
    while the train passes over the gauge, and not below zero: a settlement of the supports
    and play taken up, which an uplift between axles does not make negative."""

    peak: float
    rigid_body_movement: float

    @property
    def net(self) -> float:
        """The peak less the rigid-body movement."""
        return self.peak - self.rigid_body_movement


def passing(
    crossing: Crossing, position: float, positions: Array | None = None
) -> NDArray[np.bool_]:
    """At every time of ``crossing``: whether the train is passing over ``position``, from its
    first wheel's arrival there to its last wheel's (as ``railbridge field reduce`` takes a
    record's window)."""
    if positions is None:
        positions = crossing.system.wheels.positions(crossing.time, crossing.speed)
    mask: NDArray[np.bool_] = (positions.max(axis=1) >= position) & (
        positions.min(axis=1) <= position
    )
    return mask


def net_displacement(history: Array, window: NDArray[np.bool_]) -> NetDisplacement | None:
    """``history`` reduced with the rigid-body movement taken over ``window``
    (:class:`NetDisplacement`); None if the window is empty (no instant with the train
    over the gauge). ``railbridge field reduce`` reduces a record's displacement channel
    with it, and :mod:`railbridge.studies.calibrate` the model's history."""
    values = np.asarray(history, dtype=float)
    if not np.any(window):
        return None
    return NetDisplacement(float(np.max(values)), max(0.0, float(np.min(values[window]))))


def _wheel_loads(
    crossing: Crossing, midspan: float, length: float, positions: Array, filtered: Array
) -> tuple[list[float], list[float]]:
    """Per rail, the largest filtered contact force of a wheel within a quarter of the span
    ``length`` of ``midspan``, and the largest ratio of one to its static load."""
    wheels = crossing.system.wheels
    near = np.abs(positions - midspan) <= 0.25 * length
    loads, factors = [], []
    for rail in (1, 2):
        chosen = wheels.rail == rail
        masked = np.where(near[:, chosen], filtered[:, chosen], -np.inf)
        loads.append(float(np.max(masked)))
        factors.append(float(np.max(masked / wheels.static_load[chosen])))
    return loads, factors


def midspan_load_factors(
    crossing: Crossing, span: int, cutoff: float = DEFAULT_CUTOFF
) -> tuple[float, float]:
    """The DLF per rail at the midspan of ``span`` (0-based), as :func:`summarise` gives it,
    without the rest of the summary."""
    midspan, positions, filtered = _midspan_forces(crossing, span, cutoff)
    length = crossing.system.structure.structure.spans[span]
    _, factors = _wheel_loads(crossing, midspan, length, positions, filtered)
    return factors[0], factors[1]


def _midspan_forces(crossing: Crossing, span: int, cutoff: float) -> tuple[float, Array, Array]:
    """The midspan of ``span`` (0-based), the wheels' positions and their filtered contact
    forces at every instant."""
    supports = crossing.system.structure.structure.support_positions
    midspan = 0.5 * (supports[span] + supports[span + 1])
    positions = crossing.system.wheels.positions(crossing.time, crossing.speed)
    filtered = lowpass(crossing.contact_force(), crossing.time_step, cutoff)
    return float(midspan), positions, filtered


def circuit_load_factors(
    crossing: Crossing, span: int, half_width: float, cutoff: float = DEFAULT_CUTOFF
) -> tuple[float, float]:
    """The DLF per rail read by a shear-load circuit at the midspan of ``span`` (0-based), as
    ``railbridge field reduce`` reads a record's load channel.

    A circuit sees a wheel only within ``half_width`` (m) of it, through a triangular
    influence zone (Section 3.4.1: "a few inches either side", "only a sample of short
    duration is provided from each passing wheel"), and the reduction takes each wheel's load
    as the amplitude of the best-fitting triangle. For a model wheel whose filtered contact
    force is ``F(t)`` that amplitude is ``Σ F h² / Σ h²`` over the instants the wheel is in
    the zone, ``h = 1 - |x - x_m| / half_width`` the triangle. The DLF is the largest of
    those loads over the rail's wheels over the largest static load among them (NaN for a
    rail no wheel crosses): Table 5.7A's ``L_d / L_crawl``, the ratio of the maximum loads of
    Table 5.7 at speed and at crawl, as ``railbridge field calibrate --records`` reduces a
    record (the largest wheel load of a run over the crawl run's), not the largest of the
    wheels' own ratios, which a light wheel's small load can decide (a caboose's 34 kN
    against a locomotive's 140 kN). A wheel whose passage falls between two time steps (a
    zone shorter than one step's travel) is read at the instant nearest midspan.
    :func:`midspan_load_factors` is the largest force within a quarter span instead, which
    also counts the oscillation peaks a circuit never sees.
    """
    if not (np.isfinite(half_width) and half_width > 0.0):
        raise InputError("half_width", half_width, "a positive length in m")
    midspan, positions, filtered = _midspan_forces(crossing, span, cutoff)
    wheels = crossing.system.wheels
    offset = np.abs(positions - midspan)
    weight = np.clip(1.0 - offset / half_width, 0.0, None) ** 2
    nearest = np.argmin(offset, axis=0)
    columns = np.arange(positions.shape[1])
    empty = weight.sum(axis=0) == 0.0
    weight[nearest[empty], columns[empty]] = 1.0
    crossed = (positions.min(axis=0) <= midspan) & (positions.max(axis=0) >= midspan)
    loads = (weight * filtered).sum(axis=0) / weight.sum(axis=0)
    factors = []
    for rail in (1, 2):
        chosen = crossed & (wheels.rail == rail)
        factors.append(
            float(loads[chosen].max() / wheels.static_load[chosen].max())
            if np.any(chosen)
            else math.nan
        )
    return factors[0], factors[1]


def _ratio(dynamic: float, static: float) -> float:
    """``dynamic / static``, NaN for a chord that carries nothing (a single beam's chord 2)."""
    return dynamic / static if static > 0.0 else float("nan")


def summarise(
    crossing: Crossing,
    cutoff: float = DEFAULT_CUTOFF,
    sections: tuple[Section, ...] | None = None,
    columns: Mapping[str, Array] | None = None,
) -> CrossingSummary:
    """The :class:`CrossingSummary` of ``crossing`` (module docstring), with the named
    ``sections`` (default: the crossing's own,
    :attr:`~railbridge.results.crossing.Crossing.sections`); ``columns`` reuses their
    computed :meth:`~railbridge.results.crossing.Crossing.section_histories`."""
    system = crossing.system
    structure = system.structure.structure
    wheels = system.wheels
    dt = crossing.time_step
    positions = wheels.positions(crossing.time, crossing.speed)
    force = crossing.contact_force()
    filtered = lowpass(force, dt, cutoff)
    track = structure.track
    start = -track.approach_lengths[0] if track else 0.0
    end = structure.length + (track.approach_lengths[1] if track else 0.0)
    grid = _grid(crossing)
    supports = structure.support_positions
    spans = []
    for index, length in enumerate(structure.spans):
        midspan = 0.5 * (supports[index] + supports[index + 1])
        dynamic, static, acceleration, moment, stress = [], [], [], [], []
        for chord in (1, 2):
            dynamic.append(float(np.max(crossing.section(midspan, chord=chord))))
            sagging = crossing.section(midspan, "moment", chord=chord, method="equilibrium")
            moment.append(float(np.max(sagging)))
            moduli = structure.chords[chord - 1].section_modulus
            stress.append(moment[-1] / moduli[index] if moduli else float("nan"))
            quasi = quasi_static_deflection(crossing, midspan, chord, positions, grid)
            static.append(float(np.max(quasi)))
            history = crossing.section(midspan, chord=chord, kind="acceleration")
            acceleration.append(float(np.max(np.abs(lowpass(history, dt, cutoff)))))
        loads, factors = _wheel_loads(crossing, midspan, length, positions, filtered)
        spans.append(
            SpanFactors(
                span=index + 1,
                midspan_m=midspan,
                deflection_m=(dynamic[0], dynamic[1]),
                static_deflection_m=(static[0], static[1]),
                ddf=(_ratio(dynamic[0], static[0]), _ratio(dynamic[1], static[1])),
                wheel_load_n=(loads[0], loads[1]),
                dlf=(factors[0], factors[1]),
                acceleration_m_s2=(acceleration[0], acceleration[1]),
                moment_n_m=(moment[0], moment[1]),
                stress_pa=(stress[0], stress[1]),
            )
        )
    on = (positions >= start) & (positions <= end)
    reactions = tuple(
        (
            float(np.max(crossing.support_reaction(k, 1))),
            float(np.max(crossing.support_reaction(k, 2))),
        )
        for k in range(len(structure.supports))
    )
    separations = crossing.separations(force)
    return CrossingSummary(
        spans=tuple(spans),
        support_reaction_max_n=reactions,
        cutoff_hz=cutoff,
        peak_contact_force_n=float(np.max(np.where(on, force, -np.inf))),
        separations=len(separations),
        sections=section_peaks(
            crossing, crossing.sections if sections is None else sections, cutoff, columns
        ),
        contact=CONTACT_LAWS[wheels.law],
        vehicles=vehicle_peaks(crossing, force, filtered, separations, cutoff),
        separation_intervals=tuple(
            SeparationRecord(
                wheel=s.wheel + 1,
                vehicle=int(wheels.vehicle[s.wheel]) + 1,
                axle=int(wheels.axle[s.wheel]) + 1,
                rail=int(wheels.rail[s.wheel]),
                start_s=s.start,
                end_s=s.end,
                position_m=s.position,
                least_force_n=s.least_force,
                landing_force_n=s.landing_force,
            )
            for s in separations
        ),
    )


def vehicle_peaks(
    crossing: Crossing,
    force: Array,
    filtered: Array,
    separations: list[Separation],
    cutoff: float = DEFAULT_CUTOFF,
) -> tuple[VehiclePeaks, ...]:
    """Every vehicle's :class:`VehiclePeaks` from the crossing's contact forces (raw and
    filtered) and separations."""
    system = crossing.system
    wheels = system.wheels
    labels = system.dofs.labels
    acceleration = crossing.histories.acceleration
    strokes = crossing.spring_strokes()
    wedges = crossing.wedge_forces()
    found = []
    for index, block in enumerate(system.vehicles):
        prefix = f"vehicle{index + 1}/"
        mine = wheels.vehicle == index

        def largest(names: list[int]) -> float:
            if not names:
                return 0.0
            history = lowpass(acceleration[:, names], crossing.time_step, cutoff)
            return float(np.max(np.abs(history)))

        body = [
            k
            for k, label in enumerate(labels)
            if label in (f"{prefix}body/bounce", f"{prefix}bounce")
        ]
        trucks = [
            k for k, label in enumerate(labels)
            if label.startswith(f"{prefix}truck") and label.endswith("/bounce")
        ]  # fmt: skip
        springs = [k for k, row in enumerate(system.springs) if row.label.startswith(prefix)]
        friction = [k for k, label in enumerate(system.wedges.labels) if label.startswith(prefix)]
        flights = [s for s in separations if wheels.vehicle[s.wheel] == index]
        found.append(
            VehiclePeaks(
                vehicle=index + 1,
                name=block.name,
                body_acceleration_m_s2=largest(body),
                truck_acceleration_m_s2=largest(trucks),
                contact_force_n=float(np.max(force[:, mine])),
                contact_force_filtered_n=float(np.max(filtered[:, mine])),
                least_load_ratio=float(np.min(force[:, mine] / wheels.static_load[mine])),
                separations=len(flights),
                flight_s=float(sum(s.duration for s in flights)),
                landing_force_n=max((s.landing_force for s in flights), default=0.0),
                spring_stroke_m=(
                    (float(np.min(strokes[:, springs])), float(np.max(strokes[:, springs])))
                    if springs else (0.0, 0.0)
                ),
                wedge_force_n=(
                    (float(np.min(wedges[:, friction])), float(np.max(wedges[:, friction])))
                    if friction else (0.0, 0.0)
                ),
            )
        )  # fmt: skip
    return tuple(found)
