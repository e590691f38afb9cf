"""The ``Spacecraft``: builds the compiled model's flat arrays from a config, steps it and
reports its state, energy, momentum and mass properties.

Python here is for building and inspecting; stepping runs entirely in the compiled core
(``slosh_gym.dynamics.integrator``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from slosh_gym.checks import check_real_array
from slosh_gym.config import SpacecraftConfig, load_spacecraft_config
from slosh_gym.dynamics import layout as L
from slosh_gym.dynamics.equations import energy_momentum, equations_of_motion, mass_properties
from slosh_gym.dynamics.integrator import NON_FINITE, rk4_run, scratch_size
from slosh_gym.dynamics.registry import EFFECTORS, source_type

SOURCE = source_type()  # the tanks' type


class DynamicsDivergedError(FloatingPointError):
    """The state stopped being finite during integration (the last finite state is kept)."""


def step_error(cfg: SpacecraftConfig, p: np.ndarray, ip: np.ndarray, x: np.ndarray, dt: float,
               step: str = "dt") -> str | None:
    """What is wrong, if an effector's mode at the state ``x`` is beyond RK4's stability for the
    step ``dt`` (each type's ``step_error``: the spring masses'); else None. p, x: one
    spacecraft's, or a batch's with a leading axis."""
    for t, kind in enumerate(EFFECTORS):
        entries = getattr(cfg, kind.CONFIG_FIELD)
        if hasattr(kind, "step_error") and entries:
            error = kind.step_error([e.name for e in entries], p, L.table(ip, t), x, dt, step)
            if error:
                return str(error)
    return None


def build_arrays(cfg: SpacecraftConfig) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(ip, p, x0) of the compiled model for a validated config: each effector type packs its
    own config section into the blocks the layout tables give it."""
    tanks = getattr(cfg, EFFECTORS[SOURCE].CONFIG_FIELD)
    tank_index = {t.name: i for i, t in enumerate(tanks)}
    groups = [getattr(cfg, kind.CONFIG_FIELD) for kind in EFFECTORS]
    links = [[kind.link(c, tank_index) for c in group] for kind, group in zip(EFFECTORS, groups, strict=True)]
    ip = L.build_ip(EFFECTORS, links, len(tanks), cfg.depletion == "fully_coupled")
    n_p, n_x, _ = L.sizes(ip, EFFECTORS)
    p = np.zeros(n_p)
    x = np.zeros(n_x)

    p[L.P_HUB_MASS] = cfg.hub.mass
    p[L.P_HUB_R_BCB:L.P_HUB_R_BCB + 3] = cfg.hub.r_BcB_B
    p[L.P_HUB_I_BC:L.P_HUB_I_BC + 9] = np.asarray(cfg.hub.I_hub_Bc).ravel()
    s = cfg.initial_state
    x[L.X_R_BN_N:L.X_R_BN_N + 3] = s.r_BN_N
    x[L.X_V_BN_N:L.X_V_BN_N + 3] = s.v_BN_N
    x[L.X_SIGMA_BN:L.X_SIGMA_BN + 3] = s.sigma_BN
    x[L.X_OMEGA_BN_B:L.X_OMEGA_BN_B + 3] = s.omega_BN_B
    for t, (kind, group) in enumerate(zip(EFFECTORS, groups, strict=True)):
        for c, rows in zip(group, L.table(ip, t), strict=True):
            po, xo, co = rows[L.ROW_P], rows[L.ROW_X], rows[L.ROW_C]
            kind.pack(c, p[po:po + kind.P_SIZE], x[xo:xo + kind.X_SIZE], x[co:co + kind.C_SIZE])
    return ip, p, x


def mass_summary(p: np.ndarray, ip: np.ndarray, x: np.ndarray) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    """(mass [kg], r_CB_B [m], inertia about B, about the CoM [kg m^2]) of the spacecraft at the
    state x, slosh masses where they are (parallel-axis theorem on the core's sums)."""
    out = np.zeros(13)
    mass_properties(p, ip, x, out)
    m, c, i_b = out[0], out[1:4], out[4:].reshape(3, 3)
    return float(m), c, i_b, i_b - m * (np.dot(c, c) * np.eye(3) - np.outer(c, c))


TANK_FED_TYPES = tuple(kind for kind in EFFECTORS if kind.TANK_FED)


def tank_fed_masses(cfg: SpacecraftConfig) -> list[Any]:
    """The configs of every tank-fed mass (slosh masses of any type), in the order of the
    core's tank-fed table."""
    return [mass for kind in TANK_FED_TYPES for mass in getattr(cfg, kind.CONFIG_FIELD)]


def state_block(ip: np.ndarray, t: int, size: int) -> np.ndarray:
    """(n, size) indices into x of the integrated states of every instance of effector type t."""
    return L.block(L.table(ip, t), L.ROW_X, size)


def state_view(ip: np.ndarray, t: int) -> np.ndarray:
    """Indices into x of what ``Spacecraft.effector_blocks`` shows of type t: (n, X_SIZE) of
    its states, or (n,) of the one its module names as ``X_VIEW``."""
    kind = EFFECTORS[t]
    block = state_block(ip, t, kind.X_SIZE)
    view: int | None = getattr(kind, "X_VIEW", None)
    return block if view is None else block[:, view]


# the inspection views the effector modules define (``VIEWS``: functions of (p, x, rows), rows
# their type's ``layout.table``), by name, with their type index: ``Spacecraft.<name>()``
VIEWS = {name: (t, getattr(kind, name)) for t, kind in enumerate(EFFECTORS) for name in getattr(kind, "VIEWS", ())}
# the inputs the actuated types take (``INPUT``: the keyword of ``Spacecraft.set_inputs``)
INPUTS = {kind.INPUT: t for t, kind in enumerate(EFFECTORS) if hasattr(kind, "INPUT")}


class Spacecraft:
    """A configured spacecraft with its current state.

    >>> sc = Spacecraft("memo_test_case")
    >>> sc.step(dt=1e-3, n_steps=1000)          # 1 s, zero input
    >>> sc.energy_momentum()["rot_energy"]       # J
    """

    def __init__(self, config: str | Path | Mapping[str, Any] | SpacecraftConfig) -> None:
        cfg = load_spacecraft_config(config)
        self._take(cfg, *build_arrays(cfg))

    @classmethod
    def from_arrays(cls, config: SpacecraftConfig, ip: np.ndarray, p: np.ndarray, x0: np.ndarray) -> Spacecraft:
        """The spacecraft of a validated config whose arrays ``build_arrays`` already built (no second
        validation or build); it keeps ``p`` and ``x0`` as its own, so pass copies of shared arrays."""
        sc = cls.__new__(cls)
        sc._take(config, ip, p, x0)
        return sc

    def _take(self, config: SpacecraftConfig, ip: np.ndarray, p: np.ndarray, x0: np.ndarray) -> None:
        self.config = config
        self.ip, self.p, self.x0 = ip, p, x0
        self.x = self.x0.copy()
        self.counts = {kind.CONFIG_FIELD: len(getattr(config, kind.CONFIG_FIELD)) for kind in EFFECTORS}
        self.u = np.zeros(self.ip[L.IP_N_U])
        self._u_index = {name: L.input_offsets(self.ip, t) for name, t in INPUTS.items()}
        # indices into x of each effector type's states, by config section (``effector_blocks``)
        self._x_index = {kind.CONFIG_FIELD: state_view(self.ip, t) for t, kind in enumerate(EFFECTORS) if kind.X_SIZE}
        self.scratch = np.empty(scratch_size(self.ip, self.x.shape[0], self.u.shape[0]))  # for rk4_run
        self.time = 0.0

    # ---- stepping ---------------------------------------------------------------------------
    def reset(self) -> None:
        """Back to the configured initial state."""
        self.x[:] = self.x0
        self.time = 0.0

    def set_inputs(self, torque_B: Any = None, **inputs: Any) -> None:
        """Hold an external torque L_B [N m] and the actuated effectors' inputs from now on, by the
        keyword their module names (``INPUT``): ``throttle`` of the thrusters in [0, 1],
        ``wheel_torque`` of the reaction wheels [N m] (limited by the core: ``reaction_wheel.limit_input``)."""
        if torque_B is not None:
            self.u[L.U_TORQUE_B:L.U_TORQUE_B + 3] = _finite_vector("torque_B", torque_B, 3)
        for name, value in inputs.items():
            if name not in INPUTS:
                raise TypeError(f"set_inputs: unknown input {name!r} (inputs: torque_B, {', '.join(INPUTS)})")
            if value is None:
                continue
            kind = EFFECTORS[INPUTS[name]]
            values = _finite_vector(name, value, self.counts[kind.CONFIG_FIELD])
            low, high = getattr(kind, "INPUT_BOUNDS", (-math.inf, math.inf))
            if np.any(values < low) or np.any(values > high):
                raise ValueError(f"{name}: must lie in [{low:g}, {high:g}] (got {values.tolist()})")
            self.u[self._u_index[name]] = values

    def step(self, dt: float, n_steps: int = 1, torque_B: Any = None, **inputs: Any) -> None:
        """Advance n_steps RK4 steps of dt [s] with the inputs held (compiled loop; inputs as for
        ``set_inputs``)."""
        if not (dt > 0.0 and math.isfinite(dt)):
            raise ValueError(f"dt: must be a finite number > 0 (got {dt!r})")
        if int(n_steps) != n_steps or n_steps < 0:
            raise ValueError(f"n_steps: must be a whole number >= 0 (got {n_steps!r})")
        self.set_inputs(torque_B, **inputs)
        stiff = step_error(self.config, self.p, self.ip, self.x, dt)
        if stiff:
            raise ValueError(stiff)
        start = self.x.copy()
        status = rk4_run(self.p, self.ip, self.x, self.u, float(dt), int(n_steps), self.scratch)
        if status == NON_FINITE:
            self.x[:] = start
            raise DynamicsDivergedError(
                f"state became non-finite within {n_steps} steps of dt={dt} from t={self.time}; "
                "state restored to the start of the call (stiff damping needs a smaller dt)"
            )
        stiff = step_error(self.config, self.p, self.ip, self.x, dt)  # its tank drained in the call
        if stiff:
            self.x[:] = start
            raise DynamicsDivergedError(f"{stiff}; the slosh mass drained within {n_steps} steps from "
                                        f"t={self.time}, state restored to the start of the call")
        self.time += dt * n_steps

    def effector_blocks(self, vec: np.ndarray) -> dict[str, np.ndarray]:
        """The effector states of an x-shaped vector (x itself, or xdot) by config section, as
        each type's ``X_VIEW`` says: pendulums (N, 5) phi, theta, phiDot, thetaDot, mass; tanks
        (N,) propellant mass; spring_masses (N, 3) rho, rhoDot, mass; reaction_wheels (N,) Omega. Copies."""
        return {name: vec[index] for name, index in self._x_index.items()}

    def derivatives(self) -> np.ndarray:
        """xdot at the current state and inputs (no burnout limiting)."""
        xdot = np.zeros_like(self.x)
        equations_of_motion(self.p, self.ip, self.x, self.u, xdot, np.zeros(self.ip[L.IP_W_SIZE]))
        return xdot

    # ---- inspection -------------------------------------------------------------------------
    def energy_momentum(self) -> dict[str, Any]:
        """orb_energy [J], rot_energy [J], orb_ang_mom_N, rot_ang_mom_C_N [N m s], lin_mom_N
        [N s], all inertial; rot_* about the system CoM (memo 000 Eqs. 83, 87)."""
        out = np.zeros(12)
        energy_momentum(self.p, self.ip, self.x, self.u, np.empty(self.ip[L.IP_W_SIZE]), out)
        return {
            "orb_energy": float(out[0]),
            "rot_energy": float(out[1]),
            "orb_ang_mom_N": out[2:5].copy(),
            "rot_ang_mom_C_N": out[5:8].copy(),
            "lin_mom_N": out[8:11].copy(),
        }

    def mass_properties(self) -> dict[str, Any]:
        """mass [kg], r_CB_B [m], I_sc_B about B and I_sc_C about the CoM [kg m^2]."""
        m, c, i_b, i_c = mass_summary(self.p, self.ip, self.x)
        return {"mass": m, "r_CB_B": c, "I_sc_B": i_b, "I_sc_C": i_c}

    @property
    def sigma_BN(self) -> np.ndarray:
        return self.x[L.X_SIGMA_BN:L.X_SIGMA_BN + 3].copy()

    @property
    def omega_BN_B(self) -> np.ndarray:
        return self.x[L.X_OMEGA_BN_B:L.X_OMEGA_BN_B + 3].copy()

    @property
    def r_BN_N(self) -> np.ndarray:
        return self.x[L.X_R_BN_N:L.X_R_BN_N + 3].copy()

    @property
    def v_BN_N(self) -> np.ndarray:
        return self.x[L.X_V_BN_N:L.X_V_BN_N + 3].copy()

    if TYPE_CHECKING:  # the views below, as a type checker sees them (at run time: real methods)
        def __getattr__(self, name: str) -> Callable[[], Any]: ...

    def propellant_masses(self) -> np.ndarray:
        """Total propellant per tank: own mass plus its tank-fed (slosh) masses [kg]."""
        rows = L.table(self.ip, SOURCE)
        total = self.x[rows[:, L.ROW_X] + EFFECTORS[SOURCE].X_MASS]
        for tank_index, x_mass, *_ in L.fed_table(self.ip):
            if tank_index >= 0:
                total[tank_index] += self.x[x_mass]
        return total


def _view_method(name: str, t: int, view: Callable[[np.ndarray, np.ndarray, np.ndarray], Any]) -> Callable[..., Any]:
    def method(self: Spacecraft) -> Any:
        return view(self.p, self.x, L.table(self.ip, t))

    method.__name__ = method.__qualname__ = name
    method.__doc__ = view.__doc__
    return method


# the effector modules' inspection views (``VIEWS``) as methods, e.g. ``pendulum_states()``,
# ``slosh_positions()``, ``wheel_speeds()``, ``tank_masses()``
for _name, (_t, _view) in VIEWS.items():
    setattr(Spacecraft, _name, _view_method(_name, _t, _view))


def _finite_vector(name: str, value: Any, size: int) -> np.ndarray:
    """``value`` as ``size`` finite real numbers (no booleans, strings or complex numbers);
    ``ValueError`` naming the input otherwise."""
    array = check_real_array(name, value)
    if array.shape != (size,) or not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: must be {size} finite numbers (got {value!r})")
    return array
