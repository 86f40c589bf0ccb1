"""The block MJCF: the promised number of convex pieces, all in the block's contact class."""

from __future__ import annotations

from defusedxml import ElementTree

from motiontree.sim.mjcf_block import BLOCK_CONTACT_CLASS, block_body_xml
from motiontree.sim.params import PistonSceneParams


def test_three_rings_of_boxes_and_four_plates() -> None:
    p = PistonSceneParams(n_segments=48)
    body = ElementTree.fromstring(block_body_xml(p))
    geoms = body.findall("geom")
    assert len(geoms) == 3 * 48 + 4
    assert all(g.get("type") == "box" for g in geoms)
    assert all(g.get("class") == BLOCK_CONTACT_CLASS for g in geoms)
    assert body.find("site").get("name") == "target"
