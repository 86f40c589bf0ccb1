"""The hardening of motiontree.tree.yaml_marks against hostile YAML (docs/safety.md)."""

import time

import pytest
import yaml

from motiontree.tree.yaml_marks import (
    MAX_EXPANDED_NODES,
    YamlLimitError,
    check_expansion,
    load_yaml,
)


def laughs(levels: int, fan: int = 9) -> str:
    text = "a0: &a0 [lol]\n"
    for i in range(1, levels + 1):
        text += f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * fan) + "]\n"
    return text


def test_billion_laughs_is_rejected_fast_with_its_line() -> None:
    t0 = time.perf_counter()
    with pytest.raises(YamlLimitError, match="alias bomb") as info:
        load_yaml(laughs(9))  # 9^9 = 387 million leaves if expanded
    assert time.perf_counter() - t0 < 1.0
    assert info.value.problem_mark is not None and info.value.problem_mark.line > 0


def test_small_alias_use_still_loads() -> None:
    doc = load_yaml("base: &b {k: 1}\nuse: {<<: *b, j: 2}\nlist: [*b, *b]\n")
    assert doc["use"] == {"k": 1, "j": 2} and doc["list"] == [{"k": 1}, {"k": 1}]


def test_expansion_counts_shared_nodes_once_per_use() -> None:
    loader = yaml.SafeLoader(laughs(3, fan=2))
    node = loader.get_single_node()
    assert node is not None
    # a0: 1 seq + 1 scalar; each level: 1 seq + 2 copies of the level below
    sizes = [2]
    for _ in range(3):
        sizes.append(1 + 2 * sizes[-1])
    assert check_expansion(node) == 1 + 4 + sum(sizes)  # mapping + 4 keys + 4 values
    with pytest.raises(YamlLimitError):
        check_expansion(node, limit=10)
    assert MAX_EXPANDED_NODES >= 100_000


@pytest.mark.parametrize("text", ["a: &x [*x]", "a: &x {b: *x}"])
def test_recursive_aliases_are_rejected(text: str) -> None:
    with pytest.raises(yaml.YAMLError, match="recursive"):
        load_yaml(text)


@pytest.mark.parametrize("number", [".nan", ".NaN", ".inf", "-.inf", "+.Inf", "1.0e+400"])
def test_non_finite_numbers_are_errors_at_their_line(number: str) -> None:
    with pytest.raises(yaml.YAMLError, match="non-finite") as info:
        load_yaml(f"a: 1\nb: {number}\n")
    assert info.value.problem_mark.line == 1  # type: ignore[attr-defined]


def test_overlong_integers_are_errors_not_value_errors() -> None:
    with pytest.raises(yaml.YAMLError, match="too large"):
        load_yaml("a: " + "9" * 5000)


def test_python_tags_are_never_constructed() -> None:
    for tag in (
        "!!python/object/apply:os.system ['true']",
        "!!python/name:os.system",
        "!!python/object:collections.OrderedDict {}",
    ):
        with pytest.raises(yaml.YAMLError, match="constructor"):
            load_yaml(f"a: {tag}")


def test_deep_nesting_is_an_error_not_a_crash() -> None:
    with pytest.raises(yaml.YAMLError):
        load_yaml("a: " + "[" * 20000 + "]" * 20000)
