"""
Running a scenario file
=======================

A scenario file is TOML with a unit on every dimensional value (see the scenario format
page). This one, ``examples/approach-dip.toml``, puts a 10 mm dip in both rails just before
span S2 and runs test train no. 2 over it at 50 mph; the command line does the same with
``railbridge run examples/approach-dip.toml``.
"""

from dataclasses import replace
from pathlib import Path

import matplotlib.pyplot as plt

from railbridge import simulate
from railbridge.io.scenario_file import load_scenario
from railbridge.model import RailProfile

try:
    here = Path(__file__).resolve().parent
except NameError:  # sphinx-gallery runs each script in its own folder, without __file__
    here = Path.cwd()
path = here.parent / "approach-dip.toml"
print(path.read_text(encoding="utf-8"))

# %%
# Load it, run it, and run the same crossing on a level rail for comparison:

scenario = load_scenario(path)
dipped = simulate(scenario)
level = simulate(replace(scenario, rail_profile=RailProfile()))
for name, response in (("approach dip", dipped), ("level rail", level)):
    summary = response.summary()
    print(
        f"{name:13s} DLF {summary.dynamic_load_factor[0]:.3f}  "
        f"DDF {summary.dynamic_displacement_factor[0]:.3f}"
    )

# %%
# The dip sets the locomotive bouncing before it reaches the span (bounce positive
# downward, time 0 when the first axle reaches the entry support):

figure, axes = plt.subplots(figsize=(6, 3.5))
for name, response in (("approach dip", dipped), ("level rail", level)):
    axes.plot(response.time, response.vehicle_displacement[:, 0, 0] * 1e3, label=name)
axes.set_xlabel("time (s)")
axes.set_ylabel("locomotive bounce (mm, down)")
axes.invert_yaxis()
axes.legend()
figure.tight_layout()
