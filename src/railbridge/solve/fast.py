"""The fast solver: the same equations and step rules as the reference loop, compiled.

The reference loop (:func:`railbridge.solve.simulate.run_formulation` with
``solver="reference"``) re-forms the full matrices and solves them densely at every step, as
the original program did. This module gives the same numbers at a small fraction of the cost:

* **physical fidelity**: each chord is written with its node rotations as extra, massless
  degrees of freedom. Cubic beam elements are exact for a beam loaded at its nodes, so
  condensing the rotations out gives exactly the stiffness of Eq. 4.5 by inversion, and every
  step solves the same equations; but the span matrix is now banded (half-bandwidth 6 with
  the two chords interleaved node by node), and each wheel adds a 4×4 term inside the band.
  Vehicles enter as an arrow border: a vehicle with wheels on the span is eliminated by a
  Schur complement of at most a few times three unknowns; a vehicle off the span is a 3×3
  system of its own. The work per step is proportional to the segments and to the vehicles.
* **dytmopn-1990 fidelity**: the original program's system is small (at most 30 unknowns)
  and its damping matrix is not symmetric (quirk b), so it is solved densely, but compiled,
  with its coupling fall-through and its CONFOR wheel loads.

The time loop runs in chunks so that progress can be reported between them.
"""

from __future__ import annotations

import dataclasses
import importlib
import math
import sys
from collections.abc import Callable, Sequence
from functools import lru_cache
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from railbridge.assembly.span import node_mass
from railbridge.errors import SimulationError
from railbridge.results.response import Response
from railbridge.solve.integrators import Houbolt

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
Progress = Callable[[float], None]

NEWMARK, HOUBOLT, WILSON = 0, 1, 2
HALF_BANDWIDTH = 6


# --------------------------------------------------------------------------------------------
# Banded Cholesky (lower storage: band[i - j, j] = A[i, j] for 0 <= i - j <= bandwidth)


@njit(cache=True, error_model="numpy")
def _band_cholesky(band: Array, inverse_diagonal: Array) -> None:  # pragma: no cover - compiled
    """Factor ``band`` in place as ``L Lᵀ``; keep ``1 / L_jj`` for the solves."""
    width = band.shape[0] - 1
    size = band.shape[1]
    for j in range(size):
        total = band[0, j]
        for k in range(max(0, j - width), j):
            total -= band[j - k, k] * band[j - k, k]
        pivot = math.sqrt(total)
        band[0, j] = pivot
        reciprocal = 1.0 / pivot
        inverse_diagonal[j] = reciprocal
        for i in range(j + 1, min(size, j + width + 1)):
            total = band[i - j, j]
            for k in range(max(0, i - width), j):
                total -= band[i - k, k] * band[j - k, k]
            band[i - j, j] = total * reciprocal


@njit(cache=True, error_model="numpy")
def _band_forward(
    band: Array, inverse_diagonal: Array, rhs: Array, first: int
) -> None:  # pragma: no cover - compiled
    """``rhs <- L⁻¹ rhs`` for a right-hand side that is zero before index ``first``."""
    width = band.shape[0] - 1
    size = band.shape[1]
    for i in range(first, size):
        total = rhs[i]
        for k in range(max(first, i - width), i):
            total -= band[i - k, k] * rhs[k]
        rhs[i] = total * inverse_diagonal[i]


@njit(cache=True, error_model="numpy")
def _band_backward(band: Array, inverse_diagonal: Array, rhs: Array) -> None:  # pragma: no cover
    """``rhs <- L⁻ᵀ rhs``."""
    width = band.shape[0] - 1
    size = band.shape[1]
    for i in range(size - 1, -1, -1):
        total = rhs[i]
        for k in range(i + 1, min(size, i + width + 1)):
            total -= band[k - i, i] * rhs[k]
        rhs[i] = total * inverse_diagonal[i]


@njit(cache=True, error_model="numpy")
def _small_solve(matrix: Array, rhs: Array, size: int) -> None:  # pragma: no cover - compiled
    """Solve the leading ``size`` × ``size`` system in place (Gauss, partial pivoting)."""
    for col in range(size):
        pivot = col
        for row in range(col + 1, size):
            if abs(matrix[row, col]) > abs(matrix[pivot, col]):
                pivot = row
        if pivot != col:
            for k in range(size):
                matrix[col, k], matrix[pivot, k] = matrix[pivot, k], matrix[col, k]
            rhs[col], rhs[pivot] = rhs[pivot], rhs[col]
        for row in range(col + 1, size):
            factor = matrix[row, col] / matrix[col, col]
            if factor != 0.0:
                for k in range(col, size):
                    matrix[row, k] -= factor * matrix[col, k]
                rhs[row] -= factor * rhs[col]
    for row in range(size - 1, -1, -1):
        total = rhs[row]
        for k in range(row + 1, size):
            total -= matrix[row, k] * rhs[k]
        rhs[row] = total / matrix[row, row]


# --------------------------------------------------------------------------------------------
# Pieces shared by both kernels


@njit(cache=True, error_model="numpy")
def _wheel_geometry(
    x: float,
    rail: int,
    ls: float,
    segments: int,
    n: int,
    share: Array,
    nodes: IntArray,
    weights: Array,
) -> None:  # pragma: no cover - compiled
    """Eq. 4.14 for one wheel on the span: response-layout nodes and weights (-1: support)."""
    scaled = min(max(x / ls, 0.0), float(segments))
    segment = min(math.floor(scaled), segments - 1)
    alpha = scaled - segment
    gamma = share[rail - 1]
    left = segment
    right = segment + 1
    weights[0] = (1.0 - gamma) * (1.0 - alpha)
    weights[1] = (1.0 - gamma) * alpha
    weights[2] = gamma * (1.0 - alpha)
    weights[3] = gamma * alpha
    if left >= 1:
        nodes[0] = left - 1
        nodes[2] = n + left - 1
    else:
        nodes[0] = -1
        nodes[2] = -1
    if right <= n:
        nodes[1] = right - 1
        nodes[3] = n + right - 1
    else:
        nodes[1] = -1
        nodes[3] = -1


@njit(cache=True, error_model="numpy")
def _newmark_constants(
    dt: float, beta: float, gamma: float
) -> tuple[float, float, float, float, float, float]:  # pragma: no cover - compiled
    """``a0 .. a5`` of Newmark's rule (as in :class:`~railbridge.solve.integrators.NewmarkBeta`)."""
    return (
        1.0 / (beta * dt * dt),
        gamma / (beta * dt),
        1.0 / (beta * dt),
        0.5 / beta - 1.0,
        gamma / beta - 1.0,
        0.5 * dt * (gamma / beta - 2.0),
    )


@njit(cache=True, error_model="numpy")
def _rule_vectors(
    method: int,
    dt: float,
    p1: float,
    p2: float,
    u: Array,
    v: Array,
    a: Array,
    h1: Array,
    h2: Array,
    xm: Array,
    xc: Array,
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Effective coefficients (cm, cc) and the vectors that M and C multiply on the RHS."""
    if method == NEWMARK:
        a0, a1, a2, a3, a4, a5 = _newmark_constants(dt, p1, p2)
        for i in range(u.size):
            xm[i] = a0 * u[i] + a2 * v[i] + a3 * a[i]
            xc[i] = a1 * u[i] + a4 * v[i] + a5 * a[i]
        return a0, a1
    if method == HOUBOLT:
        for i in range(u.size):
            xm[i] = (5.0 * u[i] - 4.0 * h1[i] + h2[i]) / (dt * dt)
            xc[i] = (3.0 * u[i] - 1.5 * h1[i] + h2[i] / 3.0) / dt
        return 2.0 / (dt * dt), 11.0 / (6.0 * dt)
    tau = p1 * dt
    for i in range(u.size):
        xm[i] = 6.0 / (tau * tau) * u[i] + 6.0 / tau * v[i] + 2.0 * a[i]
        xc[i] = 3.0 / tau * u[i] + 2.0 * v[i] + 0.5 * tau * a[i]
    return 6.0 / (tau * tau), 3.0 / tau


@njit(cache=True, error_model="numpy")
def _rule_update(
    method: int,
    dt: float,
    p1: float,
    p2: float,
    u: Array,
    v: Array,
    a: Array,
    h1: Array,
    h2: Array,
    solved: Array,
    u_new: Array,
    v_new: Array,
    a_new: Array,
) -> None:  # pragma: no cover - compiled
    """The new state from the solved vector; shifts Houbolt's history (h1 <- u, h2 <- h1)."""
    if method == NEWMARK:
        gamma = p2
        a0, _, a2, a3, _, _ = _newmark_constants(dt, p1, p2)
        for i in range(u.size):
            u_new[i] = solved[i]
            a_new[i] = a0 * (solved[i] - u[i]) - a2 * v[i] - a3 * a[i]
            v_new[i] = v[i] + dt * (1.0 - gamma) * a[i] + dt * gamma * a_new[i]
        return
    if method == HOUBOLT:
        for i in range(u.size):
            u_new[i] = solved[i]
            a_new[i] = (2.0 * solved[i] - 5.0 * u[i] + 4.0 * h1[i] - h2[i]) / (dt * dt)
            v_new[i] = (11.0 * solved[i] - 18.0 * u[i] + 9.0 * h1[i] - 2.0 * h2[i]) / (6.0 * dt)
            h2[i] = h1[i]
            h1[i] = u[i]
        return
    theta = p1
    tau = theta * dt
    for i in range(u.size):
        a_new[i] = (
            6.0 / (theta * tau * tau) * (solved[i] - u[i])
            - 6.0 / (theta * tau) * v[i]
            + (1.0 - 3.0 / theta) * a[i]
        )
        v_new[i] = v[i] + 0.5 * dt * (a_new[i] + a[i])
        u_new[i] = u[i] + dt * v[i] + dt * dt / 6.0 * (a_new[i] + 2.0 * a[i])


@njit(cache=True, error_model="numpy")
def _profile_at(x: float, positions: Array, elevations: Array) -> tuple[float, float]:
    """``r(x)`` and ``r'(x)`` of a piecewise-linear profile, zero outside its points."""
    count = positions.size
    if count < 2 or x < positions[0] or x > positions[count - 1]:
        return 0.0, 0.0
    low = 0
    high = count - 1
    while high - low > 1:
        middle = (low + high) // 2
        if positions[middle] <= x:
            low = middle
        else:
            high = middle
    slope = (elevations[high] - elevations[low]) / (positions[high] - positions[low])
    return elevations[low] + slope * (x - positions[low]), slope


@njit(cache=True, error_model="numpy")
def _record_loads(
    step: int,
    count: int,
    on: IntArray,
    xs: Array,
    node_table: IntArray,
    weight_table: Array,
    span_dofs: int,
    speed_t: float,
    distance: Array,
    vehicle: IntArray,
    rail: IntArray,
    stiffness: Array,
    damping: Array,
    unsprung: Array,
    weight: Array,
    lever: Array,
    u: Array,
    v: Array,
    a: Array,
    length: float,
    ls: float,
    loads: Array,
    near: Array,
    profile_force: Array,
) -> None:  # pragma: no cover - compiled
    """Eq. 4.12 for every wheel, and the largest load per rail next to midspan."""
    wheels = distance.size
    for i in range(wheels):
        base = span_dofs + 3 * vehicle[i]
        s = lever[i, 0] * u[base] + lever[i, 1] * u[base + 1] + lever[i, 2] * u[base + 2]
        sd = lever[i, 0] * v[base] + lever[i, 1] * v[base + 1] + lever[i, 2] * v[base + 2]
        loads[step, i] = weight[i] + stiffness[i] * s + damping[i] * sd - profile_force[i]
    for w in range(count):
        i = on[w]
        nu = 0.0
        nv = 0.0
        na = 0.0
        for c in range(4):
            node = node_table[w, c]
            if node >= 0:
                nu += weight_table[w, c] * u[node]
                nv += weight_table[w, c] * v[node]
                na += weight_table[w, c] * a[node]
        loads[step, i] -= stiffness[i] * nu + damping[i] * nv + unsprung[i] * na
    near[step, 0] = np.nan
    near[step, 1] = np.nan
    for w in range(count):
        i = on[w]
        if abs(xs[w] - 0.5 * length) <= ls * (1.0 + 1e-12):
            r = rail[i] - 1
            if np.isnan(near[step, r]) or loads[step, i] > near[step, r]:
                near[step, r] = loads[step, i]


# --------------------------------------------------------------------------------------------
# Physical fidelity: banded span with rotations, vehicles as an arrow border


@njit(cache=True, error_model="numpy")
def _physical_chunk(
    start: int,
    stop: int,
    dt: float,
    speed: float,
    method: int,
    p1: float,
    p2: float,
    n: int,
    segments: int,
    ls: float,
    length: float,
    share: Array,
    node_mass: Array,
    node_damping: Array,
    band0: Array,
    band_index: IntArray,
    distance: Array,
    rail: IntArray,
    vehicle: IntArray,
    stiffness: Array,
    damping: Array,
    unsprung: Array,
    weight: Array,
    lever: Array,
    body_mass: Array,
    body_damping: Array,
    body_matrix: Array,
    body_inverse: Array,
    history0: Array,
    history1: Array,
    history2: Array,
    previous_load: Array,
    z: Array,
    zd: Array,
    zdd: Array,
    nodal_load: Array,
    loads: Array,
    near: Array,
    static_factor: Array,
    static_inverse: Array,
    static_out: Array,
    profile_x: Array,
    profile_r: Array,
    previous_extra: Array,
) -> int:  # pragma: no cover - compiled
    span_dofs = 2 * n
    vehicles = body_mass.shape[0]
    dofs = span_dofs + 3 * vehicles
    wheels = distance.size
    size = band0.shape[1]
    on = np.empty(wheels, dtype=np.int64)
    xs = np.empty(wheels)
    node_table = np.empty((wheels, 4), dtype=np.int64)
    weight_table = np.empty((wheels, 4))
    xm = np.empty(dofs)
    xc = np.empty(dofs)
    rhs = np.empty(dofs)
    band = np.empty_like(band0)
    ub = np.empty(size)
    solved = np.empty(dofs)
    f_now = np.empty(span_dofs)
    on_vehicle = np.full(vehicles, -1, dtype=np.int64)
    vehicles_on = np.empty(vehicles, dtype=np.int64)
    most = 3 * vehicles
    solved_columns = np.zeros((most, size))
    schur = np.zeros((most, most))
    schur_rhs = np.zeros(most)
    first_entry = np.empty(most, dtype=np.int64)
    static_work = np.empty(size)
    profile_force = np.zeros(wheels)
    extra = np.zeros(dofs)
    irregular = profile_x.size >= 2
    inverse_diagonal = np.empty(size)
    empty_inverse = np.empty(size)
    empty_factor = band0.copy()
    _band_cholesky(empty_factor, empty_inverse)
    for step in range(start, stop):
        u = history0 if (method == HOUBOLT and step == 1) else z[step - 1]
        v = zd[step - 1]
        a = zdd[step - 1]
        speed_t = speed * step * dt
        count = 0
        for i in range(wheels):
            x = speed_t - distance[i]
            if x >= 0.0 and x <= length:
                on[count] = i
                xs[count] = x
                _wheel_geometry(
                    x, rail[i], ls, segments, n, share, node_table[count], weight_table[count]
                )
                count += 1
        cm, cc = _rule_vectors(method, dt, p1, p2, u, v, a, history1, history2, xm, xc)
        # Load: wheel weights on the span (Wilson: extrapolated to t + theta dt).
        for d in range(span_dofs):
            f_now[d] = 0.0
        for w in range(count):
            i = on[w]
            for c in range(4):
                node = node_table[w, c]
                if node >= 0:
                    f_now[node] += weight_table[w, c] * weight[i]
        for d in range(span_dofs):
            load = f_now[d]
            if method == WILSON:
                load = previous_load[d] + p1 * (f_now[d] - previous_load[d])
            rhs[d] = load + node_mass[d] * xm[d] + node_damping[d] * xc[d]
        for q in range(vehicles):
            for r in range(3):
                row = span_dofs + 3 * q + r
                total = body_mass[q, r] * xm[row]
                for s in range(3):
                    total += body_damping[q, r, s] * xc[span_dofs + 3 * q + s]
                rhs[row] = total
        # Wheel terms of M and C on the right-hand side, and of the effective matrix.
        for j in range(band.shape[0]):
            for k in range(size):
                band[j, k] = band0[j, k]
        if irregular:
            for d in range(dofs):
                extra[d] = 0.0
            for i in range(wheels):
                height, slope = _profile_at(speed_t - distance[i], profile_x, profile_r)
                profile_force[i] = stiffness[i] * height + damping[i] * speed * slope
                base = span_dofs + 3 * vehicle[i]
                for t in range(3):
                    extra[base + t] += lever[i, t] * profile_force[i]
            for w in range(count):
                i = on[w]
                for c in range(4):
                    node = node_table[w, c]
                    if node >= 0:
                        extra[node] -= weight_table[w, c] * profile_force[i]
            for d in range(dofs):
                load = extra[d]
                if method == WILSON:
                    load = previous_extra[d] + p1 * (extra[d] - previous_extra[d])
                rhs[d] += load
                previous_extra[d] = extra[d]
        changed = False
        for w in range(count):
            i = on[w]
            base = span_dofs + 3 * vehicle[i]
            n_xm = 0.0
            n_xc = 0.0
            for c in range(4):
                node = node_table[w, c]
                if node >= 0:
                    n_xm += weight_table[w, c] * xm[node]
                    n_xc += weight_table[w, c] * xc[node]
            a_xc = lever[i, 0] * xc[base] + lever[i, 1] * xc[base + 1] + lever[i, 2] * xc[base + 2]
            for c in range(4):
                node = node_table[w, c]
                if node >= 0:
                    rhs[node] += weight_table[w, c] * (
                        unsprung[i] * n_xm + damping[i] * (n_xc - a_xc)
                    )
            for r in range(3):
                rhs[base + r] -= damping[i] * lever[i, r] * n_xc
            diagonal = stiffness[i] + cm * unsprung[i] + cc * damping[i]
            if diagonal == 0.0:
                continue  # a moving force: nothing to add to the matrix
            changed = True
            for c1 in range(4):
                n1 = node_table[w, c1]
                if n1 < 0:
                    continue
                b1 = band_index[n1]
                for c2 in range(4):
                    n2 = node_table[w, c2]
                    if n2 < 0:
                        continue
                    b2 = band_index[n2]
                    if b1 >= b2:
                        band[b1 - b2, b2] += diagonal * weight_table[w, c1] * weight_table[w, c2]
        if changed:
            _band_cholesky(band, inverse_diagonal)
            factor = band
            reciprocal = inverse_diagonal
        else:
            factor = empty_factor
            reciprocal = empty_inverse
        # Which vehicles have wheels on the span.
        nv = 0
        for w in range(count):
            q = vehicle[on[w]]
            if stiffness[on[w]] + cc * damping[on[w]] == 0.0:
                continue  # not coupled to the span (a moving force)
            if on_vehicle[q] < 0:
                on_vehicle[q] = nv
                vehicles_on[nv] = q
                nv += 1
        m = 3 * nv
        # With A_uu = L Lᵀ and G = L⁻¹ A_uy: S = A_yy - Gᵀ G, y = S⁻¹ (r_y - Gᵀ L⁻¹ r_u),
        # u = L⁻ᵀ (L⁻¹ r_u - G y). Columns of A_uy are zero before their first wheel node.
        for k in range(size):
            ub[k] = 0.0
        for d in range(span_dofs):
            ub[band_index[d]] = rhs[d]
        _band_forward(factor, reciprocal, ub, 0)
        for col in range(m):
            first_entry[col] = size
            for k in range(size):
                solved_columns[col, k] = 0.0
        for w in range(count):
            i = on[w]
            slot = on_vehicle[vehicle[i]]
            coupling = stiffness[i] + cc * damping[i]
            if coupling == 0.0:
                continue
            for c in range(4):
                node = node_table[w, c]
                if node >= 0:
                    k = band_index[node]
                    for r in range(3):
                        solved_columns[3 * slot + r, k] -= (
                            coupling * weight_table[w, c] * lever[i, r]
                        )
                        if k < first_entry[3 * slot + r]:
                            first_entry[3 * slot + r] = k
        for col in range(m):
            _band_forward(factor, reciprocal, solved_columns[col], first_entry[col])
        for slot in range(nv):
            q = vehicles_on[slot]
            for r in range(3):
                schur_rhs[3 * slot + r] = rhs[span_dofs + 3 * q + r]
                for col in range(m):
                    schur[3 * slot + r, col] = 0.0
                for t in range(3):
                    schur[3 * slot + r, 3 * slot + t] = body_matrix[q, r, t]
        for row in range(m):
            start_row = first_entry[row]
            total = 0.0
            for k in range(start_row, size):
                total += solved_columns[row, k] * ub[k]
            schur_rhs[row] -= total
            for col in range(m):
                begin = max(start_row, first_entry[col])
                total = 0.0
                for k in range(begin, size):
                    total += solved_columns[row, k] * solved_columns[col, k]
                schur[row, col] -= total
        _small_solve(schur, schur_rhs, m)
        for col in range(m):
            y_col = schur_rhs[col]
            for k in range(first_entry[col], size):
                ub[k] -= solved_columns[col, k] * y_col
        _band_backward(factor, reciprocal, ub)
        for d in range(span_dofs):
            solved[d] = ub[band_index[d]]
        for q in range(vehicles):
            slot = on_vehicle[q]
            if slot >= 0:
                for r in range(3):
                    solved[span_dofs + 3 * q + r] = schur_rhs[3 * slot + r]
            else:
                for r in range(3):
                    total = 0.0
                    for c in range(3):
                        total += body_inverse[q, r, c] * rhs[span_dofs + 3 * q + c]
                    solved[span_dofs + 3 * q + r] = total
        for slot in range(nv):
            on_vehicle[vehicles_on[slot]] = -1
        _rule_update(
            method, dt, p1, p2, u, v, a, history1, history2, solved, z[step], zd[step], zdd[step]
        )
        for k in range(size):
            static_work[k] = 0.0
        for d in range(span_dofs):
            previous_load[d] = f_now[d]
            nodal_load[step, d] = f_now[d]
            static_work[band_index[d]] = f_now[d]
        _band_forward(static_factor, static_inverse, static_work, 0)
        _band_backward(static_factor, static_inverse, static_work)
        for d in range(span_dofs):
            static_out[step, d] = static_work[band_index[d]]
        for d in range(dofs):
            if not np.isfinite(z[step, d]):
                return step
        _record_loads(
            step,
            count,
            on,
            xs,
            node_table,
            weight_table,
            span_dofs,
            speed_t,
            distance,
            vehicle,
            rail,
            stiffness,
            damping,
            unsprung,
            weight,
            lever,
            z[step],
            zd[step],
            zdd[step],
            length,
            ls,
            loads,
            near,
            profile_force,
        )
    return -1


@lru_cache(maxsize=32)
def _span_band(
    span: Any, gravity: float, cm: float, cc: float, omega: float
) -> tuple[Array, Array, IntArray]:
    """Banded span matrices with rotations: the static stiffness, the effective matrix
    ``K + cm M + cc C``, and the band position of each response-layout span dof."""
    n = span.nodes_per_chord
    ns = span.segments
    ls = span.segment_length
    ei = span.flexural_rigidity
    index = {}
    position = 0
    for k in range(ns + 1):
        if 1 <= k <= n:
            index[("w", 0, k)] = position
            index[("w", 1, k)] = position + 1
            position += 2
        index[("t", 0, k)] = position
        index[("t", 1, k)] = position + 1
        position += 2
    size = position
    element = (ei / ls**3) * np.array(
        [
            [12.0, 6 * ls, -12.0, 6 * ls],
            [6 * ls, 4 * ls**2, -6 * ls, 2 * ls**2],
            [-12.0, -6 * ls, 12.0, -6 * ls],
            [6 * ls, 2 * ls**2, -6 * ls, 4 * ls**2],
        ]
    )
    static = np.zeros((HALF_BANDWIDTH + 1, size))
    for chord in (0, 1):
        for k in range(ns):
            dofs = [
                index.get(("w", chord, k), -1),
                index[("t", chord, k)],
                index.get(("w", chord, k + 1), -1),
                index[("t", chord, k + 1)],
            ]
            for r, dr in enumerate(dofs):
                for c, dc in enumerate(dofs):
                    if dr >= 0 and dc >= 0 and dr >= dc:
                        static[dr - dc, dc] += element[r, c]
    mass = node_mass(span, gravity)
    effective = static.copy()
    band_index = np.empty(2 * n, dtype=np.int64)
    for chord in (0, 1):
        for k in range(1, n + 1):
            position = index[("w", chord, k)]
            band_index[chord * n + k - 1] = position
            effective[0, position] += cm * mass + cc * 2.0 * span.damping_ratio * omega * mass
    return static, effective, band_index


def _chunks(steps: int) -> list[tuple[int, int]]:
    """Step ranges between progress reports: about 50 of them, of at least 5,000 steps."""
    size = max(5000, steps // 50)
    return [(start, min(steps + 1, start + size)) for start in range(1, steps + 1, size)]


@dataclasses.dataclass
class Start:
    """What both compiled loops need before their first step, built as the reference loop
    builds it: the initial state and acceleration, the step rule's history, its effective
    coefficients, and the history arrays with their step-0 rows filled in."""

    scenario: Any
    system: Any
    steps: int
    dt: float
    method: int
    p1: float
    p2: float
    cm: float
    cc: float
    matrices: Any
    extra: Array
    history0: Array
    history1: Array
    history2: Array
    z: Array
    zd: Array
    zdd: Array
    nodal_load: Array
    loads: Array
    near: Array


def prepare(form: Any, steps: int | None = None) -> Start:
    """The :class:`Start` of ``form`` (``steps`` stops the run early)."""
    from railbridge.solve.simulate import open_run, wheel_loads

    scenario = form.scenario
    system = form.system
    wheels = system.wheels
    s = system.span_dofs
    total = form.step_count() if steps is None else min(steps, form.step_count())
    dt = scenario.time_step
    spec = scenario.integrator
    method = {"newmark": NEWMARK, "houbolt": HOUBOLT, "wilson": WILSON}[spec.method]
    p1, p2 = (spec.beta, spec.gamma) if method == NEWMARK else (spec.theta, 0.0)
    opening = open_run(form)
    state, rule, matrices, extra = opening.state, opening.rule, opening.matrices, opening.extra
    positions, where, force = opening.positions, opening.where, opening.force
    history0, history1, history2 = (
        state.displacement.copy(),
        np.zeros(system.dofs),
        np.zeros(system.dofs),
    )
    if isinstance(rule, Houbolt):
        history0, history1, history2 = (np.array(h, dtype=float) for h in rule.history)
    scratch = np.zeros(system.dofs)
    cm, cc = _rule_vectors(
        method,
        dt,
        p1,
        p2,
        scratch,
        scratch,
        scratch,
        scratch,
        scratch,
        np.zeros(system.dofs),
        np.zeros(system.dofs),
    )
    z = np.empty((total + 1, system.dofs))
    zd = np.empty_like(z)
    zdd = np.empty_like(z)
    nodal_load = np.empty((total + 1, s))
    loads = np.empty((total + 1, wheels.count))
    near = np.empty((total + 1, 2))
    z[0], zd[0], zdd[0] = state.displacement, state.velocity, state.acceleration
    nodal_load[0] = matrices.load[:s]
    loads[0] = wheel_loads(system, where, state, force)
    near[0] = form.midspan_loads(where, positions, state, loads[0])
    return Start(
        scenario,
        system,
        total,
        dt,
        method,
        p1,
        p2,
        cm,
        cc,
        matrices,
        extra,
        history0,
        history1,
        history2,
        z,
        zd,
        zdd,
        nodal_load,
        loads,
        near,
    )


def run_fast(form: Any, progress: Progress | None = None, steps: int | None = None) -> Response:
    """Run ``form`` (a formulation of :mod:`railbridge.solve.simulate`) with the fast solver:
    the compiled loop of its fidelity, from :data:`FAST_RUNNERS`.

    ``steps`` stops the run early (the benchmarks use it to separate set-up from stepping).
    """
    module, name = FAST_RUNNERS[form.scenario.fidelity]
    runner = getattr(importlib.import_module(module), name)
    response: Response = runner(form, progress, steps)
    return response


#: The compiled loop of each fidelity, as (module, function): the dytmopn-1990 kernels are
#: imported (and loaded by numba) only when that fidelity runs.
FAST_RUNNERS: dict[str, tuple[str, str]] = {
    "physical": ("railbridge.solve.fast", "run_fast_physical"),
    "dytmopn-1990": ("railbridge.solve.fast_legacy", "run_fast_legacy"),
}


def run_fast_physical(
    form: Any, progress: Progress | None = None, steps: int | None = None
) -> Response:
    """The compiled loop of the ``physical`` fidelity (see :func:`run_fast`)."""
    from railbridge.solve.simulate import response_from_histories

    announce_compilation((_rule_vectors, _band_cholesky, _physical_chunk))
    begin = prepare(form, steps)
    scenario, system, steps = begin.scenario, begin.system, begin.steps
    span, wheels, s = system.span, system.wheels, system.span_dofs
    vehicles = system.vehicle_count
    dt, speed, method, p1, p2 = begin.dt, scenario.speed, begin.method, begin.p1, begin.p2
    cm, cc = begin.cm, begin.cc
    z, zd, zdd, nodal_load, loads, near = (
        begin.z,
        begin.zd,
        begin.zdd,
        begin.nodal_load,
        begin.loads,
        begin.near,
    )
    profile = scenario.rail_profile
    profile_x = np.asarray(profile.positions, dtype=float)
    profile_r = np.asarray(profile.elevations, dtype=float)
    previous_extra = begin.extra.copy()
    history0, history1, history2 = begin.history0, begin.history1, begin.history2
    omega = system.circular_frequency
    _, band0, band_index = _span_band(span, system.gravity, cm, cc, omega)
    nodal = np.full(s, node_mass(span, system.gravity))
    node_damping = np.diag(system.damping)[:s].copy()
    body_mass = system.mass[s:].reshape(vehicles, 3).copy()
    body_damping = np.empty((vehicles, 3, 3))
    body_matrix = np.empty((vehicles, 3, 3))
    for q in range(vehicles):
        block = slice(s + 3 * q, s + 3 * q + 3)
        body_damping[q] = system.damping[block, block]
        body_matrix[q] = (
            system.stiffness[block, block] + cm * np.diag(body_mass[q]) + (cc * body_damping[q])
        )

    body_inverse = np.linalg.inv(body_matrix)
    static_factor = _span_band(span, system.gravity, 0.0, 0.0, 0.0)[0].copy()
    static_inverse = np.empty(static_factor.shape[1])
    _band_cholesky(static_factor, static_inverse)
    static_out = np.empty((steps + 1, s))
    static_out[0] = system.flexibility @ begin.matrices.load[:s]
    previous_load = begin.matrices.load[:s].copy()
    share = np.array([span.chord_share(1), span.chord_share(2)])
    weight = wheels.static_loads(system.gravity)
    for start, stop in _chunks(steps):
        failed = _physical_chunk(
            start,
            stop,
            dt,
            speed,
            method,
            p1,
            p2,
            span.nodes_per_chord,
            span.segments,
            span.segment_length,
            span.length,
            share,
            nodal,
            node_damping,
            band0,
            band_index,
            wheels.distance,
            wheels.rail.astype(np.int64),
            wheels.vehicle.astype(np.int64),
            wheels.stiffness,
            wheels.damping,
            wheels.unsprung_mass,
            weight,
            wheels.lever,
            body_mass,
            body_damping,
            body_matrix,
            body_inverse,
            history0,
            history1,
            history2,
            previous_load,
            z,
            zd,
            zdd,
            nodal_load,
            loads,
            near,
            static_factor,
            static_inverse,
            static_out,
            profile_x,
            profile_r,
            previous_extra,
        )
        if failed >= 0:
            raise_nonfinite(z[failed], failed * dt)
        if progress is not None:
            progress((stop - 1) / steps)
    response: Response = response_from_histories(form, z, zd, zdd, static_out, loads, near)
    return response


def raise_nonfinite(row: Array, time: float) -> None:
    """Stop with the time and the degree of freedom where the solution left the reals."""
    bad = int(np.flatnonzero(~np.isfinite(row))[0])
    raise SimulationError(
        f"the solution became non-finite at t = {time:.6g} s in degree of freedom {bad}; "
        "reduce the time step or check the input"
    )


COMPILING = "railbridge: compiling the solver (first run only, ~20 s)..."

#: Whether this process has said :data:`COMPILING` (it is said once at most).
_announced: list[bool] = []


def announce_compilation(kernels: Sequence[Any]) -> None:
    """Say :data:`COMPILING` on stderr, once per process, when numba will compile ``kernels``
    instead of loading them from its on-disk cache: the first run after installing (or after
    the solver's source changed) is otherwise silent for tens of seconds. Nothing is said once
    they are cached, nor when their state cannot be told."""
    if _announced or all(_is_cached(kernel) for kernel in kernels):
        return
    _announced.append(True)
    print(COMPILING, file=sys.stderr, flush=True)


def _is_cached(kernel: Any) -> bool:
    """Whether ``kernel`` (a numba dispatcher made with ``cache=True``) is compiled in this
    process already, or has an entry in numba's cache index that is fresh for its source file.

    The index (``<module>.<function>-<line>.py311.nbi``, in ``__pycache__`` beside the module
    or in numba's user-wide cache folder when that is not writable) is a few hundred bytes, so
    this costs well under a millisecond. It uses numba's cache internals: if they change, the
    answer is True (rather say nothing than a false notice at every run)."""
    try:
        if kernel.signatures:
            return True
        return bool(kernel._cache._cache_file._load_index())
    except Exception:
        return True
