"""The field tests' reduction of a displacement history, applied to the model's.

Uppal (1990), Section 5.1.3, takes the rigid-body movement as "the minimum value of
displacement from the vertical displacement versus time plots" while the train passes, and
Table 5.8's net displacement as the peak less it. ``railbridge.results.factors`` reduces a
model history the same way (:func:`~railbridge.results.factors.net_displacement` over the
window of :func:`~railbridge.results.factors.passing`), so that the model's DDF is
measured as the test's was. These tests check the window and the reduction against the
closed form of two static forces crossing a simple span.
"""

from __future__ import annotations

import numpy as np
import pytest

from railbridge.assembly.coupled import couple
from railbridge.assembly.structure import build_structure, static_displacement
from railbridge.assembly.vehicles import vehicle_blocks
from railbridge.model.loads import moving_forces
from railbridge.results.crossing import Crossing
from railbridge.results.factors import (
    circuit_load_factors,
    midspan_load_factors,
    net_displacement,
    passing,
    quasi_static_deflection,
    summarise,
)
from railbridge.solve.coupled_loop import Histories
from railbridge.verification.structures import G, beam_structure

LENGTH = 8.0  # m
EI = 2.0e9  # N m^2
P = 100e3  # N


def two_forces_static(spacing: float, step: float, loads: tuple[float, float] = (P, P)) -> Crossing:
    """Two forces (``loads``, by default ``P`` each) ``spacing`` apart crossing a simple span,
    each instant the static solution (speed 1 m/s: the leading force is at ``time`` m)."""
    structure = beam_structure((LENGTH,), elements=8, flexural_rigidity=EI, single_beam=True)
    train = moving_forces(list(loads), [spacing], G)
    system = couple(build_structure(structure), vehicle_blocks(train, G))
    chords, wheels = system.structure, system.wheels
    # Integer multiples of the step, so that the instants at whole metres are exact.
    time = np.arange(round(-1.0 / step), round((LENGTH + spacing + 1.0) / step) + 1) * step
    u = np.zeros((time.size, system.size))
    for k, t in enumerate(time):
        load = chords.load_vector(wheels.positions(t, 1.0), wheels.rail, wheels.static_load)
        u[k, : chords.size] = static_displacement(chords, load)
    return Crossing(system, 1.0, step, Histories(time, u, np.zeros_like(u), np.zeros_like(u)))


def midspan_deflection(a: float) -> float:
    """Midspan deflection of a simple span under ``P`` at ``a`` (0 to L)."""
    a = min(a, LENGTH - a)
    if a <= 0.0:
        return 0.0
    return P * a * (3 * LENGTH**2 - 4 * a**2) / (48 * EI)


def test_two_forces_half_a_span_apart_give_the_closed_form_net_displacement() -> None:
    """Forces L/2 apart: while they pass over midspan (leading one from L/2 to L), the
    midspan deflection is ``f(L/2 - t) + f(t)``: its least, ``P L³/48EI``, at the window's
    ends (one force at midspan, the other at a support), its peak 11/8 of that with the forces
    at L/4 and 3L/4. So the net displacement is 3/8 ``P L³/48EI``. The instants are 1 mm of
    travel apart and include both ends and the peak, so the sampled values are the closed
    form to round-off of the static solves (1e-9)."""
    run = two_forces_static(0.5 * LENGTH, 1e-3)
    middle = 0.5 * LENGTH
    window = passing(run, middle)
    lead = run.time[window]
    assert lead.min() == pytest.approx(middle, abs=1e-9)
    assert lead.max() == pytest.approx(LENGTH, abs=1e-9)
    history = run.section(middle, chord=1)
    reduced = net_displacement(history, window)
    unit = P * LENGTH**3 / (48 * EI)
    assert reduced is not None
    assert reduced.peak == pytest.approx(11 / 8 * unit, rel=1e-9)
    assert reduced.rigid_body_movement == pytest.approx(unit, rel=1e-9)
    assert reduced.net == pytest.approx(3 / 8 * unit, rel=1e-9)
    for k in np.flatnonzero(window)[::500]:
        t = run.time[k]
        expected = midspan_deflection(t) + midspan_deflection(t - 0.5 * LENGTH)
        assert history[k] == pytest.approx(expected, rel=1e-9)


def test_the_quasi_static_history_of_a_static_crossing_is_the_crossing() -> None:
    """For a crossing that is static at every instant, the influence-line history is the
    crossing's own deflection (one linear model, two routes). The line is tabulated every
    1 cm and interpolated linearly, an error of ``h² η''/8``: 1e-6 of the peak bounds it."""
    run = two_forces_static(3.0, 0.01)
    quasi = quasi_static_deflection(run, 0.5 * LENGTH, 1)
    exact = run.section(0.5 * LENGTH, chord=1)
    np.testing.assert_allclose(quasi, exact, rtol=0, atol=1e-6 * float(np.max(exact)))


def test_an_uplift_is_no_rigid_body_movement_and_an_empty_window_no_reduction() -> None:
    """A history that lifts (negative) while the train passes has no rigid-body movement: the
    movement is a settlement, not below zero, as ``field reduce`` takes it; a window with no
    instant in it gives no reduction."""
    history = np.array([0.0, 2.0, -1.0, 1.0])
    reduced = net_displacement(history, np.array([False, True, True, True]))
    assert reduced is not None
    assert (reduced.peak, reduced.rigid_body_movement, reduced.net) == (2.0, 0.0, 2.0)
    settled = net_displacement(history, np.array([False, True, False, True]))
    assert settled is not None and settled.rigid_body_movement == 1.0
    assert net_displacement(history, np.zeros(4, dtype=bool)) is None


def test_midspan_load_factors_are_the_summary_ones_on_every_span() -> None:
    """:func:`midspan_load_factors` is the summary's DLF without the rest of the summary, on
    each span of a three-span beam (the calibration reads the middle one)."""
    from railbridge.model.integration import GeneralizedAlpha
    from railbridge.presets import load_train
    from railbridge.verification.structures import crossing

    structure = beam_structure((3.5, 3.5, 3.5), elements=6, flexural_rigidity=EI)
    train = load_train("uppal1990-test-train-2")
    run = crossing(structure, train, 20.0, 1e-3, GeneralizedAlpha.from_spectral_radius(0.8))
    summary = summarise(run)
    for span in range(3):
        assert midspan_load_factors(run, span) == summary.spans[span].dlf


def test_the_net_ddf_of_a_static_crossing_is_one() -> None:
    """A crossing that is static at every instant is its own crawl limit: its net DDF at the
    middle span's midspan of a three-span beam is 1 on the chord that carries the load, and
    NaN on the single beam's empty chord 2. The quasi-static history interpolates the
    influence line tabulated every 1 cm (about 1e-6 of the peak, above) and the net is a
    difference of two such values, so the ratio is held to 1e-4 (it is 8e-6 off here)."""
    from railbridge.studies.calibrate import net_ddf

    structure = beam_structure((3.5, 3.5, 3.5), elements=6, flexural_rigidity=EI, single_beam=True)
    train = moving_forces([P, P], [2.0], G)
    system = couple(build_structure(structure), vehicle_blocks(train, G))
    chords, wheels = system.structure, system.wheels
    time = np.arange(-100, 1351) * 0.01
    u = np.zeros((time.size, system.size))
    for k, t in enumerate(time):
        load = chords.load_vector(wheels.positions(t, 1.0), wheels.rail, wheels.static_load)
        u[k, : chords.size] = static_displacement(chords, load)
    run = Crossing(system, 1.0, 0.01, Histories(time, u, np.zeros_like(u), np.zeros_like(u)))
    first, second = net_ddf(run, 5.25)
    assert first == pytest.approx(1.0, abs=1e-4)
    assert np.isnan(second)


def test_a_circuit_reads_the_triangle_weighted_mean_of_a_wheel_force(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A shear-load circuit at midspan reads each wheel's force averaged over its triangular
    influence zone with the weight ``h²`` (the amplitude of the best-fitting triangle). For a
    force that varies along the span as ``P_i (1 + ε_i cos(2π (x - x_m) / λ))`` that
    amplitude is, in closed form, ``P_i (1 + ε_i C)`` with ``C = 6 (κ - sin κ) / κ³``,
    ``κ = 2π w / λ`` and ``w`` the zone's half-width (``∫₀¹ (1-u)² cos κu du =
    2 (κ - sin κ) / κ³`` over ``∫₀¹ (1-u)² du = 1/3``). With a 10 cm zone sampled every
    millimetre the sum is the integral to about 1e-5, and the force's 3.3 Hz is far below
    the 60 Hz filter's cutoff (its gain there is 1 to 1e-9, its start-up transient far from
    midspan), so the DLF is held to 1e-4. The quarter-span DLF of
    :func:`midspan_load_factors` is the crest, ``1 + ε``."""
    run = two_forces_static(3.0, 1e-3)
    wavelength, half_width = 0.3, 0.1
    wheels = run.system.wheels
    # per wheel (rails 1, 2, 1, 2): the second axle is the larger on rail 1, the first on 2
    amplitude = np.array([0.2, 0.5, 0.35, 0.1])
    midspan = 0.5 * LENGTH

    def force(self: Crossing) -> np.ndarray:
        positions = self.system.wheels.positions(self.time, self.speed)
        shape = np.cos(2.0 * np.pi * (positions - midspan) / wavelength)
        return self.system.wheels.static_load * (1.0 + amplitude * shape)

    monkeypatch.setattr(Crossing, "contact_force", force)
    kappa = 2.0 * np.pi * half_width / wavelength
    mean = 6.0 * (kappa - np.sin(kappa)) / kappa**3
    assert list(wheels.rail) == [1, 2, 1, 2]
    read = circuit_load_factors(run, 0, half_width)
    assert read == pytest.approx((1.0 + 0.35 * mean, 1.0 + 0.5 * mean), abs=1e-4)
    assert midspan_load_factors(run, 0) == pytest.approx((1.35, 1.5), abs=1e-4)
    # A zone shorter than a step's travel reads each wheel at the instant nearest midspan
    # (at most half a millimetre off it: cos(2π 0.5 mm / λ) = 1 - 5e-5).
    assert circuit_load_factors(run, 0, 1e-6) == pytest.approx((1.35, 1.5), abs=1e-4)


def test_a_circuit_dlf_is_the_ratio_of_the_largest_loads_not_the_largest_ratio(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Table 5.7A's DLF is ``L_d / L_crawl`` of Table 5.7's maximum loads: the largest wheel
    load at speed over the largest at crawl, the static load of the heaviest wheel. With a
    heavy wheel raised by 10 % and a wheel of a quarter of its load raised by 50 %, that is
    1.10, where the largest of the wheels' own ratios would be 1.50 (the light wheel's
    1.5 P/4 is below the heavy one's 1.1 P). The forces are constant along the span, so a
    circuit reads them exactly (to rounding: 1e-12)."""
    run = two_forces_static(3.0, 1e-3, loads=(P, P / 4))
    wheels = run.system.wheels
    # per wheel (rails 1, 2, 1, 2): the heavy axle first, raised by 10 %, the light by 50 %
    raised = np.array([1.1, 1.1, 1.5, 1.5])
    assert wheels.static_load[0] == pytest.approx(4.0 * wheels.static_load[2])

    def force(self: Crossing) -> np.ndarray:
        return np.broadcast_to(self.system.wheels.static_load * raised, (self.time.size, 4))

    monkeypatch.setattr(Crossing, "contact_force", force)
    assert circuit_load_factors(run, 0, 0.1) == pytest.approx((1.1, 1.1), abs=1e-12)
    # with the light wheel above the heavy one's load, it decides: 4.8 (P/4) / P = 1.2
    raised[2:] = 4.8
    assert circuit_load_factors(run, 0, 0.1) == pytest.approx((1.2, 1.2), abs=1e-12)


def test_a_circuit_zone_must_be_a_positive_length() -> None:
    """The zone's half-width is checked, with the field named."""
    from railbridge.errors import InputError

    with pytest.raises(InputError, match="half_width"):
        circuit_load_factors(two_forces_static(3.0, 1e-2), 0, 0.0)
