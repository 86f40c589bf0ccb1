"""The builder behind the loader: error collection and robustness against any document."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motiontree.tree import Registry, TreeDefinitionError, build_tree
from motiontree.tree.loader import TreeBuilder as Builder
from motiontree.world import condition_spec as conditions

from .helpers import Counter


def _lib() -> Registry:
    lib = Registry()
    lib.register(Counter)
    return lib


def test_builder_collects_errors_instead_of_raising() -> None:
    b = Builder("f.yaml", _lib(), None, conditions)
    root = b.build({"tree": {"processor": "Nope", "children": ["Missing", "Counter"]}})
    assert root is None
    assert sorted(e.field for e in b.errors) == ["processor", "skill"]
    assert all(e.file == "f.yaml" for e in b.errors)


def test_builder_builds_nodes_without_a_file() -> None:
    b = Builder("<python>", _lib(), None, conditions)
    root = b.build({"tree": {"processor": "Sequence", "children": ["Counter"]}})
    assert b.errors == [] and root is not None and root.children[0].name == "Counter"


_yaml_atoms = st.sampled_from(
    [
        "tree",
        "skills",
        "params",
        "skill",
        "processor",
        "children",
        "decorator",
        "child",
        "Counter",
        "Sequence",
        "Selector",
        "Timeout",
        "pre",
        "n",
        1,
        -2.5,
        None,
        True,
        "$n",
    ]
)
_docs = st.recursive(
    _yaml_atoms,
    lambda inner: (
        st.lists(inner, max_size=4)
        | st.dictionaries(_yaml_atoms.filter(lambda x: isinstance(x, str)), inner, max_size=4)
    ),
    max_leaves=20,
)


@settings(max_examples=150, deadline=None)
@given(_docs)
def test_fuzz_only_definition_errors_escape(doc: object) -> None:
    try:
        tree = build_tree({"tree": doc} if not isinstance(doc, dict) else doc, _lib())
    except TreeDefinitionError as e:
        assert e.reason and e.file == "<python>"  # a located error, never a crash
    else:
        assert tree.root.path == tree.paths()[0]


_UNUSED_DEF_READS_TREE_PARAMS = {
    "params": {
        "src": {"type": "object", "default": "src"},
        "force_threshold_n": {"type": "float", "default": 10.0},
    },
    "skills": {
        "Spare": {
            "primitive": "Counter",
            "pre": {"property": ["src", "WrenchNorm", ">", "$force_threshold_n"]},
        },
    },
    "tree": {"skill": "Counter"},
}


def test_unused_definition_sees_the_tree_level_params() -> None:
    # checked as if instantiated at the root: the tree's params are in its conditions' scope
    b = Builder("f.yaml", _lib(), None, conditions)
    root = b.build(_UNUSED_DEF_READS_TREE_PARAMS)
    assert b.errors == [] and root is not None and root.name == "Counter"


def test_unused_definition_naming_an_undeclared_param_is_still_an_error() -> None:
    doc = {
        **_UNUSED_DEF_READS_TREE_PARAMS,
        "skills": {"Spare": {"primitive": "Counter", "pre": {"is_grounded": "nope"}}},
    }
    b = Builder("f.yaml", _lib(), None, conditions)
    b.build(doc)
    [err] = b.errors
    assert (err.node_path, err.field) == ("skills/Spare", "pre") and "nope" in err.reason


def test_unused_compound_definition_passes_its_params_to_its_children() -> None:
    # Inner is only used inside Outer (itself unused): it is checked there, where Outer's
    # ``sensor`` param is in scope, not on its own where it would be unknown
    doc = {
        "params": {"force_threshold_n": {"type": "float", "default": 10.0}},
        "skills": {
            "Inner": {
                "primitive": "Counter",
                "pre": {"property": ["sensor", "WrenchNorm", ">", "$force_threshold_n"]},
            },
            "Outer": {
                "params": {"sensor": {"type": "object", "default": "src"}},
                "processor": "Sequence",
                "children": ["Inner"],
            },
        },
        "tree": {"skill": "Counter"},
    }
    b = Builder("f.yaml", _lib(), None, conditions)
    b.build(doc)
    assert b.errors == []
    doc["skills"]["Inner"]["pre"] = {"is_grounded": "nope"}  # type: ignore[index]
    b = Builder("f.yaml", _lib(), None, conditions)
    b.build(doc)
    [err] = b.errors  # still checked, once, in its place inside Outer
    assert err.node_path == "skills/Outer/Inner" and "nope" in err.reason


def test_a_node_name_must_be_a_non_empty_string() -> None:
    for bad in ({"a": "b"}, 3, ""):
        b = Builder("f.yaml", _lib(), None, conditions)
        b.build({"tree": {"skill": "Counter", "name": bad}})
        [err] = b.errors
        assert (err.node_path, err.field) == (
            "Counter",
            "name",
        ) and "non-empty string" in err.reason


def test_a_skill_name_must_be_a_non_empty_string() -> None:
    from motiontree.tree import load_tree_text

    for written, field in (("1", "1"), ("''", ""), ("true", "True")):
        text = f"skills:\n  Ok: {{primitive: Counter}}\n  {written}: {{primitive: Counter}}\n"
        with pytest.raises(TreeDefinitionError) as info:
            load_tree_text(text + "tree: Ok\n", _lib(), file="t.yaml")
        e = info.value
        assert (e.file, e.line, e.node_path, e.field) == ("t.yaml", 3, "skills", field)
        assert "non-empty string" in e.reason


def test_a_definition_without_primitive_or_processor_is_reported_once() -> None:
    for tree in ("Counter", "S"):  # unused (checked at the root) and used
        b = Builder("f.yaml", _lib(), None, conditions)
        b.build({"skills": {"S": {"params": {}}}, "tree": tree})
        [err] = b.errors
        assert err.node_path == "skills/S" and "needs 'primitive' or 'processor'" in err.reason
