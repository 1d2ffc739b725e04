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


def midspan_segment_mask(span: Span, positions: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Wheels on a segment next to the midspan node: ``|x - ℓ/2| <= ℓ_s``."""
    return np.abs(np.asarray(positions) - 0.5 * span.length) <= span.segment_length * (1 + 1e-12)
