"""An independent reference for the equations of motion: a direct solve of the full
(6 + 2N)-dimensional mass matrix.

Unknowns z = [rDDot_BN_B, omegaDot_BN_B, phiDDot_1, thetaDDot_1, ...]. Every body's inertial
acceleration is affine in z; the residuals of (1) the spacecraft's linear momentum balance,
(2) its angular momentum balance about B, and (3) each slosh mass's Newton law projected on
its two tangent directions are therefore affine too: R(z) = M z - f. Columns of M come from
R at unit vectors, and z = solve(M, -R(0)).

The rod is written with rotation matrices, l = Rz(phi) Ry(theta) [l, 0, 0]^T in P0, whose
derivatives are Rz K3 ..., Ry K2 ... — a different route from the core's trigonometric
component expressions. Update-only (rigid) tanks and thruster forces are included; fully
coupled depletion terms are not (they are checked against Basilisk).
"""

from __future__ import annotations

import numpy as np

from slosh_gym.dynamics.tank_models import TANK_MODEL_NAMES, fuel_density, fuel_properties
from slosh_gym.spacecraft import Spacecraft


def tilde(a: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_y(a: float) -> np.ndarray:
    # Ry(theta) e1 = [cos, 0, -sin]: memo Eq. 36 is l = Rz(phi) Ry(theta) [l, 0, 0]
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


K3 = tilde(np.array([0.0, 0.0, 1.0]))
K2 = tilde(np.array([0.0, 1.0, 0.0]))


def rod(length: float, phi: float, theta: float, frame: np.ndarray):
    """l, dl/dphi, dl/dtheta and second partials in B (frame rows: pHat_0k in B)."""
    l0 = np.array([length, 0.0, 0.0])
    b = frame.T  # [B P0]
    rz, ry = rot_z(phi), rot_y(theta)
    ky = K2  # d/dtheta Ry(theta) = Ry(theta) [e2~]
    l_vec = b @ rz @ ry @ l0
    d_phi = b @ rz @ K3 @ ry @ l0
    d_th = b @ rz @ ry @ ky @ l0
    d_pp = b @ rz @ K3 @ K3 @ ry @ l0
    d_pt = b @ rz @ K3 @ ry @ ky @ l0
    d_tt = b @ rz @ ry @ ky @ ky @ l0
    return l_vec, d_phi, d_th, d_pp, d_pt, d_tt


def reference_accelerations(sc: Spacecraft) -> np.ndarray:
    """z = [rDDot_BN_B, omegaDot_BN_B, (phiDDot_j, thetaDDot_j)_j] by a direct full solve."""
    cfg = sc.config
    if cfg.depletion != "update_only" and np.any(sc.u[3:] > 0):
        raise ValueError("the reference covers update-only depletion (or no flow) only")
    w = sc.omega_BN_B
    u = sc.u
    st = sc.pendulum_states()
    frames = sc.pendulum_frames()
    n = len(cfg.pendulums)
    nz = 6 + 2 * n

    force = np.zeros(3)
    torque = np.array(u[0:3])
    for k, th in enumerate(cfg.thrusters):
        f = u[3 + k] * th.max_thrust * np.array(th.direction)
        force += f
        torque += np.cross(th.r_ThB_B, f)

    def residual(z: np.ndarray) -> np.ndarray:
        rdd, wd = z[0:3], z[3:6]
        res = np.zeros(nz)
        lin = -force
        ang = -torque
        # hub
        h = cfg.hub
        r_bc = np.array(h.r_BcB_B)
        i_bc = np.array(h.I_hub_Bc)
        a = rdd + np.cross(wd, r_bc) + np.cross(w, np.cross(w, r_bc))
        lin = lin + h.mass * a
        ang = ang + h.mass * np.cross(r_bc, a) + i_bc @ wd + np.cross(w, i_bc @ w)
        # rigid propellant (update-only tanks)
        for i, tc in enumerate(cfg.tanks):
            model = TANK_MODEL_NAMES.index(tc.model)
            m = sc.tank_masses()[i]
            rho = fuel_density(model, tc.radius, tc.length, tc.capacity)
            z_c, _, _, i_perp, i_ax, _, _ = fuel_properties(model, tc.radius, tc.length, rho, m, 0.0, 0.0)
            k3 = -np.array(tc.axis) if tc.model == "emptying" else np.array(tc.axis)
            r_t = np.array(tc.r_TB_B) + z_c * k3
            i_t = i_perp * np.eye(3) + (i_ax - i_perp) * np.outer(k3, k3)
            a = rdd + np.cross(wd, r_t) + np.cross(w, np.cross(w, r_t))
            lin = lin + m * a
            ang = ang + m * np.cross(r_t, a) + i_t @ wd + np.cross(w, i_t @ w)
        # slosh masses
        for j, pc in enumerate(cfg.pendulums):
            phi, th, phid, thd, m = st[j]
            l_vec, d_phi, d_th, d_pp, d_pt, d_tt = rod(pc.length, phi, th, frames[j])
            qdd = z[6 + 2 * j:8 + 2 * j]
            lp = d_phi * phid + d_th * thd
            lpp = d_phi * qdd[0] + d_th * qdd[1] + d_pp * phid**2 + 2 * d_pt * phid * thd + d_tt * thd**2
            r = np.array(pc.d) + l_vec
            a = rdd + np.cross(wd, r) + np.cross(w, np.cross(w, r)) + 2 * np.cross(w, lp) + lpp
            lin = lin + m * a
            ang = ang + m * np.cross(r, a)
            # damping force from the configured P0 frame: -[B P0] D [P0 B] l'
            f0 = np.array(pc.pHat_0)
            f_d = -(f0.T @ np.array(pc.damping) @ f0) @ lp
            res[6 + 2 * j] = (m * a - f_d) @ d_phi
            res[7 + 2 * j] = (m * a - f_d) @ d_th
        res[0:3] = lin
        res[3:6] = ang
        return res

    r0 = residual(np.zeros(nz))
    mass_matrix = np.column_stack([residual(e) - r0 for e in np.eye(nz)])
    return np.linalg.solve(mass_matrix, -r0)
