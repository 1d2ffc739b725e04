"""The force laws of the nonlinear elements (railbridge.assembly.laws), branch by branch.

Every expected value is the law's formula (the module docstring of assembly.laws) worked by
hand for round numbers; the laws are a few floating-point operations, so the tolerances are
round-off (rel 1e-12) unless stated.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from railbridge.assembly.laws import (
    HERTZ,
    LINEAR,
    LINEAR_UNILATERAL,
    ElementLaws,
    contact,
    evaluate,
    wedge,
    wedge_history,
)

K, C, P = 1.0e9, 1.0e5, 1.0e5  # contact stiffness (N/m), damping (N s/m), static load (N)
GH = 5.0e-8  # Hertz's G (m N^-2/3)


def close(a: float, b: float, rel: float = 1e-12) -> bool:
    return math.isclose(a, b, rel_tol=rel, abs_tol=1e-300)


def test_linear_may_pull() -> None:
    # F = P + k δ + c δ̇ = 1e5 + 1e9 (-2e-4) + 1e5 (0.1) = -9e4 (it pulls: a bilateral spring)
    force, slope, viscous = contact(LINEAR, K, C, GH, P, -2e-4, 0.1)
    assert close(force, -9.0e4) and slope == K and viscous == C


def test_unilateral_in_contact() -> None:
    # Hunt–Crossley: F_e = P + k δ = 1e5 - 5e4 = 5e4 > 0; F = F_e (1 + (c/P) δ̇)
    # = 5e4 (1 + 1 x (-0.2)) = 4e4; ∂F/∂δ = k (1 + (c/P) δ̇) = 0.8 k, ∂F/∂δ̇ = (c/P) F_e = 5e4
    force, slope, viscous = contact(LINEAR_UNILATERAL, K, C, GH, P, -5e-5, -0.2)
    assert close(force, 4.0e4) and close(slope, 0.8 * K) and close(viscous, 5.0e4)


def test_unilateral_damping_is_the_given_one_at_the_static_load() -> None:
    # At δ = 0 (F_e = P) the damper's coefficient ∂F/∂δ̇ = (c/P) P = c
    assert close(contact(LINEAR_UNILATERAL, K, C, GH, P, 0.0, 0.3)[2], C)


def test_unilateral_spring_open() -> None:
    # P + k δ = 1e5 - 2e5 < 0: the wheel is off the rail, whatever the rate
    assert contact(LINEAR_UNILATERAL, K, C, GH, P, -2e-4, 5.0) == (0.0, 0.0, 0.0)


def test_unilateral_damper_cannot_pull() -> None:
    # F_e = 5e4 > 0 but 1 + (c/P) δ̇ = 1 - 1.5 < 0: the damped force would pull, so it is 0
    assert contact(LINEAR_UNILATERAL, K, C, GH, P, -5e-5, -1.5) == (0.0, 0.0, 0.0)


def test_hertz_at_static_compression() -> None:
    # δ = 0 is the static state: ((G P^(2/3))/G)^(3/2) = P; slope dF/dδ = 3/2 P^(1/3) / G
    force, slope, viscous = contact(HERTZ, 0.0, 0.0, GH, P, 0.0, 0.0)
    assert close(force, P) and close(slope, 1.5 * P ** (1 / 3) / GH) and viscous == 0.0


def test_hertz_power_law() -> None:
    # compression 8 δ₀ in all (δ = 7 δ₀): F = 8^(3/2) P, slope 3/2 (8 δ₀)^(1/2) / G^(3/2)
    static = GH * P ** (2 / 3)
    force, slope, _ = contact(HERTZ, 0.0, 0.0, GH, P, 7.0 * static, 0.0)
    assert close(force, 8**1.5 * P)
    assert close(slope, 1.5 * math.sqrt(8.0 * static) / GH**1.5)


def test_hertz_with_damping() -> None:
    # at δ = 0 (F_e = P) with δ̇ = 0.1: F = P (1 + (c/P) δ̇) = P + c δ̇ = 1e5 + 1e4, and the
    # damping coefficient there is c
    force, _, viscous = contact(HERTZ, 0.0, C, GH, P, 0.0, 0.1)
    assert close(force, 1.1e5) and close(viscous, C)


def test_hertz_separated() -> None:
    # δ₀ + δ < 0: no contact, no force, no stiffness
    static = GH * P ** (2 / 3)
    assert contact(HERTZ, 0.0, C, GH, P, -1.01 * static, 1.0) == (0.0, 0.0, 0.0)


def test_hertz_damper_cannot_pull() -> None:
    # δ = 0 (F_e = P = 1e5) and 1 + (c/P) δ̇ = 1 - 2 < 0: the damped force would pull, so 0
    assert contact(HERTZ, 0.0, C, GH, P, 0.0, -2.0) == (0.0, 0.0, 0.0)


def test_hertz_damper_is_continuous_at_touchdown() -> None:
    # Hunt–Crossley: the damper scales with F_e, so at touchdown (δ₀ + δ -> 0, δ̇ = 1 m/s)
    # the force goes to 0 from both sides: just in contact, F_e = (1e-9 δ₀ / G)^(3/2) is
    # (1e-9)^(3/2) P = 3.2e-9 P, times 1 + (c/P) δ̇ = 2: 6.3e-9 P, not c δ̇ = 1e5 N.
    static = GH * P ** (2 / 3)
    before = contact(HERTZ, 0.0, C, GH, P, -static * (1 + 1e-9), 1.0)[0]
    after = contact(HERTZ, 0.0, C, GH, P, -static * (1 - 1e-9), 1.0)[0]
    assert before == 0.0 and close(after, 2.0 * (1e-9) ** 1.5 * P, rel=1e-6)


# Wedge law: F_w = F_w0 + k_w s; limits c F_w (compression), -e F_w (extension)
F_W0, K_W, C_R, E_R, K_S = 1.0e4, 1.0e6, 1.0, 0.5, 1.0e8


def test_wedge_sticks() -> None:
    # s = 1e-3, slip = 0.99e-3: trial k_s (s - s_p) = 1e8 * 1e-5 = 1e3, inside
    # [-e F_w, c F_w] = [-5.5e3, 1.1e4] (F_w = 1e4 + 1e6 * 1e-3 = 1.1e4): sticks
    force, slope, slip = wedge(1e-3, 0.99e-3, F_W0, K_W, C_R, E_R, K_S)
    assert close(force, 1.0e3) and slope == K_S and slip == 0.99e-3


def test_wedge_slides_in_compression() -> None:
    # s = 1e-3, slip = 0: trial 1e5 > c F_w = 1.1e4: F = 1.1e4, slope c k_w = 1e6,
    # slip = s - F/k_s = 1e-3 - 1.1e-4
    force, slope, slip = wedge(1e-3, 0.0, F_W0, K_W, C_R, E_R, K_S)
    assert close(force, 1.1e4) and close(slope, 1.0e6) and close(slip, 1e-3 - 1.1e-4)


def test_wedge_slides_in_extension() -> None:
    # s = -1e-3, slip = 0: trial -1e5 < -e F_w = -0.5 (1e4 - 1e3) = -4.5e3: F = -4.5e3,
    # slope 0 (the limit's falling slope is left out by design), slip = s + 4.5e3/k_s
    force, slope, slip = wedge(-1e-3, 0.0, F_W0, K_W, C_R, E_R, K_S)
    assert close(force, -4.5e3) and slope == 0.0 and close(slip, -1e-3 + 4.5e-5)


def test_wedge_control_springs_cannot_pull() -> None:
    # s = -2e-2: F_w0 + k_w s = 1e4 - 2e4 < 0, so F_w = 0, both limits 0: no friction
    force, slope, slip = wedge(-2e-2, 0.0, F_W0, K_W, C_R, E_R, K_S)
    assert force == 0.0 and slope == 0.0 and slip == -2e-2


def test_wedge_return_map_is_exact_for_any_increment() -> None:
    # A monotone stroke 0 -> 2 mm at constant control ends on the compression limit c F_w0
    # with slip s - c F_w0 / k_s, whether taken in one step or in a thousand.
    laws = ElementLaws(
        HERTZ, *(np.zeros(0),) * 4, np.array([F_W0]), np.zeros(1), np.array([C_R]),
        np.array([E_R]), np.array([K_S]),
    )  # fmt: skip
    fine = wedge_history(laws, np.linspace(0.0, 2e-3, 1001)[:, None])[-1, 0]
    coarse = wedge(2e-3, 0.0, F_W0, 0.0, C_R, E_R, K_S)
    assert close(fine, C_R * F_W0) and close(coarse[0], C_R * F_W0)
    assert close(coarse[2], 2e-3 - C_R * F_W0 / K_S)


def test_evaluate_wheels_then_wedges() -> None:
    # One linear wheel (F - P = k δ + c δ̇ = 1e9 * 1e-5 + 1e5 * 0.01 = 1.1e4; tangent
    # k + rate_factor c = 1e9 + 1e3 * 1e5) and one sticking wedge (force k_s (s - s_p) = 1e3).
    laws = ElementLaws(
        LINEAR, np.array([K]), np.array([C]), np.array([GH]), np.array([P]),
        np.array([F_W0]), np.array([K_W]), np.array([C_R]), np.array([E_R]), np.array([K_S]),
    )  # fmt: skip
    force, tangent, slip = np.zeros(2), np.zeros(2), np.zeros(1)
    stroke = np.array([1e-5, 1e-3])
    evaluate(laws, stroke, np.array([0.01, 0.0]), 1e3, np.array([0.99e-3]), force, tangent, slip)
    assert force == pytest.approx([1.1e4, 1.0e3], rel=1e-12)
    assert tangent == pytest.approx([K + 1e3 * C, K_S], rel=1e-12)
    assert slip[0] == 0.99e-3
