"""Active nutation control (ANC) of a spinning vehicle (SloshGym/SpinNutation-v0): the classical
phase-window law of spin-stabilised upper stages.

The nutation of an axisymmetric spinner is its transverse angular momentum h_t = I_t omega_t
over the spin momentum I_3 omega_3 (tan theta = |h_t| / h_3). A torque L changes |h_t|^2 at the
rate 2 h_t . L and leaves h_3 alone, so a couple about b2 opposing omega_2 always shrinks it, the
more so the closer omega_t lies to b2 (the gain is |cos| of the angle between them). The law:

- fire the pure couple (no net force) about b2 that opposes omega_2 while omega_t lies within
  ``anc_window_deg`` of +-b2 (omega_t turns in the body at the body nutation rate, so it passes
  b2 twice per cycle); nothing otherwise;
- with an on/off deadband on the nutation estimated from the rate gyros (the observation's
  ``nutation_estimate``): it starts firing when the estimate exceeds ``anc_on_deg`` and stops
  when it falls below ``anc_off_deg``.

What it reads: the observation's ``transverse_rate`` and ``nutation_estimate``; from the env's
configuration the agent's thrusters and the nominal CoM, from which the two couples are the
least-propellant pure couples of the largest size about +-b2 (``slosh_gym.allocation``).
Gains (``anc_window_deg``, ``anc_on_deg``, ``anc_off_deg``) live in
``configs/baselines/anc*.yaml``, tuned per vehicle by benchmarks/tune_baselines.py.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from agents.baselines.mrp import MRPFeedback
from slosh_gym.allocation import allocate, rcs_force_matrix, rcs_torque_matrix


class NutationControl(MRPFeedback):
    """Phase-window firing of the b2 couple opposing omega_2, with a deadband on the nutation estimate."""

    def check_env(self, env: Any, env_id: str) -> None:
        base = getattr(env, "unwrapped", env)
        missing = {"transverse_rate", "nutation_estimate"} - set(base.model.observation.names)
        if missing or base.model.action.names != ("throttles",):
            raise ValueError(f"baseline {self.name}: needs a spinning task in thrusters mode that observes the "
                             f"transverse rate and the nutation estimate ({env_id} lacks {sorted(missing)}, "
                             f"action_mode {base.task.action_mode!r})")

    def reset(self, env: Any) -> None:
        super().reset(env)
        model, table = self._base.model, self.action_table
        com = model.nominal_mass_properties()["r_CB_B"]
        W = np.vstack([rcs_torque_matrix(self.agent_thrusters, com), rcs_force_matrix(self.agent_thrusters)])
        big = 1e6 * np.abs(W).max()  # beyond the envelope: allocate scales it down to the largest pure couple
        # the action is the throttles entry alone (check_env)
        self._couple = {sense: table.action_of("throttles", allocate(W, np.array([0.0, sense * big, 0, 0, 0, 0]),
                                                                     self.propellant_rates))
                        for sense in (1.0, -1.0)}
        self._idle = table.action_of("throttles", np.zeros(len(self.agent_thrusters)))
        self._firing = np.zeros(0, dtype=bool)
        self._window = np.radians(self.gains["anc_window_deg"])
        self._on_rad, self._off_rad = np.radians(self.gains["anc_on_deg"]), np.radians(self.gains["anc_off_deg"])

    def act(self, obs: np.ndarray, env: Any) -> np.ndarray:
        o, single = self.batch(obs, env)
        if self._firing.shape[0] != o.shape[0]:
            self._firing = np.zeros(o.shape[0], dtype=bool)
        self._firing[self.episode_steps() == 0] = False  # a new episode starts outside the deadband's memory
        estimate = self.observation.read(o, "nutation_estimate")[:, 0]
        self._firing = np.where(estimate > self._on_rad, True, np.where(estimate < self._off_rad, False, self._firing))
        w = self.observation.read(o, "transverse_rate")
        in_window = np.arctan2(np.abs(w[:, 0]), np.abs(w[:, 1])) <= self._window  # omega_t from +-b2
        fire = self._firing & in_window
        action = np.where((fire & (w[:, 1] < 0.0))[:, None], self._couple[1.0],
                          np.where((fire & (w[:, 1] > 0.0))[:, None], self._couple[-1.0], self._idle))
        action = action.astype(np.float32)
        return action[0] if single else action
