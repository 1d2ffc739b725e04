"""Exceptions raised by railbridge.

Every error that a user's input can cause is an :class:`InputError`: it names the field, the
value that was given and what is allowed, in one line, so that the command-line interface can
print it without a traceback.
"""

from __future__ import annotations

from typing import Any


class RailbridgeError(Exception):
    """Base class of every error railbridge raises on purpose."""


class InputError(RailbridgeError, ValueError):
    """A scenario, preset or argument value that railbridge cannot accept.

    Parameters
    ----------
    field:
        Dotted path of the offending field, e.g. ``"train.vehicles[2].body_mass"``.
    value:
        The value that was given.
    allowed:
        What would have been accepted, in words, e.g. ``"a positive mass"``.
    """

    def __init__(self, field: str, value: Any, allowed: str) -> None:
        self.field = field
        self.value = value
        self.allowed = allowed
        shown = field.encode("unicode_escape").decode("ascii")
        expected = allowed.encode("unicode_escape").decode("ascii")
        super().__init__(f"{shown}: got {value!r}; expected {expected}")

    def within(self, prefix: str) -> InputError:
        """The same error with ``prefix`` prepended to its field path."""
        field = f"{prefix}.{self.field}" if self.field else prefix
        return InputError(field, self.value, self.allowed)


class SimulationError(RailbridgeError):
    """A run that had to stop, e.g. because the solution became non-finite."""
