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

needs per step one solve with the constant factor of the structure's block, the columns of
``A₀⁻¹`` at the degrees of freedom a wheel can touch (the rails, or the chords; computed once)
combined with the step's weights, and one small dense solve of the wheels' ``S``.
"""

from __future__ import annotations

from functools import partial

import numpy as np
import scipy.linalg
import scipy.linalg.lapack
import scipy.sparse
import scipy.sparse.linalg
from numpy.typing import NDArray

from railbridge.assembly.coupled import CoupledSystem
from railbridge.model.integration import GeneralizedAlpha
from railbridge.solve.coupled_loop import (
    CHUNK,
    AlphaStep,
    Histories,
    Progress,
    check_finite,
    initial_acceleration,
)
from railbridge.solve.excitation import tabulate

Array = NDArray[np.float64]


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
    structure_factor = scipy.sparse.linalg.splu(base[:s, :s].tocsc())
    vehicle_inverse = scipy.linalg.inv(base[s:, s:].toarray())

    # Columns of A0⁻¹ at every structure DOF a wheel can touch (once).
    touchable = np.unique(
        system.structure.rail_element_dofs[system.structure.rail_element_dofs >= 0]
        if system.structure.structure.track is not None
        else system.structure.element_dofs[system.structure.element_dofs >= 0]
    )
    position = np.full(s, -1)
    position[touchable] = np.arange(touchable.size)
    unit = np.zeros((s, touchable.size + 1))
    unit[touchable, np.arange(touchable.size)] = 1.0
    # the last column stays zero: padding entries of the weight tables (weight 0) point at it
    columns = structure_factor.solve(unit)  # (s, touchable + 1)
    position[position < 0] = touchable.size
    local_wheel = wheel_dof - s
    vehicle_columns = -vehicle_inverse[:, local_wheel]  # A_v⁻¹ (-e_w), (n_v, w)
    vehicle_block = -vehicle_columns[local_wheel, :]  # e_wᵀ A_v⁻¹ e_w, (w, w)

    def solve(rhs: Array, index: NDArray[np.int_], weight: Array) -> Array:
        """``A⁻¹ rhs`` for the step whose wheels have ``index``/``weight`` (Woodbury)."""
        x = np.empty(n)
        x[:s] = structure_factor.solve(rhs[:s])
        x[s:] = vehicle_inverse @ rhs[s:]
        g_x = np.sum(weight * x[index], axis=1) - x[wheel_dof]  # Gᵀ A0⁻¹ rhs
        schur = np.diag(d_inverse) + vehicle_block  # S = D⁻¹ + Gᵀ A0⁻¹ G
        active = np.flatnonzero(np.any(weight != 0.0, axis=1))
        if active.size:
            w = weight[active]
            # structure rows of A0⁻¹ G for the wheels on the structure: (s, active)
            spread = np.einsum("swp,wp->sw", columns[:, position[index[active]]], w)
            schur[np.ix_(active, active)] += np.einsum("wp,wpv->wv", w, spread[index[active]])
        # S is symmetric positive definite (D > 0, A0 too): Cholesky, LAPACK dposv
        _, correction, info = scipy.linalg.lapack.dposv(schur, g_x, lower=1)
        if info != 0:
            correction = np.linalg.solve(schur, g_x)
        if active.size:
            x[:s] -= spread @ correction[active]
        x[s:] -= vehicle_columns @ correction
        return x

    def internal_force(u: Array, v: Array, index: NDArray[np.int_], weight: Array) -> Array:
        """``K u + C v`` with the step's contact terms (``K₀ + G k_c Gᵀ``, likewise ``C``)."""
        force = np.asarray(stiffness0 @ u + damping0 @ v, dtype=np.float64)
        g_u = np.sum(weight * u[index], axis=1) - u[wheel_dof]
        g_v = np.sum(weight * v[index], axis=1) - v[wheel_dof]
        contact = k_c * g_u + c_c * g_v
        np.add.at(force, index, weight * contact[:, None])
        np.add.at(force, wheel_dof, -contact)
        return force

    def damping_product(x: Array, index: NDArray[np.int_], weight: Array) -> Array:
        """``C x`` with the step's contact dashpots."""
        product = np.asarray(damping0 @ x, dtype=np.float64)
        if np.any(c_c):
            g_x = np.sum(weight * x[index], axis=1) - x[wheel_dof]
            np.add.at(product, index, weight * (c_c * g_x)[:, None])
            np.add.at(product, wheel_dof, -(c_c * g_x))
        return product

    z = np.zeros((steps + 1, n))
    zdot = np.zeros_like(z)
    zddot = np.zeros_like(z)
    excitation = tabulate(system, speed, dt, 0, min(CHUNK, steps + 1))

    def step_tables(row: int) -> tuple[NDArray[np.int_], Array, Array]:
        index = excitation.index[row]
        weight = excitation.weight[row]
        load = np.zeros(n)
        np.add.at(load, index, weight * wheels.static_load[:, None])
        return index[coupled], weight[coupled], load

    index, weight, load = step_tables(0)
    u, v = (np.zeros(n), np.zeros(n)) if initial is None else (initial[0].copy(), initial[1].copy())
    z[0], zdot[0] = u, v
    a = initial_acceleration(mass, load - internal_force(u, v, index, weight))
    zddot[0] = a
    internal = internal_force(u, v, index, weight)
    limit = 0.1 * system.structure.structure.length
    report_every = max(1, steps // 50)
    for step in range(1, steps + 1):
        row = step - excitation.first
        if row >= excitation.time.size:
            excitation = tabulate(system, speed, dt, step, min(CHUNK, steps + 1 - step))
            row = 0
        index, weight, new_load = step_tables(row)
        state = (u, v, a)
        rhs = alpha.rhs(
            mass.dot, partial(damping_product, index=index, weight=weight), state,
            (load, new_load), internal,
        )  # fmt: skip
        u_new = solve(rhs, index, weight)
        v, a_new = alpha.update(u_new, state)
        u, a, load = u_new, a_new, new_load
        internal = internal_force(u, v, index, weight)
        check_finite(system, u, step * dt, limit)
        z[step], zdot[step], zddot[step] = u, v, a
        if progress is not None and step % report_every == 0:
            progress(step / steps)
    time = np.asarray(np.arange(steps + 1) * dt, dtype=np.float64)
    return Histories(time, z, zdot, zddot)
