"""Safe YAML loading that keeps line numbers for error messages.

Tree, task and motion files are read with the **YAML 1.2 core schema** (YAML 1.2.2
§10.3.2), not PyYAML's YAML 1.1 default: ``1e6`` and ``1E-3`` are numbers, and only
``true`` / ``false`` (in three spellings) are booleans, so a skill named ``No``, ``On`` or
``Yes`` stays a string. It is PyYAML's own resolver machinery
(:meth:`yaml.resolver.BaseResolver.add_implicit_resolver`) given the core schema's regular
expressions, so libyaml still does the parsing (``CSafeLoader``). Kept from YAML 1.1
because files rely on it and it cannot change a value's type silently: merge keys
(``<<: *base``).

Hardened against hostile files (docs/safety.md, "bad input"): only YAML's plain tags are
constructed (SafeLoader), an alias graph that would expand beyond
:data:`MAX_EXPANDED_NODES` ("billion laughs") is rejected before anything is built, and
numbers that are not finite (``.nan``, ``.inf``, ``1e400``) or too long to convert are
errors at their line: a NaN threshold would make every comparison false and silently
disable the guard it configures. With ``bad_numbers="keep"`` such a number is kept as a
:class:`BadNumber` — never a number — so that a loader can report it at the node and field
it was given for; that loader must then refuse every one (:func:`bad_numbers` finds them).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any, ClassVar, Literal

import yaml

from motiontree._errors import TransportableError

MAX_EXPANDED_NODES = 200_000
"""Upper bound on the node count of a document with its aliases expanded; a 10 000-node
tree file has ~100 000."""

_Base: type[yaml.SafeLoader] = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class LocDict(dict[str, Any]):
    """A mapping from YAML that knows its line (1-based) and the line of each key."""

    line: int = 0
    key_lines: dict[str, int]

    def line_of(self, key: str) -> int:
        return self.key_lines.get(key, self.line)


class LocList(list[Any]):
    """A sequence from YAML that knows its line and the line of each item."""

    line: int = 0
    item_lines: list[int]

    def line_of(self, i: int) -> int:
        return self.item_lines[i] if 0 <= i < len(self.item_lines) else self.line


class DuplicateKeyError(TransportableError, yaml.YAMLError):
    def __init__(self, key: str, line: int) -> None:
        self.key = key
        self.line = line
        super().__init__(f"duplicate key {key!r}")


class _MarkLoader(_Base):  # type: ignore[misc, valid-type]
    """SafeLoader (libyaml when available) building LocDict/LocList with the YAML 1.2 core
    schema's implicit types; rejects duplicate keys and numbers without a float value."""

    yaml_implicit_resolvers: ClassVar[dict[Any, list[tuple[str, re.Pattern[str]]]]] = {}
    """The core schema's resolvers only, not the YAML 1.1 ones SafeLoader has."""


# YAML 1.2.2 §10.3.2, the core schema; PyYAML tries them in this order, the first match wins
_CORE_INT = re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$")
_CORE_FLOAT = re.compile(
    r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
    r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"
)
for _tag, _regexp, _first in (
    ("tag:yaml.org,2002:null", re.compile(r"^(?:~|null|Null|NULL|)$"), ["~", "n", "N", ""]),
    ("tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), "tTfF"),
    ("tag:yaml.org,2002:int", _CORE_INT, "-+0123456789"),
    ("tag:yaml.org,2002:float", _CORE_FLOAT, "-+0123456789."),
    ("tag:yaml.org,2002:merge", re.compile(r"^(?:<<)$"), ["<"]),  # kept from YAML 1.1
):
    _MarkLoader.add_implicit_resolver(_tag, _regexp, list(_first))

NON_FINITE = "non-finite number"
"""The reason given for ``.nan``, ``.inf``, ``1e400``: NaN and inf are no parameter values."""
TOO_LONG = "integer of more than 4300 digits"


class BadNumber:
    """A number from YAML without a float value — ``.nan``, ``.inf``, ``1e400``, an integer
    of more than 4300 digits — kept (``load_yaml(..., bad_numbers="keep")``) with its text
    and line so the loader can name the node and field it was given for. Deliberately *not*
    a number: no type check accepts it; ``repr`` is its text (shortened when long)."""

    __slots__ = ("line", "reason", "text")

    def __init__(self, text: str, line: int, reason: str) -> None:
        self.text = text
        self.line = line
        self.reason = reason

    def __repr__(self) -> str:
        t = self.text
        return t if len(t) <= 40 else f"{t[:12]}...{t[-4:]} ({len(t)} characters)"

    def message(self) -> str:
        """``non-finite number .nan (NaN and inf are not allowed)``, and the like."""
        if self.reason == NON_FINITE:
            return f"{NON_FINITE} {self!r} (NaN and inf are not allowed)"
        return f"{self.reason}: {self!r}"


class _KeepLoader(_MarkLoader):
    """:class:`_MarkLoader` keeping numbers without a float value as :class:`BadNumber`."""


def _construct_map(loader: yaml.SafeLoader, node: yaml.MappingNode) -> LocDict:
    out = LocDict()
    out.line = node.start_mark.line + 1
    out.key_lines = {}
    loader.flatten_mapping(node)
    for k_node, v_node in node.value:
        key = loader.construct_object(k_node, deep=True)
        if not isinstance(key, str | int | float | bool) and key is not None:
            raise yaml.constructor.ConstructorError(
                None, None, "mapping keys must be scalars", k_node.start_mark
            )
        if key in out:
            raise DuplicateKeyError(str(key), k_node.start_mark.line + 1)
        out[key] = loader.construct_object(v_node, deep=True)  # type: ignore[index]
        out.key_lines[str(key)] = k_node.start_mark.line + 1
    return out


def _construct_seq(loader: yaml.SafeLoader, node: yaml.SequenceNode) -> LocList:
    out = LocList(loader.construct_object(v, deep=True) for v in node.value)
    out.line = node.start_mark.line + 1
    out.item_lines = [v.start_mark.line + 1 for v in node.value]
    return out


def _core_float(text: str) -> float:
    """The value of a YAML 1.2 float (or of an explicit ``!!float``); ValueError if none."""
    low = text.lower()
    if low in (".inf", "+.inf"):
        return math.inf
    if low == "-.inf":
        return -math.inf
    if low == ".nan":
        return math.nan
    return float(text)


def _core_int(text: str) -> int:
    """The value of a YAML 1.2 int: ``0o17`` octal, ``0x1F`` hexadecimal, decimal otherwise
    (a leading zero is no octal marker any more); ValueError if none or too long."""
    if text.startswith("0o"):
        return int(text[2:], 8)
    if text.startswith("0x"):
        return int(text[2:], 16)
    return int(text, 10)


def _number(loader: yaml.SafeLoader, node: yaml.ScalarNode, kind: str) -> Any:
    text = str(node.value)
    keep = isinstance(loader, _KeepLoader)
    try:
        value: float | int = _core_float(text) if kind == "float" else _core_int(text)
    except ValueError as e:
        too_long = "digits" in str(e)  # Python refuses int strings of > 4300 digits
        if too_long and keep:
            return BadNumber(text, node.start_mark.line + 1, TOO_LONG)
        problem = f"integer too large: {e}" if too_long else f"not a number ({kind}): {text!r}"
        raise yaml.constructor.ConstructorError(None, None, problem, node.start_mark) from None
    if isinstance(value, float) and not math.isfinite(value):
        if keep:
            return BadNumber(text, node.start_mark.line + 1, NON_FINITE)
        raise yaml.constructor.ConstructorError(
            None, None, f"{NON_FINITE} {text!r} (NaN/inf are not allowed)", node.start_mark
        )
    return value


def _construct_float(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> Any:
    return _number(loader, node, "float")


def _construct_int(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> Any:
    return _number(loader, node, "int")


_MarkLoader.add_constructor("tag:yaml.org,2002:map", _construct_map)
_MarkLoader.add_constructor("tag:yaml.org,2002:seq", _construct_seq)
_MarkLoader.add_constructor("tag:yaml.org,2002:float", _construct_float)
_MarkLoader.add_constructor("tag:yaml.org,2002:int", _construct_int)


class YamlLimitError(TransportableError, yaml.MarkedYAMLError):
    """A document that is well-formed YAML but beyond what we load (alias bomb, recursion,
    nesting too deep for the constructor)."""

    def __init__(self, problem: str, mark: Any = None) -> None:
        super().__init__(problem=problem, problem_mark=mark)


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [x for kv in node.value for x in kv]
    return []


def check_expansion(root: yaml.Node, limit: int = MAX_EXPANDED_NODES) -> int:
    """Node count of ``root`` with every alias expanded, computed on the shared node graph
    (linear in its distinct nodes); raises :class:`YamlLimitError` past ``limit`` or for a
    recursive alias."""
    size: dict[int, int] = {}
    open_: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, done = stack.pop()
        key = id(node)
        if done:
            open_.discard(key)
            total = 1 + sum(size[id(c)] for c in _children(node))
            if total > limit:
                raise YamlLimitError(
                    f"expands to more than {limit} nodes through aliases (alias bomb?)",
                    node.start_mark,
                )
            size[key] = total
            continue
        if key in size:
            continue
        if key in open_:
            raise YamlLimitError("recursive alias (a node contains itself)", node.start_mark)
        open_.add(key)
        stack.append((node, True))
        stack.extend((c, False) for c in _children(node) if id(c) not in size)
    return size[id(root)]


def load_yaml(text: str, *, bad_numbers: Literal["error", "keep"] = "error") -> Any:
    """Parse one YAML document safely (no arbitrary tags; the YAML 1.2 core schema) keeping
    line numbers. ``bad_numbers="keep"``: NaN, inf and overlong integers become
    :class:`BadNumber` instead of an error (the caller refuses them, naming the field)."""
    loader = (_KeepLoader if bad_numbers == "keep" else _MarkLoader)(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        if "*" in text:  # without an alias the node count is bounded by the text length
            check_expansion(node)
        try:
            return loader.construct_document(node)
        except RecursionError:  # the constructor recurses once per level
            depth, mark = _deepest(node)
            raise YamlLimitError(f"nesting too deep ({depth} levels)", mark) from None
    except RecursionError:
        raise YamlLimitError("nesting too deep") from None
    finally:
        loader.dispose()


def _deepest(root: yaml.Node) -> tuple[int, Any]:
    """The depth of the deepest node under ``root`` and its mark (iteratively: this runs
    when recursion failed)."""
    best, mark = 0, root.start_mark
    stack = [(root, 1)]
    seen: set[int] = set()
    while stack:
        node, depth = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        if depth > best:
            best, mark = depth, node.start_mark
        stack.extend((c, depth + 1) for c in _children(node))
    return best, mark


def bad_numbers(value: Any, path: str = "") -> Iterator[tuple[str, BadNumber]]:
    """Every :class:`BadNumber` inside ``value`` with its dotted path below ``path``
    (``fields.k_3``, ``children[1].timeout_s``), in document order."""
    stack: list[tuple[str, Any]] = [(path, value)]
    while stack:
        where, v = stack.pop()
        if isinstance(v, BadNumber):
            yield where, v
        elif isinstance(v, dict):
            stack.extend(reversed([(f"{where}.{k}" if where else str(k), x) for k, x in v.items()]))
        elif isinstance(v, list):
            stack.extend(reversed([(f"{where}[{i}]", x) for i, x in enumerate(v)]))


def line_of(value: Any, default: int = 0) -> int:
    return int(getattr(value, "line", default) or default)


def as_loc(d: dict[str, Any], line: int) -> LocDict:
    """``d`` as a :class:`LocDict` of ``line`` (a node written inline, without marks)."""
    out = LocDict(d)
    out.line = line
    out.key_lines = {}
    return out


def plain(v: Any) -> Any:
    """LocDict/LocList -> plain dict/list (values kept in a tree or task must not carry
    marks)."""
    if isinstance(v, dict):
        return {k: plain(x) for k, x in v.items()}
    if isinstance(v, list):
        return [plain(x) for x in v]
    return v


def yaml_error_line(e: yaml.YAMLError, text: str) -> int:
    """The 1-based line a YAML error is about: its problem (or context) mark, else — a
    reader error on a control character has only a character position — the line of that
    position in ``text``; never past the file's last line; 0 only when the error says
    nothing of where."""
    mark = getattr(e, "problem_mark", None) or getattr(e, "context_mark", None)
    if mark is not None:  # at the end of a truncated file PyYAML's mark is one line past it
        return min(int(mark.line) + 1, text.count("\n") + 1)
    position = getattr(e, "position", None)  # yaml.reader.ReaderError
    if isinstance(position, int):
        return text.count("\n", 0, position) + 1
    return 0


def yaml_error_reason(e: yaml.YAMLError) -> str:
    """What a YAML error says, without its mark (the caller gives file and line)."""
    if isinstance(e, yaml.reader.ReaderError):
        return f"unacceptable character #x{e.character:04x}: control characters are not allowed"
    return str(getattr(e, "problem", None) or e)


def decode_error_line(e: UnicodeDecodeError) -> int:
    """The 1-based line of the first byte that is not UTF-8 (the lines before it decode)."""
    return bytes(e.object).count(b"\n", 0, e.start) + 1


def read_text_file(p: Path, max_bytes: int, what: str, error: Callable[..., Exception]) -> str:
    """The UTF-8 text of the file ``p`` (a ``what``: "tree file", "task file", ...), read
    only when at most ``max_bytes`` long (bounded memory: a huge file is never read whole);
    else ``error(reason, line=N)`` raised, the loader's own error type naming the file —
    N the line of the first byte that is not UTF-8, 0 where no line is at fault."""
    try:
        size = p.stat().st_size
        if size > max_bytes:
            raise error(f"{what} is {size} bytes, more than {max_bytes}", line=0)
        return p.read_text(encoding="utf-8")
    except OSError as e:
        raise error(f"cannot read {what}: {e.strerror}", line=0) from None
    except UnicodeDecodeError as e:  # UTF-16 / Latin-1 / binary files
        raise error(
            f"not UTF-8 text: {e.reason} at byte {e.start}", line=decode_error_line(e)
        ) from None
