"""MJCF of the motor block: a bore of convex segments with a lead-in chamfer, and the deck.

MuJoCo collides meshes as their convex hulls, so a hollow cylinder cannot be one mesh.
The bore is therefore a ring of ``n_segments`` pieces whose inner faces are tangent to the
bore circle (the polygon's inscribed radius is exactly ``bore_radius_m``, so the tightest
radial clearance is exactly ``radial_clearance_m``). Each segment is two convex pieces, in
the block frame whose origin is the bore opening centre on the deck top:

* bore piece (one mesh, placed ``n_segments`` times): wall and 45° lead-in chamfer in one
  convex prism, cross-section (r, z) = (bore, -bore_depth) → (ring_outer, -bore_depth) →
  (ring_outer, -h) → (bore + w, 0) → (bore, -h); the chamfer face runs from (bore, -h) to
  (bore + w, 0), the slanted top from (bore + w, 0) to (ring_outer, -h) lies under the
  deck ring, so nothing pokes above the deck
* deck ring box: r ∈ [bore + w, ring_outer], z ∈ [-h, 0]

plus four plates forming the rest of the square deck. A piece extended sideways past its
polygon corner stays inside the neighbour's material (for a convex polygon a face's plane
beyond its vertex lies outside it), so neighbours overlap without opening seams.

Why wall and chamfer are one prism (they were two boxes): the head, a cylinder, is collided
with every piece near it by MuJoCo's general convex collider (there is no cylinder-box
primitive), ~1 µs per pair whether they touch or not, and with the head in the opening
nearly every piece passes the bounding-box tests: 128 pieces instead of 192 cut MuJoCo's
collision time with the head in the bore by a third. The deck ring stays a separate piece
on purpose: merged into the prism too (one piece per segment, half the cost again), the
head rim over the deck/chamfer edge gets one contact normal (the minimal penetration,
vertical) instead of one per face, the chamfer stops guiding the head early and Shake
lost the bore from 3 mm in a harness test — a changed mechanism, so not done.
"""

from __future__ import annotations

import math

from motiontree.tasks.piston.params import PistonSceneParams

BLOCK_CONTACT_CLASS = "block"
BORE_SEGMENT_MESH = "bore_segment"
SIDE_OVERLAP = 1.02
"""Pieces are this much wider (in tan of the half angle) than their segment: no seams."""


def _f(*values: float) -> str:
    return " ".join(f"{v:.12g}" for v in values)


def _yaw_quat(angle: float) -> tuple[float, float, float, float]:
    return (math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2))


def segment_cross_section(p: PistonSceneParams) -> list[tuple[float, float]]:
    """The (r, z) pentagon of one bore piece (wall + chamfer), counter-clockwise."""
    r_b, w, h = p.bore_radius_m, p.chamfer_width_m, p.chamfer_height_m
    r_out, depth = p.ring_outer_radius_m, p.bore_depth_m
    return [(r_b, -depth), (r_out, -depth), (r_out, -h), (r_b + w, 0.0), (r_b, -h)]


def segment_vertices(p: PistonSceneParams) -> list[tuple[float, float, float]]:
    """Vertices of the bore piece at angle 0 (local x radial, y tangential, z up).

    Its side faces are radial planes, so the chamfer face (a trapezoid) stays planar.
    """
    tan_a = math.tan(math.pi / p.n_segments) * SIDE_OVERLAP
    return [(r, s * r * tan_a, z) for r, z in segment_cross_section(p) for s in (-1.0, 1.0)]


def block_asset_xml(p: PistonSceneParams) -> str:
    """The ``<mesh>`` of the bore piece, for the scene's ``<asset>`` section."""
    vertices = " ".join(_f(*v) for v in segment_vertices(p))
    return f'<mesh name="{BORE_SEGMENT_MESH}" vertex="{vertices}"/>'


def _deck_ring_box(name: str, angle: float, r_mid: float, half: tuple[float, ...]) -> str:
    """A box centred at radius ``r_mid`` and angle ``angle``; its local x is radial."""
    x, y, z = r_mid * math.cos(angle), r_mid * math.sin(angle), -half[2]
    return (
        f'<geom name="{name}" class="{BLOCK_CONTACT_CLASS}" type="box" '
        f'pos="{_f(x, y, z)}" quat="{_f(*_yaw_quat(angle))}" size="{_f(*half)}"/>'
    )


def block_body_xml(p: PistonSceneParams) -> str:
    """The ``<body name="block">`` element (static, no joint) placed at the nominal pose.

    Needs :func:`block_asset_xml` among the document's assets. The experiment moves the
    block to the true pose with :meth:`PistonScene.set_misalignment`.
    """
    n = p.n_segments
    r_b, w, h = p.bore_radius_m, p.chamfer_width_m, p.chamfer_height_m
    r_out = p.ring_outer_radius_m
    tan_a = math.tan(math.pi / n) * SIDE_OVERLAP
    deck_half = ((r_out - r_b - w) / 2, r_out * tan_a, h / 2)
    geoms: list[str] = []
    for i in range(n):
        a = 2.0 * math.pi * i / n
        geoms.append(
            f'<geom name="bore{i}" class="{BLOCK_CONTACT_CLASS}" type="mesh" '
            f'mesh="{BORE_SEGMENT_MESH}" quat="{_f(*_yaw_quat(a))}"/>'
        )
        geoms.append(_deck_ring_box(f"deckring{i}", a, r_b + w + deck_half[0], deck_half))
    s = r_out * math.cos(math.pi / n) / math.sqrt(2.0) * 0.999
    d, t = p.deck_half_size_m, p.deck_thickness_m
    plates = [
        ((0.0, (s + d) / 2), (d, (d - s) / 2)),
        ((0.0, -(s + d) / 2), (d, (d - s) / 2)),
        (((s + d) / 2, 0.0), ((d - s) / 2, s)),
        ((-(s + d) / 2, 0.0), ((d - s) / 2, s)),
    ]
    for k, ((px, py), (hx, hy)) in enumerate(plates):
        geoms.append(
            f'<geom name="deck{k}" class="{BLOCK_CONTACT_CLASS}" type="box" '
            f'pos="{_f(px, py, -t / 2)}" size="{_f(hx, hy, t / 2)}"/>'
        )
    body = "\n      ".join(geoms)
    return (
        f'<body name="block" pos="{_f(*p.deck_center_m)}">\n'
        f'      <site name="target" pos="0 0 0" size="0.003" rgba="0 1 0 1"/>\n'
        f"      {body}\n    </body>"
    )
