"""Task configuration of the environments: one schema, validated once at the boundary.

A task is a YAML file in ``configs/tasks/`` (named without ``.yaml``), a YAML path or a dict.
Every task extends a ``base`` task (default: the environment's own default task) by a deep
merge — nested sections merge key by key, everything else replaces — and keyword overrides
merge last, so a task states only what differs::

    gym.make("SloshGym/Pointing-v0", task="pointing_easy", max_torque=5.0, reward={"bonus": 2.0})

``configs/tasks/pointing.yaml`` is the root (``base: null``) and documents every field.
Invalid values raise ``ValueError`` naming the field, e.g.
``task.reward.rate_weight: must be >= 0 (got -1.0)``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from slosh_gym.checks import (
    check_bool,
    check_keys,
    check_non_negative,
    check_number,
    check_positive,
    field_error,
)
from slosh_gym.config import SpacecraftConfig, load_spacecraft_config
from slosh_gym.resources import read_config

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

# each action mode's entries, in the order of the action (their declarations: slosh_gym.envs.action.ENTRIES);
# wheels: one motor torque per reaction wheel; rcs_torque: a body torque the env allocates to the RCS
ACTION_MODES: dict[str, tuple[str, ...]] = {
    "torque": ("torque_B",),
    "thrusters": ("throttles",),
    "both": ("torque_B", "throttles"),
    "wheels": ("wheel_torques",),
    "rcs_torque": ("rcs_torque_B",),
}
THRUSTER_ACTIONS = ("positive", "affine")  # throttle = max(a, 0) | (a + 1) / 2
MAX_MANOEUVRES = 8
MAX_ACTION = 32  # action components a task can have (torques, throttles, wheel torques)
MAX_WHEELS = 8  # reaction wheels an agent can command
MAX_DESATURATION_THRUSTERS = 16  # RCS thrusters the momentum desaturation can fire
MAX_RCS_THRUSTERS = 24  # RCS thrusters the rcs_torque action mode allocates to
Range = tuple[float, float]


@dataclass(frozen=True)
class InitialConfig:
    """Initial-state distribution, drawn at every reset."""

    max_error_deg: float  # rotation of B from the target frame R: uniform angle in [0, max], random axis
    max_rate_deg_s: float  # |omega_BN|: uniform in [0, max], random direction
    slosh_angle_deg: float  # each pendulum's phi and theta: uniform in [-max, max]
    slosh_rate_deg_s: float  # each pendulum's phi_dot and theta_dot: uniform in [-max, max]


@dataclass(frozen=True)
class RewardConfig:
    """Weights of the reward terms (formula in the environment docstrings)."""

    attitude_weight: float
    rate_weight: float
    effort_weight: float
    propellant_weight: float  # per kg commanded to the agent's thrusters
    precision_weight: float  # log-scaled error term, full at precision_floor_deg
    precision_floor_deg: float
    bonus: float  # per step with the attitude error below tolerance_deg
    tolerance_deg: float
    termination_penalty: float  # once, when an unrecoverable state ends the episode


@dataclass(frozen=True)
class RandomizationConfig:
    """Per-reset domain randomisation: each entry is a uniform range [lo, hi] or None (off)."""

    fill_fraction: Range | None  # per tank: propellant / capacity
    slosh_mass_scale: Range | None  # per pendulum: its share of the tank's propellant
    slosh_length_scale: Range | None  # per pendulum: rod length
    slosh_damping_scale: Range | None  # per pendulum: damping matrix
    inertia_scale: Range | None  # per body axis: hub inertia I -> S I S, S = diag(sqrt(s))
    com_offset_m: Range | None  # per body axis: added to the hub CoM r_BcB_B [m]
    torque_scale: Range | None  # per body axis: max torque
    thrust_scale: Range | None  # per thruster: max thrust


@dataclass(frozen=True)
class BurnConfig:
    """The delta-V burn of SloshGym/Burn-v0."""

    engine: str  # thruster name of the main engine; its direction is the thrust axis
    duration: float  # [s], a whole number of control periods; the episode ends with the burn
    throttle: float  # engine throttle in (0, 1] during the burn


@dataclass(frozen=True)
class Manoeuvre:
    """One step (``duration`` 0) or constant-rate ramp of the commanded thrust direction."""

    time: float  # [s] from the reset, a whole number of control periods
    angle_deg: float  # turn of the commanded direction about the episode's turn axis
    duration: float = 0.0  # [s] of the ramp, a whole number of control periods; 0: a step at time


@dataclass(frozen=True)
class SteeringConfig:
    """The commanded-direction profile of SloshGym/ThrustSteering-v0 and SloshGym/PitchProgram-v0."""

    manoeuvres: tuple[Manoeuvre, ...]  # in time order


@dataclass(frozen=True)
class DesaturationConfig:
    """Momentum desaturation of the reaction wheels with the RCS (``action_mode: wheels``)."""

    enabled: bool
    thrusters: str  # glob pattern (fnmatch) of the RCS thrusters it fires
    start_fraction: float  # starts when a wheel's |Omega| / Omega_max reaches this
    stop_fraction: float  # stops when every wheel's is at or below this (< start_fraction)
    gain: float  # [1/s] RCS torque command -gain * (wheel momentum in B)
    wheel_torque_fraction: float  # in (0, 1]: the wheels' feed-forward stays within this share of their max torque


@dataclass(frozen=True)
class SpinConfig:
    """The spin of SloshGym/SpinNutation-v0: drawn at every reset, observed and bounded."""

    spin_rate_rpm: Range  # omega_3 about b3: uniform in [lo, hi]
    nutation_deg: Range  # angle between b3 and the angular momentum about the CoM: uniform in [lo, hi]
    phase_deg: Range  # direction of the transverse rate in the b1-b2 plane from b1: uniform in [lo, hi]
    max_nutation_deg: float  # termination bound (and the reward's nutation scale)
    transverse_rate_scale_deg_s: float  # observation scale of omega_1, omega_2
    spin_rate_scale_rpm: float  # observation scale of omega_3


@dataclass(frozen=True)
class GyroConfig:
    """Rate-gyro errors on the observed body rates (0: off). The truth (reward, termination,
    dynamics) never sees them."""

    noise_deg_s: float  # white noise: sigma per axis of each sample (one sample per control period)
    bias_walk_deg_s_per_sqrt_s: float  # bias random walk from zero at reset: each step adds sigma this * sqrt(period)


GYRO_OFF = GyroConfig(noise_deg_s=0.0, bias_walk_deg_s_per_sqrt_s=0.0)


@dataclass(frozen=True)
class TaskConfig:
    name: str
    spacecraft: SpacecraftConfig
    action_mode: str  # one of ACTION_MODES
    max_torque: float  # [N m] per body axis, before randomisation
    thrusters: str  # glob pattern (fnmatch) of the thruster names the agent throttles
    rcs_torque_fraction: float  # in (0, 1]: rcs_torque's torque of action 1, a share of the RCS's pure-torque authority
    rcs_zero_force: bool  # rcs_torque: the allocation also makes the net RCS force zero (couples only)
    thruster_action: str  # one of THRUSTER_ACTIONS: how a thruster's action becomes its throttle
    control_period: float  # [s] per env step
    integrator_dt: float  # [s] RK4 step; control_period is a whole multiple of it
    max_rate_deg_s: float  # observation scale of omega and termination bound
    observe_slosh: bool  # append the slosh state to the observation (privileged critics)
    slosh_rate_scale_deg_s: float  # observation scale of the rod rates
    slosh: bool  # False: slosh masses locked at their rest positions (the rigid reference)
    initial: InitialConfig
    reward: RewardConfig
    randomization: RandomizationConfig
    desaturation: DesaturationConfig
    burn: BurnConfig | None
    steering: SteeringConfig | None
    spin: SpinConfig | None = None
    gyro: GyroConfig = GYRO_OFF
    minimum_impulse_bit: float = 0.0  # [N s] an agent thruster's impulse in a control period below it: none

    @property
    def substeps(self) -> int:
        """RK4 steps per env step."""
        return round(self.control_period / self.integrator_dt)


# --------------------------------------------------------------------------------------------
# loading and merging


def _read(name_or_path: str | Path) -> dict[str, Any]:
    if not isinstance(name_or_path, (str, Path)) or str(name_or_path) == "":
        raise field_error("task", "must be a task name, a YAML path or a mapping", name_or_path)
    return read_config(name_or_path, "tasks", "task", "task")


def merge(base: Mapping[str, Any], changes: Mapping[str, Any]) -> dict[str, Any]:
    """Deep merge: mappings merge key by key, other values (and ``spacecraft``) replace."""
    out = dict(base)
    for key, value in changes.items():
        if key != "spacecraft" and isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = merge(out[key], value)
        else:
            out[key] = value
    return out


def resolve(source: str | Path | Mapping[str, Any], default: str, seen: tuple[str, ...] = ()) -> dict[str, Any]:
    """The complete task dict of ``source``, merged over its chain of ``base`` tasks."""
    data = dict(source) if isinstance(source, Mapping) else _read(source)
    base = data.pop("base", default)
    if base is None:
        return data
    if not isinstance(base, str):
        raise field_error("task.base", "must be a task name, a YAML path or null", base)
    if base in seen:
        raise ValueError(f"task.base: cycle of base tasks {[*seen, base]}")
    return merge(resolve(base, default, (*seen, base)), data)


def load_task_config(
    source: str | Path | Mapping[str, Any] | None,
    default: str,
    spacecraft: str | Path | Mapping[str, Any] | SpacecraftConfig | None = None,
    **overrides: Any,
) -> TaskConfig:
    """A validated task: ``source`` (None: ``default``) over its base, then the overrides."""
    data = resolve(default if source is None else source, default)
    if spacecraft is not None:
        overrides["spacecraft"] = spacecraft
    return parse(merge(data, overrides))


# --------------------------------------------------------------------------------------------
# validation


def _share(path: str, value: Any) -> float:
    """A share in (0, 1]."""
    value = check_number(path, value)
    if not 0.0 < value <= 1.0:
        raise field_error(path, "must lie in (0, 1]", value)
    return value


def _rcs_zero_force(value: Any, mode: str) -> bool:
    zero = check_bool("task.rcs_zero_force", value)
    if zero and mode != "rcs_torque":
        raise field_error("task.rcs_zero_force", f"allocates the rcs_torque action: needs action_mode 'rcs_torque' "
                                                 f"(got {mode!r})", value)
    return zero


def _between(path: str, value: Any, lo: float, hi: float) -> float:
    value = check_number(path, value)
    if not lo <= value <= hi:
        raise field_error(path, f"must lie in [{lo}, {hi}]", value)
    return value


def _range(path: str, value: Any, lo: float = -math.inf, hi: float = math.inf, positive: bool = False) -> Range | None:
    if value is None:
        return None
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise field_error(path, "must be null or a range [lo, hi]", value)
    a, b = (check_number(f"{path}[{k}]", v) for k, v in enumerate(value))
    if a > b:
        raise field_error(path, "must have lo <= hi", list(value))
    if positive and a <= 0.0:
        raise field_error(f"{path}[0]", "must be > 0", a)
    if a < lo or b > hi:
        raise field_error(path, f"must lie within [{lo}, {hi}]", list(value))
    return a, b


def _section(path: str, data: Any, cls: type[DataclassInstance]) -> Mapping[str, Any]:
    names = set(cls.__dataclass_fields__)
    return check_keys(path, data, names, names)


def _parse_initial(d: Any, max_rate: float) -> InitialConfig:
    d = _section("task.initial", d, InitialConfig)
    rate = check_non_negative("task.initial.max_rate_deg_s", d["max_rate_deg_s"])
    if rate >= max_rate:
        raise field_error("task.initial.max_rate_deg_s", f"must be < max_rate_deg_s ({max_rate})", rate)
    return InitialConfig(
        max_error_deg=_between("task.initial.max_error_deg", d["max_error_deg"], 0.0, 180.0),
        max_rate_deg_s=rate,
        slosh_angle_deg=_between("task.initial.slosh_angle_deg", d["slosh_angle_deg"], 0.0, 45.0),
        slosh_rate_deg_s=check_non_negative("task.initial.slosh_rate_deg_s", d["slosh_rate_deg_s"]),
    )


def _parse_reward(d: Any) -> RewardConfig:
    d = _section("task.reward", d, RewardConfig)
    out = {k: check_non_negative(f"task.reward.{k}", d[k]) for k in d}
    out["tolerance_deg"] = check_positive("task.reward.tolerance_deg", d["tolerance_deg"])
    out["precision_floor_deg"] = _between("task.reward.precision_floor_deg", d["precision_floor_deg"], 1e-9, 1.0)
    return RewardConfig(**out)


def _parse_randomization(d: Any) -> RandomizationConfig:
    d = _section("task.randomization", d, RandomizationConfig)
    p = "task.randomization."
    return RandomizationConfig(
        fill_fraction=_range(p + "fill_fraction", d["fill_fraction"], hi=1.0, positive=True),
        slosh_mass_scale=_range(p + "slosh_mass_scale", d["slosh_mass_scale"], positive=True),
        slosh_length_scale=_range(p + "slosh_length_scale", d["slosh_length_scale"], positive=True),
        slosh_damping_scale=_range(p + "slosh_damping_scale", d["slosh_damping_scale"], lo=0.0),
        inertia_scale=_range(p + "inertia_scale", d["inertia_scale"], positive=True),
        com_offset_m=_range(p + "com_offset_m", d["com_offset_m"]),
        torque_scale=_range(p + "torque_scale", d["torque_scale"], positive=True),
        thrust_scale=_range(p + "thrust_scale", d["thrust_scale"], positive=True),
    )


def _parse_desaturation(d: Any) -> DesaturationConfig:
    d = _section("task.desaturation", d, DesaturationConfig)
    p = "task.desaturation."
    if not isinstance(d["thrusters"], str):
        raise field_error(p + "thrusters", "must be a glob pattern of thruster names", d["thrusters"])
    start = check_number(p + "start_fraction", d["start_fraction"])
    if not 0.0 < start < 1.0:
        raise field_error(p + "start_fraction", "must lie in (0, 1)", start)
    stop = check_number(p + "stop_fraction", d["stop_fraction"])
    if not 0.0 <= stop < start:
        raise field_error(p + "stop_fraction", f"must lie in [0, start_fraction) = [0, {start})", stop)
    share = _share(p + "wheel_torque_fraction", d["wheel_torque_fraction"])
    return DesaturationConfig(enabled=check_bool(p + "enabled", d["enabled"]), thrusters=d["thrusters"],
                              start_fraction=start, stop_fraction=stop, gain=check_positive(p + "gain", d["gain"]),
                              wheel_torque_fraction=share)


def _multiple(path: str, value: float, unit: float, unit_name: str, allow_zero: bool = False) -> None:
    n = value / unit
    if abs(n - round(n)) > 1e-9 * max(1.0, n) or round(n) < (0 if allow_zero else 1):
        raise field_error(path, f"must be a whole multiple of {unit_name} ({unit})", value)


def _parse_burn(d: Any, control_period: float) -> BurnConfig | None:
    if d is None:
        return None
    d = _section("task.burn", d, BurnConfig)
    duration = check_positive("task.burn.duration", d["duration"])
    _multiple("task.burn.duration", duration, control_period, "control_period")
    throttle = check_number("task.burn.throttle", d["throttle"])
    if not 0.0 < throttle <= 1.0:
        raise field_error("task.burn.throttle", "must lie in (0, 1]", throttle)
    return BurnConfig(engine=str(d["engine"]), duration=duration, throttle=throttle)


def _parse_steering(d: Any, control_period: float, burn: BurnConfig | None) -> SteeringConfig | None:
    if d is None:
        return None
    d = _section("task.steering", d, SteeringConfig)
    items = d["manoeuvres"]
    if not isinstance(items, (list, tuple)) or not 0 < len(items) <= MAX_MANOEUVRES:
        raise field_error("task.steering.manoeuvres", f"must be a list of 1 to {MAX_MANOEUVRES} manoeuvres", items)
    out: list[Manoeuvre] = []
    names = set(Manoeuvre.__dataclass_fields__)
    for k, item in enumerate(items):
        path = f"task.steering.manoeuvres[{k}]"
        m = check_keys(path, item, names, names - {"duration"})
        time = check_positive(f"{path}.time", m["time"])
        _multiple(f"{path}.time", time, control_period, "control_period")
        if out and time <= out[-1].time:
            raise field_error(f"{path}.time", f"must be later than the manoeuvre before ({out[-1].time})", time)
        if out and time < out[-1].time + out[-1].duration:
            raise field_error(f"{path}.time", f"must not start before the ramp before ends "
                              f"({out[-1].time + out[-1].duration})", time)
        if burn is not None and time >= burn.duration:
            raise field_error(f"{path}.time", f"must be before the end of the burn ({burn.duration})", time)
        duration = check_non_negative(f"{path}.duration", m.get("duration", 0.0))
        _multiple(f"{path}.duration", duration, control_period, "control_period", allow_zero=True)
        if burn is not None and time + duration >= burn.duration:
            raise field_error(f"{path}.duration", f"must end the ramp before the end of the burn ({burn.duration}) "
                              f"from time {time}", duration)
        out.append(Manoeuvre(time=time, angle_deg=_between(f"{path}.angle_deg", m["angle_deg"], -90.0, 90.0),
                             duration=duration))
    return SteeringConfig(manoeuvres=tuple(out))


def _parse_spin(d: Any) -> SpinConfig | None:
    if d is None:
        return None
    d = _section("task.spin", d, SpinConfig)
    p = "task.spin."
    limit = _between(p + "max_nutation_deg", d["max_nutation_deg"], 1e-6, 89.0)
    nutation = _range(p + "nutation_deg", d["nutation_deg"], lo=0.0, hi=limit)
    if nutation is None or nutation[1] >= limit:
        raise field_error(p + "nutation_deg", f"must be a range [lo, hi] with hi < max_nutation_deg ({limit})",
                          d["nutation_deg"])
    spin = _range(p + "spin_rate_rpm", d["spin_rate_rpm"], positive=True)
    phase = _range(p + "phase_deg", d["phase_deg"], lo=-360.0, hi=360.0)
    if spin is None or phase is None:
        raise field_error(p + ("spin_rate_rpm" if spin is None else "phase_deg"), "must be a range [lo, hi]", None)
    return SpinConfig(spin_rate_rpm=spin, nutation_deg=nutation, phase_deg=phase, max_nutation_deg=limit,
                      transverse_rate_scale_deg_s=check_positive(p + "transverse_rate_scale_deg_s",
                                                                 d["transverse_rate_scale_deg_s"]),
                      spin_rate_scale_rpm=check_positive(p + "spin_rate_scale_rpm", d["spin_rate_scale_rpm"]))


def _parse_gyro(d: Any) -> GyroConfig:
    d = _section("task.gyro", d, GyroConfig)
    return GyroConfig(**{k: check_non_negative(f"task.gyro.{k}", d[k]) for k in d})


def parse(data: Mapping[str, Any]) -> TaskConfig:
    """Validate a complete task dict into a ``TaskConfig``."""
    fields = set(TaskConfig.__dataclass_fields__)
    d = check_keys("task", data, fields, fields - {"burn", "steering", "spin"})
    mode = d["action_mode"]
    if mode not in ACTION_MODES:
        raise field_error("task.action_mode", f"must be one of {list(ACTION_MODES)}", mode)
    if d["thruster_action"] not in THRUSTER_ACTIONS:
        raise field_error("task.thruster_action", f"must be one of {list(THRUSTER_ACTIONS)}", d["thruster_action"])
    if not isinstance(d["thrusters"], str):
        raise field_error("task.thrusters", "must be a glob pattern of thruster names", d["thrusters"])
    period = check_positive("task.control_period", d["control_period"])
    dt = check_positive("task.integrator_dt", d["integrator_dt"])
    _multiple("task.control_period", period, dt, "integrator_dt")
    max_rate = check_positive("task.max_rate_deg_s", d["max_rate_deg_s"])
    burn = _parse_burn(d.get("burn"), period)
    return TaskConfig(
        name=str(d["name"]),
        spacecraft=load_spacecraft_config(d["spacecraft"]),
        action_mode=mode,
        max_torque=check_positive("task.max_torque", d["max_torque"]),
        thrusters=d["thrusters"],
        rcs_torque_fraction=_share("task.rcs_torque_fraction", d["rcs_torque_fraction"]),
        rcs_zero_force=_rcs_zero_force(d["rcs_zero_force"], mode),
        thruster_action=d["thruster_action"],
        control_period=period,
        integrator_dt=dt,
        max_rate_deg_s=max_rate,
        observe_slosh=check_bool("task.observe_slosh", d["observe_slosh"]),
        slosh_rate_scale_deg_s=check_positive("task.slosh_rate_scale_deg_s", d["slosh_rate_scale_deg_s"]),
        slosh=check_bool("task.slosh", d["slosh"]),
        initial=_parse_initial(d["initial"], max_rate),
        reward=_parse_reward(d["reward"]),
        randomization=_parse_randomization(d["randomization"]),
        desaturation=_parse_desaturation(d["desaturation"]),
        burn=burn,
        steering=_parse_steering(d.get("steering"), period, burn),
        spin=_parse_spin(d.get("spin")),
        gyro=_parse_gyro(d["gyro"]),
        minimum_impulse_bit=check_non_negative("task.minimum_impulse_bit", d["minimum_impulse_bit"]),
    )
