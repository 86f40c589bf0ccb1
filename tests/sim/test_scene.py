"""The generated scene: the bore really has the clearance, the block moves, truth reports."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from motiontree.sim.errors import SceneParameterError
from motiontree.sim.params import PistonSceneParams
from motiontree.sim.scene import PistonScene, scene_xml


def _place_gantry_head(scene: PistonScene, rel_bore: np.ndarray) -> None:
    """Put the gantry's head centre at ``rel_bore`` from the true bore opening centre."""
    m, d = scene.model, scene.data
    mujoco.mj_resetData(m, d)
    mujoco.mj_forward(m, d)
    want = scene.true_target_position() + rel_bore
    have = d.site_xpos[scene.tool_site].copy()
    for axis, name in enumerate(("gantry_x", "gantry_y", "gantry_z")):
        d.qpos[m.jnt_qposadr[m.joint(name).id]] += want[axis] - have[axis]
    mujoco.mj_forward(m, d)


def _head_touches(scene: PistonScene) -> bool:
    m, d = scene.model, scene.data
    head = m.geom("head").id
    return any(
        head in (int(d.contact[i].geom1), int(d.contact[i].geom2)) and d.contact[i].dist < 0
        for i in range(d.ncon)
    )


@pytest.fixture(scope="module")
def scene() -> PistonScene:
    return PistonScene(robot="gantry")


def _bore_piece_vertices(scene: PistonScene, i: int) -> np.ndarray:
    """World vertices of bore piece ``i`` (MuJoCo re-centres meshes; geom pose undoes it).

    Mesh vertices are stored as float32: 0.1 µm is the precision asked below (≪ clearance).
    """
    m, d = scene.model, scene.data
    g = m.geom(f"bore{i}").id
    mesh = int(m.geom_dataid[g])
    adr, num = int(m.mesh_vertadr[mesh]), int(m.mesh_vertnum[mesh])
    local = np.asarray(m.mesh_vert[adr : adr + num], dtype=float)
    return d.geom_xpos[g] + local @ d.geom_xmat[g].reshape(3, 3).T


def test_wall_faces_are_tangent_to_the_bore_circle(scene: PistonScene) -> None:
    mujoco.mj_forward(scene.model, scene.data)
    axis = scene.true_target_position()
    p = scene.params
    for i in range(p.n_segments):
        a = 2.0 * np.pi * i / p.n_segments
        radial = np.array([np.cos(a), np.sin(a), 0.0])
        inner = ((_bore_piece_vertices(scene, i) - axis) @ radial).min()
        assert inner == pytest.approx(p.bore_radius_m, abs=1e-7)


def test_chamfer_face_runs_from_bore_to_opening(scene: PistonScene) -> None:
    mujoco.mj_forward(scene.model, scene.data)
    p = scene.params
    rel = _bore_piece_vertices(scene, 0) - scene.true_target_position()  # angle 0: r = x
    for r, z in ((p.bore_radius_m, -p.chamfer_height_m), (p.opening_radius_m, 0.0)):
        # the face's two edges at (r, z) are vertices of the piece, and nothing is above z = 0
        assert np.min(np.hypot(rel[:, 0] - r, rel[:, 2] - z)) == pytest.approx(0.0, abs=1e-7)
    assert rel[:, 2].max() == pytest.approx(0.0, abs=1e-7)


def test_centred_head_fits_and_the_clearance_is_real(scene: PistonScene) -> None:
    c = scene.params.radial_clearance_m
    inside = np.array([0.0, 0.0, -0.03])
    _place_gantry_head(scene, inside)
    assert not _head_touches(scene)
    _place_gantry_head(scene, inside + np.array([0.8 * c, 0.0, 0.0]))
    assert not _head_touches(scene)
    _place_gantry_head(scene, inside + np.array([c + 1e-4, 0.0, 0.0]))
    assert _head_touches(scene)


def test_misalignment_moves_only_the_true_target() -> None:
    s = PistonScene(robot="gantry")
    nominal = s.nominal_target_position()
    s.set_misalignment((0.003, -0.002))
    np.testing.assert_allclose(s.true_target_position(), nominal + np.array([0.003, -0.002, 0.0]))
    np.testing.assert_allclose(s.nominal_target_position(), nominal)
    truth = s.truth()
    np.testing.assert_allclose(truth.block_offset_m, [0.003, -0.002, 0.0])
    np.testing.assert_allclose(s.data.xpos[s.block_body], nominal + np.array([0.003, -0.002, 0.0]))


@pytest.mark.parametrize("bad", [(0.001,), (0.0, float("nan")), (1.0, 2.0, 3.0, 4.0)])
def test_bad_misalignment_is_rejected(bad: tuple[float, ...]) -> None:
    with pytest.raises(SceneParameterError) as info:
        PistonScene(robot="gantry").set_misalignment(bad)
    assert info.value.field == "offset_m"


def test_unknown_robot_is_rejected() -> None:
    with pytest.raises(SceneParameterError) as info:
        scene_xml(PistonSceneParams(), "ur5")  # type: ignore[arg-type]
    assert info.value.field == "robot"


def test_truth_at_rest_has_no_contact(scene: PistonScene) -> None:
    mujoco.mj_resetData(scene.model, scene.data)
    mujoco.mj_forward(scene.model, scene.data)
    truth = scene.truth()
    assert not truth.head_bore_contact and not truth.rod_block_contact
    assert not truth.inserted
    assert truth.head_depth_m < 0.0
    assert truth.max_penetration_m == 0.0


def test_raw_step_rate_is_measured(scene: PistonScene) -> None:
    assert scene.measure_raw_step_rate(steps=200) > 100.0


def test_iiwa_scene_builds_with_seven_actuated_joints() -> None:
    s = PistonScene(robot="iiwa")
    assert s.model.nu == 7
    assert s.model.nv == 8  # 7 arm joints + the free wrist pin


def test_a_positive_rod_angle_turns_the_big_end_towards_minus_x() -> None:
    # the sign convention Truth.rod_angle_rad documents (the pin is along +y, piston upright)
    s = PistonScene(robot="gantry")
    mujoco.mj_forward(s.model, s.data)
    plumb = s.truth().big_end_offset_m[0]
    s.data.qpos[s.pin_qpos] = 0.1
    mujoco.mj_forward(s.model, s.data)
    t = s.truth()
    assert t.rod_angle_rad == 0.1
    assert t.big_end_offset_m[0] - plumb < -0.01  # ~14 mm at 0.1 rad, towards -x
