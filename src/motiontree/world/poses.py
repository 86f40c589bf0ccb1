"""Quaternion and pose helpers in the convention of the whole world package.

Quaternions are ``(w, x, y, z)``, scalar first, like MuJoCo (``mjData.xquat``); SciPy's
``Rotation`` uses ``(x, y, z, w)`` so never hand one to the other without
:func:`to_scipy_xyzw` / :func:`from_scipy_xyzw`. A pose ``(p, q)`` maps a point given in
the child frame to the parent frame: ``x_parent = p + R(q) @ x_child``.

Small hand-written numpy code instead of ``scipy.spatial.transform.Rotation`` because
these run per object per world change in the tick loop and SciPy's per-call overhead is
~10x larger for single rotations; ``tests/world/test_poses.py`` checks them against SciPy.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

IDENTITY_WXYZ: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)


def quat_multiply(q1: FloatArray, q2: FloatArray) -> FloatArray:
    """Hamilton product ``q1 ⊗ q2`` (apply ``q2`` first, then ``q1``)."""
    w1, x1, y1, z1 = q1
    w2, x2, y2, z2 = q2
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )


def quat_to_matrix(q: FloatArray) -> FloatArray:
    """Rotation matrix of a unit quaternion ``(w, x, y, z)``."""
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_rotate(q: FloatArray, v: FloatArray) -> FloatArray:
    """Rotate vector ``v`` by unit quaternion ``q``."""
    return quat_to_matrix(q) @ v


def compose(
    p_parent: FloatArray, q_parent: FloatArray, p_child: FloatArray, q_child: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """World pose of a child given the parent's world pose and the child's relative pose."""
    p = p_parent + quat_rotate(q_parent, p_child)
    q = quat_multiply(q_parent, q_child)
    # Renormalise so long chains do not drift away from unit length.
    q = q / np.linalg.norm(q)
    return p, q


def to_scipy_xyzw(q_wxyz: FloatArray) -> FloatArray:
    """Reorder ``(w, x, y, z)`` to SciPy's ``(x, y, z, w)``."""
    return np.asarray([q_wxyz[1], q_wxyz[2], q_wxyz[3], q_wxyz[0]], dtype=float)


def from_scipy_xyzw(q_xyzw: FloatArray) -> FloatArray:
    """Reorder SciPy's ``(x, y, z, w)`` to ``(w, x, y, z)``."""
    return np.asarray([q_xyzw[3], q_xyzw[0], q_xyzw[1], q_xyzw[2]], dtype=float)


def world_aabb_half_extents(q: FloatArray, size_m: FloatArray) -> FloatArray:
    """Half extents along world x, y, z of a box of full ``size_m`` rotated by ``q``.

    The axis-aligned bounding box of a rotated box has half extents ``|R| @ (size / 2)``,
    which is exact for the box's corners and never smaller than the box.
    """
    return np.abs(quat_to_matrix(q)) @ (np.asarray(size_m, dtype=float) * 0.5)
