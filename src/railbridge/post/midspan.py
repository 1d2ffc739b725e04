"""Where "midspan" is on a lumped span, for displacements, accelerations and wheel loads."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from railbridge.model.span import Span


def midspan_weights(span: Span) -> NDArray[np.float64]:
    """``(2, 2n)``: rows that give the midspan value of chord 1 and chord 2 from node values.

    With an even number of segments the midspan is a node; with an odd number it lies midway
    between the two central nodes and is their average (linear between nodes, Eq. 4.14).
    """
    n = span.nodes_per_chord
    weights = np.zeros((2, 2 * n))
    half = span.segments / 2.0
    left = int(np.floor(half))
    alpha = half - left
    for chord in (0, 1):
        if left >= 1:
            weights[chord, chord * n + left - 1] += 1.0 - alpha
        if alpha > 0.0 and left + 1 <= n:
            weights[chord, chord * n + left] += alpha
    return weights


def midspan_segment_mask(
    span: Span, positions: NDArray[np.float64], step_travel: float = 0.0
) -> NDArray[np.bool_]:
    """Wheels next to midspan: ``|x - ℓ/2| <= ℓ_s``, or ``<= V Δt / 2`` when that is wider
    (``step_travel = V Δt``; see :func:`midspan_reach`)."""
    reach = midspan_reach(span, step_travel)
    return np.abs(np.asarray(positions) - 0.5 * span.length) <= reach * (1 + 1e-12)


def loaded_chord(span: Span) -> int | None:
    """The one chord (0 or 1) that carries every rail, or ``None`` when both chords do.

    A span whose rails both lie on chord 1 (``d_n = d_f = 0``, how
    :func:`railbridge.model.loads.single_beam` poses a single beam) or both on chord 2 is one
    beam: the other chord carries nothing and stays at rest, and the two wheels of an axle act
    at the same point of the loaded one.
    """
    shares = (span.chord_share(1), span.chord_share(2))
    if all(share == 0.0 for share in shares):
        return 0
    if all(share == 1.0 for share in shares):
        return 1
    return None


def midspan_reach(span: Span, step_travel: float) -> float:
    """Half-width of the window about midspan in which a wheel counts as *next to midspan*.

    One segment length ``ℓ_s`` (the wheel is on a segment next to the midspan node), but not
    less than half the distance ``V Δt`` a wheel moves in a time step: on a fine mesh
    (``ℓ_s < V Δt / 2``, e.g. 2000 segments) a wheel could otherwise cross the window between
    two steps and no wheel-rail load next to midspan would ever be recorded.
    """
    return max(span.segment_length, 0.5 * step_travel)
