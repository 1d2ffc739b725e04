"""Verification of the vehicles of today's railroads and of the contact that can separate.

Each case runs a piece of :mod:`railbridge.model.rolling_stock`, :mod:`railbridge.assembly.laws`
or the nonlinear crossing solvers on a problem with an independent answer:

* natural frequencies of vehicles on rigid track against closed forms, in limits where the
  degrees of freedom decouple (a stiff suspension holds what is under it, a heavy body holds
  what is on it), and the symmetry of a body-bounce mode;
* the static state on rigid track: each wheel's share of the weight, a car standing still
  (its wheels keep their loads, its body does not move), Hertz's static compression
  ``δ₀ = G P^{2/3}`` (Johnson, *Contact Mechanics*, 1985, Ch. 4) and its linearisation;
* a wheel dropping off a step lands when free flight says, the error falling with ``Δt``;
* a mass on a spring with Coulomb friction (the wedge law) loses ``4F/k`` of amplitude per
  cycle (Den Hartog, *Mechanical Vibrations*, 4th ed., 1956, on Coulomb damping);
* the energy a wedge dissipates per cycle of a harmonic stroke is the area of its stick–slip
  loop, a parallelogram (constant control) or a quadrilateral (variable control);
* the compiled and the reference nonlinear solvers agree on a three-piece-truck car whose
  wheels leave the rail at a joint.

``docs/verification.md`` lists every case with its reference and why its tolerance is what
it is.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from railbridge.assembly.coupled import hertz_coefficient, linearised_hertz_stiffness
from railbridge.assembly.laws import HERTZ, ElementLaws, contact, wedge, wedge_history
from railbridge.assembly.vehicles import VehicleBlock, vehicle_blocks, vehicle_frequencies
from railbridge.model.crossing import ContactLaw, CrossingScenario
from railbridge.model.integration import GeneralizedAlpha
from railbridge.model.rolling_stock import (
    FREIGHT_WHEEL_RADIUS,
    Bogie,
    CarOnTrucks,
    FrictionWedges,
    MovingOscillator,
    Suspension,
    ThreePieceTruck,
)
from railbridge.model.structure import Structure
from railbridge.model.train import RollingStock, Train
from railbridge.profiles.defects import dipped_joint, step
from railbridge.profiles.irregularity import Irregularity
from railbridge.results.crossing import Crossing
from railbridge.solve.coupled_loop import AlphaStep
from railbridge.solve.coupled_nonlinear import (
    directions,
    element_forces,
    irregularity_of,
    static_state,
    system_without_wedges,
)
from railbridge.solve.crossing import SOLVERS, coupled_system, simulate_crossing
from railbridge.solve.excitation import tabulate
from railbridge.verification.cases import CaseResult
from railbridge.verification.structures import beam_structure, open_deck_14ft

Array = NDArray[np.float64]

GROUP = "vehicles"
G = 9.80665
#: How much stiffer (or heavier) the part that is held is made than the part that moves, in
#: the decoupled frequency cases. A spring ``k`` in series with the held part's ``ρ k`` is
#: ``k / (1 + 1/ρ)``, so the frequency of the moving part lies about ``1/(4ρ)`` (2.5e-7)
#: below its closed form (a roll mode, whose held stiffness is a smaller multiple, up to
#: ``0.45/ρ``); a larger ``ρ`` would trade this for round-off in the eigensolver, whose
#: eigenvalues then span ``ρ`` (1e8 gives 7e-7 of round-off on the three-piece car's roll).
RATIO = 1e6
#: Tolerance of the decoupled frequencies: twice the largest error the ratio implies.
FREQUENCY_TOLERANCE = 1e-6

#: The bogie car's secondary spring per side (N/m), and its other numbers (a passenger coach,
#: assumed).
SECONDARY = 3.0e5
BOGIE_CAR = {"body_mass": 4.0e4, "pitch": 2.0e6, "roll": 6.0e4, "centre": 9.5}
BOGIE = {"axle": 1.25, "frame": 2.6e3, "pitch": 1.5e3, "roll": 1.8e3, "wheelset": 1.8e3}
PRIMARY = 1.2e6
SECONDARY_HALF_SPACING = 1.0
#: The three-piece car: a loaded 286k freight car (body with its load, assumed inertias),
#: trucks of 5 ft 8 in wheelbase at 40 ft 4 in centres, 2.5 MN/m spring nest per side.
THREE_PIECE_CAR = {"body_mass": 1.15e5, "pitch": 1.8e6, "roll": 1.0e5, "centre": 6.15}
THREE_PIECE = {"axle": 0.864, "side_frame": 450.0, "pitch": 110.0, "bolster": 600.0}
WHEELSET = 1.4e3
NEST = 2.5e6
ADAPTER = 1.0e8
NEST_HALF_SPACING = 0.99
#: The wedges of a side: μ = 0.4 on 37.5° faces, 0.3 MN/m of the nest under them.
WEDGES = FrictionWedges(0.4, math.radians(37.5), 3.0e5, "variable")


def bogie_car(primary: float = PRIMARY, body_scale: float = 1.0) -> CarOnTrucks:
    """A car body on two bogies (assumed passenger-coach numbers); ``primary`` the primary
    spring of a wheel (N/m), ``body_scale`` multiplies the body's mass and inertias."""
    truck = Bogie(
        axle_offsets=(BOGIE["axle"], -BOGIE["axle"]),
        frame_mass=BOGIE["frame"],
        frame_pitch_inertia=BOGIE["pitch"],
        frame_roll_inertia=BOGIE["roll"],
        wheelset_mass=BOGIE["wheelset"],
        primary=Suspension(primary),
        secondary=Suspension(SECONDARY),
        secondary_half_spacing=SECONDARY_HALF_SPACING,
    )
    centre = BOGIE_CAR["centre"]
    return CarOnTrucks(
        "bogie car",
        BOGIE_CAR["body_mass"] * body_scale,
        BOGIE_CAR["pitch"] * body_scale,
        BOGIE_CAR["roll"] * body_scale,
        (centre, -centre),
        (truck, truck),
    )


def three_piece_car(
    adapter: float = ADAPTER, body_scale: float = 1.0, wedges: FrictionWedges | None = WEDGES
) -> CarOnTrucks:
    """A loaded freight car on two three-piece trucks; ``adapter`` the stiffness of a
    wheel's adapter (N/m), ``body_scale`` multiplies the body's mass and inertias."""
    truck = ThreePieceTruck(
        axle_offsets=(THREE_PIECE["axle"], -THREE_PIECE["axle"]),
        side_frame_mass=THREE_PIECE["side_frame"],
        side_frame_pitch_inertia=THREE_PIECE["pitch"],
        bolster_mass=THREE_PIECE["bolster"],
        wheelset_mass=WHEELSET,
        spring_nest=Suspension(NEST),
        wedges=wedges,
        adapter=Suspension(adapter),
        nest_half_spacing=NEST_HALF_SPACING,
    )
    centre = THREE_PIECE_CAR["centre"]
    return CarOnTrucks(
        "three-piece car",
        THREE_PIECE_CAR["body_mass"] * body_scale,
        THREE_PIECE_CAR["pitch"] * body_scale,
        THREE_PIECE_CAR["roll"] * body_scale,
        (centre, -centre),
        (truck, truck),
        kind="freight car",
    )


def block_of(vehicle: RollingStock) -> VehicleBlock:
    """The block of ``vehicle`` alone (:func:`railbridge.assembly.vehicles.vehicle_blocks`)."""
    return vehicle_blocks(Train(vehicle.name, (vehicle,), ()), G)[0]


def _hz(stiffness: float, mass: float) -> float:
    return math.sqrt(stiffness / mass) / (2.0 * math.pi)


def _worst(ours: Array, expected: Array) -> tuple[float, float]:
    """The entry of ``ours`` farthest from ``expected`` (relatively), and its reference."""
    errors = np.abs(ours - expected) / np.abs(expected)
    worst = int(np.argmax(errors))
    return float(ours[worst]), float(expected[worst])


def frequency_cases() -> list[CaseResult]:
    """Natural frequencies on rigid track (every wheel held) against closed forms."""
    cases = []
    sprung, stiffness = 2.0e4, 2.0e6
    oscillator = MovingOscillator("oscillator", sprung, 1.5e3, stiffness)
    cases.append(
        CaseResult(
            GROUP, "moving oscillator: bounce frequency", "sqrt(k/m)/2 pi",
            float(vehicle_frequencies(block_of(oscillator))[0]), _hz(stiffness, sprung), 1e-12,
        )
    )  # fmt: skip
    # Bogie car, primary springs RATIO times the secondary: the frames ride on the held
    # wheels, and the body sits on four secondary springs (two trucks, two sides).
    centre, d = BOGIE_CAR["centre"], SECONDARY_HALF_SPACING
    body = np.sort(
        [
            _hz(4 * SECONDARY, BOGIE_CAR["body_mass"]),
            _hz(4 * SECONDARY * centre**2, BOGIE_CAR["pitch"]),
            _hz(4 * SECONDARY * d**2, BOGIE_CAR["roll"]),
        ]
    )
    ours = vehicle_frequencies(block_of(bogie_car(primary=RATIO * SECONDARY)))[:3]
    cases.append(
        CaseResult(
            GROUP, "bogie car, stiff primary: body bounce, pitch, roll (worst)",
            "sqrt(4 k_s / M_b), sqrt(4 k_s l^2 / I_b), sqrt(4 k_s d_s^2 / J_b), over 2 pi",
            *_worst(ours, body), FREQUENCY_TOLERANCE,
        )
    )  # fmt: skip
    # Bogie car, body RATIO times heavier: each frame bounces on its four primary springs and
    # two secondary springs (to the held body), pitches on the primaries at ± the half axle
    # spacing a, rolls on the primaries at ± d_c and the secondaries at ± d_s.
    a, d_c = BOGIE["axle"], 0.75
    frames = np.sort(
        np.repeat(
            [
                _hz(4 * PRIMARY + 2 * SECONDARY, BOGIE["frame"]),
                _hz(4 * PRIMARY * a**2, BOGIE["pitch"]),
                _hz(4 * PRIMARY * d_c**2 + 2 * SECONDARY * d**2, BOGIE["roll"]),
            ],
            2,
        )
    )
    ours = vehicle_frequencies(block_of(bogie_car(body_scale=RATIO)))[3:]
    cases.append(
        CaseResult(
            GROUP, "bogie car, heavy body: frame bounce, pitch, roll (worst)",
            "sqrt((4 k_p + 2 k_s)/m_f), sqrt(4 k_p a^2/I_f), sqrt((4 k_p d_c^2 + 2 k_s d_s^2)/J_f)",
            *_worst(ours, frames), FREQUENCY_TOLERANCE,
        )
    )  # fmt: skip
    # Three-piece car, stiff adapters: the body (its bolsters with it) on four spring nests.
    centre, d = THREE_PIECE_CAR["centre"], NEST_HALF_SPACING
    mass = THREE_PIECE_CAR["body_mass"] + 2 * THREE_PIECE["bolster"]
    body = np.sort(
        [
            _hz(4 * NEST, mass),
            _hz(4 * NEST * centre**2, THREE_PIECE_CAR["pitch"]),
            _hz(4 * NEST * d**2, THREE_PIECE_CAR["roll"]),
        ]
    )
    ours = vehicle_frequencies(block_of(three_piece_car(adapter=RATIO * NEST)))[:3]
    cases.append(
        CaseResult(
            GROUP, "three-piece car, stiff adapters: body bounce, pitch, roll",
            "sqrt(4 k_n / (M_b + 2 m_bolster)), sqrt(4 k_n l^2 / I_b), sqrt(4 k_n d_n^2 / J_b)",
            *_worst(ours, body), FREQUENCY_TOLERANCE,
        )
    )  # fmt: skip
    # Three-piece car, heavy body: each side frame bounces on its two adapters and its nest,
    # pitches on the adapters at ± a (the nest acts at its centre).
    a = THREE_PIECE["axle"]
    frames = np.sort(
        np.repeat(
            [
                _hz(2 * ADAPTER + NEST, THREE_PIECE["side_frame"]),
                _hz(2 * ADAPTER * a**2, THREE_PIECE["pitch"]),
            ],
            4,
        )
    )
    ours = vehicle_frequencies(block_of(three_piece_car(body_scale=RATIO)))[3:]
    cases.append(
        CaseResult(
            GROUP, "three-piece car, heavy body: side-frame bounce, pitch (worst)",
            "sqrt((2 k_a + k_n) / m_sf), sqrt(2 k_a a^2 / I_sf), over 2 pi",
            *_worst(ours, frames), FREQUENCY_TOLERANCE,
        )
    )  # fmt: skip
    cases.append(
        CaseResult(
            GROUP, "bogie car: body-bounce mode symmetric",
            "symmetry: |l theta| + |d phi| + |z_f1 - z_f2| = 0 (pitch, roll, frame difference; "
            "relative to |z_b|)",
            bounce_mode_asymmetry(block_of(bogie_car())), 0.0, 1e-9, scale=1.0,
        )
    )  # fmt: skip
    return cases


def held_modes(block: VehicleBlock) -> tuple[Array, Array]:
    """The frequencies (Hz) and mass-normalised mode shapes (columns, over every degree of
    freedom, zero at the held wheels) of ``block`` on rigid track, as
    :func:`~railbridge.assembly.vehicles.vehicle_frequencies` poses the problem."""
    held = {row.contact_dof for row in block.wheels}
    free = np.array([i for i in range(block.size) if i not in held], dtype=int)
    values, vectors = scipy.linalg.eigh(
        block.stiffness[np.ix_(free, free)], block.mass[np.ix_(free, free)]
    )
    shapes = np.zeros((block.size, free.size))
    shapes[free] = vectors
    return np.sqrt(np.maximum(values, 0.0)) / (2.0 * math.pi), shapes


def bounce_mode_asymmetry(block: VehicleBlock) -> float:
    """How far the body-bounce mode of a symmetric two-truck car is from symmetric: the
    mode whose body bounce is largest, ``(|ℓ θ| + |d φ| + |z_f1 - z_f2|) / |z_b|``."""
    _, shapes = held_modes(block)
    index = {label.split("/", 1)[1]: i for i, label in enumerate(block.labels)}
    bounce = shapes[index["body/bounce"]]
    mode = shapes[:, int(np.argmax(np.abs(bounce) / np.linalg.norm(shapes, axis=0)))]
    centre, d = BOGIE_CAR["centre"], SECONDARY_HALF_SPACING
    asymmetry = (
        abs(centre * mode[index["body/pitch"]])
        + abs(d * mode[index["body/roll"]])
        + abs(mode[index["truck1/bounce"]] - mode[index["truck2/bounce"]])
    )
    return float(asymmetry / abs(mode[index["body/bounce"]]))


#: A stiff short span (2 m, EI = 1e12 N m²): under a freight wheel it deflects by about
#: 1e-10 m at most, a millionth of the wheel's Hertz compression, so the wheels are on rigid
#: track (and off it, to either side, on rigid ground).
def rigid_span() -> Structure:
    """A 2 m span stiff enough to be rigid track (see the comment above)."""
    return beam_structure((2.0,), elements=2, flexural_rigidity=1e12)


def standing(vehicle: RollingStock, steps: int = 50) -> Crossing:
    """``vehicle`` standing on rigid track: Hertz contact, 0.01 m/s (the least speed a
    scenario takes) for ``steps`` steps of 1 ms from rest, the fast solver."""
    scenario = CrossingScenario(
        rigid_span(), Train(vehicle.name, (vehicle,), ()), 0.01, time_step=1e-3, contact="hertz"
    )
    system = coupled_system(scenario)
    solve = SOLVERS["fast", system.nonlinear]
    histories = solve(system, scenario.speed, scenario.time_step, steps, scenario.integrator)
    return Crossing(system, scenario.speed, scenario.time_step, histories)


def static_cases() -> list[CaseResult]:
    """Static state on rigid track: wheel shares, and a car standing still."""
    cases = []
    for vehicle, nest in (
        (bogie_car(), SECONDARY),
        (three_piece_car(), NEST),
    ):
        share = vehicle.total_mass * G / vehicle.wheel_count
        loads = np.array([row.static_load for row in block_of(vehicle).wheels])
        cases.append(
            CaseResult(
                GROUP, f"{vehicle.name}: static wheel loads (worst)",
                "a symmetric car: every wheel carries M g / 8",
                *_worst(loads, np.full(loads.size, share)), 1e-12,
            )
        )  # fmt: skip
        crossing = standing(vehicle)
        force = crossing.contact_force()
        worst = np.unravel_index(np.argmax(np.abs(force - share)), force.shape)
        # The force errs by the contact stiffness (about 2e9 N/m) times what the Newton
        # iteration leaves (below 1e-10 m): 0.2 N, about 1e-6 of the wheel load.
        cases.append(
            CaseResult(
                GROUP, f"{vehicle.name} standing (Hertz): contact forces (worst)",
                "M g / 8 at every step", float(force[worst]), share, 1e-6,
            )
        )  # fmt: skip
        # Hertz's static compression from the histories: the law's δ₀ = G P^(2/3) at each
        # wheel's static load plus the wheel's motion z_w (its rail does not move: rigid track).
        wheels = crossing.system.wheels
        coefficient = hertz_coefficient(FREIGHT_WHEEL_RADIUS)
        compression = coefficient * wheels.static_load ** (2.0 / 3.0) + np.stack(
            [crossing.histories.displacement[:, dof] for dof in wheels.dof], axis=1
        )
        expected = coefficient * share ** (2.0 / 3.0)
        worst = np.unravel_index(np.argmax(np.abs(compression - expected)), compression.shape)
        # 1e-6: the Newton tolerance (1e-10 m) against a compression of 0.08 to 0.15 mm.
        cases.append(
            CaseResult(
                GROUP, f"{vehicle.name} standing: Hertz compression (worst)",
                "G (M g / 8)^(2/3) (Johnson 1985, Ch. 4; G of Jenkins et al. 1974)",
                float(compression[worst]), expected, 1e-6,
            )
        )  # fmt: skip
        bounce = crossing.dof("vehicle1/body/bounce")
        static = vehicle.body_mass * G / (4 * nest)
        # 1e-9 of the static deflection (about 0.1 m) is the Newton tolerance, 1e-10 m.
        cases.append(
            CaseResult(
                GROUP, f"{vehicle.name} standing: largest body bounce",
                "0 (relative to M_b g / 4 k, the body's static deflection on its springs)",
                float(np.max(np.abs(bounce))), 0.0, 1e-9, scale=static,
            )
        )  # fmt: skip
    cases.append(span_equilibrium_case())
    return cases


def span_equilibrium_case() -> CaseResult:
    """The three-piece car's static state on a flexible 16 m span under Hertz contact
    (:func:`railbridge.solve.coupled_nonlinear.static_state`, Newton's method): the wheel
    loads redistribute, but their sum is the car's weight. A rigid translation of the car
    strains no spring, so the vehicle's equations summed over it leave ``Σ (F_i - P_i) = 0``.
    """
    vehicle = three_piece_car()
    scenario = CrossingScenario(
        beam_structure((16.0,), elements=16, flexural_rigidity=2e9, mass_per_length=2e3),
        Train(vehicle.name, (vehicle,), ()), 1.0, time_step=1.0, contact="hertz",
    )  # fmt: skip
    system = coupled_system(scenario)
    # at t = 15 s the front axle is at 15 m, the rear one at 15 m - 14.03 m: all on the span
    table = tabulate(system, scenario.speed, scenario.time_step, 15, 1)
    z = static_state(system, table, 0)
    wheels = int(np.count_nonzero(system.wheels.dof >= 0))
    g = directions(system, table.index[0], table.weight[0])[:, :wheels]
    r, _ = irregularity_of(system, table, 0)
    free = system_without_wedges(system)
    compression = g.T @ z - r[:wheels]
    state = element_forces(free, compression, np.zeros(wheels), 0.0, np.zeros(0))
    force = state.force + system.wheels.static_load
    # 1e-8: Newton's last correction (below 1e-10 m) through 1.5e9 N/m per wheel is 0.15 N
    # a wheel, 1e-6 of the weight at worst; quadratic convergence leaves far less.
    return CaseResult(
        GROUP, "three-piece car, static on a flexible span: sum of wheel loads",
        "the car's weight M g (translational equilibrium)",
        float(np.sum(force)), vehicle.total_mass * G, 1e-8,
    )  # fmt: skip


def hertz_cases() -> list[CaseResult]:
    """Hertz's law at a freight car's static wheel load: the static compression, the force
    at twice it, and the linearised stiffness (Johnson 1985, Ch. 4: ``P ∝ δ^{3/2}``)."""
    load = three_piece_car().total_mass * G / 8
    coefficient = hertz_coefficient(FREIGHT_WHEEL_RADIUS)
    static = coefficient * load ** (2.0 / 3.0)

    def force(delta: float) -> float:
        # the law's compression is measured from the static state: δ = 0 at δ₀
        return float(contact(HERTZ, 0.0, 0.0, coefficient, load, delta - static, 0.0)[0])

    slope = float(contact(HERTZ, 0.0, 0.0, coefficient, load, 0.0, 0.0)[1])
    h = 1e-4 * static
    return [
        CaseResult(
            GROUP, "Hertz: force at the static compression G P^(2/3)", "P = (delta_0 / G)^(3/2)",
            force(static), load, 1e-12,
        ),
        CaseResult(
            GROUP, "Hertz: force at twice the static compression", "2^(3/2) P",
            force(2 * static), 2**1.5 * load, 1e-12,
        ),
        CaseResult(
            GROUP, "Hertz: no force at zero compression", "0 (relative to P)",
            force(0.0), 0.0, 1e-12, scale=load,
        ),
        CaseResult(
            GROUP, "Hertz: the law's slope at P", "3/2 P^(1/3) / G",
            slope, 1.5 * load ** (1.0 / 3.0) / coefficient, 1e-12,
        ),
        CaseResult(
            GROUP, "Hertz: linearised contact stiffness of the linear law",
            "central difference of the law, step 1e-4 delta_0 (error (h/delta_0)^2/24)",
            float(linearised_hertz_stiffness(np.array([load]))[0]),
            (force(static + h) - force(static - h)) / (2 * h), 1e-8,
        ),
    ]  # fmt: skip


def _laws(
    control_force: float, control_stiffness: float, ratios: tuple[float, float], stick: float
) -> ElementLaws:
    """The laws of one wedge element and no wheels (:func:`~railbridge.assembly.laws.evaluate`,
    :func:`~railbridge.assembly.laws.wedge_history`)."""
    none = np.zeros(0)
    one = np.ones(1)
    return ElementLaws(
        HERTZ, none, none, none, none, control_force * one, control_stiffness * one,
        ratios[0] * one, ratios[1] * one, stick * one,
    )  # fmt: skip


def wedge_loop_area(
    amplitude: float, control_force: float, control_stiffness: float, stick: float
) -> float:
    """The stick–slip loop of :data:`WEDGES` under ``s = X sin ωt`` as a closed form.

    The slider holds ``-e F_w(s) ≤ F ≤ c F_w(s)`` with ``F_w = F_w0 + k_w s``. Sliding in
    compression up to ``s = X`` (``F_top = c F_w(X)``), it sticks on reversal, ``F = F_top -
    k_s (X - s)``, until the extension limit at ``s_a = (k_s X - F_top - e F_w0)/(k_s + e
    k_w)``, slides to ``-X`` (``F_bot = -e F_w(-X)``), sticks, ``F = F_bot + k_s (s + X)``,
    until the compression limit at ``s_b = (c F_w0 - F_bot - k_s X)/(k_s - c k_w)``. All four
    sides are straight, so ``∮ F ds`` is the shoelace area of the quadrilateral; for constant
    control (``k_w = 0``) it is the parallelogram ``(F_c + F_e)(2X - (F_c + F_e)/k_s)``.
    """
    c, e = WEDGES.compression_ratio, WEDGES.extension_ratio
    x, k_w, f_0 = amplitude, control_stiffness, control_force
    top = c * (f_0 + k_w * x)
    bottom = -e * (f_0 - k_w * x)
    s_a = (stick * x - top - e * f_0) / (stick + e * k_w)
    s_b = (c * f_0 - bottom - stick * x) / (stick - c * k_w)
    points = np.array(
        [(-x, bottom), (s_b, c * (f_0 + k_w * s_b)), (x, top), (s_a, -e * (f_0 + k_w * s_a))]
    )
    s, f = points[:, 0], points[:, 1]
    return float(0.5 * abs(np.dot(s, np.roll(f, -1)) - np.dot(f, np.roll(s, -1))))


def wedge_cases(samples: int = 20000) -> list[CaseResult]:
    """The energy a wedge dissipates in a cycle of ``s = X sin ωt`` (the law replayed by
    :func:`~railbridge.assembly.laws.wedge_history`, ``samples`` per cycle) against the area
    of its loop (:func:`wedge_loop_area`)."""
    cases = []
    amplitude, control_force, stick = 0.01, 3.0e4, 20.0 * NEST
    phase = np.linspace(0.0, 4.0 * math.pi, 2 * samples + 1)
    stroke = amplitude * np.sin(phase)
    for label, control_stiffness in (
        ("constant", 0.0),
        ("variable", WEDGES.spring_stiffness),
    ):
        laws = _laws(
            control_force,
            control_stiffness,
            (WEDGES.compression_ratio, WEDGES.extension_ratio),
            stick,
        )
        force = wedge_history(laws, np.ascontiguousarray(stroke[:, None]))[:, 0]
        # the second cycle (the first starts without friction); trapezoidal ∮ F ds, whose
        # chords cut the loop's corners by about k_s Δs² (Δs = 2πX/samples): 1e-6 of it
        s, f = stroke[samples:], force[samples:]
        dissipated = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(s)))
        cases.append(
            CaseResult(
                GROUP, f"wedge, {label} control: energy dissipated per cycle (J)",
                "area of the stick-slip loop: (F_c + F_e)(2X - (F_c + F_e)/k_s)"
                if control_stiffness == 0.0
                else "area of the stick-slip quadrilateral (shoelace)",
                dissipated,
                wedge_loop_area(amplitude, control_force, control_stiffness, stick),
                1e-5,
            )
        )  # fmt: skip
    return cases


def friction_oscillator(
    amplitude: float,
    friction: float,
    stiffness: float,
    mass: float,
    stick: float,
    steps_per_period: int,
    periods: int,
    rule: GeneralizedAlpha,
) -> Array:
    """The displacement history of ``m ẍ + k x + F = 0`` released from rest at ``x =
    amplitude``, ``F`` the wedge law (:func:`~railbridge.assembly.laws.wedge`) at constant
    control with equal limits ``±friction`` and stick stiffness ``stick``, stepped by
    ``rule`` as the crossing solvers step (:class:`~railbridge.solve.coupled_loop.AlphaStep`),
    each step solved by Newton's method (the law is piecewise linear: it ends in a few
    iterations)."""
    dt = 2.0 * math.pi * math.sqrt(mass / stiffness) / steps_per_period
    alpha = AlphaStep(rule, dt)
    cm, _, ck = alpha.coefficients
    zero = np.zeros(1)

    def law(x: float, slip: float) -> tuple[float, float, float]:
        return wedge(x, slip, friction, 0.0, 1.0, 1.0, stick)  # type: ignore[no-any-return]

    u, v = np.array([amplitude]), np.zeros(1)
    slip = amplitude  # no friction at the start, as in the solvers
    a = np.array([-stiffness * amplitude / mass])
    history = [amplitude]
    for _ in range(steps_per_period * periods):
        internal = np.array([stiffness * u[0] + law(u[0], slip)[0]])
        rhs = float(alpha.rhs(lambda y: mass * y, lambda y: 0.0 * y, (u, v, a), (zero, zero),
                              internal)[0])  # fmt: skip
        x = u[0]
        for _ in range(20):
            force, slope, _ = law(x, slip)
            residual = (cm * mass + ck * stiffness) * x + ck * force - rhs
            x -= residual / (cm * mass + ck * (stiffness + slope))
            if abs(residual) <= 1e-13 * stiffness * amplitude:
                break
        slip = law(x, slip)[2]
        new = np.array([x])
        v, a = alpha.update(new, (u, v, a))
        u = new
        history.append(x)
    return np.asarray(history, dtype=float)


def _peaks(history: Array) -> Array:
    """The local maxima of ``history``, each refined by the parabola through it and its two
    neighbours."""
    inner = np.flatnonzero((history[1:-1] > history[:-2]) & (history[1:-1] >= history[2:])) + 1
    left, mid, right = history[inner - 1], history[inner], history[inner + 1]
    curvature = left - 2.0 * mid + right
    return np.asarray(mid - 0.125 * (right - left) ** 2 / curvature, dtype=float)


def friction_cases() -> list[CaseResult]:
    """A mass on a spring with Coulomb friction loses ``4F/k`` of amplitude per cycle (Den
    Hartog 1956): each half cycle is a free vibration about ``±F/k``."""
    mass, stiffness = 1000.0, 1000.0 * (2.0 * math.pi) ** 2  # 1 Hz
    amplitude, friction = 0.01, 0.01 * stiffness * 0.01  # F/k = 1 % of the amplitude
    # Tolerance 1e-5: the stick spring (k_s = 1e4 k) adds back about (k/k_s)(F/kA) = 1e-6 of
    # the decrement per cycle (the stick phase at each reversal stores 2F²/k_s, returned to
    # the motion), and the step T/2000 errs by about 3e-6 (4e-5 at T/500: second order).
    ratio = 1e4
    cycles = 5
    history = friction_oscillator(
        amplitude, friction, stiffness, mass, ratio * stiffness, 2000, cycles + 1,
        GeneralizedAlpha.from_spectral_radius(0.8),
    )  # fmt: skip
    peaks = np.concatenate([[amplitude], _peaks(history)])[: cycles + 1]
    decrement = float((peaks[0] - peaks[cycles]) / cycles)
    return [
        CaseResult(
            GROUP, f"friction oscillator: amplitude lost per cycle ({cycles} cycles)",
            "4 F / k (Den Hartog 1956)", decrement, 4.0 * friction / stiffness, 1e-5,
        )
    ]  # fmt: skip


#: The wheel-drop case: a moving mass (one wheelset of 1 t, no spring) at 20 m/s onto a
#: downward step of 20 mm whose half-cosine ramp is 10 mm long, 1 m past a rigid span.
DROP = {"mass": 1000.0, "speed": 20.0, "height": 0.02, "ramp": 0.01, "start": 3.0}


def drop_crossing(time_step: float, law: ContactLaw = "hertz") -> Crossing:
    """The wheel-drop run (:data:`DROP`) at ``time_step`` under contact ``law``: the wheels
    roll off the rigid span onto rigid ground and meet the ramp at ``x = start``."""
    mass = MovingOscillator("moving mass", 0.0, DROP["mass"], 0.0)
    start, ramp = DROP["start"], DROP["ramp"]
    flight = math.sqrt(2.0 * DROP["height"] / G)
    scenario = CrossingScenario(
        rigid_span(), Train(mass.name, (mass,), ()), DROP["speed"], time_step=time_step,
        contact=law, contact_stiffness=None if law == "hertz" else 1e9,
        run_out=start + DROP["speed"] * flight + 0.1,
        irregularity=Irregularity(track=step(start + 0.5 * ramp, DROP["height"], ramp, 50.0)),
    )  # fmt: skip
    return simulate_crossing(scenario)


def landing_time(crossing: Crossing, static_compression: float) -> float:
    """When wheel 0 lands after its first flight (:meth:`~Crossing.separations`): the flight's
    last step and the next one bracket it; within the step it is where the gap
    ``δ₀ + z_w - r`` (rigid ground: no rail deflection) crosses zero, linearly."""
    flight = next(s for s in crossing.separations() if s.wheel == 0)
    k = round(flight.end / crossing.time_step)
    label = crossing.system.dofs.labels[int(crossing.system.wheels.dof[0])]
    gap = static_compression + crossing.dof(label) - crossing.irregularity_seen()[:, 0]
    return float(crossing.time[k] - crossing.time_step * gap[k] / (gap[k + 1] - gap[k]))


def drop_cases(time_steps: tuple[float, ...] = (4e-4, 2e-4, 1e-4)) -> list[CaseResult]:
    """A wheel dropping off a step lands when free flight says.

    The ramp falls at up to ``r̈ = π² h V² / (2 b²)`` (4·10⁴ g): the wheel cannot follow, it
    unloads its static compression ``δ₀`` within ``√(2δ₀/r̈)`` (9 μs) of the ramp's start
    ``t_r`` and flies, ``z̈ = g``, over a rail that is down by ``h`` after ``b/V`` (0.5 ms,
    when the wheel has fallen 1 μm). It lands when ``z_w = h - δ₀``: at ``t_r + τ`` with
    ``½ g τ² = h - δ₀``, to within the 9 μs of unloading. The step rule sees the force drop
    only at the step instants: the simulated landing is late by half a step (measured 0.51,
    0.50 and 0.50 Δt at 0.4, 0.2 and 0.1 ms, with ρ∞ = 0.8 and 1 alike), an error of first
    order in ``Δt``.
    """
    cases = []
    load = 0.5 * DROP["mass"] * G
    ramp_start = DROP["start"] / DROP["speed"]
    laws: tuple[tuple[ContactLaw, float], ...] = (
        ("hertz", hertz_coefficient(FREIGHT_WHEEL_RADIUS) * load ** (2.0 / 3.0)),
        ("linear-unilateral", load / 1e9),
    )
    for law, static in laws:
        flight = math.sqrt(2.0 * (DROP["height"] - static) / G)
        steps = time_steps if law == "hertz" else time_steps[-1:]
        errors = []
        for dt in steps:
            ours = landing_time(drop_crossing(dt, law), static) - ramp_start
            errors.append(ours - flight)
            cases.append(
                CaseResult(
                    GROUP, f"wheel drop, {law}, dt = {dt * 1e3:g} ms: flight time (s)",
                    "free flight: 1/2 g t^2 = h - delta_0 (tolerance: one step + 9 us)",
                    ours, flight, (dt + 9e-6) / flight,
                )
            )  # fmt: skip
        if len(errors) > 1:
            order = math.log2(abs(errors[-2] / errors[-1]))
            cases.append(
                CaseResult(
                    GROUP, f"wheel drop, {law}: observed order of the landing error",
                    f"first order (step-resolved take-off and landing), dt {steps[-2] * 1e3:g}"
                    f" -> {steps[-1] * 1e3:g} ms",
                    order, 1.0, 0.1,
                )
            )  # fmt: skip
    return cases


#: The joint of the agreement case: a vee dip 3.5 mm deep and 0.6 m long at midspan, deep
#: enough at 20 m/s that some wheels leave the rail where it falls away (14 flights).
JOINT = {"depth": 3.5e-3, "length": 0.6}
#: Tolerances of the agreement case, relative to each quantity's peak (see
#: :func:`agreement_cases`): contact and wedge forces, displacements.
AGREEMENT_TOLERANCES = {"contact forces": 1e-6, "wedge forces": 1e-7, "displacements": 1e-7}


def agreement_crossing(solver: str, time_step: float = 5e-4) -> Crossing:
    """The three-piece car with Hertz contact at 20 m/s over the 14 ft open deck with a vee
    joint (:data:`JOINT`) at midspan, by ``solver``."""
    structure = open_deck_14ft(4)
    joint = dipped_joint(0.5 * structure.length, JOINT["depth"], JOINT["length"], shape="vee")
    scenario = CrossingScenario(
        structure, Train("car", (three_piece_car(),), ()), 20.0, time_step=time_step,
        contact="hertz", irregularity=Irregularity(track=joint),
    )  # fmt: skip
    return simulate_crossing(scenario, solver=solver)


def agreement_cases() -> list[CaseResult]:
    """The compiled and the reference nonlinear solvers on one crossing whose wheels fly.

    Both stop Newton's iteration at ``1e-12 m``
    (:data:`railbridge.solve.coupled_nonlinear.TOLERANCE`): the reference on its correction,
    the compiled loop on the residual of its equations condensed onto the elements, reusing
    its factor while the tangents change by less than a quarter (there it converges only
    linearly), so their last iterates can differ by about that. Through a contact stiffness
    of 1.5e9 N/m that is 1.5 mN per step; the differences add up over the 1,800 steps and
    each flight and landing amplifies them: measured 2.3e-7 of the peak contact force,
    1.6e-8 of the peak wedge force and 7.9e-9 of the peak displacement (at a stopping
    tolerance of 1e-10 m they were 9e-5, 5e-6 and 3e-6). The tolerances are four to thirteen
    times the measured differences.
    """
    fast, reference = agreement_crossing("fast"), agreement_crossing("reference")
    flights = len(reference.separations())
    cases = []
    for name, ours, expected in (
        ("contact forces", fast.contact_force(), reference.contact_force()),
        ("wedge forces", fast.wedge_forces(), reference.wedge_forces()),
        ("displacements", fast.histories.displacement, reference.histories.displacement),
    ):
        worst = np.unravel_index(np.argmax(np.abs(ours - expected)), ours.shape)
        cases.append(
            CaseResult(
                GROUP, f"fast vs reference, car over a joint: {name} (worst)",
                f"the reference solver ({flights} flights); error relative to the peak",
                float(ours[worst]), float(expected[worst]), AGREEMENT_TOLERANCES[name],
                scale=float(np.max(np.abs(expected))),
            )
        )  # fmt: skip
    return cases


def vehicle_cases(quick: bool = False) -> list[CaseResult]:
    """The ``vehicles`` group (``quick``: the wheel drop at two time steps, not three)."""
    return [
        *frequency_cases(),
        *static_cases(),
        *hertz_cases(),
        *drop_cases((2e-4, 1e-4) if quick else (4e-4, 2e-4, 1e-4)),
        *friction_cases(),
        *wedge_cases(),
        *agreement_cases(),
    ]
