"""Mesh convergence of the moving-force dynamic amplification (for the verification page)."""

from __future__ import annotations

import numpy as np

from railbridge.verification import cases


def mesh_convergence(
    segment_counts: tuple[int, ...] = (10, 20, 40, 80), alpha: float = 0.5
) -> tuple[list[int], list[float], float]:
    """Relative DAF error against Frýba's series for each mesh, and the observed order
    between the two finest meshes. The time step is fine enough (T₁/2000) not to matter."""
    errors = []
    static = cases.FORCE * cases.LENGTH**3 / (48.0 * cases.EI)
    for segments in segment_counts:
        span = cases.beam(segments=segments)
        response = cases.run_forces(span, alpha, run_out=0.0, steps_per_period=2000)
        ours = cases.beam_midspan(response).max() / static
        reference = cases.fryba_midspan(span, response).max() / static
        errors.append(abs(ours - reference) / reference)
    rate = float(np.log2(errors[-2] / errors[-1]))
    return list(segment_counts), errors, rate
