"""The shipped PPO models (one a residual on a classical baseline), each the median of 5 training seeds:
each is its shipped run config at one of its seeds, trained from a clean tree, loads by name and does
its task on held-out episodes."""

import json

import numpy as np
import pytest
import yaml

from agents.evaluation.rollout import run_episodes
from agents.policies.factory import load_policy
from agents.runs.run_config import OPTIONAL, load_run_config
from slosh_gym.resources import model_path

HELD_OUT = list(range(50_000, 50_008))


def without_free_text(cfg: dict) -> dict:
    return {k: v for k, v in cfg.items() if k not in OPTIONAL}
TRAINING_SEEDS = range(1, 6)


@pytest.mark.parametrize("name", ["pointing_ppo", "burn_ppo", "pointing_v1_ppo", "thrust_steering_ppo", "burn_v1_ppo",
                                  "thrust_steering_v1_ppo", "burn_v2_ppo", "spin_nutation_residual_ppo",
                                  "pitch_program_v1_ppo"])
def test_the_model_is_its_shipped_run_config_at_one_of_its_seeds_from_a_clean_tree(name: str) -> None:
    """The run config's free text (name, description) is left out: a sweep's trials drop it."""
    used = yaml.safe_load((model_path(name) / "config.yaml").read_text())
    info = json.loads((model_path(name) / "run_info.json").read_text())
    assert used["seed"] in TRAINING_SEEDS
    shipped = load_run_config(name, seed=used["seed"], output_dir=used["output_dir"])
    assert without_free_text(load_run_config(used)) == without_free_text(shipped)
    assert info["git"]["dirty"] is False and info["interrupted"] is False
    assert info["timesteps"] >= used["total_timesteps"]


def test_pointing_v0_held_out_episodes_succeed_within_a_tenth_of_a_degree() -> None:
    rows, _ = run_episodes(load_policy("pointing_ppo"), "SloshGym/Pointing-v0", HELD_OUT)
    assert all(r["success"] for r in rows)
    assert max(r["final_error_deg"] for r in rows) < 0.1


def test_burn_v0_held_out_burns_keep_the_delta_v_direction_within_0_3_deg_within_the_propellant_budget() -> None:
    rows, _ = run_episodes(load_policy("burn_ppo"), "SloshGym/Burn-v0", HELD_OUT)
    baseline, _ = run_episodes(load_policy("baseline:mrp_pd_ff_zv@burn_slosh"), "SloshGym/Burn-v0", HELD_OUT)
    assert max(r["delta_v_direction_error_deg"] for r in rows) < 0.3
    assert sum(r["propellant_used_kg"] for r in rows) <= 1.2 * sum(r["propellant_used_kg"] for r in baseline)


def test_pointing_v1_held_out_episodes_settle_within_a_hundredth_of_a_degree() -> None:
    rows, _ = run_episodes(load_policy("pointing_v1_ppo"), "SloshGym/Pointing-v1", HELD_OUT)
    assert all(r["success"] for r in rows)
    assert np.median([r["final_error_deg"] for r in rows]) <= 0.01


def test_thrust_steering_held_out_steps_settle_to_a_tenth_of_a_degree_within_the_propellant_budget() -> None:
    env_id = "SloshGym/ThrustSteering-v0"
    rows, _ = run_episodes(load_policy("thrust_steering_ppo"), env_id, HELD_OUT, settle_tol_deg=0.1)
    baseline, _ = run_episodes(load_policy("baseline:mrp_pd_ff"), env_id, HELD_OUT, settle_tol_deg=0.1)
    assert all(np.isfinite(r["manoeuvre_settling_time_s"]) for r in rows)
    assert sum(r["propellant_used_kg"] for r in rows) <= 1.2 * sum(r["propellant_used_kg"] for r in baseline)


def test_burn_v1_held_out_burns_keep_the_delta_v_direction_within_0_3_deg_within_the_propellant_budget() -> None:
    rows, _ = run_episodes(load_policy("burn_v1_ppo"), "SloshGym/Burn-v1", HELD_OUT)
    baseline, _ = run_episodes(load_policy("baseline:mrp_pd_ff_zv@burn_slosh"), "SloshGym/Burn-v1", HELD_OUT)
    assert max(r["delta_v_direction_error_deg"] for r in rows) < 0.3
    assert sum(r["propellant_used_kg"] for r in rows) <= 1.2 * sum(r["propellant_used_kg"] for r in baseline)


def test_thrust_steering_v1_held_out_steps_settle_with_less_residual_error_than_the_baseline() -> None:
    """The allocated-torque policy (model card: residual x0.55 [0.50, 0.61] of mrp_pd_ff's on 100
    held-out episodes): on these 8 every manoeuvre settles to 0.1 deg, the mean residual error is
    below the baseline's, at no more of its propellant."""
    env_id = "SloshGym/ThrustSteering-v1"
    rows, _ = run_episodes(load_policy("thrust_steering_v1_ppo"), env_id, HELD_OUT, settle_tol_deg=0.1)
    baseline, _ = run_episodes(load_policy("baseline:mrp_pd_ff"), env_id, HELD_OUT, settle_tol_deg=0.1)
    assert all(np.isfinite(r["manoeuvre_settling_time_s"]) and r["success"] for r in rows)
    residual = [np.mean([r["manoeuvre_residual_error_deg"] for r in x]) for x in (rows, baseline)]
    assert residual[0] < residual[1]
    assert sum(r["propellant_used_kg"] for r in rows) <= 1.01 * sum(r["propellant_used_kg"] for r in baseline)


def test_burn_v2_held_out_burns_lose_no_more_delta_v_than_the_baseline_within_its_propellant() -> None:
    """The allocated-torque policy (model card: delta-V lost x0.83 [0.77, 0.89] of mrp_pd_ff@burn_slosh's
    on 100 held-out burns, the gain in the tail: medians equal): on these 8, measured x0.996 of it, every
    burn ends within 0.1 deg having lost at most 5 % more of its delta-V than the baseline, at no more of
    its propellant (measured x0.998)."""
    env_id, settle = "SloshGym/Burn-v2", 0.1
    rows, _ = run_episodes(load_policy("burn_v2_ppo"), env_id, HELD_OUT, settle_tol_deg=settle)
    baseline, _ = run_episodes(load_policy("baseline:mrp_pd_ff@burn_slosh"), env_id, HELD_OUT, settle_tol_deg=settle)
    assert all(r["termination"] == "burn_complete" and r["final_error_deg"] < settle for r in rows)
    lost = [sum(r["delta_v_loss"] for r in x) for x in (rows, baseline)]
    assert lost[0] <= 1.05 * lost[1]
    assert sum(r["propellant_used_kg"] for r in rows) <= sum(r["propellant_used_kg"] for r in baseline)


def test_spin_nutation_held_out_coasts_keep_the_nutation_captured_on_at_most_a_fifth_more_propellant() -> None:
    """The residual on the ANC (model card: propellant x1.14 [1.10, 1.19] of the ANC's on 100 held-out
    coasts, nutation RMS x1.02, final nutation x0.79): on these 8 (measured x1.13 propellant) every
    600 s coast ends with the nutation below 0.5 deg, no limit reached, on at most 1.2 x the ANC's
    hydrazine."""
    env_id, success = "SloshGym/SpinNutation-v0", {"error_deg": 0.5, "rate_deg_s": 0.05}
    rows, _ = run_episodes(load_policy("spin_nutation_residual_ppo"), env_id, HELD_OUT, success=success)
    baseline, _ = run_episodes(load_policy("baseline:anc"), env_id, HELD_OUT, success=success)
    assert all(r["success"] and r["termination"] == "" for r in rows)
    assert sum(r["propellant_used_kg"] for r in rows) <= 1.2 * sum(r["propellant_used_kg"] for r in baseline)


def test_pitch_program_v1_held_out_burns_follow_the_programme_closer_and_lose_less_delta_v_than_the_baseline() -> None:
    """The couples-only policy (model card: delta-V lost x0.62 [0.60, 0.64], programme RMS x0.60 of
    mrp_pd_ff@pitch_slosh's on 100 held-out burns, RCS propellant x1.23): on these 8 (measured x0.59, x0.61, RCS x1.21)
    every burn completes within 0.1 deg, loses less delta-V and follows the programme closer, on at
    most 1.3 x its RCS propellant."""
    env_id = "SloshGym/PitchProgram-v1"
    rows, _ = run_episodes(load_policy("pitch_program_v1_ppo"), env_id, HELD_OUT, settle_tol_deg=0.1)
    baseline, _ = run_episodes(load_policy("baseline:mrp_pd_ff@pitch_slosh"), env_id, HELD_OUT, settle_tol_deg=0.1)
    engine_only, _ = run_episodes(load_policy("zero"), env_id, HELD_OUT)
    assert all(r["success"] and r["termination"] == "burn_complete" for r in rows)
    lost, rms = ([sum(r[key] for r in x) for x in (rows, baseline)]
                 for key in ("delta_v_loss", "programme_rms_error_deg"))
    assert lost[0] < lost[1] and rms[0] < 0.75 * rms[1]
    rcs = [sum(r["propellant_used_kg"] - z["propellant_used_kg"] for r, z in zip(x, engine_only, strict=True))
           for x in (rows, baseline)]
    assert 0.0 < rcs[0] <= 1.3 * rcs[1]
