"""Momentum desaturation of the reaction wheels with the RCS: the law (compiled, ``desaturate``,
one call per env step in ``slosh_gym.envs.kernels.step``) and its task constants.

Flight software unloads wheel momentum with thrusters (momentum management): when a wheel's
speed |Omega_k| / Omega_max,k reaches ``start_fraction`` the RCS torque

    L_rcs = -gain * H_w,    H_w = sum_k Js_k Omega_k gsHat_k   (wheel momentum relative to B, in B)

is commanded until every wheel is at or below ``stop_fraction`` (hysteresis). Each body axis
has a pair of RCS couples (+ and -: pure torque, no net force, so no delta-V), allocated once
from the nominal spacecraft (its CoM at the nominal fill, ``slosh_gym.allocation``): each
torque component L_i fires its couple at |L_i| / (the couple's torque), capped at full throttle. The torque the fired
thrusters give about the nominal CoM, L, is fed forward to the wheels, u_ff = G^+ L (G: the
spin axes as columns; the hub feels -G u); throttles, L and u_ff are scaled down together so
that no |u_ff,k| exceeds ``wheel_torque_fraction`` of wheel k's max torque (the rest is the
attitude controller's). So the RCS torque goes into the wheels and not into
the attitude: dH_w/dt = L, and the stored momentum decays. The agent's wheel commands add to
u_ff (the wheels' own torque limit clips the sum). What the fired thrusters really give differs
from L by the CoM's motion and the randomised thrust; the attitude controller absorbs it.
Null-space wheel momentum (G Js Omega = 0) is not unloaded: ``stop_fraction`` must exceed the
wheels' null-space speed fraction, or the desaturation never stops.
"""

from __future__ import annotations

import fnmatch

import numpy as np

from slosh_gym.allocation import nnls, rcs_torque_matrix
from slosh_gym.config import SpacecraftConfig
from slosh_gym.dynamics import thruster
from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.jit import jit
from slosh_gym.dynamics.layout import p_of, x_of
from slosh_gym.dynamics.reaction_wheel import P_RW_AXIS, P_RW_JS, P_RW_OMEGA_MAX, X_RW_OMEGA
from slosh_gym.dynamics.registry import REACTION_WHEEL, THRUSTER
from slosh_gym.envs.task import MAX_DESATURATION_THRUSTERS, DesaturationConfig

PURE_TORQUE_TOLERANCE = 1e-6  # a unit couple's torque off its axis and net force [N m, N]


def write_constants(tc: np.ndarray, d: DesaturationConfig, sc: SpacecraftConfig, engine: int,
                    thruster_u: np.ndarray, r_c: np.ndarray) -> None:
    """The law's constants into the task constants ``tc`` (its wheel fields already written;
    ``thruster_u``: each thruster's throttle offset in u; ``r_c``: the nominal CoM in B [m]);
    ``ValueError`` naming the field when the spacecraft cannot unload its wheels."""
    if not d.enabled:
        return
    names = [t.name for t in sc.thrusters]
    fired = [k for k, n in enumerate(names) if fnmatch.fnmatchcase(n, d.thrusters)]
    if not 0 < len(fired) <= MAX_DESATURATION_THRUSTERS:
        raise ValueError(f"task.desaturation.thrusters: must match 1 to {MAX_DESATURATION_THRUSTERS} thrusters "
                         f"of {sc.name!r} {names} (got {d.thrusters!r}: {len(fired)})")
    if engine in fired:
        raise ValueError(f"task.desaturation.thrusters: must not match the burn engine {names[engine]!r} "
                         f"(got {d.thrusters!r})")
    thrusters = [sc.thrusters[k] for k in fired]
    B = rcs_torque_matrix(thrusters, r_c)
    force = np.array([t.max_thrust * np.asarray(t.direction, dtype=float) for t in thrusters]).T
    n = len(fired)
    for i in range(3):
        for s, sign in enumerate((1.0, -1.0)):
            target = np.concatenate([sign * np.eye(3)[i], np.zeros(3)])  # unit torque, no net force
            c = nnls(np.vstack([B, force]), target)
            if c.max(initial=0.0) <= 0.0 or np.linalg.norm(np.vstack([B, force]) @ c - target) > PURE_TORQUE_TOLERANCE:
                raise ValueError(f"task.desaturation.thrusters: {d.thrusters!r} gives no couple (torque "
                                 f"without net force) about "
                                 f"{'+' if sign > 0 else '-'}b{i + 1} on {sc.name!r}")
            c = c / c.max()
            tc["desat_couple"][0, 2 * i + s, :n] = c
            tc["desat_couple_torque"][0, 2 * i + s] = abs(B[i] @ c)
    G = np.array([w.spin_axis for w in sc.reaction_wheels], dtype=float).T
    tc["desaturation"] = 1
    tc["desat_start"] = d.start_fraction
    tc["desat_stop"] = d.stop_fraction
    tc["desat_gain"] = d.gain
    tc["desat_wheel_share"] = d.wheel_torque_fraction
    tc["n_desat_thr"] = n
    tc["desat_thr"][0, :n] = fired
    tc["desat_u"][0, :n] = thruster_u[fired]
    tc["desat_torque"][0, :, :n] = B
    tc["wheel_pinv"][0, :G.shape[1]] = np.linalg.pinv(G)


@jit
def desaturate(p, ip, x, u, ep, tc):
    """Momentum desaturation (``slosh_gym.envs.desaturation``): after apply_action, sets the
    switch with hysteresis, the RCS couples' throttles and the wheels' feed-forward in u."""
    t = tc[0]
    if t.desaturation == 0:
        return
    peak = 0.0
    h = v.ZERO3
    for k in range(t.n_wheels):
        po = p_of(ip, REACTION_WHEEL, k)
        omega_w = x[x_of(ip, REACTION_WHEEL, k) + X_RW_OMEGA]
        peak = max(peak, abs(omega_w) / p[po + P_RW_OMEGA_MAX])
        h = v.add(h, v.scale(p[po + P_RW_JS] * omega_w, v.load3(p, po + P_RW_AXIS)))
    if peak >= t.desat_start:
        ep.desaturating = 1.0
    elif peak <= t.desat_stop:
        ep.desaturating = 0.0
    for j in range(t.n_desat_thr):
        u[t.desat_u[j]] = 0.0
    if ep.desaturating == 0.0:
        return
    for i in range(3):
        cmd = -t.desat_gain * h[i]
        row = 2 * i + (0 if cmd >= 0.0 else 1)
        f = min(abs(cmd) / t.desat_couple_torque[row], 1.0)
        for j in range(t.n_desat_thr):
            u[t.desat_u[j]] += f * t.desat_couple[row, j]
    torque = v.ZERO3
    for j in range(t.n_desat_thr):
        th = min(u[t.desat_u[j]], 1.0)
        u[t.desat_u[j]] = th
        torque = v.add(torque, v.scale(th, (t.desat_torque[0, j], t.desat_torque[1, j], t.desat_torque[2, j])))
    peak = 0.0
    for k in range(t.n_wheels):
        peak = max(peak, abs(v.dot(v.load3(t.wheel_pinv[k], 0), torque)) / t.wheel_torque_max[k])
    scale = min(1.0, t.desat_wheel_share / peak) if peak > 0.0 else 1.0
    for j in range(t.n_desat_thr):
        u[t.desat_u[j]] *= scale
        ep.desat_propellant += thruster.flow(p, p_of(ip, THRUSTER, t.desat_thr[j]), u[t.desat_u[j]]) * t.period
    for k in range(t.n_wheels):
        u[t.action_u[t.a_wheel_torques + k]] += scale * v.dot(v.load3(t.wheel_pinv[k], 0), torque)
