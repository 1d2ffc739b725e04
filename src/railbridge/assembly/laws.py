"""Force laws of the coupled system's nonlinear elements, one scalar function each.

The same compiled functions serve the compiled time loop
(:mod:`railbridge.solve.coupled_kernel`), the reference loop
(:mod:`railbridge.solve.coupled_loop`) and the quantities derived from the histories
afterwards (:mod:`railbridge.results.crossing`), so each law is written once.

**Wheel–rail contact.** ``δ`` is the compression from static equilibrium (``δ = z_w - N u
- r``, :mod:`railbridge.assembly.coupled`), ``P`` the wheel's static load; each law returns
the contact force ``F`` (on the rail, downward positive) and its derivatives by ``δ`` and
``δ̇``. The element's force on the system is ``F - P`` (the static part is in the loads).

* :data:`LINEAR`: ``F = P + k δ + c δ̇``, which may pull (today's bilateral spring);
* :data:`LINEAR_UNILATERAL`: ``F = F_e (1 + (c/P) δ̇)`` with the spring's ``F_e = P + k δ``
  while it is compressed (``F_e > 0``) and the force is not negative, else 0: the wheel
  flies;
* :data:`HERTZ`: the same with ``F_e = ((δ₀ + δ)/G)^{3/2}`` while ``δ₀ + δ > 0``, with
  ``δ₀ = G P^{2/3}`` the static compression (Hertz's law for new conical treads,
  ``G = 4.57·10⁻⁸ R^{-0.149}`` m N^{-2/3}: Jenkins et al. 1974; Zhai, *Vehicle–Track Coupled
  Dynamics*, 2020, Sec. 2.4).

The unilateral laws damp as Hunt and Crossley ("Coefficient of restitution interpreted as
damping in vibroimpact", *J. Appl. Mech.* 42, 1975): the damper scales with the elastic force,
so that it is ``c`` at the static load and vanishes with the compression. A plain dashpot
``c δ̇`` would make the force jump from 0 to ``c δ̇`` at touchdown, where Newton's iteration
then cycles between the wheel on and off the rail; this law is continuous there.

**Friction wedges** (:class:`~railbridge.model.rolling_stock.FrictionWedges`): a Jenkins
element, a stick spring ``k_s`` in series with a Coulomb slider whose limits follow the
control springs: ``F_w = max(0, F_w0 + k_w s)``, the slider holds ``-e F_w ≤ F ≤ c F_w``
(``c``, ``e`` the compression and extension ratios). Given the stroke ``s`` and the slip
``s_p`` at the step before, the force is the elastic trial ``k_s (s - s_p)`` returned onto
the limits (the backward-Euler return map of rate-independent plasticity: Simo and Hughes,
*Computational Inelasticity*, 1998, Sec. 1.2), exact for any stroke increment.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit
from numpy.typing import NDArray

Array = NDArray[np.float64]

#: Contact law codes (the order of :data:`railbridge.model.crossing.CONTACT_LAWS`).
LINEAR, LINEAR_UNILATERAL, HERTZ = 0, 1, 2


@njit(cache=True)
def contact(
    law: int,
    stiffness: float,
    damping: float,
    coefficient: float,
    static_load: float,
    compression: float,
    rate: float,
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """``(F, ∂F/∂δ, ∂F/∂δ̇)`` of one wheel (module docstring); ``coefficient`` is Hertz's
    ``G`` (unused by the linear laws)."""
    if law == LINEAR:
        return static_load + stiffness * compression + damping * rate, stiffness, damping
    if law == LINEAR_UNILATERAL:
        elastic = static_load + stiffness * compression
        slope = stiffness
    else:
        squeeze = coefficient * static_load ** (2.0 / 3.0) + compression
        if squeeze <= 0.0:
            return 0.0, 0.0, 0.0
        root = math.sqrt(squeeze / coefficient)
        elastic = squeeze / coefficient * root
        slope = 1.5 * root / coefficient
    if elastic <= 0.0:
        return 0.0, 0.0, 0.0
    # Hunt–Crossley: the damper scales with the elastic force, so the force is continuous
    # where the wheel touches down (no jump c δ̇ at zero compression)
    scale = damping / static_load
    force = elastic * (1.0 + scale * rate)
    if force <= 0.0:
        return 0.0, 0.0, 0.0
    return force, slope * (1.0 + scale * rate), scale * elastic


@njit(cache=True)
def wedge(
    stroke: float,
    slip: float,
    control_force: float,
    control_stiffness: float,
    compression_ratio: float,
    extension_ratio: float,
    stick_stiffness: float,
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """``(F, ∂F/∂s, s_p')``: the wedges' friction force (resisting compression positive),
    its tangent (the falling slope of the extension limit is left out: it is small, and a
    Newton iteration converges without it) and the new slip (module docstring)."""
    spring = control_force + control_stiffness * stroke
    if spring < 0.0:
        spring = 0.0
    upper = compression_ratio * spring
    lower = -extension_ratio * spring
    trial = stick_stiffness * (stroke - slip)
    if trial > upper:
        slope = compression_ratio * control_stiffness if spring > 0.0 else 0.0
        return upper, slope, stroke - upper / stick_stiffness
    if trial < lower:
        return lower, 0.0, stroke - lower / stick_stiffness
    return trial, stick_stiffness, slip


class ElementLaws(NamedTuple):
    """The laws of a system's force elements: its coupled wheels (contact, ``law`` and one
    entry each in ``stiffness`` ... ``static_load``), then its wedges (one entry each in
    ``control_force`` ... ``stick_stiffness``), then the supports' play (one entry each in
    ``seat_stiffness``, ``seat_play`` and ``seat_held``)."""

    law: int
    stiffness: Array
    damping: Array
    hertz: Array
    static_load: Array
    control_force: Array
    control_stiffness: Array
    compression_ratio: Array
    extension_ratio: Array
    stick_stiffness: Array
    seat_stiffness: Array = np.zeros(0)
    seat_play: Array = np.zeros(0)
    seat_held: NDArray[np.bool_] = np.zeros(0, dtype=np.bool_)


@njit(cache=True)
def seat(
    stiffness: float, play: float, held: bool, stroke: float, taken: float
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """``(φ, ∂φ/∂s, p')`` of a support's play (:class:`railbridge.assembly.structure.Seats`),
    ``p`` (``taken``) the play taken up before (0 unless the seat is held): ``(1 - r) k``
    (``stiffness``) times ``s - play`` above the play, ``s - p`` below ``p``, and 0 between.
    A held seat keeps the largest settlement it reaches, up to the play, as its new ``p``;
    an elastic one keeps ``p = 0``."""
    after = taken
    if held:
        after = max(taken, min(stroke, play))
    if stroke > play:
        return stiffness * (stroke - play), stiffness, after
    if stroke < taken:
        return stiffness * (stroke - taken), stiffness, after
    return 0.0, 0.0, after


@njit(cache=True)
def evaluate(
    laws: ElementLaws,
    stroke: Array,
    rate: Array,
    rate_factor: float,
    slip: Array,
    force: Array,
    tangent: Array,
    new_slip: Array,
) -> None:  # pragma: no cover - compiled
    """Every element's force on the system and its tangent, in place.

    ``stroke`` and ``rate``: each element's compression and its rate (wheels first, then
    wedges, then the supports' play; the rates of the last two are unused); ``slip`` the
    elements' memory at the step before: the wedges' slips, then the play each support has
    taken up (:func:`seat`).
    ``force``: ``F - P`` for a wheel, the friction force for a wedge, ``φ`` for a
    support's play; ``tangent``:
    ``∂/∂δ + rate_factor ∂/∂δ̇`` (``rate_factor = γ/(βΔt)`` within a step, 0 for a static
    state); ``new_slip``: the same memory after it.
    """
    wheels = laws.static_load.size
    for i in range(wheels):
        value, slope, viscous = contact(
            laws.law,
            laws.stiffness[i],
            laws.damping[i],
            laws.hertz[i],
            laws.static_load[i],
            stroke[i],
            rate[i],
        )
        force[i] = value - laws.static_load[i]
        tangent[i] = slope + rate_factor * viscous
    for e in range(laws.control_force.size):
        value, slope, after = wedge(
            stroke[wheels + e],
            slip[e],
            laws.control_force[e],
            laws.control_stiffness[e],
            laws.compression_ratio[e],
            laws.extension_ratio[e],
            laws.stick_stiffness[e],
        )
        force[wheels + e] = value
        tangent[wheels + e] = slope
        new_slip[e] = after
    wedges = laws.control_force.size
    first = wheels + wedges
    for b in range(laws.seat_stiffness.size):
        value, slope, after = seat(
            laws.seat_stiffness[b],
            laws.seat_play[b],
            laws.seat_held[b],
            stroke[first + b],
            slip[wedges + b],
        )
        force[first + b] = value
        tangent[first + b] = slope
        new_slip[wedges + b] = after


@njit(cache=True)
def contact_history(
    laws: ElementLaws, compression: Array, rate: Array
) -> Array:  # pragma: no cover
    """``(steps, wheels)`` contact forces ``F`` of the coupled wheels from their compression
    and its rate histories (for the quantities derived after a run)."""
    out = np.empty_like(compression)
    for t in range(compression.shape[0]):
        for i in range(compression.shape[1]):
            out[t, i] = contact(
                laws.law,
                laws.stiffness[i],
                laws.damping[i],
                laws.hertz[i],
                laws.static_load[i],
                compression[t, i],
                rate[t, i],
            )[0]
    return out


@njit(cache=True)
def wedge_history(laws: ElementLaws, stroke: Array) -> Array:  # pragma: no cover - compiled
    """``(steps, wedges)`` friction forces along the stroke histories, the slip starting at
    the first stroke (no friction at the start, as in the solvers) and returned step by step
    exactly as in them."""
    out = np.zeros_like(stroke)
    for e in range(stroke.shape[1]):
        slip = stroke[0, e]
        for t in range(1, stroke.shape[0]):
            force, _, slip = wedge(
                stroke[t, e],
                slip,
                laws.control_force[e],
                laws.control_stiffness[e],
                laws.compression_ratio[e],
                laws.extension_ratio[e],
                laws.stick_stiffness[e],
            )
            out[t, e] = force
    return out
