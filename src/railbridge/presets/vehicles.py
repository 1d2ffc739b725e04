"""Vehicle presets and consists: single vehicles with their sources, coupled into trains.

Each vehicle preset is a TOML file in ``presets/data/vehicles/``::

    name = "freight-286k-loaded"
    description = "..."
    source = "..."                          # the references its numbers come from
    coupling = ["3.335 ft", "3.335 ft"]     # first axle to front coupler face, last axle to rear
    [vehicle]                               # a vehicle table (railbridge.io.rolling_stock_file)
    kind = "car-on-trucks"
    ...
    [sources]                               # the source of every number of [vehicle], by path;
    "vehicle.body_mass" = "..."             # "assumed: ..." with the reason where none is known

**Coupling.** Two coupled vehicles meet at their coupler faces, so the gap from the last axle
of one to the first axle of the next (the ``gap`` of :class:`~railbridge.model.train.Train`)
is the rear coupling length of the one ahead plus the front coupling length of the one
behind. A car's coupled gap to a car of its own kind is the sum of its two lengths; a
locomotive coupled to a car gets the sum of the locomotive's rear and the car's front.

The thesis's cars (the vehicles of the train presets ``uppal1990-test-train-1`` and ``-2``)
are vehicle presets too, by name (``uppal1990-train2-cn5608-locomotive``); their coupling
lengths are chosen to give the thesis's gaps back (``uppal1990-cars.toml``), so that the
consist of a thesis train's cars is that train.

A **consist** is a string such as ``"loco-6axle + 10 x freight-286k-loaded"``: vehicle
presets joined by ``+``, each with an optional count (``N x`` or ``N *``); whitespace does not
matter. :func:`consist_train` builds its :class:`~railbridge.model.train.Train`.
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Any

from railbridge.errors import InputError
from railbridge.io.rolling_stock_file import rolling_stock_from_table
from railbridge.io.units import to_si
from railbridge.model.train import MAX_VEHICLES, RollingStock, Train


@dataclass(frozen=True)
class VehiclePreset:
    """One vehicle preset: its vehicle table, coupling lengths (m) and sources."""

    name: str
    description: str
    source: str
    table: dict[str, Any]
    front_coupling: float
    """First axle to the front coupler face (m)."""
    rear_coupling: float
    """Last axle to the rear coupler face (m)."""
    sources: dict[str, str]
    """The source of each number of :attr:`table`, by its path (``"vehicle.body_mass"``)."""
    gravity: str = ""
    """The ``g`` the preset's masses were derived with, as written (``""``: standard)."""

    @property
    def coupled_gap(self) -> float:
        """The gap between two of these vehicles coupled (m)."""
        return self.rear_coupling + self.front_coupling


def _coupling(value: Any, where: str) -> tuple[float, float]:
    if not isinstance(value, list) or len(value) != 2:
        raise InputError(where, value, "two lengths [front, rear]")
    front, rear = (to_si(f"{where}[{i}]", item, "length") for i, item in enumerate(value))
    for index, length in enumerate((front, rear)):
        if not length >= 0.0:
            raise InputError(f"{where}[{index}]", value[index], "a length of 0 or more")
    return front, rear


def _thesis_cars(table: Mapping[str, Any]) -> list[VehiclePreset]:
    """The thesis's cars of ``uppal1990-cars.toml``: each a vehicle of a train preset."""
    from railbridge.presets import train_table

    presets = []
    for entry in table["cars"]:
        train = train_table(entry["train"])
        vehicle = dict(train["vehicles"][entry["vehicle"]])
        vehicle.pop("gap", None)
        front, rear = _coupling(entry["coupling"], f"{entry['name']}.coupling")
        presets.append(
            VehiclePreset(
                name=entry["name"],
                description=f"{vehicle['name']} ({entry['description']}; {entry['train']})",
                source=train["source"],
                table={"vehicle": vehicle},
                front_coupling=front,
                rear_coupling=rear,
                sources={"coupling": entry["coupling_source"]},
                gravity=table["gravity"],
            )
        )
    return presets


@lru_cache(maxsize=1)
def _catalog() -> dict[str, VehiclePreset]:
    """Every vehicle preset by name, read once per process (nothing mutates them)."""
    presets: dict[str, VehiclePreset] = {}
    folder = resources.files("railbridge.presets").joinpath("data", "vehicles")
    for entry in sorted(folder.iterdir(), key=lambda item: item.name):
        if not entry.name.endswith(".toml"):
            continue
        table = tomllib.loads(entry.read_text(encoding="utf-8"))
        if "cars" in table:
            found = _thesis_cars(table)
        else:
            front, rear = _coupling(table["coupling"], f"{table['name']}.coupling")
            found = [
                VehiclePreset(
                    name=table["name"],
                    description=table["description"],
                    source=table["source"],
                    table={"vehicle": table["vehicle"]},
                    front_coupling=front,
                    rear_coupling=rear,
                    sources=dict(table["sources"]),
                )
            ]
        for preset in found:
            presets[preset.name] = preset
    return presets


def vehicle_presets() -> list[VehiclePreset]:
    """Every vehicle preset, in name order."""
    return [preset for _, preset in sorted(_catalog().items())]


def vehicle_preset(name: str, where: str = "vehicle") -> VehiclePreset:
    """The vehicle preset ``name``; else one line naming ``where`` and the known names."""
    catalog = _catalog()
    if name not in catalog:
        raise InputError(where, name, f"one of the vehicle presets ({', '.join(sorted(catalog))})")
    return catalog[name]


@lru_cache(maxsize=64)
def load_vehicle(name: str) -> RollingStock:
    """The vehicle of preset ``name`` (see :func:`vehicle_presets`)."""
    preset = vehicle_preset(name)
    return rolling_stock_from_table(preset.table["vehicle"], f"vehicle preset {name}.vehicle")


#: One term of a consist: an optional count (anything number-like, checked after) and a name.
_TERM = re.compile(r"^(?:(?P<count>-?\d[\d.eE-]*)\s*[xX*]\s*)?(?P<name>[A-Za-z][A-Za-z0-9._-]*)$")


def parse_consist(text: Any, where: str = "consist") -> list[tuple[int, str]]:
    """``[(count, preset name), ...]`` of a consist string, front first.

    Refused in one line naming ``where``: anything but a string, an empty term (``""``,
    ``"+ +"``), a count that is not a whole number from 1 (``0 x``, ``-3 x``, ``1e9 x``), an
    unknown preset (the line lists the known ones), and more than
    :data:`~railbridge.model.train.MAX_VEHICLES` vehicles in all (counted before anything is
    built).
    """
    form = "vehicle presets joined by '+', each 'NAME' or 'N x NAME', e.g. 'loco-6axle + 10 x "
    form += "freight-286k-loaded'"
    if not isinstance(text, str) or not text.strip():
        raise InputError(where, text, form)
    terms: list[tuple[int, str]] = []
    for part in text.split("+"):
        match = _TERM.match(part.strip())
        if match is None:
            raise InputError(where, text, f"{form} (not {part.strip()!r})")
        count_text, name = match.group("count"), match.group("name")
        count = int(count_text) if count_text is not None and count_text.isdigit() else None
        if count_text is None:
            count = 1
        if count is None or not 1 <= count <= MAX_VEHICLES:
            raise InputError(
                where, text, f"a count from 1 to {MAX_VEHICLES} before 'x' (not {count_text!r})"
            )
        vehicle_preset(name, where)
        terms.append((count, name))
    total = sum(count for count, _ in terms)
    if total > MAX_VEHICLES:
        raise InputError(
            where, text, f"at most {MAX_VEHICLES} vehicles in all (this consist has {total})"
        )
    return terms


def consist_train(text: Any, where: str = "consist") -> Train:
    """The :class:`~railbridge.model.train.Train` of a consist string (see
    :func:`parse_consist`), its gaps from the presets' coupling lengths (module docstring)."""
    terms = parse_consist(text, where)
    vehicles: list[RollingStock] = []
    gaps: list[float] = []
    previous: VehiclePreset | None = None
    for count, name in terms:
        preset = vehicle_preset(name, where)
        vehicle = load_vehicle(name)
        for _ in range(count):
            if previous is not None:
                gaps.append(previous.rear_coupling + preset.front_coupling)
            vehicles.append(vehicle)
            previous = preset
    label = " + ".join(name if count == 1 else f"{count} x {name}" for count, name in terms)
    return Train(name=label, vehicles=tuple(vehicles), gaps=tuple(gaps))


__all__ = [
    "VehiclePreset",
    "consist_train",
    "load_vehicle",
    "parse_consist",
    "vehicle_preset",
    "vehicle_presets",
]
