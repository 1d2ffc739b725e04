"""Property-based: malformed scenario documents always give a clean InputError.

Starting from a valid document, hypothesis deletes fields, replaces values with values of the
wrong kind (numbers without units, wrong units, NaN, negative quantities, lists, tables) and
adds unknown fields. The loader must then either build a scenario or raise InputError with a
one-line message: never another exception.
"""

from __future__ import annotations

import copy
from typing import Any

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from railbridge.errors import InputError
from railbridge.io.scenario_file import scenario_from_document

VALID: dict[str, Any] = {
    "bridge": {"preset": "uppal1990-open-deck-s2", "segments": 10, "damping_ratio": 0.05},
    "train": {
        "name": "two cars",
        "vehicles": [
            {
                "body_mass": "654 lbf*s^2/in",
                "sprung_mass_per_wheel": "70 lbf*s^2/in",
                "unsprung_mass_per_wheel": "11 lbf*s^2/in",
                "pitch_inertia": "1.98e7 lbf*in*s^2",
                "roll_inertia": "1.17e6 lbf*in*s^2",
                "wheel_stiffness": "3324 lbf/in",
                "truck_half_spacing": "204 in",
                "axle_half_spacing": "54 in",
                "contact_half_gauge": "29.5 in",
                "count": 2,
                "gap": "80 in",
            }
        ],
    },
    "run": {"speed": "50 mph", "time_step": "1 ms", "integrator": "newmark"},
    "initial": {"vehicles": [{"bounce": "0.5 in", "pitch": "0.001 rad"}]},
}

odd_values = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(10**6), max_value=10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(
        [
            "",
            "nan m",
            "-5 kg",
            "50",
            "50 kg",
            "1e400 m",
            "abc",
            "3 m/s/s/s",
            "inf mph",
            "-1 in",
            "0 lbf/in",
            "12 parsec",
        ]
    ),
    st.text(max_size=12),
    st.lists(st.integers(), max_size=3),
    st.dictionaries(st.text(max_size=5), st.integers(), max_size=2),
)


def paths(document: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    found = []
    if isinstance(document, dict):
        for key, value in document.items():
            found.append((*prefix, key))
            found.extend(paths(value, (*prefix, key)))
    elif isinstance(document, list):
        for index, value in enumerate(document):
            found.append((*prefix, index))
            found.extend(paths(value, (*prefix, index)))
    return found


ALL_PATHS = paths(VALID)


@st.composite
def malformed(draw: Any) -> dict[str, Any]:
    document = copy.deepcopy(VALID)
    for _ in range(draw(st.integers(min_value=1, max_value=4))):
        path = draw(st.sampled_from(ALL_PATHS))
        target: Any = document
        try:
            for key in path[:-1]:
                target = target[key]
            action = draw(st.sampled_from(["delete", "replace", "add"]))
            if action == "delete" and isinstance(target, dict):
                target.pop(path[-1], None)
            elif action == "add" and isinstance(target, dict):
                target[draw(st.text(min_size=1, max_size=8))] = draw(odd_values)
            else:
                target[path[-1]] = draw(odd_values)
        except (KeyError, IndexError, TypeError):
            continue
    return document


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(malformed())
def test_malformed_documents_fail_cleanly(document: dict[str, Any]) -> None:
    try:
        scenario_from_document(document)
    except InputError as error:
        message = str(error)
        assert "\n" not in message
        assert error.field
