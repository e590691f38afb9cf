"""What the single environments and the vector environment share.

``TaskSpec`` is what an environment module declares about its task: id, default task, what
it steers, its observation table and its info keys. ``TaskModel`` turns a validated task
and its spec into everything a step needs: the spacecraft's nominal arrays, the kernels'
constants (by name), the spaces, the reset draws and the info dicts. ``SloshEnv`` is the
single-spacecraft ``gymnasium.Env`` on top of it; ``PointingEnv``, ``BurnEnv`` (with the
full documentation) only give their spec.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from slosh_gym.allocation import propellant_rates, rcs_force_matrix
from slosh_gym.config import SpacecraftConfig
from slosh_gym.dynamics import attitude, pendulum, tank, thruster
from slosh_gym.dynamics import layout as L
from slosh_gym.dynamics.registry import PENDULUM, TANK, THRUSTER
from slosh_gym.envs import kernels as K
from slosh_gym.envs import records
from slosh_gym.envs.action import Vehicle, action_layout, agent_thrusters, throttle_mapping
from slosh_gym.envs.desaturation import write_constants as write_desaturation
from slosh_gym.envs.guards import action_array, require_reset, seed_value
from slosh_gym.envs.observation import Entry, ObservationLayout
from slosh_gym.envs.randomization import Randomizer
from slosh_gym.envs.task import GYRO_OFF, TaskConfig, load_task_config
from slosh_gym.spacecraft import (
    TANK_FED_TYPES,
    DynamicsDivergedError,
    Spacecraft,
    build_arrays,
    mass_summary,
    state_block,
    step_error,
)

DEG = math.pi / 180.0
RPM = 2.0 * math.pi / 60.0  # rad/s per rev/min
SLOSH_KEY = "slosh_angles_deg"
TERMINATION_KEY = "termination"
TERMINATION_FIELD = records.OUTPUT_FIELDS.index("termination")
REWARD_FIELD = records.OUTPUT_FIELDS.index("reward")
# diagnostics (fields of records.OUTPUT) every task reports at each reset and step
DIAGNOSTICS = ("attitude_error_deg", "rate_deg_s", "propellant_used_kg")
# diagnostics of a task with the momentum desaturation on
DESATURATION_KEYS = ("desaturating", "desaturation_propellant_kg")


@dataclass(frozen=True)
class TaskSpec:
    """What an environment module declares about its task."""

    env_id: str
    default_task: str
    target: int  # records.ATTITUDE or records.THRUST_AXIS
    burn: bool  # the task has a burn section (engine, duration, throttle)
    observation: Callable[[TaskModel], Sequence[Entry]]  # the observation table
    diagnostics: tuple[str, ...] = DIAGNOSTICS  # info keys beyond the reward terms (fields of records.OUTPUT)
    steering: bool = False  # the task has a steering section (manoeuvres of the commanded direction)
    spin: bool = False  # the task has a spin section (spin and nutation drawn at reset; records.SPIN_AXIS)


def rigid_reference(cfg: SpacecraftConfig) -> SpacecraftConfig:
    """The spacecraft with every slosh mass locked at its rest position (``slosh: false``): the
    same mass properties as the sloshing spacecraft at rest, at every fill, as the locked masses
    still deplete with their tanks."""
    return cfg.with_(**{kind.CONFIG_FIELD: tuple(replace(mass, locked=True) for mass in getattr(cfg, kind.CONFIG_FIELD))
                        for kind in TANK_FED_TYPES})


def _fields_getter(keys: tuple[str, ...]) -> Callable[[tuple[Any, ...]], tuple[Any, ...]]:
    """Picks the values of the fields ``keys`` (in that order, as a tuple) from an output record's
    values (an itemgetter: it pickles with the env)."""
    index = [records.OUTPUT_FIELDS.index(key) for key in keys]
    return operator.itemgetter(*index) if len(index) > 1 else operator.itemgetter(slice(index[0], index[0] + 1))


def _unit(rng: np.random.Generator, n: int) -> np.ndarray:
    u = rng.normal(size=n)
    return u / np.linalg.norm(u)


class TaskModel:
    """A validated task of one environment (its ``TaskSpec``), ready to step."""

    def __init__(self, task: TaskConfig, spec: TaskSpec) -> None:
        self.spec = spec
        self.env_id = env_id = spec.env_id
        for section, wanted in (("burn", spec.burn), ("steering", spec.steering), ("spin", spec.spin)):
            if wanted and getattr(task, section) is None:
                raise ValueError(f"task.{section}: {env_id} needs a {section} section")
            if not wanted and getattr(task, section) is not None:
                raise ValueError(f"task.{section}: {env_id} takes no {section} section")
        self.task = task
        self.spacecraft_config = task.spacecraft if task.slosh else rigid_reference(task.spacecraft)
        sc = self.spacecraft_config
        self.ip, self.p0, self.x0 = build_arrays(sc)
        self.n_pend, self.n_tank = len(sc.pendulums), len(sc.tanks)
        names = [t.name for t in sc.thrusters]

        engine = -1
        if task.burn is not None:
            if task.burn.engine not in names:
                raise ValueError(f"task.burn.engine: must name a thruster of {sc.name!r} {names} "
                                 f"(got {task.burn.engine!r})")
            engine = names.index(task.burn.engine)
        if task.desaturation.enabled and task.action_mode != "wheels":
            raise ValueError(f"task.desaturation.enabled: needs action_mode 'wheels' (got {task.action_mode!r})")
        agent = agent_thrusters(task, sc, engine)
        self.engine = engine
        self.agent_thr = np.array(agent, dtype=np.int64)
        self.agent_thruster_names = tuple(names[k] for k in agent)
        if task.minimum_impulse_bit > 0.0:
            if not agent:
                raise ValueError(f"task.minimum_impulse_bit: needs an action mode with thrusters (got "
                                 f"{task.action_mode!r})")
            full = min(sc.thrusters[k].max_thrust for k in agent) * task.control_period
            if task.minimum_impulse_bit >= full:
                raise ValueError(f"task.minimum_impulse_bit: must be below the impulse of the weakest agent thruster "
                                 f"over one control period ({full:g} N s, nominal thrust x control_period), or "
                                 f"nothing could fire (got {task.minimum_impulse_bit})")
        self.thruster_u = L.input_offsets(self.ip, THRUSTER)  # offset in u of each thruster's throttle
        self.action = action_layout(Vehicle(task, sc, self.ip, self.p0, self.x0, agent))
        self.n_action = self.action.size
        # each action component's floor, below which its physical command no longer changes
        # (agents.policies.expected_command)
        self.command_floor = self.action.floor
        self.n_u = int(self.ip[L.IP_N_U])
        self.axis = np.array(sc.thrusters[engine].direction, dtype=float) if engine >= 0 else np.zeros(3)
        self.observation = ObservationLayout(spec.observation(self))
        self.constants = self._constants()
        self.rest = np.array([pc.pHat_0[0] for pc in sc.pendulums], dtype=float).reshape(-1)
        self.spring_names = [c.name for c in sc.spring_masses]
        # the rigid reference draws the sloshing spacecraft's initial rod angles and rates too (and keeps its
        # locked rods at rest): same episode per seed
        self.n_pend_moving = self.n_pend if task.slosh else 0
        self.randomizer = Randomizer(task.randomization, sc, self.ip, self.p0, self.x0)
        pend = state_block(self.ip, PENDULUM, pendulum.X_SIZE)
        self._i_pend_angles = pend[:, [pendulum.X_PEND_PHI, pendulum.X_PEND_THETA]]
        self._i_pend_rates = pend[:, [pendulum.X_PEND_PHIDOT, pendulum.X_PEND_THETADOT]]
        self._i_max_thrust = L.table(self.ip, THRUSTER)[:, L.ROW_P] + thruster.P_THR_FMAX

        self.action_space = self.action.space
        self.observation_space = self.observation.space
        diagnostics = (*spec.diagnostics, *(DESATURATION_KEYS if task.desaturation.enabled else ()))
        self.step_keys = (*records.REWARD_TERMS, *diagnostics)  # info keys of a step (fields of records.OUTPUT)
        self.reset_keys = diagnostics  # info keys of a reset
        self._step_values = _fields_getter(self.step_keys)
        self._reset_values = _fields_getter(self.reset_keys)

    @property
    def rcs_torque_scale(self) -> np.ndarray:
        """rcs_torque: the torque [N m] of action 1 per body axis (zeros in the other modes)."""
        return (np.array(self.action.entry("rcs_torque_B").scale) if "rcs_torque_B" in self.action.names
                else np.zeros(3))

    def _constants(self) -> np.ndarray:
        """The kernels' task constants (a one-element ``records.TASK`` array)."""
        task, r = self.task, self.task.reward
        tc = np.zeros(1, records.TASK)
        tc["target"] = self.spec.target
        tc["max_rate"] = task.max_rate_deg_s * DEG
        tc["slosh_rate"] = task.slosh_rate_scale_deg_s * DEG
        tc["tolerance"] = r.tolerance_deg * DEG
        tc["w_attitude"] = r.attitude_weight
        tc["w_rate"] = r.rate_weight
        tc["w_effort"] = r.effort_weight
        tc["w_propellant"] = r.propellant_weight
        tc["w_precision"] = r.precision_weight
        tc["precision_floor"] = r.precision_floor_deg * DEG
        tc["bonus"] = r.bonus
        tc["penalty"] = r.termination_penalty
        tc["period"] = task.control_period
        tc["dt"] = task.integrator_dt
        tc["substeps"] = task.substeps
        tc["axis"] = self.axis
        tc["thruster_action"] = records.THRUSTER_ACTIONS[task.thruster_action]
        tc["dry_ends"] = self.action.names == ("throttles",)  # the agent's throttles are its only actuator
        tc["engine"] = self.engine
        self.action.write_constants(tc)
        if "rcs_torque_B" in self.action.names:
            thrusters = [self.spacecraft_config.thrusters[k] for k in self.agent_thr]
            tc["rcs_r"][0, :len(thrusters)] = [t.r_ThB_B for t in thrusters]
            tc["rcs_f"][0, :len(thrusters)] = rcs_force_matrix(thrusters).T
            tc["rcs_cost"][0, :len(thrusters)] = propellant_rates(thrusters)
            tc["rcs_zero_force"] = task.rcs_zero_force
        tc["burn_steps"] = 0 if task.burn is None else round(task.burn.duration / task.control_period)
        manoeuvres = () if task.steering is None else task.steering.manoeuvres
        tc["n_manoeuvres"] = len(manoeuvres)
        for k, m in enumerate(manoeuvres):
            tc["manoeuvre_step"][0, k] = round(m.time / task.control_period)
            tc["manoeuvre_angle"][0, k] = m.angle_deg * DEG
            tc["manoeuvre_ramp"][0, k] = round(m.duration / task.control_period)
        if task.spin is not None:
            spin = task.spin
            tc["max_nutation"] = spin.max_nutation_deg * DEG
            tc["transverse_scale"] = spin.transverse_rate_scale_deg_s * DEG
            tc["spin_scale"] = spin.spin_rate_scale_rpm * RPM
            i_c = mass_summary(self.p0, self.ip, self.x0)[3]
            tc["spin_inertia"] = 0.5 * (i_c[0, 0] + i_c[1, 1]), i_c[2, 2]
        tc["gyro_noise"] = task.gyro.noise_deg_s * DEG
        tc["gyro_walk"] = task.gyro.bias_walk_deg_s_per_sqrt_s * DEG * math.sqrt(task.control_period)
        tc["min_impulse"] = task.minimum_impulse_bit
        write_desaturation(tc, task.desaturation, self.spacecraft_config, self.engine, self.thruster_u,
                           mass_summary(self.p0, self.ip, self.x0)[1])
        self.observation.write_offsets(tc)
        return tc

    # ---- what agents read of the nominal spacecraft and of a state ---------------------------
    def nominal_mass_properties(self) -> dict[str, Any]:
        """mass [kg], r_CB_B [m], I_sc_B about B and I_sc_C about the CoM [kg m^2] of the nominal
        spacecraft (nominal fill, slosh masses at rest): ``Spacecraft.mass_properties`` at x0."""
        m, c, i_b, i_c = mass_summary(self.p0, self.ip, self.x0)
        return {"mass": m, "r_CB_B": c, "I_sc_B": i_b, "I_sc_C": i_c}

    def propellant_slots(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(indices into x of each tank's own propellant mass, of each tank-fed (slosh) mass's mass,
        that mass's tank index or -1), the tank-fed masses in the core's order (copies)."""
        fed = L.fed_table(self.ip)
        return (L.table(self.ip, TANK)[:, L.ROW_X] + tank.X_TANK_MASS, fed[:, L.FED_X_MASS].copy(),
                fed[:, L.FED_TANK].copy())

    def max_thrust(self, p: np.ndarray) -> np.ndarray:
        """Each thruster's max thrust [N] in the parameters ``p`` (one spacecraft's, or a batch's rows)."""
        return p[..., self._i_max_thrust]

    def thruster_actions(self, throttle: np.ndarray) -> np.ndarray:
        """The action components that command these throttles in [0, 1] (inverse of the task's
        ``thruster_action`` mapping)."""
        scale, _, shift = throttle_mapping(self.task.thruster_action)
        return np.asarray(throttle, dtype=float) / scale - shift

    # ---- per-spacecraft buffers and reset ---------------------------------------------------
    def buffers(self, n: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Zeroed (ep, a, obs, out, slosh) for one spacecraft (n None: ep and out are
        one-element record arrays) or a batch of n."""
        lead = (1,) if n is None else (n,)
        rows = () if n is None else (n,)
        return (np.zeros(lead, records.EPISODE), np.zeros((*rows, self.n_action)),
                np.zeros((*rows, self.observation.size), dtype=np.float32), np.zeros(lead, records.OUTPUT),
                np.zeros((*rows, self.n_pend)))

    def reset_arrays(self, rng: np.random.Generator, p: np.ndarray, x: np.ndarray, u: np.ndarray,
                     ep: np.void, a: np.ndarray) -> None:
        """Draw the next episode's spacecraft and initial state into one spacecraft's arrays
        (``ep``: its record)."""
        task, init = self.task, self.task.initial
        p[:] = self.p0
        x[:] = self.x0
        u[:] = 0.0
        for name in records.EPISODE_FIELDS:
            ep[name] = 0.0
        a[:] = 0.0
        self.randomizer.apply(rng, p, x, ep["torque_max"], task.max_torque)
        q_rn = tuple(_unit(rng, 4))
        half = 0.5 * DEG * rng.uniform(0.0, init.max_error_deg)
        q_br = (math.cos(half), *(math.sin(half) * _unit(rng, 3)))
        x[L.X_SIGMA_BN:L.X_SIGMA_BN + 3] = attitude.quat_to_mrp(attitude.quat_mul(q_rn, q_br))
        x[L.X_OMEGA_BN_B:L.X_OMEGA_BN_B + 3] = _unit(rng, 3) * (DEG * rng.uniform(0.0, init.max_rate_deg_s))
        shape, n = (self.n_pend, 2), self.n_pend_moving
        x[self._i_pend_angles[:n]] = rng.uniform(-init.slosh_angle_deg, init.slosh_angle_deg, shape)[:n] * DEG
        x[self._i_pend_rates[:n]] = rng.uniform(-init.slosh_rate_deg_s, init.slosh_rate_deg_s, shape)[:n] * DEG
        ep["q_RN"] = q_rn
        if task.spin is not None:  # before the CoM velocity below, which depends on the body rates
            self._spin_up(rng, p, x)
        if task.burn is not None:  # the burn engine: self.engine >= 0
            ep["d_N"] = attitude.quat_rotate(q_rn, tuple(self.axis))
            ep["v_C0"] = ep["v_C_last"] = K.com_velocity(p, self.ip, x, u, np.empty(K.eval_work_size(self.ip)))
            u[self.thruster_u[self.engine]] = task.burn.throttle
        if task.steering is not None:
            ep["turn_axis_N"] = attitude.quat_rotate(q_rn, tuple(self._turn_axis_B(rng)))
        ep["prop0"] = K.propellant_total(p, self.ip, x)
        if task.gyro != GYRO_OFF:  # the last draw: without gyro errors every other draw is as before
            ep["gyro_key"] = float(rng.integers(0, 2**53))
        stiff = self.stiff_springs(p, x)
        if stiff:
            raise ValueError(f"{stiff} (this episode's draw: task.randomization, e.g. its fill_fraction)")

    def _spin_up(self, rng: np.random.Generator, p: np.ndarray, x: np.ndarray) -> None:
        """Body rates of the drawn spin rate omega_3, nutation angle theta and phase phi (drawn after
        the attitude, in this order): the angular momentum about the CoM, I_C omega, lies at theta from b3 with its
        transverse part at phi from b1 (exact for the drawn vehicle: its slosh masses are at rest in B)."""
        spin = self.task.spin
        assert spin is not None, "a task without a spin section is not spun up"
        rate = rng.uniform(*spin.spin_rate_rpm) * RPM
        theta = rng.uniform(*spin.nutation_deg) * DEG
        phase = rng.uniform(*spin.phase_deg) * DEG
        h_dir = np.array([math.sin(theta) * math.cos(phase), math.sin(theta) * math.sin(phase), math.cos(theta)])
        omega = np.linalg.solve(mass_summary(p, self.ip, x)[3], h_dir)
        x[L.X_OMEGA_BN_B:L.X_OMEGA_BN_B + 3] = omega * (rate / omega[2])

    def stiff_springs(self, p: np.ndarray, x: np.ndarray) -> str | None:
        """What is wrong when a spring mass's mode (its tank drained) outgrew the integrator step,
        for one spacecraft's (p, x) or a batch's; None when none did."""
        return step_error(self.spacecraft_config, p, self.ip, x, self.task.integrator_dt, "integrator_dt")

    def _turn_axis_B(self, rng: np.random.Generator) -> np.ndarray:
        """A random unit vector normal to the thrust axis (drawn last, after the v0 draws)."""
        w = np.cross(self.axis, _unit(rng, 3))
        return w / np.linalg.norm(w)

    # ---- info dicts ---------------------------------------------------------------------------
    # Each info is a fresh dict: wrappers and callbacks may keep a step's info (SB3's Monitor and
    # VecEnv add keys to it), so one reused across steps would change under them. Its values come
    # from one conversion of the output record to Python values (``out.item()`` or a row of
    # ``OUT.tolist()``) picked by field index, not from one field lookup per key.
    def reset_info(self, values: tuple[Any, ...], slosh: np.ndarray) -> dict[str, Any]:
        """Info of a reset: the diagnostics. ``values``: the output record as Python values (a row of
        ``OUT.tolist()``); ``slosh``: the rod angles, an array the info may keep (a copy)."""
        info = dict(zip(self.reset_keys, self._reset_values(values), strict=True))
        info[SLOSH_KEY] = slosh
        return info

    def step_info(self, values: tuple[Any, ...], slosh: np.ndarray) -> dict[str, Any]:
        """Info of a step: every reward term, the diagnostics and, when the step ended the
        episode, the termination reason (arguments as for ``reset_info``)."""
        info = dict(zip(self.step_keys, self._step_values(values), strict=True))
        info[SLOSH_KEY] = slosh
        code = values[TERMINATION_FIELD]
        if code != records.NOT_DONE:
            info[TERMINATION_KEY] = records.TERMINATIONS[code]
        return info


class SloshEnv(gym.Env[np.ndarray, np.ndarray]):
    """One spacecraft of a task (its ``task_spec``); the subclasses document the task."""

    metadata: dict[str, Any] = {"render_modes": ["human", "rgb_array"], "render_fps": 5}
    task_spec: ClassVar[TaskSpec]

    def __init__(self, render_mode: str | None = None,
                 spacecraft: str | Path | Mapping[str, Any] | SpacecraftConfig | None = None,
                 task: str | Path | Mapping[str, Any] | None = None, **overrides: Any) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: must be one of {self.metadata['render_modes']} or None "
                             f"(got {render_mode!r})")
        self.task = load_task_config(task, self.task_spec.default_task, spacecraft, **overrides)
        self.model = TaskModel(self.task, self.task_spec)
        m = self.model
        self.spacecraft = Spacecraft.from_arrays(m.spacecraft_config, m.ip, m.p0.copy(), m.x0.copy())
        self.action_space = self.model.action_space
        self.observation_space = self.model.observation_space
        self.metadata = {**self.metadata, "render_fps": 1.0 / self.task.control_period}
        self.render_mode = render_mode
        self._ep, self._a, self._obs, self._out, self._slosh = self.model.buffers()
        sc = self.spacecraft
        self._scratch = np.empty(K.step_scratch_size(sc.ip, sc.x.shape[0], sc.u.shape[0]))  # of K.step
        self._work = self._scratch[-K.eval_work_size(sc.ip):]  # evaluate's part of it
        # the arrays K.step_one takes after the action, looked up once (all live as long as the
        # env; a copy of the env copies the tuple with them)
        self._step_arrays = (sc.p, sc.ip, sc.x, sc.u, self._ep, self._a, self.model.constants, self.model.agent_thr,
                             self.model.rest, self._obs, self._out, self._slosh, self._scratch)
        self._action_shape = (self.model.n_action,)
        self._evaluated = not self.model.spring_names  # else the spring-step check of the new state comes first
        self._renderer: Any = None
        self._was_reset = False

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Draw a new spacecraft and initial state from ``self.np_random`` (``options``: unused)."""
        super().reset(seed=seed_value("seed", seed))
        self._was_reset = True
        sc = self.spacecraft
        self.model.reset_arrays(self.np_random, sc.p, sc.x, sc.u, self._ep[0], self._a)
        sc.time = 0.0
        self._evaluate()
        if self.render_mode == "human":
            self.render()
        return self._obs.copy(), self.model.reset_info(self._out.item(0), self._slosh.copy())

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Apply the action for one control period (see the class docstring); ``ResetNeededError``
        before the first reset. One compiled call (``kernels.step``) without spring masses; with
        them, the new state's spring-step check comes before the evaluation."""
        require_reset(self._was_reset)
        act = action_array("action", action)
        if act.shape != self._action_shape:
            raise ValueError(f"action: must have shape {self._action_shape} (got {act.shape})")
        status = K.step_one(act, *self._step_arrays, self._evaluated)
        sc = self.spacecraft
        if status == records.ACTION_NOT_FINITE:
            raise ValueError(f"action: must be finite (got {act.tolist()})")
        if status == records.ALLOCATION_LIMIT:
            raise RuntimeError(f"after t={sc.time:.3f} s: the RCS allocation stopped at its iteration limit; "
                               "reset the env")
        if status == records.DIVERGED:
            raise DynamicsDivergedError(f"state became non-finite after t={sc.time:.3f} s; reset the env "
                                        f"(integrator_dt={self.task.integrator_dt} may be too large)")
        if not self._evaluated:
            stiff = self.model.stiff_springs(sc.p, sc.x)
            if stiff:
                raise DynamicsDivergedError(f"after t={sc.time:.3f} s: {stiff}; reset the env")
            self._evaluate()
        sc.time += self.task.control_period
        if self.render_mode == "human":
            self.render()
        values = self._out.item(0)
        terminated = values[TERMINATION_FIELD] != records.NOT_DONE
        return self._obs.copy(), values[REWARD_FIELD], terminated, False, self.model.step_info(values,
                                                                                              self._slosh.copy())

    def episode_steps(self) -> np.ndarray:
        """Env steps since the last reset, as a one-element array (the vector env's: one per sub-env)."""
        return self._ep["step"].astype(np.int64)

    def _evaluate(self) -> None:
        sc, m = self.spacecraft, self.model
        K.evaluate(sc.p, sc.ip, sc.x, sc.u, self._ep[0], self._a, m.constants, m.agent_thr, m.rest, self._obs,
                   self._out[0], self._slosh, self._work)

    def render(self) -> np.ndarray | None:
        """An RGB frame (``rgb_array``) or a window update (``human``) of the current state."""
        if self.render_mode is None:
            gym.logger.warn(f"render() without a render_mode; make the env with render_mode in "
                            f"{self.metadata['render_modes']}")
            return None
        if self._renderer is None:
            from slosh_gym.envs.rendering import make_renderer

            self._renderer = make_renderer(self.render_mode, self.metadata["render_fps"])
        sc = self.spacecraft
        return self._renderer.draw(self.model, sc.p, sc.x, self._ep[0], self._obs, self._out[0], sc.time)

    def __getstate__(self) -> dict[str, Any]:
        """Pickle, cloudpickle and deepcopy leave the renderer behind (a figure, fonts, a window:
        nothing of the env's state); the copy draws a new one at its first ``render()``."""
        return {**self.__dict__, "_renderer": None}

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
