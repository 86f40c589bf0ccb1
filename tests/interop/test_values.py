"""Port strings by param type, both ways."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from motiontree.interop.values import decode, encode, is_remap
from motiontree.tree import ParamSpec


@pytest.mark.parametrize(
    ("type_", "value", "text"),
    [
        ("float", 2.5, "2.5"),
        ("int", 3, "3"),
        ("bool", True, "true"),
        ("str", "hole", "hole"),
        ("object", "target", "target"),
        ("vector[3]", [0.0, 0.0, 0.2], "0.0;0.0;0.2"),
        ("mapping", {"k_3": 0.0}, 'json:{"k_3":0.0}'),
        ("list", [1, 2], "json:[1,2]"),
        ("any", "3", 'json:"3"'),
        ("any", "hole", "hole"),
        ("any", "{k}", 'json:"{k}"'),
        ("any", "json:x", 'json:"json:x"'),
        ("any", "", 'json:""'),
    ],
)
def test_encode_decode(type_: str, value: object, text: str) -> None:
    spec = ParamSpec("p", type_)
    assert encode(value, spec) == text
    assert decode(text, spec) == value


def test_remaps_and_bad_values() -> None:
    assert is_remap("{key}") and is_remap("{=}") and not is_remap("{a b}")
    with pytest.raises(ValueError, match="bool"):
        decode("maybe", ParamSpec("p", "bool"))
    with pytest.raises(ValueError, match="json"):
        decode("a", ParamSpec("p", "mapping"))
    with pytest.raises(ValueError, match="bad json"):
        decode("json:{", ParamSpec("p", "mapping"))
    with pytest.raises(ValueError, match="not a vector"):
        decode("json:[1, 2]", ParamSpec("p", "vector[3]"))


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_floats_round_trip_exactly(x: float) -> None:
    spec = ParamSpec("p", "float")
    assert decode(encode(x, spec), spec) == x
