"""The memory a run needs, estimated before anything is allocated, and the limit it must fit.

A run stores, for every time step, the displacement, velocity and acceleration of every degree
of freedom, every wheel's load and the span's static displacements and nodal loads; the
summary then works on arrays of steps × wheels. Before stepping, the set-up forms dense
matrices of the whole coupled system (degrees of freedom squared). So the memory grows

* with the number of steps (a short time step, a slow or long train),
* with the square of the vehicles (more degrees of freedom and wheels per step, and more steps
  for the longer train to cross), and
* with the square of the segments (the dense set-up).

:func:`check_budget` refuses, in one line, a run whose estimate is above the limit: by default
80 % of the memory available when the run starts (``MemAvailable`` of ``/proc/meminfo``, else
``os.sysconf``, else 8 GiB), or the size in the environment variable
``RAILBRIDGE_MEMORY_LIMIT`` (e.g. ``"4 GiB"``, ``"500 MB"``, a number of bytes, or ``"none"``
for no limit). The coefficients were measured (peak resident memory of ``simulate`` and the
summary; see docs/speed.md, "Memory and limits"), and the estimate is meant to be a little
above the measurement.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

from railbridge.errors import InputError
from railbridge.model.scenario import Scenario

#: Environment variable that sets the memory limit.
ENVIRONMENT = "RAILBRIDGE_MEMORY_LIMIT"
#: Share of the available memory a run may use by default.
FRACTION = 0.8
#: Limit when the available memory cannot be read.
FALLBACK = 8 * 2**30
#: Bytes of a float.
FLOAT = 8
#: Dense matrices of dofs² floats alive at the peak of the set-up (measured: 7.7 for the fast
#: solver at 1,000 segments, 12.5 for the reference solver, which re-forms them every step).
DENSE_MATRICES = {"fast": 10, "reference": 14}


@dataclass(frozen=True)
class Estimate:
    """The memory of one run, in bytes, and what it is made of."""

    steps: int
    dofs: int
    wheels: int
    per_step: int
    """Bytes stored (and worked on by the summary) per time step."""
    dense: int
    """Bytes of the dense set-up matrices."""

    @property
    def histories(self) -> int:
        """Bytes of the stored histories: ``(steps + 1) × per_step``."""
        return (self.steps + 1) * self.per_step

    @property
    def total(self) -> int:
        """Estimated peak bytes of the run."""
        return self.histories + self.dense


def _steps(scenario: Scenario) -> int:
    """The run's steps, as its formulation will count them (without building it)."""
    if scenario.fidelity == "dytmopn-1990":
        from railbridge.solve.legacy import MAX_STEPS

        limit = scenario.train.length + 1.5 * scenario.span.length
        steps = max(math.floor(limit / (scenario.speed * scenario.time_step) + 1e-9), 1)
        return min(steps, MAX_STEPS)
    return scenario.step_count


def estimate(scenario: Scenario, solver: str = "fast") -> Estimate:
    """The memory :func:`~railbridge.solve.simulate.simulate` will need for ``scenario``.

    Per step: ``z``, ``ż``, ``z̈`` (3 × dofs), the static displacements and nodal loads
    (2 × span dofs), the wheel loads and the summary's wheel positions (2 × wheels, floats),
    the midspan loads (2), and the summary's masks (3 bytes per wheel). Set-up:
    :data:`DENSE_MATRICES` matrices of dofs² floats.
    """
    span_dofs = 2 * scenario.span.nodes_per_chord
    dofs = span_dofs + 3 * len(scenario.train.vehicles)
    wheels = scenario.train.wheel_count
    per_step = FLOAT * (3 * dofs + 2 * span_dofs + 2 * wheels + 2) + 3 * wheels
    dense = DENSE_MATRICES.get(solver, DENSE_MATRICES["reference"]) * FLOAT * dofs**2
    return Estimate(_steps(scenario), dofs, wheels, per_step, dense)


def _available() -> tuple[int, str] | None:
    """Bytes of memory available now, and where that was read, if it can be read."""
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024, "MemAvailable"
    except (OSError, ValueError, IndexError):
        pass
    try:
        pages = os.sysconf("SC_AVPHYS_PAGES")
        size = os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, ValueError, OSError):
        return None
    return (pages * size, "free memory") if pages > 0 and size > 0 else None


def memory_limit() -> tuple[float, str]:
    """The limit in bytes (``inf`` for none) and, in words, where it comes from."""
    text = os.environ.get(ENVIRONMENT, "").strip()
    if text:
        if text.lower() == "none":
            return math.inf, f"{ENVIRONMENT}=none"
        return _parse_size(text), f"{ENVIRONMENT}={text}"
    available = _available()
    if available is None:
        return float(FALLBACK), "the default when the available memory cannot be read"
    size, source = available
    return FRACTION * size, f"{FRACTION:.0%} of the {format_bytes(size)} {source}"


def _parse_size(text: str) -> float:
    """Bytes of a size such as ``"4 GiB"``, ``"500 MB"`` or ``"4000000000"``."""
    allowed = "a size such as '4 GiB', '500 MB', a number of bytes, or 'none'"
    try:
        number = float(text)
    except ValueError:
        from railbridge.io.units import quantity_text

        quantity = quantity_text(ENVIRONMENT, text, allowed)
        try:
            number = float(quantity.to("byte").magnitude)
        except Exception:  # pint's DimensionalityError, for a size that is not a size
            raise InputError(ENVIRONMENT, text, allowed) from None
    if not (math.isfinite(number) and number > 0):
        raise InputError(ENVIRONMENT, text, allowed)
    return number


def format_bytes(size: float) -> str:
    """``size`` in the largest binary unit below it, e.g. ``"2.3 GiB"``."""
    for unit, scale in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if size >= scale:
            return f"{size / scale:.3g} {unit}"
    return f"{size:.0f} B"


def check_budget(scenario: Scenario, solver: str = "fast") -> Estimate:
    """The :func:`estimate` of ``scenario``, or an :class:`InputError` if it is over the limit.

    The error names the cause: ``bridge.segments`` when the dense set-up is the larger part,
    ``train.vehicles`` when a long train's histories are, ``run.time_step`` otherwise (too
    many steps), with the estimate and the limit. Runs in the dytmopn-1990 fidelity are first
    checked for what the listing supports (ten segments, four vehicles).
    """
    if scenario.fidelity == "dytmopn-1990":
        from railbridge.solve.legacy import check_supported

        check_supported(scenario)
    need = estimate(scenario, solver)
    limit, source = memory_limit()
    if need.total <= limit:
        return need
    over = f"about {format_bytes(need.total)}; the limit is {format_bytes(limit)} ({source})"
    vehicles = len(scenario.train.vehicles)
    if need.dense >= need.histories:
        span_dofs = math.isqrt(int(limit // (DENSE_MATRICES.get(solver, 14) * FLOAT)))
        most = max((span_dofs - 3 * vehicles) // 2 + 1, 2)
        raise InputError(
            "bridge.segments",
            scenario.span.segments,
            f"at most about {most} segments with this train: the dense set-up of "
            f"{need.dofs} degrees of freedom needs {over}",
        )
    default_steps = math.floor(scenario.duration / 0.001 + 1e-9)
    fits_at_default = (default_steps + 1) * need.per_step + need.dense <= limit
    if vehicles > 4 and not (scenario.time_step < 0.001 and fits_at_default):
        raise InputError(
            "train.vehicles",
            vehicles,
            f"fewer vehicles (or a longer time_step): {need.steps:,} steps of {vehicles} "
            f"vehicles and {need.wheels} wheels store histories of {over}",
        )
    most_steps = max(int((limit - need.dense) // need.per_step) - 1, 1)
    raise InputError(
        "run.time_step",
        f"{scenario.time_step:.6g} s",
        f"a time step of at least {scenario.duration / most_steps:.3g} s (or a faster or "
        f"shorter train): {need.steps:,} steps store histories of {over}",
    )
