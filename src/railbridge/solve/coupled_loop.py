"""The time loop over a coupled structure–train system (the reference solver of v2).

Per step it adds the wheels' contact terms (from tabulated kinematics) to the constant
matrices, forms the generalized-α effective matrix, factorizes it sparse (SuperLU) and
solves. It records the state; contact forces, section forces and everything else are derived
from the histories afterwards (:mod:`railbridge.results.crossing`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse
import scipy.sparse.linalg
from numpy.typing import NDArray

from railbridge.assembly.coupled import CoupledSystem
from railbridge.assembly.structure import Sparse
from railbridge.errors import SimulationError
from railbridge.model.integration import GeneralizedAlpha
from railbridge.solve.excitation import Excitation, tabulate

Array = NDArray[np.float64]
Progress = Callable[[float], None]

#: Steps of kinematics tabulated at a time.
CHUNK = 512


@dataclass(frozen=True)
class Histories:
    """The state at every step: ``(steps + 1, dofs)`` each, and the times; ``iterations``:
    the Newton iterations a nonlinear system took over all steps (0 for a linear one)."""

    time: Array
    displacement: Array
    velocity: Array
    acceleration: Array
    iterations: int = 0


@dataclass(frozen=True)
class AlphaStep:
    """One generalized-α step of length ``Δt`` (:mod:`railbridge.model.integration`), in the
    form both solvers use: the effective matrix ``c_m M + c_c C + c_k K`` of ``z_{n+1}``, its
    right-hand side, and the update of velocity and acceleration."""

    rule: GeneralizedAlpha
    time_step: float

    @property
    def coefficients(self) -> tuple[float, float, float]:
        """``(c_m, c_c, c_k) = ((1-α_m)/(βΔt²), (1-α_f)γ/(βΔt), 1-α_f)``."""
        r, dt = self.rule, self.time_step
        return (
            (1.0 - r.alpha_m) / (r.beta * dt * dt),
            (1.0 - r.alpha_f) * r.gamma / (r.beta * dt),
            1.0 - r.alpha_f,
        )

    def rhs(
        self,
        mass: Callable[[Array], Array],
        damping: Callable[[Array], Array],
        state: tuple[Array, Array, Array],
        loads: tuple[Array, Array],
        internal: Array,
    ) -> Array:
        """The right-hand side for ``z_{n+1}``: ``mass``/``damping`` multiply by the step's
        ``M`` and ``C``; ``state`` is ``(z, ż, z̈)`` at ``n``, ``loads`` ``(f_n, f_{n+1})``,
        ``internal`` ``K_n z_n + C_n ż_n``."""
        r, dt = self.rule, self.time_step
        am, af, beta, gamma = r.alpha_m, r.alpha_f, r.beta, r.gamma
        u, v, a = state
        load, new_load = loads
        history = gamma / (beta * dt) * u - (1.0 - gamma / beta) * v
        history = history - dt * (1.0 - 0.5 * gamma / beta) * a
        inertia = (u + dt * v) / (beta * dt * dt) + (0.5 / beta - 1.0) * a
        return np.asarray(
            (1.0 - af) * new_load
            + af * load
            - af * internal
            - am * mass(a)
            + (1.0 - am) * mass(inertia)
            + (1.0 - af) * damping(history),
            dtype=np.float64,
        )

    def update(self, new: Array, state: tuple[Array, Array, Array]) -> tuple[Array, Array]:
        """``(ż_{n+1}, z̈_{n+1})`` from Newmark's relations, given ``z_{n+1}``."""
        r, dt = self.rule, self.time_step
        u, v, a = state
        a_new = (new - u - dt * v) / (r.beta * dt * dt) - (0.5 / r.beta - 1.0) * a
        return v + dt * ((1.0 - r.gamma) * a + r.gamma * a_new), a_new


def wheel_terms(
    system: CoupledSystem, index: NDArray[np.int_], weight: Array, coefficient: Array
) -> Sparse:
    """``Σ_i c_i [N_i N_iᵀ, -N_i e_wᵀ; -e_w N_iᵀ, 0]`` over the wheels with a degree of freedom.

    ``index``/``weight`` are one step's ``(wheels, p)`` tables; ``coefficient`` is ``k_c`` or
    ``c_c`` per wheel. The constant ``e_w e_wᵀ`` part is in the system's matrices already.
    """
    size = system.size
    chosen = (system.wheels.dof >= 0) & (coefficient > 0.0) & np.any(weight != 0.0, axis=1)
    if not np.any(chosen):
        return scipy.sparse.csr_matrix((size, size))
    idx = index[chosen]
    w = weight[chosen] * np.sqrt(coefficient[chosen])[:, None]
    wheel = system.wheels.dof[chosen]
    p = idx.shape[1]
    rows = [np.repeat(idx, p, axis=1).ravel(), idx.ravel(), np.repeat(wheel, p)]
    cols = [np.tile(idx, (1, p)).ravel(), np.repeat(wheel, p), idx.ravel()]
    scale = np.sqrt(coefficient[chosen])[:, None]
    values = [
        (w[:, :, None] * w[:, None, :]).ravel(),
        (-w * scale).ravel(),
        (-w * scale).ravel(),
    ]
    return scipy.sparse.coo_matrix(
        (np.concatenate(values), (np.concatenate(rows), np.concatenate(cols))), shape=(size, size)
    ).tocsr()


def wheel_load(
    system: CoupledSystem, excitation: Excitation, row: int, static: bool = False
) -> Array:
    """``Σ_i P_i N_i + q_i (e_w - N_i)``: the wheels' static loads on the structure and what
    the irregularity does through each contact (:class:`~railbridge.assembly.coupled.CoupledSystem`)
    at one tabulated step (``static``: with the irregularity's ``k_c r`` only, no ``c_c ṙ``).
    """
    index, weight = excitation.index[row], excitation.weight[row]
    wheels = system.wheels
    q = (excitation.irregular_static if static else excitation.irregular_load)[row]
    load = np.zeros(system.size)
    np.add.at(load, index, weight * (wheels.static_load - q)[:, None])
    has = wheels.dof >= 0
    np.add.at(load, wheels.dof[has], q[has])
    return load


def step_matrices(
    system: CoupledSystem, excitation: Excitation, row: int
) -> tuple[Sparse, Sparse, Array]:
    """``K``, ``C`` and ``f`` at one tabulated step."""
    index, weight = excitation.index[row], excitation.weight[row]
    wheels = system.wheels
    stiffness = system.stiffness + wheel_terms(system, index, weight, wheels.contact_stiffness)
    damping = system.damping
    if np.any(wheels.contact_damping > 0.0):
        damping = damping + wheel_terms(system, index, weight, wheels.contact_damping)
    return stiffness, damping, wheel_load(system, excitation, row)


def integrate(
    system: CoupledSystem,
    speed: float,
    time_step: float,
    steps: int,
    rule: GeneralizedAlpha,
    progress: Progress | None = None,
    initial: tuple[Array, Array] | None = None,
) -> Histories:
    """Integrate ``steps`` steps (module docstring).

    From rest in static equilibrium on rigid track, or from ``initial`` (displacement,
    velocity), e.g. :func:`static_start`; the initial acceleration is that of equilibrium.
    """
    n = system.size
    dt = time_step
    alpha = AlphaStep(rule, dt)
    cm, cc, ck = alpha.coefficients
    mass = system.mass
    z = np.zeros((steps + 1, n))
    zdot = np.zeros_like(z)
    zddot = np.zeros_like(z)

    excitation = tabulate(system, speed, dt, 0, min(CHUNK, steps + 1))
    stiffness, damping, load = step_matrices(system, excitation, 0)
    u, v = (np.zeros(n), np.zeros(n)) if initial is None else (initial[0].copy(), initial[1].copy())
    z[0], zdot[0] = u, v
    a = initial_acceleration(mass, load - stiffness @ u - damping @ v)
    zddot[0] = a
    internal = stiffness @ u + damping @ v
    limit = 0.1 * system.structure.structure.length
    report_every = max(1, steps // 50)
    for step in range(1, steps + 1):
        row = step - excitation.first
        if row >= excitation.time.size:
            excitation = tabulate(system, speed, dt, step, min(CHUNK, steps + 1 - step))
            row = 0
        stiffness, damping, new_load = step_matrices(system, excitation, row)
        effective = (cm * mass + cc * damping + ck * stiffness).tocsc()
        state = (u, v, a)
        rhs = alpha.rhs(mass.dot, damping.dot, state, (load, new_load), internal)
        u_new = scipy.sparse.linalg.splu(effective).solve(rhs)
        v, a_new = alpha.update(u_new, state)
        u, a, load = u_new, a_new, new_load
        internal = stiffness @ u + damping @ v
        check_finite(system, u, step * dt, limit)
        z[step], zdot[step], zddot[step] = u, v, a
        if progress is not None and step % report_every == 0:
            progress(step / steps)
    time = np.asarray(np.arange(steps + 1) * dt, dtype=np.float64)
    return Histories(time, z, zdot, zddot)


def static_start(system: CoupledSystem, speed: float, time_step: float) -> tuple[Array, Array]:
    """The static solution under the train at ``t = 0``, and its rate as the train moves.

    ``K(0) z₀ = f(0)`` with the wheels where they are at ``t = 0``; the velocity is the
    difference quotient of the static solutions at ``t = 0`` and ``t = Δt``, the quasi-static
    motion of a train that has been moving at ``speed`` on the track before, so that a
    start on a uniform approach excites (almost) nothing.
    """
    solutions = []
    table = tabulate(system, speed, time_step, 0, 2)
    for row in (0, 1):
        stiffness, _, _ = step_matrices(system, table, row)
        load = wheel_load(system, table, row, static=True)  # no contact damping in a static state
        solutions.append(scipy.sparse.linalg.spsolve(stiffness.tocsc(), load))
    z0 = np.asarray(solutions[0], dtype=np.float64)
    return z0, np.asarray((solutions[1] - solutions[0]) / time_step, dtype=np.float64)


def initial_acceleration(mass: Sparse, force: Array) -> Array:
    """``M a₀ = f₀ - K z₀ - C ż₀`` on the degrees of freedom that have mass (0 elsewhere)."""
    a = np.zeros(force.size)
    massive = np.flatnonzero(np.asarray(abs(mass).sum(axis=1)).ravel() > 0.0)
    if massive.size and np.any(force[massive]):
        block = mass[massive][:, massive].tocsc()
        a[massive] = scipy.sparse.linalg.spsolve(block, force[massive])
    return a


def check_finite(system: CoupledSystem, u: Array, time: float, limit: float) -> None:
    """Stop a run that diverged, naming the time and the degree of freedom, with a hint."""
    s = system.structure_size
    bad = ~np.isfinite(u)
    if not np.any(bad):
        bad = np.zeros_like(bad)
        bad[:s] = np.abs(u[:s]) > limit
    if np.any(bad):
        label = system.dofs.labels[int(np.flatnonzero(bad)[0])]
        raise SimulationError(
            f"the solution diverged at t = {time:.6g} s in {label} (a structure displacement "
            f"beyond a tenth of its length, or not finite); reduce the time step or add "
            f"numerical dissipation (a generalized-alpha spectral radius below 1)"
        )
