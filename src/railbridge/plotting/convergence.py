"""The verification page's convergence plot (matplotlib imported only here, when called)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from railbridge.plotting.histories import _pyplot
from railbridge.verification.convergence import mesh_convergence


def plot_mesh_convergence(path: Path) -> None:
    """Error of the moving-force dynamic amplification against segments, log-log."""
    plt = _pyplot()
    segments, errors, rate = mesh_convergence()
    figure, axes = plt.subplots(figsize=(5.5, 4))
    axes.loglog(segments, errors, "o-", label=f"railbridge, observed order {rate:.2f}")
    reference = errors[0] * (segments[0] / np.asarray(segments, dtype=float)) ** 2
    axes.loglog(segments, reference, "k--", linewidth=0.8, label="order 2")
    axes.set_xlabel("segments per chord")
    axes.set_ylabel("relative error of DAF (alpha = 0.5)")
    axes.set_title("Moving force on a simply supported beam vs Fryba's series", fontsize=9)
    axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
