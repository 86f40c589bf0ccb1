"""Fuzzing bad *values* in a real tree (issue 14): the piston's Insert tree with random
scalars written into its motion fields, the base config, a Wait duration, a decorator
argument and a condition threshold.

Invariants: NaN / inf never get into a loaded tree (a tree that loads holds only finite
numbers where it holds numbers), and every refusal is our typed error at a line >= 1 of
the file, naming a node and a field (a YAML-level error — syntax, a duplicate key — names
no node).
"""

from __future__ import annotations

import math
import os
from typing import Any

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from motiontree.motion import KNOWN_KEYS
from motiontree.skills import standard_registry
from motiontree.tree import TreeDefinitionError, TreeValidationError, load_tree_text
from tests.corpus.cases_issue14 import ALIGN_FIELDS, BASE, BRANCH2, INSERT, SHAKE_PRE, WAIT_NODE

EXAMPLES = int(os.environ.get("MOTIONTREE_FUZZ_EXAMPLES", "200"))
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=EXAMPLES <= 1000,
)
REGISTRY = standard_registry()

# YAML scalars a careless user or an attacker writes where a number belongs
SCALARS = st.one_of(
    st.sampled_from(
        [
            ".nan",
            ".NaN",
            ".inf",
            "-.inf",
            "+.INF",
            "1e400",
            "-1e999",
            "1e308",
            "1e-308",
            "0",
            "-0.0",
            "-1",
            "1e6",
            "1E-3",
            "0x10",
            "0o17",
            "010",
            "1_000",
            "1:30",
            "yes",
            "No",
            "on",
            "null",
            "~",
            "''",
            "nan",
            "'nan'",
            "inf",
            "[1, 2]",
            "{a: 1}",
            "9" * 5000,
            "-" + "1" * 4400,
            "1.0e+309",
            "true",
        ]
    ),
    st.floats(allow_nan=False, allow_infinity=False, width=64).map(repr),
    st.integers(min_value=-(10**30), max_value=10**30).map(str),
)
PLACES = {
    "field": lambda v, key: INSERT.replace(
        ALIGN_FIELDS,
        f"  Align:\n    primitive: ConfigMotion\n    params: {{fields: {{{key}: {v}}}}}\n",
        1,
    ),
    "base": lambda v, key: INSERT.replace(BASE, f"default: {{v_max: 0.5, {key}: {v}}}", 1),
    "wait": lambda v, key: INSERT.replace(
        WAIT_NODE, f"{{skill: Wait, params: {{duration_s: {v}}}}}", 1
    ),
    "timeout": lambda v, key: INSERT.replace(
        BRANCH2, f"{{decorator: Timeout, timeout_s: {v}, name: Branch2, child: Shake}}", 1
    ),
    "threshold": lambda v, key: INSERT.replace(
        SHAKE_PRE, SHAKE_PRE.replace("$force_threshold_n", v), 1
    ),
}


def _numbers(v: Any) -> list[float]:
    if isinstance(v, float):
        return [v]
    if isinstance(v, dict):
        return [x for y in v.values() for x in _numbers(y)]
    if isinstance(v, list | tuple):
        return [x for y in v for x in _numbers(y)]
    return []


@FUZZ
@given(
    place=st.sampled_from(sorted(PLACES)),
    value=SCALARS,
    key=st.sampled_from(sorted(k for k in KNOWN_KEYS if not k.startswith(("x_", "q_", "F_")))),
)
def test_a_bad_value_never_loads_and_every_refusal_is_located(
    place: str, value: str, key: str
) -> None:
    text = PLACES[place](value, key)
    try:
        tree = load_tree_text(text, REGISTRY, file="fuzz.yaml")
    except TreeDefinitionError as e:
        errors = e.errors if isinstance(e, TreeValidationError) else [e]
        for err in errors:
            assert err.file == "fuzz.yaml"
            assert err.line >= 1, str(err)
            document_level = err.reason.startswith(("YAML syntax", "duplicate key"))
            assert err.node_path or document_level, str(err)
            assert err.field or err.reason.startswith("YAML syntax"), str(err)
        return
    # loaded: no NaN / inf anywhere in the nodes' values, nor in the tree params
    for node in tree.nodes():
        for v in (*node.consts.values(), *node.values.values()):
            assert all(math.isfinite(x) for x in _numbers(v)), (node.path, v)
    for spec in tree.params.values():
        assert all(math.isfinite(x) for x in _numbers(spec.default)), spec


@FUZZ
@given(
    value=st.one_of(
        SCALARS.map(lambda v: v.strip("'")),
        st.sampled_from(["json:NaN", "json:Infinity", "json:-Infinity", "json:1e999", "json:[1]"]),
        st.text(max_size=12).filter(lambda t: '"' not in t and "<" not in t and "&" not in t),
    )
)
def test_a_bad_btcpp_port_never_loads_and_is_refused_at_its_attribute(value: str) -> None:
    from motiontree.interop import InteropError, load_btcpp_text

    xml = (
        '<root BTCPP_format="4" main_tree_to_execute="Main">\n<BehaviorTree ID="Main">\n'
        f'<Wait duration_s="{value}"/>\n</BehaviorTree>\n</root>\n'
    )
    try:
        tree = load_btcpp_text(xml, REGISTRY, file="fuzz.xml")
    except InteropError as e:
        assert e.file == "fuzz.xml" and e.line >= 1, str(e)
        assert e.field in ("duration_s", "") or e.reason.startswith("XML syntax"), str(e)
        return
    v = tree.root.consts.get("duration_s")
    assert all(math.isfinite(x) for x in _numbers(v)), v
