"""Modified Rodrigues parameters (MRP): kinematics, DCM and shadow-set switching."""

from __future__ import annotations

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
