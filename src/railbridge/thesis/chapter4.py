"""Rerun the parameter studies of thesis Chapter 4 (Tables 4.3-4.8) in both fidelity levels.

Each case of ``data/uppal1990-chapter4.toml`` becomes one scenario per fidelity level; runs
that two tables share (e.g. the 50 mph full-train case) are run once. Values are compared in
the thesis's units: kips, mm and g (the program's ``g = 386.4 in/s²``).
"""

from __future__ import annotations

import tomllib
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from importlib import resources
from typing import Any

from railbridge.io.units import KIP, MM, to_si
from railbridge.model.scenario import (
    THESIS_GRAVITY,
    Fidelity,
    InitialConditions,
    Integrator,
    Scenario,
    VehicleState,
)
from railbridge.post.summary import Summary
from railbridge.presets import load_span, load_train
from railbridge.solve.simulate import simulate

TRAIN = "uppal1990-test-train-2"
FIDELITIES: tuple[Fidelity, Fidelity] = ("dytmopn-1990", "physical")

SIDES = ("left rail", "right rail", "average")
ACCELERATION_COLUMNS = (
    ("left rail", "maximum midspan acceleration"),
    ("left rail", "minimum midspan acceleration"),
    ("right rail", "maximum midspan acceleration"),
    ("right rail", "minimum midspan acceleration"),
)


@dataclass(frozen=True)
class CaseSpec:
    """One thesis case: what to run and the values printed for it."""

    table: str
    case: str
    bridge: str
    speed: str
    vehicles: int = 4
    low_spot: str = "0 in"
    damping_ratio: float | None = None
    integrator: str = "newmark"
    printed: tuple[tuple[str, str, str, float], ...] = ()  # (quantity, column, unit, value)

    def scenario(self, fidelity: Fidelity) -> Scenario:
        """The scenario of this case in ``fidelity``."""
        span = load_span(self.bridge)
        if self.damping_ratio is not None:
            span = replace(span, damping_ratio=self.damping_ratio)
        train = load_train(TRAIN).leading(self.vehicles)
        bounce = to_si("low_spot", self.low_spot, "length")
        initial = InitialConditions(
            vehicles=tuple(VehicleState(bounce=bounce) for _ in train.vehicles)
        )
        return Scenario(
            span=span,
            train=train,
            speed=to_si("speed", self.speed, "speed"),
            time_step=0.001,
            integrator=Integrator(method=self.integrator),  # type: ignore[arg-type]
            fidelity=fidelity,
            initial=initial,
            gravity=THESIS_GRAVITY,
        )

    def key(self) -> tuple[Any, ...]:
        """Cases with equal keys are the same run."""
        return (
            self.bridge,
            self.speed,
            self.vehicles,
            self.low_spot,
            self.damping_ratio,
            self.integrator,
        )


@dataclass(frozen=True)
class Row:
    """One compared value (the JSON row of ``railbridge reproduce``)."""

    table: str
    case: str
    column: str
    quantity: str
    unit: str
    thesis: float
    dytmopn_1990: float
    physical: float

    def as_dict(self) -> dict[str, object]:
        """JSON-ready."""
        return {
            "table": self.table,
            "case": self.case,
            "column": self.column,
            "quantity": self.quantity,
            "unit": self.unit,
            "thesis": self.thesis,
            "dytmopn_1990": self.dytmopn_1990,
            "physical": self.physical,
        }


def _printed(entry: dict[str, Any]) -> tuple[tuple[str, str, str, float], ...]:
    values: list[tuple[str, str, str, float]] = []
    for side, value in zip(SIDES, entry.get("load", ()), strict=False):
        values.append(("maximum wheel-rail load", side, "kips", float(value)))
    for side, value in zip(SIDES, entry.get("displacement", ()), strict=False):
        values.append(("maximum midspan displacement", side, "mm", float(value)))
    for (side, quantity), value in zip(
        ACCELERATION_COLUMNS, entry.get("acceleration", ()), strict=False
    ):
        values.append((quantity, side, "g", float(value)))
    if "average_load" in entry:
        values.append(("maximum wheel-rail load", "average", "kips", entry["average_load"]))
    if "average_displacement" in entry:
        values.append(
            ("maximum midspan displacement", "average", "mm", entry["average_displacement"])
        )
    return tuple(values)


def thesis_cases(tables: Iterable[str] | None = None) -> list[CaseSpec]:
    """The cases of the chosen tables (all of Tables 4.3-4.8 by default)."""
    text = resources.files("railbridge.thesis").joinpath("data/uppal1990-chapter4.toml")
    document = tomllib.loads(text.read_text(encoding="utf-8"))
    wanted = set(tables) if tables is not None else None
    cases: list[CaseSpec] = []
    for table in document["tables"]:
        if wanted is not None and table["id"] not in wanted:
            continue
        for entry in table["cases"]:
            cases.append(
                CaseSpec(
                    table=table["id"],
                    case=entry["case"],
                    bridge=entry.get("bridge", table.get("bridge", "")),
                    speed=entry["speed"],
                    vehicles=int(entry.get("vehicles", 4)),
                    low_spot=entry.get("low_spot", "0 in"),
                    damping_ratio=entry.get("damping_ratio"),
                    integrator=entry.get("integrator", "newmark"),
                    printed=_printed(entry),
                )
            )
    return cases


def thesis_value(summary: Summary, quantity: str, column: str) -> float:
    """The value of ``summary`` that a thesis table column holds, in the thesis's units."""
    if quantity == "maximum wheel-rail load":
        pair, unit = summary.midspan_wheel_load_max_n, KIP
    elif quantity == "maximum midspan displacement":
        pair, unit = summary.midspan_displacement_max_m, MM
    elif quantity == "maximum midspan acceleration":
        pair, unit = summary.midspan_acceleration_max_m_s2, THESIS_GRAVITY
    else:
        pair, unit = summary.midspan_acceleration_min_m_s2, THESIS_GRAVITY
    if column == "average":
        return 0.5 * (pair[0] + pair[1]) / unit
    return pair[0 if column == "left rail" else 1] / unit


def _run(args: tuple[CaseSpec, Fidelity]) -> Summary:
    case, fidelity = args
    return simulate(case.scenario(fidelity)).summary()


def run_cases(
    cases: list[CaseSpec],
    workers: int = 1,
    progress: Callable[[int, int], None] | None = None,
) -> dict[tuple[tuple[Any, ...], Fidelity], Summary]:
    """Run every distinct scenario of ``cases`` in both fidelity levels."""
    jobs: dict[tuple[tuple[Any, ...], Fidelity], tuple[CaseSpec, Fidelity]] = {}
    for case in cases:
        for fidelity in FIDELITIES:
            jobs.setdefault((case.key(), fidelity), (case, fidelity))
    keys = list(jobs)
    results: dict[tuple[tuple[Any, ...], Fidelity], Summary] = {}
    if workers > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            for done, (key, summary) in enumerate(
                zip(keys, pool.map(_run, [jobs[k] for k in keys]), strict=True), start=1
            ):
                results[key] = summary
                if progress is not None:
                    progress(done, len(keys))
    else:
        for done, key in enumerate(keys, start=1):
            results[key] = _run(jobs[key])
            if progress is not None:
                progress(done, len(keys))
    return results


def reproduce(
    tables: Iterable[str] | None = None,
    workers: int = 1,
    progress: Callable[[int, int], None] | None = None,
) -> list[Row]:
    """Every printed value of the chosen tables beside ours in both fidelity levels."""
    cases = thesis_cases(tables)
    results = run_cases(cases, workers=workers, progress=progress)
    rows: list[Row] = []
    for case in cases:
        legacy = results[(case.key(), "dytmopn-1990")]
        physical = results[(case.key(), "physical")]
        for quantity, column, unit, value in case.printed:
            rows.append(
                Row(
                    table=case.table,
                    case=case.case,
                    column=column,
                    quantity=quantity,
                    unit=unit,
                    thesis=value,
                    dytmopn_1990=round(thesis_value(legacy, quantity, column), 4),
                    physical=round(thesis_value(physical, quantity, column), 4),
                )
            )
    return rows
