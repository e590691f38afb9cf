"""Suite-wide fixtures."""

from __future__ import annotations

import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest


@pytest.fixture(autouse=True, scope="session")
def temporary_files_stay_in_the_suites_folder(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """Anything a library writes to the temporary folder (stable-baselines3's default logger
    makes an ``SB3-<date>`` folder for every model trained without a log folder) goes into this
    session's pytest folder, not into the machine's /tmp."""
    folder = tmp_path_factory.mktemp("tempdir")
    before = tempfile.tempdir
    tempfile.tempdir = str(folder)
    yield folder
    tempfile.tempdir = before
