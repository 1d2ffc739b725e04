"""Start-up time of the ``railbridge`` command, whole process, as ratios to a baseline.

Run from the repository root::

    python benchmarks/run.py --startup        # or: python benchmarks/startup.py [--repeat N]

Each command is run as its own process with the same interpreter (``python -c`` calling the
console script's entry point, ``railbridge.cli.main:entry_point``), once to warm the caches
(numba's compiled kernels, pint's unit registry, the operating system's file cache), then
``--repeat`` times in turn with the others; the median wall time of each is divided by the
median of the baseline ``python -c "import numpy, scipy.linalg, numba"`` timed in the same run,
so that the ratios do not depend on the speed of the machine (or on what else it is doing, as
far as medians allow). The targets: ``railbridge --help`` at most 0.5 times the baseline,
``railbridge run --speed "50 mph" --quiet`` at most 1.5 times. Exit code 1 if one is missed.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass

BASELINE = "import numpy, scipy.linalg, numba"
ENTRY = "from railbridge.cli.main import entry_point; entry_point()"


@dataclass(frozen=True)
class Case:
    """One command line to time, with its target as a ratio to the baseline (None: none)."""

    label: str
    argv: tuple[str, ...]
    target: float | None


def cases() -> list[Case]:
    """The baseline first, then the railbridge command lines."""

    def railbridge(*words: str) -> tuple[str, ...]:
        return (sys.executable, "-c", ENTRY, *words)

    return [
        Case(f'python -c "{BASELINE}"', (sys.executable, "-c", BASELINE), None),
        Case("railbridge --help", railbridge("--help"), 0.5),
        Case("railbridge --version", railbridge("--version"), None),
        Case(
            'railbridge run --speed "50 mph" --quiet',
            railbridge("run", "--speed", "50 mph", "--quiet"),
            1.5,
        ),
    ]


#: The commands' environment: this one, with Python's bytecode cache on (as for an installed
#: package, whose ``.pyc`` files pip writes at install time), so that a source tree run with
#: ``PYTHONDONTWRITEBYTECODE`` set is not timed compiling every module at every start.
ENVIRONMENT = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def wall_time(argv: tuple[str, ...]) -> float:
    """Seconds from starting ``argv`` to its end; it must succeed."""
    start = time.perf_counter()
    done = subprocess.run(
        argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=ENVIRONMENT
    )
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} failed ({done.returncode}): {done.stderr.strip()}")
    return elapsed


def measure(repeat: int) -> dict[str, float]:
    """Median wall time of each case (warm caches, runs interleaved)."""
    chosen = cases()
    for case in chosen:
        wall_time(case.argv)
    times: dict[str, list[float]] = {case.label: [] for case in chosen}
    for _ in range(repeat):
        for case in chosen:
            times[case.label].append(wall_time(case.argv))
    return {label: statistics.median(values) for label, values in times.items()}


def report(medians: dict[str, float], repeat: int) -> bool:
    """Print the table; True when every target is met."""
    chosen = cases()
    baseline = medians[chosen[0].label]
    print(f"start-up, whole process, median of {repeat} runs (warm caches)")
    print(f"{'command':44s} {'wall s':>7s} {'ratio':>6s} {'target':>7s}")
    passed = True
    for case in chosen:
        ratio = medians[case.label] / baseline
        if case.target is None:
            verdict = "" if case is chosen[0] else "     -"
        else:
            met = ratio <= case.target
            passed = passed and met
            verdict = f"<= {case.target:.1f}  {'PASS' if met else 'FAIL'}"
        print(f"{case.label:44s} {medians[case.label]:7.3f} {ratio:6.2f}  {verdict}")
    return passed


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="timed runs of each command")
    arguments = parser.parse_args(argv)
    repeat = max(1, arguments.repeat)
    return 0 if report(measure(repeat), repeat) else 1


if __name__ == "__main__":
    sys.exit(main())
