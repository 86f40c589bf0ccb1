"""The builder behind the loader: error collection and robustness against any document."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from motiontree.tree import Registry, TreeDefinitionError, build_tree
from motiontree.tree.builder import Builder
from motiontree.world import conditions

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
