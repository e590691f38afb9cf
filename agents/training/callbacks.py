"""The training's stable-baselines3 callbacks and model saving (imports stable_baselines3).

``PeriodicEval`` runs the seeded deterministic evaluation every ``eval.freq`` steps, appends
its row to the run's records and keeps the best model; ``PeriodicCheckpoint`` saves a
checkpoint every ``checkpoint_freq`` steps. Every save goes through ``agents.runs.run_files``
(temporary names, then renamed into place: all or nothing).
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from stable_baselines3.common.callbacks import BaseCallback

from agents.evaluation.rollout import run_episodes, summarize
from agents.policies.factory import load_policy
from agents.policies.sb3 import SB3Policy
from agents.runs.run_files import RunFolder, write_pair, write_set

EVAL_COLUMNS = ("success_rate", "mean_return", "mean_final_error_deg", "median_final_error_deg",
                "mean_final_rate_deg_s", "mean_propellant_used_kg")


def statistics_of(venv: Any) -> Any:
    """The VecNormalize in ``venv`` (which holds the statistics), or None."""
    return venv if hasattr(venv, "obs_rms") else None


def save_model_set(folder: Path, model: Any, venv: Any, eval_row: dict[str, Any] | None = None) -> None:
    """``folder``/model.zip (+ vecnormalize.pkl, + eval.json), replacing the old set in one step."""
    stats = statistics_of(venv)

    def write(tmp: Path) -> None:
        model.save(tmp / "model.zip")
        if stats is not None:
            stats.save(str(tmp / "vecnormalize.pkl"))
        if eval_row is not None:
            (tmp / "eval.json").write_text(json.dumps(eval_row, indent=2))

    write_set(folder, write)


def save_checkpoint(folder: Path, model: Any, venv: Any) -> Path:
    """checkpoints/ppo_<steps>_steps.zip (+ ppo_vecnormalize_<steps>_steps.pkl); the zip's path."""
    folder.mkdir(parents=True, exist_ok=True)
    steps = model.num_timesteps
    stats = statistics_of(venv)
    zip_path = folder / f"ppo_{steps}_steps.zip"
    write_pair(zip_path, folder / f"ppo_vecnormalize_{steps}_steps.pkl" if stats is not None else None,
               model.save, lambda p: stats.save(str(p)))
    return zip_path


class _Every(BaseCallback):
    """Calls ``self.fire()`` every ``freq`` steps (0: never), first at the first step if ``at_start``."""

    def __init__(self, freq: int, at_start: bool) -> None:
        super().__init__()
        self.freq = freq
        self.at_start = at_start
        self.last = 0

    def _on_training_start(self) -> None:
        self.last = self.num_timesteps - (self.freq if self.at_start else 0)

    def _on_step(self) -> bool:
        if self.freq and self.num_timesteps - self.last >= self.freq:
            self.last = self.num_timesteps
            self.fire()
        return True

    def fire(self) -> None:
        raise NotImplementedError


class PeriodicCheckpoint(_Every):
    def __init__(self, freq: int, folder: Path) -> None:
        super().__init__(freq, at_start=False)
        self.folder = folder

    def fire(self) -> None:
        save_checkpoint(self.folder, self.model, self.training_env)


class PeriodicEval(_Every):
    """Seeded deterministic evaluation every ``eval.freq`` steps (and at the start); keeps the best model."""

    def __init__(self, cfg: dict[str, Any], run: RunFolder, started: float, report: Callable[[str], None] | None
                 ) -> None:
        super().__init__(cfg["eval"]["freq"], at_start=True)
        ev = cfg["eval"]
        self.cfg = cfg
        self.run = run
        self.started = started
        self.report = report
        self.env_kwargs = cfg["env_kwargs"] if ev["env_kwargs"] is None else ev["env_kwargs"]
        self.seeds = list(range(ev["seed"], ev["seed"] + ev["episodes"]))
        spec = cfg["residual"]["baseline"]
        self.residual = load_policy(spec) if spec is not None else None

    def fire(self) -> None:
        self.evaluate()

    def evaluate(self) -> dict[str, Any]:
        t0 = time.time()
        pol = SB3Policy(self.model, statistics_of(self.training_env), action_repeat=self.cfg["action_repeat"],
                        observation_history=self.cfg["observation_history"], algorithm=self.cfg["algorithm"],
                        residual=self.residual, deterministic_action=self.cfg["deterministic_action"],
                        residual_gate_deg=self.cfg["residual"]["gate_deg"])
        s = summarize(run_episodes(pol, self.cfg["env_id"], self.seeds, self.env_kwargs)[0])
        row = {"timesteps": self.num_timesteps, "wall_s": round(time.time() - self.started, 1),
               **{k: s[k] for k in EVAL_COLUMNS if k in s}}
        for k in EVAL_COLUMNS:
            if k in s:
                self.logger.record(f"eval/{k}", s[k])
        key = (s["success_rate"], s["mean_return"])
        if self.run.is_best(key):
            save_model_set(self.run.out / "best", self.model, self.training_env, {**row, "seeds": self.seeds})
            self.run.best_key = key
        self.run.add_evaluation(row)
        if self.report:
            self.report(f"[eval] {n_fmt(self.num_timesteps)} steps: success {s['success_rate']:.0%}, return "
                        f"{s['mean_return']:.1f}, final error {s['mean_final_error_deg']:.2f} deg "
                        f"({time.time() - t0:.1f} s)")
        return row


def n_fmt(n: int) -> str:
    return f"{n / 1e6:.2f}M" if n >= 1e6 else f"{n / 1e3:.0f}k"
