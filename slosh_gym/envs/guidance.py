"""The guidance of the thrust tasks, compiled: the commanded direction after the task's
manoeuvres (steps or constant-rate ramps about the episode's turn axis) and its angular rate.
"""

from __future__ import annotations

from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.attitude import rotate_about
from slosh_gym.dynamics.jit import inline


@inline
def commanded_direction(t, ep):
    """The commanded direction in N now, and the number of manoeuvres started. Manoeuvre k turns
    it by its angle at its step, or over its ramp by angle * min((step - start) / ramp, 1)."""
    angle = 0.0
    started = 0
    for k in range(t.n_manoeuvres):
        if ep.step >= t.manoeuvre_step[k]:
            n = t.manoeuvre_ramp[k]
            if n == 0:
                angle += t.manoeuvre_angle[k]
            else:
                angle += t.manoeuvre_angle[k] * min((ep.step - t.manoeuvre_step[k]) / n, 1.0)
            started += 1
    d = v.load3(ep.d_N, 0)
    if started == 0:
        return d, started
    return rotate_about(v.load3(ep.turn_axis_N, 0), angle, d), started


@inline
def commanded_rate(t, ep):
    """The guidance's angular rate of the commanded direction in N [rad/s] over the coming
    control period: angle / (ramp period) about ep.turn_axis_N for each ramp under way."""
    rate = 0.0
    for k in range(t.n_manoeuvres):
        n = t.manoeuvre_ramp[k]
        if n > 0 and t.manoeuvre_step[k] <= ep.step < t.manoeuvre_step[k] + n:
            rate += t.manoeuvre_angle[k] / (n * t.period)
    return v.scale(rate, v.load3(ep.turn_axis_N, 0))
