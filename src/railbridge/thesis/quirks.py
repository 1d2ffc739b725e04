"""The effect of each quirk of the original program on a thesis case (for the errata page).

Runs a case in the ``dytmopn-1990`` fidelity with all quirks, then with each one switched off
in turn, and reports the midspan maxima in the thesis's units.
"""

from __future__ import annotations

from dataclasses import dataclass

from railbridge.assembly.system import build_system
from railbridge.solve.legacy import QUIRKS, Dytmopn1990Formulation
from railbridge.solve.simulate import run_formulation
from railbridge.thesis.chapter4 import CaseSpec, thesis_value


@dataclass(frozen=True)
class QuirkEffect:
    """Midspan maxima (thesis units) of a case with one quirk switched off (or ``"none"``)."""

    without: str
    load_kips: tuple[float, float]
    displacement_mm: tuple[float, float]
    acceleration_max_g: tuple[float, float]


def quirk_effects(case: CaseSpec) -> list[QuirkEffect]:
    """The case with every quirk, then without each quirk in turn."""
    scenario = case.scenario("dytmopn-1990")
    system = build_system(scenario)
    effects = []
    for without in ["none", *sorted(QUIRKS)]:
        quirks = QUIRKS - {without}
        summary = run_formulation(Dytmopn1990Formulation(scenario, system, quirks=quirks)).summary()

        def pair(quantity: str, summary: object = summary) -> tuple[float, float]:
            return (
                round(thesis_value(summary, quantity, "left rail"), 2),  # type: ignore[arg-type]
                round(thesis_value(summary, quantity, "right rail"), 2),  # type: ignore[arg-type]
            )

        effects.append(
            QuirkEffect(
                without=without,
                load_kips=pair("maximum wheel-rail load"),
                displacement_mm=pair("maximum midspan displacement"),
                acceleration_max_g=pair("maximum midspan acceleration"),
            )
        )
    return effects
