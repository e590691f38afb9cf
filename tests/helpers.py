"""Shared helpers for the physics tests."""

from __future__ import annotations

import copy
from typing import Any

from slosh_gym.config import load_spacecraft_config, to_dict
from slosh_gym.simulate import relative_change
from slosh_gym.spacecraft import Spacecraft

QUANTITIES = ("orb_energy", "rot_energy", "orb_ang_mom_N", "rot_ang_mom_C_N")


def memo_case(**changes: Any) -> dict[str, Any]:
    """The memo 000 test case as a dict, with top-level keys replaced."""
    cfg = to_dict(load_spacecraft_config("memo_test_case"))
    cfg = copy.deepcopy(cfg)
    cfg.update(changes)
    return cfg


def relative_drift(before: dict[str, Any], after: dict[str, Any]) -> dict[str, float]:
    """Max over components of |after - before| / |before| for each conserved quantity
    (``slosh_gym.simulate.relative_change``, without lin_mom_N)."""
    drift = relative_change(before, after)
    return {key: drift[key] for key in QUANTITIES}


def run_drift(config: Any, dt: float, duration: float, record: int = 0) -> tuple[dict[str, float], Spacecraft]:
    """Integrate with zero input; the worst drift seen at ``record`` evenly spaced checkpoints
    (or only at the end when record == 0)."""
    sc = Spacecraft(config)
    e0 = sc.energy_momentum()
    n = int(round(duration / dt))
    chunks = [n] if record == 0 else [n // record] * record
    worst = {k: 0.0 for k in QUANTITIES}
    for c in chunks:
        sc.step(dt, c)
        d = relative_drift(e0, sc.energy_momentum())
        worst = {k: max(worst[k], d[k]) for k in QUANTITIES}
    return worst, sc
