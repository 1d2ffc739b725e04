"""Influence lines and load envelopes of any structure, static and dynamic.

:func:`influence_lines` gives the static response of one chord of any
:class:`~railbridge.model.structure.Structure` (rigid, spring or pile-bent supports;
continuous, butted or lapped chords; with or without a track) to a unit axle (1 N, half on
each rail) at every position of a fine grid, the rails' loads shared between the chords exactly
as in the dynamic model. One sparse factorization of ``K`` solves every load position at once;
the moments and shears are then recovered by element equilibrium with the very code that
recovers them from a dynamic run (:meth:`railbridge.results.crossing.Crossing.section` with
``method="equilibrium"``): the static solutions are handed to it as a "run" whose steps are the
load positions, so a point load anywhere in an element is exact. Reactions come from
:meth:`~railbridge.results.crossing.Crossing.support_reaction` the same way.

:func:`static_envelope` rolls an :class:`~railbridge.assess.loads.AxleLoads` over the lines
(both directions), :func:`dead_load_envelope` gives a chord's self weight and
:func:`dynamic_envelope` the extremes of a dynamic crossing; all return an
:class:`~railbridge.assess.envelope.Envelope`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import cast

import numpy as np
import scipy.sparse
import scipy.sparse.linalg
from numpy.typing import ArrayLike, NDArray

from railbridge.assembly.coupled import CoupledSystem, Wheels
from railbridge.assembly.structure import (
    StructureSystem,
    build_structure,
    check_linear,
    rail_shares,
)
from railbridge.assess.envelope import Envelope
from railbridge.assess.loads import STANDARD_GRAVITY, AxleLoads
from railbridge.errors import InputError
from railbridge.model.structure import Structure
from railbridge.results.crossing import Crossing
from railbridge.solve.coupled_loop import Histories

Array = NDArray[np.float64]


@dataclass(frozen=True)
class InfluenceLines:
    """Static response of one chord to a unit axle (1 N, shared between the rails and the
    chords as in the dynamic model) at each of ``positions``.

    Attributes
    ----------
    structure, chord:
        What and which chord (1 or 2).
    positions:
        ``(P,)`` x of the axle (m from the structure's start); over the approaches too if there
        is a track. Every node and every section (and just either side of it) is among them.
    sections:
        ``(S,)`` x of the sections: by default every node of the chords and a point just left
        of each interior support (:data:`LEFT_OF_SUPPORT`), where the shear of the span on the
        left ends.
    moment, shear, deflection:
        ``(S, P)``: N·m, N and m per N (sagging, left part pushed up and downward positive);
        the shear of the element to the right of the section (at the far end, the left).
    reaction:
        ``(supports, P)`` per N: the force each support carries up from this chord.
    resolution:
        The grid step the lines were made with (m); :func:`static_envelope` steps the loads
        by it.
    """

    structure: Structure
    chord: int
    positions: Array
    sections: Array
    moment: Array
    shear: Array
    deflection: Array
    reaction: Array
    resolution: float = 0.01


@dataclass(frozen=True)
class _Static:
    """The two parts of a coupled system that recovering forces needs."""

    structure: StructureSystem
    wheels: Wheels


@dataclass(frozen=True)
class _StaticRun(Crossing):
    """Static solutions seen as a crossing: step ``k`` is the load at ``positions[k]`` (the
    "time" at unit speed), its contact forces constant."""

    unit_force: Array = field(default_factory=lambda: np.zeros((0, 0)))

    def contact_force(self) -> Array:
        return self.unit_force


def _check_resolution(resolution: float) -> float:
    """``resolution`` as a positive float, else one line naming it."""
    if not isinstance(resolution, int | float) or not math.isfinite(resolution) or resolution <= 0:
        raise InputError("resolution", resolution, "a positive step (m)")
    return float(resolution)


#: How far left of an interior support the default sections add one (× the structure's length):
#: the shear jumps there, and a section on the support gives the shear to its right.
LEFT_OF_SUPPORT = 1e-7


def _sections(structure: Structure, sections: ArrayLike | None, nodes: Array) -> Array:
    """The sections asked for, sorted; by default every node of the chords and, just left of
    every interior support, one more (the shear there is the left span's end shear)."""
    if sections is None:
        interior = np.asarray(structure.support_positions[1:-1], dtype=float)
        x = np.concatenate([nodes, interior - LEFT_OF_SUPPORT * structure.length])
    else:
        x = np.atleast_1d(np.asarray(sections, dtype=float))
    length = structure.length
    if x.size == 0 or not np.all(np.isfinite(x)) or np.any((x < 0.0) | (x > length)):
        raise InputError("sections", x.tolist()[:5], f"sections from 0 to {length:g} m")
    return np.asarray(np.unique(x), dtype=float)


#: Load positions solved and recovered together: the static "run" of a block holds
#: ``BLOCK × DOFs`` displacements, so a long structure with its track stays a few tens of MB.
BLOCK = 1024


def _run(
    system: StructureSystem,
    positions: Array,
    shares: Array,
    rails: NDArray[np.int_],
    solve: Callable[[Array], Array],
) -> _StaticRun:
    """Solve ``K u = f`` for a load at every position (``solve``: the factorized ``K``) and
    wrap it."""
    count = positions.size
    wheels = rails.size
    force = 1.0 / wheels
    rows: list[NDArray[np.int_]] = []
    cols: list[NDArray[np.int_]] = []
    vals: list[Array] = []
    for w in range(wheels):
        if system.structure.track is None:
            index, weight = system.weights(positions, np.tile(shares[w], (count, 1)))
        else:
            index, weight = system.wheel_weights(positions, np.full(count, rails[w]))
        rows.append(index.ravel())
        cols.append(np.repeat(np.arange(count), index.shape[1]))
        vals.append(force * weight.ravel())
    load = scipy.sparse.csc_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
        shape=(system.size, count),
    )
    solution = solve(load.toarray())
    displacement = np.ascontiguousarray(np.asarray(solution, dtype=float).T)
    zero = np.broadcast_to(np.zeros(1), displacement.shape)
    described = Wheels(
        dof=np.full(wheels, -1),
        rail=rails,
        distance=np.zeros(wheels),
        static_load=np.full(wheels, force),
        unsprung_mass=np.zeros(wheels),
        vehicle=np.zeros(wheels, dtype=int),
        axle=np.zeros(wheels, dtype=int),
        contact_stiffness=np.zeros(wheels),
        contact_damping=np.zeros(wheels),
        shares=shares,
    )
    return _StaticRun(
        system=cast(CoupledSystem, _Static(system, described)),
        speed=1.0,
        time_step=1.0,
        histories=Histories(
            time=positions,
            displacement=displacement,
            velocity=zero,
            acceleration=zero,
        ),
        unit_force=np.full((count, wheels), force),
    )


def _grid(lo: float, hi: float, resolution: float, extra: list[Array], length: float) -> Array:
    """Positions from ``lo`` to ``hi`` at most ``resolution`` apart, with the ``extra`` points
    (nodes, sections and either side of them) that lie in that range, sorted and unique."""
    steps = max(1, math.ceil((hi - lo) / resolution))
    points = [lo + (hi - lo) * np.arange(steps + 1) / steps, *extra]
    x = np.unique(np.concatenate(points))
    return np.asarray(x[(x >= lo - 1e-12 * max(1.0, length)) & (x <= hi)], dtype=float)


def _lines(
    structure: Structure,
    chord: int,
    sections: ArrayLike | None,
    resolution: float,
    on_chord: bool,
) -> InfluenceLines:
    """The lines of a unit axle (half on each rail), or with ``on_chord`` of a unit load on
    rail 1 alone (the caller places rail 1 over the chord and leaves out the track)."""
    if chord not in (1, 2):
        raise InputError("chord", chord, "1 or 2")
    step = _check_resolution(resolution)
    system = build_structure(structure)
    mesh = system.mesh
    x_sections = _sections(structure, sections, mesh.node_positions)
    length = structure.length
    nudge = 1e-9 * max(1.0, length)
    supports = np.asarray(structure.support_positions)
    special = [
        mesh.node_positions,
        x_sections,
        x_sections - nudge,
        x_sections + nudge,
        supports - nudge,
        supports + nudge,
    ]
    if on_chord or structure.track is None:
        lo, hi = 0.0, length
    else:
        lo, hi = float(mesh.rail_nodes[0]), float(mesh.rail_nodes[-1])
        special.append(mesh.rail_nodes)
    positions = _grid(lo, hi, step, special, length)
    rails = np.array([1]) if on_chord else np.array([1, 2])
    shares = rail_shares(structure, rails)
    check_linear(system, "influence lines")
    solve = scipy.sparse.linalg.splu(system.stiffness.tocsc()).solve
    blocks: list[tuple[Array, Array, Array, Array]] = []
    for first in range(0, positions.size, BLOCK):
        run = _run(system, positions[first : first + BLOCK], shares, rails, solve)
        force = run.unit_force
        blocks.append(
            (
                np.array(
                    [
                        run.section(s, "moment", chord, method="equilibrium", force=force)
                        for s in x_sections
                    ]
                ),
                np.array(
                    [
                        run.section(s, "shear", chord, method="equilibrium", force=force)
                        for s in x_sections
                    ]
                ),
                np.array([run.section(s, "deflection", chord) for s in x_sections]),
                np.array([run.support_reaction(k, chord) for k in range(len(structure.supports))]),
            )
        )
    moment, shear, deflection, reaction = (
        np.concatenate([block[k] for block in blocks], axis=1) for k in range(4)
    )
    return InfluenceLines(
        structure=structure,
        chord=chord,
        positions=positions,
        sections=x_sections,
        moment=moment,
        shear=shear,
        deflection=deflection,
        reaction=reaction,
        resolution=step,
    )


def influence_lines(
    structure: Structure,
    chord: int = 1,
    sections: ArrayLike | None = None,
    resolution: float = 0.01,
) -> InfluenceLines:
    """The influence lines of ``chord`` at ``sections`` (default every node of the chords
    and just left of each interior support) for a unit axle at positions ``resolution`` m
    apart (plus every node, section and support), over the approaches too when the structure
    has a track."""
    return _lines(structure, chord, sections, resolution, on_chord=False)


def _cumulative(x: Array, y: Array) -> Array:
    """The running trapezoid integral of ``y`` over ``x`` (0 at the first point)."""
    return np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(x))])


def _axle_sum(
    fronts: Array, x: Array, eta: Array, loads: Array, offsets: Array, direction: float
) -> Array:
    """``Σ P_i η(f - d o_i)`` at every (sorted) front ``f``, axle by axle over only the fronts
    that put that axle on the line: the work grows with the axles times the line's length,
    not times the train's, so a long consist costs little more than a short one."""
    total = np.zeros(fronts.size)
    lo, hi = float(x[0]), float(x[-1])
    for load, offset in zip(loads, offsets, strict=True):
        first = int(np.searchsorted(fronts, lo + direction * offset, side="left"))
        last = int(np.searchsorted(fronts, hi + direction * offset, side="right"))
        if last > first:
            where = fronts[first:last] - direction * offset
            total[first:last] += load * np.interp(where, x, eta)
    return total


def _extremes(
    x: Array, rows: Array, special: Array, loads: AxleLoads, step: float, both: bool
) -> tuple[Array, Array]:
    """Least and largest of each row's response to ``loads`` rolled over it."""
    p = np.asarray(loads.loads)
    o = np.asarray(loads.offsets)
    q = loads.uniform
    behind = loads.uniform_start + (loads.uniform_length if q > 0 else 0.0)
    extent = (
        loads.length
        if q == 0.0
        else (loads.uniform_start if math.isinf(loads.uniform_length) else behind)
    )
    lo, hi = float(x[0]), float(x[-1])
    nudge = 1e-9 * max(1.0, hi - lo)
    least = np.zeros(rows.shape[0])
    largest = np.zeros(rows.shape[0])
    for direction in (1.0, -1.0) if both else (1.0,):
        if direction > 0:
            base = np.arange(lo, hi + extent + step, step)
        else:
            base = np.arange(lo - extent - step, hi + step, step)
        for j, eta in enumerate(rows):
            s = special[j]
            fronts = np.sort(
                np.concatenate(
                    [base, s + direction * o, s + direction * o + nudge, s + direction * o - nudge]
                )
            )
            total = _axle_sum(fronts, x, eta, p, o, direction)
            if q > 0.0:
                if not loads.patterned:
                    whole = _cumulative(x, eta)
                    near = fronts - direction * loads.uniform_start
                    far = fronts - direction * (loads.uniform_start + loads.uniform_length)
                    a, b = np.minimum(near, far), np.maximum(near, far)
                    uniform = np.interp(b, x, whole) - np.interp(a, x, whole)
                    high = low = total + q * uniform
                else:
                    values = []
                    for part in (np.maximum(eta, 0.0), np.minimum(eta, 0.0)):
                        c = _cumulative(x, part)
                        ahead = fronts + direction * loads.uniform_ahead
                        back = fronts - direction * loads.uniform_start
                        if direction > 0:
                            extra = (c[-1] - np.interp(ahead, x, c)) + np.interp(back, x, c)
                        else:
                            extra = np.interp(ahead, x, c) + (c[-1] - np.interp(back, x, c))
                        values.append(total + q * extra)
                    high, low = values
            else:
                high = low = total
            least[j] = min(least[j], float(np.min(low)))
            largest[j] = max(largest[j], float(np.max(high)))
    return least, largest


def static_envelope(
    lines: InfluenceLines, loads: AxleLoads, both_directions: bool = True
) -> Envelope:
    """The envelope of ``loads`` rolled over ``lines`` (both ways if ``both_directions``).

    The loads advance by the lines' resolution, and every axle is also placed exactly at each
    section and just either side of it, where the moment's line peaks and the shear's jumps:
    those extremes are then exact for a piecewise-linear line whatever the step. A uniform load
    adds the integral of the ordinates under it; a patterned one (LM71) only the parts of the
    unfavourable sign ahead of and behind the axles."""
    if not isinstance(loads, AxleLoads):
        raise InputError("loads", loads, "an AxleLoads (railbridge.assess.loads)")
    structure = lines.structure
    supports = np.asarray(structure.support_positions)
    x, step = lines.positions, lines.resolution
    results = {}
    for name, rows, special in (
        ("moment", lines.moment, lines.sections),
        ("shear", lines.shear, lines.sections),
        ("deflection", lines.deflection, lines.sections),
        ("reaction", lines.reaction, supports),
    ):
        results[name] = _extremes(x, rows, special, loads, step, both_directions)
    return Envelope(
        name=loads.name,
        chord=lines.chord,
        sections=lines.sections,
        moment=results["moment"],
        shear=results["shear"],
        deflection=results["deflection"],
        reaction=results["reaction"],
        spans=structure.spans,
        support_positions=structure.support_positions,
    )


def dead_load_envelope(
    structure: Structure,
    chord: int = 1,
    sections: ArrayLike | None = None,
    gravity: float = STANDARD_GRAVITY,
    extra: float = 0.0,
    resolution: float = 0.005,
) -> Envelope:
    """The chord's self weight ``mass_per_length × g`` (per span) plus ``extra`` N/m, as a
    static load on that chord alone (least == largest).

    It is the integral of the chord's own influence lines (a unit load on the chord, not
    through the rails) times the weight, on a grid of ``resolution`` m. A track, if any, is
    left out: its rails would carry a small part of the chord's weight through the deck."""
    if not isinstance(gravity, int | float) or not math.isfinite(gravity) or gravity <= 0:
        raise InputError("gravity", gravity, "a positive acceleration (m/s^2)")
    if not isinstance(extra, int | float) or not math.isfinite(extra) or extra < 0:
        raise InputError("extra", extra, "a load >= 0 (N/m)")
    if chord not in (1, 2):
        raise InputError("chord", chord, "1 or 2")
    # The load on this chord alone: rail 1 moved over it (rail offsets only share loads), so
    # that the load vector and the loads that go straight into a rigid support agree.
    spacing = structure.chord_spacing
    over = (0.0, spacing) if chord == 1 else (spacing, 0.0)
    bare = replace(structure, track=None, rail_offsets=over)
    lines = _lines(bare, chord, sections, resolution, on_chord=True)
    x = lines.positions
    supports = np.asarray(structure.support_positions)
    span = np.clip(np.searchsorted(supports, x, side="right") - 1, 0, len(structure.spans) - 1)
    mass = np.asarray(structure.chords[chord - 1].mass_per_length)[span]
    weight = mass * gravity + extra

    def total(rows: Array) -> tuple[Array, Array]:
        values = np.array([_cumulative(x, row * weight)[-1] for row in rows])
        return values, values.copy()

    return Envelope(
        name="dead load",
        chord=chord,
        sections=lines.sections,
        moment=total(lines.moment),
        shear=total(lines.shear),
        deflection=total(lines.deflection),
        reaction=total(lines.reaction),
        spans=structure.spans,
        support_positions=structure.support_positions,
    )


def dynamic_envelope(
    crossing: Crossing, chord: int = 1, sections: ArrayLike | None = None
) -> Envelope:
    """The extremes of a dynamic crossing on ``chord``: moment and shear by element
    equilibrium (:meth:`Crossing.section`, ``method="equilibrium"``), deflection, and the
    support forces (:meth:`Crossing.support_reaction`)."""
    if chord not in (1, 2):
        raise InputError("chord", chord, "1 or 2")
    system = crossing.system.structure
    structure = system.structure
    x = _sections(structure, sections, system.mesh.node_positions)
    force = crossing.contact_force()

    def pair(histories: list[Array]) -> tuple[Array, Array]:
        return (
            np.array([float(np.min(h)) for h in histories]),
            np.array([float(np.max(h)) for h in histories]),
        )

    moment = pair(
        [crossing.section(s, "moment", chord, method="equilibrium", force=force) for s in x]
    )
    shear = pair(
        [crossing.section(s, "shear", chord, method="equilibrium", force=force) for s in x]
    )
    _, low, high = crossing.envelope(x, "deflection", chord)
    reaction = pair([crossing.support_reaction(k, chord) for k in range(len(structure.supports))])
    return Envelope(
        name=f"dynamic at {crossing.speed:.4g} m/s",
        chord=chord,
        sections=x,
        moment=moment,
        shear=shear,
        deflection=(low, high),
        reaction=reaction,
        spans=structure.spans,
        support_positions=structure.support_positions,
    )


def scaled(envelope: Envelope, factor: float, name: str) -> Envelope:
    """``envelope`` times ``factor``, e.g. ``1 + I`` for a code impact ``I``."""
    return envelope.scaled(factor, name)


__all__ = [
    "InfluenceLines",
    "dead_load_envelope",
    "dynamic_envelope",
    "influence_lines",
    "scaled",
    "static_envelope",
]
