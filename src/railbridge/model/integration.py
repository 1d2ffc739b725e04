"""The generalized-α family of step rules (Chung and Hulbert 1993), with HHT and Newmark.

A frozen description of the rule; the step itself is taken in :mod:`railbridge.solve.coupled_loop`.

Equilibrium is enforced at intermediate instants: for ``M z̈ + C ż + K z = f``,

    (1-α_m) M a_{n+1} + α_m M a_n + (1-α_f) g_{n+1} + α_f g_n = (1-α_f) f_{n+1} + α_f f_n,

with ``g = K z + C ż`` the internal force (weighting the *forces*, as Hilber, Hughes and Taylor
did for systems whose matrices change, here because the wheels move), and Newmark's
relations ``z_{n+1} = z_n + Δt v_n + Δt²((½-β) a_n + β a_{n+1})``,
``v_{n+1} = v_n + Δt((1-γ) a_n + γ a_{n+1})``.

* :meth:`GeneralizedAlpha.from_spectral_radius`: ``α_m = (2ρ∞-1)/(ρ∞+1)``, ``α_f =
  ρ∞/(ρ∞+1)``, ``γ = ½ - α_m + α_f``, ``β = ¼(1 - α_m + α_f)²`` (Chung and Hulbert, "A time
  integration algorithm for structural dynamics with improved numerical dissipation: the
  generalized-α method", *J. Appl. Mech.* 60, 1993, Eq. 25 and 17): second order,
  unconditionally stable, and ``ρ∞`` is the amplification of the highest, unresolved
  frequencies (1: none damped; 0: annihilated in one step), with the least damping of the
  low ones for that ``ρ∞``.
* :meth:`GeneralizedAlpha.hht`: ``α_m = 0``, ``α_f = α`` in ``[0, ⅓]``, ``γ = ½ + α``,
  ``β = ¼(1+α)²`` (Hilber, Hughes and Taylor, *Earthquake Eng. Struct. Dyn.* 5, 1977).
* :meth:`GeneralizedAlpha.newmark`: ``α_m = α_f = 0`` (average acceleration for
  ``β = ¼, γ = ½``).
"""

from __future__ import annotations

from dataclasses import dataclass

from railbridge.errors import InputError


@dataclass(frozen=True)
class GeneralizedAlpha:
    """Parameters of a generalized-α step rule (module docstring)."""

    alpha_m: float
    alpha_f: float
    beta: float
    gamma: float
    name: str = "generalized-alpha"

    def __post_init__(self) -> None:
        if not (self.alpha_m <= self.alpha_f <= 0.5):
            raise InputError(
                "integrator", (self.alpha_m, self.alpha_f), "alpha_m <= alpha_f <= 1/2 (stable)"
            )
        if not self.gamma >= 0.5:
            raise InputError("integrator.gamma", self.gamma, "1/2 or more")
        if not self.beta >= 0.25 + 0.5 * (self.alpha_f - self.alpha_m):
            raise InputError(
                "integrator.beta",
                self.beta,
                "at least 1/4 + (alpha_f - alpha_m)/2 (unconditional stability)",
            )

    @classmethod
    def from_spectral_radius(cls, spectral_radius: float = 0.8) -> GeneralizedAlpha:
        """Chung and Hulbert's optimal parameters for the high-frequency radius ``ρ∞``."""
        rho = float(spectral_radius)
        if not 0.0 <= rho <= 1.0:
            raise InputError("spectral_radius", spectral_radius, "a number from 0 to 1")
        alpha_m = (2.0 * rho - 1.0) / (rho + 1.0)
        alpha_f = rho / (rho + 1.0)
        gamma = 0.5 - alpha_m + alpha_f
        return cls(alpha_m, alpha_f, 0.25 * (1.0 - alpha_m + alpha_f) ** 2, gamma)

    @classmethod
    def hht(cls, alpha: float = 0.1) -> GeneralizedAlpha:
        """Hilber–Hughes–Taylor with ``α`` from 0 (Newmark) to ⅓ (most dissipative)."""
        if not 0.0 <= alpha <= 1.0 / 3.0:
            raise InputError("alpha", alpha, "a number from 0 to 1/3")
        return cls(0.0, alpha, 0.25 * (1.0 + alpha) ** 2, 0.5 + alpha, "hht")

    @classmethod
    def newmark(cls, beta: float = 0.25, gamma: float = 0.5) -> GeneralizedAlpha:
        """Newmark's rule (average acceleration by default)."""
        return cls(0.0, 0.0, beta, gamma, "newmark")

    @property
    def spectral_radius(self) -> float:
        """``ρ∞`` for the generalized-α family's parameters (``(1+α_m-α_f)`` form)."""
        return (1.0 + self.alpha_m - self.alpha_f) / (1.0 - self.alpha_m + self.alpha_f)
