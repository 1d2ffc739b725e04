"""Design formulas for dynamic wheel loads (thesis Section 5.1.2, Eq. 5.1-5.10)."""

from __future__ import annotations

#: Contact areas of Eq. 5.2 (in²): a 33 in wheel and a 40 in wheel.
CONTACT_AREA_33_IN = 0.19
CONTACT_AREA_40_IN = 0.24


def talbot_dlf(speed_mph: float, wheel_diameter_in: float = 33.0) -> float:
    """Eq. 5.1-5.3: ``1 + 0.01 (V - 5) f₁``, not below 1, with ``f₁ = A₃₃/A_w`` (Eq. 5.2)
    for a 40 in wheel (0.19/0.24) and 1 for a 33 in wheel."""
    factor = 1.0 if wheel_diameter_in == 33.0 else CONTACT_AREA_33_IN / CONTACT_AREA_40_IN
    return max(1.0, 1.0 + 0.01 * (speed_mph - 5.0) * factor)


def area_dlf(speed_mph: float, wheel_diameter_in: float = 33.0) -> float:
    """Eq. 5.4-5.6 (A.R.E.A.): ``1 + θ`` with ``θ = (33 V)/(D_w 100)``."""
    return 1.0 + 33.0 * speed_mph / (wheel_diameter_in * 100.0)


def uppal_dlf(speed_mph: float) -> float:
    """Eq. 5.9, the thesis's fit to its measurements: ``1.13 + 5.80×10⁻³ V``."""
    return 1.13 + 5.80e-3 * speed_mph


def impact_percent(dynamic_load: float, static_load: float) -> float:
    """Eq. 5.10: ``I = (L_d/L_s - 1) × 100``."""
    return (dynamic_load / static_load - 1.0) * 100.0


def bending_stress_from_displacement(
    net_displacement: float, static_displacement: float, static_stress: float
) -> float:
    """Table 5.6: the stress scales with the net displacement (measured less rigid-body
    movement) over the calibrated static displacement under the static stress."""
    return static_stress * net_displacement / static_displacement
