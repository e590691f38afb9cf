"""Input shaping (Singer & Seering): ZV and ZVD shapers for one lightly damped mode.

A shaper is a train of impulses (amplitudes A_k summing to 1, times t_k) convolved with a
reference command; for a mode of natural frequency omega and damping ratio zeta, with
K = exp(-zeta pi / sqrt(1 - zeta^2)) and the half damped period T = pi / (omega sqrt(1 - zeta^2)):

- ZV:  A = (1, K) / (1 + K),            t = (0, T)       zero residual vibration at omega;
- ZVD: A = (1, 2K, K^2) / (1 + K)^2,    t = (0, T, 2T)   also zero slope in omega (robust to
  frequency error), at twice the delay.

The slosh mode of a thrusting vehicle is a pendulum in the thrust acceleration a: omega =
sqrt(a / l) for a rod of length l (``pendulum_frequency``).
"""

from __future__ import annotations

import math

import numpy as np

SHAPERS = ("none", "zv", "zvd")


def impulses(shaper: str, omega: float, zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """(amplitudes, times [s]) of a shaper for a mode of ``omega`` [rad/s] and damping ``zeta``."""
    if shaper not in SHAPERS:
        raise ValueError(f"shaper: must be one of {SHAPERS} (got {shaper!r})")
    if shaper == "none":
        return np.ones(1), np.zeros(1)
    if not (omega > 0.0 and math.isfinite(omega)):
        raise ValueError(f"shaper: the mode frequency must be finite and > 0 (got {omega!r} rad/s)")
    if not 0.0 <= zeta < 1.0:
        raise ValueError(f"shaper: the damping ratio must be in [0, 1) (got {zeta!r})")
    root = math.sqrt(1.0 - zeta * zeta)
    k = math.exp(-zeta * math.pi / root)
    half = math.pi / (omega * root)
    if shaper == "zv":
        return np.array([1.0, k]) / (1.0 + k), np.array([0.0, half])
    return np.array([1.0, 2.0 * k, k * k]) / (1.0 + k) ** 2, np.array([0.0, half, 2.0 * half])


def pendulum_frequency(acceleration: float, length: float) -> float:
    """sqrt(a / l) [rad/s]: a pendulum of rod ``length`` in the thrust ``acceleration``."""
    return math.sqrt(acceleration / length)
