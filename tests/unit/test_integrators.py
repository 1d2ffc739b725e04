"""Integration rules on single degrees of freedom with exact solutions."""

from __future__ import annotations

import numpy as np
import pytest

from railbridge.solve.integrators import Houbolt, NewmarkBeta, State, WilsonTheta


def run(
    rule: object,
    omega: float,
    zeta: float,
    force: float,
    dt: float,
    steps: int,
    u0: float = 0.0,
    v0: float = 0.0,
) -> np.ndarray:
    mass = np.array([[1.0]])
    damping = np.array([[2.0 * zeta * omega]])
    stiffness = np.array([[omega**2]])
    load = np.array([force])
    a0 = force - damping[0, 0] * v0 - stiffness[0, 0] * u0
    state = State(np.array([u0]), np.array([v0]), np.array([a0]))
    rule.start(state, load)  # type: ignore[attr-defined]
    history = [u0]
    for _ in range(steps):
        state = rule.step(state, mass, damping, stiffness, load)  # type: ignore[attr-defined]
        history.append(float(state.displacement[0]))
    return np.array(history)


def exact_step_response(omega: float, zeta: float, force: float, t: np.ndarray) -> np.ndarray:
    """Damped SDOF from rest under a suddenly applied constant force (closed form)."""
    wd = omega * np.sqrt(1 - zeta**2)
    static = force / omega**2
    return static * (
        1 - np.exp(-zeta * omega * t) * (np.cos(wd * t) + zeta * omega / wd * np.sin(wd * t))
    )


def test_average_acceleration_is_the_trapezoidal_rule_exactly() -> None:
    # For Newmark (1/4, 1/2) on undamped free vibration the discrete solution is known in
    # closed form: u_n = cos(n Ω Δt) with tan(Ω Δt / 2) = ω Δt / 2 (no amplitude decay, period
    # elongation only). Agreement to round-off.
    omega, dt, steps = 2 * np.pi, 0.05, 200
    history = run(NewmarkBeta(dt), omega, 0.0, 0.0, dt, steps, u0=1.0)
    discrete = 2.0 * np.arctan(omega * dt / 2.0) / dt
    np.testing.assert_allclose(history, np.cos(discrete * dt * np.arange(steps + 1)), atol=1e-10)


@pytest.mark.parametrize(
    ("rule", "expected_order"),
    [(NewmarkBeta, 2.0), (Houbolt, 2.0), (WilsonTheta, 2.0)],
)
def test_observed_order_of_convergence(rule: type, expected_order: float) -> None:
    # Error at t = 1 s of a damped SDOF step response against the closed form, halving Δt:
    # all three rules are second order. Tolerance 0.15 on the observed order.
    omega, zeta, force, t_end = 2 * np.pi * 1.3, 0.05, 3.0, 1.0
    errors = []
    for steps in (200, 400, 800):
        dt = t_end / steps
        history = run(rule(dt), omega, zeta, force, dt, steps)
        errors.append(abs(history[-1] - exact_step_response(omega, zeta, force, np.array(t_end))))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(orders, expected_order, atol=0.15)


def test_houbolt_and_wilson_damp_what_newmark_keeps() -> None:
    # Free vibration with ω Δt = 0.5: the average-acceleration rule keeps the amplitude, while
    # Houbolt and Wilson-θ (θ = 1.4) decay numerically (Bathe, Finite Element Procedures,
    # Fig. 9.3: amplitude decay of several percent per cycle at Δt/T ≈ 0.08).
    omega = 1.0
    dt = 0.5
    steps = round(10 * 2 * np.pi / dt)
    newmark = run(NewmarkBeta(dt), omega, 0.0, 0.0, dt, steps, u0=1.0)
    houbolt = run(Houbolt(dt), omega, 0.0, 0.0, dt, steps, u0=1.0)
    wilson = run(WilsonTheta(dt), omega, 0.0, 0.0, dt, steps, u0=1.0)
    tail = slice(-20, None)
    assert np.max(np.abs(newmark[tail])) == pytest.approx(1.0, abs=1e-3)
    assert np.max(np.abs(houbolt[tail])) < 0.5
    assert np.max(np.abs(wilson[tail])) < 0.9
