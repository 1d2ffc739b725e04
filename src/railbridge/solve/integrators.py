"""Direct step-by-step integration rules for ``M z̈ + C ż + K z = f`` (thesis Section 4.5.3 g).

Each rule advances the state one step given the matrices and load *at the end of the step*,
which is how the original program treats a system whose matrices change as the wheels move:
equilibrium is enforced at ``t + Δt`` with the matrices of ``t + Δt``.

* :class:`NewmarkBeta`: Newmark's β-method (Newmark 1959; Biggs 1964, as cited in the listing).
  ``β = 1/4, γ = 1/2`` is the unconditionally stable average-acceleration rule, second order.
* :class:`Houbolt`: Houbolt's third-order backward-difference rule (Houbolt 1950; Levy and
  Wilkinson 1976, as cited in the listing); unconditionally stable, second order, strongly
  damps high frequencies.
* :class:`WilsonTheta`: Wilson's θ-method (Wilson, Farhoomand and Bathe 1973; Rao, as cited in
  the listing); unconditionally stable for ``θ ≥ 1.37``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


def _solve(matrix: Array, rhs: Array) -> Array:
    return np.asarray(np.linalg.solve(matrix, rhs), dtype=float)


@dataclass
class State:
    """Displacement, velocity and acceleration at one instant."""

    displacement: Array
    velocity: Array
    acceleration: Array


@dataclass
class NewmarkBeta:
    """Newmark's β-method with parameters ``beta`` and ``gamma``."""

    time_step: float
    beta: float = 0.25
    gamma: float = 0.5

    def start(self, state: State, load: Array) -> None:
        """Nothing to remember: Newmark's rule is a one-step method."""

    def step(
        self, state: State, mass: Array, damping: Array, stiffness: Array, load: Array
    ) -> State:
        """Advance ``state`` by one step, with equilibrium at the end of the step."""
        dt, beta, gamma = self.time_step, self.beta, self.gamma
        a0 = 1.0 / (beta * dt * dt)
        a1 = gamma / (beta * dt)
        a2 = 1.0 / (beta * dt)
        a3 = 0.5 / beta - 1.0
        a4 = gamma / beta - 1.0
        a5 = 0.5 * dt * (gamma / beta - 2.0)
        u, v, a = state.displacement, state.velocity, state.acceleration
        effective = stiffness + a0 * mass + a1 * damping
        rhs = load + mass @ (a0 * u + a2 * v + a3 * a) + damping @ (a1 * u + a4 * v + a5 * a)
        u_next = _solve(effective, rhs)
        a_next = a0 * (u_next - u) - a2 * v - a3 * a
        v_next = v + dt * (1.0 - gamma) * a + dt * gamma * a_next
        return State(u_next, v_next, a_next)


HouboltStart = Literal["taylor", "dytmopn-1990"]


@dataclass
class Houbolt:
    """Houbolt's method: ``ü_{n+1} = (2u_{n+1} - 5u_n + 4u_{n-1} - u_{n-2}) / Δt²``.

    ``start="taylor"`` fills the two missing past states from a Taylor expansion about the
    initial state (``u_{-1} = u_0 - Δt v_0 + Δt² a_0/2``, ``u_{-2} = u_0 - 2Δt v_0 + 2Δt² a_0``).
    ``start="dytmopn-1990"`` reproduces the listing's INTGR2, which treats the forward estimate
    ``u_0 + Δt v_0 + Δt² a_0/2`` as the current state, so that its history runs one step ahead.
    """

    time_step: float
    starting: HouboltStart = "taylor"
    _history: list[Array] = field(default_factory=list, repr=False)

    def start(self, state: State, load: Array) -> None:
        """Build the history ``[u_n, u_{n-1}, u_{n-2}]`` from the initial state."""
        dt = self.time_step
        u, v, a = state.displacement, state.velocity, state.acceleration
        if self.starting == "taylor":
            self._history = [
                u.copy(),
                u - dt * v + 0.5 * dt * dt * a,
                u - 2 * dt * v + 2 * dt * dt * a,
            ]
        else:
            back = u - dt * v + 0.5 * dt * dt * a
            self._history = [back + 2.0 * dt * v, u.copy(), back]

    @property
    def history(self) -> tuple[Array, Array, Array]:
        """``(u_n, u_{n-1}, u_{n-2})`` as the next step will use them."""
        return (self._history[0], self._history[1], self._history[2])

    def step(
        self, state: State, mass: Array, damping: Array, stiffness: Array, load: Array
    ) -> State:
        """Advance one step from the stored history."""
        dt = self.time_step
        un, un1, un2 = self._history
        effective = stiffness + (2.0 / dt**2) * mass + (11.0 / (6.0 * dt)) * damping
        rhs = (
            load
            + mass @ ((5.0 * un - 4.0 * un1 + un2) / dt**2)
            + damping @ ((3.0 * un - 1.5 * un1 + un2 / 3.0) / dt)
        )
        u_next = _solve(effective, rhs)
        a_next = (2.0 * u_next - 5.0 * un + 4.0 * un1 - un2) / dt**2
        v_next = (11.0 * u_next - 18.0 * un + 9.0 * un1 - 2.0 * un2) / (6.0 * dt)
        self._history = [u_next, un, un1]
        return State(u_next, v_next, a_next)


@dataclass
class WilsonTheta:
    """Wilson's θ-method: linear acceleration over an extended step ``τ = θ Δt``.

    The load at ``t + τ`` is extrapolated linearly from the loads at ``t`` and ``t + Δt``; the
    matrices are those at ``t + Δt``.
    """

    time_step: float
    theta: float = 1.4
    _previous_load: Array = field(default_factory=lambda: np.zeros(0), repr=False)

    def start(self, state: State, load: Array) -> None:
        """Remember the initial load, needed to extrapolate to ``t + θΔt``."""
        self._previous_load = load.copy()

    def step(
        self, state: State, mass: Array, damping: Array, stiffness: Array, load: Array
    ) -> State:
        """Advance one step."""
        dt, theta = self.time_step, self.theta
        tau = theta * dt
        u, v, a = state.displacement, state.velocity, state.acceleration
        effective = stiffness + (6.0 / tau**2) * mass + (3.0 / tau) * damping
        extended = self._previous_load + theta * (load - self._previous_load)
        rhs = (
            extended
            + mass @ (6.0 / tau**2 * u + 6.0 / tau * v + 2.0 * a)
            + damping @ (3.0 / tau * u + 2.0 * v + 0.5 * tau * a)
        )
        u_tau = _solve(effective, rhs)
        a_next = (
            6.0 / (theta * tau**2) * (u_tau - u) - 6.0 / (theta * tau) * v + (1.0 - 3.0 / theta) * a
        )
        v_next = v + 0.5 * dt * (a_next + a)
        u_next = u + dt * v + dt * dt / 6.0 * (a_next + 2.0 * a)
        self._previous_load = load.copy()
        return State(u_next, v_next, a_next)


StepRule = NewmarkBeta | Houbolt | WilsonTheta
