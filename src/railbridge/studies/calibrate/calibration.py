"""One calibration (:func:`calibrate`): a fit on some rows, the predictions of
others with their standard errors, the predictions at the fit's other indistinguishable
minima, and the predictions run again at half the time step (:func:`step_check`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from railbridge.studies.calibrate.fitting import Fit, Prefetch, fit, forward_gradient
from railbridge.studies.calibrate.model import TrestleModel, check_parameters, defaults
from railbridge.studies.calibrate.rows import (
    Array,
    Measured,
    Prediction,
    json_mean_absolute_errors,
    json_number,
)
from railbridge.studies.calibrate.uncertainty import (
    Carried,
    mae_standard_errors,
    parameter_covariance,
    prediction_covariance,
    root_variance,
)
from railbridge.studies.calibrate_parameters import PARAMETERS


@dataclass(frozen=True)
class Alternative:
    """The predicted rows of a calibration at another minimum that its fitted rows cannot
    tell from the kept one (:attr:`Fit.alternatives`): how far the prediction depends on
    which minimum the descent found."""

    parameters: Mapping[str, float]
    """The values that differ from the kept calibration's: its fitted parameters at the
    other minimum (and, in protocol (b), the values carried over from another minimum of
    the first fit)."""
    rms_residual: float
    """On the calibration's fitted rows."""
    predicted: tuple[Prediction, ...]
    origin: str = "another minimum of this fit"

    def as_dict(self) -> dict[str, object]:
        """JSON-ready."""
        return {
            "origin": self.origin,
            "parameters": dict(self.parameters),
            "rms_residual": self.rms_residual,
            "predicted": [p.as_dict() for p in self.predicted],
            "mae_predicted_percent": json_mean_absolute_errors(self.predicted),
        }


@dataclass(frozen=True)
class Calibration:
    """A fit on some rows and the predictions of others (:func:`calibrate`)."""

    name: str
    fitted: Fit
    fitted_on: tuple[Prediction, ...]
    predicted: tuple[Prediction, ...]
    alternatives: tuple[Alternative, ...] = ()
    """The predicted rows at each of the fit's other indistinguishable minima."""
    step_check: StepCheck | None = None
    """The predicted rows run again at half the time step (None: no row depends on it)."""
    prediction_covariance: tuple[tuple[float, ...], ...] = ()
    """The covariance of the predicted rows' *after* values that the fitted (and carried)
    parameters imply (:func:`prediction_covariance`; empty where none is estimated)."""
    prediction_gradient: tuple[tuple[float, ...], ...] = ()
    """The predicted rows' forward-difference gradient in the fitted parameters (rows ×
    parameters, the fit's own steps; empty where no covariance is estimated), from which
    :func:`pooled_covariance` relates calibrations whose fits share rows."""
    carried: tuple[str, ...] = ()
    """The parameters held at an earlier fit's values whose covariance is carried into the
    predictions (protocol (b))."""
    notes: tuple[str, ...] = ()
    """What the calibration says of its predictions' errors beyond the fit's warnings: that
    they have none because the fit they carry values from has no covariance, or that they
    are conditional on parameters held at a bound."""

    @property
    def mae_standard_errors(self) -> dict[str, float]:
        """Per table, the standard error (%) of the predicted rows' mean absolute error after
        calibration (:func:`mae_standard_errors`; NaN where no covariance is estimated)."""
        return mae_standard_errors(self.predicted, self.prediction_covariance)

    @property
    def warnings(self) -> tuple[str, ...]:
        """The fit's warnings, the calibration's :attr:`notes`, and the step check's when
        the predictions move with it."""
        check = self.step_check
        if check is None or check.largest_change <= STEP_CHECK_TOLERANCE:
            return (*self.fitted.warnings, *self.notes)
        return (*self.fitted.warnings, *self.notes, check.warning())

    def as_dict(self) -> dict[str, object]:
        """JSON-ready."""
        return {
            "name": self.name,
            "fit": self.fitted.as_dict(),
            "fitted_on": [p.as_dict() for p in self.fitted_on],
            "predicted": [p.as_dict() for p in self.predicted],
            "mae_fitted_on_percent": json_mean_absolute_errors(self.fitted_on),
            "mae_predicted_percent": json_mean_absolute_errors(self.predicted),
            "mae_predicted_standard_error_percent": {
                table: json_number(error) for table, error in self.mae_standard_errors.items()
            },
            "prediction_covariance": [
                [json_number(c) for c in line] for line in self.prediction_covariance
            ],
            "prediction_gradient": [
                [json_number(c) for c in line] for line in self.prediction_gradient
            ],
            "carried": list(self.carried),
            "alternatives": [a.as_dict() for a in self.alternatives],
            "step_check": None if self.step_check is None else self.step_check.as_dict(),
            "warnings": list(self.warnings),
        }


#: The relative change of a predicted DLF or DDF with the time step halved above which the
#: calibration warns that the step is too coarse at the fitted values: 1 % of the row's
#: value, about 0.012 of a factor of 1.2. It bounds the change, not the error: with a
#: second-order integrator the error at the full step is about 4/3 of the change, and where
#: the change is not yet in that regime (a weakly damped fit) passing says less
#: (docs/calibration.md, "The time step").
STEP_CHECK_TOLERANCE = 0.01

#: The predicted quantities the step check runs again: the dynamic factors, which come from
#: a crossing (the crawl and calibration rows are static states; a trough, in metres and
#: often near zero, has no relative change to speak of).
STEP_CHECKED = ("dlf", "ddf")


@dataclass(frozen=True)
class StepCheck:
    """A calibration's predicted rows at its fitted values run again at half the time step:
    the largest relative change of a row, and which (a second-order integrator's error at
    the full step is about 4/3 of it)."""

    time_step: float
    """The halved step (s)."""
    largest_change: float
    row: str

    def warning(self) -> str:
        """What the calibration says when the change is above :data:`STEP_CHECK_TOLERANCE`."""
        return (
            f"the predictions move by {100 * self.largest_change:.1f} % ({self.row}) with the "
            f"time step halved to {1e3 * self.time_step:g} ms: the step is too coarse at the "
            f"fitted values; run again with a smaller --time-step"
        )

    def as_dict(self) -> dict[str, object]:
        """JSON-ready."""
        return {
            "time_step_s": self.time_step,
            "largest_relative_change": self.largest_change,
            "row": self.row,
        }


def step_check(
    model: TrestleModel, predicted: Sequence[Prediction], values: Mapping[str, float]
) -> StepCheck | None:
    """The predicted DLF and DDF rows at ``values`` with ``model``'s time step halved: the
    largest relative change and its row. None when no row has a value at both steps (no
    such row predicted, or none with a finite, nonzero value: a rail no wheel crosses)."""
    rows = [
        p
        for p in predicted
        if p.row.quantity in STEP_CHECKED and math.isfinite(p.after) and p.after
    ]
    if not rows:
        return None
    half = model.at_time_step(0.5 * model.options.time_step)
    half.prefetch([values], [p.row for p in rows])
    changes = [abs(half.value(p.row, values) / p.after - 1.0) for p in rows]
    finite = [(c, p) for c, p in zip(changes, rows, strict=True) if math.isfinite(c)]
    if not finite:
        return None
    change, worst = max(finite, key=lambda pair: pair[0])
    return StepCheck(half.options.time_step, change, worst.row.label())


def calibrate(
    model: TrestleModel,
    names: Sequence[str],
    fit_rows: Sequence[Measured],
    predict_rows: Sequence[Measured],
    start: Mapping[str, float] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    name: str = "calibration",
    max_evaluations: int = 40,
    before: Mapping[str, float] | None = None,
    screen: int = 0,
    prediction_errors: bool = True,
    starts: int = 1,
    check_step: bool = True,
    carried_from: Fit | None = None,
) -> Calibration:
    """Fit ``names`` to ``fit_rows`` with ``model``, then predict ``predict_rows`` with the
    fitted values (the parameters are the same scales on each bridge's preset, so a fit on
    one bridge predicts the other changing only what its preset holds from its own
    measurements: spans, deck, calibration stiffness, bents sized to its rigid-body
    movement, damping). The *before* values of the rows are the model's at ``before``
    (default: at the start). The predicted rows' standard errors and covariance are the
    fitted parameters' (:func:`prediction_covariance`); with ``carried_from``, the fit whose
    values ``start`` holds for the parameters not fitted here, its covariance is carried
    into them too, directly and through this fit (protocol (b)). ``prediction_errors``
    False leaves them out (and the model runs they take). ``screen`` and ``starts`` are
    :func:`fit`'s; the predicted rows
    are also given at each other minimum the fitted rows cannot tell from the kept one
    (``alternatives``), and, with ``check_step``, run again at half the time step at the
    kept one (:func:`step_check`)."""
    check_parameters(names, model.options.model)
    first = defaults() | dict(start or {})
    reference = first if before is None else defaults() | dict(before)
    limits = {n: (PARAMETERS[n].lower, PARAMETERS[n].upper) for n in names} | dict(bounds or {})

    def ahead(data: Sequence[Measured]) -> Prefetch:
        """The model's runs of ``data``'s rows at the points it is given, made at once."""
        chosen = [d.row for d in data]
        return lambda points: model.prefetch(points, chosen)

    fitted = fit(
        lambda values, row: model.value(row, values),
        fit_rows,
        names,
        first,
        limits,
        fixed={k: v for k, v in first.items() if k not in names},
        max_evaluations=max_evaluations,
        screen=screen,
        starts=starts,
        prefetch=ahead(fit_rows),
    )
    after = first | fitted.parameters

    def rows(data: Sequence[Measured], errors: Array | None) -> tuple[Prediction, ...]:
        ahead(data)([reference, after])
        return tuple(
            Prediction(
                d.row,
                d.measured,
                d.thesis,
                model.value(d.row, reference),
                model.value(d.row, after),
                math.nan if errors is None else root_variance(float(errors[i, i])),
            )
            for i, d in enumerate(data)
        )

    matrix = None
    gradient: Array | None = None
    names_carried: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    if prediction_errors and fitted.names and predict_rows:
        carried = None
        stepped = limits
        if carried_from is not None:
            names_carried = tuple(n for n in carried_from.names if n not in fitted.names)
            if parameter_covariance(carried_from) is None:
                notes = (
                    "the predictions have no standard errors: the fit they carry "
                    f"{', '.join(names_carried)} from has no covariance (too few rows, a "
                    "rank-deficient Jacobian or every parameter on a bound)",
                )
            measured = np.array([d.measured for d in fit_rows])
            carried = Carried(
                carried_from,
                names_carried,
                lambda values: (
                    np.array([model.value(d.row, values) for d in fit_rows]) / measured - 1.0
                ),
                ahead(fit_rows),
            )
            stepped = {
                n: (PARAMETERS[n].lower, PARAMETERS[n].upper) for n in names_carried
            } | limits

        def predict(values: Mapping[str, float]) -> list[float]:
            return [model.value(d.row, values) for d in predict_rows]

        if carried_from is not None and parameter_covariance(carried_from) is None:
            # the carried fit has no covariance: no model runs for none
            matrix = np.full((len(predict_rows), len(predict_rows)), math.nan)
        else:
            if parameter_covariance(fitted) is not None:
                gradient = forward_gradient(
                    predict, after, fitted.names, fitted.steps, stepped, ahead(predict_rows)
                )
            matrix = prediction_covariance(
                predict, fitted, after, stepped, carried, gradient, ahead(predict_rows)
            )
            held = [
                *fitted.on_bound,
                *(n for n in names_carried if carried_from and n in carried_from.on_bound),
            ]
            if held and np.any(np.isfinite(matrix)):
                notes = (
                    "the predictions' standard errors are conditional on "
                    f"{', '.join(held)} held at the bound where the fit ended "
                    f"{'it' if len(held) == 1 else 'them'}",
                )
    predicted = rows(predict_rows, matrix)
    alternatives = []
    ahead(predict_rows)(
        [first | dict(zip(fitted.names, d.values, strict=True)) for d in fitted.alternatives]
    )
    for descent in fitted.alternatives:
        other = dict(zip(fitted.names, descent.values, strict=True))
        values = first | other
        again = tuple(
            replace(p, after=model.value(p.row, values), after_standard_error=math.nan)
            for p in predicted
        )
        alternatives.append(Alternative(other, descent.rms_residual, again))
    return Calibration(
        name,
        fitted,
        rows(fit_rows, None),
        predicted,
        tuple(alternatives),
        step_check(model, predicted, after) if check_step else None,
        () if matrix is None else tuple(tuple(float(c) for c in line) for line in matrix),
        () if gradient is None else tuple(tuple(float(c) for c in line) for line in gradient),
        names_carried,
        notes,
    )
