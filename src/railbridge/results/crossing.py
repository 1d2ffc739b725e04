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

from railbridge.assembly.coupled import CoupledSystem
from railbridge.errors import InputError
from railbridge.solve.coupled_loop import CHUNK, Histories
from railbridge.solve.excitation import tabulate

Array = NDArray[np.float64]

#: Default low-pass band (Hz) for accelerations and forces.
DEFAULT_CUTOFF = 60.0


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
    """An interval in which one wheel's contact force was negative."""

    wheel: int
    start: float
    end: float
    position: float
    least_force: float


@dataclass(frozen=True)
class Crossing:
    """One crossing: the system, the speed and the histories of every degree of freedom."""

    system: CoupledSystem
    speed: float
    time_step: float
    histories: Histories

    @property
    def time(self) -> Array:
        """``(steps + 1,)`` times (s)."""
        return self.histories.time

    def dof(self, label: str, kind: str = "displacement") -> Array:
        """The history of the degree of freedom labelled ``label``."""
        return np.asarray(getattr(self.histories, kind)[:, self.system.dofs.index(label)])

    def contact_force(self) -> Array:
        """``(steps + 1, wheels)``: each wheel's force on the rail (N, downward positive).

        ``F_i = P_i + k_c (z_w - N_iᵀ u) + c_c (ż_w - N_iᵀ u̇)`` (see
        :mod:`railbridge.assembly.coupled`); ``P_i`` for a moving force.
        """
        system = self.system
        wheels = system.wheels
        steps = self.time.size
        force = np.empty((steps, wheels.count))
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
            )
        return force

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
        ``k q + c q̇`` of its cap (or of the chord over it, with a rigid seat).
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
        return np.asarray(spec.stiffness * u[:, dof] + spec.damping * v[:, dof], dtype=float)

    def separations(self, force: Array | None = None) -> list[Separation]:
        """Every interval in which a wheel's contact force is negative: the contact spring
        pulls, so the wheel would really have left the rail (the linear contact does not
        let it; :mod:`railbridge.assembly.coupled`). ``force`` reuses a computed
        :meth:`contact_force`."""
        values = self.contact_force() if force is None else force
        negative = values < 0.0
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
                    )
                )
        return found

    def section(
        self,
        position: float,
        quantity: str = "deflection",
        chord: int = 1,
        kind: str = "displacement",
    ) -> Array:
        """The history of ``quantity`` at ``position`` (m from the structure's start) of ``chord``.

        ``kind`` ``"velocity"`` or ``"acceleration"`` takes the same quantity's rate; e.g.
        ``section(x, "deflection", kind="acceleration")`` is the chord's vertical
        acceleration there, ``section(x, "moment")`` its bending moment (N·m, sagging
        positive).
        """
        if chord not in (1, 2):
            raise InputError("chord", chord, "1 or 2")
        structure = self.system.structure
        if not 0.0 <= position <= structure.structure.length:
            raise InputError(
                "position", position, f"a section from 0 to {structure.structure.length:g} m"
            )
        shares = np.array([[1.0, 0.0]]) if chord == 1 else np.array([[0.0, 1.0]])
        index, weight = structure.weights([position], shares, quantity)
        values = getattr(self.histories, kind)
        return np.asarray(values[:, index[0]] @ weight[0], dtype=float)


def _contact_values(values: Array, index: NDArray[np.int_], weight: Array) -> Array:
    """``N_iᵀ u`` of every wheel at every step of a chunk: ``(steps, wheels)``."""
    steps = np.arange(values.shape[0])[:, None, None]
    return np.asarray(np.sum(values[steps, index] * weight, axis=2), dtype=float)
