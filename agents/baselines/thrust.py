"""The thrust tasks' strongest classical baseline: MRP-PD + main-engine torque feed-forward +
ZV/ZVD input shaping at the slosh frequency + rate feed-forward of the guidance's commanded
rate + RCS allocation (``agents.baselines.mrp``).

Feed-forward: the engine's torque about the centre of mass, computed from the observed fuel
state (``fuel``: each tank's fill fraction) with the nominal spacecraft (slosh masses at rest
on their rods' rest directions) and the nominal thrust, is cancelled:
``L_ff = -(r_engine - r_C(fuel)) x F_engine``. What the baseline cannot know (a randomised hub
CoM offset or thrust scale, a swinging slosh mass) is left to the feedback.

Input shaping: the commanded thrust direction is convolved with the shaper's impulses before
the PD law sees it. The baseline keeps the commanded directions in an estimated inertial frame
E (the body frame at reset, propagated with the observed body rates) and forms the reference
d_ref = normalise(sum_k A_k d_E(t - t_k)); before the reset the command is where the thrust
axis pointed at the reset. The shaper is tuned to the heaviest pendulum's mode for the current
fill and acceleration, omega = scale * sqrt(a / l) with a = F_engine / m(fuel) and its damping
ratio c / (2 m omega) (gains ``shaper``: none | zv | zvd, ``shaper_frequency_scale``). A
rigid vehicle (no pendulums) is not shaped.

Rate feed-forward (gain ``rate_feedforward``, on by default; a task that observes
``commanded_rate``, e.g. PitchProgram-v0): the PD law damps the rate error omega - omega_ref
instead of omega, with omega_ref the guidance's commanded rate shaped by the same impulses as
the direction (kept in E likewise, zero before the reset): omega_ref = sum_k A_k w_E(t - t_k);
and the torque I alpha_ref (nominal inertia) of its change over the last control period,
alpha_ref = (omega_ref(t) - omega_ref(t - dt)) / dt, turns the vehicle at the new rate within
one period. Without them a PD law lags a ramp by P / K times its rate.

No notch filter is offered: the slosh modes these tasks are built around sit inside the
attitude loop's bandwidth, where a notch removes the loop's phase margin.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from agents.baselines.mrp import MRPFeedback, axis_error_mrp
from agents.baselines.shaping import impulses, pendulum_frequency
from slosh_gym.dynamics.equations import mass_properties


def rotation(omega: np.ndarray, dt: float) -> np.ndarray:
    """(n, 3, 3) rotation matrices exp([omega x] dt) of body rates (n, 3) held for dt."""
    phi = omega * dt
    angle = np.linalg.norm(phi, axis=1)
    k = np.where(angle[:, None] > 1e-15, phi / np.maximum(angle, 1e-15)[:, None], 0.0)
    cross = np.zeros((len(k), 3, 3))
    cross[:, 0, 1], cross[:, 0, 2], cross[:, 1, 2] = -k[:, 2], k[:, 1], -k[:, 0]
    cross -= cross.transpose(0, 2, 1)
    s, c = np.sin(angle)[:, None, None], np.cos(angle)[:, None, None]
    return np.eye(3) + s * cross + (1.0 - c) * cross @ cross


class ShapedThrustBaseline(MRPFeedback):
    """MRP-PD + engine torque feed-forward + input shaping + RCS allocation (module doc)."""

    def reset(self, env: Any) -> None:
        super().reset(env)
        base = self._base
        task, model = base.task, base.model
        if task.burn is None:
            raise ValueError(f"baseline {self.name}: needs a thrust task (a task with a burn section; "
                             f"got {model.env_id})")
        sc = model.spacecraft_config
        engine = sc.thrusters[model.engine]
        self.engine_r = np.asarray(engine.r_ThB_B, dtype=float)
        self.engine_force = engine.max_thrust * task.burn.throttle * np.asarray(engine.direction, dtype=float)
        self.dt = task.control_period
        self._ip, self._p, self._x = model.ip, model.p0.copy(), model.x0.copy()
        x0 = model.x0
        # x indices of the tanks' own propellant and of every tank-fed (slosh) mass, and its tank
        self._i_tank, self._i_pend, self._pend_tank = model.propellant_slots()
        self._capacity = np.array([t.capacity for t in sc.tanks], dtype=float)
        total = x0[self._i_tank].copy()
        for j, i in enumerate(self._pend_tank):
            if i >= 0:
                total[i] += x0[self._i_pend[j]]
        self._share = np.array([x0[self._i_pend[j]] / total[i] if i >= 0 else 0.0
                                for j, i in enumerate(self._pend_tank)])
        self.rate_feedforward = bool(self.gains["rate_feedforward"]) and "commanded_rate" in self.observation.names
        self.mode_pendulum = None
        if sc.pendulums and self.gains["shaper"] != "none":
            j = int(np.argmax([pc.mass for pc in sc.pendulums]))
            pc = sc.pendulums[j]
            self.mode_pendulum = (pc.length, float(np.trace(np.asarray(pc.damping))) / 3.0, pc.mass)
        self._n = 0

    # ---- what the baseline computes from the observed fuel state ---------------------------
    def mass_and_com(self, fuel: np.ndarray) -> tuple[float, np.ndarray]:
        """Mass [kg] and CoM [m, B] of the nominal spacecraft at fill fractions ``fuel``
        (slosh masses at rest)."""
        x = self._x
        total = np.clip(fuel, 0.0, 1.0) * self._capacity
        pend = np.array([self._share[j] * total[i] if i >= 0 else x[self._i_pend[j]]
                         for j, i in enumerate(self._pend_tank)])
        own = total.copy()
        for j, i in enumerate(self._pend_tank):
            if i >= 0:
                own[i] -= pend[j]
        x[self._i_tank], x[self._i_pend] = own, pend
        out = np.zeros(13)
        mass_properties(self._p, self._ip, x, out)
        return float(out[0]), out[1:4].copy()

    def feedforward(self, obs: np.ndarray) -> np.ndarray:
        """(n, 3) [N m] -(engine torque about the CoM of the observed fuel state), if enabled, plus
        I alpha_ref with rate feed-forward (set by ``error_mrp``)."""
        turn = self._accel_ref_b @ self.inertia.T if self.rate_feedforward else np.zeros((obs.shape[0], 3))
        if not self.gains["feedforward"]:
            return turn
        fuel = self.observation.read(obs, "fuel")
        coms = np.array([self.mass_and_com(f)[1] for f in fuel])
        return turn - np.cross(self.engine_r - coms, self.engine_force)

    # ---- the shaped reference ---------------------------------------------------------------
    def shaper(self, fuel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(amplitudes, delays in steps) of the shaper for the observed fill."""
        if self.mode_pendulum is None:
            return np.ones(1), np.zeros(1, dtype=np.int64)
        length, c, m_ref = self.mode_pendulum
        mass, _ = self.mass_and_com(fuel)
        omega = self.gains["shaper_frequency_scale"] * pendulum_frequency(np.linalg.norm(self.engine_force) / mass,
                                                                          length)
        # the damping force on a slosh mass m is (m / m_ref) c l', so zeta = c / (2 m_ref omega) at any m
        zeta = min(c / (2.0 * m_ref * omega), 0.99)
        amp, times = impulses(self.gains["shaper"], omega, zeta)
        return amp, np.round(times / self.dt).astype(np.int64)

    def _track(self, obs: np.ndarray) -> np.ndarray:
        """Record this step's commanded direction (and commanded rate) in E; return the body-frame
        rotations [E B]."""
        n = obs.shape[0]
        steps = self.episode_steps()
        omega = self.observation.read(obs, "rate")
        if self._n != n:
            self._n, self._R = n, np.tile(np.eye(3), (n, 1, 1))
            self._hist, self._rate_hist, self._omega = np.zeros((n, 64, 3)), np.zeros((n, 64, 3)), omega.copy()
        fresh = steps == 0
        self._R = np.where(fresh[:, None, None], np.eye(3),
                           self._R @ rotation(0.5 * (self._omega + omega), self.dt))
        self._omega = omega.copy()
        if steps.max() >= self._hist.shape[1]:
            self._hist = np.concatenate([self._hist, np.zeros_like(self._hist)], axis=1)
            self._rate_hist = np.concatenate([self._rate_hist, np.zeros_like(self._rate_hist)], axis=1)
        d = self.observation.read(obs, "commanded_direction")
        self._hist[np.arange(n), steps] = np.einsum("nij,nj->ni", self._R, d)
        if self.rate_feedforward:
            w = self.observation.read(obs, "commanded_rate")
            self._rate_hist[np.arange(n), steps] = np.einsum("nij,nj->ni", self._R, w)
        self._steps = steps
        return self._R

    def error_mrp(self, obs: np.ndarray) -> np.ndarray:
        """(n, 3) MRP error from the thrust axis to the shaped commanded direction; also shapes the
        commanded rate for ``rate_reference`` (``torque`` calls this first, once per step)."""
        assert self.burn_axis is not None, "reset() takes only a task with a burn (its engine's axis)"
        R = self._track(obs)
        fuel = self.observation.read(obs, "fuel")
        ref, rate, change = (np.zeros((obs.shape[0], 3)) for _ in range(3))
        for i, k in enumerate(self._steps):
            amp, delay = self.shaper(fuel[i])
            past = k - delay
            before = (past < 0)[:, None]
            ref[i] = amp @ np.where(before, self.burn_axis, self._hist[i, np.maximum(past, 0)])
            if self.rate_feedforward:
                rate[i] = amp @ np.where(before, 0.0, self._rate_hist[i, np.maximum(past, 0)])
                change[i] = rate[i] - amp @ np.where((past < 1)[:, None], 0.0,
                                                     self._rate_hist[i, np.maximum(past - 1, 0)])
        # [B E] = [E B]^T
        self._rate_ref_b = np.einsum("nji,nj->ni", R, rate)
        self._accel_ref_b = np.einsum("nji,nj->ni", R, change) / self.dt
        return axis_error_mrp(np.einsum("nji,nj->ni", R, ref), self.burn_axis)

    def rate_reference(self, obs: np.ndarray) -> np.ndarray:
        """(n, 3) the shaped commanded rate in B [rad/s] (zero without rate feed-forward)."""
        return self._rate_ref_b
