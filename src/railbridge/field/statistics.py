"""Statistics of reduced field values (thesis Sections 3.7.2-3.7.3, 5.1.2)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from railbridge.errors import InputError
from railbridge.field.design import impact_percent


@dataclass(frozen=True)
class LimitLines:
    """Straight upper and lower lines ``DLF = intercept + slope·V`` that hold a share of the
    values between them (the "upper and lower limit lines" of Figures 3.59-3.64)."""

    slope: float
    lower_intercept: float
    upper_intercept: float
    coverage: float

    def upper(self, speed: ArrayLike) -> np.ndarray:
        """The upper line at ``speed``."""
        return self.upper_intercept + self.slope * np.asarray(speed, dtype=float)

    def lower(self, speed: ArrayLike) -> np.ndarray:
        """The lower line at ``speed``."""
        return self.lower_intercept + self.slope * np.asarray(speed, dtype=float)


def limit_lines(speeds: ArrayLike, values: ArrayLike, coverage: float = 0.95) -> LimitLines:
    """Parallel lines about the least-squares trend that hold ``coverage`` of the values:
    the trend shifted by the ``(1 ± coverage)/2`` quantiles of the residuals. The thesis left
    out a few inconsistent (caboose) values so that its envelopes hold about 95 %."""
    v = np.asarray(speeds, dtype=float)
    y = np.asarray(values, dtype=float)
    if v.size != y.size or v.size < 3:
        raise InputError("values", y.size, "three or more values, one per speed")
    if not 0.0 < coverage < 1.0:
        raise InputError("coverage", coverage, "a fraction between 0 and 1")
    slope, intercept = np.polyfit(v, y, 1)
    residuals = y - (intercept + slope * v)
    low, high = np.quantile(residuals, [(1 - coverage) / 2, (1 + coverage) / 2])
    return LimitLines(float(slope), float(intercept + low), float(intercept + high), coverage)


def share_below_impact(
    dynamic_loads: ArrayLike, static_loads: ArrayLike, threshold_percent: float = 30.0
) -> float:
    """Percentage of the values whose impact (Eq. 5.10) is below ``threshold_percent``
    (Table 5.2 uses 30 %)."""
    dynamic = np.asarray(dynamic_loads, dtype=float)
    static = np.asarray(static_loads, dtype=float)
    impacts = np.array(
        [impact_percent(float(d), float(s)) for d, s in zip(dynamic, static, strict=True)]
    )
    return float(100.0 * np.mean(impacts < threshold_percent))


def dynamic_displacement_factors(
    dynamic: float,
    calibration: float | None = None,
    computed: float | None = None,
    crawl: float | None = None,
) -> dict[str, float]:
    """Section 3.7.3.1: ``D_d/D_calib``, ``D_d/D_compu`` and ``D_d/D_crawl`` for whichever
    static references are given."""
    factors = {}
    for name, reference in (("calibration", calibration), ("computed", computed), ("crawl", crawl)):
        if reference is not None:
            if reference <= 0.0:
                raise InputError(name, reference, "a positive displacement")
            factors[name] = dynamic / reference
    return factors
