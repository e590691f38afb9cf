"""Controllers for the slosh_gym environments: PPO training (stable-baselines3), classical
baselines (MRP PD with gyroscopic compensation, RCS thruster allocation), evaluation with
metrics and plots.

Importable entry points (the same functions the ``slosh-gym`` sub-commands call)::

    from agents.train import train              # train(config_path_or_dict, ...) -> output dir
    from agents.evaluate import evaluate        # evaluate(policies, ...) -> metrics
    from agents.policies import load_policy     # "baseline:mrp_pd", a model folder or zip
    from agents.cli import main_train, main_evaluate, main_rollout

Heavy imports (torch, stable-baselines3, matplotlib) happen inside the functions that need them.
"""

__all__ = ["baselines", "cli", "evaluate", "plots", "policies", "train"]
