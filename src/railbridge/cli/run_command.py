"""``railbridge run``: one crossing, printed as a readable summary or as JSON."""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from typing import Any

from railbridge.cli.paths import figure_file, output_file
from railbridge.io.scenario_file import read_scenario_file, scenario_from_document
from railbridge.model.scenario import Scenario
from railbridge.results.describe import (
    HISTORY_FORMATS,
    histories_format,
    railbridge_version,
    scenario_record,
)
from railbridge.solve.simulate import simulate

DEFAULT_BRIDGE = "uppal1990-open-deck-s2"
DEFAULT_TRAIN = "uppal1990-test-train-2"


def register(commands: Any) -> None:
    """Add the sub-command."""
    parser = commands.add_parser(
        "run",
        help="run one train crossing",
        description="Run one crossing. Without a scenario file the bridge and train default "
        f"to {DEFAULT_BRIDGE} and {DEFAULT_TRAIN}; options override the file.",
    )
    parser.add_argument("scenario", nargs="?", help="scenario file (TOML)")
    parser.add_argument("--bridge", help="bridge span preset name")
    parser.add_argument("--train", help="train preset name")
    parser.add_argument("--vehicles", type=int, help="keep the first K vehicles of the train")
    parser.add_argument("--speed", help='train speed with a unit, e.g. "30 mph"')
    parser.add_argument("--damping", type=float, help="span damping ratio, e.g. 0.05")
    parser.add_argument("--integrator", choices=("newmark", "houbolt", "wilson"))
    parser.add_argument("--time-step", help='time step with a unit, e.g. "1 ms"')
    parser.add_argument("--segments", type=int, help="segments per chord")
    parser.add_argument("--initial-bounce", help='initial bounce of every vehicle, e.g. "1 in"')
    parser.add_argument("--fidelity", choices=("physical", "dytmopn-1990"))
    parser.add_argument("--gravity", help="gravity with a unit (default 9.80665 m/s^2)")
    parser.add_argument(
        "--solver",
        choices=("fast", "reference"),
        default="fast",
        help="fast (default) or the reference dense re-form-and-solve loop",
    )
    parser.add_argument(
        "--json",
        action="store_true",
        help="print one JSON object (SI units): the summary, the scenario and the version",
    )
    parser.add_argument("--plot", metavar="FILE.png", help="plot midspan histories to FILE")
    parser.add_argument(
        "--histories",
        metavar="FILE.csv",
        help="write every time history to FILE (.csv, or .parquet with pyarrow), one row per "
        "instant, SI units in the column names (e.g. chord1_node5_displacement_m)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")
    parser.set_defaults(handler=handle)


def scenario_from_arguments(arguments: argparse.Namespace) -> Scenario:
    """The scenario file (if any) with the command-line options applied on top."""
    document: dict[str, Any] = read_scenario_file(arguments.scenario) if arguments.scenario else {}
    bridge = dict(document.get("bridge", {}))
    train = dict(document.get("train", {}))
    run = dict(document.get("run", {}))
    if arguments.bridge:
        bridge = {"preset": arguments.bridge}
    elif not bridge:
        bridge = {"preset": DEFAULT_BRIDGE}
    if arguments.train:
        train = {"preset": arguments.train}
    elif not train:
        train = {"preset": DEFAULT_TRAIN}
    keep = arguments.vehicles
    if keep is not None and "preset" in train:
        train["vehicles"] = keep
        keep = None
    if arguments.segments is not None:
        bridge["segments"] = arguments.segments
    if arguments.damping is not None:
        bridge["damping_ratio"] = arguments.damping
    for option, key in (
        ("speed", "speed"),
        ("integrator", "integrator"),
        ("time_step", "time_step"),
        ("fidelity", "fidelity"),
        ("gravity", "gravity"),
        ("initial_bounce", "initial_bounce"),
    ):
        value = getattr(arguments, option)
        if value is not None:
            run[key] = value
    document = {**document, "bridge": bridge, "train": train, "run": run}
    scenario = scenario_from_document(document)
    if keep is not None:
        initial = replace(scenario.initial, vehicles=scenario.initial.vehicles[:keep])
        scenario = replace(scenario, train=scenario.train.leading(keep), initial=initial)
    return scenario


class _Progress:
    """Progress on standard error: a ``\\r`` percentage on a terminal, otherwise (a log file,
    a pipe) one line each time another tenth of the run is done."""

    def __init__(self, terminal: bool) -> None:
        self.terminal = terminal
        self.tenths = 0

    def __call__(self, fraction: float) -> None:
        if self.terminal:
            end = "" if fraction < 1 else "\n"
            print(f"\rrunning: {100 * fraction:5.1f} %", end=end, file=sys.stderr, flush=True)
            return
        tenths = int(10 * fraction + 1e-9)
        if tenths > self.tenths:
            self.tenths = tenths
            print(f"running: {100 * fraction:3.0f} %", file=sys.stderr, flush=True)


def handle(arguments: argparse.Namespace) -> int:
    """Check the output paths, run, and report."""
    plot = figure_file("--plot", arguments.plot) if arguments.plot else None
    histories = None
    if arguments.histories:
        histories_format(arguments.histories, "--histories")
        histories = output_file(
            "--histories", arguments.histories, HISTORY_FORMATS, "a histories file"
        )
    scenario = scenario_from_arguments(arguments)
    quiet = arguments.quiet or arguments.json
    progress = None if quiet else _Progress(sys.stderr.isatty())
    response = simulate(scenario, progress=progress, solver=arguments.solver)
    summary = response.summary()
    for line in (*summary.warnings, *summary.lift_off):
        print(f"railbridge: warning: {line}", file=sys.stderr)
    record = scenario_record(scenario, solver=arguments.solver)
    written: list[str] = []
    if plot is not None:
        response.plot(plot)
        written.append(str(plot))
    if histories is not None:
        response.write_histories(histories, metadata=record)
        written.append(str(histories))
    if arguments.json:
        document = {
            **summary.to_dict(),
            "scenario": record,
            "railbridge_version": railbridge_version(),
            "written": written,
        }
        print(json.dumps(document, indent=2))
        return 0
    from railbridge.cli.report import summary_text

    print(summary_text(scenario, summary))
    if plot is not None:
        print(f"plot written to {plot}")
    if histories is not None:
        print(f"histories written to {histories} ({summary.steps + 1} rows)")
    return 0
