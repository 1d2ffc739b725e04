"""Plots of reduced field records (matplotlib imported only here, when called)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from railbridge.plotting.histories import _pyplot


def plot_wheel_dlf(wheels: list[dict[str, Any]], path: Path) -> None:
    """DLF of every wheel against its passing time, one marker series per load channel."""
    plt = _pyplot()
    figure, axes = plt.subplots(figsize=(7, 3.5))
    for channel in sorted({row["channel"] for row in wheels}):
        rows = [row for row in wheels if row["channel"] == channel]
        axes.plot(
            [r["time_s"] for r in rows], [r["dlf"] for r in rows], "o", label=channel, markersize=4
        )
    axes.axhline(1.0, color="k", linewidth=0.6)
    axes.set_xlabel("time (s)")
    axes.set_ylabel("DLF = L_d / L_s")
    axes.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def plot_displacements(
    time: Any, traces: dict[str, Any], channels: list[dict[str, Any]], path: Path
) -> None:
    """Zeroed displacement traces (mm, downward positive) with their maximum and rigid-body
    movement marked, after the thesis's Figures 5.7 and 5.8."""
    plt = _pyplot()
    figure, axes = plt.subplots(figsize=(7, 3.5))
    numbers = {row["channel"]: row for row in channels}
    for name, values in traces.items():
        (line,) = axes.plot(time, 1e3 * values, linewidth=0.8, label=name)
        row = numbers.get(name, {})
        if "rigid_body_movement_m" in row:
            axes.axhline(1e3 * row["rigid_body_movement_m"], color=line.get_color(), linestyle=":")
    axes.invert_yaxis()
    axes.set_xlabel("time (s)")
    axes.set_ylabel("displacement (mm, down)")
    axes.set_title("dotted: rigid-body movement", fontsize=8)
    axes.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
