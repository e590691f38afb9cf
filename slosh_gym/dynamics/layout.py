"""Flat-array layout of a compiled spacecraft model.

A spacecraft is three flat arrays that the compiled core reads directly:

* ``ip`` (int64): structure — the header below, one table row per effector instance (its
  offsets into p, x, w and u, and its link) and one row per tank-fed mass;
* ``p`` (float64): constant parameters: the hub, then effector by effector;
* ``x`` (float64): the state vector: the hub, the effectors' integrated states, then their
  carried states (the pendulum frames: state without a derivative, see ``n_integrated``).

Everything is SI; vectors are body-frame (B) components unless their name says ``_N``.
The sizes of each effector type's blocks are declared by its module (``P_SIZE``, ``X_SIZE``,
``C_SIZE``, ``W_SIZE``, ``U_SIZE``, ``TANK_FED``) and the offsets of every instance are
written once, by ``build_ip``, into the tables read here; nothing else computes an offset.
"""

from __future__ import annotations

from collections.abc import Sequence
from types import ModuleType

import numpy as np

from slosh_gym.dynamics.jit import inline as jit

# --- ip: header ---------------------------------------------------------------------------
IP_COUPLED = 0  # 1: fully coupled depletion (memo 001 Eqs. 31, 53); 0: update-only (54, 55)
IP_N_INTEGRATED = 1  # number of integrated states: x[:n_integrated] (carried states follow)
IP_W_SIZE = 2  # length of the equations' scratch w
IP_W_FLOW = 3  # w offset of the per-tank flow blocks (outflow, propellant, burnout flag)
IP_N_U = 4  # length of the input vector u
IP_N_FED = 5  # number of tank-fed masses
IP_FED = 6  # ip index of the tank-fed table
IP_TYPES = 7  # then per effector type (registry order): count, ip index of its instance table
IP_TYPE_FIELDS = 2

# one row per effector instance: offsets of its parameters, integrated and carried states,
# scratch and inputs, and its link (a tank index, a tank model id; -1: none)
ROW_P = 0
ROW_X = 1
ROW_C = 2
ROW_W = 3
ROW_U = 4
ROW_LINK = 5
ROW_SIZE = 6
# one row per tank-fed mass: its tank (-1: none), the x index of its mass, the w index of its
# position r (r' follows) stored by its ``system_terms``, the p index of its anchor point
FED_TANK = 0
FED_X_MASS = 1
FED_W_MOTION = 2
FED_P_ANCHOR = 3
FED_SIZE = 4

# --- p: hub parameters: m_hub, r_BcB_B(3), I_hub_Bc(9) -------------------------------------
P_HUB_MASS = 0
P_HUB_R_BCB = 1
P_HUB_I_BC = 4
P_HUB_SIZE = 13

# --- x: hub states --------------------------------------------------------------------------
X_R_BN_N = 0
X_V_BN_N = 3
X_SIGMA_BN = 6
X_OMEGA_BN_B = 9
X_HUB_SIZE = 12

# --- u: inputs held over one call: the external torque, then the effectors' inputs ----------
U_TORQUE_B = 0  # external torque L_B about B (3)
U_THROTTLE = 3  # the first effector input (the registry puts the thrusters' throttles first); an instance's
# inputs are found by ``u_of`` / ``input_offsets``, never by arithmetic on the registry's order

G0 = 9.80665  # standard gravity for Isp [m/s^2]

# Offsets are read through ``offset``, masked to 32 bits: the compiled code then knows they are
# >= 0 and drops numba's negative-index wraparound from every array access that uses them
# (measured: 9 % of an RK4 step of geo_sat_2000kg without it).
OFFSET_MASK = 0xFFFFFFFF


@jit
def offset(ip, k):
    """ip[k], an offset into p, x, w or u (or an ip index)."""
    return ip[k] & OFFSET_MASK


@jit
def count(ip, t):
    """Number of instances of effector type t."""
    return ip[IP_TYPES + IP_TYPE_FIELDS * t]


@jit
def row(ip, t, j):
    """ip index of the table row of instance j of effector type t."""
    return offset(ip, IP_TYPES + IP_TYPE_FIELDS * t + 1) + ROW_SIZE * j


@jit
def n_integrated(ip):
    return offset(ip, IP_N_INTEGRATED)


@jit
def n_fed(ip):
    return ip[IP_N_FED]


@jit
def fed(ip, q):
    """ip index of the row of tank-fed mass q."""
    return offset(ip, IP_FED) + FED_SIZE * q


@jit
def work_size(ip):
    """Length of the scratch array ``w`` of the equations of motion."""
    return ip[IP_W_SIZE]


@jit
def w_flow(ip):
    return offset(ip, IP_W_FLOW)


def build_ip(types: Sequence[ModuleType], links: Sequence[Sequence[int]], n_tanks: int, coupled: bool) -> np.ndarray:
    """The structure array for ``links[t][j]`` (the link of instance j of ``types[t]``): every
    instance's offsets, from the sizes its type declares, and the tank-fed table."""
    n_types = len(types)
    counts = [len(li) for li in links]
    n_fed_masses = sum(c for t, c in zip(types, counts, strict=True) if t.TANK_FED)
    n_rows = sum(counts)
    head = IP_TYPES + IP_TYPE_FIELDS * n_types
    ip = np.zeros(head + ROW_SIZE * n_rows + FED_SIZE * n_fed_masses, dtype=np.int64)
    ip[IP_COUPLED] = int(coupled)
    ip[IP_N_FED] = n_fed_masses
    ip[IP_FED] = head + ROW_SIZE * n_rows
    po, xo, wo, uo = P_HUB_SIZE, X_HUB_SIZE, 0, U_THROTTLE
    n_int = X_HUB_SIZE + sum(t.X_SIZE * c for t, c in zip(types, counts, strict=True))
    co = n_int
    r = head
    q = 0
    for t, (kind, li) in enumerate(zip(types, links, strict=True)):
        ip[IP_TYPES + IP_TYPE_FIELDS * t] = len(li)
        ip[IP_TYPES + IP_TYPE_FIELDS * t + 1] = r
        for link in li:
            ip[r + ROW_P], ip[r + ROW_X], ip[r + ROW_C], ip[r + ROW_W], ip[r + ROW_U] = po, xo, co, wo, uo
            ip[r + ROW_LINK] = link
            if kind.TANK_FED:
                f = ip[IP_FED] + FED_SIZE * q
                ip[f + FED_TANK] = link
                ip[f + FED_X_MASS] = xo + kind.X_MASS
                ip[f + FED_W_MOTION] = wo + kind.W_MOTION
                ip[f + FED_P_ANCHOR] = po + kind.P_ANCHOR
                q += 1
            po += kind.P_SIZE
            xo += kind.X_SIZE
            co += kind.C_SIZE
            wo += kind.W_SIZE
            uo += kind.U_SIZE
            r += ROW_SIZE
    ip[IP_N_INTEGRATED] = n_int
    ip[IP_W_FLOW] = wo
    ip[IP_W_SIZE] = wo + 3 * n_tanks
    ip[IP_N_U] = uo
    if ip.max() > OFFSET_MASK:
        raise ValueError(f"spacecraft: {ip.max()} array entries exceed the core's 32-bit offsets")
    return ip


def table(ip: np.ndarray, t: int) -> np.ndarray:
    """(count, ROW_SIZE) view of the rows of effector type t, for Python callers (the compiled
    accessors below would each be compiled on their first call from Python)."""
    n, r = (int(c) for c in ip[IP_TYPES + IP_TYPE_FIELDS * t:IP_TYPES + IP_TYPE_FIELDS * t + 2])
    return ip[r:r + ROW_SIZE * n].reshape(n, ROW_SIZE)


def input_offsets(ip: np.ndarray, t: int) -> np.ndarray:
    """Offset in u of each instance of effector type t (``u_of``), for Python callers: where
    its inputs (a thruster's throttle, a wheel's motor torque) sit, whatever the registry's order."""
    return np.array([u_of(ip, t, j) for j in range(len(table(ip, t)))], dtype=np.int64)


def block(rows: np.ndarray, column: int, size: int) -> np.ndarray:
    """(n, size) indices of the blocks that start at ``rows[:, column]`` (a ``table``'s ROW_X,
    ROW_C or ROW_P), for Python callers."""
    return (rows[:, column, None] + np.arange(size)).astype(np.int64)


def fed_table(ip: np.ndarray) -> np.ndarray:
    """(n_fed, FED_SIZE) view of the tank-fed rows, for Python callers."""
    return ip[ip[IP_FED]:ip[IP_FED] + FED_SIZE * ip[IP_N_FED]].reshape(-1, FED_SIZE)


def sizes(ip: np.ndarray, types: Sequence[ModuleType]) -> tuple[int, int, int]:
    """Lengths of (p, x, u) of a structure array."""
    n_p = P_HUB_SIZE + sum(t.P_SIZE * len(table(ip, k)) for k, t in enumerate(types))
    n_x = int(ip[IP_N_INTEGRATED]) + sum(t.C_SIZE * len(table(ip, k)) for k, t in enumerate(types))
    return n_p, n_x, int(ip[IP_N_U])


@jit
def offsets(ip, r):
    """(p, x, carried-state offsets, link, u, w offsets) of the instance of table row r."""
    return (offset(ip, r + ROW_P), offset(ip, r + ROW_X), offset(ip, r + ROW_C), ip[r + ROW_LINK],
            offset(ip, r + ROW_U), offset(ip, r + ROW_W))


@jit
def p_of(ip, t, j):
    """Offset in p of instance j of effector type t (likewise ``x_of``, ``c_of``, ``w_of``, ``u_of``)."""
    return offset(ip, row(ip, t, j) + ROW_P)


@jit
def x_of(ip, t, j):
    return offset(ip, row(ip, t, j) + ROW_X)


@jit
def c_of(ip, t, j):
    return offset(ip, row(ip, t, j) + ROW_C)


@jit
def w_of(ip, t, j):
    return offset(ip, row(ip, t, j) + ROW_W)


@jit
def u_of(ip, t, j):
    return offset(ip, row(ip, t, j) + ROW_U)


@jit
def link(ip, t, j):
    return ip[row(ip, t, j) + ROW_LINK]
