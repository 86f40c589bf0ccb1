"""MJCF of the motor block: a bore of convex boxes, a lead-in chamfer and the deck.

MuJoCo collides meshes as their convex hulls, so a hollow cylinder cannot be one mesh.
The bore is therefore a ring of ``n_segments`` boxes whose inner faces are tangent to the
bore circle (the polygon's inscribed radius is exactly ``bore_radius_m``, so the tightest
radial clearance is exactly ``radial_clearance_m``). A box extended sideways past its
polygon corner stays inside the neighbour's material (for a convex polygon a face's plane
beyond its vertex lies outside the polygon), so the boxes may overlap freely.

Three rings, all in the block frame whose origin is the bore opening centre on the deck top:

* wall: r ∈ [bore, ring_outer], z ∈ [-bore_depth, -chamfer_height]
* chamfer: thin boxes whose inner face is the 45° lead-in from (bore, -h) to (bore + w, 0);
  exactly as long as the face, so nothing pokes above the deck
* deck ring: r ∈ [bore + w, ring_outer], z ∈ [-chamfer_height, 0]

plus four plates forming the rest of the square deck.
"""

from __future__ import annotations

import math

from motiontree.sim.params import PistonSceneParams

BLOCK_CONTACT_CLASS = "block"


def _f(*values: float) -> str:
    return " ".join(f"{v:.12g}" for v in values)


def _ring_box(
    name: str,
    angle: float,
    r_mid: float,
    z_mid: float,
    half: tuple[float, float, float],
    tilt: float = 0.0,
) -> str:
    """A box centred at radius ``r_mid`` and angle ``angle``; its local x is radial.

    ``tilt`` rotates it about its tangential axis (local y) so its inner face can slope.
    """
    x, y = r_mid * math.cos(angle), r_mid * math.sin(angle)
    # Compose: yaw by angle about z, then pitch by tilt about the new y axis.
    cz, sz = math.cos(angle / 2), math.sin(angle / 2)
    cy, sy = math.cos(tilt / 2), math.sin(tilt / 2)
    quat = (cz * cy, -sz * sy, cz * sy, sz * cy)
    return (
        f'<geom name="{name}" class="{BLOCK_CONTACT_CLASS}" type="box" '
        f'pos="{_f(x, y, z_mid)}" quat="{_f(*quat)}" size="{_f(*half)}"/>'
    )


def block_body_xml(p: PistonSceneParams) -> str:
    """The ``<body name="block">`` element (static, no joint) placed at the nominal pose.

    The experiment moves it to the true pose with :meth:`PistonScene.set_misalignment`.
    """
    n = p.n_segments
    half_angle = math.pi / n
    r_b, w, h = p.bore_radius_m, p.chamfer_width_m, p.chamfer_height_m
    r_out = p.ring_outer_radius_m
    tan_a = math.tan(half_angle) * 1.02  # slight overlap so no seam is open
    geoms: list[str] = []
    wall_half = ((r_out - r_b) / 2, r_out * tan_a, (p.bore_depth_m - h) / 2)
    deck_half = ((r_out - r_b - w) / 2, r_out * tan_a, h / 2)
    face_len = math.hypot(w, h)
    cham_thick = max(0.002, 2.0 * face_len)
    # Chamfer face: from (r_b, -h) to (r_b + w, 0); its outward (into-material) normal is
    # (h, -w)/L in the (r, z) plane. The box centre sits half a thickness behind the face.
    n_r, n_z = h / face_len, -w / face_len
    c_r = r_b + w / 2 + n_r * cham_thick / 2
    c_z = -h / 2 + n_z * cham_thick / 2
    # Box local x is radial before tilt; tilting about local y by -(pi/2 - angle) puts
    # local x along the face normal. tilt sign: positive pitch turns +x towards -z.
    tilt = math.atan2(-n_z, n_r)
    cham_half = (cham_thick / 2, (r_b + w) * tan_a, face_len / 2)
    for i in range(n):
        a = 2.0 * math.pi * i / n
        geoms.append(_ring_box(f"wall{i}", a, r_b + wall_half[0], -(h + wall_half[2]), wall_half))
        geoms.append(_ring_box(f"deckring{i}", a, r_b + w + deck_half[0], -h / 2, deck_half))
        geoms.append(_ring_box(f"chamfer{i}", a, c_r, c_z, cham_half, tilt))
    s = r_out * math.cos(half_angle) / math.sqrt(2.0) * 0.999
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
