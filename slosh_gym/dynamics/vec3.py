"""Small fixed-size linear algebra for the compiled core.

Vectors are 3-tuples and matrices are row-major 9-tuples of float64. Tuples live in
registers inside numba code, so none of these helpers allocates.
"""

from __future__ import annotations

from slosh_gym.dynamics.jit import inline as jit

ZERO3 = (0.0, 0.0, 0.0)
ZERO33 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
EYE33 = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)


@jit
def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@jit
def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@jit
def scale(s, a):
    return (s * a[0], s * a[1], s * a[2])


@jit
def axpy(s, a, b):
    """s * a + b."""
    return (s * a[0] + b[0], s * a[1] + b[1], s * a[2] + b[2])


@jit
def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@jit
def cross(a, b):
    return (
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    )


@jit
def norm2(a):
    return a[0] * a[0] + a[1] * a[1] + a[2] * a[2]


@jit
def madd(A, B):
    return (
        A[0] + B[0], A[1] + B[1], A[2] + B[2],
        A[3] + B[3], A[4] + B[4], A[5] + B[5],
        A[6] + B[6], A[7] + B[7], A[8] + B[8],
    )


@jit
def msub(A, B):
    return (
        A[0] - B[0], A[1] - B[1], A[2] - B[2],
        A[3] - B[3], A[4] - B[4], A[5] - B[5],
        A[6] - B[6], A[7] - B[7], A[8] - B[8],
    )


@jit
def mscale(s, A):
    return (
        s * A[0], s * A[1], s * A[2],
        s * A[3], s * A[4], s * A[5],
        s * A[6], s * A[7], s * A[8],
    )


@jit
def mv(A, v):
    """[A] v."""
    return (
        A[0] * v[0] + A[1] * v[1] + A[2] * v[2],
        A[3] * v[0] + A[4] * v[1] + A[5] * v[2],
        A[6] * v[0] + A[7] * v[1] + A[8] * v[2],
    )


@jit
def mtv(A, v):
    """[A]^T v."""
    return (
        A[0] * v[0] + A[3] * v[1] + A[6] * v[2],
        A[1] * v[0] + A[4] * v[1] + A[7] * v[2],
        A[2] * v[0] + A[5] * v[1] + A[8] * v[2],
    )


@jit
def mm(A, B):
    """[A][B]."""
    return (
        A[0] * B[0] + A[1] * B[3] + A[2] * B[6],
        A[0] * B[1] + A[1] * B[4] + A[2] * B[7],
        A[0] * B[2] + A[1] * B[5] + A[2] * B[8],
        A[3] * B[0] + A[4] * B[3] + A[5] * B[6],
        A[3] * B[1] + A[4] * B[4] + A[5] * B[7],
        A[3] * B[2] + A[4] * B[5] + A[5] * B[8],
        A[6] * B[0] + A[7] * B[3] + A[8] * B[6],
        A[6] * B[1] + A[7] * B[4] + A[8] * B[7],
        A[6] * B[2] + A[7] * B[5] + A[8] * B[8],
    )


@jit
def transpose(A):
    return (A[0], A[3], A[6], A[1], A[4], A[7], A[2], A[5], A[8])


@jit
def outer(a, b):
    """a b^T."""
    return (
        a[0] * b[0], a[0] * b[1], a[0] * b[2],
        a[1] * b[0], a[1] * b[1], a[1] * b[2],
        a[2] * b[0], a[2] * b[1], a[2] * b[2],
    )


@jit
def tilde(a):
    """Skew-symmetric cross-product matrix: tilde(a) b == cross(a, b)."""
    return (0.0, -a[2], a[1], a[2], 0.0, -a[0], -a[1], a[0], 0.0)


@jit
def tilde_tilde_t(a):
    """[a~][a~]^T = |a|^2 [I] - a a^T: the point-mass inertia factor (memo 000 Eq. 22)."""
    s = norm2(a)
    return (
        s - a[0] * a[0], -a[0] * a[1], -a[0] * a[2],
        -a[1] * a[0], s - a[1] * a[1], -a[1] * a[2],
        -a[2] * a[0], -a[2] * a[1], s - a[2] * a[2],
    )


@jit
def sym_inv(A):
    """Inverse of a symmetric 3x3 matrix by cofactors (reads the upper triangle only)."""
    a, b, c, d, e, f = A[0], A[1], A[2], A[4], A[5], A[8]
    c00 = d * f - e * e
    c01 = c * e - b * f
    c02 = b * e - c * d
    r = 1.0 / (a * c00 + b * c01 + c * c02)
    i00 = c00 * r
    i01 = c01 * r
    i02 = c02 * r
    i11 = (a * f - c * c) * r
    i12 = (b * c - a * e) * r
    i22 = (a * d - b * b) * r
    return (i00, i01, i02, i01, i11, i12, i02, i12, i22)


@jit
def sym_mtm(A, B):
    """[A]^T [B] when the product is known to be symmetric (upper triangle computed, mirrored)."""
    m00 = A[0] * B[0] + A[3] * B[3] + A[6] * B[6]
    m01 = A[0] * B[1] + A[3] * B[4] + A[6] * B[7]
    m02 = A[0] * B[2] + A[3] * B[5] + A[6] * B[8]
    m11 = A[1] * B[1] + A[4] * B[4] + A[7] * B[7]
    m12 = A[1] * B[2] + A[4] * B[5] + A[7] * B[8]
    m22 = A[2] * B[2] + A[5] * B[5] + A[8] * B[8]
    return (m00, m01, m02, m01, m11, m12, m02, m12, m22)


@jit
def load3(a, i):
    """Three consecutive entries of a flat array as a vector."""
    return (a[i], a[i + 1], a[i + 2])


@jit
def load33(a, i):
    """Nine consecutive entries of a flat array as a row-major matrix."""
    return (a[i], a[i + 1], a[i + 2], a[i + 3], a[i + 4], a[i + 5], a[i + 6], a[i + 7], a[i + 8])


@jit
def store3(a, i, v):
    a[i] = v[0]
    a[i + 1] = v[1]
    a[i + 2] = v[2]


@jit
def clip(value, lo, hi):
    """value clamped to [lo, hi]."""
    return min(max(value, lo), hi)
