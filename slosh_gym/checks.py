"""Field checks shared by every config schema (the spacecraft, the tasks, the run configs): each
returns the checked value or raises ``ValueError`` naming the field and the constraint, e.g.
``hub.mass: must be > 0 (got -1.0)``."""

from __future__ import annotations

import difflib
import math
import numbers
from collections.abc import Mapping
from typing import Any

import numpy as np


def field_error(path: str, constraint: str, value: Any) -> ValueError:
    return ValueError(f"{path}: {constraint} (got {value!r})")


def is_number(value: Any) -> bool:
    """A real number: Python or numpy ints and floats, not booleans (np.bool_ included)."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def check_number(path: str, value: Any) -> float:
    if not is_number(value):
        raise field_error(path, "must be a number", value)
    try:
        value = float(value)
    except OverflowError:
        raise field_error(path, "must be finite (too large for a float)", value) from None
    if not math.isfinite(value):
        raise field_error(path, "must be finite", value)
    return value


def check_positive(path: str, value: Any) -> float:
    value = check_number(path, value)
    if value <= 0.0:
        raise field_error(path, "must be > 0", value)
    return value


def check_non_negative(path: str, value: Any) -> float:
    value = check_number(path, value)
    if value < 0.0:
        raise field_error(path, "must be >= 0", value)
    return value


def check_bool(path: str, value: Any) -> bool:
    """true/false (Python or numpy booleans)."""
    if not isinstance(value, (bool, np.bool_)):
        raise field_error(path, "must be true or false", value)
    return bool(value)


def check_int(path: str, value: Any, minimum: int | None = None) -> int:
    """A whole number (a Python or numpy integer, or a whole float such as YAML's ``1e6``; not a
    boolean), optionally >= ``minimum``."""
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise field_error(path, "must be a whole number", value)
    value = int(value)
    if minimum is not None and value < minimum:
        raise field_error(path, f"must be >= {minimum}", value)
    return value


def check_real_array(path: str, value: Any) -> np.ndarray:
    """``value`` as a float64 array; ``ValueError`` for complex, string, boolean or object entries
    (which a float conversion would truncate or parse silently)."""
    arr = np.asarray(value)
    if arr.dtype.kind not in "iuf":
        raise field_error(path, f"must be real numbers (dtype {arr.dtype})", value)
    return arr.astype(np.float64, copy=False)


def is_sequence(value: Any) -> bool:
    return isinstance(value, (list, tuple)) or (isinstance(value, np.ndarray) and value.ndim > 0)


def check_list(path: str, value: Any) -> list[Any]:
    """A list (or tuple / 1-D array); None and a missing value mean an empty list."""
    if value is None:
        return []
    if not is_sequence(value):
        raise field_error(path, "must be a list", value)
    return list(value)


def check_name(path: str, value: Any) -> str:
    if not isinstance(value, str) or not value:
        raise field_error(path, "must be a non-empty string", value)
    return value


def check_text(path: str, value: Any) -> str:
    if not isinstance(value, str):
        raise field_error(path, "must be a string", value)
    return value


def unknown_keys_error(path: str, unknown: list[str], allowed: set[str]) -> ValueError:
    """"unknown field(s) ..." with the closest allowed name for each near-miss."""
    hints = [f"{k!r} (did you mean {m[0]!r}?)" if (m := difflib.get_close_matches(str(k), sorted(allowed), 1, 0.6))
             else repr(k) for k in unknown]
    return ValueError(f"{path or 'config'}: unknown field(s) {', '.join(hints)}; allowed: {sorted(allowed)}")


def check_keys(path: str, data: Any, allowed: set[str], required: set[str]) -> Mapping[str, Any]:
    if not isinstance(data, Mapping):
        raise field_error(path or "config", "must be a mapping", data)
    unknown = sorted((k for k in data if k not in allowed), key=str)
    if unknown:
        raise unknown_keys_error(path, unknown, allowed)
    missing = sorted(required - set(data))
    if missing:
        raise ValueError(f"{path or 'config'}: missing required field(s) {missing}")
    return data


# --------------------------------------------------------------------------------------------
# vectors, matrices and frames of the spacecraft schema and its effector sections


def check_vec3(path: str, value: Any) -> tuple[float, float, float]:
    """A list of 3 finite numbers."""
    if not is_sequence(value) or len(value) != 3:
        raise field_error(path, "must be a list of 3 numbers", value)
    x, y, z = (check_number(f"{path}[{k}]", c) for k, c in enumerate(value))
    return x, y, z


def check_unit(path: str, value: Any) -> tuple[float, float, float]:
    """A direction, scaled to unit length (kept as given when it already is unit)."""
    vec = np.array(check_vec3(path, value))
    big = float(np.abs(vec).max())
    if big == 0.0:
        raise field_error(path, "must be a non-zero direction", value)
    scaled = vec / big  # no overflow in the norm of [1e308, 1e308, 0]
    norm = float(np.linalg.norm(scaled))
    if abs(big * norm - 1.0) <= 4.0 * np.finfo(float).eps:  # already unit: dividing again may move the last bit
        x, y, z = (float(c) for c in vec)
    else:
        x, y, z = (float(c) for c in scaled / norm)
    return x, y, z


def check_matrix33(path: str, value: Any) -> np.ndarray:
    """3x3 from a 3x3 nested list, a 3-list (diagonal) or a scalar (isotropic)."""
    if is_number(value):
        return check_number(path, value) * np.eye(3)
    if not is_sequence(value) or len(value) != 3:
        raise field_error(path, "must be a 3x3 matrix, a list of 3 diagonal entries or a scalar", value)
    if not any(is_sequence(r) for r in value):
        return np.diag(check_vec3(path, value))
    return np.array([check_vec3(f"{path}[{i}]", row) for i, row in enumerate(value)])


def check_symmetric(path: str, mat: np.ndarray) -> None:
    """A symmetric matrix (to 1e-12 relative)."""
    if not np.allclose(mat, mat.T, rtol=1e-12, atol=1e-12 * max(1.0, float(np.abs(mat).max()))):
        raise field_error(path, "must be symmetric", mat.tolist())


def check_inertia(path: str, value: Any) -> tuple[tuple[float, ...], ...]:
    """An inertia matrix (the forms of ``check_matrix33``): symmetric, positive definite, triangle inequality."""
    mat = check_matrix33(path, value)
    check_symmetric(path, mat)
    eig = np.linalg.eigvalsh(mat)
    if eig.min() <= 0.0:
        raise field_error(path, "must be positive definite", mat.tolist())
    if eig[0] + eig[1] < eig[2] * (1.0 - 1e-12):
        raise field_error(path, "principal moments must satisfy the triangle inequality", eig.tolist())
    return tuple(tuple(float(c) for c in row) for row in mat)


def check_damping(path: str, value: Any) -> tuple[tuple[float, ...], ...]:
    """A damping matrix (the forms of ``check_matrix33``): symmetric positive semi-definite."""
    mat = check_matrix33(path, value)
    check_symmetric(path, mat)
    if np.linalg.eigvalsh(mat).min() < -1e-12 * max(1.0, float(np.abs(mat).max())):
        raise field_error(path, "must be positive semi-definite", mat.tolist())
    return tuple(tuple(float(c) for c in row) for row in mat)


FRAME_TOL = 1e-9  # |[P0][P0]^T - [I]| entries: unit length and orthogonality to ~9 digits


def check_frame(path: str, rows: Any) -> tuple[tuple[float, ...], ...]:
    """Rows pHat_01..03 of a right-handed orthonormal frame."""
    mat = np.array([check_vec3(f"{path}[{i}]", r) for i, r in enumerate(rows)])
    if not np.allclose(mat @ mat.T, np.eye(3), rtol=0.0, atol=FRAME_TOL):
        raise field_error(path, f"pHat_01..03 must be orthonormal (to {FRAME_TOL:g})", mat.tolist())
    if np.linalg.det(mat) < 0.0:
        raise field_error(path, "pHat_01..03 must be right-handed (pHat_01 x pHat_02 = pHat_03)", mat.tolist())
    return tuple(tuple(float(c) for c in row) for row in mat)


def check_at_rest_if_locked(path: str, locked: bool, motion: dict[str, float]) -> None:
    """A locked slosh mass sits at its rest position: every initial angle, offset and rate is 0."""
    moving = {key: value for key, value in motion.items() if value != 0.0}
    if locked and moving:
        key = sorted(moving)[0]
        raise field_error(f"{path}.{key}", "must be 0 for a locked slosh mass (it is held at rest)", moving[key])
