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
def mrp_shadow_if_needed(x, i):
    """Switch sigma stored at x[i:i+3] to its shadow set when |sigma| > 1 (in place)."""
    q = x[i] * x[i] + x[i + 1] * x[i + 1] + x[i + 2] * x[i + 2]
    if q > 1.0:
        f = -1.0 / q
        x[i] *= f
        x[i + 1] *= f
        x[i + 2] *= f
