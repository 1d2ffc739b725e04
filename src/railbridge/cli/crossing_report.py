"""``railbridge run`` for a scenario with a ``[structure]``: one crossing of a multi-span
structure (:mod:`railbridge.io.crossing_file`), printed as a table per span and a table per
named section, or as JSON; ``--histories`` writes the named sections' and the wheels'
histories."""

from __future__ import annotations

import json
import sys
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from railbridge.io.units import STANDARD_GRAVITY

if TYPE_CHECKING:
    from railbridge.results.crossing import Crossing
    from railbridge.results.factors import CrossingSummary

MPH = 0.44704


def history_columns(crossing: Crossing, cutoff: float) -> dict[str, Any]:
    """The columns ``--histories`` writes: ``time_s``, every named section's
    (:meth:`~railbridge.results.crossing.Crossing.section_histories`) and every wheel's
    contact force raw and low-pass filtered (``wheel3/rail1/contact_force_n``,
    ``wheel3/rail1/contact_force_60hz_n``)."""
    from railbridge.results.crossing import lowpass

    force = crossing.contact_force()
    filtered = lowpass(force, crossing.time_step, cutoff)
    columns: dict[str, Any] = {"time_s": crossing.time, **crossing.section_histories(None, cutoff)}
    for k, rail in enumerate(crossing.system.wheels.rail):
        key = f"wheel{k + 1}/rail{int(rail)}/contact_force"
        columns[f"{key}_n"] = force[:, k]
        columns[f"{key}_{cutoff:g}hz_n"] = filtered[:, k]
    system = crossing.system
    history = crossing.histories.acceleration
    for k, label in enumerate(system.dofs.labels):
        if label.startswith("vehicle") and label.endswith("bounce"):
            columns[f"{label}/acceleration_m_s2"] = history[:, k]
            columns[f"{label}/acceleration_{cutoff:g}hz_m_s2"] = lowpass(
                history[:, k], crossing.time_step, cutoff
            )
    strokes, forces = crossing.spring_strokes(), crossing.spring_forces()
    for k, row in enumerate(system.springs):
        columns[f"{row.label}/stroke_m"] = strokes[:, k]
        columns[f"{row.label}/force_n"] = forces[:, k]
    strokes, forces = crossing.wedge_strokes(), crossing.wedge_forces()
    for k, label in enumerate(system.wedges.labels):
        columns[f"{label}/stroke_m"] = strokes[:, k]
        columns[f"{label}/friction_force_n"] = forces[:, k]
    return columns


def write_columns(path: Path, columns: Mapping[str, Any], metadata: Mapping[str, Any]) -> None:
    """Write ``columns`` to ``path`` (.csv, or .parquet carrying ``metadata`` as JSON under
    the schema key ``railbridge``, as
    :meth:`railbridge.results.response.Response.write_histories` does)."""
    import pandas as pd

    from railbridge.results.describe import histories_format

    frame = pd.DataFrame(dict(columns))
    if histories_format(str(path)) == "csv":
        frame.to_csv(path, index=False)
        return
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.Table.from_pandas(frame, preserve_index=False)
    extra = {b"railbridge": json.dumps(metadata).encode("utf-8")}
    pq.write_table(table.replace_schema_metadata({**(table.schema.metadata or {}), **extra}), path)


def section_lines(summary: CrossingSummary) -> list[str]:
    """The printed table of the named sections: one row per chord or rail of each."""
    lines = [
        "  named sections: least and largest deflection, moment and shear (moment and shear "
        "from element equilibrium), largest |acceleration| raw and low-pass filtered, largest "
        "support load",
        f"  (low-pass filter: {summary.cutoff_hz:g} Hz, {summary.filter})",
        f"  {'section':<18s} {'x (m)':>7s}  {'member':6s}  {'deflection (mm)':15s}   "
        f"{'moment (kN m)':15s}   {'shear (kN)':15s}   "
        f"{f'acc. (g) raw, {summary.cutoff_hz:g} Hz':19s} {'support (kN)':>12s}",
    ]
    for section in summary.sections:
        for index, row in enumerate(section.members):
            head = f"{section.name:<18s} {section.position_m:7.2f}" if index == 0 else " " * 26
            support = (
                "" if row.support_reaction_n is None else f"{row.support_reaction_n[1] / 1e3:12.1f}"
            )
            lines.append(
                f"  {head}  {row.member:6s}  "
                f"{row.deflection_m[0] * 1e3:7.3f} {row.deflection_m[1] * 1e3:7.3f}   "
                f"{row.moment_n_m[0] / 1e3:7.1f} {row.moment_n_m[1] / 1e3:7.1f}   "
                f"{row.shear_n[0] / 1e3:7.1f} {row.shear_n[1] / 1e3:7.1f}   "
                f"{row.acceleration_m_s2 / STANDARD_GRAVITY:9.3f} "
                f"{row.acceleration_filtered_m_s2 / STANDARD_GRAVITY:9.3f} {support}".rstrip()
            )
    return lines


def vehicle_lines(summary: CrossingSummary) -> list[str]:
    """The printed table of the vehicles: accelerations, contact forces, separations."""
    flights = "flights" if summary.contact != "linear" else "negative"
    lines = [
        f"  vehicles (contact: {summary.contact}): largest body and truck acceleration "
        f"({summary.cutoff_hz:g} Hz), contact force raw and filtered, least wheel load / "
        f"static, separations ({flights}: count, total ms, largest landing force)",
        f"  {'vehicle':<28s} {'body (g)':>8s} {'truck (g)':>9s} {'F raw (kN)':>10s} "
        f"{'F filt. (kN)':>12s} {'least':>6s} {'sep.':>4s} {'ms':>7s} {'landing (kN)':>12s}",
    ]
    for row in summary.vehicles:
        name = f"{row.vehicle} {row.name}"[:28]
        lines.append(
            f"  {name:<28s} {row.body_acceleration_m_s2 / STANDARD_GRAVITY:8.3f} "
            f"{row.truck_acceleration_m_s2 / STANDARD_GRAVITY:9.3f} "
            f"{row.contact_force_n / 1e3:10.1f} {row.contact_force_filtered_n / 1e3:12.1f} "
            f"{row.least_load_ratio:6.2f} {row.separations:4d} {row.flight_s * 1e3:7.1f} "
            f"{row.landing_force_n / 1e3:12.1f}"
        )
    return lines


def run_crossing(
    document: Mapping[str, Any],
    as_json: bool,
    progress: Callable[[float], None] | None,
    histories: Path | None = None,
) -> int:
    """Run the crossing ``document`` describes and print its summary (SI in JSON); write the
    named sections' and wheels' histories to ``histories`` if given (checked beforehand,
    :func:`railbridge.results.describe.histories_format`)."""
    from railbridge.io.crossing_file import crossing_from_document
    from railbridge.results.crossing import DEFAULT_CUTOFF
    from railbridge.results.factors import summarise
    from railbridge.solve.crossing import simulate_crossing

    scenario = crossing_from_document(document)
    if scenario.contact != "linear" and scenario.rail_steps_at_ends:
        print(
            "railbridge: warning: the structure has no track and an end support that moves: "
            "the rail steps where the wheels come on and off it, and a contact that separates "
            "takes that as an impact (give [structure.track] with approaches)",
            file=sys.stderr,
        )
    crossing = simulate_crossing(scenario, progress)
    columns = history_columns(crossing, DEFAULT_CUTOFF) if histories is not None else None
    summary = summarise(crossing, DEFAULT_CUTOFF, columns=columns)
    if summary.separations and summary.contact == "linear":
        print(
            f"railbridge: warning: {summary.separations} interval(s) of negative contact force: "
            "a wheel would leave the rail there (the linear contact keeps it on; "
            "contact = 'hertz' or 'linear-unilateral' lets it fly)",
            file=sys.stderr,
        )
    structure = scenario.structure
    record = {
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
        "irregularity": scenario.irregularity.description,
        "contact": scenario.contact,
        "contact_damping_n_s_m": scenario.contact_damping,
        "sections": [
            {"name": s.name, "position_m": s.position, "chords": s.chords, "rails": s.rails}
            for s in scenario.report_sections
        ],
    }
    written = []
    if histories is not None and columns is not None:
        write_columns(histories, columns, record)
        written.append(str(histories))
    if as_json:
        print(
            json.dumps(
                {"scenario": record, "summary": summary.to_dict(), "written": written}, indent=2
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
    for line in section_lines(summary):
        print(line)
    for line in vehicle_lines(summary):
        print(line)
    if histories is not None:
        print(f"histories written to {histories} ({crossing.time.size} rows)")
    return 0
