"""An env step allocates nothing in compiled code: the rcs_torque mode's allocator (its torque
matrix, command, throttles and the simplex's arrays) works in the env's scratch
(``actuation.rcs_work_size``), like the RK4 sub-steps and the evaluation. Counted with numba's
runtime statistics, which see every array compiled code allocates, and also count each array
argument a compiled call receives from Python (once per call, whatever the call does)."""

from __future__ import annotations

from collections.abc import Callable, Iterator

import gymnasium as gym
import numba as nb
import numpy as np
import pytest
from numba.core.runtime import _nrt_python, rtsys

import slosh_gym  # noqa: F401
from slosh_gym.allocation import allocate_compiled, iterations, work_size

RCS, PLAIN = "SloshGym/ThrustSteering-v1", "SloshGym/Pointing-v1"


@pytest.fixture
def count_allocations() -> Iterator[Callable[[Callable[[], object]], int]]:
    """Runs a callable and returns how many allocations numba's runtime counted meanwhile."""
    was_on = _nrt_python.memsys_stats_enabled()
    _nrt_python.memsys_enable_stats()

    def count(run: Callable[[], object]) -> int:
        before = rtsys.get_allocation_stats().alloc
        run()
        return rtsys.get_allocation_stats().alloc - before

    yield count
    if not was_on:
        _nrt_python.memsys_disable_stats()


@nb.njit
def _allocate_repeatedly(times, W, command, cost, u, work):
    for _ in range(times):
        allocate_compiled(W, command, cost, iterations(W.shape[0], W.shape[1]), u, work)


def test_the_allocator_allocates_nothing_per_call(count_allocations) -> None:
    """25 calls inside one compiled call cost what one does (its array arguments): the couples of
    a torque command outside the envelope (scaled down, both programmes pivot)."""
    W = np.array([[1.0, -1.0, 0.0, 0.0, 0.5], [0.0, 0.0, 1.0, -1.0, 0.5], [0.2, 0.2, -0.3, -0.3, 1.0]])
    command, cost, u = np.array([3.0, -2.0, 0.5]), np.ones(5), np.empty(5)
    work = np.empty(work_size(3, 5))
    _allocate_repeatedly(1, W, command, cost, u, work)
    once = count_allocations(lambda: _allocate_repeatedly(1, W, command, cost, u, work))
    assert once == 5  # the five array arguments
    assert count_allocations(lambda: _allocate_repeatedly(25, W, command, cost, u, work)) == once
    assert 0.0 < u.max() <= 1.0  # it did allocate throttles


def _step_allocations(env_id: str, actions: Callable[[np.random.Generator, tuple], np.ndarray], count) -> int:
    env = gym.make(env_id)
    env.reset(seed=3)
    batch = actions(np.random.default_rng(0), (40, *env.action_space.shape)).astype(env.action_space.dtype)
    env.step(batch[0])  # compiled and warm

    def run() -> None:
        for action in batch:
            env.step(action)

    n = count(run)
    env.close()
    return n


def test_an_rcs_torque_step_allocates_what_a_step_without_allocator_does(count_allocations) -> None:
    """ThrustSteering-v1 allocates its torque action to the RCS every step: over actions across
    and beyond the envelope, zero actions (no programme solved) and Pointing-v1's steps (no
    allocator; the same compiled step with the same arguments) the count is the same: its
    arguments, nothing per programme solved or per pivot."""
    spread = _step_allocations(RCS, lambda rng, shape: rng.uniform(-1.0, 1.0, shape), count_allocations)
    zero = _step_allocations(RCS, lambda rng, shape: np.zeros(shape), count_allocations)
    plain = _step_allocations(PLAIN, lambda rng, shape: rng.uniform(-1.0, 1.0, shape), count_allocations)
    assert spread == zero == plain


def _vector_step_allocations(num_envs: int, count) -> int:
    env = gym.make_vec(RCS, num_envs=num_envs)
    env.reset(seed=3)
    batch = np.random.default_rng(1).uniform(-1.0, 1.0, (20, num_envs, *env.single_action_space.shape))
    env.step(batch[0].astype(np.float32))

    def run() -> None:
        for action in batch.astype(np.float32):
            env.step(action)

    n = count(run)
    env.close()
    return n


def test_a_vector_rcs_torque_step_allocates_nothing_per_sub_env(count_allocations) -> None:
    assert _vector_step_allocations(2, count_allocations) == _vector_step_allocations(8, count_allocations)
