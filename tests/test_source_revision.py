"""The git revision a run records (agents.training.train.source_revision): the package's own source tree
only, never a repository an installed copy happens to sit in."""

import shutil
import subprocess
from pathlib import Path

import pytest

pytest.importorskip("stable_baselines3", reason="the 'train' extra (stable-baselines3, torch) is not installed")

from agents.runs.run_config import REPO  # noqa: E402
from agents.training.train import source_revision  # noqa: E402

pytestmark = pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed")


def _git(root: Path, *args: str) -> str:
    return subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True, check=True).stdout.strip()


def _repo(root: Path) -> Path:
    root.mkdir(parents=True, exist_ok=True)
    _git(root, "init", "-q")
    _git(root, "config", "user.email", "t@example.com")
    _git(root, "config", "user.name", "t")
    return root


def test_the_source_tree_records_its_head():
    top = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--show-toplevel"], capture_output=True, text=True)
    if top.returncode != 0 or Path(top.stdout.strip()).resolve() != REPO.resolve():
        pytest.skip("the tests do not run from a git clone of the project")
    assert source_revision()["revision"] == _git(REPO, "rev-parse", "HEAD")


def test_a_tracked_module_records_the_revision_and_its_dirty_state(tmp_path):
    root = _repo(tmp_path / "clone")
    module = root / "agents" / "train.py"
    module.parent.mkdir()
    module.write_text("x = 1\n")
    _git(root, "add", ".")
    _git(root, "commit", "-q", "-m", "c")
    assert source_revision(root, module) == {"revision": _git(root, "rev-parse", "HEAD"), "dirty": False}
    module.write_text("x = 2\n")
    assert source_revision(root, module)["dirty"] is True


def test_an_installed_copy_inside_another_repository_records_no_revision(tmp_path):
    project = _repo(tmp_path / "project")
    (project / "notes.txt").write_text("somebody else's work\n")
    _git(project, "add", ".")
    _git(project, "commit", "-q", "-m", "theirs")
    site = project / ".venv" / "lib" / "site-packages"
    module = site / "agents" / "train.py"
    module.parent.mkdir(parents=True)
    module.write_text("x = 1\n")
    assert source_revision(site, module) == {"revision": None, "dirty": None}


def test_a_copy_outside_any_repository_records_no_revision(tmp_path):
    module = tmp_path / "site-packages" / "agents" / "train.py"
    module.parent.mkdir(parents=True)
    module.write_text("x = 1\n")
    assert source_revision(tmp_path / "site-packages", module) == {"revision": None, "dirty": None}
