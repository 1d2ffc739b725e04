"""The calibration's time step is converged far enough for its verdicts.

The validation protocol of ``railbridge field calibrate`` runs the trestle model at
Δt = 1 ms (:class:`~railbridge.studies.calibrate.ModelOptions`). Its predictions were run
again at the fitted parameters with Δt halved three times (docs/calibration.md, "Time
step"): the worst predicted row, S2's 50 mph DDF at the (a) fit, moves by 0.014 from 1 ms to
0.125 ms and by 0.0034 from 0.5 ms, and no table's mean absolute error by more than 1.2
points. Here that row and its DLF are run at the (a) S2 fit (the parameters to the three
decimals docs/calibration.md prints) and checked against the finest step, which stands for
the converged value (the 0.25 ms run is within 0.0016 of it):

- the DDF at 1 ms within 0.02 (the docs' 0.014 with a margin for the rounded parameters;
  measured 0.0135): the protocol's step is good to two points of a factor;
- the DDF at 0.5 ms within 0.006 (measured 0.0035): halving the step cuts the error by
  about four, as the second order of the crossing's integrator (generalized-α, ρ∞ = 0.8;
  Chung and Hulbert 1993) says it should, where a first-order error (a seat's law
  lagging a step) would only halve it, to about 0.007;
- the DLF within 0.01 at both steps (measured 0.003 and 0.0045): the circuit's reading,
  the filtered force averaged over the few samples a ±4 in zone holds (nine at 1 ms and
  50 mph), scatters by a few thousandths with the step rather than trending.
"""

from __future__ import annotations

import pytest

from railbridge.studies.calibrate import ModelOptions, TrestleModel

#: (a) S2's single-descent fit on 10 and 30 mph (docs/calibration.md, fitted parameters).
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
        for step in (1e-3, 5e-4, 1.25e-4)
    }


@pytest.mark.parametrize(
    ("step", "ddf_bound", "dlf_bound"), [(1e-3, 0.02, 0.01), (5e-4, 0.006, 0.01)]
)
def test_the_predicted_factors_converge_with_the_time_step(
    factors: dict[float, tuple[float, ...]], step: float, ddf_bound: float, dlf_bound: float
) -> None:
    converged = factors[1.25e-4]
    bounds = (ddf_bound, ddf_bound, dlf_bound, dlf_bound)
    for index, name in enumerate(("DDF left", "DDF right", "DLF left", "DLF right")):
        assert abs(factors[step][index] - converged[index]) < bounds[index], (name, factors)
