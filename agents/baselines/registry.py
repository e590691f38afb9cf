"""The classical baselines by name (``BASELINES``) and from a policy spec (``baseline:NAME[@GAINS]``).

Each is imported when it is made, so that the registry costs no import of its module.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import Any

from agents.baselines.mrp import MRPFeedback, load_gains

# baseline name -> (module, class, gains it forces); gains default to the shipped set of that name
BASELINES: dict[str, tuple[str, str, dict[str, Any]]] = {
    "mrp_pd": ("agents.baselines.mrp", "MRPFeedback", {}),
    "mrp_pd_thrusters": ("agents.baselines.mrp", "MRPFeedback", {"thrusters": True}),
    "mrp_pd_ff": ("agents.baselines.thrust", "ShapedThrustBaseline", {"feedforward": True, "shaper": "none"}),
    "mrp_pd_ff_zv": ("agents.baselines.thrust", "ShapedThrustBaseline", {"feedforward": True, "shaper": "zv"}),
    "mrp_pd_ff_zvd": ("agents.baselines.thrust", "ShapedThrustBaseline", {"feedforward": True, "shaper": "zvd"}),
    "eigenaxis_slew": ("agents.baselines.slew", "EigenaxisSlew", {}),
    "anc": ("agents.baselines.nutation", "NutationControl", {}),
}


def make_baseline(name: str = "mrp_pd", gains: str | Path | dict[str, Any] | None = None) -> MRPFeedback:
    """A baseline of ``BASELINES`` by name; gains from a YAML path, a shipped gain set's name or a
    dict (default: the shipped gain set of that name, configs/baselines/<name>.yaml)."""
    if name not in BASELINES:
        raise ValueError(f"baseline: must be one of {sorted(BASELINES)} (got {name!r})")
    module, cls, forced = BASELINES[name]
    g = {**load_gains(gains if gains is not None else name), **forced}
    return getattr(importlib.import_module(module), cls)(g, name=name)


def baseline_from_spec(spec: str) -> MRPFeedback:
    """The baseline of a policy spec ``baseline:NAME[@GAINS]`` (GAINS: a YAML path or a shipped gain
    set's name; default: the shipped gain set of NAME)."""
    if not spec.startswith("baseline:"):
        raise ValueError(f"baseline spec: must be 'baseline:NAME[@GAINS]' (got {spec!r})")
    name, _, gains = spec[len("baseline:"):].partition("@")
    return make_baseline(name, gains or None)
