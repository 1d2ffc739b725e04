"""Readable text for the command line (no computation here)."""

from __future__ import annotations

from railbridge.io.units import KIP
from railbridge.model.scenario import Scenario
from railbridge.post.summary import Summary


def summary_text(scenario: Scenario, summary: Summary) -> str:
    """A few lines describing the run and its results, in SI and the thesis's units."""
    g = 9.80665
    d = summary.midspan_displacement_max_m
    s = summary.midspan_static_displacement_max_m
    amax = summary.midspan_acceleration_max_m_s2
    amin = summary.midspan_acceleration_min_m_s2
    load = summary.midspan_wheel_load_max_n
    lines = [
        f"bridge     {scenario.span.name} ({scenario.span.segments} segments, "
        f"damping {100 * scenario.span.damping_ratio:.1f} %)",
        f"train      {scenario.train.name} ({len(scenario.train.vehicles)} vehicles)",
        f"run        {scenario.speed:.3f} m/s ({scenario.speed / 0.44704:.1f} mph), "
        f"{scenario.integrator.method}, dt = {1000 * scenario.time_step:g} ms, "
        f"{summary.steps} steps, fidelity {scenario.fidelity}",
        f"f1         {summary.fundamental_frequency_hz:.2f} Hz (one chord)",
        "                         rail/chord 1 (left)   rail/chord 2 (right)",
        f"max displacement         {1000 * d[0]:10.3f} mm        {1000 * d[1]:10.3f} mm",
        f"max static displacement  {1000 * s[0]:10.3f} mm        {1000 * s[1]:10.3f} mm",
        f"DDF                      {summary.dynamic_displacement_factor[0]:10.3f}"
        f"           {summary.dynamic_displacement_factor[1]:10.3f}",
        f"max acceleration         {amax[0] / g:+10.3f} g         {amax[1] / g:+10.3f} g",
        f"min acceleration         {amin[0] / g:+10.3f} g         {amin[1] / g:+10.3f} g",
        f"max wheel-rail load      {load[0] / 1000:10.2f} kN        {load[1] / 1000:10.2f} kN"
        f"   ({load[0] / KIP:.2f} / {load[1] / KIP:.2f} kips)",
        f"DLF                      {summary.dynamic_load_factor[0]:10.3f}"
        f"           {summary.dynamic_load_factor[1]:10.3f}",
    ]
    return "\n".join(lines)
