"""Supports with play (``Support.play``): the dead-band spring against closed forms, the
static and dynamic solutions against each other, and the fast solver against the reference.

A support with play bears on ``r k`` for a settlement ``s`` between 0 and ``play``, and on
``k`` outside it: ``F = r k s`` up to the play, ``r k g + k (s - g)`` beyond, ``k s`` lifted
(``railbridge.model.structure.Support``). Expected values are the statics of Euler–Bernoulli
beams with point loads at nodes (solved exactly by the Hermite elements, so 1e-10 relative
absorbs round-off) and the bilinear law itself.
"""

from __future__ import annotations

import tomllib
from dataclasses import replace

import numpy as np
import pytest

from railbridge.assembly.structure import (
    build_structure,
    influence_line,
    static_displacement,
    static_sections,
)
from railbridge.errors import InputError
from railbridge.io.crossing_file import crossing_from_document
from railbridge.io.structure_file import structure_from_table
from railbridge.model import THESIS_GRAVITY
from railbridge.model.crossing import CrossingScenario
from railbridge.model.structure import CONTINUOUS, RIGID, Chord, StringerLine, Structure, Support
from railbridge.presets import load_train
from railbridge.presets.vehicles import consist_train
from railbridge.results.factors import quasi_static_deflection
from railbridge.solve.crossing import simulate_crossing
from railbridge.studies.calibrate import BRIDGES, MODELS, TRAIN, apply, net_ddf
from railbridge.studies.trestle_effects import MPH, variants
from tests.verification.test_nonlinear_crossing import EXAMPLE

EI = 2.0e7  # N m^2
MASS = 600.0  # kg/m
K = 1.0e8  # N/m, the support's spring
RATIO = 0.05  # r, its seated fraction
PLAY = 1.0e-3  # m
L = 4.0  # m
EXACT = 1e-10


def beam(spans: tuple[float, ...], supports: tuple[Support, ...]) -> Structure:
    line = StringerLine((EI,) * len(spans), (CONTINUOUS,) * (len(spans) - 1))
    chord = Chord((line,), (MASS,) * len(spans))
    return Structure(
        name="play",
        spans=spans,
        supports=supports,
        chords=(chord, chord),
        chord_spacing=2.0,
        rail_offsets=(0.0, 2.0),  # rail 1 over chord 1
        elements_per_span=(8,),
    )


def settlement(reaction: float) -> float:
    """The law of the module docstring, inverted: the settlement under ``reaction``."""
    seated = RATIO * K
    if reaction < 0.0:
        return reaction / K
    if reaction <= seated * PLAY:
        return reaction / seated
    return PLAY + (reaction - seated * PLAY) / K


SPRING = Support("spring", stiffness=K, play=PLAY, play_stiffness_ratio=RATIO)


@pytest.mark.parametrize("load", [6e3, 100e3, -20e3], ids=["within", "beyond", "lifted"])
def test_simple_span_on_springs_with_play(load: float) -> None:
    """A simple span on two such springs, a load at midspan: each spring carries half of it
    (statically determinate), so the midspan deflection is the spring's settlement under
    ``P/2`` plus ``P L³/48EI`` (Gere and Timoshenko, *Mechanics of Materials*, App. G).
    The three loads put the springs within their play, beyond it, and lifted."""
    system = build_structure(beam((L,), (SPRING, SPRING)))
    value = static_sections(system, [[L / 2]], [1], [load], [(L / 2, "deflection", 1)])
    expected = settlement(load / 2) + load * L**3 / (48 * EI)
    assert value[0, 0] == pytest.approx(expected, rel=EXACT)


def test_two_span_beam_on_a_middle_spring_with_play() -> None:
    """Two spans on rigid ends and a middle spring with play, a load ``P`` over the spring:
    statically indeterminate. Compatibility, ``(P - R) f = s(R)`` with ``f = (2L)³/48EI``
    the simple beam's flexibility at its middle, gives with the play taken up
    ``R = (P f - (1 - r) g)/(f + 1/k)``, and the deflection there is ``s(R)``."""
    system = build_structure(beam((L, L), (RIGID, SPRING, RIGID)))
    load = 100e3
    f = (2 * L) ** 3 / (48 * EI)
    reaction = (load * f - (1 - RATIO) * PLAY) / (f + 1 / K)
    assert reaction > RATIO * K * PLAY  # the play is taken up
    value = static_sections(system, [[L]], [1], [load], [(L, "deflection", 1)])
    assert value[0, 0] == pytest.approx(settlement(reaction), rel=EXACT)
    # and at a quarter point, the beam's own deflection added to the support's share
    # (superposition of P and -R on the simple beam of 2L: Gere and Timoshenko, case 5)
    x = L / 2

    def simple(force: float, a: float, x: float) -> float:
        b = 2 * L - a
        return force * b * x * ((2 * L) ** 2 - b**2 - x**2) / (6 * EI * 2 * L)

    quarter = simple(load, L, x) - simple(reaction, L, x)
    value = static_sections(system, [[L]], [1], [load], [(x, "deflection", 1)])
    assert value[0, 0] == pytest.approx(quarter, rel=1e-9)


def test_linear_analyses_refuse_play() -> None:
    """Influence lines and the linear static solution would ignore the play: they say so."""
    system = build_structure(beam((L,), (SPRING, SPRING)))
    with pytest.raises(InputError, match="play"):
        influence_line(system, L / 2, "deflection", [L / 2])
    with pytest.raises(InputError, match="play"):
        static_displacement(system, np.zeros(system.size))


def test_without_play_static_sections_is_the_influence_line() -> None:
    system = build_structure(beam((L, L), (RIGID, replace(SPRING, play=0.0), RIGID)))
    x = np.array([[0.5], [1.7], [4.0], [6.3]])
    line = influence_line(system, 2.0, "moment", x[:, 0], 1, 1) * 5e4
    value = static_sections(system, x, [1], [5e4], [(2.0, "moment", 1)])[:, 0]
    np.testing.assert_allclose(value, line, rtol=EXACT, atol=1e-9 * np.max(np.abs(line)))


@pytest.mark.parametrize(
    ("field", "kwargs"),
    [
        ("play", {"kind": "spring", "stiffness": K, "play": -1e-3}),
        ("play_stiffness_ratio", {"kind": "spring", "stiffness": K, "play_stiffness_ratio": 0.0}),
        (
            "play_stiffness_ratio",
            {"kind": "pile-bent", "stiffness": K, "play_stiffness_ratio": 1.0},
        ),
        ("play", {"kind": "rigid", "play": 1e-3}),
    ],
)
def test_bad_play_is_refused(field: str, kwargs: dict[str, object]) -> None:
    with pytest.raises(InputError, match=field):
        Support(**kwargs)  # type: ignore[arg-type]


#: A one-span structure file whose bents have play (the tests of its keys add to it).
PLAY_FILE = """
spans = ["4 m"]
chord_spacing = "2 m"
rail_offsets = ["0 m", "2 m"]
[chord]
flexural_rigidity = "2e7 N*m^2"
mass_per_length = "600 kg/m"
[bents]
kind = "pile-bent"
stiffness = "1e8 N/m"
play = "1.5 mm"
"""


def test_structure_file_reads_play() -> None:
    table = tomllib.loads(PLAY_FILE + "play_stiffness_ratio = 0.1\n")
    structure = structure_from_table(table)
    assert structure.supports[0].play == pytest.approx(1.5e-3)
    assert structure.supports[0].play_stiffness_ratio == 0.1
    table["bents"]["play_stiffness_ratio"] = "a lot"
    with pytest.raises(InputError, match=r"bents\.play_stiffness_ratio"):
        structure_from_table(table)


def trestle_with_play(play_mm: float) -> Structure:
    """Span S2's lapped trestle (the calibration's ``pile`` model) with hinged joints and
    ``play_mm`` of play at every bent."""
    structure = variants(BRIDGES["s2"].preset)[MODELS["pile"]]
    return apply(structure, load_train(TRAIN), {"fixity": 0.0, "bent_play": play_mm})[0]


def relative_difference(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def test_fast_equals_reference_over_bents_with_play() -> None:
    """Test train 2 over S2's trestle with 1 mm of play at its bents, 50 mph: the compiled
    loop (Woodbury's identity, the supports' elements among the wheels') and the reference
    loop (Newton on the whole sparse system) solve the same equations. The iteration stops
    at strokes within 1e-12 m; 1e-6 of the peak is far above what that leaves (measured
    4e-12) and far below any missing term."""
    structure = trestle_with_play(1.0)
    scenario = CrossingScenario(
        structure, load_train(TRAIN), 50 * MPH, time_step=2e-3, gravity=THESIS_GRAVITY
    )
    fast = simulate_crossing(scenario)
    reference = simulate_crossing(scenario, solver="reference")
    assert fast.system.structure.seats.count == 4  # two bents under two chords
    for a, b in (
        (fast.histories.displacement, reference.histories.displacement),
        (fast.contact_force(), reference.contact_force()),
        (fast.support_reaction(1, 1), reference.support_reaction(1, 1)),
    ):
        assert relative_difference(a, b) <= 1e-6
    # the play is taken up and let go: the bent's spring is on both pieces of its law
    settlement = fast.histories.displacement[:, fast.system.structure.seats.dof[0]]
    deepest = int(np.argmax(settlement))
    assert settlement[deepest] > 1.0e-3 and settlement[deepest:].min() < 1.0e-3


def example_with_play(play: float) -> CrossingScenario:
    """The four-span example trestle (its approach track, its train starting on it in static
    equilibrium) with ``play`` (m) at every pile bent and no named sections."""
    base = crossing_from_document(tomllib.loads(EXAMPLE.read_text(encoding="utf-8")))
    structure = base.structure
    supports = tuple(
        replace(s, play=play) if s.kind == "pile-bent" else s for s in structure.supports
    )
    return replace(
        base, structure=replace(structure, supports=supports), sections=(), time_step=2e-3
    )


def test_fast_equals_reference_with_wedges_and_play() -> None:
    """Three-piece trucks (friction wedges) and Hertz contact over the four-span example
    trestle with 2 mm of play at its bents: wheels, wedges and supports are all force
    elements of one step, in that order. Measured 4e-10 (displacements) and 1e-8 (contact
    forces, which the flights of a Hertz contact amplify) of the peak; the bound is that of
    the test above."""
    scenario = replace(
        example_with_play(2e-3), train=consist_train("freight-286k-loaded"), contact="hertz"
    )
    fast = simulate_crossing(scenario)
    reference = simulate_crossing(scenario, solver="reference")
    assert fast.system.wedges.count > 0 and fast.system.structure.seats.count > 0
    for a, b in (
        (fast.histories.displacement, reference.histories.displacement),
        (fast.contact_force(), reference.contact_force()),
    ):
        assert relative_difference(a, b) <= 1e-6


def crawl(play_mm: float) -> tuple[float, float, float, tuple[float, float]]:
    """Test train 2 over the trestle at 2 mph: the largest difference between the midspan
    history and its static states, the two peaks, and the net DDF."""
    structure = trestle_with_play(play_mm)
    scenario = CrossingScenario(
        structure, load_train(TRAIN), 2 * MPH, time_step=5e-3, gravity=THESIS_GRAVITY
    )
    crossing = simulate_crossing(scenario)
    supports = structure.support_positions
    midspan = 0.5 * (supports[1] + supports[2])
    quasi = quasi_static_deflection(crossing, midspan, 1)
    dynamic = crossing.section(midspan, chord=1)
    return (
        float(np.max(np.abs(dynamic - quasi))),
        float(np.max(quasi)),
        float(np.max(dynamic)),
        net_ddf(crossing, midspan),
    )


def test_the_crawl_tends_to_the_static_state_with_play() -> None:
    """At 2 mph the crossing is nearly static: the midspan history follows the static states
    of ``static_sections`` (the same law solved without inertia, the play taken up as far as
    each state presses it), and the net DDF is 1. What is left at this speed is the train's
    own motion as it rolls on: the same trestle without play leaves 0.116 mm (1.7 % of its
    peak; measured). The play may not add to it: its residual within 10 % of that one, the
    peaks within 1 % and the DDF within 0.015 of 1 (measured 0.120 mm, 0.4 %, 1.010)."""
    linear, _, _, _ = crawl(0.0)
    residual, quasi, dynamic, ddf = crawl(1.0)
    assert quasi > 1e-3 + 4e-3  # the play and the span's own flexure
    assert residual <= 1.1 * linear
    assert dynamic == pytest.approx(quasi, rel=0.01)
    assert ddf[0] == pytest.approx(1.0, abs=0.015) and ddf[1] == pytest.approx(1.0, abs=0.015)


def test_fast_equals_reference_with_play_under_a_cap() -> None:
    """A pile bent with a cap on a compliant seat: the play is in the piles' spring, under the
    cap's own degree of freedom. Three 4 m spans, test train 2 at 20 m/s (measured 1e-11 of
    the peak; the bound is that of the tests above)."""
    bent = Support("pile-bent", stiffness=K, cap_mass=300.0, bearing_stiffness=5e8, play=PLAY)
    structure = beam((L, L, L), (RIGID, bent, bent, RIGID))
    scenario = CrossingScenario(
        structure, load_train(TRAIN), 20.0, time_step=2e-3, gravity=THESIS_GRAVITY
    )
    fast = simulate_crossing(scenario)
    reference = simulate_crossing(scenario, solver="reference")
    seats = fast.system.structure.seats
    assert seats.count == 4
    caps = fast.system.structure.dofs.block("caps")
    assert all(caps.offset <= d < caps.offset + caps.size for d in seats.dof)
    assert fast.histories.displacement[:, seats.dof].max() > PLAY  # the play is taken up
    for a, b in (
        (fast.histories.displacement, reference.histories.displacement),
        (fast.support_reaction(1, 1), reference.support_reaction(1, 1)),
    ):
        assert relative_difference(a, b) <= 1e-6


def test_fast_equals_reference_from_a_static_start_with_play() -> None:
    """The four-span example trestle with its approach track and 1 mm of play at its bents,
    the train starting on the approach in static equilibrium (``initial = "static"``: the
    supports' play enters the static state's Newton iteration, ``static_state``), test
    train 2 at 30 mph. Same bound as above."""
    scenario = replace(example_with_play(1e-3), speed=30 * MPH)
    assert scenario.initial == "static"
    fast = simulate_crossing(scenario)
    reference = simulate_crossing(scenario, solver="reference")
    assert fast.system.structure.seats.count > 0
    assert (
        relative_difference(fast.histories.displacement, reference.histories.displacement) <= 1e-6
    )
    assert relative_difference(fast.contact_force(), reference.contact_force()) <= 1e-6
