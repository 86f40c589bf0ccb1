"""The payload MJCF: a hinge (not a ball) wrist pin and a flat box big end."""

from __future__ import annotations

import math

from defusedxml import ElementTree

from motiontree.tasks.piston.mjcf_payload import payload_xml
from motiontree.tasks.piston.params import PistonSceneParams


def test_rod_hangs_on_a_limited_damped_hinge_with_a_box_big_end() -> None:
    p = PistonSceneParams()
    root = ElementTree.fromstring(payload_xml(p))
    pin = root.find(".//joint[@name='pin']")
    assert pin.get("type") == "hinge" and pin.get("axis") == "0 1 0"
    lo, hi = (float(v) for v in pin.get("range").split())
    assert math.isclose(hi, p.pin_range_rad) and math.isclose(lo, -p.pin_range_rad)
    assert math.isclose(float(pin.get("damping")), p.pin_damping_nms)
    big_end = root.find(".//geom[@name='big_end']")
    assert big_end.get("type") == "box"  # flat bottom: wedges instead of swinging in
    assert float(big_end.get("friction").split()[0]) == p.contact.rod_friction
    assert root.find(".//site[@name='ft']") is not None
    assert root.find(".//site[@name='tool']") is not None
