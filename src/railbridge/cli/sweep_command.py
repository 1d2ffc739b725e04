"""``railbridge sweep``: a grid of crossings, in parallel, into one resumable table."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any

from railbridge.errors import InputError
from railbridge.io.scenario_file import read_scenario_file
from railbridge.studies.sweep import run_sweep


def register(commands: Any) -> None:
    """Add the sub-command."""
    parser = commands.add_parser(
        "sweep",
        help="run a grid of scenarios (speed, damping, vehicles, ...) into one table",
        description="Run every combination of the grid. The sweep file is a scenario file "
        "with a [grid] table; options add to or replace its axes. Speeds and bounces accept "
        "ranges 'START:STOP:STEP unit'. Rerunning an interrupted sweep with the same --out "
        "computes only the missing cases.",
    )
    parser.add_argument("sweep", nargs="?", help="sweep file (TOML): a scenario plus [grid]")
    parser.add_argument("--bridge", help="bridge span preset")
    parser.add_argument("--train", help="train preset")
    parser.add_argument("--speed", nargs="+", help='speeds, e.g. "30 mph" or "1:100:1 mph"')
    parser.add_argument("--damping", nargs="+", type=float, help="span damping ratios")
    parser.add_argument("--vehicles", nargs="+", type=int, help="leading vehicles to keep")
    parser.add_argument("--initial-bounce", nargs="+", help='initial bounces, e.g. "1 in"')
    parser.add_argument("--integrator", nargs="+", choices=("newmark", "houbolt", "wilson"))
    parser.add_argument("--fidelity", nargs="+", choices=("physical", "dytmopn-1990"))
    parser.add_argument("--out", default="sweep-out", help="output folder (default sweep-out)")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="local processes")
    parser.add_argument("--scheduler", metavar="ADDRESS", help="run on this Dask scheduler")
    parser.add_argument("--plot", metavar="FILE.png", help="plot DLF and DDF against speed")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(handler=handle)


def _progress(done: int, total: int) -> None:
    width = 30
    filled = int(width * done / max(total, 1))
    print(
        f"\rsweep [{'#' * filled}{'.' * (width - filled)}] {done}/{total}",
        end="" if done < total else "\n",
        file=sys.stderr,
        flush=True,
    )


def handle(arguments: argparse.Namespace) -> int:
    """Run the sweep and write its table."""
    document: dict[str, Any] = read_scenario_file(arguments.sweep) if arguments.sweep else {}
    grid = dict(document.pop("grid", {}))
    if arguments.bridge:
        document["bridge"] = {"preset": arguments.bridge}
    document.setdefault("bridge", {"preset": "uppal1990-open-deck-s2"})
    if arguments.train:
        document["train"] = {"preset": arguments.train}
    document.setdefault("train", {"preset": "uppal1990-test-train-2"})
    document.setdefault("run", {})
    for option, name in (
        ("speed", "speed"),
        ("damping", "damping"),
        ("vehicles", "vehicles"),
        ("initial_bounce", "initial_bounce"),
        ("integrator", "integrator"),
        ("fidelity", "fidelity"),
    ):
        values = getattr(arguments, option)
        if values:
            grid[name] = values
    if "speed" not in grid and "speed" not in document["run"]:
        raise InputError("grid.speed", "(missing)", "speeds to sweep, e.g. --speed '1:100:1 mph'")
    folder = Path(arguments.out)
    rows = run_sweep(
        document,
        grid,
        folder,
        workers=max(1, arguments.workers),
        scheduler=arguments.scheduler,
        progress=None if arguments.quiet else _progress,
    )
    failed = [row for row in rows if row.get("error")]
    print(
        f"{len(rows)} cases in {folder / 'sweep.csv'}"
        + (f"; {len(failed)} failed (see the error column)" if failed else "")
    )
    if arguments.plot:
        from railbridge.plotting.sweep import plot_factors

        plot_factors(rows, Path(arguments.plot))
        print(f"plot written to {arguments.plot}")
    return 0
