"""Plots of time histories. The only place matplotlib is imported, and only when called."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from railbridge.errors import InputError
from railbridge.post.midspan import midspan_weights

if TYPE_CHECKING:
    from railbridge.results.response import Response


def _pyplot() -> Any:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as error:
        raise InputError(
            "plot", "matplotlib", "matplotlib installed (pip install 'railbridge[plot]')"
        ) from error
    return plt


def plot_midspan(response: Response, path: str | Path | None = None) -> Any:
    """Midspan displacement (mm) and acceleration (g) against time for both chords, as in
    thesis Figures 4.10-4.13. Returns the figure; writes it to ``path`` if given."""
    plt = _pyplot()
    weights = midspan_weights(response.scenario.span)
    displacement = response.displacement @ weights.T * 1000.0
    acceleration = response.acceleration @ weights.T / 9.80665
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for chord in (0, 1):
        label = f"chord {chord + 1} ({'left' if chord == 0 else 'right'} rail)"
        top.plot(response.time, displacement[:, chord], label=label, linewidth=0.8)
        bottom.plot(response.time, acceleration[:, chord], label=label, linewidth=0.6)
    top.plot(
        response.time,
        response.static_displacement @ weights[0] * 1000.0,
        "k--",
        linewidth=0.7,
        label="static (influence line), chord 1",
    )
    top.set_ylabel("midspan displacement (mm)")
    bottom.set_ylabel("midspan acceleration (g)")
    bottom.set_xlabel("time (s)")
    top.invert_yaxis()
    top.legend(fontsize=7)
    scenario = response.scenario
    top.set_title(
        f"{scenario.train.name} on {scenario.span.name} at {scenario.speed / 0.44704:.0f} mph "
        f"({scenario.fidelity})",
        fontsize=9,
    )
    figure.tight_layout()
    if path is not None:
        figure.savefig(Path(path), dpi=120)
        plt.close(figure)
    return figure
