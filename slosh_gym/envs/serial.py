"""The batch kernels run row by row in the calling thread, for small batches.

A numba parallel region hands work to the thread pool and waits for it on every call: on the
2 shared cores here that cost 40-350 us of CPU per call (measured at 1-32 sub-envs), more than
stepping a dozen spacecraft serially (RK4 and evaluation: ~2.4 us of CPU per sub-env).
``SloshVectorEnv`` uses these serial twins of ``kernels.step_batch`` and
``kernels.evaluate_batch`` below ``PARALLEL_FROM`` sub-envs (``benchmarks/bench_sb3_adapter.py``
measures the adapter on both sides of it).
"""

from __future__ import annotations

from slosh_gym.dynamics.jit import jit
from slosh_gym.envs import kernels as K

PARALLEL_FROM = 64  # sub-envs; from here on the second core shortens the wall time of a step


@jit
def step_rows(actions, P, ip, X, U, EP, A, tc, agent_thr, rest, OBS, OUT, SLOSH, S, evaluated, status):
    """``kernels.step_batch`` in one thread."""
    bad = K.first_not_finite(actions)
    if bad >= 0:
        return bad
    for e in range(X.shape[0]):
        status[e] = K.step(actions[e], P[e], ip, X[e], U[e], EP[e], A[e], tc, agent_thr, rest, OBS[e], OUT[e],
                           SLOSH[e], S[e], evaluated)
    return -1


@jit
def evaluate_rows(P, ip, X, U, EP, A, tc, agent_thr, rest, OBS, OUT, SLOSH, S):
    """``kernels.evaluate_batch`` in one thread."""
    for e in range(X.shape[0]):
        K.evaluate(P[e], ip, X[e], U[e], EP[e], A[e], tc, agent_thr, rest, OBS[e], OUT[e], SLOSH[e],
                   K.eval_work(ip, S[e]))
