"""The ``railbridge`` command: wiring only (parse, call the library, print or write).

Start-up time matters here: sweeps and scripts start the command many times. The sub-commands
are therefore listed in a static table (:data:`COMMANDS`) with their one-line help, and only
the module of the sub-command that is given on the command line is imported (it then adds its
own parser). ``railbridge --help`` and ``railbridge --version`` import no sub-command module,
and neither NumPy nor anything else of the numerical stack.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, NoReturn

PROGRAM = "railbridge"
DESCRIPTION = "Dynamic response of railway bridges to trains crossing them (after Uppal, 1990)."


@dataclass(frozen=True)
class Command:
    """One sub-command: its name, the module that registers its parser, its one-line help.

    The help is what the module's ``register`` gives its parser; it is repeated here so that
    ``railbridge --help`` can list every command without importing them
    (``tests/cli/test_startup.py`` checks that the two agree).
    """

    name: str
    module: str
    help: str


COMMANDS: tuple[Command, ...] = (
    Command(
        "presets",
        "railbridge.cli.presets_command",
        "list the preset trains, vehicles and bridge spans, or show one",
    ),
    Command("run", "railbridge.cli.run_command", "run one train crossing"),
    Command(
        "reproduce",
        "railbridge.cli.reproduce_command",
        "rerun thesis Tables 4.3, 4.3A, 4.4, 4.5, 4.6, 4.7 and 4.8",
    ),
    Command(
        "sweep",
        "railbridge.cli.sweep_command",
        "run a grid of scenarios (speed, damping, vehicles, ...) into one table",
    ),
    Command(
        "montecarlo",
        "railbridge.cli.montecarlo_command",
        "sample random track profiles: percentiles of DDF, DLF and wheel loads per speed",
    ),
    Command(
        "verify",
        "railbridge.cli.verify_command",
        "run the verification suite (closed forms, converged references, invariants)",
    ),
    Command(
        "field",
        "railbridge.cli.field_command",
        "field tests of thesis Chapters 3 and 5: tables, records, reduction",
    ),
    Command(
        "screen",
        "railbridge.cli.screen_command",
        "screen a fleet: rating and allowed speed of every bridge of an inventory",
    ),
    Command(
        "modes",
        "railbridge.cli.modes_command",
        "eigenfrequencies and mode shapes of a structure",
    ),
    Command(
        "assess",
        "railbridge.cli.assess_command",
        "rate a bridge for load models and trains, find its allowed speed, write an HTML report",
    ),
)


def version() -> str:
    """The installed distribution's version, or the package's ``__version__`` when railbridge
    runs from a source tree that is not installed."""
    from importlib import metadata

    try:
        return metadata.version("railbridge")
    except metadata.PackageNotFoundError:
        from railbridge import __version__

        return __version__


class _VersionAction(argparse.Action):
    """``--version``: print ``railbridge X.Y.Z`` and stop (the version is looked up only when
    asked for, so that other command lines do not pay for the metadata look-up)."""

    def __init__(self, option_strings: Sequence[str], dest: str, **kwargs: Any) -> None:
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kwargs)

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: Any,
        option_string: str | None = None,
    ) -> NoReturn:
        print(f"{PROGRAM} {version()}")
        parser.exit()


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line (``railbridge run: error: argument
    --integrator: invalid choice: ...; see railbridge run --help``), like railbridge's own
    input errors, rather than the usage block and the error; its sub-command parsers are of
    the same class."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message}; see {self.prog} --help\n")


def _top_parser() -> tuple[argparse.ArgumentParser, Any]:
    """The program's parser and its (still empty) group of sub-command parsers."""
    parser = _Parser(prog=PROGRAM, description=DESCRIPTION)
    parser.add_argument(
        "--version", action=_VersionAction, help="print the version of railbridge and exit"
    )
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    return parser, commands


def _register(commands: Any, command: Command) -> None:
    """Import ``command``'s module and let it add its parser."""
    _import_pint_without_dask()
    importlib.import_module(command.module).register(commands)


def _import_pint_without_dask() -> None:
    """Import pint with Dask hidden from it, unless either is imported already.

    When Dask is installed (``railbridge[sweep]``), importing pint imports ``dask.base`` (and
    with it Jinja2, psutil, ...) to support Dask arrays of quantities, which railbridge never
    makes: about 0.1 s, a fifth of the time a whole ``railbridge run`` may take. For the
    import, ``sys.modules["dask"]`` is set to None, so that pint finds no Dask; it is removed
    again straight after, and Dask itself (the sweeps' ``--scheduler``) imports as usual. This
    is done here, in the command's own process, and never by the library, whose users' pint
    must keep its Dask support.
    """
    if "pint" in sys.modules or "dask" in sys.modules:
        return
    sys.modules["dask"] = None  # type: ignore[assignment]
    try:
        import pint  # noqa: F401
    except ImportError:  # pint is a dependency; its absence is reported where it is used
        pass
    finally:
        del sys.modules["dask"]


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The argument parser with one sub-command per entry of :data:`COMMANDS`.

    With ``only`` (a command name), only that command's module is imported and registers its
    full parser; the others are listed by name and help only. Without it, every module is
    imported (the full parser, e.g. for documentation or tests).
    """
    parser, commands = _top_parser()
    for command in COMMANDS:
        if only is None or command.name == only:
            _register(commands, command)
        else:
            commands.add_parser(command.name, help=command.help, add_help=False)
    return parser


def _command_name(argv: Sequence[str]) -> str:
    """The sub-command named in ``argv``, or ``""`` when there is none (e.g. ``--help``).

    The program itself takes no option with a value, so the first word that does not start
    with ``-`` is the command.
    """
    for word in argv:
        if word == "--":
            break
        if not word.startswith("-"):
            return word
    return ""


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line ``argv`` (without the program name); return the exit code."""
    parsed = _parse(list(argv) if argv is not None else sys.argv[1:])
    return parsed if isinstance(parsed, int) else _handle(parsed)


def _parse(words: list[str]) -> argparse.Namespace | int:
    """The parsed command line, or the exit code when parsing ended the command (``--help``,
    ``--version``, a usage error)."""
    parser = build_parser(only=_command_name(words))
    try:
        return parser.parse_args(words)
    except SystemExit as stop:
        return int(stop.code) if isinstance(stop.code, int) else 2


def _handle(arguments: argparse.Namespace) -> int:
    """Run the parsed command; its exit code, with railbridge's errors as one line."""
    from railbridge._threads import one_blas_thread
    from railbridge.errors import RailbridgeError

    try:
        with one_blas_thread():  # railbridge._threads says why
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
    """Console-script entry point: :func:`main`, with the start-up kept short (see
    :func:`_parse_frozen` and :func:`_leave`)."""
    parsed = _parse_frozen(sys.argv[1:])
    _leave(parsed if isinstance(parsed, int) else _handle(parsed))


def _parse_frozen(words: list[str]) -> argparse.Namespace | int:
    """:func:`_parse` with Python's cyclic garbage collector paused, then told to leave alone
    everything imported so far.

    Importing NumPy, SciPy, pint and numba creates hundreds of thousands of objects that live
    as long as the process; the collector would scan them again and again while they are
    created (0.1 to 0.3 s of a 50 mph run, measured with ``gc.callbacks``) and in every full
    collection after. :func:`gc.freeze` moves them out of its reach; what the command creates
    afterwards is collected as usual, with the youngest generation collected every 50,000
    new objects instead of 700 (a few megabytes at most; a 50 mph run then spends 0.02 s
    instead of 0.07 s in 190 collections). Only the console script does this: a program that
    calls :func:`main` keeps its collector as it set it.
    """
    import gc

    gc.disable()
    try:
        return _parse(words)
    finally:
        gc.freeze()
        gc.set_threshold(50_000, *gc.get_threshold()[1:])
        gc.enable()


def _leave(code: int) -> NoReturn:
    """End the process with ``code`` as soon as the command's work is done.

    Python's own shutdown frees every object of every imported module one by one; with NumPy,
    SciPy, numba and pint loaded that takes about as long as a whole 50 mph run (measured with
    ``benchmarks/startup.py``), and nothing of it is needed by a process that ends. So the
    ``atexit`` functions are run (multiprocessing's, logging's, ...), the standard streams
    flushed, and the process ended with :func:`os._exit`. Files are all closed by then
    (railbridge writes them in ``with`` blocks). When another thread is still running, the
    usual shutdown (which waits for it) is kept.
    """
    import atexit
    import contextlib
    import os
    import threading

    if threading.active_count() > 1:
        sys.exit(code)
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        # a closed stream, or a reader that went away: nothing more can be said to it
        with contextlib.suppress(OSError, ValueError):
            stream.flush()
    os._exit(code)
