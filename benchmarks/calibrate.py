"""Speed of a calibration on several processes: a fit's independent model runs made at once.

    python benchmarks/calibrate.py              # S3, three parameters, 1 ms, 6 iterations
    python benchmarks/calibrate.py --quick      # 4 ms, 3 iterations: the same ratio, shorter

The fit is that of ``railbridge field calibrate --bridge s3 --fit damping chord_ei fixity --on
"10,30 mph" --predict "50 mph"``, held seats, from the presets, with its prediction's
standard errors and the step check. It runs twice in this process from an empty cache: once
with one worker (every model run made here as the fit asks for it, the baseline) and once
with ``--workers`` (a Jacobian's points, a residual's two speeds and the screened points made
at once by :meth:`~railbridge.studies.calibrate.model.TrestleModel.prefetch`). Printed: both
wall times, their ratio, the model runs of each, and whether the two calibrations are equal
(they must be: the model is deterministic, and only where its runs are made changes).
"""

from __future__ import annotations

import argparse
import json
import os
import time

from railbridge._threads import one_blas_thread
from railbridge.studies.calibrate import (
    Calibration,
    ModelOptions,
    TrestleModel,
    calibrate,
    measured_rows,
)

NAMES = ("damping", "chord_ei", "fixity")


def run(workers: int, time_step: float, iterations: int) -> tuple[float, int, Calibration]:
    """Wall time (s), crossings made and the calibration, with ``workers`` processes."""
    model = TrestleModel(ModelOptions(time_step=time_step), workers=workers)
    static = ("calib", "rbm", "peak")
    fit_rows = measured_rows(("s3",), ("dlf", "ddf", "trough"), (10, 30))
    fit_rows += measured_rows(("s3",), static)
    predict_rows = measured_rows(("s3",), ("dlf", "ddf"), (50,))
    start = time.perf_counter()
    with one_blas_thread():
        result = calibrate(
            model,
            NAMES,
            fit_rows,
            predict_rows,
            {"bent_play": 1.0},
            max_evaluations=iterations,
            screen=2,
            starts=1,
        )
    return time.perf_counter() - start, model.runs, result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--quick", action="store_true", help="4 ms and 3 iterations")
    arguments = parser.parse_args()
    step, iterations = (4e-3, 3) if arguments.quick else (1e-3, 6)
    print(
        f"calibration of S3 ({', '.join(NAMES)}; 10, 30 mph; predict 50 mph), "
        f"time step {step * 1e3:g} ms, at most {iterations} iterations"
    )
    base, base_runs, one = run(1, step, iterations)
    print(f"  1 worker (baseline): {base:.1f} s, {base_runs} crossings")
    wall, runs, many = run(arguments.workers, step, iterations)
    print(f"  {arguments.workers} workers: {wall:.1f} s, {runs} crossings")
    same = json.dumps(one.as_dict()) == json.dumps(many.as_dict())
    print(f"  ratio {arguments.workers} workers / baseline: {wall / base:.2f}")
    print(f"  the two calibrations equal: {'yes' if same else 'NO'}")
    if not same:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
