"""Terms of a mass that moves in B like a point, shared by the effectors that have one: a
slosh mass (``pendulum``) and a tank's propellant centre of mass (``tank``)."""

from __future__ import annotations

from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.jit import inline as jit


@jit
def hub_terms(m, mdot, r, rp, omega):
    """The point mass's share of the hub's sums: (m r, (m r)', [I] w, [I]' w) with
    [I] = m [r~][r~]^T about B (memo 000 Eqs. 22-24, memo 001 Eq. 22), as vectors:
    [I] w = m r x (w x r) and [I]' w = mdot r x (w x r) + m (2 (r.r') w - r' (r.w) - r (r'.w)),
    from d/dt([r~][r~]^T) = 2 (r.r') [I] - r' r^T - r r'^T."""
    r_x_w_x_r = v.cross(r, v.cross(omega, r))
    i_rate_w = v.sub(v.scale(2.0 * v.dot(r, rp), omega),
                     v.add(v.scale(v.dot(r, omega), rp), v.scale(v.dot(rp, omega), r)))
    return (v.scale(m, r), v.add(v.scale(mdot, r), v.scale(m, rp)), v.scale(m, r_x_w_x_r),
            v.add(v.scale(mdot, r_x_w_x_r), v.scale(m, i_rate_w)))


@jit
def relative_motion_rhs(m, mdot, r, rp, rpp, omega):
    """(dvTrans, dvRot) of the mass's motion relative to B: -(m r'' + 2 mdot r') (memo 000
    Eq. 72, memo 001 Eq. 31) and -(m ([r~] r'' + [w~][r~] r') + mdot [r~] r') (Eq. 73, memo 001
    Eq. 53). r'' is the relative acceleration left when rDDot_BN = omegaDot = 0."""
    r_x_rp = v.cross(r, rp)
    dvT = v.scale(-1.0, v.add(v.scale(m, rpp), v.scale(2.0 * mdot, rp)))
    dvR = v.scale(-1.0, v.add(v.scale(m, v.add(v.cross(r, rpp), v.cross(omega, r_x_rp))), v.scale(mdot, r_x_rp)))
    return dvT, dvR
