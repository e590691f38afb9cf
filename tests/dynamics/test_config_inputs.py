"""Spacecraft-config inputs of every kind: YAML 1.2 numbers, duplicate keys, wrong types and
sources, numpy scalars, tank capacity, odd values; plus a property test over random dicts."""

from __future__ import annotations

import copy
import math
import re
from dataclasses import fields, replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from slosh_gym.config import SpacecraftConfig, load_spacecraft_config, parse, to_dict, validate
from slosh_gym.dynamics.pendulum import PendulumConfig
from slosh_gym.dynamics.tank import TankConfig
from slosh_gym.envs.task import load_task_config
from slosh_gym.yaml_loader import loads
from tests.helpers import broken, burn_case, memo_case

# a message that names the field: "hub.mass: ...", "tanks[0].capacity: ...", "config: ..."
FIELD_MESSAGE = re.compile(r"^[A-Za-z_]\w*(\[\d+\])*(\.[A-Za-z_]\w*(\[\d+\])*)*: ")


def _write(tmp_path: Path, text: str | bytes, name: str = "sc.yaml") -> Path:
    path = tmp_path / name
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return path


MEMO_YAML = """
name: exp
hub: {mass: 1.5e3, I_hub_Bc: [1e3, 1.2E+3, 9e2]}
pendulums:
  - {name: s, length: 3e-1, mass: 2e1, d: [0, 0, 1], damping: 1e-4}
"""


def test_yaml_accepts_yaml_1_2_exponent_numbers(tmp_path: Path) -> None:
    cfg = load_spacecraft_config(_write(tmp_path, MEMO_YAML))
    assert cfg.hub.mass == 1500.0
    assert cfg.hub.I_hub_Bc == ((1000.0, 0.0, 0.0), (0.0, 1200.0, 0.0), (0.0, 0.0, 900.0))
    assert cfg.pendulums[0].length == 0.3 and cfg.pendulums[0].damping[0][0] == 1e-4


@pytest.mark.parametrize("text,value", [("1e-4", 1e-4), ("+2.5E3", 2500.0), (".5", 0.5), ("1_000.5", 1000.5),
                                        ("7", 7), ("-3", -3), ("1.", 1.0), ("e3", "e3"), (".", "."),
                                        # integers: a leading zero is decimal, 0o octal, 0x hex, no sexagesimal
                                        ("010", 10), ("-007", -7), ("0o17", 15), ("0x1F", 31), ("1_000", 1000),
                                        ("1:30", "1:30"), ("1:30.5", "1:30.5"), ("0b11", "0b11")])
def test_yaml_scalars_resolve_as_in_yaml_1_2(text: str, value: Any) -> None:
    loaded = loads(f"x: {text}")["x"]
    assert loaded == value and type(loaded) is type(value)


def test_yaml_1_1_integers_never_reach_a_config_as_other_numbers(tmp_path: Path) -> None:
    from slosh_gym.envs.task import load_task_config

    path = tmp_path / "task.yaml"
    path.write_text("max_torque: 010\n")
    assert load_task_config(str(path), "pointing").max_torque == 10.0  # YAML 1.1 read 8
    path.write_text("max_torque: 1:30\n")
    with pytest.raises(ValueError, match=r"task\.max_torque: must be a number \(got '1:30'\)"):  # 1.1: 90
        load_task_config(str(path), "pointing")


def test_yaml_non_finite_numbers_load_and_are_then_rejected(tmp_path: Path) -> None:
    path = _write(tmp_path, MEMO_YAML.replace("mass: 1.5e3", "mass: .inf"))
    with pytest.raises(ValueError, match=r"sc\.yaml: hub\.mass: must be finite"):
        load_spacecraft_config(path)


def test_yaml_duplicate_keys_are_rejected_naming_the_file_and_key(tmp_path: Path) -> None:
    path = _write(tmp_path, MEMO_YAML.replace("name: exp", "name: exp\nname: other"))
    with pytest.raises(ValueError, match=r"sc\.yaml: not valid YAML: .*duplicate key 'name'"):
        load_spacecraft_config(path)
    with pytest.raises(ValueError, match="duplicate key 'mass'"):
        loads("hub: {mass: 1, mass: 2}")


@pytest.mark.parametrize("source,message", [
    (None, "spacecraft: must be a preset name, a YAML path, a mapping or a SpacecraftConfig"),
    ("", "spacecraft: must be a preset name"),
    (5, "spacecraft: must be a preset name"),
    ("no/such/file.yaml", "spacecraft: no such file 'no/such/file.yaml'"),
])
def test_bad_sources_raise_value_error_naming_them(source: Any, message: str) -> None:
    with pytest.raises(ValueError, match=re.escape(message)):
        load_spacecraft_config(source)


@pytest.mark.parametrize("spacecraft", [None, 5, ""])
def test_a_task_with_a_bad_spacecraft_source_names_it(spacecraft: Any) -> None:
    with pytest.raises(ValueError, match="spacecraft: must be a preset name, a YAML path, a mapping"):
        load_task_config({"spacecraft": spacecraft}, "pointing")


def test_folder_binary_and_empty_files_raise_naming_the_file(tmp_path: Path) -> None:
    (tmp_path / "folder.yaml").mkdir()
    with pytest.raises(ValueError, match="folder.yaml' is a folder"):
        load_spacecraft_config(tmp_path / "folder.yaml")
    with pytest.raises(ValueError, match="bin.yaml' is not a UTF-8 text"):
        load_spacecraft_config(_write(tmp_path, b"\xff\xfe\x00\x81binary", "bin.yaml"))
    with pytest.raises(ValueError, match="empty.yaml' is empty"):
        load_spacecraft_config(_write(tmp_path, "# nothing\n", "empty.yaml"))
    with pytest.raises(ValueError, match="list.yaml' must hold a mapping"):
        load_spacecraft_config(_write(tmp_path, "- 1\n- 2\n", "list.yaml"))


@pytest.mark.parametrize("path,value,message", [
    ("tanks", 5, "tanks: must be a list"),
    ("pendulums", "s1", "pendulums: must be a list"),
    ("pendulums[0]", 3.0, "pendulums[0]: must be a mapping"),
    ("hub", None, "hub: must be a mapping"),
    ("hub.mass", 10 ** 400, "hub.mass: must be finite (too large for a float)"),
    ("hub.mass", 1 + 2j, "hub.mass: must be a number"),
    ("hub.mass", np.bool_(True), "hub.mass: must be a number"),
    ("hub.r_BcB_B", "abc", "hub.r_BcB_B: must be a list of 3 numbers"),
    ("hub.r_BcB_B", {"x": 1, "y": 2, "z": 3}, "hub.r_BcB_B: must be a list of 3 numbers"),
    ("hub.I_hub_Bc", [[1, 0], [0, 1, 0], [0, 0, 1]], r"hub.I_hub_Bc[0]: must be a list of 3 numbers"),
    ("name", None, "name: must be a non-empty string"),
    ("description", 3, "description: must be a string"),
    ("depletion", ["fully_coupled"], "depletion: must be one of"),
    ("tanks[0].model", ["emptying"], "tanks[0].model: must be one of"),
])
def test_wrong_types_raise_value_error_naming_the_field(path: str, value: Any, message: str) -> None:
    with pytest.raises(ValueError) as err:
        parse(broken(path, value))
    assert str(err.value).startswith(message), str(err.value)


def test_numpy_scalars_are_accepted_wherever_numbers_are() -> None:
    cfg = burn_case("uniform_burn", "fully_coupled")
    plain = parse(cfg)
    cfg["hub"]["mass"] = np.float32(800.0)
    cfg["tanks"][0]["capacity"] = np.int64(60)
    cfg["pendulums"][0]["damping"] = [np.float64(3.0), np.float64(4.0), np.float64(5.0)]
    cfg["pendulums"][1]["damping"] = np.int32(2)
    cfg["initial_state"]["omega_BN_B"] = np.array([0.02, -0.03, 0.05])
    out = parse(cfg)
    assert out.hub == plain.hub and out.tanks == plain.tanks
    assert out.pendulums[0].damping == ((3.0, 0.0, 0.0), (0.0, 4.0, 0.0), (0.0, 0.0, 5.0))
    assert out.pendulums[1].damping == ((2.0, 0.0, 0.0), (0.0, 2.0, 0.0), (0.0, 0.0, 2.0))
    task = load_task_config({"slosh": np.bool_(False)}, "pointing")
    assert task.slosh is False


def test_tank_capacity_holds_propellant_plus_its_slosh_masses() -> None:
    cfg = burn_case("constant_volume", "update_only")  # burning tank: 60 kg, 6 kg + slosh masses 2 + 1 kg
    cfg["tanks"][0]["propellant_mass"] = 57.0
    assert parse(cfg).tanks[0].propellant_mass == 57.0  # exactly full
    cfg["tanks"][0]["propellant_mass"] = 57.5  # 310 kg in a 250 kg tank, at this scale
    with pytest.raises(ValueError, match=r"tanks\[0\].capacity: must hold propellant_mass 57.5 \+ its slosh masses"):
        parse(cfg)
    cfg["tanks"][0]["propellant_mass"] = 6.0
    cfg["pendulums"][0]["mass"] = 300.0  # a slosh mass heavier than its tank's capacity
    with pytest.raises(ValueError, match=r"tanks\[0\].capacity: .* = 307.0 kg \(got 60.0\)"):
        parse(cfg)


def test_spherical_tank_length_is_its_diameter() -> None:
    cfg = burn_case("emptying", "fully_coupled")
    cfg["tanks"][0]["length"] = 0.8
    assert parse(cfg).tanks[0].length == 0.8
    del cfg["tanks"][0]["length"]
    assert parse(cfg).tanks[0].length == 0.8
    for bad, message in ((1.0, r"a spherical \(emptying\) tank's length is its diameter"),
                         (-0.8, "must be > 0"), ("long", "must be a number")):
        cfg["tanks"][0]["length"] = bad
        with pytest.raises(ValueError, match=r"tanks\[0\].length: " + message):
            parse(cfg)


@pytest.mark.parametrize("entry", [1j, "1", True])
@pytest.mark.parametrize("name", ["torque_B", "throttle", "wheel_torque"])
def test_spacecraft_inputs_must_be_real_numbers(name: str, entry: Any) -> None:
    from slosh_gym.spacecraft import Spacecraft

    sc = Spacecraft("geo_sat_2000kg_wheels")
    size = {"torque_B": 3, "throttle": sc.counts["thrusters"], "wheel_torque": sc.counts["reaction_wheels"]}[name]
    x0 = sc.x.copy()
    with pytest.raises(ValueError, match=rf"{name}: must be real numbers \(dtype"):
        sc.step(0.01, 1, **{name: [entry] * size})
    np.testing.assert_array_equal(sc.x, x0)


def test_huge_direction_is_normalised_without_overflow() -> None:
    cfg = burn_case("constant_volume", "update_only")
    cfg["thrusters"][0]["direction"] = [1e308, 1e308, 0.0]
    cfg["tanks"][0]["axis"] = [0.0, -1e308, 0.0]
    out = parse(cfg)
    np.testing.assert_allclose(out.thrusters[0].direction, [math.sqrt(0.5), math.sqrt(0.5), 0.0], rtol=1e-15)
    assert out.tanks[0].axis == (0.0, -1.0, 0.0)


@pytest.mark.parametrize("error", [5e-6, 1e-7, 2e-9])
def test_frame_vectors_off_unit_length_are_rejected(error: float) -> None:
    cfg = memo_case()
    cfg["pendulums"][0].update(pHat_01=[1.0 + error, 0.0, 0.0], pHat_02=[0.0, 1.0, 0.0], pHat_03=[0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match=r"pendulums\[0\].pHat_0: pHat_01..03 must be orthonormal"):
        parse(cfg)
    cfg["pendulums"][0]["pHat_01"] = [1.0 + 1e-10, 0.0, 0.0]  # round-off of written-out digits passes
    assert parse(cfg).pendulums[0].pHat_0[0][0] == 1.0 + 1e-10


def test_unknown_keys_suggest_the_near_miss() -> None:
    cfg = memo_case()
    cfg["pendulums"][0]["dampng"] = 3.0
    with pytest.raises(ValueError, match=r"pendulums\[0\]: unknown field\(s\) 'dampng' \(did you mean 'damping'\?\)"):
        parse(cfg)


def test_to_dict_carries_every_field_of_every_dataclass() -> None:
    cfg = parse(burn_case("uniform_burn", "update_only"))
    d = to_dict(cfg)
    assert set(d) == {f.name for f in fields(SpacecraftConfig)}
    assert set(d["tanks"][0]) == {f.name for f in fields(TankConfig)}
    assert set(d["pendulums"][0]) == {f.name for f in fields(PendulumConfig)} - {"pHat_0"} | {
        "pHat_01", "pHat_02", "pHat_03"}
    assert parse(d) == cfg


def test_validate_rechecks_every_changed_field() -> None:
    cfg = parse(burn_case("uniform_burn", "update_only"))
    heavy = replace(cfg.pendulums[0], mass=100.0)
    with pytest.raises(ValueError, match=r"tanks\[0\].capacity"):
        cfg.with_(pendulums=(heavy, *cfg.pendulums[1:]))
    with pytest.raises(ValueError, match=r"pendulums\[0\].phi_dot: must be finite"):
        validate(replace(cfg, pendulums=(replace(cfg.pendulums[0], phi_dot=math.nan), *cfg.pendulums[1:])))
    with pytest.raises(ValueError, match="description: must be a string"):
        validate(replace(cfg, description=None))


# --------------------------------------------------------------------------------------------
# property: random config dicts give a config or a ValueError naming a field, nothing else

VALUES = st.one_of(
    st.none(), st.booleans(), st.integers(-10 ** 500, 10 ** 500), st.floats(allow_nan=True, allow_infinity=True),
    st.complex_numbers(), st.text(max_size=6), st.binary(max_size=4),
    st.sampled_from([np.float64(0.3), np.int64(2), np.bool_(True), np.float32(-1.0), np.array([1.0, 0.0, 0.0]),
                     np.array([[1.0, 2.0], [3.0, 4.0]]), np.float64(np.nan), "emptying", "uniform_burn", "main"]),
    st.lists(st.floats(-2.0, 2.0), max_size=4),
    st.lists(st.lists(st.floats(-2.0, 2.0), max_size=4), max_size=4),
    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
)


def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix] if prefix else []
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*prefix, i))
    return out


BASES = [burn_case("emptying", "fully_coupled"), burn_case("centrifugal_burn", "update_only"), memo_case()]


@st.composite
def config_dicts(draw: st.DrawFn) -> dict[str, Any]:
    cfg = copy.deepcopy(draw(st.sampled_from(BASES)))
    for _ in range(draw(st.integers(1, 4))):
        paths = _paths(cfg)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        node = cfg
        for key in path[:-1]:
            node = node[key]
        action = draw(st.sampled_from(["set", "delete", "add"]))
        if action == "delete" and isinstance(node, dict):
            del node[path[-1]]
        elif action == "add" and isinstance(node, dict):
            node[draw(st.text(min_size=1, max_size=8))] = draw(VALUES)
        else:
            node[path[-1]] = draw(VALUES)
    return cfg


@settings(max_examples=400, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(config_dicts())
def test_random_config_dicts_give_a_config_or_a_value_error_naming_a_field(data: dict[str, Any]) -> None:
    try:
        cfg = parse(data)
    except ValueError as exc:
        assert FIELD_MESSAGE.match(str(exc)), str(exc)
        return
    assert validate(cfg) == cfg
