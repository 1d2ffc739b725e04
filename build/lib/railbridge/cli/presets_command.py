"""``railbridge presets``: list the shipped trains and spans."""

from __future__ import annotations

import argparse
import json
from typing import Any

from railbridge.presets import list_presets


def register(commands: Any) -> None:
    """Add the sub-command."""
    parser = commands.add_parser("presets", help="list the preset trains and bridge spans")
    parser.add_argument("--json", action="store_true", help="print a JSON list")
    parser.set_defaults(handler=handle)


def handle(arguments: argparse.Namespace) -> int:
    """List presets."""
    presets = list_presets()
    if arguments.json:
        print(
            json.dumps(
                [
                    {
                        "name": p.name,
                        "kind": p.kind,
                        "description": p.description,
                        "source": p.source,
                    }
                    for p in presets
                ],
                indent=2,
            )
        )
        return 0
    for kind, title in (("bridge", "Bridge spans"), ("train", "Trains")):
        print(f"{title}:")
        for preset in presets:
            if preset.kind == kind:
                print(f"  {preset.name:42s} {preset.description}")
    return 0
