"""``railbridge field``: field-test reduction (thesis Chapters 3 and 5)."""

from __future__ import annotations

import argparse
import json
from typing import Any

from railbridge.experimental.tables import not_regenerated, reproduce_field


def register(commands: Any) -> None:
    """Add the sub-command and its own sub-commands."""
    parser = commands.add_parser("field", help="field-test tables of thesis Chapters 3 and 5")
    actions = parser.add_subparsers(dest="action", required=True, metavar="ACTION")
    reproduce = actions.add_parser(
        "reproduce",
        help="regenerate Tables 3.2, 3.9, 3.13, 3.14, 5.3 and 5.6 and say why not the others",
    )
    reproduce.add_argument("--json", action="store_true", help='print {"rows": [...]}')
    reproduce.set_defaults(handler=handle_reproduce)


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
