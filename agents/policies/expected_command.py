"""Deterministic actions without clipping bias: the expected physical command of a Gaussian policy.

A stochastic policy samples ``a = mu + sigma * eps`` (eps ~ N(0, 1) per component); the env clips
``a`` to [-1, 1] and maps it to a physical command that is linear in the clipped value (torque
``a * torque_max``; affine throttle ``(a + 1) / 2``) or, for a throttle under
``thruster_action: positive``, ``max(a, 0)``, i.e. ``clip(a, 0, 1)``. So every component's
command is linear in ``clip(a, floor, 1)`` with ``floor`` 0 for a positive throttle and -1
otherwise (the ``floor`` of each entry of the env's action table, ``TaskModel.action``).

What training experienced is the expectation of that command over the noise. Returning the
mean ``clip(mu, floor, 1)`` instead is biased wherever the distribution reaches a bound: a
throttle whose mean sits at 0 fires half the time in training, never in evaluation. The
deterministic action here is the component that commands the expected value:

    E[clip(X, lo, hi)] = lo + sigma * (Psi(alpha) - Psi(beta)),  X ~ N(mu, sigma^2),
    alpha = (mu - lo) / sigma,  beta = (mu - hi) / sigma,  Psi(z) = z Phi(z) + phi(z),

(from E[clip(X, lo, hi)] = lo + integral over [lo, hi] of P(X > t) dt, and Psi' = Phi), with
Phi, phi the standard normal distribution and density. It lies in [lo, hi], equals
``clip(mu, lo, hi)`` as sigma -> 0, and is a smooth function of mu.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from agents.runs.envs import task_model

SQRT_HALF = math.sqrt(0.5)
INV_SQRT_2PI = 1.0 / math.sqrt(2.0 * math.pi)
PANELS = 24  # of the squashed Gaussian's quadrature (16 nodes each): within 1e-9 of scipy quad, std 0.01-5


def _psi(z: Any) -> Any:
    """z Phi(z) + phi(z) for a torch tensor."""
    import torch

    return z * 0.5 * (1.0 + torch.erf(z * SQRT_HALF)) + INV_SQRT_2PI * torch.exp(-0.5 * z * z)


def expected_clip(mean: Any, std: Any, low: Any, high: Any = 1.0) -> Any:
    """E[clip(mean + std * eps, low, high)] per component (torch tensors, std > 0; ``high`` a
    number or a tensor); held inside [low, high] against round-off (Psi's difference in a tail
    cancels to ~1e-17)."""
    import torch

    value = low + std * (_psi((mean - low) / std) - _psi((mean - high) / std))
    value = torch.maximum(value, torch.as_tensor(low, dtype=value.dtype))
    if isinstance(high, torch.Tensor):
        return torch.minimum(value, high)
    return torch.clamp(value, max=high)


def expected_squashed(mean: Any, std: Any, high: Any, offset: Any, low: Any) -> Any:
    """E[clip(offset + high tanh(mean + std eps), low, 1)] per component (torch float64 tensors):
    the clipped command is monotone in eps, ``low`` below z_lo and 1 above z_hi, so
    E = low Phi(z_lo) + (1 - Phi(z_hi)) + the integral of the unclipped command times phi over
    [z_lo, z_hi] (composite Gauss-Legendre on a smooth integrand; beyond 9 std, 1e-19, nothing counts)."""
    import torch

    def crossing(level: Any) -> Any:  # z at which offset + high tanh(mean + std z) = level (+-inf if never)
        t = (level - offset) / high
        inside = torch.atanh(torch.clamp(t, -1.0 + 1e-15, 1.0 - 1e-15))
        z = (inside - mean) / std
        return torch.where(t <= -1.0, -torch.inf, torch.where(t >= 1.0, torch.inf, z))

    z_lo = torch.clamp(crossing(low), -9.0, 9.0)
    z_hi = torch.clamp(crossing(torch.ones_like(mean)), -9.0, 9.0)
    # composite Gauss-Legendre: PANELS equal panels of 16 nodes between z_lo and z_hi
    nodes, weights = (torch.as_tensor(a, dtype=torch.float64) for a in np.polynomial.legendre.leggauss(16))
    edges = z_lo[..., None] + (z_hi - z_lo)[..., None] * torch.linspace(0.0, 1.0, PANELS + 1, dtype=torch.float64)
    half = 0.5 * (edges[..., 1:] - edges[..., :-1])
    z = (0.5 * (edges[..., 1:] + edges[..., :-1]))[..., None] + half[..., None] * nodes
    m, sd, h, b = (t[..., None, None] for t in (mean, std, high, offset))
    inner = b + h * torch.tanh(m + sd * z)
    integral = (half * (weights * inner * INV_SQRT_2PI * torch.exp(-0.5 * z * z)).sum(-1)).sum(-1)
    value = low * torch.special.ndtr(z_lo) + (1.0 - torch.special.ndtr(z_hi)) + integral
    return torch.clamp(torch.maximum(value, low), max=1.0)


def _tensors(decision: Any, **arrays: Any) -> dict[str, Any]:
    """The decision's mean, std and high (1 for a Gaussian) and ``arrays``, as float64 torch tensors
    broadcast to the decision's shape."""
    import torch

    items = {"mean": decision.mean, "std": decision.std, "high": 1.0 if decision.high is None else decision.high,
             **arrays}
    return {k: torch.tensor(np.broadcast_to(v, decision.mean.shape), dtype=torch.float64) for k, v in items.items()}


def command(decision: Any, offset: np.ndarray | float, floor: np.ndarray, expected: bool = True,
            gain: np.ndarray | None = None, bound: float = 1.0) -> np.ndarray:
    """The env action (float32, in [-1, 1]) of an ``agents.runs.algorithms.Decision`` added to ``offset``
    (a residual policy's baseline action, else 0): the sample, the expected command (``expected``)
    or the distribution's centre (clipped). ``gain`` (per row, a gated residual's
    ``agents.runs.residual.gate_gain``) scales the decision's action, clipped to its
    ``bound``, before it is added: ``clip(offset + gain * clip(a, -bound, bound), floor, 1)``."""

    from agents.runs.algorithms import GAUSSIAN, SQUASHED

    offset = np.broadcast_to(np.asarray(offset, dtype=np.float64), decision.mean.shape)
    if gain is not None:
        return gated_command(decision, offset, floor, expected, np.broadcast_to(gain, decision.mean.shape), bound)
    if decision.sample is not None:
        return np.clip(offset + decision.sample, -1.0, 1.0).astype(np.float32)
    if not expected or decision.kind not in (GAUSSIAN, SQUASHED):
        centre = decision.high * np.tanh(decision.mean) if decision.kind == SQUASHED else decision.mean
        return np.clip(offset + centre, -1.0, 1.0).astype(np.float32)
    t = _tensors(decision, offset=offset, low=floor)
    if decision.kind == GAUSSIAN:
        value = expected_clip(t["offset"] + t["mean"], t["std"], t["low"])
    else:
        value = expected_squashed(t["mean"], t["std"], t["high"], t["offset"], t["low"])
    return value.numpy().astype(np.float32)


def gated_command(decision: Any, offset: np.ndarray, floor: np.ndarray, expected: bool, gain: np.ndarray,
                  bound: float) -> np.ndarray:
    """``command`` of a gated residual (gain g > 0): the env action clip(b + g clip(a, -B, B), lo, 1).
    For a Gaussian a ~ N(mu, sigma^2) that equals clip(b + g a, L, H) with L = clip(b - g B, lo, 1)
    and H = clip(b + g B, lo, 1) (the inner clip only moves the bounds), so its expectation is
    ``expected_clip(b + g mu, g sigma, L, H)``; a squashed a = h tanh(.) never reaches B (h <= B),
    so g scales h."""
    import torch

    from agents.runs.algorithms import GAUSSIAN, SQUASHED

    if decision.sample is not None:
        return np.clip(offset + gain * np.clip(decision.sample, -bound, bound), -1.0, 1.0).astype(np.float32)
    if not expected or decision.kind not in (GAUSSIAN, SQUASHED):
        centre = decision.high * np.tanh(decision.mean) if decision.kind == SQUASHED else decision.mean
        return np.clip(offset + gain * np.clip(centre, -bound, bound), -1.0, 1.0).astype(np.float32)
    t = _tensors(decision, offset=offset, low=floor, gain=gain)
    if decision.kind == GAUSSIAN:
        low = torch.clamp(torch.maximum(t["offset"] - t["gain"] * bound, t["low"]), max=1.0)
        high = torch.clamp(torch.maximum(t["offset"] + t["gain"] * bound, t["low"]), max=1.0)
        centre = t["offset"] + t["gain"] * torch.clamp(t["mean"], -bound, bound)
        std = t["gain"] * t["std"]  # 0 at the target (g = 0): the command is then the baseline's
        value = torch.where(std > 0.0, expected_clip(t["offset"] + t["gain"] * t["mean"], torch.clamp(std, min=1e-12),
                                                     low, high), torch.minimum(torch.maximum(centre, low), high))
    else:
        value = expected_squashed(t["mean"], t["std"], torch.clamp(t["gain"], min=1e-12) * t["high"], t["offset"],
                                  t["low"])
    return value.numpy().astype(np.float32)


def echoes_throttles(env: Any, n_action: int) -> bool:
    """Whether ``env`` observes its previous action (``previous_action``) while some component is a
    throttle with floor 0: its expected command (>= 0) would then be echoed back where training
    only saw clipped samples (mostly < 0 for a closed throttle), outside the policy's experience."""
    model = task_model(env)
    names = getattr(getattr(model, "observation", None), "names", ())
    return "previous_action" in names and bool((command_floor(env, n_action) == 0.0).any())


def resolve(mode: str, env: Any, n_action: int) -> str:
    """``expected`` or ``mean`` for a ``deterministic_action`` mode: ``auto`` is ``expected`` unless
    the env ``echoes_throttles``."""
    if mode != "auto":
        return mode
    return "mean" if echoes_throttles(env, n_action) else "expected"


def command_floor(env: Any, n_action: int) -> np.ndarray:
    """Each action component's floor (see the module docstring) for ``env`` (a single env, a
    native vector env or anything with a ``model``); -1 for every component when ``env`` does
    not say (``None``, or an env without a task model)."""
    model = task_model(env)
    floor = getattr(getattr(model, "action", None), "floor", None)
    if floor is None:
        return np.full(n_action, -1.0)
    if floor.shape != (n_action,):
        raise ValueError(f"env: its action has {floor.shape[0]} components, the policy's {n_action}")
    return floor
