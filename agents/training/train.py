"""Training from a YAML run config: ``train`` and the run life cycle every engine shares (the
engines' trainers: ``agents.training.sb3_engine``, ``agents.training.rllib_engine``).

    slosh-gym train pointing_ppo [--timesteps N] [--output DIR] [--resume CKPT | --overwrite]

The run config (``configs/training/pointing_ppo.yaml`` documents every field;
``agents.runs.run_config`` holds the defaults and the schema) names the env id and its
task/spacecraft/overrides, the number of envs of the native vector env, the algorithm
(``agents.runs.algorithms``), its hyperparameters and a residual baseline,
total timesteps, seed, observation/reward normalisation and the output folder. The output
folder gets::

    config.yaml             the exact run config (after defaults and command-line overrides)
    run_info.json           package versions, git revision (and whether the tree was dirty), command, timings;
                            after a resume, the earlier parts' records under "earlier_parts"
    tb/                     TensorBoard logs (tensorboard --logdir DIR/tb)
    checkpoints/            ppo_<steps>_steps.zip + ppo_vecnormalize_<steps>_steps.pkl every checkpoint_freq steps
    best/model.zip          the best model by the periodic seeded evaluation (success rate, then mean return)
    best/vecnormalize.pkl   ... and its normalisation statistics
    best/eval.json          that evaluation
    final/model.zip         the model at the end (or at Ctrl-C), final/vecnormalize.pkl
    evaluations.csv         every periodic evaluation

No result is lost (see docs/agents.md, "Run folders"): the whole run config is checked, and
the resume checkpoint loaded and checked against the env, before anything is written; a
non-empty output folder is refused unless ``--resume`` (continue: evaluations.csv and
run_info.json are appended to, best/ is replaced only by a better model) or ``--overwrite``
(replace the run) is given; every model, statistics and record file is written under a
temporary name and renamed into place, a model with its statistics as one set, so an
interrupt at any moment leaves the old or the new complete set.

Ctrl-C (or SIGTERM) stops training after saving ``final/`` (and a checkpoint), so the run is
usable and resumable: ``--resume DIR/checkpoints/ppo_<steps>_steps.zip`` (or ``--resume
DIR/final``) continues the step count, the TensorBoard curves and the normalisation statistics.
A second Ctrl-C while that is being saved stops at once, leaving the earlier files intact.
"""

from __future__ import annotations

import contextlib
import os
import platform
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from importlib import metadata
from pathlib import Path
from typing import Any

import yaml

from agents.runs.engines import ENGINES
from agents.runs.run_config import REPO, load_run_config
from agents.runs.run_files import RunFolder, check_output_folder, clear_run, remove_stale_temporaries, write_text


def source_revision(root: Path = REPO, module: Path = Path(__file__)) -> dict[str, Any]:
    """The git revision of the source tree the package runs from and whether it had uncommitted
    changes; ``None`` for both when it runs from an installed copy. A wheel installed into a
    virtual environment that sits inside some git repository would otherwise report that
    repository's revision, so the revision counts only when ``root`` is the top of a work tree
    that tracks ``module`` (this very file)."""
    def git(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True)

    try:
        top = git("rev-parse", "--show-toplevel")
        relative = module.resolve().relative_to(root.resolve()).as_posix()
        tracked = top.returncode == 0 and Path(top.stdout.strip()).resolve() == root.resolve() \
            and git("ls-files", "--error-unmatch", relative).returncode == 0
        if tracked:
            return {"revision": git("rev-parse", "HEAD").stdout.strip(),
                    "dirty": bool(git("status", "--porcelain").stdout.strip())}
    except (OSError, ValueError):
        pass
    return {"revision": None, "dirty": None}


def run_info(cfg: dict[str, Any]) -> dict[str, Any]:
    """Package versions, git revision, machine and command of this run."""
    versions: dict[str, str | None] = {}
    for pkg in ("slosh-gym", "stable-baselines3", "torch", "gymnasium", "numpy", "numba"):
        try:
            versions[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            versions[pkg] = None
    return {"versions": versions, "python": sys.version.split()[0], "platform": platform.platform(),
            "cpu_count": os.cpu_count(), "git": source_revision(), "command": sys.argv,
            "started": time.strftime("%Y-%m-%dT%H:%M:%S%z")}


def _output_folder(cfg: dict[str, Any]) -> Path:
    out = Path(cfg["output_dir"])
    return out if out.is_absolute() else Path.cwd() / out


@contextlib.contextmanager
def interrupts_raise() -> Iterator[None]:
    """Ctrl-C (SIGINT) and SIGTERM raise KeyboardInterrupt, even in a process started in the
    background (where a shell makes it inherit an ignored SIGINT); main thread only."""
    previous = {}
    if threading.current_thread() is threading.main_thread():
        def _stop(signum: int, frame: Any) -> None:
            raise KeyboardInterrupt

        for sig in (signal.SIGINT, signal.SIGTERM):
            previous[sig] = signal.signal(sig, _stop)
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def start_run(cfg: dict[str, Any], out: Path, resume: str | Path | None, overwrite: bool
              ) -> tuple[RunFolder, dict[str, Any]]:
    """The checked run's output folder made ready (``--overwrite`` clears it, stale temporaries
    go), its config.yaml and this part's run_info.json written; (its records, the info)."""
    if overwrite:
        clear_run(out)
    out.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(out)
    run = RunFolder(out)
    write_text(out / "config.yaml", yaml.safe_dump(cfg, sort_keys=False))
    info = {**run_info(cfg), **({"resumed_from": str(resume)} if resume is not None else {})}
    run.write_info(info)
    return run, info


def train(config: str | Path | dict[str, Any], total_timesteps: int | None = None, output_dir: str | Path | None = None,
          resume: str | Path | None = None, seed: int | None = None, num_envs: int | None = None,
          progress_bar: bool = True, verbose: int = 0, overwrite: bool = False, address: str | None = None) -> Path:
    """Train the run config's algorithm with its engine (``agents.runs.engines``: ``sb3`` here,
    ``rllib`` on Ray, ``address`` the cluster to join); return the output folder (see the module
    docstring).

    Raises ``ValueError`` (naming the field, file or argument) before writing anything for an
    invalid config, an unusable resume checkpoint or a non-empty output folder without
    ``resume``/``overwrite``."""
    cfg = load_run_config(config, total_timesteps=total_timesteps, output_dir=output_dir and str(output_dir),
                          seed=seed, num_envs=num_envs)
    out = _output_folder(cfg)
    check_output_folder(out, resume is not None, overwrite)
    return ENGINES[cfg["engine"]].train(cfg, out, resume=resume, overwrite=overwrite, verbose=verbose,
                                        progress_bar=progress_bar, address=address)
