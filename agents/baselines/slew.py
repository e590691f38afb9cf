"""Pointing's strongest classical baseline: a rate-limited eigenaxis slew (bang-coast-bang
profile) tracked by the MRP-PD law of ``agents.baselines.mrp``.

At each episode's start the baseline reads the error sigma_BR (``attitude_error``): the
principal axis e and angle Phi0 of the rotation from the target R to B. The reference frame D
turns from B's start attitude to R about e, its angle theta(t) from 0 to Phi0 with constant
acceleration alpha, a coast at the rate limit w (gain ``slew_rate_deg_s``; None: no coast,
a bang-bang profile) and constant deceleration. alpha = ``slew_accel_fraction`` of the largest
acceleration about e the nominal torque limit allows (max_torque / max_j |(I e)_j|), leaving
the rest to the feedback. The PD law tracks D::

    L = -K sigma_BD - P (omega_BN - omega_DN) + I omega_DN' + omega_BN x I omega_BN

with [BD] = [BR] [DR]^T, [DR] the rotation about e by Phi0 - theta(t), omega_DN = -theta' e
and omega_DN' = -theta'' e (in D, rotated into B). Without a rate limit and at alpha -> inf this is
the plain MRP-PD regulator.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from agents.baselines.mrp import MRPFeedback


def bang_coast_bang(angle: np.ndarray, accel: np.ndarray, rate: float | None, t: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(theta, theta', theta'') at times t of a rest-to-rest slew through ``angle`` [rad] with
    acceleration ``accel`` [rad/s^2] and coast rate ``rate`` [rad/s] (None: no limit)."""
    peak = np.sqrt(angle * accel)  # the bang-bang profile's peak rate
    w = peak if rate is None else np.minimum(peak, rate)
    ta = w / np.maximum(accel, 1e-300)  # acceleration phase
    tc = np.where(w > 0, (angle - w * ta) / np.maximum(w, 1e-300), 0.0)  # coast phase
    end = 2.0 * ta + tc
    t1, t2 = np.minimum(t, ta), np.clip(t - ta, 0.0, tc)
    t3 = np.clip(t - ta - tc, 0.0, ta)
    theta = 0.5 * accel * t1 ** 2 + w * t2 + w * t3 - 0.5 * accel * t3 ** 2
    rate_t = np.where(t < ta, accel * t, np.where(t < ta + tc, w, np.maximum(w - accel * (t - ta - tc), 0.0)))
    acc = np.where(t < ta, accel, np.where(t < ta + tc, 0.0, np.where(t < end, -accel, 0.0)))
    done = t >= end
    return np.where(done, angle, theta), np.where(done, 0.0, rate_t), acc


def principal_dcm(e: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """(n, 3, 3) DCMs of rotations about unit axes e (n, 3) by ``angle`` (n,):
    cos I - sin [e x] + (1 - cos) e e^T."""
    c, s = np.cos(angle)[:, None, None], np.sin(angle)[:, None, None]
    cross = np.zeros((len(e), 3, 3))
    cross[:, 0, 1], cross[:, 0, 2], cross[:, 1, 2] = -e[:, 2], e[:, 1], -e[:, 0]
    cross -= cross.transpose(0, 2, 1)
    return c * np.eye(3) - s * cross + (1.0 - c) * np.einsum("ni,nj->nij", e, e)


def dcm_to_mrp(C: np.ndarray) -> np.ndarray:
    """(n, 3) MRP (|sigma| <= 1) of DCMs (n, 3, 3), through the principal rotation."""
    cos = np.clip(0.5 * (np.trace(C, axis1=1, axis2=2) - 1.0), -1.0, 1.0)
    angle = np.arccos(cos)
    v = np.stack([C[:, 1, 2] - C[:, 2, 1], C[:, 2, 0] - C[:, 0, 2], C[:, 0, 1] - C[:, 1, 0]], axis=1)
    norm = np.linalg.norm(v, axis=1, keepdims=True)
    e = np.where(norm > 1e-12, v / np.maximum(norm, 1e-12), 0.0)
    return e * np.tan(angle / 4.0)[:, None]


class EigenaxisSlew(MRPFeedback):
    """MRP-PD tracking a rate-limited bang-coast-bang eigenaxis slew (module doc)."""

    def reset(self, env: Any) -> None:
        super().reset(env)
        if self.burn_axis is not None:
            raise ValueError(f"baseline {self.name}: needs an attitude task (Pointing); got {self._base.model.env_id}")
        self.dt = self._base.task.control_period
        rate = self.gains["slew_rate_deg_s"]
        self.rate_limit = None if rate is None else math.radians(rate)
        self._n = 0

    def _profile(self, obs: np.ndarray) -> None:
        """Start each fresh episode's slew; the reference's [BD], omega_DN and omega_DN' in B."""
        n = obs.shape[0]
        steps = self.episode_steps()
        sigma = self.observation.read(obs, "attitude_error")
        if self._n != n:
            self._n, self._e, self._angle, self._accel = n, np.zeros((n, 3)), np.zeros(n), np.ones(n)
        fresh = steps == 0
        if fresh.any():
            self._e[fresh], self._angle[fresh] = self._split(sigma[fresh])
            ie = np.abs(self._e[fresh] @ self.inertia.T).max(axis=1)
            self._accel[fresh] = self.gains["slew_accel_fraction"] * self.nominal_max_torque / np.maximum(ie, 1e-12)
        theta, rate, acc = bang_coast_bang(self._angle, self._accel, self.rate_limit, steps * self.dt)
        C_br = principal_dcm(*self._split(sigma))
        C_dr = principal_dcm(self._e, self._angle - theta)
        self._C_bd = C_br @ C_dr.transpose(0, 2, 1)
        self._w_ref = np.einsum("nij,nj->ni", self._C_bd, -rate[:, None] * self._e)
        self._a_ref = np.einsum("nij,nj->ni", self._C_bd, -acc[:, None] * self._e)

    @staticmethod
    def _split(sigma: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Principal axes (n, 3) and angles (n,) of MRPs (n, 3)."""
        s = np.linalg.norm(sigma, axis=1)
        e = np.where(s[:, None] > 1e-12, sigma / np.maximum(s, 1e-12)[:, None], 0.0)
        return e, 4.0 * np.arctan(s)

    def error_mrp(self, obs: np.ndarray) -> np.ndarray:
        self._profile(obs)
        return dcm_to_mrp(self._C_bd)

    def rate_reference(self, obs: np.ndarray) -> np.ndarray:
        return self._w_ref

    def feedforward(self, obs: np.ndarray) -> np.ndarray:
        return self._a_ref @ self.inertia.T
