"""The strict quantity grammar of ``to_si``: what it accepts, and one line for the rest.

Expected values come from the exact definitions of the units (1 in = 0.0254 m, 1 lbf =
4.4482216152605 N, 1 mph = 0.44704 m/s, 1 deg = pi/180 rad); the tolerance of 1e-12 is
floating-point rounding of one or two multiplications.
"""

from __future__ import annotations

import math
import time
from typing import Any

import pytest

from railbridge.errors import InputError
from railbridge.io.units import INCH, KIP, LBF, MAX_LENGTH, to_si

MPH = 0.44704


@pytest.mark.parametrize(
    ("text", "dimension", "expected"),
    [
        ("50 mph", "speed", 50 * MPH),
        ("22.35 m/s", "speed", 22.35),
        ("654.14 lbf*s^2/in", "mass", 654.14 * LBF / INCH),
        ("1 (lbf*s^2)/in", "mass", LBF / INCH),
        ("1.98e7 lbf*in*s^2", "inertia", 1.98e7 * LBF * INCH),
        ("7569.79 in^4", "second_moment", 7569.79 * INCH**4),
        ("512 in**2", "area", 512 * INCH**2),
        # the presets' unit weight over the thesis's g (card 1)
        ("0.034722 lbf/in^3 / (386.4 in/s^2)", "density", 0.034722 * LBF / INCH**4 / 386.4),
        # the field tools' span lengths, feet and inches
        ("11 ft + 6 in", "length", 138 * INCH),
        ("2.5e-3 s", "time", 0.0025),
        (".5 m", "length", 0.5),
        ("+3 in", "length", 3 * INCH),
        ("-1 in", "length", -INCH),  # the sign is the model's to judge
        ("50mph", "speed", 50 * MPH),
        ("  50 mph ", "speed", 50 * MPH),
        ("0.05 deg", "angle", 0.05 * math.pi / 180),
        ("0.001", "angle", 0.001),
        ("1 g0", "acceleration", 9.80665),
        ("1 kip", "force", KIP),
    ],
)
def test_accepted_quantities(text: str, dimension: str, expected: float) -> None:
    assert to_si("field", text, dimension) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    ("value", "dimension", "reason"),
    [
        ("13,4 m/s", "speed", "a decimal point, not a comma"),  # was read as 134 m/s
        ("30 mph 2", "speed", "nothing after the unit"),  # was read as 60 mph
        ("mph", "speed", "a number first"),  # was read as 1 mph
        ("9**9**9 mph", "speed", "a plain number"),  # hung the process
        ("1 mph**9**9", "speed", "nothing after the unit"),
        ("1 mph^99", "speed", "an exponent of at most 12"),
        ("1 m^2.5", "area", "a whole-number exponent"),
        ("1 ((((m))))", "length", "levels of parentheses"),
        ("1e999 m", "length", "a finite number"),
        ("nan mph", "speed", "a finite number"),
        ("inf mph", "speed", "a finite number"),
        ("1e308 km", "length", "a finite quantity"),  # finite as written, not in SI
        ("1 m + 2 s", "length", "terms of one dimension"),
        ("1 m / (0 s)", "speed", "a divisor other than zero"),
        ("1 foo", "length", "units pint knows"),
        ("13;4 m", "length", "found ';'"),
        ("1 0.5 m", "length", "nothing after the unit"),
        ("1 " + "m*" * MAX_LENGTH + "m", "length", "characters"),
        ("50 kg", "speed", "a speed"),
        ("", "speed", "a number and a unit"),
        ("50", "speed", "a number and a unit"),
        (50, "speed", "a number and a unit"),
        (True, "length", "a number and a unit"),
        (["50 mph"], "speed", "a number and a unit"),
        (float("nan"), "angle", "a number and a unit"),
    ],
)
def test_refused_quantities_get_one_line(value: Any, dimension: str, reason: str) -> None:
    started = time.monotonic()
    with pytest.raises(InputError) as raised:
        to_si("run.speed", value, dimension)
    # A token check, not an evaluator: even '9**9**9' is refused at once (1 s is generous).
    assert time.monotonic() - started < 1.0
    message = str(raised.value)
    assert raised.value.field == "run.speed"
    assert "\n" not in message
    assert reason in message, message
