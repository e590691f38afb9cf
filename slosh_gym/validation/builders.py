"""One Basilisk 2.12 builder per effector type, looked up by its module (``BUILDERS``).

``basilisk.build_basilisk`` runs the builders of the registry's types by ``stage`` (then in the
registry's order): a builder's ``build`` puts its config section's Basilisk objects on the
spacecraft (and any task models, by rank), its ``initialize`` writes the states Basilisk does not
take as inputs after ``InitializeSimulation``. Adding an effector type to the cross-check: its
builder here and one ``BUILDERS`` line. The translation of each type is tabulated in
``basilisk``'s docstring.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from types import ModuleType
from typing import Any

import numpy as np

from slosh_gym.dynamics import pendulum, reaction_wheel, spring_mass, tank, thruster
from slosh_gym.validation.basilisk_model import BasiliskModel, BuildInputs, col, frame_with_z, tank_axis_k3

BASILISK_TANK_MODELS = {
    "constant_volume": "FuelTankModelConstantVolume",
    "constant_density": "FuelTankModelConstantDensity",
    "emptying": "FuelTankModelEmptying",
    "uniform_burn": "FuelTankModelUniformBurn",
    "centrifugal_burn": "FuelTankModelCentrifugalBurn",
}
# task ranks: commands are read before the spacecraft integrates (a command at T acts from T)
RANK_THRUSTERS = 0
RANK_WHEELS = 1
RANK_TANKS = 2


@dataclass(frozen=True)
class Builder:
    """``build(model, inputs)`` after every builder of a lower ``stage`` (a slosh particle needs
    its tank, a thruster set its feeding tank); ``initialize(model)`` after initialisation."""

    stage: int
    build: Callable[[BasiliskModel, BuildInputs], None]
    initialize: Callable[[BasiliskModel], None] | None = None


def tank_index(model: BasiliskModel) -> dict[str, int]:
    return {t.name: i for i, t in enumerate(model.cfg.tanks)}


def build_tanks(model: BasiliskModel, inputs: BuildInputs) -> None:
    """``fuelTank.FuelTank`` + ``FuelTankModel<Model>`` per tank; propMassInit = capacity
    (Basilisk's "full" reference), the mass state is set to propellant_mass after initialisation;
    T's z axis = the model axis k3 (setDcm_TB)."""
    from Basilisk.simulation import fuelTank

    for i, tc in enumerate(model.cfg.tanks):
        tm = getattr(fuelTank, BASILISK_TANK_MODELS[tc.model])()
        tm.propMassInit = tc.capacity  # the "full" reference of the density / fill fraction
        tm.maxFuelMass = tc.capacity
        tm.r_TcT_TInit = col([0.0, 0.0, 0.0])
        tm.radiusTankInit = tc.radius
        if tc.model in tank.CYLINDER_MODELS:
            tm.lengthTank = tc.length  # full length (the memo's h is half of it)
        fuel_tank = fuelTank.FuelTank()
        fuel_tank.ModelTag = f"tank_{tc.name}"
        fuel_tank.setTankModel(tm)
        fuel_tank.setR_TB_B(list(tc.r_TB_B))
        fuel_tank.setDcm_TB(frame_with_z(tank_axis_k3(tc.model, tc.axis)).tolist())
        fuel_tank.setUpdateOnly(model.cfg.depletion == "update_only")
        fuel_tank.setNameOfMassState(f"fuelTankMass_{i}")
        model.tanks.append(fuel_tank)
        model.tank_models.append(tm)
        model.task_models.append((RANK_TANKS, fuel_tank))


def attach_tanks(model: BasiliskModel, inputs: BuildInputs) -> None:
    """The tanks on the spacecraft, after their thruster sets and before their slosh particles."""
    for fuel_tank in model.tanks:
        model.sc.addStateEffector(fuel_tank)


def initialize_tanks(model: BasiliskModel) -> None:
    for fuel_tank, tc in zip(model.tanks, model.cfg.tanks, strict=True):
        model.set_state(fuel_tank.getNameOfMassState(), [tc.propellant_mass])


def build_thrusters(model: BasiliskModel, inputs: BuildInputs) -> None:
    """One ``ThrusterDynamicEffector`` per feeding tank (``addThrusterSet``); a constant throttle u
    is MaxThrust = u F_max, fired from t = 0 (its on-time command outlasts the run)."""
    from Basilisk.architecture import messaging
    from Basilisk.simulation import thrusterDynamicEffector
    from Basilisk.utilities import simIncludeThruster

    cfg = model.cfg
    options = inputs.options
    jet = (cfg.depletion == "fully_coupled") if options.thruster_jet_terms is None else options.thruster_jet_terms
    by_tank: dict[int, list[int]] = {}
    index = tank_index(model)
    for k, th in enumerate(cfg.thrusters):
        by_tank.setdefault(index[th.tank], []).append(k)
    for i, ks in by_tank.items():
        factory = simIncludeThruster.thrusterFactory()  # one factory per set: it adds all it made
        eff = thrusterDynamicEffector.ThrusterDynamicEffector()
        eff.ModelTag = f"thrusters_{cfg.tanks[i].name}"
        on_times = []
        for k in ks:
            th = cfg.thrusters[k]
            u = float(inputs.throttle[k])
            thr = factory.create(
                "Blank_Thruster", list(th.r_ThB_B), list(th.direction),
                MaxThrust=(u if u > 0.0 else 1.0) * th.max_thrust, steadyIsp=th.isp,
                areaNozzle=th.nozzle_area, MinOnTime=0.0,
            )
            thr.updateOnly = not jet
            on_times.append(inputs.duration + 1000.0 if u > 0.0 else 0.0)
        factory.addToSpacecraft(eff.ModelTag, eff, model.sc)
        model.tanks[i].addThrusterSet(eff)
        cmd = messaging.THRArrayOnTimeCmdMsgPayload()
        cmd.OnTimeRequest = on_times
        msg = messaging.THRArrayOnTimeCmdMsg().write(cmd)
        eff.cmdsInMsg.subscribeTo(msg)
        model.thruster_sets[i] = eff
        model.command_msgs[i] = msg
        model.keep.append(cmd)
        model.task_models.append((RANK_THRUSTERS, eff))


def refuse_locked(model: BasiliskModel, section: str) -> None:
    """Basilisk has no locked slosh mass: refuse a config with one."""
    locked = [j for j, mass in enumerate(getattr(model.cfg, section)) if mass.locked]
    if locked:
        raise ValueError(f"{section}[{locked[0]}].locked: Basilisk has no locked slosh mass; compare the "
                         "sloshing spacecraft")


def add_slosh_particle(model: BasiliskModel, particle: Any, tank_name: str | None) -> Any:
    """A slosh mass (pendulum or spring mass) on the spacecraft, part of its tank's propellant
    if it has one (the tank was added before it, as Basilisk requires)."""
    if tank_name is not None:
        model.tanks[tank_index(model)[tank_name]].pushFuelSloshParticle(particle)
    model.sc.addStateEffector(particle)
    return particle


def build_pendulums(model: BasiliskModel, inputs: BuildInputs) -> None:
    """``sphericalPendulum.SphericalPendulum`` per pendulum (pendulumRadius, d, D in P0
    components, pHat_0k, massInit, phiDotInit, thetaDotInit); ``.tank``: ``pushFuelSloshParticle``."""
    from Basilisk.simulation import sphericalPendulum

    refuse_locked(model, pendulum.CONFIG_FIELD)
    for j, pc in enumerate(model.cfg.pendulums):
        po = sphericalPendulum.SphericalPendulum()
        po.ModelTag = f"pendulum_{pc.name}"
        po.pendulumRadius = pc.length
        po.d = col(pc.d)
        po.D = [list(r) for r in pc.damping]  # P0 components, as in the config
        po.massInit = pc.mass
        po.phiDotInit = pc.phi_dot
        po.thetaDotInit = pc.theta_dot
        po.pHat_01 = col(pc.pHat_0[0])
        po.pHat_02 = col(pc.pHat_0[1])
        po.pHat_03 = col(pc.pHat_0[2])
        po.nameOfPhiState = f"slosh_phi_{j}"
        po.nameOfThetaState = f"slosh_theta_{j}"
        po.nameOfPhiDotState = f"slosh_phiDot_{j}"
        po.nameOfThetaDotState = f"slosh_thetaDot_{j}"
        po.nameOfMassState = f"slosh_mass_{j}"
        model.pendulums.append(add_slosh_particle(model, po, pc.tank))


def initialize_pendulums(model: BasiliskModel) -> None:
    """phi, theta written to the states (Basilisk has no public initial angles)."""
    for po, pc in zip(model.pendulums, model.cfg.pendulums, strict=True):
        model.set_state(po.nameOfPhiState, [pc.phi])
        model.set_state(po.nameOfThetaState, [pc.theta])


def build_spring_masses(model: BasiliskModel, inputs: BuildInputs) -> None:
    """``linearSpringMassDamper.LinearSpringMassDamper`` per spring mass (k, c, r_PB_B, pHat_B,
    rhoInit, rhoDotInit, massInit); ``.tank`` as for pendulums. Only fixed k and c translate."""
    from Basilisk.simulation import linearSpringMassDamper

    refuse_locked(model, spring_mass.CONFIG_FIELD)
    for j, smc in enumerate(model.cfg.spring_masses):
        if smc.stiffness_scaling != "fixed":
            raise ValueError(f"spring_masses[{j}].stiffness_scaling: Basilisk's linearSpringMassDamper keeps k and c "
                             f"fixed; only 'fixed' can be cross-checked (got {smc.stiffness_scaling!r})")
        smd = linearSpringMassDamper.LinearSpringMassDamper()
        smd.ModelTag = f"spring_mass_{smc.name}"
        smd.k = smc.stiffness
        smd.c = smc.damping
        smd.r_PB_B = col(smc.r_PB_B)
        smd.pHat_B = col(smc.direction)
        smd.rhoInit = smc.rho
        smd.rhoDotInit = smc.rho_dot
        smd.massInit = smc.mass
        smd.nameOfRhoState = f"spring_rho_{j}"
        smd.nameOfRhoDotState = f"spring_rhoDot_{j}"
        smd.nameOfMassState = f"spring_mass_{j}"
        model.spring_masses.append(add_slosh_particle(model, smd, smc.tank))


def build_wheels(model: BasiliskModel, inputs: BuildInputs) -> None:
    """The wheels as one ``ReactionWheelStateEffector`` with a BalancedWheels ``RWConfigPayload``
    per wheel (gsHat_B, Js, u_max, Omega_max, cViscous, fCoulomb, Omega; Stribeck off), commanded
    constant motor torques from t = 0 through its ``rwMotorCmdInMsg``."""
    from Basilisk.architecture import messaging
    from Basilisk.simulation import reactionWheelStateEffector

    wheels = model.cfg.reaction_wheels
    if not wheels:
        return
    torque = np.zeros(len(wheels)) if inputs.wheel_torque is None else np.asarray(inputs.wheel_torque, float)
    if torque.shape != (len(wheels),) or not np.all(np.isfinite(torque)):
        raise ValueError(f"wheel_torque: need {len(wheels)} finite values (got {torque.tolist()})")
    eff = reactionWheelStateEffector.ReactionWheelStateEffector()
    eff.ModelTag = "reaction_wheels"
    for rwc in wheels:
        rw = reactionWheelStateEffector.RWConfigPayload()
        rw.gsHat_B = col(rwc.spin_axis)
        frame = frame_with_z(np.asarray(rwc.spin_axis))  # w2, w3: only used by jitter models
        rw.w2Hat0_B = col(frame[0])
        rw.w3Hat0_B = col(frame[1])
        rw.rWB_B = col([0.0, 0.0, 0.0])  # balanced wheels: position and mass have no effect
        rw.Js = rwc.spin_inertia
        rw.u_max = rwc.max_torque
        rw.Omega_max = rwc.max_speed
        rw.Omega = rwc.speed
        rw.cViscous = rwc.viscous_friction
        rw.fCoulomb = rwc.coulomb_friction
        rw.betaStatic = -1.0  # no Stribeck friction
        rw.RWModel = messaging.BalancedWheels
        eff.addReactionWheel(rw)
        model.keep.append(rw)
    cmd = messaging.ArrayMotorTorqueMsgPayload()
    cmd.motorTorque = [float(t) for t in torque]
    msg = messaging.ArrayMotorTorqueMsg().write(cmd)
    eff.rwMotorCmdInMsg.subscribeTo(msg)
    model.keep.extend([cmd, msg])
    model.sc.addStateEffector(eff)
    model.wheels = eff
    model.task_models.append((RANK_WHEELS, eff))


# stages: 0 the tanks, 1 the thruster sets they feed, then the tanks on the spacecraft (2) before
# the slosh particles that are their propellant and the other state effectors (3)
BUILDERS: dict[ModuleType, tuple[Builder, ...]] = {
    pendulum: (Builder(3, build_pendulums, initialize_pendulums),),
    tank: (Builder(0, build_tanks, initialize_tanks), Builder(2, attach_tanks)),
    thruster: (Builder(1, build_thrusters),),
    spring_mass: (Builder(3, build_spring_masses),),
    reaction_wheel: (Builder(3, build_wheels),),
}
