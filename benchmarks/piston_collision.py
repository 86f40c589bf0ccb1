"""MuJoCo's collision cost per step for head/bore representations.

Not a test, and nothing here ships: it measures whether a different collision
representation of the piston head (and of the bore) would make the gantry trial reach
30x real time, which needs <= ~6 us of ``mj_collision`` per 1 ms period in contact
(the Python side of a period is ~18 us, MuJoCo's free step ~9 us, the 20 Hz side ~3.5 us).

Variants, all built by rewriting the shipped scene's MJCF (the piston task's environment
and tool, :mod:`motiontree.tasks.piston.scene`) and assembled on the gantry
(:class:`~motiontree.sim.scene.SimScene`, mounted as the task mounts it):

* ``shipped``: head cylinder vs 64 wall+chamfer mesh prisms + 64 deck-ring boxes (GJK);
* ``mesh_head``: the head as a 48-gon convex mesh (still GJK);
* ``no_multiccd``: shipped without the multiccd flag;
* ``rim_spheres``: the head's bottom and top rims as 64 spheres each (r 0.5 mm, outer
  point on the head radius; sag between spheres 0.05 mm, as the bore polygon's) and the
  bore as three boxes per segment (wall, chamfer, deck ring): every head pair is a native
  sphere-box test. Drops the head's side surface between the rims (see docs);
* ``side_capsules``: the head as 64 vertical capsules (r 0.5 mm, the whole height), bore
  as boxes: keeps the side surface, capsule-box is native.

For each, ``mj_collision`` is timed (MuJoCo's own timers, ``data.timer``, mean of 2000
calls) at five static states: free (head 5 cm above), in the bore 20 mm deep 0.1 mm off
axis, the same tilted 3 mrad, on the chamfer 0.8 mm off, on the deck 3 mm off.

Run: ``.venv/bin/python benchmarks/piston_collision.py``
"""

from __future__ import annotations

import math
import re
import time
from collections.abc import Callable

import mujoco
import numpy as np

from motiontree.sim import GANTRY, Mount, SimScene, ToolModel
from motiontree.tasks.piston.params import PistonSceneParams
from motiontree.tasks.piston.scene import engine_block_xml, piston_tool_xml

GANTRY_MOUNT = Mount((0.5, 0.0, 0.7))
"""Where the piston task mounts the gantry (task.yaml)."""
Variant = tuple[str, str]
"""(environment MJCF, tool MJCF) of one collision representation."""

RHO_M = 0.0005
N_RIM = 64


def _f(*v: float) -> str:
    return " ".join(f"{x:.9g}" for x in v)


def _head_off(xml: str, p: PistonSceneParams, extra: str) -> str:
    # The cylinder stays as the visual only; ``extra`` is the collision representation.
    size = _f(p.head_radius_m, p.head_height_m / 2)
    visual = f'<geom name="head" type="cylinder" contype="0" conaffinity="0" size="{size}"/>'
    return re.sub(r'<geom name="head"[^>]*/>', visual + extra, xml)


def _ring(p: PistonSceneParams, geom: Callable[[float, float], str]) -> str:
    r = p.head_radius_m - RHO_M
    return "".join(
        geom(r * math.cos(2 * math.pi * i / N_RIM), r * math.sin(2 * math.pi * i / N_RIM))
        for i in range(N_RIM)
    )


def _box_bore(xml: str, p: PistonSceneParams) -> str:
    """The mesh prisms replaced by a wall box and a 45 deg chamfer box per segment."""
    n, r_b, r_out = p.n_segments, p.bore_radius_m, p.ring_outer_radius_m
    h, w = p.chamfer_height_m, p.chamfer_width_m
    tan_a = math.tan(math.pi / n) * 1.02
    wall = ((r_out - r_b) / 2, r_out * tan_a, (p.bore_depth_m - h) / 2)
    face = math.hypot(w, h)
    thick = max(0.002, 2 * face)
    n_r, n_z = h / face, -w / face
    c_r, c_z = r_b + w / 2 + n_r * thick / 2, -h / 2 + n_z * thick / 2
    cham = (thick / 2, (r_b + w) * tan_a, face / 2)
    tilt = math.atan2(-n_z, n_r)

    def box(
        name: str, a: float, r_mid: float, z_mid: float, half: tuple[float, ...], t: float
    ) -> str:
        cz, sz, cy, sy = math.cos(a / 2), math.sin(a / 2), math.cos(t / 2), math.sin(t / 2)
        return (
            f'<geom name="{name}" class="block" type="box" '
            f'pos="{_f(r_mid * math.cos(a), r_mid * math.sin(a), z_mid)}" '
            f'quat="{_f(cz * cy, -sz * sy, cz * sy, sz * cy)}" size="{_f(*half)}"/>'
        )

    def rep(mo: re.Match[str]) -> str:
        i = int(mo.group(1))
        a = 2 * math.pi * i / n
        return box(f"wall{i}", a, r_b + wall[0], -(h + wall[2]), wall, 0.0) + box(
            f"chamfer{i}", a, c_r, c_z, cham, tilt
        )

    return re.sub(r'<geom name="bore(\d+)" class="block" type="mesh"[^>]*/>', rep, xml)


def variants(p: PistonSceneParams) -> dict[str, Variant]:
    env, tool = engine_block_xml(p), piston_tool_xml(p)
    hh = p.head_height_m / 2
    k = 48
    verts = " ".join(
        _f(
            p.head_radius_m * math.cos(2 * math.pi * i / k),
            p.head_radius_m * math.sin(2 * math.pi * i / k),
            z,
        )
        for i in range(k)
        for z in (-hh, hh)
    )
    mesh = tool.replace(
        "<worldbody>", f'<asset><mesh name="headmesh" vertex="{verts}"/></asset><worldbody>'
    )
    mesh = re.sub(r'type="cylinder"\s+size="[^"]*"', 'type="mesh" mesh="headmesh"', mesh)

    def sphere(z: float) -> Callable[[float, float], str]:
        return lambda x, y: (
            f'<geom class="payload" type="sphere" size="{RHO_M}" pos="{_f(x, y, z)}" mass="0"/>'
        )

    def capsule(x: float, y: float) -> str:
        return (
            f'<geom class="payload" type="capsule" size="{_f(RHO_M, hh - RHO_M)}" '
            f'pos="{_f(x, y, 0.0)}" mass="0"/>'
        )

    rims = _ring(p, sphere(-hh + RHO_M)) + _ring(p, sphere(hh - RHO_M))
    box_bore = _box_bore(env, p)
    return {
        "shipped": (env, tool),
        "mesh_head": (env, mesh),
        "no_multiccd": (env.replace('<flag multiccd="enable"/>', ""), tool),
        "rim_spheres": (box_bore, _head_off(tool, p, rims)),
        "side_capsules": (box_bore, _head_off(tool, p, _ring(p, capsule))),
    }


def scene_of(variant: Variant) -> SimScene:
    """The gantry scene of one variant, assembled as the piston task assembles it."""
    env, tool = variant
    return SimScene(
        mujoco.MjSpec.from_string(env),
        GANTRY,
        ToolModel(lambda: mujoco.MjSpec.from_string(tool), "gripper", "tool", "ft"),
        GANTRY_MOUNT,
    )


def collision_us(
    variant: Variant, p: PistonSceneParams, calls: int = 2000
) -> dict[str, tuple[float, int]]:
    """Mean ``mj_collision`` us (MuJoCo's timer) and contact count at the five states."""
    scene = scene_of(variant)
    m, d = scene.model, scene.data
    tool = scene.site_id("tool/tool")
    target = np.array(p.deck_center_m)
    hh = p.head_height_m / 2

    def adr(name: str) -> int:
        return int(m.jnt_qposadr[scene.joint_id("robot/" + name)])

    states = {
        "free": (0.0, 0.05, 0.0),
        "in bore 0.1 mm off": (1e-4, -0.02, 0.0),
        "in bore tilted": (0.0, -0.02, 0.003),
        "on chamfer 0.8 mm": (8e-4, hh - 4e-4, 0.0),
        "on deck 3 mm": (3e-3, hh - 1e-5, 0.0),
    }
    out: dict[str, tuple[float, int]] = {}
    for name, (dx, dz, tilt) in states.items():
        mujoco.mj_resetData(m, d)
        mujoco.mj_forward(m, d)
        move = target + np.array([dx, 0.0, dz]) - d.site_xpos[tool]
        for k, j in enumerate(("gantry_x", "gantry_y", "gantry_z")):
            d.qpos[adr(j)] += move[k]
        d.qpos[adr("wrist_ry")] = tilt
        mujoco.mj_forward(m, d)
        d.timer[mujoco.mjtTimer.mjTIMER_POS_COLLISION].duration = 0.0
        d.timer[mujoco.mjtTimer.mjTIMER_POS_COLLISION].number = 0
        for _ in range(calls):
            mujoco.mj_collision(m, d)
        t = d.timer[mujoco.mjtTimer.mjTIMER_POS_COLLISION]
        out[name] = (t.duration / max(1, t.number), int(d.ncon))
    return out


def main() -> None:
    # MuJoCo's timers only run with a time callback installed (microseconds here).
    mujoco.set_mjcb_time(lambda: time.perf_counter() * 1e6)
    p = PistonSceneParams()
    for label, variant in variants(p).items():
        cells = "  ".join(
            f"{s} {us:6.1f} us ({n:3d} con)" for s, (us, n) in collision_us(variant, p).items()
        )
        print(f"{label:14s} {cells}")


if __name__ == "__main__":
    main()
