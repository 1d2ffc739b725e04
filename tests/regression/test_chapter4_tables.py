"""The dytmopn-1990 fidelity against the printed values of thesis Tables 4.3-4.8.

Tolerances (docs/errata.md explains each larger difference):
* midspan displacements: 1 % (the thesis prints two decimals, about 0.1 %; the rest allows for
  the IBM hexadecimal arithmetic of the original run and the OCR of its inputs);
* wheel-rail loads: 5 %, the issue's criterion; the program's CONFOR routine survives only in
  OCR-damaged form (errata, quirk c), and its right-rail value is the least certain.
"""

from __future__ import annotations

import pytest

from railbridge.solve.simulate import simulate
from railbridge.thesis.chapter4 import CaseSpec, thesis_cases, thesis_value

#: Rows that are not reproduced, with the reason in docs/errata.md (section "Differences").
NOT_REPRODUCED = {
    ("4.3", "10 mph"),  # E1: +9.6 % displacement, not explained
    ("4.3A", "10 mph"),  # E1
    ("4.7", "S3, 0.0 %"),  # E4: -2.2 %, the one damping row outside 1 %
    ("4.6", "2.0 in"),  # E6: left rail 8.25 printed, 8.53 here (right rail 8.58 / 8.55)
}
#: Load rows outside 5 % (E2, E3, E5).
LOAD_NOT_REPRODUCED = {
    ("4.3A", "50 mph"),
    ("4.6", "1.0 in"),
    ("4.6", "1.5 in"),
    ("4.8", "Houbolt"),
}
FAST_CASES = [
    case
    for case in thesis_cases(["4.3", "4.3A", "4.4", "4.6", "4.7", "4.8"])
    if case.speed in ("30 mph", "50 mph")
]
_cache: dict[tuple[object, ...], object] = {}


def legacy_summary(case: CaseSpec) -> object:
    if case.key() not in _cache:
        _cache[case.key()] = simulate(case.scenario("dytmopn-1990")).summary()
    return _cache[case.key()]


def _check(case: CaseSpec) -> None:
    summary = legacy_summary(case)
    for quantity, column, _unit, printed in case.printed:
        ours = thesis_value(summary, quantity, column)  # type: ignore[arg-type]
        if quantity == "maximum midspan displacement" and (case.table, case.case) not in (
            NOT_REPRODUCED
        ):
            assert ours == pytest.approx(printed, rel=0.01), (quantity, column)
        if quantity == "maximum wheel-rail load" and (case.table, case.case) not in (
            LOAD_NOT_REPRODUCED
        ):
            assert ours == pytest.approx(printed, rel=0.05), (quantity, column)


@pytest.mark.parametrize("case", FAST_CASES, ids=lambda c: f"{c.table}-{c.case}")
def test_thesis_table_rows_at_30_and_50_mph(case: CaseSpec) -> None:
    _check(case)


@pytest.mark.parametrize("bridge", ["uppal1990-open-deck-s2", "uppal1990-ballast-deck-s3"])
def test_crawl_speed_rows_of_tables_4_3_and_4_3a(bridge: str) -> None:
    # 1 mph: the 9,999-step limit (quirk e) stops the run after 176 in, with only the
    # locomotive's front truck across; Table 4.3: 4.40/4.42 mm, Table 4.3A: 3.68/3.76 mm.
    table = "4.3" if "open" in bridge else "4.3A"
    (case,) = [c for c in thesis_cases([table]) if c.speed == "1 mph"]
    _check(case)


def test_10_mph_rows_are_not_reproduced_as_documented() -> None:
    # Errata E1: Table 4.3 prints 4.49/4.46 mm at 10 mph; the emulation gives 4.92/4.94 mm.
    # This pins the documented difference so that a change in it is noticed.
    (case,) = [c for c in thesis_cases(["4.3"]) if c.speed == "10 mph"]
    summary = legacy_summary(case)
    ours = thesis_value(summary, "maximum midspan displacement", "left rail")  # type: ignore[arg-type]
    assert ours / 4.49 == pytest.approx(1.096, abs=0.01)


def test_s3_at_10_mph_is_the_run_stopped_before_car_2s_rear_truck() -> None:
    # Errata E1: stopping the 10 mph run on S3 anywhere between steps 3,350 and 6,446 gives
    # Table 4.3A's 3.97 / 4.05 mm exactly (to the printed 0.01 mm); here at step 5,000.
    (case,) = [c for c in thesis_cases(["4.3A"]) if c.speed == "10 mph"]
    response = simulate(case.scenario("dytmopn-1990"))
    stride = response.report_stride
    displacement = response.displacement[:5001:stride] * 1000.0
    n = response.node_positions.size
    assert displacement[:, n // 2].max() == pytest.approx(3.97, abs=0.005)
    assert displacement[:, n + n // 2].max() == pytest.approx(4.05, abs=0.005)
