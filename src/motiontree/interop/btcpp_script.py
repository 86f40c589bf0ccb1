"""BehaviorTree.CPP's script language (BT.CPP 4.8's ``script_parser``), parsed with lark and
evaluated against a motiontree blackboard with BT.CPP's typing rules
(:mod:`motiontree.interop.btcpp_values`).

A script is expressions separated by ``;``: assignments (``:=`` creates the entry, ``=``
needs it to exist, ``+= -= *= /=``), ``? :``, ``||`` ``&&`` (one precedence, left to right,
both sides evaluated), chained comparisons (``1 < x <= 3``), arithmetic ``+ - * /`` and
``..`` (string concatenation), bitwise ``& | ^ ~``, ``!``, integers (also ``0x1F``), reals,
``'strings'``/``"strings"``, ``true``/``false`` (the integers 1 and 0), names of blackboard
entries (``@name``: the root tree's) and of enums. As in BT.CPP an operand mixes no two
groups of math, bitwise and string operators without parentheses (``1 + 2 & 3`` is an
error), ``+ -`` and ``* /`` group from the right (``3 - 2 - 1`` is 2, as BT.CPP 4.8
computes it), the others from the left, and the value of a script is the value of its last
expression.

The language is closed: a script is compiled into a tree of small Python functions, one per
operator, that read and write blackboard entries and nothing else — no name in a script
reaches Python. Bounded: a script of at most :data:`MAX_SCRIPT` characters and
:data:`MAX_NESTING` parentheses deep; it has no loops, so one evaluation costs at most its
size; a string value longer than ``btcpp_values.MAX_STRING`` is an error.
"""

from __future__ import annotations

import functools
import math
import operator
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from lark import Lark, Token, Tree
from lark.exceptions import LarkError, UnexpectedInput

from motiontree.interop.btcpp_values import (
    EMPTY,
    FLOAT_EPS,
    INT64_MAX,
    INT64_MIN,
    STRONG,
    BtScriptError,
    bounded,
    copy_into,
    is_number,
    parse_string,
    string_to_double,
    to_bool,
    to_double,
    to_int,
    to_string,
    type_name,
)

MAX_SCRIPT = 16_384
MAX_NESTING = 64

GRAMMAR = r"""
start: [expr (";" expr)*]

?expr: cond
     | cond ASSIGN cond -> assign
?cond: logical
     | logical "?" expr ":" logical -> ternary
?logical: compare
        | logical LOGIC compare -> binary
?compare: operand
        | operand (CMP operand)+ -> chain
?operand: concat
?concat: bitor
       | concat CONCAT bitor -> binary
?bitor: bitand
      | bitor BITOR bitand -> binary
?bitand: sum
       | bitand BITAND sum -> binary
?sum: product
    | product ADD sum -> binary
?product: unary
        | unary MUL product -> binary
?unary: atom
      | PREFIX unary -> prefix
?atom: "(" expr ")" -> paren
     | NUMBER -> number
     | SIGNED -> number
     | STRING -> string
     | NAME -> name

ASSIGN: ":=" | "+=" | "-=" | "*=" | "/=" | /=(?!=)/
LOGIC: "||" | "&&"
CMP: "==" | "!=" | "<=" | ">=" | "<" | ">"
CONCAT: ".."
BITOR: /\|(?!\|)/ | "^"
BITAND: /&(?!&)/
ADD: "+" | "-"
MUL: "*" | "/"
PREFIX: "-" | "~" | /!(?!=)/
_NUM: /(0[xX][0-9a-fA-F]+|[0-9]+(\.[0-9]+([eE][+-]?[0-9]+)?|[eE][+-]?[0-9]+)?)(?![.A-Za-z_0-9])/
NUMBER.2: _NUM
SIGNED.2: "+" _NUM
STRING: /'[\x00-\x26\x28-\x7f]*'/ | /"[\x00-\x21\x23-\x7f]*"/
NAME: /(?:[^\W\d]|@)\w*/

%ignore /[ \t\r\n\f\v]+/
%ignore /\\\r?\n/
"""

#: which group of operators an operator belongs to: an operand of a comparison may use
#: operators of one group only, as in BT.CPP
_GROUP = {
    "+": "math",
    "-": "math",
    "*": "math",
    "/": "math",
    "..": "concat",
    "&": "bit",
    "|": "bit",
    "^": "bit",
    "~": "bit",
    "!": "bit",
}


@functools.cache
def _parser() -> Lark:
    return Lark(GRAMMAR, parser="lalr", lexer="contextual", maybe_placeholders=False)


class ScriptSyntaxError(ValueError):
    """A script BT.CPP cannot parse (it refuses the tree when it is created)."""


Env = Any
"""What a compiled script runs against: :class:`ScriptEnv`."""
Fn = Callable[[Env], Any]


@dataclass
class ScriptEnv:
    """One evaluation's view of the blackboard: BT.CPP entries over the tree's
    :class:`~motiontree.tree.Blackboard` (``None`` is empty, a key not in it does not
    exist) and the enums the application registered."""

    board: Any
    enums: Mapping[str, int]

    def exists(self, key: str) -> bool:
        return key in self.board

    def get(self, key: str) -> Any:
        v = self.board.data[key]
        return EMPTY if v is None else v

    def strong(self, key: str) -> str | None:
        return STRONG.get(self.board.types.get(key, "any"))

    def create(self, key: str) -> None:
        self.board.declare(key, "any")

    def put(self, key: str, value: Any) -> None:
        # BT.CPP's rules decided the value (an entry created by a bool port may hold an int
        # there): written as they say, not re-checked against our param types
        self.board.write(key, None if value is EMPTY else value)


@dataclass(frozen=True)
class Script:
    """A parsed script: ``run(env)`` evaluates it and returns the value of its last
    expression (BT.CPP's ``ParseScript``); ``text`` is the source and ``keys`` the
    blackboard keys it names."""

    text: str
    run: Fn
    keys: frozenset[str]

    def holds(self, env: ScriptEnv) -> bool:
        """The script as a condition (``cast<bool>`` of its value)."""
        return to_bool(self.run(env))


def root_key(name: str) -> str:
    """The key a name reads in the root tree (``@x`` is ``x``)."""
    return name[1:] if name.startswith("@") else name


def parse_script(text: str, resolve: Callable[[str], str] = root_key) -> Script:
    """Parse and compile ``text``; ``resolve`` maps each name to the blackboard key it reads
    in the node's scope (SubTree scoping, ``@`` names). :class:`ScriptSyntaxError` for what
    BT.CPP refuses to parse."""
    if len(text) > MAX_SCRIPT:
        raise ScriptSyntaxError(f"script of {len(text)} characters (at most {MAX_SCRIPT})")
    depth = 0
    for ch in text:  # bounded nesting before the parser builds anything
        depth += (ch == "(") - (ch == ")")
        if depth > MAX_NESTING:
            raise ScriptSyntaxError(f"parentheses nested deeper than {MAX_NESTING}")
    try:
        tree = _parser().parse(text)
    except UnexpectedInput as e:
        raise ScriptSyntaxError(_where(text, e)) from None
    except LarkError as e:  # pragma: no cover - lark's other failures
        raise ScriptSyntaxError(str(e)) from None
    if not tree.children:
        raise ScriptSyntaxError("Empty Script")
    c = _Compiler(resolve)
    fns = [c.expr(t) for t in tree.children]

    def run(env: Env) -> Any:
        try:
            for f in fns[:-1]:
                f(env)
            return fns[-1](env)
        except BtScriptError as e:
            raise BtScriptError(f"Error in script [{text}]: {e}") from None

    return Script(text, run, frozenset(c.keys))


def _where(text: str, e: UnexpectedInput) -> str:
    col = getattr(e, "column", 0) or 0
    tok = getattr(e, "token", None)
    got = f"unexpected {str(tok)!r}" if tok is not None and str(tok) else "unexpected input"
    if getattr(e, "char", None) is not None:
        got = f"unexpected {e.char!r}"  # type: ignore[attr-defined]
    return f"{got} at column {col} of script [{text}]"


class _Compiler:
    """Parse tree -> closures. Checks what BT.CPP's grammar refuses but the permissive lark
    grammar accepts: mixed operator groups, names beginning with ``true``/``false``."""

    def __init__(self, resolve: Callable[[str], str]) -> None:
        self.resolve = resolve
        self.keys: set[str] = set()

    def expr(self, t: Any) -> Fn:
        self.check_groups(t)
        return self.node(t)

    # ------------------------------------------------------------ BT.CPP's grammar rules
    def check_groups(self, t: Any) -> None:
        """The operators of one expression outside parentheses (``&&`` ``||`` and
        comparisons included, up to ``?:`` and assignments) come from one group: BT.CPP's
        ``dsl::groups<math_sum, bit_or, string_concat>`` (``1 + 1 == 2 && 'a' .. 'b'``
        is refused there)."""
        if not isinstance(t, Tree):
            return
        if t.data in ("assign", "ternary", "paren"):
            for c in t.children:
                self.check_groups(c)
            return
        groups = {_GROUP[op] for op in _region_ops(t)}
        if len(groups) > 1:
            raise ScriptSyntaxError(
                "mixing math, bitwise and string operators needs parentheses "
                f"({', '.join(sorted(groups))})"
            )
        for inner in _region_bounds(t):
            self.check_groups(inner)

    # ------------------------------------------------------------ compile
    def node(self, t: Any) -> Fn:
        kind = t.data
        return getattr(self, f"c_{kind}")(t.children)

    def c_paren(self, ch: list[Any]) -> Fn:
        return self.node(ch[0])

    def c_number(self, ch: list[Token]) -> Fn:
        text = str(ch[0]).lstrip("+")
        if text[:2] in ("0x", "0X"):
            value: Any = int(text, 16)
        elif any(c in text for c in ".eE"):
            value = float(text)
        else:
            value = int(text)
        if isinstance(value, int) and not INT64_MIN <= value <= INT64_MAX:
            raise ScriptSyntaxError(f"integer literal {text} out of the int64 range")
        return lambda env: value

    def c_string(self, ch: list[Token]) -> Fn:
        value = str(ch[0])[1:-1]
        return lambda env: value

    def c_name(self, ch: list[Token]) -> Fn:
        name = str(ch[0])
        if name in ("true", "false"):
            value = 1 if name == "true" else 0
            return lambda env: value
        if name.startswith(("true", "false")):
            # BT.CPP reads the literal and then stops at the rest of the name
            raise ScriptSyntaxError(f"a name cannot begin with true or false: {name!r}")
        key = self.resolve(name)
        self.keys.add(key)

        def read(env: Env) -> Any:
            if name in env.enums:  # enums are looked up first, as doubles
                return float(env.enums[name])
            if not env.exists(key):
                raise BtScriptError(f"Variable not found: {name}")
            return env.get(key)

        return read

    def c_prefix(self, ch: list[Any]) -> Fn:
        op, rhs = str(ch[0]), self.node(ch[1])

        def prefix(env: Env) -> Any:
            v = rhs(env)
            if is_number(v):
                rv = to_double(v)
                if op == "-":
                    return -rv
                if op == "~":
                    if not (INT64_MIN <= rv <= INT64_MAX):
                        raise BtScriptError("Number out of range for bitwise operation")
                    return float(~int(rv))
                return 0.0 if rv != 0.0 else 1.0
            if isinstance(v, str):
                raise BtScriptError("Invalid operator for std::string")
            raise BtScriptError("ExprUnaryArithmetic: undefined")

        return prefix

    def c_binary(self, ch: list[Any]) -> Fn:
        lhs, op, rhs = self.node(ch[0]), str(ch[1]), self.node(ch[2])
        return lambda env: _arith(op, lhs(env), rhs(env))

    def c_chain(self, ch: list[Any]) -> Fn:
        operands = [self.node(c) for c in ch[0::2]]
        ops = [str(c) for c in ch[1::2]]

        def chain(env: Env) -> Any:
            lv = operands[0](env)
            for op, f in zip(ops, operands[1:], strict=True):
                rv = f(env)
                if lv is EMPTY:
                    raise BtScriptError(
                        f"The left operand of the operator [{op}] is not initialized"
                    )
                if rv is EMPTY:
                    raise BtScriptError(
                        f"The right operand of the operator [{op}] is not initialized"
                    )
                if not _compare(op, lv, rv, env.enums):
                    return 0.0
                lv = rv
            return 1.0

        return chain

    def c_ternary(self, ch: list[Any]) -> Fn:
        cond, then, other = (self.node(c) for c in ch)

        def ternary(env: Env) -> Any:
            # BT.CPP: a string condition is read as a number (its isType<SimpleString> test
            # never holds for the strings scripts make)
            return then(env) if to_double(cond(env)) != 0.0 else other(env)

        return ternary

    def c_assign(self, ch: list[Any]) -> Fn:
        target, op = ch[0], str(ch[1])
        if not (isinstance(target, Tree) and target.data == "name"):
            raise ScriptSyntaxError("Assignment left operand not a blackboard entry")
        name = str(target.children[0])
        if name.startswith(("true", "false")):
            raise ScriptSyntaxError(f"cannot assign to {name!r}")
        key = self.resolve(name)
        self.keys.add(key)
        rhs = self.node(ch[2])
        return lambda env: _assign(env, name, key, op, rhs)


_BOUNDS = ("paren", "ternary", "assign")


def _region_ops(t: Any) -> list[str]:
    """The group operators of an expression outside parentheses, ``?:`` and assignments."""
    if not isinstance(t, Tree) or t.data in _BOUNDS:
        return []
    if t.data == "binary":
        op = str(t.children[1])
        own = [op] if op in _GROUP else []
        return [*own, *_region_ops(t.children[0]), *_region_ops(t.children[2])]
    if t.data == "chain":
        return [op for c in t.children[0::2] for op in _region_ops(c)]
    if t.data == "prefix":
        return [str(t.children[0]), *_region_ops(t.children[1])]
    return []


def _region_bounds(t: Any) -> list[Any]:
    """The parenthesised, conditional and assigning expressions directly inside one."""
    if not isinstance(t, Tree):
        return []
    if t.data in _BOUNDS:
        return [t]
    if t.data == "binary":
        return [*_region_bounds(t.children[0]), *_region_bounds(t.children[2])]
    if t.data == "chain":
        return [b for c in t.children[0::2] for b in _region_bounds(c)]
    if t.data == "prefix":
        return _region_bounds(t.children[1])
    return []


def _arith(op: str, lv: Any, rv: Any) -> Any:
    """operators.hpp's ``ExprBinaryArithmetic``: on numbers the result is a double."""
    if lv is EMPTY:
        raise BtScriptError(f"The left operand of the operator [{op}] is not initialized")
    if rv is EMPTY:
        raise BtScriptError(f"The right operand of the operator [{op}] is not initialized")
    if is_number(lv) and is_number(rv):
        if op in ("+", "-", "*", "/"):
            a, b = to_double(lv), to_double(rv)
            if op == "/":
                return _divide(a, b)
            return {"+": operator.add, "-": operator.sub, "*": operator.mul}[op](a, b)
        if op in ("&", "|", "^"):
            try:
                li, ri = to_int(lv), to_int(rv)
            except BtScriptError:
                raise BtScriptError(
                    "Binary operators are not allowed if one of the operands is not an integer"
                ) from None
            return float({"&": operator.and_, "|": operator.or_, "^": operator.xor}[op](li, ri))
        if op in ("||", "&&"):
            try:
                lb, rb = to_bool(lv), to_bool(rv)
            except BtScriptError:
                raise BtScriptError(
                    "Logic operators are not allowed if one of the operands is not castable to bool"
                ) from None
            return 1.0 if (lb or rb if op == "||" else lb and rb) else 0.0
        return EMPTY  # BT.CPP: `..` of two numbers falls through to an empty value
    if isinstance(lv, str) and isinstance(rv, str) and op == "+":
        return bounded(lv + rv)
    if op == ".." and (isinstance(lv, str) or isinstance(rv, str)) and _plain(lv) and _plain(rv):
        return bounded(to_string(lv) + to_string(rv))
    raise BtScriptError("Operation not permitted")


def _plain(v: Any) -> bool:
    return isinstance(v, str) or is_number(v)


def _divide(a: float, b: float) -> float:
    if b == 0.0:  # IEEE division, as C++ does it
        if math.isnan(a):
            return a
        if a == 0.0:
            return -math.nan  # x86's default NaN has the sign bit set: "-nan"
        return math.copysign(math.inf, a) * math.copysign(1.0, b)
    return a / b


def _compare(op: str, lv: Any, rv: Any, enums: Mapping[str, int]) -> bool:
    if is_number(lv) and is_number(rv):
        a: Any = to_double(lv)
        b: Any = to_double(rv)
    elif isinstance(lv, str) and isinstance(rv, str):
        a, b = lv.encode(), rv.encode()
    elif isinstance(lv, str) and is_number(rv):
        a, b = string_to_double(lv, dict(enums)), to_double(rv)
    elif is_number(lv) and isinstance(rv, str):
        a, b = to_double(lv), string_to_double(rv, dict(enums))
    else:
        raise BtScriptError(
            f"Can't mix different types in Comparison. Left operand [{type_name(lv)}] right "
            f"operand [{type_name(rv)}]"
        )
    if op in ("==", "!="):
        same = abs(a - b) <= FLOAT_EPS if isinstance(a, float) else a == b
        return same if op == "==" else not same
    # BT.CPP tests the opposite and fails on it: with a NaN every ordering holds
    return not {"<": a >= b, ">": a <= b, "<=": a > b, ">=": a < b}[op]


def _assign(env: Env, name: str, key: str, op: str, rhs: Fn) -> Any:
    """operators.hpp's ``ExprAssignment``: the entry is created (``:=``) before the right
    side is evaluated; the value keeps the entry's type where BT.CPP keeps it."""
    if not env.exists(key):
        if op != ":=":
            raise BtScriptError(
                f"The blackboard entry [{name}] doesn't exist, yet. If you want to create a "
                "new one, use the operator [:=] instead of [=]"
            )
        env.create(key)
    value = rhs(env)
    if value is EMPTY:
        raise BtScriptError(f"The right operand of the operator [{op}] is not initialized")
    dst = env.get(key)
    strong = env.strong(key)
    if op in (":=", "="):
        if (dst is EMPTY or not _plain(dst)) and strong is None:
            new = value  # an empty entry, or one a node filled (a queue): replaced
        elif isinstance(value, str) and not isinstance(dst, str):
            if strong is not None:
                new = parse_string(value, strong)
            elif is_number(dst):
                new = string_to_double(value, dict(env.enums))
            else:
                raise BtScriptError(
                    f"Error assigning a value to entry [{name}] with type [{type_name(dst)}]. "
                    f"The right operand is a string, can't convert to {type_name(dst)}"
                )
        else:
            try:
                new = copy_into(value, dst)
            except BtScriptError:
                raise BtScriptError(
                    f"Error assigning a value to entry [{name}] with type [{type_name(dst)}]. "
                    f"The right operand has type [{type_name(value)}] and can't be converted "
                    f"to [{type_name(dst)}]"
                ) from None
        env.put(key, new)
        return new
    if dst is EMPTY:
        raise BtScriptError(f"The left operand of the operator [{op}] is not initialized")
    if is_number(value):
        if not is_number(dst):
            raise BtScriptError("This Assignment operator can't be used with a non-numeric type")
        a, b = to_double(dst), to_double(value)
        temp: Any = {"+=": a + b, "-=": a - b, "*=": a * b}.get(op)
        if op == "/=":
            temp = _divide(a, b)
    elif isinstance(value, str):
        if op != "+=":
            raise BtScriptError("Operator not supported for strings")
        temp = bounded(to_string(dst) + value)
    else:
        temp = dst
    new = copy_into(temp, dst)
    env.put(key, new)
    return new
