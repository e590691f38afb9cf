"""The import layers of the architecture hold (pyproject.toml's import-linter contracts)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("importlinter", reason="the 'dev' extra (import-linter) is not installed")

ROOT = Path(__file__).resolve().parents[1]


def test_every_import_contract_is_kept() -> None:
    """Each layer imports only from the layers below it: agents -> envs -> validation -> spacecraft,
    configs, allocator -> dynamics; the physics, configs and allocator import no RL package."""
    done = subprocess.run([sys.executable, "-c", "from importlinter.cli import lint_imports_command; "
                           "lint_imports_command()", str(ROOT / "pyproject.toml")],
                          cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    assert "Contracts: 2 kept, 0 broken." in done.stdout
