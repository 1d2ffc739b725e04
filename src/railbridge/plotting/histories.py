"""Plots of time histories. The only place matplotlib is imported, and only when called."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from railbridge.errors import InputError
from railbridge.io.units import STANDARD_GRAVITY
from railbridge.post.midspan import loaded_chord, midspan_weights
from railbridge.results.describe import MPH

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


#: Line styles of chord 1 and chord 2: solid under dashed, so that where the two chords move
#: alike (a train running down the middle) chord 1 still shows between chord 2's dashes.
_STYLES = (
    {"linestyle": "-", "color": "tab:blue", "zorder": 2},
    {"linestyle": (0, (4, 3)), "color": "tab:orange", "zorder": 3},
)


def plot_midspan(response: Response, path: str | Path | None = None) -> Any:
    """Midspan displacement (mm) and acceleration (g) against time for both chords, as in
    thesis Figures 4.10-4.13 (for the loaded chord alone on a single beam). Returns the figure;
    writes it to ``path`` if given."""
    plt = _pyplot()
    weights = midspan_weights(response.scenario.span)
    single = loaded_chord(response.scenario.span)
    chords = (0, 1) if single is None else (single,)
    displacement = response.displacement @ weights.T * 1000.0
    acceleration = response.acceleration @ weights.T / STANDARD_GRAVITY
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for chord in chords:
        if single is None:
            label = f"chord {chord + 1} ({'left' if chord == 0 else 'right'} rail)"
        else:
            label = "beam"
        style = _STYLES[chord]
        top.plot(response.time, displacement[:, chord], label=label, linewidth=1.0, **style)
        bottom.plot(response.time, acceleration[:, chord], label=label, linewidth=0.7, **style)
    static_chord = chords[0]
    top.plot(
        response.time,
        response.static_displacement @ weights[static_chord] * 1000.0,
        "k:",
        linewidth=0.9,
        label=f"static (influence line), {'beam' if single is not None else 'chord 1'}",
    )
    top.set_ylabel("midspan displacement (mm)")
    bottom.set_ylabel("midspan acceleration (g)")
    bottom.set_xlabel("time (s)")
    top.invert_yaxis()
    top.legend(fontsize=7)
    bottom.legend(fontsize=7)
    scenario = response.scenario
    top.set_title(
        f"{scenario.train.name} on {scenario.span.name} at {scenario.speed / MPH:.0f} mph "
        f"({scenario.fidelity})",
        fontsize=9,
    )
    figure.tight_layout()
    if path is not None:
        figure.savefig(Path(path), dpi=120)
        plt.close(figure)
    return figure
