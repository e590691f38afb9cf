"""What evaluation and training share of a residual policy: the bound of its learned action and
its authority gate, which scales that action down near the target.

The learned residual's action space is the env's times ``RESIDUAL_BOUND`` (``agents.training.residual``
says why 2).

With ``residual.gate_deg: G`` in the run config, the learned residual a (the algorithm's action,
clipped to its bound B = ``RESIDUAL_BOUND``) reaches the env as

    clip(b + g a, lo, 1),    g = min(1, theta / G),

where b is the baseline's action and theta the attitude error of the observation (the
``attitude_error`` entry, sigma_BR: theta = 4 atan |sigma_BR|). Far from the target the learned
residual has its full authority; within G it fades linearly, and at the target the command is
the baseline's alone. A learned mean torque that is not zero at the target (what the exploration
noise and a flat reward leave behind) then cannot hold the vehicle off it: the gated residual is
a gain, g a ~ a theta / G, not a bias, so the closed loop's equilibrium stays the baseline's. The
exploration noise fades in the same way, so near the target training sees the baseline's
precision, not the noise's.

The gate needs the error in the observation, so it works on the tasks that observe
``attitude_error`` (Pointing); anything else raises a ``ValueError`` naming the entries there are.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from agents.runs.envs import task_model

RESIDUAL_BOUND = 2.0
GATE_ENTRY = "attitude_error"


def observation_layout(env: Any) -> Any:
    """The observation table (``slosh_gym.envs.observation.ObservationLayout``) of a single env, a
    native vector env or anything with a task ``model``; ``ValueError`` if it has none."""
    model = task_model(env)
    layout = getattr(model, "observation", None)
    if layout is None:
        raise ValueError(f"env: a gated residual reads the observation table of a slosh_gym env; "
                         f"{type(env).__name__} has none")
    return layout


def check_gate(layout: Any, gate_deg: float) -> None:
    """``ValueError`` unless ``gate_deg`` > 0 and the observation has the entry the gate reads."""
    if not gate_deg > 0.0:
        raise ValueError(f"residual.gate_deg: must be > 0 (got {gate_deg!r})")
    if GATE_ENTRY not in layout.names:
        raise ValueError(f"residual.gate_deg: the gate reads the observation's {GATE_ENTRY!r} entry, which this "
                         f"task does not observe (entries: {list(layout.names)}); use it on a Pointing task or "
                         f"set residual.gate_deg: null")


def gate_gain(obs: np.ndarray, layout: Any, gate_deg: float) -> np.ndarray:
    """g = min(1, theta / gate_deg) per row of ``obs`` (raw observations, one or a batch), as a
    column (rows, 1) to scale each row's residual."""
    sigma = np.atleast_2d(layout.read(obs, GATE_ENTRY))
    theta_deg = np.degrees(4.0 * np.arctan(np.linalg.norm(sigma, axis=1)))
    return np.minimum(1.0, theta_deg / gate_deg)[:, None]
