"""Translate a slosh_gym spacecraft config into Basilisk 2.12 and run both simulators.

Basilisk (``pip install 'slosh-gym[validate]'``) is the reference implementation of the two
memos. It is a test/validation dependency only: it is imported lazily inside the functions
here, so ``import slosh_gym.validation`` works without it.

The translation (one config -> the same scenario in both simulators):

=========================  =================================================================
slosh_gym                  Basilisk 2.12 (``Basilisk.simulation``)
=========================  =================================================================
hub                        ``spacecraft.Spacecraft().hub`` (mHub, r_BcB_B, IHubPntBc_B)
initial_state              sigma/omega init; r_BN_N, v_BN_N are written to the hub states
                           after initialisation (Basilisk's inputs are the system CoM's)
pendulums[j]               ``sphericalPendulum.SphericalPendulum`` (pendulumRadius, d, D in
                           P0 components, pHat_0k, massInit, phiDotInit, thetaDotInit);
                           phi, theta are written to the states (Basilisk has no public init)
pendulums[j].tank          ``FuelTank.pushFuelSloshParticle`` (added after its tank)
spring_masses[j]           ``linearSpringMassDamper.LinearSpringMassDamper`` (k, c, r_PB_B,
                           pHat_B, rhoInit, rhoDotInit, massInit); ``.tank`` as for pendulums
reaction_wheels            one ``ReactionWheelStateEffector`` with a BalancedWheels
                           ``RWConfigPayload`` per wheel (gsHat_B, Js, u_max, Omega_max,
                           cViscous, fCoulomb, Omega; Stribeck off); constant motor torques
                           from t = 0 through its ``rwMotorCmdInMsg``
tanks[i]                   ``fuelTank.FuelTank`` + ``FuelTankModel<Model>``; propMassInit =
                           capacity (Basilisk's "full" reference), the mass state is then set
                           to propellant_mass; T's z axis = the model axis k3 (setDcm_TB)
thrusters feeding tank i   one ``ThrusterDynamicEffector`` per tank (``addThrusterSet``);
                           a constant throttle u is MaxThrust = u F_max, fired from t = 0
depletion                  ``FuelTank.setUpdateOnly`` (and, by default, each thruster's
                           ``updateOnly`` flag; see ``thruster_jet_terms``)
=========================  =================================================================

Each effector type's part is its builder in ``builders`` (``BUILDERS``, looked up through the
registry). Both run fixed-step RK4 at the same step. slosh_gym's rule that an empty tank gives no thrust
(docs/physics.md, "Errata of the memos") is emulated in Basilisk -- which keeps thrusting after
burnout -- by a small module that commands the thrusters of an empty tank off at the next task
tick.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from slosh_gym.config import SpacecraftConfig, load_spacecraft_config
from slosh_gym.dynamics.registry import EFFECTORS
from slosh_gym.validation.basilisk_model import (
    INSTALL_HINT,
    BasiliskModel,
    BasiliskOptions,
    BuildInputs,
    basilisk_available,
    col,
    require_basilisk,
)
from slosh_gym.validation.builders import BUILDERS, Builder
from slosh_gym.validation.compare import mrp_to_dcm_np

__all__ = ["INSTALL_HINT", "BasiliskModel", "BasiliskOptions", "basilisk_available", "build_basilisk",
           "require_basilisk", "tank_propellant"]

# a tank counts as empty for the thrust cut-off at or below this much propellant [kg]
EMPTY_TANK_KG = 1e-6


def builders(cfg: SpacecraftConfig) -> list[Builder]:
    """The builders of the registry's types, by stage (then in the registry's order); a config
    with entries of a type that has none cannot be cross-checked."""
    missing = [kind.CONFIG_FIELD for kind in EFFECTORS if kind not in BUILDERS and getattr(cfg, kind.CONFIG_FIELD)]
    if missing:
        raise ValueError(f"{missing[0]}: no Basilisk builder for this effector type (validation.builders.BUILDERS)")
    return sorted((b for kind in EFFECTORS for b in BUILDERS.get(kind, ())), key=lambda b: b.stage)


def build_basilisk(config: Any, dt: float, throttle: Sequence[float] | np.ndarray | None = None,
                   duration: float = 1e6, options: BasiliskOptions | None = None,
                   wheel_torque: Sequence[float] | None = None) -> BasiliskModel:
    """The Basilisk simulation of a slosh_gym config with constant throttles and wheel motor
    torques from t = 0, initialised (``InitializeSimulation``) and with every state equal to
    slosh_gym's x0."""
    require_basilisk()
    from Basilisk.architecture import bskLogging, messaging, sysModel
    from Basilisk.simulation import spacecraft
    from Basilisk.utilities import SimulationBaseClass, macros

    from slosh_gym.spacecraft import Spacecraft

    options = options or BasiliskOptions()
    cfg = load_spacecraft_config(config)
    n_thr = len(cfg.thrusters)
    throttle = np.zeros(n_thr) if throttle is None else np.asarray(throttle, float)
    if throttle.shape != (n_thr,) or np.any(throttle < 0.0) or np.any(throttle > 1.0):
        raise ValueError(f"throttle: need {n_thr} values in [0, 1] (got {throttle.tolist()})")
    bskLogging.setDefaultLogLevel(bskLogging.BSK_ERROR)

    sim = SimulationBaseClass.SimBaseClass()
    proc = sim.CreateNewProcess("dynProcess")
    if abs(macros.sec2nano(dt) * 1e-9 - dt) > 1e-15 * max(1.0, dt):
        raise ValueError(f"dt: must be a whole number of nanoseconds for Basilisk (got {dt!r})")
    proc.addTask(sim.CreateNewTask("dynTask", macros.sec2nano(dt)))
    sc = spacecraft.Spacecraft()
    sc.ModelTag = "slosh_gym_sc"
    model = BasiliskModel(sim=sim, sc=sc, dt=dt, cfg=cfg)

    hub = cfg.hub
    sc.hub.mHub = hub.mass
    sc.hub.r_BcB_B = col(hub.r_BcB_B)
    sc.hub.IHubPntBc_B = [list(r) for r in hub.I_hub_Bc]
    s0 = cfg.initial_state
    sc.hub.sigma_BNInit = col(s0.sigma_BN)
    sc.hub.omega_BN_BInit = col(s0.omega_BN_B)
    # the system CoM's position and velocity (Basilisk's inputs) from slosh_gym's own x0; the hub
    # states are overwritten with slosh_gym's r_BN_N, v_BN_N after initialisation anyway
    ref = Spacecraft(cfg)
    mp = ref.mass_properties()
    em = ref.energy_momentum()
    dcm_nb = mrp_to_dcm_np(np.asarray(s0.sigma_BN)).T
    sc.hub.r_CN_NInit = col(np.asarray(s0.r_BN_N) + dcm_nb @ mp["r_CB_B"])
    sc.hub.v_CN_NInit = col(em["lin_mom_N"] / mp["mass"])

    steps = builders(cfg)
    inputs = BuildInputs(throttle=throttle, wheel_torque=wheel_torque, duration=duration, options=options)
    for step in steps:
        step.build(model, inputs)

    # model order inside the task = call order: the cut-off module, the effectors' models by rank
    # (the thrusters read their commands, the wheels theirs, the tanks), the spacecraft
    # (integrates), then any loggers
    stop = options.stop_thrust_when_empty and bool(model.thruster_sets)
    if stop or options.damping_fixed_in_body:
        pre = _make_pre_tick_module(sysModel, messaging, model, stop, options.damping_fixed_in_body)
        sim.AddModelToTask("dynTask", pre)
        model.keep.append(pre)
    for _, task_model in sorted(model.task_models, key=lambda item: item[0]):
        sim.AddModelToTask("dynTask", task_model)
    sim.AddModelToTask("dynTask", sc)
    sim.InitializeSimulation()

    # every state exactly as slosh_gym's x0 (Basilisk's own initialisation put the hub at the
    # r_CN/v_CN conversion, the tanks full and the pendulum angles at zero)
    for step in steps:
        if step.initialize is not None:
            step.initialize(model)
    model.set_state("hubPosition", s0.r_BN_N)
    model.set_state("hubVelocity", s0.v_BN_N)
    model.set_state("hubSigma", s0.sigma_BN)
    model.set_state("hubOmega", s0.omega_BN_B)
    return model


def _make_pre_tick_module(sysModel: Any, messaging: Any, model: BasiliskModel, stop_thrust: bool,
                          damping_in_body: bool) -> Any:
    """A Python module run first in every task tick (before the thrusters and the spacecraft):

    * ``stop_thrust``: writes an all-zero on-time command to the thrusters of every tank whose
      propellant (own + slosh masses) is <= EMPTY_TANK_KG; read by the thrusters in the same
      tick, so their thrust is zero from the first RK stage of the next step on;
    * ``damping_in_body``: sets each pendulum's D to the configured B-frame damping matrix in its
      current P0 components (frame resets happen at the end of the previous step)."""
    cfg = model.cfg
    d_body = [np.asarray(pc.pHat_0).T @ np.asarray(pc.damping) @ np.asarray(pc.pHat_0) for pc in cfg.pendulums]

    class PreTick(sysModel.SysModel):
        def __init__(self) -> None:
            super().__init__()
            self.ModelTag = "slosh_gym_pre_tick"
            self.done: set[int] = set()

        def Reset(self, CurrentSimNanos: int) -> None:  # noqa: N802, N803 - Basilisk API
            self.done = set()

        def UpdateState(self, CurrentSimNanos: int) -> None:  # noqa: N802, N803 - Basilisk API
            if stop_thrust:
                for i, eff in model.thruster_sets.items():
                    if i not in self.done and tank_propellant(model, i) <= EMPTY_TANK_KG:
                        cmd = messaging.THRArrayOnTimeCmdMsgPayload()
                        cmd.OnTimeRequest = [0.0] * len(eff.thrusterData)
                        model.command_msgs[i].write(cmd, CurrentSimNanos)
                        model.keep.append(cmd)
                        self.done.add(i)
            if damping_in_body:
                for po, d_b in zip(model.pendulums, d_body, strict=True):
                    frame = np.array([np.array(getattr(po, f"pHat_0{k}"), float).ravel() for k in (1, 2, 3)])
                    po.D = (frame @ d_b @ frame.T).tolist()

    return PreTick()


def tank_propellant(model: BasiliskModel, i: int) -> float:
    """Tank i's propellant in Basilisk: its mass state plus its slosh particles' masses."""
    cfg = model.cfg
    total = float(model.state(model.tanks[i].getNameOfMassState())[0])
    name = cfg.tanks[i].name
    for j, pc in enumerate(cfg.pendulums):
        if pc.tank == name:
            total += float(model.state(model.pendulums[j].nameOfMassState)[0])
    return total
