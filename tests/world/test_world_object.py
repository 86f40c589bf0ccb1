"""WorldObject and normalize_property: the object's data and its geometric conventions."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from motiontree.world import model
from motiontree.world.errors import WorldModelError
from motiontree.world.world_object import (
    ABSTRACT_ID,
    GEOMETRY_KEYS,
    ORIENTATION,
    POSITION,
    SIZE,
    WorldObject,
    normalize_property,
)


def test_grounded_means_an_instance_id() -> None:
    assert not WorldObject(ABSTRACT_ID, "Piston", "piston").is_grounded
    assert WorldObject(0, "Piston", "piston").is_grounded
    assert WorldObject(0, "Piston", "piston").properties == {}


def test_model_re_exports_the_same_objects() -> None:
    assert model.WorldObject is WorldObject
    assert model.normalize_property is normalize_property
    assert (model.POSITION, model.ORIENTATION, model.SIZE) == (POSITION, ORIENTATION, SIZE)
    assert model.GEOMETRY_KEYS is GEOMETRY_KEYS
    assert model.ABSTRACT_ID == ABSTRACT_ID == -1


def test_free_keys_pass_through_unchanged() -> None:
    colour = ["red"]
    assert normalize_property("Colour", colour) is colour


def test_geometry_becomes_float_tuples() -> None:
    assert normalize_property(POSITION, [1, 2, 3]) == (1.0, 2.0, 3.0)
    assert normalize_property(SIZE, (0, 0.5, 1)) == (0.0, 0.5, 1.0)
    assert normalize_property(ORIENTATION, (0.0, 0.0, 0.0, 3.0)) == (0.0, 0.0, 0.0, 1.0)


@pytest.mark.parametrize(
    ("key", "value", "match"),
    [
        (POSITION, "abc", "must be 3 numbers"),
        (POSITION, None, "must be 3 numbers"),
        (POSITION, (1, 2), "3 finite numbers"),
        (POSITION, (1, 2, math.inf), "3 finite numbers"),
        (ORIENTATION, (1, 0, 0), "4 finite numbers"),
        (ORIENTATION, (0, 0, 0, 0), "zero norm"),
        (SIZE, (1, -2, 1), "extents must be >= 0 m"),
    ],
)
def test_bad_geometry_names_subject_and_field(key: str, value: object, match: str) -> None:
    with pytest.raises(WorldModelError, match=match) as info:
        normalize_property(key, value, "piston")
    assert info.value.subject == "piston"
    assert info.value.field == key


@given(
    st.lists(st.floats(-1e3, 1e3), min_size=4, max_size=4).filter(lambda q: max(map(abs, q)) > 1e-3)
)
def test_orientations_come_out_unit(q: list[float]) -> None:
    out = normalize_property(ORIENTATION, q)
    assert math.isclose(sum(v * v for v in out), 1.0, rel_tol=1e-12)
