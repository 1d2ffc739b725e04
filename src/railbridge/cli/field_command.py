"""``railbridge field``: field-test reduction (thesis Chapters 3 and 5)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from railbridge.experimental.tables import not_regenerated, reproduce_field


def register(commands: Any) -> None:
    """Add the sub-command and its own sub-commands."""
    parser = commands.add_parser(
        "field", help="field tests of thesis Chapters 3 and 5: tables, records, reduction"
    )
    actions = parser.add_subparsers(dest="action", required=True, metavar="ACTION")
    reproduce = actions.add_parser(
        "reproduce",
        help="regenerate Tables 3.2, 3.9, 3.13, 3.14, 5.3, 5.6, 5.7A, 5.8A, 5.10, 5.11 "
        "and say why not the others",
    )
    reproduce.add_argument("--json", action="store_true", help='print {"rows": [...]}')
    reproduce.set_defaults(handler=handle_reproduce)
    compare = actions.add_parser(
        "compare", help="measured maxima (Tables 5.7-5.9) beside our predictions"
    )
    compare.add_argument("--json", action="store_true", help='print {"rows": [...]}')
    compare.set_defaults(handler=handle_compare)
    reduce = actions.add_parser("reduce", help="reduce a train-pass record to DLF, damping, ...")
    reduce.add_argument("record", help="record CSV: time (s), then channels in mV")
    reduce.add_argument("--channels", required=True, help="channel map CSV")
    reduce.add_argument("--train", required=True, help="train preset of the run")
    reduce.add_argument("--speed", required=True, help='train speed, e.g. "30 mph"')
    reduce.add_argument("--bridge", default="uppal1990-open-deck-s2", help="span preset")
    reduce.add_argument("--entry-time", default="0 s", help="when the first axle reaches the span")
    reduce.add_argument("--rate", type=float, help="expected sampling rate (Hz), checked")
    reduce.add_argument("--gravity", default="9.80665 m/s^2", help="g for static wheel loads")
    reduce.add_argument(
        "--static",
        choices=("scale", "model"),
        default="scale",
        help="static wheel loads: Table 3.1 scale weights (thesis trains) or (Ms+Mu) g",
    )
    reduce.add_argument("--out", default="field-out", help="output folder")
    reduce.set_defaults(handler=handle_reduce)
    synthesize = actions.add_parser(
        "synthesize", help="write a synthetic record of a simulated run, with its truth"
    )
    synthesize.add_argument("--train", default="uppal1990-test-train-2")
    synthesize.add_argument("--bridge", default="uppal1990-open-deck-s2")
    synthesize.add_argument("--speed", default="30 mph")
    synthesize.add_argument("--noise", type=float, default=0.005, help="fraction of full scale")
    synthesize.add_argument("--offset", type=float, default=0.0, help="zero offset (mV)")
    synthesize.add_argument("--drift", help="channel to give a linear drift")
    synthesize.add_argument("--dead", help="channel to make dead")
    synthesize.add_argument("--out", default="synthetic-record", help="output folder")
    synthesize.set_defaults(handler=handle_synthesize)


def handle_reproduce(arguments: argparse.Namespace) -> int:
    """Print every regenerated value beside the thesis's."""
    rows = reproduce_field()
    if arguments.json:
        print(
            json.dumps(
                {"rows": [row.as_dict() for row in rows], "not_regenerated": not_regenerated()},
                indent=1,
            )
        )
        return 0
    current = None
    for row in rows:
        if row.table != current:
            current = row.table
            print(f"\nTable {row.table}")
        difference = 100.0 * (row.railbridge - row.thesis) / abs(row.thesis)
        print(
            f"  {row.case:28s} {row.column:17s} {row.unit:8s} {row.thesis:10.2f}"
            f" {row.railbridge:10.3f} {difference:+7.2f}%"
        )
    print("\nNot regenerated:")
    for table, reason in not_regenerated().items():
        print(f"  Table {table}: {reason}")
    return 0


def handle_reduce(arguments: argparse.Namespace) -> int:
    """Reduce a record; write the tables; print the problems, one line each."""
    from railbridge.experimental.records import read_channel_map, read_record
    from railbridge.experimental.reduce import reduce_record, write_reduction
    from railbridge.io.units import to_si
    from railbridge.presets import load_span, load_train

    channels = read_channel_map(arguments.channels)
    record = read_record(arguments.record, rate=arguments.rate)
    train = load_train(arguments.train)
    span = load_span(arguments.bridge)
    from railbridge.experimental.tables import scale_wheel_loads

    static = scale_wheel_loads(arguments.train) if arguments.static == "scale" else None
    if static is None and arguments.static == "scale":
        print(
            f"railbridge: warning: no scale weights for {arguments.train}; using (Ms+Mu) g",
            file=sys.stderr,
        )
    result = reduce_record(
        record,
        channels,
        train,
        speed=to_si("--speed", arguments.speed, "speed"),
        gravity=to_si("--gravity", arguments.gravity, "acceleration"),
        span_length=span.length,
        entry_time=to_si("--entry-time", arguments.entry_time, "time"),
        static_loads=static,
    )
    written = write_reduction(result, Path(arguments.out))
    for line in result.problems:
        print(f"railbridge: warning: {line}", file=sys.stderr)
    print(
        f"{len(result.wheels)} wheel loads and {len(result.channels)} channels reduced; "
        f"wrote {', '.join(str(p) for p in written)}"
    )
    return 0


def handle_synthesize(arguments: argparse.Namespace) -> int:
    """Write record.csv, channels.csv and truth.json."""
    from railbridge.experimental.synthetic import synthetic_record, write_synthetic
    from railbridge.io.units import to_si
    from railbridge.model.scenario import Scenario
    from railbridge.presets import load_span, load_train

    span = load_span(arguments.bridge)
    scenario = Scenario(
        span=span,
        train=load_train(arguments.train),
        speed=to_si("--speed", arguments.speed, "speed"),
    )
    synthetic = synthetic_record(
        scenario,
        gauge_position=0.5 * span.length - 0.5 * span.segment_length,
        noise=arguments.noise,
        offset_mv=arguments.offset,
        drift_channel=arguments.drift,
        dead_channel=arguments.dead,
    )
    for path in write_synthetic(synthetic, Path(arguments.out)):
        print(f"wrote {path}")
    return 0


def handle_compare(arguments: argparse.Namespace) -> int:
    """Print Tables 5.7-5.9 with our predictions in both fidelity levels."""
    from railbridge.experimental.compare import measured_vs_predicted

    rows = measured_vs_predicted(workers=2)
    if arguments.json:
        print(json.dumps({"rows": [row.as_dict() for row in rows]}, indent=1))
        return 0
    print(
        f"{'table':5s} {'span':26s} {'mph':>3s} {'column':10s} {'quantity':30s} {'unit':4s}"
        f" {'measured':>8s} {'dytmopn':>8s} {'physical':>8s}"
    )
    for row in rows:
        print(
            f"{row.table:5s} {row.bridge:26s} {row.speed_mph:3d} {row.column:10s}"
            f" {row.quantity[:30]:30s} {row.unit:4s} {row.measured:8.2f}"
            f" {row.dytmopn_1990:8.2f} {row.physical:8.2f}"
        )
    return 0
