"""Regenerate the thesis's field-test tables that its text allows (``railbridge field
reproduce``): calibration stiffnesses (Table 3.2), Talbot track moduli (3.9), the static
moving-load analysis (3.12, in part), damping statistics (3.13, 3.14), computed static
displacements (5.1), design DLFs (5.3), bending stresses (5.6) and the ratio tables (5.7A,
5.8A, 5.10, 5.11); and put our rolling-load analysis beside the rest of Table 3.12."""

from __future__ import annotations

import math
import statistics
import tomllib
from dataclasses import dataclass
from importlib import resources
from typing import Any

from railbridge.errors import InputError
from railbridge.field.calibration import stiffness, talbot_track_modulus
from railbridge.field.design import (
    area_dlf,
    bending_stress_from_displacement,
    talbot_dlf,
)
from railbridge.field.static import StringerLine, point_load_deflection, rolling_envelope
from railbridge.io.units import FOOT, INCH, KIP, LBF, MM, PSI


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
    text = resources.files("railbridge.thesis").joinpath("data/uppal1990-field-tables.toml")
    return tomllib.loads(text.read_text(encoding="utf-8"))


def reproduce_field() -> list[FieldRow]:
    """Every regenerable value beside the printed one."""
    data = field_tables()
    rows: list[FieldRow] = []
    t32 = data["table_3_2"]
    for row in t32["rows"]:
        ours = stiffness(t32["load_kips"], row["deflection_mm"] * MM / INCH)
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
        deflection_in = row["deflection_mm"] * MM / INCH
        ours = talbot_track_modulus(t32["load_kips"] * 1000.0, deflection_in, rail_ei)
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
    rows.extend(table_5_1_rows())
    rows.extend(table_3_12_rows()[0])
    rows.extend(ratio_rows())
    return rows


def compared_field() -> list[FieldRow]:
    """Values we compute by the thesis's stated method but that do not regenerate the
    printed ones (Table 3.12's deflections and continuous spans), beside them."""
    return table_3_12_rows()[1]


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


#: The modulus of elasticity behind Table 3.12's mm column (its printed value was lost in the
#: OCR; every mm value but two OCR-damaged ones is ``|deflection| / (E I)`` with this E).
TABLE_3_12_MODULUS_PSI = 1.75e6
TABLE_3_12_INERTIA_IN4 = {"without jack stringers": 10095.04, "with jack stringers": 12616.30}


def table_5_1_rows() -> list[FieldRow]:
    """Table 5.1's computed static displacements: one wheel of 31.73 kips at midspan."""
    block = field_tables()["table_5_1"]
    rows = []
    for row in block["rows"]:
        deflection = point_load_deflection(
            block["load_kips"] * KIP,
            row["span_in"] * INCH,
            block["modulus_psi"] * PSI,
            row["moment_of_inertia_in4"] * INCH**4,
        )
        rows.append(
            FieldRow(
                "5.1",
                row["case"],
                "computed",
                "static midspan displacement, one wheel at midspan",
                "mm",
                row["computed"],
                round(deflection * 1000.0, 4),
            )
        )
    return rows


def thesis_wheels(train_name: str, rounding_kips: float | None = None) -> tuple[Any, Any]:
    """The wheel loads (N) of one rail of a thesis test train from its scale weights (Table
    3.1), optionally rounded to ``rounding_kips``, and their distances behind the first
    wheel (m) from the train's preset (Table 4.2)."""
    import numpy as np

    from railbridge.assembly.wheels import wheel_table
    from railbridge.presets import load_train

    wheels = wheel_table(load_train(train_name))
    loads = scale_wheel_loads(train_name)
    if loads is None:
        raise InputError("train", train_name, "a test train of thesis Table 3.1")
    rail = wheels.rail == wheels.rail[0]
    p = np.asarray(loads)[rail]
    if rounding_kips is not None:
        p = np.round(p / (rounding_kips * KIP)) * rounding_kips * KIP
    return p, wheels.distance[rail]


#: Our reading of how the printed simple-span shears and moments were computed.
TABLE_3_12_RECONSTRUCTION = {"step_ft": 1.0, "rounding_kips": 0.1}


def table_3_12_rows(resolution: float = 0.0025) -> tuple[list[FieldRow], list[FieldRow]]:
    """Table 3.12 two ways: (regenerated, compared).

    *Regenerated*: the simple spans' shears and moments with the train stepped one foot at a
    time from the support and wheel loads rounded to 0.1 kip (:data:`TABLE_3_12_RECONSTRUCTION`).
    *Compared*: every printed value beside the rolling-load analysis the text describes
    (Table 3.1 wheel loads at the spacings of Table 4.2, rolled ``resolution`` m at a time over
    the simple, three- and four-span continuous chords).
    """
    block = field_tables()["table_3_12"]
    regenerated: list[FieldRow] = []
    compared: list[FieldRow] = []
    step = TABLE_3_12_RECONSTRUCTION["step_ft"] * 12.0 * INCH
    for bridge in block["bridges"]:
        line = StringerLine(tuple(s * INCH for s in bridge["spans_in"]))
        section = bridge["section_in"] * INCH
        for train in ("uppal1990-test-train-1", "uppal1990-test-train-2"):
            printed = bridge[train]
            case = f"train {train.rsplit('-', 1)[-1]}, {bridge['name']}"
            loads, distances = thesis_wheels(train)
            ours = rolling_envelope(line, section, loads, distances, resolution)
            if len(bridge["spans_in"]) == 1:
                grid = rolling_envelope(
                    line,
                    section,
                    *thesis_wheels(train, TABLE_3_12_RECONSTRUCTION["rounding_kips"]),
                    resolution=step,
                    wheels_at_section=False,
                )
                shear, moment = printed[0][0], printed[0][1]
                regenerated.append(
                    FieldRow(
                        "3.12",
                        case,
                        "shear",
                        "largest midspan shear, magnitude (1 ft steps, loads to 0.1 kip)",
                        "kips",
                        abs(shear),
                        round(max(-grid.shear_min, grid.shear_max) / KIP, 4),
                    )
                )
                regenerated.append(
                    FieldRow(
                        "3.12",
                        case,
                        "moment",
                        "largest midspan moment (1 ft steps, loads to 0.1 kip)",
                        "ft-kips",
                        moment,
                        round(grid.moment_max / (KIP * FOOT), 4),
                    )
                )
            compared.extend(_table_3_12_compared(case, printed, ours))
    return regenerated, compared


def _table_3_12_compared(case: str, printed: list[list[float]], ours: Any) -> list[FieldRow]:
    """Printed Table 3.12 values (thesis signs: downward deflection negative) beside our
    rolling-load envelope; shears by magnitude."""
    foot_kip = KIP * FOOT
    kip_in3 = KIP * INCH**3 * 1000.0  # the printed "in^3 x 1000 / EI" unit, kips
    shears = sorted((-ours.shear_min, ours.shear_max), reverse=True)
    if len(printed) == 1:
        extremes = [("largest", shears[0], ours.moment_max, -ours.deflection_max_times_ei)]
    else:
        extremes = [
            ("negative", shears[0], ours.moment_min, -ours.deflection_max_times_ei),
            ("positive", shears[1], ours.moment_max, -ours.deflection_min_times_ei),
        ]
    rows = []
    for values, (which, shear, moment, deflection) in zip(printed, extremes, strict=True):
        quantities = [
            ("shear", f"{which} midspan shear, magnitude", "kips", abs(values[0]), shear / KIP),
            ("moment", f"{which} midspan moment", "ft-kips", values[1], moment / foot_kip),
            (
                "deflection",
                f"{which} midspan EI x deflection / 1000 (down negative)",
                "kips in^3",
                values[2],
                deflection / kip_in3,
            ),
        ]
        for column, (label, inertia) in zip(
            ("deflection_mm", "deflection_mm_jack"), TABLE_3_12_INERTIA_IN4.items(), strict=True
        ):
            flexural_rigidity = TABLE_3_12_MODULUS_PSI * PSI * inertia * INCH**4
            quantities.append(
                (
                    column,
                    f"{which} midspan deflection, {label}, E = 1.75e6 psi (down negative)",
                    "mm",
                    values[3 if column == "deflection_mm" else 4],
                    deflection / flexural_rigidity * 1000.0,
                )
            )
        for column, quantity, unit, thesis, railbridge in quantities:
            if math.isnan(thesis):
                continue
            rows.append(
                FieldRow("3.12", case, column, quantity, unit, thesis, round(railbridge, 4))
            )
    return rows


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
