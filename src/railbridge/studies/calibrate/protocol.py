"""The validation protocol (:func:`validation_protocol`): (a) fit on 10 and 30 mph,
predict 50 mph; (b) fit on S3, predict S2 changing only what was measured on S2; (c) leave
one speed out; with the pooled leave-one-out errors (:func:`pooled`,
:func:`pooled_standard_errors`) and their range over the fits' minima
(:func:`minima_range`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace

import numpy as np
import scipy.linalg

from railbridge.errors import InputError
from railbridge.studies.calibrate.calibration import Alternative, Calibration, calibrate
from railbridge.studies.calibrate.model import TrestleModel, defaults
from railbridge.studies.calibrate.rows import (
    BRIDGES,
    SPEEDS,
    Array,
    mean_absolute_errors,
    measured_rows,
)
from railbridge.studies.calibrate.uncertainty import joint_covariance, mae_standard_errors, sandwich
from railbridge.studies.calibrate_parameters import (
    CRAWL_QUANTITIES,
    PROTOCOL_PARAMETERS,
    QUANTITIES,
)

#: The quantities the validation protocol fits.
PROTOCOL_QUANTITIES = QUANTITIES
#: In protocol (b), the parameters that S2's own measurements of its calibration stiffness
#: (Table 3.2), its rigid-body movement (Table 5.4, at crawl and at speed) and its largest
#: crawl displacement (what was measured on S2 besides its geometry and damping) set again
#: after the fit on S3: the bents' stiffness and play and the chords' stiffness. The others
#: (damping as a scale on S2's measured ratio, the joints' fixity) are carried over from S3.
TRANSFER_REFIT = {"bent_stiffness": "rbm", "chord_ei": "peak", "bent_play": "trough"}
"""Each with the row of S2's own that measures it: it is refitted only when that row is
fitted (the play by the rigid-body movement at speed, Table 5.4)."""


#: Where the protocol's fits start ``bent_play`` (mm) with held seats, the rest at the
#: presets: from no play a held model's trough is an uplift, which the reduction does not
#: let below zero, so the rigid-body movement rows do not depend on the play there and the
#: descent would have no gradient to follow. 1 mm is within the measured movements (Table
#: 5.4: 0.45-2.50 mm).
PROTOCOL_START = {"bent_play": 1.0}


def validation_protocol(
    model: TrestleModel,
    names: Sequence[str] = PROTOCOL_PARAMETERS,
    quantities: Sequence[str] = PROTOCOL_QUANTITIES,
    cases: Sequence[str] = ("a", "b", "c"),
    progress: Callable[[str], None] | None = None,
    start: Mapping[str, float] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    max_evaluations: int = 40,
    screen: int = 0,
    starts: int = 1,
) -> list[Calibration]:
    """The protocol of the issue, each fit on rows that exclude the predicted ones:

    (a) per bridge, fit on 10 and 30 mph, predict 50 mph;
    (b) fit on S3 (all speeds), predict S2 (all speeds);
    (c) per bridge, leave one speed out: fit on the other two, predict it.

    The crawl rows (``rbm``, Table 5.4; ``peak``, Tables 5.8 + 5.4), when among
    ``quantities``, are always in the fit: they are static measurements, not predictions of
    speed. The ``trough`` rows (Table 5.4 at speed) are fitted at the fitted speeds and never
    predicted. (b) is two fits: S3's, then :data:`TRANSFER_REFIT` fitted again to S2's
    static rows (its calibration test, crawl rigid-body movement and crawl peaks) and its
    rigid-body movements at every speed alone, S3's other values kept; S2 is predicted with
    the second.

    Each fit starts from ``start`` over :data:`PROTOCOL_START` (with held seats, for the
    parameters fitted) over the presets, but for (b)'s refit on S2, which starts from S3's
    fitted values: the transfer changes S3's calibrated model only as far as S2's own
    measurements ask. *before* is the model at ``start`` over the presets."""
    dynamic = [q for q in quantities if q not in CRAWL_QUANTITIES]
    static = [q for q in quantities if q in CRAWL_QUANTITIES]
    results = []
    before = dict(start or {})
    held = model.options.seats == "held"
    start = {k: v for k, v in PROTOCOL_START.items() if held and k in names} | before

    def run(
        label: str,
        bridge_fit: str,
        fit_speeds: Sequence[int],
        bridge_predict: str,
        predict_speeds: Sequence[int],
    ) -> None:
        if progress is not None:
            progress(f"protocol {label}")
        fit_rows = measured_rows((bridge_fit,), dynamic, fit_speeds) + measured_rows(
            (bridge_fit,), static
        )
        predict_rows = measured_rows((bridge_predict,), ("dlf", "ddf"), predict_speeds)
        results.append(
            calibrate(
                model,
                names,
                fit_rows,
                predict_rows,
                start,
                bounds,
                label,
                max_evaluations,
                before=before,
                screen=screen,
                starts=starts,
            )
        )

    for case in cases:
        if case == "a":
            for bridge in ("s3", "s2"):
                run(
                    f"(a) {BRIDGES[bridge].label}: fit 10, 30 mph; predict 50 mph",
                    bridge,
                    (10, 30),
                    bridge,
                    (50,),
                )
        elif case == "b":
            results += _transfer(
                model,
                names,
                quantities,
                start,
                bounds,
                before,
                progress,
                {"max_evaluations": max_evaluations, "screen": screen, "starts": starts},
            )
        elif case == "c":
            for bridge in ("s3", "s2"):
                for left_out in SPEEDS:
                    kept = tuple(s for s in SPEEDS if s != left_out)
                    run(
                        f"(c) {BRIDGES[bridge].label}: leave {left_out} mph out",
                        bridge,
                        kept,
                        bridge,
                        (left_out,),
                    )
        else:
            raise InputError("--protocol", case, "a, b or c")
    return results


def _transfer(
    model: TrestleModel,
    names: Sequence[str],
    quantities: Sequence[str],
    start: Mapping[str, float],
    bounds: Mapping[str, tuple[float, float]] | None,
    before: Mapping[str, float],
    progress: Callable[[str], None] | None,
    descent: Mapping[str, int],
) -> list[Calibration]:
    """Protocol (b) (:func:`validation_protocol`): the fit on S3, then, when S2 measured some
    of ``names`` (:data:`TRANSFER_REFIT`), their refit to S2's own rows and the prediction
    of S2. The refit starts from S3's fitted values (``calibration.json`` records them as its
    parameters' ``start``). It runs from each other minimum of S3's fit as well, and its predictions
    there join the prediction's ``alternatives``: the choice among S3's minima is carried
    into S2's. ``descent`` holds :func:`calibrate`'s ``max_evaluations``, ``screen`` and
    ``starts``."""
    dynamic = [q for q in quantities if q not in CRAWL_QUANTITIES]
    static = [q for q in quantities if q in CRAWL_QUANTITIES]
    own = [n for n, row in TRANSFER_REFIT.items() if n in names and row in quantities]
    own_rows = measured_rows(("s2",), static) + measured_rows(
        ("s2",), [q for q in dynamic if q == "trough"], SPEEDS
    )
    predict_rows = measured_rows(("s2",), ("dlf", "ddf"), SPEEDS)
    most, screen, starts = descent["max_evaluations"], descent["screen"], descent["starts"]
    if progress is not None:
        progress("protocol (b) fit S3")
    first = calibrate(
        model,
        names,
        measured_rows(("s3",), dynamic, SPEEDS) + measured_rows(("s3",), static),
        () if own else predict_rows,
        start,
        bounds,
        "(b) fit S3 10, 30, 50 mph" + ("" if own else "; predict S2"),
        most,
        before=before,
        screen=screen,
        starts=starts,
    )
    if not own:
        return [first]

    def refit(carried: Mapping[str, float], kept: bool = True) -> Calibration:
        # the kept refit carries S3's covariance into S2's predictions and checks the step;
        # a refit from another minimum gives only its predictions (an alternative's have no
        # standard errors)
        return calibrate(
            model,
            own,
            own_rows,
            predict_rows,
            defaults() | dict(start) | dict(carried),
            bounds,
            f"(b) predict S2: S3's fit, {', '.join(own)} from S2's own static rows and troughs",
            most,
            before=before,
            screen=screen,
            starts=starts,
            prediction_errors=kept,
            check_step=kept,
            carried_from=first.fitted if kept else None,
        )

    if progress is not None:
        progress("protocol (b), S2's static rows and rigid-body movement")
    transfer = refit(first.fitted.parameters)
    others: list[Alternative] = []
    origin = "S2's refit from another minimum of S3's fit"
    for other in first.alternatives:
        if progress is not None:
            progress("protocol (b), S2's refit from another minimum of S3's fit")
        carried = {k: v for k, v in other.parameters.items() if k not in own}
        again = refit(first.fitted.parameters | dict(other.parameters), kept=False)
        others.append(
            Alternative(
                carried | again.fitted.parameters,
                again.fitted.rms_residual,
                again.predicted,
                origin,
            )
        )
        others += [
            Alternative(carried | dict(a.parameters), a.rms_residual, a.predicted, origin)
            for a in again.alternatives
        ]
    return [first, replace(transfer, alternatives=transfer.alternatives + tuple(others))]


def pooled(calibrations: Sequence[Calibration], prefix: str) -> dict[str, dict[str, float]]:
    """The mean absolute errors over the predicted rows of every calibration whose name
    starts with ``prefix`` (leave-one-speed-out: each speed predicted once)."""
    return mean_absolute_errors([p for c in _named(calibrations, prefix) for p in c.predicted])


def _named(calibrations: Sequence[Calibration], prefix: str) -> list[Calibration]:
    """The calibrations whose names start with ``prefix`` (``"(c) S2"``: a protocol case's)."""
    return [c for c in calibrations if c.name.startswith(prefix)]


def pooled_covariance(calibrations: Sequence[Calibration]) -> Array:
    """The covariance of the predicted rows of several calibrations, in order, when their
    fits share rows (protocol (c)): ``P_kl = A_k Cov(θ̂_k, θ̂_l) A_lᵀ``, with ``A_k`` each
    calibration's prediction gradient and the fits' joint covariance
    (:func:`joint_covariance`). The diagonal blocks are the calibrations' own
    :attr:`Calibration.prediction_covariance`. NaN everywhere where a fit has no covariance,
    and in a row's line and column where it or its gradient has no value. Calibrations that
    carry an earlier fit's values are refused: their predictions' errors hold the earlier
    fit's covariance too, which this does not relate."""
    if any(c.carried for c in calibrations):
        raise ValueError("pooled_covariance relates fits of their own rows, not carried ones")
    size = sum(len(c.predicted) for c in calibrations)
    if size == 0:
        return np.zeros((0, 0))
    joint = joint_covariance([c.fitted for c in calibrations])
    gradients = [np.array(c.prediction_gradient, dtype=float) for c in calibrations]
    if joint is None or any(
        g.shape != (len(c.predicted), len(c.fitted.names))
        for g, c in zip(gradients, calibrations, strict=True)
    ):
        return np.full((size, size), math.nan)
    stacked = scipy.linalg.block_diag(*gradients)
    after = np.array([p.after for c in calibrations for p in c.predicted], dtype=float)
    bad = ~(np.isfinite(after) & np.all(np.isfinite(stacked), axis=1))
    return sandwich([(stacked, joint)], bad)


def pooled_standard_errors(calibrations: Sequence[Calibration], prefix: str) -> dict[str, float]:
    """Per bridge and table, the standard error (%) of :func:`pooled`'s mean absolute error
    after calibration, from the predicted rows' joint covariance (:func:`pooled_covariance`;
    :func:`mae_standard_errors`): in leave-one-speed-out each speed's rows are fitted in the
    other fits, so the pooled rows' errors correlate across fits."""
    chosen = _named(calibrations, prefix)
    return mae_standard_errors([p for c in chosen for p in c.predicted], pooled_covariance(chosen))


def minima_range(
    calibrations: Sequence[Calibration], prefix: str
) -> dict[str, tuple[float, float]]:
    """Per bridge and table, the least and the largest mean absolute error (%) after
    calibration over the predicted rows of the calibrations whose names start with
    ``prefix``, when each of them may have ended in its kept minimum or in any of its
    indistinguishable others (:attr:`Calibration.alternatives`): how much of a result is
    the descent's choice among minima the fitted rows cannot tell apart."""
    low: dict[str, float] = {}
    high: dict[str, float] = {}
    count: dict[str, int] = {}
    for c in _named(calibrations, prefix):
        options = [c.predicted, *(a.predicted for a in c.alternatives)]
        sums: list[dict[str, float]] = []
        for predicted in options:
            totals: dict[str, float] = {}
            for p in predicted:
                key = p.row.group
                totals[key] = totals.get(key, 0.0) + 100.0 * abs(p.after / p.measured - 1.0)
            sums.append(totals)
        for p in c.predicted:
            key = p.row.group
            count[key] = count.get(key, 0) + 1
        for key in sums[0]:
            # NaN (a model run that failed) wherever it is, not dropped by min/max's order
            found = [t.get(key, math.nan) for t in sums]
            low[key] = low.get(key, 0.0) + min(found)
            high[key] = high.get(key, 0.0) + max(found)
            if any(math.isnan(v) for v in found):
                low[key] = high[key] = math.nan
    return {key: (low[key] / count[key], high[key] / count[key]) for key in sorted(low)}
