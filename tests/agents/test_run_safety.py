"""No lost results: a bad config, checkpoint or folder changes nothing; resume appends; writes
are all or nothing (simulated interrupts and a real double Ctrl-C)."""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

pytest.importorskip("stable_baselines3")

from agents.policies.sb3 import load_model, load_stats  # noqa: E402
from agents.runs.run_config import (
    REPO,  # noqa: E402
    load_run_config,  # noqa: E402
)
from agents.runs.run_files import (  # noqa: E402
    _exchange,
    check_evaluation_folder,
    check_output_folder,
    read_csv,
    read_json,
    write_pair,
    write_set,
    write_text,
)
from agents.training.callbacks import save_model_set  # noqa: E402
from agents.training.train import train  # noqa: E402
from slosh_gym.resources import read_config  # noqa: E402

# the tiny config at a few seconds per run: 4 sub-envs, evaluation and checkpoint every 256 steps
TINY = {**read_config("test_tiny", "training", "run config", "run config"),
        "num_envs": 4, "total_timesteps": 512, "checkpoint_freq": 256}
TINY["ppo"] = {**TINY["ppo"], "n_steps": 32, "batch_size": 64, "n_epochs": 1}
TINY["eval"] = {"freq": 256, "episodes": 2, "seed": 900, "env_kwargs": None}


def snapshot(folder: Path) -> dict[str, str]:
    """Relative path -> content hash of every file under ``folder``."""
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def run_sets_load(folder: Path) -> None:
    """Every model under its normal name loads, with its statistics next to it."""
    for zip_path in folder.rglob("*.zip"):
        assert not zip_path.name.startswith("."), zip_path
        load_model(zip_path)
        if zip_path.parent.name == "checkpoints":
            steps = zip_path.stem.split("_")[1]
            load_stats(zip_path.with_name(f"ppo_vecnormalize_{steps}_steps.pkl"))
        else:
            load_stats(zip_path.with_name("vecnormalize.pkl"))


@pytest.fixture(scope="module")
def first_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return train(TINY, output_dir=tmp_path_factory.mktemp("run") / "out", progress_bar=False)


@pytest.fixture
def run(first_run: Path, tmp_path: Path) -> Path:
    """A private copy of the finished run."""
    out = tmp_path / "out"
    shutil.copytree(first_run, out)
    return out


# --------------------------------------------------------------------------------------------
# item 1: nothing is written before the config, the checkpoint and the folder are checked


def test_a_bad_config_into_an_existing_run_changes_nothing(run: Path) -> None:
    before = snapshot(run)
    bad = {**TINY, "env_kwargs": {**TINY["env_kwargs"], "max_torq": 20.0}}
    with pytest.raises(ValueError, match=r"env_kwargs: task: unknown field\(s\) 'max_torq'"):
        train(bad, output_dir=run, overwrite=True, progress_bar=False)
    assert snapshot(run) == before


def test_a_truncated_resume_checkpoint_changes_nothing(run: Path) -> None:
    ckpt = sorted((run / "checkpoints").glob("ppo_*_steps.zip"))[0]
    cut = run / "checkpoints" / "ppo_99_steps.zip"
    cut.write_bytes(ckpt.read_bytes()[:300])
    shutil.copy(ckpt.with_name(ckpt.name.replace("ppo_", "ppo_vecnormalize_").replace(".zip", ".pkl")),
                run / "checkpoints" / "ppo_vecnormalize_99_steps.pkl")
    before = snapshot(run)
    with pytest.raises(ValueError, match=r"ppo_99_steps.zip: not a loadable stable-baselines3 model"):
        train(TINY, output_dir=run, resume=cut, progress_bar=False)
    assert snapshot(run) == before


@pytest.mark.parametrize("where", ["in its run", "copied out of its run"])
def test_a_resume_checkpoint_without_its_statistics_changes_nothing(run: Path, tmp_path: Path, where: str) -> None:
    ckpt = sorted((run / "checkpoints").glob("ppo_*_steps.zip"))[0]
    ckpt.with_name(ckpt.name.replace("ppo_", "ppo_vecnormalize_").replace(".zip", ".pkl")).unlink()
    if where != "in its run":  # no run config beside it to say the observations were normalised
        (tmp_path / "elsewhere").mkdir()
        ckpt = Path(shutil.copy(ckpt, tmp_path / "elsewhere" / ckpt.name))
    before = snapshot(run)
    with pytest.raises(ValueError, match=r"(normalize\.obs: true).*(fresh statistics|unnormalised)"):
        train(TINY, output_dir=run, resume=ckpt, progress_bar=False)
    assert snapshot(run) == before


@pytest.mark.parametrize("record", ["run_info.json", "best/eval.json"])
def test_a_cut_off_run_record_on_resume_is_named_and_changes_nothing(run: Path, record: str) -> None:
    text = (run / record).read_text()
    (run / record).write_text(text[: len(text) // 2])
    ckpt = sorted((run / "checkpoints").glob("ppo_*_steps.zip"))[-1]
    before = snapshot(run)
    with pytest.raises(ValueError, match=rf"{record}: not a readable JSON record of the run .*--overwrite"):
        train(TINY, output_dir=run, resume=ckpt, progress_bar=False)
    assert snapshot(run) == before


def test_a_resume_with_another_network_changes_nothing(run: Path) -> None:
    ckpt = sorted((run / "checkpoints").glob("ppo_*_steps.zip"))[0]
    before = snapshot(run)
    wider = {**TINY, "ppo": {**TINY["ppo"], "net_arch": [8, 8]}}
    with pytest.raises(ValueError, match=r"ppo\.net_arch: the run config says \[8, 8\], the checkpoint's network"):
        train(wider, output_dir=run, resume=ckpt, progress_bar=False)
    assert snapshot(run) == before


def test_a_non_empty_output_folder_needs_resume_or_overwrite(run: Path) -> None:
    before = snapshot(run)
    with pytest.raises(ValueError, match=r"output_dir: .* is not empty .*pass --resume CHECKPOINT .* --overwrite"):
        train(TINY, output_dir=run, progress_bar=False)
    with pytest.raises(ValueError, match="--resume and --overwrite: choose one"):
        train(TINY, output_dir=run, resume=run / "final", overwrite=True, progress_bar=False)
    assert snapshot(run) == before


def test_overwrite_replaces_the_run_and_keeps_other_files(run: Path) -> None:
    (run / "notes.txt").write_text("mine")
    (run / "checkpoints" / "ppo_999999_steps.zip").write_bytes(b"stale")
    train(TINY, output_dir=run, overwrite=True, progress_bar=False)
    assert (run / "notes.txt").read_text() == "mine"
    assert sorted(p.name for p in (run / "checkpoints").glob("*.zip")) == ["ppo_256_steps.zip", "ppo_512_steps.zip"]
    assert "earlier_parts" not in json.loads((run / "run_info.json").read_text())
    run_sets_load(run)


def test_resume_appends_the_records_and_keeps_the_best_model_of_both_parts(run: Path) -> None:
    rows_before = read_csv(run / "evaluations.csv")
    info_before = json.loads((run / "run_info.json").read_text())
    ckpt = run / "checkpoints" / "ppo_256_steps.zip"
    train({**TINY, "total_timesteps": 1024}, output_dir=run, resume=ckpt, progress_bar=False)
    rows = read_csv(run / "evaluations.csv")
    assert rows[:len(rows_before)] == rows_before and len(rows) > len(rows_before)
    keys = [(float(r["success_rate"]), float(r["mean_return"])) for r in rows]
    best = json.loads((run / "best" / "eval.json").read_text())
    assert (best["success_rate"], best["mean_return"]) == max(keys)
    assert best["timesteps"] == int(rows[keys.index(max(keys))]["timesteps"])
    info = json.loads((run / "run_info.json").read_text())
    assert info["resumed_from"] == str(ckpt) and info["timesteps"] >= 1024
    assert info["earlier_parts"][0]["started"] == info_before["started"]
    assert info["earlier_parts"][0]["config"]["total_timesteps"] == 512
    run_sets_load(run)


# --------------------------------------------------------------------------------------------
# item 3: all-or-nothing writes


class Interrupt(KeyboardInterrupt):
    pass


def _half_then_interrupt(path: Path) -> None:
    path.write_bytes(b"half a file")
    raise Interrupt


def test_write_set_interrupted_at_any_file_keeps_the_old_set(tmp_path: Path) -> None:
    folder = tmp_path / "best"
    write_set(folder, lambda d: [(d / n).write_text(f"old {n}") for n in ("model.zip", "vecnormalize.pkl")])
    for failing in ("model.zip", "vecnormalize.pkl"):
        def write(d: Path, failing: str = failing) -> None:
            for n in ("model.zip", "vecnormalize.pkl"):
                if n == failing:
                    _half_then_interrupt(d / n)
                (d / n).write_text("new")
        with pytest.raises(Interrupt):
            write_set(folder, write)
        assert {p.name: p.read_text() for p in folder.iterdir()} == {"model.zip": "old model.zip",
                                                                    "vecnormalize.pkl": "old vecnormalize.pkl"}
        assert sorted(p.name for p in tmp_path.iterdir()) == ["best"]
    write_set(folder, lambda d: [(d / n).write_text("new") for n in ("model.zip", "vecnormalize.pkl")])
    assert {p.read_text() for p in folder.iterdir()} == {"new"}


def test_a_real_ctrl_c_while_a_set_is_written_is_held_until_the_new_set_is_in_place(tmp_path: Path) -> None:
    """A KeyboardInterrupt raised inside torch's zip writer aborts the process: the signal waits."""
    folder, model, stats = tmp_path / "final", tmp_path / "ppo_8_steps.zip", tmp_path / "ppo_vecnormalize_8_steps.pkl"

    def ctrl_c() -> None:
        os.kill(os.getpid(), signal.SIGINT)

    def fill(d: Path) -> None:
        (d / "model.zip").write_text("new")
        ctrl_c()
        (d / "vecnormalize.pkl").write_text("new")

    with pytest.raises(KeyboardInterrupt):
        write_set(folder, fill)
    assert {p.name: p.read_text() for p in folder.iterdir()} == {"model.zip": "new", "vecnormalize.pkl": "new"}
    with pytest.raises(KeyboardInterrupt):
        write_pair(model, stats, lambda p: (p.write_text("new"), ctrl_c()), lambda p: p.write_text("stats"))
    assert model.read_text() == "new" and stats.read_text() == "stats"


def test_write_pair_and_write_text_interrupted_leave_no_file_under_its_name(tmp_path: Path) -> None:
    model, stats = tmp_path / "ppo_8_steps.zip", tmp_path / "ppo_vecnormalize_8_steps.pkl"
    with pytest.raises(Interrupt):
        write_pair(model, stats, lambda p: p.write_text("model"), _half_then_interrupt)
    with pytest.raises(Interrupt):
        write_pair(model, stats, _half_then_interrupt, lambda p: p.write_text("stats"))
    assert list(tmp_path.iterdir()) == []
    write_text(tmp_path / "evaluations.csv", "old")
    original = Path.write_text

    def interrupted(self: Path, text: str, *args: Any, **kwargs: Any) -> int:
        original(self, text[:2])
        raise Interrupt

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(Path, "write_text", interrupted)
        with pytest.raises(Interrupt):
            write_text(tmp_path / "evaluations.csv", "new rows")
    assert [p.name for p in tmp_path.iterdir()] == ["evaluations.csv"]
    assert (tmp_path / "evaluations.csv").read_text() == "old"


def test_an_interrupt_while_saving_final_keeps_the_earlier_final_set(run: Path, monkeypatch: pytest.MonkeyPatch
                                                                     ) -> None:
    from stable_baselines3 import PPO

    before = snapshot(run / "final")
    model = load_model(run / "final" / "model.zip")
    stats = load_stats(run / "final" / "vecnormalize.pkl")
    saved = PPO.save

    def save_then_interrupt(self: Any, path: Any, *args: Any, **kwargs: Any) -> None:
        saved(self, path, *args, **kwargs)
        Path(path).write_bytes(Path(path).read_bytes()[:100])  # cut off, as a kill mid-write would
        raise Interrupt

    monkeypatch.setattr(PPO, "save", save_then_interrupt)
    with pytest.raises(Interrupt):
        save_model_set(run / "final", model, stats)
    assert snapshot(run / "final") == before
    run_sets_load(run)


@pytest.mark.parametrize("gap_s", [0.02, 0.15])
def test_two_quick_ctrl_c_leave_only_loadable_sets(tmp_path: Path, gap_s: float) -> None:
    """A real run, interrupted twice in quick succession while it saves: every set under its
    normal name loads (the issue's reproducer failed 3 of 12 times)."""
    cfg = {**TINY, "total_timesteps": 10 ** 7, "checkpoint_freq": 64}
    cfg_path = tmp_path / "run.yaml"
    cfg_path.write_text(yaml.safe_dump(cfg))
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "agents.cli", "train", str(cfg_path), "--output", str(out),
                             "--no-progress"], cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"})
    deadline = time.time() + 120
    while not list((out / "checkpoints").glob("ppo_*_steps.zip")) and time.time() < deadline:
        time.sleep(0.2)
    assert proc.poll() is None, proc.stdout.read().decode() if proc.stdout else ""
    proc.send_signal(signal.SIGINT)
    time.sleep(gap_s)
    proc.send_signal(signal.SIGINT)
    output = proc.communicate(timeout=120)[0].decode()
    # 0: both handled by the saving run; 130: the second stopped the saving; -SIGINT: it came after train returned
    assert proc.returncode in (0, 130, -signal.SIGINT), output
    run_sets_load(out)
    assert not [p for p in out.rglob(".*") if ".tmp-" in p.name]


# --------------------------------------------------------------------------------------------
# item 4: every run-config value is checked


@pytest.mark.parametrize("change,message", [
    ({"ppo": {"learning_rat": 1e-3}}, r"ppo: unknown field\(s\) 'learning_rat' \(did you mean 'learning_rate'\?\)"),
    ({"action_repeat": 0}, "action_repeat: must be >= 1"),
    ({"eval": {"freq": -5}}, "eval.freq: must be >= 0"),
    ({"checkpoint_freq": 2}, r"checkpoint_freq: must be 0 \(off\) or >= num_envs \(4\)"),
    ({"ppo": {"activation": "sigmoid"}}, r"ppo.activation: must be one of \['tanh', 'relu'\]"),
    ({"num_envs": 0}, "num_envs: must be >= 1"),
    ({"ppo": {"learning_rate": "3e-4"}}, "ppo.learning_rate: must be a number"),
    ({"ppo": {"gamma": 1.5}}, r"ppo.gamma: must lie in \(0.0, 1.0\]"),
    ({"ppo": {"net_arch": [64, 0]}}, r"ppo.net_arch\[1\]: must be >= 1"),
    ({"ppo": {"batch_size": 1000}}, "ppo.batch_size: must be <= num_envs"),
    ({"normalize": {"obs": "yes"}}, "normalize.obs: must be true or false"),
    ({"eval": {"env_kwargs": {"task": "nope"}}}, "eval.env_kwargs: task: unknown task 'nope'"),
    ({"env_id": "SloshGym/Pointng-v0"}, r"env_id: must be one of .* \(did you mean 'SloshGym/Pointing-v0'\?\)"),
    ({"total_timesteps": 1.5}, "total_timesteps: must be a whole number"),
    ({"ppo": 3}, "ppo: must be a mapping"),
    ({"seed": True}, "seed: must be a whole number"),
])
def test_run_config_values_are_checked(change: dict[str, Any], message: str) -> None:
    cfg = {**TINY, **{k: ({**TINY[k], **v} if isinstance(v, dict) and isinstance(TINY.get(k), dict) else v)
                      for k, v in change.items()}}
    with pytest.raises(ValueError, match=message):
        load_run_config(cfg)


def test_run_config_accepts_yaml_1_2_numbers_and_numpy_scalars(tmp_path: Path) -> None:
    path = tmp_path / "run.yaml"
    path.write_text(yaml.safe_dump(TINY).replace("total_timesteps: 512", "total_timesteps: 1e6"))
    cfg = load_run_config(path, num_envs=np.int64(8), seed=np.int32(3))
    assert cfg["total_timesteps"] == 1_000_000 and type(cfg["total_timesteps"]) is int
    assert (cfg["num_envs"], cfg["seed"]) == (8, 3) and type(cfg["num_envs"]) is int
    path.write_text(path.read_text() + "seed: 4\n")
    with pytest.raises(ValueError, match=r"run.yaml: not valid YAML: .*duplicate key 'seed'"):
        load_run_config(path)


def test_checkpoint_freq_zero_writes_only_the_final_checkpoint(tmp_path: Path) -> None:
    out = train({**TINY, "checkpoint_freq": 0, "eval": {**TINY["eval"], "freq": 0}}, output_dir=tmp_path / "o",
                progress_bar=False)
    assert sorted(p.name for p in (out / "checkpoints").iterdir()) == ["ppo_512_steps.zip",
                                                                     "ppo_vecnormalize_512_steps.pkl"]
    assert not (out / "evaluations.csv").exists()


def _folder_with(tmp_path: Path, n: int) -> Path:
    out = tmp_path / f"with_{n}"
    out.mkdir()
    for k in range(n):
        (out / f"f{k}.txt").write_text("x")
    return out


@pytest.mark.parametrize("check", [lambda out: check_output_folder(out, False, False),
                                   lambda out: check_evaluation_folder(out, False)])
def test_a_non_empty_folder_is_named_with_its_first_six_entries(tmp_path: Path, check) -> None:
    with pytest.raises(ValueError, match=r"is not empty \(f0.txt, f1.txt, f2.txt, f3.txt, f4.txt, f5.txt\);"):
        check(_folder_with(tmp_path, 6))
    with pytest.raises(ValueError, match=r"is not empty \(f0.txt, f1.txt, f2.txt, f3.txt, f4.txt, f5.txt, \.\.\.\);"):
        check(_folder_with(tmp_path, 7))


def test_an_evaluation_folder_is_checked_before_anything_runs(tmp_path: Path) -> None:
    assert check_evaluation_folder(tmp_path / "new", False) == []  # made later
    (tmp_path / "file").write_text("x")
    with pytest.raises(ValueError, match=r"--output: '[^']*file' is a file, not a folder$"):
        check_evaluation_folder(tmp_path / "file", False)
    with pytest.raises(ValueError, match=r"'[^']*file' is a file, not a folder \(in '[^']*file/sub'\)"):
        check_evaluation_folder(tmp_path / "file" / "sub", False)
    earlier = tmp_path / "earlier"
    earlier.mkdir()
    (earlier / "summary.json").write_text("{}")
    (earlier / "notes.txt").write_text("mine")
    assert check_evaluation_folder(earlier, True) == [earlier / "summary.json"]  # only evaluate's own files


def test_a_record_that_is_not_an_object_names_what_is_missing(tmp_path: Path) -> None:
    record = tmp_path / "record.json"
    record.write_text('["seeds"]')
    with pytest.raises(ValueError, match=r"expected a JSON object with \['seeds'\]; missing \['seeds'\]"):
        read_json(record, ("seeds",))


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="renameat2 is Linux's")
def test_on_linux_two_folders_are_swapped_in_one_step(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """write_set's atomic replacement: renameat2 RENAME_EXCHANGE swaps the old and the new folder,
    also given relative to the working folder (an --output like 'runs/x')."""
    monkeypatch.chdir(tmp_path)
    old, new = Path("old"), Path("new")
    old.mkdir()
    new.mkdir()
    (old / "a").write_text("old")
    (new / "b").write_text("new")
    assert _exchange(old, new)
    assert sorted(p.name for p in old.iterdir()) == ["b"] and sorted(p.name for p in new.iterdir()) == ["a"]
