"""Field-test reduction (thesis Chapters 3 and 5): records and channel maps, the reduction of a
train pass (per-wheel DLF, impact, rigid-body movement, net displacement, DDF, stress,
damping), calibration and track moduli, design formulas, statistics, the static moving-load
analysis. Never calls the solver; the thesis's own tables are in :mod:`railbridge.thesis`."""
