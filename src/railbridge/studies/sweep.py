"""Parameter sweeps: a grid of scenarios run in parallel into one tidy, resumable table.

A sweep is a base scenario document (the TOML of :mod:`railbridge.io.scenario_file`) and a
grid of values for some of ``speed``, ``damping``, ``vehicles``, ``initial_bounce``,
``integrator`` and ``fidelity``; every combination is one case. Each finished case is
appended at once, as one JSON line, to ``cases.jsonl`` in the output folder; a sweep that is
stopped and run again reads that journal first and computes only the cases it lacks. The
table (``sweep.csv``, and ``sweep.parquet`` when pyarrow is installed) is written from the
journal at the end, one row per case with the grid's values and the JSON summary's
quantities.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import os
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from railbridge.errors import InputError, RailbridgeError
from railbridge.io.scenario_file import scenario_from_document
from railbridge.io.units import to_si

#: Grid parameters and where each goes in the scenario document.
PARAMETERS = ("speed", "damping", "vehicles", "initial_bounce", "integrator", "fidelity")
JOURNAL = "cases.jsonl"


@dataclass(frozen=True)
class Case:
    """One combination of grid values."""

    values: tuple[tuple[str, Any], ...]

    @property
    def key(self) -> str:
        """A stable identity of the case (for resuming)."""
        text = json.dumps(self.values, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def as_dict(self) -> dict[str, Any]:
        """The grid values by name."""
        return dict(self.values)


def expand_range(field: str, text: str) -> list[str]:
    """``"START:STOP:STEP unit"`` (inclusive of STOP) to a list of quantities."""
    spec, _, unit = text.strip().partition(" ")
    parts = spec.split(":")
    if len(parts) != 3:
        return [text]
    try:
        start, stop, step = (float(part) for part in parts)
    except ValueError:
        raise InputError(
            field, text, "START:STOP:STEP followed by a unit, e.g. '1:100:1 mph'"
        ) from None
    if step <= 0 or stop < start:
        raise InputError(field, text, "a positive STEP and STOP >= START")
    count = round((stop - start) / step) + 1
    return [f"{start + index * step:g} {unit}".strip() for index in range(count)]


def grid_cases(grid: Mapping[str, Any]) -> list[Case]:
    """Every combination of the grid's values, in a stable order."""
    axes: list[tuple[str, list[Any]]] = []
    for name, values in grid.items():
        if name not in PARAMETERS:
            raise InputError(f"grid.{name}", values, f"one of {', '.join(PARAMETERS)}")
        items = values if isinstance(values, list) else [values]
        expanded: list[Any] = []
        for item in items:
            if isinstance(item, str) and ":" in item and name in ("speed", "initial_bounce"):
                expanded.extend(expand_range(f"grid.{name}", item))
            else:
                expanded.append(item)
        if not expanded:
            raise InputError(f"grid.{name}", values, "at least one value")
        axes.append((name, expanded))
    names = [name for name, _ in axes]
    return [
        Case(tuple(zip(names, combination, strict=True)))
        for combination in itertools.product(*(values for _, values in axes))
    ]


def case_document(base: Mapping[str, Any], case: Case) -> dict[str, Any]:
    """The scenario document of one case: the base with the grid values set."""
    document = copy.deepcopy(dict(base))
    bridge = document.setdefault("bridge", {})
    train = document.setdefault("train", {})
    run = document.setdefault("run", {})
    for name, value in case.values:
        if name == "speed":
            run["speed"] = value
        elif name == "damping":
            bridge["damping_ratio"] = value
        elif name == "vehicles":
            train["vehicles"] = value
        elif name == "initial_bounce":
            run["initial_bounce"] = value
        elif name == "integrator":
            run["integrator"] = value
        elif name == "fidelity":
            run["fidelity"] = value
    return document


def run_case(base: Mapping[str, Any], case: Case) -> dict[str, Any]:
    """Run one case and return its table row (errors become a row with ``error`` set)."""
    from railbridge.solve.simulate import simulate

    row: dict[str, Any] = {"case": case.key, **case.as_dict()}
    if "speed" in row:
        row["speed_m_s"] = to_si("grid.speed", row["speed"], "speed")
    try:
        summary = simulate(scenario_from_document(case_document(base, case))).summary()
    except RailbridgeError as error:
        row["error"] = str(error)
        return row
    for key, value in summary.to_dict().items():
        if isinstance(value, list) and len(value) == 2 and key not in ("warnings", "lift_off"):
            row[f"{key}_1"], row[f"{key}_2"] = value
        elif isinstance(value, list):
            row[key] = "; ".join(str(item) for item in value)
        else:
            row[key] = value
    row["error"] = ""
    return row


def read_journal(folder: Path) -> dict[str, dict[str, Any]]:
    """The rows already in the journal, by case key (a torn last line is ignored)."""
    path = folder / JOURNAL
    rows: dict[str, dict[str, Any]] = {}
    if not path.exists():
        return rows
    for line in path.read_text(encoding="utf-8").splitlines():
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(row, dict) and "case" in row:
            rows[row["case"]] = row
    return rows


def _append(folder: Path, row: Mapping[str, Any]) -> None:
    with (folder / JOURNAL).open("a", encoding="utf-8") as stream:
        stream.write(json.dumps(row) + "\n")
        stream.flush()
        os.fsync(stream.fileno())


def _local(
    base: Mapping[str, Any], cases: Sequence[Case], workers: int
) -> Iterator[dict[str, Any]]:
    if workers <= 1:
        for case in cases:
            yield run_case(base, case)
        return
    with ProcessPoolExecutor(max_workers=workers) as pool:
        pending: set[Future[dict[str, Any]]] = set()
        queue = iter(cases)
        for case in itertools.islice(queue, 2 * workers):
            pending.add(pool.submit(run_case, base, case))
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                yield future.result()
                following = next(queue, None)
                if following is not None:
                    pending.add(pool.submit(run_case, base, following))


def _dask(base: Mapping[str, Any], cases: Sequence[Case], address: str) -> Iterator[dict[str, Any]]:
    try:
        from distributed import Client, as_completed
    except ImportError as error:
        raise InputError(
            "--scheduler", address, "dask.distributed installed (pip install 'railbridge[sweep]')"
        ) from error
    try:
        client = Client(address, timeout=10)  # type: ignore[no-untyped-call]
    except OSError as error:
        raise InputError("--scheduler", address, f"a reachable Dask scheduler ({error})") from None
    try:
        futures = [client.submit(run_case, base, case, pure=False) for case in cases]
        for future in as_completed(futures):  # type: ignore[no-untyped-call]
            yield future.result()
    finally:
        client.close()  # type: ignore[no-untyped-call]


def run_sweep(
    base: Mapping[str, Any],
    grid: Mapping[str, Any],
    folder: Path,
    workers: int = 1,
    scheduler: str | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> list[dict[str, Any]]:
    """Run every case of ``grid`` not yet in ``folder``'s journal; return all rows."""
    folder.mkdir(parents=True, exist_ok=True)
    cases = grid_cases(grid)
    done = read_journal(folder)
    missing = [case for case in cases if case.key not in done]
    total = len(cases)
    finished = total - len(missing)
    if progress is not None:
        progress(finished, total)
    runner = _dask(base, missing, scheduler) if scheduler else _local(base, missing, workers)
    for row in runner:
        _append(folder, row)
        done[row["case"]] = row
        finished += 1
        if progress is not None:
            progress(finished, total)
    rows = [done[case.key] for case in cases]
    write_table(rows, folder)
    return rows


def write_table(rows: list[dict[str, Any]], folder: Path) -> list[Path]:
    """``sweep.csv`` and, if pyarrow is installed, ``sweep.parquet``."""
    import pandas as pd

    frame = pd.DataFrame(rows)
    written = [folder / "sweep.csv"]
    frame.to_csv(written[0], index=False)
    try:
        frame.to_parquet(folder / "sweep.parquet", index=False)
        written.append(folder / "sweep.parquet")
    except ImportError:
        pass
    return written
