"""Tree files: loading, parameter handling and validation errors (before anything ticks)."""

from __future__ import annotations

import textwrap

import pytest

from motiontree.tree import (
    ParamSpec,
    Processor,
    Registry,
    Status,
    TreeDefinitionError,
    TreeValidationError,
    load_tree,
    load_tree_text,
)
from motiontree.world.model import WorldModel, WorldObject
from tests.tree.example_tree import Contribute, MotionCtrl

from .helpers import Counter


def _lib() -> Registry:
    lib = Registry()
    for cls in (Contribute, MotionCtrl, Counter):
        lib.register(cls)
    return lib


def _world() -> WorldModel:
    w = WorldModel()
    w.add(WorldObject(w.next_id(), "Hole", "hole", {"position": (0.5, 0, 0), "size": (0.04,) * 3}))
    w.add(WorldObject(w.next_id(), "Tool", "src", {"position": (0, 0, 0), "WrenchNorm": 0.0}))
    return w


def _load(text: str, world: WorldModel | None = None):  # type: ignore[no-untyped-def]
    return load_tree_text(textwrap.dedent(text), _lib(), file="t.yaml", world=world)


def _error(text: str, world: WorldModel | None = None) -> TreeDefinitionError:
    with pytest.raises(TreeDefinitionError) as e:
        _load(text, world)
    return e.value


GOOD = """\
params:
  force_threshold_n: {type: float, default: 10.0}
skills:
  Shake:
    primitive: Contribute
    params: {motion: shake}
  CheckCollision:
    primitive: Contribute
    params: {motion: retreat}
    pre: {property: [src, WrenchNorm, ">", "$force_threshold_n"]}
  Insert:
    params:
      src: {type: object, default: src}
    processor: ParallelFf
    children:
      - skill: Shake
      - decorator: ForceSuccess
        child: {skill: CheckCollision}
      - skill: Counter
tree: {skill: Insert}
"""


def test_full_tree_loads_and_ticks() -> None:
    tree = _load(GOOD, _world())
    assert tree.paths() == [
        "Insert",
        "Insert/Shake",
        "Insert/ForceSuccess",
        "Insert/ForceSuccess/CheckCollision",
        "Insert/Counter",
    ]
    assert tree.tick(0.0) is Status.RUNNING
    assert tree.node("Insert/ForceSuccess/CheckCollision").status is Status.FAILURE


def test_param_threshold_in_condition_is_read_each_activation() -> None:
    world = _world()
    tree = _load(GOOD, world)
    check = tree.node("Insert/ForceSuccess/CheckCollision")
    world.set_property(world.by_label("src").id, "WrenchNorm", 12.0)
    tree.tick(0.0)
    assert check.status is Status.RUNNING
    tree.blackboard["force_threshold_n"] = 20.0
    tree.halt()
    tree.tick(0.1)
    assert check.status is Status.FAILURE  # 12 N is no longer above the threshold


def test_mapping_vector_and_number_params_from_yaml() -> None:
    class Config(Counter):
        params = (
            *Counter.params,
            ParamSpec("fields", "mapping"),
            ParamSpec("v", "vector[3]"),
            ParamSpec("gain", "float", default=1.0),
        )

    lib = _lib()
    lib.register(Config)
    tree = load_tree_text(
        textwrap.dedent("""\
        tree:
          skill: Config
          params: {fields: {k_3: 0.0, c_F3: -80.0}, v: [0, 0.1, 0.2], gain: 3}
    """),
        lib,
    )
    assert tree.root.values["fields"] == {"k_3": 0.0, "c_F3": -80.0}
    assert tree.root.values["v"] == [0, 0.1, 0.2] and tree.root.values["gain"] == 3
    assert type(tree.root.values["fields"]) is dict  # no YAML mark types leak into values


def test_inline_compound_remap_and_procedure() -> None:
    tree = _load("""\
        params:
          count: {type: int, default: 0}
        skills:
          FastAlign: {type: Align, primitive: Contribute, params: {motion: fast}}
          SlowAlign: {type: Align, primitive: Contribute, params: {motion: slow}}
        tree:
          processor: Sequence
          name: Root
          children:
            - procedure: Align
            - skill: Counter
              name: C
              remap: {n: count}
    """)
    assert tree.paths()[:4] == [
        "Root",
        "Root/Align",
        "Root/Align/FastAlign",
        "Root/Align/SlowAlign",
    ]
    assert tree.node("Root/C").blackboard_key("n") == "count"
    tree.tick(0.0)
    assert tree.node("Root/Align/FastAlign").status is Status.RUNNING


def test_unknown_skill_names_file_line_path_field() -> None:
    e = _error("""\
        tree:
          processor: Sequence
          name: Insert
          children:
            - skill: Pussh
    """)
    assert (e.file, e.line, e.node_path, e.field) == ("t.yaml", 5, "Insert/Pussh", "skill")
    assert "unknown skill 'Pussh'" in e.reason
    assert str(e).startswith("t.yaml:5: node Insert/Pussh: field skill: unknown skill")
    assert "\n" not in str(e)


def test_unknown_processor() -> None:
    e = _error("tree: {processor: Selecta, children: [Counter]}")
    assert e.field == "processor" and "unknown processor 'Selecta'" in e.reason


def test_unknown_param_and_wrong_type() -> None:
    e = _error("tree: {skill: Counter, params: {m: 1}}")
    assert e.field == "params.m" and "unknown param 'm'" in e.reason
    e = _error("tree: {skill: Counter, params: {n: one}}")
    assert e.field == "params.n" and "expected int" in e.reason


def test_missing_required_param() -> None:
    e = _error("tree: {skill: Contribute}")
    assert e.field == "params.motion" and "missing required param 'motion'" in e.reason


def test_required_param_satisfied_by_tree_level_param() -> None:
    tree = _load("""\
        params: {motion: {type: str, default: align}}
        tree: {skill: Contribute}
    """)
    tree.tick(0.0)
    assert tree.context.contributions() == ("align",)


def test_condition_naming_unknown_param() -> None:
    e = _error("""\
        tree:
          skill: Counter
          pre: {is_grounded: target}
    """)
    assert (e.line, e.field) == (3, "pre") and "target" in e.reason


def test_condition_naming_unknown_object_or_property() -> None:
    e = _error(
        """\
        skills:
          S:
            params: {src: {type: object, default: nothere}}
            processor: Sequence
            pre: {is_grounded: src}
            children: [Counter]
        tree: {skill: S}
    """,
        _world(),
    )
    assert e.field.startswith("pre") and "nothere" in e.reason
    e = _error(
        """\
        skills:
          S:
            params: {src: {type: object, default: src}}
            processor: Sequence
            pre: {property: [src, Colour, "==", red]}
            children: [Counter]
        tree: {skill: S}
    """,
        _world(),
    )
    assert e.field == "pre.property[1]" and "Colour" in e.reason


def test_bad_condition_spec_is_located() -> None:
    e = _error("""\
        params: {target: object}
        tree: {skill: Counter, pre: {property: [target, WrenchNorm, "~", 1]}}
    """)
    assert e.field.startswith("pre") and e.line == 2


def test_children_counts() -> None:
    e = _error("tree: {decorator: Inverter, children: [Counter, Counter]}")
    assert e.field == "children" and "exactly one child" in e.reason
    e = _error("""\
        skills:
          P: {primitive: Counter, children: [Counter]}
        tree: {skill: P}
    """)
    assert "primitive has no processor or children" in e.reason
    e = _error("tree: {processor: Sequence, children: []}")
    assert "at least one child" in e.reason


def test_decorator_arguments_are_checked() -> None:
    e = _error("tree: {decorator: Timeout, child: Counter}")
    assert e.field == "timeout_s"
    e = _error("tree: {decorator: Retry, attempts: 1.5, child: Counter}")
    assert e.field == "attempts"
    tree = _load("tree: {decorator: Timeout, timeout_s: 2, child: Counter}")
    assert tree.root.processor.timeout_s == 2.0  # type: ignore[attr-defined]


def test_cyclic_skill_reference() -> None:
    e = _error("""\
        skills:
          A: {processor: Sequence, children: [B]}
          B: {processor: Sequence, children: [A]}
        tree: {skill: A}
    """)
    assert "cyclic skill reference: A -> B -> A" in e.reason and e.node_path == "A/B/A"


def test_several_errors_are_reported_at_once() -> None:
    with pytest.raises(TreeValidationError) as e:
        _load("""\
            tree:
              processor: Sequence
              children:
                - skill: Nope
                - skill: Counter
                  params: {n: x}
                - processor: Bogus
                  children: [Counter]
        """)
    assert [x.line for x in e.value.errors] == [4, 6, 7]
    assert str(e.value).count("\n") == 3 and isinstance(e.value, TreeDefinitionError)


def test_unknown_keys_duplicates_and_syntax_errors() -> None:
    e = _error("tree: {skill: Counter, parms: {n: 1}}")
    assert e.field == "parms"
    e = _error("tree: {skill: Counter}\ntree: {skill: Counter}\n")
    assert (e.line, e.field) == (2, "tree") and "duplicate key" in e.reason
    e = _error("tree: {skill: [}\n")
    assert "YAML syntax" in e.reason and e.line == 1
    e = _error("tree: !!python/object/apply:os.system [echo]\n")
    assert "YAML syntax" in e.reason
    e = _error("skills: {}\n")
    assert e.field == "tree"
    e = _error("[1, 2]\n")
    assert "mapping" in e.reason


def test_conflicting_blackboard_types() -> None:
    class IntN(Counter):
        pass

    class StrN(Counter):
        params = (ParamSpec("n", "str"),)

    lib = _lib()
    lib.register(IntN)
    lib.register(StrN)
    with pytest.raises(TreeDefinitionError, match="blackboard key 'n' is int"):
        load_tree_text("tree: {processor: Sequence, children: [IntN, StrN]}", lib)


def test_load_from_file(tmp_path) -> None:  # type: ignore[no-untyped-def]
    p = tmp_path / "tree.yaml"
    p.write_text("tree: {skill: Counter}\n")
    assert load_tree(p, _lib()).root.name == "Counter"
    with pytest.raises(TreeDefinitionError, match="cannot read"):
        load_tree(tmp_path / "missing.yaml", _lib())


def test_documented_example_loads() -> None:
    from pathlib import Path

    from tests.tree.example_tree import example_world

    doc = Path(__file__).parents[2] / "docs" / "tree-format.md"
    text = doc.read_text().split("## Full example")[1].split("```yaml\n")[1].split("```")[0]
    world = example_world()
    world.add(WorldObject(world.next_id(), "Tool", "src", {"WrenchNorm": 0.0}))  # type: ignore[attr-defined]
    tree = load_tree_text(text, _lib(), file="tree-format.md", world=world)
    assert tree.tick(0.0) is Status.RUNNING
    assert tree.node("Insert/Config/ForceSuccess/Timeout/CheckCollision").status is Status.FAILURE


def test_hold_condition_from_yaml_preempts() -> None:
    world = _world()
    tree = _load(
        """\
        params: {src: {type: object, default: src}}
        tree:
          skill: Counter
          hold: {property: [src, WrenchNorm, "<", 5.0]}
    """,
        world,
    )
    assert tree.tick(0.0) is Status.RUNNING
    world.set_property(world.by_label("src").id, "WrenchNorm", 6.0)
    assert tree.tick(0.1) is Status.FAILURE


def test_threshold_reference_to_undeclared_param() -> None:
    e = _error(
        """\
        params: {src: {type: object, default: src}}
        tree:
          skill: Counter
          pre: {property: [src, WrenchNorm, ">", "$nope"]}
    """,
        _world(),
    )
    assert e.field == "pre" and "nope" in e.reason and e.line == 4


def test_unused_definitions_are_validated_too() -> None:
    e = _error("""\
        skills:
          Spare: {primitive: Counter, params: {n: many}}
          Needs: {primitive: Contribute}
        tree: {skill: Counter}
    """)
    assert (e.node_path, e.field, e.line) == ("skills/Spare", "params.n", 2)


@pytest.mark.parametrize(("obj", "chosen"), [("hole", "Tight"), ("ghost", "Loose")])
def test_procedure_from_yaml_chooses_by_pre_conditions(obj: str, chosen: str) -> None:
    tree = _load(f"""\
        skills:
          Tight:
            type: Grip
            params: {{target: {{type: object, default: {obj}}}}}
            processor: Sequence
            pre: {{is_grounded: target}}
            children: [Counter]
          Loose: {{type: Grip, primitive: Counter}}
        tree: {{procedure: Grip}}
    """)
    tree.world = _world()
    tree.tick(0.0)
    assert tree.node(f"Grip/{chosen}").status is Status.RUNNING


def test_remap_on_a_compound_reaches_conditions_in_its_subtree() -> None:
    world = _world()
    world.add(WorldObject(world.next_id(), "Tool", "src2", {"WrenchNorm": 50.0}))
    tree = _load(
        """\
        params:
          src: {type: object, default: src}
          other: {type: object, default: src2}
        skills:
          Check:
            primitive: Counter
            pre: {property: [src, WrenchNorm, ">", 10.0]}
          Guard:
            params: {src: object}
            processor: Sequence
            children: [Check]
        tree:
          processor: ParallelFf
          name: Root
          children:
            - {decorator: ForceSuccess, child: {skill: Guard, name: Plain}}
            - {decorator: ForceSuccess, child: {skill: Guard, name: Remapped, remap: {src: other}}}
    """,
        world,
    )
    tree.tick(0.0)
    assert tree.node("Root/ForceSuccess/Plain/Check").status is Status.FAILURE  # src: 0 N
    # src -> other inside the remapped subtree: 50 N
    assert tree.node("Root/ForceSuccess[1]/Remapped/Check").status is Status.RUNNING


class _Quorum(Processor):
    """SUCCESS once ``needed`` children succeeded in one tick (a user's control node)."""

    __slots__ = ("needed",)
    name = "Quorum"
    arguments = (ParamSpec("needed", "int", required=True), ParamSpec("strict", "bool"))

    def __init__(self, needed: int, strict: bool = False) -> None:
        self.configure(needed=needed)

    def configure(self, **arguments: object) -> None:
        needed = arguments.get("needed")
        if not isinstance(needed, int) or needed < 1:
            raise ValueError(f"Quorum needed must be an integer >= 1, got {needed!r}")
        self.needed = needed

    def args(self) -> dict[str, object]:
        return {"needed": self.needed}

    def tick(self, children, ctx):  # type: ignore[no-untyped-def]
        done = sum(c.tick(ctx) is Status.SUCCESS for c in children)
        return Status.SUCCESS if done >= self.needed else Status.RUNNING


def test_a_registered_control_node_takes_its_arguments_like_a_decorator() -> None:
    lib = _lib()
    lib.register(_Quorum)

    def load(text: str):  # type: ignore[no-untyped-def]
        return load_tree_text(textwrap.dedent(text), lib, file="t.yaml")

    tree = load("tree: {processor: Quorum, needed: 2, children: [Counter, Counter]}")
    assert tree.root.processor.needed == 2  # type: ignore[attr-defined]
    # in a definition, and as a $param read at every activation
    tree = load("""\
        params: {n: {type: int, default: 1}}
        skills:
          Q: {processor: Quorum, needed: $n, children: [Counter, Counter]}
        tree: {skill: Q}
    """)
    assert tree.root.arg_refs == {"needed": "n"}  # type: ignore[attr-defined]
    tree.blackboard.set("n", 2)
    tree.tick(0.0)
    assert tree.root.processor.needed == 2  # type: ignore[attr-defined]
    for text, field in (
        ("tree: {processor: Quorum, needed: 1.5, children: [Counter]}", "needed"),
        ("tree: {processor: Quorum, children: [Counter]}", "needed"),
        ("tree: {processor: Quorum, needed: 0, children: [Counter]}", "needed,strict"),
        ("tree: {processor: Quorum, needed: 1, quorum: 1, children: [Counter]}", "quorum"),
        ("tree: {processor: Quorum, needed: 1, strict: 3, children: [Counter]}", "strict"),
    ):
        with pytest.raises(TreeDefinitionError) as e:
            load(text)
        assert (e.value.line, e.value.field) == (1, field), text
