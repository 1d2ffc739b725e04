"""The memory budget of a run: estimated before allocating, refused in one line over the limit."""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np
import pytest

from railbridge.errors import InputError
from railbridge.model import Scenario, Span, Train
from railbridge.solve.budget import ENVIRONMENT, check_budget, estimate, memory_limit
from railbridge.solve.simulate import simulate
from tests.conftest import thesis_scenario


def test_estimate_covers_what_a_run_stores(open_deck: Span, train2: Train) -> None:
    """The estimated histories are at least the arrays the Response holds (a count of what
    is stored, not a model), and not wildly more: the rest is the fast solver's nodal loads
    and the summary's steps x wheels arrays, which are below twice the stored bytes here."""
    scenario = thesis_scenario(open_deck, train2.leading(2), 50)
    response = simulate(scenario)
    stored = sum(
        getattr(response, name).nbytes
        for name in (
            "displacement",
            "velocity",
            "acceleration",
            "vehicle_displacement",
            "vehicle_velocity",
            "vehicle_acceleration",
            "wheel_load",
            "static_displacement",
            "midspan_wheel_load",
        )
    )
    need = estimate(scenario)
    assert need.steps == response.time.size - 1
    assert stored <= need.histories < 2 * stored


def test_limit_from_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(ENVIRONMENT, "4 GiB")
    assert memory_limit() == (4 * 2**30, f"{ENVIRONMENT}=4 GiB")
    monkeypatch.setenv(ENVIRONMENT, "1000000")
    assert memory_limit()[0] == 1e6
    monkeypatch.setenv(ENVIRONMENT, "none")
    assert memory_limit()[0] == math.inf
    for bad in ("4 GB GB", "-1", "1 m", "lots"):
        monkeypatch.setenv(ENVIRONMENT, bad)
        with pytest.raises(InputError, match=ENVIRONMENT):
            memory_limit()
    monkeypatch.delenv(ENVIRONMENT)
    limit, source = memory_limit()
    assert 0 < limit < math.inf and source


@pytest.mark.parametrize(
    ("change", "limit", "field"),
    [
        # 2000 segments: 4,000+ degrees of freedom, 10 dense matrices of them = 1.3 GB
        ({"segments": 2000}, "200 MiB", "bridge.segments"),
        # 1 us steps: 1.2 million steps of 30 degrees of freedom and 32 wheels = 2 GB
        ({"time_step": 1e-6}, "1 GiB", "run.time_step"),
    ],
)
def test_over_the_limit_names_the_cause(
    open_deck: Span,
    train2: Train,
    monkeypatch: pytest.MonkeyPatch,
    change: dict[str, float],
    limit: str,
    field: str,
) -> None:
    monkeypatch.setenv(ENVIRONMENT, limit)
    scenario = thesis_scenario(open_deck, train2, 50)
    if "segments" in change:
        scenario = replace(scenario, span=replace(open_deck, segments=int(change["segments"])))
    else:
        scenario = replace(scenario, time_step=change["time_step"])
    started = time.monotonic()
    with pytest.raises(InputError) as raised:
        simulate(scenario)
    assert time.monotonic() - started < 5.0  # refused before anything is allocated
    assert raised.value.field == field
    message = str(raised.value)
    assert "\n" not in message and f"{ENVIRONMENT}={limit}" in message


def test_a_long_train_is_refused_for_its_vehicles(
    open_deck: Span, train2: Train, monkeypatch: pytest.MonkeyPatch
) -> None:
    # 40 cars: the histories grow with the square of the vehicles (more per step, more steps).
    cars = Train(name="long", vehicles=(train2.vehicles[1],) * 40, gaps=(2.0,) * 39)
    scenario = thesis_scenario(open_deck, cars, 50)
    monkeypatch.setenv(ENVIRONMENT, "50 MiB")
    with pytest.raises(InputError) as raised:
        check_budget(scenario)
    assert raised.value.field == "train.vehicles"
    monkeypatch.setenv(ENVIRONMENT, "none")
    assert check_budget(scenario).total > 50 * 2**20


def test_quadratic_growth_with_vehicles(open_deck: Span, train2: Train) -> None:
    """Doubling a long train about quadruples the histories (twice the steps, twice the
    degrees of freedom and wheels per step); 3.5 to 4.5 leaves room for the span's share."""

    def histories(count: int) -> int:
        cars = Train(name="cars", vehicles=(train2.vehicles[1],) * count, gaps=(2.0,) * (count - 1))
        return estimate(Scenario(span=open_deck, train=cars, speed=22.352)).histories

    assert 3.5 < histories(200) / histories(100) < 4.5
    assert np.isfinite(histories(1000))
