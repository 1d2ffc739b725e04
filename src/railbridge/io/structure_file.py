"""Multi-span structures from TOML tables with units (see docs/structures.md).

A structure table names its spans, its chords' stringer layout, its supports and, if the
track over the approaches is modelled, its track::

    name = "four-span open-deck trestle"
    spans = ["14 ft", "14 ft", "14 ft", "14 ft"]
    elements_per_span = 8
    chord_spacing = "60.97 in"
    rail_offsets = ["1.03 in", "60.03 in"]
    damping_ratio = 0.05

    [chord]                       # both chords alike
    flexural_rigidity = "2.4e7 N*m^2"
    mass_per_length = "520 kg/m"
    layout = "lapped"             # continuous | butted | lapped | semi-rigid
    # joint_stiffness = "5e6 N*m/rad"   (for layout = "semi-rigid")

    [bents]                       # every support, abutments included
    kind = "pile-bent"            # rigid | spring | pile-bent
    stiffness = "1.1e8 N/m"       # under one chord
    cap_mass = "600 kg"
    bearing_stiffness = "5e8 N/m"
    # play = "1.5 mm"             (spring, pile-bent: settlement on a fraction of the
    # play_stiffness_ratio = 0.05  stiffness before the support bears on all of it;
    # play_held = true             held where the load pressed it, default false)

    [track]
    rail_flexural_rigidity = "5.46e6 N*m^2"
    rail_mass_per_length = "100 kg/m"
    deck_stiffness = "6.6e8 N/m^2"
    approach_modulus = ["1124 psi", "1124 psi"]
    approach_lengths = ["30 m", "30 m"]

Every unknown key is an error naming its path and the keys allowed.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from railbridge.errors import InputError
from railbridge.io.units import to_si
from railbridge.model.structure import (
    CONTINUOUS,
    HINGE,
    Chord,
    Joint,
    Rail,
    StringerLine,
    Structure,
    Support,
    Track,
)

LAYOUTS = ("continuous", "butted", "lapped", "semi-rigid")
STRUCTURE_KEYS = {
    "name",
    "description",
    "source",
    "spans",
    "elements_per_span",
    "chord_spacing",
    "rail_offsets",
    "damping_ratio",
    "mass_model",
    "chord",
    "bents",
    "abutments",
    "track",
}
CHORD_KEYS = {
    "flexural_rigidity",
    "mass_per_length",
    "layout",
    "joint_stiffness",
    "section_modulus",
}
SUPPORT_KEYS = {
    "kind",
    "stiffness",
    "cap_mass",
    "bearing_stiffness",
    "play",
    "play_stiffness_ratio",
    "play_held",
}
TRACK_KEYS = {
    "rail_flexural_rigidity",
    "rail_mass_per_length",
    "deck_stiffness",
    "approach_modulus",
    "approach_lengths",
    "element_length",
}


def _check_keys(table: Any, allowed: set[str], where: str) -> Mapping[str, Any]:
    if not isinstance(table, Mapping):
        raise InputError(where, table, "a table")
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise InputError(f"{where}.{unknown[0]}", table[unknown[0]], f"one of {sorted(allowed)}")
    return table


def _require(table: Mapping[str, Any], key: str, where: str) -> Any:
    if key not in table:
        raise InputError(f"{where}.{key}", "missing", "a value")
    return table[key]


def _pair(table: Mapping[str, Any], key: str, where: str, dimension: str) -> tuple[float, float]:
    value = _require(table, key, where)
    if not isinstance(value, list) or len(value) != 2:
        raise InputError(f"{where}.{key}", value, "two values [left, right]")
    return (
        to_si(f"{where}.{key}[0]", value[0], dimension),
        to_si(f"{where}.{key}[1]", value[1], dimension),
    )


def _lines(
    layout: str, rigidity: float, spans: int, joint: float | None
) -> tuple[StringerLine, ...]:
    """The stringer lines of a chord of total ``rigidity`` in the given layout."""
    interior = spans - 1
    if layout == "continuous":
        return (StringerLine((rigidity,) * spans, (CONTINUOUS,) * interior),)
    if layout == "butted":
        return (StringerLine((rigidity,) * spans, (HINGE,) * interior),)
    if layout == "semi-rigid":
        assert joint is not None
        spring = Joint("spring", joint)
        return (StringerLine((rigidity,) * spans, (spring,) * interior),)
    # lapped: two lines of half the stringers, each two spans long, butted at alternate bents
    first = tuple(HINGE if k % 2 == 1 else CONTINUOUS for k in range(interior))
    second = tuple(HINGE if k % 2 == 0 else CONTINUOUS for k in range(interior))
    half = 0.5 * rigidity
    return (StringerLine((half,) * spans, first), StringerLine((half,) * spans, second))


def _support(table: Any, where: str) -> Support:
    section = _check_keys(table, SUPPORT_KEYS, where)
    kind = section.get("kind", "rigid")
    if kind not in ("rigid", "spring", "pile-bent"):
        raise InputError(f"{where}.kind", kind, "'rigid', 'spring' or 'pile-bent'")
    if kind == "rigid":
        extra = sorted(set(section) - {"kind"})
        if extra:
            raise InputError(
                f"{where}.{extra[0]}", section[extra[0]], "nothing for a rigid support"
            )
        return Support("rigid")
    stiffness = to_si(f"{where}.stiffness", _require(section, "stiffness", where), "stiffness")
    play = to_si(f"{where}.play", section.get("play", "0 m"), "length")
    ratio = section.get("play_stiffness_ratio", Support.play_stiffness_ratio)
    if isinstance(ratio, bool) or not isinstance(ratio, int | float):
        raise InputError(f"{where}.play_stiffness_ratio", ratio, "a number above 0 and below 1")
    held = section.get("play_held", False)
    if not isinstance(held, bool):
        raise InputError(f"{where}.play_held", held, "true or false")
    if kind == "spring":
        allowed = {"kind", "stiffness", "play", "play_stiffness_ratio", "play_held"}
        extra = sorted(set(section) - allowed)
        if extra:
            raise InputError(
                f"{where}.{extra[0]}",
                section[extra[0]],
                "only kind, stiffness, play, play_stiffness_ratio and play_held",
            )
        try:
            return Support(
                "spring",
                stiffness=stiffness,
                play=play,
                play_stiffness_ratio=float(ratio),
                play_held=held,
            )
        except InputError as error:
            raise error.within(where) from None
    cap = to_si(f"{where}.cap_mass", section.get("cap_mass", "0 kg"), "mass")
    bearing = (
        to_si(f"{where}.bearing_stiffness", section["bearing_stiffness"], "stiffness")
        if "bearing_stiffness" in section
        else float("inf")
    )
    try:
        return Support(
            "pile-bent",
            stiffness=stiffness,
            cap_mass=cap,
            bearing_stiffness=bearing,
            play=play,
            play_stiffness_ratio=float(ratio),
            play_held=held,
        )
    except InputError as error:
        raise error.within(where) from None


def structure_from_table(table: Mapping[str, Any], where: str = "structure") -> Structure:
    """A :class:`~railbridge.model.structure.Structure` from a TOML table (module docstring)."""
    _check_keys(table, STRUCTURE_KEYS, where)
    raw_spans = _require(table, "spans", where)
    if not isinstance(raw_spans, list) or not raw_spans:
        raise InputError(f"{where}.spans", raw_spans, "a list of span lengths with units")
    spans = tuple(to_si(f"{where}.spans[{k}]", v, "length") for k, v in enumerate(raw_spans))
    chord_table = _check_keys(_require(table, "chord", where), CHORD_KEYS, f"{where}.chord")
    layout = chord_table.get("layout", "continuous")
    if layout not in LAYOUTS:
        raise InputError(f"{where}.chord.layout", layout, f"one of {', '.join(LAYOUTS)}")
    joint = None
    if layout == "semi-rigid":
        joint = to_si(
            f"{where}.chord.joint_stiffness",
            _require(chord_table, "joint_stiffness", f"{where}.chord"),
            "rotational_stiffness",
        )
    elif "joint_stiffness" in chord_table:
        raise InputError(f"{where}.chord.joint_stiffness", chord_table["joint_stiffness"],
                         "only with layout = 'semi-rigid'")  # fmt: skip
    if layout == "lapped" and len(spans) < 2:
        raise InputError(f"{where}.chord.layout", layout, "a layout for one span: 'continuous'")
    rigidity = to_si(
        f"{where}.chord.flexural_rigidity",
        _require(chord_table, "flexural_rigidity", f"{where}.chord"),
        "flexural_rigidity",
    )
    mass = to_si(
        f"{where}.chord.mass_per_length",
        _require(chord_table, "mass_per_length", f"{where}.chord"),
        "mass_per_length",
    )
    modulus: tuple[float, ...] = ()
    if "section_modulus" in chord_table:
        value = to_si(f"{where}.chord.section_modulus", chord_table["section_modulus"],
                      "section_modulus")  # fmt: skip
        modulus = (value,) * len(spans)
    chord = Chord(
        _lines(layout, rigidity, len(spans), joint), (mass,) * len(spans),
        section_modulus=modulus,
    )  # fmt: skip
    bents = _support(table.get("bents", {}), f"{where}.bents")
    abutments = (
        _support(table["abutments"], f"{where}.abutments") if "abutments" in table else bents
    )
    supports = (abutments, *([bents] * (len(spans) - 1)), abutments)
    track = None
    if "track" in table:
        t = _check_keys(table["track"], TRACK_KEYS, f"{where}.track")
        w = f"{where}.track"
        try:
            track = Track(
                rail=Rail(
                    to_si(f"{w}.rail_flexural_rigidity", _require(t, "rail_flexural_rigidity", w),
                          "flexural_rigidity"),
                    to_si(f"{w}.rail_mass_per_length", _require(t, "rail_mass_per_length", w),
                          "mass_per_length"),
                ),
                deck_stiffness=to_si(f"{w}.deck_stiffness", _require(t, "deck_stiffness", w),
                                     "pressure"),
                approach_modulus=_pair(t, "approach_modulus", w, "pressure"),
                approach_lengths=_pair(t, "approach_lengths", w, "length"),
                element_length=to_si(f"{w}.element_length", t.get("element_length", "0.5 m"),
                                     "length"),
            )  # fmt: skip
        except InputError as error:
            raise error if error.field.startswith(w) else error.within(w) from None
    offsets = _pair(table, "rail_offsets", where, "length")
    elements = table.get("elements_per_span", 8)
    counts = tuple(elements) if isinstance(elements, list) else (elements,)
    try:
        return Structure(
            name=str(table.get("name", "structure")),
            spans=spans,
            supports=supports,
            chords=(chord, chord),
            chord_spacing=to_si(f"{where}.chord_spacing", _require(table, "chord_spacing", where),
                                "length"),
            rail_offsets=offsets,
            elements_per_span=counts,
            mass_model=table.get("mass_model", "consistent"),
            damping_ratio=table.get("damping_ratio", 0.0),
            track=track,
        )  # fmt: skip
    except InputError as error:
        raise error.within(where) from None
