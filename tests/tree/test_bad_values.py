"""Bad values in tree files are refused naming file, line (of the value), node and field.

NaN / inf / overlong numbers are kept by the YAML layer as BadNumber and reported where the
builder reads them (a param, a decorator argument, a declaration's default, a condition);
a NaN nowhere read is still an error (the net). Nesting too deep is refused at the line of
the first node too deep, with a short node path.
"""

from __future__ import annotations

import pytest

from motiontree.tree import TreeDefinitionError, TreeValidationError, load_tree_text
from motiontree.tree.loader import MAX_TREE_DEPTH
from tests.tree.example_tree import example_registry, example_world

SKILLS = (
    "skills:\n"
    "  Align: {primitive: Contribute, params: {motion: align}}\n"
    "  Ctrl: {primitive: MotionCtrl}\n"
)


def errors(text: str) -> list[TreeDefinitionError]:
    with pytest.raises(TreeDefinitionError) as info:
        load_tree_text(text, example_registry(), file="x.yaml", world=example_world())
    e = info.value
    return e.errors if isinstance(e, TreeValidationError) else [e]


def where(e: TreeDefinitionError) -> tuple[str, int, str, str]:
    return (e.file, e.line, e.node_path, e.field)


@pytest.mark.parametrize("bad", [".nan", ".inf", "-.Inf", "1.0e+400", "1e999"])
def test_non_finite_param_value_names_node_field_and_line(bad: str) -> None:
    tree = "tree:\n  processor: Sequence\n  children:\n"
    [e] = errors(SKILLS + tree + f"    - {{skill: Ctrl, params: {{step_m: {bad}}}}}\n")
    assert where(e) == ("x.yaml", 7, "Sequence/Ctrl", "params.step_m")
    assert e.reason == f"non-finite number {bad} (NaN and inf are not allowed)"


def test_non_finite_inside_a_mapping_value_names_the_inner_field() -> None:
    text = (
        "params:\n  m:\n    type: mapping\n    default:\n      a: 1.0\n      k_3: .nan\n"
        + SKILLS
        + "tree: Align\n"
    )
    [e] = errors(text)
    assert where(e) == ("x.yaml", 6, "<tree>", "params.m.default.k_3")


def test_non_finite_decorator_argument_and_condition_threshold() -> None:
    [e] = errors(SKILLS + "tree: {decorator: Timeout, timeout_s: .inf, child: Align}\n")
    assert where(e) == ("x.yaml", 4, "Timeout", "timeout_s")
    text = (
        "params:\n  gripper: {type: object, default: gripper}\n"
        "  target: {type: object, default: hole}\n"
        + SKILLS
        + "tree:\n  skill: Align\n  pre: {distance: [gripper, target, z, '<=', .nan]}\n"
    )
    [e] = errors(text)
    assert where(e) == ("x.yaml", 9, "Align", "pre.distance[4]")


def test_overlong_integer_is_shortened_in_the_message() -> None:
    [e] = errors(SKILLS + "tree: {decorator: Retry, attempts: " + "7" * 5000 + ", child: Align}\n")
    assert where(e) == ("x.yaml", 4, "Retry", "attempts")
    assert "integer of more than 4300 digits" in e.reason and len(e.reason) < 120


def test_a_nan_no_field_reads_is_still_refused_at_its_line() -> None:
    errs = errors(SKILLS + "tree: Align\nextras:\n  x: .nan\n")
    assert [(e.line, e.field) for e in errs] == [(5, "extras")]  # the unknown key says it
    # a node's name is checked where the node is built
    errs = errors(SKILLS + "tree: {skill: Align, name: .nan}\n")
    assert any(e.field == "name" and e.line == 4 and "non-finite" in e.reason for e in errs)
    # a key no field reads, not under an unknown key either: the net at the end reports it
    errs = errors(SKILLS + "  X: {primitive: Contribute, type: .nan}\ntree: X\n")
    assert any(
        (e.line, e.node_path, e.field) == (4, "", "skills.X.type") and "non-finite" in e.reason
        for e in errs
    )


def test_nesting_deeper_than_the_limit_is_refused_at_the_line_of_the_node() -> None:
    lines, indent = ["tree:"], "  "
    for _ in range(MAX_TREE_DEPTH + 20):
        lines += [indent + "decorator: ForceSuccess", indent + "child:"]
        indent += "  "
    lines.append(indent + "skill: Align")
    [e] = errors("\n".join(lines) + "\n" + SKILLS)
    assert e.line == 2 + 2 * MAX_TREE_DEPTH  # the first node below the limit
    assert e.reason == f"nodes nested deeper than {MAX_TREE_DEPTH} levels"
    assert "..." in e.node_path and len(e.node_path) < 80


def test_nesting_too_deep_for_the_yaml_constructor_has_a_line() -> None:
    deco = "Align"
    for _ in range(600):
        deco = "{decorator: Inverter, child: " + deco + "}"
    [e] = errors("params: {}\n" + SKILLS + "tree: " + deco + "\n")
    assert e.line == 5 and "nesting too deep" in e.reason


def test_a_remap_target_must_be_declared() -> None:
    [e] = errors(SKILLS + "tree: {skill: Ctrl, remap: {step_m: stpe_m}}\n")
    assert where(e) == ("x.yaml", 4, "Ctrl", "remap.step_m")
    assert "remap target 'stpe_m' is no declared blackboard key" in e.reason
    tree = load_tree_text(
        "params: {step_m2: {type: float, default: 0.05}}\n"
        + SKILLS
        + "tree: {skill: Ctrl, remap: {step_m: step_m2}}\n",
        example_registry(),
    )
    assert tree.root.blackboard_key("step_m") == "step_m2"


@pytest.mark.parametrize(
    ("value", "reason"),
    [
        (float("nan"), "override: non-finite number nan for float (NaN and inf are not allowed)"),
        (float("inf"), "override: non-finite number inf for float (NaN and inf are not allowed)"),
        ("ten", "override: expected float, got the string 'ten': not a number"),
    ],
)
def test_an_override_that_is_no_finite_number_says_so(value: object, reason: str) -> None:
    text = "params:\n  limit: {type: float, default: 1.0}\n" + SKILLS + "tree: Align\n"
    with pytest.raises(TreeDefinitionError) as info:
        load_tree_text(text, example_registry(), file="x.yaml", params={"limit": value})
    assert where(info.value) == ("x.yaml", 2, "<tree>", "params.limit")
    assert info.value.reason == reason


def _fan_out(refs: int, levels: int) -> str:
    lines = ["skills:", "  L9: {primitive: Contribute, params: {motion: a}}"]
    for i in range(levels - 1, -1, -1):
        kids = ", ".join([f"L{i + 1}"] * refs)
        lines.append(f"  L{i}: {{processor: Sequence, children: [{kids}]}}")
    return "\n".join(lines).replace(f"L{levels}", "L9") + "\ntree: L0\n"


def test_skills_naming_skills_many_times_are_refused_before_anything_is_built() -> None:
    import time

    text = _fan_out(10, 9)  # 10^9 leaves once expanded, 0.8 KB of YAML
    t0 = time.perf_counter()
    [e] = errors(text)
    assert time.perf_counter() - t0 < 1.0
    assert e.node_path.startswith("skills/L") and e.field == "children"
    assert "expands to more than 50000 nodes" in e.reason
    name = e.node_path.split("/")[1]
    assert (
        e.line
        == text.splitlines().index(
            next(ln for ln in text.splitlines() if ln.startswith(f"  {name}:"))
        )
        + 1
    )


def test_the_node_budget_is_exact_and_can_be_raised() -> None:
    text = _fan_out(10, 2)  # L0 -> 10 x L1 -> 10 x L9: 1 + 10 * 11 = 111 nodes
    with pytest.raises(TreeDefinitionError, match="more than 110 nodes"):
        load_tree_text(text, example_registry(), max_nodes=110)
    tree = load_tree_text(text, example_registry(), max_nodes=111)
    assert len(tree.paths()) == 111
