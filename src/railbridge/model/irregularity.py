"""Rail irregularities: a vertical profile along the track that the wheels must follow.

A :class:`RailProfile` is piecewise linear through ``(position, elevation)`` points, with the
elevation positive **downward** (a dip, such as a low spot at the bridge approach), measured
along the track from the span's entry support (negative positions lie on the approach) and
zero outside the points given. It enters the suspension compression of every wheel,
``s_i = a_iᵀ y - N_iᵀ u - r(x_i)``, and its rate ``ṡ_i`` through ``-V r'(x_i)``, as the
design notes put it; the inertia of the unsprung mass following the profile (``M_u V² r''``)
is left out, like the other convective terms of Eq. 4.15.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.errors import InputError
from railbridge.model._checks import finite


@dataclass(frozen=True)
class RailProfile:
    """A piecewise-linear vertical rail profile, the same under both rails (SI units)."""

    positions: tuple[float, ...] = ()
    elevations: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        positions = tuple(finite(f"positions[{i}]", x) for i, x in enumerate(self.positions))
        elevations = tuple(finite(f"elevations[{i}]", r) for i, r in enumerate(self.elevations))
        if len(positions) != len(elevations):
            raise InputError(
                "elevations", len(elevations), f"{len(positions)} values, one per position"
            )
        if len(positions) == 1:
            raise InputError("positions", positions, "none, or at least two points")
        for i in range(1, len(positions)):
            if not positions[i] > positions[i - 1]:
                raise InputError("positions", positions, "strictly increasing positions")
        object.__setattr__(self, "positions", positions)
        object.__setattr__(self, "elevations", elevations)

    @property
    def is_smooth(self) -> bool:
        """True for the empty profile (no irregularity)."""
        return len(self.positions) == 0

    def elevation(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """``r(x)``: zero outside the points."""
        if self.is_smooth:
            return np.zeros_like(np.asarray(x, dtype=float))
        return np.interp(x, self.positions, self.elevations, left=0.0, right=0.0)

    def slope(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """``r'(x)``: the slope of the segment ``x`` lies on (zero outside)."""
        x = np.asarray(x, dtype=float)
        if self.is_smooth:
            return np.zeros_like(x)
        p = np.asarray(self.positions)
        r = np.asarray(self.elevations)
        slopes = np.diff(r) / np.diff(p)
        index = np.searchsorted(p, x, side="right") - 1
        inside = (index >= 0) & (index < slopes.size)
        return np.where(inside, slopes[np.clip(index, 0, slopes.size - 1)], 0.0)
