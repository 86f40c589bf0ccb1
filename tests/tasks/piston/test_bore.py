"""The generated engine block: the bore really has the clearance, the chamfer leads in, the
block moves to its true pose; the payload's rod swings the documented way."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from motiontree.sim import SimScene
from motiontree.tasks.piston.params import PistonSceneParams
from tests.sim.scenes import TARGET, move_block, piston_scene

P = PistonSceneParams()


def _place_gantry_head(scene: SimScene, rel_bore: np.ndarray) -> None:
    """Put the gantry's head centre at ``rel_bore`` from the true bore opening centre."""
    m, d = scene.model, scene.data
    mujoco.mj_resetData(m, d)
    mujoco.mj_forward(m, d)
    want = d.site_xpos[scene.site_id("target")] + rel_bore
    have = d.site_xpos[scene.tcp_site].copy()
    for axis in range(3):
        d.qpos[scene.robot_qpos[axis]] += want[axis] - have[axis]
    mujoco.mj_forward(m, d)


def _head_touches(scene: SimScene) -> bool:
    m, d = scene.model, scene.data
    head = m.geom("tool/head").id
    return any(
        head in (int(d.contact[i].geom1), int(d.contact[i].geom2)) and d.contact[i].dist < 0
        for i in range(d.ncon)
    )


@pytest.fixture(scope="module")
def scene() -> SimScene:
    return piston_scene("gantry")


def _bore_piece_vertices(scene: SimScene, i: int) -> np.ndarray:
    """World vertices of bore piece ``i`` (MuJoCo re-centres meshes; geom pose undoes it).

    Mesh vertices are stored as float32: 0.1 µm is the precision asked below (≪ clearance).
    """
    m, d = scene.model, scene.data
    g = m.geom(f"bore{i}").id
    mesh = int(m.geom_dataid[g])
    adr, num = int(m.mesh_vertadr[mesh]), int(m.mesh_vertnum[mesh])
    local = np.asarray(m.mesh_vert[adr : adr + num], dtype=float)
    return d.geom_xpos[g] + local @ d.geom_xmat[g].reshape(3, 3).T


def test_wall_faces_are_tangent_to_the_bore_circle(scene: SimScene) -> None:
    mujoco.mj_forward(scene.model, scene.data)
    for i in range(P.n_segments):
        a = 2.0 * np.pi * i / P.n_segments
        radial = np.array([np.cos(a), np.sin(a), 0.0])
        inner = ((_bore_piece_vertices(scene, i) - TARGET) @ radial).min()
        assert inner == pytest.approx(P.bore_radius_m, abs=1e-7)


def test_chamfer_face_runs_from_bore_to_opening(scene: SimScene) -> None:
    mujoco.mj_forward(scene.model, scene.data)
    rel = _bore_piece_vertices(scene, 0) - TARGET  # angle 0: r = x
    for r, z in ((P.bore_radius_m, -P.chamfer_height_m), (P.opening_radius_m, 0.0)):
        # the face's two edges at (r, z) are vertices of the piece, and nothing is above z = 0
        assert np.min(np.hypot(rel[:, 0] - r, rel[:, 2] - z)) == pytest.approx(0.0, abs=1e-7)
    assert rel[:, 2].max() == pytest.approx(0.0, abs=1e-7)


def test_centred_head_fits_and_the_clearance_is_real(scene: SimScene) -> None:
    c = P.radial_clearance_m
    inside = np.array([0.0, 0.0, -0.03])
    _place_gantry_head(scene, inside)
    assert not _head_touches(scene)
    _place_gantry_head(scene, inside + np.array([0.8 * c, 0.0, 0.0]))
    assert not _head_touches(scene)
    _place_gantry_head(scene, inside + np.array([c + 1e-4, 0.0, 0.0]))
    assert _head_touches(scene)


def test_the_placement_error_moves_the_block_and_its_target_site() -> None:
    s = piston_scene("gantry")
    move_block(s, (0.003, -0.002, 0.0))
    np.testing.assert_allclose(
        s.data.site_xpos[s.site_id("target")], TARGET + np.array([0.003, -0.002, 0.0])
    )


def test_iiwa_scene_builds_with_seven_actuated_joints() -> None:
    s = piston_scene("iiwa")
    assert s.model.nu == 7
    assert s.model.nv == 8  # 7 arm joints + the free wrist pin


def test_a_positive_rod_angle_turns_the_big_end_towards_minus_x() -> None:
    # the sign convention of the piston task's rod_angle_rad truth probe (pin along +y)
    s = piston_scene("gantry")
    mujoco.mj_forward(s.model, s.data)
    big_end = s.site_id("tool/big_end_bottom")
    plumb = float(s.data.site_xpos[big_end][0])
    s.data.qpos[s.model.jnt_qposadr[s.joint_id("tool/pin")]] = 0.1
    mujoco.mj_forward(s.model, s.data)
    assert float(s.data.site_xpos[big_end][0]) - plumb < -0.01  # ~14 mm at 0.1 rad, to -x


def test_the_head_bottom_site_is_half_a_head_below_the_tool_point(scene: SimScene) -> None:
    mujoco.mj_forward(scene.model, scene.data)
    d = scene.data
    drop = d.site_xpos[scene.tcp_site] - d.site_xpos[scene.site_id("tool/head_bottom")]
    np.testing.assert_allclose(drop, [0.0, 0.0, P.head_height_m / 2], atol=1e-12)
