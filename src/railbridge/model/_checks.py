"""Small validation helpers shared by the frozen model dataclasses."""

from __future__ import annotations

import math

from railbridge.errors import InputError


def finite(field: str, value: float) -> float:
    """Return ``value`` as a float if it is a finite real number."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(field, value, "a real number")
    if not math.isfinite(value):
        raise InputError(field, value, "a finite number")
    return float(value)


def positive(field: str, value: float) -> float:
    """Return ``value`` if it is finite and strictly positive."""
    number = finite(field, value)
    if number <= 0.0:
        raise InputError(field, value, "a value greater than zero")
    return number


def non_negative(field: str, value: float) -> float:
    """Return ``value`` if it is finite and not negative."""
    number = finite(field, value)
    if number < 0.0:
        raise InputError(field, value, "a value of zero or more")
    return number


def integer_at_least(field: str, value: int, minimum: int) -> int:
    """Return ``value`` if it is an integer no smaller than ``minimum``."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(field, value, f"a whole number of at least {minimum}")
    if value < minimum:
        raise InputError(field, value, f"a whole number of at least {minimum}")
    return value


def check_rail_offsets(offsets: tuple[float, ...], spacing: float) -> tuple[float, float]:
    """``(d_n, d_f)``: two distances of the rails from chord 1, each from 0 to ``spacing``
    (Eq. 4.14), as floats."""
    values = tuple(offsets)
    if len(values) != 2:
        raise InputError("rail_offsets", values, "two distances (rail 1, rail 2)")
    for index, offset in enumerate(values):
        value = finite(f"rail_offsets[{index}]", offset)
        if not 0.0 <= value <= spacing:
            raise InputError(f"rail_offsets[{index}]", offset, f"a distance from 0 to {spacing} m")
    return float(values[0]), float(values[1])
