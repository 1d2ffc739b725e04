"""Vehicle tables (parsed TOML) of every kind a crossing takes, with units and field paths.

One reader, :func:`rolling_stock_from_table`, turns a table into the model object of
:mod:`railbridge.model.rolling_stock` (or the thesis's rigid car) by its ``kind``:

* ``"car-on-trucks"``: a body on ``[[trucks]]`` of kind ``"bogie"`` or ``"three-piece"``
  (with ``spring_nest``, ``adapter`` and optional ``wedges`` tables); one ``[[trucks]]``
  table serves every truck centre, or give one per centre;
* ``"moving-force"``: ``axle_loads`` at ``axle_offsets`` or ``axle_spacings``;
* ``"moving-oscillator"``: a sprung mass over an unsprung axle;
* ``"rigid-car"`` or no ``kind``: the thesis's car, read by
  :func:`railbridge.io.builders.vehicle_from_table`.

The vehicle presets (:mod:`railbridge.presets.vehicles`) are tables of this form, so a user
can copy one into a scenario's ``[[train.vehicles]]`` and change it. Every unknown key, at
any depth, and every value a model class refuses is one :class:`InputError` naming its path
in the file (``train.vehicles[0].trucks[1].wedges.friction_coefficient``). A car that
cannot carry its own weight (a spring compressed past its travel, a wheel that would lift)
is refused here too, on rigid track under standard gravity, before any run.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from railbridge.errors import InputError
from railbridge.io.builders import _check_keys, _located, _path, _require, vehicle_from_table
from railbridge.io.units import STANDARD_GRAVITY, to_si
from railbridge.model.rolling_stock import (
    Bogie,
    CarOnTrucks,
    FrictionWedges,
    MovingForce,
    MovingOscillator,
    Suspension,
    ThreePieceTruck,
    Truck,
)
from railbridge.model.train import RollingStock, Train

if TYPE_CHECKING:
    from railbridge.assembly.vehicles import VehicleBlock

#: The kinds of vehicle table.
KINDS = ("car-on-trucks", "moving-force", "moving-oscillator", "rigid-car")
#: The kinds of truck table.
TRUCK_KINDS = ("bogie", "three-piece")
#: Keys of a train's vehicle entry that belong to the train, not to the vehicle.
TRAIN_ENTRY_KEYS = {"gap", "count"}

SUSPENSION_FIELDS = {"stiffness": "stiffness", "damping": "damping", "travel": "length"}
WEDGE_FIELDS = {
    "friction_coefficient": "",
    "angle": "angle",
    "spring_stiffness": "stiffness",
    "control": "",
    "stick_stiffness": "stiffness",
}
BOGIE_FIELDS = {
    "frame_mass": "mass",
    "frame_pitch_inertia": "inertia",
    "frame_roll_inertia": "inertia",
    "wheelset_mass": "mass",
    "secondary_half_spacing": "length",
}
THREE_PIECE_FIELDS = {
    "side_frame_mass": "mass",
    "side_frame_pitch_inertia": "inertia",
    "bolster_mass": "mass",
    "wheelset_mass": "mass",
    "nest_half_spacing": "length",
}
CAR_FIELDS = {
    "body_mass": "mass",
    "body_pitch_inertia": "inertia",
    "body_roll_inertia": "inertia",
}
OSCILLATOR_FIELDS = {
    "sprung_mass": "mass",
    "unsprung_mass": "mass",
    "stiffness": "stiffness",
    "damping": "damping",
}
#: Fields with a default, by table kind.
_OPTIONAL = {"damping", "travel", "control", "stick_stiffness", "wheel_radius",
             "contact_half_gauge"}  # fmt: skip

T = TypeVar("T")


def _table(value: Any, where: str, what: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise InputError(where, value, what)
    return value


def _quantities(
    table: Mapping[str, Any], fields: Mapping[str, str], where: str
) -> dict[str, float]:
    """Every field of ``fields`` in SI (a missing field without a default is an error)."""
    values: dict[str, float] = {}
    for key, dimension in fields.items():
        if key not in table:
            if key in _OPTIONAL:
                continue
            _require(table, key, where)
        values[key] = to_si(_path(where, key), table[key], dimension)
    return values


def _lengths(table: Mapping[str, Any], key: str, where: str) -> tuple[float, ...]:
    """The list of lengths under ``key``."""
    return _list(table, key, where, "length")


def _list(table: Mapping[str, Any], key: str, where: str, dimension: str) -> tuple[float, ...]:
    """The list of ``dimension`` quantities under ``key``, in SI (one or more)."""
    items = _require(table, key, where)
    here = _path(where, key)
    if not isinstance(items, list) or not items:
        raise InputError(here, items, f"a list of one or more quantities ({dimension})")
    return tuple(to_si(f"{here}[{i}]", item, dimension) for i, item in enumerate(items))


def _built(build: Callable[[], T], table: Mapping[str, Any], where: str) -> T:
    """``build()``, with a model class's error re-addressed to ``where`` (value as written)."""
    try:
        return build()
    except InputError as error:
        if error.field.startswith(where):
            raise
        raise _located(error, table, where) from None


def suspension_from_table(value: Any, where: str) -> Suspension:
    """A :class:`Suspension` from ``{stiffness, damping = 0, travel = none}``."""
    table = _table(value, where, "a table with stiffness (and damping, travel)")
    _check_keys(table, set(SUSPENSION_FIELDS), where)
    values = _quantities(table, SUSPENSION_FIELDS, where)
    return _built(lambda: Suspension(**values), table, where)


def wedges_from_table(value: Any, where: str) -> FrictionWedges:
    """The :class:`FrictionWedges` of one side: ``friction_coefficient`` (a number),
    ``angle``, ``spring_stiffness``, and optionally ``control`` and ``stick_stiffness``."""
    table = _table(value, where, "a table of friction wedges")
    _check_keys(table, set(WEDGE_FIELDS), where)
    mu = _require(table, "friction_coefficient", where)
    if isinstance(mu, bool) or not isinstance(mu, int | float):
        raise InputError(_path(where, "friction_coefficient"), mu, "a number from 0 to below 1")
    units = {key: dim for key, dim in WEDGE_FIELDS.items() if dim}
    values: dict[str, Any] = {**_quantities(table, units, where), "friction_coefficient": mu}
    if "control" in table:
        values["control"] = table["control"]
    return _built(lambda: FrictionWedges(**values), table, where)


def truck_from_table(value: Any, where: str) -> Truck:
    """A :class:`Bogie` (``kind = "bogie"``) or a :class:`ThreePieceTruck`
    (``kind = "three-piece"``)."""
    table = _table(value, where, "a table of truck fields")
    kind = _require(table, "kind", where)
    common = {"kind", "axle_offsets", "wheel_radius"}
    values: dict[str, Any] = {}
    if kind == "bogie":
        _check_keys(table, common | set(BOGIE_FIELDS) | {"primary", "secondary"}, where)
        values = dict(_quantities(table, BOGIE_FIELDS, where))
        for key in ("primary", "secondary"):
            values[key] = suspension_from_table(_require(table, key, where), _path(where, key))
        cls: type[Bogie] | type[ThreePieceTruck] = Bogie
    elif kind == "three-piece":
        allowed = common | set(THREE_PIECE_FIELDS) | {"spring_nest", "adapter", "wedges"}
        _check_keys(table, allowed, where)
        values = dict(_quantities(table, THREE_PIECE_FIELDS, where))
        for key in ("spring_nest", "adapter"):
            values[key] = suspension_from_table(_require(table, key, where), _path(where, key))
        wedges = table.get("wedges")
        values["wedges"] = None if wedges is None else wedges_from_table(
            wedges, _path(where, "wedges"))  # fmt: skip
        cls = ThreePieceTruck
    else:
        raise InputError(_path(where, "kind"), kind, f"one of {', '.join(TRUCK_KINDS)}")
    values["axle_offsets"] = _lengths(table, "axle_offsets", where)
    if "wheel_radius" in table:
        values["wheel_radius"] = to_si(_path(where, "wheel_radius"), table["wheel_radius"],
                                       "length")  # fmt: skip
    return _built(lambda: cls(**values), table, where)


def _car_on_trucks(table: Mapping[str, Any], where: str, name: str) -> CarOnTrucks:
    allowed = {"kind", "name", "category", "truck_offsets", "trucks", "contact_half_gauge"}
    _check_keys(table, allowed | set(CAR_FIELDS) | TRAIN_ENTRY_KEYS, where)
    values: dict[str, Any] = _quantities(table, CAR_FIELDS, where)
    centres = _lengths(table, "truck_offsets", where)
    trucks_table = _require(table, "trucks", where)
    here = _path(where, "trucks")
    if not isinstance(trucks_table, list) or len(trucks_table) not in (1, len(centres)):
        raise InputError(
            here,
            trucks_table,
            f"a list of one [[trucks]] table (for every centre) or {len(centres)} (one per "
            "centre of truck_offsets)",
        )
    built = [truck_from_table(entry, f"{here}[{i}]") for i, entry in enumerate(trucks_table)]
    values["trucks"] = tuple(built * len(centres) if len(built) == 1 else built)
    values["truck_offsets"] = centres
    if "contact_half_gauge" in table:
        values["contact_half_gauge"] = to_si(
            _path(where, "contact_half_gauge"), table["contact_half_gauge"], "length"
        )
    category = table.get("category", "car")
    if not isinstance(category, str):
        raise InputError(_path(where, "category"), category, "a label, e.g. 'locomotive'")
    return _built(lambda: CarOnTrucks(name=name, kind=category, **values), table, where)


def _moving_force(table: Mapping[str, Any], where: str, name: str) -> MovingForce:
    allowed = {"kind", "name", "axle_loads", "axle_offsets", "axle_spacings"}
    _check_keys(table, allowed | TRAIN_ENTRY_KEYS, where)
    loads = _list(table, "axle_loads", where, "force")
    if ("axle_offsets" in table) == ("axle_spacings" in table):
        raise InputError(
            _path(where, "axle_offsets"),
            table.get("axle_offsets", "(missing)"),
            "either axle_offsets (front to rear) or axle_spacings (between axles), one of them",
        )
    if "axle_offsets" in table:
        offsets = _lengths(table, "axle_offsets", where)
    else:
        spacings = _lengths(table, "axle_spacings", where)
        offsets = tuple(-sum(spacings[:i]) for i in range(len(spacings) + 1))
        if len(offsets) != len(loads):
            raise InputError(
                _path(where, "axle_spacings"),
                table["axle_spacings"],
                f"{len(loads) - 1} spacings, one fewer than the axle loads",
            )
    return _built(lambda: MovingForce(name, loads, offsets), table, where)


def _moving_oscillator(table: Mapping[str, Any], where: str, name: str) -> MovingOscillator:
    allowed = {"kind", "name", "contact_half_gauge", *OSCILLATOR_FIELDS}
    _check_keys(table, allowed | TRAIN_ENTRY_KEYS, where)
    values: dict[str, Any] = _quantities(table, OSCILLATOR_FIELDS, where)
    if "contact_half_gauge" in table:
        values["contact_half_gauge"] = to_si(
            _path(where, "contact_half_gauge"), table["contact_half_gauge"], "length"
        )
    return _built(lambda: MovingOscillator(name=name, **values), table, where)


def rolling_stock_from_table(value: Any, where: str) -> RollingStock:
    """The vehicle of one table, by its ``kind`` (see the module), checked to carry its own
    weight on rigid track."""
    table = _table(value, where, "a table of vehicle fields")
    kind = table.get("kind", "rigid-car")
    name = str(table.get("name", where))
    if kind == "rigid-car":
        rigid = {key: item for key, item in table.items() if key != "kind"}
        return vehicle_from_table(rigid, where)
    vehicle: RollingStock
    if kind == "car-on-trucks":
        vehicle = _car_on_trucks(table, where, name)
    elif kind == "moving-force":
        vehicle = _moving_force(table, where, name)
    elif kind == "moving-oscillator":
        vehicle = _moving_oscillator(table, where, name)
    else:
        raise InputError(_path(where, "kind"), kind, f"one of {', '.join(KINDS)}")
    check_carries_weight(vehicle, table, where)
    return vehicle


_LABEL = re.compile(r"^truck(\d+)/(?:side\d+/(nest|secondary)|axle\d+/rail\d+/(adapter|primary))$")
_SPRING_KEY = {"nest": "spring_nest", "secondary": "secondary", "adapter": "adapter",
               "primary": "primary"}  # fmt: skip


def check_carries_weight(vehicle: RollingStock, table: Mapping[str, Any], where: str) -> None:
    """Build ``vehicle``'s block under standard gravity (its static state on rigid track) and
    re-address a refusal (a spring past its travel, a wheel that would lift, a body nothing
    holds up) to the table's path: ``where.trucks[1].spring_nest.travel``."""
    try:
        static_block(vehicle, STANDARD_GRAVITY)
    except InputError as error:
        field = error.field.removeprefix("train.vehicles[0]").removeprefix(".")
        label = field.removesuffix(".travel")
        match = _LABEL.match(label)
        if match is None or not field.endswith(".travel"):
            raise InputError(where, error.value, error.allowed) from None
        trucks = table.get("trucks", [])
        count = len(trucks) if isinstance(trucks, list) else 1
        number = int(match.group(1)) - 1 if count > 1 else 0
        spring = _SPRING_KEY[match.group(2) or match.group(3)]
        path = f"{where}.trucks[{number}].{spring}.travel"
        written = trucks[number][spring].get("travel", error.value)  # the value as written
        raise InputError(path, written, error.allowed) from None


def static_block(vehicle: RollingStock, gravity: float) -> VehicleBlock:
    """``vehicle`` alone as a block (:func:`railbridge.assembly.vehicles.vehicle_blocks`):
    its static state on rigid track solved, or the assembly's refusal."""
    from railbridge.assembly.vehicles import vehicle_blocks

    return vehicle_blocks(Train(name="vehicle", vehicles=(vehicle,), gaps=()), gravity)[0]


def vehicle_weight(vehicle: RollingStock, gravity: float = STANDARD_GRAVITY) -> float:
    """The sum of ``vehicle``'s static wheel loads on rigid track (N): its weight."""
    return math.fsum(row.static_load for row in static_block(vehicle, gravity).wheels)
