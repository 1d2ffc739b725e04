"""Start-up of the command: ``--version``, ``--help`` without the numerical stack, only the
running command's imports, the cached unit registry and the first-run compile notice.

These are behavioural checks (what is imported, what is printed, what is written); the times
themselves are measured by ``benchmarks/startup.py``, never here.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tomllib
from pathlib import Path
from typing import Any

import pytest

import railbridge
from railbridge.cli import main as cli
from railbridge.cli.main import COMMANDS, build_parser, main
from railbridge.io import units
from railbridge.solve import fast

ROOT = Path(__file__).resolve().parents[2]

#: Imports railbridge.cli.main, runs ``main(ARGV)`` with stdout silenced, then prints which of
#: MODULES were imported, as JSON on stdout.
PROBE = """
import contextlib, io, json, sys
from railbridge.cli.main import main
with contextlib.redirect_stdout(io.StringIO()):
    code = main(ARGV)
print(json.dumps({"code": code, "loaded": [m for m in MODULES if m in sys.modules]}))
"""


def probe(argv: list[str], modules: list[str]) -> tuple[dict[str, Any], str]:
    """Run ``main(argv)`` in a fresh interpreter; its report and its stderr."""
    code = PROBE.replace("ARGV", repr(argv)).replace("MODULES", repr(modules))
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr
    report: dict[str, Any] = json.loads(done.stdout.strip().splitlines()[-1])
    return report, done.stderr


def test_version_prints_the_program_and_its_version(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--version"]) == 0
    assert capsys.readouterr().out == f"railbridge {cli.version()}\n"


def test_version_fallback_is_the_projects_version() -> None:
    """``__version__`` (used when railbridge runs from an uninstalled tree) must be the
    version in pyproject.toml, which is what an installed railbridge reports."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert railbridge.__version__ == project["project"]["version"]


def test_help_lists_every_command(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert "--version" in out
    for command in COMMANDS:
        assert command.name in out
        # argparse wraps long help lines: compare with the whitespace normalised.
        assert command.help in " ".join(out.split())


def test_command_table_matches_the_modules_parsers() -> None:
    """The static table repeats each module's one-line help so that ``--help`` imports no
    module; the full parser (every module registered) must say the same."""
    parser = build_parser()
    subparsers = next(
        action for action in parser._actions if isinstance(action, argparse._SubParsersAction)
    )
    registered = {action.dest: action.help for action in subparsers._choices_actions}
    table = {command.name: command.help for command in COMMANDS}
    assert registered == table, "update COMMANDS in src/railbridge/cli/main.py"


def test_only_the_given_command_is_imported() -> None:
    parser = build_parser(only="presets")
    assert parser.parse_args(["presets", "--json"]).json is True


@pytest.mark.parametrize("argv", [["--help"], ["--version"]])
def test_help_and_version_import_no_numerical_module(argv: list[str]) -> None:
    heavy = ["numpy", "pandas", "scipy", "numba", "pint", "matplotlib"]
    commands = [command.module for command in COMMANDS]
    report, _ = probe(argv, heavy + commands)
    assert report == {"code": 0, "loaded": []}


def test_run_imports_only_what_it_uses() -> None:
    """A physical run imports neither the plotting, table and field tools nor the
    dytmopn-1990 kernels; the second of two runs (the kernels then cached on disk) prints
    nothing on stderr."""
    unused = [
        "pandas",
        "matplotlib",
        "scipy.integrate",
        "scipy.signal",
        "dask",
        "railbridge.field",
        "railbridge.verification",
        "railbridge.studies",
        "railbridge.solve.fast_legacy",
        "railbridge.cli.field_command",
        "railbridge.cli.verify_command",
    ]
    argv = ["run", "--speed", "50 mph", "--quiet"]
    first, first_err = probe(argv, unused)
    assert first == {"code": 0, "loaded": []}
    assert first_err in ("", fast.COMPILING + "\n")  # the notice if nothing was compiled yet
    second, second_err = probe(argv, unused)
    assert second == {"code": 0, "loaded": []}
    assert second_err == ""


def test_dask_still_imports_after_pint_was_imported_without_it() -> None:
    pytest.importorskip("dask")
    code = (
        "from railbridge.cli.main import main; import contextlib, io\n"
        "with contextlib.redirect_stdout(io.StringIO()): main(['presets'])\n"
        "import dask, pint, sys; print(sys.modules['dask'] is dask)"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "True"


@pytest.fixture
def fresh_registry() -> Any:
    """A registry built anew in the test, and again afterwards for the other tests."""
    units.registry.cache_clear()
    yield
    units.registry.cache_clear()


def test_unit_registry_is_cached_on_disk(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, fresh_registry: None
) -> None:
    platformdirs = pytest.importorskip("platformdirs")
    monkeypatch.setattr(platformdirs, "user_cache_path", lambda *a, **k: tmp_path / "cache")
    registry = units.registry()
    assert registry.cache_folder == tmp_path / "cache" / "pint"
    assert any((tmp_path / "cache" / "pint").glob("*.pickle"))
    units.registry.cache_clear()
    assert units.registry().cache_folder == tmp_path / "cache" / "pint"  # loaded from it
    # 50 mph = 50 × 0.44704 m/s exactly (international mile, hour).
    assert units.to_si("speed", "50 mph", "speed") == pytest.approx(22.352, rel=1e-12)


def test_unit_registry_works_when_the_cache_cannot_be_written(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, fresh_registry: None
) -> None:
    platformdirs = pytest.importorskip("platformdirs")
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    monkeypatch.setattr(platformdirs, "user_cache_path", lambda *a, **k: blocker / "cache")
    assert units.registry().cache_folder is None
    assert units.to_si("speed", "50 mph", "speed") == pytest.approx(22.352, rel=1e-12)


class _IndexFile:
    def __init__(self, index: dict[str, str]) -> None:
        self.index = index

    def _load_index(self) -> dict[str, str]:
        return self.index


class _Cache:
    def __init__(self, index: dict[str, str]) -> None:
        self._cache_file = _IndexFile(index)


class _Kernel:
    """Stands for a numba dispatcher: nothing compiled in this process, and a cache index
    that is empty (not cached) or not."""

    def __init__(self, cached: bool) -> None:
        self.signatures: list[object] = []
        self._cache = _Cache({"signature": "data-file"} if cached else {})


def test_compile_notice_once_and_only_when_not_cached(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(fast, "_announced", [])
    fast.announce_compilation([_Kernel(cached=True)])
    assert capsys.readouterr().err == ""
    fast.announce_compilation([_Kernel(cached=True), _Kernel(cached=False)])
    assert capsys.readouterr().err == fast.COMPILING + "\n"
    fast.announce_compilation([_Kernel(cached=False)])
    assert capsys.readouterr().err == ""  # once per process


def test_compile_notice_reads_numbas_cache_index(tmp_path: Path) -> None:
    """On a real dispatcher: an empty cache says "not cached"; after the first call (which
    compiles and writes the index beside the module) a new process finds it cached."""
    module = tmp_path / "tiny_kernel.py"
    module.write_text(
        "from numba import njit\n\n@njit(cache=True)\ndef twice(x):\n    return 2.0 * x\n"
    )
    check = (
        f"import sys; sys.path.insert(0, {str(tmp_path)!r}); import tiny_kernel\n"
        "from railbridge.solve.fast import _is_cached\n"
        "before = _is_cached(tiny_kernel.twice); tiny_kernel.twice(1.0)\n"
        "print(before, _is_cached(tiny_kernel.twice))"
    )
    answers = []
    for _ in range(2):
        done = subprocess.run(
            [sys.executable, "-c", check], cwd=ROOT, capture_output=True, text=True, timeout=300
        )
        assert done.returncode == 0, done.stderr
        answers.append(done.stdout.strip())
    assert answers == ["False True", "True True"]


@pytest.mark.parametrize(("argv", "code"), [(["--version"], 0), (["no-such-command"], 2)])
def test_entry_point_exit_code_output_and_atexit(argv: list[str], code: int) -> None:
    """The console script skips the interpreter's teardown (os._exit) but keeps its exit code,
    flushes what it printed into a pipe, and still runs the atexit functions."""
    script = (
        "import atexit, sys\n"
        "atexit.register(lambda: print('atexit ran'))\n"
        f"sys.argv = ['railbridge', *{argv!r}]\n"
        "from railbridge.cli.main import entry_point\n"
        "entry_point()\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], cwd=ROOT, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == code
    lines = done.stdout.splitlines()
    assert lines[-1] == "atexit ran"
    if code == 0:
        assert lines[0] == f"railbridge {cli.version()}"
    else:
        assert "invalid choice" in done.stderr
