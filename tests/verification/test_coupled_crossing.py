"""The coupled structure–train solver (v2) against independent references.

* a moving force on a simply supported beam against Frýba's modal series
  (railbridge.verification.references, which shares no code with the solver);
* a sprung mass against the modal DOP853 solution of the same reference module;
* the generalized-α rule's spectral radius and order of accuracy against their definitions;
* mesh convergence of a freight train on a 14 ft open-deck span (issue: the lumped model
  gave 6.6 / 37.7 / 1,717 g at 10 / 20 / 40 segments).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from railbridge.assembly.coupled import couple
from railbridge.assembly.structure import build_structure
from railbridge.assembly.vehicles import vehicle_blocks
from railbridge.model.loads import moving_forces, sprung_mass
from railbridge.model.structure import RIGID, Chord, StringerLine, Structure
from railbridge.model.train import Train
from railbridge.model.vehicle import Vehicle
from railbridge.results.crossing import Crossing, lowpass
from railbridge.solve.coupled_loop import integrate
from railbridge.solve.generalized_alpha import GeneralizedAlpha
from railbridge.verification.references import moving_force_midspan, sprung_mass_modal

LENGTH = 20.0  # m
EI = 2.0e9  # N m^2
MASS = 8000.0  # kg/m
G = 9.81


def beam(elements: int, damping_ratio: float = 0.0, length: float = LENGTH) -> Structure:
    chord = Chord((StringerLine((EI,), ()),), (MASS,))
    return Structure(
        "beam", (length,), (RIGID, RIGID), (chord, chord), 1.0, (0.0, 0.0),
        elements_per_span=(elements,), damping_ratio=damping_ratio,
    )  # fmt: skip


def crossing(structure: Structure, train: Train, speed: float, dt: float, rule: GeneralizedAlpha,
             contact: float | None = None, extra: float = 0.0) -> Crossing:  # fmt: skip
    system = couple(build_structure(structure), vehicle_blocks(train, G), contact)
    steps = round((structure.length + train.length + extra) / speed / dt)
    return Crossing(system, speed, dt, integrate(system, speed, dt, steps, rule))


def test_moving_force_matches_frybas_series() -> None:
    # Speed parameter α = V / (2 f₁ L) = 0.5: a strong dynamic effect. Frýba (1999, Ch. 1)
    # modal series with 60 modes is exact to ~1e-6 of the peak. 16 consistent Hermite
    # elements and Δt = T₁/400 (generalized-α, ρ∞ = 1: no numerical damping) reproduce the
    # midspan history to 2e-3 of its peak, the size of the O(Δt²) phase error of the rule
    # over one crossing (measured 4e-4; the bound leaves room for a platform's round-off).
    force = 100e3
    omega1 = (math.pi / LENGTH) ** 2 * math.sqrt(EI / MASS)
    speed = 0.5 * 2 * (omega1 / (2 * math.pi)) * LENGTH
    dt = (2 * math.pi / omega1) / 400
    train = moving_forces([force], [], G)
    result = crossing(beam(16), train, speed, dt, GeneralizedAlpha.from_spectral_radius(1.0))
    ours = result.section(LENGTH / 2)
    reference = moving_force_midspan(force, speed, LENGTH, EI, MASS, 0.0, result.time)
    peak = np.max(np.abs(reference))
    assert np.max(np.abs(ours - reference)) < 2e-3 * peak
    # the contact force of a moving force is the force itself (prescribed)
    on = (result.system.wheels.positions(result.time, speed) >= 0)[:, 0]
    np.testing.assert_allclose(result.contact_force()[on, 0], force / 2, rtol=1e-12)


def test_sprung_mass_matches_the_modal_solution() -> None:
    # A 20 t mass on a 5 MN/m spring (f = 2.5 Hz) crossing at 30 m/s; the reference
    # (DOP853 on 20 modes, rtol 1e-10) has a rigid contact, so the contact spring is made
    # 1e11 N/m (static compression 1e-5 of the spring's). Tolerance 1e-2 of the peak: the
    # remaining difference is the rule's O(Δt²) phase error at Δt = 1 ms (measured 2e-3).
    mass, k = 20e3, 5e6
    speed = 30.0
    train = sprung_mass(mass, k)
    result = crossing(
        beam(16), train, speed, 1e-3, GeneralizedAlpha.from_spectral_radius(1.0), contact=1e11
    )
    inside = result.time <= LENGTH / speed
    times = result.time[inside]
    midspan, body = sprung_mass_modal(mass, k, 0.0, speed, LENGTH, EI, MASS, 0.0, G, times)
    ours_mid = result.section(LENGTH / 2)[inside]
    ours_body = result.dof("vehicle1/bounce")[inside]
    assert np.max(np.abs(ours_mid - midspan)) < 1e-2 * np.max(np.abs(midspan))
    assert np.max(np.abs(ours_body - body)) < 1e-2 * np.max(np.abs(body))


def _single_dof_amplification(rule: GeneralizedAlpha, omega_dt: float) -> float:
    # Spectral radius of the rule's amplification matrix for z'' + ω² z = 0 (Chung &
    # Hulbert 1993, Eq. 8), built by stepping the three unit initial states.
    am, af, beta, gamma = rule.alpha_m, rule.alpha_f, rule.beta, rule.gamma
    w2 = omega_dt**2  # Δt = 1
    columns = []
    for start in np.eye(3):
        u, v, a = start
        # (1-am) a1 + am a + (1-af) w2 u1 + af w2 u = 0 with Newmark's u1, v1
        lhs = (1 - am) + (1 - af) * w2 * beta
        rhs = -am * a - af * w2 * u - (1 - af) * w2 * (u + v + (0.5 - beta) * a)
        a1 = rhs / lhs
        u1 = u + v + (0.5 - beta) * a + beta * a1
        v1 = v + (1 - gamma) * a + gamma * a1
        columns.append([u1, v1, a1])
    return float(np.max(np.abs(np.linalg.eigvals(np.array(columns).T))))


@pytest.mark.parametrize("rho", [0.0, 0.5, 0.8, 1.0])
def test_generalized_alpha_spectral_radius(rho: float) -> None:
    # By construction (Chung & Hulbert 1993, Eq. 25) the amplification tends to ρ∞ as
    # ωΔt -> ∞, slowly (measured: 2e-3 above it at ωΔt = 1e4, 1e-4 at 1e6): at 1e6 within 2e-4.
    rule = GeneralizedAlpha.from_spectral_radius(rho)
    assert _single_dof_amplification(rule, 1e6) == pytest.approx(rho, abs=2e-4)
    assert rule.spectral_radius == pytest.approx(rho, abs=1e-12)


def test_hht_and_newmark_are_members_of_the_family() -> None:
    # HHT with α has ρ∞ = (1-α)/(1+α) (Hilber et al. 1977); Newmark's average acceleration
    # conserves the amplitude (ρ = 1) at any ωΔt.
    alpha = 0.2
    assert _single_dof_amplification(GeneralizedAlpha.hht(alpha), 1e6) == pytest.approx(
        (1 - alpha) / (1 + alpha), abs=2e-4
    )
    assert _single_dof_amplification(GeneralizedAlpha.newmark(), 7.0) == pytest.approx(
        1.0, abs=1e-12
    )


def freight_car() -> Vehicle:
    # A loaded 286,000 lb four-axle car (axle load 71.5 kip; truck wheelbase 5 ft 8 in;
    # truck centres 40 ft 4 in; AAR limits). The body and suspension values are assumed,
    # typical of a three-piece truck's spring nest (a few MN/m per wheel).
    kip, foot = 4448.2216, 0.3048
    wheel_load = 71.5 * kip / 2
    unsprung = 1200.0 / 2  # half a wheelset (kg)
    sprung = wheel_load / 9.80665 - unsprung
    return Vehicle.four_axle(
        name="286k loaded (assumed suspension)",
        body_mass=8 * sprung,
        pitch_inertia=8 * sprung * (20 * foot) ** 2 / 3,
        roll_inertia=8 * sprung * 1.0**2,
        truck_half_spacing=20.17 * foot,
        axle_half_spacing=2.83 * foot,
        contact_half_gauge=0.7175,
        wheel_stiffness=2.0e6,
        sprung_mass_per_wheel=sprung,
        unsprung_mass_per_wheel=unsprung,
    )


def open_deck_14ft(elements: int) -> Structure:
    # 14 ft open-deck span, four 8 x 16 in stringers per chord, E = 1.65e6 psi (the thesis's
    # E of S2, Table 3.2); chord mass: stringers (35 lb/ft^3) plus ties and rails, assumed.
    inch = 0.0254
    ei = 1.65e6 * 6894.757 * 4 * 8 * 16**3 / 12 * inch**4
    mass = 4 * 8 * 16 * inch**2 * 560.0 + 300.0
    chord = Chord((StringerLine((ei,), ()),), (mass,))
    return Structure(
        "14 ft open deck", (14 * 0.3048,), (RIGID, RIGID), (chord, chord), 1.524, (0.0, 1.524),
        elements_per_span=(elements,), damping_ratio=0.02,
    )  # fmt: skip


def test_freight_train_converges_under_mesh_refinement() -> None:
    # The case (loaded 286k cars, 14 ft open deck, 45 mph) with two cars for test time.
    # Generalized-α ρ∞ = 0.8, Δt = 0.5 ms. From 10 to 40 elements the peak midspan deflection
    # and peak midspan-filtered contact force change by < 1 % and the 60 Hz-filtered midspan
    # acceleration by < 5 % (the acceptance bounds of the issue); the lumped model diverged.
    train = Train("two 286k cars", (freight_car(), freight_car()), (1.5,))
    speed = 45 * 0.44704
    rule = GeneralizedAlpha.from_spectral_radius(0.8)
    dt = 5e-4
    results = {}
    for elements in (10, 40):
        result = crossing(open_deck_14ft(elements), train, speed, dt, rule)
        mid = 14 * 0.3048 / 2
        deflection = float(np.max(result.section(mid)))
        acceleration = lowpass(result.section(mid, kind="acceleration"), dt)
        positions = result.system.wheels.positions(result.time, speed)
        near = np.abs(positions - mid) < 0.25 * 14 * 0.3048
        force = lowpass(result.contact_force(), dt)
        results[elements] = (
            deflection,
            float(np.max(np.where(near, force, 0.0))),
            float(np.max(np.abs(acceleration))),
        )
    coarse, fine = results[10], results[40]
    assert fine[0] == pytest.approx(coarse[0], rel=1e-2)
    assert fine[1] == pytest.approx(coarse[1], rel=1e-2)
    assert fine[2] == pytest.approx(coarse[2], rel=5e-2)
