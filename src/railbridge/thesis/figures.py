"""Thesis Figures 4.10-4.13: midspan displacement and acceleration against time, test train
no. 2 at 30 mph on spans S3 and S2, in both fidelity levels."""

from __future__ import annotations

from pathlib import Path

from railbridge.solve.simulate import simulate
from railbridge.thesis.chapter4 import FIDELITIES, CaseSpec

FIGURES = (
    ("figures-4.10-4.12-ballast-deck-s3-30mph", "uppal1990-ballast-deck-s3"),
    ("figures-4.11-4.13-open-deck-s2-30mph", "uppal1990-open-deck-s2"),
)


def thesis_figures(folder: Path) -> list[Path]:
    """Write the figures to ``folder``; return their paths."""
    from railbridge.plotting.histories import plot_midspan

    written = []
    for stem, bridge in FIGURES:
        case = CaseSpec(table="figure", case=stem, bridge=bridge, speed="30 mph")
        for fidelity in FIDELITIES:
            path = folder / f"{stem}-{fidelity}.png"
            plot_midspan(simulate(case.scenario(fidelity)), path)
            written.append(path)
    return written
