"""Build model objects from plain tables (parsed TOML), with units and field paths in errors."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from railbridge.errors import InputError
from railbridge.io.units import to_si
from railbridge.model.span import Span
from railbridge.model.train import MAX_VEHICLES, RollingStock, Train
from railbridge.model.vehicle import Vehicle

#: Fields of a vehicle table and their dimensions.
VEHICLE_FIELDS: dict[str, str] = {
    "body_mass": "mass",
    "pitch_inertia": "inertia",
    "roll_inertia": "inertia",
    "contact_half_gauge": "length",
    "wheel_stiffness": "stiffness",
    "sprung_mass_per_wheel": "mass",
    "unsprung_mass_per_wheel": "mass",
}
#: Optional vehicle fields and their dimensions.
VEHICLE_OPTIONAL: dict[str, str] = {
    "wheel_damping": "damping",
    "truck_half_spacing": "length",
    "axle_half_spacing": "length",
    "primary_stiffness": "stiffness",
    "secondary_stiffness": "stiffness",
}
#: Fields of a span table and their dimensions ("" for plain numbers).
SPAN_FIELDS: dict[str, str] = {
    "length": "length",
    "elastic_modulus": "pressure",
    "moment_of_inertia": "second_moment",
    "area": "area",
    "density": "density",
    "deck_load": "line_load",
    "chord_spacing": "length",
}


def _check_keys(table: Mapping[str, Any], allowed: set[str], where: str) -> None:
    for key in table:
        if key not in allowed:
            raise InputError(
                f"{where}.{key}" if where else key,
                table[key],
                f"one of the known fields ({', '.join(sorted(allowed))})",
            )


def _require(table: Mapping[str, Any], key: str, where: str) -> Any:
    if key not in table:
        raise InputError(f"{where}.{key}" if where else key, "(missing)", "a value")
    return table[key]


def _path(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key


def _located(error: InputError, table: Mapping[str, Any], where: str) -> InputError:
    """``error`` from a model class, re-addressed to ``where`` with the value as written."""
    base = error.field.split("[")[0].split(".")[0]
    value = table.get(base, error.value) if base == error.field else error.value
    return InputError(_path(where, error.field), value, error.allowed)


def vehicle_from_table(table: Mapping[str, Any], where: str) -> Vehicle:
    """A :class:`Vehicle` from a table of quantities.

    Give either ``truck_half_spacing`` and ``axle_half_spacing`` (the thesis's four-axle
    vehicle) or ``axle_offsets`` (a list of lengths from front to rear, relative to the centre
    of mass). Give ``wheel_stiffness``, or ``primary_stiffness`` and ``secondary_stiffness``
    in series (Eq. 4.1).
    """
    if not isinstance(table, Mapping):
        raise InputError(where, table, "a table of vehicle fields")
    allowed = {"name", "gap", "count", "axle_offsets", *VEHICLE_FIELDS, *VEHICLE_OPTIONAL}
    _check_keys(table, allowed, where)
    values: dict[str, Any] = {}
    stiffness_given = "wheel_stiffness" in table
    series_given = "primary_stiffness" in table or "secondary_stiffness" in table
    if stiffness_given and series_given:
        raise InputError(
            _path(where, "wheel_stiffness"),
            table["wheel_stiffness"],
            "either wheel_stiffness or primary_stiffness and secondary_stiffness, not both",
        )
    for key, dimension in VEHICLE_FIELDS.items():
        if key == "wheel_stiffness" and series_given:
            continue
        values[key] = to_si(_path(where, key), _require(table, key, where), dimension)
    if series_given:
        from railbridge.model.vehicle import series_stiffness

        primary = to_si(
            _path(where, "primary_stiffness"),
            _require(table, "primary_stiffness", where),
            "stiffness",
        )
        secondary = to_si(
            _path(where, "secondary_stiffness"),
            _require(table, "secondary_stiffness", where),
            "stiffness",
        )
        try:
            values["wheel_stiffness"] = series_stiffness(primary, secondary)
        except InputError as error:
            raise _located(error, table, where) from None
    if "wheel_damping" in table:
        values["wheel_damping"] = to_si(
            _path(where, "wheel_damping"), table["wheel_damping"], "damping"
        )
    name = str(table.get("name", where))
    try:
        if "axle_offsets" in table:
            spacing = [key for key in ("truck_half_spacing", "axle_half_spacing") if key in table]
            if spacing:
                raise InputError(
                    _path(where, spacing[0]),
                    table[spacing[0]],
                    "nothing beside axle_offsets (give axle_offsets, or truck_half_spacing "
                    "and axle_half_spacing, not both)",
                )
            offsets = table["axle_offsets"]
            if not isinstance(offsets, list):
                raise InputError(_path(where, "axle_offsets"), offsets, "a list of lengths")
            values["axle_offsets"] = tuple(
                to_si(f"{_path(where, 'axle_offsets')}[{i}]", item, "length")
                for i, item in enumerate(offsets)
            )
            return Vehicle(name=name, **values)
        truck = to_si(
            _path(where, "truck_half_spacing"),
            _require(table, "truck_half_spacing", where),
            "length",
        )
        axle = to_si(
            _path(where, "axle_half_spacing"),
            _require(table, "axle_half_spacing", where),
            "length",
        )
        return Vehicle.four_axle(
            name=name, truck_half_spacing=truck, axle_half_spacing=axle, **values
        )
    except InputError as error:
        if error.field.startswith(where):
            raise
        raise _located(error, table, where) from None


def train_from_table(
    table: Mapping[str, Any],
    where: str = "train",
    vehicle: Callable[[Mapping[str, Any], str], RollingStock] = vehicle_from_table,
) -> Train:
    """A :class:`Train` from ``{"name": ..., "vehicles": [vehicle tables]}``.

    Each vehicle table may give ``gap`` (from the last axle of the vehicle ahead; required for
    every vehicle but the first) and ``count`` (that many copies in a row, each ``gap`` behind
    the one before). ``vehicle`` reads one table: the thesis's rigid car by default; a
    crossing's vehicles of every kind with
    :func:`~railbridge.io.rolling_stock_file.rolling_stock_from_table`.
    """
    vehicles_table = _require(table, "vehicles", where)
    if not isinstance(vehicles_table, list) or not vehicles_table:
        raise InputError(f"{where}.vehicles", vehicles_table, "a list of one or more vehicles")
    vehicles: list[RollingStock] = []
    gaps: list[float] = []
    for index, entry in enumerate(vehicles_table):
        here = f"{where}.vehicles[{index}]"
        built = vehicle(entry, here)
        count = entry.get("count", 1)
        room = MAX_VEHICLES - len(vehicles)
        if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= room:
            raise InputError(
                f"{here}.count",
                count,
                f"a whole number from 1 to {room} (a train has at most {MAX_VEHICLES} vehicles)",
            )
        gap = None
        if "gap" in entry:
            gap = to_si(f"{here}.gap", entry["gap"], "length")
        for _copy in range(count):
            if vehicles:
                if gap is None:
                    raise InputError(f"{here}.gap", "(missing)", "the gap to the vehicle ahead")
                gaps.append(gap)
            elif count == 1 and gap not in (None, 0.0):
                raise InputError(f"{here}.gap", entry["gap"], "0 or nothing for the first vehicle")
            vehicles.append(built)
    try:
        return Train(
            name=str(table.get("name", "train")), vehicles=tuple(vehicles), gaps=tuple(gaps)
        )
    except InputError as error:
        raise error.within(where) from None


def span_from_table(table: Mapping[str, Any], where: str = "bridge") -> Span:
    """A :class:`Span` from a table of quantities (see the preset files for the fields)."""
    allowed = {
        "name",
        "description",
        "source",
        "segments",
        "damping_ratio",
        "rail_offsets",
        "deck",
        "variants",
        *SPAN_FIELDS,
    }
    _check_keys(table, allowed, where)
    values: dict[str, Any] = {
        key: to_si(_path(where, key), _require(table, key, where), dimension)
        for key, dimension in SPAN_FIELDS.items()
    }
    offsets = _require(table, "rail_offsets", where)
    if not isinstance(offsets, list) or len(offsets) != 2:
        raise InputError(f"{where}.rail_offsets", offsets, "two lengths [rail 1, rail 2]")
    values["rail_offsets"] = tuple(
        to_si(f"{where}.rail_offsets[{i}]", item, "length") for i, item in enumerate(offsets)
    )
    ratio = _require(table, "damping_ratio", where)
    if isinstance(ratio, bool) or not isinstance(ratio, int | float):
        raise InputError(f"{where}.damping_ratio", ratio, "a fraction of critical, e.g. 0.062")
    values["damping_ratio"] = float(ratio)
    try:
        return Span(
            name=str(table.get("name", "span")),
            segments=_require(table, "segments", where),
            deck=table.get("deck", "open"),
            **values,
        )
    except InputError as error:
        raise _located(error, table, where) from None
