"""Field-test reduction (thesis Chapters 3 and 5): calibration, track moduli, damping,
design formulas. Never calls the solver."""
