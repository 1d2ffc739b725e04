"""Calibration tests and track moduli (thesis Section 3.7.1).

All functions take and return SI units (N, m, Pa, N/m, N/m²).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from railbridge.errors import InputError

#: Eq. 3.1's coefficient for a span simply supported at one end and continuous at the other.
THESIS_CONTINUITY_COEFFICIENT = 69.0


def stiffness(load: float, deflection: float) -> float:
    """``P / Δ`` at a load level (Table 3.2)."""
    if deflection <= 0.0:
        raise InputError("deflection", deflection, "a positive deflection")
    return load / deflection


def modulus_from_stiffness(
    span_stiffness: float,
    length: float,
    moment_of_inertia: float,
    continuity_coefficient: float = THESIS_CONTINUITY_COEFFICIENT,
) -> float:
    """Eq. 3.1: ``E = (P/Δ) L³ / (c I)``.

    ``c = 48`` for a simply supported span loaded at midspan; the thesis uses ``c = 69`` for a
    stringer simply supported at one end and continuous over the next bent at the other.
    """
    return span_stiffness * length**3 / (continuity_coefficient * moment_of_inertia)


def talbot_track_modulus(load: float, deflection: float, rail_flexural_rigidity: float) -> float:
    """Eq. 3.2 (Talbot): ``K = ¼ ((P/w)⁴ / EI)^(1/3)`` for a rail on a linear elastic support,
    from the rail deflection ``w`` under a wheel load ``P``."""
    if deflection <= 0.0:
        raise InputError("deflection", deflection, "a positive deflection")
    return float(0.25 * ((load / deflection) ** 4 / rail_flexural_rigidity) ** (1.0 / 3.0))


@dataclass(frozen=True)
class BilinearTrackModulus:
    """Kerr and Shenton's bi-linear track: modulus ``k0`` up to the deflection ``w0`` (the
    play), ``k1`` beyond it (Table 3.10)."""

    k0: float
    w0: float
    k1: float


def kerr_shenton_fit(
    loads: ArrayLike, deflections: ArrayLike, rail_flexural_rigidity: float
) -> BilinearTrackModulus:
    """Fit two straight lines to load-deflection points, meeting at ``w0``, and express each
    slope as a Talbot modulus (``K = ¼ ((dP/dw)⁴/EI)^(1/3)``), after Kerr and Shenton (1986).

    The break point is the one of least squared error among the measured deflections.
    """
    p = np.asarray(loads, dtype=float)
    w = np.asarray(deflections, dtype=float)
    if p.size != w.size or p.size < 4:
        raise InputError("loads", p.size, "at least four load-deflection points, as many as w")
    order = np.argsort(w)
    p, w = p[order], w[order]
    best: tuple[float, float, float, float] | None = None
    for index in range(1, p.size - 2):
        w0 = w[index]
        slope0 = float(np.sum(p[: index + 1] * w[: index + 1]) / np.sum(w[: index + 1] ** 2))
        rest = slice(index, None)
        slope1 = float(
            np.sum((p[rest] - slope0 * w0) * (w[rest] - w0)) / np.sum((w[rest] - w0) ** 2)
        )
        model = np.where(w <= w0, slope0 * w, slope0 * w0 + slope1 * (w - w0))
        error = float(np.sum((model - p) ** 2))
        if best is None or error < best[0]:
            best = (error, w0, slope0, slope1)
    assert best is not None
    _, w0, slope0, slope1 = best

    def modulus(slope: float) -> float:
        return float(0.25 * (slope**4 / rail_flexural_rigidity) ** (1.0 / 3.0))

    return BilinearTrackModulus(k0=modulus(slope0), w0=float(w0), k1=modulus(slope1))
