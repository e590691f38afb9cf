"""Seeded batched rollouts of a policy through the native vector env, with per-episode
metrics and (optionally) full trajectories. Used by evaluation, by the training's periodic
evaluation and by ``slosh-gym rollout``.

Episode ``j`` of a batch is sub-env ``j`` reset with ``seeds[j]`` — the same episode a single
``gym.make(env_id, ...)`` reset with that seed would give. Every episode runs until it
terminates or is truncated by the time limit; the vector env's automatic reset is ignored
after that.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from agents.evaluation.manoeuvres import PROGRAMME_METRICS, is_programme, manoeuvre_metrics, programme_metrics
from agents.runs.envs import make_batch
from slosh_gym.checks import check_int
from slosh_gym.envs import records

# success: the episode ends with the attitude error and the rate below these, not terminated. A nutation
# task's error is the nutation angle and its rate the transverse rate that the nutation itself sets
# (|omega_t| = tan(theta) I_3 / I_t omega_3: 0.58 deg/s at 0.5 deg and 60 rpm), so there the error bound alone
# decides
DEFAULT_SUCCESS = {"error_deg": 1.0, "rate_deg_s": 0.05}
# terminations that are the normal end of an episode (Burn-v0 ends with its burn), not failures
NORMAL_ENDS = ("burn_complete",)


@dataclass
class Trajectory:
    """One episode, time-major arrays (step 0 is the reset)."""

    seed: int
    time: np.ndarray
    attitude_error_deg: np.ndarray
    rate_deg_s: np.ndarray
    omega_deg_s: np.ndarray  # (T, 3) body rates from the observation (clipped at max_rate)
    slosh_angles_deg: np.ndarray  # (T, P)
    propellant_used_kg: np.ndarray
    fuel_fraction: np.ndarray  # (T, tanks)
    actions: np.ndarray  # (T - 1, A)
    rewards: np.ndarray  # (T - 1,)
    termination: str | None = None
    extra: dict[str, Any] = field(default_factory=dict)


def body_rate_deg_s(layout: Any, obs: np.ndarray) -> np.ndarray:
    """The observed omega_BN_B [deg/s] of each row: the ``rate`` entry, or a spinning task's
    ``transverse_rate`` and ``spin_rate``."""
    if "rate" in layout.names:
        return np.degrees(layout.read(obs, "rate"))
    return np.degrees(np.concatenate([layout.read(obs, "transverse_rate"), layout.read(obs, "spin_rate")], axis=-1))


def run_episodes(policy: Any, env_id: str, seeds: list[int], env_kwargs: dict[str, Any] | None = None,
                 record: bool = False, batch_size: int = 100, success: dict[str, float] | None = None,
                 settle_tol_deg: float | None = None) -> tuple[list[dict[str, Any]], list[Trajectory]]:
    """Run one episode per seed; return (per-episode metrics, trajectories if ``record``).

    ``ValueError`` for no seeds or a policy that does not fit the env (``policy.check_env``)."""
    if len(seeds) == 0:
        raise ValueError("seeds: need at least one episode (got none)")
    seeds = [check_int(f"seeds[{k}]", s, 0) for k, s in enumerate(seeds)]
    metrics: list[dict[str, Any]] = []
    trajectories: list[Trajectory] = []
    for start in range(0, len(seeds), batch_size):
        chunk = list(seeds[start:start + batch_size])
        m, t = _run_batch(policy, env_id, chunk, env_kwargs, record, success or DEFAULT_SUCCESS, settle_tol_deg)
        metrics += m
        trajectories += t
    return metrics, trajectories


def _run_batch(policy: Any, env_id: str, seeds: list[int], env_kwargs: dict[str, Any] | None, record: bool,
               success: dict[str, float], settle_tol_deg: float | None):
    n = len(seeds)
    env = make_batch(env_id, n, env_kwargs)
    if hasattr(policy, "check_env"):
        try:
            policy.check_env(env, env_id)
        except ValueError:
            env.close()
            raise
    task = env.task
    layout = env.model.observation
    dt = task.control_period
    diagnostics = env.model.reset_keys
    steering = "manoeuvre" in diagnostics
    programme = is_programme(task)
    rate_bound = np.inf if env.model.spec.target == records.SPIN_AXIS else success["rate_deg_s"]
    tol = settle_tol_deg if settle_tol_deg is not None else success["error_deg"]
    obs, info = env.reset(seed=seeds)
    policy.reset(env)
    alive = np.ones(n, dtype=bool)
    err = [info["attitude_error_deg"].copy()]
    rate = [info["rate_deg_s"].copy()]
    slosh = [info["slosh_angles_deg"].copy()]
    prop = [info["propellant_used_kg"].copy()]
    man = [info["manoeuvre"].copy() if steering else np.zeros(n)]
    omega = [body_rate_deg_s(layout, obs)]
    fuel = [layout.read(obs, "fuel")]
    acts, rews = [], []
    length = np.zeros(n, dtype=np.int64)
    ret = np.zeros(n)
    termination: list[str | None] = [None] * n
    final = {k: np.zeros(n) for k in ("delta_v_achieved", "delta_v_direction_error_deg", "delta_v_loss")
             if k in diagnostics}
    while alive.any():
        action = np.asarray(policy.act(obs, env), dtype=np.float32)
        obs, r, term, trunc, info = env.step(action)
        done = term | trunc
        # per-step values of the step that just happened: final_info for finished sub-envs
        step_vals = {}
        fi = info.get("final_info", {})
        for key in ("attitude_error_deg", "rate_deg_s", "propellant_used_kg", "slosh_angles_deg",
                    *final, *(("manoeuvre",) if steering else ())):
            v = np.array(info[key], dtype=float, copy=True) if key in info else np.zeros(
                (n, *np.shape(info["slosh_angles_deg"])[1:]) if key == "slosh_angles_deg" else n)
            if done.any() and key in fi:
                v[done] = np.asarray(fi[key], dtype=float)[done]
            step_vals[key] = v
        o = obs.copy()
        if done.any():
            for i in np.flatnonzero(done):
                o[i] = info["final_obs"][i]
            if "termination" in fi:
                for i in np.flatnonzero(term & alive):
                    termination[i] = str(fi["termination"][i])
        for key in final:
            final[key] = np.where(alive, step_vals[key], final[key])
        ret += np.where(alive, r, 0.0)
        length += alive
        mask = alive.copy()

        def keep(new, old, mask=mask):
            return np.where(mask.reshape(-1, *([1] * (np.ndim(new) - 1))), new, old)

        err.append(keep(step_vals["attitude_error_deg"], err[-1]))
        rate.append(keep(step_vals["rate_deg_s"], rate[-1]))
        slosh.append(keep(step_vals["slosh_angles_deg"], slosh[-1]))
        prop.append(keep(step_vals["propellant_used_kg"], prop[-1]))
        man.append(keep(step_vals["manoeuvre"], man[-1]) if steering else man[-1])
        omega.append(keep(body_rate_deg_s(layout, o), omega[-1]))
        fuel.append(keep(layout.read(o, "fuel"), fuel[-1]))
        acts.append(np.where(mask[:, None], action, np.nan))
        rews.append(np.where(mask, r, np.nan))
        alive &= ~done
    env.close()
    E, R, S, PU, MN = (np.array(a) for a in (err, rate, slosh, prop, man))
    OM, FU, A, RW = np.array(omega), np.array(fuel), np.array(acts), np.array(rews)
    metrics, trajs = [], []
    for i, seed in enumerate(seeds):
        T = int(length[i]) + 1
        e, rt = E[:T, i], R[:T, i]
        outside = np.flatnonzero(e > tol)
        if outside.size == 0:
            settle = 0.0
        elif outside[-1] == T - 1:
            settle = float("nan")
        else:
            settle = float((outside[-1] + 1) * dt)
        failed = termination[i] is not None and termination[i] not in NORMAL_ENDS
        ok = bool(e[-1] <= success["error_deg"] and rt[-1] <= rate_bound and not failed)
        row = {
            "seed": int(seed),
            "return": float(ret[i]),
            "length": int(length[i]),
            "final_error_deg": float(e[-1]),
            "rms_error_deg": float(np.sqrt(np.mean(e ** 2))),
            "final_rate_deg_s": float(rt[-1]),
            "settling_time_s": settle,
            "success": ok,
            "propellant_used_kg": float(PU[T - 1, i]),
            "peak_slosh_deg": float(np.max(S[:T, i])) if S.shape[-1] else 0.0,
            "peak_rate_deg_s": float(np.max(rt)),
            "peak_body_rate_deg_s": float(np.max(np.abs(OM[:T, i]))),
            "termination": termination[i] or "",
        }
        for key in final:
            row[key] = float(final[key][i])
        if steering:
            row.update(_manoeuvre_row(*manoeuvre_metrics(e, MN[:T, i], dt, tol)))
        if programme:
            row.update(programme_metrics(e, MN[:T, i]))
        metrics.append(row)
        if record:
            trajs.append(Trajectory(seed=int(seed), time=np.arange(T) * dt, attitude_error_deg=e, rate_deg_s=rt,
                                    omega_deg_s=OM[:T, i], slosh_angles_deg=S[:T, i], propellant_used_kg=PU[:T, i],
                                    fuel_fraction=FU[:T, i], actions=A[:T - 1, i], rewards=RW[:T - 1, i],
                                    termination=termination[i]))
    return metrics, trajs


def _manoeuvre_row(settling: list[float], residual: list[float]) -> dict[str, float]:
    """Per-manoeuvre columns and their means (the mean settling time is NaN if one did not settle)."""
    row = {"manoeuvre_settling_time_s": float(np.mean(settling)) if settling else float("nan"),
           "manoeuvre_residual_error_deg": float(np.mean(residual)) if residual else float("nan")}
    for k, (st, res) in enumerate(zip(settling, residual, strict=True), start=1):
        row[f"settling_time_m{k}_s"] = st
        row[f"residual_error_m{k}_deg"] = res
    return row


def summarize(metrics: list[dict[str, Any]]) -> dict[str, float]:
    """Aggregates over episodes: means, success rate, settling-time median (of settled episodes)."""
    if not metrics:
        return {}
    out: dict[str, float] = {"episodes": len(metrics)}
    out["success_rate"] = float(np.mean([m["success"] for m in metrics]))
    for key in ("return", "final_error_deg", "rms_error_deg", "final_rate_deg_s", "propellant_used_kg",
                "peak_slosh_deg", "peak_rate_deg_s", "delta_v_achieved", "delta_v_direction_error_deg", "delta_v_loss",
                "manoeuvre_residual_error_deg", *PROGRAMME_METRICS):
        if key in metrics[0]:
            out[f"mean_{key}"] = float(np.mean([m[key] for m in metrics]))
    out["median_final_error_deg"] = float(np.median([m["final_error_deg"] for m in metrics]))
    st = np.array([m["settling_time_s"] for m in metrics], dtype=float)
    out["settled_fraction"] = float(np.mean(np.isfinite(st)))
    out["median_settling_time_s"] = float(np.median(st[np.isfinite(st)])) if np.isfinite(st).any() else float("nan")
    if "manoeuvre_settling_time_s" in metrics[0]:
        ms = np.array([m["manoeuvre_settling_time_s"] for m in metrics], dtype=float)
        out["manoeuvre_settled_fraction"] = float(np.mean(np.isfinite(ms)))
        out["median_manoeuvre_settling_time_s"] = (float(np.median(ms[np.isfinite(ms)])) if np.isfinite(ms).any()
                                                   else float("nan"))
    out["terminated"] = int(sum(bool(m["termination"]) and m["termination"] not in NORMAL_ENDS for m in metrics))
    return out
