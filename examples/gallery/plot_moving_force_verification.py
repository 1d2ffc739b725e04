"""
A moving force against Frýba's series
=====================================

The classic verification problem: a constant force crossing a simply supported beam (25 m,
``EI = 8e9 N m²``, 10 t/m, so ``f₁ = 2.24 Hz``) at Frýba's speed parameter
``α = πV/(ω₁L) = 0.5``. railbridge's lumped span (80 segments) is compared with the modal
series of Frýba (1972, §1.3), computed independently in
:func:`railbridge.verification.references.moving_force_midspan`.
"""

import matplotlib.pyplot as plt
import numpy as np

from railbridge.verification import cases

span = cases.beam()
response = cases.run_forces(span, alpha=0.5)
ours = cases.beam_midspan(response)
reference = cases.fryba_midspan(span, response)

static = cases.FORCE * cases.LENGTH**3 / (48.0 * cases.EI)
print(
    f"dynamic amplification: railbridge {ours.max() / static:.5f}, "
    f"Frýba {reference.max() / static:.5f}"
)
print(
    f"largest difference over the history: "
    f"{np.abs(ours - reference).max() / static:.2e} of the static deflection"
)

# %%
# The two midspan histories lie on top of each other, during the crossing and in the free
# vibration after the force has left (at ``V t / L = 1``):

figure, axes = plt.subplots(figsize=(6, 3.5))
x = response.scenario.speed * response.time / cases.LENGTH
axes.plot(x, ours / static, label="railbridge, 80 segments")
axes.plot(x, reference / static, "k:", label="Frýba's series, 60 modes")
axes.axvline(1.0, color="grey", linewidth=0.6)
axes.set_xlabel("V t / L")
axes.set_ylabel("u(L/2) / (P L³ / 48 EI)")
axes.invert_yaxis()
axes.legend()
figure.tight_layout()
