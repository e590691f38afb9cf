"""The ``sb3`` engine (``agents.runs.engines``): a run config's stable-baselines3 algorithm
(``agents.runs.algorithms``: PPO, RecurrentPPO, SAC, TD3; torch on CPU) trained in this process on
the native vector env, under the run life cycle of ``agents.training.train`` (checked output
folder, interrupts, best/ final/ and checkpoints: see there).

The env the algorithm sees, inside out: the SB3 view of the native vector env, the residual
baseline (``agents.training.residual``), VecMonitor, action repeat, the training-only reward
shaping, the observation history (VecFrameStack), VecNormalize.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, cast

import numpy as np

from agents.policies.sb3 import SB3Policy, load_model, resolve_model_files
from agents.runs.algorithms import ALGORITHMS
from agents.runs.envs import make_batch
from agents.runs.run_files import RunFolder
from agents.training.train import interrupts_raise, start_run


def shaped_bonus(error_deg: np.ndarray, rate_deg_s: np.ndarray, shaping: dict[str, Any]) -> np.ndarray:
    """The training-only precision term: w exp(-error / error_scale - rate / rate_scale)."""
    w = float(shaping.get("precision_weight", 0.0))
    return w * np.exp(-np.asarray(error_deg) / float(shaping["error_scale_deg"])
                      - np.asarray(rate_deg_s) / float(shaping["rate_scale_deg_s"]))


def lost_delta_v(infos: Sequence[dict[str, Any]]) -> np.ndarray:
    """The delta-V lost to misalignment since each sub-env's reset [m/s]: the env's share lost
    (``delta_v_loss``) times the delta-V gained (``delta_v_achieved``), so that the per-step
    differences sum to the episode's final share times its final delta-V."""
    return np.array([i["delta_v_loss"] * i["delta_v_achieved"] for i in infos])


def action_repeat_wrapper(venv: Any, k: int) -> Any:
    """A VecEnv whose step holds the action for k steps of ``venv`` and sums the rewards.

    A sub-env that finishes inside the k steps reports done with its terminal observation and
    info; the rest of the k steps already run in its next episode with the held action (rare:
    the time limits of the shipped tasks are whole multiples of k)."""
    from stable_baselines3.common.vec_env import VecEnvWrapper

    class ActionRepeat(VecEnvWrapper):
        def __init__(self) -> None:
            super().__init__(venv)
            self.k = k

        def reset(self) -> Any:
            return self.venv.reset()

        def step_async(self, actions: np.ndarray) -> None:
            self._held = actions

        def step_wait(self) -> Any:
            n = self.num_envs
            total = np.zeros(n, dtype=np.float32)
            done_any = np.zeros(n, dtype=bool)
            kept: list[dict[str, Any] | None] = [None] * n
            for _ in range(self.k):
                obs, rew, dones, infos = self.venv.step(self._held)
                total += np.where(done_any, 0.0, rew).astype(np.float32)
                for i in np.flatnonzero(dones & ~done_any):
                    kept[i] = infos[i]
                done_any |= dones
            out_infos = [kept[i] if kept[i] is not None else infos[i] for i in range(n)]
            return obs, total, done_any, out_infos

    return ActionRepeat()


def _make_vec(cfg: dict[str, Any]):
    from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper, VecFrameStack, VecMonitor
    from stable_baselines3.common.vec_env.base_vec_env import VecEnvObs

    from slosh_gym.envs.sb3 import make_sb3_vec_env

    class ShapedReward(VecEnvWrapper):
        """Adds shaped_bonus() of each step's attitude error and rate to the env's reward, the
        progress term and the delta-V lost in the step (run_config's reward_shaping). VecMonitor
        sits inside, so the logged episode returns stay the env's own."""

        def __init__(self, venv: Any, shaping: dict[str, Any]) -> None:
            super().__init__(venv)
            self.shaping = shaping
            self.progress = float(shaping.get("progress_weight", 0.0))
            self.delta_v = float(shaping.get("delta_v_weight", 0.0))
            self.prev: np.ndarray | None = None
            self.lost = np.zeros(venv.num_envs)  # delta-V lost so far in each sub-env's episode [m/s]
            model = venv.get_attr("model")[0]
            self.observation = model.observation
            self.thrust_axis_B = np.asarray(model.constants[0]["axis"], dtype=np.float64)

        def _angle(self, obs: VecEnvObs) -> np.ndarray:
            """The observed error angle [rad], as the info's: the principal angle of the MRP
            sigma_BR, or the angle between the thrust axis and the commanded direction (both in B)."""
            obs = cast(np.ndarray, obs)  # the env's observation space is a Box
            if "attitude_error" in self.observation.names:
                return 4.0 * np.arctan(np.linalg.norm(self.observation.read(obs, "attitude_error"), axis=1))
            d_B = np.asarray(self.observation.read(obs, "commanded_direction"), dtype=np.float64)
            cos = d_B @ self.thrust_axis_B / np.maximum(np.linalg.norm(d_B, axis=1), 1e-300)
            return np.arccos(np.clip(cos, -1.0, 1.0))

        def reset(self) -> Any:
            obs = self.venv.reset()
            self.prev = self._angle(obs)
            return obs

        def step_wait(self) -> Any:
            obs, rewards, dones, infos = self.venv.step_wait()
            err = np.array([i.get("attitude_error_deg", 180.0) for i in infos])
            rate = np.array([i.get("rate_deg_s", 100.0) for i in infos])
            extra = shaped_bonus(err, rate, self.shaping)
            if self.progress and self.prev is not None:
                extra = extra + self.progress * (self.prev - np.radians(err))
            self.prev = self._angle(obs)  # the next episode's first state where done
            if self.delta_v:
                lost = lost_delta_v(infos)
                extra = extra - self.delta_v * (lost - self.lost)
                self.lost = np.where(dones, 0.0, lost)
            return obs, (rewards + extra).astype(np.float32), dones, infos

    venv: VecEnv = make_sb3_vec_env(cfg["env_id"], num_envs=cfg["num_envs"], **cfg["env_kwargs"])
    if cfg["residual"]["baseline"] is not None:  # below everything: the baseline acts on every env step
        from agents.training.residual import residual_vec_env

        venv = residual_vec_env(venv, cfg["residual"]["baseline"], cfg["residual"]["gate_deg"])
    venv = VecMonitor(venv)
    if int(cfg["action_repeat"]) > 1:
        venv = action_repeat_wrapper(venv, int(cfg["action_repeat"]))
    rs = cfg["reward_shaping"]
    if any(float(rs.get(key, 0.0)) > 0.0 for key in ("precision_weight", "progress_weight", "delta_v_weight")):
        venv = ShapedReward(venv, cfg["reward_shaping"])
    if int(cfg["observation_history"]) > 1:  # above action repeat: one stacked frame per decision
        venv = VecFrameStack(venv, n_stack=int(cfg["observation_history"]))
    return venv


def _normalized(venv: Any, cfg: dict[str, Any], stats_path: Path | None) -> Any:
    """``venv`` under VecNormalize as the config says; the saved statistics when resuming."""
    from stable_baselines3.common.vec_env import VecNormalize

    nz = cfg["normalize"]
    if stats_path is not None:
        venv = VecNormalize.load(str(stats_path), venv)
        venv.training = True
        return venv
    if nz["obs"] or nz["reward"]:
        return VecNormalize(venv, norm_obs=nz["obs"], norm_reward=nz["reward"], clip_obs=nz["clip_obs"],
                            clip_reward=nz["clip_reward"], gamma=cfg[ALGORITHMS[cfg["algorithm"]].section]["gamma"])
    return venv




def check_resume(resume: str | Path, cfg: dict[str, Any]) -> tuple[Path, Path | None]:
    """The checkpoint's (zip, statistics) after loading both and checking the model against the
    run's env (spaces, env id, action mode), its statistics against ``normalize`` and its
    network against ``ppo.net_arch``; ``ValueError`` naming the file otherwise."""
    policy = SB3Policy.load(resume)
    zip_path, stats_path = resolve_model_files(resume)
    normalised = [k for k in ("obs", "reward") if cfg["normalize"][k]]
    if normalised and stats_path is None:
        raise ValueError(f"--resume {zip_path}: the run config normalises {' and '.join(normalised)} "
                         f"(normalize.{normalised[0]}: true) but no VecNormalize statistics lie beside the "
                         f"checkpoint ({zip_path.stem.replace('_steps', '')}... _vecnormalize_<steps>_steps.pkl or "
                         "vecnormalize.pkl); resuming would start from fresh statistics")
    section = ALGORITHMS[cfg["algorithm"]].section
    net_arch = getattr(policy.model.policy, "net_arch", None)
    wanted = list(cfg[section]["net_arch"])
    if net_arch is not None and net_arch not in (wanted, {"pi": wanted, "vf": wanted}, {"pi": wanted, "qf": wanted}):
        raise ValueError(f"--resume {zip_path}: {section}.net_arch: the run config says {wanted}, the checkpoint's "
                         f"network is {net_arch}; a resumed run keeps its network (train anew for another one)")
    env = make_batch(cfg["env_id"], 1, cfg["env_kwargs"])
    try:
        policy.check_env(env, cfg["env_id"])
    finally:
        env.close()
    return zip_path, stats_path


def _learn(model: Any, steps: int, callbacks: list[Any], progress_bar: bool, resume: bool) -> bool:
    """``model.learn``; True if it was interrupted (Ctrl-C, SIGTERM)."""
    from stable_baselines3.common.callbacks import CallbackList

    try:
        model.learn(total_timesteps=max(steps, 0), callback=CallbackList(callbacks), progress_bar=progress_bar,
                    reset_num_timesteps=not resume, tb_log_name=model.__class__.__name__.lower())
    except KeyboardInterrupt:
        print("\ninterrupted: saving final/ and a checkpoint", flush=True)
        return True
    return False


def _finish(model: Any, venv: Any, run: RunFolder, evaluator: Any, interrupted: bool) -> None:
    """final/, a checkpoint, the closing evaluation, best/ if no evaluation made one."""
    from agents.training.callbacks import save_checkpoint, save_model_set

    save_model_set(run.out / "final", model, venv)
    save_checkpoint(run.out / "checkpoints", model, venv)
    if not interrupted and evaluator.freq:
        evaluator.evaluate()
    if not (run.out / "best" / "model.zip").exists():
        save_model_set(run.out / "best", model, venv)


def train_sb3(cfg: dict[str, Any], out: Path, resume: str | Path | None = None, overwrite: bool = False,
              verbose: int = 0, progress_bar: bool = True) -> Path:
    """The ``sb3`` engine: train a checked run config's algorithm in this process into the checked
    output folder ``out``; the resume checkpoint is checked before anything is written."""
    import torch
    from stable_baselines3.common.utils import set_random_seed

    from agents.training.callbacks import PeriodicCheckpoint, PeriodicEval

    zip_path, stats_path = check_resume(resume, cfg) if resume is not None else (None, None)
    with interrupts_raise():
        run, info = start_run(cfg, out, resume, overwrite)
        torch.set_num_threads(cfg["torch_threads"])
        set_random_seed(cfg["seed"])

        venv = _make_vec(cfg)
        venv.seed(cfg["seed"])
        venv = _normalized(venv, cfg, stats_path)
        if zip_path is not None:
            model = load_model(zip_path, cfg["algorithm"], env=venv, tensorboard_log=str(out / "tb"))
        else:
            model = ALGORITHMS[cfg["algorithm"]].build(cfg, venv, out, verbose)
        t_start = time.time()
        report = (lambda text: print(text, flush=True)) if progress_bar or verbose else None
        evaluator = PeriodicEval(cfg, run, t_start, report)
        checkpoints = PeriodicCheckpoint(cfg["checkpoint_freq"], out / "checkpoints")
        remaining = cfg["total_timesteps"] - model.num_timesteps
        interrupted = _learn(model, remaining, [checkpoints, evaluator], progress_bar, resume is not None)
        _finish(model, venv, run, evaluator, interrupted)
        wall = time.time() - t_start
        info.update(finished=time.strftime("%Y-%m-%dT%H:%M:%S%z"), wall_time_s=round(wall, 1),
                    timesteps=int(model.num_timesteps), interrupted=interrupted,
                    steps_per_s=None if interrupted else round(max(remaining, 0) / max(wall, 1e-9), 1))
        run.write_info(info)
        venv.close()
    return out
