"""The ``slosh-gym`` command: one entry point, one sub-command per job.

It lives at the top of the dependency chain (dynamics <- envs <- agents), so it can offer the
physics tools (``simulate``, ``validate``) and the controller tools (``train``, ``evaluate``,
``rollout``, ``demo``). Every sub-command parses its own arguments and imports its machinery
lazily, so ``slosh-gym --help`` is instant; ``python -m agents.cli COMMAND ...`` is the same.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any


def policy_help() -> str:
    """The POLICY argument's help, listing what the package ships."""
    from agents.baselines.registry import BASELINES
    from slosh_gym.resources import shipped_configs, shipped_models

    return (f"a policy: a shipped PPO model by name ({', '.join(shipped_models())}), a PPO model folder (e.g. "
            "runs/pointing_ppo/best) or .zip saved by 'train' (its vecnormalize*.pkl beside it), "
            f"'baseline:NAME' with NAME one of {', '.join(BASELINES)} (the thruster baselines need action_mode "
            "thrusters or both), optionally '@GAINS' (a gain file, or a shipped gain set: "
            f"{', '.join(shipped_configs('baselines'))}), or 'random'")


ADDRESS_HELP = ("join this Ray cluster: auto (the one 'ray start --head' started on this machine) or HOST:PORT of "
                "its head node (default: a local Ray instance in this process)")


def _json(text: str) -> dict[str, Any]:
    try:
        value = json.loads(text)
    except json.JSONDecodeError as e:
        raise argparse.ArgumentTypeError(f"not JSON: {e}") from None
    if not isinstance(value, dict):
        raise argparse.ArgumentTypeError("must be a JSON object, e.g. '{\"task\": \"pointing_easy\"}'")
    return value


def _count(text: str) -> int:
    """A whole number >= 1 (episodes)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number >= 1 (got {text!r})") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a whole number >= 1 (got {value})")
    return value


def train_parser() -> argparse.ArgumentParser:
    from agents.runs.algorithms import ALGORITHMS
    from agents.runs.engines import ENGINES

    p = argparse.ArgumentParser(
        prog="slosh-gym train",
        description="Train a controller (CPU) from a YAML run config. Writes the exact "
                    "config, package versions and git revision, TensorBoard logs, periodic checkpoints, the best "
                    "model by periodic seeded evaluation and the final model (each with its VecNormalize "
                    "statistics) into the output folder. Ctrl-C saves final/ and a checkpoint; --resume continues.",
        epilog="run-config keys 'algorithm' and 'engine':\n"
               + "".join(f"  algorithm {a.name}: {a.class_name} ({a.module}), engines {', '.join(a.engines)}\n"
                         for a in ALGORITHMS.values())
               + "".join(f"  engine {e.name}: {e.description}\n" for e in ENGINES.values())
               + "\nexamples:\n  slosh-gym train pointing_ppo\n"
               "  slosh-gym train test_tiny --timesteps 20000 --output /tmp/run\n"
               "  slosh-gym train pointing_ppo --resume runs/pointing_ppo/checkpoints/"
               "ppo_2000000_steps.zip\n  tensorboard --logdir runs/pointing_ppo/tb",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    from slosh_gym.resources import shipped_configs

    p.add_argument("config", help="run config: a YAML path or the name of a shipped one ("
                                  f"{', '.join(shipped_configs('training'))}; fields documented in pointing_ppo.yaml)")
    p.add_argument("--timesteps", type=int, help="override total_timesteps")
    p.add_argument("--output", help="override output_dir")
    p.add_argument("--seed", type=int, help="override seed")
    p.add_argument("--num-envs", type=int, help="override num_envs (sub-envs of the native vector env)")
    p.add_argument("--resume", metavar="CHECKPOINT",
                   help="continue from a checkpoint .zip (or a folder with model.zip); its VecNormalize statistics "
                        "are loaded too. The output folder's records are appended to (evaluations.csv, "
                        "run_info.json) and best/ is replaced only by a better model")
    p.add_argument("--overwrite", action="store_true",
                   help="replace the run in a non-empty output folder (without it, or --resume, a non-empty output "
                        "folder is refused before anything is written)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("-v", "--verbose", action="count", default=0, help="SB3 training log on stdout")
    p.add_argument("--address", help="engine rllib: " + ADDRESS_HELP)
    return p


def main_train(argv: list[str] | None = None) -> int:
    args = train_parser().parse_args(argv)
    from agents.training.train import train

    out = train(args.config, total_timesteps=args.timesteps, output_dir=args.output, resume=args.resume,
                seed=args.seed, num_envs=args.num_envs, progress_bar=not args.no_progress, verbose=args.verbose,
                overwrite=args.overwrite, address=args.address)
    print(f"outputs in {out} (best model: {out / 'best'}, final: {out / 'final'})")
    return 0


def sweep_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="slosh-gym sweep",
        description="Ray Tune sweep: a grid or random search over run-config fields x N training seeds (either "
                    "engine), each trial a training run scored by seeded evaluation; writes results.csv, the per-"
                    "configuration mean and 95 %% CI across seeds (summary.csv/json/md) and sweep.png. Needs the "
                    "'ray' extra.",
        epilog="examples:\n  slosh-gym sweep test_tiny_lr --output /tmp/sweep\n"
               "  slosh-gym sweep test_tiny_lr --output /tmp/sweep --resume\n"
               "  slosh-gym sweep my_sweep.yaml --address auto\n"
               "  slosh-gym sweep my_sweep.yaml --address HEAD:6379 --storage s3://bucket/sweeps/mine",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    from slosh_gym.resources import shipped_configs

    p.add_argument("sweep", help="sweep YAML or the name of a shipped one ("
                                 f"{', '.join(shipped_configs('sweeps'))}; test_tiny_lr.yaml documents every field)")
    p.add_argument("--output", help="override output_dir")
    p.add_argument("--resume", action="store_true", help="continue the sweep in the output folder; finished "
                                                          "trials are kept, not re-run")
    p.add_argument("--address", help=ADDRESS_HELP)
    p.add_argument("--storage", help="where Tune keeps the sweep's state and every trial's run folder: a local path, "
                                     "a filesystem every node mounts, or cloud storage (s3://..., gs://...); every "
                                     "node must reach it, which is checked before any trial starts (default: the "
                                     "output folder, enough on one machine)")
    return p


def main_sweep(argv: list[str] | None = None) -> int:
    args = sweep_parser().parse_args(argv)
    from agents.training.sweep import run_sweep

    out = run_sweep(args.sweep, resume=args.resume, address=args.address, output_dir=args.output, storage=args.storage)
    print(f"sweep tables in {out} (summary.md, summary.csv, results.csv, sweep.png)")
    return 0


def _env_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--env", dest="env_id", help="env id (default: the PPO model's training env, else "
                                                "SloshGym/Pointing-v0)")
    p.add_argument("--env-kwargs", type=_json, help="gym.make kwargs as JSON, e.g. '{\"task\": \"pointing_easy\"}' "
                                                    "or '{\"action_mode\": \"thrusters\"}' (default: the PPO model's "
                                                    "training kwargs when it runs on its training env, else none)")
    p.add_argument("--seed", type=int, default=10_000, help="first seed (episode k uses seed + k; default 10000)")
    p.add_argument("--tol-deg", type=float, default=1.0, help="success: final attitude error <= this [deg] (1.0)")
    p.add_argument("--tol-rate", type=float, default=0.05,
                   help="success: final rate <= this [deg/s] (0.05; not on SpinNutation, whose rate is the nutation's)")


def evaluate_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="slosh-gym evaluate",
        description="Run K seeded episodes of each policy on the same seeds; write per-episode metrics "
                    "(<policy>_episodes.csv), summary.csv/json/md, episode plots and comparison.png; print a "
                    "summary table.",
        epilog="examples:\n  slosh-gym evaluate pointing_ppo baseline:mrp_pd --episodes 100 --output eval/\n"
               "  slosh-gym evaluate baseline:mrp_pd_thrusters --env-kwargs '{\"action_mode\": \"thrusters\"}'",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("policies", nargs="+", metavar="POLICY", help=policy_help())
    p.add_argument("--episodes", type=_count, default=100, help="episodes per policy (default 100)")
    _env_args(p)
    p.add_argument("--output", default="eval", help="output folder (default ./eval)")
    p.add_argument("--plot-episodes", type=int, default=2, help="episodes to plot per policy (the first N seeds; 2)")
    p.add_argument("--no-plots", action="store_true", help="metrics only")
    p.add_argument("--names", nargs="+", help="display names of the policies, in order")
    p.add_argument("--overwrite", action="store_true",
                   help="replace the evaluation files of a non-empty --output folder (without it such a folder is "
                        "refused before any episode runs)")
    p.add_argument("--rigid-reference", action="store_true",
                   help="also run each policy on the rigid equivalent (slosh: false) of the same episodes and report "
                        "slosh/rigid per headline metric with paired 95 %% CIs (rigid_reference*.md/json, the paired "
                        "figure rigid_reference*.png); settling times to --tol-deg")
    return p


def main_evaluate(argv: list[str] | None = None) -> int:
    args = evaluate_parser().parse_args(argv)
    from agents.evaluation.evaluate import evaluate

    result = evaluate(args.policies, episodes=args.episodes, seed=args.seed, env_id=args.env_id,
                      env_kwargs=args.env_kwargs, output_dir=args.output, plot_episodes=args.plot_episodes,
                      plots=not args.no_plots, success={"error_deg": args.tol_deg, "rate_deg_s": args.tol_rate},
                      names=args.names, overwrite=args.overwrite)
    if args.rigid_reference:
        from agents.evaluation.rigid_reference import report_rigid_reference

        report_rigid_reference(args.policies, result["env_id"], result["env_kwargs"],
                               list(range(args.seed, args.seed + args.episodes)), args.output, args.names,
                               settle_tol_deg=args.tol_deg, plots=not args.no_plots)
    return 0


def rollout_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="slosh-gym rollout",
        description="Run a few seeded episodes of one policy, print each episode's metrics and write a time-history "
                    "plot (attitude error, body rates, slosh, propellant, actions) and an .npz of each trajectory.",
        epilog="example:\n  slosh-gym rollout baseline:mrp_pd --episodes 3 --output rollouts/",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("policy", metavar="POLICY", help=policy_help())
    p.add_argument("--episodes", type=_count, default=1, help="episodes (default 1)")
    _env_args(p)
    p.add_argument("--output", default="rollouts", help="output folder (default ./rollouts)")
    return p


def main_rollout(argv: list[str] | None = None) -> int:
    args = rollout_parser().parse_args(argv)
    from pathlib import Path

    import numpy as np

    from agents.evaluation.plots import plot_episode
    from agents.evaluation.rollout import run_episodes
    from agents.policies.factory import load_policy, resolve_env

    env_id, env_kwargs = resolve_env([args.policy], args.env_id, args.env_kwargs)
    policy = load_policy(args.policy)
    seeds = list(range(args.seed, args.seed + args.episodes))
    metrics, trajs = run_episodes(policy, env_id, seeds, env_kwargs or {}, record=True,
                                  success={"error_deg": args.tol_deg, "rate_deg_s": args.tol_rate})
    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    for m, tr in zip(metrics, trajs, strict=True):
        png = plot_episode(tr, out / f"{policy.name}_seed{tr.seed}.png",
                           title=f"{policy.name} on {env_id}, seed {tr.seed}")
        arrays: dict[str, Any] = {k: v for k, v in vars(tr).items() if isinstance(v, np.ndarray)}
        np.savez_compressed(out / f"{policy.name}_seed{tr.seed}.npz", **arrays)
        print(f"seed {m['seed']}: {'success' if m['success'] else 'FAIL'}  final error {m['final_error_deg']:.3f} deg  "
              f"rate {m['final_rate_deg_s']:.4f} deg/s  settling {m['settling_time_s']:.1f} s  propellant "
              f"{m['propellant_used_kg']:.3f} kg  peak slosh {m['peak_slosh_deg']:.1f} deg  return {m['return']:.1f}"
              f"{'  ' + m['termination'] if m['termination'] else ''}  -> {png}")
    return 0


def main_simulate(argv: list[str] | None = None) -> int:
    from slosh_gym import simulate

    p = argparse.ArgumentParser(prog="slosh-gym simulate", description=simulate.__doc__)
    simulate.add_arguments(p)
    return simulate.run(p.parse_args(argv))


def main_envelope(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="slosh-gym envelope",
        description="The RCS torque envelope of a spacecraft: the largest torque about each body axis, in each "
                    "sense, that its thrusters give about the centre of mass at the nominal fill (throttles in "
                    "[0, 1], no torque about the other axes), as the baselines' allocator reaches it "
                    "(slosh_gym.allocation); with --pure also with no net force (couples only).",
        epilog="examples:\n  slosh-gym envelope kick_stage\n  slosh-gym envelope geo_sat_2000kg --thrusters 'rcs_*'",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("spacecraft", help="a preset name or a YAML path")
    p.add_argument("--thrusters", default="rcs_*", help="which thrusters, by name pattern (default 'rcs_*')")
    args = p.parse_args(argv)
    import fnmatch

    import numpy as np

    from slosh_gym.allocation import torque_envelope
    from slosh_gym.config import load_spacecraft_config
    from slosh_gym.spacecraft import Spacecraft

    cfg = load_spacecraft_config(args.spacecraft)
    chosen = [t for t in cfg.thrusters if fnmatch.fnmatchcase(t.name, args.thrusters)]
    if not chosen:
        raise ValueError(f"--thrusters: {args.thrusters!r} matches none of {[t.name for t in cfg.thrusters]}")
    r_C = Spacecraft(cfg).mass_properties()["r_CB_B"]
    print(f"{cfg.name}: {len(chosen)} thrusters, torque about the CoM {np.round(r_C, 4).tolist()} m [N m]")
    print(f"{'axis':<6s}{'+':>10s}{'-':>10s}{'+ pure':>10s}{'- pure':>10s}")
    both = torque_envelope(chosen, r_C), torque_envelope(chosen, r_C, pure=True)
    for i, axis in enumerate(("b1", "b2", "b3")):
        print(f"{axis:<6s}" + "".join(f"{e[i, k]:10.2f}" for e in both for k in (0, 1)))
    return 0


def main_validate(argv: list[str] | None = None) -> int:
    from slosh_gym.validation.cli import main as validate

    return validate(argv)


def main_demo(argv: list[str] | None = None) -> int:
    from agents.demo import main_demo as demo

    return demo(argv)


def main_benchmark(argv: list[str] | None = None) -> int:
    from agents.training.benchmark import main_benchmark as benchmark

    return benchmark(argv)


def main_export_onnx(argv: list[str] | None = None) -> int:
    from agents.policies.onnx_export import main_export

    return main_export(argv)


# the extra that brings a missing top-level module (pyproject.toml's optional dependencies)
EXTRA_OF_MODULE = {"onnx": "onnx", "onnxruntime": "onnx", "ray": "ray", "stable_baselines3": "train", "torch": "train",
                   "tensorboard": "train", "rich": "train", "Basilisk": "validate", "moviepy": "render",
                   "rl_zoo3": "zoo", "sb3_contrib": "train", "rliable": "benchmark"}


def missing_extra(exc: ImportError) -> str:
    """One line for a missing optional dependency: the module and the extra that installs it."""
    module = (exc.name or "").split(".")[0]
    extra = EXTRA_OF_MODULE.get(module)
    if extra is None:  # our own ImportErrors (import_ray, require_basilisk) already say it
        return str(exc)
    return f"{module} is not installed: this needs the '{extra}' extra (pip install \"slosh-gym[{extra}]\")"


# sub-command -> (function(argv) -> exit code, one-line help)
COMMANDS = {
    "demo": (main_demo, "the main job: shipped PPO policy vs the MRP baseline, metrics and plots"),
    "simulate": (main_simulate, "integrate a spacecraft config; energy/momentum drift, mass properties, plots"),
    "envelope": (main_envelope, "the RCS torque envelope of a spacecraft per axis, as the allocator reaches it"),
    "validate": (main_validate, "cross-check the physics against Basilisk (needs the 'validate' extra)"),
    "train": (main_train, "train a controller (PPO, RecurrentPPO, SAC, TD3; residual) from a YAML run config"),
    "sweep": (main_sweep, "Ray Tune sweep over run-config fields x seeds: mean and 95 % CI per configuration"),
    "benchmark": (main_benchmark, "algorithms x tasks x seeds against classical control: normalised scores "
                                  "(rliable)"),
    "evaluate": (main_evaluate, "seeded evaluation of policies: metrics tables and plots"),
    "rollout": (main_rollout, "run and plot single episodes of a policy"),
    "export-onnx": (main_export_onnx, "a trained PPO policy as one ONNX file (needs the 'onnx' extra)"),
}


def usage() -> str:
    lines = ["usage: slosh-gym COMMAND [options]   (slosh-gym COMMAND --help for each)", "",
             "Spacecraft attitude control with fuel slosh and depleting propellant.", "", "commands:"]
    lines += [f"  {name:<12s} {text}" for name, (_, text) in COMMANDS.items()]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(usage())
        return 0 if argv else 2
    if argv[0] not in COMMANDS:
        print(f"slosh-gym: unknown command {argv[0]!r}\n\n{usage()}", file=sys.stderr)
        return 2
    command = argv[0]
    try:
        return int(COMMANDS[command][0](argv[1:]) or 0)
    except ValueError as exc:  # bad input: the message names the field, file or argument
        print(f"slosh-gym {command}: error: {exc}", file=sys.stderr)
        return 2
    except ImportError as exc:  # an optional dependency: name the extra, no traceback
        print(f"slosh-gym {command}: error: {missing_extra(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"slosh-gym {command}: interrupted (files are written all or nothing: the earlier ones are intact)",
              file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
