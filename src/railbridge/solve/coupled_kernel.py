"""The compiled step loop of the fast coupled solver (:mod:`railbridge.solve.coupled_fast`).

One kernel, :func:`advance`, integrates a block of steps. It takes a few typed bundles:

- :class:`Constants`, everything fixed for the run: sparse matrices in CSR form, the banded
  Cholesky factor of the structure's block, the vehicles' inverse, the block of ``A₀⁻¹``
  between the degrees of freedom a wheel can touch, the wheels' contact data and the step
  rule's parameters;
- the block's tabulated kinematics (``index``, ``weight``);
- the state, which it advances in place;
- the histories it writes.

The algebra is that of the module docstring of :mod:`railbridge.solve.coupled_fast`
(Woodbury's identity), step by step; the kernel computes nothing the Python set-up does not
describe.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit
from numpy.typing import NDArray

from railbridge.assembly.laws import ElementLaws, evaluate

Array = NDArray[np.float64]
IndexArray = NDArray[np.int64]


class Csr(NamedTuple):
    """A sparse matrix in compressed sparse row form (SciPy's ``data, indices, indptr``)."""

    data: Array
    indices: IndexArray
    indptr: IndexArray


class Band(NamedTuple):
    """A Cholesky factor ``L`` of a banded matrix in permuted order, stored for both sweeps:
    ``rows[i, k] = L[i, i - k]`` for ``k ≤ row_extent[i]`` (each row left of the diagonal, as
    far as it has entries: a factor's nonzeros stay within its matrix's envelope) and
    ``columns[i, k] = L[i + k, i]`` for ``k ≤ column_extent[i]``."""

    rows: Array
    row_extent: IndexArray
    columns: Array
    column_extent: IndexArray
    permutation: IndexArray


class Constants(NamedTuple):
    """What stays fixed during a run (see the module docstring).

    ``rule`` holds ``(α_m, α_f, β, γ, Δt, limit)``, ``limit`` the largest structure
    displacement accepted before the run is stopped as diverged.
    """

    mass: Csr
    stiffness: Csr
    damping: Csr
    band: Band
    vehicle_inverse: Array
    vehicle_columns: Array
    vehicle_block: Array
    touch: Array
    position: IndexArray
    coupled: IndexArray
    wheel_dof: IndexArray
    contact_stiffness: Array
    contact_damping: Array
    inverse_d: Array
    static_load: Array
    rule: Array


class State(NamedTuple):
    """The state at the last step done: ``z, ż, z̈``, ``K z + C ż``, ``f`` and ``M z̈``."""

    displacement: Array
    velocity: Array
    acceleration: Array
    internal: Array
    load: Array
    mass_acceleration: Array


@njit(cache=True)
def _matvec(matrix: Csr, x: Array, out: Array) -> None:  # pragma: no cover - compiled
    for i in range(out.size):
        total = 0.0
        for k in range(matrix.indptr[i], matrix.indptr[i + 1]):
            total += matrix.data[k] * x[matrix.indices[k]]
        out[i] = total


@njit(cache=True)
def _banded_solve(band: Band, rhs: Array, out: Array) -> None:  # pragma: no cover - compiled
    """``out = A⁻¹ rhs`` with ``A = L Lᵀ`` in permuted order (see :class:`Band`).

    Both sweeps are column-oriented (each solved unknown updates the ones it couples to, an
    independent multiply-add per entry) rather than row-oriented (a dot product per unknown,
    each waiting on the last): 33 against 47 µs for the trestle benchmark's 1,784 unknowns
    of half-bandwidth 24, the same numbers to round-off."""
    n = band.rows.shape[0]
    y = np.empty(n)
    for i in range(n):
        y[i] = rhs[band.permutation[i]]
    for j in range(n):  # L y = b: column j of L is columns[j]
        line = band.columns[j]
        value = y[j] / line[0]
        y[j] = value
        for k in range(1, band.column_extent[j] + 1):
            y[j + k] -= line[k] * value
    for i in range(n - 1, -1, -1):  # Lᵀ x = y: column i of Lᵀ is row i of L, rows[i]
        line = band.rows[i]
        value = y[i] / line[0]
        y[i] = value
        for k in range(1, band.row_extent[i] + 1):
            y[i - k] -= line[k] * value
    for i in range(n):
        out[band.permutation[i]] = y[i]


@njit(cache=True)
def _rail(x: Array, index: IndexArray, weight: Array, wheel: int) -> float:  # pragma: no cover
    """``N_iᵀ x``: the rail under one wheel."""
    total = 0.0
    for q in range(index.shape[1]):
        total += weight[wheel, q] * x[index[wheel, q]]
    return total


@njit(cache=True)
def _contact(
    c: Constants, x: Array, index: IndexArray, weight: Array, coefficient: Array, out: Array
) -> None:  # pragma: no cover - compiled
    """``out += Σ_j coefficient_j g_j g_jᵀ x`` over the coupled wheels (``g_j = N_j - e_w``)."""
    for j in range(c.coupled.size):
        if coefficient[j] == 0.0:
            continue
        wheel = c.coupled[j]
        force = coefficient[j] * (_rail(x, index, weight, wheel) - x[c.wheel_dof[j]])
        for q in range(index.shape[1]):
            out[index[wheel, q]] += weight[wheel, q] * force
        out[c.wheel_dof[j]] -= force


@njit(cache=True)
def _cholesky_solve(factor: Array, rhs: Array) -> Array:  # pragma: no cover - compiled
    """``(L Lᵀ)⁻¹ rhs`` for a lower-triangular ``L``."""
    n = rhs.size
    y = np.empty(n)
    for i in range(n):
        total = rhs[i]
        for k in range(i):
            total -= factor[i, k] * y[k]
        y[i] = total / factor[i, i]
    for i in range(n - 1, -1, -1):
        total = y[i]
        for k in range(i + 1, n):
            total -= factor[k, i] * y[k]
        y[i] = total / factor[i, i]
    return y


@njit(cache=True)
def _step_load(
    c: Constants, idx: IndexArray, w: Array, q_row: Array, new_load: Array
) -> None:  # pragma: no cover - compiled
    """``f_{n+1} = Σ_i (P_i - q_i) N_i + q_i e_w``: the wheels' static loads and what the
    irregularity does through each linear contact (``q_row`` zero under a nonlinear law)."""
    new_load[:] = 0.0
    for i in range(idx.shape[0]):
        for q in range(idx.shape[1]):
            new_load[idx[i, q]] += w[i, q] * (c.static_load[i] - q_row[i])
    for j in range(c.coupled.size):  # the irregularity pushes each wheel down into its dip
        new_load[c.wheel_dof[j]] += q_row[c.coupled[j]]


@njit(cache=True)
def _step_rhs(
    c: Constants,
    state: State,
    new_load: Array,
    contact_damping: bool,
    idx: IndexArray,
    w: Array,
    work: Array,
    product: Array,
    rhs: Array,
) -> None:  # pragma: no cover - compiled
    """The generalized-α right-hand side (:meth:`railbridge.solve.coupled_loop.AlphaStep.rhs`),
    with the linear contacts' damping when ``contact_damping``; leaves the damping's history
    vector in ``work``."""
    am, af, beta, gamma, dt = c.rule[0], c.rule[1], c.rule[2], c.rule[3], c.rule[4]
    u, v, a, internal, load = state.displacement, state.velocity, state.acceleration, \
        state.internal, state.load  # fmt: skip
    n = u.size
    for k in range(n):
        rhs[k] = (1.0 - af) * new_load[k] + af * load[k] - af * internal[k]
    for k in range(n):  # M (-α_m a + (1-α_m)((u + Δt v)/(βΔt²) + (1/2β - 1) a))
        inertia = (u[k] + dt * v[k]) / (beta * dt * dt) + (0.5 / beta - 1.0) * a[k]
        work[k] = (1.0 - am) * inertia - am * a[k]
    _matvec(c.mass, work, product)
    for k in range(n):
        rhs[k] += product[k]
        work[k] = gamma / (beta * dt) * u[k] - (1.0 - gamma / beta) * v[k]
        work[k] -= dt * (1.0 - 0.5 * gamma / beta) * a[k]
    _matvec(c.damping, work, product)
    if contact_damping:
        _contact(c, work, idx, w, c.contact_damping, product)
    for k in range(n):
        rhs[k] += (1.0 - af) * product[k]


@njit(cache=True)
def _base_solve(c: Constants, rhs: Array, solved: Array, x: Array) -> None:  # pragma: no cover
    """``x = A₀⁻¹ rhs``: the structure's banded factor and the vehicles' inverse."""
    s = c.band.rows.shape[0]
    _banded_solve(c.band, rhs[:s], solved)
    x[:s] = solved
    x[s:] = c.vehicle_inverse @ rhs[s:]


@njit(cache=True)
def _spread_solve(
    c: Constants, idx: IndexArray, w: Array, values: Array, spread: Array, solved: Array
) -> None:  # pragma: no cover - compiled
    """``solved = A_s⁻¹ Σ_i N_i values_i``: one value per coupled wheel spread over the rail
    under it, then the structure's banded solve."""
    spread[:] = 0.0
    for i in range(c.coupled.size):
        wheel = c.coupled[i]
        for p in range(idx.shape[1]):
            spread[idx[wheel, p]] += w[wheel, p] * values[i]
    _banded_solve(c.band, spread, solved)


class Coupling(NamedTuple):
    """Work arrays of :func:`_structure_coupling`, kept from step to step: the 4 x 4 blocks of
    ``touch`` between every two wheels' degrees of freedom (a wheel stays on one element for
    tens of steps, so a block is gathered again only when one of its two wheels has moved
    onto another element since)."""

    rows: IndexArray
    weights: Array
    active: IndexArray
    blocks: Array
    held: IndexArray
    changed: IndexArray
    filled: IndexArray


@njit(cache=True)
def _coupling(wheels: int, width: int) -> Coupling:  # pragma: no cover - compiled
    return Coupling(
        np.empty((wheels, width), dtype=np.int64),
        np.empty((wheels, width)),
        np.empty(wheels, dtype=np.int64),
        np.empty((wheels, wheels, width, width)),
        np.full((wheels, width), -1, dtype=np.int64),
        np.zeros(wheels, dtype=np.int64),  # the step a wheel's rows last changed
        np.full((wheels, wheels), -1, dtype=np.int64),  # the step a block was gathered
    )


@njit(cache=True)
def _structure_coupling(
    c: Constants, idx: IndexArray, w: Array, row: int, work: Coupling, out: Array
) -> None:  # pragma: no cover - compiled
    """``out[i, j] += N_iᵀ A₀⁻¹ N_j`` between the coupled wheels on the structure."""
    width = idx.shape[1]
    wheels = c.coupled.size
    rows, weights, active = work.rows, work.weights, work.active
    blocks, held, changed, filled = work.blocks, work.held, work.changed, work.filled
    on = 0
    for i in range(wheels):
        wheel = c.coupled[i]
        used = False
        for p in range(width):
            rows[i, p] = c.position[idx[wheel, p]]
            weights[i, p] = w[wheel, p]
            if w[wheel, p] != 0.0:
                used = True
            if rows[i, p] != held[i, p]:
                changed[i] = row
                held[i, p] = rows[i, p]
        if used:
            active[on] = i
            on += 1
    # N_iᵀ A0⁻¹ N_j between them; symmetric, so the upper triangle is mirrored
    for ii in range(on):
        i = active[ii]
        for jj in range(ii, on):
            j = active[jj]
            block = blocks[i, j]
            if filled[i, j] < changed[i] or filled[i, j] < changed[j]:
                filled[i, j] = row
                for p in range(width):
                    line = c.touch[rows[i, p]]
                    for q in range(width):
                        block[p, q] = line[rows[j, q]]
            total = 0.0
            for p in range(width):
                part = 0.0
                for q in range(width):
                    part += weights[j, q] * block[p, q]
                total += weights[i, p] * part
            out[i, j] += total
            if j != i:
                out[j, i] += total


@njit(cache=True)
def _finish_step(
    c: Constants,
    x: Array,
    state: State,
    new_load: Array,
    previous_load: Array,
    product: Array,
    histories: tuple[Array, Array, Array],
    step: int,
) -> bool:  # pragma: no cover - compiled
    """Newmark's relations (``AlphaStep.update``) for ``z_{n+1} = x``, the new internal force
    from the equilibrium just enforced, and the histories' row ``step``; False if the
    solution diverged (the state is then partly updated)."""
    am, af, beta, gamma, dt, limit = (
        c.rule[0], c.rule[1], c.rule[2], c.rule[3], c.rule[4], c.rule[5],
    )  # fmt: skip
    u, v, a, internal, load, mass_acceleration = state
    n = u.size
    s = c.band.rows.shape[0]
    for k in range(n):
        a_new = (x[k] - u[k] - dt * v[k]) / (beta * dt * dt) - (0.5 / beta - 1.0) * a[k]
        v[k] = v[k] + dt * ((1.0 - gamma) * a[k] + gamma * a_new)
        a[k] = a_new
        u[k] = x[k]
        previous_load[k] = load[k]
        load[k] = new_load[k]
    for k in range(n):
        if not np.isfinite(u[k]) or (k < s and abs(u[k]) > limit):
            return False
    # g_{n+1} = K z + C ż (contact and friction forces included) from the equilibrium just
    # enforced (module railbridge.model.integration): (1-α_m) M a_{n+1} + α_m M a_n
    # + (1-α_f) g_{n+1} + α_f g_n = (1-α_f) f_{n+1} + α_f f_n, with M a_n kept from before
    _matvec(c.mass, a, product)
    for k in range(n):
        internal[k] = (
            (1.0 - af) * load[k]
            + af * previous_load[k]
            - (1.0 - am) * product[k]
            - am * mass_acceleration[k]
            - af * internal[k]
        ) / (1.0 - af)
        mass_acceleration[k] = product[k]
    z, zdot, zddot = histories
    z[step] = u
    zdot[step] = v
    zddot[step] = a
    return True


@njit(cache=True)
def advance(
    c: Constants,
    index: IndexArray,
    weight: Array,
    irregular: Array,
    state: State,
    histories: tuple[Array, Array, Array],
    first: int,
) -> int:  # pragma: no cover - compiled
    """Advance ``state`` over the tabulated steps ``first + 1 ...`` (rows 0 ... of ``index``,
    ``weight`` and ``irregular``, the irregularity's ``q_i = k_c r_i + c_c ṙ_i``; row 0 is the
    step done last), writing rows ``first + 1 ...`` of ``histories``.
    Returns 0, or the number of the step whose solution diverged (the state is then that
    of the step before)."""
    u = state.displacement
    n = u.size
    s = c.band.rows.shape[0]
    wheels = c.coupled.size
    previous_load = np.empty(n)
    new_load = np.empty(n)
    work = np.empty(n)
    product = np.empty(n)
    rhs = np.empty(n)
    x = np.empty(n)
    spread = np.empty(s)
    solved = np.empty(s)
    g = np.empty(wheels)
    schur = np.empty((wheels, wheels))
    coupling = _coupling(wheels, index.shape[2])
    has_damping = False
    for j in range(wheels):
        if c.contact_damping[j] != 0.0:
            has_damping = True
    for row in range(1, index.shape[0]):
        idx = index[row]
        w = weight[row]
        _step_load(c, idx, w, irregular[row], new_load)
        _step_rhs(c, state, new_load, has_damping, idx, w, work, product, rhs)
        _base_solve(c, rhs, solved, x)
        # S = D⁻¹ + Gᵀ A0⁻¹ G and Gᵀ A0⁻¹ rhs
        for i in range(wheels):
            wheel = c.coupled[i]
            g[i] = _rail(x, idx, w, wheel) - x[c.wheel_dof[i]]
            for j in range(wheels):
                schur[i, j] = c.vehicle_block[i, j]
            schur[i, i] += c.inverse_d[i]
        _structure_coupling(c, idx, w, row, coupling, schur)
        # S is symmetric positive definite: Cholesky, then two triangular solves
        factor = np.asarray(np.linalg.cholesky(schur), dtype=np.float64)
        correction = _cholesky_solve(factor, g)
        _spread_solve(c, idx, w, correction, spread, solved)
        for k in range(s):
            x[k] -= solved[k]
        x[s:] -= c.vehicle_columns @ correction
        if not _finish_step(c, x, state, new_load, previous_load, product, histories, first + row):
            return first + row
    return 0


#: A Newton iteration that does not cut the residual by this factor gets a new factor.
CONTRACTION = 0.25
#: A correction from a fresh factor that does not reduce the residual is halved until it
#: does, down to this fraction of it (then it is taken as it stands).
BACKTRACK = 1.0 / 64.0


class Elements(NamedTuple):
    """The force elements of a nonlinear system (:mod:`railbridge.solve.coupled_nonlinear`):
    the coupled wheels, then the wedges, then the supports' play (the last ``seats``).

    ``dofs``/``lever`` give each element's fixed part ``Σ lever z[dofs]`` (a wheel: its own
    degree of freedom with lever 1, the structure part ``-N_iᵀ u`` coming from the step's
    tables; a wedge: its lever between body and side frame; a support's play: its degree of
    freedom in the structure, lever 1); ``vehicle_block = G_vᵀ A_v⁻¹ G_v`` and
    ``vehicle_columns = A_v⁻¹ G_v`` over the vehicles' parts; ``seat_columns = A_s⁻¹ E``
    (``(structure dofs, seats)``, ``E`` the supports' unit columns) and ``seat_block =
    Eᵀ A_s⁻¹ E``; ``control = (tolerance, most iterations)``."""

    laws: ElementLaws
    dofs: IndexArray
    lever: Array
    vehicle_block: Array
    vehicle_columns: Array
    control: Array
    seat_columns: Array
    seat_block: Array


class Memory(NamedTuple):
    """What the elements carry from step to step: their forces ``φ`` and their memory (the
    wedges' slips, then the play each support has taken up)."""

    force: Array
    slip: Array


@njit(cache=True)
def _project(
    c: Constants, e: Elements, x: Array, idx: IndexArray, w: Array, out: Array
) -> None:  # pragma: no cover - compiled
    """``out = Gᵀ x``: each element's vehicle part, less the rail under each wheel."""
    for k in range(out.size):
        total = 0.0
        for p in range(e.dofs.shape[1]):
            total += e.lever[k, p] * x[e.dofs[k, p]]
        out[k] = total
    for i in range(c.coupled.size):
        out[i] -= _rail(x, idx, w, c.coupled[i])


@njit(cache=True)
def advance_nonlinear(
    c: Constants,
    e: Elements,
    index: IndexArray,
    weight: Array,
    elevation: Array,
    state: State,
    memory: Memory,
    histories: tuple[Array, Array, Array],
    first: int,
) -> tuple[int, int]:  # pragma: no cover - compiled
    """As :func:`advance` for a system with nonlinear force elements, ``elevation`` holding
    ``(r, ṙ)`` of every wheel (``(2, steps, wheels)``).

    Each step: ``x₀ = A₀⁻¹ b``; the elements' strokes ``y = Gᵀ z`` then solve the small
    system ``y = Gᵀ x₀ - (1-α_f) H φ(y)``, ``H = Gᵀ A₀⁻¹ G``, by Newton's method (its
    Jacobian ``I + H D`` in the symmetric form ``I + D^{1/2} H D^{1/2}``, factorized when
    a tangent in ``D`` changes by more than a quarter or from or to 0, or an iteration cuts
    the residual by less than :data:`CONTRACTION`, and reused otherwise within the step).
    A correction from a fresh factor that does not reduce the residual's 2-norm is halved
    until it does (down to :data:`BACKTRACK` of it, which is then taken as it stands). The
    wedges' laws are piecewise linear, so the plain iteration can cycle between two sets of
    stuck and sliding wedges at steps of 13 ms and more (the screening's steps at low
    speed, :mod:`railbridge.assess.screen`); then
    ``z = x₀ - A₀⁻¹ G (1-α_f) φ``. Returns
    ``(0, iterations)``, ``(step, ·)`` for a step that diverged, or ``(-step, ·)`` for one
    whose iteration did not converge."""
    af, beta, gamma, dt = c.rule[1], c.rule[2], c.rule[3], c.rule[4]
    c1 = gamma / (beta * dt)
    tolerance = e.control[0]
    most = int(e.control[1])
    u, v, a = state.displacement, state.velocity, state.acceleration
    n = u.size
    s = c.band.rows.shape[0]
    wheels = c.coupled.size
    m = e.dofs.shape[0]
    seats = e.seat_block.shape[0]
    first_seat = m - seats
    previous_load = np.empty(n)
    new_load = np.empty(n)
    work = np.empty(n)
    product = np.empty(n)
    rhs = np.empty(n)
    x = np.empty(n)
    history = np.empty(n)
    spread = np.empty(s)
    solved = np.empty(s)
    zero = np.zeros(index.shape[1])
    h = np.empty((m, m))
    b = np.empty(m)
    hb = np.empty(m)
    y = np.empty(m)
    stroke = np.empty(m)
    rate = np.empty(m)
    force = np.empty(m)
    tangent = np.empty(m)
    factored = np.full(m, -1.0)
    root = np.empty(m)
    residual = np.empty(m)
    new_slip = np.empty(memory.slip.size)
    lam = np.empty(m)
    base = np.empty(m)
    correction = np.empty(m)
    jacobian = np.empty((m, m))
    factor = np.eye(m)
    coupling = _coupling(wheels, index.shape[2])
    iterations = 0
    for row in range(1, index.shape[0]):
        idx = index[row]
        w = weight[row]
        _step_load(c, idx, w, zero, new_load)
        _step_rhs(c, state, new_load, False, idx, w, work, product, rhs)
        _base_solve(c, rhs, solved, x)
        _project(c, e, x, idx, w, b)
        for k in range(n):
            history[k] = c1 * u[k] + (gamma / beta - 1.0) * v[k]
            history[k] += dt * (0.5 * gamma / beta - 1.0) * a[k]
        _project(c, e, history, idx, w, hb)
        for i in range(m):
            for j in range(m):
                h[i, j] = e.vehicle_block[i, j]
        _structure_coupling(c, idx, w, row, coupling, h)
        _seat_coupling(c, e, idx, w, first_seat, h)
        # predictor: the elements' forces of the step before
        for i in range(m):
            total = 0.0
            for j in range(m):
                total += h[i, j] * memory.force[j]
            y[i] = b[i] - (1.0 - af) * total
        converged = False
        previous = np.inf  # the residual's ∞-norm at the last accepted iterate
        previous_norm = np.inf  # and its squared 2-norm
        have_factor = False  # H has changed: a new factor for the step's first correction
        fresh = False  # the last correction came from a factor of its own iterate
        scale = 1.0  # the fraction of the last correction taken
        for _ in range(most):
            iterations += 1
            for i in range(m):
                stroke[i] = y[i]
                rate[i] = c1 * y[i] - hb[i]
            for i in range(wheels):
                stroke[i] -= elevation[0, row, c.coupled[i]]
                rate[i] -= elevation[1, row, c.coupled[i]]
            evaluate(e.laws, stroke, rate, c1, memory.slip, force, tangent, new_slip)
            size = 0.0
            worst = 0.0
            norm = 0.0
            for i in range(m):
                total = 0.0
                for j in range(m):
                    total += h[i, j] * force[j]
                residual[i] = y[i] - b[i] + (1.0 - af) * total
                worst = max(worst, abs(residual[i]))
                norm += residual[i] * residual[i]
                size = max(size, abs(y[i]))
            if worst <= tolerance * max(1.0, size):
                converged = True
                break
            if fresh and scale > BACKTRACK and not norm < previous_norm:
                # a correction of the accepted iterate's own tangent did not reduce the
                # residual (or made it not finite): half of it (Newton's iteration on the
                # piecewise-linear slider can otherwise cycle between stick and slip). A
                # reused factor's correction is followed by a new factor instead (below).
                scale *= 0.5
                for i in range(m):
                    y[i] = base[i] + scale * correction[i]
                continue
            # a new factor for the step's first correction (H has changed), and again when a
            # wheel has left or met the rail or a wedge stuck or slid since (a tangent became
            # or stopped being 0), a tangent changed by more than a quarter, or the last
            # iteration did not cut the residual by CONTRACTION
            refactor = not have_factor or worst > CONTRACTION * previous
            previous = worst
            previous_norm = norm
            for i in range(m):
                d = (1.0 - af) * max(tangent[i], 0.0)
                if (d == 0.0) != (factored[i] == 0.0) or abs(d - factored[i]) > 0.25 * d:
                    refactor = True
            if refactor:
                have_factor = True
                for i in range(m):
                    factored[i] = (1.0 - af) * max(tangent[i], 0.0)
                    root[i] = np.sqrt(factored[i])
                for i in range(m):
                    for j in range(m):
                        jacobian[i, j] = root[i] * h[i, j] * root[j]
                    jacobian[i, i] += 1.0
                factor = np.asarray(np.linalg.cholesky(jacobian), dtype=np.float64)
            fresh = refactor
            for i in range(m):
                lam[i] = -root[i] * residual[i]
            weights = _cholesky_solve(factor, lam)
            for i in range(m):
                weights[i] *= root[i]
            scale = 1.0
            for i in range(m):
                total = 0.0
                for j in range(m):
                    total += h[i, j] * weights[j]
                base[i] = y[i]
                correction[i] = -residual[i] - total
                y[i] += correction[i]
        if not converged:
            return -(first + row), iterations
        for i in range(m):
            lam[i] = (1.0 - af) * force[i]
            memory.force[i] = force[i]
        for i in range(new_slip.size):
            memory.slip[i] = new_slip[i]
        # z = x₀ - A₀⁻¹ G λ: +N_i λ_i on the structure, -A_v⁻¹ G_v λ on the vehicles
        _spread_solve(c, idx, w, lam, spread, solved)
        for k in range(s):
            x[k] += solved[k]
        for q in range(seats):  # -A_s⁻¹ E λ on the structure for the supports' play
            value = lam[first_seat + q]
            if value != 0.0:
                for k in range(s):
                    x[k] -= e.seat_columns[k, q] * value
        x[s:] -= e.vehicle_columns @ lam
        if not _finish_step(c, x, state, new_load, previous_load, product, histories, first + row):
            return first + row, iterations
    return 0, iterations


@njit(cache=True)
def _seat_coupling(
    c: Constants, e: Elements, idx: IndexArray, w: Array, first_seat: int, out: Array
) -> None:  # pragma: no cover - compiled
    """``out += Gᵀ A₀⁻¹ G`` between the supports' play and every element: ``Eᵀ A_s⁻¹ E``
    among them, and ``-N_iᵀ A_s⁻¹ E`` with each coupled wheel (the wedges act on the
    vehicles alone)."""
    seats = e.seat_block.shape[0]
    for a in range(seats):
        for b in range(seats):
            out[first_seat + a, first_seat + b] += e.seat_block[a, b]
        for i in range(c.coupled.size):
            wheel = c.coupled[i]
            total = 0.0
            for p in range(idx.shape[1]):
                total += w[wheel, p] * e.seat_columns[idx[wheel, p], a]
            out[i, first_seat + a] -= total
            out[first_seat + a, i] -= total
