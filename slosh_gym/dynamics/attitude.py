"""Attitude maths: modified Rodrigues parameters (MRP: kinematics, DCM, shadow-set switching) and
unit quaternions.

Quaternions are (q0, q1, q2, q3), scalar first, Hamilton product; q_BN is the rotation that
takes N onto B, so v_B = rotate(conj(q_BN), v_N) and q_BR = conj(q_RN) * q_BN.
"""

from __future__ import annotations

import math

from slosh_gym.dynamics import vec3 as v
from slosh_gym.dynamics.jit import inline as jit


@jit
def mrp_rate(s, w):
    """sigma' = 1/4 [ (1 - s.s) I + 2 [s~] + 2 s s^T ] omega."""
    s2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2]
    sw = s[0] * w[0] + s[1] * w[1] + s[2] * w[2]
    a = 0.25 * (1.0 - s2)
    return (
        a * w[0] + 0.5 * (s[1] * w[2] - s[2] * w[1]) + 0.5 * s[0] * sw,
        a * w[1] + 0.5 * (s[2] * w[0] - s[0] * w[2]) + 0.5 * s[1] * sw,
        a * w[2] + 0.5 * (s[0] * w[1] - s[1] * w[0]) + 0.5 * s[2] * sw,
    )


@jit
def mrp_to_dcm(s):
    """[BN] from sigma_BN (row-major 9-tuple): v_B = [BN] v_N."""
    s1, s2, s3 = s
    q = s1 * s1 + s2 * s2 + s3 * s3
    d = 1.0 + q
    k = 1.0 / (d * d)
    a = 1.0 - q
    return (
        k * (4.0 * (s1 * s1 - s2 * s2 - s3 * s3) + a * a),
        k * (8.0 * s1 * s2 + 4.0 * s3 * a),
        k * (8.0 * s1 * s3 - 4.0 * s2 * a),
        k * (8.0 * s2 * s1 - 4.0 * s3 * a),
        k * (4.0 * (-s1 * s1 + s2 * s2 - s3 * s3) + a * a),
        k * (8.0 * s2 * s3 + 4.0 * s1 * a),
        k * (8.0 * s3 * s1 + 4.0 * s2 * a),
        k * (8.0 * s3 * s2 - 4.0 * s1 * a),
        k * (4.0 * (-s1 * s1 - s2 * s2 + s3 * s3) + a * a),
    )


@jit
def mrp_rotate_to_N(s, a):
    """[BN]^T a: N components of the vector with B components a, without forming the DCM
    ([BN] = I + (8 [s~]^2 - 4 (1 - s.s) [s~]) / (1 + s.s)^2)."""
    q = s[0] * s[0] + s[1] * s[1] + s[2] * s[2]
    d = 1.0 + q
    k = 1.0 / (d * d)
    sa = (s[1] * a[2] - s[2] * a[1], s[2] * a[0] - s[0] * a[2], s[0] * a[1] - s[1] * a[0])
    ssa = (s[1] * sa[2] - s[2] * sa[1], s[2] * sa[0] - s[0] * sa[2], s[0] * sa[1] - s[1] * sa[0])
    c = 4.0 * (1.0 - q)
    return (
        a[0] + k * (8.0 * ssa[0] + c * sa[0]),
        a[1] + k * (8.0 * ssa[1] + c * sa[1]),
        a[2] + k * (8.0 * ssa[2] + c * sa[2]),
    )


@jit
def mrp_shadow_if_needed(x, i):
    """Switch sigma stored at x[i:i+3] to its shadow set when |sigma| > 1 (in place)."""
    q = x[i] * x[i] + x[i + 1] * x[i + 1] + x[i + 2] * x[i + 2]
    if q > 1.0:
        f = -1.0 / q
        x[i] *= f
        x[i + 1] *= f
        x[i + 2] *= f


# ---- unit quaternions ----------------------------------------------------------------------


@jit
def load4(a, i):
    return a[i], a[i + 1], a[i + 2], a[i + 3]


@jit
def quat_conj(q):
    return q[0], -q[1], -q[2], -q[3]


@jit
def quat_mul(a, b):
    """Hamilton product a * b."""
    return (
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    )


@jit
def quat_rotate(q, r):
    """The vector r rotated by the unit quaternion q (active rotation)."""
    w = (q[1], q[2], q[3])
    t = v.scale(2.0, v.cross(w, r))
    return v.add(r, v.add(v.scale(q[0], t), v.cross(w, t)))


@jit
def mrp_to_quat(s):
    s2 = v.dot(s, s)
    k = 2.0 / (1.0 + s2)
    return (1.0 - s2) / (1.0 + s2), k * s[0], k * s[1], k * s[2]


@jit
def quat_to_mrp(q):
    """MRP of the short rotation (|sigma| <= 1): the quaternion is taken with q0 >= 0."""
    sign = 1.0 if q[0] >= 0.0 else -1.0
    k = sign / (1.0 + sign * q[0])
    return k * q[1], k * q[2], k * q[3]


@jit
def angle_between(a, b):
    """Angle between two vectors [rad] (0 when either is zero)."""
    return math.atan2(math.sqrt(v.norm2(v.cross(a, b))), v.dot(a, b))


@jit
def rotate_about(k, angle, d):
    """d rotated by angle [rad] about the unit vector k (Rodrigues)."""
    c, s = math.cos(angle), math.sin(angle)
    return v.add(v.add(v.scale(c, d), v.scale(s, v.cross(k, d))), v.scale((1.0 - c) * v.dot(k, d), k))
