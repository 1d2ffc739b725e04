"""Progress of a long command on standard error.

On a terminal one line is redrawn with ``\\r``; anywhere else (a log file, a pipe, CI) a line
is printed each time another tenth of the work is done, so that logs hold no carriage
returns and still show that the command is alive.
"""

from __future__ import annotations

import sys
from typing import TextIO


class Progress:
    """A progress report labelled ``label`` (e.g. ``"running"``)."""

    def __init__(self, label: str, stream: TextIO | None = None) -> None:
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.terminal = self.stream.isatty()
        self.tenths = 0

    def __call__(self, fraction: float, text: str | None = None) -> None:
        """Report ``fraction`` (0 to 1) of the work done, as ``text`` or a percentage."""
        if self.terminal:
            shown = text if text is not None else f"{100 * fraction:5.1f} %"
            end = "" if fraction < 1 else "\n"
            print(f"\r{self.label}: {shown}", end=end, file=self.stream, flush=True)
            return
        tenths = int(10 * fraction + 1e-9)
        if tenths > self.tenths:
            self.tenths = tenths
            shown = text if text is not None else f"{100 * fraction:3.0f} %"
            print(f"{self.label}: {shown}", file=self.stream, flush=True)

    def count(self, done: int, total: int) -> None:
        """Report ``done`` of ``total`` runs."""
        self(done / max(total, 1), f"{done}/{total} runs")
