"""Synthetic records made with known parameters are calibrated back to them.

The trestle model of S3 (``railbridge.studies.calibrate``, model ``pile``) is run with known
parameters (:data:`TRUTHS`); its DDF and DLF per rail at 30 and 50 mph and its crawl-speed
peak displacement per rail, with seeded relative noise of 0.5 %, are the "measured" rows (the
scatter of the two rails' crawl-speed ratios in Tables 5.7A, 5.8A is ten times that; 0.5 %
keeps the band narrow enough to be a test). The fit from the preset values must return the
truth within three of its reported standard errors (a 3-sigma band of a linearised fit), and
those errors must be small enough to say something (under 30 % of the value). Δt = 2 ms keeps
the test short: the truth and the fit use the same model, so the discretisation cancels.

The model's DLF is read as the shear-load circuit reads it (a wheel's force over a few inches
at midspan, :func:`~railbridge.results.factors.circuit_load_factors`, the largest over the
largest static wheel load as Table 5.7A divides), which depends on the span's damping less
than the largest force within a quarter span did (S3 at 50 mph, EI 0.85, fixity 0.4,
damping 0.1 to 0.6 of the measured ratio: 1.029 to 1.020 against 1.114 to 1.056). With all
three parameters free the single descent from the preset then stops in a second minimum
(damping 0.093, EI 0.795, fixity 0.561; rms 0.020 against the truth's 0.004, with a ridge
of 0.032 between them on the straight line), so that case is fitted as the
protocol's multi-start is (:func:`~railbridge.studies.calibrate.fit` with ``screen`` and
``starts``), which keeps the descent of least residual.
"""

from __future__ import annotations

import numpy as np
import pytest

from railbridge.studies.calibrate import Measured, ModelOptions, Row, TrestleModel, calibrate

#: The span's damping with the chords' EI, with the fixity of the lapped stringers' joints,
#: and all three together (EI and fixity correlate at -0.85 in that fit).
TRUTHS = (
    {"damping": 0.5, "chord_ei": 0.85},
    {"damping": 0.5, "fixity": 0.4},
    {"damping": 0.5, "chord_ei": 0.85, "fixity": 0.4},
)
ROWS = [
    Row("s3", quantity, side, speed)
    for quantity in ("ddf", "dlf")
    for side in ("left", "right")
    for speed in (30, 50)
] + [Row("s3", "peak", side, 1) for side in ("left", "right")]


@pytest.fixture(scope="module")
def model() -> TrestleModel:
    return TrestleModel(ModelOptions("pile", 2e-3, seats="elastic"))


def assert_recovered(
    model: TrestleModel,
    truths: dict[str, float],
    rows: list[Row],
    start: dict[str, float] | None = None,
    screen: int = 0,
    starts: int = 1,
) -> None:
    """Fit ``truths``' parameters from the preset (or ``start``) to ``rows`` made with
    ``truths`` plus the seeded noise; each must come back within 3 of its standard errors,
    and those be under 30 % of the value (module docstring)."""
    rng = np.random.default_rng(2026)
    data = [
        Measured(row, model.value(row, truths) * (1.0 + 0.005 * rng.standard_normal()), np.nan)
        for row in rows
    ]
    fitted = calibrate(
        model, tuple(truths), data, [], start, max_evaluations=20, screen=screen, starts=starts
    ).fitted
    for name, truth in truths.items():
        index = fitted.names.index(name)
        error = fitted.standard_errors[index]
        assert np.isfinite(error) and error < 0.3 * truth, fitted.as_dict()
        assert abs(fitted.values[index] - truth) < 3.0 * error, fitted.as_dict()


@pytest.mark.parametrize("truths", TRUTHS[:2], ids=lambda t: "-".join(t))
def test_known_parameters_are_recovered_within_their_uncertainty(
    model: TrestleModel, truths: dict[str, float]
) -> None:
    assert_recovered(model, truths, ROWS)


def test_three_parameters_are_recovered_by_the_multi_start(model: TrestleModel) -> None:
    """Damping, EI and fixity together, from the preset and from the two best of eight
    screened points (module docstring: the single descent stops in a second minimum)."""
    assert_recovered(model, TRUTHS[2], ROWS, screen=8, starts=2)


def test_bent_play_and_stiffness_are_recovered(model: TrestleModel) -> None:
    """The bents' play with their stiffness, elastic seats (the play makes the model
    nonlinear): the rows above and the crawl rigid-body movement per rail, which the two
    share (the settlement is about ``(1 - r) play + R/k``; the DDFs and DLFs tell them
    apart). Same noise and criteria."""
    rbm = [Row("s3", "rbm", side, 1) for side in ("left", "right")]
    assert_recovered(model, {"bent_stiffness": 1.5, "bent_play": 1.0}, ROWS + rbm)


def test_held_play_and_stiffness_are_recovered() -> None:
    """The same with held seats, the protocol's model: the rigid-body movement rows are then
    the troughs the span stays down by, at crawl (``rbm``) and at 30 and 50 mph
    (``trough``), as Table 5.4 gives them. 1.2 mm of play gives S3 troughs of 0.55-0.67 mm,
    as its measured 0.45-0.73 mm (with less the span lifts between axles and the rows are 0,
    which a relative residual cannot take). The fit starts at 1 mm of play, as the
    protocol's do (``PROTOCOL_START``: from no play the held troughs are clipped at zero and
    have no gradient). Same noise and criteria."""
    held = TrestleModel(ModelOptions("pile", 2e-3, seats="held"))
    troughs = [
        Row("s3", quantity, side, speed)
        for quantity, speeds in (("rbm", (1,)), ("trough", (30, 50)))
        for side in ("left", "right")
        for speed in speeds
    ]
    assert_recovered(
        held,
        {"bent_stiffness": 1.5, "bent_play": 1.2},
        ROWS + troughs,
        {"bent_play": 1.0},
    )
