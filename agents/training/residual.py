"""Residual policies: the learned action is added to a classical baseline's action.

With ``residual.baseline: SPEC`` in the run config (a ``load_policy`` baseline spec such as
``baseline:mrp_pd_ff@burn_slosh``), the env the algorithm trains on takes actions in [-2, 2]
(``RESIDUAL_BOUND``) and steps its task with ``clip(baseline(obs) + action, -1, 1)``, the baseline
acting on every env step from the raw observation and the true state it is allowed to read. A
network that outputs zero therefore starts at the baseline's performance. The doubled bound makes
the algorithm's own clipping to its action space exact: for a baseline action b in [-1, 1],
``clip(b + clip(a, -2, 2), lo, 1) == clip(b + a, lo, 1)`` for lo in {-1, 0}, so the expected
command of a Gaussian residual is ``expected_clip(b + mean, std, floor)`` (``agents.policies.expected_command``).

Evaluation (``agents.policies.SB3Policy``) adds the same baseline's action to every decision's
command, each env step, as training did.

``residual.gate_deg: G`` scales the residual by g = min(1, theta / G) of the observed attitude
error before it is added, ``clip(b + g * clip(a, -2, 2), -1, 1)``: full authority far from the
target, the baseline's command at it (``agents.runs.residual``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from agents.runs.residual import RESIDUAL_BOUND, check_gate, gate_gain, observation_layout

if TYPE_CHECKING:
    from slosh_gym.envs.sb3 import SB3VecEnv



def residual_vec_env(venv: Any, spec: str, gate_deg: float | None = None) -> Any:
    """``venv`` (an ``SB3VecEnv`` of a native vector env) stepped with baseline + action (gated
    by the attitude error with ``gate_deg``)."""
    from gymnasium import spaces
    from stable_baselines3.common.vec_env import VecEnvWrapper

    from agents.policies.factory import load_policy

    baseline = load_policy(spec)
    layout = observation_layout(venv.batch) if gate_deg is not None else None
    if gate_deg is not None:
        check_gate(layout, gate_deg)

    class ResidualAction(VecEnvWrapper):
        venv: SB3VecEnv

        def __init__(self) -> None:
            n = venv.action_space.shape[0]
            super().__init__(venv, action_space=spaces.Box(-RESIDUAL_BOUND, RESIDUAL_BOUND, (n,), np.float32))
            self.baseline = baseline
            self._obs: np.ndarray | None = None

        def reset(self) -> Any:
            self._obs = self.venv.reset()
            self.baseline.reset(self.venv.batch)
            return self._obs

        def step_async(self, actions: np.ndarray) -> None:
            if self._obs is None:
                raise RuntimeError("step_async: the baseline acts on the last observation; call reset() first")
            base = self.baseline.act(self._obs, self.venv.batch)
            if gate_deg is not None:  # actions come clipped to the action space: [-2, 2]
                actions = gate_gain(self._obs, layout, gate_deg) * np.clip(actions, -RESIDUAL_BOUND, RESIDUAL_BOUND)
            self.venv.step_async(np.clip(base + actions, -1.0, 1.0).astype(np.float32))

        def step_wait(self) -> Any:
            obs, rewards, dones, infos = self.venv.step_wait()
            self._obs = obs
            return obs, rewards, dones, infos

    return ResidualAction()
