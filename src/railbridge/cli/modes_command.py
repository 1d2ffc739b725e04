"""``railbridge modes``: eigenfrequencies and mode shapes of a multi-span structure."""

from __future__ import annotations

import argparse
import json
import tomllib
from pathlib import Path
from typing import Any

from railbridge.errors import InputError


def register(commands: Any) -> None:
    """Add the sub-command."""
    parser = commands.add_parser(
        "modes",
        help="eigenfrequencies and mode shapes of a structure",
        description="The lowest natural frequencies of a structure preset or a structure "
        "file (TOML, the [structure] table or a whole file of one), each with where its "
        "motion is: the chords (in phase or in opposition), the bents' caps, the rails.",
    )
    parser.add_argument("structure", help="a structure preset name or a TOML file")
    parser.add_argument("--count", type=int, default=6, help="how many modes (default 6)")
    parser.add_argument("--elements", type=int, help="beam elements per span (override)")
    parser.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    parser.set_defaults(handler=handle)


def _structure(value: str, elements: int | None) -> Any:
    from dataclasses import replace

    from railbridge.io.structure_file import structure_from_table
    from railbridge.presets.structures import load_structure, structure_presets

    if value in structure_presets():
        structure = load_structure(value)
    else:
        path = Path(value)
        if not path.is_file():
            names = ", ".join(sorted(structure_presets()))
            raise InputError("structure", value, f"a structure file or one of {names}")
        try:
            document = tomllib.loads(path.read_text(encoding="utf-8"))
        except (UnicodeDecodeError, tomllib.TOMLDecodeError) as error:
            raise InputError("structure", value, f"a UTF-8 TOML file ({error})") from None
        table = document.get("structure", document)
        structure = structure_from_table(table)
    if elements is not None:
        if elements < 1:
            raise InputError("--elements", elements, "a whole number of at least 1")
        structure = replace(structure, elements_per_span=(elements,))
    return structure


def describe(shape: Any, dofs: Any) -> str:
    """Where a mode's motion is: the block with the largest share of its squared amplitude."""
    import numpy as np

    energy = {block.name: float(np.sum(shape[block.slice()] ** 2)) for block in dofs.blocks}
    total = sum(energy.values()) or 1.0
    main = max(energy, key=lambda name: energy[name])
    words = main
    if main.startswith("chord") and "chord1" in energy and "chord2" in energy:
        one = shape[dofs.block("chord1").slice()]
        two = shape[dofs.block("chord2").slice()]
        if one.size == two.size and np.linalg.norm(one) > 0 and np.linalg.norm(two) > 0:
            correlation = float(one @ two / (np.linalg.norm(one) * np.linalg.norm(two)))
            if abs(correlation) > 0.9:
                words = "chords in phase" if correlation > 0 else "chords in opposition"
    return f"{words} ({100 * energy[main] / total:.0f} %)"


def handle(arguments: argparse.Namespace) -> int:
    """Build, solve the eigenproblem, print."""
    if arguments.count < 1:
        raise InputError("--count", arguments.count, "a whole number of at least 1")
    import numpy as np

    from railbridge.assembly.structure import (
        build_structure,
        check_linear,
        lowest_circular_frequencies,
    )

    structure = _structure(arguments.structure, arguments.elements)
    system = build_structure(structure)
    check_linear(system, "modes")
    omega, shapes = lowest_circular_frequencies(system.stiffness, system.mass, arguments.count)
    frequencies = omega / (2 * np.pi)
    rows = [
        {"mode": k + 1, "frequency_hz": float(f), "motion": describe(shapes[:, k], system.dofs)}
        for k, f in enumerate(frequencies)
    ]
    if arguments.json:
        print(
            json.dumps({"structure": structure.name, "dofs": system.size, "modes": rows}, indent=2)
        )
        return 0
    print(f"{structure.name}: {system.size} degrees of freedom")
    for row in rows:
        print(f"  mode {row['mode']:2d}  {row['frequency_hz']:9.3f} Hz  {row['motion']}")
    return 0
