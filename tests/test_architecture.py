"""The import architecture holds (pyproject.toml's import-linter contracts): the layers of the
project and of ``agents``, and no import cycle anywhere, counting imports inside functions."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("importlinter", reason="the 'dev' extra (import-linter) is not installed")

ROOT = Path(__file__).resolve().parents[1]
CONTRACTS = {
    "layers": "Layers: agents -> envs -> validation -> spacecraft, configs, allocator -> dynamics -> field checks",
    "physics": "The physics, configs and allocator import no RL or Gymnasium package",
    "no_agents": "slosh_gym imports nothing of agents",
    "agents_layers": "Layers in agents: cli -> demo | zoo -> training -> evaluation -> policies -> runs -> baselines",
    "acyclic": "No import cycles in slosh_gym and agents",
}


def lint_imports(root: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", "from importlinter.cli import lint_imports_command; "
                           "lint_imports_command()", "--no-cache", str(root / "pyproject.toml")],
                          cwd=root, capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(root)})


def verdicts(stdout: str) -> dict[str, str]:
    """Contract key -> KEPT or BROKEN, from lint-imports' report (its lines wrap at 80 columns)."""
    text = " ".join(stdout.split())
    found = {}
    for key, name in CONTRACTS.items():
        after = text.split(name, 1)[1].lstrip() if name in text else ""
        found[key] = after.split()[0] if after else "missing"
    return found


def test_every_import_contract_is_kept() -> None:
    """Each layer imports only from the layers below it, in the project and inside agents; the
    physics, configs and allocator import no RL package; nothing in slosh_gym or agents imports a
    module that imports it back."""
    done = lint_imports(ROOT)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    assert verdicts(done.stdout) == dict.fromkeys(CONTRACTS, "KEPT")
    assert "Contracts: 5 kept, 0 broken." in done.stdout


def _sources(tmp_path: Path) -> Path:
    """A copy of the project's Python sources and its pyproject.toml, to plant imports into."""
    for package in ("slosh_gym", "agents"):
        shutil.copytree(ROOT / package, tmp_path / package, symlinks=True,
                        ignore=lambda folder, names: [n for n in names if n in ("models", "configs", "__pycache__")])
    shutil.copy(ROOT / "pyproject.toml", tmp_path)
    return tmp_path


# (module, line appended to it, the contracts it breaks)
PLANTED = {
    "a cycle through an import inside a function": (
        "agents/evaluation/stats.py", "def _planted():\n    from agents.evaluation import plots  # noqa: F401\n",
        {"acyclic"}),
    "a cycle through an import under TYPE_CHECKING": (
        "slosh_gym/envs/scene.py", "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
        "    from slosh_gym.envs.rendering import MatplotlibRenderer  # noqa: F401\n", {"acyclic"}),
    "an import up the layers of agents, without a cycle": (
        "agents/baselines/shaping.py", "def _planted():\n    import agents.zoo  # noqa: F401\n", {"agents_layers"}),
    "a module of agents in no layer": ("agents/planted.py", "X = 1\n", {"agents_layers"}),
    "slosh_gym importing agents": (
        "slosh_gym/envs/scene.py", "def _planted():\n    import agents.baselines.shaping  # noqa: F401\n",
        {"layers", "no_agents"}),
}


@pytest.mark.parametrize("case", PLANTED)
def test_a_planted_violation_breaks_its_contract(case: str, tmp_path: Path) -> None:
    """Each contract can fail: a planted import breaks exactly the contracts it violates."""
    module, line, broken = PLANTED[case]
    root = _sources(tmp_path)
    with open(root / module, "a") as f:
        f.write("\n\n" + line)
    done = lint_imports(root)
    assert done.returncode == 1, done.stdout[-3000:] + done.stderr[-2000:]
    assert verdicts(done.stdout) == {key: "BROKEN" if key in broken else "KEPT" for key in CONTRACTS}
