"""Wheel-to-node coupling and the coupled matrices (Eq. 4.3, 4.14-4.28)."""

from __future__ import annotations

import numpy as np
import pytest

from railbridge.assembly.span import interpolation_weights
from railbridge.assembly.system import build_system, contact, step_matrices
from railbridge.model import Span, Train
from railbridge.solve.legacy import scrambled_damping
from tests.conftest import MPH, thesis_scenario


def test_interpolation_reproduces_a_linear_field(open_deck: Span) -> None:
    # Eq. 4.14: straight segments between nodes, so N_i^T u is exact for a linear node field;
    # the shares of a rail load on the two chords are 1 - d_n/d and d_n/d.
    x = np.array([20.0, 50.0, 100.0]) * 0.0254
    nodes, weights = interpolation_weights(open_deck, x, np.array([1, 2, 1]))
    n = open_deck.nodes_per_chord
    positions = np.arange(1, n + 1) * open_deck.segment_length
    field = np.concatenate([2.0 * positions, 5.0 * positions])  # chord 1, chord 2
    contact_values = np.sum(weights * field[nodes], axis=1)
    gamma = np.array([open_deck.chord_share(1), open_deck.chord_share(2), open_deck.chord_share(1)])
    np.testing.assert_allclose(contact_values, x * (2.0 * (1 - gamma) + 5.0 * gamma), rtol=1e-12)
    np.testing.assert_allclose(weights.sum(axis=1), 1.0, rtol=1e-12)


def test_weights_vanish_at_supports_and_off_the_span(open_deck: Span) -> None:
    x = np.array([-1.0, 0.0, 0.5 * open_deck.segment_length, open_deck.length, 9.0])
    _, weights = interpolation_weights(open_deck, x, np.ones(5, dtype=int))
    assert np.all(weights[[0, 1, 3, 4]] == 0.0)
    # On the first segment only the right node (node 1) carries load: share alpha = 0.5.
    assert weights[2].sum() == pytest.approx(0.5)


def test_vehicle_blocks_are_those_of_eq_4_3(open_deck: Span, train2: Train) -> None:
    # Eq. 4.3 for a symmetric four-axle vehicle: diag(8k, 8k(lt^2 + lw^2), 8k dc^2).
    system = build_system(thesis_scenario(open_deck, train2, 30.0))
    s = system.span_dofs
    loco = train2.vehicles[0]
    lt, lw, dc, k = 204 * 0.0254, 54 * 0.0254, 29.5 * 0.0254, loco.wheel_stiffness
    np.testing.assert_allclose(
        system.stiffness[s : s + 3, s : s + 3],
        np.diag([8 * k, 8 * k * (lt**2 + lw**2), 8 * k * dc**2]),
        rtol=1e-12,
        atol=1e-6,
    )


def test_step_matrices_are_symmetric_and_load_the_span_with_the_wheel_weights(
    open_deck: Span, train2: Train
) -> None:
    scenario = thesis_scenario(open_deck, train2, 30.0)
    system = build_system(scenario)
    for time in (0.1, 0.37, 1.2):
        where = contact(system, system.wheels.positions(time, 30.0 * MPH))
        matrices = step_matrices(system, where)
        for matrix in (matrices.mass, matrices.stiffness, matrices.damping):
            np.testing.assert_allclose(matrix, matrix.T, rtol=1e-12, atol=1e-9)
        on = where.wheels
        # Section 4.4.4.3 item 1: the nodal loads add up to the weights of the wheels on the
        # span less what the supports take directly (weights at support nodes are dropped).
        carried = (
            np.sum(where.interpolation, axis=0) * system.wheels.static_loads(scenario.gravity)[on]
        )
        assert matrices.load.sum() == pytest.approx(carried.sum(), rel=1e-12)


def test_damping_layout_of_the_listing(open_deck: Span, train2: Train) -> None:
    # Quirk (b): DAMP(30,30) read as XC(NN,NN). With one vehicle NN = 21, so DAMP(I,I) at word
    # 31(I-1) lands at XC(1 + 31(I-1) mod 21, 1 + 31(I-1) div 21): (1,1), (11,2), (21,3), ...
    scenario = thesis_scenario(open_deck, train2.leading(1), 50.0)
    system = build_system(scenario)
    scrambled = scrambled_damping(system, system.damping)
    value = system.damping[0, 0]
    assert scrambled[0, 0] == pytest.approx(value)
    assert scrambled[10, 1] == pytest.approx(value)
    assert scrambled[20, 2] == pytest.approx(value)
    assert np.count_nonzero(scrambled) == 15  # words 31(I-1) < 21^2 for I = 1..15
    four = build_system(thesis_scenario(open_deck, train2, 50.0))
    np.testing.assert_array_equal(scrambled_damping(four, four.damping), four.damping)
