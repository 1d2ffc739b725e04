"""Units at the edges: every dimensional input is a string with a unit, parsed with pint.

The core works in SI (m, kg, s, N, Pa). Quantities in files and on the command line are
written like ``"138 in"``, ``"1.65e6 psi"``, ``"50 mph"``, ``"654.14 lbf*s^2/in"`` or SI.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import pint

from railbridge.errors import InputError

# The thesis's units, exactly in SI, for code that reads or prints its tables.
LBF = 4.4482216152605  # N
KIP = 1000.0 * LBF  # N
INCH = 0.0254  # m
FOOT = 12.0 * INCH  # m
PSI = LBF / INCH**2  # Pa
MM = 1e-3  # m
STANDARD_GRAVITY = 9.80665  # m/s², g of the accelerometers' "g"

#: Dimensions railbridge asks for, with the SI unit each is converted to.
DIMENSIONS: dict[str, tuple[str, str]] = {
    "length": ("[length]", "m"),
    "mass": ("[mass]", "kg"),
    "inertia": ("[mass] * [length] ** 2", "kg * m ** 2"),
    "stiffness": ("[force] / [length]", "N / m"),
    "damping": ("[force] * [time] / [length]", "N * s / m"),
    "pressure": ("[force] / [length] ** 2", "Pa"),
    "area": ("[length] ** 2", "m ** 2"),
    "second_moment": ("[length] ** 4", "m ** 4"),
    "density": ("[mass] / [length] ** 3", "kg / m ** 3"),
    "line_load": ("[force] / [length]", "N / m"),
    "speed": ("[length] / [time]", "m / s"),
    "time": ("[time]", "s"),
    "acceleration": ("[length] / [time] ** 2", "m / s ** 2"),
    "angle": ("", "rad"),
    "force": ("[force]", "N"),
    "flexural_rigidity": ("[force] * [length] ** 2", "N * m ** 2"),
    "mass_per_length": ("[mass] / [length]", "kg / m"),
    "angular_rate": ("1 / [time]", "rad / s"),
}

#: Example of each dimension, used in error messages.
EXAMPLES: dict[str, str] = {
    "length": "'138 in' or '3.5 m'",
    "mass": "'654.14 lbf*s^2/in' or '114500 kg'",
    "inertia": "'1.98e7 lbf*in*s^2' or '2.2e6 kg*m^2'",
    "stiffness": "'3324 lbf/in' or '5.8e5 N/m'",
    "damping": "'20 lbf*s/in' or '3500 N*s/m'",
    "pressure": "'1.65e6 psi' or '11.4 GPa'",
    "area": "'512 in^2' or '0.33 m^2'",
    "second_moment": "'7569.79 in^4' or '0.00315 m^4'",
    "density": "'0.034722 lbf/in^3 / (386.4 in/s^2)' or '960 kg/m^3'",
    "line_load": "'96 lbf/in' or '16.8 kN/m'",
    "speed": "'50 mph' or '22.35 m/s'",
    "time": "'1 ms' or '0.001 s'",
    "acceleration": "'386.4 in/s^2' or '9.81 m/s^2'",
    "angle": "'0.001 rad' or '0.05 deg'",
    "force": "'100 kN' or '22.5 kip'",
    "flexural_rigidity": "'8e9 N*m^2' or '2.8e12 lbf*in^2'",
    "mass_per_length": "'10000 kg/m' or '0.05 lbf*s^2/in^2'",
    "angular_rate": "'0.01 rad/s'",
}


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:  # type: ignore[type-arg]
    """The one unit registry railbridge uses: built once per process, and across processes
    loaded from pint's disk cache.

    Parsing pint's definition file takes a few tenths of a second at every process start (a
    sweep's workers and every script pay it); from the cache, a few hundredths. The cache is
    ``railbridge/pint`` in the user's cache folder (``$XDG_CACHE_HOME``, by default
    ``~/.cache``, on Linux). It is only a speed-up: when it cannot be used (no platformdirs,
    a folder that cannot be created or written, a damaged or half-written file), the registry
    is built without it.
    """
    try:
        import platformdirs  # installed with pint >= 0.24, which uses it for the same purpose

        folder = platformdirs.user_cache_path("railbridge", appauthor=False) / "pint"
        return pint.UnitRegistry(cache_folder=folder)
    except Exception:  # any failure of the cache: build the registry without it
        return pint.UnitRegistry()


def to_si(field: str, value: Any, dimension: str) -> float:
    """Parse ``value`` (a string with a unit) and return its magnitude in SI units.

    Raises :class:`~railbridge.errors.InputError` naming ``field`` when the value is not a
    quantity, has no unit, or has a unit of the wrong dimension.
    """
    wanted, unit = DIMENSIONS[dimension]
    example = EXAMPLES[dimension]
    if isinstance(value, bool) or not isinstance(value, str | int | float):
        raise InputError(field, value, f"a quantity with a unit, such as {example}")
    if isinstance(value, int | float):
        if dimension == "angle":
            return float(value)
        raise InputError(field, value, f"a quantity with a unit, such as {example}")
    ureg = registry()
    try:
        quantity: Any = ureg.Quantity(value)
    except Exception as error:  # pint raises several kinds of parse errors
        raise InputError(field, value, f"a quantity with a unit, such as {example}") from error
    if not isinstance(quantity, pint.Quantity):
        raise InputError(field, value, f"a quantity with a unit, such as {example}")
    if dimension == "angle":
        if not quantity.dimensionless:
            raise InputError(field, value, f"an angle, such as {example}")
        return float(quantity.to("rad").magnitude)
    if quantity.dimensionless:
        raise InputError(field, value, f"a quantity with a unit, such as {example}")
    if not quantity.check(wanted):
        raise InputError(
            field, value, f"a {dimension.replace('_', ' ')} ({wanted}), such as {example}"
        )
    return float(quantity.to(unit).magnitude)
