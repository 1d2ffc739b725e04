"""
Reducing a field record (synthetic, with known truth)
=====================================================

railbridge's simulator writes what the thesis's instruments would have recorded as test train
no. 2 crosses span S2 at 30 mph: a shear-load circuit under each rail, an LVDT and an
accelerometer under each chord, in millivolts, with noise. The reduction then recovers each
wheel's dynamic load factor, the midspan displacements and the span's damping from the record
alone, and the truth says how well it did.
"""

import matplotlib.pyplot as plt

from railbridge import Scenario
from railbridge.field.reduce import reduce_record
from railbridge.field.synthetic import synthetic_record
from railbridge.io.units import to_si
from railbridge.presets import load_span, load_train

span = load_span("uppal1990-open-deck-s2")
train = load_train("uppal1990-test-train-2")
speed = to_si("speed", "30 mph", "speed")
synthetic = synthetic_record(
    Scenario(span=span, train=train, speed=speed),
    gauge_position=0.5 * span.length - 0.5 * span.segment_length,
    noise=0.003,
)
result = reduce_record(synthetic.record, synthetic.channels, train, speed, 9.80665, span.length)
print(f"{len(result.wheels)} wheel loads, {len(result.channels)} channels reduced")
for line in result.problems:
    print("problem:", line)

# %%
# Each wheel's DLF as read from the load circuits, against the truth of the simulation:

truth = {(w["vehicle"] + 1, w["axle"] + 1, w["rail"]): w["dlf"] for w in synthetic.truth["wheels"]}
reduced = [row["dlf"] for row in result.wheels]
expected = [truth[(row["vehicle"], row["axle"], row["rail"])] for row in result.wheels]
worst = max(abs(r - e) / e for r, e in zip(reduced, expected, strict=True))
print(f"largest relative error of a per-wheel DLF: {worst:.2%}")

(accelerometer,) = [c for c in result.channels if c["channel"] == "acc_L"]
print(
    f"damping ratio: reduced {accelerometer['damping_ratio']:.4f}, "
    f"true {synthetic.truth['damping_ratio']:.4f}"
)

figure, axes = plt.subplots(figsize=(6, 3.5))
axes.plot(expected, reduced, "o", markersize=4)
line = [min(expected), max(expected)]
axes.plot(line, line, "k-", linewidth=0.6)
axes.set_xlabel("true DLF (simulation)")
axes.set_ylabel("DLF reduced from the record")
figure.tight_layout()
