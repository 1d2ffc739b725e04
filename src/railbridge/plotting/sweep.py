"""DLF and DDF against speed from a sweep table, like thesis Figures 3.59-3.64."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path
from typing import Any

from railbridge.plotting.histories import _pyplot

#: Grid values other than speed that split the rows into lines.
GROUPING = ("bridge", "train", "fidelity", "damping", "vehicles", "initial_bounce", "integrator")
MPH = 0.44704


def check_plottable() -> None:
    """Raise the one-line :class:`~railbridge.errors.InputError` of a missing matplotlib now,
    before a sweep runs, rather than after it."""
    _pyplot()


def _values(rows: list[dict[str, Any]], column: str) -> list[float]:
    """A column as floats; a missing factor (``None``, e.g. an unloaded chord) is NaN."""
    return [float("nan") if row.get(column) is None else float(row[column]) for row in rows]


def plot_factors(rows: list[dict[str, Any]], path: Path) -> bool:
    """Write :func:`factor_figure` to ``path``; ``False``, writing nothing, when no row has a
    result (every case failed): never an empty figure."""
    figure = factor_figure(rows)
    if figure is None:
        return False
    figure.savefig(path, dpi=120)
    _pyplot().close(figure)
    return True


def factor_figure(rows: list[dict[str, Any]]) -> Any:
    """One panel for DLF and one for DDF against speed; a line per rail and per combination of
    the other grid values that vary. A combination with a single speed is drawn as markers (a
    line through one point would not show). ``None`` when no row has a result."""
    groups: dict[str, list[dict[str, Any]]] = defaultdict(list)
    varying = [key for key in GROUPING if len({str(row.get(key)) for row in rows}) > 1]
    if "vehicles" in varying and "train" in varying:
        varying.remove("train")  # "train X (first 1)" says no more than "vehicles 1"
    for row in rows:
        if row.get("error") or "speed_m_s" not in row:
            continue
        label = ", ".join(f"{key} {row[key]}" for key in varying if key in row)
        groups[label].append(row)
    if not groups:
        return None
    plt = _pyplot()
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for label, members in groups.items():
        members.sort(key=lambda row: row["speed_m_s"])
        mph = [row["speed_m_s"] / MPH for row in members]
        single = len(members) == 1
        for rail, style in ((1, "-"), (2, "--")):
            name = f"{label}, rail {rail}" if label else f"rail {rail}"
            options: dict[str, Any] = (
                {"marker": "o" if rail == 1 else "x", "linestyle": "none"}
                if single
                else {"linestyle": style, "linewidth": 0.9}
            )
            top.plot(mph, _values(members, f"dynamic_load_factor_{rail}"), label=name, **options)
            bottom.plot(
                mph, _values(members, f"dynamic_displacement_factor_{rail}"), label=name, **options
            )
    top.set_ylabel("dynamic load factor, DLF")
    bottom.set_ylabel("dynamic displacement factor, DDF")
    bottom.set_xlabel("speed (mph)")
    top.legend(fontsize=6)
    figure.tight_layout()
    return figure
