"""Span matrices against closed forms of simply supported beam theory."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from railbridge.assembly.span import (
    chord_flexibility,
    chord_stiffness,
    fundamental_circular_frequency,
    node_mass,
)
from railbridge.model import Span


def beam_deflection(x: float, a: float, length: float, ei: float) -> float:
    """Deflection at x of a simply supported beam under a unit load at a.

    Closed form (e.g. Roark's Formulas, simply supported beam, concentrated load):
    ``δ = b x (L² - b² - x²) / (6 E I L)`` for ``x <= a``, ``b = L - a``.
    """
    if x > a:
        x, a = length - x, length - a
    b = length - a
    return b * x * (length**2 - b**2 - x**2) / (6.0 * ei * length)


def test_flexibility_matches_closed_form(open_deck: Span) -> None:
    # Eq. 4.5 is this closed form evaluated at the nodes: agreement to round-off (1e-12).
    flexibility = chord_flexibility(open_deck)
    ls = open_deck.segment_length
    for i in range(open_deck.nodes_per_chord):
        for j in range(open_deck.nodes_per_chord):
            expected = beam_deflection(
                (i + 1) * ls, (j + 1) * ls, open_deck.length, open_deck.flexural_rigidity
            )
            assert flexibility[i, j] == pytest.approx(expected, rel=1e-12)


def test_flexibility_symmetric_and_stiffness_is_inverse(open_deck: Span) -> None:
    flexibility = chord_flexibility(open_deck)
    stiffness = chord_stiffness(open_deck)
    np.testing.assert_allclose(flexibility, flexibility.T, rtol=1e-14)
    np.testing.assert_allclose(stiffness, stiffness.T, rtol=1e-12)
    np.testing.assert_allclose(stiffness @ flexibility, np.eye(9), atol=1e-9)


@pytest.mark.parametrize("segments", [2, 4, 10, 40])
def test_central_point_load_gives_pl3_over_48ei(open_deck: Span, segments: int) -> None:
    # With the load on the midspan node the lumped model is exact: P L^3 / 48 E I (1e-10).
    span = replace(open_deck, segments=segments)
    stiffness = chord_stiffness(span)
    load = np.zeros(span.nodes_per_chord)
    load[segments // 2 - 1] = 1.0
    midspan = np.linalg.solve(stiffness, load)[segments // 2 - 1]
    assert midspan == pytest.approx(span.length**3 / (48 * span.flexural_rigidity), rel=1e-10)


def test_lumped_uniform_load_converges_to_5wl4_over_384ei_at_second_order(open_deck: Span) -> None:
    # A uniform load lumped at the nodes tends to 5 w L^4 / (384 E I); the error of the
    # lumping falls as 1/n_s^2, so the observed order between meshes must be 2 (within 0.05).
    exact = 5.0 * open_deck.length**4 / (384.0 * open_deck.flexural_rigidity)
    errors = []
    meshes = [4, 8, 16, 32]
    for segments in meshes:
        span = replace(open_deck, segments=segments)
        load = np.full(span.nodes_per_chord, span.segment_length)
        midspan = (chord_flexibility(span) @ load)[segments // 2 - 1]
        errors.append(abs(midspan - exact) / exact)
    orders = np.log(np.array(errors[:-1]) / np.array(errors[1:])) / np.log(2.0)
    np.testing.assert_allclose(orders, 2.0, atol=0.05)


def test_fundamental_frequency_converges_to_beam_theory(open_deck: Span) -> None:
    # Simply supported beam: ω₁ = (π/L)² sqrt(EI/m) (e.g. Clough and Penzien). Lumped masses
    # converge to it at second order; 40 segments are within 0.1 % of it.
    g = 9.80665
    m = open_deck.mass_per_length(g)
    exact = (np.pi / open_deck.length) ** 2 * np.sqrt(open_deck.flexural_rigidity / m)
    ten = fundamental_circular_frequency(open_deck, g)
    forty = fundamental_circular_frequency(replace(open_deck, segments=40), g)
    assert abs(forty - exact) / exact < 1e-3
    assert abs(ten - exact) > abs(forty - exact)
    assert node_mass(open_deck, g) == pytest.approx(m * open_deck.segment_length)


def test_open_deck_node_mass_from_the_cards(open_deck: Span) -> None:
    # Card values: w = 22 lb/in (XMASB), A = 512 in^2, rho = 0.034722/386.4 lb s^2/in^4,
    # segment 13.8 in: m = (22/386.4 + 512*0.034722/386.4) * 13.8 = 1.420631 lb s^2/in.
    g = 386.4 * 0.0254
    lb_s2_per_in = 4.4482216152605 / 0.0254
    assert node_mass(open_deck, g) / lb_s2_per_in == pytest.approx(1.420631, rel=1e-6)
