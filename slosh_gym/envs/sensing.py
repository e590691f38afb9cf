"""Optional sensor realism of the env kernels: rate-gyro noise and a random-walk bias (off unless
the task's ``gyro`` section sets them).
"""

from __future__ import annotations

import math

import numpy as np

from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.jit import inline

# The gyro noise is a counter-based generator: sample n of an episode is splitmix64 (Steele, Lea
# and Flood 2014) of key + (n + 1) * golden, a function of the episode's key (drawn from the env's
# seeded generator at reset) and of the step alone, so it is the same in a single env, in any row
# of a batch and when a state is evaluated twice.
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1, _MIX2 = np.uint64(0xBF58476D1CE4E5B9), np.uint64(0x94D049BB133111EB)
_S11, _S27, _S30, _S31 = np.uint64(11), np.uint64(27), np.uint64(30), np.uint64(31)
_UNIFORMS_PER_STEP = np.uint64(8)  # white noise: uniforms 0-3, bias increments: 4-7
_WHITE, _WALK = np.uint64(0), np.uint64(4)


@inline
def noise_uniform(key, n):
    """Uniform sample n of stream ``key`` (both uint64), in (0, 1]: never 0, so the Box-Muller
    logarithm stays finite (the top word rounds to 1.0, a radius of 0)."""
    z = key + (n + np.uint64(1)) * _GOLDEN
    z = (z ^ (z >> _S30)) * _MIX1
    z = (z ^ (z >> _S27)) * _MIX2
    z = z ^ (z >> _S31)
    return (float(z >> _S11) + 0.5) * (1.0 / 9007199254740992.0)


@inline
def noise_normals(ep, slot):
    """Three standard normals of this step's uniforms from ``slot`` (Box-Muller on two pairs)."""
    key = np.uint64(ep.gyro_key)
    n = np.uint64(ep.step) * _UNIFORMS_PER_STEP + slot
    r1 = math.sqrt(-2.0 * math.log(noise_uniform(key, n)))
    a1 = 2.0 * math.pi * noise_uniform(key, n + np.uint64(1))
    r2 = math.sqrt(-2.0 * math.log(noise_uniform(key, n + np.uint64(2))))
    a2 = 2.0 * math.pi * noise_uniform(key, n + np.uint64(3))
    return r1 * math.cos(a1), r1 * math.sin(a1), r2 * math.cos(a2)


@inline
def walk_gyro_bias(t, ep):
    """One step of the gyro bias's random walk (after apply_action counted the step)."""
    if t.gyro_walk > 0.0:
        v.store3(ep.gyro_bias, 0, v.add(v.load3(ep.gyro_bias, 0), v.scale(t.gyro_walk, noise_normals(ep, _WALK))))


@inline
def measured_rate(t, ep, omega):
    """The rate gyros' omega_BN_B: the true rate plus the bias and this step's white noise."""
    if t.gyro_noise == 0.0 and t.gyro_walk == 0.0:
        return omega
    return v.add(v.add(omega, v.load3(ep.gyro_bias, 0)), v.scale(t.gyro_noise, noise_normals(ep, _WHITE)))
