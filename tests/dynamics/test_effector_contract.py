"""The effector plug-in contract (``registry``): the core's per-type loops are generated from the
registry, and a new passive effector needs one module and one registry line.

The toy effector (``ballast_effector``: a point mass rigidly attached to the hub) is plugged into
a copy of the registry in a fresh process (``ballast_probe``, NUMBA_DISABLE_JIT=1: the toy
registry's kernels are neither compiled nor cached), which prints what is checked here."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from slosh_gym.dynamics import assembly
from slosh_gym.dynamics.generate_assembly import generate
from slosh_gym.dynamics.registry import EFFECTORS
from tests.dynamics.ballast_probe import BALLAST

ROOT = Path(__file__).resolve().parents[2]


def test_the_checked_in_assembly_is_generated_from_the_registry() -> None:
    """Regenerate with ``python -m slosh_gym.dynamics.generate_assembly`` when this fails."""
    assert Path(assembly.__file__).read_text() == generate(EFFECTORS)


def test_every_effector_type_is_looped_over_by_each_hook_it_implements() -> None:
    source = generate(EFFECTORS)
    for kind in EFFECTORS:
        name = kind.__name__.rsplit(".", 1)[1]
        for hook in ("mass_props", "system_terms", "derivatives", "momentum_terms", "post_step", "limit_input",
                     "contributions", "flow"):
            assert (f"{name}.{hook}(" in source) == hasattr(kind, hook), (name, hook)


@pytest.fixture(scope="module")
def probe(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    out = tmp_path_factory.mktemp("ballast")
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1", "PYTHONPATH": str(ROOT)}
    done = subprocess.run([sys.executable, "-m", "tests.dynamics.ballast_probe", str(out)], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    result: dict[str, Any] = json.loads(done.stdout)
    return result


def test_a_toy_effector_brings_its_own_config_section(probe: dict[str, Any]) -> None:
    assert probe["ballasts"] == ["ballast"]
    assert probe["config_error"] == "ballasts[0].mass: must be > 0 (got -1.0)"


def test_a_rigid_point_mass_adds_its_mass_first_moment_and_parallel_axis_inertia(probe: dict[str, Any]) -> None:
    m, r = BALLAST["mass"], np.array(BALLAST["r_B"])
    assert probe["d_mass"] == pytest.approx(m, rel=1e-14)
    np.testing.assert_allclose(probe["d_first_moment"], m * r, rtol=1e-14, atol=0.0)
    # m (|r|^2 [I] - r r^T) = [[26, 24, -16], [24, 40, 12], [-16, 12, 50]] kg m^2; measured: exact
    np.testing.assert_allclose(probe["d_I_sc_B"], m * (r @ r * np.eye(3) - np.outer(r, r)), rtol=0.0, atol=1e-12)


def test_energy_and_momentum_are_conserved_at_zero_action(probe: dict[str, Any]) -> None:
    """0.4 s of the memo case (two pendulums, spinning hub) with the ballast at dt = 1e-3: measured
    relative changes <= 1.2e-15; bound 1e-13 (two orders of margin)."""
    for key, (before, after) in probe["energy_momentum"].items():
        before, after = np.array(before), np.array(after)
        change = float(np.max(np.abs(after - before)) / np.max(np.abs(before)))
        assert change <= 1e-13, (key, change)


def test_a_rigid_point_mass_flies_as_the_hub_it_is_folded_into(probe: dict[str, Any]) -> None:
    """The same trajectory as the hub with the ballast's mass, CoM shift and inertia folded in
    (measured: 5.6e-17 of each state's scale, max(|x|, 1); bound 1e-13), and not the trajectory
    without it (0.08 apart)."""
    x, folded, without = (np.array(probe[k]) for k in ("x", "x_folded", "x_without"))
    scale = np.maximum(np.abs(folded), 1.0)
    assert np.max(np.abs(x - folded) / scale) <= 1e-13
    assert np.max(np.abs(x - without) / scale) >= 0.01


def test_every_effector_type_has_a_basilisk_builder() -> None:
    from slosh_gym.validation.builders import BUILDERS

    assert set(BUILDERS) == set(EFFECTORS)


def test_the_inputs_are_the_actuated_types_keywords() -> None:
    from slosh_gym.dynamics.registry import REACTION_WHEEL, THRUSTER
    from slosh_gym.spacecraft import INPUTS, Spacecraft

    assert INPUTS == {"throttle": THRUSTER, "wheel_torque": REACTION_WHEEL}
    sc = Spacecraft("geo_sat_2000kg")
    with pytest.raises(TypeError, match=r"set_inputs: unknown input 'throtle' \(inputs: torque_B, throttle, "
                                        r"wheel_torque\)"):
        sc.set_inputs(throtle=[1.0])
