"""RLlib training and Ray Tune sweeps against a real Ray cluster on this machine.

The module starts a head node of its own (``ray start --head --block`` on 127.0.0.1, a free
port, dashboard off, 2 CPUs), runs a 2-iteration RLlib training and a 2-trial sweep against it
through the command line with ``--address``, kills one trial's worker process mid-run, and stops
the cluster whatever happens. The cluster is private to the module and needs nothing from HOME:

- token authentication stays on (Ray's default since 2.61): the module writes a fresh token into
  a private folder and points every Ray process and client at it (``RAY_AUTH_MODE=token``,
  ``RAY_AUTH_TOKEN_PATH``), so a machine that has never run Ray (no ``~/.ray/auth_token``) works;
- Ray's temp dir is that folder too (``RAY_TMPDIR``), so ``--address auto`` finds this head's
  address file and no other cluster's;
- stopping kills only the processes of this head (its process tree, and any process whose
  command line names the private folder), never ``ray stop --force``, which stops every Ray
  process on the machine.

``.ci/ray_tests.sh`` also runs the module in network, PID and mount namespaces of its own. Needs
the ``ray`` extra (that script makes the environment); skipped without it.
"""

from __future__ import annotations

import json
import os
import re
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

pytest.importorskip("ray", reason="needs the 'ray' extra (run .ci/ray_tests.sh)")

from agents.evaluation.evaluate import evaluate  # noqa: E402
from slosh_gym.resources import read_config  # noqa: E402

BIN = Path(sys.executable).parent
RAY_ROOT: list[Path] = []  # the private Ray temp dir of the running cluster fixture
EPISODE_STEPS = 32


def run(*args: str, timeout: float = 300, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([str(BIN / args[0]), *args[1:]], capture_output=True, text=True, timeout=timeout, env=env)


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on now."""
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def wait_for_port(port: int, head: subprocess.Popen, timeout: float) -> None:
    deadline = time.time() + timeout
    while time.time() < deadline:
        assert head.poll() is None, f"ray start exited with {head.returncode}"
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=1.0):
                return
        except OSError:
            time.sleep(0.2)
    raise AssertionError(f"the head node's GCS never answered on port {port}")


def stop_cluster(head: subprocess.Popen, root: Path) -> None:
    """Kill the head's process tree and every process whose command line names ``root``."""
    import psutil

    try:
        procs = [psutil.Process(head.pid), *psutil.Process(head.pid).children(recursive=True)]
    except psutil.NoSuchProcess:
        procs = []
    for p in psutil.process_iter(["cmdline"]):
        if p.pid != os.getpid() and str(root) in " ".join(p.info["cmdline"] or ()):
            procs.append(p)
    for p in procs:
        try:
            p.terminate()
        except psutil.NoSuchProcess:
            pass
    _, alive = psutil.wait_procs(procs, timeout=15)
    for p in alive:
        try:
            p.kill()
        except psutil.NoSuchProcess:
            pass
    psutil.wait_procs(alive, timeout=15)


@pytest.fixture(scope="module")
def cluster() -> Iterator[str]:
    """A private Ray head node on 127.0.0.1 for this module (see the module docstring)."""
    root = Path(tempfile.mkdtemp(prefix="sg-ray-", dir="/tmp"))  # short: Ray's socket paths live here
    token = root / "auth_token"
    token.write_text(secrets.token_hex(32))
    token.chmod(0o600)
    port = free_port()
    with pytest.MonkeyPatch.context() as mp:  # seen by this process and every command it starts
        mp.setenv("RAY_AUTH_MODE", "token")
        mp.setenv("RAY_AUTH_TOKEN_PATH", str(token))
        mp.setenv("RAY_TMPDIR", str(root))
        mp.delenv("RAY_ADDRESS", raising=False)
        head = subprocess.Popen([str(BIN / "ray"), "start", "--head", "--block", f"--port={port}",
                                 "--node-ip-address=127.0.0.1", "--include-dashboard=false", "--num-cpus=2",
                                 "--disable-usage-stats"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                start_new_session=True)
        RAY_ROOT[:] = [root]
        try:
            wait_for_port(port, head, timeout=120)
            deadline = time.time() + 60  # `--address auto` reads the address file ray start writes
            while not (root / "ray" / "ray_current_cluster").exists() and time.time() < deadline:
                time.sleep(0.2)
            yield f"127.0.0.1:{port}"
        finally:
            stop_cluster(head, root)
            shutil.rmtree(root, ignore_errors=True)


def write_yaml(path: Path, data: dict) -> Path:
    path.write_text(yaml.safe_dump(data))
    return path


def tensorboard_scalars(folder: Path, tag: str) -> list[float]:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(next(folder.rglob("events.out.tfevents.*")).parent))
    acc.Reload()
    return [e.value for e in acc.Scalars(tag)]


def test_rllib_training_joins_the_cluster_and_logs_true_episode_lengths(cluster: str, tmp_path: Path) -> None:
    cfg = read_config("test_tiny_rllib", "training", "run config", "run config")
    cfg.update(env_kwargs={**cfg["env_kwargs"], "max_episode_steps": EPISODE_STEPS}, num_envs=8,
               total_timesteps=2 * 8 * EPISODE_STEPS, output_dir=str(tmp_path / "run"), checkpoint_freq=256,
               eval={"freq": 256, "episodes": 4, "seed": 900, "env_kwargs": None})
    cfg["ppo"].update(n_steps=EPISODE_STEPS, batch_size=64, n_epochs=1)
    done = run("slosh-gym", "train", str(write_yaml(tmp_path / "rllib.yaml", cfg)), "--address", cluster)
    assert done.returncode == 0, done.stderr[-3000:]
    out = tmp_path / "run"
    info = json.loads((out / "run_info.json").read_text())
    assert info["ray"]["requested"] == cluster and info["versions"]["ray"]
    assert info["ray"]["address"] == cluster  # the head's GCS, not a local instance of its own
    assert info["timesteps"] == 512
    assert info["git"]["revision"] and not info["interrupted"]
    assert sorted(p.name for p in (out / "checkpoints").iterdir()) == ["rllib_256_steps", "rllib_512_steps"]
    # every sampled episode is a whole time-limited episode: min = max = the time limit, both iterations
    assert tensorboard_scalars(out / "tb", "rollout/ep_len_min") == [EPISODE_STEPS] * 2
    assert tensorboard_scalars(out / "tb", "rollout/ep_len_max") == [EPISODE_STEPS] * 2
    assert [row.split(",")[0] for row in (out / "evaluations.csv").read_text().splitlines()] == [
        "timesteps", "256", "512"]  # the final evaluation is the one at 512
    resumed = run("slosh-gym", "train", str(tmp_path / "rllib.yaml"), "--address", cluster, "--timesteps", "768",
                  "--resume", str(out / "checkpoints" / "rllib_512_steps"))
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    assert json.loads((out / "run_info.json").read_text())["timesteps"] == 768
    assert [row.split(",")[0] for row in (out / "evaluations.csv").read_text().splitlines()] == [
        "timesteps", "256", "512", "768"]  # the resumed run adds to its rows
    assert tensorboard_scalars(out / "tb", "rollout/ep_len_max")[-1] == EPISODE_STEPS
    report = evaluate([str(out / "best")], episodes=3, seed=50, output_dir=None, plots=False, verbose=False)
    summary = report["summaries"]["best"]
    assert summary["episodes"] == 3 and 0.0 <= summary["success_rate"] <= 1.0
    assert [m["length"] for m in report["episodes"]["best"]] == [EPISODE_STEPS] * 3  # the model's env


def test_sweep_on_the_cluster_retries_a_killed_trial_and_resumes_without_rerunning(cluster: str,
                                                                                   tmp_path: Path) -> None:
    sweep = read_config("test_tiny_lr", "sweeps", "sweep", "sweep")
    sweep.update(parameters={"ppo.learning_rate": [1e-3]}, seeds=2, max_failures=2,
                 overrides={**sweep["overrides"], "total_timesteps": 20_000}, evaluation={"episodes": 4})
    path = write_yaml(tmp_path / "sweep.yaml", sweep)
    out = tmp_path / "sweep"
    proc = subprocess.Popen([str(BIN / "slosh-gym"), "sweep", str(path), "--output", str(out), "--address", "auto"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        deadline, started = time.time() + 240, []  # the trial's node-local run folder, in Ray's temp dir
        while not started and time.time() < deadline:
            started = list(RAY_ROOT[0].rglob("c000_seed0/run/worker.json"))
            time.sleep(0.2)
        assert started, "the trial never started"
        time.sleep(3.0)  # inside its training
        assert not (started[0].parent / "result.json").exists(), "the trial finished before it could be killed"
        first_pid = json.loads(started[0].read_text())["pid"]
        os.kill(first_pid, signal.SIGKILL)
        log, _ = proc.communicate(timeout=480)
    finally:
        proc.kill()
    assert proc.returncode == 0, log[-4000:]
    victim = out / "trials" / "c000_seed0"  # the run folder in the storage (here: the output folder)
    assert victim.resolve().is_relative_to(out / "tune")
    assert json.loads((victim / "worker.json").read_text())["pid"] != first_pid  # retried in a new process
    rows = (out / "results.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 and rows[1].startswith("c000,0,") and rows[2].startswith("c000,1,")
    assert rows[1].endswith(str(victim.resolve()))  # the run column: where the storage keeps it
    summary = json.loads((out / "summary.json").read_text())
    assert summary["c000"]["seeds"] == [0, 1] and len(summary["c000"]["metrics"]["success_rate"]["values"]) == 2
    assert (out / "sweep.png").stat().st_size > 0 and "c000: learning_rate=0.001 | 2 |" in (
        out / "summary.md").read_text()
    finished = {p: p.stat().st_mtime_ns for p in (out / "trials").glob("*/*.json")}  # result, worker, run_info
    resumed = run("slosh-gym", "sweep", str(path), "--output", str(out), "--address", cluster, "--resume")
    assert resumed.returncode == 0, resumed.stdout[-3000:] + resumed.stderr[-3000:]
    assert {p: p.stat().st_mtime_ns for p in (out / "trials").glob("*/*.json")} == finished and len(finished) == 6
    assert len((out / "results.csv").read_text().splitlines()) == 1 + 2


def test_sweep_trains_rllib_trials_on_the_cluster(cluster: str, tmp_path: Path) -> None:
    sweep = {"base": "test_tiny_rllib", "parameters": {"ppo.learning_rate": [1e-3]}, "seeds": 1,
             "evaluation": {"episodes": 2}, "overrides": {
                 "total_timesteps": 2 * 8 * EPISODE_STEPS, "num_envs": 8, "eval": {"freq": 0},
                 "env_kwargs": {"task": "pointing_easy", "max_episode_steps": EPISODE_STEPS},
                 "ppo": {"n_steps": EPISODE_STEPS, "batch_size": 64, "n_epochs": 1}}}
    out = tmp_path / "sweep"
    done = run("slosh-gym", "sweep", str(write_yaml(tmp_path / "sweep.yaml", sweep)), "--output", str(out),
               "--address", cluster)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    trial = out / "trials" / "c000_seed0"
    info = json.loads((trial / "run_info.json").read_text())
    assert info["ray"]["address"] == cluster and info["timesteps"] == 512  # RLlib in the trial: the cluster
    assert (trial / "best" / "rl_module").is_dir()
    assert json.loads((trial / "result.json").read_text())["metrics"]["episodes"] == 2


def test_the_benchmark_trains_its_arms_by_sweep_on_the_cluster_and_resumes_without_retraining(
        cluster: str, tmp_path: Path) -> None:
    """Through the command, in its own process (a driver connected from this test process would
    outlive the cluster the fixture stops)."""
    sweep = {"base": "test_tiny", "parameters": {"algorithm": ["ppo", "sac"]}, "seeds": 1,
             "evaluation": {"episodes": 2}, "overrides": {
                 "total_timesteps": 1_024, "num_envs": 8, "eval": {"freq": 0}, "ppo": {"n_steps": 32, "batch_size": 64},
                 "sac": {"learning_starts": 256, "buffer_size": 4_096, "batch_size": 64, "net_arch": [32, 32]}}}
    bench = {"name": "ray", "tasks": {"easy": {"sweep": str(write_yaml(tmp_path / "sweep.yaml", sweep)),
                                               "reference": "baseline:mrp_pd"}},
             "evaluation": {"episodes": 4, "seed": 60_000}, "bootstrap_reps": 100}
    path, out = write_yaml(tmp_path / "bench.yaml", bench), tmp_path / "bench"
    done = run("slosh-gym", "benchmark", str(path), "--output", str(out), "--address", cluster, timeout=900)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    saved = json.loads((out / "benchmark.json").read_text())
    assert sorted(saved["scores"]) == ["algorithm=ppo", "algorithm=sac"]
    assert all(np.isfinite(v).all() and np.shape(v) == (1, 1) for v in saved["scores"].values())
    assert "| algorithm=sac | 1 (pilot) |" in (out / "benchmark.md").read_text()
    trained = {p: p.stat().st_mtime_ns for p in (out / "tasks" / "easy" / "trials").glob("*/final/model.zip")}
    assert len(trained) == 2
    again = run("slosh-gym", "benchmark", str(path), "--output", str(out), "--address", cluster, timeout=900)  # resumes
    assert again.returncode == 0, again.stdout[-3000:] + again.stderr[-3000:]
    assert {p: p.stat().st_mtime_ns for p in (out / "tasks" / "easy" / "trials").glob("*/final/model.zip")} == trained
    assert json.loads((out / "benchmark.json").read_text())["scores"] == saved["scores"]


def test_sweep_refuses_an_address_nothing_answers_before_starting(tmp_path: Path) -> None:
    from agents.training.sweep import run_sweep

    with pytest.raises(ValueError, match=r"--address 127\.0\.0\.1:1: no Ray cluster reachable"):
        run_sweep("test_tiny_lr", address="127.0.0.1:1", output_dir=tmp_path / "s")
    assert not (tmp_path / "s").exists()


def test_no_address_starts_a_local_instance_beside_a_running_cluster(cluster: str) -> None:
    code = ("from agents.runs.ray_cluster import connect\n"
            "print(connect(None, num_cpus=1).get_runtime_context().gcs_address)\n")
    for env in ({}, {"RAY_ADDRESS": cluster}):  # neither the address file nor RAY_ADDRESS is joined
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=180,
                              env={**os.environ, **env})
        assert done.returncode == 0, done.stderr[-3000:]
        address = done.stdout.strip().splitlines()[-1]
        assert address and address != cluster, address


# --------------------------------------------------------------------------------------------
# three nodes, each with a disk of its own: a head (no CPUs: trials run on the workers) and two
# workers, each in a mount namespace whose /tmp is a tmpfs of its own (needs root)

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def three_nodes() -> Iterator[dict[str, Any]]:
    """Two worker nodes joining a head of their own; yields {"address", "workers": [Popen, ...]}."""
    if os.geteuid() != 0 or shutil.which("unshare") is None:
        pytest.skip("needs root and unshare for the workers' private /tmp (.ci/ray_tests.sh runs it)")
    root = Path(tempfile.mkdtemp(prefix="sg-ray3-", dir="/tmp"))
    token = secrets.token_hex(32)
    port = free_port()
    base = {**os.environ, "RAY_AUTH_MODE": "token", "RAY_AUTH_TOKEN": token}
    base.pop("RAY_AUTH_TOKEN_PATH", None)
    base.pop("RAY_ADDRESS", None)
    head = subprocess.Popen([str(BIN / "ray"), "start", "--head", "--block", f"--port={port}",
                             "--node-ip-address=127.0.0.1", "--include-dashboard=false", "--num-cpus=0",
                             "--disable-usage-stats"], env={**base, "RAY_TMPDIR": str(root)},
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    workers: list[subprocess.Popen] = []
    try:
        wait_for_port(port, head, timeout=120)
        for k in range(2):
            script = (f"mount -t tmpfs -o size=2g tmpfs /tmp && mkdir -p /tmp/node{k} && "
                      f"RAY_TMPDIR=/tmp/node{k} exec {BIN / 'ray'} start --address=127.0.0.1:{port} "
                      "--node-ip-address=127.0.0.1 --num-cpus=1 --block --disable-usage-stats")
            workers.append(subprocess.Popen(["unshare", "--mount", "sh", "-c", script], env=base,
                                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                            start_new_session=True))
        env = {**base, "RAY_TMPDIR": str(root)}  # for this cluster's clients only (the module's own has its token)
        wait_for_nodes(f"127.0.0.1:{port}", 3, env)
        yield {"address": f"127.0.0.1:{port}", "workers": workers, "env": env}
    finally:
        for proc in (*workers, head):
            stop_cluster(proc, root)
        shutil.rmtree(root, ignore_errors=True)


def wait_for_nodes(address: str, count: int, env: dict[str, str], timeout: float = 120) -> None:
    code = ("import ray, time, sys\n"
            f"ray.init(address={address!r}, log_to_driver=False)\n"
            f"deadline = time.time() + {timeout}\n"
            f"while sum(n['Alive'] for n in ray.nodes()) < {count} and time.time() < deadline:\n"
            "    time.sleep(0.5)\n"
            f"sys.exit(sum(n['Alive'] for n in ray.nodes()) < {count})\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=timeout + 60, env=env)
    assert done.returncode == 0, f"the worker nodes never joined: {done.stderr[-2000:]}"


def three_node_sweep(tmp_path: Path) -> Path:
    sweep = read_config("test_tiny_lr", "sweeps", "sweep", "sweep")
    sweep.update(parameters={"ppo.learning_rate": [1e-3, 3e-4]}, seeds=2, max_failures=3,
                 overrides={**sweep["overrides"], "total_timesteps": 16_000}, evaluation={"episodes": 4})
    return write_yaml(tmp_path / "sweep.yaml", sweep)


def test_a_sweep_with_storage_private_to_each_node_is_refused_before_any_trial(three_nodes: dict[str, Any],
                                                                               tmp_path: Path) -> None:
    out = tmp_path / "sweep"  # on the driver's disk only: the workers cannot write there
    done = run("slosh-gym", "sweep", str(three_node_sweep(tmp_path)), "--output", str(out),
               "--address", three_nodes["address"], timeout=300, env=three_nodes["env"])
    assert done.returncode == 2, done.stdout[-2000:] + done.stderr[-3000:]
    last = done.stderr.strip().splitlines()[-1]  # one line, no traceback
    assert last.startswith("slosh-gym sweep: error: --storage ") and "not storage the whole cluster shares" in last
    named = re.findall(r"\S+ \(([0-9a-f]{8})\)", last.split("wrote their probe")[0])
    assert len(set(named)) == 2 and "Traceback" not in done.stderr  # both workers, by host (node id)
    assert not out.exists()  # refused before anything was written


def test_a_sweep_on_three_nodes_with_shared_storage_survives_losing_a_worker(three_nodes: dict[str, Any],
                                                                             tmp_path: Path) -> None:
    storage = REPO / ".ray-test-storage" / tmp_path.name  # on the disk every node shares, as a mount would be
    out = tmp_path / "sweep"
    try:
        proc = subprocess.Popen([str(BIN / "slosh-gym"), "sweep", str(three_node_sweep(tmp_path)), "--output",
                                 str(out), "--address", three_nodes["address"], "--storage", str(storage)],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=three_nodes["env"])
        try:
            time.sleep(25.0)  # both workers inside their first trial's training
            assert proc.poll() is None, proc.stdout.read()[-4000:] if proc.stdout else ""
            stop_cluster(three_nodes["workers"][0], Path("/nonexistent"))  # a worker node dies
            log, _ = proc.communicate(timeout=900)
        finally:
            proc.kill()
        assert proc.returncode == 0, log[-5000:]
        rows = (out / "results.csv").read_text().splitlines()
        assert [r.split(",")[:2] for r in rows[1:]] == [["c000", "0"], ["c000", "1"], ["c001", "0"], ["c001", "1"]]
        for r in rows[1:]:
            run_folder = Path(r.rsplit(",", 1)[1])
            assert run_folder.is_relative_to(storage / "tune")  # kept by the shared storage, not a worker's disk
            assert (run_folder / "final" / "model.zip").is_file()
            assert json.loads((run_folder / "result.json").read_text())["metrics"]["episodes"] == 4
        assert json.loads((out / "summary.json").read_text())["c001"]["seeds"] == [0, 1]
    finally:
        shutil.rmtree(storage, ignore_errors=True)


def test_the_cluster_launcher_config_passes_rays_own_check() -> None:
    from ray.autoscaler._private.util import prepare_config, validate_config

    config = yaml.safe_load((REPO / "docs" / "ray-cluster.yaml").read_text())
    validate_config(prepare_config(config))  # Ray's schema, after the launcher fills in its defaults
    setup = " ".join(config["initialization_commands"] + config["setup_commands"])
    assert "python3-venv" in setup and "mount -t nfs" in setup  # the venv module and the shared storage
    assert '"torch==2.13.0" --index-url TORCH_CPU_INDEX_URL' in setup  # the CPU build, not PyPI's CUDA one
    assert "~/.ray/auth_token" in config["file_mounts"]  # one token for every node


def test_a_sweep_whose_driver_died_before_tune_saved_its_state_resumes_afresh(cluster: str, tmp_path: Path) -> None:
    sweep = read_config("test_tiny_lr", "sweeps", "sweep", "sweep")
    sweep.update(parameters={"ppo.learning_rate": [1e-3]}, seeds=1,
                 overrides={**sweep["overrides"], "total_timesteps": 2048}, evaluation={"episodes": 2})
    path = write_yaml(tmp_path / "sweep.yaml", sweep)
    out = tmp_path / "sweep"
    (out / "tune").mkdir(parents=True)
    (out / "tune" / "tuner.pkl").write_bytes(b"cut off")  # all a driver killed that early leaves
    done = run("slosh-gym", "sweep", str(path), "--output", str(out), "--address", cluster, "--resume")
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    assert "Tune never saved this sweep's state" in done.stdout
    assert len((out / "results.csv").read_text().splitlines()) == 1 + 1
    again = run("slosh-gym", "sweep", str(path), "--output", str(out), "--address", cluster)  # now it has a state
    assert again.returncode == 2 and "holds a sweep already; continue it with --resume" in again.stderr
