"""PPO training, save/load and resume (agents.training.train, agents.policies); one short seeded run."""

import json

import numpy as np
import pytest
import yaml

pytest.importorskip("stable_baselines3", reason="the 'train' extra (stable-baselines3, torch) is not installed")

from agents.evaluation.rollout import run_episodes, summarize  # noqa: E402
from agents.policies.reference import RandomPolicy  # noqa: E402
from agents.policies.sb3 import PPOPolicy  # noqa: E402
from agents.runs.run_config import load_run_config  # noqa: E402
from agents.training.train import train  # noqa: E402

TINY = "test_tiny"  # the shipped run config, by name
SEEDS = list(range(900, 916))
STEPS = 40_000


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("tiny")
    return train(TINY, total_timesteps=STEPS, output_dir=out, progress_bar=False)


def _env_kwargs():
    return load_run_config(TINY)["env_kwargs"]


def test_outputs_and_run_record(run):
    for rel in ("config.yaml", "run_info.json", "final/model.zip", "final/vecnormalize.pkl", "best/model.zip",
                "best/vecnormalize.pkl"):
        assert (run / rel).exists(), rel
    assert list((run / "checkpoints").glob("ppo_*_steps.zip"))
    assert list((run / "checkpoints").glob("ppo_vecnormalize_*_steps.pkl"))
    assert list((run / "tb").rglob("events.out.tfevents.*"))
    info = json.loads((run / "run_info.json").read_text())
    assert info["versions"]["stable-baselines3"] and info["versions"]["torch"]
    assert "revision" in info["git"] and info["timesteps"] >= STEPS and not info["interrupted"]
    cfg = yaml.safe_load((run / "config.yaml").read_text())
    assert cfg["total_timesteps"] == STEPS and cfg["env_kwargs"] == _env_kwargs()


def test_short_ppo_run_beats_a_random_policy(run):
    kw = _env_kwargs()
    ppo = summarize(run_episodes(PPOPolicy.load(run / "final"), "SloshGym/Pointing-v0", SEEDS, kw)[0])
    rnd = summarize(run_episodes(RandomPolicy(0), "SloshGym/Pointing-v0", SEEDS, kw)[0])
    # a step earns <= 2; 200 steps: random ~170, doing nothing ~200, holding the target ~400
    assert ppo["mean_return"] > rnd["mean_return"] + 60.0, (ppo["mean_return"], rnd["mean_return"])
    assert ppo["mean_final_error_deg"] < 3.0, ppo["mean_final_error_deg"]


def test_save_load_round_trip_gives_identical_actions(run):
    from stable_baselines3 import PPO

    loaded = PPOPolicy.load(run / "final")
    again = PPOPolicy.load(run / "final")
    model = PPO.load(run / "final" / "model.zip", device="cpu")
    rng = np.random.default_rng(3)
    obs = rng.uniform(-1, 1, (32, loaded.model.observation_space.shape[0])).astype(np.float32)
    a1 = loaded.act(obs)
    a2 = again.act(obs)
    np.testing.assert_array_equal(a1, a2)
    # the distribution's centre: SB3's own deterministic action, clipped
    centre = PPOPolicy.load(run / "final", deterministic_action="mean").act(obs)
    a3, _ = model.predict(loaded.normalize(obs), deterministic=True)
    np.testing.assert_array_equal(centre, np.clip(a3, -1, 1))
    # evaluation with both copies: identical per-episode metrics
    m1, _ = run_episodes(loaded, "SloshGym/Pointing-v0", SEEDS[:4], _env_kwargs())
    m2, _ = run_episodes(again, "SloshGym/Pointing-v0", SEEDS[:4], _env_kwargs())
    assert m1 == m2


def test_resume_continues_the_step_count(run, tmp_path):
    ckpt = sorted((run / "checkpoints").glob("ppo_*_steps.zip"), key=lambda p: int(p.stem.split("_")[1]))[0]
    steps = int(ckpt.stem.split("_")[1])
    out = train(TINY, total_timesteps=steps + 4096, output_dir=tmp_path, resume=ckpt, progress_bar=False)
    info = json.loads((out / "run_info.json").read_text())
    assert info["resumed_from"] == str(ckpt)
    assert steps + 4096 <= info["timesteps"] < steps + 2 * 4096 + 1024


def test_run_config_validation():
    with pytest.raises(ValueError, match=r"config: unknown field\(s\) 'num_envz' \(did you mean 'num_envs'\?\)"):
        load_run_config({"num_envz": 3})
    with pytest.raises(ValueError, match="batch_size"):
        load_run_config({"num_envs": 2, "ppo": {"n_steps": 8, "batch_size": 64}})


@pytest.mark.parametrize("config", ["pointing_ppo", "burn_ppo"])
def test_progress_shaping_reads_the_error_angle_the_env_reports(config):
    """The potential of the progress term is the error angle of the info, read from the observation
    (Pointing: the MRP's principal angle; Burn: thrust axis vs commanded direction)."""
    import gymnasium as gym

    from agents.training.sb3_engine import _make_vec

    cfg = {**load_run_config(config), "num_envs": 2}
    venv = _make_vec(cfg)
    venv.seed(7)
    venv.reset()
    for i, angle in enumerate(venv.prev):
        env = gym.make(cfg["env_id"], **cfg["env_kwargs"])
        info = env.reset(seed=7 + i)[1]
        assert angle == pytest.approx(np.radians(info["attitude_error_deg"]), abs=1e-5)


def test_progress_shaping_without_an_observed_error_is_refused_before_anything_is_written(tmp_path, monkeypatch):
    import agents.runs.run_config as rc

    monkeypatch.setattr(rc, "PROGRESS_ERRORS", ("no_such_entry",))
    with pytest.raises(ValueError, match=r"reward_shaping.progress_weight: must be 0 for SloshGym/Burn-v0"):
        train("burn_ppo", output_dir=tmp_path / "out", progress_bar=False)
    assert not (tmp_path / "out").exists()


def test_delta_v_shaping_sums_to_its_weight_times_the_delta_v_lost_over_the_episode():
    """The per-step terms telescope: over a whole episode the shaped rewards minus the env's are
    -delta_v_weight * delta_v_loss * delta_v_achieved of its last step (measured to 2e-7 relative:
    the shaped rewards are float32), whether the burn ends or the rate limit ends it early."""
    from agents.training.sb3_engine import _make_vec

    cfg = load_run_config("pitch_program_v1_ppo")
    only_delta_v = {**cfg["reward_shaping"], "precision_weight": 0.0, "progress_weight": 0.0, "delta_v_weight": 1e3}
    venv = _make_vec({**cfg, "num_envs": 2, "reward_shaping": only_delta_v})
    venv.seed(3)
    venv.reset()
    rng = np.random.default_rng(0)
    shaped, ended = np.zeros(2), [None, None]
    for _ in range(400):
        _, rewards, dones, infos = venv.step(rng.uniform(-0.3, 0.3, (2, 3)).astype(np.float32))
        shaped += np.where([e is None for e in ended], rewards, 0.0)
        for i in np.flatnonzero(dones):
            ended[i] = ended[i] or infos[i]
    for i, info in enumerate(ended):
        lost = info["delta_v_loss"] * info["delta_v_achieved"]
        assert lost > 1e-3  # random torques misalign the burn: the term is not trivially zero
        assert shaped[i] - info["episode"]["r"] == pytest.approx(-1e3 * lost, rel=1e-5)


def test_delta_v_shaping_needs_a_burn():
    with pytest.raises(ValueError, match=r"reward_shaping.delta_v_weight: must be 0 for SloshGym/Pointing-v1, whose "
                                         r"task fires no engine"):
        load_run_config({"env_id": "SloshGym/Pointing-v1", "reward_shaping": {"delta_v_weight": 1.0}})
