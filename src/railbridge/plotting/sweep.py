"""DLF and DDF against speed from a sweep table, like thesis Figures 3.59-3.64."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path
from typing import Any

from railbridge.plotting.histories import _pyplot


def plot_factors(rows: list[dict[str, Any]], path: Path) -> None:
    """One panel for DLF and one for DDF; a line per rail and per combination of the other
    grid values."""
    plt = _pyplot()
    groups: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        if row.get("error") or "speed_m_s" not in row:
            continue
        label = ", ".join(
            f"{key} {row[key]}"
            for key in ("fidelity", "damping", "vehicles", "initial_bounce", "integrator")
            if key in row
        )
        groups[label].append(row)
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for label, members in groups.items():
        members.sort(key=lambda row: row["speed_m_s"])
        mph = [row["speed_m_s"] / 0.44704 for row in members]
        for rail, style in ((1, "-"), (2, "--")):
            name = f"{label} rail {rail}".strip(", ")
            top.plot(
                mph,
                [row[f"dynamic_load_factor_{rail}"] for row in members],
                style,
                label=name,
                linewidth=0.9,
            )
            bottom.plot(
                mph,
                [row[f"dynamic_displacement_factor_{rail}"] for row in members],
                style,
                label=name,
                linewidth=0.9,
            )
    top.set_ylabel("dynamic load factor, DLF")
    bottom.set_ylabel("dynamic displacement factor, DDF")
    bottom.set_xlabel("speed (mph)")
    top.legend(fontsize=6)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
