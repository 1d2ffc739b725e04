"""Static moving-load analysis of a stringer chord (thesis Section 3.7.3.1, Tables 3.12, 5.1).

"The computed displacement ... were calculated using the method of influence lines
considering the test train a series of moving loads" (Section 3.7.3.1). A chord is a line of
stringers over one or more spans; it is continuous over the interior bents except at the
``joints``, where the stringers butt and carry no moment. The influence lines of shear,
moment and deflection at a section follow exactly from the flexibility method: the line is
a simply supported beam over its whole length with the interior supports as redundant
reactions. A train of wheel loads then rolls across it and the extremes at the section are
kept.

Units are SI (N, m); deflections are returned multiplied by the flexural rigidity ``EI``
(N m³), so that one run serves any ``E`` and ``I`` (with or without jack stringers).
Sign conventions: sagging moment positive, deflection positive downward (as everywhere in
railbridge), shear positive when the part of the beam to the left of the section is pushed
up.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railbridge.assembly.wheels import WheelTable
from railbridge.errors import InputError
from railbridge.model.span import Span

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class StringerLine:
    """Stringers over ``spans`` (m, first span first), continuous over every interior
    support except the ``joints`` (support numbers 1 … n−1, counted from the first end).

    ``StringerLine((L,))`` is a simple span; ``StringerLine(spans, joints=range(1, n))``
    is a row of simple spans; ``StringerLine(spans)`` is fully continuous.
    """

    spans: tuple[float, ...]
    joints: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        spans = tuple(float(s) for s in np.atleast_1d(np.asarray(self.spans, dtype=float)))
        if not spans:
            raise InputError("spans", self.spans, "at least one span")
        for index, span in enumerate(spans):
            if not np.isfinite(span) or span <= 0.0:
                raise InputError(f"spans[{index}]", span, "a positive, finite length (m)")
        joints = tuple(sorted({int(j) for j in self.joints}))
        if joints and len(spans) == 1:
            raise InputError("joints", list(joints), "none: a single span has no interior support")
        for joint in joints:
            if not 1 <= joint <= len(spans) - 1:
                raise InputError(
                    "joints", joint, f"an interior support number from 1 to {len(spans) - 1}"
                )
        object.__setattr__(self, "spans", spans)
        object.__setattr__(self, "joints", joints)

    @property
    def supports(self) -> FloatArray:
        """Positions of all supports (m), both ends included."""
        return np.concatenate(([0.0], np.cumsum(self.spans)))

    @property
    def length(self) -> float:
        """Overall length (m)."""
        return float(sum(self.spans))

    def pieces(self) -> list[tuple[int, int]]:
        """The continuous stringer runs, as (first span, last span + 1)."""
        cuts = [0, *self.joints, len(self.spans)]
        return list(itertools.pairwise(cuts))

    def influence(self, section: float, positions: ArrayLike) -> Influence:
        """Shear, moment and ``EI`` × deflection at ``section`` (m from the first end) for a
        unit downward load at each of ``positions`` (m); zero for loads off the line."""
        length = self.length
        if not 0.0 <= section <= length:
            raise InputError("section", section, f"a position on the line, 0 to {length:g} m")
        x = np.asarray(positions, dtype=float)
        moment = np.zeros_like(x)
        shear = np.zeros_like(x)
        deflection = np.zeros_like(x)
        supports = self.supports
        for first, end in self.pieces():
            start, stop = supports[first], supports[end]
            last_piece = end == len(self.spans)
            if not (start <= section < stop or (last_piece and section == stop)):
                continue
            on = (x > start) & (x < stop)
            m, v, d = _continuous(supports[first : end + 1] - start, section - start, x[on] - start)
            moment[on], shear[on], deflection[on] = m, v, d
        return Influence(moment=moment, shear=shear, deflection_times_ei=deflection)


@dataclass(frozen=True)
class Influence:
    """Influence ordinates at one section (per newton of load): moment (m), shear (-) and
    ``EI`` × deflection (m³)."""

    moment: FloatArray
    shear: FloatArray
    deflection_times_ei: FloatArray


def _simple(a: FloatArray, b: FloatArray, length: float) -> tuple[FloatArray, ...]:
    """Moment, shear just right of ``a`` and ``EI`` × downward deflection at ``a`` of a simple
    beam of ``length`` under a unit load at ``b`` (both broadcast)."""
    a, b = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    moment = np.where(a <= b, a * (length - b), b * (length - a)) / length
    shear = np.where(b > a, (length - b) / length, -b / length)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    far = length - hi
    deflection = lo * far * (length**2 - far**2 - lo**2) / (6.0 * length)
    return moment, shear, deflection


def _continuous(
    supports: FloatArray, section: float, positions: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Influence ordinates of a beam continuous over ``supports`` (from 0 to its length):
    the simple beam over the whole length less the redundant interior reactions."""
    length = float(supports[-1])
    interior = supports[1:-1]
    moment, shear, deflection = _simple(np.asarray(section), positions, length)
    if interior.size == 0:
        return moment, shear, deflection
    flexibility = _simple(interior[:, None], interior[None, :], length)[2]
    at_supports = _simple(interior[:, None], positions[None, :], length)[2]
    reactions = np.linalg.solve(flexibility, at_supports)  # upward, per unit load
    m_r, v_r, d_r = _simple(np.asarray(section), interior, length)
    return (
        moment - m_r @ reactions,
        shear - v_r @ reactions,
        deflection - d_r @ reactions,
    )


@dataclass(frozen=True)
class SectionEnvelope:
    """Extremes at one section under the rolling loads: shear (N), moment (N m) and ``EI``
    × deflection (N m³, downward positive), and the position of the front wheel (m from
    the first end of the line) at which each occurs."""

    shear_min: float
    shear_max: float
    moment_min: float
    moment_max: float
    deflection_min_times_ei: float
    deflection_max_times_ei: float
    fronts: dict[str, float]

    def deflection(self, flexural_rigidity: float) -> tuple[float, float]:
        """The smallest and largest deflection (m, downward positive) for a chord of
        flexural rigidity ``EI`` (N m²)."""
        if flexural_rigidity <= 0.0:
            raise InputError("flexural_rigidity", flexural_rigidity, "a positive EI (N m^2)")
        return (
            self.deflection_min_times_ei / flexural_rigidity,
            self.deflection_max_times_ei / flexural_rigidity,
        )


def rolling_envelope(
    line: StringerLine,
    section: float,
    loads: ArrayLike,
    distances: ArrayLike,
    resolution: float = 0.0025,
    wheels_at_section: bool = True,
) -> SectionEnvelope:
    """Roll wheel ``loads`` (N; each ``distances[i]`` m behind the first) across ``line``
    from the first end, the front wheel advancing ``resolution`` m at a time from the first
    support, and keep the extremes at ``section``.

    With ``wheels_at_section`` every wheel is also placed exactly at the section and just
    past it: the moment and shear influence lines peak (or jump) there, so their extremes
    are then exact whatever the step; the deflection's influence line is smooth and the
    step only costs it a second-order error. Without it the train moves in steps only, as
    a hand or tabular calculation would.
    """
    p = np.asarray(loads, dtype=float).ravel()
    d = np.asarray(distances, dtype=float).ravel()
    if p.size == 0 or p.size != d.size:
        raise InputError("loads", p.size, f"one load per distance ({d.size}), at least one")
    if not np.all(np.isfinite(p)):
        raise InputError("loads", p.tolist(), "finite wheel loads (N)")
    if not np.all(np.isfinite(d)) or np.any(d < 0.0):
        raise InputError("distances", d.tolist(), "finite distances behind the first wheel, >= 0")
    if not np.isfinite(resolution) or resolution <= 0.0:
        raise InputError("resolution", resolution, "a positive step (m)")
    fronts = np.arange(0.0, line.length + d.max() + resolution, resolution)
    if wheels_at_section:
        nudge = 1e-9 * line.length
        fronts = np.sort(np.concatenate([fronts, section + d, section + d + nudge]))
    positions = fronts[:, None] - d[None, :]
    ordinates = line.influence(section, positions.ravel())
    totals = {
        "shear": ordinates.shear.reshape(positions.shape) @ p,
        "moment": ordinates.moment.reshape(positions.shape) @ p,
        "deflection": ordinates.deflection_times_ei.reshape(positions.shape) @ p,
    }
    where: dict[str, float] = {}
    for name, values in totals.items():
        where[f"{name}_min"] = float(fronts[int(np.argmin(values))])
        where[f"{name}_max"] = float(fronts[int(np.argmax(values))])
    return SectionEnvelope(
        shear_min=float(totals["shear"].min()),
        shear_max=float(totals["shear"].max()),
        moment_min=float(totals["moment"].min()),
        moment_max=float(totals["moment"].max()),
        deflection_min_times_ei=float(totals["deflection"].min()),
        deflection_max_times_ei=float(totals["deflection"].max()),
        fronts=where,
    )


def point_load_deflection(
    load: float,
    length: float,
    modulus: float,
    moment_of_inertia: float,
    coefficient: float = 48.0,
) -> float:
    """``Δ = P L³ / (c E I)``: the deflection under a load at the mid-point of a span (Eq.
    3.1 solved for Δ; ``c = 48`` for a simple span, the thesis's 69 for a stringer continuous
    over one end)."""
    for name, value in (
        ("length", length),
        ("modulus", modulus),
        ("moment_of_inertia", moment_of_inertia),
        ("coefficient", coefficient),
    ):
        if not np.isfinite(value) or value <= 0.0:
            raise InputError(name, value, "a positive, finite value")
    return load * length**3 / (coefficient * modulus * moment_of_inertia)


def chord_static_displacement(
    span: Span,
    wheels: WheelTable,
    static_loads: ArrayLike,
    chord: int,
    section: float | None = None,
    resolution: float = 0.0025,
) -> float:
    """``D_compu`` of Section 3.7.3.1: the largest static deflection (m, downward) at
    ``section`` (default midspan) of ``chord`` (1 or 2) of a simply supported ``span`` as the
    train's static wheel loads roll across it, each rail's load shared between the chords by
    the lever rule of the dynamic model (``γ = d_ρ/d``, :meth:`Span.chord_share`)."""
    if chord not in (1, 2):
        raise InputError("chord", chord, "1 or 2")
    p = np.asarray(static_loads, dtype=float)
    if p.shape != (wheels.count,):
        raise InputError("static_loads", p.shape, f"one load per wheel ({wheels.count})")
    share = np.array([span.chord_share(int(rail)) for rail in wheels.rail])
    on_chord = p * (share if chord == 2 else 1.0 - share)
    distances, index = np.unique(wheels.distance, return_inverse=True)
    per_axle = np.bincount(index, weights=on_chord)
    where = 0.5 * span.length if section is None else section
    envelope = rolling_envelope(
        StringerLine((span.length,)), where, per_axle, distances, resolution
    )
    return envelope.deflection_max_times_ei / span.flexural_rigidity
