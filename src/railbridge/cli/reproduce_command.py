"""``railbridge reproduce``: rerun thesis Tables 4.3-4.8 in both fidelity levels."""

from __future__ import annotations

import argparse
import csv
import json
import os
from pathlib import Path
from typing import Any

from railbridge.cli.paths import output_directory
from railbridge.cli.progress import Progress
from railbridge.errors import InputError
from railbridge.thesis.chapter4 import Row, reproduce, thesis_cases


def register(commands: Any) -> None:
    """Add the sub-command."""
    parser = commands.add_parser(
        "reproduce",
        help="rerun thesis Tables 4.3, 4.3A, 4.4, 4.5, 4.6, 4.7 and 4.8",
        description="Rerun the thesis's Chapter 4 parameter studies in both fidelity levels "
        "and print each value beside the thesis's (units: kips, mm, g).",
    )
    parser.add_argument("--json", action="store_true", help='print {"rows": [...]} as JSON')
    parser.add_argument("--out", metavar="DIR", help="write CSV tables and figures to DIR")
    parser.add_argument(
        "--tables", nargs="+", metavar="ID", help="only these tables, e.g. --tables 4.3 4.8"
    )
    parser.add_argument(
        "--workers", type=int, default=min(2, os.cpu_count() or 1), help="parallel processes"
    )
    parser.set_defaults(handler=handle)


def _difference(ours: float, thesis: float) -> str:
    if thesis == 0.0:
        return "     -"
    return f"{100.0 * (ours - thesis) / abs(thesis):+6.1f}%"


def format_rows(rows: list[Row]) -> str:
    """The rows as one text table per thesis table."""
    lines: list[str] = []
    current = None
    for row in rows:
        if row.table != current:
            current = row.table
            lines.append("")
            lines.append(f"Table {row.table}")
            lines.append(
                f"  {'case':30s} {'quantity':31s} {'column':10s} {'unit':4s} {'thesis':>8s}"
                f" {'dytmopn':>8s} {'diff':>7s} {'physical':>8s} {'diff':>7s}"
            )
        lines.append(
            f"  {row.case[:30]:30s} {row.quantity[:31]:31s} {row.column:10s} {row.unit:4s}"
            f" {row.thesis:8.2f} {row.dytmopn_1990:8.2f}"
            f" {_difference(row.dytmopn_1990, row.thesis)}"
            f" {row.physical:8.2f} {_difference(row.physical, row.thesis)}"
        )
    return "\n".join(lines)


def write_outputs(rows: list[Row], folder: Path) -> list[Path]:
    """CSV per table and the figures of Figures 4.10-4.13 (both fidelity levels)."""
    folder.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    tables = list(dict.fromkeys(row.table for row in rows))
    for table in tables:
        path = folder / f"table-{table}.csv"
        with path.open("w", newline="", encoding="utf-8") as stream:
            writer = csv.DictWriter(stream, fieldnames=list(rows[0].as_dict()))
            writer.writeheader()
            for row in rows:
                if row.table == table:
                    writer.writerow(row.as_dict())
        written.append(path)
    from railbridge.thesis.figures import thesis_figures

    written.extend(thesis_figures(folder))
    return written


def table_names() -> list[str]:
    """The thesis tables ``--tables`` accepts, in the thesis's order."""
    return list(dict.fromkeys(case.table for case in thesis_cases()))


def _checked_tables(tables: list[str] | None) -> list[str] | None:
    """``tables`` if every one is a reproducible table; refused in one line otherwise."""
    if tables is None:
        return None
    known = table_names()
    unknown = [table for table in tables if table not in known]
    if unknown:
        shown = unknown[0] if len(unknown) == 1 else unknown
        raise InputError("--tables", shown, f"table names from {', '.join(known)}")
    return tables


def handle(arguments: argparse.Namespace) -> int:
    """Check the options, rerun and report."""
    tables = _checked_tables(arguments.tables)
    folder = output_directory("--out", arguments.out) if arguments.out else None
    rows = reproduce(
        tables=tables,
        workers=max(1, arguments.workers),
        progress=None if arguments.json else Progress("reproduce").count,
    )
    written = write_outputs(rows, folder) if folder is not None else []
    if arguments.json:
        print(json.dumps({"rows": [row.as_dict() for row in rows]}, indent=1))
    else:
        print(format_rows(rows))
        if folder is not None:
            print(f"\nwrote {len(written)} files to {folder}")
    return 0
