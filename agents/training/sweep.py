"""Ray Tune sweeps: a grid or random search over run-config fields x N training seeds.

    slosh-gym sweep SWEEP.yaml|NAME [--resume] [--address auto|HOST:PORT] [--output DIR]

A sweep file (``configs/sweeps/test_tiny_lr.yaml`` documents every field) names a
base run config, overrides for every trial, the searched fields (dotted run-config paths such
as ``ppo.learning_rate``, ``ppo.net_arch``, ``env_kwargs.reward``), the seeds and the seeded
evaluation that scores each trial. A configuration is one point of the search (every grid
point, or one of ``num_samples`` random draws made up front from ``search_seed``); each
(configuration, seed) pair is one Tune trial, one training run of either engine. A trial
trains in its node-local working folder, evaluates its best policy (``agents.evaluation.evaluate``, into
``result.json``) and reports the metrics to the driver with its whole run folder as a Tune
checkpoint, so Tune's storage keeps it (``--storage``: a local path, a filesystem every node
mounts, or cloud storage such as ``s3://bucket/sweeps``; default: ``DIR``). Nothing is read
back from a worker's disk: the tables come from what the trials reported. Output::

    DIR/sweep.yaml         the sweep as run; configurations.json: the configurations' fields
    DIR/results.csv        one row per trial: configuration, seed, fields, evaluation metrics, run
    DIR/summary.csv/.json/.md  per configuration: mean and 95 % CI across seeds of each metric
    DIR/sweep.png          the sweep metric per configuration (mean, CI, each seed)
    DIR/trials/<trial>     (local storage) the trial's run folder in the storage, linked
    STORAGE/tune/          Tune's experiment state (for --resume) and each trial's run folder,
                           <trial>/checkpoint_000000/ (config, models, evaluations, result.json)

Before any trial starts: every trial config is built and checked (``agents.runs.run_config``:
schema, engine, the env built once), ``--address`` answers, and every node of the cluster
writes a probe into the storage that the driver then reads back, reporting its slosh_gym
version, so storage private to a node and nodes with another version are refused by name. A
trial whose worker (or node) dies is retried (``max_failures``, Tune's FailureConfig);
``--resume`` continues an interrupted sweep and never trains a finished trial again; a driver
that died before Tune first saved its experiment state leaves nothing to resume, and the sweep
starts afresh.
"""

from __future__ import annotations

import copy
import itertools
import json
import os
import uuid
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from agents.runs.engines import ENGINES
from agents.runs.ray_cluster import connect, import_ray, resolve_address
from agents.training.sweep_table import METRICS, summarize_sweep, write_tables
from slosh_gym.resources import read_config

SWEEP_DEFAULTS: dict[str, Any] = {
    "name": "sweep",
    "description": "",
    "base": None,  # run config: a path or a shipped name (required)
    "overrides": {},  # merged into the base run config of every trial
    "search": "grid",  # grid | random
    "num_samples": 1,  # random: configurations drawn
    "search_seed": 0,  # random: the draws' generator seed
    # dotted run-config field -> grid: a list of values; random: {choice|uniform|loguniform|randint: [...]};
    # none: one configuration (the base), trained with every seed
    "parameters": {},
    "seeds": 5,  # training seeds per configuration: N (0..N-1) or a list
    "evaluation": {"episodes": 32, "seed": 10_000},  # each trial's best policy on these seeded episodes
    "metric": "success_rate",  # the plot's metric
    "max_failures": 2,  # retries of a trial whose process dies
    "max_concurrent": None,  # trials at once (None: as many as the cluster's CPUs allow)
    "output_dir": "runs/sweep",
}
DISTRIBUTIONS = ("choice", "uniform", "loguniform", "randint")
RESULT_FILE = "result.json"  # in each trial's run folder: its evaluation


def load_sweep(path: str | Path) -> dict[str, Any]:
    """The sweep file (a path or the name of a shipped one) merged over SWEEP_DEFAULTS, its keys
    and search checked."""
    raw = read_config(path, "sweeps", "sweep", "sweep") or {}
    if not isinstance(raw, dict):
        raise ValueError(f"{path}: a sweep file must be a mapping of fields (got {type(raw).__name__})")
    unknown = sorted(set(raw) - set(SWEEP_DEFAULTS))
    if unknown:
        raise ValueError(f"{path}: unknown sweep fields {unknown} (known: {sorted(SWEEP_DEFAULTS)})")
    sweep = {**copy.deepcopy(SWEEP_DEFAULTS), **raw}
    sweep["evaluation"] = {**SWEEP_DEFAULTS["evaluation"], **(raw.get("evaluation") or {})}
    if sweep["base"] is None:
        raise ValueError(f"{path}: base: required (the run config every trial starts from)")
    if sweep["search"] not in ("grid", "random"):
        raise ValueError(f"search: must be grid or random (got {sweep['search']!r})")
    if not isinstance(sweep["parameters"], dict):
        raise ValueError(f"parameters: must map run-config fields to their values (got {sweep['parameters']!r})")
    seeds = sweep["seeds"]
    sweep["seeds"] = list(range(seeds)) if isinstance(seeds, int) and not isinstance(seeds, bool) else seeds
    if (not isinstance(sweep["seeds"], list) or not sweep["seeds"]
            or not all(isinstance(s, int) and not isinstance(s, bool) for s in sweep["seeds"])):
        raise ValueError(f"seeds: must be a whole number >= 1 or a list of whole numbers (got {seeds!r})")
    return sweep


def configurations(sweep: dict[str, Any]) -> list[dict[str, Any]]:
    """The searched points: {field: value} for every grid point, or ``num_samples`` draws."""
    params = sweep["parameters"]
    if sweep["search"] == "grid":
        for field, values in params.items():
            if not isinstance(values, list) or not values:
                raise ValueError(f"parameters.{field}: grid search needs a non-empty list of values (got {values!r})")
        return [dict(zip(params, point, strict=True)) for point in itertools.product(*params.values())]
    rng = np.random.default_rng(int(sweep["search_seed"]))
    return [{field: draw(rng, field, spec) for field, spec in params.items()} for _ in range(int(sweep["num_samples"]))]


def draw(rng: np.random.Generator, field: str, spec: Any) -> Any:
    """One value of a random-search distribution ``{kind: args}``."""
    if not (isinstance(spec, dict) and len(spec) == 1 and next(iter(spec)) in DISTRIBUTIONS):
        raise ValueError(f"parameters.{field}: random search needs one of {{{'|'.join(DISTRIBUTIONS)}: [...]}} "
                         f"(got {spec!r})")
    kind, args = next(iter(spec.items()))
    if kind == "choice":
        return copy.deepcopy(args[int(rng.integers(len(args)))])
    lo, hi = (float(a) for a in args) if kind != "randint" else (int(a) for a in args)
    if not lo < hi or (kind == "loguniform" and lo <= 0):
        raise ValueError(f"parameters.{field}.{kind}: needs low < high{' and low > 0' if kind == 'loguniform' else ''}"
                         f" (got {args!r})")
    if kind == "randint":
        return int(rng.integers(int(lo), int(hi)))
    if kind == "loguniform":
        return float(np.exp(rng.uniform(np.log(lo), np.log(hi))))
    return float(rng.uniform(lo, hi))


def set_field(cfg: dict[str, Any], field: str, value: Any) -> None:
    """``cfg[a][b] = value`` for ``field == "a.b"``; the field must exist in the run config,
    except under ``env_kwargs`` (the env checks those)."""
    keys = field.split(".")
    node = cfg
    for depth, key in enumerate(keys[:-1]):
        if keys[0] == "env_kwargs" and depth > 0:
            node = node.setdefault(key, {})
        elif not isinstance(node.get(key), dict):
            raise ValueError(f"parameters.{field}: no such run-config field ({'.'.join(keys[:depth + 1])} "
                             "is not a section)")
        else:
            node = node[key]
    if keys[-1] not in node and keys[0] != "env_kwargs" or field in ("seed", "output_dir"):
        raise ValueError(f"parameters.{field}: no such run-config field to sweep"
                         + (" (seeds and output_dir belong to the sweep)" if field in ("seed", "output_dir") else ""))
    node[keys[-1]] = copy.deepcopy(value)


def trial_configs(sweep: dict[str, Any], out: Path) -> list[dict[str, Any]]:
    """Every trial: {"config_id", "seed", "fields", "run_config"}, each run config complete and
    checked (``agents.runs.run_config.load_run_config``)."""
    from agents.runs.run_config import deep_merge, load_run_config

    base = load_run_config(sweep["base"])
    base = load_run_config(deep_merge(strip_meta(base), sweep["overrides"] or {}))
    trials = []
    for k, fields in enumerate(configurations(sweep)):
        cfg = copy.deepcopy(strip_meta(base))
        for field, value in fields.items():
            set_field(cfg, field, value)
        cfg = load_run_config(cfg)  # the schema, the engine's checks, the env built once
        for seed in sweep["seeds"]:
            cid = f"c{k:03d}"
            folder = out / "trials" / f"{cid}_seed{seed}"
            trials.append({"config_id": cid, "seed": seed, "fields": fields,
                           "run_config": {**cfg, "seed": seed, "output_dir": str(folder)}})
    return trials


def strip_meta(cfg: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in cfg.items() if k not in ("name", "description")}


def run_trial(config: dict[str, Any]) -> None:
    """Tune's function trainable (``config["trial"]``: one of ``trial_configs``): train one
    (configuration, seed) in the trial's node-local working folder, evaluate its best policy
    into ``result.json``, and report the metrics with the run folder as a checkpoint (Tune
    copies it into the storage)."""
    from ray import tune

    from agents.evaluation.evaluate import evaluate
    from agents.training.train import train

    trial = config["trial"]
    out = Path(tune.get_context().get_trial_dir()) / "run"  # on this node's disk
    out.mkdir(parents=True, exist_ok=True)
    (out / "worker.json").write_text(json.dumps({"pid": os.getpid(), "host": os.uname().nodename}))
    cfg = {**trial["run_config"], "output_dir": str(out)}
    train(cfg, progress_bar=False, overwrite=True)  # unfinished: a retry starts it afresh
    ev = trial["evaluation"]
    report = evaluate([str(out / "best")], episodes=int(ev["episodes"]), seed=int(ev["seed"]),
                      env_id=cfg["env_id"], env_kwargs=cfg["env_kwargs"], output_dir=None, plots=False,
                      verbose=False)
    summary = next(iter(report["summaries"].values()))
    result = {"config_id": trial["config_id"], "seed": trial["seed"], "fields": trial["fields"], "metrics": summary}
    (out / RESULT_FILE).write_text(json.dumps(result, indent=1, default=float))
    tune.report({k: float(v) for k, v in summary.items() if isinstance(v, (int, float))},
                checkpoint=tune.Checkpoint.from_directory(str(out)))


def trial_name(trial: Any) -> str:
    """Tune's name of a trial: ``<config>_seed<seed>``, as its folder under trials/."""
    t = trial.config["trial"]
    return f"{t['config_id']}_seed{t['seed']}"


def trial_resources(config: dict[str, Any]) -> Any:
    """One CPU for the trial's process, plus one per actor its engine needs (RLlib's env runners)."""
    from ray import tune

    cfg = config["trial"]["run_config"]
    return tune.PlacementGroupFactory([{"CPU": 1}] + [{"CPU": 1}] * ENGINES[cfg["engine"]].actors(cfg))


def storage_location(storage: str | Path) -> tuple[Any, str]:
    """(pyarrow filesystem, path in it) of a storage path or URI (``s3://...``: as given)."""
    from pyarrow import fs as pafs

    text = str(storage)
    if "://" not in text:
        text = str(Path(text).resolve())
    return pafs.FileSystem.from_uri(text)


def check_storage(storage: str) -> list[dict[str, Any]]:
    """Every alive node writes a probe into ``storage`` and reports its slosh_gym version; the
    driver reads the probes back. ``ValueError`` naming the nodes whose probe it cannot see (the
    storage is private to them) or that run another slosh_gym version. Returns the nodes."""
    import ray
    from pyarrow import fs as pafs
    from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

    import slosh_gym

    folder = f".slosh-gym-probe-{uuid.uuid4().hex[:12]}"

    @ray.remote(num_cpus=0)
    def probe(storage: str, folder: str) -> dict[str, Any]:
        import slosh_gym as installed

        filesystem, root = storage_location(storage)
        node = ray.get_runtime_context().get_node_id()
        filesystem.create_dir(f"{root}/{folder}", recursive=True)
        with filesystem.open_output_stream(f"{root}/{folder}/{node}") as f:
            f.write(b"ok")
        return {"node": node, "host": os.uname().nodename, "version": installed.__version__}

    filesystem, root = storage_location(storage)
    existed = filesystem.get_file_info(root).type != pafs.FileType.NotFound
    nodes = [n for n in ray.nodes() if n["Alive"]]
    reports = ray.get([probe.options(scheduling_strategy=NodeAffinitySchedulingStrategy(n["NodeID"], soft=False))
                       .remote(storage, folder) for n in nodes])
    try:
        seen = {Path(i.path).name for i in filesystem.get_file_info(pafs.FileSelector(f"{root}/{folder}"))}
    except FileNotFoundError:
        seen = set()
    finally:  # the probes go, and the storage folder too if the probe made it
        for made in (f"{root}/{folder}", *(() if existed else (root,))):
            try:
                filesystem.delete_dir(made)
            except (FileNotFoundError, OSError):
                pass
    private = [f"{r['host']} ({r['node'][:8]})" for r in reports if r["node"] not in seen]
    if private:
        raise ValueError(f"--storage {storage}: node(s) {', '.join(private)} wrote their probe into it and this "
                         f"driver cannot read it back: it is not storage the whole cluster shares (each node has "
                         "its own disk there); give --storage a filesystem every node mounts, or cloud storage "
                         "such as s3://bucket/path")
    other = [f"{r['host']} ({r['node'][:8]}): {r['version']}" for r in reports if r["version"] != slosh_gym.__version__]
    if other:
        raise ValueError(f"cluster: node(s) run another slosh_gym version than this driver's "
                         f"{slosh_gym.__version__}: {', '.join(other)}; install the same version on every node")
    return reports


def result_rows(results: Any) -> list[dict[str, Any]]:
    """One row per finished trial of Tune's ResultGrid (what the trials reported), ordered by
    configuration and seed: config_id, seed, fields, metrics, run (the run folder in storage)."""
    rows = []
    for r in results:
        if r.error is not None or r.checkpoint is None or "success_rate" not in (r.metrics or {}):
            continue
        t = r.config["trial"]
        rows.append({"config_id": t["config_id"], "seed": t["seed"], "fields": t["fields"],
                     "metrics": {k: r.metrics[k] for k in METRICS if k in r.metrics}, "run": uri(r.checkpoint)})
    return sorted(rows, key=lambda row: (row["config_id"], row["seed"]))


def uri(checkpoint: Any) -> str:
    """A checkpoint's location: its path on local storage, a URI on cloud storage."""
    kind = checkpoint.filesystem.type_name
    return checkpoint.path if kind == "local" else f"{kind}://{checkpoint.path}"


def run_sweep(path: str | Path, resume: bool = False, address: str | None = None,
              output_dir: str | Path | None = None, verbose: int = 1, storage: str | None = None) -> Path:
    """Run (or ``resume``) the sweep of a sweep file; return its output folder. ``storage``:
    where Tune keeps its state and the trials' run folders (default: the output folder)."""
    sweep = load_sweep(path)
    out = Path(output_dir or sweep["output_dir"]).resolve()
    trials = trial_configs(sweep, out)
    for t in trials:
        t["evaluation"] = sweep["evaluation"]
    import_ray()
    from pyarrow import fs as pafs
    from ray import tune

    resolve_address(address)
    storage = str(out) if storage is None else str(storage) if "://" in str(storage) else str(Path(storage).resolve())
    filesystem, root = storage_location(storage)
    experiment = f"{storage.rstrip('/')}/tune" if "://" in storage else str(Path(storage) / "tune")
    try:  # Tune's experiment state: tuner.pkl alone (a driver that died before the first save) is none
        names = [Path(i.path).name for i in filesystem.get_file_info(pafs.FileSelector(f"{root}/tune"))]
    except FileNotFoundError:
        names = None
    saved = names is not None and any(n.startswith("experiment_state") for n in names)
    if saved and not resume:
        raise ValueError(f"{experiment}: holds a sweep already; continue it with --resume or choose another "
                         "--output/--storage")
    unsaved = names is not None and not saved
    if resume and not saved and not unsaved:
        raise ValueError(f"--resume: {experiment} does not exist (no sweep to resume there)")
    connect(address)
    check_storage(storage)  # every check done: from here on the sweep writes
    if unsaved:  # a driver that stopped before Tune first saved its state: no trial had finished
        print(f"{experiment}: Tune never saved this sweep's state (its driver stopped before the first save); "
              "starting it afresh", flush=True)
        filesystem.delete_dir(f"{root}/tune")
        resume = False
    out.mkdir(parents=True, exist_ok=True)
    (out / "sweep.yaml").write_text(yaml.safe_dump({**sweep, "output_dir": str(out), "storage": storage},
                                                   sort_keys=False))
    configs = {t["config_id"]: t["fields"] for t in trials}
    (out / "configurations.json").write_text(json.dumps(configs, indent=1))
    trainable = tune.with_resources(run_trial, trial_resources)
    if resume:
        tuner = tune.Tuner.restore(experiment, trainable, resume_unfinished=True, resume_errored=True)
    else:
        tuner = tune.Tuner(
            trainable, param_space={"trial": tune.grid_search(trials)},
            tune_config=tune.TuneConfig(max_concurrent_trials=sweep["max_concurrent"], trial_name_creator=trial_name,
                                        trial_dirname_creator=trial_name),
            run_config=tune.RunConfig(name="tune", storage_path=storage, verbose=verbose,
                                      failure_config=tune.FailureConfig(max_failures=int(sweep["max_failures"])),
                                      checkpoint_config=tune.CheckpointConfig(num_to_keep=1)))
    rows = result_rows(tuner.fit())
    link_runs(out, rows, storage)
    missing = sorted({f"{t['config_id']}_seed{t['seed']}" for t in trials}
                     - {f"{r['config_id']}_seed{r['seed']}" for r in rows})
    summaries = summarize_sweep(rows)
    write_tables(out, rows, summaries, sweep["metric"])
    if missing:
        raise RuntimeError(f"sweep {out}: trials {missing} did not finish (retried {sweep['max_failures']} times); "
                           "the finished ones are in the tables; run again with --resume")
    return out


def link_runs(out: Path, rows: list[dict[str, Any]], storage: str) -> None:
    """``out/trials/<trial>``: a link to each finished trial's run folder, where the storage is a
    local path (cloud storage: the ``run`` column of results.csv names it)."""
    if "://" in storage:
        return
    (out / "trials").mkdir(exist_ok=True)
    for r in rows:
        link = out / "trials" / f"{r['config_id']}_seed{r['seed']}"
        if link.is_symlink() or link.exists():
            link.unlink()
        link.symlink_to(Path(r["run"]))
