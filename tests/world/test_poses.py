"""Quaternion helpers (w, x, y, z) agree with SciPy's (x, y, z, w) Rotation."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from motiontree.world.poses import (
    compose,
    from_scipy_xyzw,
    quat_multiply,
    quat_rotate,
    quat_to_matrix,
    to_scipy_xyzw,
    world_aabb_half_extents,
)

unit = st.floats(-1.0, 1.0, allow_nan=False)


@st.composite
def quaternion(draw: st.DrawFn) -> np.ndarray:
    q = np.array([draw(unit) for _ in range(4)])
    n = np.linalg.norm(q)
    return q / n if n > 1e-3 else np.array([1.0, 0.0, 0.0, 0.0])


vec = st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3).map(np.array)


@given(quaternion(), vec)
def test_rotate_matches_scipy(q: np.ndarray, v: np.ndarray) -> None:
    r = Rotation.from_quat(to_scipy_xyzw(q))
    np.testing.assert_allclose(quat_rotate(q, v), r.apply(v), atol=1e-12)
    np.testing.assert_allclose(quat_to_matrix(q), r.as_matrix(), atol=1e-12)


@given(quaternion(), quaternion())
def test_multiply_matches_scipy_composition(q1: np.ndarray, q2: np.ndarray) -> None:
    r = Rotation.from_quat(to_scipy_xyzw(q1)) * Rotation.from_quat(to_scipy_xyzw(q2))
    ours = quat_multiply(q1, q2)
    theirs = from_scipy_xyzw(r.as_quat())
    # q and -q are the same rotation
    assert min(np.abs(ours - theirs).max(), np.abs(ours + theirs).max()) < 1e-9


@given(quaternion(), vec, quaternion(), vec, vec)
def test_compose_maps_points_like_chained_frames(
    qp: np.ndarray, pp: np.ndarray, qc: np.ndarray, pc: np.ndarray, x: np.ndarray
) -> None:
    p, q = compose(pp, qp, pc, qc)
    np.testing.assert_allclose(
        p + quat_rotate(q, x), pp + quat_rotate(qp, pc + quat_rotate(qc, x)), atol=1e-9
    )
    assert abs(np.linalg.norm(q) - 1.0) < 1e-12


@given(quaternion(), st.lists(st.floats(0.0, 1.0), min_size=3, max_size=3).map(np.array))
def test_aabb_bounds_every_rotated_corner_tightly(q: np.ndarray, size: np.ndarray) -> None:
    half = world_aabb_half_extents(q, size)
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    corners = (quat_to_matrix(q) @ (signs * size / 2).T).T
    assert np.all(np.abs(corners) <= half + 1e-12)
    np.testing.assert_allclose(np.abs(corners).max(axis=0), half, atol=1e-12)


def test_wxyz_convention_quarter_turn_about_z() -> None:
    s = np.sqrt(0.5)
    q = np.array([s, 0.0, 0.0, s])  # w first: 90 deg about +z
    np.testing.assert_allclose(
        quat_rotate(q, np.array([1.0, 0.0, 0.0])), [0.0, 1.0, 0.0], atol=1e-12
    )
