"""Measured against predicted (thesis Tables 5.7-5.9): the field maxima at midspan beside
railbridge's runs of the same crossings in both fidelity levels."""

from __future__ import annotations

import math
from dataclasses import dataclass

from railbridge.experimental.tables import field_tables
from railbridge.reproduce.chapter4 import CaseSpec, run_cases, thesis_value

QUANTITIES = {
    "5.7": ("maximum wheel-rail load", "kips"),
    "5.8": ("maximum midspan displacement", "mm"),
}


@dataclass(frozen=True)
class ComparisonRow:
    """One measured value beside our predictions."""

    table: str
    bridge: str
    speed_mph: int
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
    """Tables 5.7, 5.8 and 5.9 with our predictions (test train no. 2, g = 386.4 in/s²)."""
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
    return rows
