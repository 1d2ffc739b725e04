"""The ``dytmopn-1990`` fidelity level: the original program's numbers, quirks included.

Each quirk below was read from the FORTRAN listing of DYTMOPN in the thesis's Appendix
(listing line numbers in brackets); ``docs/errata.md`` gives its effect on the thesis tables.

(a) Coupling fall-through [620-866]. In the blocks that add the span-vehicle coupling of a
    wheel to the stiffness matrix, each vehicle's block ends with ``IF(LCAR.EQ.r) GO TO``
    rather than a jump past the later vehicles, so a wheel of vehicle ``r`` also adds coupling
    terms for every vehicle behind it, with those vehicles' stiffness and lever arms. The block
    of the chord-2 right-hand node (``J4``, [823-830]) ends vehicle 1's part with ``GO TO 1480``
    instead, so there the locomotive's wheels couple only to the locomotive.
(b) Damping layout [372, 435, 1581]. ``DAMP`` is dimensioned ``(30,30)`` in DYNAL but read as
    ``XC(NN,NN)`` in INTGR1; for fewer than four vehicles (``NN < 30``) the chord damping lands
    in the wrong places, including off-diagonal and span-vehicle positions.
(c) Wheel-rail loads [CONFOR, 1909-2019]. Loads are evaluated only for the segment left of
    midspan (``FF(5)``, ``FF(14)`` for ten segments), for the last wheel listed in it; they use
    the nodes one to the right of the segment's own, a pitch lever of ``ℓ_t`` instead of
    ``ℓ_t ± ℓ_w``, the opposite sign of pitch and roll to the stiffness matrix, and for
    ``FF(14)`` no body term at all with the chord weights mirrored.
(d) Initial pitch [389-395]. Every car starts with a pitch ``UO(20), UO(23), UO(26), UO(29)``.
(e) Step limit [100, 182]. ``NINC`` is read with format ``I4``: at most 9,999 steps.
(f) Houbolt start [1683-1685]: see :class:`~railbridge.solve.integrators.Houbolt`.
(g) Output every second step [477, 935]: displacements and accelerations were printed, and the
    tables read, at every second step (``NKN = 2``); wheel loads at every step.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from railbridge.assembly.system import Contact, StepMatrices, System
from railbridge.errors import InputError
from railbridge.model.scenario import Scenario
from railbridge.solve import derived
from railbridge.solve.excitation import SpanKinematics
from railbridge.solve.formulation import PhysicalFormulation
from railbridge.solve.integrators import Houbolt, NewmarkBeta, State, StepRule, WilsonTheta

Array = NDArray[np.float64]

#: ``UO(20), UO(23), UO(26), UO(29)`` [389-395], the listing's initial pitch of cars 1-4 (rad),
#: in the listing's sign convention (the opposite of railbridge's front-down positive pitch).
LISTING_INITIAL_PITCH = (+0.0008110, -0.0024373, -0.0006963, +0.0006444)
#: Format I4 of ``NINC`` on card 6.
MAX_STEPS = 9999
#: ``DIMENSION DAMP(30,30)`` in DYNAL.
DAMP_LEADING_DIMENSION = 30
#: ``NKN = 2``: displacements and accelerations were printed every second step.
PRINT_INTERVAL = 2
WHEELS_PER_VEHICLE = 8
SEGMENTS = 10

#: Names of the quirks above, each of which can be switched off to measure its effect.
QUIRKS = frozenset(
    {
        "coupling-fall-through",  # (a)
        "damping-layout",  # (b)
        "confor-loads",  # (c)
        "initial-pitch",  # (d)
        "step-limit",  # (e)
        "houbolt-start",  # (f)
        "print-interval",  # (g)
    }
)


def check_supported(scenario: Scenario) -> None:
    """Refuse what the listing cannot run: it has ten segments and up to four 4-axle cars."""
    if scenario.span.segments != SEGMENTS:
        raise InputError(
            "span.segments",
            scenario.span.segments,
            "10 in the dytmopn-1990 fidelity (the listing's DIMENSION DELTA(9,9)); "
            "use fidelity 'physical' for other meshes",
        )
    vehicles = scenario.train.rigid_cars
    if len(vehicles) > 4:
        raise InputError(
            "train.vehicles",
            len(vehicles),
            "at most 4 vehicles in the dytmopn-1990 fidelity; use fidelity 'physical'",
        )
    for index, vehicle in enumerate(vehicles):
        if vehicle.axle_count != 4 or vehicle.truck_half_spacing <= 0.0:
            raise InputError(
                f"train.vehicles[{index}]",
                vehicle.name,
                "a four-axle vehicle built from truck geometry in the dytmopn-1990 fidelity",
            )


def scrambled_damping(system: System, damping: Array) -> Array:
    """The damping matrix INTGR1 actually used: ``DAMP(30,30)`` read as ``XC(NN,NN)``.

    ``damping`` is the intended matrix: chord damping ``2ξω₁m`` on the span diagonal and the
    vehicles' ``DB`` terms on theirs. STIFF zeroes ``DB(NN,NN)`` (the same storage) and writes
    the vehicle terms with leading dimension ``NN`` [1258-1287]; DYNAL then writes the chord
    block with leading dimension 30 [433-435]; INTGR1 reads the first ``NN²`` words with
    leading dimension ``NN``.
    """
    nn = system.dofs
    m = system.span_dofs
    lead = DAMP_LEADING_DIMENSION
    memory = np.zeros(max(lead * lead, nn * nn))
    for k in range(m, nn):  # STIFF: DB(k,k) with leading dimension NN
        memory[k + k * nn] = damping[k, k]
    for j in range(m):  # DYNAL loop 320: DAMP(I,J), I,J <= M, leading dimension 30
        memory[np.arange(m) + j * lead] = damping[:m, j]
    return memory[: nn * nn].reshape((nn, nn), order="F").copy()


@dataclass
class Dytmopn1990Formulation(PhysicalFormulation):
    """The original program DYTMOPN, as listed (see the module docstring for each quirk).

    ``quirks`` names the quirks to reproduce (all by default); one left out behaves as in the
    physical model, which is how ``docs/errata.md`` measures the effect of each.
    """

    quirks: frozenset[str] = field(default=QUIRKS)

    def __post_init__(self) -> None:
        unknown = set(self.quirks) - QUIRKS
        if unknown:
            raise InputError("quirks", sorted(unknown), f"names from {sorted(QUIRKS)}")
        check_supported(self.scenario)
        self.report_stride = PRINT_INTERVAL if "print-interval" in self.quirks else 1
        self._damping = (
            scrambled_damping(self.system, self.system.damping)
            if "damping-layout" in self.quirks
            else self.system.damping
        )
        wheels = self.system.wheels
        self._pattern = np.arange(wheels.count) % WHEELS_PER_VEHICLE
        # Lever of pattern position p (FAC1, FAC2, FAC3 of card 8) in each vehicle's geometry.
        self._levers_by_vehicle = wheels.lever.reshape(-1, WHEELS_PER_VEHICLE, 3)

    def step_count(self) -> int:
        """Steps until ``VEL·T/XL > VL/XL + 1.5`` [453-461, 511], at most 9,999 (quirk e)."""
        scenario = self.scenario
        limit = scenario.train.length + 1.5 * scenario.span.length
        steps = max(int(np.floor(limit / (scenario.speed * scenario.time_step) + 1e-9)), 1)
        return min(steps, MAX_STEPS) if "step-limit" in self.quirks else steps

    def damping(self, matrices: StepMatrices) -> Array:
        """The constant, scrambled damping matrix (quirk b); the program had no wheel dampers
        in the coupled matrices."""
        return self._damping

    def coupling(self, where: Contact) -> Array | None:
        """Span-vehicle stiffness coupling with the fall-through of quirk (a)."""
        if "coupling-fall-through" not in self.quirks:
            return None
        system = self.system
        wheels = system.wheels
        vehicles = system.vehicle_count
        on = where.wheels
        nodes, weights = where.nodes, where.weights
        block = np.zeros((system.span_dofs, 3 * vehicles))
        for column, wheel in enumerate(on):
            owner = int(wheels.vehicle[wheel])
            pattern = int(self._pattern[wheel])
            for corner in range(4):
                weight = weights[column, corner]
                if weight == 0.0:
                    continue
                for target in range(owner, vehicles):
                    vehicle = self.scenario.train.rigid_cars[target]
                    lever = self._levers_by_vehicle[target, pattern]
                    block[nodes[column, corner], 3 * target : 3 * target + 3] -= (
                        vehicle.wheel_stiffness * weight * lever
                    )
        return block

    def initial_state(self) -> State:
        """The scenario's initial state plus the listing's initial pitch of each car (quirk d);
        accelerations start at zero (``AAO = FR/XMASS`` with ``FR = 0`` [409-415])."""
        state = super().initial_state()
        s = self.system.span_dofs
        if "initial-pitch" not in self.quirks:
            return state
        for index in range(self.system.vehicle_count):
            state.displacement[s + 3 * index + 1] -= LISTING_INITIAL_PITCH[index]
        return state

    def initial_acceleration(self, state: State, matrices: StepMatrices) -> Array:
        """Zero, as the listing sets it."""
        return np.zeros(self.system.dofs)

    def integrator(self) -> StepRule:
        """INTGR1 (Newmark, β = 1/4, γ = 1/2 unless the scenario says otherwise), INTGR2
        (Houbolt with the listing's start), or a standard Wilson-θ: INTGR3 is too damaged in
        the OCR, and indexes its effective load with the wrong subscript, to be emulated."""
        spec = self.scenario.integrator
        dt = self.scenario.time_step
        if spec.method == "newmark":
            return NewmarkBeta(dt, spec.beta, spec.gamma)
        if spec.method == "houbolt":
            if "houbolt-start" in self.quirks:
                return Houbolt(dt, starting="dytmopn-1990")
            return Houbolt(dt, starting="taylor")
        return WilsonTheta(dt, spec.theta)

    def midspan_loads(
        self, kinematics: SpanKinematics, z: Array, zdd: Array, loads: Array, near: Array
    ) -> None:
        """``FF(I)`` and ``FF(N+I)`` of CONFOR for the segment left of midspan (quirk c) at
        the tabulated steps, from the histories, into ``near``
        (:func:`railbridge.solve.derived.confor_loads`)."""
        if "confor-loads" not in self.quirks:
            super().midspan_loads(kinematics, z, zdd, loads, near)
            return
        derived.confor_loads(self.geometry, self.wheel_data, kinematics, z, zdd, near)
