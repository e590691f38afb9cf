"""Run in a fresh process by ``test_effector_contract``: plugs ``ballast_effector`` into a copy of
the registry (one line), generates the core's per-type loops for it, and prints as JSON what the
test checks (mass properties, energy and momentum, the trajectory against the same mass folded
into the hub). Run with NUMBA_DISABLE_JIT=1: the toy registry's kernels are not compiled or cached.

    python -m tests.dynamics.ballast_probe OUT_DIR
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from slosh_gym.dynamics import registry
from tests.dynamics import ballast_effector

BALLAST = {"name": "ballast", "mass": 50.0, "r_B": [0.8, -0.6, 0.4]}
DT, STEPS = 1e-3, 400


def plug_in(out_dir: Path) -> None:
    """The registry with the ballast appended, and ``assembly`` generated for it."""
    registry.EFFECTORS = (*registry.EFFECTORS, ballast_effector)
    from slosh_gym.dynamics.generate_assembly import generate

    path = out_dir / "assembly.py"
    path.write_text(generate(registry.EFFECTORS))
    spec = importlib.util.spec_from_file_location("slosh_gym.dynamics.assembly", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)


def folded(cfg: dict[str, Any]) -> dict[str, Any]:
    """The same vehicle with the ballast made part of the hub (mass, CoM, inertia about the new CoM)."""
    hub = cfg["hub"]
    m_h, c_h, i_h = hub["mass"], np.array(hub["r_BcB_B"]), np.array(hub["I_hub_Bc"], float)
    m_b, r_b = BALLAST["mass"], np.array(BALLAST["r_B"])
    eye = np.eye(3)
    i_b = i_h + m_h * (c_h @ c_h * eye - np.outer(c_h, c_h)) + m_b * (r_b @ r_b * eye - np.outer(r_b, r_b))
    m = m_h + m_b
    c = (m_h * c_h + m_b * r_b) / m
    i_c = i_b - m * (c @ c * eye - np.outer(c, c))
    return {**cfg, "hub": {"mass": m, "r_BcB_B": c.tolist(), "I_hub_Bc": i_c.tolist()}}


def main(out_dir: Path) -> dict[str, Any]:
    plug_in(out_dir)
    from slosh_gym.config import load_spacecraft_config, to_dict
    from slosh_gym.spacecraft import Spacecraft

    base = to_dict(load_spacecraft_config("memo_test_case"))
    with_ballast = Spacecraft({**base, "ballasts": [BALLAST]})
    without = Spacecraft(base)
    hub_only = Spacecraft(folded(base))
    mp, mp0 = with_ballast.mass_properties(), without.mass_properties()
    e0 = with_ballast.energy_momentum()
    with_ballast.step(DT, STEPS)
    hub_only.step(DT, STEPS)
    without.step(DT, STEPS)
    try:
        Spacecraft({**base, "ballasts": [{**BALLAST, "mass": -1.0}]})
        error = ""
    except ValueError as exc:
        error = str(exc)
    e1 = with_ballast.energy_momentum()
    s0 = mp0["mass"] * mp0["r_CB_B"]
    return {
        "ballasts": [c.name for c in with_ballast.config.ballasts],
        "d_mass": mp["mass"] - mp0["mass"],
        "d_first_moment": (mp["mass"] * mp["r_CB_B"] - s0).tolist(),
        "d_I_sc_B": (mp["I_sc_B"] - mp0["I_sc_B"]).tolist(),
        "energy_momentum": {k: [np.atleast_1d(e0[k]).tolist(), np.atleast_1d(e1[k]).tolist()]
                            for k in ("orb_energy", "rot_energy", "orb_ang_mom_N", "rot_ang_mom_C_N", "lin_mom_N")},
        "x": with_ballast.x.tolist(),
        "x_folded": hub_only.x.tolist(),
        "x_without": without.x.tolist(),
        "config_error": error,
    }


if __name__ == "__main__":
    print(json.dumps(main(Path(sys.argv[1]))))
