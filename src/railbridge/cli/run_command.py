"""``railbridge run``: one crossing, printed as a readable summary or as JSON."""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from typing import Any

from railbridge.io.scenario_file import read_scenario_file, scenario_from_document
from railbridge.model.scenario import Scenario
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
    parser.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    parser.add_argument("--plot", metavar="FILE.png", help="plot midspan histories to FILE")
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


def _progress(fraction: float) -> None:
    print(
        f"\rrunning: {100 * fraction:5.1f} %",
        end="" if fraction < 1 else "\n",
        file=sys.stderr,
        flush=True,
    )


def handle(arguments: argparse.Namespace) -> int:
    """Run and report."""
    scenario = scenario_from_arguments(arguments)
    quiet = arguments.quiet or arguments.json or not sys.stderr.isatty()
    response = simulate(scenario, progress=None if quiet else _progress, solver=arguments.solver)
    summary = response.summary()
    for line in (*summary.warnings, *summary.lift_off):
        print(f"railbridge: warning: {line}", file=sys.stderr)
    if arguments.plot:
        response.plot(arguments.plot)
    if arguments.json:
        print(json.dumps(summary.to_dict(), indent=2))
        return 0
    from railbridge.cli.report import summary_text

    print(summary_text(scenario, summary))
    if arguments.plot:
        print(f"plot written to {arguments.plot}")
    return 0
