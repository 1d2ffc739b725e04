"""``railbridge field calibrate``: fit the trestle model to the field measurements and predict
the rows it did not see (:mod:`railbridge.studies.calibrate`)."""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import sys
from pathlib import Path
from typing import Any

from railbridge.errors import InputError


def register(actions: Any) -> None:
    """Add ``calibrate`` to the ``field`` actions."""
    from railbridge.studies.calibrate_parameters import PARAMETERS, PROTOCOL_PARAMETERS

    calibrate = actions.add_parser(
        "calibrate",
        help="fit bents, damping, EI, joint fixity, track, continuity, vehicle damping to "
        "Tables 5.4, 5.7A, 5.8A and the crawl peaks (5.8 + 5.4) by bounded least squares; "
        "predict the rows not fitted; the validation protocol",
    )
    calibrate.add_argument("--bridge", choices=("s2", "s3"), help="the bridge fitted")
    calibrate.add_argument(
        "--fit",
        nargs="+",
        default=list(PROTOCOL_PARAMETERS),
        metavar="PARAM",
        help=f"parameters to fit, of: {', '.join(PARAMETERS)} (default: %(default)s)",
    )
    calibrate.add_argument(
        "--on", default="10,30,50 mph", help='speeds of the fitted rows (default "%(default)s")'
    )
    calibrate.add_argument("--predict", help='speeds of the predicted rows, e.g. "50 mph"')
    calibrate.add_argument(
        "--predict-bridge",
        choices=("s2", "s3"),
        help="predict this bridge's rows with the fitted parameters (default: --bridge)",
    )
    calibrate.add_argument(
        "--quantities",
        help="measured quantities fitted: dlf (Table 5.7A), ddf (5.8A), trough (rigid-body "
        "movement at speed, 5.4), calib (calibration test's midspan displacement, 3.2), rbm "
        "(crawl rigid-body movement, 5.4), peak (crawl largest displacement, 5.8 + 5.4) "
        "(default: all of them; with --records all but calib)",
    )
    calibrate.add_argument(
        "--measured",
        help="CSV of measured rows replacing the tables' (columns quantity, side, speed_mph, "
        "value; quantity dlf, ddf, trough, calib, rbm or peak (the last four in m); side left "
        "or right), e.g. from reduced records",
    )
    calibrate.add_argument(
        "--records",
        nargs="+",
        metavar="DIR",
        help="output folders of railbridge field reduce, one per run, replacing the tables' "
        "rows: the slowest (at most 5 mph) the crawl reference, each other at one of the "
        "--on or --predict speeds (whole mph); the model runs test train 2",
    )
    calibrate.add_argument(
        "--records-location",
        metavar="PREFIX",
        help="with --records: read only the channels whose location starts with this "
        "(e.g. S2), when a record has several load or displacement channels under one rail",
    )
    calibrate.add_argument(
        "--start", nargs="*", default=[], metavar="P=V", help="start values, e.g. damping=0.5"
    )
    calibrate.add_argument(
        "--bounds", nargs="*", default=[], metavar="P=LO:HI", help="bounds, e.g. chord_ei=0.5:2"
    )
    calibrate.add_argument("--model", choices=("pile", "track"), default="pile")
    calibrate.add_argument(
        "--seats",
        choices=("held", "elastic"),
        default="held",
        help="the bents' seats once their play is pressed: held there until the train has gone, "
        "or springing back out of it (default %(default)s)",
    )
    calibrate.add_argument(
        "--irregularity-class",
        default="6",
        help="FRA class (1-6) of the track irregularity the 'irregularity' parameter scales "
        "(default %(default)s)",
    )
    calibrate.add_argument(
        "--irregularity-seed",
        default="1",
        help="seed of that irregularity's one realisation (default %(default)s)",
    )
    calibrate.add_argument(
        "--time-step",
        default=None,
        help="time step (default 0.5 ms: railbridge.studies.calibrate.DEFAULT_TIME_STEP)",
    )
    calibrate.add_argument(
        "--max-evaluations", type=int, default=40, help="least-squares iterations at most"
    )
    calibrate.add_argument(
        "--screen",
        type=int,
        default=0,
        metavar="N",
        help="also evaluate N Halton points over the bounds and descend from the best of "
        "them too (--starts of them), keeping the end of least residual (the model's peaks "
        "have local minima; default %(default)s: the start alone)",
    )
    calibrate.add_argument(
        "--starts",
        default="1",
        metavar="K",
        help="with --screen: descend from the K best screened points as well as from the "
        "start; the other minima the fitted rows cannot tell from the kept one are reported "
        "with their predictions (default %(default)s)",
    )
    calibrate.add_argument(
        "--workers",
        type=int,
        default=None,
        help="local processes the model's independent runs are made on at once (a Jacobian's "
        "points, the screened points, a fit's speeds; default: all cores); the result is "
        "the same",
    )
    calibrate.add_argument(
        "--protocol",
        help="run the validation protocol cases instead, e.g. a,b,c: (a) fit 10, 30 mph, "
        "predict 50; (b) fit S3, refit S2's bents and EI to its crawl rows, predict S2; "
        "(c) leave one speed out",
    )
    calibrate.add_argument(
        "--out",
        help="also write calibration.json and predictions.csv here, and every model run to "
        f"{RUNS_FILE} as it is made: the same command with the same --out resumes a stopped "
        "run from them",
    )
    calibrate.add_argument("--json", action="store_true", help="print the result as JSON")
    calibrate.set_defaults(handler=handle_calibrate)


def _pairs(option: str, items: list[str]) -> dict[str, str]:
    """``["a=1", ...]`` -> ``{"a": "1"}``; refuses unknown parameters."""
    from railbridge.studies.calibrate_parameters import PARAMETERS

    found = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or name not in PARAMETERS:
            raise InputError(option, item, f"PARAM=VALUE with PARAM one of {', '.join(PARAMETERS)}")
        found[name] = value
    return found


def _whole(option: str, text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise InputError(option, text, "a whole number") from None


def _number(option: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise InputError(option, text, "a number") from None
    if not math.isfinite(value):
        raise InputError(option, text, "a finite number")
    return value


def _static_speed(quantity: str) -> int:
    """The speed (mph) a static row is at: 0 for the standing calibration test, 1 (crawl)
    for the others."""
    return 0 if quantity == "calib" else 1


def read_measured(
    path: str, bridge: str, quantities: list[str], speeds: tuple[int, ...]
) -> list[Any]:
    """The rows of a ``--measured`` CSV (no thesis prediction beside them)."""
    from railbridge.studies.calibrate import SIDES, Measured, Row
    from railbridge.studies.calibrate_parameters import CRAWL_QUANTITIES, QUANTITIES

    try:
        with Path(path).open(newline="", encoding="utf-8-sig") as stream:
            table = list(csv.DictReader(stream))
    except OSError as error:
        raise InputError("--measured", path, f"a readable CSV file ({error.strerror})") from None
    rows = []
    for index, line in enumerate(table):
        where = f"--measured row {index + 2}"
        try:
            quantity, side = line["quantity"].strip(), line["side"].strip()
            speed, value = int(float(line["speed_mph"])), float(line["value"])
        except (KeyError, ValueError, AttributeError, TypeError):
            raise InputError(
                where, line, "columns quantity, side, speed_mph, value with numbers"
            ) from None
        if quantity not in QUANTITIES or side not in SIDES:
            raise InputError(
                where, f"{quantity} {side}", f"quantity {'/'.join(QUANTITIES)}, side left/right"
            )
        if not (math.isfinite(value) and value > 0.0):
            raise InputError(where, value, "a positive finite value")
        crawl = quantity in CRAWL_QUANTITIES
        if quantity in quantities and (crawl or speed in speeds):
            rows.append(
                Measured(
                    Row(bridge, quantity, side, _static_speed(quantity) if crawl else speed),
                    value,
                    math.nan,
                )
            )
    if not rows:
        raise InputError("--measured", path, "at least one row of the chosen quantities and speeds")
    return rows


def split_records(
    rows: list[Any],
    fit_speeds: tuple[int, ...],
    predict_speeds: tuple[int, ...],
    fitted_quantities: list[str],
) -> tuple[list[Any], list[Any]]:
    """The rows of ``--records`` fitted (the ``fitted_quantities`` at the ``--on`` speeds,
    and the crawl rows) and predicted (DLF and DDF at the ``--predict`` speeds; a trough is
    fitted, never predicted),
    each speed matched to its record's whole mph; one line naming the option if a speed
    has no record, or a record no speed."""
    from railbridge.studies.calibrate import nearest_mph
    from railbridge.studies.calibrate_parameters import CRAWL_QUANTITIES

    recorded = sorted(
        {nearest_mph(m.row.speed) for m in rows if m.row.quantity not in CRAWL_QUANTITIES}
    )
    for option, speeds in (("--on", fit_speeds), ("--predict", predict_speeds)):
        for speed in speeds:
            if speed not in recorded:
                raise InputError(
                    option, f"{speed} mph", f"speeds of the records: {recorded} mph (whole mph)"
                )
    spare = [s for s in recorded if s not in fit_speeds and s not in predict_speeds]
    if spare:
        raise InputError(
            "--records", f"records at {spare} mph", "each at an --on or --predict speed"
        )
    fitted = [
        m
        for m in rows
        if m.row.quantity in CRAWL_QUANTITIES
        or (nearest_mph(m.row.speed) in fit_speeds and m.row.quantity in fitted_quantities)
    ]
    predicted = [
        m
        for m in rows
        if m.row.quantity in ("dlf", "ddf") and nearest_mph(m.row.speed) in predict_speeds
    ]
    if not fitted:
        raise InputError("--on", list(fit_speeds), "speeds whose records give rows to fit")
    return fitted, predicted


#: The file of ``--out`` that holds every model evaluation, so that a stopped run resumes.
RUNS_FILE = "runs.jsonl"


def handle_calibrate(arguments: argparse.Namespace) -> int:
    """:func:`_calibrate`, telling on a stop where the evaluations made so far are kept."""
    try:
        return _calibrate(arguments)
    except KeyboardInterrupt:
        kept = (
            f"; the model runs made so far are in {Path(arguments.out) / RUNS_FILE}, and the "
            "same command resumes from them"
            if arguments.out is not None
            else " (with --out, a stopped run resumes from its model runs)"
        )
        print(f"railbridge: interrupted{kept}", file=sys.stderr)
        return 130


def _calibrate(arguments: argparse.Namespace) -> int:
    """Check every option, then fit (or run the protocol) and print the report."""
    from railbridge import __version__
    from railbridge.cli.paths import output_directory
    from railbridge.io.units import to_si
    from railbridge.studies.calibrate import (
        DEFAULT_TIME_STEP,
        SPEEDS,
        ModelOptions,
        TrestleModel,
        calibrate,
        check_parameters,
        check_start,
        defaults,
        json_number,
        measured_rows,
        minima_range,
        model_revision,
        parse_speeds,
        pooled,
        pooled_standard_errors,
        reduced_rows,
        validation_protocol,
    )
    from railbridge.studies.calibrate_parameters import CRAWL_QUANTITIES, PARAMETERS, QUANTITIES

    step = (
        DEFAULT_TIME_STEP
        if arguments.time_step is None
        else to_si("--time-step", arguments.time_step, "time")
    )
    if not (math.isfinite(step) and 0.0 < step <= 5e-3):
        raise InputError("--time-step", arguments.time_step, "a time step from 0 to 5 ms")
    if arguments.max_evaluations < 1:
        raise InputError("--max-evaluations", arguments.max_evaluations, "a positive integer")
    if arguments.screen < 0:
        raise InputError("--screen", arguments.screen, "a whole number of points, 0 or more")
    workers = arguments.workers if arguments.workers is not None else os.cpu_count() or 1
    if workers < 1:
        raise InputError("--workers", arguments.workers, "a whole number of 1 or more")
    starts_count = _whole("--starts", arguments.starts)
    if arguments.screen == 0 and starts_count != 1:
        raise InputError("--starts", arguments.starts, "1 without --screen (starts are screened)")
    if not 1 <= starts_count <= max(arguments.screen, 1):
        raise InputError(
            "--starts",
            arguments.starts,
            f"1 to the number of --screen points ({arguments.screen})",
        )
    records = arguments.records is not None
    text = arguments.quantities
    if text is None:  # all of them; a record holds no calibration test
        text = ",".join(q for q in QUANTITIES if not (records and q == "calib"))
    quantities = [q.strip() for q in text.split(",") if q.strip()]
    if not quantities or any(q not in QUANTITIES for q in quantities):
        raise InputError("--quantities", text, f"a list of {', '.join(QUANTITIES)}")
    if records and "calib" in quantities:
        raise InputError(
            "--quantities", text, "quantities a record holds (calib is Table 3.2's, not a record's)"
        )
    names = list(arguments.fit)
    check_parameters(names, arguments.model)
    starts = {k: _number(f"--start {k}", v) for k, v in _pairs("--start", arguments.start).items()}
    bounds = {}
    for name, text in _pairs("--bounds", arguments.bounds).items():
        low, sep, high = text.partition(":")
        if not sep:
            raise InputError(f"--bounds {name}", text, "LOW:HIGH")
        bounds[name] = (_number(f"--bounds {name}", low), _number(f"--bounds {name}", high))
    start = defaults() | starts
    check_start(
        names, start, {n: bounds.get(n, (PARAMETERS[n].lower, PARAMETERS[n].upper)) for n in names}
    )
    out = None if arguments.out is None else output_directory("--out", arguments.out)
    irregularity_class = _whole("--irregularity-class", arguments.irregularity_class)
    if irregularity_class not in range(1, 7):
        raise InputError("--irregularity-class", arguments.irregularity_class, "an FRA class 1-6")
    irregularity_seed = _whole("--irregularity-seed", arguments.irregularity_seed)
    store = None if out is None else out / RUNS_FILE
    model = TrestleModel(
        ModelOptions(arguments.model, step, irregularity_class, irregularity_seed, arguments.seats),
        progress=lambda text: print(text, file=sys.stderr, flush=True),
        store=store,
        workers=workers,
    )
    if model.stored:
        print(f"read {len(model.stored)} earlier model runs from {store}", file=sys.stderr)
    if arguments.protocol is not None:
        if arguments.records is not None:
            raise InputError("--records", arguments.records, "not with --protocol (the tables')")
        cases = [c.strip() for c in arguments.protocol.split(",") if c.strip()]
        if not cases or any(c not in ("a", "b", "c") for c in cases):
            raise InputError("--protocol", arguments.protocol, "a list of a, b, c")
        results = validation_protocol(
            model,
            names,
            quantities,
            cases,
            model.progress,
            starts,
            bounds,
            arguments.max_evaluations,
            arguments.screen,
            starts_count,
        )
    else:
        if arguments.bridge is None:
            raise InputError("--bridge", None, "s2 or s3 (or --protocol)")
        if arguments.records_location is not None and arguments.records is None:
            raise InputError("--records-location", arguments.records_location, "with --records")
        allowed = None if arguments.records is not None else SPEEDS
        fit_speeds = parse_speeds(arguments.on, "--on", allowed)
        predict_bridge = arguments.predict_bridge or arguments.bridge
        own = predict_bridge == arguments.bridge
        predict_speeds = (
            ()
            if arguments.predict is None
            else parse_speeds(arguments.predict, "--predict", allowed if own else SPEEDS)
        )
        if predict_bridge == arguments.bridge and set(predict_speeds) & set(fit_speeds):
            raise InputError(
                "--predict", arguments.predict, "speeds not fitted (--on) on the same bridge"
            )
        dynamic = [q for q in quantities if q not in CRAWL_QUANTITIES]
        crawl = [q for q in quantities if q in CRAWL_QUANTITIES]
        recorded = []
        if arguments.records is not None:
            if arguments.measured is not None:
                raise InputError("--records", arguments.records, "records or --measured, not both")
            recorded = reduced_rows(
                arguments.bridge,
                arguments.records,
                ("dlf", "ddf", "trough", *crawl),
                arguments.records_location,
            )
            fit_rows, predicted_recorded = split_records(
                recorded, fit_speeds, predict_speeds if own else (), dynamic
            )
        elif arguments.measured is not None:
            fit_rows = read_measured(arguments.measured, arguments.bridge, quantities, fit_speeds)
        else:
            fit_rows = measured_rows((arguments.bridge,), dynamic, fit_speeds)
            if crawl:
                fit_rows += measured_rows((arguments.bridge,), crawl)
        predict_rows = (
            measured_rows((predict_bridge,), ("dlf", "ddf"), predict_speeds)
            if predict_speeds
            else []
        )
        if recorded and own:
            predict_rows = predicted_recorded
        label = f"{arguments.bridge.upper()}: fit {', '.join(map(str, fit_speeds))} mph"
        if predict_speeds:
            label += f"; predict {predict_bridge.upper()} {', '.join(map(str, predict_speeds))} mph"
        results = [
            calibrate(
                model,
                names,
                fit_rows,
                predict_rows,
                start=starts,
                bounds=bounds,
                name=label,
                max_evaluations=arguments.max_evaluations,
                screen=arguments.screen,
                starts=starts_count,
            )
        ]
    document: dict[str, Any] = {
        "model": model.options.as_dict()
        | {"railbridge": __version__, "revision": model_revision()},
        "calibrations": [r.as_dict() for r in results],
    }
    if arguments.protocol is not None and "c" in cases:
        document["leave_one_speed_out_percent"] = {
            bridge: pooled(results, f"(c) {bridge}") for bridge in ("S2", "S3")
        }
        document["leave_one_speed_out_standard_error_percent"] = {
            bridge: {
                table: json_number(error)
                for table, error in pooled_standard_errors(results, f"(c) {bridge}").items()
            }
            for bridge in ("S2", "S3")
        }
    if any(r.alternatives for r in results):
        document["minima_range_percent"] = {
            prefix: {table: list(span) for table, span in minima_range(results, prefix).items()}
            for prefix in _range_groups(results)
        }
    if out is not None:
        write_calibration(out, document)
    if arguments.json:
        print(json.dumps(document, indent=1))
        return 0
    for result in results:
        print_calibration(result)
    if "minima_range_percent" in document:
        print(
            "\nmean absolute error after calibration (%), over the minima the fitted rows "
            "cannot tell apart (least - largest):"
        )
        for prefix, tables in document["minima_range_percent"].items():
            for table, (low, high) in tables.items():
                print(f"  {prefix:12s} {table:9s} {low:6.2f} - {high:6.2f}")
    if "leave_one_speed_out_percent" in document:
        print("\n(c) leave one speed out, all speeds predicted once: mean absolute error (%)")
        errors = document["leave_one_speed_out_standard_error_percent"]
        for bridge, tables in document["leave_one_speed_out_percent"].items():
            for table, mae in tables.items():
                error = errors[bridge].get(table)
                print(
                    f"  {table:9s} thesis {mae['thesis']:6.2f}  railbridge before "
                    f"{mae['before']:6.2f}  after {mae['after']:6.2f}"
                    + ("" if error is None else f" +/- {error:.2f}")
                )
    return 0


def _range_groups(results: list[Any]) -> list[str]:
    """The name prefixes whose predictions :func:`minima_range` pools: a protocol's
    (a) and (c) per bridge and (b); a single calibration by its name."""
    groups = []
    for result in results:
        name = result.name
        if name.startswith("(a) ") or name.startswith("(c) "):
            prefix = name[:6]  # "(a) S3"
        elif name.startswith("(b) "):
            prefix = "(b)"
        else:
            prefix = name
        if result.predicted and prefix not in groups:
            groups.append(prefix)
    return groups


def print_calibration(result: Any) -> None:
    """The fitted parameters, correlations, warnings, and the rows with their errors."""
    from railbridge.studies.calibrate import mean_absolute_errors
    from railbridge.studies.calibrate_parameters import CRAWL_QUANTITIES, PARAMETERS

    fitted = result.fitted
    print(f"\n{result.name}")
    print(
        f"  fitted on {len(fitted.rows)} rows; {fitted.evaluations} evaluations; "
        f"rms relative residual {fitted.rms_residual:.4f}"
    )
    for name, value, error in zip(fitted.names, fitted.values, fitted.standard_errors, strict=True):
        spread = "on a bound" if name in fitted.on_bound else f"+/- {error:<6.3g}"
        print(f"  {name:16s} {value:10.4g} {spread:14s} {PARAMETERS[name].unit}")
    free = [i for i, name in enumerate(fitted.names) if name not in fitted.on_bound]
    if len(free) > 1:  # a parameter held on its bound has no correlation
        print(
            "  correlation"
            + (f" (with {', '.join(fitted.on_bound)} held)" if fitted.on_bound else "")
            + ": "
            + "; ".join(
                f"{fitted.names[i]}/{fitted.names[j]} {fitted.correlation[i][j]:+.3f}"
                for a, i in enumerate(free)
                for j in free[a + 1 :]
            )
        )
    for line in result.warnings:
        print(f"railbridge: warning: {line}", file=sys.stderr)
    for alternative in result.alternatives:
        print(
            f"  {alternative.origin}, which the fitted rows cannot tell apart (rms "
            f"{alternative.rms_residual:.4f}): "
            + ", ".join(f"{n} {v:.4g}" for n, v in alternative.parameters.items())
        )
        for table, mae in mean_absolute_errors(alternative.predicted).items():
            print(f"    its predicted rows MAE (%) {table:9s} after {mae['after']:6.2f}")
    for title, rows in (("fitted rows", result.fitted_on), ("predicted rows", result.predicted)):
        if not rows:
            continue
        print(
            f"  {title}: {'row':24s} {'measured':>9s} {'thesis':>8s} {'before':>8s} {'after':>8s}"
            + ("  +/- (standard error)" if title == "predicted rows" else "")
        )
        for p in rows:
            in_metres = p.row.quantity in (*CRAWL_QUANTITIES, "trough")
            scale, unit = (1e3, " mm") if in_metres else (1.0, "")
            error = (
                "" if math.isnan(p.after_standard_error) else f" +/- {p.after_standard_error:.4f}"
            )
            print(
                f"  {'':{len(title) + 1}s} {p.row.label() + unit:24s} {scale * p.measured:9.4f} "
                f"{scale * p.thesis:8.4f} {scale * p.before:8.4f} {scale * p.after:8.4f}{error}"
            )
        spread = result.mae_standard_errors if title == "predicted rows" else {}
        for table, mae in mean_absolute_errors(rows).items():
            error = spread.get(table, math.nan)
            print(
                f"  {title} MAE (%) {table:9s} thesis {mae['thesis']:6.2f}  railbridge "
                f"before {mae['before']:6.2f}  after {mae['after']:6.2f}"
                + ("" if math.isnan(error) else f" +/- {error:.2f}")
            )


def write_calibration(folder: Path, document: dict[str, Any]) -> None:
    """``calibration.json`` and ``predictions.csv`` (one row per fitted or predicted row)."""
    path = folder / "calibration.json"
    path.write_text(json.dumps(document, indent=1), encoding="utf-8")
    print(f"wrote {path}", file=sys.stderr)
    path = folder / "predictions.csv"
    with path.open("w", newline="", encoding="utf-8") as stream:
        writer = csv.writer(stream)
        writer.writerow(
            [
                "calibration",
                "role",
                "row",
                "table",
                "measured",
                "thesis",
                "before",
                "after",
                "after_standard_error",
            ]
        )
        for calibration in document["calibrations"]:
            for role in ("fitted_on", "predicted"):
                for p in calibration[role]:
                    writer.writerow(
                        [
                            calibration["name"],
                            role,
                            p["row"],
                            p["table"],
                            p["measured"],
                            p["thesis"],
                            p["before"],
                            p["after"],
                            p["after_standard_error"],
                        ]
                    )
    print(f"wrote {path}", file=sys.stderr)
