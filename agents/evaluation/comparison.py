"""Paired comparisons on replayed episodes: the metrics a task is judged on (``headline_metrics``)
and controller/controller tables. ``paired_table`` turns two runs' per-episode metrics into
ratios with paired 95 % CIs (``agents.evaluation.stats``); the slosh/rigid comparison builds on
it (``agents.evaluation.rigid_reference``).

A settling time that never came counts as the time that was left: the episode's duration for
``settling_time_s``, the manoeuvre's segment (to the next manoeuvre or the end) for a
manoeuvre's settling time (lower bounds of the true values).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from agents.evaluation.stats import PairedRatio, paired_ratio
from agents.runs.envs import make_batch

# the metrics a task is judged on, headline first. What a burn pays for is the delta-V lost to thrust
# misalignment (``delta_v_loss``, the share of the delta-V gained that did not go along the commanded
# direction), so it heads every task with an engine; then settling and the final error
BURN_METRICS = ("delta_v_loss", "settling_time_s", "final_error_deg", "delta_v_direction_error_deg",
                "rms_error_deg", "propellant_used_kg")
STEERING_METRICS = ("delta_v_loss", "manoeuvre_settling_time_s", "final_error_deg", "manoeuvre_residual_error_deg",
                    "propellant_used_kg")
PITCH_METRICS = ("delta_v_loss", "programme_rms_error_deg", "programme_peak_error_deg", "final_error_deg",
                 "propellant_used_kg")
HEADLINE_METRICS = {
    "SloshGym/Pointing-v0": ("settling_time_s", "rms_error_deg", "final_error_deg", "propellant_used_kg"),
    "SloshGym/Burn-v0": BURN_METRICS,
    "SloshGym/Burn-v1": BURN_METRICS,
    "SloshGym/Burn-v2": BURN_METRICS,
    "SloshGym/ThrustSteering-v0": STEERING_METRICS,
    "SloshGym/ThrustSteering-v1": STEERING_METRICS,
    "SloshGym/PitchProgram-v0": PITCH_METRICS,
    "SloshGym/PitchProgram-v1": PITCH_METRICS,
    # the error is the nutation angle; what ANC is judged on is the propellant it takes to keep it small
    "SloshGym/SpinNutation-v0": ("propellant_used_kg", "rms_error_deg", "final_error_deg"),
    "SloshGym/SpinNutationBurn-v0": ("propellant_used_kg", "rms_error_deg", "final_error_deg"),
}
DEFAULT_METRICS = ("settling_time_s", "rms_error_deg", "final_error_deg", "propellant_used_kg")


def headline_metrics(env_id: str) -> tuple[str, ...]:
    """The metrics a table reports for ``env_id`` (its headline metric first)."""
    return HEADLINE_METRICS.get(env_id, DEFAULT_METRICS)


@dataclass(frozen=True)
class Horizons:
    """What a settling time that never came counts as: the episode's duration (steps x
    control_period), or manoeuvre k's segment length ``segments[k - 1]`` [s]."""

    control_period: float
    segments: tuple[float, ...] = ()

    @classmethod
    def of(cls, task: Any) -> Horizons:
        if task.steering is None:
            return cls(task.control_period)
        starts = [m.time for m in task.steering.manoeuvres]
        ends = [*starts[1:], task.burn.duration]
        return cls(task.control_period, tuple(b - a for a, b in zip(starts, ends, strict=True)))

    @classmethod
    def for_env(cls, env_id: str, env_kwargs: dict[str, Any] | None = None) -> Horizons:
        """The horizons of ``env_id``'s task as ``env_kwargs`` configure it."""
        env = make_batch(env_id, 1, env_kwargs)
        horizons = cls.of(env.task)
        env.close()
        return horizons


def metric_values(rows: list[dict[str, Any]], key: str, horizons: Horizons) -> np.ndarray:
    """One metric per episode, with settling times that never came replaced (``Horizons``)."""
    if key == "manoeuvre_settling_time_s" and horizons.segments:
        per = [metric_values(rows, f"settling_time_m{k}_s", horizons) for k in range(1, len(horizons.segments) + 1)]
        return np.mean(per, axis=0)
    values = np.array([row.get(key, math.nan) for row in rows], dtype=float)  # NaN: a manoeuvre never reached
    if key == "settling_time_s":
        values = np.where(np.isnan(values), np.array([r["length"] for r in rows]) * horizons.control_period, values)
    elif key.startswith("settling_time_m") and horizons.segments:
        values = np.where(np.isnan(values), horizons.segments[int(key[len("settling_time_m"):-2]) - 1], values)
    return values


def paired_table(a: list[dict[str, Any]], b: list[dict[str, Any]], metrics: tuple[str, ...],
                 horizons: Horizons) -> dict[str, PairedRatio]:
    """Per metric, mean(a) / mean(b) over the paired episodes (rows matched by seed); a metric
    that is 0 in every episode of b (e.g. propellant under torque actuation) has no ratio."""
    seeds_a, seeds_b = [r["seed"] for r in a], [r["seed"] for r in b]
    if seeds_a != seeds_b:
        raise ValueError(f"paired_table: the runs must cover the same seeds in the same order "
                         f"(got {seeds_a[:3]}... and {seeds_b[:3]}...)")
    table = {}
    for m in metrics:
        if m in a[0]:
            values_b = metric_values(b, m, horizons)
            if values_b.any():
                table[m] = paired_ratio(metric_values(a, m, horizons), values_b)
    return table
