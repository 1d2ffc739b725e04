"""Train-pass records: a documented CSV format with a channel map (thesis Appendix A2).

A **record** is a CSV file whose first column is ``time`` (seconds, uniformly sampled) and
whose other columns are channels in millivolts, named as in the channel map.

A **channel map** is a CSV file with one row per channel and the columns ``channel`` (the
record's column name), ``location`` (e.g. ``S2-L``: span S2, left rail), ``quantity``
(``load``, ``displacement`` or ``acceleration``), ``unit`` (``kips``, ``mm`` or ``g``, or any
unit pint knows of that quantity), ``sensitivity`` (mV per unit, as in Appendix A2) and,
optionally, ``position`` (the gauge's distance from the span's entry support, with a unit,
for load channels).

Conversion to engineering units divides by the sensitivity, converts to SI, and removes the
zero offset: the median of the record before the first wheel reaches the gauges.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from railbridge.errors import InputError
from railbridge.io.units import to_si

QUANTITIES = {"load": "force", "displacement": "length", "acceleration": "acceleration"}
UNIT_ALIASES = {"kips": "kip", "g": "g0"}


@dataclass(frozen=True)
class Channel:
    """One channel of a channel map."""

    name: str
    location: str
    quantity: str
    unit: str
    sensitivity: float  # mV per unit
    position: float | None  # m from the entry support (load channels)

    def to_si(self, millivolts: NDArray[np.float64]) -> NDArray[np.float64]:
        """Millivolts to SI units (N, m, m/s²)."""
        unit = UNIT_ALIASES.get(self.unit, self.unit)
        scale = to_si(f"channel {self.name}.unit", f"1 {unit}", QUANTITIES[self.quantity])
        return np.asarray(millivolts, dtype=float) / self.sensitivity * scale


def read_channel_map(path: str | Path) -> list[Channel]:
    """Read and check a channel map."""
    file = Path(path)
    try:
        text = file.read_text(encoding="utf-8")
    except OSError as error:
        raise InputError("--channels", str(file), f"a readable file ({error.strerror})") from None
    rows = list(csv.DictReader(text.splitlines()))
    needed = {"channel", "location", "quantity", "unit", "sensitivity"}
    if not rows or not needed <= set(rows[0]):
        raise InputError("--channels", str(file), f"a CSV with columns {', '.join(sorted(needed))}")
    channels = []
    for number, row in enumerate(rows, start=2):
        where = f"channel map line {number}"
        quantity = row["quantity"].strip().lower()
        if quantity not in QUANTITIES:
            raise InputError(
                f"{where}.quantity", row["quantity"], "load, displacement or acceleration"
            )
        try:
            sensitivity = float(row["sensitivity"])
        except ValueError:
            raise InputError(f"{where}.sensitivity", row["sensitivity"], "mV per unit") from None
        if not sensitivity > 0.0:
            raise InputError(f"{where}.sensitivity", sensitivity, "a positive mV per unit")
        position_text = (row.get("position") or "").strip()
        position = to_si(f"{where}.position", position_text, "length") if position_text else None
        channel = Channel(
            row["channel"].strip(),
            row["location"].strip(),
            quantity,
            row["unit"].strip(),
            sensitivity,
            position,
        )
        channel.to_si(np.zeros(1))  # checks the unit now, with the line in the message
        channels.append(channel)
    return channels


@dataclass(frozen=True)
class Record:
    """A record in millivolts: uniform time and one array per channel."""

    time: NDArray[np.float64]
    channels: dict[str, NDArray[np.float64]]

    @property
    def time_step(self) -> float:
        """The sampling interval."""
        return float(self.time[1] - self.time[0])


def read_record(path: str | Path, rate: float | None = None) -> Record:
    """Read a record; check that it is uniformly sampled (at ``rate`` Hz, if given)."""
    file = Path(path)
    try:
        text = file.read_text(encoding="utf-8")
    except OSError as error:
        raise InputError("RECORD", str(file), f"a readable file ({error.strerror})") from None
    reader = csv.reader(text.splitlines())
    header = next(reader, None)
    if not header or header[0].strip().lower() != "time":
        raise InputError("RECORD", str(file), "a CSV whose first column is 'time' (s)")
    try:
        data = np.array([[float(value) for value in row] for row in reader if row], dtype=float)
    except ValueError as error:
        raise InputError("RECORD", str(file), f"numbers in every cell ({error})") from None
    if data.ndim != 2 or data.shape[0] < 3 or data.shape[1] != len(header):
        raise InputError("RECORD", str(file), "at least three rows with a value in every column")
    time = data[:, 0]
    steps = np.diff(time)
    if np.any(steps <= 0) or np.ptp(steps) > 1e-6 * abs(steps.mean()):
        raise InputError("RECORD.time", "non-uniform", "a uniformly sampled, increasing time")
    if rate is not None and abs(1.0 / steps.mean() - rate) > 1e-3 * rate:
        raise InputError(
            "--rate", rate, f"the record's sampling rate ({1.0 / steps.mean():.6g} Hz)"
        )
    channels = {name.strip(): data[:, index] for index, name in enumerate(header) if index > 0}
    return Record(time=time, channels=channels)
