"""The Euler–Bernoulli beam element with Hermite cubic shape functions.

Degrees of freedom of an element of length ``h`` from node ``a`` to node ``b``: ``(w_a, θ_a,
w_b, θ_b)``, deflection downward positive and rotation ``θ = dw/dx``. Within the element
(``ξ = (x - x_a)/h`` from 0 to 1) the deflection is ``w(x) = N(ξ)·(w_a, θ_a, w_b, θ_b)`` with
the Hermite cubics

    N₁ = 1 - 3ξ² + 2ξ³,  N₂ = h(ξ - 2ξ² + ξ³),  N₃ = 3ξ² - 2ξ³,  N₄ = h(ξ³ - ξ²),

which interpolate any cubic exactly, so that a beam loaded only at its nodes is solved
exactly. The stiffness, consistent mass and Winkler-foundation matrices are the integrals
``∫ EI N'' N''ᵀ dx``, ``∫ m N Nᵀ dx`` and ``∫ k N Nᵀ dx`` (Przemieniecki, *Theory of Matrix
Structural Analysis*, 1968, Eq. 5.116 and 11.32; Cook et al., *Concepts and Applications of
Finite Element Analysis*, 4th ed., 2002, Sec. 2.4 and 11.3).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]


def stiffness(flexural_rigidity: float, length: float) -> Array:
    """``(4, 4)``: the element stiffness ``EI/h³ [[12, 6h, -12, 6h], ...]``."""
    h = length
    k = np.array(
        [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
        ]
    )
    return np.asarray(flexural_rigidity / h**3 * k, dtype=float)


def consistent_mass(mass_per_length: float, length: float) -> Array:
    """``(4, 4)``: the consistent mass ``m h/420 [[156, 22h, 54, -13h], ...]``.

    The same matrix scaled by a Winkler modulus ``k`` in place of ``m`` is the stiffness of
    an elastic foundation under the element (:func:`foundation_stiffness`).
    """
    h = length
    m = np.array(
        [
            [156.0, 22.0 * h, 54.0, -13.0 * h],
            [22.0 * h, 4.0 * h * h, 13.0 * h, -3.0 * h * h],
            [54.0, 13.0 * h, 156.0, -22.0 * h],
            [-13.0 * h, -3.0 * h * h, -22.0 * h, 4.0 * h * h],
        ]
    )
    return np.asarray(mass_per_length * h / 420.0 * m, dtype=float)


def lumped_mass(mass_per_length: float, length: float) -> Array:
    """``(4, 4)``: half the element's mass at each node, no rotary inertia."""
    return np.diag([0.5 * mass_per_length * length, 0.0, 0.5 * mass_per_length * length, 0.0])


def foundation_stiffness(modulus: float, length: float) -> Array:
    """``(4, 4)``: ``∫ k N Nᵀ dx`` of a Winkler foundation of modulus ``k`` (N/m per m)."""
    return consistent_mass(modulus, length)


def shape_functions(xi: ArrayLike, length: ArrayLike, derivative: int = 0) -> Array:
    """``(..., 4)``: the Hermite cubics or their ``derivative``-th ``x``-derivative at ``ξ``.

    ``length`` is the element length ``h``: one value, or one per ``ξ``.

    ``derivative`` 0 gives the deflection weights, 1 the slope, 2 the curvature (a bending
    moment is ``EI w''``) and 3 the derivative of the curvature (a shear is ``-EI w'''``).
    """
    x = np.asarray(xi, dtype=float)
    h = np.asarray(length, dtype=float)
    if derivative == 0:
        columns = (
            1.0 - 3.0 * x**2 + 2.0 * x**3,
            h * (x - 2.0 * x**2 + x**3),
            3.0 * x**2 - 2.0 * x**3,
            h * (x**3 - x**2),
        )
    elif derivative == 1:
        columns = (
            (-6.0 * x + 6.0 * x**2) / h,
            1.0 - 4.0 * x + 3.0 * x**2,
            (6.0 * x - 6.0 * x**2) / h,
            3.0 * x**2 - 2.0 * x,
        )
    elif derivative == 2:
        columns = (
            (-6.0 + 12.0 * x) / h**2,
            (-4.0 + 6.0 * x) / h,
            (6.0 - 12.0 * x) / h**2,
            (6.0 * x - 2.0) / h,
        )
    elif derivative == 3:
        one = np.ones_like(x)
        columns = (12.0 / h**3 * one, 6.0 / h**2 * one, -12.0 / h**3 * one, 6.0 / h**2 * one)
    else:
        raise ValueError(f"derivative must be 0 to 3, not {derivative}")
    return np.stack(columns, axis=-1)
