"""Cross-validation of slosh_gym against Basilisk 2.12, the reference implementation of the memos.

Basilisk is an optional test dependency (``pip install 'slosh-gym[validate]'``); it is only
imported when a scenario is actually run, so this package imports without it.

* ``scenarios``: the built-in scenarios (slosh_gym config dicts + duration, dt, throttles);
* ``basilisk``: the translator of a config into Basilisk objects, one builder per effector type
  (``builders``) around the record of the translated scenario (``basilisk_model``);
* ``run``: both simulators run and sampled alike, ``validate``, the documented differences a
  config triggers;
* ``derivatives``: both equations of motion at one state, the differences term by term;
* ``origin``: invariance under moving the body origin B;
* ``compare``: the per-quantity agreement metrics and the agreement table;
* ``cli``: ``slosh-gym validate`` (built-in scenarios or your own spacecraft config).
"""

from slosh_gym.validation.basilisk import INSTALL_HINT, basilisk_available, require_basilisk
from slosh_gym.validation.compare import Comparison, Trajectory, compare_trajectories, format_table

__all__ = [
    "INSTALL_HINT",
    "Comparison",
    "Trajectory",
    "basilisk_available",
    "compare_trajectories",
    "format_table",
    "require_basilisk",
]
