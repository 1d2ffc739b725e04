"""The fitted parameters' covariance carried to the predictions: one fit's
(:func:`prediction_covariance`, with an earlier fit's carried values as well), several fits
that share rows (:func:`joint_covariance`), and the mean absolute error's standard error
(:func:`mae_standard_errors`), all by the delta method, linearised at the minimum found.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from railbridge.studies.calibrate.fitting import Fit, Prefetch, forward_gradient
from railbridge.studies.calibrate.rows import Array, Prediction, Row


def parameter_covariance(fitted: Fit) -> Array | None:
    """The fitted parameters' covariance ``diag(σ) R diag(σ)`` from their standard errors and
    correlation, conditional on the parameters that ended on a bound (:attr:`Fit.on_bound`),
    whose lines are zero: held at their bound they move nothing (:func:`covariance
    <railbridge.studies.calibrate.fitting.covariance>`). None where it means nothing: not
    estimated (NaN in a free parameter), or every parameter on a bound."""
    errors = np.array(fitted.standard_errors, dtype=float)
    correlation = np.array(fitted.correlation, dtype=float)
    free = free_parameters(fitted)
    if (
        errors.size == 0
        or not free
        or len(fitted.steps) != errors.size
        or correlation.shape != (errors.size, errors.size)
    ):
        return None
    block = correlation[np.ix_(free, free)] * np.outer(errors[free], errors[free])
    if not np.all(np.isfinite(block)):
        return None
    result = np.zeros((errors.size, errors.size))
    result[np.ix_(free, free)] = block
    return result


def free_parameters(fitted: Fit) -> list[int]:
    """The indices of ``fitted``'s parameters that did not end on a bound."""
    return [i for i, name in enumerate(fitted.names) if name not in fitted.on_bound]


def joint_covariance(fits: Sequence[Fit]) -> Array | None:
    """The covariance of several fits' parameters, stacked in the fits' order, when some of
    their rows are the same measurements (protocol (c): each speed's rows are in two of its
    three fits, the crawl and calibration rows in all three).

    A fit's estimate moves with its rows' errors ``ε`` (the relative residuals at the true
    parameters) as ``θ̂ - θ ≈ -H ε``, ``H = (JᵀJ)⁻¹Jᵀ``, the Gauss–Newton linearisation its
    own covariance rests on; two fits therefore covary through the rows they share. With
    each fit's ``G_k = s_k H_k S_k``, ``S_k`` selecting its rows from all the fits' rows and
    ``s_k`` its residual standard deviation, the joint covariance is ``G Gᵀ`` (``G`` the
    ``G_k`` stacked): ``Cov(θ̂_k, θ̂_l) = s_k s_l H_k E_kl H_lᵀ``, ``E_kl`` pairing each row of
    fit ``k`` with the same row of fit ``l``. That is the sandwich covariance of the fits'
    estimating equations ``J_kᵀ r_k = 0`` stacked into one (Stefanski and Boos, *Am.
    Stat.* 56, 29-38, 2002), with the rows' errors independent. Scaling each fit's share by
    its own ``s_k`` is what keeps the diagonal blocks the fits' own covariances ``s_k²
    (J_kᵀJ_k)⁻¹`` (a variance pooled over the fits would change each fit's reported errors)
    and the whole positive semidefinite. Rows are paired by equality, so measurements that
    differ but share an error (every DLF and DDF is a ratio over the same crawl run) are
    taken as independent, as each fit's own covariance takes them. A parameter that ended on
    a bound is held there, as in the fit's own covariance: ``H_k`` is that of the free
    columns, and the held parameter's lines are zero.

    None where a fit's own covariance means nothing (:func:`parameter_covariance`) or its
    Jacobian is not kept; a fit that holds a row twice cannot be paired by its rows and is
    refused."""
    pool: dict[Row, int] = {}
    for fitted in fits:
        if len(set(fitted.rows)) != len(fitted.rows):
            raise ValueError("joint_covariance pairs fits by their rows: a fit repeats a row")
        for row in fitted.rows:
            pool.setdefault(row, len(pool))
    shares = []
    for fitted in fits:
        jacobian = np.array(fitted.jacobian, dtype=float)
        residuals = np.array(fitted.residuals, dtype=float)
        if parameter_covariance(fitted) is None or jacobian.shape != (
            len(fitted.rows),
            len(fitted.names),
        ):
            return None
        deviation = math.sqrt(float(residuals @ residuals) / (residuals.size - len(fitted.names)))
        share = np.zeros((len(fitted.names), len(pool)))
        free = free_parameters(fitted)  # a parameter on its bound is held: no share
        share[np.ix_(free, [pool[row] for row in fitted.rows])] = deviation * np.linalg.pinv(
            jacobian[:, free]
        )
        shares.append(share)
    if not shares:
        return np.zeros((0, 0))
    stacked = np.vstack(shares)
    return np.asarray(stacked @ stacked.T, dtype=float)


@dataclass(frozen=True)
class Carried:
    """Parameters a fit carries over from an earlier one (protocol (b)): the earlier fit,
    which of its parameters are carried, and the relative residuals of the later fit's rows
    (:func:`fit`'s, ``model / measured - 1``), through which the carried values moved the
    later fit's own parameters."""

    fitted: Fit
    names: tuple[str, ...]
    residuals: Callable[[Mapping[str, float]], Array]
    prefetch: Prefetch | None = None
    """Given the points ``residuals`` is about to be evaluated at (:func:`fit`'s)."""


def prediction_covariance(
    evaluate: Callable[[Mapping[str, float]], Sequence[float] | Array],
    fitted: Fit,
    values: Mapping[str, float],
    bounds: Mapping[str, tuple[float, float]],
    carried: Carried | None = None,
    gradient: Array | None = None,
    prefetch: Prefetch | None = None,
) -> Array:
    """The covariance of the rows ``evaluate(values)`` that ``fitted``'s parameters imply, by
    the delta method: ``P = A C Aᵀ``, with ``A`` the rows' forward-difference gradient in the
    fitted parameters (:func:`forward_gradient`; ``gradient`` when it is already computed)
    and ``C`` their covariance. ``bounds`` holds every parameter stepped, the carried ones
    included. ``prefetch`` is given the points ``evaluate`` is about to be evaluated at
    (:func:`fit`'s).

    With ``carried`` the parameters ``θ₂`` of ``fitted`` were fitted with others, ``c``,
    held at an earlier fit's values, whose covariance ``C_c`` the earlier fit estimated from
    other, independent rows. The carried values reach the rows directly (``B = ∂y/∂c``) and
    through the refit, which they moved by ``dθ₂/dc = -(J₂ᵀJ₂)⁻¹ J₂ᵀ K`` (the Gauss–Newton
    form of the implicit function theorem at the refit's optimum, ``J₂`` and ``K`` the
    refit's residuals' gradients in ``θ₂`` and ``c``), so that ``P = A C₂ Aᵀ + T C_c Tᵀ``
    with ``T = B + A dθ₂/dc``: the two-step estimator's covariance when the two fits' rows
    are independent (Murphy and Topel, *J. Bus. Econ. Stat.* 3, 370, 1985, their cross terms
    vanishing).

    A parameter that ended on a bound, in either fit, is held there
    (:func:`parameter_covariance`): the covariance is conditional on it, and a refit's
    parameter on a bound does not respond to the carried values.

    NaN where it cannot be given: everywhere when a covariance is not estimated (the
    earlier fit's included), and in a row's line and column when the row or a step of it is
    not finite. Like the parameters' errors it is
    linearised at the minimum found and leaves out the scatter of the rows about the
    model."""
    base = np.asarray(evaluate(values), dtype=float)
    unknown = np.full((base.size, base.size), math.nan)
    own = parameter_covariance(fitted)
    if own is None:
        return unknown
    if gradient is None:
        gradient = forward_gradient(evaluate, values, fitted.names, fitted.steps, bounds, prefetch)
    gradient = np.asarray(gradient, dtype=float)
    bad = ~(np.isfinite(base) & np.all(np.isfinite(gradient), axis=1))
    terms = [(gradient, own)]
    if carried is not None:
        earlier = parameter_covariance(carried.fitted)
        if earlier is None:
            return unknown
        index = [carried.fitted.names.index(n) for n in carried.names]
        steps = [carried.fitted.steps[i] for i in index]
        direct = forward_gradient(evaluate, values, carried.names, steps, bounds, prefetch)
        through = forward_gradient(
            carried.residuals, values, fitted.names, fitted.steps, bounds, carried.prefetch
        )
        moved = forward_gradient(
            carried.residuals, values, carried.names, steps, bounds, carried.prefetch
        )
        if not (np.all(np.isfinite(through)) and np.all(np.isfinite(moved))):
            return unknown  # the refit's response to what it carries is not known
        bad |= ~np.all(np.isfinite(direct), axis=1)
        # the refit's parameters on a bound stay there: only its free ones respond
        free = free_parameters(fitted)
        response = np.zeros((len(fitted.names), len(carried.names)))
        response[free] = -np.linalg.lstsq(through[:, free], moved, rcond=None)[0]
        terms.append((direct + gradient @ response, earlier[np.ix_(index, index)]))
    return sandwich(terms, bad)


def sandwich(terms: Sequence[tuple[Array, Array]], bad: Array) -> Array:
    """``Σ G C Gᵀ`` over ``terms`` (a rows' gradient ``G`` and a covariance ``C``), with
    NaN in the line and column of each ``bad`` row (a row that, or a step of which, has no
    value), the others keeping theirs."""
    result = np.zeros((bad.size, bad.size))
    for gradient, covariance in terms:
        masked = np.where(bad[:, None], 0.0, gradient)
        result = result + masked @ covariance @ masked.T
    result[bad, :] = math.nan
    result[:, bad] = math.nan
    return result


def root_variance(variance: float) -> float:
    """The square root of a variance that rounding may leave a little below zero; NaN for
    one that is not finite (``max(0.0, nan)`` is 0.0, which would pass an unknown error for
    an exact one)."""
    return math.sqrt(max(0.0, variance)) if math.isfinite(variance) else math.nan


def prediction_error(
    evaluate: Callable[[Mapping[str, float]], float],
    fitted: Fit,
    values: Mapping[str, float],
    bounds: Mapping[str, tuple[float, float]],
    carried: Carried | None = None,
) -> float:
    """The standard error of the one row ``evaluate(values)``: the square root of
    :func:`prediction_covariance` (NaN where that is)."""
    variance = float(
        prediction_covariance(lambda v: [evaluate(v)], fitted, values, bounds, carried)[0, 0]
    )
    return root_variance(variance)


def mae_standard_errors(
    predictions: Sequence[Prediction], covariance: Array | Sequence[Sequence[float]]
) -> dict[str, float]:
    """Per bridge and table, as :func:`mean_absolute_errors` groups them, the standard error
    (%) of the mean absolute relative error after calibration that the rows' covariance
    implies (:func:`prediction_covariance`; the delta method, the gradient of ``|y/m - 1|``
    being ``sign(y/m - 1)/m``). The rows of one fit share its parameters, so their errors
    correlate, and the covariance, not the rows' standard errors, carries that. NaN where the
    covariance is not given."""
    matrix = np.asarray(covariance, dtype=float)
    if matrix.shape != (len(predictions), len(predictions)):
        matrix = np.full((len(predictions), len(predictions)), math.nan)
    groups: dict[str, list[int]] = {}
    for index, p in enumerate(predictions):
        groups.setdefault(p.row.group, []).append(index)
    result = {}
    for key, members in sorted(groups.items()):
        weights = np.array(
            [
                np.sign(predictions[i].after / predictions[i].measured - 1.0)
                / predictions[i].measured
                for i in members
            ]
        ) * (100.0 / len(members))
        variance = float(weights @ matrix[np.ix_(members, members)] @ weights)
        result[key] = root_variance(variance)
    return result
