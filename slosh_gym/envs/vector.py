"""Native vector environments: N spacecraft stepped by one call of the batched compiled kernel.

``SloshVectorEnv`` is the batch of any task; each env module declares its task's subclass
(``PointingVectorEnv``, ``BurnVectorEnv``, ``ThrustSteeringVectorEnv``: only the
``task_spec``), which ``gym.make_vec("SloshGym/<Task>-v0", num_envs=N)`` returns. Sub-env ``i``
behaves exactly like a single env made with the same arguments and reset with seed
``seed + i`` (a list of seeds sets each one): the same draws, the same trajectory, bit for bit.

Autoreset modes (``autoreset_mode``, also in ``metadata["autoreset_mode"]``), each the
behaviour of ``gymnasium.vector.SyncVectorEnv(..., autoreset_mode=MODE)`` bit for bit:

- ``AutoresetMode.NEXT_STEP`` (the default, Gymnasium's): a step that ends a sub-env returns its
  last observation and step info; the next ``step`` resets that sub-env instead of stepping it
  (its action is ignored) and returns the first observation of the next episode, reward 0,
  ``terminated = truncated = False`` and the reset info.
- ``AutoresetMode.SAME_STEP``: the step that ends a sub-env resets it at once: the returned
  observation is the first of its next episode and its top-level info is the reset info, while
  ``infos["final_obs"][i]`` and ``infos["final_info"]`` (masks ``infos["_final_obs"]``,
  ``infos["_final_info"]``) hold the last observation and info of the finished episode.
- ``AutoresetMode.DISABLED``: nothing is reset by ``step``; ``reset(options={"reset_mask": mask})``
  resets the sub-envs where the boolean ``mask`` is True and leaves the others running. Stepping
  a finished sub-env before that raises ``ValueError``.

The time limit (``max_episode_steps``, set by ``make_vec`` from the registration) truncates like
``gymnasium.wrappers.TimeLimit``.

Each step is one compiled call over the whole batch (``kernels.step_batch``: actions into
inputs, RK4, observation and reward, row by row in parallel); a spacecraft with spring masses
takes a second one (``evaluate_batch``) after the check of their step limits. Only resets run
per sub-env in Python.

Threads: ``slosh_gym.envs`` selects numba's ``workqueue`` threading layer unless
``NUMBA_THREADING_LAYER`` is set (see ``kernels``): it must not be entered from two Python
threads at once.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, ClassVar, SupportsIndex

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from slosh_gym.checks import check_int
from slosh_gym.envs import kernels as K
from slosh_gym.envs import records
from slosh_gym.envs.core import SLOSH_KEY, TERMINATION_KEY, TaskModel, TaskSpec
from slosh_gym.envs.guards import action_array, require_reset, seed_value
from slosh_gym.envs.serial import PARALLEL_FROM, evaluate_rows, step_rows
from slosh_gym.envs.task import load_task_config
from slosh_gym.spacecraft import DynamicsDivergedError


def autoreset_mode_of(value: AutoresetMode | str) -> AutoresetMode:
    """An ``AutoresetMode`` from itself or its value (``"NextStep"``, ``"SameStep"``, ``"Disabled"``)."""
    try:
        return AutoresetMode(value)
    except ValueError:
        choices = ", ".join(repr(m.value) for m in AutoresetMode)
        raise ValueError(f"autoreset_mode: must be an AutoresetMode or one of {choices} (got {value!r})") from None


class SloshVectorEnv(VectorEnv):
    """N spacecraft of one task in lock step (see the module docstring)."""

    metadata: dict[str, Any] = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}
    task_spec: ClassVar[TaskSpec]

    def __init__(self, num_envs: int, max_episode_steps: int | None = None, render_mode: str | None = None,
                 spacecraft: str | Path | dict[str, Any] | None = None,
                 task: str | Path | dict[str, Any] | None = None,
                 autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP, **overrides: Any) -> None:
        num_envs = check_int("num_envs", num_envs, 1)
        if max_episode_steps is not None:
            max_episode_steps = check_int("max_episode_steps", max_episode_steps, 1)
        if render_mode is not None:
            raise ValueError(f"render_mode: the vector env does not render; render a single env (got {render_mode!r})")
        self.autoreset_mode = autoreset_mode_of(autoreset_mode)
        self.metadata = {**type(self).metadata, "autoreset_mode": self.autoreset_mode}
        self.task = load_task_config(task, self.task_spec.default_task, spacecraft, **overrides)
        self.model = m = TaskModel(self.task, self.task_spec)
        self.num_envs = num_envs
        self.max_episode_steps = max_episode_steps
        self.render_mode = None
        self.single_observation_space = m.observation_space
        self.single_action_space = m.action_space
        self.observation_space = batch_space(m.observation_space, num_envs)
        self.action_space = batch_space(m.action_space, num_envs)
        self.P = np.tile(m.p0, (num_envs, 1))
        self.X = np.tile(m.x0, (num_envs, 1))
        self.U = np.zeros((num_envs, m.n_u))
        self.EP, self.A, self.OBS, self.OUT, self.SLOSH = m.buffers(num_envs)
        self.elapsed = np.zeros(num_envs, dtype=np.int64)
        # sub-envs whose episode ended on the last step (NEXT_STEP: reset by the next step;
        # DISABLED: waiting for a reset by mask)
        self.finished = np.zeros(num_envs, dtype=bool)
        self._status = np.zeros(num_envs, dtype=np.int64)
        self._scratch = np.empty((num_envs, K.step_scratch_size(m.ip, self.X.shape[1], self.U.shape[1])))
        self._rngs: list[np.random.Generator | None] = [None] * num_envs
        self._was_reset = False
        parallel = num_envs >= PARALLEL_FROM  # small batches: no thread hand-off (envs.serial)
        self._advance_all = K.step_batch if parallel else step_rows
        self._evaluate_all = K.evaluate_batch if parallel else evaluate_rows

    def reset(self, *, seed: int | Sequence[int | None] | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset every sub-env, or those where ``options["reset_mask"]`` (a boolean array of
        shape (num_envs,)) is True: seed ``s`` seeds sub-env i with ``s + i``; a list seeds
        each; None keeps each sub-env's generator. The info holds the reset sub-envs' entries."""
        if seed is None or isinstance(seed, (int, np.integer)):
            seed = seed_value("seed", seed)
            seeds = [None if seed is None else seed + i for i in range(self.num_envs)]
        elif isinstance(seed, (list, tuple, np.ndarray)) and len(seed) == self.num_envs:
            seeds = [seed_value(f"seed[{i}]", s) for i, s in enumerate(seed)]
        else:
            raise ValueError(f"seed: must be None, an int or a list of {self.num_envs} seeds (got {seed!r})")
        mask = self._reset_mask(options)
        if not mask.all() and not self._was_reset:
            raise ValueError("options['reset_mask']: the first reset must reset every sub-env")
        self._was_reset = True
        if isinstance(seed, int) and mask.all():
            self._np_random, self._np_random_seed = seeding.np_random(seed)
        rows = np.flatnonzero(mask)
        for i in rows:
            if seeds[i] is not None or self._rngs[i] is None:
                self._rngs[i] = seeding.np_random(seeds[i])[0]
            self._reset_arrays(i)
        if mask.all():
            self._evaluate()
        else:
            for i in rows:
                self._evaluate_row(i)
        self.elapsed[mask] = 0
        self.finished[mask] = False
        return self.OBS.copy(), self._gather(np.zeros_like(mask), mask, np.zeros_like(mask))

    def _reset_mask(self, options: dict[str, Any] | None) -> np.ndarray:
        """``options["reset_mask"]`` checked (read, not removed), or all True."""
        if not options or "reset_mask" not in options:
            return np.ones(self.num_envs, dtype=bool)
        mask = options["reset_mask"]
        if not (isinstance(mask, np.ndarray) and mask.dtype == np.bool_ and mask.shape == (self.num_envs,)
                and mask.any()):
            raise ValueError(f"options['reset_mask']: must be a boolean numpy array of shape ({self.num_envs},) "
                             f"with at least one True (got {mask!r})")
        return mask

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Step every sub-env by one control period, resetting finished ones as ``autoreset_mode``
        says. ``ResetNeededError`` before the first reset."""
        restart, rewards, terminated, truncated = self.advance(actions)
        done = terminated | truncated
        if self.autoreset_mode == AutoresetMode.SAME_STEP and done.any():
            infos = self._reset_same_step(done, terminated)
        else:
            infos = self._gather(~restart, restart, terminated)
            self.finished = done
        return self.OBS.copy(), rewards, terminated, truncated, infos

    def advance(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``step`` without the infos and the SAME_STEP resets: one control period of every
        sub-env (NEXT_STEP: the ones that ended last step restart instead); ``OBS`` and ``OUT``
        hold the result. Returns (restarted, rewards, terminated, truncated); the SB3 adapter
        builds its own infos from ``OUT`` and resets finished sub-envs with ``restart``.
        ``ResetNeededError`` before the first reset."""
        require_reset(self._was_reset)
        m = self.model
        act = action_array("actions", actions)
        if act.shape != self.action_space.shape:
            raise ValueError(f"actions: must have shape ({self.num_envs}, {m.n_action}) (got {act.shape})")
        if self.autoreset_mode == AutoresetMode.DISABLED and self.finished.any():
            raise ValueError(f"sub-envs {np.flatnonzero(self.finished).tolist()}: episode over (autoreset_mode "
                             f"DISABLED); reset them with reset(options={{'reset_mask': mask}}) first")
        evaluated = not m.spring_names  # else the spring-step check of the new states comes first
        bad = self._advance_all(act, self.P, m.ip, self.X, self.U, self.EP, self.A, m.constants, m.agent_thr, m.rest,
                                self.OBS, self.OUT, self.SLOSH, self._scratch, evaluated, self._status)
        if bad >= 0:
            raise ValueError(f"actions[{bad}]: must be finite (got {act[bad].tolist()})")
        # NEXT_STEP: the sub-envs that ended last step start their next episode instead
        restart = self.finished if self.autoreset_mode == AutoresetMode.NEXT_STEP else np.zeros_like(self.finished)
        restarting = bool(restart.any())  # else the masking below is skipped (most steps; SAME_STEP always)
        diverged = (self._status != records.STEPPED) & ~restart if restarting else self._status != records.STEPPED
        if diverged.any() and (self._status[diverged] == records.ALLOCATION_LIMIT).any():
            raise RuntimeError(f"sub-envs {np.flatnonzero(self._status == records.ALLOCATION_LIMIT).tolist()}: the RCS "
                               "allocation stopped at its iteration limit; reset them")
        if diverged.any():
            raise DynamicsDivergedError(f"sub-envs {np.flatnonzero(diverged).tolist()}: state became "
                                        f"non-finite; reset them (integrator_dt={self.task.integrator_dt})")
        if not evaluated:
            stiff = m.stiff_springs(self.P, self.X)
            if stiff:
                raise DynamicsDivergedError(f"{stiff}; reset them")
        if restarting:
            for i in np.flatnonzero(restart):
                self._reset_arrays(i)
                if evaluated:
                    self._evaluate_row(i)
        if not evaluated:
            self._evaluate()
        self.elapsed += 1
        rewards = self.OUT["reward"].copy()
        terminated = self.OUT["termination"] != records.NOT_DONE
        truncated = (self.elapsed >= self.max_episode_steps if self.max_episode_steps is not None
                     else np.zeros(self.num_envs, dtype=bool))
        if restarting:
            self.elapsed[restart] = 0
            rewards[restart] = 0.0
            terminated &= ~restart
            truncated &= ~restart
        return restart, rewards, terminated, truncated

    def restart(self, i: SupportsIndex) -> None:
        """Start the next episode of sub-env ``i`` now (its generator draws the new state)."""
        self._reset_arrays(i)
        self._evaluate_row(i)
        self.elapsed[i] = 0

    def _reset_same_step(self, done: np.ndarray, terminated: np.ndarray) -> dict[str, Any]:
        """SAME_STEP: the finished sub-envs' last step into final_obs/final_info, then reset
        them and put their reset info at the top level."""
        final_info = self._gather(done, np.zeros_like(done), terminated)
        final_obs = np.full(self.num_envs, None, dtype=object)
        for i in np.flatnonzero(done):
            final_obs[i] = self.OBS[i].copy()
            self.restart(i)
        infos = self._gather(~done, done, np.zeros_like(done))
        infos["final_obs"], infos["_final_obs"] = final_obs, done.copy()
        infos["final_info"], infos["_final_info"] = final_info, done.copy()
        return infos

    def _gather(self, stepped: np.ndarray, reset: np.ndarray, terminated: np.ndarray) -> dict[str, Any]:
        """Gymnasium's batched info: the step info of the ``stepped`` sub-envs (with the
        termination reason where ``terminated``), the reset info of the ``reset`` ones; each
        key's values (zeros elsewhere) with its mask under ``_key``, keys no sub-env has left out."""
        m, out = self.model, self.OUT
        infos: dict[str, Any] = {}
        for key in m.step_keys:
            infos[key] = np.where(stepped, out[key], 0.0)
            infos[f"_{key}"] = stepped.copy()
        for key in m.reset_keys:
            infos[key][reset] = out[key][reset]
            infos[f"_{key}"][reset] = True
        has = stepped | reset
        infos[SLOSH_KEY] = np.where(has[:, None], self.SLOSH, 0.0)
        infos[f"_{SLOSH_KEY}"] = has.copy()
        ended = terminated & stepped
        if ended.any():
            names = np.full(self.num_envs, None, dtype=object)
            for i in np.flatnonzero(ended):
                names[i] = records.TERMINATIONS[int(out["termination"][i])]
            infos[TERMINATION_KEY], infos[f"_{TERMINATION_KEY}"] = names, ended.copy()
        for key in [k for k in infos if k.startswith("_") and not infos[k].any()]:
            del infos[key], infos[key[1:]]
        return infos

    def _reset_arrays(self, i: SupportsIndex) -> None:
        rng = self._rngs[i]
        assert rng is not None, "reset() seeds every sub-env's generator before any sub-env is reset"
        self.model.reset_arrays(rng, self.P[i], self.X[i], self.U[i], self.EP[i], self.A[i])

    def episode_steps(self) -> np.ndarray:
        """Env steps since each sub-env's last reset."""
        return self.EP["step"].astype(np.int64)

    def _evaluate_row(self, i: SupportsIndex) -> None:
        m = self.model
        K.evaluate(self.P[i], m.ip, self.X[i], self.U[i], self.EP[i], self.A[i], m.constants, m.agent_thr, m.rest,
                   self.OBS[i], self.OUT[i], self.SLOSH[i], self._scratch[i, -K.eval_work_size(m.ip):])

    def _evaluate(self) -> None:
        m = self.model
        self._evaluate_all(self.P, m.ip, self.X, self.U, self.EP, self.A, m.constants, m.agent_thr, m.rest,
                           self.OBS, self.OUT, self.SLOSH, self._scratch)

