"""What partial continuity, bent flexibility and approach track each do to the DDF and DLF.

For each of the thesis's test bridges (spans S2 and S3) the train crosses four models, each
adding one thing to the one before:

1. ``simple span``: the measured span alone, simply supported on rigid supports, wheels
   straight on the chords, rigid ground off it (the thesis's idealisation, with beam
   elements and a wheel contact spring);
2. ``lapped, rigid bents``: the whole trestle, its chords of lapped stringers (two stringer
   lines, each butted at alternate bents);
3. ``lapped, pile bents``: the same with its interior bents the pile bents of the preset,
   sized to the measured rigid-body movement (Table 5.4), and rigid abutments: without rails
   across it, a flexible end bent would be a step in the rail where rigid ground meets the
   chord (an impact of ~2,500 kN at 10 mph through a 1.5 GN/m contact);
4. ``+ approach track``: the rails modelled over approaches on the measured track modulus
   (Table 3.9), each 3 m longer than the train, and tied to the chords on the deck, every
   bent of the preset a pile bent, the end bents included; the train starts on the left
   approach in static equilibrium (``initial = "static"``), since the thesis's cars have
   undamped suspensions and would carry an entry transient over the whole bridge.

The DDF and DLF are those of :func:`railbridge.results.factors.summarise` at the measured
span's midspan: dynamic over quasi-static deflection per chord (D_d / D_crawl of Tables 5.8A
and 5.11), and the 60 Hz-filtered contact force of a wheel near midspan over its static load
per rail (L_d / L_crawl of Tables 5.7A and 5.10).

Run ``python -m railbridge.studies.trestle_effects`` (about ten minutes on two cores).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from railbridge.io.units import INCH, PSI, to_si
from railbridge.model import THESIS_GRAVITY
from railbridge.model.crossing import CrossingScenario
from railbridge.model.structure import RIGID, Chord, Rail, StringerLine, Structure, Track
from railbridge.model.train import Train
from railbridge.presets import load_train
from railbridge.presets.structures import load_structure
from railbridge.results.factors import summarise
from railbridge.solve.crossing import simulate_crossing
from railbridge.thesis.field_tables import field_tables

Array = NDArray[np.float64]
MPH = 0.44704
_RAIL_SECTION = field_tables()["table_3_9"]
_APPROACH = {row["case"]: row["modulus_psi"] for row in _RAIL_SECTION["rows"]}
#: The measured span of each trestle preset (index in its spans) and its approach modulus
#: (Table 3.9, bridge approach, lb/in per in of rail: 1124.38 open deck, 944.30 ballast
#: deck).
BRIDGES = {
    "uppal1990-open-deck-trestle": ("S2", 1, _APPROACH["ODB approach"]),
    "uppal1990-ballast-deck-trestle": ("S3", 1, _APPROACH["BDB approach"]),
}
#: Rail–chord deck stiffness per unit length (N/m per m): an 8 x 8 in tie on the stringers
#: at 12 in (open deck) and a ballast layer on planks (ballast deck); both assumed.
DECK_STIFFNESS = {"uppal1990-open-deck-trestle": 3.3e8, "uppal1990-ballast-deck-trestle": 1.0e8}
#: The test track's rail: jointed 85 lb rail (Section 3.2) of the section Table 3.9's track
#: moduli were reduced with (I = 29.49 in^4, E = 29e6 psi, EI = 2.45e6 N m^2), so that the
#: modulus under it is the one the calibration tests measured; its mass is the rail's own
#: 85 lb/yd (42.2 kg/m), the ties' not added (on the deck they are in the chords' dead load).
RAIL = Rail(
    flexural_rigidity=_RAIL_SECTION["rail_modulus_psi"]
    * PSI
    * _RAIL_SECTION["rail_moment_of_inertia_in4"]
    * INCH**4,
    mass_per_length=to_si("rail mass", "85 lb/yd", "mass_per_length"),
)


@dataclass(frozen=True)
class Factors:
    """DDF per chord and DLF per rail of one crossing."""

    model: str
    speed_mph: float
    ddf: tuple[float, float]
    dlf: tuple[float, float]


def variants(name: str) -> dict[str, Structure]:
    """The four models of the bridge ``name`` (module docstring)."""
    _, index, modulus = BRIDGES[name]
    trestle = load_structure(name)
    approach = load_train("uppal1990-test-train-2").length + 3.0
    chord = trestle.chords[0]
    rigidity = sum(line.flexural_rigidity[index] for line in chord.lines)
    single_chord = Chord((StringerLine((rigidity,), ()),), (chord.mass_per_length[index],))
    simple = replace(
        trestle,
        spans=(trestle.spans[index],),
        supports=(RIGID, RIGID),
        chords=(single_chord, single_chord),
        elements_per_span=(trestle.elements_per_span[index],),
    )
    rigid = replace(trestle, supports=(RIGID,) * len(trestle.supports))
    inner = replace(trestle, supports=(RIGID, *trestle.supports[1:-1], RIGID))
    track = Track(
        rail=RAIL,
        deck_stiffness=DECK_STIFFNESS[name],
        approach_modulus=(modulus * PSI, modulus * PSI),
        approach_lengths=(approach, approach),
        element_length=0.25,
    )
    return {
        "simple span": simple,
        "lapped, rigid bents": rigid,
        "lapped, pile bents": inner,
        "+ approach track": replace(trestle, track=track),
    }


def measure(structure: Structure, span: int, train: Train, mph: float) -> tuple[Array, Array]:
    """DDF per chord and DLF per rail at the midspan of ``span`` (0-based) at ``mph``."""
    scenario = CrossingScenario(
        structure,
        train,
        mph * MPH,
        time_step=1e-3,
        gravity=THESIS_GRAVITY,
        initial="static" if structure.track is not None else "rest",
    )
    factors = summarise(simulate_crossing(scenario)).spans[span]
    return np.asarray(factors.ddf), np.asarray(factors.dlf)


def run(speeds: tuple[float, ...] = (10.0, 30.0, 50.0)) -> list[tuple[str, Factors]]:
    """Every bridge, model and speed; printed as it goes."""
    train = load_train("uppal1990-test-train-2")
    rows = []
    for name, (label, index, _) in BRIDGES.items():
        for model, structure in variants(name).items():
            span = min(index, len(structure.spans) - 1)
            for mph in speeds:
                ddf, dlf = measure(structure, span, train, mph)
                factors = Factors(model, mph, (ddf[0], ddf[1]), (dlf[0], dlf[1]))
                rows.append((label, factors))
                print(
                    f"{label}  {model:22s} {mph:4.0f} mph  DDF {ddf[0]:.3f} {ddf[1]:.3f}"
                    f"  DLF {dlf[0]:.3f} {dlf[1]:.3f}",
                    flush=True,
                )
    return rows


if __name__ == "__main__":
    run(tuple(float(v) for v in sys.argv[1:]) or (10.0, 30.0, 50.0))
