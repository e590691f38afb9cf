"""Controllers for the slosh_gym environments: PPO training (stable-baselines3), classical
baselines (MRP PD with gyroscopic compensation, RCS thruster allocation), evaluation with
metrics and plots.

Subpackages, each importing only from those below it (pyproject.toml's import-linter contracts)::

    cli, demo     the slosh-gym command
    training      the run life cycle, the engines' trainers, sweeps, the benchmark
    evaluation    rollouts, evaluate, comparisons, statistics, plots
    policies      the Policy interface, SB3, RLlib and ONNX policies, the factory (load_policy)
    runs          the run config, the engine and algorithm registries, run files, the env batch
    baselines     the classical baselines

Importable entry points (the same functions the ``slosh-gym`` sub-commands call)::

    from agents.training.train import train        # train(config_path_or_dict, ...) -> output dir
    from agents.evaluation.evaluate import evaluate  # evaluate(policies, ...) -> metrics
    from agents.policies import load_policy        # "baseline:mrp_pd", a model folder or zip
    from agents.cli import main_train, main_evaluate, main_rollout

Heavy imports (torch, stable-baselines3, matplotlib) happen inside the functions that need them.
"""

__all__ = ["baselines", "cli", "evaluation", "policies", "runs", "training"]
