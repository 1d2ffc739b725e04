"""Measured against predicted (thesis Tables 5.7-5.11): the field maxima at midspan, their
ratios to the 1 mph values and the largest ratios over speed, beside railbridge's runs of
the same crossings in both fidelity levels."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from railbridge.thesis.chapter4 import CaseSpec, run_cases, thesis_value
from railbridge.thesis.field_tables import field_tables

QUANTITIES = {
    "5.7": ("maximum wheel-rail load", "kips"),
    "5.8": ("maximum midspan displacement", "mm"),
}


@dataclass(frozen=True)
class ComparisonRow:
    """One measured value beside our predictions."""

    table: str
    bridge: str
    speed_mph: int | None  # None: the largest over 1-50 mph (Tables 5.10, 5.11)
    column: str
    quantity: str
    unit: str
    measured: float
    dytmopn_1990: float
    physical: float

    def as_dict(self) -> dict[str, object]:
        """JSON-ready (NaN as None)."""
        return {
            key: (None if isinstance(value, float) and math.isnan(value) else value)
            for key, value in self.__dict__.items()
        }


def measured_vs_predicted(workers: int = 1) -> list[ComparisonRow]:
    """Tables 5.7-5.11 with our predictions (test train no. 2, g = 386.4 in/s²)."""
    data = field_tables()
    cases = {}
    for bridge in ("uppal1990-ballast-deck-s3", "uppal1990-open-deck-s2"):
        for speed in (1, 10, 30, 50):
            cases[(bridge, speed)] = CaseSpec(
                table="5", case=f"{speed} mph", bridge=bridge, speed=f"{speed} mph"
            )
    results = run_cases(list(cases.values()), workers=workers)
    rows: list[ComparisonRow] = []
    for table in ("5.7", "5.8", "5.9"):
        block = data[f"table_{table.replace('.', '_')}"]
        for bridge in ("uppal1990-ballast-deck-s3", "uppal1990-open-deck-s2"):
            for entry in block[bridge]:
                speed = int(entry[0])
                case = cases[(bridge, speed)]
                legacy = results[(case.key(), "dytmopn-1990")]
                physical = results[(case.key(), "physical")]
                if table in QUANTITIES:
                    quantity, unit = QUANTITIES[table]
                    columns = [
                        ("left rail", quantity, entry[1]),
                        ("right rail", quantity, entry[2]),
                    ]
                else:
                    unit = "g"
                    columns = [
                        ("left rail", "maximum midspan acceleration", entry[1]),
                        ("left rail", "minimum midspan acceleration", entry[2]),
                        ("right rail", "maximum midspan acceleration", entry[3]),
                        ("right rail", "minimum midspan acceleration", entry[4]),
                    ]
                for column, quantity, measured in columns:
                    rows.append(
                        ComparisonRow(
                            table,
                            bridge,
                            speed,
                            column,
                            quantity,
                            unit,
                            float(measured),
                            round(thesis_value(legacy, quantity, column), 3),
                            round(thesis_value(physical, quantity, column), 3),
                        )
                    )
    rows.extend(_ratio_rows(data, cases, results))
    return rows


def _ratio_rows(
    data: dict[str, Any], cases: dict[tuple[str, int], CaseSpec], results: dict[Any, Any]
) -> list[ComparisonRow]:
    """Tables 5.7A and 5.8A (maxima at a speed over those at 1 mph, per rail and their
    mean) and 5.10, 5.11 (the largest of those over speed: of the average for the
    prediction, of either rail for the measurement, as the thesis takes them)."""
    rows: list[ComparisonRow] = []
    specs = (
        ("5.7A", "5.10", "maximum wheel-rail load", "L_d/L_crawl"),
        ("5.8A", "5.11", "maximum midspan displacement", "D_d/D_crawl"),
    )
    for table, summary_table, quantity, label in specs:
        for bridge in ("uppal1990-ballast-deck-s3", "uppal1990-open-deck-s2"):
            best = {"dytmopn-1990": 1.0, "physical": 1.0}
            for entry in data[f"table_{table.replace('.', '_').lower()}"][bridge]:
                speed = int(entry[0])
                ours: dict[str, list[float]] = {}
                for fidelity in best:
                    now = results[(cases[(bridge, speed)].key(), fidelity)]
                    crawl = results[(cases[(bridge, 1)].key(), fidelity)]
                    sides = [
                        thesis_value(now, quantity, side) / thesis_value(crawl, quantity, side)
                        for side in ("left rail", "right rail")
                    ]
                    ours[fidelity] = [*sides, 0.5 * (sides[0] + sides[1])]
                    best[fidelity] = max(best[fidelity], ours[fidelity][2])
                for index, column in enumerate(("left rail", "right rail", "average")):
                    rows.append(
                        ComparisonRow(
                            table,
                            bridge,
                            speed,
                            column,
                            label,
                            "-",
                            float(entry[4 + index]),
                            round(ours["dytmopn-1990"][index], 4),
                            round(ours["physical"][index], 4),
                        )
                    )
            measured = data[f"table_{summary_table.replace('.', '_')}"][bridge][1]
            rows.append(
                ComparisonRow(
                    summary_table,
                    bridge,
                    None,
                    "largest",
                    f"maximum {label}, 1-50 mph",
                    "-",
                    float(measured),
                    round(best["dytmopn-1990"], 4),
                    round(best["physical"], 4),
                )
            )
    return rows
