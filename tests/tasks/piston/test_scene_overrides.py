"""Scene overrides: checked by the field's type, applied with lists as tuples and a
``contact`` mapping changing only the fields it names (no simulator needed)."""

from __future__ import annotations

import pytest

from motiontree.sim.params import default_params
from motiontree.tasks.piston.scene_overrides import apply_scene_overrides, bad_scene_override


def test_applied_lists_become_tuples_and_contact_changes_only_what_it_names() -> None:
    base = default_params("gantry")
    p = apply_scene_overrides(
        base, {"deck_center_m": [0.5, 0.0, 0.3], "contact": {"solimp": [0.9, 0.95, 0.001]}}
    )
    assert p.deck_center_m == (0.5, 0.0, 0.3)
    assert p.contact.solimp == (0.9, 0.95, 0.001)
    assert p.contact.friction == base.contact.friction


def test_an_unknown_name_is_left_to_the_replace() -> None:
    assert bad_scene_override("bogus_m", "x") is None
    with pytest.raises(TypeError, match="bogus_m"):
        apply_scene_overrides(default_params("gantry"), {"bogus_m": 1.0})


def test_values_are_checked_by_the_field_type() -> None:
    assert bad_scene_override("head_mass_kg", 1) is None  # an int is a number
    assert bad_scene_override("head_mass_kg", True) == "must be a number, got True"
    assert bad_scene_override("contact", {"impratio": None}) == (
        "impratio: must be a number, got None"
    )
