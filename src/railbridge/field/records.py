"""Train-pass records: a documented CSV format with a channel map (thesis Appendix A2).

A **record** is a CSV file whose first column is ``time`` (seconds, uniformly sampled) and
whose other columns are channels in millivolts, named as in the channel map.

A **channel map** is a CSV file with one row per channel and the columns ``channel`` (the
record's column name), ``location`` (e.g. ``S2-L``: span S2, left rail), ``quantity``
(``load``, ``displacement`` or ``acceleration``), ``unit`` (``kips``, ``mm`` or ``g``, or any
unit pint knows of that quantity), ``sensitivity`` (mV per unit, as in Appendix A2) and,
optionally, ``position`` (the gauge's distance from the span's entry support, with a unit,
for load channels).

Both files are UTF-8 text; a byte-order mark (as Excel writes it) is skipped. The record is
read by numpy's C parser straight into one float64 array (no Python object per cell): a
record takes its array's size in memory, less than the file's. Its time column must be
finite, increasing and uniform; the steps may jitter by the resolution of float32 timestamps
(see :func:`read_record`), and the time is then rebuilt exactly uniform.

Conversion to engineering units divides by the sensitivity, converts to SI, and removes the
zero offset: the median of the record before the first wheel reaches the gauges.
"""

from __future__ import annotations

import csv
import math
import re
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from railbridge.errors import InputError
from railbridge.io.units import to_si

QUANTITIES = {"load": "force", "displacement": "length", "acceleration": "acceleration"}
UNIT_ALIASES = {"kips": "kip", "g": "g0"}
#: A channel map's unit: unit names joined by ``*`` or ``/``, each with an optional one-digit
#: exponent (``kips``, ``mm``, ``g``, ``in/s^2``); never a number, so never an expression
#: for pint to evaluate.
UNIT_NAME = re.compile(
    r"[^\W\d]\w*(\s*(\^|\*\*)\s*-?\d)?(\s*[*/]\s*[^\W\d]\w*(\s*(\^|\*\*)\s*-?\d)?)*"
)
MAP_COLUMNS = ("channel", "location", "quantity", "unit", "sensitivity")
EXTRA = " cells beyond the header"  # the csv module's key for them (no column has this name)
#: Half-width of the shear-load circuit's influence zone (Section 3.4.1: "a few inches").
CIRCUIT_HALF_WIDTH = 4 * 0.0254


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
        return np.asarray(millivolts, dtype=float) * (self.si_per_unit() / self.sensitivity)

    def si_per_unit(self) -> float:
        """One of the channel's units in SI (e.g. 4448.2 N for ``kips``)."""
        field = f"channel {self.name}.unit"
        if not UNIT_NAME.fullmatch(self.unit):
            raise InputError(field, self.unit, "a unit name such as kips, mm, g or in/s^2")
        unit = UNIT_ALIASES.get(self.unit, self.unit)
        try:
            return to_si(field, f"1 {unit}", QUANTITIES[self.quantity])
        except InputError as error:
            raise InputError(field, self.unit, error.allowed) from None


def read_text(path: str | Path, field: str) -> str:
    """The text of a UTF-8 file (a leading byte-order mark dropped); one line naming
    ``field`` if it cannot be read or is not UTF-8."""
    file = Path(path)
    try:
        return file.read_text(encoding="utf-8-sig")
    except OSError as error:
        raise InputError(field, str(file), f"a readable file ({error.strerror})") from None
    except UnicodeDecodeError as error:
        raise InputError(field, str(file), _not_utf8(error)) from None


def _not_utf8(error: UnicodeDecodeError) -> str:
    byte = error.object[error.start : error.start + 1].hex()
    return f"a UTF-8 text file (byte 0x{byte} at offset {error.start} is not UTF-8)"


def read_channel_map(path: str | Path) -> list[Channel]:
    """Read and check a channel map: every row complete, every sensitivity a positive finite
    number, every unit a unit of the row's quantity, no channel named twice."""
    text = read_text(path, "--channels")
    rows = list(csv.DictReader(text.splitlines(), restkey=EXTRA))
    if not rows or not set(MAP_COLUMNS) <= set(rows[0]):
        raise InputError(
            "--channels", str(path), f"a CSV with columns {', '.join(sorted(MAP_COLUMNS))}"
        )
    channels = []
    names: set[str] = set()
    for number, row in enumerate(rows, start=2):
        where = f"channel map line {number}"
        extra = len(row.pop(EXTRA, None) or ())
        if extra or any(value is None for value in row.values()):
            cells = sum(value is not None for value in row.values()) + extra
            columns = ", ".join(str(key) for key in row)
            raise InputError(where, f"{cells} cells", f"one cell per column ({columns})")
        name = row["channel"].strip()
        if not name or name in names:
            raise InputError(f"{where}.channel", name, "a channel name not used before")
        names.add(name)
        quantity = row["quantity"].strip().lower()
        if quantity not in QUANTITIES:
            raise InputError(
                f"{where}.quantity", row["quantity"], "load, displacement or acceleration"
            )
        try:
            sensitivity = float(row["sensitivity"])
        except ValueError:
            raise InputError(f"{where}.sensitivity", row["sensitivity"], "mV per unit") from None
        if not (math.isfinite(sensitivity) and sensitivity > 0.0):
            raise InputError(
                f"{where}.sensitivity", row["sensitivity"], "a positive, finite mV per unit"
            )
        position_text = (row.get("position") or "").strip()
        position = to_si(f"{where}.position", position_text, "length") if position_text else None
        if position is not None and not math.isfinite(position):
            raise InputError(f"{where}.position", position_text, "a finite length")
        channel = Channel(
            name, row["location"].strip(), quantity, row["unit"].strip(), sensitivity, position
        )
        channel.si_per_unit()  # checks the unit now, with the channel in the message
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
    """Read a record; check that its time is finite, increasing and uniformly sampled (at
    ``rate`` Hz, if given).

    A step may differ from the median step by ``max(1e-6 dt, 4 ulp)``, ``ulp`` the spacing
    of float32 numbers at the record's largest time: a logger that keeps time in float32
    (24 bits, about 7.2 digits) stores each time within half a spacing and, written to 7
    significant digits, within one, so a step is off by up to two; twice that is allowed,
    but never more than a quarter of a step. The time is then rebuilt exactly uniform from
    its first value and its mean step.
    """
    file = Path(path)
    header_line = read_first_line(file, "RECORD")
    header = [name.strip() for name in next(csv.reader([header_line]), [])]
    if not header or header[0].lower() != "time":
        raise InputError("RECORD", str(file), "a CSV whose first column is 'time' (s)")
    repeated = sorted({name for name in header if header.count(name) > 1})
    if repeated:
        raise InputError("RECORD", ", ".join(repeated), "column names used once each")
    if rate is not None and not (math.isfinite(rate) and rate > 0.0):
        raise InputError("--rate", rate, "a positive sampling rate (Hz)")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "input contained no data": said below
            data = np.loadtxt(
                file,
                delimiter=",",
                skiprows=1,
                dtype=np.float64,
                encoding="utf-8-sig",
                quotechar='"',
                ndmin=2,
            )
    except UnicodeDecodeError as error:
        raise InputError("RECORD", str(file), _not_utf8(error)) from None
    except ValueError as error:  # a cell that is not a number, a row of the wrong length
        raise InputError("RECORD", str(file), _first_bad_cell(file, header, error)) from None
    if data.shape[0] and data.shape[1] != len(header):
        raise InputError("RECORD", str(file), f"{len(header)} cells per line, as in its header")
    if data.shape[0] < 3:
        raise InputError("RECORD", str(file), "at least three rows of samples")
    time = _uniform_time(data[:, 0], rate)
    channels = {name: data[:, index] for index, name in enumerate(header) if index > 0}
    return Record(time=time, channels=channels)


def read_first_line(file: Path, field: str) -> str:
    """The first line of ``file`` (UTF-8, byte-order mark dropped), checked as
    :func:`read_text` does."""
    try:
        with file.open(encoding="utf-8-sig", newline="") as stream:
            return stream.readline()
    except OSError as error:
        raise InputError(field, str(file), f"a readable file ({error.strerror})") from None
    except UnicodeDecodeError as error:
        raise InputError(field, str(file), _not_utf8(error)) from None


def _first_bad_cell(file: Path, header: list[str], error: ValueError) -> str:
    """What is wrong where, found by reading the file again line by line (only after the
    fast parser has failed)."""
    with file.open(encoding="utf-8-sig", newline="") as stream:
        reader = csv.reader(stream)
        next(reader, None)
        for number, row in enumerate(reader, start=2):
            if not row:
                continue
            if len(row) != len(header):
                return (
                    f"{len(header)} cells per line, as in its header (line {number} has {len(row)})"
                )
            for name, cell in zip(header, row, strict=True):
                try:
                    float(cell)
                except ValueError:
                    return f"numbers in every cell (line {number}, {name}: {cell!r})"
    return f"a CSV of numbers ({error})"


def _uniform_time(time: NDArray[np.float64], rate: float | None) -> NDArray[np.float64]:
    """The checked, exactly uniform time (see :func:`read_record`)."""
    finite = np.isfinite(time)
    if not finite.all():
        row = int(np.argmin(finite))
        raise InputError(f"RECORD line {row + 2}.time", float(time[row]), "a finite time (s)")
    steps = np.diff(time)
    backwards = steps <= 0.0
    if backwards.any():
        row = int(np.argmax(backwards)) + 1
        raise InputError(
            f"RECORD line {row + 2}.time",
            float(time[row]),
            f"a time after line {row + 1}'s {float(time[row - 1])!r} (increasing)",
        )
    step = float(np.median(steps))
    resolution = 4.0 * float(np.spacing(np.float32(np.max(np.abs(time[[0, -1]])))))
    tolerance = min(max(1e-6 * step, resolution), 0.25 * step)
    uneven = np.abs(steps - step) > tolerance
    if uneven.any():
        row = int(np.argmax(uneven)) + 1
        raise InputError(
            f"RECORD line {row + 2}.time",
            float(time[row]),
            f"uniform sampling: {float(time[row - 1]) + step!r} (steps of {step:.6g} s, "
            f"within {tolerance:.2g} s)",
        )
    count = time.size
    mean_step = float(time[-1] - time[0]) / (count - 1)
    if rate is not None and abs(1.0 / mean_step - rate) > 1e-3 * rate:
        raise InputError("--rate", rate, f"the record's sampling rate ({1.0 / mean_step:.6g} Hz)")
    return float(time[0]) + mean_step * np.arange(count, dtype=np.float64)
