"""Multi-span structures: chords of stringer lines over spans, their joints, and supports.

A timber trestle is a row of short spans. Each of its two chords is a set of stringers: in a
*continuous* chord each stringer runs over a support, in a *butted* chord the stringers end
at the support (a hinge, or a rotational spring for a partly fixed joint), and in a *lapped*
(staggered) chord two stringer lines share the load, each two spans long and butted at
alternate supports, the arrangement of thesis Chapter 7 and of the static analysis in
:mod:`railbridge.field.static`. The lines of one chord carry the same ties, so they
share one vertical displacement at every node and differ only in their rotations.

The supports are rigid, vertical springs, or pile bents (a cap mass on the piles' axial
stiffness, seated on the stringers through a bearing spring), so that the support movement
the field tests measured (thesis Table 5.4) comes out of the model instead of being removed
from the records. A chord may also rest on an elastic (Winkler) foundation over any span,
which is how the track over an approach is described.

Everything here is a frozen, validated description in SI units; the matrices are built in
:mod:`railbridge.assembly.structure`, which also refuses a structure that is a mechanism
(a stiffness matrix that cannot be factorized).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from railbridge.errors import InputError
from railbridge.model._checks import (
    check_rail_offsets,
    integer_at_least,
    non_negative,
    positive,
)

JointKind = Literal["continuous", "hinge", "spring"]
SupportKind = Literal["rigid", "spring", "pile-bent", "free"]
MassModel = Literal["consistent", "lumped"]


@dataclass(frozen=True)
class Joint:
    """How one stringer line passes over an interior support.

    Attributes
    ----------
    kind:
        ``"continuous"`` (the stringer runs over the support), ``"hinge"`` (butted stringers,
        no moment carried) or ``"spring"`` (a partly fixed joint).
    rotational_stiffness:
        For ``"spring"``: the moment per radian of relative rotation of the two stringer ends
        (N·m/rad).
    """

    kind: JointKind = "continuous"
    rotational_stiffness: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in ("continuous", "hinge", "spring"):
            raise InputError("kind", self.kind, "'continuous', 'hinge' or 'spring'")
        stiffness = non_negative("rotational_stiffness", self.rotational_stiffness)
        if self.kind == "spring" and stiffness <= 0.0:
            raise InputError(
                "rotational_stiffness",
                self.rotational_stiffness,
                "a value greater than zero for a 'spring' joint (use 'hinge' for none)",
            )
        if self.kind != "spring" and stiffness != 0.0:
            raise InputError(
                "rotational_stiffness", self.rotational_stiffness, "0 unless kind = 'spring'"
            )

    @property
    def splits_rotation(self) -> bool:
        """Whether the two stringer ends at this support rotate independently."""
        return self.kind != "continuous"


CONTINUOUS = Joint("continuous")
HINGE = Joint("hinge")


@dataclass(frozen=True)
class StringerLine:
    """One line of stringers along a chord.

    Attributes
    ----------
    flexural_rigidity:
        ``EI`` of the line in each span (N·m²), one value per span.
    joints:
        How the line passes over each interior support, one :class:`Joint` per interior
        support (``len(spans) - 1`` of them).
    """

    flexural_rigidity: tuple[float, ...]
    joints: tuple[Joint, ...]

    def validate(self, spans: int, where: str) -> None:
        """Check the line against a structure of ``spans`` spans (``where`` names it)."""
        if len(self.flexural_rigidity) != spans:
            raise InputError(
                f"{where}.flexural_rigidity",
                self.flexural_rigidity,
                f"one value per span ({spans})",
            )
        for index, value in enumerate(self.flexural_rigidity):
            positive(f"{where}.flexural_rigidity[{index}]", value)
        if len(self.joints) != spans - 1:
            raise InputError(
                f"{where}.joints", len(self.joints), f"one joint per interior support ({spans - 1})"
            )


@dataclass(frozen=True)
class Chord:
    """One chord: its stringer lines, its mass and any elastic foundation under it.

    Attributes
    ----------
    lines:
        The stringer lines (one for a continuous or butted chord, two for a lapped one).
    mass_per_length:
        Mass per unit length of the chord with its share of deck and track (kg/m), per span.
    foundation_modulus:
        Winkler modulus of an elastic foundation under the chord (N/m per m of length), per
        span; zero where the chord spans between supports.
    section_modulus:
        Elastic section modulus of the chord's stringers together (m³), per span, or none:
        when given, the bending stress ``M / S`` at each midspan is reported beside the
        moment (stringers of one depth bending together; e.g. four 8 x 16 in stringers,
        4 b h² / 6 = 1365 in³).
    """

    lines: tuple[StringerLine, ...]
    mass_per_length: tuple[float, ...]
    foundation_modulus: tuple[float, ...] = ()
    section_modulus: tuple[float, ...] = ()

    def validate(self, spans: int, where: str) -> None:
        """Check the chord against a structure of ``spans`` spans."""
        if not self.lines:
            raise InputError(f"{where}.lines", self.lines, "at least one stringer line")
        for index, line in enumerate(self.lines):
            line.validate(spans, f"{where}.lines[{index}]")
        if len(self.mass_per_length) != spans:
            raise InputError(
                f"{where}.mass_per_length", self.mass_per_length, f"one value per span ({spans})"
            )
        for index, value in enumerate(self.mass_per_length):
            positive(f"{where}.mass_per_length[{index}]", value)
        if self.foundation_modulus and len(self.foundation_modulus) != spans:
            raise InputError(
                f"{where}.foundation_modulus",
                self.foundation_modulus,
                f"one value per span ({spans}) or none",
            )
        for index, value in enumerate(self.foundation_modulus):
            non_negative(f"{where}.foundation_modulus[{index}]", value)
        if self.section_modulus and len(self.section_modulus) != spans:
            raise InputError(
                f"{where}.section_modulus",
                self.section_modulus,
                f"one value per span ({spans}) or none",
            )
        for index, value in enumerate(self.section_modulus):
            positive(f"{where}.section_modulus[{index}]", value)

    def foundation(self, span: int) -> float:
        """The foundation modulus under ``span`` (0 if none is given)."""
        return self.foundation_modulus[span] if self.foundation_modulus else 0.0

    def line_shares(self, span: int) -> tuple[float, ...]:
        """Each line's share of a load on the chord in ``span``: its share of ``EI``."""
        rigidities = [line.flexural_rigidity[span] for line in self.lines]
        total = sum(rigidities)
        return tuple(value / total for value in rigidities)


@dataclass(frozen=True)
class Support:
    """A support under both chords at one end of a span.

    Attributes
    ----------
    kind:
        ``"rigid"``; ``"spring"`` (a vertical spring and dashpot under each chord);
        ``"pile-bent"`` (a cap mass under each chord on the piles' axial stiffness, seated on
        the stringers through a bearing spring); ``"free"`` (no support: a chord end on a
        foundation, e.g. the far end of an approach).
    stiffness:
        ``"spring"``: vertical stiffness under one chord (N/m). ``"pile-bent"``: the axial
        stiffness of the piles under one chord (N/m).
    damping:
        Viscous damping of that spring (N·s/m).
    cap_mass:
        ``"pile-bent"``: the mass of the cap (and of the piles' participating mass) under one
        chord (kg).
    bearing_stiffness:
        ``"pile-bent"``: stiffness of the seat of the stringers on the cap (N/m); infinite
        for a rigid seat.
    play:
        ``"spring"``, ``"pile-bent"``: the settlement (m) the support makes on a fraction
        ``play_stiffness_ratio`` of ``stiffness`` before it bears on all of it: loose
        stringer seats, caps or piles that must be pressed down before they carry (Uppal
        1990, Section 5.1.3: "play in the components and settlement of the support
        points"). The spring's force over its settlement ``s`` is then ``r k s`` up to
        ``s = play`` and ``r k play + k (s - play)`` beyond: bilinear and hardening under
        load, as Kerr and Shenton's track modulus; lifted (``s < 0``) it bears on all of
        ``k``, so that as the play vanishes the spring becomes the linear one. ``s`` is
        counted, as every displacement in railbridge, from the structure under its own
        weight: the play is what is left for the live load to take up once the dead load
        has seated the support as far as it does. A
        support with play makes the structure nonlinear: it is a force element of the
        step (:mod:`railbridge.assembly.laws`), and linear analyses (influence lines)
        refuse it. 0 (the default) is a linear spring.
    play_stiffness_ratio:
        ``r``, the fraction of ``stiffness`` that acts until the play is taken up: above 0
        (the seat is never quite free, and a chord hinged over its bents keeps a support)
        and below 1.
    play_held:
        With play: whether the seat stays where the load has pressed it (friction in the
        loose seat, cap or piles holds it down until the train has gone) rather than
        springing back out of its play when the load leaves. Held, the play taken up so
        far, ``p`` (the largest settlement reached, up to ``play``), is the new seat: below
        it the support bears on all of ``k`` from ``p``, so that an unloaded span stays down
        by about ``p``, as the measured troughs between axles do (Section 5.1.3, Table 5.4).
        Without play it changes nothing.
    """

    kind: SupportKind = "rigid"
    stiffness: float = 0.0
    damping: float = 0.0
    cap_mass: float = 0.0
    bearing_stiffness: float = math.inf
    play: float = 0.0
    play_stiffness_ratio: float = 0.05
    play_held: bool = False

    def __post_init__(self) -> None:
        if self.kind not in ("rigid", "spring", "pile-bent", "free"):
            raise InputError("kind", self.kind, "'rigid', 'spring', 'pile-bent' or 'free'")
        non_negative("damping", self.damping)
        non_negative("cap_mass", self.cap_mass)
        if self.kind in ("spring", "pile-bent"):
            positive("stiffness", self.stiffness)
        elif self.stiffness != 0.0:
            raise InputError("stiffness", self.stiffness, f"0 for a '{self.kind}' support")
        non_negative("play", self.play)
        if self.play > 0.0 and self.kind not in ("spring", "pile-bent"):
            raise InputError("play", self.play, f"0 for a '{self.kind}' support")
        if not 0.0 < self.play_stiffness_ratio < 1.0:
            raise InputError(
                "play_stiffness_ratio", self.play_stiffness_ratio, "a fraction above 0 and below 1"
            )
        if not isinstance(self.play_held, bool):
            raise InputError("play_held", self.play_held, "true or false")
        if self.kind == "pile-bent":
            if not self.bearing_stiffness > 0.0:
                raise InputError(
                    "bearing_stiffness", self.bearing_stiffness, "a value greater than zero"
                )
        else:
            if self.cap_mass != 0.0:
                raise InputError("cap_mass", self.cap_mass, "0 unless kind = 'pile-bent'")
            if not math.isinf(self.bearing_stiffness):
                raise InputError(
                    "bearing_stiffness", self.bearing_stiffness, "only for kind = 'pile-bent'"
                )

    @property
    def seated_stiffness(self) -> float:
        """The spring's stiffness (N/m) before its play is taken up: ``stiffness`` without
        play, ``play_stiffness_ratio × stiffness`` with it."""
        return self.play_stiffness_ratio * self.stiffness if self.play > 0.0 else self.stiffness

    @property
    def has_cap(self) -> bool:
        """Whether the support adds a degree of freedom of its own: a cap on a compliant
        bearing. With a rigid seat the cap moves with the stringers, its mass and the piles'
        stiffness acting on the chord's own deflection there."""
        return self.kind == "pile-bent" and math.isfinite(self.bearing_stiffness)


RIGID = Support("rigid")


@dataclass(frozen=True)
class Structure:
    """Two chords over a row of spans on supports, with the rails on the chords.

    Attributes
    ----------
    name:
        A label.
    spans:
        The span lengths (m), in order along the track; the structure starts at ``x = 0``.
    supports:
        One :class:`Support` per span end (``len(spans) + 1``).
    chords:
        The two chords (chord 1 under rail 1 side first).
    chord_spacing:
        ``d``, centre-to-centre distance of the chords (m).
    rail_offsets:
        ``(d_n, d_f)``: distances of rail 1 and rail 2 from chord 1 (Eq. 4.14): a load on rail
        ``ρ`` goes a fraction ``d_ρ/d`` to chord 2 and the rest to chord 1.
    elements_per_span:
        Beam elements in each span (one value for all spans, or one per span).
    mass_model:
        ``"consistent"`` (Hermite cubic mass) or ``"lumped"`` (half an element's mass at
        each of its nodes, no rotary inertia).
    damping_ratio:
        ``ξ`` of the mass-proportional damping ``C = 2 ξ ω₁ M`` of the thesis (Section
        4.3.2.3), with ``ω₁`` the structure's lowest circular frequency.
    track:
        The rails over the bridge and the approaches (:class:`Track`); ``None`` for the
        thesis's idealisation, wheels directly on the chords and rigid ground off them.
    """

    name: str
    spans: tuple[float, ...]
    supports: tuple[Support, ...]
    chords: tuple[Chord, Chord]
    chord_spacing: float
    rail_offsets: tuple[float, float]
    elements_per_span: tuple[int, ...] = (8,)
    mass_model: MassModel = "consistent"
    damping_ratio: float = 0.0
    track: Track | None = None

    def __post_init__(self) -> None:
        spans = tuple(float(value) for value in self.spans)
        if not spans:
            raise InputError("spans", self.spans, "at least one span length")
        for index, value in enumerate(spans):
            positive(f"spans[{index}]", value)
        object.__setattr__(self, "spans", spans)
        if len(self.supports) != len(spans) + 1:
            raise InputError(
                "supports", len(self.supports), f"one support per span end ({len(spans) + 1})"
            )
        if len(self.chords) != 2:
            raise InputError("chords", len(self.chords), "two chords")
        for index, chord in enumerate(self.chords):
            chord.validate(len(spans), f"chords[{index}]")
        counts = tuple(self.elements_per_span)
        if len(counts) == 1:
            counts = counts * len(spans)
        if len(counts) != len(spans):
            raise InputError(
                "elements_per_span",
                self.elements_per_span,
                f"one count or one per span ({len(spans)})",
            )
        for index, count in enumerate(counts):
            integer_at_least(f"elements_per_span[{index}]", count, 1)
        object.__setattr__(self, "elements_per_span", counts)
        spacing = positive("chord_spacing", self.chord_spacing)
        object.__setattr__(self, "rail_offsets", check_rail_offsets(self.rail_offsets, spacing))
        if self.mass_model not in ("consistent", "lumped"):
            raise InputError("mass_model", self.mass_model, "'consistent' or 'lumped'")
        ratio = non_negative("damping_ratio", self.damping_ratio)
        if ratio >= 1.0:
            raise InputError("damping_ratio", self.damping_ratio, "a fraction below 1")

    @property
    def length(self) -> float:
        """The total length of the structure."""
        return float(sum(self.spans))

    @property
    def support_positions(self) -> tuple[float, ...]:
        """``x`` of every support, from 0 to :attr:`length`."""
        positions = [0.0]
        for value in self.spans:
            positions.append(positions[-1] + value)
        return tuple(positions)

    def chord_share(self, rail: int) -> float:
        """``γ = d_ρ / d``: the fraction of a load on ``rail`` (1 or 2) carried by chord 2."""
        return self.rail_offsets[rail - 1] / self.chord_spacing


@dataclass(frozen=True)
class Rail:
    """One rail as a beam (SI units).

    Attributes
    ----------
    flexural_rigidity:
        ``EI`` of the rail about its horizontal axis (N·m²); 115 RE rail: ``I = 65.6 in⁴``
        (AREMA Manual, Ch. 4), ``EI ≈ 5.5·10⁶ N·m²``.
    mass_per_length:
        Mass of the rail with its share of ties and fastenings (kg/m).
    """

    flexural_rigidity: float
    mass_per_length: float

    def __post_init__(self) -> None:
        positive("flexural_rigidity", self.flexural_rigidity)
        positive("mass_per_length", self.mass_per_length)


@dataclass(frozen=True)
class Track:
    """The rails over the bridge and over the approaches on each side.

    Over an approach each rail is a beam on a Winkler foundation whose modulus is Talbot's
    track modulus ``u`` (load per unit length of rail per unit deflection, thesis Section
    3.6.1, Table 3.9), or the initial slope ``K₀`` of the Kerr–Shenton bilinear fit (Table
    3.10). Over the bridge each rail rests on its chords through the deck: a distributed
    spring (ties and pads on an open deck; the ballast layer on a ballast deck) between the
    rail and ``(1-γ) w₁ + γ w₂`` of the chords under it. The rails are pinned at the far ends
    of the approaches, which must be long enough for the entry there not to reach the bridge.

    Attributes
    ----------
    rail:
        The rail.
    deck_stiffness, deck_damping:
        Rail–chord connection over the bridge, per unit length of rail (N/m per m, N·s/m
        per m).
    approach_modulus:
        Track modulus of the (left, right) approach, per rail (N/m per m).
    approach_damping:
        Viscous damping of the approach foundation per unit length (N·s/m per m).
    approach_lengths:
        Lengths of the (left, right) approaches (m).
    element_length:
        Target length of the rail elements over the approaches (m).
    """

    rail: Rail
    deck_stiffness: float
    approach_modulus: tuple[float, float]
    approach_lengths: tuple[float, float]
    deck_damping: float = 0.0
    approach_damping: float = 0.0
    element_length: float = 0.5

    def __post_init__(self) -> None:
        positive("deck_stiffness", self.deck_stiffness)
        non_negative("deck_damping", self.deck_damping)
        non_negative("approach_damping", self.approach_damping)
        positive("element_length", self.element_length)
        for name in ("approach_modulus", "approach_lengths"):
            pair = tuple(getattr(self, name))
            if len(pair) != 2:
                raise InputError(name, pair, "two values (left approach, right approach)")
            for index, value in enumerate(pair):
                positive(f"{name}[{index}]", value)
            object.__setattr__(self, name, (float(pair[0]), float(pair[1])))
