"""Speed of crossings with vehicles on trucks and a contact that separates, in one run.

    python benchmarks/vehicles.py            # the issue's case, three whole runs each
    python benchmarks/vehicles.py --quick    # one whole run each, fewer train lengths

Case (issue: vehicles and contact): a six-axle locomotive and 10 loaded 286k cars on
three-piece trucks with friction wedges, Hertz contact (unilateral), over the 10-span trestle
of 14 ft spans with 60 m approaches (``benchmarks/structures.py``), at 40 mph, 1 ms steps.
Beside it, measured in the same process, the baseline: the same structure and speed with the
linear contact and 10 rigid 286k cars (the core issue's benchmark). It prints the whole-run
times, their ratio, the Newton iterations per step, and the fast solver's time per step
against the number of cars (1, 5, 10, 20: the cost should grow linearly with the vehicles).
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from structures import trestle

from railbridge.model.crossing import CrossingScenario
from railbridge.presets.vehicles import consist_train
from railbridge.solve.crossing import coupled_system, simulate_crossing

#: The issue's train.
CONSIST = "loco-6axle + 10 x freight-286k-loaded"


def freight(cars: int, approach: float = 60.0) -> CrossingScenario:
    """The trestle crossed by a six-axle locomotive and ``cars`` loaded 286k cars, Hertz."""
    base = trestle(10, approach)
    train = consist_train(f"loco-6axle + {cars} x freight-286k-loaded")
    return replace(base, train=train, contact="hertz")


def whole(scenario: CrossingScenario, repeats: int) -> tuple[list[float], float]:
    """Whole-run wall times (sorted) and Newton iterations per step of the last run."""
    times = []
    iterations = 0.0
    for _ in range(repeats):
        start = time.perf_counter()
        crossing = simulate_crossing(scenario)
        times.append(time.perf_counter() - start)
        iterations = crossing.histories.iterations / scenario.step_count
    return sorted(times), iterations


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="one run each, fewer trains")
    arguments = parser.parse_args(argv)
    repeats = 1 if arguments.quick else 3
    simulate_crossing(replace(freight(1, 20.0), structure=trestle(1, 20.0).structure))
    simulate_crossing(trestle(1, 20.0))  # compile both kernels before timing
    baseline = trestle(10, 60.0)
    case = freight(10)
    system = coupled_system(case)
    base_times, _ = whole(baseline, repeats)
    case_times, iterations = whole(case, repeats)
    median = case_times[len(case_times) // 2]
    base_median = base_times[len(base_times) // 2]
    print("vehicle benchmarks (10 x 14 ft trestle, 2 x 60 m approaches, 40 mph, 1 ms steps)")
    print(
        f"  baseline, 10 rigid 286k cars, linear contact: "
        f"{', '.join(f'{t:.2f}' for t in base_times)} s"
    )
    print(
        f"  {CONSIST}, three-piece trucks with wedges, Hertz contact: {system.size} DOFs, "
        f"{system.element_count} force elements, {case.step_count} steps: "
        f"{', '.join(f'{t:.2f}' for t in case_times)} s (target < 10 s); "
        f"{iterations:.2f} Newton iterations per step"
    )
    print(f"  ratio (trucks and Hertz / baseline, medians): {median / base_median:.2f}")
    print("  per step against the cars behind the locomotive (same trestle, 20 m approaches):")
    for cars in (1, 5, 10) if arguments.quick else (1, 5, 10, 20):
        scenario = freight(cars, 20.0)
        elements = coupled_system(scenario).element_count
        times, per = whole(scenario, 1)
        step = times[0] / scenario.step_count
        print(
            f"    {cars:3d} cars  {elements:4d} elements  {step * 1e6:7.0f} us/step  "
            f"{step * 1e6 / (cars + 1):6.1f} us/step/vehicle  {per:.2f} iterations/step"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
