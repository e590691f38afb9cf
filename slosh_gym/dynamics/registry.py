"""The effector types of the compiled core, in the order of their blocks in p, x, w and u.

Each type is one module, in the spirit of Basilisk's ``StateEffector`` / ``DynamicEffector``:

* its blocks: ``P_SIZE``, ``X_SIZE`` integrated and ``C_SIZE`` carried states, ``W_SIZE`` scratch,
  ``U_SIZE`` inputs (offsets: ``layout``);
* its config section: ``CONFIG_FIELD`` (the key in the spacecraft schema), ``CONFIG`` (a frozen
  dataclass), ``parse_config(path, entry)`` (checks every field, errors name ``path.field``),
  optionally ``config_entry`` (schema names that differ from the dataclass's); ``link`` and
  ``pack`` put one entry into its blocks;
* its roles: ``TANK_FED`` (its mass is a share of its linked tank's propellant: then ``X_MASS``,
  ``W_MOTION``, ``P_ANCHOR``), ``PROPELLANT_SOURCE`` (the tanks: exactly one type), ``INPUT``
  and ``INPUT_BOUNDS`` (an actuated type: the keyword of ``Spacecraft.set_inputs``);
* its compiled hooks, each optional, all with one signature shape per hook: ``mass_props``,
  ``system_terms`` (back-substitution contributions), ``derivatives``, ``momentum_terms``
  (energy and momentum), ``post_step``, ``limit_input``; a dynamic effector has ``contributions``
  (and ``flow``, ``nozzle`` when it draws propellant);
* its inspection: ``X_VIEW`` (what ``Spacecraft.effector_blocks`` shows), ``VIEWS`` (functions
  of (p, x, rows) offered as ``Spacecraft.<name>()``), ``step_error`` (a step-size check).

``equations`` runs the hooks through loops generated from this tuple (``assembly``; regenerate
with ``python -m slosh_gym.dynamics.generate_assembly`` after a change here or in a type's set of
hooks); ``config``, ``spacecraft`` and ``validation.basilisk`` read the tuple, so no other file
lists the types. What adding a type touches:

* a passive effector (no input): its module in ``slosh_gym/dynamics/`` (blocks, config section,
  hooks; the toy of the contract test is 77 lines), its name on the import line and one line in
  ``EFFECTORS`` below, the regenerated ``assembly.py`` (generated, not edited: ~5 lines per
  hook), and, to cross-check it against Basilisk, its builder in
  ``slosh_gym/validation/builders.py`` (one function and one ``BUILDERS`` line; ``validate``
  refuses a config with entries of a type that has none) and its section of
  ``docs/spacecraft_schema.md``;
* an actuated effector: the same, with ``U_SIZE``, ``INPUT`` and ``limit_input`` or
  ``contributions`` in its module, and its entry in the env's action table
  (``slosh_gym/envs/action.py``) for an agent to drive it.

``tests/dynamics/test_effector_contract.py`` plugs a toy effector in this way and checks the
generated file is current. The type indices below are for Python callers (envs, tests).
"""

from __future__ import annotations

from collections.abc import Sequence
from types import ModuleType

from slosh_gym.dynamics import pendulum, reaction_wheel, spring_mass, tank, thruster

EFFECTORS = (
    pendulum,
    tank,
    thruster,
    spring_mass,
    reaction_wheel,
)
# type indices, as the compiled code reads the tables with them (numba: compile-time constants)
PENDULUM = EFFECTORS.index(pendulum)
TANK = EFFECTORS.index(tank)
THRUSTER = EFFECTORS.index(thruster)
SPRING_MASS = EFFECTORS.index(spring_mass)
REACTION_WHEEL = EFFECTORS.index(reaction_wheel)


def source_type(types: Sequence[ModuleType] = EFFECTORS) -> int:
    """Index of the one type that holds the propellant (``PROPELLANT_SOURCE``: the tanks)."""
    found = [t for t, kind in enumerate(types) if getattr(kind, "PROPELLANT_SOURCE", False)]
    if len(found) != 1:
        raise ValueError(f"registry: exactly one effector type must be the PROPELLANT_SOURCE (found {len(found)})")
    return found[0]
