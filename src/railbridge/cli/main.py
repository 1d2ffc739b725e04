"""The ``railbridge`` command: wiring only (parse, call the library, print or write)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from railbridge.errors import RailbridgeError


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with one sub-command per module."""
    from railbridge.cli import (
        field_command,
        modes_command,
        presets_command,
        reproduce_command,
        run_command,
        sweep_command,
        verify_command,
    )

    parser = argparse.ArgumentParser(
        prog="railbridge",
        description="Dynamic response of railway bridges to trains crossing them "
        "(after Uppal, 1990).",
    )
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for module in (
        presets_command,
        run_command,
        reproduce_command,
        sweep_command,
        verify_command,
        field_command,
        modes_command,
    ):
        module.register(commands)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line ``argv`` (without the program name); return the exit code."""
    parser = build_parser()
    try:
        arguments = parser.parse_args(list(argv) if argv is not None else None)
    except SystemExit as stop:
        return int(stop.code) if isinstance(stop.code, int) else 2
    try:
        return int(arguments.handler(arguments))
    except RailbridgeError as error:
        print(f"railbridge: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("railbridge: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader of our output went away (e.g. `| head`)
        sys.stderr.close()
        return 0


def entry_point() -> None:
    """Console-script entry point."""
    sys.exit(main())
