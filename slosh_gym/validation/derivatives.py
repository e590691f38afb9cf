"""Derivative-level checks: both equations of motion at the same (slosh_gym's) state, and the
documented differences between them decomposed into generalized forces, term by term
(docs/validation.md, "Fully coupled depletion" and "Emptying tank")."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from slosh_gym.config import load_spacecraft_config
from slosh_gym.dynamics.layout import G0
from slosh_gym.dynamics.pendulum import P_PEND_DAMP, X_PEND_MASS, X_PEND_PHIDOT, X_PEND_THETADOT
from slosh_gym.dynamics.registry import PENDULUM
from slosh_gym.dynamics.spring_mass import X_SPRING_MASS, X_SPRING_RHODOT
from slosh_gym.validation.basilisk import build_basilisk
from slosh_gym.validation.basilisk_model import BasiliskModel, BasiliskOptions, col, require_basilisk, tank_axis_k3
from slosh_gym.validation.compare import mrp_to_dcm_np


def _tilde(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _pp(r: np.ndarray) -> np.ndarray:
    """The parallel-axis operator P(r) = (r.r) I - r r^T."""
    return float(r @ r) * np.eye(3) - np.outer(r, r)


@dataclass
class DerivativeSample:
    """xdot of both simulators at one slosh_gym state, in a common layout."""

    t: float
    ours: dict[str, np.ndarray]
    basilisk: dict[str, np.ndarray]
    documented: dict[str, np.ndarray] | None = None  # Basilisk + documented difference terms
    mass_props: dict[str, Any] = field(default_factory=dict)


def _set_basilisk_state(model: BasiliskModel, sc: Any) -> None:
    """Write a slosh_gym Spacecraft's state (hub, pendulum angles, rates, masses and current
    P0 frames, spring-mass states, wheel speeds, tank masses) into the Basilisk model; D
    follows the frame (fixed in B)."""
    from slosh_gym.dynamics import layout as L

    model.set_state("hubPosition", sc.r_BN_N)
    model.set_state("hubVelocity", sc.v_BN_N)
    model.set_state("hubSigma", sc.sigma_BN)
    model.set_state("hubOmega", sc.omega_BN_B)
    st = sc.pendulum_states()
    frames = sc.pendulum_frames()
    for j, po in enumerate(model.pendulums):
        names = (po.nameOfPhiState, po.nameOfThetaState, po.nameOfPhiDotState, po.nameOfThetaDotState,
                 po.nameOfMassState)
        for name, value in zip(names, st[j], strict=True):
            model.set_state(name, [value])
        for k in range(3):
            setattr(po, f"pHat_0{k + 1}", col(frames[j][k]))
        po_off = L.table(sc.ip, PENDULUM)[j, L.ROW_P] + P_PEND_DAMP
        d_b = sc.p[po_off:po_off + 9].reshape(3, 3)
        po.D = (frames[j] @ d_b @ frames[j].T).tolist()
    for smd, state in zip(model.spring_masses, sc.spring_mass_states(), strict=True):
        for name, value in zip((smd.nameOfRhoState, smd.nameOfRhoDotState, smd.nameOfMassState), state, strict=True):
            model.set_state(name, [value])
    if model.wheels is not None:
        model.set_state(model.wheels.nameOfReactionWheelOmegasState, sc.wheel_speeds())
    for i, tank in enumerate(model.tanks):
        model.set_state(tank.getNameOfMassState(), [sc.tank_masses()[i]])


def split_ours(sc: Any, xd: np.ndarray) -> dict[str, np.ndarray]:
    from slosh_gym.dynamics import layout as L

    blocks = sc.effector_blocks(xd)
    pend = blocks["pendulums"]
    return {"rDDot_BN_N": xd[L.X_V_BN_N:L.X_V_BN_N + 3].copy(),
            "omegaDot_BN_B": xd[L.X_OMEGA_BN_B:L.X_OMEGA_BN_B + 3].copy(),
            "pendulum_ddot": pend[:, [X_PEND_PHIDOT, X_PEND_THETADOT]], "slosh_mass_dot": pend[:, X_PEND_MASS],
            "spring_mass_ddot": blocks["spring_masses"][:, X_SPRING_RHODOT],
            "spring_mass_dot": blocks["spring_masses"][:, X_SPRING_MASS],
            "wheel_omega_dot": blocks["reaction_wheels"], "tank_mass_dot": blocks["tanks"]}


def _basilisk_derivs(model: BasiliskModel) -> dict[str, np.ndarray]:
    return {"rDDot_BN_N": model.state_deriv("hubVelocity"),
            "omegaDot_BN_B": model.state_deriv("hubOmega"),
            "pendulum_ddot": np.array([[model.state_deriv(po.nameOfPhiDotState)[0],
                                        model.state_deriv(po.nameOfThetaDotState)[0]]
                                       for po in model.pendulums]).reshape(-1, 2),
            "slosh_mass_dot": np.array([model.state_deriv(po.nameOfMassState)[0] for po in model.pendulums]),
            "spring_mass_ddot": np.array([model.state_deriv(s.nameOfRhoDotState)[0] for s in model.spring_masses]),
            "spring_mass_dot": np.array([model.state_deriv(s.nameOfMassState)[0] for s in model.spring_masses]),
            "wheel_omega_dot": (model.state_deriv(model.wheels.nameOfReactionWheelOmegasState)
                                if model.wheels is not None else np.zeros(0)),
            "tank_mass_dot": np.array([model.state_deriv(t.getNameOfMassState())[0] for t in model.tanks])}


def _emptying_cos_theta_star(tc: Any, m: float) -> float:
    """cos(theta*) of the emptying model's free surface for fuel mass m (memo 001: the fuel
    fills the part of the sphere below height R cos(theta*) along k3)."""
    f = min(max(m / tc.capacity, 0.0), 1.0)  # V(c) / V = (2 + 3c - c^3) / 4
    roots = np.roots([-1.0, 0.0, 3.0, 2.0 - 4.0 * f])
    real = [float(r.real) for r in roots if abs(r.imag) < 1e-9 and -1.0 - 1e-9 <= r.real <= 1.0 + 1e-9]
    return min(max(min(real, key=lambda c: abs(c - (2.0 * f - 1.0))), -1.0), 1.0)


def emptying_inertia_difference(sc: Any) -> np.ndarray:
    """Basilisk's inertia about B minus slosh_gym's, summed over emptying tanks (B components):

        m P(delta_B) + K/4 cos(theta*) sin^4(theta*) ([I] - k3 k3^T),   K = 2/5 pi rho R^5

    The first term: Basilisk shifts the inertia about the sphere centre to B with the
    parallel-axis term of the fuel CoM (delta_B = fuel CoM - sphere centre). The second:
    Basilisk's I11 = I22 keeps the memo's sign of the (1/8) cos sin^4 term (quadrature: -1/8)."""
    from slosh_gym.dynamics.tank_models import EMPTYING, fuel_density, fuel_properties

    out = np.zeros((3, 3))
    masses = sc.tank_masses()
    for i, tc in enumerate(sc.config.tanks):
        if tc.model != "emptying":
            continue
        m = float(masses[i])
        k3 = -np.asarray(tc.axis)
        rho = fuel_density(EMPTYING, tc.radius, 0.0, tc.capacity)
        z = fuel_properties(EMPTYING, tc.radius, 0.0, rho, m, 0.0, 0.0)[0]
        c = _emptying_cos_theta_star(tc, m)
        s2 = max(1.0 - c * c, 0.0)
        k = 0.4 * math.pi * rho * tc.radius**5
        out += m * _pp(z * k3) + 0.25 * k * c * s2 * s2 * (np.eye(3) - np.outer(k3, k3))
    return out


def difference_terms(sc: Any, throttle: Sequence[float] | np.ndarray, basilisk_jet_terms: bool,
                     basilisk_omega_dot: np.ndarray | None = None) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The documented differences between slosh_gym's and Basilisk 2.12's equations of motion
    at slosh_gym's current state, as generalized forces (dF, dL) = slosh_gym's right-hand side
    minus Basilisk's (translation, B components; rotation about B), one entry per term
    (docs/validation.md, "Fully coupled depletion" and "Emptying tank"):

    fully coupled (mdot_i < 0 the mass rates, mdot_k > 0 the nozzle outflows, Mdot = sum mdot_i):
      flow_coriolis        dF = -2 w x (sum_i mdot_i r_i)     tank + attached slosh masses
      slosh_mass_rate      dF = -2 sum_j mdot_j l'_j,  dL = -sum_j mdot_j (P(r_j) w + r_j x l'_j)
      basilisk_cdot_term   dF = +2 Mdot (sum_j m_j l'_j - Mdot c) / m   (Basilisk's -2 Mdot c'_dyn)
      nozzle_coriolis      dF = -2 sum_k mdot_k w x r_Nk (x2 when Basilisk's jet terms are on:
                           Basilisk adds +2 mdot_k w x r_Nk)
      jet_damping          dL = -sum_k mdot_k (P(r_Nk) + A_k/4pi ([I] + t t^T)) w
                                 [- sum_k mdot_k (P(t_k) + A_k/4pi [BM] diag(2,1,1) [BM]^T) w]
      feed_line            dL = ``feed_line_torque`` (slosh_gym only)
    emptying tanks, update-only only (basilisk_omega_dot needed):
      emptying_inertia     dL = dI omegaDot_bsk + w x (dI w),  dI = emptying_inertia_difference
    """
    cfg = sc.config
    omega = sc.omega_BN_B
    parts = split_ours(sc, sc.derivatives())
    mp = sc.mass_properties()
    m, c = mp["mass"], mp["r_CB_B"]
    l_b, lp_b = sc.slosh_positions()
    st = sc.pendulum_states()
    z3 = np.zeros(3)
    terms: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    coupled = cfg.depletion == "fully_coupled"
    if any(tc.model == "emptying" for tc in cfg.tanks):
        if coupled:
            raise ValueError("difference_terms: a fully coupled emptying tank's differences are not "
                             "decomposed (inertia, its rate and the fuel CoM motion all differ)")
        if basilisk_omega_dot is None:
            raise ValueError("difference_terms: the emptying-inertia term needs Basilisk's omegaDot")
        d_i = emptying_inertia_difference(sc)
        terms["emptying_inertia"] = (z3, d_i @ basilisk_omega_dot + np.cross(omega, d_i @ omega))
    if not coupled:
        return terms
    mdot_total = float(parts["tank_mass_dot"].sum() + parts["slosh_mass_dot"].sum())
    flow_moment = np.zeros(3)
    for i, tc in enumerate(cfg.tanks):
        flow_moment += parts["tank_mass_dot"][i] * np.asarray(tc.r_TB_B)
    f_slosh, l_slosh, mlp = np.zeros(3), np.zeros(3), np.zeros(3)
    for j, pc in enumerate(cfg.pendulums):
        r = np.asarray(pc.d) + l_b[j]
        mdj = parts["slosh_mass_dot"][j]
        flow_moment += mdj * r
        f_slosh += -2.0 * mdj * lp_b[j]
        l_slosh += -mdj * (_pp(r) @ omega + np.cross(r, lp_b[j]))
        mlp += st[j, 4] * lp_b[j]
    terms["flow_coriolis"] = (-2.0 * np.cross(omega, flow_moment), z3)
    terms["slosh_mass_rate"] = (f_slosh, l_slosh)
    terms["basilisk_cdot_term"] = (2.0 * mdot_total * (mlp - mdot_total * c) / m, z3)
    u = np.asarray(throttle, float)
    f_noz, l_jet = np.zeros(3), np.zeros(3)
    for k, th in enumerate(cfg.thrusters):
        md = u[k] * th.max_thrust / (th.isp * G0)
        rn, t_hat = np.asarray(th.r_ThB_B), np.asarray(th.direction)
        f_noz += -2.0 * md * np.cross(omega, rn) * (2.0 if basilisk_jet_terms else 1.0)
        l_jet += -md * (_pp(rn) + th.nozzle_area / (4.0 * math.pi) * (np.eye(3) + np.outer(t_hat, t_hat))) @ omega
        if basilisk_jet_terms:
            b2 = np.array([-t_hat[1], t_hat[0], t_hat[2]])
            bm = np.column_stack([t_hat, b2, np.cross(t_hat, b2)])
            weighted = bm @ np.diag([2.0, 1.0, 1.0]) @ bm.T
            l_jet += -md * (_pp(t_hat) + th.nozzle_area / (4.0 * math.pi) * weighted) @ omega
    terms["nozzle_coriolis"] = (f_noz, z3)
    terms["jet_damping"] = (z3, l_jet)
    terms["feed_line"] = (z3, feed_line_torque(sc, throttle))
    return terms


def response(sc: Any, d_force: np.ndarray, d_torque: np.ndarray) -> dict[str, np.ndarray]:
    """The change of xdot (common layout) that generalized forces (dF, dL) cause through
    slosh_gym's mass matrix [[A, B], [C, D]] (hub + pendulum back-substitution, memo 000
    Eqs. 68-76) and the pendulums' a, b coefficients (Eqs. 53-60). Not decomposed for spring
    masses and wheels: with them, only zero forces (no documented difference applies)."""
    cfg = sc.config
    n_s, n_w = len(cfg.spring_masses), len(cfg.reaction_wheels)
    if (n_s or n_w) and (np.any(d_force != 0.0) or np.any(d_torque != 0.0)):
        raise ValueError("response: documented differences are decomposed for pendulums and tanks only "
                         f"(this spacecraft has {n_s} spring masses, {n_w} reaction wheels)")
    mp = sc.mass_properties()
    m, c = mp["mass"], mp["r_CB_B"]
    l_b, _ = sc.slosh_positions()
    st = sc.pendulum_states()
    frames = sc.pendulum_frames()
    a_m = m * np.eye(3)
    b_m = -m * _tilde(c)
    c_m = m * _tilde(c)
    d_m = mp["I_sc_B"].copy()
    coef = []
    for j, pc in enumerate(cfg.pendulums):
        r = np.asarray(pc.d) + l_b[j]
        mj, length = st[j, 4], pc.length
        lhat = l_b[j] / length
        n = np.cross(lhat, r)
        db = mj * (_tilde(r) - np.outer(lhat, n))
        a_m += -mj * (np.eye(3) - np.outer(lhat, lhat))
        b_m += db
        c_m += db.T
        d_m += mj * (np.outer(n, n) - _pp(r))
        phi, th = st[j, 0], st[j, 1]
        p1, p2, p3 = frames[j]
        e_phi = -math.sin(phi) * math.cos(th) * p1 + math.cos(phi) * math.cos(th) * p2
        e_th = -math.cos(phi) * math.sin(th) * p1 - math.sin(phi) * math.sin(th) * p2 - math.cos(th) * p3
        k_phi = 1.0 / (length * math.cos(th) ** 2)
        coef.append((-k_phi * e_phi, k_phi * np.cross(e_phi, r), -e_th / length, np.cross(e_th, r) / length))
    sol = np.linalg.solve(np.block([[a_m, b_m], [c_m, d_m]]), np.concatenate([d_force, d_torque]))
    d_rdd_b, d_wd = sol[:3], sol[3:]
    d_pend = np.array([[a1 @ d_rdd_b + b1 @ d_wd, a2 @ d_rdd_b + b2 @ d_wd] for a1, b1, a2, b2 in coef])
    return {"rDDot_BN_N": mrp_to_dcm_np(sc.sigma_BN).T @ d_rdd_b, "omegaDot_BN_B": d_wd,
            "pendulum_ddot": d_pend.reshape(-1, 2), "slosh_mass_dot": np.zeros(len(cfg.pendulums)),
            "spring_mass_ddot": np.zeros(n_s), "spring_mass_dot": np.zeros(n_s), "wheel_omega_dot": np.zeros(n_w),
            "tank_mass_dot": np.zeros(len(cfg.tanks))}


def documented_difference(sc: Any, throttle: Sequence[float] | np.ndarray, basilisk_jet_terms: bool,
                          basilisk_omega_dot: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """slosh_gym's xdot minus Basilisk's predicted from all ``difference_terms``."""
    terms = difference_terms(sc, throttle, basilisk_jet_terms, basilisk_omega_dot)
    d_f = sum((f for f, _ in terms.values()), np.zeros(3))
    d_l = sum((q for _, q in terms.values()), np.zeros(3))
    return response(sc, d_f, d_l)


def derivative_check(config: Any, dt: float, throttle: Sequence[float] | None, times: Sequence[float], *,
                     options: BasiliskOptions | None = None, documented: bool = False) -> list[DerivativeSample]:
    """Both equations of motion at slosh_gym's states at ``times`` (integrated with dt): the
    isolating tool for a disagreement. Optionally adds ``documented_difference`` to Basilisk's.

    Mass properties are compared too: ``mass_props`` holds (slosh_gym, Basilisk) pairs of the
    system mass, CoM c_B and inertia about B, and under ``dI_B`` the (documented, measured)
    Basilisk-minus-slosh_gym inertia (non-zero for emptying tanks only)."""
    require_basilisk()
    from Basilisk.utilities import macros

    from slosh_gym.spacecraft import Spacecraft

    options = options or BasiliskOptions()
    cfg = load_spacecraft_config(config)
    u = np.zeros(len(cfg.thrusters)) if throttle is None else np.asarray(throttle, float)
    model = build_basilisk(cfg, dt, u, max(times) + dt, BasiliskOptions(
        thruster_jet_terms=options.thruster_jet_terms, stop_thrust_when_empty=False))
    model.sim.ConfigureStopTime(macros.sec2nano(0.0))
    model.sim.ExecuteSimulation()  # the t = 0 tick: the thrusters read their command and fire
    jets = (cfg.depletion == "fully_coupled") if options.thruster_jet_terms is None else options.thruster_jet_terms
    sc = Spacecraft(cfg)
    sc.set_inputs(throttle=u) if len(u) else None
    out = []
    for t in times:
        n = int(round((t - sc.time) / dt))
        if n > 0:
            sc.step(dt, n)
        _set_basilisk_state(model, sc)
        for _ in range(2):  # the tank's outflow uses the thrust factor of the previous call
            model.sc.equationsOfMotion(0.0, dt)
        bsk = _basilisk_derivs(model)
        ours = split_ours(sc, sc.derivatives())
        mp = sc.mass_properties()
        i_bsk = model.prop("inertiaSC").reshape(3, 3)
        props = {"mass": (mp["mass"], float(model.prop("m_SC").ravel()[0])),
                 "c_B": (mp["r_CB_B"], model.prop("centerOfMassSC").ravel()),
                 "I_B": (mp["I_sc_B"], i_bsk),
                 # (documented, measured) Basilisk-minus-slosh_gym inertia about B
                 "dI_B": (emptying_inertia_difference(sc), i_bsk - mp["I_sc_B"])}
        doc = None
        if documented:
            delta = documented_difference(sc, u, jets, bsk["omegaDot_BN_B"])
            doc = {k: bsk[k] + delta[k] for k in bsk}
        out.append(DerivativeSample(t=sc.time, ours=ours, basilisk=bsk, documented=doc, mass_props=props))
    return out


def derivative_mismatch(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> dict[str, float]:
    """Per block of xdot: max |a - b| / max |b| (b the reference)."""
    out = {}
    for k in b:
        scale = float(np.max(np.abs(b[k]))) if np.size(b[k]) else 0.0
        diff = float(np.max(np.abs(a[k] - b[k]))) if np.size(b[k]) else 0.0
        out[k] = diff / scale if scale > 0 else diff
    return out


def feed_line_torque(sc: Any, throttle: Sequence[float] | np.ndarray) -> np.ndarray:
    """The feed-line torque of slosh_gym's fully coupled equations (``equations.feed_line_torque``),
    restated independently here; Basilisk (like memo 001) lacks it. The memo keeps the linear
    momentum of the propellant flowing from its source p (tank fuel CoM, slosh mass) to nozzle
    k, q_pk (r_Nk - r_p), in Eq. 28 but not its angular momentum about B, q_pk r_p x r_Nk for a
    straight feed line, in H (Eq. 39). Its rate enters the rotational equation as

        dL = -sum_pk q_pk (r_p' x r_Nk + w x (r_p x r_Nk))        (constant flows q_pk > 0)

    and makes the fully coupled equations invariant under moving B (checked to 1e-13,
    tests/validation/test_basilisk_validation.py); without it omegaDot depends on where B is."""
    cfg = sc.config
    parts = split_ours(sc, sc.derivatives())
    omega = sc.omega_BN_B
    l_b, lp_b = sc.slosh_positions()
    sources: list[tuple[float, np.ndarray, np.ndarray, str]] = []
    for i, tc in enumerate(cfg.tanks):
        from slosh_gym.dynamics.tank_models import TANK_MODEL_NAMES, fuel_density, fuel_properties

        model = TANK_MODEL_NAMES.index(tc.model)
        k3 = tank_axis_k3(tc.model, tc.axis)
        md = float(parts["tank_mass_dot"][i])
        z, zd, *_ = fuel_properties(model, tc.radius, tc.length,
                                    fuel_density(model, tc.radius, tc.length, tc.capacity),
                                    float(sc.tank_masses()[i]), md, 0.0)
        sources.append((-md, np.asarray(tc.r_TB_B) + z * k3, zd * k3, tc.name))
    for j, pc in enumerate(cfg.pendulums):
        if pc.tank is not None:
            sources.append((-float(parts["slosh_mass_dot"][j]), np.asarray(pc.d) + l_b[j], lp_b[j], pc.tank))
    u = np.asarray(throttle, float)
    out = np.zeros(3)
    for k, th in enumerate(cfg.thrusters):
        q_k = u[k] * th.max_thrust / (th.isp * G0)
        total = sum(q for q, _, _, name in sources if name == th.tank)
        if q_k <= 0.0 or total <= 0.0:
            continue
        r_n = np.asarray(th.r_ThB_B)
        for q, r, rp, name in sources:
            if name == th.tank:
                q_pk = q * q_k / total
                out += -q_pk * (np.cross(rp, r_n) + np.cross(omega, np.cross(r, r_n)))
    return out
