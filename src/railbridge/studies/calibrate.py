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
as ``field reduce`` reads a record), not the largest force within a quarter span that
:func:`railbridge.results.factors.summarise` reports; its
rigid-body movement is the largest quasi-static mean settlement of the measured span's two
bents under train 2's static wheel loads (:func:`rigid_body_movement`), and its crawl peak
the largest quasi-static midspan displacement (:func:`crawl_peak`).

The parameters (:data:`PARAMETERS`) are physical and map onto the preset structure and the
train by :func:`apply`. Residuals are relative, ``(model - measured) / measured``. The
covariance of the fitted parameters is the Gauss–Newton one, ``(JᵀJ)⁻¹ s²`` with ``s²`` the
residual variance (sum of squares over rows less parameters), and an identifiability warning
is raised when two parameters correlate beyond :data:`CORRELATION_LIMIT` or the Jacobian is
(numerically) rank-deficient: the data cannot separate them.
"""

from __future__ import annotations

import copy
import functools
import hashlib
import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field, replace
from importlib import metadata
from pathlib import Path
from typing import Literal

import numpy as np
import scipy.linalg
import scipy.optimize
import scipy.stats
from numpy.typing import NDArray

from railbridge.assembly.structure import build_structure, influence_line, static_sections
from railbridge.assembly.wheels import wheel_table
from railbridge.errors import InputError
from railbridge.field.records import CIRCUIT_HALF_WIDTH
from railbridge.field.reduce import ReducedRecord, read_reduction
from railbridge.io.units import KIP
from railbridge.model import THESIS_GRAVITY
from railbridge.model.crossing import CrossingScenario
from railbridge.model.scenario import VehicleState
from railbridge.model.structure import CONTINUOUS, HINGE, Joint, Structure
from railbridge.model.train import Train
from railbridge.model.vehicle import Vehicle
from railbridge.presets import load_train
from railbridge.profiles.irregularity import Irregularity, RandomTrack
from railbridge.profiles.track import TrackProfile
from railbridge.results.crossing import Crossing
from railbridge.results.factors import (
    circuit_load_factors,
    net_displacement,
    passing,
    quasi_static_deflections,
)
from railbridge.solve.crossing import simulate_crossing
from railbridge.solve.legacy import LISTING_INITIAL_PITCH
from railbridge.studies.calibrate_parameters import (
    CRAWL_QUANTITIES,
    PARAMETERS,
    PROTOCOL_PARAMETERS,
    QUANTITIES,
)
from railbridge.studies.trestle_effects import MPH, variants
from railbridge.thesis.field_tables import field_tables

Array = NDArray[np.float64]
ModelKind = Literal["pile", "track"]
#: The two variants of :func:`railbridge.studies.trestle_effects.variants` that can be fitted:
#: the trestle on its pile bents with rigid abutments and wheels on the chords, or the same
#: with the rails over approach track (every bent a pile bent, a static start on the approach).
MODELS: dict[str, str] = {"pile": "lapped, pile bents", "track": "+ approach track"}
#: Above this absolute correlation the data are said not to separate two parameters.
CORRELATION_LIMIT = 0.95
#: Below this ratio of the least to the largest singular value of the column-scaled Jacobian
#: it is taken as rank-deficient.
RANK_TOLERANCE = 1e-6
#: The speeds of the measured ratio rows (Tables 5.7A, 5.8A); 1 mph is the crawl reference.
SPEEDS = (10, 30, 50)
TRAIN = "uppal1990-test-train-2"
TABLES = {
    "dlf": "5.7A",
    "ddf": "5.8A",
    "trough": "5.4",
    "calib": "3.2",
    "rbm": "5.4",
    "peak": "5.8+5.4",
}
#: The rows of Table 5.4 at the speeds of the measured rows (its speed column is lost in the
#: OCR; Table 5.6 subtracts rows 1, 2, 4 and 5 at 1, 10, 30 and 50 mph; row 3 is left out).
TABLE_5_4_ROWS = {1: 0, 10: 1, 30: 3, 50: 4}

SIDES = ("left", "right")
#: The calibration tests' rows of Table 3.2 (displacement at midspan of the span under the
#: heaviest wheel load, 31.73 kips, at each rail) and the rails they were measured at: S3's
#: left rail alone (Figure 3.15), S2's average of both (Figure 3.16), fitted at each.
CALIBRATION_ROWS = {"s3": ("BDB span S3", ("left",)), "s2": ("ODB span S2", SIDES)}


@dataclass(frozen=True)
class Bridge:
    """One test span: its label, trestle preset, the key of its rows in the field tables and
    the index of the measured span in the trestle."""

    label: str
    preset: str
    table_key: str
    predicted_key: str
    span: int


BRIDGES: dict[str, Bridge] = {
    "s2": Bridge("S2", "uppal1990-open-deck-trestle", "uppal1990-open-deck-s2", "predicted_s2", 1),
    "s3": Bridge(
        "S3", "uppal1990-ballast-deck-trestle", "uppal1990-ballast-deck-s3", "predicted_s3", 1
    ),
}


def check_parameters(names: Sequence[str], model: str) -> None:
    """Refuse, in one line naming ``--fit``, an unknown or repeated parameter, or one the
    model does not have."""
    if not names:
        raise InputError("--fit", list(names), f"one or more of {', '.join(PARAMETERS)}")
    for name in names:
        if name not in PARAMETERS:
            raise InputError("--fit", name, f"one of {', '.join(PARAMETERS)}")
        if name == "track_modulus" and model != "track":
            raise InputError(
                "--fit", name, "a parameter of the model (track_modulus: --model track)"
            )
    if len(set(names)) != len(names):
        raise InputError("--fit", list(names), "each parameter once")


def defaults() -> dict[str, float]:
    """Every parameter at its preset value."""
    return {name: p.default for name, p in PARAMETERS.items()}


def apply(
    structure: Structure, train: Train, values: Mapping[str, float]
) -> tuple[Structure, Train]:
    """``structure`` and ``train`` with the parameters ``values`` (missing: preset values)."""
    full = defaults() | dict(values)
    bent = full["bent_stiffness"]
    play = full["bent_play"] * 1e-3
    supports = tuple(
        replace(s, stiffness=s.stiffness * bent, play=play) if s.kind == "pile-bent" else s
        for s in structure.supports
    )
    mean_span = structure.length / len(structure.spans)
    chords = []
    for chord in structure.chords:
        lines = []
        for line in chord.lines:
            rigidity = tuple(value * full["chord_ei"] for value in line.flexural_rigidity)
            line_stiffness = sum(rigidity) / len(rigidity) / mean_span
            joint_stiffness = full["continuity"] * line_stiffness
            joints = tuple(
                Joint("spring", joint_stiffness)
                if joint == HINGE and joint_stiffness > 0.0
                else _partly_fixed(full["fixity"], line_stiffness)
                if joint == CONTINUOUS
                else joint
                for joint in line.joints
            )
            lines.append(replace(line, flexural_rigidity=rigidity, joints=joints))
        chords.append(replace(chord, lines=tuple(lines)))
    track = structure.track
    if track is not None:
        modulus = track.approach_modulus
        track = replace(
            track,
            approach_modulus=(
                modulus[0] * full["track_modulus"],
                modulus[1] * full["track_modulus"],
            ),
        )
    fitted = replace(
        structure,
        supports=supports,
        chords=(chords[0], chords[1]),
        damping_ratio=min(structure.damping_ratio * full["damping"], 0.95),
        track=track,
    )
    zeta = full["vehicle_damping"]
    vehicles = tuple(
        replace(
            v,
            wheel_damping=2.0 * zeta * math.sqrt(v.wheel_stiffness * v.sprung_mass_per_wheel),
        )
        if isinstance(v, Vehicle)
        else v
        for v in train.vehicles
    )
    return fitted, replace(train, vehicles=vehicles)


def _partly_fixed(fixity: float, line_stiffness: float) -> Joint:
    """The joint of fixity factor ``fixity`` for a stringer line of ``EI / L =
    line_stiffness``: the continuous stringer at 1, a hinge at 0, else the rotational spring
    ``k = 1.5 (EI / L) r / (1 - r)``. Monforton and Wu's (1963) factor is
    ``r = 1 / (1 + 3 EI / (R L))`` for a spring ``R`` from a member's end to a rigid joint;
    the joint's spring acts on the *relative* rotation of the two stringer ends, and when
    they turn equally and oppositely (equal spans, equal loads) each end sees ``R = 2 k``."""
    if fixity >= 1.0:
        return CONTINUOUS
    if fixity <= 0.0:
        return HINGE
    return Joint("spring", 1.5 * line_stiffness * fixity / (1.0 - fixity))


@dataclass(frozen=True)
class Row:
    """One measured quantity: bridge key, quantity (``dlf``, ``ddf``, ``rbm`` or ``peak``),
    rail side and speed (mph; 1 for the crawl-speed ``rbm`` and ``peak``)."""

    bridge: str
    quantity: str
    side: str
    speed: float

    @property
    def table(self) -> str:
        """The thesis table the row comes from."""
        return TABLES[self.quantity]

    @property
    def group(self) -> str:
        """The bridge and table the errors are reported per, e.g. ``S2 5.8A``."""
        return f"{BRIDGES[self.bridge].label} {self.table}"

    def label(self) -> str:
        """E.g. ``S2 DDF left 50 mph`` (``S2 CALIB left`` for the standing calibration)."""
        speed = "" if self.quantity == "calib" else f" {self.speed:g} mph"
        return f"{BRIDGES[self.bridge].label} {self.quantity.upper()} {self.side}{speed}"


@dataclass(frozen=True)
class Measured:
    """A row's measured value and the thesis's prediction of it (NaN: none)."""

    row: Row
    measured: float
    thesis: float


def measured_rows(
    bridges: Sequence[str] = ("s2", "s3"),
    quantities: Sequence[str] = ("dlf", "ddf"),
    speeds: Sequence[int] = SPEEDS,
) -> list[Measured]:
    """The measured rows (module docstring) that exist (no NaN), with the thesis's values."""
    data = field_tables()
    found = []
    for key in bridges:
        bridge = BRIDGES[key]
        for quantity in quantities:
            offset = 1 if key == "s3" else 4
            if quantity == "trough":
                for speed in speeds:
                    rigid = data["table_5_4"]["rows"][TABLE_5_4_ROWS[speed]]
                    for index, side in enumerate(SIDES):
                        value = float(rigid[offset + index]) * 1e-3
                        found.append(Measured(Row(key, quantity, side, speed), value, math.nan))
                continue
            if quantity == "calib":
                case, sides = CALIBRATION_ROWS[key]
                test = {r["case"]: r for r in data["table_3_2"]["rows"]}[case]
                for side in sides:
                    value = float(test["deflection_mm"]) * 1e-3
                    found.append(Measured(Row(key, quantity, side, 0), value, math.nan))
                continue
            if quantity in CRAWL_QUANTITIES:
                rigid = data["table_5_4"]["rows"][TABLE_5_4_ROWS[1]]
                net = {int(r[0]): r for r in data["table_5_8"][bridge.table_key]}[1]
                for index, side in enumerate(SIDES):
                    value = float(rigid[offset + index])
                    if quantity == "peak":
                        value += float(net[1 + index])
                    row = Row(key, quantity, side, 1)
                    found.append(Measured(row, value * 1e-3, math.nan))
                continue
            block = data["table_5_7" if quantity == "dlf" else "table_5_8"]
            measured = {int(r[0]): r for r in block[bridge.table_key]}
            thesis = {int(r[0]): r for r in block[bridge.predicted_key]}
            for speed in speeds:
                for index, side in enumerate(SIDES):
                    value = measured[speed][1 + index] / measured[1][1 + index]
                    if math.isnan(value):
                        continue
                    predicted = thesis[speed][1 + index] / thesis[1][1 + index]
                    found.append(Measured(Row(key, quantity, side, speed), value, predicted))
    return found


#: The slowest record of ``--records`` is the crawl reference of the DLF and DDF rows; it
#: must be at most this speed (mph). The thesis's crawl runs were at 1 mph.
CRAWL_LIMIT_MPH = 5.0


def nearest_mph(speed: float) -> int:
    """``speed`` (mph) to the nearest whole mph, halves up."""
    return math.floor(speed + 0.5)


def reduced_rows(
    bridge: str,
    folders: Sequence[str | Path],
    quantities: Sequence[str] = QUANTITIES,
    location: str | None = None,
) -> list[Measured]:
    """The measured rows of ``railbridge field reduce`` output folders of one bridge, made as
    Tables 5.7A, 5.8A and 5.4 make them (no thesis prediction beside them).

    The slowest record (at most :data:`CRAWL_LIMIT_MPH`) is the crawl reference. Each other
    record, at the speed its reduction used (to 0.01 mph; no two at the same whole mph),
    gives per rail the DLF, the largest wheel load of its load channel over the crawl
    record's, the DDF, its displacement channel's net displacement over the crawl
    record's, and the ``trough``, its rigid-body movement (m) where it is not zero; the
    crawl record gives the rigid-body movement and the largest displacement (m) where they
    are not zero. Only
    the channels whose location starts with ``location`` are read, if it is given; a rail
    without the channel gives no row, one with two is refused."""
    if not folders:
        raise InputError("--records", [], "output folders of railbridge field reduce")
    records = sorted(
        (read_reduction(folder, "--records") for folder in folders), key=lambda r: r.speed
    )
    crawl, runs = records[0], records[1:]
    if crawl.speed / MPH > CRAWL_LIMIT_MPH:
        raise InputError(
            "--records",
            f"{crawl.folder} at {crawl.speed / MPH:.3g} mph",
            f"a crawl record (at most {CRAWL_LIMIT_MPH:g} mph) among them, the reference of "
            "the DLF and DDF",
        )

    def value(record: ReducedRecord, quantity: str, rail: int, key: str) -> float | None:
        channel = record.channel(quantity, rail, location, "--records")
        if channel is None:
            return None
        if quantity == "load":
            loads = record.wheel_loads.get(channel["channel"], [])
            return max(loads) if loads else None
        number: float | None = channel[key]
        return number

    found: list[Measured] = []
    crawl_keys = {"rbm": "rigid_body_movement_m", "peak": "maximum_m"}
    for quantity in (q for q in ("rbm", "peak") if q in quantities):
        for rail, side in ((1, "left"), (2, "right")):
            number = value(crawl, "displacement", rail, crawl_keys[quantity])
            if number is not None and number > 0.0:
                found.append(Measured(Row(bridge, quantity, side, 1), number, math.nan))
    seen: dict[int, Path] = {}
    for record in runs:
        mph = round(record.speed / MPH, 2)
        if nearest_mph(mph) in seen:
            raise InputError(
                "--records",
                f"{record.folder} at {mph:g} mph, and {seen[nearest_mph(mph)]}",
                "one record at each whole mph besides the crawl record",
            )
        seen[nearest_mph(mph)] = record.folder
        for rail, side in ((1, "left"), (2, "right")):
            pairs = {
                "dlf": (value(record, "load", rail, ""), value(crawl, "load", rail, "")),
                "ddf": (
                    value(record, "displacement", rail, "net_displacement_m"),
                    value(crawl, "displacement", rail, "net_displacement_m"),
                ),
                "trough": (value(record, "displacement", rail, "rigid_body_movement_m"), 1.0),
            }
            for quantity, (measured, reference) in pairs.items():
                if quantity == "trough" and not measured:
                    continue  # a record without a rigid-body movement gives no row
                if quantity in quantities and measured is not None and reference:
                    row = Row(bridge, quantity, side, mph)
                    found.append(Measured(row, measured / reference, math.nan))
    if not found:
        raise InputError("--records", [str(f) for f in folders], "records giving at least one row")
    return found


def parse_speeds(
    text: str, field_name: str, allowed: Sequence[int] | None = SPEEDS
) -> tuple[int, ...]:
    """``"10,30 mph"`` -> ``(10, 30)`` (whole mph, :func:`nearest_mph`); refuses a speed that
    has no measured row (of ``allowed``; any positive speed if it is None)."""
    body = text.strip()
    if body.endswith("mph"):
        body = body[:-3]
    try:
        speeds = tuple(nearest_mph(float(part)) for part in body.split(",") if part.strip())
    except (ValueError, OverflowError):
        raise InputError(field_name, text, 'speeds in mph, e.g. "10,30 mph"') from None
    if allowed is None:
        if not speeds or any(s <= 0 for s in speeds):
            raise InputError(field_name, text, 'positive speeds in mph, e.g. "10,30 mph"')
    elif not speeds or any(s not in allowed for s in speeds):
        raise InputError(field_name, text, f"speeds of the measured rows: {allowed} mph")
    return speeds


#: How the bents' seats behave once the play is pressed: ``held`` keeps the play taken up
#: until the train has gone, ``elastic`` springs back out of it
#: (:attr:`railbridge.model.structure.Support.play_held`).
SEAT_KINDS = ("held", "elastic")


#: The time step (s) the calibration runs the model at unless told otherwise: the step at
#: which the validation protocol's fits pass the step check (:func:`step_check`; at 1 ms two
#: of its one-descent fits move a predicted row by more than 1 % with the step halved).
DEFAULT_TIME_STEP = 5e-4


@dataclass(frozen=True)
class ModelOptions:
    """How the model is run: the variant (:data:`MODELS`), the time step (s), the
    realisation of the track irregularity that the ``irregularity`` parameter scales (an FRA
    track class and a seed: :func:`irregularity_of`), and whether the bents' seats hold the
    play they take up (:data:`SEAT_KINDS`)."""

    model: ModelKind = "pile"
    time_step: float = DEFAULT_TIME_STEP
    irregularity_class: int = 6
    irregularity_seed: int = 1
    seats: str = "held"

    def __post_init__(self) -> None:
        if self.seats not in SEAT_KINDS:
            raise InputError("seats", self.seats, " or ".join(SEAT_KINDS))
        if self.irregularity_class not in range(1, 7):
            raise InputError("irregularity_class", self.irregularity_class, "an FRA class 1-6")
        if isinstance(self.irregularity_seed, bool) or not isinstance(self.irregularity_seed, int):
            raise InputError("irregularity_seed", self.irregularity_seed, "a whole number")

    def as_dict(self) -> dict[str, object]:
        """The options as a result file records them, every field (the time step in s, as
        ``time_step_s``)."""
        recorded = asdict(self)
        recorded["time_step_s"] = recorded.pop("time_step")
        return recorded


#: The wavelengths (m) of the irregularity the ``irregularity`` parameter scales: from the
#: short end of the band the FRA fits are used over
#: (:data:`railbridge.profiles.spectra.DEFAULT_BAND`) to 30 m, a third of the 90-100 m the
#: train covers (longer waves are a slope under the whole train, not a bump under a span).
IRREGULARITY_BAND = (1.5, 30.0)


#: Over this length (m) from the structure's start the irregularity is tapered in.
IRREGULARITY_TAPER = 3.0


def irregularity_of(
    structure: Structure, train: Train, options: ModelOptions, scale: float
) -> Irregularity:
    """The track irregularity of ``scale`` times one realisation of the FRA class and seed of
    ``options``, the same realisation at every speed and in every fit (common random
    numbers: the fit compares amplitudes, not samples). 0: smooth.

    The train starts on the approach, at rest in equilibrium on a smooth rail (the model's
    ``"rest"`` start), so the rail there is smooth; the irregularity is tapered in by a half
    cosine over the first :data:`IRREGULARITY_TAPER` m of the structure (from ``x = 0``,
    where the front axle starts) and runs past its far end as far as the front axle does
    (the train's length, plus 5 m), so that no wheel meets a step."""
    if scale == 0.0:
        return Irregularity()
    recipe = RandomTrack(
        "fra",
        options.irregularity_seed,
        0.0,
        structure.length + train.length + 5.0,
        IRREGULARITY_BAND,
        options.irregularity_class,
    )
    drawn = recipe.profile()
    x = drawn.positions
    taper = np.where(
        x < IRREGULARITY_TAPER, 0.5 * (1.0 - np.cos(np.pi * x / IRREGULARITY_TAPER)), 1.0
    )
    profile = TrackProfile(
        x,
        scale * taper * drawn.rail1,
        scale * taper * drawn.rail2,
        f"{scale:g} x {drawn.description}, tapered in over {IRREGULARITY_TAPER:g} m",
    )
    return Irregularity(track=profile)


def entry_states(values: Mapping[str, float]) -> tuple[VehicleState, ...]:
    """The cars' entry state of the ``entry_pitch`` parameter: that times the initial pitch
    the thesis's program gives test train 2's four cars (``UO(20)`` ... ``UO(29)``,
    :data:`railbridge.solve.legacy.LISTING_INITIAL_PITCH`, in railbridge's front-down sign);
    none at 0."""
    scale = (defaults() | dict(values))["entry_pitch"]
    if scale == 0.0:
        return ()
    return tuple(VehicleState(pitch=-scale * pitch) for pitch in LISTING_INITIAL_PITCH)


#: The libraries whose versions a stored model run depends on besides railbridge's own files.
COMPUTED_WITH = ("numpy", "scipy", "numba")


@functools.cache
def model_revision() -> str:
    """A digest of every file of the installed railbridge package (its code, presets and
    tables; not its caches) and of the versions of :data:`COMPUTED_WITH`: a stored model
    run is reused only by the same code, data and numerical libraries."""
    root = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256()
    for library in COMPUTED_WITH:
        try:
            digest.update(f"{library} {metadata.version(library)}\n".encode())
        except metadata.PackageNotFoundError:
            digest.update(f"{library} absent\n".encode())
    for path in sorted(root.rglob("*")):
        if path.is_file() and "__pycache__" not in path.parts:
            digest.update(path.relative_to(root).as_posix().encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


@dataclass
class TrestleModel:
    """The trestle model of the measured rows, its evaluations cached (same parameters, same
    result): a fit's Jacobian and the protocol's repeated fits reuse them.

    With a ``store`` (a JSON-lines file), every evaluation is also appended to it as soon as
    it is made, and the evaluations already there are read first, those of the same
    :func:`model_revision` only: the model is deterministic, so a fit or protocol run again
    after a stop replays its descents from the store and goes on from where it stopped."""

    options: ModelOptions = field(default_factory=ModelOptions)
    progress: Callable[[str], None] | None = None
    cache: dict[tuple[object, ...], tuple[float, ...]] = field(default_factory=dict)
    runs: int = 0
    store: Path | None = None
    stored: dict[str, tuple[float, ...]] = field(default_factory=dict)
    """The evaluations read from ``store``, by the text of their key."""

    def __post_init__(self) -> None:
        if self.store is None or not self.store.exists():
            return
        revision = model_revision()
        text = self.store.read_text(encoding="utf-8")
        for line in text.splitlines():
            try:
                entry = json.loads(line)
                if entry["revision"] == revision:
                    self.stored[str(entry["key"])] = tuple(float(v) for v in entry["value"])
            except (json.JSONDecodeError, KeyError, TypeError, ValueError):
                continue  # a line cut short by the stop, or not one of ours
        if text and not text.endswith("\n"):  # end the cut line: the next run starts its own
            with self.store.open("a", encoding="utf-8") as stream:
                stream.write("\n")

    def at_time_step(self, time_step: float) -> TrestleModel:
        """The same model run at ``time_step``, sharing this one's cache, store and the runs
        read from it (the options are part of every key, so the runs of the two steps do not
        mix); its progress lines say the step."""
        twin = copy.copy(self)  # shallow: the cache and the stored runs are shared
        twin.options = replace(self.options, time_step=time_step)
        twin.runs = 0
        progress = self.progress
        if progress is not None:
            twin.progress = lambda line: progress(f"at {1e3 * time_step:g} ms, {line}")
        return twin

    def _remembered(
        self, key: tuple[object, ...], compute: Callable[[], tuple[float, ...]]
    ) -> tuple[float, ...]:
        """The cached value of ``key``, else the stored one, else ``compute()``'s (stored)."""
        if key in self.cache:
            return self.cache[key]
        text = repr(key)
        if text in self.stored:
            value = self.stored[text]
        else:
            value = tuple(float(v) for v in compute())
            if self.store is not None:
                line = {"revision": model_revision(), "key": text, "value": list(value)}
                with self.store.open("a", encoding="utf-8") as stream:
                    stream.write(json.dumps(line) + "\n")
        self.cache[key] = value
        return value

    def _built(self, bridge: str, values: Mapping[str, float]) -> tuple[Structure, Train]:
        structure = variants(BRIDGES[bridge].preset)[MODELS[self.options.model]]
        structure, train = apply(structure, load_train(TRAIN), values)
        held = self.options.seats == "held"
        supports = tuple(
            replace(s, play_held=held) if s.play > 0.0 else s for s in structure.supports
        )
        return replace(structure, supports=supports), train

    def _key(self, bridge: str, values: Mapping[str, float], what: object) -> tuple[object, ...]:
        full = defaults() | dict(values)
        return (bridge, tuple(sorted(full.items())), what, self.options)

    def factors(self, bridge: str, values: Mapping[str, float], speed: float) -> tuple[float, ...]:
        """``(DDF left, DDF right, DLF left, DLF right, trough left, trough right)`` at
        ``speed`` mph (the troughs, the rigid-body movements at speed, in m)."""
        return self._remembered(
            self._key(bridge, values, speed), lambda: self._factors(bridge, values, speed)
        )

    def _factors(self, bridge: str, values: Mapping[str, float], speed: float) -> tuple[float, ...]:
        """:meth:`factors` computed: one crossing."""
        structure, train = self._built(bridge, values)
        scenario = CrossingScenario(
            structure,
            train,
            speed * MPH,
            time_step=self.options.time_step,
            gravity=THESIS_GRAVITY,
            initial="static" if structure.track is not None else "rest",
            irregularity=irregularity_of(
                structure, train, self.options, (defaults() | dict(values))["irregularity"]
            ),
            vehicle_states=entry_states(values),
        )
        crossing = simulate_crossing(scenario)
        index = BRIDGES[bridge].span
        supports = structure.support_positions
        midspan = 0.5 * (supports[index] + supports[index + 1])
        dlf = circuit_load_factors(crossing, index, CIRCUIT_HALF_WIDTH)
        ddf, troughs = net_factors(crossing, midspan)
        self.runs += 1
        if self.progress is not None:
            shown = ", ".join(f"{k} {v:.4g}" for k, v in values.items())
            self.progress(f"run {self.runs}: {BRIDGES[bridge].label} {speed} mph ({shown})")
        return (*ddf, *dlf, *troughs)

    def rigid_body_movement(self, bridge: str, values: Mapping[str, float]) -> tuple[float, ...]:
        """The crawl-speed rigid-body movement (m) per chord (:func:`rigid_body_movement`):
        the trough with held seats, the bents' settlement with elastic ones."""
        reading = "trough" if self.options.seats == "held" else "settlement"
        return self._crawl(
            bridge,
            values,
            "rbm",
            lambda structure, train, span: rigid_body_movement(structure, train, span, reading),
        )

    def crawl_peak(self, bridge: str, values: Mapping[str, float]) -> tuple[float, ...]:
        """The crawl-speed largest midspan displacement (m) per chord (:func:`crawl_peak`)."""
        return self._crawl(bridge, values, "peak", crawl_peak)

    def _crawl(
        self,
        bridge: str,
        values: Mapping[str, float],
        quantity: str,
        compute: Callable[[Structure, Train, int], tuple[float, float]],
    ) -> tuple[float, ...]:
        def evaluate() -> tuple[float, ...]:
            structure, train = self._built(bridge, values)
            return compute(structure, train, BRIDGES[bridge].span)

        return self._remembered(self._key(bridge, values, quantity), evaluate)

    def value(self, row: Row, values: Mapping[str, float]) -> float:
        """The model's value of ``row``."""
        side = SIDES.index(row.side)
        if row.quantity == "rbm":
            return self.rigid_body_movement(row.bridge, values)[side]
        if row.quantity == "peak":
            return self.crawl_peak(row.bridge, values)[side]
        if row.quantity == "calib":
            return self._crawl(row.bridge, values, "calib", calibration_deflection)[side]
        factors = self.factors(row.bridge, values, row.speed)
        return factors[{"ddf": 0, "dlf": 2, "trough": 4}[row.quantity] + side]


def net_ddf(crossing: Crossing, midspan: float) -> tuple[float, float]:
    """Per chord, the DDF of the midspan displacement at ``midspan`` reduced as Table 5.8A's
    measurements were (:func:`railbridge.results.factors.net_displacement`): the net
    displacement, the peak less the rigid-body movement (the least value while the train
    passes over midspan, not below zero), over the same of the quasi-static history (the
    crawl limit)."""
    return net_factors(crossing, midspan)[0]


def net_factors(
    crossing: Crossing, midspan: float
) -> tuple[tuple[float, float], tuple[float, float]]:
    """Per chord, :func:`net_ddf` and the rigid-body movement (m) of the history at speed,
    the measurement of Table 5.4 at that speed."""
    positions = crossing.system.wheels.positions(crossing.time, crossing.speed)
    window = passing(crossing, midspan, positions)
    ratios, troughs = [], []
    quasi = quasi_static_deflections(crossing, midspan, (1, 2), positions)
    for chord in (1, 2):
        dynamic = net_displacement(crossing.section(midspan, chord=chord), window)
        static = net_displacement(quasi[:, chord - 1], window)
        troughs.append(math.nan if dynamic is None else dynamic.rigid_body_movement)
        if dynamic is None or static is None or not static.net > 0.0:
            ratios.append(math.nan)  # no passage over midspan, or a chord that carries nothing
        else:
            ratios.append(dynamic.net / static.net)
    return (ratios[0], ratios[1]), (troughs[0], troughs[1])


def _static_history(
    structure: Structure,
    train: Train,
    sections: Sequence[tuple[float, float]],
    positions_count: int,
) -> tuple[Array, Array]:
    """Per chord, ``Σ w · deflection(x)`` over the ``sections`` ``(x, w)`` as train 2's
    static wheel loads (g of the thesis) roll over both rails, at ``positions_count``
    positions of its front from just before the structure to just past it (the quasi-static
    crawl): ``(positions, 2)``, and the wheels' positions ``(positions, wheels)``. With play
    the static state is solved at every position, in order (held seats keep what the train
    has pressed), else it is a sum of influence lines."""
    system = build_structure(structure)
    wheels = wheel_table(train)
    loads = np.asarray(wheels.static_loads(THESIS_GRAVITY))
    fronts = np.linspace(-1.0, structure.length + train.length + 1.0, positions_count)
    positions = fronts[:, None] - wheels.distance[None, :]
    if system.seats.count:  # play: the static state at every position, not influence lines
        # as the influence lines below: only the wheels on the structure load it (with a
        # track, those on the approaches are left out here too)
        off = (positions < 0.0) | (positions > structure.length)
        values = static_sections(
            system,
            np.where(off, OFF_TRACK, positions),
            wheels.rail,
            loads,
            [(section, "deflection", chord) for chord in (1, 2) for section, _ in sections],
        ).reshape(fronts.size, 2, len(sections))
        weights = np.array([weight for _, weight in sections])
        return np.stack([values[:, 0] @ weights, values[:, 1] @ weights], axis=1), positions
    result = []
    for chord in (1, 2):
        total = np.zeros(fronts.size)
        for rail in (1, 2):
            chosen = wheels.rail == rail
            on_rail = positions[:, chosen]
            inside = (on_rail >= 0.0) & (on_rail <= structure.length)
            clipped = np.clip(on_rail.ravel(), 0.0, structure.length)
            for section, weight in sections:
                line = influence_line(system, section, "deflection", clipped, rail, chord)
                line = np.where(inside.ravel(), line, 0.0).reshape(on_rail.shape)
                total += weight * np.sum(line * loads[chosen][None, :], axis=1)
        result.append(total)
    return np.stack(result, axis=1), positions


#: A chainage (m) beyond every track: a wheel put there loads nothing.
OFF_TRACK = -1.0e9


def crawl_peak(structure: Structure, train: Train, span: int) -> tuple[float, float]:
    """The largest quasi-static midspan displacement of ``span`` (0-based) per chord, bents'
    settlement included, as train 2's static wheel loads (g of the thesis) roll over both
    rails: what the LVDTs at midspan read at their peak at crawl speed (Table 5.8's net
    displacement plus Table 5.4's rigid-body movement, as Table 5.6 adds them)."""
    supports = structure.support_positions
    midspan = 0.5 * (supports[span] + supports[span + 1])
    history, _ = _static_history(structure, train, [(midspan, 1.0)], 2401)
    return float(np.max(history[:, 0])), float(np.max(history[:, 1]))


#: The calibration tests' load per rail (N): the heaviest wheel of the test trains, 31.73
#: kips (Section 3.6.1, Table 3.2).
CALIBRATION_LOAD = 31.73 * KIP


def calibration_deflection(structure: Structure, train: Train, span: int) -> tuple[float, float]:
    """The calibration test of Section 3.5.1 per chord: the midspan deflection of ``span``
    (0-based) under :data:`CALIBRATION_LOAD` at midspan on each rail, jacked against the
    body of a car standing centred over the span (``train`` is not used: the jacks' load is
    the test's). The car's own weight has pressed the bents' play before the jacks load
    them, and the measured load-displacement curves of the spans are "fairly linear"
    (Section 3.6.1), so the jacks' load acts on the bents' whole stiffness: the structure
    without play."""
    del train
    engaged = replace(structure, supports=tuple(replace(s, play=0.0) for s in structure.supports))
    supports = structure.support_positions
    midspan = 0.5 * (supports[span] + supports[span + 1])
    value = static_sections(
        build_structure(engaged),
        [[midspan, midspan]],
        [1, 2],
        [CALIBRATION_LOAD, CALIBRATION_LOAD],
        [(midspan, "deflection", 1), (midspan, "deflection", 2)],
    )
    return float(value[0, 0]), float(value[0, 1])


def rigid_body_movement(
    structure: Structure, train: Train, span: int, reading: str = "settlement"
) -> tuple[float, float]:
    """What the LVDTs at midspan of ``span`` (0-based) read as rigid-body movement at crawl
    speed (Table 5.4), per chord, as train 2's static wheel loads (g of the thesis) roll over
    both rails.

    ``reading`` ``"trough"`` is what the measurement is: the least quasi-static midspan
    displacement while the train passes over midspan, not below zero
    (:func:`railbridge.results.factors.net_displacement`); a model whose seats hold their
    play (:attr:`railbridge.model.structure.Support.play_held`) has one. An elastic model
    springs back between axles and has none, so ``"settlement"`` takes the largest
    quasi-static mean settlement of the span's two supports instead."""
    supports = structure.support_positions
    if reading == "trough":
        midspan = 0.5 * (supports[span] + supports[span + 1])
        history, positions = _static_history(structure, train, [(midspan, 1.0)], 2401)
        window = (positions.max(axis=1) >= midspan) & (positions.min(axis=1) <= midspan)
        return (
            max(0.0, float(np.min(history[window, 0]))),
            max(0.0, float(np.min(history[window, 1]))),
        )
    ends = supports[span : span + 2]
    history, _ = _static_history(structure, train, [(end, 0.5) for end in ends], 1201)
    return float(np.max(history[:, 0])), float(np.max(history[:, 1]))


def json_number(value: float) -> float | None:
    """``value`` for JSON, which has no NaN: None where it is NaN (not estimated, no value)."""
    return None if math.isnan(value) else value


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
    rows as parameters, or a rank-deficient Jacobian)."""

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
    """The parameters that ended on a bound (their uncertainty is not meaningful)."""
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
) -> Fit:
    """Bounded least squares of the relative residuals ``(model - measured) / measured``.

    ``evaluate(values, row)`` gives the model's value of ``row`` with the parameters
    ``values`` (the fitted ``names`` and the ``fixed`` ones). The Jacobian is a forward
    difference with steps of ``relative_step`` of each parameter's value (or of its bound
    interval near zero): the model's peaks are sampled at discrete times and change in steps
    of ~1e-4, which a smaller step would differentiate. Standard errors and correlations come
    from ``(JᵀJ)⁻¹ s²`` at the optimum; warnings name parameters the data cannot separate, a
    rank-deficient Jacobian and parameters that end on a bound.

    With ``screen`` > 0, ``screen`` points of a Halton sequence over the bounds
    (:func:`screening_points`) are evaluated too, and descents start from the ``starts``
    best of them as well as from ``start``; the end of least sum of squares is the fit (its
    ``start`` says which), and every end is kept in ``descents``, marked where the rows
    cannot tell it from the fit's (:attr:`Descent.indistinguishable`): the model's peaks are
    not smooth in damping and stiffness, and a descent from the preset alone can end in a
    local minimum.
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
    errors, correlation, warnings = covariance(matrix, final, list(names))
    bounded: list[str] = []
    for index, name in enumerate(names):
        if errors[index] > abs(x[index]):
            warnings.append(
                f"{name} is not determined by these rows: its standard error "
                f"({errors[index]:.3g}) exceeds its value ({x[index]:.4g})"
            )
        span = high[index] - low[index]
        if x[index] - low[index] < 1e-3 * span or high[index] - x[index] < 1e-3 * span:
            bounded.append(name)
            warnings.append(
                f"{name} ended on a bound ({x[index]:.4g}; bounds {low[index]:g}-{high[index]:g}):"
                " its uncertainty is not meaningful; the data push it past the bound"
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
    jacobian: Array, residuals: Array, names: list[str]
) -> tuple[Array, Array, list[str]]:
    """Standard errors and correlation matrix of least-squares parameters from the Jacobian
    ``J`` and residuals at the optimum: ``cov = (JᵀJ)⁻¹ s²``, ``s² = Σr² / (m - n)``; with the
    identifiability warnings."""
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
    scaled = jacobian / np.where(norms > 0.0, norms, 1.0)
    singular = np.linalg.svd(scaled, compute_uv=False)
    if np.any(norms == 0.0) or singular[-1] < RANK_TOLERANCE * singular[0]:
        warnings.append(
            "the Jacobian is rank-deficient: the chosen rows cannot determine all of "
            f"{', '.join(names)} (singular values {', '.join(f'{s:.2g}' for s in singular)})"
        )
        return nan, nan_matrix, warnings
    variance = float(residuals @ residuals) / (rows - count)
    inverse = np.linalg.inv(scaled.T @ scaled) / np.outer(norms, norms)
    cov = inverse * variance
    errors = np.sqrt(np.diag(cov))
    # The correlation is that of the unit-variance covariance: the same, and defined when the
    # residuals vanish (an exact fit).
    spread = np.sqrt(np.diag(inverse))
    correlation = inverse / np.outer(spread, spread)
    for i in range(count):
        for j in range(i + 1, count):
            if abs(correlation[i, j]) > CORRELATION_LIMIT:
                warnings.append(
                    f"the data cannot separate {names[i]} and {names[j]} "
                    f"(correlation {correlation[i, j]:+.3f}): only a combination is identified"
                )
    return errors, correlation, warnings


@dataclass(frozen=True)
class Prediction:
    """One row: measured, the thesis's prediction, railbridge's before (preset parameters)
    and after calibration."""

    row: Row
    measured: float
    thesis: float
    before: float
    after: float
    after_standard_error: float = math.nan
    """The standard error of ``after`` that the fitted (and carried) parameters' covariance
    implies (:func:`prediction_covariance`; NaN where the covariance is not estimated)."""

    def as_dict(self) -> dict[str, object]:
        """JSON-ready (NaN as None)."""
        return {
            "row": self.row.label(),
            "table": self.row.table,
            **{
                key: json_number(value)
                for key, value in (
                    ("measured", self.measured),
                    ("thesis", self.thesis),
                    ("before", self.before),
                    ("after", self.after),
                    ("after_standard_error", self.after_standard_error),
                )
            },
        }


def parameter_covariance(fitted: Fit) -> Array | None:
    """The fitted parameters' covariance ``diag(σ) R diag(σ)`` from their standard errors and
    correlation, or None where it means nothing: not estimated (NaN), or a parameter ended on
    a bound."""
    errors = np.array(fitted.standard_errors, dtype=float)
    correlation = np.array(fitted.correlation, dtype=float)
    if (
        errors.size == 0
        or fitted.on_bound
        or len(fitted.steps) != errors.size
        or not (np.all(np.isfinite(errors)) and np.all(np.isfinite(correlation)))
    ):
        return None
    return np.asarray(correlation * np.outer(errors, errors), dtype=float)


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
    taken as independent, as each fit's own covariance takes them.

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
        share[:, [pool[row] for row in fitted.rows]] = deviation * np.linalg.pinv(jacobian)
        shares.append(share)
    if not shares:
        return np.zeros((0, 0))
    stacked = np.vstack(shares)
    return np.asarray(stacked @ stacked.T, dtype=float)


def forward_gradient(
    evaluate: Callable[[Mapping[str, float]], Sequence[float] | Array],
    values: Mapping[str, float],
    names: Sequence[str],
    steps: Sequence[float],
    bounds: Mapping[str, tuple[float, float]],
) -> Array:
    """The forward-difference Jacobian (outputs × ``names``) of ``evaluate`` at ``values``,
    each parameter stepped by its ``steps`` (a fit's own Jacobian steps), inward from an upper
    bound, as :func:`fit` differentiates."""
    base = np.asarray(evaluate(values), dtype=float)
    columns = [np.zeros(base.size)]
    for name, step in zip(names, steps, strict=True):
        here = values[name]
        there = here + step if here + step <= bounds[name][1] else here - step
        shifted = np.asarray(evaluate(dict(values) | {name: there}), dtype=float)
        columns.append((shifted - base) / (there - here))
    return np.column_stack(columns)[:, 1:]


@dataclass(frozen=True)
class Carried:
    """Parameters a fit carries over from an earlier one (protocol (b)): the earlier fit,
    which of its parameters are carried, and the relative residuals of the later fit's rows
    (:func:`fit`'s, ``model / measured - 1``), through which the carried values moved the
    later fit's own parameters."""

    fitted: Fit
    names: tuple[str, ...]
    residuals: Callable[[Mapping[str, float]], Array]


def prediction_covariance(
    evaluate: Callable[[Mapping[str, float]], Sequence[float] | Array],
    fitted: Fit,
    values: Mapping[str, float],
    bounds: Mapping[str, tuple[float, float]],
    carried: Carried | None = None,
    gradient: Array | None = None,
) -> Array:
    """The covariance of the rows ``evaluate(values)`` that ``fitted``'s parameters imply, by
    the delta method: ``P = A C Aᵀ``, with ``A`` the rows' forward-difference gradient in the
    fitted parameters (:func:`forward_gradient`; ``gradient`` when it is already computed)
    and ``C`` their covariance. ``bounds`` holds every parameter stepped, the carried ones
    included.

    With ``carried`` the parameters ``θ₂`` of ``fitted`` were fitted with others, ``c``,
    held at an earlier fit's values, whose covariance ``C_c`` the earlier fit estimated from
    other, independent rows. The carried values reach the rows directly (``B = ∂y/∂c``) and
    through the refit, which they moved by ``dθ₂/dc = -(J₂ᵀJ₂)⁻¹ J₂ᵀ K`` (the Gauss–Newton
    form of the implicit function theorem at the refit's optimum, ``J₂`` and ``K`` the
    refit's residuals' gradients in ``θ₂`` and ``c``), so that ``P = A C₂ Aᵀ + T C_c Tᵀ``
    with ``T = B + A dθ₂/dc``: the two-step estimator's covariance when the two fits' rows
    are independent (Murphy and Topel, *J. Bus. Econ. Stat.* 3, 370, 1985, their cross terms
    vanishing).

    NaN where it cannot be given: everywhere when a covariance is not estimated (the
    earlier fit's included) or a parameter ended on a bound, and in a row's line and column
    when the row or a step of it is not finite. Like the parameters' errors it is
    linearised at the minimum found and leaves out the scatter of the rows about the
    model."""
    base = np.asarray(evaluate(values), dtype=float)
    unknown = np.full((base.size, base.size), math.nan)
    own = parameter_covariance(fitted)
    if own is None:
        return unknown
    if gradient is None:
        gradient = forward_gradient(evaluate, values, fitted.names, fitted.steps, bounds)
    gradient = np.asarray(gradient, dtype=float)
    bad = ~(np.isfinite(base) & np.all(np.isfinite(gradient), axis=1))
    terms = [(gradient, own)]
    if carried is not None:
        earlier = parameter_covariance(carried.fitted)
        if earlier is None:
            return unknown
        index = [carried.fitted.names.index(n) for n in carried.names]
        steps = [carried.fitted.steps[i] for i in index]
        direct = forward_gradient(evaluate, values, carried.names, steps, bounds)
        through = forward_gradient(carried.residuals, values, fitted.names, fitted.steps, bounds)
        moved = forward_gradient(carried.residuals, values, carried.names, steps, bounds)
        if not (np.all(np.isfinite(through)) and np.all(np.isfinite(moved))):
            return unknown  # the refit's response to what it carries is not known
        bad |= ~np.all(np.isfinite(direct), axis=1)
        response = -np.linalg.lstsq(through, moved, rcond=None)[0]
        terms.append((direct + gradient @ response, earlier[np.ix_(index, index)]))
    return _sandwich(terms, bad)


def _sandwich(terms: Sequence[tuple[Array, Array]], bad: Array) -> Array:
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


def _deviation(variance: float) -> float:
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
    return _deviation(variance)


def mean_absolute_errors(predictions: Sequence[Prediction]) -> dict[str, dict[str, float]]:
    """Per bridge and table (``"S2 5.8A"``): the mean absolute relative error (%) of the
    thesis, railbridge before and after over ``predictions`` (NaN: no value)."""
    groups: dict[str, list[Prediction]] = {}
    for p in predictions:
        groups.setdefault(p.row.group, []).append(p)
    result = {}
    for key, group in sorted(groups.items()):
        result[key] = {
            which: float(
                100.0 * np.mean([abs(getattr(p, which) / p.measured - 1.0) for p in group])
            )
            for which in ("thesis", "before", "after")
        }
    return result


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
        result[key] = _deviation(variance)
    return result


def _json_errors(predictions: Sequence[Prediction]) -> dict[str, dict[str, float | None]]:
    """:func:`mean_absolute_errors` with NaN (no thesis value) as None."""
    return {
        table: {k: json_number(v) for k, v in errors.items()}
        for table, errors in mean_absolute_errors(predictions).items()
    }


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
            "mae_predicted_percent": _json_errors(self.predicted),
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
    """What the calibration says of its predictions' errors beyond the fit's warnings (that
    they have none because the fit they carry values from has no covariance)."""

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
            "mae_fitted_on_percent": _json_errors(self.fitted_on),
            "mae_predicted_percent": _json_errors(self.predicted),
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
    )
    after = first | fitted.parameters

    def rows(data: Sequence[Measured], errors: Array | None) -> tuple[Prediction, ...]:
        return tuple(
            Prediction(
                d.row,
                d.measured,
                d.thesis,
                model.value(d.row, reference),
                model.value(d.row, after),
                math.nan if errors is None else _deviation(float(errors[i, i])),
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
                    f"{', '.join(names_carried)} from has no covariance (a parameter on a "
                    "bound, too few rows or a rank-deficient Jacobian)",
                )
            measured = np.array([d.measured for d in fit_rows])
            carried = Carried(
                carried_from,
                names_carried,
                lambda values: (
                    np.array([model.value(d.row, values) for d in fit_rows]) / measured - 1.0
                ),
            )
            stepped = {
                n: (PARAMETERS[n].lower, PARAMETERS[n].upper) for n in names_carried
            } | limits

        def predict(values: Mapping[str, float]) -> list[float]:
            return [model.value(d.row, values) for d in predict_rows]

        if notes:  # the carried fit has no covariance: no model runs for none
            matrix = np.full((len(predict_rows), len(predict_rows)), math.nan)
        else:
            if parameter_covariance(fitted) is not None:
                gradient = forward_gradient(predict, after, fitted.names, fitted.steps, stepped)
            matrix = prediction_covariance(predict, fitted, after, stepped, carried, gradient)
    predicted = rows(predict_rows, matrix)
    alternatives = []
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
    parameters fitted) over the presets; *before* is the model at ``start`` over the
    presets."""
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
    of S2. The refit runs from each other minimum of S3's fit as well, and its predictions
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
    return _sandwich([(stacked, joint)], bad)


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


if __name__ == "__main__":
    import json
    import sys

    chosen = tuple(sys.argv[1:]) or ("a", "b", "c")
    trestle = TrestleModel(progress=lambda text: print(text, file=sys.stderr, flush=True))
    done = validation_protocol(trestle, cases=chosen)
    print(json.dumps([c.as_dict() for c in done], indent=1))
