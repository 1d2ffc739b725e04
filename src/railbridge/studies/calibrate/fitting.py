"""The bounded least squares of a calibration (:func:`fit`): relative residuals, a
forward-difference Jacobian on the fit's own steps, descents from the start and from screened
points (:func:`screening_points`), the Gauss–Newton covariance with its identifiability
warnings (:func:`covariance`), and the gradient of any model output on the same steps
(:func:`forward_gradient`)."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import scipy.optimize
import scipy.stats

from railbridge.errors import InputError
from railbridge.studies.calibrate.rows import Array, Measured, Row, json_number
from railbridge.studies.calibrate_parameters import PARAMETERS

#: What a fit may be given to make several evaluations' model runs at once: the sets of
#: values about to be evaluated (:meth:`TrestleModel.prefetch
#: <railbridge.studies.calibrate.model.TrestleModel.prefetch>`).
Prefetch = Callable[[Sequence[Mapping[str, float]]], None]
#: Above this absolute correlation the data are said not to separate two parameters.
CORRELATION_LIMIT = 0.95
#: Below this ratio of the least to the largest singular value of the column-scaled Jacobian
#: it is taken as rank-deficient.
RANK_TOLERANCE = 1e-6


@dataclass(frozen=True)
class Descent:
    """One descent of :func:`fit`: where it began, where it ended, and how well it fits."""

    start: tuple[float, ...]
    values: tuple[float, ...]
    rms_residual: float
    evaluations: int
    converged: bool = True
    """Whether the descent met its tolerances (False: it stopped at ``max_evaluations``)."""
    indistinguishable: bool = False
    """Whether this is another minimum that the rows cannot tell from the kept one
    (:data:`INDISTINGUISHABLE`): a converged end whose sum of squared residuals ``S``
    exceeds the kept one's ``Ŝ`` by at most ``n s² F(0.68; n, m - n)``, with ``s² = Ŝ/(m -
    n)``, ``n`` parameters and ``m`` rows, so that it lies inside the kept fit's 68 %
    likelihood region (Bates and Watts, *Nonlinear Regression Analysis and Its
    Applications*, 1988, Section 6.1; Beale 1960), and that lies more than :data:`DISTINCT`
    Jacobian steps from the kept end and from every cheaper such end in some parameter.
    False for the kept end itself. Like the region, it takes the model to be right: the
    residual variance holds the model's misfit as well as the rows' scatter."""

    def as_dict(self) -> dict[str, object]:
        """JSON-ready."""
        return {
            "start": list(self.start),
            "values": list(self.values),
            "rms_residual": self.rms_residual,
            "evaluations": self.evaluations,
            "converged": self.converged,
            "indistinguishable": self.indistinguishable,
        }


#: The confidence of the likelihood region within which another end of a multi-start fit
#: is a minimum the rows cannot tell from the kept one (:attr:`Descent.indistinguishable`).
INDISTINGUISHABLE = 0.68
#: How many of the Jacobian's forward-difference steps two ends must lie apart in some
#: parameter to be two minima rather than one: the steps (2 % of a parameter's scale) limit
#: how closely a descent finds its minimum, and ends of one basin scatter by about a step.
DISTINCT = 5.0


@dataclass(frozen=True)
class Fit:
    """The outcome of :func:`fit` (``start`` is where the kept descent began; ``evaluations``
    counts that descent's residual evaluations, not the screening's or a discarded one's).

    ``standard_errors`` and ``correlation`` are NaN where they cannot be estimated (as many
    rows as parameters, or a rank-deficient Jacobian), and in the line of a parameter that
    ended on a bound (:attr:`on_bound`): the others' are then conditional on it, held at its
    bound (:func:`covariance`)."""

    names: tuple[str, ...]
    start: tuple[float, ...]
    values: tuple[float, ...]
    standard_errors: tuple[float, ...]
    correlation: tuple[tuple[float, ...], ...]
    rows: tuple[Row, ...]
    residuals: tuple[float, ...]
    rms_residual: float
    evaluations: int
    message: str
    warnings: tuple[str, ...]
    steps: tuple[float, ...] = ()
    """The Jacobian's forward-difference step of each parameter."""
    on_bound: tuple[str, ...] = ()
    """The parameters that ended on a bound: they have no standard error (the rows push them
    past it), and the others' errors and correlations are conditional on them, held where
    they ended."""
    descents: tuple[Descent, ...] = ()
    """Every descent (the kept one among them), in the order they ran: from the start, then
    from the screened points, best first."""
    jacobian: tuple[tuple[float, ...], ...] = ()
    """The relative residuals' forward-difference gradient at the kept end (rows ×
    parameters), from which the covariance is estimated; :func:`joint_covariance` needs it
    to relate fits that share rows."""

    @property
    def alternatives(self) -> tuple[Descent, ...]:
        """The other minima the rows cannot tell from the kept one."""
        return tuple(d for d in self.descents if d.indistinguishable)

    @property
    def parameters(self) -> dict[str, float]:
        """The fitted values by name."""
        return dict(zip(self.names, self.values, strict=True))

    def as_dict(self) -> dict[str, object]:
        """JSON-ready (NaN as None)."""
        return {
            "parameters": [
                {
                    "name": name,
                    "unit": PARAMETERS[name].unit if name in PARAMETERS else "",
                    "start": start,
                    "value": value,
                    "standard_error": json_number(error),
                }
                for name, start, value, error in zip(
                    self.names, self.start, self.values, self.standard_errors, strict=True
                )
            ],
            "correlation": [[json_number(c) for c in line] for line in self.correlation],
            "on_bound": list(self.on_bound),
            "rows": [row.label() for row in self.rows],
            "residuals": list(self.residuals),
            "rms_residual": self.rms_residual,
            "evaluations": self.evaluations,
            "message": self.message,
            "warnings": list(self.warnings),
            "descents": [d.as_dict() for d in self.descents],
            "jacobian": [[json_number(c) for c in line] for line in self.jacobian],
        }


def check_start(
    names: Sequence[str], start: Mapping[str, float], bounds: Mapping[str, tuple[float, float]]
) -> None:
    """Refuse bounds that are not ordered, that leave what the model admits (a negative play,
    a scale of 0) or that exclude the start, naming ``--bounds``."""
    for name in names:
        low, high = bounds[name]
        if not (math.isfinite(low) and math.isfinite(high) and low < high):
            raise InputError(f"--bounds {name}", f"{low:g}:{high:g}", "finite, lower < upper")
        parameter = PARAMETERS.get(name)  # fit() also serves functions of other parameters
        if parameter is not None and not (parameter.admits(low) and parameter.admits(high)):
            raise InputError(
                f"--bounds {name}", f"{low:g}:{high:g}", f"bounds {parameter.admitted}"
            )
        if not low <= start[name] <= high:
            raise InputError(
                f"--bounds {name}",
                f"{low:g}:{high:g}",
                f"bounds that include the start value {start[name]:g}",
            )


def fit(
    evaluate: Callable[[Mapping[str, float], Row], float],
    data: Sequence[Measured],
    names: Sequence[str],
    start: Mapping[str, float],
    bounds: Mapping[str, tuple[float, float]],
    fixed: Mapping[str, float] | None = None,
    max_evaluations: int = 40,
    relative_step: float = 0.02,
    screen: int = 0,
    starts: int = 1,
    prefetch: Prefetch | None = None,
) -> Fit:
    """Bounded least squares of the relative residuals ``(model - measured) / measured``.

    ``evaluate(values, row)`` gives the model's value of ``row`` with the parameters
    ``values`` (the fitted ``names`` and the ``fixed`` ones). The Jacobian is a forward
    difference with steps of ``relative_step`` of each parameter's value (or of its bound
    interval near zero): the model's peaks are sampled at discrete times and change in steps
    of ~1e-4, which a smaller step would differentiate. Standard errors and correlations come
    from ``(JᵀJ)⁻¹ s²`` at the optimum, conditional on the parameters that end on a bound
    held there (:func:`covariance`); warnings name parameters the data cannot separate, a
    rank-deficient Jacobian and parameters that end on a bound.

    With ``screen`` > 0, ``screen`` points of a Halton sequence over the bounds
    (:func:`screening_points`) are evaluated too, and descents start from the ``starts``
    best of them as well as from ``start``; the end of least sum of squares is the fit (its
    ``start`` says which), and every end is kept in ``descents``, marked where the rows
    cannot tell it from the fit's (:attr:`Descent.indistinguishable`): the model's peaks are
    not smooth in damping and stiffness, and a descent from the preset alone can end in a
    local minimum.

    ``prefetch``, when given, is handed every set of values before they are evaluated
    together (a residual's rows at once, the Jacobian's points, the screened points), so
    that a model can make their runs at once (:meth:`TrestleModel.prefetch
    <railbridge.studies.calibrate.model.TrestleModel.prefetch>`); the fit is the same.
    """
    check_start(names, start, bounds)
    if screen == 0 and starts != 1:
        raise InputError("--starts", starts, "1 without --screen (the starts are screened points)")
    if not 1 <= starts <= max(screen, 1):
        raise InputError("--starts", starts, f"1 to the number of screened points ({screen})")
    fixed = dict(fixed or {})
    low = np.array([bounds[n][0] for n in names])
    high = np.array([bounds[n][1] for n in names])
    x0 = np.array([start[n] for n in names], dtype=float)
    measured = np.array([d.measured for d in data])
    rows = tuple(d.row for d in data)
    for d in data:  # the residuals are relative to the measured values
        if not (math.isfinite(d.measured) and d.measured != 0.0):
            raise InputError(d.row.label(), d.measured, "a finite, nonzero measured value")
    scale = np.maximum(np.abs(x0), 0.05 * (high - low))

    def values_of(x: Array) -> dict[str, float]:
        return fixed | {n: float(v) for n, v in zip(names, x, strict=True)}

    def residuals(x: Array) -> Array:
        values = values_of(x)
        if prefetch is not None:
            prefetch([values])
        model = np.array([evaluate(values, row) for row in rows])
        return np.asarray(model / measured - 1.0, dtype=float)

    steps = [float(relative_step * v) for v in scale]

    def jacobian(x: Array) -> Array:
        return forward_gradient(
            lambda values: residuals(np.array([values[n] for n in names])),
            values_of(x),
            names,
            steps,
            bounds,
            prefetch,
        )

    def descend(origin: Array) -> scipy.optimize.OptimizeResult:
        return scipy.optimize.least_squares(
            residuals,
            origin,
            jac=jacobian,
            bounds=(low, high),
            x_scale=scale,
            max_nfev=max_evaluations,
            xtol=1e-4,
            ftol=1e-6,
        )

    origins = [x0]
    shortfall = ""
    if screen > 0:
        candidates = screening_points(low, high, screen)
        if prefetch is not None:
            prefetch([values_of(c) for c in candidates])
        costs = np.array([float(np.sum(residuals(c) ** 2)) for c in candidates])
        order = [int(i) for i in np.argsort(costs, kind="stable") if np.isfinite(costs[i])]
        origins += [candidates[i] for i in order[:starts]]  # a failed point is no start
        if len(order) < starts:
            shortfall = (
                f"only {len(order)} of {screen} screened points could be evaluated: "
                f"{len(order)} descents from them instead of {starts}"
            )
    ends = [descend(origin) for origin in origins]
    kept = min(range(len(ends)), key=lambda i: float(ends[i].cost))
    result, x0 = ends[kept], origins[kept]
    x = np.asarray(result.x, dtype=float)
    final = np.asarray(result.fun, dtype=float)
    matrix = jacobian(x)
    span = high - low
    held = (x - low < 1e-3 * span) | (high - x < 1e-3 * span)
    bounded = [name for name, on in zip(names, held, strict=True) if on]
    errors, correlation, warnings = covariance(matrix, final, list(names), bounded)
    for index, name in enumerate(names):
        if errors[index] > abs(x[index]):
            warnings.append(
                f"{name} is not determined by these rows: its standard error "
                f"({errors[index]:.3g}) exceeds its value ({x[index]:.4g})"
            )
        if held[index]:
            warnings.append(
                f"{name} ended on a bound ({x[index]:.4g}; bounds {low[index]:g}-{high[index]:g}):"
                " the data push it past the bound; it has no standard error, and the other"
                " parameters' errors are conditional on it held there"
            )
    if shortfall:
        warnings.append(shortfall)
    squares = float(final @ final)
    dof = final.size - x.size
    margin = (
        x.size * squares / dof * float(scipy.stats.f.ppf(INDISTINGUISHABLE, x.size, dof))
        if dof > 0
        else 0.0
    )
    separation = DISTINCT * relative_step * scale
    minima = [x]
    flagged = set()
    for index in sorted(range(len(ends)), key=lambda i: float(ends[i].cost)):
        there = np.asarray(ends[index].x, dtype=float)
        if (
            ends[index].status > 0
            and 2.0 * float(ends[index].cost) - squares <= margin
            and all(np.any(np.abs(there - m) > separation) for m in minima)
        ):
            minima.append(there)
            flagged.add(index)
    descents = tuple(
        Descent(
            start=tuple(float(v) for v in origin),
            values=tuple(float(v) for v in end.x),
            rms_residual=float(np.sqrt(np.mean(np.asarray(end.fun) ** 2))),
            evaluations=int(end.nfev),
            converged=bool(end.status > 0),
            indistinguishable=index in flagged,
        )
        for index, (origin, end) in enumerate(zip(origins, ends, strict=True))
    )
    return Fit(
        names=tuple(names),
        start=tuple(float(v) for v in x0),
        values=tuple(float(v) for v in x),
        standard_errors=tuple(float(v) for v in errors),
        correlation=tuple(tuple(float(c) for c in line) for line in correlation),
        rows=rows,
        residuals=tuple(float(v) for v in final),
        rms_residual=float(np.sqrt(np.mean(final**2))),
        evaluations=int(result.nfev),
        message=str(result.message),
        warnings=tuple(warnings),
        steps=tuple(steps),
        on_bound=tuple(bounded),
        descents=descents,
        jacobian=tuple(tuple(float(c) for c in line) for line in matrix),
    )


def screening_points(low: Array, high: Array, count: int) -> list[Array]:
    """``count`` points of the Halton sequence (unscrambled, so the same every run; its
    first point, the box's corner, left out) spread over the box ``low``-``high``:
    logarithmically in a parameter whose bounds are both positive (a scale), linearly in
    the others."""
    unit = scipy.stats.qmc.Halton(d=low.size, scramble=False).random(count + 1)[1:]
    logarithmic = low > 0.0
    ratio = np.where(logarithmic, high, 1.0) / np.where(logarithmic, low, 1.0)
    return [np.where(logarithmic, low * ratio**u, low + u * (high - low)) for u in unit]


def covariance(
    jacobian: Array, residuals: Array, names: list[str], held: Sequence[str] = ()
) -> tuple[Array, Array, list[str]]:
    """Standard errors and correlation matrix of least-squares parameters from the Jacobian
    ``J`` and residuals at the optimum: ``cov = (JᵀJ)⁻¹ s²``, ``s² = Σr² / (m - n)``; with the
    identifiability warnings.

    The parameters ``held`` ended on a bound, with the rows pushing them past it: there the
    optimum is not a stationary point in them, and ``(JᵀJ)⁻¹`` over all the parameters
    describes a minimum that is not there. They are taken as known at their bound, and the
    others' covariance is the one conditional on them, ``(J_fᵀJ_f)⁻¹ s²`` over the free
    columns ``J_f``: the Gauss–Newton curvature in the free variables only, as a
    bound-constrained method works in the subspace its active bounds leave (Nocedal and
    Wright, *Numerical Optimization*, 2nd ed., 2006, Section 16.7), and as PEST freezes a
    parameter at its bound (Doherty, *PEST: Model-Independent Parameter Estimation*, 5th
    ed., 2010). A held
    parameter's own error and its correlations are NaN. ``s²`` still divides by ``m - n``,
    the held ones counted: the rows chose them too, and the fewer degrees of freedom err on
    the side of the larger variance. Where every parameter is held nothing is estimated."""
    rows, count = jacobian.shape
    warnings: list[str] = []
    nan = np.full(count, np.nan)
    nan_matrix = np.full((count, count), np.nan)
    norms = np.linalg.norm(jacobian, axis=0)
    for name, norm in zip(names, norms, strict=True):
        if norm == 0.0:
            warnings.append(f"{name}: the chosen rows do not depend on it (zero sensitivity)")
    if rows <= count:
        warnings.append(
            f"{rows} rows for {count} parameters: no residual variance, no uncertainties"
        )
        return nan, nan_matrix, warnings
    free = [i for i, name in enumerate(names) if name not in held]
    if not free:
        return nan, nan_matrix, warnings
    free_names = [names[i] for i in free]
    free_norms = norms[free]
    scaled = jacobian[:, free] / np.where(free_norms > 0.0, free_norms, 1.0)
    singular = np.linalg.svd(scaled, compute_uv=False)
    if np.any(free_norms == 0.0) or singular[-1] < RANK_TOLERANCE * singular[0]:
        warnings.append(
            "the Jacobian is rank-deficient: the chosen rows cannot determine all of "
            f"{', '.join(free_names)} (singular values {', '.join(f'{s:.2g}' for s in singular)})"
        )
        return nan, nan_matrix, warnings
    variance = float(residuals @ residuals) / (rows - count)
    inverse = np.linalg.inv(scaled.T @ scaled) / np.outer(free_norms, free_norms)
    errors = nan.copy()
    errors[free] = np.sqrt(np.diag(inverse * variance))
    # The correlation is that of the unit-variance covariance: the same, and defined when the
    # residuals vanish (an exact fit).
    spread = np.sqrt(np.diag(inverse))
    correlation = nan_matrix.copy()
    correlation[np.ix_(free, free)] = inverse / np.outer(spread, spread)
    for a, i in enumerate(free):
        for j in free[a + 1 :]:
            if abs(correlation[i, j]) > CORRELATION_LIMIT:
                warnings.append(
                    f"the data cannot separate {names[i]} and {names[j]} "
                    f"(correlation {correlation[i, j]:+.3f}): only a combination is identified"
                )
    return errors, correlation, warnings


def forward_gradient(
    evaluate: Callable[[Mapping[str, float]], Sequence[float] | Array],
    values: Mapping[str, float],
    names: Sequence[str],
    steps: Sequence[float],
    bounds: Mapping[str, tuple[float, float]],
    prefetch: Prefetch | None = None,
) -> Array:
    """The forward-difference Jacobian (outputs × ``names``) of ``evaluate`` at ``values``,
    each parameter stepped by its ``steps`` (a fit's own Jacobian steps), inward from an upper
    bound, as :func:`fit` differentiates. ``prefetch`` is given every point first, which are
    independent runs of the model (:meth:`TrestleModel.prefetch
    <railbridge.studies.calibrate.model.TrestleModel.prefetch>`)."""
    there = {
        name: values[name] + step if values[name] + step <= bounds[name][1] else values[name] - step
        for name, step in zip(names, steps, strict=True)
    }
    shifted = [dict(values) | {name: there[name]} for name in names]
    if prefetch is not None:
        prefetch([values, *shifted])
    base = np.asarray(evaluate(values), dtype=float)
    columns = [np.zeros(base.size)]
    for name, point in zip(names, shifted, strict=True):
        moved = np.asarray(evaluate(point), dtype=float)
        columns.append((moved - base) / (there[name] - values[name]))
    return np.column_stack(columns)[:, 1:]
