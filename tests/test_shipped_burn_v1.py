"""The shipped Burn-v1 PPO model: trained by its shipped run config from a clean tree, loaded by
name, and holding the delta-V direction on held-out episodes without extra propellant."""

import json

import yaml

from agents.policies import load_policy
from agents.rollout import run_episodes
from agents.run_config import load_run_config
from slosh_gym.resources import model_path

ENV_ID = "SloshGym/Burn-v1"
MODEL = model_path("burn_v1_ppo")
HELD_OUT = list(range(50_000, 50_008))


def test_the_model_is_the_shipped_run_config_at_one_of_its_seeds_from_a_clean_tree() -> None:
    used = yaml.safe_load((MODEL / "config.yaml").read_text())
    info = json.loads((MODEL / "run_info.json").read_text())
    assert load_run_config(used) == load_run_config("burn_v1_ppo", seed=used["seed"], output_dir=used["output_dir"])
    assert info["git"]["dirty"] is False and info["interrupted"] is False
    assert info["timesteps"] >= used["total_timesteps"]


def test_held_out_burns_keep_the_delta_v_direction_within_a_third_of_a_degree_within_the_propellant_budget() -> None:
    rows, _ = run_episodes(load_policy("burn_v1_ppo"), ENV_ID, HELD_OUT)
    baseline, _ = run_episodes(load_policy("baseline:mrp_pd_ff_zv@burn_slosh"), ENV_ID, HELD_OUT)
    assert max(r["delta_v_direction_error_deg"] for r in rows) < 0.3
    used = sum(r["propellant_used_kg"] for r in rows)
    assert used <= 1.2 * sum(r["propellant_used_kg"] for r in baseline)
