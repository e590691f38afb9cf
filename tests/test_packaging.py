"""Packaging: one version source, typed package markers, the ``slosh_gym:`` env id form."""

import os
import subprocess
import sys
from importlib import metadata, resources
from pathlib import Path

import slosh_gym

ROOT = Path(__file__).resolve().parent.parent


def test_the_version_has_one_source() -> None:
    assert metadata.version("slosh-gym") == slosh_gym.__version__


def test_both_packages_are_marked_typed() -> None:
    assert resources.files("slosh_gym").joinpath("py.typed").is_file()
    assert resources.files("agents").joinpath("py.typed").is_file()


def test_the_module_id_form_registers_the_envs_in_a_process_that_never_imported_them(tmp_path: Path) -> None:
    code = ("import sys, gymnasium as gym\n"
            "assert 'slosh_gym' not in sys.modules\n"
            "env = gym.make('slosh_gym:SloshGym/Burn-v0')\n"
            "print(env.reset(seed=0)[0].shape)\n")
    result = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=300,
                            env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert result.returncode == 0, result.stderr
    import gymnasium as gym

    assert result.stdout.strip().splitlines()[-1] == str(gym.make("SloshGym/Burn-v0").observation_space.shape)
