"""Param types and ParamSpec validation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from motiontree.tree import ParamSpec
from motiontree.tree.params import make_checker, parse_type


@pytest.mark.parametrize(
    ("type_name", "good", "bad"),
    [
        ("bool", [True, False], [1, "yes"]),
        ("int", [0, -3], [1.5, True, "1"]),
        ("float", [1.0, 2, -0.5], ["1.0", True, [1.0]]),
        ("str", ["a", ""], [1, None.__class__]),
        ("vector", [[1.0, 2], (0.0,), np.zeros(3)], [[1, "a"], "abc", np.zeros((2, 2))]),
        ("vector[3]", [[1.0, 2.0, 3.0]], [[1.0, 2.0]]),
        ("mapping", [{"k_3": 0.0, "c_F3": -80.0, "v": [1.0, 2.0]}], [{1: 2.0}, {"a": {}}, [1]]),
        ("list", [[], [1, "a"]], [(1,), {}]),
        ("object", ["hole", 3], [True, 1.5]),
        ("any", [object(), 1], []),
    ],
)
def test_type_checks(type_name: str, good: list, bad: list) -> None:
    check = make_checker(type_name)
    assert all(check(v) for v in good)
    assert not any(check(v) for v in bad)
    assert check(None)  # None means "unset"


@given(st.lists(st.floats(allow_nan=False), min_size=0, max_size=8), st.integers(1, 8))
def test_fixed_length_vector_accepts_exactly_n(values: list[float], n: int) -> None:
    finite = all(math.isfinite(v) for v in values)
    assert make_checker(f"vector[{n}]")(values) == (len(values) == n and finite)
    assert make_checker(f"vector[{n}]", finite=False)(values) == (len(values) == n)


def test_non_finite_numbers_fit_only_where_the_spec_allows_them() -> None:
    for bad in (math.nan, math.inf, -math.inf, 10**400):
        assert not ParamSpec("x", "float").check(bad)
        assert not ParamSpec("m", "mapping").check({"k": bad})
    assert ParamSpec("x", "float", finite=False).check(math.inf)
    with pytest.raises(ValueError, match="is not a float"):
        ParamSpec("x", "float", default=math.nan)


def test_unknown_type_and_bad_default_are_rejected() -> None:
    with pytest.raises(ValueError, match="unknown param type"):
        parse_type("quaternion")
    with pytest.raises(ValueError, match="vector length"):
        parse_type("vector[x]")
    with pytest.raises(ValueError, match="is not a float"):
        ParamSpec("timeout_s", "float", default="5")
    with pytest.raises(ValueError, match="identifier"):
        ParamSpec("bad name")
    assert ParamSpec("t", "float", default=5.0).check(1.0)
