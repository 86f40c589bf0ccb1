"""The loader's rules, through whole documents: definitions, param declarations and values,
remaps and $param references, required params, one type per key, conditions in scope,
node kinds, decorators and custom processors (motiontree.tree.loader)."""

from __future__ import annotations

from typing import Any

import pytest

from motiontree.tree import (
    ParamSpec,
    Primitive,
    Processor,
    Registry,
    Skill,
    Status,
    TickContext,
    TreeDefinitionError,
    build_tree,
    load_tree_text,
)
from motiontree.tree.decorators import Retry
from motiontree.tree.loader import TreeBuilder, as_loc, key_line, path_line, plain
from motiontree.tree.yaml_marks import LocDict, LocList, load_yaml
from motiontree.world import conditions
from motiontree.world.conditions import IsGrounded, PropertyCompare

from .helpers import Counter


def _lib() -> Registry:
    lib = Registry()
    lib.register(Counter)
    return lib


def _build(doc: dict[str, Any], lib: Registry | None = None) -> tuple[TreeBuilder, Any]:
    b = TreeBuilder("f.yaml", lib or _lib(), None, conditions)
    return b, b.build(doc)


def _errors(text: str, lib: Registry | None = None) -> list[TreeDefinitionError]:
    with pytest.raises(TreeDefinitionError) as info:
        load_tree_text(text, lib or _lib(), file="t.yaml")
    e = info.value
    return list(getattr(e, "errors", [e]))


# ----------------------------------------------------------------- definitions
def test_definitions_are_collected_by_name_and_type() -> None:
    b, root = _build(
        {
            "skills": {
                "A": {"type": "Move", "processor": "Sequence", "children": ["Counter"]},
                "B": {"type": "Move", "primitive": "Counter"},
            },
            "tree": {"procedure": "Move"},
        }
    )
    assert b.errors == [] and b.by_type == {"Move": ["A", "B"]} and set(b.defs) == {"A", "B"}
    assert [c.name for c in root.children] == ["A", "B"]


def test_malformed_definitions_are_reported_at_their_lines() -> None:
    errs = _errors(
        "skills:\n"
        "  A: [not, a, mapping]\n"
        "  B: {primitive: Counter, children: []}\n"
        "  C: {params: {}}\n"
        "tree: Counter\n"
    )
    assert [(e.node_path, e.line, e.field) for e in errs] == [
        ("skills/A", 2, ""),
        ("skills/B", 3, "children"),
        ("skills/C", 4, ""),
    ]
    assert [e.reason for e in errs] == [
        "a skill definition is a mapping",
        "a primitive has no processor or children",
        "a skill definition needs 'primitive' or 'processor' (or 'decorator')",
    ]


def test_param_declarations() -> None:
    text = (
        "params:\n"
        "  a: float\n"
        "  b: {type: int, default: 2, required: true, description: two}\n"
        "  c: 3\n"
        "  d: {type: int, colour: red}\n"
        "  e: {type: no-such-type}\n"
        "tree: Counter\n"
    )
    errs = _errors(text)
    assert [(e.field, e.line) for e in errs] == [("params.c", 4), ("params.d", 5), ("params.e", 6)]
    assert "unknown keys ['colour']" in errs[1].reason
    b, _ = _build({"params": {"a": "float", "b": {"type": "int", "default": 2}}, "tree": "Counter"})
    assert b.tree_params["b"].default == 2 and b.errors == []
    b, _ = _build({"params": ["x"], "tree": "Counter"})
    assert b.errors[-1].field == "params"


# ----------------------------------------------------------------- params
class Two(Primitive):
    params = (ParamSpec("n", "int", default=0), ParamSpec("req", "float", required=True))

    def on_tick(self, ctx: TickContext) -> Status:
        return Status.SUCCESS


def _two() -> Registry:
    lib = _lib()
    lib.register(Two)
    return lib


def test_values_are_type_checked_against_the_declarations() -> None:
    errs = _errors("tree: {skill: Two, params: {n: 3, req: x, zz: 1}}\n", _two())
    assert [e.field for e in errs] == ["params.req", "params.zz"]
    assert errs[0].reason == "expected float, got str 'x'"
    errs = _errors("tree:\n  skill: Two\n  params: [1]\n", _two())
    assert errs[0].field == "params" and errs[0].line == 3


def test_remap_maps_declared_params_onto_identifier_keys() -> None:
    errs = _errors(
        "params: {r: {type: float, default: 1.0}}\n"
        "tree: {skill: Two, params: {req: 1.0}, remap: {n: '', zz: k}}\n",
        _two(),
    )
    assert [e.field for e in errs] == ["remap.n", "remap.zz"]
    errs = _errors("tree: {skill: Two, params: {req: 1.0}, remap: [n]}\n", _two())
    assert errs[-1].field == "remap"
    tree = load_tree_text(
        "params: {count: {type: int, default: 0}}\n"
        "tree: {skill: Two, params: {req: 1.0}, remap: {n: count}}\n",
        _two(),
    )
    assert tree.root.blackboard_key("n") == "count" and "count" in tree.blackboard
    # a remap target is a declared blackboard key (issue 14): a typo is an error, not a
    # new, silent key
    [undeclared] = _errors("tree: {skill: Two, params: {req: 1.0}, remap: {n: cuont}}\n", _two())
    assert (undeclared.line, undeclared.field) == (1, "remap.n")
    assert "remap target 'cuont' is no declared blackboard key" in undeclared.reason


def test_required_params_and_one_type_per_blackboard_key() -> None:
    [missing] = _errors("tree: Two\n", _two())
    assert missing.field == "params.req" and "missing required param 'req'" in missing.reason
    text = (
        "params: {req: {type: float, default: 1.0}}\n"
        "skills:\n"
        "  S: {primitive: Counter, remap: {n: req}}\n"
        "tree: {processor: Sequence, children: [Two, S]}\n"
    )
    [clash] = _errors(text, _two())
    assert clash.reason == "blackboard key 'req' is float at <tree> but int here"
    # satisfied through the blackboard: the tree-level param of the same name
    load_tree_text("params: {req: {type: float, default: 1.0}}\ntree: Two\n", _two())


def test_whole_value_reference_is_a_remap_and_nested_references_are_read_each_tick() -> None:
    class Cfg(Primitive):
        params = (ParamSpec("fields", "mapping"), ParamSpec("gain", "float", default=1.0))

        def on_tick(self, ctx: TickContext) -> Status:
            return Status.RUNNING

    lib = _lib()
    lib.register(Cfg)
    text = (
        "params:\n"
        "  press_n: {type: float, default: -15.0}\n"
        "  g: {type: float, default: 2.0}\n"
        "tree: {skill: Cfg, params: {fields: {k_3: 0.0, c_F3: $press_n}, gain: $g}}\n"
    )
    tree = load_tree_text(text, lib)
    node = tree.root
    assert node.blackboard_key("gain") == "g" and node.values["gain"] == 2.0
    tree.tick(0.0)
    first = node.values["fields"]
    assert first == {"k_3": 0.0, "c_F3": -15.0}
    tree.tick(0.05)
    assert node.values["fields"] is first  # unchanged inputs: the same object
    tree.blackboard["press_n"] = -20.0
    tree.tick(0.1)
    assert node.values["fields"] == {"k_3": 0.0, "c_F3": -20.0}
    errs = _errors(text.replace("$press_n}", "$nope}").replace("$g}", "$press}"), lib)
    assert [(e.field, e.line) for e in errs] == [("params.fields", 4), ("params.gain", 4)]
    assert "$nope names no param in scope" in errs[0].reason


def test_a_reference_of_the_wrong_type_is_refused() -> None:
    text = "params: {label: {type: str, default: x}}\ntree: {skill: Counter, params: {n: $label}}\n"
    [e] = _errors(text)
    assert e.field == "params.n" and "$label is str, but n needs int" in e.reason


def test_tree_param_overrides_are_checked() -> None:
    text = "params: {limit: {type: float, default: 1.0}}\ntree: Counter\n"
    tree = load_tree_text(text, _lib(), params={"limit": 3.0})
    assert tree.blackboard["limit"] == 3.0
    for bad, why in (({"limit": "x"}, "expected float"), ({"nope": 1}, "unknown tree param")):
        with pytest.raises(TreeDefinitionError) as info:
            load_tree_text(text, _lib(), params=bad)
        assert why in info.value.reason
    with pytest.raises(TreeDefinitionError) as info:
        load_tree_text(text, _lib(), params={"limit": float("nan")})
    assert info.value.field == "params.limit" and info.value.line == 1


def test_node_names_may_not_contain_a_slash() -> None:
    [e] = _errors("tree:\n  skill: Counter\n  name: a/b\n")
    assert (e.line, e.field) == (3, "name") and "'/'" in e.reason
    [e] = _errors("skills:\n  a/b: {primitive: Counter}\ntree: Counter\n")
    assert (e.line, e.field) == (2, "a/b")


# ----------------------------------------------------------------- conditions
def test_conditions_of_definition_and_call_site_are_collected_per_field() -> None:
    text = (
        "params: {src: {type: object, default: ft_sensor}}\n"
        "skills:\n"
        "  C: {primitive: Counter, pre: {is_grounded: src}}\n"
        "tree: {skill: C, pre: {property: [src, WrenchNorm, '>', 10]}}\n"
    )
    tree = load_tree_text(text, _lib())
    assert tree.root.pre == (IsGrounded("src"), PropertyCompare("src", "WrenchNorm", ">", 10))
    assert tree.root.post == () and tree.root.hold == ()


def test_params_in_scope_are_visible_to_conditions() -> None:
    text = (
        "params:\n"
        "  src: {type: object, default: ft_sensor}\n"
        "  limit: {type: float, default: 1.0}\n"
        "tree: {skill: Counter, post: {property: [src, WrenchNorm, '<', $limit]}}\n"
    )
    load_tree_text(text, _lib())
    [e] = _errors(text.replace("  limit: {type: float, default: 1.0}\n", ""))
    assert e.field == "post" and e.reason.startswith("condition names unknown param(s) ['limit']")


def test_a_bad_condition_spec_is_reported_with_the_path_inside_it() -> None:
    [e] = _errors("tree: {skill: Counter, pre: {not: {frobnicate: 1}}}\n")
    assert e.node_path == "Counter" and e.field.startswith("pre.")


def test_condition_params_are_parsed_and_checked_in_scope() -> None:
    class Until(Primitive):
        params = (ParamSpec("until", "condition", required=True),)

        def on_tick(self, ctx: TickContext) -> Status:
            return Status.SUCCESS if self.holds("until") else Status.RUNNING

    lib = _lib()
    lib.register(Until)
    text = (
        "params: {src: {type: object, default: ft_sensor}}\n"
        "tree: {skill: Until, params: {until: {is_grounded: src}}}\n"
    )
    assert load_tree_text(text, lib).root.values["until"] == IsGrounded("src")
    [e] = _errors(text.replace("is_grounded: src", "is_grounded: nope"), lib)
    assert e.field == "params.until" and "nope" in e.reason


# ----------------------------------------------------------------- node kinds
def test_primitive_from_a_definition_merges_definition_and_call_site_params() -> None:
    doc = {
        "skills": {"C": {"primitive": "Counter", "params": {"n": 1}}},
        "tree": {"skill": "C", "name": "c", "params": {"n": 5}},
    }
    b, root = _build(doc)
    assert b.errors == [] and root.name == "c" and root.skill_type == "C"
    assert root.consts == {"n": 5}
    _, root = _build({"skills": {"C": {"primitive": "Counter", "params": {"n": 1}}}, "tree": "C"})
    assert root.name == "C"


def test_a_remap_in_a_definition_applies_to_every_instance() -> None:
    text = (
        "params: {count: {type: int, default: 0}, other: {type: int, default: 0}}\n"
        "skills:\n  C: {primitive: Counter, remap: {n: count}}\n"
        "tree: {processor: Sequence, children: [C, {skill: C, name: D, remap: {n: other}}]}\n"
    )
    tree = load_tree_text(text, _lib())
    assert tree.node("Sequence/C").blackboard_key("n") == "count"
    assert tree.node("Sequence/D").blackboard_key("n") == "other"  # the instance wins


def test_unknown_primitive_and_processor() -> None:
    b, root = _build({"skills": {"C": {"primitive": "Nope"}}, "tree": "C"})
    assert root is None and b.errors[0].field == "primitive"
    assert b.errors[0].reason.startswith("unknown primitive 'Nope'; registered:")
    b, _ = _build({"tree": {"processor": "Retry", "children": ["Counter"]}})
    [e] = b.errors
    assert e.field == "processor" and e.reason.endswith("(decorators use 'decorator:')")
    b, _ = _build({"tree": {"processor": ["Sequence"], "children": ["Counter"]}})
    assert b.errors[0].reason.startswith("unknown processor \"['Sequence']\"")


def test_compound_children() -> None:
    b, root = _build({"tree": {"processor": "Sequence", "name": "s", "children": ["Counter"]}})
    assert b.errors == [] and isinstance(root, Skill) and root.name == "s"
    b, _ = _build({"tree": {"processor": "Sequence", "children": []}})
    assert b.errors[0].reason == "Sequence needs at least one child"
    b, _ = _build({"tree": {"processor": "Sequence", "children": "Counter"}})
    assert b.errors[0].reason == "children must be a list"


def test_decorator_arguments_and_single_child() -> None:
    b, root = _build({"tree": {"decorator": "Retry", "attempts": 3, "child": "Counter"}})
    assert b.errors == [] and isinstance(root.processor, Retry)
    b, _ = _build({"tree": {"decorator": "Retry", "attempts": 2.5, "child": "Counter"}})
    assert [(e.field, e.reason) for e in b.errors] == [
        ("attempts", "Retry needs attempts (int), got 2.5")
    ]
    b, _ = _build({"tree": {"decorator": "Retry", "attempts": 1, "children": []}})
    assert b.errors[0].reason == "decorator Retry needs exactly one child, got 0"
    b, _ = _build({"tree": {"decorator": "Nope", "child": "Counter"}})
    assert b.errors[0].field == "decorator"
    b, _ = _build({"tree": {"decorator": "Inverter", "child": ["Counter", "Counter"]}})
    assert b.errors[0].field == "child" and "'children'" in b.errors[0].reason
    b, _ = _build({"tree": {"decorator": "Inverter", "child": "Counter", "children": ["Counter"]}})
    assert b.errors[0].field == "children" and "not both" in b.errors[0].reason


def test_decorator_arguments_may_be_params() -> None:
    text = (
        "params: {tries: {type: int, default: 2}}\n"
        "tree: {decorator: Retry, attempts: $tries, child: {skill: Check}}\n"
    )

    class Check(Primitive):
        def on_tick(self, ctx: TickContext) -> Status:
            return Status.FAILURE

    lib = _lib()
    lib.register(Check)
    tree = load_tree_text(text, lib)
    assert tree.tick(0.0) is Status.RUNNING and tree.tick(0.1) is Status.FAILURE  # 2 attempts
    tree.blackboard["tries"] = 3
    statuses = [tree.tick(0.2 + 0.1 * i) for i in range(3)]
    assert statuses == [Status.RUNNING, Status.RUNNING, Status.FAILURE]  # read at activation
    tree.blackboard["tries"] = 0
    with pytest.raises(Exception, match="attempts must be >= 1"):
        tree.tick(1.0)
    [e] = _errors(text.replace("default: 2", "default: 0"), lib)
    assert e.field == "attempts" and "must be >= 1" in e.reason
    [e] = _errors(text.replace("{type: int, default: 2}", "{type: str, default: x}"), lib)
    assert e.field == "attempts" and "needs int" in e.reason


def test_decorator_definitions() -> None:
    text = (
        "skills:\n"
        "  Branch: {decorator: ForceSuccess, child: Counter}\n"
        "tree: {processor: Sequence, children: [Branch]}\n"
    )
    tree = load_tree_text(text, _lib())
    assert tree.paths() == ["Sequence", "Sequence/Branch", "Sequence/Branch/Counter"]


def test_a_custom_control_node_registers_like_a_primitive() -> None:
    class FirstOnly(Processor):
        """Ticks only its first child (a stand-in for a user's control node)."""

        name = "FirstOnly"

        def tick(self, children: Any, ctx: TickContext) -> Status:
            return children[0].tick(ctx)

    lib = _lib()
    lib.register(FirstOnly)
    tree = load_tree_text("tree: {processor: FirstOnly, children: [Counter, Counter]}\n", lib)
    assert isinstance(tree.root.processor, FirstOnly) and tree.tick(0.0) is Status.RUNNING


# ----------------------------------------------------------------- helpers
def test_location_helpers() -> None:
    doc = load_yaml("x: 1\ny:\n  - {k: 2}\nz:\n  a:\n    b: 3\n")
    assert isinstance(doc, LocDict) and isinstance(doc["y"], LocList)
    assert key_line(doc, "y") == 2
    assert key_line({"y": 1}, "y") == 0  # a plain mapping has no marks
    assert path_line(doc["z"], "a.b", 4) == 6 and path_line(doc["z"], "a.nope", 4) == 5
    loc = as_loc({"skill": "S"}, 7)
    assert isinstance(loc, LocDict) and loc.line == 7 and loc.key_lines == {}
    p = plain(doc)
    assert p["y"] == [{"k": 2}] and type(p) is dict and type(p["y"]) is list


def test_unknown_keys_are_reported_each_at_its_line() -> None:
    errs = _errors("tree: Counter\nzap: 2\nzip: 3\n")
    assert [(e.field, e.line) for e in errs] == [("zap", 2), ("zip", 3)]
    assert all("expected one of ['params', 'skills', 'tree']" in e.reason for e in errs)


def test_build_tree_works_without_a_file() -> None:
    tree = build_tree({"tree": {"processor": "Sequence", "children": ["Counter"]}}, _lib())
    assert tree.file == "<python>" and tree.root.children[0].name == "Counter"
