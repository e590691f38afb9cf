"""Domain randomisation: one spacecraft of the configured family per reset.

The draws write straight into copies of the nominal ``p`` and ``x`` arrays (a config round
trip costs milliseconds; this costs microseconds). Ranges are uniform; disabled entries
(``None``) draw nothing. Draw order: fill fraction (per tank), slosh mass, length, damping
(per pendulum), inertia, CoM offset, torque (per body axis), thrust (per thruster). The fill
sets every tank-fed (slosh) mass at its share of its tank, pendulums and spring masses alike;
the slosh-mass scale applies to the pendulums.

The rigid reference of a spacecraft (``slosh: false``) has the same slosh masses, locked at
rest, so one seed gives both vehicles the same draws: the same fills, slosh masses and rod
lengths (so the same mass properties), inertia, CoM offset, torque and thrust scales and, after
the randomiser, the same target and initial attitude.
"""

from __future__ import annotations

import itertools

import numpy as np

from slosh_gym.config import SpacecraftConfig
from slosh_gym.dynamics import layout as L
from slosh_gym.dynamics.pendulum import P_PEND_DAMP, P_PEND_L
from slosh_gym.dynamics.registry import PENDULUM, TANK, THRUSTER
from slosh_gym.dynamics.tank import X_TANK_MASS
from slosh_gym.dynamics.thruster import P_THR_FMAX
from slosh_gym.envs.task import RandomizationConfig, Range


def _draw(rng: np.random.Generator, rng_range: Range | None, n: int) -> np.ndarray | None:
    return None if rng_range is None else rng.uniform(rng_range[0], rng_range[1], n)


class Randomizer:
    """Draws the randomised parameters of one spacecraft into its arrays."""

    def __init__(self, cfg: RandomizationConfig, spacecraft: SpacecraftConfig, ip: np.ndarray,
                 p0: np.ndarray, x0: np.ndarray) -> None:
        self.cfg = cfg
        n_pend, n_tank, n_thr = len(spacecraft.pendulums), len(spacecraft.tanks), len(spacecraft.thrusters)
        self.n_pend, self.n_tank, self.n_thr = n_pend, n_tank, n_thr
        fed = L.fed_table(ip)
        self.n_fed = len(fed)
        pend_p = L.table(ip, PENDULUM)[:, L.ROW_P]
        self.i_len = np.array([o + P_PEND_L for o in pend_p], dtype=np.int64)
        self.i_damp = np.array([np.arange(o + P_PEND_DAMP, o + P_PEND_DAMP + 9) for o in pend_p],
                               dtype=np.int64).reshape(n_pend, 9)
        self.i_pend_mass = fed[:, L.FED_X_MASS].copy()
        self.i_tank_mass = L.table(ip, TANK)[:, L.ROW_X] + X_TANK_MASS
        self.i_fmax = L.table(ip, THRUSTER)[:, L.ROW_P] + P_THR_FMAX
        self.pend_tank = fed[:, L.FED_TANK].copy()
        self.attached = self.pend_tank >= 0
        self.capacity = np.array([t.capacity for t in spacecraft.tanks])
        self.length0 = p0[self.i_len].copy()
        self.damp0 = p0[self.i_damp].copy()
        self.fmax0 = p0[self.i_fmax].copy()
        self.inertia0 = p0[L.P_HUB_I_BC:L.P_HUB_I_BC + 9].reshape(3, 3).copy()
        self.com0 = p0[L.P_HUB_R_BCB:L.P_HUB_R_BCB + 3].copy()
        self.pend_mass0 = x0[self.i_pend_mass].copy()
        self.total0 = x0[self.i_tank_mass] + self._per_tank(self.pend_mass0)
        # each attached tank-fed (slosh) mass's share of its tank's propellant; i_pend_mass,
        # pend_tank: every tank-fed mass's x index and tank
        self.share0 = np.zeros(self.n_fed)
        self.share0[self.attached] = self.pend_mass0[self.attached] / self.total0[self.pend_tank[self.attached]]
        self._check(spacecraft)

    def _per_tank(self, pend: np.ndarray) -> np.ndarray:
        """Sum of the attached slosh masses' values per tank."""
        return np.bincount(self.pend_tank[self.attached], pend[self.attached], minlength=self.n_tank)

    def _check(self, spacecraft: SpacecraftConfig) -> None:
        cfg = self.cfg
        if cfg.slosh_mass_scale is not None:
            shares = self._per_tank(self.share0)
            for i, tank in enumerate(spacecraft.tanks):
                if cfg.slosh_mass_scale[1] * shares[i] >= 1.0:
                    raise ValueError(
                        f"task.randomization.slosh_mass_scale: upper bound {cfg.slosh_mass_scale[1]} puts all of "
                        f"tank {tank.name!r}'s propellant into its slosh masses (their share is {shares[i]:.3f})"
                    )
        if cfg.inertia_scale is not None:
            for corner in itertools.product(cfg.inertia_scale, repeat=3):
                eig = np.linalg.eigvalsh(self._inertia(np.array(corner)))
                if eig[0] + eig[1] < eig[2]:
                    raise ValueError(
                        f"task.randomization.inertia_scale: {list(cfg.inertia_scale)} breaks the triangle "
                        f"inequality of the hub's principal moments (scales {list(corner)}: {eig.tolist()})"
                    )

    def _inertia(self, scale: np.ndarray) -> np.ndarray:
        d = np.sqrt(scale)
        return self.inertia0 * np.outer(d, d)

    def apply(self, rng: np.random.Generator, p: np.ndarray, x: np.ndarray, torque_max: np.ndarray,
              max_torque: float) -> None:
        """Draw one spacecraft: p, x hold the nominal arrays and are changed in place;
        torque_max (3) receives the max torque per body axis."""
        cfg = self.cfg
        fill = _draw(rng, cfg.fill_fraction, self.n_tank)
        mass_scale = _draw(rng, cfg.slosh_mass_scale, self.n_pend)
        if fill is not None or mass_scale is not None:
            total = self.total0 if fill is None else fill * self.capacity
            pend = self.pend_mass0.copy()
            pend[self.attached] = self.share0[self.attached] * total[self.pend_tank[self.attached]]
            if mass_scale is not None:
                pend[:self.n_pend] *= mass_scale  # the pendulums lead the tank-fed table
            x[self.i_pend_mass] = pend
            x[self.i_tank_mass] = total - self._per_tank(pend)
        length = _draw(rng, cfg.slosh_length_scale, self.n_pend)
        if length is not None:
            p[self.i_len] = self.length0 * length
        damping = _draw(rng, cfg.slosh_damping_scale, self.n_pend)
        if damping is not None:
            p[self.i_damp] = self.damp0 * damping[:, None]
        inertia = _draw(rng, cfg.inertia_scale, 3)
        if inertia is not None:
            p[L.P_HUB_I_BC:L.P_HUB_I_BC + 9] = self._inertia(inertia).ravel()
        com = _draw(rng, cfg.com_offset_m, 3)
        if com is not None:
            p[L.P_HUB_R_BCB:L.P_HUB_R_BCB + 3] = self.com0 + com
        torque = _draw(rng, cfg.torque_scale, 3)
        torque_max[:] = max_torque if torque is None else max_torque * torque
        thrust = _draw(rng, cfg.thrust_scale, self.n_thr)
        if thrust is not None:
            p[self.i_fmax] = self.fmax0 * thrust
