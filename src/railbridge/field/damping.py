"""Damping and frequency from free vibration (thesis Section 3.7.4.1, Eq. 3.3-3.4)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike
from scipy.signal import butter, filtfilt, find_peaks

from railbridge.errors import InputError


def beam_frequency(
    mode: int,
    length: float,
    elastic_modulus: float,
    moment_of_inertia: float,
    weight_per_length: float,
    gravity: float,
) -> float:
    """Eq. 3.3: ``f_n = (n²π / 2L²) √(E I g / w)`` (Hz) of a simply supported chord."""
    return (mode**2 * math.pi / (2.0 * length**2)) * math.sqrt(
        elastic_modulus * moment_of_inertia * gravity / weight_per_length
    )


def logarithmic_decrement_damping(signal: ArrayLike, time_step: float) -> tuple[float, float]:
    """Damping ratio and frequency of a free-vibration record (Eq. 3.4 a-d).

    The peak-to-trough heights ``U_1 ... U_n`` of successive cycles (insensitive to a zero
    offset of the channel) give ``δ = ln(U_1/U_n)/(n - 1)`` and ``ξ = δ / √(4π² + δ²)``
    (``≈ δ/2π``, Eq. 3.4 a); the frequency is the reciprocal of the mean period between
    peaks (Eq. 3.4 b).
    """
    x = np.asarray(signal, dtype=float)
    peaks, _ = find_peaks(x)
    troughs, _ = find_peaks(-x)
    heights = []
    used = []
    for peak in peaks:
        following = troughs[troughs > peak]
        if following.size:
            heights.append(x[peak] - x[following[0]])
            used.append(peak)
    if len(heights) < 3:
        raise InputError("signal", f"{len(heights)} cycles", "a free vibration of 3 or more cycles")
    cycles = len(heights) - 1
    delta = math.log(heights[0] / heights[-1]) / cycles
    ratio = delta / math.sqrt(4.0 * math.pi**2 + delta**2)
    period = (used[-1] - used[0]) * time_step / cycles
    return ratio, 1.0 / period


def dominant_frequency(signal: ArrayLike, time_step: float, highest: float | None = None) -> float:
    """The frequency (Hz) of the largest peak of the amplitude spectrum (Hann window),
    optionally looking only below ``highest`` Hz."""
    x = np.asarray(signal, dtype=float)
    x = (x - x.mean()) * np.hanning(x.size)
    spectrum = np.abs(np.fft.rfft(x, n=8 * x.size))
    frequencies = np.fft.rfftfreq(8 * x.size, d=time_step)
    usable = frequencies > 0.0
    if highest is not None:
        usable &= frequencies <= highest
    index = np.flatnonzero(usable)[int(np.argmax(spectrum[usable]))]
    return float(frequencies[index])


def fundamental_damping(
    signal: ArrayLike, time_step: float, highest: float = 60.0, cycles: int = 6
) -> tuple[float, float]:
    """Damping ratio and frequency of the fundamental mode in a free-vibration record.

    The fundamental is the largest spectral peak below ``highest`` Hz; the record is
    band-passed around it (0.6 to 1.6 times, zero-phase Butterworth, so that noise and the
    higher modes, which a lumped span keeps ringing, do not make false peaks) and its first
    ``cycles`` cycles are reduced by :func:`logarithmic_decrement_damping`.
    """
    x = np.asarray(signal, dtype=float)
    if x.size < 16:
        raise InputError("signal", f"{x.size} samples", "a free vibration of 16 or more samples")
    frequency = dominant_frequency(x, time_step, highest)
    period = round(1.0 / (frequency * time_step))
    if period * (cycles + 2) > x.size:
        raise InputError(
            "signal",
            f"{x.size * time_step:.3g} s at {frequency:.3g} Hz",
            f"a free vibration of {cycles + 2} or more cycles of its dominant frequency",
        )
    nyquist = 0.5 / time_step
    low, high = 0.6 * frequency / nyquist, min(1.6 * frequency / nyquist, 0.99)
    b, a = butter(2, [low, high], btype="bandpass")
    filtered = filtfilt(b, a, x)
    # Skip the filter's start-up (one period) and keep the requested cycles.
    window = filtered[period : period * (cycles + 2)]
    return logarithmic_decrement_damping(window, time_step)
