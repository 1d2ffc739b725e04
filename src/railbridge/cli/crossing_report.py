"""``railbridge run`` for a scenario with a ``[structure]``: one crossing of a multi-span
structure (:mod:`railbridge.io.crossing_file`), printed as a table per span or as JSON."""

from __future__ import annotations

import json
import sys
from collections.abc import Callable, Mapping
from typing import Any

from railbridge.io.units import STANDARD_GRAVITY

MPH = 0.44704


def run_crossing(
    document: Mapping[str, Any], as_json: bool, progress: Callable[[float], None] | None
) -> int:
    """Run the crossing ``document`` describes and print its summary (SI in JSON)."""
    from railbridge.io.crossing_file import crossing_from_document
    from railbridge.results.factors import summarise
    from railbridge.solve.crossing import simulate_crossing

    scenario = crossing_from_document(document)
    crossing = simulate_crossing(scenario, progress)
    summary = summarise(crossing)
    if summary.separations:
        print(
            f"railbridge: warning: {summary.separations} interval(s) of negative contact force: "
            "a wheel would leave the rail there (the linear contact keeps it on)",
            file=sys.stderr,
        )
    structure = scenario.structure
    if as_json:
        print(
            json.dumps(
                {
                    "scenario": {
                        "structure": structure.name,
                        "spans_m": list(structure.spans),
                        "track": structure.track is not None,
                        "train": scenario.train.name,
                        "vehicles": len(scenario.train.vehicles),
                        "speed_m_s": scenario.speed,
                        "time_step_s": scenario.time_step,
                        "spectral_radius": scenario.integrator.spectral_radius,
                        "gravity_m_s2": scenario.gravity,
                        "steps": scenario.step_count,
                        "dofs": crossing.system.size,
                    },
                    "summary": summary.to_dict(),
                },
                indent=2,
            )
        )
        return 0
    print(
        f"{structure.name}: {len(structure.spans)} span(s), {crossing.system.size} degrees of "
        f"freedom; {scenario.train.name} at {scenario.speed / MPH:.1f} mph, "
        f"{scenario.step_count} steps of {scenario.time_step * 1e3:g} ms"
    )
    print(
        f"  span  midspan   deflection (mm)   DDF          wheel load (kN)   DLF          "
        f"acceleration (g, {summary.cutoff_hz:g} Hz)"
    )
    for row in summary.spans:
        print(
            f"  {row.span:4d}  {row.midspan_m:6.2f} m  "
            f"{row.deflection_m[0] * 1e3:6.3f} {row.deflection_m[1] * 1e3:6.3f}     "
            f"{row.ddf[0]:.3f} {row.ddf[1]:.3f}  "
            f"{row.wheel_load_n[0] / 1e3:7.1f} {row.wheel_load_n[1] / 1e3:7.1f}   "
            f"{row.dlf[0]:.3f} {row.dlf[1]:.3f}  "
            f"{row.acceleration_m_s2[0] / STANDARD_GRAVITY:.3f} "
            f"{row.acceleration_m_s2[1] / STANDARD_GRAVITY:.3f}"
        )
    loads = "  ".join(
        f"{k}: {a / 1e3:.0f}/{b / 1e3:.0f}"
        for k, (a, b) in enumerate(summary.support_reaction_max_n)
    )
    print(f"  largest support loads, chord 1/2 (kN): {loads}")
    print(
        "  (pairs: chord 1 and 2 for deflections, DDF, accelerations; rail 1 and 2 for loads "
        f"and DLF; peak raw contact force {summary.peak_contact_force_n / 1e3:.1f} kN)"
    )
    return 0
