"""
A crossing of the open-deck span S2 at 50 mph
=============================================

Test train no. 2 (a locomotive and three cars) crosses the open-deck span S2 at 50 mph, the
last row of the thesis's Tables 4.3-4.8. The midspan histories of both chords show the
passage of each truck; the dashed line is the static (influence-line) displacement under the
same rolling wheel weights, against which the dynamic displacement factor is measured.
"""

from railbridge import Scenario, simulate
from railbridge.io.units import to_si
from railbridge.presets import load_span, load_train

scenario = Scenario(
    span=load_span("uppal1990-open-deck-s2"),
    train=load_train("uppal1990-test-train-2"),
    speed=to_si("speed", "50 mph", "speed"),
)
response = simulate(scenario)

# %%
# The engineering numbers of the run (Section 4.5.3 j), one value per chord or rail:

summary = response.summary()
print(f"f1 of one chord: {summary.fundamental_frequency_hz:.2f} Hz")
for rail in (0, 1):
    print(
        f"rail {rail + 1}: D_d = {summary.midspan_displacement_max_m[rail] * 1e3:.2f} mm, "
        f"DDF = {summary.dynamic_displacement_factor[rail]:.3f}, "
        f"DLF = {summary.dynamic_load_factor[rail]:.3f}"
    )

# %%
# Midspan displacement and acceleration of both chords against time (cf. thesis Figures
# 4.10-4.13):

figure = response.plot()

# %%
# Every history is also available as one wide table:

frame = response.to_dataframe()
print(frame.shape)
print(frame.filter(like="vehicle1_").columns.tolist()[:6])
