"""Held seats (``Support.play_held``): a support whose play, once the load has pressed it,
stays taken up until the train has gone (friction in a loose seat, cap or piles).

The law is the dead band of ``Support.play`` with memory: ``p``, the play taken up, is the
largest settlement reached so far, up to ``play``, and below ``p`` the spring bears on all
of ``k`` from ``p`` (``railbridge.assembly.laws.seat``). Expected values are the statics of
Euler–Bernoulli beams with point loads at nodes (exact with the Hermite elements, so 1e-10
relative absorbs round-off), the law itself, and the elastic seat, which a held one must
equal wherever the load has only grown.
"""

from __future__ import annotations

import tomllib
from dataclasses import replace

import numpy as np
import pytest

from railbridge.assembly.laws import seat
from railbridge.assembly.structure import build_structure, static_sections
from railbridge.errors import InputError
from railbridge.io.structure_file import structure_from_table
from railbridge.model import THESIS_GRAVITY
from railbridge.model.crossing import CrossingScenario
from railbridge.model.structure import RIGID, Structure, Support
from railbridge.presets import load_train
from railbridge.results.factors import net_displacement, passing, quasi_static_deflection
from railbridge.solve.crossing import simulate_crossing
from railbridge.studies.calibrate import OFF_TRACK, TRAIN
from railbridge.studies.trestle_effects import MPH
from tests.verification.test_support_play import (
    EI,
    EXACT,
    PLAY,
    PLAY_FILE,
    RATIO,
    SPRING,
    K,
    L,
    beam,
    example_with_play,
    relative_difference,
    settlement,
    trestle_with_play,
)

HELD = replace(SPRING, play_held=True)


def test_the_law_keeps_the_play_it_has_taken_up() -> None:
    """A stroke history into the play, beyond it, and back past 0, by hand from the law:
    ``φ = k₁(s - play)`` above the play, ``k₁(s - p)`` below ``p``, 0 between, with ``p``
    the largest stroke so far up to the play (``k₁ = (1 - r) k``)."""
    k1 = (1.0 - RATIO) * K
    taken = 0.0
    expected = [  # stroke, φ, p after
        (0.4 * PLAY, 0.0, 0.4 * PLAY),  # pressed into the play: free, and kept
        (0.1 * PLAY, k1 * (0.1 - 0.4) * PLAY, 0.4 * PLAY),  # back: bears from p
        (1.5 * PLAY, k1 * 0.5 * PLAY, PLAY),  # beyond the play: all of it taken up
        (0.7 * PLAY, k1 * (0.7 - 1.0) * PLAY, PLAY),  # unloaded: held down by the seat
        (-0.2 * PLAY, k1 * (-0.2 - 1.0) * PLAY, PLAY),
    ]
    for stroke, force, after in expected:
        value, slope, taken = seat(k1, PLAY, True, stroke, taken)
        assert value == pytest.approx(force, rel=EXACT, abs=1e-9)
        assert slope == (0.0 if force == 0.0 else k1)
        assert taken == pytest.approx(after, rel=EXACT)
    # an elastic seat never keeps any: the same strokes on the law without memory
    assert seat(k1, PLAY, False, 0.4 * PLAY, 0.0) == (0.0, 0.0, 0.0)
    assert seat(k1, PLAY, False, 0.1 * PLAY, 0.0) == (0.0, 0.0, 0.0)


def test_a_simple_span_stays_down_when_its_load_leaves() -> None:
    """A simple span on two held springs, a load ``P`` at midspan and then none: loaded,
    each spring carries ``P/2`` and the midspan deflection is ``s(P/2) + P L³/48EI``, as
    with an elastic seat; unloaded, each spring's force ``r k s + (1 - r) k (s - play)``
    is 0, so the span stays down by ``(1 - r) play``, where the elastic seat returns to 0.
    Loaded again, it is where it was."""
    load = 100e3
    assert load / 2 > RATIO * K * PLAY  # the play is taken up
    path = [[L / 2], [OFF_TRACK], [L / 2]]
    sections = [(L / 2, "deflection", 1)]
    loaded = settlement(load / 2) + load * L**3 / (48 * EI)
    held = static_sections(build_structure(beam((L,), (HELD, HELD))), path, [1], [load], sections)
    elastic = static_sections(
        build_structure(beam((L,), (SPRING, SPRING))), path, [1], [load], sections
    )
    assert held[:, 0] == pytest.approx([loaded, (1 - RATIO) * PLAY, loaded], rel=EXACT)
    assert elastic[:, 0] == pytest.approx([loaded, 0.0, loaded], rel=EXACT, abs=1e-15)


def test_a_seat_pressed_only_into_its_play_keeps_that_much() -> None:
    """A load that presses the springs only part of the way into their play, ``s = P/(2 r
    k)`` below the play, then none: a held seat keeps ``s`` as its new seat, and the spring
    then bears on ``r k s + (1 - r) k (s - p) = 0``, so ``s = (1 - r) p`` (statics of the
    simple span, as above)."""
    load = 4e3
    pressed = load / 2 / (RATIO * K)
    assert pressed < PLAY
    value = static_sections(
        build_structure(beam((L,), (HELD, HELD))),
        [[L / 2], [OFF_TRACK]],
        [1],
        [load],
        [(L / 2, "deflection", 1)],
    )
    expected = [pressed + load * L**3 / (48 * EI), (1 - RATIO) * pressed]
    assert value[:, 0] == pytest.approx(expected, rel=EXACT)


def test_held_equals_elastic_while_the_load_only_grows() -> None:
    """A load growing at midspan of two spans on a held middle spring: every state presses
    the seat further, so the held and the elastic seat give the same states (1e-10)."""
    structure = beam((L, L), (RIGID, SPRING, RIGID))
    sections = [(L, "deflection", 1), (L / 2, "moment", 1)]
    loads = np.linspace(1e3, 200e3, 9)

    def states(support: Support) -> np.ndarray:
        system = build_structure(replace(structure, supports=(RIGID, support, RIGID)))
        return np.stack([static_sections(system, [[L]], [1], [p], sections)[0] for p in loads])

    elastic = states(SPRING)
    held_system = build_structure(replace(structure, supports=(RIGID, HELD, RIGID)))
    # a path of one wheel at the same place with its load growing: one state per load,
    # the wheels stacked as columns that come on one by one
    wheels = loads.size
    path = np.full((wheels, wheels), OFF_TRACK)
    for state in range(wheels):
        path[state, : state + 1] = L
    steps = np.diff(np.r_[0.0, loads])
    held = static_sections(held_system, path, [1] * wheels, steps, sections)
    np.testing.assert_allclose(held, elastic, rtol=EXACT, atol=EXACT * np.max(np.abs(elastic)))


def test_bad_play_held_is_refused() -> None:
    with pytest.raises(InputError, match="play_held"):
        Support("spring", stiffness=K, play=PLAY, play_held="yes")  # type: ignore[arg-type]


def test_structure_file_reads_play_held() -> None:
    table = tomllib.loads(PLAY_FILE + "play_held = true\n")
    assert structure_from_table(table).supports[0].play_held is True
    table["bents"]["play_held"] = "true"
    with pytest.raises(InputError, match=r"bents\.play_held"):
        structure_from_table(table)


def held_trestle(play_mm: float) -> Structure:
    """:func:`trestle_with_play` with its bents' seats held."""
    structure = trestle_with_play(play_mm)
    return replace(
        structure, supports=tuple(replace(s, play_held=s.play > 0.0) for s in structure.supports)
    )


def test_fast_equals_reference_over_held_bents() -> None:
    """Test train 2 over S2's trestle with 1.5 mm of held play at its bents, 50 mph: the
    compiled loop carries the play taken up in the elements' memory as it carries the
    wedges' slips, the reference loop likewise; both solve the same equations (the bound of
    ``test_support_play``: 1e-6 of the peak, far above the 1e-12 m the iteration leaves;
    measured 4e-12). The bents stay down between the bogies: once the play is all taken
    up the settlement never falls below half of it again (measured 1.28 of 1.5 mm), where
    an elastic seat springs back to 0 when the span unloads."""
    structure = held_trestle(1.5)
    scenario = CrossingScenario(
        structure, load_train(TRAIN), 50 * MPH, time_step=2e-3, gravity=THESIS_GRAVITY
    )
    fast = simulate_crossing(scenario)
    reference = simulate_crossing(scenario, solver="reference")
    seats = fast.system.structure.seats
    assert seats.count == 4 and bool(np.all(seats.held))
    for a, b in (
        (fast.histories.displacement, reference.histories.displacement),
        (fast.contact_force(), reference.contact_force()),
        (fast.support_reaction(1, 1), reference.support_reaction(1, 1)),
    ):
        assert relative_difference(a, b) <= 1e-6
    settlement_history = fast.histories.displacement[:, seats.dof[0]]
    first = int(np.argmax(settlement_history > 1.5e-3))  # the play is all taken up here
    assert first > 0
    assert settlement_history[first:].min() > 0.5 * 1.5e-3


def test_a_held_crawl_tends_to_its_static_path() -> None:
    """At 2 mph over S2's trestle with 1.5 mm of held play, the midspan history follows the
    static path of ``static_sections`` (the states in order, each from the play the train
    has pressed before it). The bound is that of ``test_support_play``'s crawl: the same
    trestle without play leaves a residual of 0.116 mm of train motion at this speed, and
    held play may add at most 10 % to it (measured 0.121 mm); the troughs, the rigid-body
    movement Table 5.4 reads, agree within that residual (measured 1.646 and 1.648 mm)."""
    structure = held_trestle(1.5)
    scenario = CrossingScenario(
        structure, load_train(TRAIN), 2 * MPH, time_step=5e-3, gravity=THESIS_GRAVITY
    )
    crossing = simulate_crossing(scenario)
    supports = structure.support_positions
    midspan = 0.5 * (supports[1] + supports[2])
    quasi = quasi_static_deflection(crossing, midspan, 1)
    dynamic = crossing.section(midspan, chord=1)
    assert float(np.max(np.abs(dynamic - quasi))) <= 1.1 * 0.116e-3
    window = passing(crossing, midspan)
    static = net_displacement(quasi, window)
    moving = net_displacement(dynamic, window)
    assert static is not None and moving is not None
    assert static.rigid_body_movement > 1.0e-3  # the span stays down between the cars
    assert moving.rigid_body_movement == pytest.approx(static.rigid_body_movement, abs=0.116e-3)


def test_fast_equals_reference_from_a_static_start_over_held_bents() -> None:
    """The four-span example trestle with its approach track and 1 mm of held play at its
    bents, the train starting on the approach in static equilibrium: the static start's
    second state (its difference quotient is the initial velocity) starts from the play the
    first pressed, and both solvers carry it on from there. Test train 2 at 30 mph; the
    bound of ``test_support_play``."""
    base = example_with_play(1e-3)
    structure = replace(
        base.structure,
        supports=tuple(replace(s, play_held=s.play > 0.0) for s in base.structure.supports),
    )
    scenario = replace(base, structure=structure, speed=30 * MPH)
    assert scenario.initial == "static"
    fast = simulate_crossing(scenario)
    reference = simulate_crossing(scenario, solver="reference")
    assert fast.system.structure.seats.any_held
    assert (
        relative_difference(fast.histories.displacement, reference.histories.displacement) <= 1e-6
    )
    assert relative_difference(fast.contact_force(), reference.contact_force()) <= 1e-6


def test_a_memory_of_the_wrong_size_is_refused() -> None:
    """The compiled laws do not check bounds: a memory sized for the wedges alone would read
    past its end at the first seat. ``element_forces`` says so instead."""
    from railbridge.solve.coupled_nonlinear import element_forces
    from railbridge.solve.crossing import coupled_system

    scenario = CrossingScenario(
        held_trestle(1.0), load_train(TRAIN), 20 * MPH, time_step=2e-3, gravity=THESIS_GRAVITY
    )
    system = coupled_system(scenario)
    m = system.element_count
    with pytest.raises(ValueError, match="memory"):
        element_forces(system, np.zeros(m), np.zeros(m), 0.0, np.zeros(0))
