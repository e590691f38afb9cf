"""Evaluation, plots and the command-line front ends (agents.evaluation.evaluate, .plots, agents.cli)."""

import csv
import json
import math
import re

import pytest

from agents.cli import evaluate_parser, main_evaluate, main_rollout, rollout_parser, train_parser
from tests.helpers import assert_drawn


def test_evaluate_command_writes_metrics_and_plots(tmp_path, capsys):
    out = tmp_path / "eval"
    rc = main_evaluate(["baseline:mrp_pd", "random", "--episodes", "3", "--seed", "10", "--env-kwargs",
                        '{"task": "pointing_easy"}', "--output", str(out), "--plot-episodes", "1"])
    assert rc == 0
    for name in ("summary.csv", "summary.json", "summary.md", "mrp_pd_episodes.csv", "random_episodes.csv",
                 "comparison.png", "episode_mrp_pd_seed10.png", "episode_random_seed10.png"):
        assert (out / name).exists() and (out / name).stat().st_size > 0, name
    rows = list(csv.DictReader(open(out / "mrp_pd_episodes.csv")))
    assert [int(r["seed"]) for r in rows] == [10, 11, 12]
    for key in ("final_error_deg", "rms_error_deg", "settling_time_s", "success", "propellant_used_kg",
                "peak_slosh_deg", "peak_rate_deg_s"):
        assert key in rows[0]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["policies"]["mrp_pd"]["success_rate"] == 1.0
    assert summary["policies"]["random"]["success_rate"] == 0.0
    assert_drawn(out / "comparison.png")
    printed = capsys.readouterr().out
    assert "mrp_pd" in printed and "success" in printed


def _evaluate_into(out, *extra):
    return main_evaluate(["baseline:mrp_pd", "--episodes", "1", "--env-kwargs", '{"task": "pointing_easy"}',
                          "--no-plots", "--output", str(out), *extra])


def test_evaluate_refuses_an_output_it_cannot_write_before_any_episode(tmp_path, capsys, monkeypatch):
    import agents.evaluation.evaluate

    def never(*args, **kwargs):
        raise AssertionError("an episode ran")

    monkeypatch.setattr(agents.evaluation.evaluate, "run_episodes", never)
    (tmp_path / "a_file").write_text("mine")
    with pytest.raises(ValueError, match=r"--output: '.*a_file' is a file, not a folder \(in '.*a_file/ev'\)"):
        _evaluate_into(tmp_path / "a_file" / "ev")
    (tmp_path / "held" / "summary.json").mkdir(parents=True)
    with pytest.raises(ValueError, match=r"holds folder\(s\) \['summary.json'\] where evaluate writes files"):
        _evaluate_into(tmp_path / "held", "--overwrite")
    assert (tmp_path / "a_file").read_text() == "mine"


def test_evaluate_into_a_non_empty_folder_needs_overwrite_which_keeps_other_files(tmp_path):
    out = tmp_path / "ev"
    assert _evaluate_into(out) == 0
    first = (out / "summary.json").read_text()
    (out / "notes.txt").write_text("mine")
    with pytest.raises(ValueError, match=r"is not empty \(mrp_pd_episodes.csv, notes.txt, summary.csv.*--overwrite"):
        _evaluate_into(out)
    assert (out / "summary.json").read_text() == first
    (out / "random_episodes.csv").write_text("stale")  # an earlier evaluation's policy
    assert _evaluate_into(out, "--overwrite", "--seed", "20") == 0
    assert sorted(p.name for p in out.iterdir()) == ["mrp_pd_episodes.csv", "notes.txt", "summary.csv",
                                                     "summary.json", "summary.md"]
    assert json.loads((out / "summary.json").read_text())["seeds"] == [20, 20]
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    with pytest.raises(ValueError, match="nor a shipped model"):  # a bad policy with --overwrite loses nothing
        main_evaluate(["pointng_ppo", "--episodes", "1", "--output", str(out), "--overwrite"])
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_burn_metrics_include_delta_v(tmp_path):
    from agents.evaluation.evaluate import evaluate

    res = evaluate(["baseline:mrp_pd_thrusters@mrp_pd_burn"], episodes=2, seed=0,
                   env_id="SloshGym/Burn-v0", output_dir=tmp_path, plot_episodes=0, verbose=False)
    m = res["episodes"]["mrp_pd_thrusters"][0]
    assert m["delta_v_achieved"] > 5.0 and 0.0 <= m["delta_v_direction_error_deg"] < 30.0
    # the share lost is about theta^2 / 2 over the burn: between the final and the peak error's
    assert 0.0 < m["delta_v_loss"] < 1.0 - math.cos(math.radians(30.0))
    assert m["termination"] == "burn_complete"


def test_rollout_command_writes_the_episode_it_flew(tmp_path, capsys):
    import numpy as np

    assert main_rollout(["baseline:mrp_pd", "--env-kwargs", '{"task": "pointing_easy"}', "--output",
                         str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    final = float(re.search(r"final error ([0-9.]+) deg", printed).group(1))
    saved = np.load(tmp_path / "mrp_pd_seed10000.npz")
    assert saved["attitude_error_deg"].shape == saved["rate_deg_s"].shape and saved["attitude_error_deg"].size > 100
    assert saved["attitude_error_deg"][-1] == pytest.approx(final, abs=5e-4)  # the printed figure, rounded
    image = assert_drawn(tmp_path / "mrp_pd_seed10000.png")
    assert image.shape[0] > image.shape[1]  # five panels, one above the other


@pytest.mark.parametrize("parser", [train_parser, evaluate_parser, rollout_parser])
def test_help(parser, capsys):
    with pytest.raises(SystemExit) as e:
        parser().parse_args(["--help"])
    assert e.value.code == 0
    assert "example" in capsys.readouterr().out


def test_train_help_names_every_shipped_run_config(capsys):
    from slosh_gym.resources import shipped_configs

    with pytest.raises(SystemExit):
        train_parser().parse_args(["--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert all(name in text for name in shipped_configs("training"))


@pytest.mark.parametrize("parser", [evaluate_parser, rollout_parser])
def test_policy_help_lists_every_shipped_model_baseline_and_gain_set(parser, capsys):
    from agents.baselines.registry import BASELINES
    from slosh_gym.resources import shipped_configs, shipped_models

    with pytest.raises(SystemExit):
        parser().parse_args(["--help"])
    text = " ".join(capsys.readouterr().out.split())
    for name in (*shipped_models(), *BASELINES, *shipped_configs("baselines")):
        assert name in text, name


def test_an_unknown_model_name_lists_the_shipped_models(tmp_path):
    from slosh_gym.resources import shipped_models

    with pytest.raises(ValueError, match=r"pointng_ppo: no such model folder or file, nor a shipped model "
                                         rf"\(shipped: {', '.join(shipped_models())}\)"):
        main_evaluate(["pointng_ppo", "--episodes", "1", "--output", str(tmp_path / "ev")])
    assert not (tmp_path / "ev").exists()


def test_learning_curves_plot_every_run_from_its_evaluations_csv(tmp_path):
    from agents.evaluation.plots import plot_learning_curves

    header = "timesteps,wall_s,success_rate,mean_return,mean_final_error_deg\n"
    runs = {}
    for seed in (1, 2):
        path = tmp_path / f"evaluations_{seed}.csv"
        path.write_text(header + "".join(f"{n},{n / 1e4},{n / 2e5},{n / 1e3},{10.0 / (1 + n / 1e4)}\n"
                                         for n in (64, 100_000, 200_000)))
        runs[f"seed {seed}"] = list(csv.DictReader(open(path)))
    png = plot_learning_curves(runs, tmp_path / "curves" / "learning_curves.png")
    assert_drawn(png)
    with pytest.raises(ValueError, match=r"seed 3: evaluations.csv rows lack the column\(s\) \['mean_return'\]"):
        plot_learning_curves({"seed 3": [{"timesteps": "64", "success_rate": "0", "mean_final_error_deg": "1"}]},
                             tmp_path / "bad.png")


@pytest.mark.parametrize(("argv", "blocked", "message"), [
    (["export-onnx", "pointing_ppo", "-o", "x.onnx"], "onnx",
     r"onnx is not installed: this needs the 'onnx' extra \(pip install \"slosh-gym\[onnx\]\"\)"),
    (["sweep", "test_tiny_lr", "--output", "s"], "ray", r"Ray is not installed: .* need the 'ray' extra"),
])
def test_a_missing_extra_is_one_line_naming_it(argv, blocked, message, monkeypatch, tmp_path, capsys):
    import sys

    from agents.cli import main

    monkeypatch.chdir(tmp_path)
    monkeypatch.setitem(sys.modules, blocked, None)  # import raises ModuleNotFoundError, as without the extra
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert re.search(message, err), err
    assert list(tmp_path.iterdir()) == []
