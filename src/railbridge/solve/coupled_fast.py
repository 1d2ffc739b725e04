"""The fast solver of the coupled system: one factorization, wheels as a low-rank update.

The same equations and step rule as :mod:`railbridge.solve.coupled_loop`, ordered so that
nothing is factorized inside the time loop. Every wheel with a degree of freedom adds
``k_c g_i g_iᵀ`` to the stiffness (and ``c_c g_i g_iᵀ`` to the damping), with
``g_i = N_i - e_w`` (``N_i`` the rail's weights under it, zero off the structure), so the
effective matrix of a step is

    A = A₀ + G D Gᵀ,     D = diag((1-α_f)(k_c + γ/(βΔt) c_c)),

where ``A₀ = c_m M + c_c C₀ + c_k K₀`` is constant and *block diagonal* (the structure's and
each vehicle's), because the contact springs are the only coupling. The Sherman–Morrison–
Woodbury identity (Golub and Van Loan, *Matrix Computations*, 4th ed., 2013, Sec. 2.1.4)

    A⁻¹ b = A₀⁻¹ b - A₀⁻¹ G S⁻¹ Gᵀ A₀⁻¹ b,     S = D⁻¹ + Gᵀ A₀⁻¹ G,

needs per step two solves with the constant factor of the structure's block (``A₀⁻¹ b``, and
``A₀⁻¹ N c`` for the correction), the block of ``A₀⁻¹`` between the degrees of freedom a wheel
can touch (the rails, or the chords; computed once) combined with the step's weights into
``S``, and one small dense (Cholesky) solve of ``S``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg
import scipy.linalg.lapack
import scipy.sparse
import scipy.sparse.csgraph
import scipy.sparse.linalg
from numpy.typing import NDArray

from railbridge.assembly.coupled import CoupledSystem
from railbridge.errors import SimulationError
from railbridge.model.integration import GeneralizedAlpha
from railbridge.solve.coupled_kernel import (
    Band,
    Constants,
    Csr,
    Elements,
    Memory,
    State,
    advance,
    advance_nonlinear,
)
from railbridge.solve.coupled_loop import (
    CHUNK,
    AlphaStep,
    Histories,
    Progress,
    check_finite,
    initial_acceleration,
    wheel_load,
)
from railbridge.solve.coupled_nonlinear import (
    MAX_ITERATIONS,
    TOLERANCE,
    directions,
    element_forces,
    initial_memory,
    irregularity_of,
    static_loads,
)
from railbridge.solve.excitation import tabulate

Array = NDArray[np.float64]


class BandedCholesky:
    """``A⁻¹ b`` for a sparse symmetric positive definite ``A``, by LAPACK's banded Cholesky
    (``dpbtrf``/``dpbtrs``) in reverse Cuthill–McKee order (SciPy's ``csgraph``), which makes
    the beams, rails, decks and bents of a structure a narrow band. A band wider than a
    quarter of the matrix falls back to SuperLU."""

    def __init__(self, permutation: NDArray[np.int_], factor: Any, sparse: Any) -> None:
        self.permutation = permutation
        self.factor = factor
        self.sparse = sparse

    @classmethod
    def of(cls, matrix: Any) -> BandedCholesky:
        """Factorize ``matrix`` (sparse, symmetric positive definite)."""
        csr = scipy.sparse.csr_matrix(matrix)
        order = scipy.sparse.csgraph.reverse_cuthill_mckee(csr, symmetric_mode=True)
        permuted = csr[order][:, order].tocoo()
        width = int(np.max(np.abs(permuted.row - permuted.col))) if permuted.nnz else 0
        if width > csr.shape[0] // 4:
            return cls(order, None, scipy.sparse.linalg.splu(csr.tocsc()))
        band = np.zeros((width + 1, csr.shape[0]))
        lower = permuted.row >= permuted.col
        rows, cols = permuted.row[lower], permuted.col[lower]
        np.add.at(band, (rows - cols, cols), permuted.data[lower])
        return cls(order, scipy.linalg.cholesky_banded(band, lower=True), None)

    def solve(self, rhs: Array) -> Array:
        """``A⁻¹ rhs`` (``rhs`` a vector or a matrix of columns)."""
        if self.sparse is not None:
            return np.asarray(self.sparse.solve(rhs), dtype=np.float64)
        out = np.empty_like(rhs, dtype=np.float64)
        out[self.permutation] = scipy.linalg.cho_solve_banded(
            (self.factor, True), rhs[self.permutation], check_finite=False
        )
        return out


def integrate_fast(
    system: CoupledSystem,
    speed: float,
    time_step: float,
    steps: int,
    rule: GeneralizedAlpha,
    progress: Progress | None = None,
    initial: tuple[Array, Array] | None = None,
) -> Histories:
    """Integrate ``steps`` steps from rest (as :func:`~railbridge.solve.coupled_loop.integrate`)."""
    n = system.size
    s = system.structure_size
    dt = time_step
    alpha = AlphaStep(rule, dt)
    cm, cc, ck = alpha.coefficients
    wheels = system.wheels
    coupled = np.flatnonzero(wheels.dof >= 0)
    wheel_dof = wheels.dof[coupled]
    k_c = wheels.contact_stiffness[coupled]
    c_c = wheels.contact_damping[coupled]
    d_inverse = 1.0 / (ck * k_c + cc * c_c)

    # Constant parts without the contact springs (which the low-rank term carries).
    contact_k = scipy.sparse.coo_matrix((k_c, (wheel_dof, wheel_dof)), shape=(n, n))
    contact_c = scipy.sparse.coo_matrix((c_c, (wheel_dof, wheel_dof)), shape=(n, n))
    stiffness0 = (system.stiffness - contact_k).tocsr()
    damping0 = (system.damping - contact_c).tocsr()
    mass = system.mass.tocsr()
    base = (cm * mass + cc * damping0 + ck * stiffness0).tocsr()
    structure_factor = BandedCholesky.of(base[:s, :s])
    vehicle_inverse = scipy.linalg.inv(base[s:, s:].toarray())

    # The degrees of freedom a wheel can touch: the rails, or the chords without a track.
    touchable = np.unique(
        system.structure.rail_element_dofs[system.structure.rail_element_dofs >= 0]
        if system.structure.structure.track is not None
        else system.structure.element_dofs[system.structure.element_dofs >= 0]
    )
    position = np.full(s, -1)
    position[touchable] = np.arange(touchable.size)
    unit = np.zeros((s, touchable.size + 1))
    unit[touchable, np.arange(touchable.size)] = 1.0
    # A0⁻¹ between the touchable degrees of freedom only (the rows of the solve at them), and
    # a zero last row and column that padding entries of the weight tables (weight 0) point at
    touch = np.zeros((touchable.size + 1, touchable.size + 1))
    touch[:-1, :] = structure_factor.solve(unit)[touchable]
    position[position < 0] = touchable.size
    local_wheel = wheel_dof - s
    vehicle_columns = -vehicle_inverse[:, local_wheel]  # A_v⁻¹ (-e_w), (n_v, w)
    vehicle_block = -vehicle_columns[local_wheel, :]  # e_wᵀ A_v⁻¹ e_w, (w, w)

    def internal_force(u: Array, v: Array, index: NDArray[np.int_], weight: Array) -> Array:
        """``K u + C v`` with the step's contact terms (``K₀ + G k_c Gᵀ``, likewise ``C``)."""
        force = np.asarray(stiffness0 @ u + damping0 @ v, dtype=np.float64)
        g_u = np.sum(weight * u[index], axis=1) - u[wheel_dof]
        g_v = np.sum(weight * v[index], axis=1) - v[wheel_dof]
        contact = k_c * g_u + c_c * g_v
        np.add.at(force, index, weight * contact[:, None])
        np.add.at(force, wheel_dof, -contact)
        return force

    def csr(matrix: Any) -> Csr:
        m = scipy.sparse.csr_matrix(matrix)
        m.sort_indices()
        return Csr(
            np.ascontiguousarray(m.data, dtype=np.float64),
            np.ascontiguousarray(m.indices, dtype=np.int64),
            np.ascontiguousarray(m.indptr, dtype=np.int64),
        )

    if structure_factor.factor is None:  # no narrow band: the compiled loop needs one
        raise SimulationError(
            "the structure's matrix has no narrow band in any ordering; use solver='reference'"
        )
    limit = 0.1 * system.structure.structure.length
    band = structure_factor.factor  # LAPACK lower band: band[k, i] = L[i + k, i]
    rows = np.zeros_like(band.T)  # rows[i, k] = L[i, i - k]
    for k in range(band.shape[0]):
        rows[k:, k] = band[k, : band.shape[1] - k]
    columns = np.ascontiguousarray(band.T)

    def extent(table: Array) -> NDArray[np.int64]:
        """The last nonzero position of each row (0: the diagonal alone)."""
        nonzero = table != 0.0
        last = table.shape[1] - 1 - np.argmax(nonzero[:, ::-1], axis=1)
        return np.asarray(np.where(nonzero.any(axis=1), last, 0), dtype=np.int64)

    factor = Band(
        rows=rows,
        row_extent=extent(rows),
        columns=columns,
        column_extent=extent(columns),
        permutation=np.ascontiguousarray(structure_factor.permutation, dtype=np.int64),
    )
    constants = Constants(
        mass=csr(mass),
        stiffness=csr(stiffness0),
        damping=csr(damping0),
        band=factor,
        vehicle_inverse=np.ascontiguousarray(vehicle_inverse),
        vehicle_columns=np.ascontiguousarray(vehicle_columns),
        vehicle_block=np.ascontiguousarray(vehicle_block),
        touch=touch,
        position=position.astype(np.int64),
        coupled=coupled.astype(np.int64),
        wheel_dof=wheel_dof.astype(np.int64),
        contact_stiffness=np.ascontiguousarray(k_c),
        contact_damping=np.ascontiguousarray(c_c),
        inverse_d=np.ascontiguousarray(d_inverse),
        static_load=np.ascontiguousarray(wheels.static_load),
        rule=np.array([rule.alpha_m, rule.alpha_f, rule.beta, rule.gamma, dt, limit]),
    )

    # Every row is written (row 0 here, the others by the kernel): no need to zero ~0.2 GB
    # each of a long run's histories first.
    z = np.empty((steps + 1, n))
    zdot = np.empty((steps + 1, n))
    zddot = np.empty((steps + 1, n))
    start = tabulate(system, speed, dt, 0, 1)
    u, v = (np.zeros(n), np.zeros(n)) if initial is None else (initial[0].copy(), initial[1].copy())
    elements = memory = None
    if system.nonlinear:
        elements, memory, internal, load = _elements(
            system, s, vehicle_inverse, structure_factor, start, u, v
        )
        internal = internal + np.asarray(stiffness0 @ u + damping0 @ v, dtype=np.float64)
    else:
        load = wheel_load(system, start, 0)
        internal = internal_force(u, v, start.index[0][coupled], start.weight[0][coupled])
    a = initial_acceleration(mass, load - internal)
    z[0], zdot[0], zddot[0] = u, v, a
    state = State(u, v, a, internal, load, np.asarray(mass @ a, dtype=np.float64))
    done = 0
    iterations = 0
    while done < steps:
        count = min(CHUNK, steps - done)
        table = tabulate(system, speed, dt, done, count + 1)  # row 0: the step done last
        index = np.ascontiguousarray(table.index, dtype=np.int64)
        weight = np.ascontiguousarray(table.weight)
        if elements is not None and memory is not None:
            elevation = np.ascontiguousarray(np.stack([table.elevation, table.elevation_rate]))
            failed, used = advance_nonlinear(
                constants, elements, index, weight, elevation, state, memory,
                (z, zdot, zddot), done,
            )  # fmt: skip
            iterations += used
            if failed < 0:
                raise SimulationError(
                    f"the contact and friction forces did not converge at t = "
                    f"{-failed * dt:.6g} s; reduce the time step"
                )
        else:
            failed = advance(
                constants, index, weight, np.ascontiguousarray(table.irregular_load), state,
                (z, zdot, zddot), done,
            )  # fmt: skip
        if failed:
            check_finite(system, np.full(n, np.nan), failed * dt, limit)
        done += count
        if progress is not None:
            progress(done / steps)
    time = np.asarray(np.arange(steps + 1) * dt, dtype=np.float64)
    return Histories(time, z, zdot, zddot, iterations)


def _elements(
    system: CoupledSystem,
    s: int,
    vehicle_inverse: Array,
    structure_factor: BandedCholesky,
    start: Any,
    u: Array,
    v: Array,
) -> tuple[Elements, Memory, Array, Array]:
    """The kernel's element bundle, the elements' memory at the start
    (:func:`~railbridge.solve.coupled_nonlinear.initial_memory`) and their part ``G φ`` of
    the internal force, and the static loads at step 0."""
    wheels = system.wheels
    coupled = np.flatnonzero(wheels.dof >= 0)
    wedges = system.wedges
    seats = system.structure.seats
    m = system.element_count
    on_vehicles = coupled.size + wedges.count
    width = max(1, wedges.dofs.shape[1])
    dofs = np.zeros((m, width), dtype=np.int64)
    lever = np.zeros((m, width))
    dofs[: coupled.size, 0] = wheels.dof[coupled]
    lever[: coupled.size, 0] = 1.0
    dofs[coupled.size : on_vehicles, : wedges.dofs.shape[1]] = wedges.dofs
    lever[coupled.size : on_vehicles, : wedges.lever.shape[1]] = wedges.lever
    dofs[on_vehicles:, 0] = seats.dof
    lever[on_vehicles:, 0] = 1.0
    local = np.zeros((system.size - s, m))
    for k in range(on_vehicles):
        used = lever[k] != 0.0  # rows are padded with lever 0
        np.add.at(local[:, k], dofs[k][used] - s, lever[k][used])
    columns = vehicle_inverse @ local
    unit = np.zeros((s, seats.count))
    unit[seats.dof, np.arange(seats.count)] = 1.0
    seat_columns = structure_factor.solve(unit) if seats.count else unit
    g = directions(system, start.index[0], start.weight[0])
    r, rate = irregularity_of(system, start, 0)
    slip = initial_memory(system, g.T @ u)
    state = element_forces(system, g.T @ u - r, g.T @ v - rate, 0.0, slip)
    elements = Elements(
        laws=system.element_laws(),
        dofs=dofs,
        lever=lever,
        vehicle_block=np.ascontiguousarray(local.T @ columns),
        vehicle_columns=np.ascontiguousarray(columns),
        control=np.array([TOLERANCE, float(MAX_ITERATIONS)]),
        seat_columns=np.ascontiguousarray(seat_columns, dtype=np.float64),
        seat_block=np.ascontiguousarray(seat_columns[seats.dof], dtype=np.float64),
    )
    memory = Memory(np.ascontiguousarray(state.force), slip)
    internal = np.asarray(g @ state.force, dtype=np.float64)
    return elements, memory, internal, static_loads(system, start, 0)
