"""The least-squares core of ``railbridge field calibrate`` on models whose answer is known.

The models here are closed forms, so that the fit, its Gauss–Newton uncertainties and the
identifiability warnings can be checked exactly and fast; the trestle model itself is
calibrated back to known parameters in ``tests/regression/test_calibrate_synthetic.py``.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from railbridge.errors import InputError
from railbridge.studies.calibrate import (
    Calibration,
    Measured,
    Prediction,
    Row,
    apply,
    check_parameters,
    fit,
    mean_absolute_errors,
    measured_rows,
    parse_speeds,
)


def _made_one_by_one(points: object, rows: object) -> None:
    """A stand-in model's ``prefetch``: its values are made as they are asked for."""


ROWS = [Row("s2", "ddf", side, speed) for speed in (10, 30, 50) for side in ("left", "right")]
SPEED = {row: row.speed / 50.0 + (0.01 if row.side == "right" else 0.0) for row in ROWS}


def exponential(values: Mapping[str, float], row: Row) -> float:
    """``a exp(-b s)``: smooth and nonlinear in ``b``."""
    return values["a"] * float(np.exp(-values["b"] * SPEED[row]))


def synthetic(noise: float, seed: int) -> list[Measured]:
    truth = {"a": 1.3, "b": 0.4}
    rng = np.random.default_rng(seed)
    return [
        Measured(row, exponential(truth, row) * (1.0 + noise * rng.standard_normal()), np.nan)
        for row in ROWS
    ]


def test_noise_free_data_are_fitted_exactly() -> None:
    """Without noise the optimum is the truth (a = 1.3, b = 0.4 by construction); 1e-4 is
    the fit's xtol."""
    result = fit(
        exponential,
        synthetic(0.0, 0),
        ["a", "b"],
        {"a": 1.0, "b": 0.1},
        {"a": (0.1, 5.0), "b": (0.0, 2.0)},
    )
    assert result.parameters["a"] == pytest.approx(1.3, rel=1e-4)
    assert result.parameters["b"] == pytest.approx(0.4, rel=1e-3)
    assert result.rms_residual < 1e-6


@pytest.mark.parametrize("seed", range(5))
def test_noisy_data_give_the_truth_within_three_standard_errors(seed: int) -> None:
    """1 % noise, seeded: the truth lies within 3 reported standard errors (a 3-sigma band
    misses 0.3 % of fits for a linearised model, so five seeds all inside is expected)."""
    result = fit(
        exponential,
        synthetic(0.01, seed),
        ["a", "b"],
        {"a": 1.0, "b": 0.1},
        {"a": (0.1, 5.0), "b": (0.0, 2.0)},
    )
    for name, truth in (("a", 1.3), ("b", 0.4)):
        index = result.names.index(name)
        assert abs(result.values[index] - truth) < 3.0 * result.standard_errors[index]
    assert 0.0 < result.standard_errors[0] < 0.05  # 1 % noise on 6 rows: about 1 % of a


def test_standard_errors_are_those_of_linear_least_squares() -> None:
    """For a model linear in its parameters the Gauss–Newton covariance is exact: a straight
    line ``p + q s`` fitted with relative residuals is weighted least squares with weights
    ``1/y``; its covariance ``s² (XᵀWX)⁻¹`` is computed here independently (to 1e-6, the
    forward-difference Jacobian of a linear model being exact to round-off)."""

    def line(values: Mapping[str, float], row: Row) -> float:
        return values["p"] + values["q"] * SPEED[row]

    rng = np.random.default_rng(7)
    data = [Measured(r, 1.0 + 0.2 * SPEED[r] + 0.01 * rng.standard_normal(), np.nan) for r in ROWS]
    result = fit(line, data, ["p", "q"], {"p": 1.0, "q": 0.0}, {"p": (0.0, 3.0), "q": (-1.0, 1.0)})
    y = np.array([d.measured for d in data])
    x = np.column_stack([np.ones(len(ROWS)), [SPEED[r] for r in ROWS]]) / y[:, None]
    coefficients, *_ = np.linalg.lstsq(x, np.ones(len(ROWS)), rcond=None)
    residual = x @ coefficients - 1.0
    cov = np.linalg.inv(x.T @ x) * (residual @ residual) / (len(ROWS) - 2)
    assert result.values == pytest.approx(tuple(coefficients), rel=1e-5)
    assert result.standard_errors == pytest.approx(tuple(np.sqrt(np.diag(cov))), rel=1e-4)


def test_parameters_only_in_a_product_are_flagged() -> None:
    """``a b exp(-s)``: only the product is identified, so the Jacobian's columns are
    parallel: a rank-deficiency warning, no uncertainties."""

    def product(values: Mapping[str, float], row: Row) -> float:
        return values["a"] * values["b"] * float(np.exp(-SPEED[row]))

    data = [Measured(r, 0.9 * np.exp(-SPEED[r]), np.nan) for r in ROWS]
    result = fit(product, data, ["a", "b"], {"a": 1.0, "b": 1.0}, {"a": (0.1, 5), "b": (0.1, 5)})
    assert any("rank-deficient" in w or "cannot separate" in w for w in result.warnings)
    assert result.parameters["a"] * result.parameters["b"] == pytest.approx(0.9, rel=1e-4)


def test_a_parameter_the_rows_do_not_depend_on_is_flagged() -> None:
    def only_a(values: Mapping[str, float], row: Row) -> float:
        return values["a"] * (1.0 + SPEED[row])

    data = [Measured(r, 1.1 * (1.0 + SPEED[r]), np.nan) for r in ROWS]
    result = fit(only_a, data, ["a", "b"], {"a": 1.0, "b": 1.0}, {"a": (0.1, 5), "b": (0.1, 5)})
    assert any("b: the chosen rows do not depend on it" in w for w in result.warnings)


def test_bounds_that_exclude_the_start_are_refused() -> None:
    with pytest.raises(InputError, match="bounds that include the start value 1"):
        fit(exponential, synthetic(0.0, 0), ["a"], {"a": 1.0, "b": 0.4}, {"a": (2.0, 3.0)})


def test_bad_parameter_and_speed_names_are_refused() -> None:
    with pytest.raises(InputError, match="--fit"):
        check_parameters(["stiffness"], "pile")
    with pytest.raises(InputError, match="--model track"):
        check_parameters(["track_modulus"], "pile")
    with pytest.raises(InputError, match="--on"):
        parse_speeds("20 mph", "--on")
    assert parse_speeds("10,30 mph", "--on") == (10, 30)


def test_measured_rows_are_the_printed_ratios() -> None:
    """The S2 right-rail DDF at 50 mph is 6.07 / 3.86 of Table 5.8 (Table 5.8A: 1.57); the
    thesis's own prediction beside it 5.22 / 4.42 (1.18); the S3 right-rail DLF at 10 mph is
    "-" in Table 5.7 and left out."""
    rows = {d.row: d for d in measured_rows()}
    ddf = rows[Row("s2", "ddf", "right", 50)]
    assert ddf.measured == pytest.approx(6.07 / 3.86, rel=1e-12)
    assert ddf.thesis == pytest.approx(5.22 / 4.42, rel=1e-12)
    assert Row("s3", "dlf", "right", 10) not in rows
    assert len(rows) == 23  # 2 bridges x 2 quantities x 3 speeds x 2 rails, less that one


def test_thesis_errors_are_those_the_issue_quotes() -> None:
    """Tracker issue 14 quotes the thesis's mean absolute errors over Tables 5.7A / 5.8A:
    7.0 / 6.4 % on S3 and 12.6 / 12.0 % on S2 (to the 0.05 % of their one decimal)."""
    errors = mean_absolute_errors(
        [Prediction(d.row, d.measured, d.thesis, d.thesis, d.thesis) for d in measured_rows()]
    )
    quoted = {"S3 5.7A": 7.0, "S3 5.8A": 6.4, "S2 5.7A": 12.6, "S2 5.8A": 12.0}
    for table, value in quoted.items():
        assert errors[table]["thesis"] == pytest.approx(value, abs=0.05)


def test_parameters_map_onto_the_structure_and_train() -> None:
    """Each parameter changes what its documentation says, by exactly its factor."""
    from railbridge.presets import load_train
    from railbridge.presets.structures import load_structure

    structure = load_structure("uppal1990-open-deck-trestle")
    train = load_train("uppal1990-test-train-2")
    changed, damped = apply(
        structure,
        train,
        {
            "bent_stiffness": 0.5,
            "damping": 2.0,
            "chord_ei": 1.5,
            "continuity": 1.0,
            "vehicle_damping": 0.1,
            "bent_play": 1.5,
        },
    )
    assert changed.supports[1].stiffness == pytest.approx(0.5 * structure.supports[1].stiffness)
    bents = [s for s in changed.supports if s.kind == "pile-bent"]
    assert bents and all(s.play == pytest.approx(1.5e-3) for s in bents)  # mm on the bents
    assert all(s.play == 0.0 for s in changed.supports if s.kind != "pile-bent")
    assert changed.damping_ratio == pytest.approx(2.0 * structure.damping_ratio)
    line, old = changed.chords[0].lines[0], structure.chords[0].lines[0]
    assert line.flexural_rigidity[0] == pytest.approx(1.5 * old.flexural_rigidity[0])
    hinged = [j for j, o in zip(line.joints, old.joints, strict=True) if o.kind == "hinge"]
    assert hinged and all(j.kind == "spring" for j in hinged)
    car = damped.vehicles[0]
    assert car.wheel_damping == pytest.approx(
        0.2 * np.sqrt(car.wheel_stiffness * car.sprung_mass_per_wheel)
    )
    same, _ = apply(structure, train, {})
    assert same == structure


@pytest.mark.parametrize("fixity", [0.0, 0.25, 0.5, 0.9, 1.0])
def test_fixity_is_the_monforton_wu_factor_of_a_two_span_beam(fixity: float) -> None:
    """Two equal spans L with P at each midspan: by symmetry each span is simply supported
    with a moment M at the middle support, and M is ``r`` times the continuous beam's
    3PL/16, ``r`` being Monforton and Wu's (1963) fixity factor ``1/(1 + 3EI/(R L))``
    with ``R`` the end's spring to a rigid joint. So the midspan deflection is
    ``PL³/48EI - M L²/16EI``. Hermite beam elements are nodally exact for point loads at
    nodes, so the model's deflection (``apply``'s joint, an influence line) is the closed
    form to round-off: 1e-9."""
    from railbridge.assembly.structure import build_structure, influence_line
    from railbridge.model import THESIS_GRAVITY
    from railbridge.model.loads import moving_forces
    from railbridge.verification.structures import beam_structure

    length, ei, load = 4.0, 3.0e7, 100e3
    beam = beam_structure((length, length), elements=8, flexural_rigidity=ei, single_beam=True)
    train = moving_forces([load], [], THESIS_GRAVITY)
    fitted, _ = apply(beam, train, {"fixity": fixity})
    system = build_structure(fitted)
    at = np.array([0.5 * length, 1.5 * length])
    line = influence_line(system, 0.5 * length, "deflection", at, rail=1, chord=1)
    moment = fixity * 3.0 * load * length / 16.0
    expected = load * length**3 / (48 * ei) - moment * length**2 / (16 * ei)
    assert float(np.sum(load * line)) == pytest.approx(expected, rel=1e-9)


def test_fixity_leaves_the_preset_hinges_and_takes_the_scaled_ei() -> None:
    """On the lapped preset, ``fixity`` turns only the joints the preset makes continuous
    into springs, of ``k = 1.5 (EI/L) r/(1 - r)`` with the line's scaled EI; the preset's
    hinges stay hinges (``continuity`` is their parameter); at 0 every joint is a hinge."""
    from railbridge.presets import load_train
    from railbridge.presets.structures import load_structure

    structure = load_structure("uppal1990-open-deck-trestle")
    train = load_train("uppal1990-test-train-2")
    half, _ = apply(structure, train, {"fixity": 0.5, "chord_ei": 2.0})
    hinged, _ = apply(structure, train, {"fixity": 0.0})
    mean_span = structure.length / len(structure.spans)
    for chord, old_chord in zip(half.chords, structure.chords, strict=True):
        for line, old in zip(chord.lines, old_chord.lines, strict=True):
            line_ei = 2.0 * sum(old.flexural_rigidity) / len(old.flexural_rigidity)
            for joint, before in zip(line.joints, old.joints, strict=True):
                if before.kind == "continuous":
                    assert joint.kind == "spring"
                    assert joint.rotational_stiffness == pytest.approx(
                        1.5 * line_ei / mean_span, rel=1e-12
                    )
                else:
                    assert joint == before
    kinds = {j.kind for c in hinged.chords for line in c.lines for j in line.joints}
    assert kinds == {"hinge"}


def test_crawl_rows_are_table_5_8_plus_table_5_4() -> None:
    """The crawl peak is Table 5.8's net displacement at 1 mph plus Table 5.4's rigid-body
    movement (S2 left: 4.44 + 1.85 mm), as Table 5.6 adds them; its S3 average is Table
    5.6's 4.63 mm (to the 0.01 mm of its print: the average of the two rails' 5.23 and
    4.05 mm is 4.64)."""
    rows = {d.row: d.measured for d in measured_rows(("s2", "s3"), ("rbm", "peak"))}
    assert rows[Row("s2", "peak", "left", 1)] == pytest.approx((4.44 + 1.85) * 1e-3, rel=1e-12)
    assert rows[Row("s2", "rbm", "right", 1)] == pytest.approx(2.50e-3, rel=1e-12)
    average = 0.5 * (rows[Row("s3", "peak", "left", 1)] + rows[Row("s3", "peak", "right", 1)])
    assert average == pytest.approx(4.63e-3, abs=0.011e-3)


def test_trough_rows_are_table_5_4_at_speed() -> None:
    """The rigid-body movement at speed is Table 5.4's, whose speed column the OCR lost:
    Table 5.6 subtracts its rows 1, 2, 4 and 5 at 1, 10, 30 and 50 mph (S2's averages 2.18,
    2.10, 1.96, 1.88 mm), so the rows at 10, 30 and 50 mph are its rows 2, 4 and 5 per rail
    (S2 left 1.74, 1.65, 1.50 mm; S3 right 0.70, 0.51, 0.45 mm), and no thesis prediction."""
    rows = {d.row: d for d in measured_rows(("s2", "s3"), ("trough",), (10, 30, 50))}
    assert len(rows) == 12
    for speed, value in ((10, 1.74), (30, 1.65), (50, 1.50)):
        assert rows[Row("s2", "trough", "left", speed)].measured == pytest.approx(value * 1e-3)
    for speed, value in ((10, 0.70), (30, 0.51), (50, 0.45)):
        assert rows[Row("s3", "trough", "right", speed)].measured == pytest.approx(value * 1e-3)
    assert all(math.isnan(d.thesis) for d in rows.values())
    averages = [
        0.5
        * (
            rows[Row("s2", "trough", "left", s)].measured
            + rows[Row("s2", "trough", "right", s)].measured
        )
        for s in (10, 30, 50)
    ]
    assert averages == pytest.approx([2.10e-3, 1.96e-3, 1.88e-3], abs=0.006e-3)


def test_calibration_rows_are_table_3_2() -> None:
    """The calibration tests' midspan displacements under 31.73 kips per rail (Table 3.2):
    S3 2.40 mm at its left rail (Figure 3.15 plots that rail alone), S2 2.68 mm, the
    average of its two rails (Figure 3.16), at each; standing, so at no speed."""
    rows = {d.row: d.measured for d in measured_rows(("s2", "s3"), ("calib",))}
    assert rows == pytest.approx(
        {
            Row("s2", "calib", "left", 0): 2.68e-3,
            Row("s2", "calib", "right", 0): 2.68e-3,
            Row("s3", "calib", "left", 0): 2.40e-3,
        },
        rel=1e-12,
    )
    assert Row("s2", "calib", "left", 0).label() == "S2 CALIB left"


def test_the_calibration_test_acts_on_the_bents_whole_stiffness() -> None:
    """A simple span on two springs with play, 31.73 kips at midspan on each rail (each over
    its own chord): the car standing over the span has pressed the play, so the jacks'
    load bears on all of each spring, ``P/(2k) + P L³/48EI`` per chord (Gere and
    Timoshenko, App. G), whatever the play (exact to round-off with Hermite elements)."""
    from railbridge.io.units import KIP
    from railbridge.model.structure import Chord, StringerLine, Structure, Support
    from railbridge.presets import load_train
    from railbridge.studies.calibrate import TRAIN, calibration_deflection

    ei, k, span = 2.0e7, 1.0e8, 4.0
    line = StringerLine((ei,), ())
    chord = Chord((line,), (600.0,))
    for play in (0.0, 2e-3):
        spring = Support("spring", stiffness=k, play=play, play_held=True)
        structure = Structure(
            name="calibration",
            spans=(span,),
            supports=(spring, spring),
            chords=(chord, chord),
            chord_spacing=2.0,
            rail_offsets=(0.0, 2.0),
            elements_per_span=(8,),
        )
        load = 31.73 * KIP
        expected = load / (2 * k) + load * span**3 / (48 * ei)
        value = calibration_deflection(structure, load_train(TRAIN), 0)
        assert value == pytest.approx((expected, expected), rel=1e-10)


def test_held_seats_make_the_crawl_rbm_the_trough() -> None:
    """With held seats the model's crawl rigid-body movement is what Section 5.1.3 reads off
    the plots: the least quasi-static midspan displacement while the train passes. On S2's
    trestle with 2 mm of play the held bents keep the span down between the cars by about
    their play, ``(1 - r)`` of it once unloaded (1.9 mm), plus what the axles on the
    neighbouring spans press (measured 2.11 mm); 1 mm and the crawl peak bound it. The
    elastic model springs back and has no such trough: its row is the bents' settlement,
    also below the peak."""
    from railbridge.studies.calibrate import ModelOptions, TrestleModel

    values = {"bent_play": 2.0, "fixity": 0.2}
    held = TrestleModel(ModelOptions(seats="held"))
    elastic = TrestleModel(ModelOptions(seats="elastic"))
    trough = held.rigid_body_movement("s2", values)
    peak = held.crawl_peak("s2", values)
    for side in (0, 1):
        assert 1.0e-3 < trough[side] < peak[side]
        assert elastic.rigid_body_movement("s2", values)[side] < peak[side]
    structure, _ = held._built("s2", values)
    assert all(s.play_held for s in structure.supports if s.play > 0.0)
    with pytest.raises(InputError, match="seats"):
        ModelOptions(seats="sticky")


def test_crawl_peak_of_a_simple_span_is_the_closed_form() -> None:
    """On the simple span (the S2 variant of ``trestle_effects``), the model's crawl peak
    (beam-element influence lines, train 2 rolled over both rails) is the closed-form
    static envelope of ``railbridge.field.static.chord_static_displacement`` (Euler-Bernoulli
    simple span, lever rule): beam elements are nodally exact and midspan is a node; 0.1 %
    allows for the 2.6 cm grid of train positions at which the peak is sampled."""
    from railbridge.assembly.wheels import wheel_table
    from railbridge.field.static import chord_static_displacement
    from railbridge.model import THESIS_GRAVITY
    from railbridge.presets import load_span, load_train
    from railbridge.studies.calibrate import crawl_peak
    from railbridge.studies.trestle_effects import variants

    simple = variants("uppal1990-open-deck-trestle")["simple span"]
    train = load_train("uppal1990-test-train-2")
    span = load_span("uppal1990-open-deck-s2")
    wheels = wheel_table(train)
    loads = wheels.static_loads(THESIS_GRAVITY)
    got = crawl_peak(simple, train, 0)
    for chord in (1, 2):
        expected = chord_static_displacement(span, wheels, loads, chord=chord)
        assert got[chord - 1] == pytest.approx(expected, rel=1e-3)


def test_a_parameter_with_an_error_larger_than_itself_is_flagged() -> None:
    """``a + 1e-3 b``: b moves the rows by 1e-3 per unit against 1 % noise, so its standard
    error (about 10 for six rows) far exceeds its value (near 1): not determined."""

    def weak(values: Mapping[str, float], row: Row) -> float:
        return values["a"] + 1e-3 * values["b"] * SPEED[row]

    rng = np.random.default_rng(3)
    data = [Measured(r, 1.0 + 0.01 * rng.standard_normal(), np.nan) for r in ROWS]
    result = fit(weak, data, ["a", "b"], {"a": 1.0, "b": 1.0}, {"a": (0.1, 5), "b": (-50, 50)})
    assert any(w.startswith("b is not determined") for w in result.warnings), result.warnings
    assert not any(w.startswith("a is not determined") for w in result.warnings)


def test_screening_starts_the_descent_in_the_better_basin() -> None:
    """``f(a) = (a² - 1)² + 0.2 (a + 1)²`` has its global minimum, 0, at a = -1 and a local
    one at a = 0.887 (the root of 4a² - 4a + 0.4 = 0 with a > 1/2). From a = 1.2 the
    descent ends in the local one; with eight Halton points over the bounds a second descent
    starts from the best of them, ends at -1 (to the 1e-3 of the descent's tolerances) and is
    kept."""

    def double_well(values: Mapping[str, float], row: Row) -> float:
        a = values["a"]
        return 1.0 + (a * a - 1.0) ** 2 + 0.2 * (a + 1.0) ** 2

    data = [Measured(r, 1.0, np.nan) for r in ROWS]
    bounds = {"a": (-2.0, 2.0)}
    local = fit(double_well, data, ["a"], {"a": 1.2}, bounds, relative_step=1e-4)
    assert 0.8 < local.values[0] < 1.0
    best = fit(double_well, data, ["a"], {"a": 1.2}, bounds, relative_step=1e-4, screen=8)
    assert best.values[0] == pytest.approx(-1.0, abs=1e-3)


def test_screening_points_fill_the_box_logarithmically_for_scales() -> None:
    """A scale (both bounds positive) is spread in its logarithm, a ratio linearly; every
    point is inside the bounds, and the sequence is the same every call."""
    from railbridge.studies.calibrate import screening_points

    low, high = np.array([0.05, 0.0]), np.array([5.0, 1.0])
    points = np.array(screening_points(low, high, 64))
    assert np.all(points >= low) and np.all(points <= high)
    # Halton's first coordinate is the base-2 van der Corput sequence: 1/2, 1/4, 3/4, ...
    assert points[0, 0] == pytest.approx(0.05 * 100**0.5, rel=1e-12)
    assert points[0, 1] == pytest.approx(1 / 3, rel=1e-12)
    assert np.median(points[:, 0]) == pytest.approx(0.5, rel=0.1)  # geometric middle of 0.05-5
    np.testing.assert_array_equal(points, np.array(screening_points(low, high, 64)))


def test_prediction_errors_match_the_scatter_of_refitted_predictions() -> None:
    """The delta-method standard error of a prediction (``prediction_error``) against Monte
    Carlo: 400 noisy data sets of the line ``a + b s`` (1 % noise, six rows), each fitted and
    used to predict an extrapolated row (s = 1.6). For a model linear in its parameters the
    delta method is exact but for the noise in ``s²``, so the mean reported error must match
    the predictions' scatter; 15 % allows the sampling error of a 400-sample standard
    deviation (about 4 %) and the bias of the mean of square roots of ``s²`` (about 5 % at
    four degrees of freedom)."""
    from railbridge.studies.calibrate import prediction_error

    def line(values: Mapping[str, float], row: Row) -> float:
        return values["a"] + values["b"] * SPEED[row]

    def target(values: Mapping[str, float]) -> float:
        return values["a"] + values["b"] * 1.6

    truth = {"a": 1.0, "b": 0.3}
    bounds = {"a": (0.0, 5.0), "b": (-5.0, 5.0)}
    rng = np.random.default_rng(11)
    predicted, errors = [], []
    for _ in range(400):
        data = [
            Measured(r, line(truth, r) * (1.0 + 0.01 * rng.standard_normal()), np.nan) for r in ROWS
        ]
        result = fit(line, data, ["a", "b"], truth, bounds, relative_step=1e-4)
        predicted.append(target(result.parameters))
        errors.append(prediction_error(target, result, result.parameters, bounds))
    scatter = float(np.std(predicted, ddof=1))
    assert float(np.mean(errors)) == pytest.approx(scatter, rel=0.15)


def test_no_prediction_error_where_the_fit_cannot_give_one() -> None:
    """A row that is not finite gives NaN, not a number that looks like an answer."""
    from railbridge.studies.calibrate import prediction_error

    def line(values: Mapping[str, float], row: Row) -> float:
        return values["a"] + values["b"] * SPEED[row]

    rng = np.random.default_rng(5)
    truth = {"a": 1.0, "b": 0.3}
    data = [Measured(r, line(truth, r) * (1 + 0.01 * rng.standard_normal()), np.nan) for r in ROWS]
    free = fit(line, data, ["a", "b"], truth, {"a": (0.0, 5.0), "b": (-5.0, 5.0)})
    assert np.isfinite(
        prediction_error(lambda v: v["a"], free, free.parameters, {"a": (0, 5), "b": (-5, 5)})
    )
    assert np.isnan(
        prediction_error(lambda v: np.nan, free, free.parameters, {"a": (0, 5), "b": (-5, 5)})
    )


def test_a_parameter_on_a_bound_is_held_there_for_the_others_errors() -> None:
    """The line ``a + b s`` with ``b`` bounded below its value ends with ``b`` on its bound.
    Its own error and correlations are NaN; ``a``'s error is the one conditional on ``b``
    held at 0.1, the closed form of linear least squares in ``a`` alone on the relative
    residuals ``(a + b s)/m - 1``: ``σ_a² = s² / Σ(1/m_i²)``, ``s² = Σr²/(m - 2)`` (both
    parameters were fitted, so two degrees of freedom are spent). The fit's Jacobian is a
    forward difference of a linear model, exact to rounding: 1e-6. A prediction of ``a``
    has that error, and one of ``b`` none (0: held, it moves nothing)."""
    from railbridge.studies.calibrate import parameter_covariance, prediction_error

    def line(values: Mapping[str, float], row: Row) -> float:
        return values["a"] + values["b"] * SPEED[row]

    rng = np.random.default_rng(5)
    truth = {"a": 1.0, "b": 0.3}
    data = [Measured(r, line(truth, r) * (1 + 0.01 * rng.standard_normal()), np.nan) for r in ROWS]
    bounds = {"a": (0.0, 5.0), "b": (0.0, 0.1)}
    pinned = fit(line, data, ["a", "b"], {"a": 1.0, "b": 0.1}, bounds)
    assert pinned.on_bound == ("b",)
    assert pinned.values[1] == pytest.approx(0.1, abs=1e-6)
    measured = np.array([d.measured for d in data])
    residuals = np.array([line(pinned.parameters, d.row) for d in data]) / measured - 1.0
    variance = float(residuals @ residuals) / (len(data) - 2)
    expected = math.sqrt(variance / float(np.sum(1.0 / measured**2)))
    assert pinned.standard_errors[0] == pytest.approx(expected, rel=1e-6)
    assert math.isnan(pinned.standard_errors[1])
    assert math.isnan(pinned.correlation[0][1]) and math.isnan(pinned.correlation[1][0])
    assert any("conditional on it held there" in w for w in pinned.warnings)
    cov = parameter_covariance(pinned)
    assert cov is not None and cov[1, 1] == 0.0 and cov[0, 1] == 0.0
    assert prediction_error(lambda v: v["a"], pinned, pinned.parameters, bounds) == (
        pytest.approx(expected, rel=1e-6)
    )
    assert prediction_error(lambda v: v["b"], pinned, pinned.parameters, bounds) == 0.0
    both = fit(line, data, ["a", "b"], {"a": 0.5, "b": 0.1}, {"a": (0.0, 0.5), "b": (0.0, 0.1)})
    assert both.on_bound == ("a", "b") and np.all(np.isnan(both.standard_errors))
    assert parameter_covariance(both) is None


@pytest.mark.parametrize("kind", ["pile", "track"])
def test_crawl_rows_are_continuous_as_the_play_vanishes(kind: str) -> None:
    """With play the crawl rows come from static states, without it from influence lines:
    the two must meet as the play goes to 0 (the dead band closes onto the linear spring), or
    a fit starting at no play would differentiate a jump. 1e-6 mm of play moves a
    settlement of millimetres by about 1e-6 mm; 1e-6 relative allows it."""
    from railbridge.presets import load_train
    from railbridge.studies.calibrate import (
        BRIDGES,
        MODELS,
        TRAIN,
        crawl_peak,
        rigid_body_movement,
    )
    from railbridge.studies.trestle_effects import variants

    structure = variants(BRIDGES["s2"].preset)[MODELS[kind]]  # type: ignore[index]
    train = load_train(TRAIN)
    linear = apply(structure, train, {"fixity": 0.2})[0]
    played = apply(structure, train, {"fixity": 0.2, "bent_play": 1e-6})[0]
    held = replace(
        played, supports=tuple(replace(s, play_held=s.play > 0.0) for s in played.supports)
    )
    span = BRIDGES["s2"].span
    for quantity in (crawl_peak, rigid_body_movement):
        np.testing.assert_allclose(
            quantity(played, train, span), quantity(linear, train, span), rtol=1e-6
        )
    # held seats, and the trough the held model's crawl row reads (the least midspan
    # displacement while the train passes: 0 where the span lifts between axles)
    np.testing.assert_allclose(
        crawl_peak(held, train, span), crawl_peak(linear, train, span), rtol=1e-6
    )
    np.testing.assert_allclose(
        rigid_body_movement(held, train, span, "trough"),
        rigid_body_movement(linear, train, span, "trough"),
        rtol=1e-6,
        atol=1e-9,
    )


def test_the_protocol_starts_the_play_only_where_it_fits_it(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """``PROTOCOL_START`` moves the start of the fitted play off 0 (held troughs have no
    gradient there); it must not set the play of a protocol that does not fit it, nor the
    *before* values, which stay the presets (and the user's ``--start``)."""
    from railbridge.studies import calibrate as module

    seen: list[tuple[tuple[str, ...], dict[str, float], dict[str, float]]] = []

    def record(model, names, fit_rows, predict_rows, start, bounds, name, most, **options):  # type: ignore[no-untyped-def]
        seen.append((tuple(names), dict(start or {}), dict(options.get("before") or {})))
        return None

    monkeypatch.setattr(module.protocol, "calibrate", record)
    model = module.TrestleModel(module.ModelOptions(seats="held"))
    module.validation_protocol(model, ("damping", "bent_play"), cases=("a",), start={"fixity": 0.5})
    module.validation_protocol(model, ("damping",), cases=("a",))
    elastic = module.TrestleModel(module.ModelOptions(seats="elastic"))
    module.validation_protocol(elastic, ("damping", "bent_play"), cases=("a",))
    assert [s for _, s, _ in seen] == [
        {"bent_play": 1.0, "fixity": 0.5},
        {"bent_play": 1.0, "fixity": 0.5},
        {},
        {},
        {},
        {},
    ]
    assert [b for _, _, b in seen][:2] == [{"fixity": 0.5}, {"fixity": 0.5}]


def _tilted_well(tilt: float) -> tuple[Callable[[Mapping[str, float], Row], float], list[Measured]]:
    """Two minima of ``1 + (a² - 1)² + tilt (a + 1)²``, at a = -1 and near a = +1, the
    second higher by about ``4 tilt`` in every row; measured values alternating 1 ± 0.05, so
    the residual variance at the optimum is not 0."""

    def well(values: Mapping[str, float], row: Row) -> float:
        a = values["a"]
        return 1.0 + (a * a - 1.0) ** 2 + tilt * (a + 1.0) ** 2

    data = [Measured(r, 1.0 + 0.05 * (-1) ** i, np.nan) for i, r in enumerate(ROWS)]
    return well, data


@pytest.mark.parametrize(("tilt", "told_apart"), [(0.001, False), (0.05, True)])
def test_multi_start_reports_the_minima_the_rows_cannot_tell_apart(
    tilt: float, told_apart: bool
) -> None:
    """From a = 1.2 the descent ends in the minimum near +1; the best of eight Halton points
    over -2-2 is -1 itself, whose descent ends in the global minimum, which is kept. The
    other end is reported as indistinguishable when its sum of squares exceeds the kept
    one's by at most n s² F(0.68; n, m - n) (Bates and Watts 1988, Section 6.1), here with
    n = 1 and m = 6 rows, where F(1, ν) is the square of Student's t with ν degrees of
    freedom, so the margin is s² t₅(0.84)² (two-sided 68 %), computed here by hand from the
    residuals: with tilt 0.001 the excess is ~6 (4 · 0.001)² ≈ 1e-4 against a margin of
    ~3.6e-3, with tilt 0.05 ~0.24."""
    import scipy.stats

    well, data = _tilted_well(tilt)
    result = fit(well, data, ["a"], {"a": 1.2}, {"a": (-2.0, 2.0)}, relative_step=1e-4, screen=8)
    assert result.values[0] == pytest.approx(-1.0, abs=1e-3)
    assert len(result.descents) == 2
    assert result.rms_residual == min(d.rms_residual for d in result.descents)
    assert result.start == result.descents[1].start  # kept: the descent from the screened point

    def squares(a: float) -> float:
        return sum((well({"a": a}, d.row) / d.measured - 1.0) ** 2 for d in data)

    local = result.descents[0].values[0]
    assert 0.9 < local < 1.0
    margin = squares(result.values[0]) / (len(data) - 1) * scipy.stats.t.ppf(0.84, 5) ** 2
    assert bool(squares(local) - squares(result.values[0]) > margin) is told_apart
    assert result.descents[0].indistinguishable is (not told_apart)
    assert not result.descents[1].indistinguishable  # the kept end is not "another" one
    assert all(d.converged for d in result.descents)
    assert [d.values for d in result.alternatives] == ([] if told_apart else [(local,)])


def test_several_starts_descend_from_the_best_screened_points() -> None:
    """``starts`` = 3: descents from the start and from the three best of eight screened
    points; ends that coincide (within five Jacobian steps) are one minimum, reported once."""
    well, data = _tilted_well(0.001)
    result = fit(
        well, data, ["a"], {"a": 1.2}, {"a": (-2.0, 2.0)}, relative_step=1e-4, screen=8, starts=3
    )
    assert len(result.descents) == 4
    assert result.values[0] == pytest.approx(-1.0, abs=1e-3)
    assert len(result.alternatives) == 1
    assert result.alternatives[0].values[0] == pytest.approx(1.0, abs=0.01)


def test_an_unconverged_end_is_no_other_minimum() -> None:
    """A descent stopped by ``max_evaluations`` before its tolerances is recorded as not
    converged and never reported as another minimum (with one evaluation, neither descent
    of the tilted well converges)."""
    well, data = _tilted_well(0.001)
    result = fit(well, data, ["a"], {"a": 1.2}, {"a": (-2.0, 2.0)}, max_evaluations=1, screen=8)
    assert not any(d.converged for d in result.descents)
    assert result.alternatives == ()


@pytest.mark.parametrize(("screen", "starts"), [(0, 2), (4, 5), (4, 0)])
def test_starts_beyond_the_screened_points_are_refused(screen: int, starts: int) -> None:
    well, data = _tilted_well(0.0)
    with pytest.raises(InputError, match="--starts"):
        fit(well, data, ["a"], {"a": 1.2}, {"a": (-2.0, 2.0)}, screen=screen, starts=starts)


def _damping_fit(
    model: object, data: list[Measured], predicted: Measured, start: float, screen: int = 0
) -> Calibration:
    """``calibrate`` of ``damping`` alone on a stand-in ``model``, from ``start``, within
    0.05-4, predicting the one row ``predicted``."""
    from railbridge.studies.calibrate import calibrate

    return calibrate(
        model,  # type: ignore[arg-type]
        ["damping"],
        data,
        [predicted],
        start={"damping": start},
        bounds={"damping": (0.05, 4.0)},
        name="(c) S2: stand-in",
        screen=screen,
    )


def test_a_calibration_predicts_its_rows_at_the_other_minima_too() -> None:
    """``calibrate`` with a stand-in model: ``damping`` has two wells of nearly equal depth
    (d = 1 and d ≈ 3) in the fitted rows, and the predicted row is ``damping`` itself, so the
    kept prediction is ~1 and the other minimum's ~3; ``minima_range`` then spans the two
    errors against a measured 1.5 (|1/1.5 - 1| and |3/1.5 - 1|: ~33 and ~100 %)."""
    from types import SimpleNamespace

    from railbridge.studies.calibrate import minima_range

    predicted_row = Row("s2", "dlf", "left", 50)

    def value(row: Row, values: Mapping[str, float]) -> float:
        d = values["damping"]
        if row == predicted_row:
            return d
        return 1.0 + ((d - 2.0) ** 2 - 1.0) ** 2 + 0.001 * (d - 1.0) ** 2

    # no time step enters the stand-in: at half the step it is itself
    model = SimpleNamespace(
        prefetch=_made_one_by_one,
        value=value,
        options=SimpleNamespace(model="pile", time_step=1e-3),
    )
    model.at_time_step = lambda step: model
    data = [Measured(r, 1.0 + 0.05 * (-1) ** i, np.nan) for i, r in enumerate(ROWS)]
    result = _damping_fit(model, data, Measured(predicted_row, 1.5, 1.9), 3.2, screen=8)
    # The Jacobian's forward step (2 % of the scale, 0.064 here) leaves the ends a few
    # hundredths from the wells' bottoms: 0.05.
    kept = result.predicted[0].after
    other = result.alternatives[0].predicted[0].after if result.alternatives else math.nan
    assert kept == pytest.approx(1.0, abs=0.05)
    assert len(result.alternatives) == 1
    assert other == pytest.approx(3.0, abs=0.05)
    assert result.alternatives[0].predicted[0].before == result.predicted[0].before
    low, high = minima_range([result], "(c) S2")["S2 5.7A"]
    errors = sorted(100.0 * abs(v / 1.5 - 1.0) for v in (kept, other))  # ~33 and ~100 %
    assert (low, high) == pytest.approx(errors, rel=1e-12)
    # the step check runs the predicted row again and finds it unmoved: no warning
    assert result.step_check is not None and result.step_check.largest_change == 0.0
    assert result.warnings == result.fitted.warnings
    assert result.as_dict()["alternatives"][0]["rms_residual"] > 0.0


@pytest.mark.parametrize(("moved", "warned"), [(1.02, True), (1.005, False), (math.nan, False)])
def test_a_calibration_warns_when_its_predictions_move_with_half_the_step(
    moved: float, warned: bool
) -> None:
    """A stand-in whose values at half the time step are ``moved`` times its own: a 2 %
    change is above the 1 % tolerance (``STEP_CHECK_TOLERANCE``) and the calibration warns,
    naming the row and the halved step, in ``warnings`` and in its JSON, not among the fit's
    own; 0.5 % is not; a row with no value at the half step (NaN) is left out of the check,
    which then has nothing to compare."""
    from types import SimpleNamespace

    from railbridge.studies.calibrate import STEP_CHECK_TOLERANCE

    predicted_row = Row("s2", "ddf", "left", 50)

    def value(row: Row, values: Mapping[str, float]) -> float:
        return 1.0 + 0.1 * values["damping"]

    model = SimpleNamespace(
        prefetch=_made_one_by_one,
        value=value,
        options=SimpleNamespace(model="pile", time_step=1e-3),
    )
    half = SimpleNamespace(
        prefetch=_made_one_by_one,
        value=lambda row, values: moved * value(row, values),
        options=SimpleNamespace(model="pile", time_step=5e-4),
    )
    model.at_time_step = lambda step: half
    data = [Measured(r, 1.1, np.nan) for r in ROWS]
    result = _damping_fit(model, data, Measured(predicted_row, 1.2, 1.1), 1.0)
    text = "with the time step halved to 0.5 ms"
    if math.isnan(moved):
        assert result.step_check is None
    else:
        assert result.step_check is not None
        assert result.step_check.largest_change == pytest.approx(moved - 1.0, rel=1e-9)
        assert (result.step_check.largest_change > STEP_CHECK_TOLERANCE) is warned
    said = [w for w in result.warnings if text in w]
    assert len(said) == int(warned)
    assert all(text not in w for w in result.fitted.warnings)
    assert result.as_dict()["warnings"] == list(result.warnings)
    if warned:
        assert said[0].startswith("the predictions move by 2.0 % (S2 DDF left 50 mph)")


def test_a_stored_run_is_read_back_instead_of_computed(tmp_path: Path) -> None:
    """``TrestleModel(store=...)`` appends each evaluation to a JSON-lines file and a new
    model on the same file reads it back bit for bit instead of computing it (the resume of
    a stopped fit); a line cut short by the stop and a line of another version are ignored.
    Checked on the calibration-test row (a static solve) and on a counted stand-in."""
    from railbridge.studies.calibrate import TrestleModel, defaults

    store = tmp_path / "runs.jsonl"
    row = Row("s2", "calib", "left", 0)
    values = defaults() | {"chord_ei": 1.1}
    first = TrestleModel(store=store)
    computed = first.value(row, values)
    calls: list[int] = []

    def counted() -> tuple[float, ...]:
        calls.append(1)
        return (0.1 + 0.2, 1.0 / 3.0)

    assert first._remembered(("stand-in",), counted) == (0.1 + 0.2, 1.0 / 3.0)
    with store.open("a", encoding="utf-8") as stream:
        stream.write('{"revision": "0000", "key": "(\'other\',)", "value": [1.0]}\n')
        stream.write('{"revision": "bb03')  # cut short
    second = TrestleModel(store=store)
    assert set(second.stored) == {repr(key) for key in first.cache}

    def not_again(*args: object) -> None:
        raise AssertionError("computed again, not read back")

    second._built = not_again  # type: ignore[method-assign]
    assert second.value(row, values) == computed  # exactly: JSON keeps a float's repr
    assert second._remembered(("stand-in",), counted) == (0.1 + 0.2, 1.0 / 3.0)
    assert calls == [1]
    assert second._remembered(("other",), lambda: (2.0,)) == (2.0,)  # not another revision's
    third = TrestleModel(store=store)  # the line after the cut one is whole
    assert third.stored[repr(("other",))] == (2.0,)


def test_protocol_b_refits_s2_from_every_other_minimum_of_s3s_fit(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """(b): when S3's fit has another indistinguishable minimum, S2's refit runs from it too,
    carrying that minimum's values of the parameters not refitted, and its prediction joins
    the prediction's alternatives (with its own other minima), so that ``minima_range``
    spans the choice among S3's minima as well. ``calibrate`` is a stand-in recording what
    it is given."""
    from railbridge.studies import calibrate as module

    seen: list[tuple[tuple[str, ...], dict[str, float]]] = []

    def prediction(after: float) -> tuple[Prediction, ...]:
        return (Prediction(Row("s2", "ddf", "left", 50), 1.5, 1.2, 1.1, after),)

    def stand_in(model, names, fit_rows, predict_rows, start, bounds, name, most, **options):  # type: ignore[no-untyped-def]
        seen.append((tuple(names), dict(start)))
        empty = module.Fit((), (), (), (), (), (), (), 0.1, 1, "", ())
        if name.startswith("(b) fit S3"):
            other = module.Alternative({"damping": 0.9, "fixity": 0.5}, 0.101, ())
            return module.Calibration(name, empty, (), (), (other,))
        if start["damping"] == 0.9:  # from S3's other minimum: bents 2, its own other one 3
            fitted = replace(empty, names=("bent_stiffness",), values=(2.0,), rms_residual=0.2)
            third = module.Alternative({"bent_stiffness": 3.0}, 0.21, prediction(1.5))
            return module.Calibration(name, fitted, (), prediction(1.3), (third,))
        fitted = replace(empty, names=("bent_stiffness",), values=(1.0,), rms_residual=0.19)
        return module.Calibration(name, fitted, (), prediction(1.2))

    monkeypatch.setattr(module.protocol, "calibrate", stand_in)
    model = module.TrestleModel(module.ModelOptions(seats="held"))
    results = module.validation_protocol(
        model, ("bent_stiffness", "damping", "fixity"), cases=("b",), start={"damping": 0.4}
    )
    assert [names for names, _ in seen] == [
        ("bent_stiffness", "damping", "fixity"),
        ("bent_stiffness",),
        ("bent_stiffness",),
    ]
    assert seen[2][1]["damping"] == 0.9 and seen[2][1]["fixity"] == 0.5
    transfer = results[-1]
    assert [dict(a.parameters) for a in transfer.alternatives] == [
        {"damping": 0.9, "fixity": 0.5, "bent_stiffness": 2.0},
        {"damping": 0.9, "fixity": 0.5, "bent_stiffness": 3.0},
    ]
    low, high = module.minima_range(results, "(b)")["S2 5.8A"]
    assert (low, high) == pytest.approx((0.0, 100.0 * (1.0 - 1.2 / 1.5)))  # 1.5 and 1.2


# A two-step fit of closed forms, as protocol (b) fits S3 and then S2: ``damping`` (c) is
# fitted with ``bent_stiffness`` (a) to S3's rows, ``a + c s``, and carried into the fit of
# ``chord_ei`` (b) to S2's rows, ``b u + c v``, which predicts ``b w + c z``. Linear in the
# parameters, so the delta method is exact but for the noise in each fit's ``s²``.
FIRST_ROWS = [Row("s3", r.quantity, r.side, r.speed) for r in ROWS]
SECOND_ROWS = ROWS
TARGET = Row("s2", "dlf", "left", 50)
U = {r: 1.0 + 5.0 * SPEED[r] for r in SECOND_ROWS}  # S2's rows 2.3-5.5: relative ≠ absolute
V = {r: 0.5 - SPEED[r] for r in SECOND_ROWS}
W, Z = 1.2, 0.8


def _two_step_value(row: Row, values: Mapping[str, float]) -> float:
    if row == TARGET:
        return W * values["chord_ei"] + Z * values["damping"]
    if row.bridge == "s3":
        return values["bent_stiffness"] + values["damping"] * SPEED[replace(row, bridge="s2")]
    return values["chord_ei"] * U[row] + values["damping"] * V[row]


def _two_step(
    rng: np.random.Generator,
    first_noise: float,
    second_noise: float,
    damping_upper: float = 5.0,
    first_start: Mapping[str, float] | None = None,
) -> tuple[Calibration, Calibration]:
    """The two fits on fresh noise; ``damping_upper`` bounds the damping in both, and the
    first fit starts at the truth updated with ``first_start``."""
    from types import SimpleNamespace

    from railbridge.studies.calibrate import calibrate, defaults

    truth = defaults() | {"bent_stiffness": 1.0, "damping": 1.0, "chord_ei": 1.0}
    model = SimpleNamespace(
        prefetch=_made_one_by_one, value=_two_step_value, options=SimpleNamespace(model="pile")
    )

    def rows(chosen: list[Row], noise: float) -> list[Measured]:
        return [
            Measured(r, _two_step_value(r, truth) * (1 + noise * rng.standard_normal()), np.nan)
            for r in chosen
        ]

    bounds = {
        "bent_stiffness": (0.1, 5.0),
        "damping": (0.05, damping_upper),
        "chord_ei": (0.3, 3.0),
    }
    first = calibrate(
        model,  # type: ignore[arg-type]
        ["bent_stiffness", "damping"],
        rows(FIRST_ROWS, first_noise),
        [],
        start=truth | dict(first_start or {}),
        bounds=bounds,
        check_step=False,
    )
    second = calibrate(
        model,  # type: ignore[arg-type]
        ["chord_ei"],
        rows(SECOND_ROWS, second_noise),
        [Measured(TARGET, 2.0, np.nan)],
        start=truth | first.fitted.parameters,
        bounds=bounds,
        check_step=False,
        carried_from=first.fitted,
    )
    return first, second


def test_carried_parameters_give_the_two_step_covariance_in_closed_form() -> None:
    """The prediction's variance of the two-step fit is ``w² C_b + (z + w db/dc)² C_c``:
    the refit's own (``C_b = s₂²/ΣJ²``, ``J = u/m``) and the carried ``c``'s (S3's
    variance of it), the second through the prediction directly and through the refit, which
    ``c`` moves by ``db/dc = -ΣJK/ΣJ²`` (``K = v/m``). A linear model's forward differences
    are exact to rounding: 1e-6."""
    first, second = _two_step(np.random.default_rng(3), 0.03, 0.01)
    measured = np.array([d.measured for d in second.fitted_on])
    jacobian = np.array([U[r] for r in SECOND_ROWS]) / measured
    carried = np.array([V[r] for r in SECOND_ROWS]) / measured
    residuals = np.array(second.fitted.residuals)
    own = float(residuals @ residuals) / (len(SECOND_ROWS) - 1) / float(jacobian @ jacobian)
    assert second.fitted.standard_errors[0] ** 2 == pytest.approx(own, rel=1e-6)
    moved = -float(jacobian @ carried) / float(jacobian @ jacobian)
    c_variance = first.fitted.standard_errors[first.fitted.names.index("damping")] ** 2
    expected = W**2 * own + (Z + W * moved) ** 2 * c_variance
    assert second.prediction_covariance[0][0] == pytest.approx(expected, rel=1e-6)
    assert second.predicted[0].after_standard_error == pytest.approx(math.sqrt(expected))


def test_carried_parameters_make_the_errors_match_the_two_step_scatter() -> None:
    """Monte Carlo: 400 two-step fits with fresh noise in both steps (3 % on S3's rows, 1 %
    on S2's). The mean reported standard error of the prediction must match the scatter of
    the predictions within 15 % (the sampling error of a 400-sample standard deviation, about
    4 %, and the bias of the mean of square roots of ``s²`` at four and five degrees of
    freedom, about 5 %). The refit's own share alone, the error a fit that ignored the
    carried covariance would report, is below 0.6 of the scatter here: the check can fail."""
    rng = np.random.default_rng(17)
    predicted, errors, own = [], [], []
    for _ in range(400):
        _, second = _two_step(rng, 0.03, 0.01)
        predicted.append(second.predicted[0].after)
        errors.append(second.predicted[0].after_standard_error)
        own.append(W * second.fitted.standard_errors[0])
    scatter = float(np.std(predicted, ddof=1))
    assert float(np.mean(errors)) == pytest.approx(scatter, rel=0.15)
    assert float(np.mean(own)) < 0.6 * scatter


def test_mae_standard_errors_carry_the_rows_correlation() -> None:
    """The MAE's standard error is the delta method's ``100 sqrt(gᵀPg)/n`` with ``g`` the
    rows' ``sign(y/m - 1)/m``: for two rows of standard errors 0.02 and 0.04 on measured 1
    and 2 (relative 2 % each), over-predicted, it is 2 % when their errors correlate fully
    and 2/√2 % when they are independent; a row under-predicted reverses its sign, so that
    a full correlation then cancels. A covariance of another shape gives NaN."""
    from railbridge.studies.calibrate import mae_standard_errors

    def rows(after: tuple[float, float]) -> list[Prediction]:
        return [
            Prediction(Row("s2", "ddf", "left", 50), 1.0, np.nan, np.nan, after[0]),
            Prediction(Row("s2", "ddf", "right", 50), 2.0, np.nan, np.nan, after[1]),
        ]

    def matrix(correlation: float) -> np.ndarray:
        sigma = np.array([0.02, 0.04])
        return np.array([[1.0, correlation], [correlation, 1.0]]) * np.outer(sigma, sigma)

    over = rows((1.1, 2.2))
    assert mae_standard_errors(over, matrix(1.0))["S2 5.8A"] == pytest.approx(2.0)
    assert mae_standard_errors(over, matrix(0.0))["S2 5.8A"] == pytest.approx(2.0 / math.sqrt(2))
    assert mae_standard_errors(rows((1.1, 1.8)), matrix(1.0))["S2 5.8A"] == pytest.approx(
        0.0, abs=1e-12
    )
    assert math.isnan(mae_standard_errors(over, ())["S2 5.8A"])


def test_a_row_without_a_value_loses_only_its_own_errors() -> None:
    """A predicted row that is not finite (a rail no wheel crosses) has NaN in its line and
    column of the covariance, and the other rows keep theirs; a carried fit without a
    covariance (as many rows as parameters) leaves every row without one."""
    from railbridge.studies.calibrate import Carried, prediction_covariance

    def line(values: Mapping[str, float], row: Row) -> float:
        return values["a"] + values["b"] * SPEED[row]

    rng = np.random.default_rng(5)
    truth = {"a": 1.0, "b": 0.3}
    bounds = {"a": (0.0, 5.0), "b": (-5.0, 5.0)}
    data = [Measured(r, line(truth, r) * (1 + 0.01 * rng.standard_normal()), np.nan) for r in ROWS]
    free = fit(line, data, ["a", "b"], truth, bounds)
    matrix = prediction_covariance(lambda v: [v["a"], np.nan], free, free.parameters, bounds)
    assert matrix[0, 0] > 0.0
    assert np.all(np.isnan(matrix[1])) and np.all(np.isnan(matrix[:, 1]))
    exact = fit(line, data[:2], ["a", "b"], truth, bounds)  # two rows, two parameters
    assert np.all(np.isnan(exact.standard_errors))
    carried = Carried(exact, ("b",), lambda v: np.array([v["a"] - 1.0] * 3))
    only_a = fit(line, data, ["a"], truth, {"a": (0.0, 5.0)}, fixed={"b": 0.3})
    assert np.all(
        np.isnan(prediction_covariance(lambda v: [v["a"]], only_a, truth, bounds, carried))
    )


CRAWL_ROWS = [Row("s2", "peak", side, 1) for side in ("left", "right")]


def _line_value(row: Row, values: Mapping[str, float]) -> float:
    """``a`` at crawl, ``a + b s`` at speed (``a`` the ``chord_ei``, ``b`` the ``damping``
    slot of the parameters)."""
    if row.quantity == "peak":
        return values["chord_ei"]
    return values["chord_ei"] + values["damping"] * SPEED[row]


def _left_out(rng: np.random.Generator, noise: float) -> list[Calibration]:
    """Leave one speed out over the line's rows with one noisy data set: the three fits share
    the crawl rows and each speed's rows are in two of them."""
    from types import SimpleNamespace

    from railbridge.studies.calibrate import calibrate, defaults

    truth = defaults() | {"chord_ei": 1.0, "damping": 0.3}
    model = SimpleNamespace(
        prefetch=_made_one_by_one, value=_line_value, options=SimpleNamespace(model="pile")
    )
    data = {
        r: Measured(r, _line_value(r, truth) * (1 + noise * rng.standard_normal()), np.nan)
        for r in ROWS + CRAWL_ROWS
    }
    return [
        calibrate(
            model,  # type: ignore[arg-type]
            ["chord_ei", "damping"],
            [data[r] for r in ROWS + CRAWL_ROWS if r.speed != left],
            [data[r] for r in ROWS if r.speed == left],
            start=truth,
            bounds={"chord_ei": (0.3, 3.0), "damping": (0.05, 5.0)},
            name=f"(c) S2: leave {left} mph out",
            check_step=False,
        )
        for left in (10, 30, 50)
    ]


def test_the_joint_covariance_of_fits_that_share_rows() -> None:
    """Its diagonal blocks are each fit's own covariance (``s² (JᵀJ)⁻¹``; 1e-9, rounding),
    and its off-diagonal blocks, for a model linear in its parameters, are exactly ``s_k s_l
    H_k E_kl H_lᵀ``, computed here from the closed-form Jacobian ``J = X/m`` (1e-6: the
    forward differences of a line are exact to rounding); fits with no row in common do not
    covary. The pooled predictions' covariance holds the calibrations' own in its diagonal
    blocks (1e-9)."""
    from railbridge.studies.calibrate import (
        joint_covariance,
        parameter_covariance,
        pooled_covariance,
    )

    calibrations = _left_out(np.random.default_rng(23), 0.01)
    fits = [c.fitted for c in calibrations]
    joint = joint_covariance(fits)
    assert joint is not None and joint.shape == (6, 6)
    for k, f in enumerate(fits):
        own = parameter_covariance(f)
        assert own is not None
        np.testing.assert_allclose(joint[2 * k : 2 * k + 2, 2 * k : 2 * k + 2], own, rtol=1e-9)

    influences = []
    for c in calibrations:
        measured = np.array([d.measured for d in c.fitted_on])
        design = (
            np.array([[1.0, 0.0 if r.quantity == "peak" else SPEED[r]] for r in c.fitted.rows])
            / measured[:, None]
        )
        residuals = np.array(c.fitted.residuals)
        spread = math.sqrt(float(residuals @ residuals) / (residuals.size - 2))
        influences.append(spread * np.linalg.pinv(design))
    first, second = fits[0].rows, fits[2].rows  # 10 mph left out and 50 mph left out
    shared = [r for r in first if r in second]
    expected = (
        influences[0][:, [first.index(r) for r in shared]]
        @ influences[2][:, [second.index(r) for r in shared]].T
    )
    np.testing.assert_allclose(joint[0:2, 4:6], expected, rtol=1e-6)

    apart = [replace(fits[0], rows=tuple(replace(r, bridge="s3") for r in fits[0].rows)), fits[1]]
    disjoint = joint_covariance(apart)
    assert disjoint is not None
    np.testing.assert_array_equal(disjoint[0:2, 2:4], 0.0)

    pooled_matrix = pooled_covariance(calibrations)
    for k, c in enumerate(calibrations):
        np.testing.assert_allclose(
            pooled_matrix[2 * k : 2 * k + 2, 2 * k : 2 * k + 2],
            np.array(c.prediction_covariance),
            rtol=1e-9,
        )


def test_the_joint_covariance_holds_a_parameter_on_its_bound() -> None:
    """A fit whose ``damping`` ended on a bound (its errors then the conditional ones of
    :func:`covariance`) shares nothing of it: its diagonal block is its own conditional
    covariance, zero in damping's lines (1e-9), and its cross block with another fit is
    ``s_k s_l h_k E_kl H_lᵀ`` with ``h_k`` the pseudo-inverse of the free column alone,
    ``chord_ei``'s closed-form ``1/m`` (1e-6: the line's forward differences are exact to
    rounding)."""
    from railbridge.studies.calibrate import joint_covariance, parameter_covariance
    from railbridge.studies.calibrate.fitting import Fit, covariance

    calibrations = _left_out(np.random.default_rng(29), 0.01)
    fits = [c.fitted for c in calibrations]
    first = fits[0]
    assert first.names == ("chord_ei", "damping")
    errors, correlation, _ = covariance(
        np.array(first.jacobian), np.array(first.residuals), list(first.names), ("damping",)
    )
    held = replace(
        first,
        standard_errors=tuple(errors),
        correlation=tuple(tuple(line) for line in correlation),
        on_bound=("damping",),
    )
    joint = joint_covariance([held, fits[2]])
    assert joint is not None
    own = parameter_covariance(held)
    assert own is not None and own[1, 1] == 0.0
    np.testing.assert_allclose(joint[0:2, 0:2], own, rtol=1e-9, atol=1e-15)

    def spread(f: Fit) -> float:
        residuals = np.array(f.residuals)
        return math.sqrt(float(residuals @ residuals) / (residuals.size - 2))

    measured = np.array([d.measured for d in calibrations[0].fitted_on])
    column = 1.0 / measured  # d(a/m - 1)/da, the free parameter's column
    influence = spread(first) * column / float(column @ column)
    second = calibrations[2]
    design = (
        np.array([[1.0, 0.0 if r.quantity == "peak" else SPEED[r]] for r in second.fitted.rows])
        / np.array([d.measured for d in second.fitted_on])[:, None]
    )
    other = spread(second.fitted) * np.linalg.pinv(design)
    shared = [r for r in first.rows if r in second.fitted.rows]
    expected = influence[[first.rows.index(r) for r in shared]] @ (
        other[:, [second.fitted.rows.index(r) for r in shared]].T
    )
    np.testing.assert_allclose(joint[0, 2:4], expected, rtol=1e-6)
    np.testing.assert_array_equal(joint[1, :], 0.0)


def test_pooled_errors_match_the_scatter_of_left_out_predictions() -> None:
    """Monte Carlo: 1000 noisy data sets (1 %) of the line, each calibrated leaving one speed
    out three times; the six pooled predictions' covariance, averaged over the data sets,
    against their scatter's. Each variance must be within 15 % (a 1000-sample variance has a
    sampling error of 4.5 %, so 3.3 of them) and each covariance, over the product of the two
    rows' scattered standard deviations, within 0.1 of their correlation (a correlation's
    sampling error is below 0.032 here). The fits covary through the rows they share: the 10
    and 30 mph predictions, of fits that share the 50 mph and crawl rows, correlate by 0.26,
    which treating the fits as independent (0) would miss, so the check can fail (the
    other pairs of speeds correlate by about 0: the 10-30 entries carry that power). The
    pooled MAE's error is the delta method over that covariance."""
    from railbridge.studies.calibrate import (
        mae_standard_errors,
        pooled_covariance,
        pooled_standard_errors,
    )

    rng = np.random.default_rng(29)
    predictions, reported = [], []
    for _ in range(1000):
        calibrations = _left_out(rng, 0.01)
        reported.append(pooled_covariance(calibrations))
        predictions.append([p.after for c in calibrations for p in c.predicted])
    scatter = np.cov(np.array(predictions).T)
    spread = np.sqrt(np.diag(scatter))
    mean = np.mean(reported, axis=0)
    np.testing.assert_allclose(np.diag(mean), np.diag(scatter), rtol=0.15)
    off = ~np.eye(6, dtype=bool)  # the covariances, in units of the scattered deviations
    correlation = np.corrcoef(np.array(predictions).T)
    np.testing.assert_allclose((mean / np.outer(spread, spread))[off], correlation[off], atol=0.1)
    assert abs(scatter[0, 2] / (spread[0] * spread[2])) > 0.2  # the fits do covary
    rows = [p for c in calibrations for p in c.predicted]
    assert pooled_standard_errors(calibrations, "(c) S2") == pytest.approx(
        mae_standard_errors(rows, pooled_covariance(calibrations))
    )


def test_pooled_errors_are_nan_without_a_covariance_and_refuse_carried_fits() -> None:
    """A fit without a covariance (its errors not estimated) or without its Jacobian leaves
    the pooled rows without errors; a calibration that carries an earlier fit's values is
    refused, its errors holding a covariance the joint one does not relate, and so is a fit
    that holds a row twice (rows are paired by equality)."""
    from railbridge.studies.calibrate import joint_covariance, pooled_covariance

    calibrations = _left_out(np.random.default_rng(31), 0.01)
    unknown = replace(
        calibrations[0].fitted, standard_errors=(math.nan,) * len(calibrations[0].fitted.names)
    )
    bounded = [replace(calibrations[0], fitted=unknown), *calibrations[1:]]
    assert np.all(np.isnan(pooled_covariance(bounded)))
    with pytest.raises(ValueError, match="carried"):
        pooled_covariance([replace(calibrations[0], carried=("damping",))])
    assert pooled_covariance([]).shape == (0, 0)
    # a fit without its Jacobian has nothing to pair; one that repeats a row cannot be paired
    fits = [c.fitted for c in calibrations]
    assert joint_covariance([replace(fits[0], jacobian=()), *fits[1:]]) is None
    twice = replace(fits[0], rows=(fits[0].rows[0], *fits[0].rows[:-1]))
    with pytest.raises(ValueError, match="repeats a row"):
        joint_covariance([twice])


def test_a_carried_fit_without_a_covariance_is_said_to_leave_no_errors() -> None:
    """Protocol (b) with S3's fit without a covariance (its errors not estimated): S2's
    predictions have no standard errors, and the calibration says why in one warning naming
    what it carries."""
    from types import SimpleNamespace

    from railbridge.studies.calibrate import calibrate

    first, second = _two_step(np.random.default_rng(41), 0.03, 0.01)
    assert not any("no standard errors" in w for w in second.warnings)
    model = SimpleNamespace(
        prefetch=_made_one_by_one, value=_two_step_value, options=SimpleNamespace(model="pile")
    )
    again = calibrate(
        model,  # type: ignore[arg-type]
        ["chord_ei"],
        second.fitted_on,  # type: ignore[arg-type]
        [Measured(TARGET, 2.0, np.nan)],
        start=dict(first.fitted.parameters) | {"chord_ei": 1.0},
        bounds={"bent_stiffness": (0.1, 5.0), "damping": (0.05, 5.0), "chord_ei": (0.3, 3.0)},
        check_step=False,
        carried_from=replace(first.fitted, standard_errors=(math.nan, math.nan)),
    )
    assert math.isnan(again.predicted[0].after_standard_error)
    (note,) = [w for w in again.warnings if "no standard errors" in w]
    assert "bent_stiffness, damping" in note and again.carried == ("bent_stiffness", "damping")


def test_a_carried_parameter_on_a_bound_is_held_there() -> None:
    """Protocol (b) with S3's fit ending ``damping`` on its bound (0.05-0.9, where the rows
    want about 1): the carried damping is held at 0.9 and carries no variance, and
    ``bent_stiffness``, the other carried value, does not reach S2's rows. The prediction's
    variance is then the refit's own share alone, ``w² C_b`` (the closed form of
    :func:`test_carried_parameters_give_the_two_step_covariance_in_closed_form` without its
    carried term; linear, so exact to rounding: 1e-6), and the calibration says the errors
    are conditional on damping held at its bound."""
    first, second = _two_step(
        np.random.default_rng(43), 0.01, 0.01, damping_upper=0.9, first_start={"damping": 0.5}
    )
    assert first.fitted.on_bound == ("damping",)
    assert np.isfinite(first.fitted.standard_errors[0])
    measured = np.array([d.measured for d in second.fitted_on])
    jacobian = np.array([U[r] for r in SECOND_ROWS]) / measured
    residuals = np.array(second.fitted.residuals)
    own = float(residuals @ residuals) / (len(SECOND_ROWS) - 1) / float(jacobian @ jacobian)
    assert second.prediction_covariance[0][0] == pytest.approx(W**2 * own, rel=1e-6)
    (note,) = [w for w in second.warnings if "conditional on" in w]
    assert "damping held at the bound" in note


def test_prefetched_runs_are_the_ones_made_one_by_one(tmp_path: Path) -> None:
    """``TrestleModel.prefetch`` makes the runs of several points at once on worker
    processes; what it keeps must be what the model makes one by one in this process, bit
    for bit (the model is deterministic; only where a run is made changes), counted and
    stored the same, and a value asked for afterwards is not made again. Two points, a
    crossing at two speeds and two static readings each, at a coarse 5 ms step."""
    from railbridge.studies.calibrate import ModelOptions, TrestleModel, defaults

    options = ModelOptions(time_step=5e-3)
    rows = [
        Row("s3", "ddf", "left", 10),
        Row("s3", "dlf", "right", 30),
        Row("s3", "rbm", "left", 1),
        Row("s3", "calib", "left", 0),
    ]
    points = [defaults() | {"damping": 0.8, "bent_play": 1.0}, defaults() | {"damping": 1.2}]
    at_once = TrestleModel(options, store=tmp_path / "runs.jsonl", workers=2)
    at_once.prefetch(points, rows)
    one_by_one = TrestleModel(options)
    expected = [one_by_one.value(row, point) for point in points for row in rows]
    assert at_once.cache == one_by_one.cache  # every run, all its values, exactly
    assert at_once.runs == one_by_one.runs == 4  # two speeds at two points
    lines = (tmp_path / "runs.jsonl").read_text(encoding="utf-8").splitlines()
    stored = {entry["key"]: entry["value"] for entry in map(json.loads, lines)}
    assert len(lines) == len(stored)  # each run stored once, in the order the workers ended
    assert stored == {repr(key): list(value) for key, value in one_by_one.cache.items()}

    def not_again(*args: object) -> None:
        raise AssertionError("made again, not taken from the prefetched runs")

    at_once._built = not_again  # type: ignore[method-assign]
    assert [at_once.value(row, point) for point in points for row in rows] == expected
    at_once.prefetch(points, rows)  # everything is there: nothing to make


def test_a_fit_hands_every_point_to_prefetch_before_evaluating_it() -> None:
    """``fit(prefetch=...)`` is given every set of values before any of them is evaluated
    (a residual's, the Jacobian's points, the screened points), so that a model can make
    their runs at once; and the fit is the same as without it."""
    handed: set[tuple[tuple[str, float], ...]] = set()
    calls: list[int] = []

    def prefetch(points: object) -> None:
        assert isinstance(points, list)
        calls.append(len(points))
        handed.update(tuple(sorted(p.items())) for p in points)

    def evaluate(values: Mapping[str, float], row: Row) -> float:
        assert tuple(sorted(values.items())) in handed, "evaluated before it was handed"
        return exponential(values, row)

    data = synthetic(0.01, 3)
    bounds = {"a": (0.1, 5.0), "b": (0.0, 2.0)}
    start = {"a": 1.0, "b": 0.1}
    told = fit(evaluate, data, ["a", "b"], start, bounds, screen=4, starts=2, prefetch=prefetch)
    alone = fit(exponential, data, ["a", "b"], start, bounds, screen=4, starts=2)
    assert told == alone
    assert calls[0] == 4  # the screened points, at once
    assert 3 in calls  # a Jacobian: its point and one step of each parameter
