"""
DLF and DDF against speed
=========================

The dynamic load factor ``DLF = L_d / L_s`` and the dynamic displacement factor
``DDF = D_d / D_s`` of test train no. 2 on span S2 at a handful of speeds, one crossing per
speed. ``railbridge sweep`` runs the same grid in parallel into a resumable table; for a few
speeds a loop is enough.
"""

import matplotlib.pyplot as plt

from railbridge import Scenario, simulate
from railbridge.io.units import to_si
from railbridge.presets import load_span, load_train

span = load_span("uppal1990-open-deck-s2")
train = load_train("uppal1990-test-train-2")
speeds_mph = [10, 20, 30, 40, 50]
summaries = [
    simulate(
        Scenario(span=span, train=train, speed=to_si("speed", f"{mph} mph", "speed"))
    ).summary()
    for mph in speeds_mph
]

for mph, summary in zip(speeds_mph, summaries, strict=True):
    dlf = summary.dynamic_load_factor
    ddf = summary.dynamic_displacement_factor
    print(f"{mph:3d} mph  DLF {dlf[0]:.3f} {dlf[1]:.3f}   DDF {ddf[0]:.3f} {ddf[1]:.3f}")

# %%
# One panel per factor, one line per rail (rail 1 is the thesis's left rail):

figure, (top, bottom) = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
for rail, style in ((0, "o-"), (1, "s--")):
    top.plot(
        speeds_mph,
        [s.dynamic_load_factor[rail] for s in summaries],
        style,
        label=f"rail {rail + 1}",
    )
    bottom.plot(
        speeds_mph,
        [s.dynamic_displacement_factor[rail] for s in summaries],
        style,
        label=f"chord {rail + 1}",
    )
top.set_ylabel("DLF")
bottom.set_ylabel("DDF")
bottom.set_xlabel("speed (mph)")
top.legend()
bottom.legend()
figure.tight_layout()
