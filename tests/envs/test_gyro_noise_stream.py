"""The gyro noise's random stream (``slosh_gym.envs.sensing``): uniform n of an episode's key is the
(n + 1)-th output of splitmix64 seeded with that key, and each step's white noise and bias increments
are Box-Muller normals of disjoint uniforms (white 0-3, walk 4-7 of the step's eight)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from slosh_gym.envs.records import EPISODE
from slosh_gym.envs.sensing import noise_normals, noise_uniform

# the first outputs of splitmix64 (Steele, Lea and Flood 2014) seeded with 0, as published with the
# generator's reference implementation
SPLITMIX64_SEED_0 = (0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4, 0x06C45D188009454F)


def to_unit(word: int) -> float:
    """A 64-bit word to (0, 1] as the module documents: its top 53 bits, plus one half, over 2^53."""
    return ((word >> 11) + 0.5) / 2.0**53


@pytest.mark.parametrize("n", range(3))
def test_uniform_n_of_key_0_is_splitmix64s_output_n_plus_1(n: int) -> None:
    assert noise_uniform(np.uint64(0), np.uint64(n)) == to_unit(SPLITMIX64_SEED_0[n])


def test_uniforms_are_never_zero_so_the_box_muller_radius_is_finite() -> None:
    """The smallest word maps to 2^-54, the largest rounds to exactly 1.0 (a radius of 0)."""
    assert to_unit(0) == 2.0**-54 and to_unit(2**64 - 1) == 1.0
    u = [noise_uniform(np.uint64(key), np.uint64(n)) for key in (0, 1, 2**52, 2**53 - 1) for n in range(50)]
    assert 0.0 < min(u) and max(u) < 1.0


def box_muller(u: list[float]) -> tuple[float, float, float]:
    r1, r2 = math.sqrt(-2.0 * math.log(u[0])), math.sqrt(-2.0 * math.log(u[2]))
    return r1 * math.cos(2.0 * math.pi * u[1]), r1 * math.sin(2.0 * math.pi * u[1]), r2 * math.cos(2.0 * math.pi * u[3])


@pytest.mark.parametrize(("slot", "first"), [(0, 0), (4, 4)])
def test_a_steps_normals_use_their_own_four_of_its_eight_uniforms(slot: int, first: int) -> None:
    """White noise (slot 0) and the bias walk (slot 4) of step s draw uniforms 8 s + 0..3 and 8 s + 4..7:
    no uniform feeds two normals."""
    ep = np.zeros(1, dtype=EPISODE)[0]
    ep["gyro_key"], ep["step"] = 12345.0, 7
    u = [noise_uniform(np.uint64(12345), np.uint64(8 * 7 + first + j)) for j in range(4)]
    assert noise_normals(ep, np.uint64(slot)) == pytest.approx(box_muller(u), rel=1e-14)
