"""``slosh: false`` replays the sloshing vehicle's episode: one seed, one set of draws."""

from __future__ import annotations

import numpy as np
import pytest

from slosh_gym.dynamics import layout as L
from slosh_gym.dynamics.registry import THRUSTER
from slosh_gym.dynamics.thruster import P_THR_FMAX
from slosh_gym.envs import BurnEnv, PointingEnv, records
from slosh_gym.envs import kernels as K


def _episode_start(env: PointingEnv) -> dict[str, np.ndarray]:
    sc, m = env.spacecraft, env.model
    thrust = sc.p[L.table(m.ip, THRUSTER)[:, L.ROW_P] + P_THR_FMAX]
    # every episode value but the CoM velocities, which include the swinging slosh masses' share
    episode = np.concatenate([np.ravel(env._ep[name]) for name in records.EPISODE.names
                              if name not in records.SLOSH_DEPENDENT_EPISODE_FIELDS])
    return {"obs": env._obs.copy(), "attitude": sc.x[L.X_SIGMA_BN:L.X_OMEGA_BN_B + 3].copy(),
            "episode": episode, "hub": sc.p[:L.P_HUB_SIZE].copy(), "thrust": np.array(thrust),
            "propellant": np.array([K.propellant_total(sc.p, m.ip, sc.x)])}


@pytest.mark.parametrize("env_cls,spacecraft", [(PointingEnv, None), (BurnEnv, None), (BurnEnv, "kick_stage")])
def test_rigid_equivalent_draws_the_same_episodes(env_cls: type[PointingEnv], spacecraft: str | None) -> None:
    sloshing = env_cls(spacecraft=spacecraft)
    rigid = env_cls(spacecraft=spacecraft, slosh=False)
    assert rigid.model.n_pend == sloshing.model.n_pend > 0
    assert all(pc.locked for pc in rigid.model.spacecraft_config.pendulums)
    for k in range(3):  # seeded once: the streams must stay aligned from episode to episode
        sloshing.reset(seed=7 if k == 0 else None)
        rigid.reset(seed=7 if k == 0 else None)
        a, b = _episode_start(sloshing), _episode_start(rigid)
        for key in a:
            np.testing.assert_allclose(a[key], b[key], rtol=1e-12, atol=1e-12, err_msg=key)
