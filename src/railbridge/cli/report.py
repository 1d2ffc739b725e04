"""Readable text for the command line (no computation here)."""

from __future__ import annotations

import math

from railbridge.io.units import KIP, STANDARD_GRAVITY
from railbridge.model.scenario import Scenario
from railbridge.post.summary import Summary
from railbridge.results.describe import MPH


def _row(label: str, values: tuple[float, ...], scale: float, unit: str, form: str) -> str:
    """One line of the results table: ``label`` and each value divided by ``scale``."""
    cells = "".join(f"{f'{value / scale:{form}} {unit}':22s}" for value in values)
    return f"{label:24s} {cells}".rstrip()


def summary_text(scenario: Scenario, summary: Summary) -> str:
    """A few lines describing the run and its results, in SI and the thesis's units.

    Two columns (chord and rail 1, chord and rail 2), or one for a single beam, whose wheel-rail
    load is that of a whole axle. A value that could not be computed is followed by the reason.
    """
    g = STANDARD_GRAVITY
    vehicles = len(scenario.train.vehicles)
    lines = [
        f"bridge     {scenario.span.name} ({scenario.span.segments} segments, "
        f"damping {100 * scenario.span.damping_ratio:.1f} %)",
        f"train      {scenario.train.name} ({vehicles} vehicle{'s' if vehicles != 1 else ''})",
        f"run        {scenario.speed:.3f} m/s ({scenario.speed / MPH:.1f} mph), "
        f"{scenario.integrator.method}, dt = {1000 * scenario.time_step:g} ms, "
        f"{summary.steps} steps, fidelity {scenario.fidelity}",
    ]
    if summary.single_beam:
        lines.append(f"f1         {summary.fundamental_frequency_hz:.2f} Hz")
        lines.append(f"{'':24s} single beam")
        load_label = "max axle load"
    else:
        lines.append(f"f1         {summary.fundamental_frequency_hz:.2f} Hz (one chord)")
        lines.append(f"{'':24s} rail/chord 1 (left)   rail/chord 2 (right)")
        load_label = "max wheel-rail load"
    load = summary.midspan_wheel_load_max_n
    kips = " / ".join(f"{value / KIP:.2f}" for value in load)
    load_line = f"{_row(load_label, load, 1000.0, 'kN', '10.2f')}   ({kips} kips)"
    if any(math.isnan(value) for value in load):
        load_line += "".join(f"   nan: {note}" for note in summary.notes)
    lines += [
        _row("max displacement", summary.midspan_displacement_max_m, 1e-3, "mm", "10.3f"),
        _row(
            "max static displacement",
            summary.midspan_static_displacement_max_m,
            1e-3,
            "mm",
            "10.3f",
        ),
        _row("DDF", summary.dynamic_displacement_factor, 1.0, "", "10.3f"),
        _row("max acceleration", summary.midspan_acceleration_max_m_s2, g, "g", "+10.3f"),
        _row("min acceleration", summary.midspan_acceleration_min_m_s2, g, "g", "+10.3f"),
        load_line,
        _row("DLF", summary.dynamic_load_factor, 1.0, "", "10.3f"),
    ]
    return "\n".join(lines)
