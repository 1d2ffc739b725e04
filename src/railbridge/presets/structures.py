"""Multi-span structures shipped as TOML data files with their sources (data/structures/).

``structure_presets()`` names them and ``load_structure(name)`` builds one; the file format
is that of :mod:`railbridge.io.structure_file`.
"""

from __future__ import annotations

import tomllib
from functools import cache
from importlib import resources
from typing import Any

from railbridge.errors import InputError
from railbridge.io.structure_file import structure_from_table
from railbridge.model.structure import Structure


@cache
def _tables() -> dict[str, dict[str, Any]]:
    folder = resources.files("railbridge.presets").joinpath("data", "structures")
    tables = {}
    for entry in sorted(folder.iterdir(), key=lambda item: item.name):
        if entry.name.endswith(".toml"):
            table = tomllib.loads(entry.read_text(encoding="utf-8"))
            tables[str(table["name"])] = table
    return tables


def structure_presets() -> dict[str, str]:
    """Every structure preset's name with its description."""
    return {name: str(table.get("description", "")) for name, table in _tables().items()}


def structure_table(name: str) -> dict[str, Any]:
    """A copy of the raw table of the structure preset ``name``."""
    tables = _tables()
    if name not in tables:
        raise InputError("structure", name, f"one of {', '.join(sorted(tables))}")
    import copy

    return copy.deepcopy(tables[name])


def load_structure(name: str) -> Structure:
    """The structure preset ``name``."""
    return structure_from_table(structure_table(name), where=name)
