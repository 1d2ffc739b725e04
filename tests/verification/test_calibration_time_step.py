"""The calibration's time step is converged far enough for its verdicts.

The validation protocol of ``railbridge field calibrate`` runs the trestle model at
Δt = 0.5 ms (:data:`~railbridge.studies.calibrate.DEFAULT_TIME_STEP`), at 1 ms until the
release that made 0.5 ms the default. The 1 ms protocol's predictions were run again at
their fitted parameters with Δt halved three times (docs/calibration.md, "The time step"):
the worst predicted row, S2's 50 mph DDF at the (a) fit, moves by 0.014 from 1 ms to
0.125 ms and by 0.0034 from 0.5 ms, and no table's mean absolute error by more than 1.2
points. Here that row and its DLF are run at the 1 ms (a) S2 fit (the parameters to the
three decimals docs/calibration.md prints) and checked against the finest step, which
stands for the converged value (the 0.25 ms run is within 0.0016 of it):

- the DDF at 1 ms within 0.02 (the docs' 0.014 with a margin for the rounded parameters;
  measured 0.0135): the protocol's step is good to two points of a factor;
- the DDF at 0.5 ms, the default step, within 0.006 (measured 0.0035): halving the step
  cuts the error by
  about four, as the second order of the crossing's integrator (generalized-α, ρ∞ = 0.8;
  Chung and Hulbert 1993) says it should, where a first-order error (a seat's law
  lagging a step) would only halve it, to about 0.007;
- the DLF within the same bounds, 0.02 at 1 ms and 0.006 at 0.5 ms (measured 0.0133 and
  0.0035: 1.053, 1.063, 1.066 and 1.066 on the left rail at 1, 0.5, 0.25 and 0.125 ms),
  converging at the same second order. Read as Table 5.7A divides, the largest load over
  the largest static one, it is a locomotive wheel's; the largest of the wheels' own ratios,
  the previous release's reading, was a light wheel's and scattered by a few thousandths
  with the step (0.003 and 0.0045 off) rather than trending.
"""

from __future__ import annotations

import pytest

from railbridge.studies.calibrate import (
    DEFAULT_TIME_STEP,
    STEP_CHECK_TOLERANCE,
    ModelOptions,
    Prediction,
    Row,
    TrestleModel,
    step_check,
)

#: (a) S2's single-descent fit on 10 and 30 mph at 1 ms (docs/calibration.md, "The time
#: step", the code that runs its rows again).
FIT_A_S2 = {
    "bent_stiffness": 0.798,
    "bent_play": 1.862,
    "damping": 0.204,
    "chord_ei": 1.481,
    "fixity": 0.822,
}


@pytest.fixture(scope="module")
def factors() -> dict[float, tuple[float, ...]]:
    """``(DDF left, DDF right, DLF left, DLF right, ...)`` at 50 mph, per time step."""
    return {
        step: TrestleModel(ModelOptions(time_step=step)).factors("s2", FIT_A_S2, 50.0)
        for step in (1e-3, DEFAULT_TIME_STEP, 1.25e-4)
    }


@pytest.mark.parametrize(
    ("step", "ddf_bound", "dlf_bound"), [(1e-3, 0.02, 0.02), (DEFAULT_TIME_STEP, 0.006, 0.006)]
)
def test_the_predicted_factors_converge_with_the_time_step(
    factors: dict[float, tuple[float, ...]], step: float, ddf_bound: float, dlf_bound: float
) -> None:
    converged = factors[1.25e-4]
    bounds = (ddf_bound, ddf_bound, dlf_bound, dlf_bound)
    for index, name in enumerate(("DDF left", "DDF right", "DLF left", "DLF right")):
        assert abs(factors[step][index] - converged[index]) < bounds[index], (name, factors)


#: (a) S2's end of least residual in the 1 ms multi-start (docs/calibration.md, "The time
#: step"): weakly damped (0.067 of the measured ratio) and stiff (EI 2.14). Its 50 mph DLF
#: (Table 5.7A's division) is 1.014 at 1 ms, 0.995 at 0.5 and 0.25 ms and 0.994 at 0.125 ms,
#: its DDF 1.199 / 1.203 (left / right) at 1 ms and 1.178 / 1.186 at 0.5 ms. (The largest
#: of the wheels' own ratios, the previous release's DLF, was 1.224 and 1.236 at 1 ms, 1.178
#: and 1.189 at 0.5 ms, and settled near 1.115 only below 0.1 ms: a light wheel's.)
WEAKLY_DAMPED_A_S2 = {
    "bent_stiffness": 0.609,
    "bent_play": 1.7215,
    "damping": 0.0672,
    "chord_ei": 2.1428,
    "fixity": 0.5081,
}


def _predicted_at(model: TrestleModel, values: dict[str, float]) -> list[Prediction]:
    """S2's 50 mph DLF and DDF rows with the model's values at ``values`` as *after*."""
    rows = [Row("s2", q, side, 50) for q in ("dlf", "ddf") for side in ("left", "right")]
    return [Prediction(r, 1.0, 1.0, 1.0, model.value(r, values)) for r in rows]


def test_the_calibration_warns_when_halving_the_step_moves_its_predictions() -> None:
    """The step check (:func:`~railbridge.studies.calibrate.step_check`) of a calibration at
    1 ms: at the weakly damped end the DLF moves by 1.8 % when the step is halved (1.014 to
    0.995, on each rail to within 0.01 %, so either may be named), above the 1 % tolerance,
    and the calibration says so; at the single descent's end (damping 0.204) every row moves
    by less than 1 % (the DLF by 0.93 %, 1.053 to 1.063; the DDF by 0.8 %, 1.195 to 1.205),
    and it does not."""
    model = TrestleModel(ModelOptions(time_step=1e-3))
    weak = step_check(model, _predicted_at(model, WEAKLY_DAMPED_A_S2), WEAKLY_DAMPED_A_S2)
    assert weak is not None and weak.time_step == pytest.approx(5e-4)
    assert 0.015 < weak.largest_change < 0.025, weak
    assert weak.row in ("S2 DLF left 50 mph", "S2 DLF right 50 mph")
    assert "0.5 ms" in weak.warning() and weak.row in weak.warning()
    single = step_check(model, _predicted_at(model, FIT_A_S2), FIT_A_S2)
    assert single is not None and single.largest_change < STEP_CHECK_TOLERANCE, single


def test_a_calibration_of_static_rows_has_no_step_check() -> None:
    """The crawl and calibration rows are static states, which no time step enters."""
    model = TrestleModel(ModelOptions(time_step=1e-3))
    rows = [Prediction(Row("s2", "peak", "left", 1), 1.0, 1.0, 1.0, 1.0)]
    assert step_check(model, rows, FIT_A_S2) is None
