"""What the instruments of the field tests read off the model, reduced as the
measurements were: the DDF of the net midspan displacement and the troughs of a crossing
(:func:`net_factors`), and the quasi-static crawl readings, the largest midspan displacement
(:func:`crawl_peak`), the rigid-body movement (:func:`rigid_body_movement`) and the
calibration test's deflection (:func:`calibration_deflection`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from railbridge.assembly.structure import build_structure, influence_line, static_sections
from railbridge.assembly.wheels import wheel_table
from railbridge.io.units import KIP
from railbridge.model import THESIS_GRAVITY
from railbridge.model.structure import Structure
from railbridge.model.train import Train
from railbridge.results.crossing import Crossing
from railbridge.results.factors import net_displacement, passing, quasi_static_deflections
from railbridge.studies.calibrate.rows import Array


def net_ddf(crossing: Crossing, midspan: float) -> tuple[float, float]:
    """Per chord, the DDF of the midspan displacement at ``midspan`` reduced as Table 5.8A's
    measurements were (:func:`railbridge.results.factors.net_displacement`): the net
    displacement, the peak less the rigid-body movement (the least value while the train
    passes over midspan, not below zero), over the same of the quasi-static history (the
    crawl limit)."""
    return net_factors(crossing, midspan)[0]


def net_factors(
    crossing: Crossing, midspan: float
) -> tuple[tuple[float, float], tuple[float, float]]:
    """Per chord, :func:`net_ddf` and the rigid-body movement (m) of the history at speed,
    the measurement of Table 5.4 at that speed."""
    positions = crossing.system.wheels.positions(crossing.time, crossing.speed)
    window = passing(crossing, midspan, positions)
    ratios, troughs = [], []
    quasi = quasi_static_deflections(crossing, midspan, (1, 2), positions)
    for chord in (1, 2):
        dynamic = net_displacement(crossing.section(midspan, chord=chord), window)
        static = net_displacement(quasi[:, chord - 1], window)
        troughs.append(math.nan if dynamic is None else dynamic.rigid_body_movement)
        if dynamic is None or static is None or not static.net > 0.0:
            ratios.append(math.nan)  # no passage over midspan, or a chord that carries nothing
        else:
            ratios.append(dynamic.net / static.net)
    return (ratios[0], ratios[1]), (troughs[0], troughs[1])


def _static_history(
    structure: Structure,
    train: Train,
    sections: Sequence[tuple[float, float]],
    positions_count: int,
) -> tuple[Array, Array]:
    """Per chord, ``Σ w · deflection(x)`` over the ``sections`` ``(x, w)`` as train 2's
    static wheel loads (g of the thesis) roll over both rails, at ``positions_count``
    positions of its front from just before the structure to just past it (the quasi-static
    crawl): ``(positions, 2)``, and the wheels' positions ``(positions, wheels)``. With play
    the static state is solved at every position, in order (held seats keep what the train
    has pressed), else it is a sum of influence lines."""
    system = build_structure(structure)
    wheels = wheel_table(train)
    loads = np.asarray(wheels.static_loads(THESIS_GRAVITY))
    fronts = np.linspace(-1.0, structure.length + train.length + 1.0, positions_count)
    positions = fronts[:, None] - wheels.distance[None, :]
    if system.seats.count:  # play: the static state at every position, not influence lines
        # as the influence lines below: only the wheels on the structure load it (with a
        # track, those on the approaches are left out here too)
        off = (positions < 0.0) | (positions > structure.length)
        values = static_sections(
            system,
            np.where(off, OFF_TRACK, positions),
            wheels.rail,
            loads,
            [(section, "deflection", chord) for chord in (1, 2) for section, _ in sections],
        ).reshape(fronts.size, 2, len(sections))
        weights = np.array([weight for _, weight in sections])
        return np.stack([values[:, 0] @ weights, values[:, 1] @ weights], axis=1), positions
    result = []
    for chord in (1, 2):
        total = np.zeros(fronts.size)
        for rail in (1, 2):
            chosen = wheels.rail == rail
            on_rail = positions[:, chosen]
            inside = (on_rail >= 0.0) & (on_rail <= structure.length)
            clipped = np.clip(on_rail.ravel(), 0.0, structure.length)
            for section, weight in sections:
                line = influence_line(system, section, "deflection", clipped, rail, chord)
                line = np.where(inside.ravel(), line, 0.0).reshape(on_rail.shape)
                total += weight * np.sum(line * loads[chosen][None, :], axis=1)
        result.append(total)
    return np.stack(result, axis=1), positions


#: A chainage (m) beyond every track: a wheel put there loads nothing.
OFF_TRACK = -1.0e9


def crawl_peak(structure: Structure, train: Train, span: int) -> tuple[float, float]:
    """The largest quasi-static midspan displacement of ``span`` (0-based) per chord, bents'
    settlement included, as train 2's static wheel loads (g of the thesis) roll over both
    rails: what the LVDTs at midspan read at their peak at crawl speed (Table 5.8's net
    displacement plus Table 5.4's rigid-body movement, as Table 5.6 adds them)."""
    supports = structure.support_positions
    midspan = 0.5 * (supports[span] + supports[span + 1])
    history, _ = _static_history(structure, train, [(midspan, 1.0)], 2401)
    return float(np.max(history[:, 0])), float(np.max(history[:, 1]))


#: The calibration tests' load per rail (N): the heaviest wheel of the test trains, 31.73
#: kips (Section 3.6.1, Table 3.2).
CALIBRATION_LOAD = 31.73 * KIP


def calibration_deflection(structure: Structure, train: Train, span: int) -> tuple[float, float]:
    """The calibration test of Section 3.5.1 per chord: the midspan deflection of ``span``
    (0-based) under :data:`CALIBRATION_LOAD` at midspan on each rail, jacked against the
    body of a car standing centred over the span (``train`` is not used: the jacks' load is
    the test's). The car's own weight has pressed the bents' play before the jacks load
    them, and the measured load-displacement curves of the spans are "fairly linear"
    (Section 3.6.1), so the jacks' load acts on the bents' whole stiffness: the structure
    without play."""
    del train
    engaged = replace(structure, supports=tuple(replace(s, play=0.0) for s in structure.supports))
    supports = structure.support_positions
    midspan = 0.5 * (supports[span] + supports[span + 1])
    value = static_sections(
        build_structure(engaged),
        [[midspan, midspan]],
        [1, 2],
        [CALIBRATION_LOAD, CALIBRATION_LOAD],
        [(midspan, "deflection", 1), (midspan, "deflection", 2)],
    )
    return float(value[0, 0]), float(value[0, 1])


def rigid_body_movement(
    structure: Structure, train: Train, span: int, reading: str = "settlement"
) -> tuple[float, float]:
    """What the LVDTs at midspan of ``span`` (0-based) read as rigid-body movement at crawl
    speed (Table 5.4), per chord, as train 2's static wheel loads (g of the thesis) roll over
    both rails.

    ``reading`` ``"trough"`` is what the measurement is: the least quasi-static midspan
    displacement while the train passes over midspan, not below zero
    (:func:`railbridge.results.factors.net_displacement`); a model whose seats hold their
    play (:attr:`railbridge.model.structure.Support.play_held`) has one. An elastic model
    springs back between axles and has none, so ``"settlement"`` takes the largest
    quasi-static mean settlement of the span's two supports instead."""
    supports = structure.support_positions
    if reading == "trough":
        midspan = 0.5 * (supports[span] + supports[span + 1])
        history, positions = _static_history(structure, train, [(midspan, 1.0)], 2401)
        window = (positions.max(axis=1) >= midspan) & (positions.min(axis=1) <= midspan)
        return (
            max(0.0, float(np.min(history[window, 0]))),
            max(0.0, float(np.min(history[window, 1]))),
        )
    ends = supports[span : span + 2]
    history, _ = _static_history(structure, train, [(end, 0.5) for end in ends], 1201)
    return float(np.max(history[:, 0])), float(np.max(history[:, 1]))
