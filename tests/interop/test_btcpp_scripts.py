"""BT.CPP's script language (btcpp_script, on lark) against BT.CPP itself: each script runs
as a ``<Script code=...>`` in ``behaviortreepy`` and in motiontree; the node's answer (or
the refusal of the file), and every entry the script left, as BT.CPP prints it
(``getInput<std::string>``), must be equal. Enums are left out: behaviortreepy cannot
register them."""

from __future__ import annotations

import contextlib
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motiontree.interop import InteropError, load_btcpp_text
from motiontree.interop.btcpp_script import MAX_NESTING, ScriptSyntaxError, parse_script
from motiontree.interop.btcpp_values import EMPTY, to_string
from motiontree.tree import Registry

bt = pytest.importorskip("behaviortreepy", reason="the real BT.CPP v4 runtime (dev extra)")

SCRIPTS = (
    "a:=1",
    "a:=1; a=2",
    "a=2",
    "a:=1; a+=2",
    "a:=1.5; a*=2",
    "a:=10; a/=4",
    "a:=10; a-=0.5",
    "a:='hi'; a+=' there'",
    "a:=3; b:= a - 2 - 1",
    "a:= 8 / 2 / 2",
    "a:=7/2",
    "a:= 5 > 3",
    "a:= 1 < 2 <= 3",
    "a:= 3 < 2 < 1",
    "a:= 'abc' == 'abc'",
    "a:= 'abc' < 'abd'",
    "a:= 'abc' != 'abd'",
    "a:= true && false",
    "a:= true || false",
    "a:= !true",
    "a:= !0",
    "a:= -3",
    "a:= ~5",
    "a:= 0x1F",
    "a:= 3 & 6",
    "a:= 3 | 4",
    "a:= 3 ^ 1",
    "a:= 1 ? 'y' : 'n'",
    "a:= 0 ? 'y' : 'n'",
    "a:= (2 > 1) ? 10 : 20",
    "a:= 1 + 2 & 3",
    "a:= (1 + 2) & 3",
    "a:= 'x' .. 2.5",
    "a:= 'x' .. 2",
    "a:= 2 .. 'x'",
    "a:=2; b:= a == 2.0",
    "a:= '3' + 1",
    "a:= '7' == 7",
    "a:= 7 == '7.0'",
    "a:= 2.5e1",
    "a:= 1e3",
    "b:= c",
    "a:= 'x'; a = 3",
    "a:=3; a = '4'",
    "a:=3; a = 2.5",
    "a:=3; a = 2.0",
    "a:=1.5; a = 2",
    "a:= true; a = 5",
    "a:= 1 + ",
    "a:= ((1))",
    "a:= 2 * (3 + 4)",
    "a:= 2 * 3 + 4",
    "a:=1; b:=2; a == 1 && b == 2",
    "a:= 'it''s'",
    'a:= "double"',
    "a:= 1/0",
    "a:= -1/0",
    "a:= 0/0",
    "a:= 3 % 2",
    "a:= 9223372036854775807",
    "a:= 1.5; b:= a > 1 ? a : 0",
    "x:= 5; x > 3 ? (y:= 1) : (y:= 2)",
    "a:= 'A'; b:= a == 'A' ? 'yes' : 'no'",
    "a:= 1; a += 'x'",
    "a:='s'; a -= 1",
    "a:= 2; b:= a += 3",
)


def _doc(code: str) -> str:
    esc = code.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;")
    return (
        f'<root BTCPP_format="4"><BehaviorTree ID="M"><Script code="{esc}"/></BehaviorTree></root>'
    )


def _btcpp(code: str) -> tuple[str, dict[str, str]]:
    factory = bt.BehaviorTreeFactory()
    try:
        tree = factory.create_tree_from_text(_doc(code))
    except Exception:
        return "refused", {}
    try:
        status = tree.tick_exactly_once().name
    except Exception:
        status = "error"
    board = tree.root_blackboard()
    out = {}
    for k in board.get_keys():
        try:
            out[k] = board.get_string(k)
        except Exception:
            out[k] = "<empty>"
    return status, out


def _ours(code: str) -> tuple[str, dict[str, str]]:
    try:
        tree = load_btcpp_text(_doc(code), Registry())
    except InteropError:
        return "refused", {}
    try:
        status = tree.tick(0.0).name
    except Exception:
        status = "error"
    board = tree.blackboard
    out = {}
    for k in board:
        if k in board:
            v = board.data[k]
            out[k] = "<empty>" if v is None or v is EMPTY else to_string(v)
    return status, out


@pytest.mark.parametrize("code", SCRIPTS)
def test_a_script_leaves_what_btcpp_leaves(code: str) -> None:
    assert _ours(code) == _btcpp(code)


_ATOMS = st.sampled_from(["1", "2", "0", "2.5", "-1", "'a'", "'b'", "true", "false", "x"])
_BIN = st.sampled_from(["+", "-", "*", "/", "==", "!=", "<", ">=", "&&", "||", "..", "&", "|"])


@st.composite
def _exprs(draw: Any, depth: int = 3) -> str:
    if depth == 0 or draw(st.booleans()):
        return str(draw(_ATOMS))
    op = draw(_BIN)
    lhs, rhs = draw(_exprs(depth - 1)), draw(_exprs(depth - 1))
    if draw(st.booleans()):
        return f"({lhs} {op} {rhs})"
    return f"{lhs} {op} {rhs}"


@settings(max_examples=400, deadline=None)
@given(expr=_exprs())
def test_random_expressions_evaluate_as_in_btcpp(expr: str) -> None:
    code = f"x:= 3; r:= {expr}"
    assert _ours(code) == _btcpp(code)


def test_scripts_are_bounded_and_never_reach_python() -> None:
    with pytest.raises(ScriptSyntaxError, match="nested deeper"):
        parse_script("a:=" + "(" * (MAX_NESTING + 1) + "1" + ")" * (MAX_NESTING + 1))
    with pytest.raises(ScriptSyntaxError, match="characters"):
        parse_script("a:=1;" * 10_000)
    # Python's names and syntax are only names or errors here: nothing is evaluated
    for text in ("__import__('os')", "a.b", "a[0]", "lambda: 1", "open('x')"):
        with pytest.raises(ScriptSyntaxError):
            parse_script(text)
    keys = parse_script("__class__ := 1").keys  # an entry named like a dunder, no more
    assert keys == frozenset({"__class__"})


_CHARS = st.sampled_from([*"ab1 .+-*/=:<>!&|^~?;()'\"@_x0e", "&&", "||", ":=", ".."])


@settings(max_examples=500, deadline=None)
@given(text=st.lists(_CHARS, max_size=30).map("".join))
def test_fuzzed_scripts_raise_only_typed_errors(text: str) -> None:
    """Any text parses into a script or raises ScriptSyntaxError; a script that runs fails
    only with BtScriptError (BT.CPP's RuntimeError), never another exception."""
    from motiontree.interop.btcpp_script import ScriptEnv
    from motiontree.interop.btcpp_values import BtScriptError
    from motiontree.tree import Blackboard

    try:
        script = parse_script(text)
    except ScriptSyntaxError:
        return
    board = Blackboard()
    board.declare("x", "any", 3)
    with contextlib.suppress(BtScriptError):  # the one error a running script may raise
        script.run(ScriptEnv(board, {"e": 1}))
