"""The fast solver for the ``dytmopn-1990`` fidelity: the listing's dense system, compiled.

The original program's system has at most 30 unknowns and, with fewer than four vehicles, a
damping matrix that is not symmetric (quirk b), so it is solved densely as the listing did;
the constant part of the effective matrix is formed once and only the wheel terms (with the
coupling fall-through of quirk a) are added at each step. CONFOR's loads (quirk c) are
evaluated in the same loop.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from railbridge.solve.fast import (
    HOUBOLT,
    WILSON,
    IntArray,
    Progress,
    _chunks,
    _record_loads,
    _rule_update,
    _rule_vectors,
    _wheel_geometry,
    announce_compilation,
    prepare,
    raise_nonfinite,
)
from railbridge.solve.legacy import WHEELS_PER_VEHICLE
from railbridge.solve.simulate import response_from_histories

Array = NDArray[np.float64]


@njit(cache=True, error_model="numpy")
def _confor(
    step: int,
    speed_t: float,
    n: int,
    segments: int,
    ls: float,
    share: Array,
    distance: Array,
    rail: IntArray,
    vehicle: IntArray,
    stiffness: Array,
    unsprung: Array,
    weight: Array,
    lever: Array,
    truck: Array,
    u: Array,
    a: Array,
    near: Array,
) -> None:  # pragma: no cover - compiled
    """FF(I) and FF(N+I) of CONFOR for the segment left of midspan (see legacy.py)."""
    segment = segments // 2
    wheel = -1
    for i in range(distance.size):
        x = speed_t - distance[i]
        if x >= (segment - 1) * ls and x <= segment * ls:
            wheel = i
    if wheel < 0:
        near[step, 0] = np.nan
        near[step, 1] = np.nan
        return
    x = speed_t - distance[wheel] - (segment - 1) * ls
    alpha = x / ls
    beta = 1.0 - alpha
    gamma = share[rail[wheel] - 1]
    c10 = (1.0 - gamma) * beta
    c11 = (1.0 - gamma) * alpha
    c12 = gamma * beta
    c13 = gamma * alpha
    i0 = segment - 1
    i1 = segment
    l0 = n + segment - 1
    l1 = n + segment
    k = stiffness[wheel]
    mu = unsprung[wheel]
    body = 2 * n + 3 * vehicle[wheel]
    body_term = k * (u[body] - truck[wheel] * u[body + 1] - lever[wheel, 2] * u[body + 2])
    near_term = -k * (c11 * u[i1] + c10 * u[i0] + c13 * u[l1] + c12 * u[l0])
    near_term -= mu * (c11 * a[i1] + c10 * a[i0] + c13 * a[l1] + c12 * a[l0])
    far_term = -k * (c11 * u[l1] + c10 * u[l0] + c13 * u[i1] + c12 * u[i0])
    far_term -= mu * (c11 * a[l1] + c10 * a[l0] + c13 * a[i1] + c12 * a[i0])
    near[step, 0] = weight[wheel] + body_term + near_term
    near[step, 1] = weight[wheel] + far_term


@njit(cache=True, error_model="numpy")
def _legacy_chunk(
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
    effective0: Array,
    mass0: Array,
    damping0: Array,
    distance: Array,
    rail: IntArray,
    vehicle: IntArray,
    stiffness: Array,
    unsprung: Array,
    weight: Array,
    lever: Array,
    truck: Array,
    damping: Array,
    levers_by_vehicle: Array,
    vehicle_stiffness: Array,
    fall_through: bool,
    confor: bool,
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
) -> int:  # pragma: no cover - compiled
    span_dofs = 2 * n
    dofs = z.shape[1]
    vehicles = vehicle_stiffness.size
    wheels = distance.size
    on = np.empty(wheels, dtype=np.int64)
    xs = np.empty(wheels)
    node_table = np.empty((wheels, 4), dtype=np.int64)
    weight_table = np.empty((wheels, 4))
    xm = np.empty(dofs)
    xc = np.empty(dofs)
    rhs = np.empty(dofs)
    f_now = np.empty(dofs)
    no_profile = np.zeros(wheels)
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
        cm, _ = _rule_vectors(method, dt, p1, p2, u, v, a, history1, history2, xm, xc)
        matrix = effective0.copy()
        for d in range(dofs):
            f_now[d] = 0.0
        for w in range(count):
            i = on[w]
            owner = vehicle[i]
            pattern = i % 8
            for c1 in range(4):
                n1 = node_table[w, c1]
                if n1 < 0:
                    continue
                f_now[n1] += weight_table[w, c1] * weight[i]
                for c2 in range(4):
                    n2 = node_table[w, c2]
                    if n2 >= 0:
                        matrix[n1, n2] += (stiffness[i] + cm * unsprung[i]) * (
                            weight_table[w, c1] * weight_table[w, c2]
                        )
                last = vehicles if fall_through else owner + 1
                for q in range(owner, last):
                    for r in range(3):
                        value = (
                            vehicle_stiffness[q]
                            * weight_table[w, c1]
                            * (levers_by_vehicle[q, pattern, r])
                        )
                        matrix[n1, span_dofs + 3 * q + r] -= value
                        matrix[span_dofs + 3 * q + r, n1] -= value
        for d in range(dofs):
            load = f_now[d]
            if method == WILSON:
                load = previous_load[d] + p1 * (f_now[d] - previous_load[d])
            total = load + mass0[d] * xm[d]
            for e in range(dofs):
                total += damping0[d, e] * xc[e]
            rhs[d] = total
        for w in range(count):
            i = on[w]
            n_xm = 0.0
            for c in range(4):
                node = node_table[w, c]
                if node >= 0:
                    n_xm += weight_table[w, c] * xm[node]
            for c in range(4):
                node = node_table[w, c]
                if node >= 0:
                    rhs[node] += weight_table[w, c] * unsprung[i] * n_xm
        solved = np.asarray(np.linalg.solve(matrix, rhs), dtype=np.float64)
        _rule_update(
            method, dt, p1, p2, u, v, a, history1, history2, solved, z[step], zd[step], zdd[step]
        )
        for d in range(dofs):
            previous_load[d] = f_now[d]
            if not math.isfinite(z[step, d]):
                return step
        for d in range(span_dofs):
            nodal_load[step, d] = f_now[d]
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
            no_profile,
        )
        if confor:
            _confor(
                step,
                speed_t,
                n,
                segments,
                ls,
                share,
                distance,
                rail,
                vehicle,
                stiffness,
                unsprung,
                weight,
                lever,
                truck,
                z[step],
                zdd[step],
                near,
            )
    return -1


def run_fast_legacy(form: Any, progress: Progress | None = None, steps: int | None = None) -> Any:
    """Run a :class:`~railbridge.solve.legacy.Dytmopn1990Formulation` with the dense kernel."""
    announce_compilation((_rule_vectors, _legacy_chunk))
    begin = prepare(form, steps)
    scenario, system, steps = begin.scenario, begin.system, begin.steps
    span, wheels = system.span, system.wheels
    dt, speed, method, p1, p2 = begin.dt, scenario.speed, begin.method, begin.p1, begin.p2
    cm, cc, matrices = begin.cm, begin.cc, begin.matrices
    z, zd, zdd, nodal_load, loads, near = (
        begin.z,
        begin.zd,
        begin.zdd,
        begin.nodal_load,
        begin.loads,
        begin.near,
    )
    history0, history1, history2 = begin.history0, begin.history1, begin.history2
    damping = form.damping(matrices)
    effective0 = system.stiffness + cm * np.diag(system.mass) + cc * damping

    previous_load = matrices.load.copy()
    share = np.array([span.chord_share(1), span.chord_share(2)])
    levers = wheels.lever.reshape(-1, WHEELS_PER_VEHICLE, 3).copy()
    stiffness_by_vehicle = np.array([v.wheel_stiffness for v in scenario.train.vehicles])
    for start, stop in _chunks(steps):
        failed = _legacy_chunk(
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
            effective0,
            system.mass.copy(),
            np.ascontiguousarray(damping),
            wheels.distance,
            wheels.rail.astype(np.int64),
            wheels.vehicle.astype(np.int64),
            wheels.stiffness,
            wheels.unsprung_mass,
            wheels.static_loads(system.gravity),
            wheels.lever,
            wheels.truck_offset,
            wheels.damping,
            levers,
            stiffness_by_vehicle,
            "coupling-fall-through" in form.quirks,
            "confor-loads" in form.quirks,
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
        )
        if failed >= 0:
            raise_nonfinite(z[failed], failed * dt)
        if progress is not None:
            progress((stop - 1) / steps)
    return response_from_histories(form, z, zd, zdd, nodal_load @ system.flexibility.T, loads, near)
