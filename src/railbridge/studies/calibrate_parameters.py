"""The parameters :mod:`railbridge.studies.calibrate` can fit: names, units, bounds and what
each means physically. Kept apart from the fitting code (no numerical imports) so that the
command line can list them without loading the model."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Parameter:
    """One fittable parameter: its name, unit, value in the preset, bounds and meaning."""

    name: str
    unit: str
    default: float
    lower: float
    upper: float
    meaning: str


PARAMETERS: dict[str, Parameter] = {
    p.name: p
    for p in (
        Parameter(
            "bent_stiffness",
            "x preset",
            1.0,
            0.02,
            50.0,
            "scale on the axial stiffness of every pile bent (the preset sizes it to the "
            "measured crawl-speed rigid-body movement, Table 5.4)",
        ),
        Parameter(
            "damping",
            "x preset",
            1.0,
            0.05,
            5.0,
            "scale on the span damping ratio (the preset's is the measured one: 6.2 % on S2, "
            "Table 3.14; 9.8 % on S3, Table 3.13)",
        ),
        Parameter(
            "chord_ei",
            "x preset",
            1.0,
            0.3,
            3.0,
            "scale on the flexural rigidity EI of every stringer line (E of the timber)",
        ),
        Parameter(
            "track_modulus",
            "x preset",
            1.0,
            0.1,
            10.0,
            "scale on the approach track modulus (Table 3.9); model 'track' only",
        ),
        Parameter(
            "continuity",
            "EI/L",
            0.0,
            0.0,
            100.0,
            "rotational stiffness of the butted stringer joints over the bents, in units of "
            "the line's EI over the span (0: the preset's hinges, large: continuous)",
        ),
        Parameter(
            "fixity",
            "ratio",
            1.0,
            0.0,
            1.0,
            "fixity factor r = 1/(1 + 3EI/(RL)) (Monforton and Wu 1963; R a member end's "
            "spring to a rigid joint) of every stringer joint that the preset makes continuous "
            "over a bent: there a spring k = 1.5 (EI/L) r/(1 - r) on the relative rotation of "
            "the two stringer ends (each end of two equal, equally loaded spans sees R = 2k); "
            "1: the preset's continuous stringer, 0: a hinge, so that a lapped chord becomes "
            "butted simple spans",
        ),
        Parameter(
            "vehicle_damping",
            "ratio",
            0.0,
            0.0,
            0.5,
            "viscous suspension damping of every wheel as a fraction of critical, "
            "c = 2 zeta sqrt(k_y M_s) (the thesis's cars have none)",
        ),
    )
}


#: The quantities measured at crawl speed only (1 mph), in metres: the rigid-body movement
#: (Table 5.4) and the largest midspan displacement, the net displacement plus the rigid-body
#: movement (Tables 5.8 and 5.4, added as Table 5.6 adds them).
CRAWL_QUANTITIES = ("rbm", "peak")
#: Every quantity that can be fitted: the DLF (Table 5.7A), the DDF (5.8A) and the crawl ones.
QUANTITIES = ("dlf", "ddf", *CRAWL_QUANTITIES)

#: The parameters the validation protocol fits by default.
PROTOCOL_PARAMETERS = ("bent_stiffness", "damping", "chord_ei", "fixity")
