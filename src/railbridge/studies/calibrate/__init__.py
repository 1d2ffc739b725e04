"""Calibrate the trestle model against the field measurements, and predict what was not fitted.

The thesis (Chapter 5) only *compares* its model with the measured dynamic factors. Here the
multi-span model of :mod:`railbridge.studies.trestle_effects` (lapped stringers on pile bents,
test train 2) is *fitted*: chosen physical parameters are adjusted by bounded least squares
(:func:`scipy.optimize.least_squares`) to chosen measured rows, and the fitted model then
predicts rows it never saw (:func:`validation_protocol`).

The measured rows (:func:`measured_rows`) are

* Table 5.7A, ``L_d / L_crawl``: the largest wheel-rail load at midspan at a speed over the one
  at 1 mph, per rail, at 10, 30 and 50 mph (the DLF);
* Table 5.8A, ``D_d / D_crawl``: the same for the midspan displacement net of rigid-body
  movement (the DDF);
* Table 5.4, the rigid-body movement at midspan at crawl speed (the bents' settlement under
  train 2), per rail, in m;
* Tables 5.8 + 5.4, the largest midspan displacement at crawl speed: the net displacement
  plus the rigid-body movement, as Table 5.6 adds them, per rail, in m.

The ratios are taken from the values printed in Tables 5.7 and 5.8 (not the two-digit ratios
of 5.7A / 5.8A), and so are the thesis's own predicted ratios beside them; NaN entries (a
channel that did not work) are left out. The model's numbers are reduced as the measurements
were: its DDF is the net displacement at midspan (the peak less the least value while the
train passes over midspan, Section 5.1.3) over the same of its quasi-static history
(:func:`net_ddf`); its DLF is what a shear-load circuit at the measured span's midspan
reads (:func:`~railbridge.results.factors.circuit_load_factors`: each wheel's filtered
contact force averaged over the circuit's few-inch triangular influence zone, Section 3.4.1,
as ``field reduce`` reads a record, the largest of them over the largest static wheel load,
as Table 5.7A divides Table 5.7's maximum loads), not the largest force within a quarter
span that :func:`railbridge.results.factors.summarise` reports; its rigid-body movement is,
with held seats, the least midspan displacement while the train passes (at speed, the
``trough``; at crawl, the same of the quasi-static path) and, with elastic seats, the
largest quasi-static mean settlement of the measured span's two bents under train 2's static
wheel loads (:func:`rigid_body_movement`); its crawl peak is the largest quasi-static midspan
displacement (:func:`crawl_peak`), and its calibration test the static midspan deflection
under the jacked wheel load (:func:`calibration_deflection`).

The parameters (:data:`PARAMETERS`) are physical and map onto the preset structure and the
train by :func:`apply`. Residuals are relative, ``(model - measured) / measured``. The
covariance of the fitted parameters is the Gauss–Newton one, ``(JᵀJ)⁻¹ s²`` with ``s²`` the
residual variance (sum of squares over rows less parameters), and an identifiability warning
is raised when two parameters correlate beyond :data:`CORRELATION_LIMIT` or the Jacobian is
(numerically) rank-deficient: the data cannot separate them.

The package's modules, each importing only those before it: :mod:`.rows` (the measured rows
and what is reported of them), :mod:`.readings` (the instruments' readings of the model),
:mod:`.model` (the parameters on the model, and the model's runs), :mod:`.fitting` (the
least squares), :mod:`.uncertainty` (the errors carried to the predictions),
:mod:`.calibration` (one fit and its predictions) and :mod:`.protocol` (the validation
protocol). Everything public is importable from the package itself.
"""

from __future__ import annotations

from railbridge.studies.calibrate.calibration import (
    STEP_CHECK_TOLERANCE,
    STEP_CHECKED,
    Alternative,
    Calibration,
    StepCheck,
    calibrate,
    step_check,
)
from railbridge.studies.calibrate.fitting import (
    CORRELATION_LIMIT,
    DISTINCT,
    INDISTINGUISHABLE,
    RANK_TOLERANCE,
    Descent,
    Fit,
    check_start,
    covariance,
    fit,
    forward_gradient,
    screening_points,
)
from railbridge.studies.calibrate.model import (
    COMPUTED_WITH,
    DEFAULT_TIME_STEP,
    IRREGULARITY_BAND,
    IRREGULARITY_TAPER,
    MODELS,
    SEAT_KINDS,
    ModelKind,
    ModelOptions,
    TrestleModel,
    apply,
    check_parameters,
    defaults,
    entry_states,
    irregularity_of,
    model_revision,
)
from railbridge.studies.calibrate.protocol import (
    PROTOCOL_QUANTITIES,
    PROTOCOL_START,
    TRANSFER_REFIT,
    minima_range,
    pooled,
    pooled_covariance,
    pooled_standard_errors,
    validation_protocol,
)
from railbridge.studies.calibrate.readings import (
    CALIBRATION_LOAD,
    OFF_TRACK,
    calibration_deflection,
    crawl_peak,
    net_ddf,
    net_factors,
    rigid_body_movement,
)
from railbridge.studies.calibrate.rows import (
    BRIDGES,
    CALIBRATION_ROWS,
    CRAWL_LIMIT_MPH,
    SIDES,
    SPEEDS,
    TABLE_5_4_ROWS,
    TABLES,
    TRAIN,
    Array,
    Bridge,
    Measured,
    Prediction,
    Row,
    json_mean_absolute_errors,
    json_number,
    mean_absolute_errors,
    measured_rows,
    nearest_mph,
    parse_speeds,
    reduced_rows,
)
from railbridge.studies.calibrate.uncertainty import (
    Carried,
    joint_covariance,
    mae_standard_errors,
    parameter_covariance,
    prediction_covariance,
    prediction_error,
    root_variance,
    sandwich,
)

__all__ = [
    "BRIDGES",
    "CALIBRATION_LOAD",
    "CALIBRATION_ROWS",
    "COMPUTED_WITH",
    "CORRELATION_LIMIT",
    "CRAWL_LIMIT_MPH",
    "DEFAULT_TIME_STEP",
    "DISTINCT",
    "INDISTINGUISHABLE",
    "IRREGULARITY_BAND",
    "IRREGULARITY_TAPER",
    "MODELS",
    "OFF_TRACK",
    "PROTOCOL_QUANTITIES",
    "PROTOCOL_START",
    "RANK_TOLERANCE",
    "SEAT_KINDS",
    "SIDES",
    "SPEEDS",
    "STEP_CHECKED",
    "STEP_CHECK_TOLERANCE",
    "TABLES",
    "TABLE_5_4_ROWS",
    "TRAIN",
    "TRANSFER_REFIT",
    "Alternative",
    "Array",
    "Bridge",
    "Calibration",
    "Carried",
    "Descent",
    "Fit",
    "Measured",
    "ModelKind",
    "ModelOptions",
    "Prediction",
    "Row",
    "StepCheck",
    "TrestleModel",
    "apply",
    "calibrate",
    "calibration_deflection",
    "check_parameters",
    "check_start",
    "covariance",
    "crawl_peak",
    "defaults",
    "entry_states",
    "fit",
    "forward_gradient",
    "irregularity_of",
    "joint_covariance",
    "json_mean_absolute_errors",
    "json_number",
    "mae_standard_errors",
    "mean_absolute_errors",
    "measured_rows",
    "minima_range",
    "model_revision",
    "nearest_mph",
    "net_ddf",
    "net_factors",
    "parameter_covariance",
    "parse_speeds",
    "pooled",
    "pooled_covariance",
    "pooled_standard_errors",
    "prediction_covariance",
    "prediction_error",
    "reduced_rows",
    "rigid_body_movement",
    "root_variance",
    "sandwich",
    "screening_points",
    "step_check",
    "validation_protocol",
]
