"""``railbridge verify``: run the verification suite and print every case."""

from __future__ import annotations

import argparse
import json
from typing import Any

from railbridge.cli.paths import figure_file
from railbridge.verification.cases import run_all


def register(commands: Any) -> None:
    """Add the sub-command."""
    parser = commands.add_parser(
        "verify",
        help="run the verification suite (closed forms, converged references, invariants)",
    )
    parser.add_argument("--quick", action="store_true", help="fewer speed parameters")
    parser.add_argument("--json", action="store_true", help="print the cases as JSON")
    parser.add_argument("--plot", metavar="FILE.png", help="write the mesh-convergence plot")
    parser.set_defaults(handler=handle)


def handle(arguments: argparse.Namespace) -> int:
    """Check ``--plot``, run every case; exit 1 if any fails."""
    plot = figure_file("--plot", arguments.plot) if arguments.plot else None
    results = run_all(quick=arguments.quick)
    if arguments.json:
        print(
            json.dumps(
                [
                    {
                        "group": r.group,
                        "case": r.name,
                        "reference": r.reference,
                        "ours": float(r.ours),
                        "expected": float(r.expected),
                        "error": r.error,
                        "tolerance": r.tolerance,
                        "passed": r.passed,
                    }
                    for r in results
                ],
                indent=1,
            )
        )
    else:
        print(
            f"{'':4s} {'group':13s} {'case':62s} {'ours':>12s} {'reference':>12s}"
            f" {'error':>9s} {'tol':>7s}"
        )
        for r in results:
            print(
                f"{'ok' if r.passed else 'FAIL':4s} {r.group:13s} {r.name[:62]:62s}"
                f" {r.ours:12.6g} {r.expected:12.6g} {r.error:9.2e} {r.tolerance:7.0e}"
            )
        print(
            f"\n{sum(r.passed for r in results)} passed, "
            f"{sum(not r.passed for r in results)} failed"
        )
    if plot is not None:
        from railbridge.plotting.convergence import plot_mesh_convergence

        plot_mesh_convergence(plot)
        if not arguments.json:
            print(f"plot written to {plot}")
    return 0 if all(r.passed for r in results) else 1
