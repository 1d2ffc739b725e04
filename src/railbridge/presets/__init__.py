"""The thesis's trains and spans, shipped as TOML data files with their sources.

``list_presets()`` names them; ``load_train(name)`` and ``load_span(name)`` build them. Each
file may define named *variants*: other readings of the same source (for example the values
printed in a table where they differ from the program's data cards).

A preset may state the ``gravity`` its values were computed with (the thesis's presets:
``386.4 in/s^2``, the g of its program). Scenario files that use the preset run with that g
unless they give ``run.gravity`` (see :func:`preset_gravity`).
"""

from __future__ import annotations

import copy
import re
import tomllib
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Any, Literal

from railbridge.errors import InputError
from railbridge.io.builders import span_from_table, train_from_table
from railbridge.model.span import Span
from railbridge.model.train import Train

Kind = Literal["train", "bridge"]


@dataclass(frozen=True)
class Preset:
    """One named preset: its kind, description, source and raw table."""

    name: str
    kind: Kind
    description: str
    source: str
    table: dict[str, Any]
    gravity: str = ""
    """The ``g`` the preset's values were computed with, as written (``""``: none stated)."""


def _apply(table: dict[str, Any], path: str, value: Any) -> None:
    parts = re.findall(r"[^.\[\]]+|\[\d+\]", path)
    target: Any = table
    for part in parts[:-1]:
        target = target[int(part[1:-1])] if part.startswith("[") else target[part]
    last = parts[-1]
    if last.startswith("["):
        target[int(last[1:-1])] = value
    else:
        target[last] = value


def _catalog() -> dict[str, Preset]:
    """Every preset by name, read from the package's files once per process (a sweep builds
    thousands of scenarios from the same presets; nothing mutates the catalog or its tables:
    callers that change a table get a deep copy, :func:`train_table`, :func:`span_table`)."""
    return _read_catalog()


@lru_cache(maxsize=1)
def _read_catalog() -> dict[str, Preset]:
    presets: dict[str, Preset] = {}
    folder = resources.files("railbridge.presets").joinpath("data")
    for entry in sorted(folder.iterdir(), key=lambda item: item.name):
        if not entry.name.endswith(".toml"):
            continue
        table = tomllib.loads(entry.read_text(encoding="utf-8"))
        kind: Kind = "train" if "vehicles" in table else "bridge"
        variants = table.pop("variants", [])
        gravity = str(table.pop("gravity", ""))
        base = Preset(
            name=table["name"],
            kind=kind,
            description=table.get("description", ""),
            source=table.get("source", ""),
            table=table,
            gravity=gravity,
        )
        presets[base.name] = base
        for variant in variants:
            varied = copy.deepcopy(table)
            for path, value in variant.get("set", {}).items():
                _apply(varied, path, value)
            varied["name"] = variant["name"]
            presets[variant["name"]] = Preset(
                name=variant["name"],
                kind=kind,
                description=variant.get("description", ""),
                source=base.source,
                table=varied,
                gravity=gravity,
            )
    return presets


def list_presets() -> list[Preset]:
    """Every preset, trains and bridges, base presets and their variants."""
    return list(_catalog().values())


def _find(name: str, kind: Kind) -> Preset:
    catalog = {key: preset for key, preset in _catalog().items() if preset.kind == kind}
    if name not in catalog:
        allowed = f"one of the {kind} presets ({', '.join(sorted(catalog))})"
        if kind == "train" and isinstance(name, str) and ("+" in name or _is_vehicle(name)):
            allowed += (
                "; vehicle presets and consists run over a [structure] (a crossing scenario, "
                "docs/vehicles.md)"
            )
        raise InputError(kind, name, allowed)
    return catalog[name]


def _is_vehicle(name: str) -> bool:
    """Whether ``name`` is a vehicle preset (:mod:`railbridge.presets.vehicles`)."""
    from railbridge.presets.vehicles import vehicle_presets

    return any(preset.name == name for preset in vehicle_presets())


def load_train(name: str) -> Train:
    """The train preset ``name`` (see :func:`list_presets`)."""
    return train_from_table(_find(name, "train").table, where=f"train preset {name}")


def load_span(name: str) -> Span:
    """The bridge span preset ``name`` (see :func:`list_presets`)."""
    table = dict(_find(name, "bridge").table)
    return span_from_table(table, where=f"bridge preset {name}")


def preset_gravity(name: str, kind: Kind) -> str:
    """The ``g`` that preset ``name`` states, as written (``""`` if none or no such preset)."""
    preset = _catalog().get(name)
    return preset.gravity if preset is not None and preset.kind == kind else ""


def train_table(name: str) -> dict[str, Any]:
    """A copy of the raw table of train preset ``name`` (for scenario files that modify it)."""
    return copy.deepcopy(_find(name, "train").table)


def span_table(name: str) -> dict[str, Any]:
    """A copy of the raw table of bridge preset ``name``."""
    return copy.deepcopy(_find(name, "bridge").table)


__all__ = [
    "Preset",
    "list_presets",
    "load_span",
    "load_train",
    "preset_gravity",
    "span_table",
    "train_table",
]
