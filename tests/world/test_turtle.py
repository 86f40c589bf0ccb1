"""Turtle I/O of ontologies and scenes: lossless round trips and located errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motiontree.world.errors import TurtleFormatError
from motiontree.world.model import WorldModel, WorldObject
from motiontree.world.turtle import (
    load_ontology,
    load_scene,
    ontology_from_turtle,
    ontology_to_turtle,
    save_ontology,
    save_scene,
    scene_from_turtle,
    scene_to_turtle,
)
from tests.world.piston_scene import build_piston_world, piston_ontology

PREFIXES = """
@prefix mt: <https://motiontree.dev/ns#> .
@prefix owl: <http://www.w3.org/2002/07/owl#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
"""


def same_world(a: WorldModel, b: WorldModel) -> None:
    assert [(o.id, o.type, o.label, o.properties) for o in a] == [
        (o.id, o.type, o.label, o.properties) for o in b
    ]
    assert a.relations() == b.relations()
    assert a.ontology == b.ontology


def test_ontology_round_trip(tmp_path: Path) -> None:
    onto = piston_ontology()
    assert ontology_from_turtle(ontology_to_turtle(onto)) == onto
    save_ontology(onto, tmp_path / "o.ttl")
    loaded = load_ontology(tmp_path / "o.ttl")
    assert loaded == onto and loaded.is_subclass("Piston", "Workpiece")


def test_piston_scene_round_trip(tmp_path: Path) -> None:
    wm = build_piston_world(wrench_norm_n=3.25)
    wm.add_relation(wm.by_label("piston").id, "above", wm.by_label("target").id)
    wm.set_property(wm.by_label("piston").id, "Batch", "A-17")
    wm.set_property(wm.by_label("piston").id, "Inspected", True)
    wm.set_property(wm.by_label("piston").id, "Serial", 123)
    wm.set_property(wm.by_label("piston").id, "Wrench", np.array([1.0, 2.0, 3.5]))
    save_scene(wm, tmp_path / "scene.ttl")
    back = load_scene(tmp_path / "scene.ttl")
    assert back.by_label("piston").properties["Wrench"] == [1.0, 2.0, 3.5]  # JSON: a list
    wm.set_property(wm.by_label("piston").id, "Wrench", [1.0, 2.0, 3.5])
    same_world(wm, back)
    np.testing.assert_array_equal(back.world_pose(3)[0], wm.world_pose(3)[0])


def test_scene_uses_skiros_style_names() -> None:
    text = scene_to_turtle(build_piston_world())
    assert "mt:Piston-3" in text and "mt:contain mt:Piston-3" in text
    assert "mt:PositionZ" in text and "mt:OrientationW" not in text  # orientation unset


def test_scene_without_ontology_and_with_given_ontology() -> None:
    text = scene_to_turtle(build_piston_world(), include_ontology=False)
    assert scene_from_turtle(text).ontology is None
    assert scene_from_turtle(text, piston_ontology()).find(type="Workpiece")


floats = st.floats(-10.0, 10.0, allow_nan=False)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(floats, floats, floats), min_size=1, max_size=4))
def test_float_poses_survive_exactly(positions: list[tuple[float, float, float]]) -> None:
    wm = WorldModel()
    parent = None
    for i, p in enumerate(positions):
        parent = wm.add(WorldObject(i, "T", f"o{i}", {"position": p, "K": p[0]}), parent).id
    same_world(wm, scene_from_turtle(scene_to_turtle(wm)))


@pytest.mark.parametrize(
    ("body", "match"),
    [
        ("mt:A-0 a owl:NamedIndividual, mt:T ; rdfs:label 'a' .", "objectId"),
        ("mt:A-0 a mt:T ; mt:objectId 0 .", "rdfs:label"),
        ("mt:A-0 rdfs:label 'a' ; mt:objectId 0 .", "exactly one class"),
        (
            "mt:A-0 a mt:T ; rdfs:label 'a' ; mt:objectId 0 ; mt:PositionX 1.0 .",
            "missing PositionY",
        ),
        (
            "mt:A-0 a mt:T ; rdfs:label 'a' ; mt:objectId 0 ; mt:contain mt:Nope .",
            "not a scene object",
        ),
        (
            "mt:A-0 a mt:T ; rdfs:label 'a' ; mt:objectId 0 ; mt:contain mt:B-1 ."
            "mt:B-1 a mt:T ; rdfs:label 'b' ; mt:objectId 1 ; mt:contain mt:A-0 .",
            "cycle",
        ),
        (
            "mt:A-0 a mt:T ; rdfs:label 'a' ; mt:objectId 0 ; mt:contain mt:C-2 ."
            "mt:B-1 a mt:T ; rdfs:label 'b' ; mt:objectId 1 ; mt:hasA mt:C-2 ."
            "mt:C-2 a mt:T ; rdfs:label 'c' ; mt:objectId 2 .",
            "two parents",
        ),
        (
            "mt:A-0 a mt:T ; rdfs:label 'a' ; mt:objectId 0 ."
            "mt:B-0 a mt:T ; rdfs:label 'b' ; mt:objectId 0 .",
            "already used",
        ),
        ("mt:A-0 a mt:T ; rdfs:label 'a' ; mt:objectId 0 ; mt:SizeX 'big' .", "must be a number"),
        ("this is not turtle", "not valid Turtle"),
    ],
)
def test_bad_scenes_name_file_and_node(body: str, match: str) -> None:
    with pytest.raises(TurtleFormatError, match=match) as info:
        scene_from_turtle(PREFIXES + body, file="bad.ttl")
    assert info.value.file == "bad.ttl"


def test_unknown_type_against_ontology_names_node() -> None:
    body = "mt:A-0 a mt:Banana ; rdfs:label 'a' ; mt:objectId 0 ."
    with pytest.raises(TurtleFormatError, match="Banana") as info:
        scene_from_turtle(PREFIXES + body, piston_ontology())
    assert info.value.node is not None and info.value.node.endswith("A-0")


def test_unsaveable_property_key_and_missing_file(tmp_path: Path) -> None:
    wm = WorldModel()
    wm.add(WorldObject(0, "T", "a", {"bad key": 1}))
    with pytest.raises(TurtleFormatError, match="bad key"):
        scene_to_turtle(wm)
    with pytest.raises(TurtleFormatError, match="cannot read"):
        load_scene(tmp_path / "missing.ttl")


@pytest.mark.parametrize("value", [float("nan"), float("inf"), [1.0, float("-inf")]])
def test_a_non_finite_property_is_refused_when_saving(value: object) -> None:
    # the reader refuses non-finite numbers (a NaN WrenchNorm silently disables a guard), so
    # the writer must not produce a file it cannot read back
    wm = build_piston_world()
    wm.set_property(wm.by_label("ft_sensor").id, "WrenchNorm", value)
    with pytest.raises(TurtleFormatError, match=r"WrenchNorm|not JSON") as info:
        scene_to_turtle(wm)
    assert info.value.node is not None and "Sensor" in info.value.node


def test_foreign_ontology_with_restrictions_and_owl_thing() -> None:
    text = (
        PREFIXES
        + """
    mt:Workpiece a owl:Class ; rdfs:subClassOf owl:Thing .
    mt:Piston a owl:Class ; rdfs:subClassOf mt:Workpiece ,
        [ a owl:Restriction ; owl:onProperty mt:hasA ; owl:someValuesFrom mt:Rod ] .
    mt:Rod a owl:Class .
    """
    )
    onto = ontology_from_turtle(text)
    assert onto.is_subclass("Piston", "Workpiece") and onto.is_subclass("Rod", "Thing")
    with pytest.raises(TurtleFormatError, match="no class"):
        ontology_from_turtle(PREFIXES)


def individual(i: int, extra: str = "") -> str:
    return f"mt:T-{i} a owl:NamedIndividual, mt:T ; rdfs:label 'o{i}' ; mt:objectId {i}{extra} .\n"


def test_a_deep_contain_chain_loads_parents_first() -> None:
    # objects listed child-first; each contains the next: 3,000 levels, one pass
    n = 3000
    body = "".join(
        individual(i, f" ; mt:contain mt:T-{i + 1}" if i + 1 < n else "")
        for i in reversed(range(n))
    )
    wm = scene_from_turtle(PREFIXES + body)
    assert wm.parent(n - 1) == n - 2 and wm.parent(0) is None
    assert len(wm.children(0)) == 1 and wm.parent_relation(1) == "contain"


@pytest.mark.parametrize(
    ("extra", "field", "match"),
    [
        # an ill-typed literal used to become the string "ten": a guard comparing it with a
        # number would raise at tick time instead of the file being refused
        (' ;\n  mt:WrenchNorm "ten"^^xsd:double', "mt:WrenchNorm", "not a valid xsd:double"),
        (' ;\n  mt:Inspected "tru"^^xsd:boolean', "mt:Inspected", "not a valid xsd:boolean"),
        # two values: rdflib's triple order would pick one at random
        (' ;\n  mt:Batch "A", "B"', "mt:Batch", "given more than once"),
        (" ;\n  mt:PositionX 1e999 ; mt:PositionY 0 ; mt:PositionZ 0", "mt:PositionX", "finite"),
    ],
)
def test_bad_values_name_line_node_and_field(extra: str, field: str, match: str) -> None:
    text = (
        PREFIXES
        + "@prefix xsd: <http://www.w3.org/2001/XMLSchema#> .\n"
        + individual(0)
        + individual(1, extra)
    )
    with pytest.raises(TurtleFormatError, match=match) as info:
        scene_from_turtle(text, file="s.ttl")
    err = info.value
    assert (err.node, err.field, err.line) == ("mt:T-1", field, 8)  # the line of the field
    assert str(err).startswith(f"s.ttl:8: node mt:T-1: field {field}: ")
    assert "rdflib" not in str(err) and "Literal(" not in str(err)


def test_owl_thing_cannot_be_made_a_subclass() -> None:
    text = PREFIXES + "mt:Gripper a owl:Class .\nowl:Thing rdfs:subClassOf mt:Gripper .\n"
    with pytest.raises(TurtleFormatError, match="root class cannot be a subclass of mt:Gripper"):
        ontology_from_turtle(text, file="o.ttl")
