"""Static moving-load analysis of a simply supported span (thesis Table 3.12, simple spans).

A train of wheel loads rolls across a span of length ``L``; the influence lines of the
midspan shear, moment and deflection give their extreme values (Section 3.7.3.1: "the method
of influence lines considering the test train a series of moving loads"). Continuous spans
(the rest of Table 3.12) are not yet covered.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from railbridge.errors import InputError


@dataclass(frozen=True)
class MidspanEnvelope:
    """Extremes at midspan of one chord under the rolling loads (SI: N, N m, and the
    deflection times EI in N m³, so that any EI can be applied)."""

    shear_min: float
    shear_max: float
    moment_max: float
    deflection_times_ei: float


def simple_span_envelope(
    loads: ArrayLike, distances: ArrayLike, length: float, resolution: float = 0.005
) -> MidspanEnvelope:
    """Roll the loads (each ``distances[i]`` behind the first) across the span in steps of
    ``resolution`` (m) and keep the extremes of the midspan shear, moment and deflection."""
    p = np.asarray(loads, dtype=float)
    d = np.asarray(distances, dtype=float)
    if p.size != d.size or p.size == 0:
        raise InputError("loads", p.size, "as many loads as distances, at least one")
    if length <= 0.0:
        raise InputError("length", length, "a positive span")
    fronts = np.arange(0.0, d.max() + length + resolution, resolution)
    x = fronts[:, None] - d[None, :]
    on = (x > 0.0) & (x < length)
    left = x <= 0.5 * length
    moment = np.where(on, p * np.where(left, x / 2.0, (length - x) / 2.0), 0.0).sum(axis=1)
    shear = np.where(
        on, p * np.where(x < 0.5 * length, -x / length, (length - x) / length), 0.0
    ).sum(axis=1)
    b = np.where(left, x, length - x)
    deflection = np.where(on, p * b * (3.0 * length**2 - 4.0 * b**2) / 48.0, 0.0).sum(axis=1)
    return MidspanEnvelope(
        float(shear.min()), float(shear.max()), float(moment.max()), float(deflection.max())
    )
