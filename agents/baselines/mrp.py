"""Classical baselines: MRP feedback (PD with gyroscopic compensation, torque-limited) and an
RCS thruster-allocation layer, running through the same env interface as a PPO policy.

Control law (Schaub & Junkins, MRP feedback)::

    L = -K sigma_BR - P omega_BR + omega_BN x (I omega_BN)

scaled down as a vector (direction kept) so that no component exceeds the torque limit.

What the baseline reads:

- from the observation only, by entry name (``env.model.observation``): sigma_BR
  (``attitude_error``; for the thrust tasks the ``commanded_direction`` in B, turned into the
  MRP of the shortest rotation from the thrust axis to it) and omega_BN_B (``rate``);
- from the env's configuration (not its state): the nominal spacecraft inertia about the
  CoM at the nominal fill (``env.model.nominal_mass_properties``), the nominal max torque, the
  thruster geometry and max thrust and the action table (``env.model.action``: it writes each
  entry by name, its physical command turned into action components by the table);
- in ``thrusters``/``both`` action modes, the thruster-allocation layer reads the *true*
  current centre of mass of each sub-env (``env.X``/``env.P`` of the native vector env,
  ``env.unwrapped.spacecraft`` of a single env) to build the RCS torque matrix about it.
  The randomised inertia, torque and thrust scales are not read.

Allocation: throttles in [0, 1] that meet the torque command exactly inside the thrusters'
envelope (scaled down with its direction kept outside it) at least propellant
(``slosh_gym.allocation``).
The action for thruster k is the one the task maps to u_k (the ``throttles`` entry: u_k for
``thruster_action: positive``, 2 u_k - 1 for ``affine``).

Reaction wheels (``wheels`` action mode): the hub feels -G u from motor torques u (G: the spin
axes as columns), so u = -G^+ L (minimum norm: the wheels' null-space momentum is left alone),
scaled down as a vector so that no wheel exceeds its max torque; the action for wheel k is
u_k / u_max,k. The gyroscopic term then uses the whole angular momentum, I omega + G (Js Omega),
with the wheel speeds read from the observation (``wheel_speeds``).

Gains live in ``configs/baselines/*.yaml``; ``mrp_pd.yaml`` holds the defaults tuned for
``geo_sat_2000kg`` (90 deg slews settle within the 120 s episode).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from slosh_gym.allocation import allocate, propellant_rates, rcs_torque_matrix
from slosh_gym.resources import read_config

DEFAULT_GAINS = {"K": 120.0, "P": 350.0, "max_torque": None, "gyroscopic": True, "thrusters": False,
                 "thruster_max_torque": None,
                 # thrust tasks (agents.baselines.thrust): engine torque feed-forward, input shaping
                 "feedforward": False, "shaper": "none", "shaper_frequency_scale": 1.0,
                 "rate_feedforward": True,  # track the guidance's commanded rate where the task observes it
                 # Pointing (agents.baselines.slew): rate-limited eigenaxis slew, bang-coast-bang
                 "slew_rate_deg_s": None, "slew_accel_fraction": 0.5,
                 # SpinNutation (agents.baselines.nutation): phase window about b2, deadband on the nutation estimate
                 "anc_window_deg": 30.0, "anc_on_deg": 0.3, "anc_off_deg": 0.1}


def load_gains(gains: str | Path | dict[str, Any] | None = None) -> dict[str, Any]:
    """Gains from a YAML path, the name of shipped gains or a dict, over DEFAULT_GAINS (None: the
    shipped ``mrp_pd``)."""
    if gains is None:
        gains = "mrp_pd"
    if not isinstance(gains, dict):
        gains = read_config(gains, "baselines", "baseline gains", "gain set") or {}
    unknown = set(gains) - set(DEFAULT_GAINS) - {"name", "description"}
    if unknown:
        raise ValueError(f"baseline gains: unknown keys {sorted(unknown)} (known: {sorted(DEFAULT_GAINS)})")
    return {**DEFAULT_GAINS, **{k: v for k, v in gains.items() if k in DEFAULT_GAINS}}


def axis_error_mrp(d: np.ndarray, a: np.ndarray) -> np.ndarray:
    """(n, 3) MRP of the shortest rotation error from body axis ``a`` to directions ``d`` (n, 3), in B."""
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    axis = np.cross(d, a)  # B must turn by -angle about this axis to bring a onto d
    s = np.linalg.norm(axis, axis=1, keepdims=True)
    angle = np.arctan2(s[:, 0], d @ a)
    unit = np.where(s > 1e-12, axis / np.maximum(s, 1e-12), 0.0)
    return unit * np.tan(angle / 4.0)[:, None]


class MRPFeedback:
    """MRP PD with gyroscopic compensation; torque actuation or RCS allocation (see module doc); an
    ``agents.policies.interface.Policy``."""

    def __init__(self, gains: dict[str, Any] | None = None, name: str | None = None) -> None:
        self.gains = load_gains(gains if gains is not None else None)
        self.name = name or ("mrp_pd_thrusters" if self.gains["thrusters"] else "mrp_pd")
        self._env_key: Any = None

    # ---- configuration of the env ---------------------------------------------------------
    def reset(self, env: Any) -> None:
        base = getattr(env, "unwrapped", env)
        task, model = base.task, base.model
        self._base = base
        self.observation = model.observation
        self.action_table = table = model.action
        self.nominal_max_torque = float(task.max_torque)
        self.inertia = model.nominal_mass_properties()["I_sc_C"]
        sc = model.spacecraft_config
        self.agent_thrusters = [sc.thrusters[k] for k in model.agent_thr]
        self.propellant_rates = propellant_rates(self.agent_thrusters)
        self.burn_axis = None
        if task.burn is not None:
            eng = next(t for t in sc.thrusters if t.name == task.burn.engine)
            self.burn_axis = np.asarray(eng.direction, dtype=float)
        # throttles alone (thrusters mode), or beside the torques when the gains say so (both)
        self.use_thrusters = "throttles" in table.names and ("torque_B" not in table.names or self.gains["thrusters"])
        wheels = sc.reaction_wheels if "wheel_torques" in table.names else ()
        self.spin_axes = np.array([w.spin_axis for w in wheels], dtype=float).reshape(-1, 3).T  # G, (3, n)
        self.spin_inertia = np.array([w.spin_inertia for w in wheels], dtype=float)
        self._env_key = id(base)

    def check_env(self, env: Any, env_id: str) -> None:
        """Any slosh_gym env: the baseline reads the env's action table and configuration at ``reset``."""

    def episode_steps(self) -> np.ndarray:
        """Env steps since each sub-env's (or the single env's) reset."""
        return self._base.episode_steps()

    def _com(self, i: int | None) -> np.ndarray:
        """True current CoM of sub-env i (or of the single env) in B components [m]."""
        from slosh_gym.dynamics.equations import mass_properties

        b = self._base
        out = np.zeros(13)
        if i is None:
            sc = b.spacecraft
            mass_properties(sc.p, sc.ip, sc.x, out)
        else:
            mass_properties(b.P[i], b.model.ip, b.X[i], out)
        return out[1:4].copy()

    # ---- control law ----------------------------------------------------------------------
    def error_mrp(self, obs: np.ndarray) -> np.ndarray:
        """(n, 3) sigma_BR from the observation (for Burn: from the thrust axis to the delta-V direction)."""
        if self.burn_axis is None:
            return self.observation.read(obs, "attitude_error")
        return axis_error_mrp(self.observation.read(obs, "commanded_direction"), self.burn_axis)

    def feedforward(self, obs: np.ndarray) -> np.ndarray:
        """(n, 3) torque [N m] added to the PD law (none here; see the subclasses)."""
        return np.zeros((obs.shape[0], 3))

    def rate_reference(self, obs: np.ndarray) -> np.ndarray:
        """(n, 3) omega_RN in B [rad/s] the PD law tracks (a fixed target here)."""
        return np.zeros((obs.shape[0], 3))

    def torque(self, obs: np.ndarray, limit: float) -> np.ndarray:
        """(n, 3) torque command [N m] from a batch of observations."""
        g = self.gains
        sigma = self.error_mrp(obs)
        omega = self.observation.read(obs, "rate")
        L = -g["K"] * sigma - g["P"] * (omega - self.rate_reference(obs)) + self.feedforward(obs)
        if g["gyroscopic"]:
            h = omega @ self.inertia.T
            if self.spin_inertia.size:
                h = h + (self.observation.read(obs, "wheel_speeds") * self.spin_inertia) @ self.spin_axes.T
            L += np.cross(omega, h)
        peak = np.abs(L).max(axis=1, keepdims=True)
        return L * np.minimum(1.0, limit / np.maximum(peak, 1e-12))

    def batch(self, obs: np.ndarray, env: Any) -> tuple[np.ndarray, bool]:
        """(obs as a batch, whether it was a single observation), after ``reset`` if ``env`` is
        not the env the baseline last read."""
        if self._env_key != id(getattr(env, "unwrapped", env)):
            self.reset(env)
        return np.atleast_2d(np.asarray(obs)), np.ndim(obs) == 1

    def act(self, obs: np.ndarray, env: Any) -> np.ndarray:
        o, single = self.batch(obs, env)
        n = o.shape[0]
        g = self.gains
        table = self.action_table
        action = np.zeros((n, table.size), dtype=np.float32)
        if "throttles" in table.names:
            table.write(action, "throttles", table.action_of("throttles", 0.0))  # thrusters off
        if self.spin_inertia.size:
            L = self.torque(o, g["max_torque"] or self.nominal_max_torque)
            wheel = table.action_of("wheel_torques", -L @ np.linalg.pinv(self.spin_axes).T)  # of motor torques
            peak = np.abs(wheel).max(axis=1, keepdims=True)
            table.write(action, "wheel_torques", wheel / np.maximum(peak, 1.0))
        elif self.use_thrusters:
            limit = g["thruster_max_torque"] or g["max_torque"] or self.nominal_max_torque
            L = self.torque(o, limit)
            for i in range(n):
                B = rcs_torque_matrix(self.agent_thrusters, self._com(None if single else i))
                table.write(action[i], "throttles", table.action_of("throttles", allocate(B, L[i],
                                                                                           self.propellant_rates)))
        elif "rcs_torque_B" in table.names:  # the env allocates the torque to the RCS, as use_thrusters does here
            limit = g["thruster_max_torque"] or g["max_torque"] or max(table.entry("rcs_torque_B").scale)
            L = self.torque(o, limit)
            torque = table.action_of("rcs_torque_B", L)
            peak = np.abs(torque).max(axis=1, keepdims=True)  # into the action box, direction kept
            table.write(action, "rcs_torque_B", torque / np.maximum(peak, 1.0))
        else:
            limit = g["max_torque"] or self.nominal_max_torque
            L = self.torque(o, limit)
            table.write(action, "torque_B", np.clip(table.action_of("torque_B", L), -1.0, 1.0))
        return action[0] if single else action
