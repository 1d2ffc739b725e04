"""The figures and tables of docs/vehicles.md, from the package alone.

    python docs/figures/vehicle_figures.py OUT_DIR

writes ``vehicles-wedge-loop.png`` (a 286k car's wedges under a harmonic stroke),
``vehicles-joint.png`` (wheels leaving and landing on a dipped rail joint) and
``vehicles-s2.png`` (what trucks and friction wedges change on span S2 at 10 to 60 mph), and
prints the tables the page quotes. Under two minutes on two cores.
"""

from __future__ import annotations

import sys
import tomllib
from dataclasses import replace
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from railbridge.assembly.laws import wedge
from railbridge.assembly.vehicles import vehicle_blocks
from railbridge.io.crossing_file import crossing_from_document
from railbridge.model.crossing import CrossingScenario
from railbridge.model.rolling_stock import CarOnTrucks, ThreePieceTruck, rigid_car_of
from railbridge.model.scenario import STANDARD_GRAVITY, THESIS_GRAVITY
from railbridge.model.train import Train
from railbridge.presets import load_span, load_train
from railbridge.presets.vehicles import consist_train, load_vehicle
from railbridge.profiles.defects import dipped_joint
from railbridge.profiles.irregularity import Irregularity
from railbridge.results.crossing import lowpass
from railbridge.results.factors import summarise
from railbridge.solve.crossing import simulate_crossing
from railbridge.verification.structures import thesis_span_as_structure

MPH = 0.44704
SPEEDS = (10, 20, 30, 40, 50, 60)
FREIGHT = "loco-6axle + 3 x freight-286k-loaded"


def wedge_loop(out: Path) -> None:
    """The friction force of one side's wedges of a loaded 286k car against a harmonic
    stroke about static equilibrium, for two amplitudes, by the law the solvers use."""
    car = load_vehicle("freight-286k-loaded")
    block = vehicle_blocks(Train("car", (car,), ()), STANDARD_GRAVITY)[0]
    row = block.wedges[0]
    figure, axes = plt.subplots(figsize=(6.4, 4.2))
    print("wedge loop of freight-286k-loaded (one side):")
    print(f"  control force F_w0 = {row.control_force / 1e3:.1f} kN, k_w = "
          f"{row.control_stiffness / 1e3:.0f} kN/m, F_c/F_w = {row.compression_ratio:.3f}, "
          f"F_e/F_w = {row.extension_ratio:.3f}, "
          f"k_s = {row.stick_stiffness / 1e6:.1f} MN/m")  # fmt: skip
    for amplitude in (0.002, 0.008):
        phase = np.linspace(0.0, 4.0 * np.pi, 4001)
        stroke = amplitude * np.sin(phase)
        force = np.zeros_like(stroke)
        slip = 0.0
        for k, s in enumerate(stroke):
            force[k], _, slip = wedge(
                s, slip, row.control_force, row.control_stiffness, row.compression_ratio,
                row.extension_ratio, row.stick_stiffness,
            )  # fmt: skip
        half = phase >= 2.0 * np.pi  # the second cycle: the loop has settled
        area = float(np.trapezoid(force[half], stroke[half]))
        print(f"  stroke amplitude {amplitude * 1e3:.0f} mm: dissipated {area:.1f} J per cycle")
        axes.plot(stroke[half] * 1e3, force[half] / 1e3,
                  label=f"±{amplitude * 1e3:.0f} mm: {area:.0f} J/cycle")  # fmt: skip
    axes.set_xlabel("stroke (compression), mm")
    axes.set_ylabel("friction force on the bolster, kN")
    axes.set_title("Friction wedges of one side, freight-286k-loaded")
    axes.axhline(0.0, color="0.7", linewidth=0.8)
    axes.legend()
    figure.tight_layout()
    figure.savefig(out / "vehicles-wedge-loop.png", dpi=120)
    plt.close(figure)


def joint(out: Path) -> None:
    """A loaded 286k car behind a six-axle locomotive over a 5 mm, 0.6 m dipped joint at the
    middle of the four-span open-deck trestle with its track over 60 m approaches
    (``examples/trestle-open-deck-four-span.toml``) at 40 mph, Hertz contact, from a static
    start on the approach."""
    example = Path(__file__).resolve().parents[2] / "examples" / "trestle-open-deck-four-span.toml"
    base = crossing_from_document(tomllib.loads(example.read_text(encoding="utf-8")))
    middle = 0.5 * base.structure.length
    track = Irregularity(track=dipped_joint(middle, 0.005, 0.6))
    scenario = replace(
        base, train=consist_train("loco-6axle + freight-286k-loaded"), time_step=2.5e-4,
        contact="hertz", irregularity=track, sections=(),
    )  # fmt: skip
    crossing = simulate_crossing(scenario)
    force = crossing.contact_force()
    flights = crossing.separations(force)
    wheels = crossing.system.wheels
    chosen = [k for k in range(wheels.count) if wheels.vehicle[k] == 1 and wheels.rail[k] == 1]
    print(f"joint: {len(flights)} flights, the longest "
          f"{max(f.duration for f in flights) * 1e3:.2f} ms, largest landing force "
          f"{max(f.landing_force for f in flights) / 1e3:.0f} kN "
          f"(static wheel load {wheels.static_load[chosen[0]] / 1e3:.0f} kN)")  # fmt: skip
    figure, axes = plt.subplots(figsize=(7.0, 4.2))
    positions = wheels.positions(crossing.time, crossing.speed)
    for k in chosen[:2]:
        near = (positions[:, k] - middle > -1.0) & (positions[:, k] - middle < 1.5)
        axes.plot(positions[near, k] - middle, force[near, k] / 1e3,
                  label=f"car, axle {wheels.axle[k] + 1}, rail 1")  # fmt: skip
    filtered = lowpass(force, crossing.time_step)
    k = chosen[0]
    near = (positions[:, k] - middle > -1.0) & (positions[:, k] - middle < 1.5)
    axes.plot(positions[near, k] - middle, filtered[near, k] / 1e3, "--",
              label="axle 1, 60 Hz low-pass")  # fmt: skip
    axes.set_xlabel("wheel position from the joint's centre, m")
    axes.set_ylabel("contact force, kN")
    axes.set_title("A 286k car over a 5 mm dipped joint at 40 mph (Hertz contact)")
    axes.legend()
    figure.tight_layout()
    figure.savefig(out / "vehicles-joint.png", dpi=120)
    plt.close(figure)


def without_wedges(vehicle: CarOnTrucks) -> CarOnTrucks:
    """``vehicle`` with its three-piece trucks' wedges taken out (undamped spring nests)."""
    trucks = tuple(
        replace(truck, wedges=None) if isinstance(truck, ThreePieceTruck) else truck
        for truck in vehicle.trucks
    )
    return replace(vehicle, trucks=trucks)


def s2_trains() -> dict[str, Train]:
    """The trains of the S2 study: the thesis's test train 2, and a six-axle locomotive with
    three loaded 286k cars as the thesis's rigid cars, on trucks without wedges, and on
    trucks with wedges."""
    freight = consist_train(FREIGHT)
    cars = [v for v in freight.vehicles if isinstance(v, CarOnTrucks)]
    return {
        "thesis test train 2 (rigid cars)": load_train("uppal1990-test-train-2"),
        "freight as rigid cars": replace(freight, vehicles=tuple(rigid_car_of(v) for v in cars)),
        "freight on trucks, no wedges": replace(
            freight, vehicles=tuple(without_wedges(v) for v in cars)
        ),
        "freight on trucks with wedges": freight,
    }


def s2_study(out: Path) -> None:
    """DDF, DLF and peak contact force on S2 (one span, the thesis's chord) at 10 to 60 mph."""
    span = load_span("uppal1990-open-deck-s2")
    structure = replace(thesis_span_as_structure(span, THESIS_GRAVITY), mass_model="consistent")
    trains = s2_trains()
    table: dict[str, list[tuple[float, float, float]]] = {}
    print(
        "S2, Hertz contact, 0.5 ms steps: speed, DDF, DLF, peak contact force of the cars "
        "behind the locomotive (kN)"
    )
    for name, train in trains.items():
        rows = []
        for mph in SPEEDS:
            scenario = CrossingScenario(structure, train, mph * MPH, time_step=5e-4,
                                        contact="hertz")  # fmt: skip
            summary = summarise(simulate_crossing(scenario))
            factors = summary.spans[0]
            behind = max(row.contact_force_n for row in summary.vehicles[1:])
            rows.append((max(factors.ddf), max(factors.dlf), behind))
            print(f"  {name:34s} {mph:3d} mph  {rows[-1][0]:.3f}  {rows[-1][1]:.3f}  "
                  f"{rows[-1][2] / 1e3:6.1f}")  # fmt: skip
        table[name] = rows
    figure, axes = plt.subplots(1, 3, figsize=(12.0, 3.8))
    for name, rows in table.items():
        values = np.asarray(rows)
        axes[0].plot(SPEEDS, values[:, 0], "o-", label=name)
        axes[1].plot(SPEEDS, values[:, 1], "o-", label=name)
        axes[2].plot(SPEEDS, values[:, 2] / 1e3, "o-", label=name)
    labels = ("DDF", "DLF", "peak contact force behind the locomotive, kN")
    for ax, label in zip(axes, labels, strict=True):
        ax.set_xlabel("speed, mph")
        ax.set_ylabel(label)
    axes[0].legend(fontsize=7)
    figure.suptitle("Span S2: trucks and friction wedges against the thesis's rigid cars")
    figure.tight_layout()
    figure.savefig(out / "vehicles-s2.png", dpi=120)
    plt.close(figure)


def stick_sensitivity() -> None:
    """The S2 DDF and DLF of the freight train on trucks with wedges for three stick
    stiffnesses (the regularisation of the wedges' stick phase)."""
    span = load_span("uppal1990-open-deck-s2")
    structure = replace(thesis_span_as_structure(span, THESIS_GRAVITY), mass_model="consistent")
    freight = consist_train(FREIGHT)
    print("S2, trucks with wedges: stick stiffness (x spring nest), speed, DDF, DLF")
    for factor in (5.0, 20.0, 100.0):
        vehicles = []
        for vehicle in freight.vehicles:
            if isinstance(vehicle, CarOnTrucks):
                trucks = tuple(
                    replace(t, wedges=replace(t.wedges,
                                              stick_stiffness=factor * t.spring_nest.stiffness))
                    if isinstance(t, ThreePieceTruck) and t.wedges is not None else t
                    for t in vehicle.trucks
                )  # fmt: skip
                vehicle = replace(vehicle, trucks=trucks)
            vehicles.append(vehicle)
        train = replace(freight, vehicles=tuple(vehicles))
        for mph in (30, 50):
            scenario = CrossingScenario(structure, train, mph * MPH, time_step=5e-4,
                                        contact="hertz")  # fmt: skip
            factors = summarise(simulate_crossing(scenario)).spans[0]
            print(f"  {factor:5.0f}  {mph:3d} mph  {max(factors.ddf):.3f}  {max(factors.dlf):.3f}")


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else Path(".")
    out.mkdir(parents=True, exist_ok=True)
    wedge_loop(out)
    joint(out)
    s2_study(out)
    stick_sensitivity()
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
