"""How the two fidelity levels relate (docs/errata.md, "Physical mode")."""

from __future__ import annotations

import numpy as np
import pytest

from railbridge.assembly.system import build_system, contact, step_matrices
from railbridge.model import Span, Train
from railbridge.solve.legacy import QUIRKS, Dytmopn1990Formulation
from railbridge.solve.simulate import run_formulation, simulate
from tests.conftest import thesis_scenario


def test_legacy_without_its_two_model_quirks_is_the_physical_model(
    open_deck: Span, train2: Train
) -> None:
    # Quirks (a) coupling fall-through and (d) initial pitch change the equations or the
    # initial state; the others change only what is reported (c, g), a storage layout that is
    # harmless with four vehicles (b), the step limit (e) or Houbolt's start (f). With (a)
    # and (d) off, the legacy displacements must equal the physical ones at 50 mph to 0.5 %
    # (the remaining difference: midspan maxima read every second step, quirk g).
    scenario = thesis_scenario(open_deck, train2, 50.0, fidelity="dytmopn-1990")
    quirks = QUIRKS - {"coupling-fall-through", "initial-pitch"}
    legacy = run_formulation(
        Dytmopn1990Formulation(scenario, build_system(scenario), quirks=quirks)
    ).summary()
    physical = simulate(thesis_scenario(open_deck, train2, 50.0)).summary()
    for side in (0, 1):
        assert legacy.midspan_displacement_max_m[side] == pytest.approx(
            physical.midspan_displacement_max_m[side], rel=5e-3
        )


def test_physical_crawl_follows_the_quasi_static_solution(open_deck: Span, train2: Train) -> None:
    # Static limit: at a crawl the coupled system passes through its static equilibria
    # K(t) z = f(t). (This is not the influence line under the nominal wheel weights: a wheel
    # on the deflected span unloads its spring and the body shifts weight to the wheels on
    # rigid track, so the crawl DDF of a sprung vehicle is slightly below 1.) At 1 mph the
    # midspan displacement must match the static equilibrium to 0.5 % of its maximum.
    scenario = thesis_scenario(open_deck, train2.leading(1), 1.0)
    response = simulate(scenario)
    system = build_system(scenario)
    midspan = open_deck.segments // 2 - 1
    peak = response.displacement[:, midspan].max()
    for step in range(0, response.time.size, 1500):
        positions = system.wheels.positions(response.time[step], scenario.speed)
        matrices = step_matrices(system, contact(system, positions))
        static = np.linalg.solve(matrices.stiffness, matrices.load)
        assert response.displacement[step, midspan] == pytest.approx(
            static[midspan], abs=5e-3 * peak
        )
    summary = response.summary()
    assert 0.98 < summary.dynamic_displacement_factor[0] < 1.0
