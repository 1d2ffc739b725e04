"""A :class:`~railbridge.model.structure.Structure` as matrices: beam elements, joints, supports.

Numbering. The nodes of both chords lie at the same positions: every span is divided into
its number of equal elements. At every node a chord has one vertical displacement ``w``
(shared by its stringer lines, which carry the same ties) and, for every line, a rotation
``θ``; where a line is butted at a support it has two rotations there (the stringer ends
left and right of the support), joined by a rotational spring if the joint has one. A rigid
support removes ``w`` of its node; a spring adds its stiffness and dashpot to ``w``; a pile
bent with a cap adds a cap degree of freedom per chord, on the piles' axial stiffness and
tied to ``w`` by the bearing spring. Chord 1's degrees of freedom come first, then chord 2's,
then the caps'.

Sign conventions as everywhere in railbridge: deflection and loads downward positive,
sagging moment positive (``M = -EI w''``), shear ``V = dM/dx``.

Each line of a chord takes a share of a load on the chord equal to its share of the chord's
``EI`` in that span, and the chord's mass and foundation are shared the same way; since the
lines have equal deflections at every node, the choice only matters within an element and
vanishes as elements shrink.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, TypeAlias

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg
from numba import njit
from numpy.typing import ArrayLike, NDArray

from railbridge.assembly import beam
from railbridge.assembly.dofs import DofMap
from railbridge.assembly.laws import seat
from railbridge.errors import InputError, SimulationError
from railbridge.model.structure import Structure

Array = NDArray[np.float64]
IndexArray = NDArray[np.int_]
Sparse: TypeAlias = Any  # a scipy.sparse CSR matrix (SciPy ships no type stubs)

#: Quantities a section output can be, with the shape-function derivative each needs.
QUANTITIES = {"deflection": 0, "slope": 1, "moment": 2, "shear": 3}


@dataclass(frozen=True)
class Numbering:
    """Degree-of-freedom numbers of every node, line and cap (over all DOFs, fixed included).

    Attributes
    ----------
    deflection:
        ``(chords, nodes)``: the number of each node's ``w``.
    rotation:
        ``(chords, lines, nodes, 2)``: each line's rotation at each node just left and just
        right of it (equal where the line is continuous); ``-1`` for a line a chord lacks.
    cap:
        ``(chords, supports)``: the cap's number, ``-1`` where a support has none.
    rail_deflection, rail_rotation:
        ``(2, rail nodes)``: each rail's ``w`` and ``θ`` at its nodes (empty without a
        track).
    fixed:
        Numbers of the degrees of freedom a rigid support holds (and the rails' far ends).
    count:
        All degrees of freedom, fixed ones included.
    labels:
        A label for each degree of freedom.
    """

    deflection: IndexArray
    rotation: IndexArray
    cap: IndexArray
    rail_deflection: IndexArray
    rail_rotation: IndexArray
    fixed: IndexArray
    count: int
    labels: tuple[str, ...]


@dataclass(frozen=True)
class Mesh:
    """The elements of the structure (the same for both chords)."""

    node_positions: Array
    support_nodes: IndexArray
    element_span: IndexArray
    element_length: Array
    rail_nodes: Array
    """Rail node positions (empty without a track): the left approach's, the bridge's (the
    chords' nodes) and the right approach's."""

    @property
    def rail_element_length(self) -> Array:
        """Lengths of the rail elements."""
        return np.asarray(np.diff(self.rail_nodes), dtype=float)

    @property
    def left_rail_elements(self) -> int:
        """How many rail elements lie on the left approach."""
        return int(np.count_nonzero(self.rail_nodes < 0.0))

    @property
    def element_start(self) -> Array:
        """``x`` of every element's left node."""
        return np.asarray(self.node_positions[:-1], dtype=float)


def mesh_of(structure: Structure) -> Mesh:
    """The nodes and elements of ``structure``."""
    positions = [0.0]
    spans: list[int] = []
    lengths: list[float] = []
    support_nodes = [0]
    for index, (length, count) in enumerate(
        zip(structure.spans, structure.elements_per_span, strict=True)
    ):
        start = positions[-1]
        h = length / count
        for k in range(1, count + 1):
            positions.append(start + k * h)
            spans.append(index)
            lengths.append(h)
        positions[-1] = start + length
        support_nodes.append(len(positions) - 1)
    rails = np.zeros(0)
    track = structure.track
    if track is not None:
        left, right = track.approach_lengths
        n_left = max(1, math.ceil(left / track.element_length))
        n_right = max(1, math.ceil(right / track.element_length))
        end = positions[-1]
        rails = np.concatenate(
            [
                -left + left * np.arange(n_left) / n_left,
                np.asarray(positions),
                end + right * np.arange(1, n_right + 1) / n_right,
            ]
        )
    return Mesh(
        node_positions=np.asarray(positions),
        support_nodes=np.asarray(support_nodes),
        element_span=np.asarray(spans),
        element_length=np.asarray(lengths),
        rail_nodes=rails,
    )


def number(structure: Structure, mesh: Mesh) -> Numbering:
    """Number every degree of freedom (see the module docstring for the order)."""
    nodes = mesh.node_positions.size
    lines = max(len(chord.lines) for chord in structure.chords)
    deflection = np.full((2, nodes), -1)
    rotation = np.full((2, lines, nodes, 2), -1)
    cap = np.full((2, len(structure.supports)), -1)
    labels: list[str] = []
    fixed: list[int] = []
    support_at = {int(node): k for k, node in enumerate(mesh.support_nodes)}

    def new(label: str) -> int:
        labels.append(label)
        return len(labels) - 1

    for c, chord in enumerate(structure.chords):
        for g, x in enumerate(mesh.node_positions):
            where = f"chord{c + 1}@{x:.4f}"
            deflection[c, g] = new(f"{where}/w")
            support = support_at.get(g, -1)
            if support >= 0 and structure.supports[support].kind == "rigid":
                fixed.append(int(deflection[c, g]))
            interior = 0 < support < len(structure.spans)
            for line_index, line in enumerate(chord.lines):
                tag = (
                    f"{where}/line{line_index + 1}/theta"
                    if len(chord.lines) > 1
                    else (f"{where}/theta")
                )
                if interior and line.joints[support - 1].splits_rotation:
                    rotation[c, line_index, g, 0] = new(f"{tag}-left")
                    rotation[c, line_index, g, 1] = new(f"{tag}-right")
                else:
                    rotation[c, line_index, g, :] = new(tag)
    for c in range(2):
        for k, described in enumerate(structure.supports):
            if described.has_cap:
                cap[c, k] = new(f"cap{k}/chord{c + 1}")
    rail_nodes = mesh.rail_nodes.size
    rail_deflection = np.full((2, rail_nodes), -1)
    rail_rotation = np.full((2, rail_nodes), -1)
    for r in range(2 if rail_nodes else 0):
        for g, x in enumerate(mesh.rail_nodes):
            rail_deflection[r, g] = new(f"rail{r + 1}@{x:.4f}/w")
            rail_rotation[r, g] = new(f"rail{r + 1}@{x:.4f}/theta")
        fixed.extend([int(rail_deflection[r, 0]), int(rail_deflection[r, -1])])
    return Numbering(
        deflection=deflection,
        rotation=rotation,
        cap=cap,
        rail_deflection=rail_deflection,
        rail_rotation=rail_rotation,
        fixed=np.asarray(sorted(fixed), dtype=int),
        count=len(labels),
        labels=tuple(labels),
    )


@dataclass(frozen=True)
class Seats:
    """The supports with play (:attr:`railbridge.model.structure.Support.play`), one force
    element per support and chord: the part of the spring that bears only once the play is
    taken up. The seated part, ``r k``, is in the structure's stiffness matrix; the element
    adds ``φ = (1 - r) k (s - play)`` above the play, ``(1 - r) k (s - p)`` below ``p`` (a
    support lifted from its seat bears on all of its stiffness) and nothing between, along
    its spring's degree of freedom (the chord over the support, or its cap), ``s`` that
    degree of freedom's displacement from the dead-load state (railbridge's displacements
    are the live load's): a dead band, so that as the play vanishes the spring becomes the
    linear one. ``p``, the play taken up, is 0 for an elastic seat; a held one
    (:attr:`~railbridge.model.structure.Support.play_held`) keeps the largest settlement it
    has reached, up to the play (:func:`railbridge.assembly.laws.seat`).

    Attributes
    ----------
    dof:
        The free index of each element's degree of freedom.
    stiffness:
        ``(1 - r) k`` (N/m): what the spring adds once its play is taken up.
    play:
        The settlement (m) at which it does.
    support, chord:
        Which support (0-based) and chord (1, 2) each element is under.
    held:
        Whether the seat stays where the load pressed it.
    """

    dof: IndexArray
    stiffness: Array
    play: Array
    support: IndexArray
    chord: IndexArray
    held: NDArray[np.bool_]

    @classmethod
    def none(cls) -> Seats:
        """No supports with play."""
        empty = np.zeros(0)
        none = np.zeros(0, dtype=int)
        return cls(none, empty, empty, none, none, np.zeros(0, dtype=bool))

    @property
    def count(self) -> int:
        """The number of elements."""
        return int(self.dof.size)

    @property
    def any_held(self) -> bool:
        """Whether a seat keeps the play it has taken up (the static state then depends on
        the path of the load)."""
        return bool(np.any(self.held))

    def force(self, stroke: ArrayLike, taken: ArrayLike = 0.0) -> Array:
        """``φ`` at the displacements ``stroke`` (``(..., count)``) of the elements'
        degrees of freedom, ``taken`` the play taken up before."""
        s = np.asarray(stroke, dtype=float)
        p = np.asarray(taken, dtype=float)
        beyond = np.maximum(0.0, s - self.play) + np.minimum(0.0, s - p)
        return np.asarray(self.stiffness * beyond, dtype=float)

    def piece(self, stroke: ArrayLike, taken: ArrayLike = 0.0) -> NDArray[np.int_]:
        """Which linear piece of the law each stroke is on: -1 below the play taken up, 0
        within the play, 1 beyond it."""
        s = np.asarray(stroke, dtype=float)
        return np.asarray((s > self.play).astype(int) - (s < taken).astype(int))

    def taken_after(self, stroke: ArrayLike, taken: ArrayLike = 0.0) -> Array:
        """The play taken up after the displacements ``stroke``: a held seat's largest
        settlement so far, up to its play; 0 for an elastic one."""
        s = np.asarray(stroke, dtype=float)
        p = np.asarray(taken, dtype=float)
        pressed = np.maximum(p, np.minimum(s, self.play))
        return np.asarray(np.where(self.held, pressed, 0.0), dtype=float)


@dataclass(frozen=True)
class StructureSystem:
    """The constant matrices of a structure over its free degrees of freedom.

    Attributes
    ----------
    structure:
        The description it was built from.
    dofs:
        The map of the free degrees of freedom (blocks ``chord1``, ``chord2``, ``caps``).
    stiffness, mass, damping:
        ``K``, ``M``, ``C`` (sparse, free degrees of freedom); ``C = 2 ξ ω₁ M`` plus the
        supports' dashpots.
    mesh:
        Nodes and elements.
    numbering:
        Numbers over all degrees of freedom, fixed ones included.
    free_index:
        For every number of :attr:`numbering`, its free index or ``-1`` where fixed.
    element_dofs:
        ``(chords, lines, elements, 4)``: free indices of ``(w_a, θ_a, w_b, θ_b)`` of every
        line's element (``-1`` where fixed or where a chord has fewer lines).
    rail_element_dofs:
        ``(2, rail elements, 4)``: the same for the rails' elements (empty without a track).
    line_share, line_rigidity:
        ``(chords, lines, spans)``: each line's share of a load, and its ``EI``.
    fixed_coupling, fixed_mass, fixed_damping:
        ``K``, ``M``, ``C`` rows of the fixed degrees of freedom against the free ones: the
        reaction of a rigid support is the load applied there less
        ``fixed_coupling @ u + fixed_damping @ u̇ + fixed_mass @ ü``.
    element_numbers:
        As :attr:`element_dofs`, over all degrees of freedom (fixed ones included).
    circular_frequency:
        ``ω₁`` (rad/s), the lowest of the structure (with any play taken up).
    seats:
        The supports with play, force elements outside the matrices (:class:`Seats`);
        ``stiffness`` holds their seated part only.
    """

    structure: Structure
    dofs: DofMap
    stiffness: Sparse
    mass: Sparse
    damping: Sparse
    mesh: Mesh
    numbering: Numbering
    free_index: IndexArray
    element_dofs: IndexArray
    rail_element_dofs: IndexArray
    line_share: Array
    line_rigidity: Array
    fixed_coupling: Sparse
    fixed_mass: Sparse
    fixed_damping: Sparse
    element_numbers: IndexArray
    circular_frequency: float
    seats: Seats = dataclasses.field(default_factory=Seats.none)

    @property
    def size(self) -> int:
        """The number of free degrees of freedom."""
        return self.dofs.size

    def locate(self, positions: ArrayLike) -> tuple[IndexArray, Array, NDArray[np.bool_]]:
        """The chord element and local ``ξ`` of every position, and which are on the chords."""
        return locate(self.mesh.node_positions, positions)

    def fixed_weights(self, positions: ArrayLike, rails: ArrayLike) -> tuple[IndexArray, Array]:
        """Where the loads of wheels on the chords act on the *fixed* degrees of freedom: for
        each position, indices into :attr:`Numbering.fixed` (``-1`` where none) and weights,
        as :meth:`weights` gives them for the free ones. A load there goes straight into the
        rigid support's reaction. With a track the wheels load the rails, which are tied to
        the chords by the deck: nothing acts on a chord's fixed degree of freedom directly."""
        x = np.asarray(positions, dtype=float).reshape(-1)
        if self.structure.track is not None:
            return np.full((x.size, 1), -1), np.zeros((x.size, 1))
        element, xi, on = self.locate(x)
        shares = rail_shares(self.structure, np.asarray(rails).reshape(-1))
        h = self.mesh.element_length[element]
        span = self.mesh.element_span[element]
        shapes = beam.shape_functions(xi, h).reshape(x.size, 4)
        numbers = self.element_numbers[:, :, element, :]  # (chords, lines, points, 4)
        lookup = np.full(self.numbering.count, -1)
        lookup[self.numbering.fixed] = np.arange(self.numbering.fixed.size)
        fixed = np.where(numbers >= 0, lookup[np.maximum(numbers, 0)], -1)
        weight = (
            shares.T[:, None, :, None]
            * self.line_share[:, :, span][:, :, :, None]
            * shapes[None, None, :, :]
        )
        weight = np.where((fixed >= 0) & on[None, None, :, None], weight, 0.0)
        order = (2, 0, 1, 3)
        chords, lines = numbers.shape[:2]
        return (
            fixed.transpose(order).reshape(x.size, chords * lines * 4),
            weight.transpose(order).reshape(x.size, chords * lines * 4),
        )

    def wheel_weights(self, positions: ArrayLike, rails: ArrayLike) -> tuple[IndexArray, Array]:
        """Free indices and weights ``N_i`` of the rail under wheels at ``positions``.

        With a track, the weights of the wheel's own rail beam (zero beyond the approaches,
        where the wheel is on rigid ground); without one, those of the chords, shared as
        Eq. 4.14 says (:meth:`weights`).
        """
        if self.structure.track is None:
            return self.weights(positions, rail_shares(self.structure, rails))
        element, xi, on = locate(self.mesh.rail_nodes, positions)
        h = self.mesh.rail_element_length[element]
        shapes = beam.shape_functions(xi, h).reshape(xi.size, 4)
        rail = np.asarray(rails, dtype=int).reshape(-1) - 1
        dofs = self.rail_element_dofs[np.broadcast_to(rail, element.shape), element]
        weight = np.where((dofs >= 0) & on[:, None], shapes, 0.0)
        return np.where(dofs >= 0, dofs, 0), weight

    def weights(
        self,
        positions: ArrayLike,
        chord_shares: ArrayLike,
        quantity: str = "deflection",
    ) -> tuple[IndexArray, Array]:
        """Free indices and weights of a quantity of the chords at ``positions``.

        ``chord_shares`` is ``(points, 2)``: how much of each chord the output (or a load)
        takes; for a wheel on rail ``ρ`` it is ``(1 - γ, γ)`` with ``γ = d_ρ/d`` (Eq. 4.14).
        ``quantity`` is ``"deflection"`` (the contact point's ``w``, also the weights that
        spread a load to the degrees of freedom), ``"slope"``, ``"moment"`` (``-Σ EI w''``
        over the lines) or ``"shear"``. Returns ``(points, 2 × lines × 4)`` indices (0 where
        unused) and weights (0 there); a position off the structure has all weights 0.
        """
        if quantity not in QUANTITIES:
            raise InputError("quantity", quantity, f"one of {', '.join(QUANTITIES)}")
        derivative = QUANTITIES[quantity]
        element, xi, on = self.locate(positions)
        shares = np.asarray(chord_shares, dtype=float).reshape(-1, 2)
        h = self.mesh.element_length[element]
        span = self.mesh.element_span[element]
        shapes = beam.shape_functions(xi, h, derivative).reshape(xi.size, 4)
        dofs = self.element_dofs[:, :, element, :]  # (chords, lines, points, 4)
        if quantity in ("deflection", "slope"):
            factor = self.line_share[:, :, span]
        else:  # M = -sum of EI w'', and V = dM/dx
            factor = -self.line_rigidity[:, :, span]
        chords, lines = dofs.shape[:2]
        weight = (
            shares.T[:, None, :, None] * factor[:, :, :, None] * shapes[None, None, :, :]
        )  # (chords, lines, points, 4)
        weight = np.where((dofs >= 0) & on[None, None, :, None], weight, 0.0)
        index = np.where(dofs >= 0, dofs, 0)
        order = (2, 0, 1, 3)
        return (
            index.transpose(order).reshape(xi.size, chords * lines * 4),
            weight.transpose(order).reshape(xi.size, chords * lines * 4),
        )

    def load_vector(self, positions: ArrayLike, rails: ArrayLike, forces: ArrayLike) -> Array:
        """The free load vector of wheel forces (N, downward) at ``positions`` on ``rails``."""
        index, weight = self.wheel_weights(positions, rails)
        load = np.zeros(self.size)
        np.add.at(load, index, weight * np.asarray(forces, dtype=float).reshape(-1, 1))
        return load


def locate(nodes: Array, positions: ArrayLike) -> tuple[IndexArray, Array, NDArray[np.bool_]]:
    """The element and local coordinate ``ξ`` of every position on a line of ``nodes``.

    A position on a node belongs to the element to its right (the last element for the far
    end); positions off the line get element 0, ``ξ = 0`` and ``on = False``.
    """
    x = np.asarray(positions, dtype=float).reshape(-1)
    on = (x >= nodes[0]) & (x <= nodes[-1])
    element = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, nodes.size - 2)
    xi = (x - nodes[element]) / (nodes[element + 1] - nodes[element])
    return element, np.where(on, np.clip(xi, 0.0, 1.0), 0.0), on


def rail_shares(structure: Structure, rails: ArrayLike) -> Array:
    """``(wheels, 2)``: chord 1 and chord 2 shares ``(1 - γ, γ)`` of a load on each rail."""
    gamma = np.where(
        np.asarray(rails) == 1, structure.chord_share(1), structure.chord_share(2)
    ).astype(float)
    return np.stack([1.0 - gamma, gamma], axis=-1)


def _assemble(structure: Structure, mesh: Mesh, numbering: Numbering) -> tuple[Sparse, ...]:
    """``K``, ``M`` and the supports' ``C`` over all degrees of freedom (dense, COO-built)."""
    n = numbering.count
    rows: dict[str, list[IndexArray]] = {"K": [], "M": [], "C": []}
    cols: dict[str, list[IndexArray]] = {"K": [], "M": [], "C": []}
    vals: dict[str, list[Array]] = {"K": [], "M": [], "C": []}

    def add(which: str, dofs: list[int] | IndexArray, block: Array) -> None:
        index = np.asarray(dofs)
        rows[which].append(np.repeat(index, index.size))
        cols[which].append(np.tile(index, index.size))
        vals[which].append(np.asarray(block, dtype=float).ravel())

    support_at = {int(node): k for k, node in enumerate(mesh.support_nodes)}
    for c, chord in enumerate(structure.chords):
        shares = [chord.line_shares(span) for span in range(len(structure.spans))]
        for e, (span, h) in enumerate(zip(mesh.element_span, mesh.element_length, strict=True)):
            for line_index, line in enumerate(chord.lines):
                dofs = [
                    numbering.deflection[c, e],
                    numbering.rotation[c, line_index, e, 1],
                    numbering.deflection[c, e + 1],
                    numbering.rotation[c, line_index, e + 1, 0],
                ]
                share = shares[span][line_index]
                add("K", dofs, beam.stiffness(line.flexural_rigidity[span], h))
                foundation = chord.foundation(span)
                if foundation > 0.0:
                    add("K", dofs, share * beam.foundation_stiffness(foundation, h))
                if structure.mass_model == "consistent":
                    add("M", dofs, share * beam.consistent_mass(chord.mass_per_length[span], h))
                elif line_index == 0:
                    add("M", dofs, beam.lumped_mass(chord.mass_per_length[span], h))
        for g, support in support_at.items():
            if 0 < support < len(structure.spans):
                for line_index, line in enumerate(chord.lines):
                    joint = line.joints[support - 1]
                    if joint.kind == "spring":
                        pair = numbering.rotation[c, line_index, g]
                        k = joint.rotational_stiffness
                        add("K", pair, k * np.array([[1.0, -1.0], [-1.0, 1.0]]))
            described = structure.supports[support]
            w = int(numbering.deflection[c, g])
            if described.kind == "spring" or (
                described.kind == "pile-bent" and not described.has_cap
            ):
                add("K", [w], np.array([[described.seated_stiffness]]))
                if described.damping > 0.0:
                    add("C", [w], np.array([[described.damping]]))
                if described.cap_mass > 0.0:
                    add("M", [w], np.array([[described.cap_mass]]))
            elif described.has_cap:
                cap = int(numbering.cap[c, support])
                bearing = described.bearing_stiffness
                add("K", [w, cap], bearing * np.array([[1.0, -1.0], [-1.0, 1.0]]))
                add("K", [cap], np.array([[described.seated_stiffness]]))
                add("M", [cap], np.array([[described.cap_mass]]))
                if described.damping > 0.0:
                    add("C", [cap], np.array([[described.damping]]))
    _assemble_track(structure, mesh, numbering, add)
    out: list[Sparse] = []
    for which in ("K", "M", "C"):
        if rows[which]:
            matrix = scipy.sparse.coo_matrix(
                (
                    np.concatenate(vals[which]),
                    (np.concatenate(rows[which]), np.concatenate(cols[which])),
                ),
                shape=(n, n),
            ).tocsr()
        else:
            matrix = scipy.sparse.csr_matrix((n, n))
        out.append(matrix)
    return tuple(out)


#: Above this many degrees of freedom the eigenproblem is solved sparse (ARPACK).
DENSE_EIGEN_LIMIT = 400


def _assemble_track(
    structure: Structure,
    mesh: Mesh,
    numbering: Numbering,
    add: Callable[[str, list[int] | IndexArray, Array], None],
) -> None:
    """The rails' elements, the approaches' foundation and the deck between rails and chords.

    Over a bridge element the deck spring acts on the compression
    ``δ(x) = w_r(x) - Σ_c s_c Σ_l s_l w_{c,l}(x)`` (rail over chords with Eq. 4.14's shares
    ``s_c``, each chord's lines with their shares ``s_l``). With every ``w`` interpolated by
    the same Hermite cubics on the same element, ``∫ k δ² dx`` is ``(t tᵀ) ⊗ ∫ k N Nᵀ dx``
    over the groups of four element degrees of freedom, ``t`` their coefficients.
    """
    track = structure.track
    if track is None:
        return
    left_elements = mesh.left_rail_elements
    bridge_elements = mesh.element_span.size
    for r in range(2):
        shares = (1.0 - structure.chord_share(r + 1), structure.chord_share(r + 1))
        for e, h in enumerate(mesh.rail_element_length):
            dofs = [
                numbering.rail_deflection[r, e],
                numbering.rail_rotation[r, e],
                numbering.rail_deflection[r, e + 1],
                numbering.rail_rotation[r, e + 1],
            ]
            add("K", dofs, beam.stiffness(track.rail.flexural_rigidity, h))
            add("M", dofs, beam.consistent_mass(track.rail.mass_per_length, h))
            chord_element = e - left_elements
            if 0 <= chord_element < bridge_elements:
                groups = [dofs]
                coefficients = [1.0]
                span = int(mesh.element_span[chord_element])
                for c, chord in enumerate(structure.chords):
                    for line_index, line_share in enumerate(chord.line_shares(span)):
                        groups.append(
                            [
                                numbering.deflection[c, chord_element],
                                numbering.rotation[c, line_index, chord_element, 1],
                                numbering.deflection[c, chord_element + 1],
                                numbering.rotation[c, line_index, chord_element + 1, 0],
                            ]
                        )
                        coefficients.append(-shares[c] * line_share)
                t = np.asarray(coefficients)
                unit = beam.foundation_stiffness(1.0, h)
                pattern = np.asarray(np.kron(np.outer(t, t), unit), dtype=np.float64)
                group_dofs = np.concatenate(groups)
                add("K", group_dofs, track.deck_stiffness * pattern)
                if track.deck_damping > 0.0:
                    add("C", group_dofs, track.deck_damping * pattern)
            else:
                side = 0 if e < left_elements else 1
                add("K", dofs, beam.foundation_stiffness(track.approach_modulus[side], h))
                if track.approach_damping > 0.0:
                    add("C", dofs, beam.foundation_stiffness(track.approach_damping, h))


def lowest_circular_frequencies(stiffness: Sparse, mass: Sparse, count: int) -> tuple[Array, Array]:
    """The ``count`` lowest ``ω`` (rad/s) and mass-normalised mode shapes of ``K φ = ω² M φ``.

    Small systems: degrees of freedom without mass (the rotations of a lumped model, a
    massless cap) are condensed out statically (exact for them: they carry no inertia), then
    the dense symmetric-definite problem is solved (LAPACK through SciPy). Large systems:
    ARPACK in shift-invert mode about ``σ = 0`` (Lehoucq, Sorensen and Yang, *ARPACK Users'
    Guide*, 1998, Sec. 3.2.5), which allows a singular ``M``.
    """
    size = stiffness.shape[0]
    count = min(count, size - 1)
    if size > DENSE_EIGEN_LIMIT:
        values, vectors = scipy.sparse.linalg.eigsh(
            stiffness.tocsc(), k=count, M=mass.tocsc(), sigma=0.0, which="LM"
        )
        order = np.argsort(values)
        return np.sqrt(np.maximum(values[order], 0.0)), np.asarray(vectors[:, order])
    k = stiffness.toarray()
    m = mass.toarray()
    massive = np.flatnonzero(np.abs(m).sum(axis=1) > 0.0)
    massless = np.setdiff1d(np.arange(size), massive)
    if massless.size:
        kzz = k[np.ix_(massless, massless)]
        kzm = k[np.ix_(massless, massive)]
        transfer = -scipy.linalg.solve(kzz, kzm, assume_a="sym")
        condensed = k[np.ix_(massive, massive)] + kzm.T @ transfer
    else:
        transfer = np.zeros((0, massive.size))
        condensed = k
    upper = min(count, massive.size) - 1
    values, vectors = scipy.linalg.eigh(
        condensed, m[np.ix_(massive, massive)], subset_by_index=(0, upper)
    )
    shapes = np.zeros((size, values.size))
    shapes[massive] = vectors
    if massless.size:
        shapes[massless] = transfer @ vectors
    return np.sqrt(np.maximum(values, 0.0)), shapes


def check_not_mechanism(structure: Structure, stiffness: Sparse) -> None:
    """Refuse, in one line, a structure whose stiffness matrix is singular (a mechanism)."""
    try:
        factor = scipy.sparse.linalg.splu(stiffness.tocsc())
    except RuntimeError:
        singular = True
    else:
        pivots = np.abs(factor.U.diagonal())
        singular = bool(pivots.min() <= 1e-12 * pivots.max())
    if singular:
        raise InputError(
            f"structure {structure.name!r}",
            "a mechanism",
            "supports, joints or a foundation that carry every span (a span with a hinge or "
            "a free end at both ends cannot carry load)",
        )


@functools.lru_cache(maxsize=16)
def build_structure(structure: Structure) -> StructureSystem:
    """Assemble ``structure``'s constant matrices (see the module docstring).

    A :class:`~railbridge.model.structure.Structure` is a frozen description, so the same
    one gives the same matrices: the last few assembled are kept and returned again (the
    crossings of a speed scan, a sweep or a fleet screening share their structure). The
    returned system is shared, so nothing may change its arrays in place."""
    mesh = mesh_of(structure)
    numbering = number(structure, mesh)
    k_all, m_all, c_all = _assemble(structure, mesh, numbering)
    free = np.setdiff1d(np.arange(numbering.count), numbering.fixed)
    free_index = np.full(numbering.count, -1)
    free_index[free] = np.arange(free.size)
    stiffness = k_all[free][:, free].tocsr()
    mass = m_all[free][:, free].tocsr()
    check_not_mechanism(structure, stiffness)
    seats = _seats(structure, mesh, numbering, free_index)
    # the damping is that of the structure with its play taken up, so that play changes the
    # supports and nothing else
    engaged = stiffness + scipy.sparse.coo_matrix(
        (seats.stiffness, (seats.dof, seats.dof)), shape=stiffness.shape
    )
    omega = float(lowest_circular_frequencies(engaged.tocsr(), mass, 1)[0][0])
    damping = (c_all[free][:, free] + 2.0 * structure.damping_ratio * omega * mass).tocsr()

    chords = 2
    lines = numbering.rotation.shape[1]
    elements = mesh.element_span.size
    element_dofs = np.full((chords, lines, elements, 4), -1)
    element_numbers = np.full((chords, lines, elements, 4), -1)
    line_share = np.zeros((chords, lines, len(structure.spans)))
    line_rigidity = np.zeros_like(line_share)
    for c, chord in enumerate(structure.chords):
        for line_index, line in enumerate(chord.lines):
            e = np.arange(elements)
            numbers = np.stack(
                [
                    numbering.deflection[c, e],
                    numbering.rotation[c, line_index, e, 1],
                    numbering.deflection[c, e + 1],
                    numbering.rotation[c, line_index, e + 1, 0],
                ],
                axis=1,
            )
            element_dofs[c, line_index] = free_index[numbers]
            element_numbers[c, line_index] = numbers
            for span in range(len(structure.spans)):
                line_share[c, line_index, span] = chord.line_shares(span)[line_index]
                line_rigidity[c, line_index, span] = line.flexural_rigidity[span]

    rail_elements = mesh.rail_nodes.size - 1 if mesh.rail_nodes.size else 0
    e = np.arange(rail_elements)
    rail_element_dofs = np.stack(
        [
            free_index[
                np.stack(
                    [
                        numbering.rail_deflection[r, e],
                        numbering.rail_rotation[r, e],
                        numbering.rail_deflection[r, e + 1],
                        numbering.rail_rotation[r, e + 1],
                    ],
                    axis=1,
                )
            ]
            if rail_elements
            else np.zeros((0, 4), dtype=int)
            for r in range(2)
        ]
    )
    labels = [numbering.labels[index] for index in free]
    dofs = DofMap.of(
        [
            (name, [label for label in labels if label.startswith(prefix)])
            for name, prefix in (
                ("chord1", "chord1@"),
                ("chord2", "chord2@"),
                ("caps", "cap"),
                ("rail1", "rail1@"),
                ("rail2", "rail2@"),
            )
        ]
    )
    if dofs.labels != tuple(labels):
        raise AssertionError("the degree-of-freedom blocks must follow the numbering order")
    return StructureSystem(
        structure=structure,
        dofs=dofs,
        stiffness=stiffness,
        mass=mass,
        damping=damping,
        mesh=mesh,
        numbering=numbering,
        free_index=free_index,
        element_dofs=element_dofs,
        rail_element_dofs=rail_element_dofs,
        line_share=line_share,
        line_rigidity=line_rigidity,
        fixed_coupling=k_all[numbering.fixed][:, free].tocsr(),
        fixed_mass=m_all[numbering.fixed][:, free].tocsr(),
        fixed_damping=(c_all + 2.0 * structure.damping_ratio * omega * m_all)[numbering.fixed][
            :, free
        ].tocsr(),
        element_numbers=element_numbers,
        circular_frequency=omega,
        seats=seats,
    )


def _seats(structure: Structure, mesh: Mesh, numbering: Numbering, free_index: IndexArray) -> Seats:
    """The force elements of the supports with play (:class:`Seats`)."""
    dof, stiffness, play, support, chord, held = [], [], [], [], [], []
    for k, described in enumerate(structure.supports):
        if not described.play > 0.0:
            continue
        node = int(mesh.support_nodes[k])
        for c in range(2):
            if described.has_cap:
                number = int(numbering.cap[c, k])
            else:
                number = int(numbering.deflection[c, node])
            dof.append(int(free_index[number]))
            stiffness.append((1.0 - described.play_stiffness_ratio) * described.stiffness)
            play.append(described.play)
            support.append(k)
            chord.append(c + 1)
            held.append(described.play_held)
    if not dof:
        return Seats.none()
    return Seats(
        np.array(dof, dtype=int),
        np.array(stiffness, dtype=float),
        np.array(play, dtype=float),
        np.array(support, dtype=int),
        np.array(chord, dtype=int),
        np.array(held, dtype=bool),
    )


def check_linear(system: StructureSystem, what: str) -> None:
    """Refuse a linear analysis of a structure whose supports have play."""
    if system.seats.count:
        raise InputError(
            "play",
            float(np.max(system.seats.play)),
            f"0 for {what}: supports with play make the structure nonlinear "
            "(railbridge.assembly.structure.static_sections takes them)",
        )


def static_displacement(system: StructureSystem, load: Array) -> Array:
    """``u = K⁻¹ f`` over the free degrees of freedom (a linear structure: no play)."""
    check_linear(system, "a linear static solution")
    return _solve(system, load)


def _solve(system: StructureSystem, load: Array) -> Array:
    """``K⁻¹ load`` with the seated stiffness (play not yet taken up)."""
    solution = scipy.sparse.linalg.spsolve(system.stiffness.tocsc(), load)
    return np.asarray(solution, dtype=np.float64)


def _output(system: StructureSystem, section: float, quantity: str, chord: int | None) -> Array:
    """The weights ``r`` of ``quantity`` at ``section`` over the free degrees of freedom."""
    shares = (
        np.array([[1.0, 0.0]])
        if chord == 1
        else (np.array([[0.0, 1.0]]) if chord == 2 else np.array([[1.0, 1.0]]))
    )
    index, weight = system.weights([section], shares, quantity)
    output = np.zeros(system.size)
    np.add.at(output, index[0], weight[0])
    return output


def _line(system: StructureSystem, adjoint: Array, positions: ArrayLike, rail: int) -> Array:
    """``N(x)ᵀ adjoint`` at every position on ``rail``."""
    x = np.asarray(positions, dtype=float)
    load_index, load_weight = system.wheel_weights(x, np.full(x.shape, rail))
    return np.asarray(np.sum(load_weight * adjoint[load_index], axis=1), dtype=float)


def influence_line(
    system: StructureSystem,
    section: float,
    quantity: str,
    positions: ArrayLike,
    rail: int = 1,
    chord: int | None = None,
) -> Array:
    """The value of ``quantity`` at ``section`` for a unit load at each of ``positions``.

    ``chord`` 1 or 2 takes that chord's quantity; ``None`` the sum of both. By Maxwell–Betti
    reciprocity the whole line takes one solve: with ``r`` the output's weights,
    ``q(x) = N(x)ᵀ K⁻¹ r``. A structure whose supports have play has no influence line (its
    response is not proportional to the load): :func:`static_sections` gives its static
    response to a train.
    """
    check_linear(system, "an influence line")
    adjoint = _solve(system, _output(system, section, quantity, chord))
    return _line(system, adjoint, positions, rail)


def static_sections(
    system: StructureSystem,
    positions: ArrayLike,
    rails: ArrayLike,
    forces: ArrayLike,
    sections: Sequence[tuple[float, str, int | None]],
) -> Array:
    """The static value of each of ``sections`` (``(position, quantity, chord)`` as
    :func:`influence_line` takes them) under wheels of ``forces`` (N, downward) on ``rails``
    standing at each row of ``positions`` (``(states, wheels)``, m): ``(states, sections)``.

    Without play this is the sum of influence lines. With it, the supports' elements
    (:class:`Seats`) solve ``y = y₀ - H φ(y)`` at each state, ``y`` their displacements,
    ``y₀`` those of the seated structure under the wheels and ``H`` the seated flexibility
    between them, by Newton's method on the dead-band law (exact once the set of supports
    whose play is taken up stops changing); each output is then its seated value less
    ``rᵀ K⁻¹ E φ``. With held seats (:attr:`Seats.held`) the rows of ``positions`` are a
    path, the load moving from rest through them in order (:func:`seat_forces`).
    """
    x = np.atleast_2d(np.asarray(positions, dtype=float))
    rail = np.asarray(rails, dtype=int).reshape(-1)
    force = np.asarray(forces, dtype=float).reshape(-1)
    if x.shape[1] != rail.size or rail.size != force.size:
        raise InputError(
            "positions", x.shape, f"one column per wheel ({rail.size} rails, {force.size} forces)"
        )
    outputs = np.stack([_output(system, *section) for section in sections], axis=1)
    seats = system.seats
    unit = np.zeros((system.size, seats.count))
    unit[seats.dof, np.arange(seats.count)] = 1.0
    adjoints = scipy.sparse.linalg.spsolve(
        system.stiffness.tocsc(), np.hstack([outputs, unit])
    ).reshape(system.size, -1)
    lines = np.zeros((x.shape[0], adjoints.shape[1]))
    for r in np.unique(rail):
        chosen = rail == r
        points = x[:, chosen]
        index, weight = system.wheel_weights(points.ravel(), np.full(points.size, r))
        # every output's and element's line at once: (points, columns)
        at = np.einsum("pk,pkj->pj", weight, adjoints[index])
        lines += np.einsum("swj,w->sj", at.reshape(*points.shape, -1), force[chosen])
    value = lines[:, : len(sections)]
    if not seats.count:
        return np.asarray(value, dtype=float)
    columns = adjoints[:, len(sections) :]
    phi = seat_forces(seats, columns[seats.dof], lines[:, len(sections) :])
    return np.asarray(value - phi @ (outputs.T @ columns).T, dtype=float)


#: Most Newton iterations of :func:`seat_forces` (each changes the set of supports whose
#: play is taken up, or ends it).
SEAT_ITERATIONS = 50


def seat_forces(seats: Seats, flexibility: Array, free: Array) -> Array:
    """The elements' forces ``φ`` (``(states, count)``) solving ``y = free - H φ(y)`` at
    every state, ``H`` the ``flexibility`` between their degrees of freedom (symmetric
    positive definite) and ``free`` their displacements without them. With held seats the
    states are taken in order, as a path of the load from rest: each starts from the play
    taken up by the states before it (:meth:`Seats.taken_after`)."""
    y0 = np.atleast_2d(np.asarray(free, dtype=float))
    if seats.any_held:
        phi, converged = _held_path(
            seats.stiffness,
            seats.play,
            seats.held,
            np.ascontiguousarray(flexibility, dtype=float),
            np.ascontiguousarray(y0),
            SEAT_ITERATIONS,
        )
        if not converged:
            raise SimulationError(
                "the supports' play did not settle in a static state "
                f"(after {SEAT_ITERATIONS} iterations)"
            )
        return np.asarray(phi, dtype=float)
    y = y0.copy()
    eye = np.eye(seats.count)
    for _ in range(SEAT_ITERATIONS):
        piece = seats.piece(y)
        phi = seats.force(y)
        residual = y - y0 + phi @ flexibility.T
        slope = seats.stiffness * (piece != 0)
        jacobian = eye + flexibility[None, :, :] * slope[:, None, :]
        y = y - np.linalg.solve(jacobian, residual[..., None])[..., 0]
        if np.array_equal(seats.piece(y), piece):  # the law is linear on each piece
            return seats.force(y)
    raise SimulationError(
        f"the supports' play did not settle in a static state (after {SEAT_ITERATIONS} iterations)"
    )


@njit(cache=True)
def _held_path(
    stiffness: Array,
    play: Array,
    held: NDArray[np.bool_],
    flexibility: Array,
    free: Array,
    most: int,
) -> tuple[Array, bool]:  # pragma: no cover - compiled
    """:func:`seat_forces` along a path of states: Newton's method on each state's
    piecewise-linear law (:func:`railbridge.assembly.laws.seat`) from the play taken up
    before it, which it then updates."""
    states, count = free.shape
    phi = np.zeros((states, count))
    taken = np.zeros(count)
    force = np.zeros(count)
    slope = np.zeros(count)
    before = np.zeros(count)
    eye = np.eye(count)
    y = np.zeros(count)
    for t in range(states):
        for i in range(count):
            y[i] = free[t, i]
        settled = False
        for _ in range(most):
            for i in range(count):
                force[i], slope[i], _ = seat(stiffness[i], play[i], held[i], y[i], taken[i])
                before[i] = y[i]
            residual = y - free[t] + flexibility @ force
            y = y - np.linalg.solve(eye + flexibility * slope[np.newaxis, :], residual)
            settled = True
            for i in range(count):  # the law is linear on each piece: done once none changes
                if _piece(y[i], play[i], taken[i]) != _piece(before[i], play[i], taken[i]):
                    settled = False
            if settled:
                break
        if not settled:
            return phi, False
        for i in range(count):
            phi[t, i], _, taken[i] = seat(stiffness[i], play[i], held[i], y[i], taken[i])
    return phi, True


@njit(cache=True)
def _piece(stroke: float, play: float, taken: float) -> int:  # pragma: no cover - compiled
    """Which linear piece of the law a stroke is on (:meth:`Seats.piece`)."""
    return (1 if stroke > play else 0) - (1 if stroke < taken else 0)


def support_reactions(
    system: StructureSystem, displacement: Array, load_at_fixed: Array | None = None
) -> Array:
    """Reactions (N, upward positive) of the rigid supports, in the order of ``numbering.fixed``.

    ``load_at_fixed``: loads applied directly on the fixed degrees of freedom (a wheel right
    over a rigid support), which go straight into the reaction.
    """
    reaction = np.asarray(system.fixed_coupling @ displacement, dtype=float)
    reaction = -reaction
    if load_at_fixed is not None:
        reaction = reaction + load_at_fixed
    return reaction
