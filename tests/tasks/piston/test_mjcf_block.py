"""The block MJCF: the promised convex pieces, all in the block's contact class."""

from __future__ import annotations

import numpy as np
from defusedxml import ElementTree

from motiontree.tasks.piston.mjcf_block import (
    BLOCK_CONTACT_CLASS,
    BORE_SEGMENT_MESH,
    block_asset_xml,
    block_body_xml,
    segment_cross_section,
    segment_vertices,
)
from motiontree.tasks.piston.params import PistonSceneParams


def test_one_bore_prism_and_one_deck_ring_box_per_segment_and_four_plates() -> None:
    p = PistonSceneParams(n_segments=48)
    body = ElementTree.fromstring(block_body_xml(p))
    geoms = body.findall("geom")
    assert len(geoms) == 2 * 48 + 4
    meshes = [g for g in geoms if g.get("type") == "mesh"]
    assert len(meshes) == 48 and all(g.get("mesh") == BORE_SEGMENT_MESH for g in meshes)
    assert sum(g.get("type") == "box" for g in geoms) == 48 + 4
    assert all(g.get("class") == BLOCK_CONTACT_CLASS for g in geoms)
    assert body.find("site").get("name") == "target"
    asset = ElementTree.fromstring(block_asset_xml(p))
    assert asset.get("name") == BORE_SEGMENT_MESH
    assert len(asset.get("vertex").split()) == 3 * 10


def test_bore_piece_cross_section_is_convex_and_below_the_deck() -> None:
    p = PistonSceneParams(chamfer_width_m=0.0015, radial_clearance_m=0.0003)
    pts = np.array(segment_cross_section(p))
    edges = np.roll(pts, -1, axis=0) - pts
    turns = (
        edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1]
        - edges[:, 1] * np.roll(edges, -1, axis=0)[:, 0]
    )
    assert np.all(turns > 0.0)  # counter-clockwise and convex: MuJoCo's hull is the prism
    assert pts[:, 1].max() == 0.0
    verts = np.array(segment_vertices(p))
    assert verts.shape == (10, 3)
    # the inner (tangent) face is the plane x = bore radius; nothing lies inside it
    assert verts[:, 0].min() == p.bore_radius_m
