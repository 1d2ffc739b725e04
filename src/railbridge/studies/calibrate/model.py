"""The trestle model the fits run: the fittable parameters mapped onto the preset
structure and train (:func:`apply`), how the model is run (:class:`ModelOptions`), and
:class:`TrestleModel`, the model's value of each measured row, its runs cached and stored so
that a stopped calibration resumes.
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

import railbridge
from railbridge.errors import InputError
from railbridge.field.records import CIRCUIT_HALF_WIDTH
from railbridge.model import THESIS_GRAVITY
from railbridge.model.crossing import CrossingScenario
from railbridge.model.scenario import VehicleState
from railbridge.model.structure import CONTINUOUS, HINGE, Joint, Structure
from railbridge.model.train import Train
from railbridge.model.vehicle import Vehicle
from railbridge.presets import load_train
from railbridge.profiles.irregularity import Irregularity, RandomTrack
from railbridge.profiles.track import TrackProfile
from railbridge.results.factors import circuit_load_factors
from railbridge.solve.crossing import simulate_crossing
from railbridge.solve.legacy import LISTING_INITIAL_PITCH
from railbridge.studies.calibrate.readings import (
    calibration_deflection,
    crawl_peak,
    net_factors,
    rigid_body_movement,
)
from railbridge.studies.calibrate.rows import BRIDGES, SIDES, TRAIN, Row
from railbridge.studies.calibrate_parameters import CRAWL_QUANTITIES, PARAMETERS
from railbridge.studies.pool import run_in_pool
from railbridge.studies.trestle_effects import MPH, variants

ModelKind = Literal["pile", "track"]
#: The two variants of :func:`railbridge.studies.trestle_effects.variants` that can be fitted:
#: the trestle on its pile bents with rigid abutments and wheels on the chords, or the same
#: with the rails over approach track (every bent a pile bent, a static start on the approach).
MODELS: dict[str, str] = {"pile": "lapped, pile bents", "track": "+ approach track"}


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
    tables; not its caches: ``__pycache__`` and hidden folders such as a type checker's
    ``.mypy_cache``) and of the versions of :data:`COMPUTED_WITH`: a stored model run is
    reused only by the same code, data and numerical libraries."""
    root = Path(railbridge.__file__).resolve().parent
    digest = hashlib.sha256()
    for library in COMPUTED_WITH:
        try:
            digest.update(f"{library} {metadata.version(library)}\n".encode())
        except metadata.PackageNotFoundError:
            digest.update(f"{library} absent\n".encode())
    for path in sorted(root.rglob("*")):
        inside = path.relative_to(root).parts
        if path.is_file() and not any(p == "__pycache__" or p.startswith(".") for p in inside):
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
    workers: int = 1
    """The processes :meth:`prefetch` makes runs on at once (1: each run is made in this
    process when it is asked for)."""
    crossed: bool = False
    """Whether this process has made a crossing (its compiled kernels are then loaded, and
    the worker processes :meth:`prefetch` forks inherit them)."""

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
        if repr(key) in self.stored:
            value = self.stored[repr(key)]
            self.cache[key] = value
            return value
        return self._keep(key, compute())

    def _keep(self, key: tuple[object, ...], computed: Sequence[float]) -> tuple[float, ...]:
        """Cache a run just made, and append it to the store."""
        value = tuple(float(v) for v in computed)
        if self.store is not None:
            line = {"revision": model_revision(), "key": repr(key), "value": list(value)}
            with self.store.open("a", encoding="utf-8") as stream:
                stream.write(json.dumps(line) + "\n")
        self.cache[key] = value
        return value

    def prefetch(self, points: Sequence[Mapping[str, float]], rows: Sequence[Row]) -> None:
        """Make at once, on :attr:`workers` processes, every run that the model's values of
        ``rows`` at each of ``points`` need and that is neither cached nor stored, and keep
        them as if each had been made when asked for (cached, stored, counted, told to
        :attr:`progress`). The model is deterministic, so what is computed does not depend on
        where or in which order: a fit's Jacobian, its screened points and its rows at several
        speeds are independent runs. Nothing with one worker or fewer than two runs to make:
        they are then made as they are asked for."""
        if self.workers <= 1:
            return
        wanted: dict[tuple[object, ...], tuple[str, dict[str, float], float | str]] = {}
        for values in points:
            for row in rows:
                what = _run_of(row)
                key = self._key(row.bridge, values, what)
                if key not in self.cache and repr(key) not in self.stored:
                    wanted.setdefault(key, (row.bridge, dict(values), what))
        if len(wanted) < 2:
            return
        # the longest first, so that the workers end together
        keys = sorted(wanted, key=lambda k: _duration(wanted[k][2]), reverse=True)
        crossings = [k for k in keys if not isinstance(wanted[k][2], str)]
        if crossings and not self.crossed:
            # load the kernels here once, on the shortest crossing, not in every worker
            # forked from here
            bridge, values, speed = wanted[crossings[-1]]
            if not isinstance(speed, str):
                self.factors(bridge, values, speed)
            keys.remove(crossings[-1])
        jobs = [(index, *wanted[key]) for index, key in enumerate(keys)]
        for index, value in run_in_pool(
            functools.partial(_computed, self.options), jobs, self.workers
        ):
            self._keep(keys[index], value)
            bridge, values, what = wanted[keys[index]]
            if not isinstance(what, str):
                self._ran(bridge, values, what)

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

        def run() -> tuple[float, ...]:
            value = self.computed(bridge, values, speed)
            self.crossed = True
            self._ran(bridge, values, speed)
            return value

        return self._remembered(self._key(bridge, values, speed), run)

    def _ran(self, bridge: str, values: Mapping[str, float], speed: float) -> None:
        """Count a crossing just made, and tell :attr:`progress`."""
        self.runs += 1
        if self.progress is not None:
            shown = ", ".join(f"{k} {v:.4g}" for k, v in values.items())
            self.progress(f"run {self.runs}: {BRIDGES[bridge].label} {speed} mph ({shown})")

    def computed(
        self, bridge: str, values: Mapping[str, float], what: float | str
    ) -> tuple[float, ...]:
        """One run made, neither cached nor stored: the crossing at ``what`` mph
        (:meth:`factors`), or the static reading ``what`` (a quantity of
        :data:`~railbridge.studies.calibrate_parameters.CRAWL_QUANTITIES`)."""
        if not isinstance(what, str):
            return self._crossing(bridge, values, what)
        structure, train = self._built(bridge, values)
        span = BRIDGES[bridge].span
        if what == "rbm":
            reading = "trough" if self.options.seats == "held" else "settlement"
            return rigid_body_movement(structure, train, span, reading)
        if what == "peak":
            return crawl_peak(structure, train, span)
        if what == "calib":
            return calibration_deflection(structure, train, span)
        raise ValueError(f"no model run reads {what!r}")

    def _crossing(
        self, bridge: str, values: Mapping[str, float], speed: float
    ) -> tuple[float, ...]:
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
        return (*ddf, *dlf, *troughs)

    def rigid_body_movement(self, bridge: str, values: Mapping[str, float]) -> tuple[float, ...]:
        """The crawl-speed rigid-body movement (m) per chord (:func:`rigid_body_movement`):
        the trough with held seats, the bents' settlement with elastic ones."""
        return self._static(bridge, values, "rbm")

    def crawl_peak(self, bridge: str, values: Mapping[str, float]) -> tuple[float, ...]:
        """The crawl-speed largest midspan displacement (m) per chord (:func:`crawl_peak`)."""
        return self._static(bridge, values, "peak")

    def _static(self, bridge: str, values: Mapping[str, float], quantity: str) -> tuple[float, ...]:
        return self._remembered(
            self._key(bridge, values, quantity), lambda: self.computed(bridge, values, quantity)
        )

    def value(self, row: Row, values: Mapping[str, float]) -> float:
        """The model's value of ``row``."""
        side = SIDES.index(row.side)
        what = _run_of(row)
        if isinstance(what, str):
            return self._static(row.bridge, values, what)[side]
        factors = self.factors(row.bridge, values, what)
        return factors[{"ddf": 0, "dlf": 2, "trough": 4}[row.quantity] + side]


def _computed(
    options: ModelOptions, job: tuple[int, str, dict[str, float], float | str]
) -> tuple[int, tuple[float, ...]]:
    """A worker's run of :meth:`TrestleModel.prefetch`: ``(index, bridge, values, what)`` to
    ``(index, value)``, made by a model of ``options`` of its own (no cache, no store)."""
    index, bridge, values, what = job
    return index, TrestleModel(options).computed(bridge, values, what)


def _run_of(row: Row) -> float | str:
    """The run a row is read from, as its key names it: the static reading of a crawl
    quantity (:data:`~railbridge.studies.calibrate_parameters.CRAWL_QUANTITIES`), else the
    crossing at the row's speed (mph)."""
    return row.quantity if row.quantity in CRAWL_QUANTITIES else row.speed


def _duration(what: float | str) -> float:
    """A run's length, relatively, to order a batch of them: a crossing's steps go as 1/speed
    (the train's length and the structure's over its speed), a static reading is short."""
    return 0.0 if isinstance(what, str) else 1.0 / max(float(what), 1e-9)
