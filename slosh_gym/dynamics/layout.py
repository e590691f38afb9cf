"""Flat-array layout of a compiled spacecraft model.

A spacecraft is three flat arrays that the compiled core reads directly:

* ``ip`` (int64): structure — counts, flags and the index maps between effectors;
* ``p`` (float64): constant parameters, effector by effector;
* ``x`` (float64): the state vector, effector by effector, then the pendulum frames (carried,
  not integrated: see ``n_integrated``).

Everything is SI; vectors are body-frame (B) components unless their name says ``_N``.
The offsets below are the only place that knows the layout.
"""

from __future__ import annotations

from slosh_gym.dynamics.jit import inline as jit

# --- ip: structure ------------------------------------------------------------------------
IP_N_PEND = 0  # number of spherical pendulums
IP_N_TANK = 1  # number of fuel tanks
IP_N_THR = 2  # number of thrusters
IP_COUPLED = 3  # 1: fully coupled depletion (memo 001 Eqs. 31, 53); 0: update-only (54, 55)
IP_HEADER = 4  # then: pendulum -> tank index (-1: none), tank -> model id, thruster -> tank

# --- p: parameters --------------------------------------------------------------------------
# hub: m_hub, r_BcB_B(3), I_hub_Bc(9)
P_HUB_MASS = 0
P_HUB_R_BCB = 1
P_HUB_I_BC = 4
P_HUB_SIZE = 13
# pendulum: l, d(3) = r_HB_B (hinge = tank centre T), D_B(9) damping matrix in B [N s/m] at the
# reference (configured) slosh mass, that reference mass [kg]
P_PEND_L = 0
P_PEND_D = 1
P_PEND_DAMP = 4
P_PEND_MASS_REF = 13
P_PEND_SIZE = 14
# tank: r_TB_B(3), k3_B(3) symmetry axis, radius, length, rho, capacity
P_TANK_R_TB = 0
P_TANK_K3 = 3
P_TANK_RADIUS = 6
P_TANK_LENGTH = 7
P_TANK_RHO = 8
P_TANK_CAPACITY = 9
P_TANK_SIZE = 10
# thruster: r_ThB_B(3) nozzle location, tHat_B(3) force direction, F_max, Isp, nozzle area
P_THR_R = 0
P_THR_DIR = 3
P_THR_FMAX = 6
P_THR_ISP = 7
P_THR_AREA = 8
P_THR_SIZE = 9

# --- x: state ---------------------------------------------------------------------------------
X_R_BN_N = 0
X_V_BN_N = 3
X_SIGMA_BN = 6
X_OMEGA_BN_B = 9
X_HUB_SIZE = 12
# pendulum: phi, theta, phiDot, thetaDot, mass
X_PEND_PHI = 0
X_PEND_THETA = 1
X_PEND_PHIDOT = 2
X_PEND_THETADOT = 3
X_PEND_MASS = 4
X_PEND_SIZE = 5
# tank: propellant mass not held by slosh masses
X_TANK_MASS = 0
X_TANK_SIZE = 1
# after the integrated states, one pendulum frame per pendulum: the rows of [P0 B] (pHat_01,
# pHat_02, pHat_03 in B). They are state (the frame resets re-base them after full steps) but
# have no derivative, so the integrator carries them without integrating them.
X_FRAME_SIZE = 9

# --- u: inputs held over one call -------------------------------------------------------------
U_TORQUE_B = 0  # external torque L_B about B (3)
U_THROTTLE = 3  # one throttle in [0, 1] per thruster

G0 = 9.80665  # standard gravity for Isp [m/s^2]


@jit
def n_pend(ip):
    return ip[IP_N_PEND]


@jit
def n_tank(ip):
    return ip[IP_N_TANK]


@jit
def n_thr(ip):
    return ip[IP_N_THR]


@jit
def pend_tank(ip, j):
    return ip[IP_HEADER + j]


@jit
def tank_model(ip, i):
    return ip[IP_HEADER + ip[IP_N_PEND] + i]


@jit
def thr_tank(ip, k):
    return ip[IP_HEADER + ip[IP_N_PEND] + ip[IP_N_TANK] + k]


@jit
def p_pend(ip, j):
    return P_HUB_SIZE + j * P_PEND_SIZE


@jit
def p_tank(ip, i):
    return P_HUB_SIZE + ip[IP_N_PEND] * P_PEND_SIZE + i * P_TANK_SIZE


@jit
def p_thr(ip, k):
    return P_HUB_SIZE + ip[IP_N_PEND] * P_PEND_SIZE + ip[IP_N_TANK] * P_TANK_SIZE + k * P_THR_SIZE


@jit
def x_pend(ip, j):
    return X_HUB_SIZE + j * X_PEND_SIZE


@jit
def x_tank(ip, i):
    return X_HUB_SIZE + ip[IP_N_PEND] * X_PEND_SIZE + i * X_TANK_SIZE


@jit
def n_integrated(ip):
    """Number of integrated states: x[:n_integrated] (the pendulum frames follow)."""
    return X_HUB_SIZE + ip[IP_N_PEND] * X_PEND_SIZE + ip[IP_N_TANK] * X_TANK_SIZE


@jit
def x_frame(ip, j):
    return n_integrated(ip) + j * X_FRAME_SIZE


def sizes(n_pendulums: int, n_tanks: int, n_thrusters: int) -> tuple[int, int, int, int]:
    """Lengths of (ip, p, x, u) for the given effector counts."""
    n_ip = IP_HEADER + n_pendulums + n_tanks + n_thrusters
    n_p = P_HUB_SIZE + n_pendulums * P_PEND_SIZE + n_tanks * P_TANK_SIZE + n_thrusters * P_THR_SIZE
    n_x = X_HUB_SIZE + n_pendulums * (X_PEND_SIZE + X_FRAME_SIZE) + n_tanks * X_TANK_SIZE
    return n_ip, n_p, n_x, U_THROTTLE + n_thrusters
