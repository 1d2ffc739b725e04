"""Field-test tables regenerated from the thesis's text (``railbridge field reproduce``).

Tolerance: the rounding of the printed values, i.e. half a unit of their last printed digit,
plus the effect of the rounding of the inputs (e.g. a deflection printed to 0.01 mm changes a
stiffness by up to 0.2 %). Four printed values are not reproduced; each is named below with
the reason (docs/field.md).
"""

from __future__ import annotations

import pytest

from railbridge.field.calibration import (
    kerr_shenton_fit,
    modulus_from_stiffness,
    talbot_track_modulus,
)
from railbridge.field.damping import (
    beam_frequency,
    dominant_frequency,
    logarithmic_decrement_damping,
)
from railbridge.thesis.field_tables import FieldRow, not_regenerated, reproduce_field

ROWS = reproduce_field()
MISPRINTS = {
    ("3.2", "BDB approach", "stiffness"),  # 82.90 fits 9.72 mm; Table 3.9 fits 9.78 mm
    ("3.13", "standard deviation", "left rail"),  # 5.48 from the printed values, 5.50 printed
    ("5.3", "20 mph", "Talbot, 33 in"),  # Eq. 5.1 gives 1.15; 1.13 printed
    ("5.6", "S2, 50 mph", "net displacement"),  # 8.08 - 1.88 = 6.20; 6.22 printed
    ("5.6", "S2, 50 mph", "stress"),  # follows the 6.22
    # Ratio tables: the thesis mixes rounding conventions (averages of rounded ratios, or
    # ratios of its rounded average columns), and Table 5.10's measured maxima follow no
    # single rule from Table 5.7A (docs/field.md).
    ("5.10", "uppal1990-ballast-deck-s3", "measured"),
    ("5.10", "uppal1990-open-deck-s2", "measured"),
    ("5.7A", "uppal1990-open-deck-s2 10 mph", "right rail", "measured L_d/L_crawl"),
    ("5.8A", "uppal1990-ballast-deck-s3 30 mph", "average", "predicted D_d/D_crawl"),
    # 4.46 / 4.42 = 1.01; 0.99 printed
    ("5.8A", "uppal1990-open-deck-s2 10 mph", "right rail", "predicted D_d/D_crawl"),
    ("5.8A", "uppal1990-open-deck-s2 30 mph", "average", "measured D_d/D_crawl"),
    ("5.8A", "uppal1990-open-deck-s2 50 mph", "average", "measured D_d/D_crawl"),
}
# Not within rounding but within 1.5 units of the last digit: Table 3.12's simple 11'-3"
# moments under the reconstruction (1 ft steps, wheels to 0.1 kip) are P (L - 6 ft)/2 =
# 83.2125 and 81.6375 ft-kips, printed 83.20 and 81.63 (every other shear and moment of the
# simple spans is within rounding).
NEAR_MISSES = {
    ("3.12", "train 2, simple 11'-3\"", "moment"): 0.0126,
    ("3.12", "train 1, simple 11'-3\"", "moment"): 0.0076,
}
TOLERANCE = {  # (absolute, relative)
    "3.2": (0.0, 2.5e-3),
    "3.12": (0.005, 0.0),
    "3.9": (0.0, 1.0e-3),
    "3.13": (0.005, 0.0),
    "3.14": (0.005, 0.0),
    "5.1": (0.005, 0.0),
    "5.3": (0.005, 0.0),
    "5.6": (0.05, 0.0),
    "5.7A": (0.0051, 0.0),
    "5.8A": (0.0051, 0.0),
    "5.10": (0.0051, 0.0),
    "5.11": (0.0051, 0.0),
}


def decimals(row: FieldRow) -> float:
    """One printed decimal for the thesis's combined statistics and 10.9, 5.7 (Table 3.13)."""
    if row.case.startswith("combined") or row.thesis in (10.9, 5.7):
        return 0.05
    return 0.0


@pytest.mark.parametrize("row", ROWS, ids=lambda r: f"{r.table} {r.case} {r.column}")
def test_field_table_value(row: FieldRow) -> None:
    key = (row.table, row.case, row.column)
    if key in MISPRINTS or (*key, row.quantity) in MISPRINTS:
        assert abs(row.railbridge - row.thesis) > 0.005, "a listed misprint now matches"
        return
    if key in NEAR_MISSES:
        assert 0.005 < abs(row.railbridge - row.thesis) <= NEAR_MISSES[key]
        return
    absolute, relative = TOLERANCE[row.table]
    allowed = max(absolute, decimals(row)) + relative * abs(row.thesis)
    assert abs(row.railbridge - row.thesis) <= allowed + 1e-9


def test_every_other_table_says_why() -> None:
    reasons = not_regenerated()
    for table in ("3.1", "3.10", "3.12", "5.2", "5.7-5.9"):
        assert reasons[table]


def test_eq_3_1_and_3_2() -> None:
    # Eq. 3.1 with c = 48 is the simple-span midpoint deflection P L^3 / 48 E I: invert it.
    assert modulus_from_stiffness(48.0 * 2.0e11 * 1e-4 / 8.0, 2.0, 1e-4, 48.0) == pytest.approx(
        2.0e11
    )
    # Eq. 3.2 is homogeneous: K scales with (P/w)^(4/3) and EI^(-1/3).
    base = talbot_track_modulus(1.0e5, 0.01, 2.0e6)
    assert talbot_track_modulus(2.0e5, 0.01, 2.0e6) == pytest.approx(base * 2 ** (4 / 3))
    assert talbot_track_modulus(1.0e5, 0.01, 16.0e6) == pytest.approx(base / 2.0)


def test_kerr_shenton_recovers_a_bilinear_track() -> None:
    # Points on two lines with slopes s0 (to w0 = 2 mm) and s1 > s0 beyond: the fit must
    # find w0 and moduli that correspond to the two slopes through Talbot's formula.
    s0, s1, w0, ei = 2.0e7, 8.0e7, 0.002, 2.0e6
    w = [0.0005 * i for i in range(1, 13)]
    p = [s0 * x if x <= w0 else s0 * w0 + s1 * (x - w0) for x in w]
    fit = kerr_shenton_fit(p, w, ei)
    assert fit.w0 == pytest.approx(w0)
    assert fit.k0 == pytest.approx(0.25 * (s0**4 / ei) ** (1 / 3), rel=1e-9)
    assert fit.k1 == pytest.approx(0.25 * (s1**4 / ei) ** (1 / 3), rel=1e-9)


def test_damping_and_frequency_from_a_decaying_record() -> None:
    # A damped free vibration x = e^(-ξωt) cos(ω_d t) with ξ = 6.2 %, f = 28.7 Hz (span S2),
    # sampled at 1 kHz: the logarithmic decrement returns ξ within 1 % (peak sampling) and the
    # spectrum the damped frequency within 0.3 Hz (the spectral resolution of 0.5 s).
    import numpy as np

    dt, xi, f = 0.001, 0.062, 28.7
    t = np.arange(0.0, 0.5, dt)
    omega = 2 * np.pi * f
    x = np.exp(-xi * omega * t) * np.cos(omega * np.sqrt(1 - xi**2) * t)
    ratio, frequency = logarithmic_decrement_damping(x[:200], dt)
    assert ratio == pytest.approx(xi, rel=0.01)
    assert frequency == pytest.approx(f * np.sqrt(1 - xi**2), rel=0.01)
    assert dominant_frequency(x, dt) == pytest.approx(f * np.sqrt(1 - xi**2), abs=0.3)


def test_eq_3_3_is_beam_theory() -> None:
    # f1 = (pi / 2 L^2) sqrt(E I g / w) is (pi/L)^2 sqrt(EI/m) / (2 pi) with m = w/g.
    import math

    length, e, i, g, w = 3.5, 1.1e10, 3.0e-3, 9.81, 2.0e4
    expected = (math.pi / length) ** 2 * math.sqrt(e * i / (w / g)) / (2 * math.pi)
    assert beam_frequency(1, length, e, i, w, g) == pytest.approx(expected)


def test_scale_weights_give_the_heaviest_wheel_of_section_3_6_1() -> None:
    # Table 3.1: the leading truck of locomotive CN 5608 weighed 126,900 lb, so each of its
    # wheels carries 31,725 lb: the "heaviest wheel of the test trains" of 31.73 kips
    # (Section 3.6.1), to the rounding of the text.
    from railbridge.thesis.field_tables import LBF, scale_wheel_loads

    loads = scale_wheel_loads("uppal1990-test-train-2")
    assert loads is not None and len(loads) == 32
    assert max(loads) / LBF / 1000 == pytest.approx(31.73, abs=0.005)
    assert scale_wheel_loads("not-a-thesis-train") is None


def test_measured_against_predicted_tables_5_7_to_5_11() -> None:
    # The measured column is Table 5.8's S2 net displacement at 50 mph (6.33 mm, left rail);
    # the legacy prediction beside it is Table 4.3's 5.20 mm (reproduced within 1 %).
    from railbridge.thesis.compare import measured_vs_predicted

    rows = measured_vs_predicted(workers=1)
    assert {row.table for row in rows} == {"5.7", "5.8", "5.9", "5.7A", "5.8A", "5.10", "5.11"}
    # Tables 5.10, 5.11: the largest ratio to 1 mph over 1-50 mph. The legacy fidelity's for
    # S2 must be the thesis's own predicted maxima (1.28, 1.18): they are the 50 mph ratios,
    # and it reproduces Table 4.3's 1 and 50 mph maxima within 1 %, i.e. the ratios within
    # 0.015. (S3's loads at 50 mph are not
    # reproduced, docs/errata.md, so its Table 5.10 value is not checked.)
    largest = {
        (r.table, r.bridge): r for r in rows if r.table in ("5.10", "5.11") and r.speed_mph is None
    }
    assert largest[("5.10", "uppal1990-open-deck-s2")].dytmopn_1990 == pytest.approx(
        1.28, abs=0.015
    )
    assert largest[("5.11", "uppal1990-open-deck-s2")].dytmopn_1990 == pytest.approx(
        1.18, abs=0.015
    )
    assert largest[("5.11", "uppal1990-open-deck-s2")].measured == 1.57
    (row,) = [
        r
        for r in rows
        if r.table == "5.8"
        and r.bridge == "uppal1990-open-deck-s2"
        and r.speed_mph == 50
        and r.column == "left rail"
    ]
    assert row.measured == 6.33
    assert row.dytmopn_1990 == pytest.approx(5.20, rel=0.01)
    assert row.physical < row.dytmopn_1990


@pytest.mark.parametrize(
    ("name", "channels"),
    [("series1-bdb-train1", 16), ("series2-odb-train2", 14), ("series2-bdb-train2", 14)],
)
def test_appendix_a2_channel_maps_load(name: str, channels: int) -> None:
    # Appendix A2: 16 channels in series 1; channels 11 and 12 unused in series 2. Loads are
    # 0.10 mV/kip throughout; e.g. 10 kips on a load channel reads 1 mV, i.e. 44.48 kN.
    from importlib import resources

    import numpy as np

    from railbridge.field.records import read_channel_map

    path = resources.files("railbridge.field").joinpath(f"data/appendix-a2-{name}.csv")
    mapped = read_channel_map(str(path))
    assert len(mapped) == channels
    load = next(c for c in mapped if c.quantity == "load")
    assert load.to_si(np.array([1.0]))[0] == pytest.approx(44482.216, rel=1e-6)


def test_limit_lines_hold_their_share() -> None:
    # 200 DLFs scattered about 1.05 + 0.005 V: the lines must be parallel to the trend and
    # hold 95 % of the values between them (to the granularity of one value).
    import numpy as np

    from railbridge.field.statistics import limit_lines

    rng = np.random.default_rng(3)
    v = rng.uniform(1, 50, 200)
    y = 1.05 + 0.005 * v + 0.04 * rng.standard_normal(200)
    lines = limit_lines(v, y)
    inside = (y >= lines.lower(v) - 1e-12) & (y <= lines.upper(v) + 1e-12)
    assert inside.mean() == pytest.approx(0.95, abs=0.01)
    assert lines.slope == pytest.approx(0.005, abs=0.001)


def test_share_below_impact_and_ddfs() -> None:
    # Eq. 5.10: loads 1.2, 1.25, 1.35 and 1.1 times static: three of four below 30 % impact.
    from railbridge.field.statistics import (
        dynamic_displacement_factors,
        share_below_impact,
    )

    assert share_below_impact([1.2, 1.25, 1.35, 1.1], [1, 1, 1, 1]) == pytest.approx(75.0)
    # Section 3.7.3.1 with the S2 numbers of Tables 3.2, 5.1 and 5.8: 6.33 mm dynamic,
    # 2.68 mm calibration, 2.65 mm computed, 4.44 mm at crawl.
    factors = dynamic_displacement_factors(6.33, calibration=2.68, computed=2.65, crawl=4.44)
    assert factors["calibration"] == pytest.approx(2.362, abs=1e-3)
    assert factors["computed"] == pytest.approx(2.389, abs=1e-3)
    assert factors["crawl"] == pytest.approx(1.426, abs=1e-3)


def test_every_measured_table_is_package_data() -> None:
    # Issue item 1: Tables 3.1-3.14 and 5.1-5.11 (with 5.7A, 5.8A) load from the library.
    from railbridge.thesis.field_tables import field_tables

    tables = field_tables()
    expected = [f"table_3_{i}" for i in range(1, 15)] + ["table_3_11a"]
    expected += [f"table_5_{i}" for i in range(1, 12)] + ["table_5_7a", "table_5_8a"]
    missing = [name for name in expected if name not in tables]
    assert not missing, missing


def test_table_3_12_rolling_loads_exceed_the_printed_simple_span_moments() -> None:
    # Why Table 3.12's simple-span moments cannot be rolling-load maxima of the stated
    # trains: one wheel of 31.725 kips (Table 3.1, locomotive of train 2, leading truck / 4)
    # at midspan of the 11'-3" span alone gives P L / 4 = 89.22 ft-kips (closed form), above
    # the printed 83.20. Our rolling envelope must give exactly that single-wheel value here
    # (the locomotive's next axle, 9 ft behind, is off the span), exactly: the envelope puts
    # every wheel at the section.
    from railbridge.field.static import StringerLine, rolling_envelope
    from railbridge.thesis.field_tables import INCH, KIP, thesis_wheels

    loads, distances = thesis_wheels("uppal1990-test-train-2")
    envelope = rolling_envelope(StringerLine((135 * INCH,)), 67.5 * INCH, loads, distances)
    single_wheel = 31.725 * 135 / 4 / 12
    assert envelope.moment_max / (KIP * 12 * INCH) == pytest.approx(single_wheel, rel=1e-9)
    assert single_wheel > 83.20 * 1.07


def test_table_3_12_train_2_deflections_are_train_1_scaled() -> None:
    # An observation on the printed data (docs/field.md): every simple-span deflection of
    # train 2 is train 1's times 1.019686 (to the 6 printed digits), a ratio that none of the
    # two trains' wheel loads has (locomotive wheels 31.725/31.055 = 1.0216, moments
    # 95.10/93.30 = 1.0193), so train 2's deflections were not rolled with its own loads.
    from railbridge.thesis.field_tables import field_tables

    bridges = field_tables()["table_3_12"]["bridges"][:3]
    ratios = [
        b["uppal1990-test-train-2"][0][2] / b["uppal1990-test-train-1"][0][2] for b in bridges
    ]
    assert max(ratios) - min(ratios) < 5e-6
    assert ratios[0] == pytest.approx(1.019686, abs=2e-6)


def test_table_3_12_train_1_twelve_foot_deflection_reconstructed() -> None:
    # The one printed deflection the reconstruction (1 ft steps, wheels to 0.1 kip) gives:
    # train 1 on the 12'-0" span, 2340.65 printed, from the hopper truck of 26.2-kip wheels
    # (104,700 lb / 4) straddling midspan. Tolerance 0.01 %: the value is the 1 ft-grid
    # position nearest to the symmetric one, and differs from the printed by 0.06 of 2340.
    from railbridge.field.static import StringerLine, rolling_envelope
    from railbridge.thesis.field_tables import INCH, KIP, thesis_wheels

    loads, distances = thesis_wheels("uppal1990-test-train-1", 0.1)
    envelope = rolling_envelope(
        StringerLine((144 * INCH,)),
        72 * INCH,
        loads,
        distances,
        resolution=12 * INCH,
        wheels_at_section=False,
    )
    assert envelope.deflection_max_times_ei / (KIP * INCH**3 * 1000) == pytest.approx(
        2340.65, rel=1e-4
    )


def test_field_reproduce_compares_every_printed_table_3_12_value() -> None:
    # Every printed value of Table 3.12 is set beside our rolling-load value: per train,
    # 3 simple rows and 2 x 2 four-span rows of 5 columns, and 2 three-span rows of 4 (no
    # jack stringers there).
    from railbridge.thesis.field_tables import compared_field

    compared = [row for row in compared_field() if row.table == "3.12"]
    assert len(compared) == 2 * (3 * 5 + 2 * 2 * 5 + 2 * 4)
    assert all(row.railbridge == row.railbridge for row in compared)  # no NaN
