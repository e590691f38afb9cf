"""Spacecraft configuration: one documented schema, validated once at the boundary.

A spacecraft is described by a YAML file, a dict with the same keys, or the name of a preset
in ``configs/spacecraft/``. ``load_spacecraft_config`` checks every value and returns plain
frozen dataclasses; invalid input raises ``ValueError`` naming the field and the constraint,
e.g. ``pendulums[1].length: must be > 0 (got -0.2)``. Units are SI; vectors given in the body
frame B unless stated. See ``docs/spacecraft_schema.md`` for the full schema.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields, make_dataclass, replace
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any

from slosh_gym.checks import (
    check_inertia,
    check_keys,
    check_list,
    check_name,
    check_positive,
    check_text,
    check_vec3,
    field_error,
)
from slosh_gym.dynamics.registry import EFFECTORS, source_type
from slosh_gym.resources import locate_config, shipped_configs
from slosh_gym.yaml_loader import load_file

DEPLETION_MODES = ("fully_coupled", "update_only")


@dataclass(frozen=True)
class HubConfig:
    mass: float  # kg
    r_BcB_B: tuple[float, float, float]  # hub CoM relative to B [m]
    I_hub_Bc: tuple[tuple[float, ...], ...]  # inertia about the hub CoM, B components [kg m^2]


@dataclass(frozen=True)
class InitialState:
    r_BN_N: tuple[float, float, float] = (0.0, 0.0, 0.0)  # [m]
    v_BN_N: tuple[float, float, float] = (0.0, 0.0, 0.0)  # [m/s]
    sigma_BN: tuple[float, float, float] = (0.0, 0.0, 0.0)  # MRP
    omega_BN_B: tuple[float, float, float] = (0.0, 0.0, 0.0)  # [rad/s]


def _with(self: Any, **changes: Any) -> Any:
    """A copy with some top-level fields replaced (re-validated)."""
    return validate(replace(self, **changes))


SECTIONS = tuple(kind.CONFIG_FIELD for kind in EFFECTORS)
if TYPE_CHECKING:
    class _SpacecraftFields:
        """The spacecraft-level fields of ``SpacecraftConfig``, and the effector sections (one tuple
        of its dataclass per type of ``registry.EFFECTORS``, named by its ``CONFIG_FIELD``) as seen by
        a type checker; the class itself is built from the registry below."""

        name: str
        hub: HubConfig
        initial_state: InitialState
        depletion: str  # "fully_coupled" or "update_only"
        description: str

        def __getattr__(self, section: str) -> tuple[Any, ...]: ...

        def __init__(self, **fields: Any) -> None: ...

        def with_(self, **changes: Any) -> SpacecraftConfig: ...

    SpacecraftConfig = _SpacecraftFields
else:
    SpacecraftConfig = make_dataclass(
        "SpacecraftConfig",
        [("name", str), ("hub", HubConfig), ("initial_state", InitialState, field(default_factory=InitialState)),
         *((kind.CONFIG_FIELD, tuple, field(default=())) for kind in EFFECTORS),
         ("depletion", str, field(default="fully_coupled")), ("description", str, field(default=""))],
        namespace={"with_": _with, "__doc__": "A validated spacecraft: the hub, its initial state and "
                   "one tuple of configs per effector type (``registry.EFFECTORS``)."},
        frozen=True)
    SpacecraftConfig.__module__ = __name__  # pickled by reference, like a class defined here


# --------------------------------------------------------------------------------------------
# parsing: the hub here, each effector section by its module (``parse_config``)


def _parse_hub(d: Any) -> HubConfig:
    d = check_keys("hub", d, {"mass", "r_BcB_B", "I_hub_Bc"}, {"mass", "I_hub_Bc"})
    return HubConfig(
        mass=check_positive("hub.mass", d["mass"]),
        r_BcB_B=check_vec3("hub.r_BcB_B", d.get("r_BcB_B", [0.0, 0.0, 0.0])),
        I_hub_Bc=check_inertia("hub.I_hub_Bc", d["I_hub_Bc"]),
    )


def _parse_initial(d: Any) -> InitialState:
    d = check_keys("initial_state", {} if d is None else d, {"r_BN_N", "v_BN_N", "sigma_BN", "omega_BN_B"}, set())
    out = {k: check_vec3(f"initial_state.{k}", d[k]) for k in d}
    return InitialState(**out)


SOURCE = EFFECTORS[source_type()]  # the tanks' type


def _section(kind: ModuleType, data: Mapping[str, Any]) -> tuple[Any, ...]:
    key = kind.CONFIG_FIELD
    return tuple(kind.parse_config(f"{key}[{k}]", e) for k, e in enumerate(check_list(key, data.get(key))))


def _check_references(cfg: SpacecraftConfig) -> None:
    """Unique names per section; every ``tank`` field that is set names a tank."""
    for key in SECTIONS:
        names = [e.name for e in getattr(cfg, key)]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"{key}: names must be unique (duplicated: {dup})")
    tanks = {t.name for t in getattr(cfg, SOURCE.CONFIG_FIELD)}
    for key in SECTIONS:
        for k, entry in enumerate(getattr(cfg, key)):
            name = getattr(entry, "tank", None)
            if name is not None and name not in tanks:
                raise field_error(f"{key}[{k}].tank", f"must name a tank in '{SOURCE.CONFIG_FIELD}' {sorted(tanks)}",
                                  name)
    if not isinstance(cfg.depletion, str) or cfg.depletion not in DEPLETION_MODES:
        raise field_error("depletion", f"must be one of {list(DEPLETION_MODES)}", cfg.depletion)


def _check_capacities(cfg: SpacecraftConfig) -> None:
    """A tank holds its free propellant plus the tank-fed (slosh) masses that are its propellant."""
    fed = [mass for kind in EFFECTORS if kind.TANK_FED for mass in getattr(cfg, kind.CONFIG_FIELD)]
    for k, tc in enumerate(getattr(cfg, SOURCE.CONFIG_FIELD)):
        slosh = [p.mass for p in fed if p.tank == tc.name]
        total = tc.propellant_mass + sum(slosh)
        if total > tc.capacity * (1.0 + 1e-12):
            raise field_error(f"{SOURCE.CONFIG_FIELD}[{k}].capacity", f"must hold propellant_mass "
                              f"{tc.propellant_mass!r} + its slosh masses {slosh} = {total!r} kg", tc.capacity)


def parse(data: Mapping[str, Any]) -> SpacecraftConfig:
    """Validate a spacecraft dict (the YAML schema) into a ``SpacecraftConfig``."""
    d = check_keys("", data, {"name", "description", "hub", "initial_state", *SECTIONS, "depletion"}, {"hub"})
    cfg = SpacecraftConfig(
        name=check_name("name", d.get("name", "spacecraft")),
        description=check_text("description", d.get("description", "")),
        hub=_parse_hub(d["hub"]),
        initial_state=_parse_initial(d.get("initial_state")),
        **{kind.CONFIG_FIELD: _section(kind, d) for kind in EFFECTORS},
        depletion=d.get("depletion", "fully_coupled"),
    )
    _check_references(cfg)
    _check_capacities(cfg)
    return cfg


def _plain(value: Any) -> Any:
    """Tuples as lists (the YAML form of vectors and matrices)."""
    return [_plain(v) for v in value] if isinstance(value, tuple) else value


def _entry(obj: Any, kind: ModuleType | None = None) -> dict[str, Any]:
    """Every dataclass field of ``obj`` under its schema key (the effector type's ``config_entry``
    renames those its schema spells differently)."""
    out = {f.name: _plain(getattr(obj, f.name)) for f in fields(obj)}
    return kind.config_entry(out) if kind is not None and hasattr(kind, "config_entry") else out


def to_dict(cfg: SpacecraftConfig) -> dict[str, Any]:
    """The YAML/dict form of a config (inverse of ``parse``): every field of every dataclass,
    read from the dataclasses' own field lists, so none can be left out."""
    out: dict[str, Any] = {}
    for f in fields(cfg):  # type: ignore[arg-type]  # a dataclass (built by make_dataclass)
        value = getattr(cfg, f.name)
        if f.name in SECTIONS:
            out[f.name] = [_entry(e, EFFECTORS[SECTIONS.index(f.name)]) for e in value]
        elif isinstance(value, (HubConfig, InitialState)):
            out[f.name] = _entry(value)
        else:
            out[f.name] = value
    return out


def validate(cfg: SpacecraftConfig) -> SpacecraftConfig:
    """Re-check a (possibly modified) config: ``parse`` of its complete dict form."""
    if not isinstance(cfg, SpacecraftConfig):
        raise field_error("spacecraft", "must be a SpacecraftConfig", type(cfg).__name__)
    return parse(to_dict(cfg))


def preset_names() -> list[str]:
    """Names of the spacecraft presets shipped in configs/spacecraft/."""
    return shipped_configs("spacecraft")


def load_spacecraft_config(source: str | Path | Mapping[str, Any] | SpacecraftConfig) -> SpacecraftConfig:
    """A validated config from a preset name, a YAML path, a dict or a config.

    Every problem raises ``ValueError``: with a file, the message starts with the file's path."""
    if isinstance(source, SpacecraftConfig):
        return validate(source)
    if isinstance(source, Mapping):
        return parse(source)
    if not isinstance(source, (str, Path)) or str(source) == "":
        raise field_error("spacecraft", "must be a preset name, a YAML path, a mapping or a SpacecraftConfig",
                          source)
    path = locate_config(source, "spacecraft", "spacecraft", "preset")
    data = load_file(path, "spacecraft")
    try:
        return parse(data)
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None
