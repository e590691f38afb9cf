"""RLlib PPO on the native vector env: ``engine: rllib`` in the run config (needs the ``ray`` extra).

    slosh-gym train test_tiny_rllib [--address auto|HOST:PORT]

Each env runner is a Ray actor holding one native vector env of ``num_envs`` spacecraft
(``gym.make_vec("slosh_gym:<env_id>", vectorization_mode="vector_entry_point")``, autoreset
``NEXT_STEP``, which RLlib's episode bookkeeping assumes); the learner runs in this process.
The run config's fields map onto RLlib's PPO (``RLLIB_PPO_FIELDS``): one rollout of
``ppo.n_steps`` steps per sub-env and env runner per training iteration, minibatches of
``ppo.batch_size``, ``ppo.n_epochs`` passes, SB3's loss (no KL term, value loss unclipped, a
state-independent log std). What RLlib has no counterpart for is refused by ``check_rllib_config``.

The output folder gets what the SB3 path writes, in RLlib's formats: ``config.yaml``,
``run_info.json`` (with Ray's version), ``tb/`` (TensorBoard: episode return and length as
RLlib sampled them, losses, the periodic evaluation), ``checkpoints/rllib_<steps>_steps/``
(whole algorithm, for ``--resume``), ``best/`` and ``final/`` (the policy network,
``rl_module/``, for ``slosh-gym evaluate``; ``best/eval.json``) and ``evaluations.csv``. The
periodic evaluation is the project's own (``agents.evaluation.rollout.run_episodes`` on seeded episodes).
"""

from __future__ import annotations

import json
import numbers
import time
from pathlib import Path
from typing import Any

from agents.evaluation.rollout import run_episodes, summarize
from agents.policies.rllib import RLLIB_MODULE_DIR, RLlibPolicy
from agents.runs.ray_cluster import connect, resolve_address
from agents.runs.run_files import RunFolder, write_set

# run-config field -> RLlib PPO training() argument
RLLIB_PPO_FIELDS = {"gamma": "gamma", "gae_lambda": "lambda_", "clip_range": "clip_param", "ent_coef": "entropy_coeff",
                    "vf_coef": "vf_loss_coeff", "max_grad_norm": "grad_clip", "n_epochs": "num_epochs",
                    "batch_size": "minibatch_size"}


def check_rllib_config(cfg: dict[str, Any]) -> None:
    """ValueError naming the first run-config field the rllib engine cannot honour."""
    nz, rs = cfg["normalize"], cfg["reward_shaping"]
    refused = [("normalize.obs", nz["obs"], "the env's observations are already scaled to [-1, 1]; set false"),
               ("normalize.reward", nz["reward"], "set false"),
               ("action_repeat", int(cfg["action_repeat"]) != 1, "must be 1"),
               ("observation_history", int(cfg["observation_history"]) != 1, "must be 1"),
               ("asymmetric_critic", bool(cfg["asymmetric_critic"]), "must be false"),
               ("reward_shaping.precision_weight", float(rs["precision_weight"]) != 0.0, "must be 0"),
               ("reward_shaping.progress_weight", float(rs["progress_weight"]) != 0.0, "must be 0"),
               ("reward_shaping.delta_v_weight", float(rs["delta_v_weight"]) != 0.0, "must be 0"),
               ("ppo.target_kl", cfg["ppo"]["target_kl"] is not None, "must be null (no early stop in RLlib)")]
    for field, bad, fix in refused:
        if bad:
            raise ValueError(f"{field}: not supported by engine rllib ({fix})")


def train_batch_size(cfg: dict[str, Any]) -> int:
    """Env steps per training iteration: n_steps per sub-env of every env runner."""
    return int(cfg["ppo"]["n_steps"]) * int(cfg["num_envs"]) * max(1, int(cfg["rllib"]["num_env_runners"]))


# how long the driver waits for an env runner's sample [s]: its first one compiles the numba kernels
SAMPLE_TIMEOUT_S = 1800.0


def ppo_config(cfg: dict[str, Any]) -> Any:
    """RLlib's ``PPOConfig`` for a run config (see the module docstring)."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig

    pp, rl = cfg["ppo"], cfg["rllib"]
    lr0 = float(pp["learning_rate"])
    if pp["lr_schedule"] == "linear":
        lr: float | list[list[float]] = [[0, lr0], [int(cfg["total_timesteps"]), lr0 * float(pp["lr_final_fraction"])]]
    elif pp["lr_schedule"] == "constant":
        lr = lr0
    else:
        raise ValueError(f"ppo.lr_schedule: must be constant or linear (got {pp['lr_schedule']!r})")
    model = DefaultModelConfig(fcnet_hiddens=list(pp["net_arch"]), fcnet_activation=pp["activation"],
                               free_log_std=True, vf_share_layers=False)
    return (PPOConfig()
            .environment(env=f"slosh_gym:{cfg['env_id']}", env_config=dict(cfg["env_kwargs"]))
            .env_runners(num_env_runners=int(rl["num_env_runners"]), num_envs_per_env_runner=int(cfg["num_envs"]),
                         gym_env_vectorize_mode="vector_entry_point", rollout_fragment_length=int(pp["n_steps"]),
                         num_cpus_per_env_runner=1,
                         # an env runner's first sample compiles the numba kernels where no cache is
                         # (a fresh machine or node: over a minute on 2 busy cores, RLlib's default
                         # 60 s wait discards it and the run fails on a missing 'env_runners' result)
                         sample_timeout_s=SAMPLE_TIMEOUT_S)
            .training(lr=lr, train_batch_size_per_learner=train_batch_size(cfg), use_kl_loss=False,
                      vf_clip_param=float("inf"), **{k: pp[f] for f, k in RLLIB_PPO_FIELDS.items()})
            .rl_module(model_config=model)
            .debugging(seed=int(cfg["seed"])))


def check_rllib_checkpoint(resume: str | Path) -> Path:
    """The algorithm checkpoint folder to resume from; ``ValueError`` naming it otherwise."""
    path = Path(resume)
    if not (path / "rllib_checkpoint.json").is_file():
        raise ValueError(f"--resume: {str(path)!r} is not an RLlib checkpoint folder (a run's "
                         "checkpoints/rllib_<steps>_steps/)")
    return path.resolve()


def save_module_set(folder: Path, module: Any, eval_row: dict[str, Any] | None = None) -> None:
    """``folder``/rl_module (+ eval.json), replacing the old set in one step."""

    def write(tmp: Path) -> None:
        module.save_to_path(str(tmp / RLLIB_MODULE_DIR))
        if eval_row is not None:
            (tmp / "eval.json").write_text(json.dumps(eval_row, indent=2))

    write_set(folder, write)


def save_checkpoint(algo: Any, folder: Path, steps: int) -> None:
    """checkpoints/rllib_<steps>_steps/: the whole algorithm, all or nothing."""
    write_set(folder / f"rllib_{steps}_steps", lambda tmp: algo.save_to_path(str(tmp)))


def train_rllib(cfg: dict[str, Any], out: Path, resume: str | Path | None = None, overwrite: bool = False,
                verbose: int = 0, address: str | None = None) -> Path:
    """Train RLlib PPO from a checked run config into the checked output folder ``out``; the
    resume checkpoint and the address are checked before anything is written. Returns ``out``."""
    from agents.training.train import interrupts_raise, start_run

    checkpoint = check_rllib_checkpoint(resume) if resume is not None else None
    resolve_address(address)
    with interrupts_raise():
        run, info = start_run(cfg, out, resume, overwrite)
        return _train(cfg, run, info, checkpoint, address, verbose)


def _train(cfg: dict[str, Any], run: RunFolder, info: dict[str, Any], checkpoint: Path | None,
           address: str | None, verbose: int) -> Path:
    ray = connect(address)
    import torch
    from ray.rllib.algorithms.ppo import PPO
    from ray.rllib.utils.metrics import ENV_RUNNER_RESULTS, LEARNER_RESULTS, NUM_ENV_STEPS_SAMPLED_LIFETIME
    from torch.utils.tensorboard import SummaryWriter

    out = run.out
    torch.set_num_threads(int(cfg["torch_threads"]))
    info["versions"]["ray"] = ray.__version__
    info["ray"] = {"requested": address or "local", "address": ray.get_runtime_context().gcs_address,
                   "nodes": sum(bool(n["Alive"]) for n in ray.nodes()),  # ray.nodes() lists dead ones too
                   "cluster_cpus": ray.cluster_resources().get("CPU")}
    run.write_info(info)
    algo = PPO.from_checkpoint(str(checkpoint)) if checkpoint else ppo_config(cfg).build_algo()
    ev = cfg["eval"]
    t_start = time.time()
    recorder = EvaluationRecorder(cfg, run, t_start)
    tb = SummaryWriter(str(out / "tb" / "rllib_1"))
    ckpt_every, next_ckpt = int(cfg["checkpoint_freq"]), int(cfg["checkpoint_freq"])
    next_eval = 0
    steps = 0
    interrupted = False
    try:
        while steps < int(cfg["total_timesteps"]):
            result = algo.train()
            steps = int(result[ENV_RUNNER_RESULTS][NUM_ENV_STEPS_SAMPLED_LIFETIME])
            log_iteration(tb, result, steps, ENV_RUNNER_RESULTS, LEARNER_RESULTS)
            if verbose:
                er = result[ENV_RUNNER_RESULTS]
                print(f"[rllib] {steps} steps: episode return {er.get('episode_return_mean', float('nan')):.2f}, "
                      f"length {er.get('episode_len_mean', float('nan')):.1f}", flush=True)
            if ckpt_every and steps >= next_ckpt:
                save_checkpoint(algo, out / "checkpoints", steps)
                next_ckpt = steps + ckpt_every
            if ev["freq"] and steps >= next_eval:
                recorder.evaluate(algo.get_module(), steps, tb)
                next_eval = steps + int(ev["freq"])
    except KeyboardInterrupt:
        interrupted = True
        print("\ninterrupted: saving final/ and a checkpoint", flush=True)
    module = algo.get_module()
    save_module_set(out / "final", module)
    if not (out / "checkpoints" / f"rllib_{steps}_steps").exists():
        save_checkpoint(algo, out / "checkpoints", steps)
    if not interrupted and ev["freq"] and recorder.last_steps != steps:
        recorder.evaluate(module, steps, tb)
    if not (out / "best" / RLLIB_MODULE_DIR).exists():
        save_module_set(out / "best", module)
    tb.close()
    algo.stop()
    wall = time.time() - t_start
    info.update(finished=time.strftime("%Y-%m-%dT%H:%M:%S%z"), wall_time_s=round(wall, 1), timesteps=steps,
                interrupted=interrupted, steps_per_s=None if interrupted else round(steps / max(wall, 1e-9), 1))
    run.write_info(info)
    return out


def log_iteration(tb: Any, result: dict[str, Any], steps: int, runners_key: str, learners_key: str) -> None:
    """TensorBoard scalars of one RLlib iteration: sampled episodes (rollout/) and losses (train/)."""
    er = result.get(runners_key, {})
    for key, name in (("episode_return_mean", "ep_rew_mean"), ("episode_len_mean", "ep_len_mean"),
                      ("episode_len_min", "ep_len_min"), ("episode_len_max", "ep_len_max")):
        if key in er:
            tb.add_scalar(f"rollout/{name}", float(er[key]), steps)
    for key, value in result.get(learners_key, {}).get("default_policy", {}).items():
        if isinstance(value, numbers.Real) and key.endswith(("loss", "entropy", "mean_kl_loss", "vf_explained_var")):
            tb.add_scalar(f"train/{key}", float(value), steps)


class EvaluationRecorder:
    """The periodic seeded evaluation of the run config's ``eval`` section: a row of the run's
    ``evaluations.csv``, ``eval/*`` TensorBoard scalars, and ``best/`` (by success rate, then
    mean return; a resumed run keeps the best of the run it continues)."""

    def __init__(self, cfg: dict[str, Any], run: RunFolder, started: float) -> None:
        ev = cfg["eval"]
        self.env_id = cfg["env_id"]
        self.env_kwargs = cfg["env_kwargs"] if ev["env_kwargs"] is None else ev["env_kwargs"]
        self.seeds = list(range(int(ev["seed"]), int(ev["seed"]) + int(ev["episodes"])))
        self.run = run
        self.started = started

    @property
    def last_steps(self) -> int | None:
        """Env steps of the latest evaluation of the run (None before the first)."""
        return int(float(self.run.evaluations[-1]["timesteps"])) if self.run.evaluations else None

    def evaluate(self, module: Any, steps: int, tb: Any) -> dict[str, Any]:
        from agents.training.callbacks import EVAL_COLUMNS

        s = summarize(run_episodes(RLlibPolicy(module), self.env_id, self.seeds, self.env_kwargs)[0])
        row = {"timesteps": steps, "wall_s": round(time.time() - self.started, 1),
               **{k: s[k] for k in EVAL_COLUMNS if k in s}}
        for k in EVAL_COLUMNS:
            if k in row:
                tb.add_scalar(f"eval/{k}", row[k], steps)
        key = (s["success_rate"], s["mean_return"])
        if self.run.is_best(key):
            save_module_set(self.run.out / "best", module, {**row, "seeds": self.seeds})
            self.run.best_key = key
        self.run.add_evaluation(row)
        return row
