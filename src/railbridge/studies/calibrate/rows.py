"""The measured rows a calibration fits and predicts, and what is reported of them.

Rows of the thesis's tables (:func:`measured_rows`) or of ``railbridge field reduce``
output (:func:`reduced_rows`); a :class:`Prediction` beside each row (measured, the thesis's
prediction, railbridge's before and after calibration) and their mean absolute errors per
bridge and table (:func:`mean_absolute_errors`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from railbridge.errors import InputError
from railbridge.field.reduce import ReducedRecord, read_reduction
from railbridge.studies.calibrate_parameters import CRAWL_QUANTITIES, QUANTITIES
from railbridge.studies.trestle_effects import MPH
from railbridge.thesis.field_tables import field_tables

Array = NDArray[np.float64]
#: The speeds of the measured ratio rows (Tables 5.7A, 5.8A); 1 mph is the crawl reference.
SPEEDS = (10, 30, 50)
TRAIN = "uppal1990-test-train-2"
TABLES = {
    "dlf": "5.7A",
    "ddf": "5.8A",
    "trough": "5.4",
    "calib": "3.2",
    "rbm": "5.4",
    "peak": "5.8+5.4",
}
#: The rows of Table 5.4 at the speeds of the measured rows (its speed column is lost in the
#: OCR; Table 5.6 subtracts rows 1, 2, 4 and 5 at 1, 10, 30 and 50 mph; row 3 is left out).
TABLE_5_4_ROWS = {1: 0, 10: 1, 30: 3, 50: 4}

SIDES = ("left", "right")
#: The calibration tests' rows of Table 3.2 (displacement at midspan of the span under the
#: heaviest wheel load, 31.73 kips, at each rail) and the rails they were measured at: S3's
#: left rail alone (Figure 3.15), S2's average of both (Figure 3.16), fitted at each.
CALIBRATION_ROWS = {"s3": ("BDB span S3", ("left",)), "s2": ("ODB span S2", SIDES)}


@dataclass(frozen=True)
class Bridge:
    """One test span: its label, trestle preset, the key of its rows in the field tables and
    the index of the measured span in the trestle."""

    label: str
    preset: str
    table_key: str
    predicted_key: str
    span: int


BRIDGES: dict[str, Bridge] = {
    "s2": Bridge("S2", "uppal1990-open-deck-trestle", "uppal1990-open-deck-s2", "predicted_s2", 1),
    "s3": Bridge(
        "S3", "uppal1990-ballast-deck-trestle", "uppal1990-ballast-deck-s3", "predicted_s3", 1
    ),
}


@dataclass(frozen=True)
class Row:
    """One measured quantity: bridge key, quantity (``dlf``, ``ddf``, ``rbm`` or ``peak``),
    rail side and speed (mph; 1 for the crawl-speed ``rbm`` and ``peak``)."""

    bridge: str
    quantity: str
    side: str
    speed: float

    @property
    def table(self) -> str:
        """The thesis table the row comes from."""
        return TABLES[self.quantity]

    @property
    def group(self) -> str:
        """The bridge and table the errors are reported per, e.g. ``S2 5.8A``."""
        return f"{BRIDGES[self.bridge].label} {self.table}"

    def label(self) -> str:
        """E.g. ``S2 DDF left 50 mph`` (``S2 CALIB left`` for the standing calibration)."""
        speed = "" if self.quantity == "calib" else f" {self.speed:g} mph"
        return f"{BRIDGES[self.bridge].label} {self.quantity.upper()} {self.side}{speed}"


@dataclass(frozen=True)
class Measured:
    """A row's measured value and the thesis's prediction of it (NaN: none)."""

    row: Row
    measured: float
    thesis: float


def measured_rows(
    bridges: Sequence[str] = ("s2", "s3"),
    quantities: Sequence[str] = ("dlf", "ddf"),
    speeds: Sequence[int] = SPEEDS,
) -> list[Measured]:
    """The measured rows (:mod:`railbridge.studies.calibrate`) that exist (no NaN), with the
    thesis's values."""
    data = field_tables()
    found = []
    for key in bridges:
        bridge = BRIDGES[key]
        for quantity in quantities:
            offset = 1 if key == "s3" else 4
            if quantity == "trough":
                for speed in speeds:
                    rigid = data["table_5_4"]["rows"][TABLE_5_4_ROWS[speed]]
                    for index, side in enumerate(SIDES):
                        value = float(rigid[offset + index]) * 1e-3
                        found.append(Measured(Row(key, quantity, side, speed), value, math.nan))
                continue
            if quantity == "calib":
                case, sides = CALIBRATION_ROWS[key]
                test = {r["case"]: r for r in data["table_3_2"]["rows"]}[case]
                for side in sides:
                    value = float(test["deflection_mm"]) * 1e-3
                    found.append(Measured(Row(key, quantity, side, 0), value, math.nan))
                continue
            if quantity in CRAWL_QUANTITIES:
                rigid = data["table_5_4"]["rows"][TABLE_5_4_ROWS[1]]
                net = {int(r[0]): r for r in data["table_5_8"][bridge.table_key]}[1]
                for index, side in enumerate(SIDES):
                    value = float(rigid[offset + index])
                    if quantity == "peak":
                        value += float(net[1 + index])
                    row = Row(key, quantity, side, 1)
                    found.append(Measured(row, value * 1e-3, math.nan))
                continue
            block = data["table_5_7" if quantity == "dlf" else "table_5_8"]
            measured = {int(r[0]): r for r in block[bridge.table_key]}
            thesis = {int(r[0]): r for r in block[bridge.predicted_key]}
            for speed in speeds:
                for index, side in enumerate(SIDES):
                    value = measured[speed][1 + index] / measured[1][1 + index]
                    if math.isnan(value):
                        continue
                    predicted = thesis[speed][1 + index] / thesis[1][1 + index]
                    found.append(Measured(Row(key, quantity, side, speed), value, predicted))
    return found


#: The slowest record of ``--records`` is the crawl reference of the DLF and DDF rows; it
#: must be at most this speed (mph). The thesis's crawl runs were at 1 mph.
CRAWL_LIMIT_MPH = 5.0


def nearest_mph(speed: float) -> int:
    """``speed`` (mph) to the nearest whole mph, halves up."""
    return math.floor(speed + 0.5)


def reduced_rows(
    bridge: str,
    folders: Sequence[str | Path],
    quantities: Sequence[str] = QUANTITIES,
    location: str | None = None,
) -> list[Measured]:
    """The measured rows of ``railbridge field reduce`` output folders of one bridge, made as
    Tables 5.7A, 5.8A and 5.4 make them (no thesis prediction beside them).

    The slowest record (at most :data:`CRAWL_LIMIT_MPH`) is the crawl reference. Each other
    record, at the speed its reduction used (to 0.01 mph; no two at the same whole mph),
    gives per rail the DLF, the largest wheel load of its load channel over the crawl
    record's, the DDF, its displacement channel's net displacement over the crawl
    record's, and the ``trough``, its rigid-body movement (m) where it is not zero; the
    crawl record gives the rigid-body movement and the largest displacement (m) where they
    are not zero. Only
    the channels whose location starts with ``location`` are read, if it is given; a rail
    without the channel gives no row, one with two is refused."""
    if not folders:
        raise InputError("--records", [], "output folders of railbridge field reduce")
    records = sorted(
        (read_reduction(folder, "--records") for folder in folders), key=lambda r: r.speed
    )
    crawl, runs = records[0], records[1:]
    if crawl.speed / MPH > CRAWL_LIMIT_MPH:
        raise InputError(
            "--records",
            f"{crawl.folder} at {crawl.speed / MPH:.3g} mph",
            f"a crawl record (at most {CRAWL_LIMIT_MPH:g} mph) among them, the reference of "
            "the DLF and DDF",
        )

    def value(record: ReducedRecord, quantity: str, rail: int, key: str) -> float | None:
        channel = record.channel(quantity, rail, location, "--records")
        if channel is None:
            return None
        if quantity == "load":
            loads = record.wheel_loads.get(channel["channel"], [])
            return max(loads) if loads else None
        number: float | None = channel[key]
        return number

    found: list[Measured] = []
    crawl_keys = {"rbm": "rigid_body_movement_m", "peak": "maximum_m"}
    for quantity in (q for q in ("rbm", "peak") if q in quantities):
        for rail, side in ((1, "left"), (2, "right")):
            number = value(crawl, "displacement", rail, crawl_keys[quantity])
            if number is not None and number > 0.0:
                found.append(Measured(Row(bridge, quantity, side, 1), number, math.nan))
    seen: dict[int, Path] = {}
    for record in runs:
        mph = round(record.speed / MPH, 2)
        if nearest_mph(mph) in seen:
            raise InputError(
                "--records",
                f"{record.folder} at {mph:g} mph, and {seen[nearest_mph(mph)]}",
                "one record at each whole mph besides the crawl record",
            )
        seen[nearest_mph(mph)] = record.folder
        for rail, side in ((1, "left"), (2, "right")):
            pairs = {
                "dlf": (value(record, "load", rail, ""), value(crawl, "load", rail, "")),
                "ddf": (
                    value(record, "displacement", rail, "net_displacement_m"),
                    value(crawl, "displacement", rail, "net_displacement_m"),
                ),
                "trough": (value(record, "displacement", rail, "rigid_body_movement_m"), 1.0),
            }
            for quantity, (measured, reference) in pairs.items():
                if quantity == "trough" and not measured:
                    continue  # a record without a rigid-body movement gives no row
                if quantity in quantities and measured is not None and reference:
                    row = Row(bridge, quantity, side, mph)
                    found.append(Measured(row, measured / reference, math.nan))
    if not found:
        raise InputError("--records", [str(f) for f in folders], "records giving at least one row")
    return found


def parse_speeds(
    text: str, field_name: str, allowed: Sequence[int] | None = SPEEDS
) -> tuple[int, ...]:
    """``"10,30 mph"`` -> ``(10, 30)`` (whole mph, :func:`nearest_mph`); refuses a speed that
    has no measured row (of ``allowed``; any positive speed if it is None)."""
    body = text.strip()
    if body.endswith("mph"):
        body = body[:-3]
    try:
        speeds = tuple(nearest_mph(float(part)) for part in body.split(",") if part.strip())
    except (ValueError, OverflowError):
        raise InputError(field_name, text, 'speeds in mph, e.g. "10,30 mph"') from None
    if allowed is None:
        if not speeds or any(s <= 0 for s in speeds):
            raise InputError(field_name, text, 'positive speeds in mph, e.g. "10,30 mph"')
    elif not speeds or any(s not in allowed for s in speeds):
        raise InputError(field_name, text, f"speeds of the measured rows: {allowed} mph")
    return speeds


def json_number(value: float) -> float | None:
    """``value`` for JSON, which has no NaN: None where it is NaN (not estimated, no value)."""
    return None if math.isnan(value) else value


@dataclass(frozen=True)
class Prediction:
    """One row: measured, the thesis's prediction, railbridge's before (preset parameters)
    and after calibration."""

    row: Row
    measured: float
    thesis: float
    before: float
    after: float
    after_standard_error: float = math.nan
    """The standard error of ``after`` that the fitted (and carried) parameters' covariance
    implies (:func:`prediction_covariance`; NaN where the covariance is not estimated)."""

    def as_dict(self) -> dict[str, object]:
        """JSON-ready (NaN as None)."""
        return {
            "row": self.row.label(),
            "table": self.row.table,
            **{
                key: json_number(value)
                for key, value in (
                    ("measured", self.measured),
                    ("thesis", self.thesis),
                    ("before", self.before),
                    ("after", self.after),
                    ("after_standard_error", self.after_standard_error),
                )
            },
        }


def mean_absolute_errors(predictions: Sequence[Prediction]) -> dict[str, dict[str, float]]:
    """Per bridge and table (``"S2 5.8A"``): the mean absolute relative error (%) of the
    thesis, railbridge before and after over ``predictions`` (NaN: no value)."""
    groups: dict[str, list[Prediction]] = {}
    for p in predictions:
        groups.setdefault(p.row.group, []).append(p)
    result = {}
    for key, group in sorted(groups.items()):
        result[key] = {
            which: float(
                100.0 * np.mean([abs(getattr(p, which) / p.measured - 1.0) for p in group])
            )
            for which in ("thesis", "before", "after")
        }
    return result


def json_mean_absolute_errors(
    predictions: Sequence[Prediction],
) -> dict[str, dict[str, float | None]]:
    """:func:`mean_absolute_errors` with NaN (no thesis value) as None."""
    return {
        table: {k: json_number(v) for k, v in errors.items()}
        for table, errors in mean_absolute_errors(predictions).items()
    }
