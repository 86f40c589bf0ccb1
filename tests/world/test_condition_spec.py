"""The YAML form of conditions: round-trips, paths in errors, validation against params."""

from __future__ import annotations

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from motiontree.world.allen import AllenRelation
from motiontree.world.condition_spec import condition_from_spec, validate_condition
from motiontree.world.conditions import (
    All,
    AllenCondition,
    AnyOf,
    Condition,
    DistanceCompare,
    HasProperty,
    IsGrounded,
    IsType,
    Not,
    ParamRef,
    PropertyCompare,
    RelationCondition,
)
from motiontree.world.errors import ConditionSpecError
from tests.world.piston_scene import build_piston_world

PAPER_YAML = """
- {property: [src, WrenchNorm, ">", $force_max]}
- {abs_distance: [piston, target, z, "<", 0.04]}
- not: {allen: [piston, during, x, target]}
- any:
    - {is_type: [piston, Workpiece]}
    - {is_grounded: piston}
- {relation: [gripper, contain, piston]}
- {has_property: [src, WrenchNorm]}
- {distance: [piston, target, z, ">=", -0.1]}
"""


def test_paper_conditions_parse() -> None:
    c = condition_from_spec(yaml.safe_load(PAPER_YAML))
    assert isinstance(c, All)
    assert c.children[0] == PropertyCompare("src", "WrenchNorm", ">", ParamRef("force_max"))
    assert c.children[1] == DistanceCompare("piston", "target", "z", "<", 0.04, absolute=True)
    assert c.children[2] == Not(AllenCondition("piston", AllenRelation.DURING, "x", "target"))
    assert c.children[3] == AnyOf((IsType("piston", "Workpiece"), IsGrounded("piston")))
    assert c.children[4] == RelationCondition("gripper", "contain", "piston")
    assert c.children[5] == HasProperty("src", "WrenchNorm")
    assert c.children[6] == DistanceCompare("piston", "target", "z", ">=", -0.1)


def test_allen_accepts_axis_after_b_and_paper_equals() -> None:
    a = condition_from_spec({"allen": ["gripper", "during", "target", "x"]})
    assert a == AllenCondition("gripper", AllenRelation.DURING, "x", "target")
    assert a.to_spec() == {"allen": ["gripper", "during", "x", "target"]}
    assert condition_from_spec({"property": ["s", "K", "=", 1]}).op == "=="  # type: ignore[attr-defined]
    tol = condition_from_spec({"allen": ["a", "meets", "z", "b", 0.001]})
    assert tol.tolerance_m == 0.001  # type: ignore[attr-defined]
    assert condition_from_spec(tol.to_spec()) == tol


ident = st.sampled_from(["a", "b", "src", "target"])
ops = st.sampled_from(["==", "!=", ">", "<", ">=", "<="])
num = st.one_of(st.integers(-5, 5), st.floats(-10, 10), ident.map(ParamRef))
leaf = st.one_of(
    st.builds(IsType, ident, st.sampled_from(["Piston", "Thing"])),
    st.builds(IsGrounded, ident),
    st.builds(HasProperty, ident, st.sampled_from(["WrenchNorm", "Colour"])),
    st.builds(PropertyCompare, ident, st.just("WrenchNorm"), ops, num),
    st.builds(RelationCondition, ident, st.sampled_from(["contain", "hasA", "near"]), ident),
    st.builds(
        AllenCondition, ident, st.sampled_from(list(AllenRelation)), st.sampled_from("xyz"), ident
    ),
    st.builds(DistanceCompare, ident, ident, st.sampled_from("xyz"), ops, num, st.booleans()),
)
conds: st.SearchStrategy[Condition] = st.recursive(
    leaf,
    lambda kids: st.one_of(
        st.builds(Not, kids),
        st.builds(All, st.lists(kids, min_size=1, max_size=3).map(tuple)),
        st.builds(AnyOf, st.lists(kids, min_size=1, max_size=3).map(tuple)),
    ),
    max_leaves=8,
)


@given(conds)
def test_spec_round_trips_through_yaml(c: Condition) -> None:
    text = yaml.safe_dump(c.to_spec())
    assert condition_from_spec(yaml.safe_load(text)) == c


@pytest.mark.parametrize(
    ("spec", "path", "reason"),
    [
        ({"propery": ["src", "K", ">", 1]}, "", "unknown condition 'propery'"),
        ({"a": 1, "b": 2}, "", "exactly one key"),
        ([], "", "non-empty list"),
        ([{"is_grounded": "p"}, {"property": ["src", "K", "~", 1]}], "[1].property[2]", "operator"),
        (
            [{"is_grounded": "p"}, {"property": ["src", "K", ">", "big"]}],
            "[1].property[3]",
            "needs a number",
        ),
        ({"property": ["src", "K", ">"]}, "property", "list of 4"),
        ({"not": {"allen": ["a", "inside", "x", "b"]}}, "not.allen[1]", "unknown Allen relation"),
        ({"allen": ["a", "during", "w", "b"]}, "allen[2]", "axis must be"),
        ({"any": [{"is_type": ["p", 3]}]}, "any[0].is_type[1]", "type name"),
        ({"distance": ["a", "b", "z", "<", True]}, "distance[4]", "number"),
        ({"is_grounded": "1abc"}, "is_grounded", "identifier"),
        ({"property": ["s", "K", "<", "$"]}, "property[3]", "parameter reference"),
        ({"property": ["s", "K", "<", float("nan")]}, "property[3]", "finite"),
        ({"property": ["s", "K", "==", [1, 2]]}, "property[3]", "number, string"),
        ({"allen": ["a", "meets", "z", "b", -1]}, "allen[4]", "tolerance_m"),
        ("is_grounded", "", "mapping"),
    ],
)
def test_spec_errors_locate_the_problem(spec: object, path: str, reason: str) -> None:
    with pytest.raises(ConditionSpecError) as info:
        condition_from_spec(spec)
    assert info.value.path == path
    assert reason in info.value.reason


PARAMS = {"src": "Sensor", "piston": "Piston", "target": "Cylinder", "force_max": "float"}
DEFAULTS = {"src": "ft_sensor", "piston": "piston", "target": "target"}


def test_validate_accepts_good_condition() -> None:
    c = condition_from_spec(yaml.safe_load(PAPER_YAML)[:3])
    validate_condition(c, PARAMS, build_piston_world(), defaults=DEFAULTS)
    validate_condition(c, PARAMS, None)


@pytest.mark.parametrize(
    ("spec", "params", "path", "reason"),
    [
        (
            [{"is_grounded": "piston"}, {"is_grounded": "cup"}],
            PARAMS,
            "all[1].is_grounded",
            "unknown parameter 'cup'",
        ),
        (
            {"property": ["src", "K", ">", "$limit"]},
            PARAMS,
            "property[3]",
            "unknown parameter 'limit'",
        ),
        ({"is_type": ["piston", "Pistn"]}, PARAMS, "is_type[1]", "unknown ontology class"),
        ({"property": ["src", "Torque", ">", 1]}, PARAMS, "property[1]", "no property 'Torque'"),
        ({"is_grounded": "force_max"}, PARAMS, "is_grounded", "not an ontology class"),
        ({"allen": ["src", "during", "x", "target"]}, PARAMS, "allen[0]", "no 'size'"),
        (
            {"not": {"relation": ["piston", "contain", "cup"]}},
            PARAMS,
            "not.relation[2]",
            "unknown parameter",
        ),
    ],
)
def test_validate_names_param_object_property(
    spec: object, params: dict[str, str], path: str, reason: str
) -> None:
    c = condition_from_spec(spec)
    with pytest.raises(ConditionSpecError) as info:
        validate_condition(c, params, build_piston_world(), defaults=DEFAULTS)
    assert info.value.path == path
    assert reason in info.value.reason


def test_validate_reports_missing_default_object() -> None:
    c = condition_from_spec({"is_grounded": "piston"})
    with pytest.raises(ConditionSpecError, match="default object 'gone'"):
        validate_condition(c, PARAMS, build_piston_world(), defaults={"piston": "gone"})
