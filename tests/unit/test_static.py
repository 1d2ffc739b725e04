"""Influence lines and rolling loads on simple and continuous chords
(railbridge.field.static), against closed forms and an independent finite-element
beam written here."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railbridge.errors import InputError
from railbridge.field.static import (
    StringerLine,
    point_load_deflection,
    rolling_envelope,
)

# Closed forms are exact; 1e-9 relative only absorbs round-off of the linear solve.
EXACT = 1e-9


def test_simple_span_unit_load_at_midspan() -> None:
    # M = PL/4, δ EI = PL³/48, shear just right of the load = -P/2 (the load is at or left
    # of the section), just left of it +P/2 (statics of a simple beam).
    length = 3.6
    line = StringerLine((length,))
    mid = line.influence(length / 2, [length / 2, length / 2 + 1e-9])
    assert mid.moment[0] == pytest.approx(length / 4, rel=EXACT)
    assert mid.deflection_times_ei[0] == pytest.approx(length**3 / 48, rel=EXACT)
    assert mid.shear[0] == pytest.approx(-0.5, rel=EXACT)
    assert mid.shear[1] == pytest.approx(0.5, rel=1e-6)


def test_two_equal_spans_load_at_midspan_of_one() -> None:
    # Two-span continuous beam, P at the middle of span 1 (AISC Manual, beam diagram 30):
    # moment under the load 13PL/64, over the middle support -3PL/32, deflection under the
    # load 23PL³/1536EI.
    length = 3.0
    line = StringerLine((length, length))
    at_load = line.influence(length / 2, [length / 2])
    assert at_load.moment[0] == pytest.approx(13 * length / 64, rel=EXACT)
    assert at_load.deflection_times_ei[0] == pytest.approx(23 * length**3 / 1536, rel=EXACT)
    at_support = line.influence(length, [length / 2])
    assert at_support.moment[0] == pytest.approx(-3 * length / 32, rel=EXACT)
    assert at_support.deflection_times_ei[0] == pytest.approx(0.0, abs=1e-12)


def test_three_equal_spans_load_at_centre() -> None:
    # Three equal continuous spans, P at the middle of the centre span: support moments
    # -0.075 PL and centre moment 0.175 PL (standard continuous-beam coefficients, e.g.
    # Reynolds & Steedman, Reinforced Concrete Designer's Handbook, Table 2.30).
    length = 3.5
    line = StringerLine((length,) * 3)
    centre = 1.5 * length
    assert line.influence(centre, [centre]).moment[0] == pytest.approx(0.175 * length, rel=EXACT)
    assert line.influence(length, [centre]).moment[0] == pytest.approx(-0.075 * length, rel=EXACT)


def test_joints_make_independent_simple_spans() -> None:
    # A joint at every interior support: each span is a simple span and loads on the others
    # do nothing.
    spans = (3.0, 3.66, 3.43)
    line = StringerLine(spans, joints=(1, 2))
    x = np.linspace(0.01, sum(spans) - 0.01, 301)
    section = spans[0] + 1.2
    got = line.influence(section, x)
    alone = StringerLine((spans[1],)).influence(1.2, x - spans[0])
    inside = (x > spans[0]) & (x < spans[0] + spans[1])
    np.testing.assert_allclose(got.moment, np.where(inside, alone.moment, 0.0), atol=1e-12)
    np.testing.assert_allclose(
        got.deflection_times_ei, np.where(inside, alone.deflection_times_ei, 0.0), atol=1e-12
    )


def _fe_beam(
    supports: np.ndarray, load_at: float, section: float, elements: int = 40
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Independent check: Hermite beam elements (EI = 1), unit load at a node, pinned at the
    supports; returns nodes, deflection (downward positive) and moment at the nodes."""
    special = np.concatenate([supports, [load_at, section]])
    mesh = np.linspace(0, supports[-1], elements + 1)
    # no element shorter than a few cm: tiny elements only spoil the conditioning
    mesh = mesh[np.min(np.abs(mesh[:, None] - special[None, :]), axis=1) > 0.05]
    nodes = np.unique(np.concatenate([mesh, special]))
    n = nodes.size
    stiffness = np.zeros((2 * n, 2 * n))
    for e in range(n - 1):
        h = nodes[e + 1] - nodes[e]
        k = (
            np.array(
                [
                    [12, 6 * h, -12, 6 * h],
                    [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                    [-12, -6 * h, 12, -6 * h],
                    [6 * h, 2 * h * h, -6 * h, 4 * h * h],
                ]
            )
            / h**3
        )
        dofs = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3]
        stiffness[np.ix_(dofs, dofs)] += k
    force = np.zeros(2 * n)
    force[2 * int(np.argmin(np.abs(nodes - load_at)))] = 1.0
    fixed = [2 * int(np.argmin(np.abs(nodes - s))) for s in supports]
    free = np.setdiff1d(np.arange(2 * n), fixed)
    u = np.zeros(2 * n)
    u[free] = np.linalg.solve(stiffness[np.ix_(free, free)], force[free])
    w = u[0::2]
    # moment at the left end of each element from its end displacements (EI = 1, sagging +)
    h = np.diff(nodes)
    theta = u[1::2]
    moment = (6 * (w[1:] - w[:-1]) / h**2 - (4 * theta[:-1] + 2 * theta[1:]) / h) * -1.0
    return nodes, w, moment


def test_four_unequal_spans_against_finite_elements() -> None:
    # The four-span BDB chord of Table 3.12 (10'-0", 12'-0", 11'-3", 11'-8"): deflection and
    # moment influence at the middle of the 12'-0" span against 40 cubic beam elements,
    # which are exact at the nodes for point loads (Hermite shape functions solve the
    # homogeneous beam equation), so agreement is to round-off.
    inch = 0.0254
    spans = np.array([120.0, 144.0, 135.0, 140.0]) * inch
    supports = np.concatenate([[0.0], np.cumsum(spans)])
    line = StringerLine(tuple(spans))
    section = supports[1] + 72 * inch
    for load_at in (0.7, 2.5, section, 5.2, 8.9):
        nodes, w, moment = _fe_beam(supports, load_at, section)
        got = line.influence(section, [load_at])
        at = int(np.argmin(np.abs(nodes - section)))
        assert got.deflection_times_ei[0] == pytest.approx(w[at], rel=1e-8, abs=1e-12)
        assert got.moment[0] == pytest.approx(moment[at], rel=1e-6, abs=1e-9)


@settings(max_examples=40, deadline=None)
@given(
    spans=st.lists(st.floats(1.0, 6.0), min_size=1, max_size=5),
    a=st.floats(0.01, 0.99),
    b=st.floats(0.01, 0.99),
)
def test_maxwell_reciprocity(spans: list[float], a: float, b: float) -> None:
    # Betti-Maxwell: the deflection at a under a unit load at b equals that at b under a unit
    # load at a, for any continuous line. 1e-7: round-off of the redundant-reaction solve,
    # whose flexibility matrix grows ill-conditioned with five short and long spans mixed.
    line = StringerLine(tuple(spans))
    xa, xb = a * line.length, b * line.length
    first = line.influence(xa, [xb]).deflection_times_ei[0]
    second = line.influence(xb, [xa]).deflection_times_ei[0]
    assert first == pytest.approx(second, rel=1e-7, abs=1e-12 * line.length**3)


def test_rolling_two_loads_over_a_simple_span() -> None:
    # Two equal loads s apart on a simple span: the largest midspan moment is
    # max(PL/4, P(L - s)/2) (the moment influence line is a triangle); the largest midspan
    # deflection is with the pair straddling midspan, 2 P b (3L² - 4b²)/48, b = (L - s)/2.
    # Moment to 1e-4, deflection to 1e-6: the 0.1 mm step can miss the straddling position
    # by half a step, a first-order error at a kink of the moment sum where both loads are
    # off the section, second-order at the smooth top of the deflection.
    length, load = 3.66, 1000.0
    for spacing in (0.5, 1.2, 2.5):
        envelope = rolling_envelope(
            StringerLine((length,)), length / 2, [load, load], [0.0, spacing], 1e-4
        )
        expected = max(load * length / 4, load * (length - spacing) / 2)
        assert envelope.moment_max == pytest.approx(expected, rel=1e-4)
        b = (length - spacing) / 2
        straddle = 2 * load * b * (3 * length**2 - 4 * b**2) / 48
        assert envelope.deflection_max_times_ei == pytest.approx(
            max(straddle, load * length**3 / 48), rel=1e-6
        )


def test_point_load_deflection_is_eq_3_1_inverted() -> None:
    # Eq. 3.1, E = (P/Δ) L³/(c I), solved for Δ: 31.73 kips on 12 ft, E 1.65e6 psi,
    # I 12,616.30 in^4, c = 48 gives 0.094820 in (hand calculation).
    lbf, inch = 4.4482216152605, 0.0254
    delta = point_load_deflection(
        31730 * lbf, 144 * inch, 1.65e6 * lbf / inch**2, 12616.30 * inch**4
    )
    assert delta / inch == pytest.approx(0.0948196, rel=1e-5)


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda: StringerLine(()), "spans"),
        (lambda: StringerLine((3.0, -1.0)), "spans[1]"),
        (lambda: StringerLine((3.0, 3.0), joints=(2,)), "joints"),
        (lambda: StringerLine((3.0,)).influence(4.0, [1.0]), "section"),
        (lambda: rolling_envelope(StringerLine((3.0,)), 1.5, [1.0], [0.0, 1.0]), "loads"),
        (lambda: rolling_envelope(StringerLine((3.0,)), 1.5, [1.0], [-1.0]), "distances"),
        (lambda: rolling_envelope(StringerLine((3.0,)), 1.5, [1.0], [0.0], 0.0), "resolution"),
        (lambda: point_load_deflection(1.0, 3.0, 0.0, 1.0), "modulus"),
    ],
)
def test_bad_input_names_the_field(call, field: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(InputError) as caught:
        call()
    assert str(caught.value).startswith(f"{field}:")
    assert "\n" not in str(caught.value)


def test_chord_static_displacement_of_one_axle() -> None:
    # One axle (two wheels of P) on span S2: chord 1 carries (1 - γ1) P + (1 - γ2) P by the
    # lever rule, γρ = dρ/d, and its largest midspan deflection is that load times L³/48EI
    # (closed form, the wheel exactly at midspan).
    from railbridge.assembly.wheels import WheelTable
    from railbridge.field.static import chord_static_displacement
    from railbridge.presets import load_span

    span = load_span("uppal1990-open-deck-s2")
    wheels = WheelTable(
        vehicle=np.array([0, 0]),
        axle=np.array([0, 0]),
        rail=np.array([1, 2]),
        distance=np.array([0.0, 0.0]),
        lever=np.array([[1.0, 0.0, 0.75], [1.0, 0.0, -0.75]]),
        stiffness=np.ones(2),
        damping=np.zeros(2),
        sprung_mass=np.ones(2),
        unsprung_mass=np.ones(2),
        axle_offset=np.zeros(2),
        truck_offset=np.zeros(2),
    )
    load = 140e3
    on_chord_1 = load * ((1 - span.chord_share(1)) + (1 - span.chord_share(2)))
    expected = on_chord_1 * span.length**3 / (48 * span.flexural_rigidity)
    got = chord_static_displacement(span, wheels, [load, load], chord=1)
    assert got == pytest.approx(expected, rel=1e-9)
