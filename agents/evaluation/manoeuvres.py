"""Metrics of a steering episode: per manoeuvre (SloshGym/ThrustSteering-v0) and over a pitch
programme (SloshGym/PitchProgram-v0).

The whole-episode RMS error of a steering task is dominated by the commanded steps
themselves; what slosh changes is how fast the error settles after each step and what error
is left before the next one. Manoeuvre k's segment runs from the step at which it starts
(``info["manoeuvre"]`` becomes k) to the step before manoeuvre k + 1 starts (or the end):

- settling time: from the segment's start to the first sample after which the error stays
  <= ``tol_deg`` to the end of the segment (NaN if the segment ends above it);
- residual error: RMS of the error over the segment's last ``window_s`` seconds.

A pitch programme (manoeuvres that are constant-rate ramps, ``duration`` > 0) is judged while it
runs: the RMS and the peak of the thrust-axis error from the start of the first ramp (the
first sample with ``info["manoeuvre"]`` >= 1) to the end of the episode. A thrust-axis error
theta wastes 1 - cos(theta) ~ theta^2 / 2 of the thrust, so RMS^2 / 2 is the programme's
steering loss.
"""

from __future__ import annotations

from typing import Any

import numpy as np

RESIDUAL_WINDOW_S = 5.0
PROGRAMME_METRICS = ("programme_rms_error_deg", "programme_peak_error_deg")


def is_programme(task: Any) -> bool:
    """Whether the task's commanded direction follows a programme of ramps (a manoeuvre with a duration)."""
    return task.steering is not None and any(m.duration > 0.0 for m in task.steering.manoeuvres)


def programme_metrics(error_deg: np.ndarray, manoeuvre: np.ndarray) -> dict[str, float]:
    """RMS and peak error [deg] from the first sample of the first manoeuvre to the end (NaN
    if no manoeuvre started); ``error_deg`` and ``manoeuvre`` per sample."""
    running = np.asarray(error_deg)[np.asarray(manoeuvre) >= 1]
    if running.size == 0:
        return dict.fromkeys(PROGRAMME_METRICS, float("nan"))
    rms, peak = float(np.sqrt(np.mean(running ** 2))), float(np.max(running))
    return dict(zip(PROGRAMME_METRICS, (rms, peak), strict=True))


def manoeuvre_metrics(error_deg: np.ndarray, manoeuvre: np.ndarray, dt: float, tol_deg: float,
                      window_s: float = RESIDUAL_WINDOW_S) -> tuple[list[float], list[float]]:
    """(settling time [s], residual error [deg]) of each manoeuvre started in the episode;
    ``error_deg`` and ``manoeuvre`` are per sample (sample 0 is the reset), ``dt`` apart."""
    if window_s <= 0.0:
        raise ValueError(f"window_s: must be > 0 (got {window_s})")
    settling, residual = [], []
    for k in range(1, int(np.max(manoeuvre, initial=0)) + 1):
        segment = np.asarray(error_deg)[np.asarray(manoeuvre) == k]
        if segment.size == 0:
            continue
        outside = np.flatnonzero(segment > tol_deg)
        if outside.size == 0:
            settling.append(0.0)
        elif outside[-1] == segment.size - 1:
            settling.append(float("nan"))
        else:
            settling.append(float((outside[-1] + 1) * dt))
        tail = segment[-max(1, round(window_s / dt)):]
        residual.append(float(np.sqrt(np.mean(tail ** 2))))
    return settling, residual
