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
