"""Speed of the multi-span solvers (docs/structures.md), fast against reference in one run.

    python benchmarks/structures.py            # the trestle case and 1 -> 40 spans
    python benchmarks/structures.py --quick    # shorter prefixes, fewer span counts

Cases (issue: core v2): a 10-span trestle of 14 ft spans, both chords of lapped stringers
(four 8 x 16 in each), on pile bents, with 60 m of approach track on each side, and ten
loaded 286k cars at 40 mph. Each solver is timed on a prefix of the run's steps (the set-up,
assembly and factorizations, timed apart); the whole run is that per-step time times its
steps plus the set-up. Then the same trestle with 1 mm of play at every bent (a nonlinear
step: the supports are force elements of a Newton iteration), elastic and held, its
whole-run time against the linear bents' measured just before. Then the fast solver's
time per step for 1 to 40 spans, to show how it grows with the degrees of freedom.
Printed: the ratio reference / fast per step.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace

from railbridge.io.structure_file import structure_from_table
from railbridge.model.crossing import CrossingScenario
from railbridge.model.structure import Rail, Track
from railbridge.model.train import Train
from railbridge.presets.structures import structure_table
from railbridge.results.crossing import Crossing
from railbridge.solve.coupled_fast import integrate_fast
from railbridge.solve.coupled_loop import integrate
from railbridge.solve.crossing import coupled_system, simulate_crossing
from railbridge.verification.structures import freight_car

MPH = 0.44704
FOOT = 0.3048


def trestle(spans: int, approach: float) -> CrossingScenario:
    """``spans`` 14 ft spans of the open-deck trestle's chords and bents, ``approach`` m of
    track each side, ten loaded 286k cars at 40 mph."""
    table = structure_table("uppal1990-open-deck-trestle")
    table["spans"] = ["14 ft"] * spans
    table["chord"]["flexural_rigidity"] = "1.80226e10 lbf*in^2"  # four 8 x 16 in stringers
    if spans == 1:
        table["chord"]["layout"] = "continuous"
    structure = structure_from_table(table)
    track = Track(
        Rail(5.46e6, 60.0), 3.3e8, (7.75e6, 7.75e6), (approach, approach), element_length=0.5
    )
    train = Train("10 x 286k", tuple(freight_car() for _ in range(10)), (1.5,) * 9)
    return CrossingScenario(replace(structure, track=track), train, 40 * MPH, time_step=1e-3)


def whole_runs(scenario: CrossingScenario, repeats: int) -> tuple[list[float], Crossing]:
    """The sorted wall times (s) of ``repeats`` whole fast runs of ``scenario``, and the last."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        crossing = simulate_crossing(scenario)
        times.append(time.perf_counter() - start)
    return sorted(times), crossing


def with_play(scenario: CrossingScenario, play: float, held: bool = False) -> CrossingScenario:
    """``scenario`` with ``play`` (m) at every pile bent, its seats ``held`` or not."""
    structure = scenario.structure
    supports = tuple(
        replace(s, play=play, play_held=held) if s.kind == "pile-bent" else s
        for s in structure.supports
    )
    return replace(scenario, structure=replace(structure, supports=supports))


def per_step(solver: object, scenario: CrossingScenario, steps: int) -> tuple[float, float]:
    """(set-up s, s per step) of ``solver`` on the first ``steps`` steps."""
    system = coupled_system(scenario)
    rule = scenario.integrator

    def run(count: int) -> float:
        start = time.perf_counter()
        solver(system, scenario.speed, scenario.time_step, count, rule)  # type: ignore[operator]
        return time.perf_counter() - start

    one = run(1)
    many = run(steps)
    return one, (many - one) / (steps - 1)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter prefixes")
    arguments = parser.parse_args(argv)
    quick = arguments.quick
    scenario = trestle(10, 60.0)
    system = coupled_system(scenario)
    total = scenario.step_count
    simulate_crossing(trestle(1, 20.0))  # load the compiled kernel before timing
    wholes = []
    for _ in range(1 if quick else 3):
        start = time.perf_counter()
        simulate_crossing(scenario)
        wholes.append(time.perf_counter() - start)
    wholes.sort()
    ref_setup, ref_step = per_step(integrate, scenario, 50 if quick else 200)
    fast_step = wholes[len(wholes) // 2] / total
    print("multi-span benchmarks; ratio = reference / fast per step")
    print(
        f"10 x 14 ft trestle, lapped stringers, pile bents, 2 x 60 m approaches, 10 x 286k at "
        f"40 mph: {system.size} DOFs, {total} steps of 1 ms"
    )
    print(
        f"  fast, whole runs: {', '.join(f'{t:.2f}' for t in wholes)} s (target < 5 s); "
        f"{fast_step * 1e6:.0f} us/step over the whole run"
    )
    print(
        f"  reference: {ref_step * 1e6:8.0f} us/step on the first {50 if quick else 200} steps, "
        f"whole run about {ref_setup + ref_step * total:.0f} s"
    )
    print(
        f"  ratio (reference's first steps / fast's whole-run mean, which has more wheels on "
        f"the track): {ref_step / fast_step:.1f}"
    )
    # the same trestle with 1 mm of play at every bent: its supports become force elements of
    # a Newton iteration in each step (docs/structures.md, "Play at the supports"), and the
    # same with the seats held where the load pressed them ("Held seats")
    simulate_crossing(with_play(trestle(1, 20.0), 1e-3))  # compile the nonlinear kernel
    for label, held in (("with 1 mm of play at the bents", False), ("the same play, held", True)):
        runs, crossing = whole_runs(with_play(scenario, 1e-3, held=held), 1 if quick else 3)
        print(
            f"  {label} ({crossing.system.structure.seats.count} support elements): fast, "
            f"whole runs {', '.join(f'{t:.2f}' for t in runs)} s, "
            f"{crossing.histories.iterations / total:.2f} Newton iterations a step; ratio to "
            f"the linear bents' run: {runs[len(runs) // 2] / wholes[len(wholes) // 2]:.2f}"
        )
    print("fast solver per step against spans (20 m approaches):")
    for spans in (1, 5, 10) if quick else (1, 5, 10, 20, 40):
        case = trestle(spans, 20.0)
        dofs = coupled_system(case).size
        _, step = per_step(integrate_fast, case, 100 if quick else 300)
        print(f"  {spans:3d} spans  {dofs:6d} DOFs  {step * 1e6:8.0f} us/step  "
              f"{step * 1e9 / dofs:8.1f} ns/step/DOF")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
