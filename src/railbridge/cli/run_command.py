"""``railbridge run``: one crossing, printed as a readable summary or as JSON."""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

from railbridge.cli.paths import figure_file, output_file
from railbridge.cli.progress import Progress
from railbridge.errors import InputError
from railbridge.io.scenario_file import read_scenario_file, scenario_from_document, section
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
    parser.add_argument(
        "--train",
        help="train preset name; with a [structure] scenario also a consist of vehicle presets, "
        'e.g. "loco-6axle + 10 x freight-286k-loaded" (railbridge presets)',
    )
    parser.add_argument("--vehicles", type=int, help="keep the first K vehicles of the train")
    parser.add_argument("--speed", help='train speed with a unit, e.g. "30 mph"')
    parser.add_argument("--damping", type=float, help="span damping ratio, e.g. 0.05")
    parser.add_argument("--integrator", choices=("newmark", "houbolt", "wilson"))
    parser.add_argument("--time-step", help='time step with a unit, e.g. "1 ms"')
    parser.add_argument("--segments", type=int, help="segments per chord")
    parser.add_argument("--initial-bounce", help='initial bounce of every vehicle, e.g. "1 in"')
    parser.add_argument("--fidelity", choices=("physical", "dytmopn-1990"))
    parser.add_argument(
        "--gravity",
        help="gravity with a unit (default: the presets' g, 386.4 in/s^2 for the thesis's; "
        "else 9.80665 m/s^2)",
    )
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
    parser.add_argument("--quiet", action="store_true", help="no progress or notes on stderr")
    parser.set_defaults(handler=handle)


def _preset_option(option: str, name: str, table: dict[str, Any], kind: str) -> dict[str, Any]:
    """The file's ``[kind]`` table with ``--kind NAME`` as its preset (see the merging rule
    in :func:`scenario_from_arguments`)."""
    if table and "preset" not in table:
        given = "type" if "type" in table else ("vehicles" if kind == "train" else "fields")
        raise InputError(
            option,
            name,
            f"no {option} with a scenario file whose [{kind}] has no preset "
            f"(it gives its own {given}); set {kind}.preset in the file instead",
        )
    return {**table, "preset": name}


def scenario_document(arguments: argparse.Namespace) -> tuple[dict[str, Any], list[str]]:
    """The scenario document that ``railbridge run`` runs, and notes on the defaults it used.

    The merging rule: ``--bridge NAME`` and ``--train NAME`` stand for ``preset = NAME`` in
    the file's ``[bridge]`` and ``[train]``, so the file's other fields there (segments,
    damping_ratio, vehicles = K, ...) still apply on top of the new preset. A file whose table
    has no preset (a bridge given field by field, ``type = "single-beam"``, a train's own
    ``[[train.vehicles]]``) cannot take the option: that is an error, not a silent choice.
    Without a bridge or train anywhere the defaults are used, and a note says so.
    """
    document: dict[str, Any] = read_scenario_file(arguments.scenario) if arguments.scenario else {}
    bridge = section(document, "bridge")
    train = section(document, "train")
    run = section(document, "run")
    notes: list[str] = []
    if arguments.bridge:
        bridge = _preset_option("--bridge", arguments.bridge, bridge, "bridge")
    elif not bridge:
        bridge = {"preset": DEFAULT_BRIDGE}
        notes.append(f"no [bridge] given; using the preset {DEFAULT_BRIDGE}")
    if arguments.train:
        train = _preset_option("--train", arguments.train, train, "train")
    elif not train:
        train = {"preset": DEFAULT_TRAIN}
        notes.append(f"no [train] given; using the preset {DEFAULT_TRAIN}")
    if arguments.vehicles is not None and "preset" in train:
        train["vehicles"] = arguments.vehicles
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
    return {**document, "bridge": bridge, "train": train, "run": run}, notes


def scenario_from_arguments(arguments: argparse.Namespace) -> Scenario:
    """The scenario file (if any) with the command-line options applied on top.

    See :func:`scenario_document` for how ``--bridge`` and ``--train`` merge with the file;
    ``--vehicles K`` keeps the first K vehicles of any train.
    """
    document, _notes = scenario_document(arguments)
    scenario = scenario_from_document(document)
    keep = arguments.vehicles
    if keep is not None and "preset" not in document["train"]:
        initial = replace(scenario.initial, vehicles=scenario.initial.vehicles[:keep])
        try:
            train = scenario.train.leading(keep)
        except InputError as error:
            raise InputError("--vehicles", keep, error.allowed) from None
        scenario = replace(scenario, train=train, initial=initial)
    return scenario


def default_notes(arguments: argparse.Namespace) -> list[str]:
    """The notes of :func:`scenario_document`: which defaults ``railbridge run`` used."""
    return scenario_document(arguments)[1]


def print_default_notes(arguments: argparse.Namespace) -> None:
    """Print each default note on stderr as ``railbridge: note: ...`` (one line each)."""
    for note in default_notes(arguments):
        print(f"railbridge: note: {note}", file=sys.stderr)


def handle(arguments: argparse.Namespace) -> int:
    """Check the output paths, run, and report."""
    plot = figure_file("--plot", arguments.plot) if arguments.plot else None
    histories = None
    if arguments.histories:
        histories_format(arguments.histories, "--histories")
        histories = output_file(
            "--histories", arguments.histories, HISTORY_FORMATS, "a histories file"
        )
    if arguments.scenario and "structure" in read_scenario_file(arguments.scenario):
        return run_structure(arguments)
    scenario = scenario_from_arguments(arguments)
    quiet = arguments.quiet or arguments.json
    progress = None if quiet else Progress("running")
    response = simulate(scenario, progress=progress, solver=arguments.solver)
    if not arguments.quiet:
        print_default_notes(arguments)  # after the run, so that bad input stays one line
    summary = response.summary()
    for line in (*summary.warnings, *summary.lift_off):
        print(f"railbridge: warning: {line}", file=sys.stderr)
    # the scenario's record (presets' descriptions, version) only where it is written
    wanted = arguments.json or histories is not None
    record = scenario_record(scenario, solver=arguments.solver) if wanted else {}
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


#: Options of ``railbridge run`` that a ``[structure]`` scenario (a multi-span crossing) takes.
STRUCTURE_OPTIONS = {
    "scenario",
    "train",
    "speed",
    "time_step",
    "json",
    "quiet",
    "histories",
    "handler",
    "command",
}


def run_structure(arguments: argparse.Namespace) -> int:
    """``railbridge run FILE`` for a file with a ``[structure]`` table: a multi-span crossing
    (:mod:`railbridge.cli.crossing_report`); ``--speed`` and ``--time-step`` override its
    ``[run]``, the options of the thesis's span are refused in one line."""
    from railbridge.cli.crossing_report import run_crossing

    for name, value in sorted(vars(arguments).items()):
        default = {"solver": "fast"}.get(name)
        if name not in STRUCTURE_OPTIONS and value not in (None, False, default):
            option = "--" + name.replace("_", "-")
            raise InputError(option, value, "no value: it is for the thesis's single span, not "
                             "for a scenario with a [structure]")  # fmt: skip
    document = dict(read_scenario_file(arguments.scenario))
    if arguments.train is not None:
        document["train"] = structure_train(arguments.train, document.get("train", {}))
    run = dict(document.get("run", {})) if isinstance(document.get("run", {}), dict) else {}
    if arguments.speed is not None:
        run["speed"] = arguments.speed
    if arguments.time_step is not None:
        run["time_step"] = arguments.time_step
    document["run"] = run
    quiet = arguments.quiet or arguments.json
    progress = None if quiet else Progress("running")
    histories = Path(arguments.histories) if arguments.histories else None
    try:
        return run_crossing(document, arguments.json, progress, histories)
    except InputError as error:
        if arguments.train is None or error.field not in ("train.consist", "train.preset"):
            raise
        from railbridge.presets import list_presets

        trains = ", ".join(p.name for p in list_presets() if p.kind == "train")
        raise InputError(
            "--train", error.value, f"a train preset ({trains}), or {error.allowed}"
        ) from None


def structure_train(value: str, table: Any) -> dict[str, Any]:
    """The ``[train]`` of a ``[structure]`` scenario with ``--train VALUE``: ``preset = VALUE``
    if it names a train preset, else ``consist = VALUE``; the file's ``vehicles = K`` still
    applies. A file whose train is its own ``[[train.vehicles]]`` cannot take the option."""
    from railbridge.presets import list_presets

    train = dict(table) if isinstance(table, dict) else {}
    if isinstance(train.get("vehicles"), list):
        raise InputError(
            "--train",
            value,
            "no --train with a scenario file whose [train] gives its own [[train.vehicles]]; "
            "set train.preset or train.consist in the file instead",
        )
    train.pop("preset", None)
    train.pop("consist", None)
    is_preset = any(p.kind == "train" and p.name == value for p in list_presets())
    return {**train, ("preset" if is_preset else "consist"): value}
