"""The bridge span: two parallel simply supported stringer chords (thesis Section 4.3).

Each chord is divided into equal segments; the distributed mass of track, deck and chord is
lumped at the segment joints (nodes), each with one vertical degree of freedom. The two rails
run parallel to the chords; rail ``ρ`` lies at a distance ``d_ρ`` from chord 1 (``d_n`` and
``d_f`` of Eq. 4.14), so that a wheel load on it goes a fraction ``d_ρ/d`` to chord 2 and the
rest to chord 1, where ``d`` is the centre-to-centre spacing of the chords.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from railbridge.errors import InputError
from railbridge.model._checks import (
    check_rail_offsets,
    integer_at_least,
    non_negative,
    positive,
)

DeckType = Literal["open", "ballast"]


@dataclass(frozen=True)
class Span:
    """A two-chord simply supported span (SI units: m, Pa, m⁴, m², kg/m³, N/m).

    Attributes
    ----------
    name:
        A label.
    length:
        ``ℓ``, the span between supports.
    segments:
        ``n_s``, equal segments per chord; each chord has ``n_s - 1`` interior nodes.
    elastic_modulus:
        ``E`` of the chord material.
    moment_of_inertia:
        ``I`` of one chord (all its effective stringers).
    area:
        ``A_g``, gross cross-sectional area of one chord (for its self-weight).
    density:
        ``ρ``, mass density of the chord material.
    deck_load:
        ``w``, dead weight of track and deck carried by one chord, per unit length.
    damping_ratio:
        ``ξ``, viscous damping of the chords as a fraction of critical, in the fundamental mode.
    chord_spacing:
        ``d``, centre-to-centre distance of the two chords.
    rail_offsets:
        ``(d_n, d_f)``, distances of rail 1 and rail 2 from chord 1.
    deck:
        ``"open"`` or ``"ballast"``.
    """

    name: str
    length: float
    segments: int
    elastic_modulus: float
    moment_of_inertia: float
    area: float
    density: float
    deck_load: float
    damping_ratio: float
    chord_spacing: float
    rail_offsets: tuple[float, float]
    deck: DeckType = "open"

    def __post_init__(self) -> None:
        positive("length", self.length)
        integer_at_least("segments", self.segments, 2)
        positive("elastic_modulus", self.elastic_modulus)
        positive("moment_of_inertia", self.moment_of_inertia)
        non_negative("area", self.area)
        non_negative("density", self.density)
        non_negative("deck_load", self.deck_load)
        ratio = non_negative("damping_ratio", self.damping_ratio)
        if ratio >= 1.0:
            raise InputError("damping_ratio", self.damping_ratio, "a fraction below 1")
        spacing = positive("chord_spacing", self.chord_spacing)
        object.__setattr__(self, "rail_offsets", check_rail_offsets(self.rail_offsets, spacing))
        if self.deck not in ("open", "ballast"):
            raise InputError("deck", self.deck, "'open' or 'ballast'")

    @property
    def segment_length(self) -> float:
        """``ℓ_s = ℓ / n_s``."""
        return self.length / self.segments

    @property
    def nodes_per_chord(self) -> int:
        """``n = n_s - 1`` interior nodes on each chord."""
        return self.segments - 1

    @property
    def flexural_rigidity(self) -> float:
        """``EI`` of one chord."""
        return self.elastic_modulus * self.moment_of_inertia

    def mass_per_length(self, gravity: float) -> float:
        """``w/g + A_g ρ``: the mass per unit length of one chord with its track and deck."""
        return self.deck_load / gravity + self.area * self.density

    def chord_share(self, rail: int) -> float:
        """``γ = d_ρ / d``: the fraction of a load on ``rail`` (1 or 2) carried by chord 2."""
        return self.rail_offsets[rail - 1] / self.chord_spacing
