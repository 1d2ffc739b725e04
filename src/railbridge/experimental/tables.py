"""Regenerate the thesis's field-test tables that its text allows (``railbridge field
reproduce``): calibration stiffnesses (Table 3.2), Talbot track moduli (3.9), damping
statistics (3.13, 3.14), design DLFs (5.3) and bending stresses (5.6)."""

from __future__ import annotations

import statistics
import tomllib
from dataclasses import dataclass
from importlib import resources
from typing import Any

from railbridge.experimental.calibration import stiffness, talbot_track_modulus
from railbridge.experimental.design import (
    area_dlf,
    bending_stress_from_displacement,
    talbot_dlf,
)

MM = 1.0 / 25.4  # in per mm


@dataclass(frozen=True)
class FieldRow:
    """One regenerated value (the JSON row of ``railbridge field reproduce``)."""

    table: str
    case: str
    column: str
    quantity: str
    unit: str
    thesis: float
    railbridge: float

    def as_dict(self) -> dict[str, object]:
        """JSON-ready."""
        return dict(self.__dict__)


def field_tables() -> dict[str, Any]:
    """The data file of the field tables."""
    text = resources.files("railbridge.experimental").joinpath("data/uppal1990-field-tables.toml")
    return tomllib.loads(text.read_text(encoding="utf-8"))


def reproduce_field() -> list[FieldRow]:
    """Every regenerable value beside the printed one."""
    data = field_tables()
    rows: list[FieldRow] = []
    t32 = data["table_3_2"]
    for row in t32["rows"]:
        ours = stiffness(t32["load_kips"], row["deflection_mm"] * MM)
        rows.append(
            FieldRow(
                "3.2",
                row["case"],
                "stiffness",
                "span or track stiffness",
                "kips/in",
                row["stiffness_kips_in"],
                round(ours, 2),
            )
        )
    t39 = data["table_3_9"]
    rail_ei = t39["rail_modulus_psi"] * t39["rail_moment_of_inertia_in4"]
    for row in t39["rows"]:
        ours = talbot_track_modulus(t32["load_kips"] * 1000.0, row["deflection_mm"] * MM, rail_ei)
        rows.append(
            FieldRow(
                "3.9",
                row["case"],
                "K",
                "track modulus (Talbot)",
                "lb/in/in",
                row["modulus_psi"],
                round(ours, 2),
            )
        )
    for table in ("3.13", "3.14"):
        block = data[f"table_{table.replace('.', '_')}"]
        for side, values, mean, std in (
            ("left rail", block["left"], block["mean"][0], block["std"][0]),
            ("right rail", block["right"], block["mean"][1], block["std"][1]),
        ):
            rows.append(
                FieldRow(
                    table,
                    "mean",
                    side,
                    "damping coefficient",
                    "%",
                    mean,
                    round(statistics.mean(values), 3),
                )
            )
            rows.append(
                FieldRow(
                    table,
                    "standard deviation",
                    side,
                    "damping coefficient",
                    "%",
                    std,
                    round(statistics.stdev(values), 3),
                )
            )
        both = block["left"] + block["right"]
        rows.append(
            FieldRow(
                table,
                "combined mean",
                "both",
                "damping coefficient",
                "%",
                block["combined_mean"],
                round(statistics.mean(both), 3),
            )
        )
        rows.append(
            FieldRow(
                table,
                "combined standard deviation",
                "both",
                "damping coefficient",
                "%",
                block["combined_std"],
                round(statistics.stdev(both), 3),
            )
        )
    columns = (
        ("Talbot, 40 in", talbot_dlf, 40.0),
        ("Talbot, 33 in", talbot_dlf, 33.0),
        ("AREA, 40 in", area_dlf, 40.0),
        ("AREA, 33 in", area_dlf, 33.0),
    )
    for row in data["table_5_3"]["rows"]:
        for (label, formula, diameter), printed in zip(columns, row["values"], strict=True):
            rows.append(
                FieldRow(
                    "5.3",
                    f"{row['speed_mph']} mph",
                    label,
                    "computed DLF",
                    "-",
                    printed,
                    round(formula(row["speed_mph"], diameter), 4),
                )
            )
    for row in data["table_5_6"]["rows"]:
        net = row["measured_mm"] - row["rigid_mm"]
        rows.append(
            FieldRow(
                "5.6",
                row["case"],
                "net displacement",
                "measured less rigid-body movement",
                "mm",
                row["net_mm"],
                round(net, 3),
            )
        )
        stress = bending_stress_from_displacement(net, row["static_mm"], row["static_psi"])
        rows.append(
            FieldRow(
                "5.6",
                row["case"],
                "stress",
                "average dynamic bending stress",
                "psi",
                row["stress_psi"],
                round(stress, 2),
            )
        )
    rows.extend(ratio_rows())
    return rows


def _rows_by_speed(rows: list[list[float]]) -> dict[int, list[float]]:
    return {int(row[0]): [float(v) for v in row[1:]] for row in rows}


def ratio_rows() -> list[FieldRow]:
    """Tables 5.7A, 5.8A, 5.10 and 5.11 regenerated from the values they are ratios of
    (the predicted and measured maxima printed in Tables 5.7 and 5.8)."""
    import math

    data = field_tables()
    rows: list[FieldRow] = []
    specs = (
        ("5.7A", "table_5_7", "L_d/L_crawl", "5.10"),
        ("5.8A", "table_5_8", "D_d/D_crawl", "5.11"),
    )
    for table, source, label, summary_table in specs:
        block = data[f"table_{table.replace('.', '_').lower()}"]
        for bridge, key in (("uppal1990-ballast-deck-s3", "s3"), ("uppal1990-open-deck-s2", "s2")):
            predicted = _rows_by_speed(data[source][f"predicted_{key}"])
            measured = _rows_by_speed(data[source][bridge])
            best_average = 1.0
            best_measured = 1.0
            for entry in block[bridge]:
                speed = int(entry[0])
                ratios = {}
                for kind, values, start in (("predicted", predicted, 1), ("measured", measured, 4)):
                    sides = [values[speed][i] / values[1][i] for i in (0, 1)]
                    finite = [round(r, 2) for r in sides if not math.isnan(r)]
                    average = sum(finite) / len(finite)  # of the printed (rounded) ratios
                    ratios[kind] = (*sides, average)
                    for offset, side in enumerate(("left rail", "right rail", "average")):
                        printed = entry[start + offset]
                        if math.isnan(printed):
                            continue
                        rows.append(
                            FieldRow(
                                table,
                                f"{bridge} {speed} mph",
                                side,
                                f"{kind} {label}",
                                "-",
                                printed,
                                round(ratios[kind][offset], 4),
                            )
                        )
                best_average = max(best_average, ratios["predicted"][2])
                best_measured = max(
                    best_measured, *[r for r in ratios["measured"][:2] if not math.isnan(r)]
                )
            summary = data[f"table_{summary_table.replace('.', '_')}"][bridge]
            rows.append(
                FieldRow(
                    summary_table,
                    bridge,
                    "predicted",
                    f"maximum {label}",
                    "-",
                    summary[0],
                    round(best_average, 4),
                )
            )
            rows.append(
                FieldRow(
                    summary_table,
                    bridge,
                    "measured",
                    f"maximum {label}",
                    "-",
                    summary[1],
                    round(best_measured, 4),
                )
            )
    return rows


def not_regenerated() -> dict[str, str]:
    """For every other field table, why the text does not let us regenerate it."""
    return dict(field_tables()["not_regenerated"])


LBF = 4.4482216152605


def scale_wheel_loads(train_name: str, vehicles: int | None = None) -> list[float] | None:
    """Static wheel loads (N) from the scale weights of Table 3.1, wheel by wheel in the
    order of :func:`railbridge.assembly.wheels.wheel_table` (each wheel of a truck carries a
    quarter of the truck's weight), or None for a train the table does not list."""
    table = field_tables()["table_3_1"]
    if train_name not in table:
        return None
    loads: list[float] = []
    for leading, trailing in table[train_name][:vehicles]:
        for truck in (
            leading,
            trailing,
        ):
            loads.extend([truck * LBF / 4.0] * 4)
    return loads
