"""The result of one crossing of a coupled structure–train system, and what follows from it.

Everything here is computed from the recorded histories after the time loop: the contact
force of every wheel, any quantity (deflection, slope, moment, shear; and their velocities or
accelerations) at any section of either chord, and low-pass filtered versions of all of
them, as the field instruments saw them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.signal
from numpy.typing import NDArray

from railbridge.assembly import beam
from railbridge.assembly.coupled import CoupledSystem
from railbridge.assembly.laws import LINEAR, contact_history, wedge_history
from railbridge.assembly.structure import QUANTITIES, StructureSystem, locate
from railbridge.errors import InputError
from railbridge.model.crossing import Section
from railbridge.solve.coupled_loop import CHUNK, Histories
from railbridge.solve.excitation import tabulate

Array = NDArray[np.float64]

#: Default low-pass band (Hz) for accelerations and forces.
DEFAULT_CUTOFF = 60.0

#: The filter :func:`lowpass` applies, as the outputs name it.
FILTER = "zero-phase 4th-order Butterworth low-pass (scipy.signal.sosfiltfilt)"


def lowpass(history: Array, time_step: float, cutoff: float = DEFAULT_CUTOFF) -> Array:
    """Zero-phase 4th-order Butterworth low-pass along axis 0 (``scipy.signal.sosfiltfilt``).

    The filter is run forwards and backwards, so the passband has no phase lag and an
    effective order of 8; the cut-off must lie below the Nyquist frequency ``1/(2Δt)``.
    """
    nyquist = 0.5 / time_step
    if not 0.0 < cutoff < nyquist:
        raise InputError("cutoff", cutoff, f"a frequency between 0 and {nyquist:g} Hz")
    sos = scipy.signal.butter(4, cutoff, btype="low", fs=1.0 / time_step, output="sos")
    data = np.asarray(history, dtype=float)
    if data.shape[0] <= 27:  # sosfiltfilt's default padding needs more samples
        return data.copy()
    return np.asarray(scipy.signal.sosfiltfilt(sos, data, axis=0), dtype=float)


@dataclass(frozen=True)
class Separation:
    """An interval in which one wheel was off the rail: its contact force was negative (a
    linear contact, which holds the wheel on: the separation is reported, not simulated)
    or zero (a contact that separates: the wheel flew).

    ``least_force`` is the least force in the interval (0 for a flight); ``landing_force``
    the largest force within :data:`LANDING_WINDOW` after it (0 when the run ended first).
    """

    wheel: int
    start: float
    end: float
    position: float
    least_force: float
    landing_force: float = 0.0

    @property
    def duration(self) -> float:
        """``end - start`` (s)."""
        return self.end - self.start


#: How long after a wheel lands its impact force is looked for (s): a few periods of the
#: wheel on its contact (about 200 Hz for a freight wheelset on Hertz contact).
LANDING_WINDOW = 0.02


@dataclass(frozen=True)
class Crossing:
    """One crossing: the system, the speed and the histories of every degree of freedom, and
    the named sections (:class:`~railbridge.model.crossing.Section`) that :meth:`section`
    and :meth:`named` know by name."""

    system: CoupledSystem
    speed: float
    time_step: float
    histories: Histories
    sections: tuple[Section, ...] = ()

    def named(self, name: str) -> Section:
        """The named section ``name``."""
        for section in self.sections:
            if section.name == name:
                return section
        names = ", ".join(section.name for section in self.sections) or "none are defined"
        raise InputError("section", name, f"a named section ({names})")

    @property
    def time(self) -> Array:
        """``(steps + 1,)`` times (s)."""
        return self.histories.time

    def dof(self, label: str, kind: str = "displacement") -> Array:
        """The history of the degree of freedom labelled ``label``."""
        return np.asarray(getattr(self.histories, kind)[:, self.system.dofs.index(label)])

    def contact_force(self) -> Array:
        """``(steps + 1, wheels)``: each wheel's force on the rail (N, downward positive).

        ``F_i = P_i + k_c (z_w - N_iᵀ u - r_i) + c_c (ż_w - N_iᵀ u̇ - ṙ_i)`` (see
        :mod:`railbridge.assembly.coupled`; ``r_i`` the irregularity the wheel rolls over);
        ``P_i`` for a moving force.
        """
        system = self.system
        wheels = system.wheels
        steps = self.time.size
        force = np.empty((steps, wheels.count))
        if wheels.law != LINEAR:
            return self._nonlinear_contact_force()
        has = wheels.dof >= 0
        z = self.histories.displacement
        zdot = self.histories.velocity
        for first in range(0, steps, CHUNK):
            count = min(CHUNK, steps - first)
            rows = slice(first, first + count)
            table = tabulate(system, self.speed, self.time_step, first, count)
            rail = _contact_values(z[rows], table.index, table.weight)
            rate = _contact_values(zdot[rows], table.index, table.weight)
            compression = np.where(has, z[rows][:, np.maximum(wheels.dof, 0)], 0.0) - rail
            compression_rate = np.where(has, zdot[rows][:, np.maximum(wheels.dof, 0)], 0.0) - rate
            force[rows] = (
                wheels.static_load
                + wheels.contact_stiffness * compression
                + wheels.contact_damping * compression_rate
                - table.irregular_load
            )
        return force

    def _nonlinear_contact_force(self) -> Array:
        """:meth:`contact_force` under a contact law that separates: the law
        (:func:`railbridge.assembly.laws.contact`) at each wheel's compression and rate."""
        system = self.system
        wheels = system.wheels
        steps = self.time.size
        on = wheels.dof >= 0
        laws = system.element_laws()
        force = np.broadcast_to(wheels.static_load, (steps, wheels.count)).copy()
        z = self.histories.displacement
        zdot = self.histories.velocity
        dof = wheels.dof[on]
        for first in range(0, steps, CHUNK):
            count = min(CHUNK, steps - first)
            rows = slice(first, first + count)
            table = tabulate(system, self.speed, self.time_step, first, count)
            rail = _contact_values(z[rows], table.index, table.weight)[:, on]
            rate = _contact_values(zdot[rows], table.index, table.weight)[:, on]
            compression = z[rows][:, dof] - rail - table.elevation[:, on]
            compression_rate = zdot[rows][:, dof] - rate - table.elevation_rate[:, on]
            force[rows, on] = contact_history(
                laws,
                np.ascontiguousarray(compression),
                np.ascontiguousarray(compression_rate),
            )
        return force

    def wedge_strokes(self) -> Array:
        """``(steps + 1, wedges)``: each friction wedge's stroke, compression positive (m),
        from static equilibrium (:attr:`~railbridge.assembly.coupled.CoupledSystem.wedges`
        names them)."""
        wedges = self.system.wedges
        z = self.histories.displacement
        return np.asarray(np.einsum("tep,ep->te", z[:, wedges.dofs], wedges.lever), dtype=float)

    def wedge_forces(self) -> Array:
        """``(steps + 1, wedges)``: each wedge's friction force on the bolster (N, resisting
        compression positive), replayed along its stroke exactly as the solver stepped it
        (:func:`railbridge.assembly.laws.wedge_history`)."""
        if self.system.wedges.count == 0:
            return np.zeros((self.time.size, 0))
        return np.asarray(
            wedge_history(self.system.element_laws(), np.ascontiguousarray(self.wedge_strokes())),
            dtype=float,
        )

    def spring_strokes(self) -> Array:
        """``(steps + 1, springs)``: each suspension spring's compression from static
        equilibrium (m; :attr:`~railbridge.assembly.coupled.CoupledSystem.springs` names
        them)."""
        return self._springs(self.histories.displacement)

    def spring_forces(self) -> Array:
        """``(steps + 1, springs)``: each suspension spring and damper's force, its static
        force included (N, compression positive): ``F = F₀ + k s + c ṡ``."""
        springs = self.system.springs
        stiffness = np.array([row.stiffness for row in springs], dtype=float)
        damping = np.array([row.damping for row in springs], dtype=float)
        static = np.array([row.static for row in springs], dtype=float)
        return np.asarray(
            static
            + stiffness * self._springs(self.histories.displacement)
            + damping * self._springs(self.histories.velocity),
            dtype=float,
        )

    def _springs(self, values: Array) -> Array:
        springs = self.system.springs
        out = np.zeros((values.shape[0], len(springs)))
        for k, row in enumerate(springs):
            out[:, k] = values[:, list(row.dofs)] @ np.asarray(row.lever, dtype=float)
        return out

    def irregularity_seen(self) -> Array:
        """``(steps + 1, wheels)``: the irregularity ``r_i`` each wheel rolled over (m,
        downward positive): the rail profile under it and any flat on its tread."""
        steps = self.time.size
        seen = np.zeros((steps, self.system.wheels.count))
        if self.system.irregularity.is_smooth:
            return seen
        for first in range(0, steps, CHUNK):
            count = min(CHUNK, steps - first)
            table = tabulate(self.system, self.speed, self.time_step, first, count)
            seen[first : first + count] = table.elevation
        return seen

    def envelope(
        self,
        positions: NDArray[np.float64] | None = None,
        quantity: str = "moment",
        chord: int = 1,
        kind: str = "displacement",
    ) -> tuple[Array, Array, Array]:
        """The least and largest value of ``quantity`` over the crossing at every section.

        ``positions`` default to every node of the chords. Returns ``(positions, least,
        largest)``; e.g. ``envelope(quantity="moment")`` is the bending-moment envelope of
        chord 1 (N·m, sagging positive) along the whole structure.
        """
        if chord not in (1, 2):
            raise InputError("chord", chord, "1 or 2")
        structure = self.system.structure
        x = structure.mesh.node_positions if positions is None else np.asarray(positions)
        length = structure.structure.length
        if np.any((x < 0.0) | (x > length)):
            raise InputError("positions", "outside", f"sections from 0 to {length:g} m")
        shares = np.tile([1.0, 0.0] if chord == 1 else [0.0, 1.0], (x.size, 1))
        index, weight = structure.weights(x, shares, quantity)
        values = getattr(self.histories, kind)
        least = np.full(x.size, np.inf)
        largest = np.full(x.size, -np.inf)
        for first in range(0, values.shape[0], CHUNK):
            block = values[first : first + CHUNK]
            history = np.einsum("tsp,sp->ts", block[:, index], weight)
            least = np.minimum(least, history.min(axis=0))
            largest = np.maximum(largest, history.max(axis=0))
        return np.asarray(x, dtype=float), least, largest

    def support_reaction(self, support: int, chord: int = 1) -> Array:
        """The history of the force (N, upward) with which support ``support`` (0 at the
        start of the structure) holds ``chord`` up: the vertical load that support carries.

        A rigid support's reaction is the load applied on its fixed degree of freedom less
        ``K_f u + C_f u̇ + M_f ü`` (the fixed rows of the structure's matrices, inertia
        included); a spring's is ``k w + c ẇ``; a pile bent's the force in its piles,
        ``k q + c q̇`` of its cap (or of the chord over it, with a rigid seat), the bilinear
        spring's force where it has play.
        """
        structure = self.system.structure
        described = structure.structure
        if not 0 <= support < len(described.supports):
            raise InputError("support", support, f"0 to {len(described.supports) - 1}")
        if chord not in (1, 2):
            raise InputError("chord", chord, "1 or 2")
        kind = described.supports[support].kind
        spec = described.supports[support]
        node = int(structure.mesh.support_nodes[support])
        numbering = structure.numbering
        u, v, a = self.histories.displacement, self.histories.velocity, self.histories.acceleration
        if kind == "free":
            return np.zeros(self.time.size)
        if kind == "rigid":
            number = int(numbering.deflection[chord - 1, node])
            row = int(np.flatnonzero(numbering.fixed == number)[0])
            s = structure.size
            inner = (
                structure.fixed_coupling[row] @ u[:, :s].T
                + structure.fixed_damping[row] @ v[:, :s].T
                + structure.fixed_mass[row] @ a[:, :s].T
            )
            wheels = self.system.wheels
            positions = wheels.positions(self.time, self.speed)
            index, weight = structure.fixed_weights(
                positions.ravel(), np.broadcast_to(wheels.rail, positions.shape).ravel()
            )
            here = (index == row).reshape(*positions.shape, -1)
            share = np.sum(np.where(here, weight.reshape(*positions.shape, -1), 0.0), axis=2)
            applied = np.sum(share * self.contact_force(), axis=1)
            return np.asarray(applied - np.asarray(inner).ravel(), dtype=float)
        if spec.has_cap:
            number = int(numbering.cap[chord - 1, support])
        else:
            number = int(numbering.deflection[chord - 1, node])
        dof = int(structure.free_index[number])
        force = spec.seated_stiffness * u[:, dof] + spec.damping * v[:, dof]
        seats = structure.seats
        here = np.flatnonzero((seats.support == support) & (seats.chord == chord))
        for element in here:  # the part of the spring outside its play
            settlement = u[:, dof]
            taken = np.zeros_like(settlement)
            if seats.held[element]:  # the largest settlement so far, up to the play
                taken = np.clip(np.maximum.accumulate(settlement), 0.0, seats.play[element])
            force = force + seats.stiffness[element] * (
                np.maximum(0.0, settlement - seats.play[element])
                + np.minimum(0.0, settlement - taken)
            )
        return np.asarray(force, dtype=float)

    def separations(self, force: Array | None = None) -> list[Separation]:
        """Every interval in which a wheel was off the rail (:class:`Separation`): under the
        linear contact, a negative force (the spring pulls, so the wheel would really have
        left the rail; the law does not let it); under a law that separates, a zero force
        (the wheel flew). ``force`` reuses a computed :meth:`contact_force`."""
        values = self.contact_force() if force is None else force
        flies = self.system.wheels.law != LINEAR
        coupled = self.system.wheels.dof >= 0
        negative = (values <= 0.0) & coupled if flies else values < 0.0
        window = max(1, round(LANDING_WINDOW / self.time_step))
        found = []
        positions = self.system.wheels.positions(self.time, self.speed)
        for wheel in np.flatnonzero(np.any(negative, axis=0)):
            edges = np.diff(np.concatenate([[0], negative[:, wheel].astype(int), [0]]))
            for start, stop in zip(
                np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True
            ):
                found.append(
                    Separation(
                        wheel=int(wheel),
                        start=float(self.time[start]),
                        end=float(self.time[stop - 1]),
                        position=float(positions[start, wheel]),
                        least_force=float(values[start:stop, wheel].min()),
                        landing_force=float(values[stop : stop + window, wheel].max(initial=0.0)),
                    )
                )
        return found

    def section(
        self,
        where: float | str | Section,
        quantity: str = "deflection",
        chord: int = 1,
        kind: str = "displacement",
        rail: int | None = None,
        method: str = "curvature",
        force: Array | None = None,
    ) -> Array:
        """The history of ``quantity`` at a section of ``chord`` (or of ``rail``).

        ``where`` is ``x`` (m from the structure's start), a
        :class:`~railbridge.model.crossing.Section` or the name of one of :attr:`sections`.
        ``kind`` ``"velocity"`` or ``"acceleration"`` takes the same quantity's rate; e.g.
        ``section(x, "deflection", kind="acceleration")`` is the chord's vertical
        acceleration there, ``section(x, "moment")`` its bending moment (N·m, sagging
        positive). ``rail`` 1 or 2 (a structure with a track) takes that rail beam's quantity
        instead of the chord's. Moment and shear are, with ``method``:

        - ``"curvature"``: ``-EI w''`` and ``-(EI w'')'`` of the element holding ``x`` (the
          element to the right of a node): linear and constant within an element, so they
          converge slowly near a point load;
        - ``"equilibrium"``: recovered from that element's equilibrium (only for moment and
          shear of the displacement): its end forces ``K_e u_e`` less the nodal equivalent
          of everything else on it (inertia ``m ü`` and mass-proportional damping, a
          foundation or the deck, the wheels' contact forces), then the free body from its
          left end to ``x``. Exact for static loads anywhere on an element.

        ``force`` reuses a computed :meth:`contact_force` (``"equilibrium"`` only).
        """
        position = self._position(where)
        if method not in METHODS:
            raise InputError("method", method, f"one of {', '.join(METHODS)}")
        if method == "equilibrium":
            if quantity not in ("moment", "shear") or kind != "displacement":
                raise InputError(
                    "method", method, "'curvature' unless the quantity is a moment or shear"
                )
            if rail is None and chord not in (1, 2):
                raise InputError("chord", chord, "1 or 2")
            if rail is not None:
                _rail_weights(self.system.structure, position, rail, quantity)  # checks rail
            wheel_force = self.contact_force() if force is None else force
            return _recovered(self, position, quantity, chord, rail, wheel_force)
        values = getattr(self.histories, kind)
        structure = self.system.structure
        if rail is not None:
            index, weight = _rail_weights(structure, position, rail, quantity)
            return np.asarray(values[:, index] @ weight, dtype=float)
        if chord not in (1, 2):
            raise InputError("chord", chord, "1 or 2")
        shares = np.array([[1.0, 0.0]]) if chord == 1 else np.array([[0.0, 1.0]])
        rows, weights = structure.weights([position], shares, quantity)
        return np.asarray(values[:, rows[0]] @ weights[0], dtype=float)

    def support_at(self, section: Section) -> int | None:
        """The support under ``section`` (0 at the structure's start), or ``None``."""
        supports = np.asarray(self.system.structure.structure.support_positions)
        length = self.system.structure.structure.length
        over = np.flatnonzero(np.abs(supports - section.position) <= 1e-9 * length)
        return int(over[0]) if over.size else None

    def section_histories(
        self, sections: tuple[Section, ...] | None = None, cutoff: float = DEFAULT_CUTOFF
    ) -> dict[str, Array]:
        """Every output history of the named ``sections`` (default :attr:`sections`), keyed
        ``NAME/MEMBER/QUANTITY_UNIT`` (SI), in order: for each section and each of its
        chords (``chord1``, ``chord2``) and rails (``rail1``, ``rail2``), ``deflection_m``,
        ``acceleration_m_s2``, ``acceleration_{cutoff}hz_m_s2`` (:func:`lowpass`),
        ``moment_n_m`` and ``shear_n`` (recovered from element equilibrium, see
        :meth:`section`), and, for a chord over a support, ``support_reaction_n``
        (:meth:`support_reaction`)."""
        chosen = self.sections if sections is None else sections
        force = self.contact_force() if chosen else None
        columns: dict[str, Array] = {}
        for section in chosen:
            support = self.support_at(section)
            members: list[tuple[str, int, int | None]] = [
                (f"chord{c}", c, None) for c in section.chords
            ]
            members += [(f"rail{r}", 1, r) for r in section.rails]
            for member, chord, rail in members:
                key = f"{section.name}/{member}"
                acceleration = self.section(section, "deflection", chord, "acceleration", rail)
                columns[f"{key}/deflection_m"] = self.section(
                    section, "deflection", chord, rail=rail
                )
                columns[f"{key}/acceleration_m_s2"] = acceleration
                columns[f"{key}/acceleration_{cutoff:g}hz_m_s2"] = lowpass(
                    acceleration, self.time_step, cutoff
                )
                for quantity, unit in (("moment", "n_m"), ("shear", "n")):
                    columns[f"{key}/{quantity}_{unit}"] = self.section(
                        section, quantity, chord, rail=rail, method="equilibrium", force=force
                    )
                if support is not None and rail is None:
                    columns[f"{key}/support_reaction_n"] = self.support_reaction(support, chord)
        return columns

    def _position(self, where: float | str | Section) -> float:
        """``x`` of a section given by position, :class:`Section` or name; on the structure."""
        if isinstance(where, str):
            where = self.named(where)
        position = float(where.position if isinstance(where, Section) else where)
        length = self.system.structure.structure.length
        if not 0.0 <= position <= length:
            raise InputError("position", position, f"a section from 0 to {length:g} m")
        return position


#: How :meth:`Crossing.section` computes a moment or a shear.
METHODS = ("curvature", "equilibrium")


def _take(values: Array, dofs: NDArray[np.int_]) -> Array:
    """``(steps, 4)``: the histories of an element's degrees of freedom (0 where fixed)."""
    return np.asarray(np.where(dofs >= 0, values[:, np.maximum(dofs, 0)], 0.0), dtype=float)


def _integrals(s: float, h: float) -> tuple[Array, Array]:
    """``∫₀ˢ N dσ`` and ``∫₀ˢ N (s - σ) dσ`` of the Hermite cubics of an element of length
    ``h`` (three-point Gauss–Legendre, exact for these quartics)."""
    points, weights = np.polynomial.legendre.leggauss(3)
    sigma = 0.5 * s * (points + 1.0)
    w = 0.5 * s * weights
    shapes = beam.shape_functions(sigma / h, h)
    return np.asarray(w @ shapes, dtype=float), np.asarray((w * (s - sigma)) @ shapes, dtype=float)


def _free_body(
    ends: Array, load: Array, forces: Array, offsets: Array, s: float, h: float, quantity: str
) -> Array:
    """Moment or shear at ``s`` into an element from the forces on its left end and what
    acts on ``[0, s]``.

    ``ends`` ``(steps, 4)`` are the element's end forces (``K u`` of the beam less the
    nodal equivalent of everything else on it), so ``M(0) = ends[1]`` and ``V(0) = -ends[0]``
    (sagging positive, ``V = dM/dx``); ``load`` ``(steps, 4)`` is the distributed load
    ``q(σ) = N(σ)·load`` (downward), ``forces`` and ``offsets`` ``(steps, wheels)`` the
    point loads on the element (0 where a wheel is elsewhere) and their distances from its
    left end. ``M(s) = M(0) + V(0) s - ∫₀ˢ q (s - σ) dσ - Σ P_i (s - s_i)`` and ``V(s) =
    V(0) - ∫₀ˢ q dσ - Σ P_i`` over the loads at ``s_i ≤ s``: the element to the right of a
    node, as the curvature's sections are.
    """
    first, second = _integrals(s, h)
    before = np.where(offsets <= s + 1e-12 * h, forces, 0.0)
    if quantity == "shear":
        return np.asarray(-ends[:, 0] - load @ first - before.sum(axis=1), dtype=float)
    lever = np.sum(before * (s - offsets), axis=1)
    return np.asarray(ends[:, 1] - ends[:, 0] * s - load @ second - lever, dtype=float)


def _recovered(
    crossing: Crossing,
    position: float,
    quantity: str,
    chord: int,
    rail: int | None,
    force: Array,
) -> Array:
    """Moment or shear at ``position`` from the equilibrium of the element holding it
    (:meth:`Crossing.section` with ``method="equilibrium"``); ``force`` is
    :meth:`Crossing.contact_force`."""
    system = crossing.system.structure
    described = system.structure
    mesh = system.mesh
    track = described.track
    u, v, a = (
        crossing.histories.displacement,
        crossing.histories.velocity,
        crossing.histories.acceleration,
    )
    rayleigh = 2.0 * described.damping_ratio * system.circular_frequency
    wheels = crossing.system.wheels
    positions = wheels.positions(crossing.time, crossing.speed)
    lines = [len(c.lines) for c in described.chords]

    def chord_dofs(c: int, line: int, element: int) -> NDArray[np.int_]:
        return np.asarray(system.element_dofs[c, line, element], dtype=int)

    def deck(r: int, element: int, values: Array) -> Array:
        """``δ`` of rail ``r`` over chord element ``element`` in the Hermite basis."""
        shares = (1.0 - described.chord_share(r + 1), described.chord_share(r + 1))
        rail_element = element + mesh.left_rail_elements
        gap = _take(values, system.rail_element_dofs[r, rail_element])
        for c in range(2):
            span = int(mesh.element_span[element])
            for line in range(lines[c]):
                share = shares[c] * system.line_share[c, line, span]
                gap = gap - share * _take(values, chord_dofs(c, line, element))
        return gap

    if rail is None:
        c = chord - 1
        element_, xi_, _on = locate(mesh.node_positions, [position])
        element = int(element_[0])
        h = float(mesh.element_length[element])
        span = int(mesh.element_span[element])
        spec = described.chords[c]
        unit = beam.foundation_stiffness(1.0, h)
        ends = np.zeros((u.shape[0], 4))
        load = np.zeros((u.shape[0], 4))
        for line in range(lines[c]):
            dofs = chord_dofs(c, line, element)
            share = float(system.line_share[c, line, span])
            mine = -share * spec.foundation(span) * _take(u, dofs)
            if described.mass_model == "consistent":
                mine -= (
                    share
                    * spec.mass_per_length[span]
                    * (_take(a, dofs) + rayleigh * _take(v, dofs))
                )
            if track is not None:
                for r in range(2):
                    gamma = described.chord_share(r + 1)
                    carried = share * (gamma if c == 1 else 1.0 - gamma)
                    mine += carried * (
                        track.deck_stiffness * deck(r, element, u)
                        + track.deck_damping * deck(r, element, v)
                    )
            stiffness = beam.stiffness(float(system.line_rigidity[c, line, span]), h)
            ends += _take(u, dofs) @ stiffness - mine @ unit
            load += mine
        total_share = float(np.sum(system.line_share[c, : lines[c], span]))
        nodes = mesh.node_positions
        carried_by = wheels.shares[:, c] * total_share if track is None else np.zeros(wheels.count)
    else:
        assert track is not None
        r = rail - 1
        element_, xi_, _on = locate(mesh.rail_nodes, [position])
        element = int(element_[0])
        h = float(mesh.rail_element_length[element])
        unit = beam.foundation_stiffness(1.0, h)
        dofs = np.asarray(system.rail_element_dofs[r, element], dtype=int)
        load = -track.rail.mass_per_length * (_take(a, dofs) + rayleigh * _take(v, dofs))
        chord_element = element - mesh.left_rail_elements
        if 0 <= chord_element < mesh.element_span.size:
            load -= track.deck_stiffness * deck(r, chord_element, u) + track.deck_damping * deck(
                r, chord_element, v
            )
        else:
            side = 0 if chord_element < 0 else 1
            load -= track.approach_modulus[side] * _take(u, dofs) + track.approach_damping * _take(
                v, dofs
            )
        stiffness = beam.stiffness(track.rail.flexural_rigidity, h)
        ends = _take(u, dofs) @ stiffness - load @ unit
        nodes = mesh.rail_nodes
        carried_by = (wheels.rail == rail).astype(float)
    where, xi, on = locate(nodes, positions.ravel())
    inside = ((where == element) & on).reshape(positions.shape)
    forces = np.where(inside, force * carried_by, 0.0)
    offsets = xi.reshape(positions.shape) * h
    rows, wheel = np.nonzero(inside)
    shapes = beam.shape_functions(offsets[rows, wheel] / h, h)
    np.add.at(ends, rows, -forces[rows, wheel, None] * shapes)
    return _free_body(ends, load, forces, offsets, float(xi_[0]) * h, h, quantity)


def _rail_weights(
    structure: StructureSystem, position: float, rail: int, quantity: str
) -> tuple[NDArray[np.int_], Array]:
    """Free indices and weights of ``quantity`` of rail beam ``rail`` at ``position``
    (``-EI w''`` and its derivative for moment and shear, as for the chords)."""
    track = structure.structure.track
    if track is None:
        raise InputError("rail", rail, "no rail: the structure has no track")
    if rail not in (1, 2):
        raise InputError("rail", rail, "1 or 2")
    if quantity not in QUANTITIES:
        raise InputError("quantity", quantity, f"one of {', '.join(QUANTITIES)}")
    mesh = structure.mesh
    element, xi, _on = locate(mesh.rail_nodes, [position])
    h = mesh.rail_element_length[element]
    shapes = beam.shape_functions(xi, h, QUANTITIES[quantity])[0]
    if quantity in ("moment", "shear"):
        shapes = -track.rail.flexural_rigidity * shapes
    dofs = structure.rail_element_dofs[rail - 1, int(element[0])]
    return np.where(dofs >= 0, dofs, 0), np.where(dofs >= 0, shapes, 0.0)


def _contact_values(values: Array, index: NDArray[np.int_], weight: Array) -> Array:
    """``N_iᵀ u`` of every wheel at every step of a chunk: ``(steps, wheels)``."""
    steps = np.arange(values.shape[0])[:, None, None]
    return np.asarray(np.sum(values[steps, index] * weight, axis=2), dtype=float)
