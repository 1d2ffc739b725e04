"""Write the bad-record corpus.

Run from the repository root: ``python tests/data/bad_records/make_corpus.py``.

``passage.csv`` is test train no. 2 crossing at exactly 30 mph, sampled at 500 Hz: one load
channel (left rail, gauge 1.577 m from the entry support) whose every wheel reads its
``(M_s + M_u) g`` through the shear circuit's triangular influence (half-width 4 in), so each
DLF is 1 and the speed 30 mph by construction. The other records are small and fail before
any passage is looked for. ``cases.toml`` lists, per case, the files, the extra options and
a piece of the one line each must give.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from railbridge.assembly.wheels import wheel_table
from railbridge.io.units import KIP
from railbridge.presets import load_train

HERE = Path(__file__).resolve().parent
MPH = 0.44704
GAUGE = 1.57734  # m
RATE = 500.0  # Hz
MAP = "channel,location,quantity,unit,sensitivity,position\nload_L,S-L,load,kips,0.10,1.57734 m\n"


def passage(train: str = "uppal1990-test-train-2", speed: float = 30 * MPH) -> np.ndarray:
    """time and load_L (mV) of a noiseless crossing, first axle at the span at t = 0."""
    wheels = wheel_table(load_train(train))
    static = wheels.static_loads(9.80665)
    time = np.arange(-0.5 * RATE, 5.0 * RATE) / RATE
    load = np.zeros_like(time)
    for wheel in np.flatnonzero(wheels.rail == 1):
        position = speed * time - wheels.distance[wheel]
        hat = np.clip(1.0 - np.abs(position - GAUGE) / (4 * 0.0254), 0.0, None)
        load += static[wheel] * hat
    return np.column_stack([time, load / KIP * 0.10])


def write(name: str, rows: np.ndarray, header: str = "time,load_L", fmt: str = "%.9g") -> None:
    np.savetxt(HERE / name, rows, delimiter=",", header=header, comments="", fmt=fmt)


def main() -> None:
    rows = passage()
    write("passage.csv", rows)
    (HERE / "channels.csv").write_text(MAP, encoding="utf-8")
    # Correct results: a byte-order mark (Excel's "CSV UTF-8") and float32 timestamps.
    text = (HERE / "passage.csv").read_text(encoding="utf-8")
    (HERE / "passage-bom.csv").write_text("\ufeff" + text, encoding="utf-8")
    single = rows.copy()
    single[:, 0] = (np.arange(rows.shape[0], dtype=np.float32) / np.float32(RATE)) - np.float32(0.5)
    lines = ["time,load_L"] + [f"{np.float32(t)!s},{v:.9g}" for t, v in single]
    (HERE / "passage-float32.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
    (HERE / "channels-bom.csv").write_text("\ufeff" + MAP, encoding="utf-8")
    # Small records that fail on their own.
    small = "time,load_L\n0,0.1\n0.002,0.2\n0.004,0.1\n0.006,0.0\n"
    files = {
        "time-nan.csv": small.replace("0.004,0.1", "nan,0.1"),
        "time-inf.csv": small.replace("0.004,0.1", "inf,0.1"),
        "time-empty.csv": small.replace("0.004,0.1", ",0.1"),
        "time-backwards.csv": small.replace("0.004,0.1", "0.001,0.1"),
        "time-missing-sample.csv": "time,load_L\n"
        + "".join(f"{0.002 * k:.3f},0.1\n" for k in range(8) if k != 4),
        "time-in-ms.csv": "time,load_L\n0,0.1\n2,0.2\n4,0.1\n6,0.0\n",
        "no-time-column.csv": "t,load_L\n0,0.1\n0.002,0.2\n0.004,0.1\n",
        "repeated-column.csv": "time,load_L,load_L\n0,0.1,1\n0.002,0.2,1\n0.004,0.1,1\n",
        "header-only.csv": "time,load_L\n",
        "two-rows.csv": "time,load_L\n0,0.1\n0.002,0.2\n",
        "text-cell.csv": small.replace("0.004,0.1", "0.004,abc"),
        "extra-cell.csv": small.replace("0.004,0.1", "0.004,0.1,7"),
        "too-short.csv": small,
        "map-short-row.csv": MAP.splitlines()[0] + "\nload_L,S-L,load\n",
        "map-long-row.csv": MAP.replace("1.57734 m", "1.57734 m,9"),
        "map-no-match.csv": MAP.replace("load_L,", "load_X,"),
        "map-sensitivity-inf.csv": MAP.replace(",0.10,", ",inf,"),
        "map-sensitivity-nan.csv": MAP.replace(",0.10,", ",nan,"),
        "map-sensitivity-zero.csv": MAP.replace(",0.10,", ",0,"),
        "map-sensitivity-negative.csv": MAP.replace(",0.10,", ",-0.1,"),
        "map-unit-expression.csv": MAP.replace(",kips,", ",9**9**9 kips,"),
        "map-unit-wrong.csv": MAP.replace(",kips,", ",mm,"),
        "map-quantity.csv": MAP.replace(",load,", ",strain,"),
        "map-position-inf.csv": MAP.replace("1.57734 m", "inf m"),
        "map-repeated-channel.csv": MAP + "load_L,S-R,load,kips,0.10,1.57734 m\n",
        "map-columns.csv": "name,quantity\nload_L,load\n",
        "map-displacement-only.csv": "channel,location,quantity,unit,sensitivity\n"
        "load_L,S-L,displacement,mm,0.14\n",
    }
    for name, content in files.items():
        (HERE / name).write_text(content, encoding="utf-8")
    (HERE / "record-latin1.csv").write_bytes("time,load_é\n0,0.1\n".encode("latin-1"))
    (HERE / "map-latin1.csv").write_bytes(MAP.replace("S-L", "S-é").encode("latin-1"))
    write("passage-train1.csv", passage("uppal1990-test-train-1"))


if __name__ == "__main__":
    main()
