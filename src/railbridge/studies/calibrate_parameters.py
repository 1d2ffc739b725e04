"""The parameters :mod:`railbridge.studies.calibrate` can fit: names, units, bounds and what
each means physically. Kept apart from the fitting code (no numerical imports) so that the
command line can list them without loading the model."""

from __future__ import annotations

import math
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
    least: float = 0.0
    """The least value the model admits (``--bounds`` may not go below it)."""
    most: float = math.inf
    """The largest."""
    above_least: bool = False
    """Whether ``least`` itself is excluded (a scale must stay above 0)."""

    @property
    def admitted(self) -> str:
        """The values the model admits, in words."""
        low = f"above {self.least:g}" if self.above_least else f"from {self.least:g}"
        return low + ("" if math.isinf(self.most) else f" to {self.most:g}")

    def admits(self, value: float) -> bool:
        """Whether the model admits ``value``."""
        above = value > self.least if self.above_least else value >= self.least
        return above and value <= self.most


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
            above_least=True,
        ),
        Parameter(
            "bent_play",
            "mm",
            0.0,
            0.0,
            5.0,
            "play of every pile bent (in model 'track' the abutments too, which are pile "
            "bents there): the settlement it makes on 5 % of its stiffness before it bears on "
            "all of it (loose seats, caps or piles; Section 5.1.3's 'play in the components'), "
            "counted from the dead-load state; the structure is then nonlinear",
        ),
        Parameter(
            "damping",
            "x preset",
            1.0,
            0.05,
            5.0,
            "scale on the span damping ratio (the preset's is the measured one: 6.2 % on S2, "
            "Table 3.14; 9.8 % on S3, Table 3.13)",
            above_least=True,
        ),
        Parameter(
            "chord_ei",
            "x preset",
            1.0,
            0.3,
            3.0,
            "scale on the flexural rigidity EI of every stringer line (E of the timber)",
            above_least=True,
        ),
        Parameter(
            "track_modulus",
            "x preset",
            1.0,
            0.1,
            10.0,
            "scale on the approach track modulus (Table 3.9); model 'track' only",
            above_least=True,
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
            most=1.0,
        ),
        Parameter(
            "irregularity",
            "x class",
            0.0,
            0.0,
            3.0,
            "amplitude of the track irregularity, as a fraction of one realisation of an FRA "
            "track class (class 6 and seed 1 unless --irregularity-class/--irregularity-seed "
            "say otherwise; wavelengths 1.5-30 m), the same realisation at every speed: what "
            "is fitted is an amplitude on that sample, not the class",
        ),
        Parameter(
            "entry_pitch",
            "x listing",
            0.0,
            -3.0,
            3.0,
            "the cars' pitch as they enter, as a multiple of the initial pitch the thesis's "
            "program gives test train 2's four cars (its listing's UO(20)-UO(29)): the "
            "vehicle entry state (0: in equilibrium at rest)",
            least=-math.inf,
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


#: The static quantities, in metres, not functions of the train's speed: the calibration
#: test's midspan displacement under 31.73 kips per rail (``calib``, Table 3.2), and at
#: crawl speed (1 mph) the rigid-body movement (Table 5.4) and the largest midspan
#: displacement, the net displacement plus the rigid-body movement (Tables 5.8 and 5.4,
#: added as Table 5.6 adds them).
CRAWL_QUANTITIES = ("calib", "rbm", "peak")
#: Every quantity that can be fitted: the DLF (Table 5.7A), the DDF (5.8A), the rigid-body
#: movement at speed (``trough``, Table 5.4: the least midspan displacement while the train
#: passes, in metres) and the static ones.
QUANTITIES = ("dlf", "ddf", "trough", *CRAWL_QUANTITIES)

#: The parameters the validation protocol fits by default.
PROTOCOL_PARAMETERS = ("bent_stiffness", "bent_play", "damping", "chord_ei", "fixity")
