"""BehaviorTree.CPP's values as its scripts and built-in nodes see them (BT.CPP 4.8's
``BT::Any``, ``safe_any.hpp`` and ``operators.hpp``), on the Python values of a motiontree
blackboard.

A BT.CPP value is empty (:data:`EMPTY`, an entry created but never written: ``None`` on our
blackboard), a number (``int`` for BT.CPP's int64 — a ``bool`` is one too, as BT.CPP stores
booleans — or ``float`` for its double) or a string (``str``); anything else a primitive
wrote is opaque to scripts. The casts follow BT.CPP's rules, errors included: a string reads
as a number by its longest numeric prefix (``std::from_chars``), an int casts to bool only
when it is 0 or 1, a double to an int only when it is whole, a double prints with six
decimals (``std::to_string``). docs/interop.md, "Scripts", lists the rules and their tests.
"""

from __future__ import annotations

import math
import re
from typing import Any

INT64_MIN, INT64_MAX = -(2**63), 2**63 - 1
FLOAT_EPS = 1.1920928955078125e-07
"""``std::numeric_limits<float>::epsilon()``: BT.CPP's == on doubles is |a - b| <= this."""
MAX_EXACT_INT = 2**53 - 1
MAX_STRING = 1 << 20
"""A script building a longer string fails (resource bound: a string doubling each tick)."""


class BtScriptError(ValueError):
    """A BT.CPP script or built-in node failed while ticking, as BT.CPP throws (the node that
    ran it is named by the :class:`~motiontree.tree.SkillExecutionError` around it)."""


class _Empty:
    __slots__ = ()

    def __repr__(self) -> str:
        return "EMPTY"


EMPTY: Any = _Empty()
"""BT.CPP's empty ``Any``."""

_DOUBLE = re.compile(
    r"-?(?:inf(?:inity)?|nan(?:\([0-9A-Za-z_]*\))?|(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)",
    re.I,
)
_INT = re.compile(r"-?[0-9]+")

#: BT.CPP port types a motiontree param type stands for (an entry created by such a port
#: is strongly typed there); the others are BT.CPP's AnyTypeAllowed
STRONG = {"int": "int", "float": "double", "str": "string", "bool": "bool"}


def is_number(v: Any) -> bool:
    return isinstance(v, int | float)


def type_name(v: Any) -> str:
    """The C++ type BT.CPP names in its messages."""
    if v is EMPTY or v is None:
        return "empty"
    if isinstance(v, bool):
        return "bool"
    if isinstance(v, int):
        return "long"
    if isinstance(v, float):
        return "double"
    if isinstance(v, str):
        return "std::string"
    return type(v).__name__


def from_chars_double(text: str) -> float:
    """``std::from_chars`` into a double: the longest prefix that is a number."""
    m = _DOUBLE.match(text)
    if m is None:
        raise BtScriptError("Any failed string to number conversion")
    return float(m.group(0))


def from_chars_int(text: str) -> int:
    m = _INT.match(text)
    if m is None or not INT64_MIN <= int(m.group(0)) <= INT64_MAX:
        raise BtScriptError("Any failed string to number conversion")
    return int(m.group(0))


def _check(v: Any) -> Any:
    if v is EMPTY or v is None:
        raise BtScriptError("Any::cast failed because it is empty")
    return v


def to_double(v: Any) -> float:
    """``Any::cast<double>``."""
    v = _check(v)
    if isinstance(v, str):
        return from_chars_double(v)
    if isinstance(v, int):
        if abs(v) > MAX_EXACT_INT:
            raise BtScriptError(
                f"Loss of precision when converting a large integer number to floating point:{v}"
            )
        return float(v)
    if isinstance(v, float):
        return v
    raise BtScriptError(
        f"[Any::convert]: no known safe conversion between [{type_name(v)}] and [double]"
    )


def to_int(v: Any) -> int:
    """``Any::cast<int64_t>``."""
    v = _check(v)
    if isinstance(v, str):
        return from_chars_int(v)
    if isinstance(v, bool):
        return int(v)
    if isinstance(v, int):
        return v
    if isinstance(v, float):
        if not (math.isfinite(v) and v == round(v) and INT64_MIN <= v <= INT64_MAX):
            raise BtScriptError("Invalid floating point to integer conversion")
        return int(v)
    raise BtScriptError(
        f"[Any::convert]: no known safe conversion between [{type_name(v)}] and [long]"
    )


def to_bool(v: Any) -> bool:
    """``Any::cast<bool>``: an int only when 0 or 1, a double when it is not negative
    (true when not 0), never a string."""
    v = _check(v)
    if isinstance(v, bool):
        return v
    if isinstance(v, int):
        if v not in (0, 1):
            raise BtScriptError("Implicit casting to bool is not allowed")
        return v == 1
    if isinstance(v, float):
        if v < 0.0:  # BT.CPP converts to bool as to an unsigned type
            raise BtScriptError("Value is negative and can't be converted to unsigned")
        return v != 0.0
    raise BtScriptError(
        f"[Any::convert]: no known safe conversion between [{type_name(v)}] and [bool]"
    )


def to_string(v: Any) -> str:
    """``Any::cast<std::string>``: an int in decimal, a double as ``std::to_string``."""
    v = _check(v)
    if isinstance(v, str):
        return v
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan" if math.copysign(1.0, v) > 0 else "-nan"
        return "%f" % v  # noqa: UP031 - std::to_string is printf's %f
    raise BtScriptError(
        f"[Any::convert]: no known safe conversion between [{type_name(v)}] and [std::string]"
    )


def string_to_double(text: str, enums: dict[str, int]) -> float:
    """operators.hpp's ``StringToDouble``: ``true``/``false``, an enum name, or a number."""
    if text == "true":
        return 1.0
    if text == "false":
        return 0.0
    if text in enums:
        return float(enums[text])
    return from_chars_double(text)


_STOD = re.compile(
    r"\s*[+-]?(?:inf(?:inity)?|nan(?:\([0-9A-Za-z_]*\))?|0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|"
    r"\.[0-9a-fA-F]+)(?:[pP][+-]?[0-9]+)?|(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)",
    re.I,
)
#: BT.CPP's integer port types and their bounds (``ConvertWithBoundCheck``)
_BOUNDS = {
    "int": (-(2**31), 2**31 - 1),
    "unsigned": (0, 2**32 - 1),
    "int64": (INT64_MIN, INT64_MAX),
}
STATUSES = ("IDLE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED")


def parse_string(text: str, strong: str) -> Any:
    """``convertFromString<T>`` of a strongly typed entry or port: ``int`` (int32),
    ``unsigned`` (uint32), ``int64``, ``double``, ``bool``, ``string``, ``NodeStatus``
    (its name). Integers read their longest prefix, as ``std::from_chars`` does, and must
    fit the type; a double reads as ``std::stod``."""
    if strong == "string":
        return text
    if strong == "bool":
        if text in ("true", "True", "TRUE", "1"):
            return True
        if text in ("false", "False", "FALSE", "0"):
            return False
        raise BtScriptError(f"convertFromString(): invalid bool conversion of [{text}]")
    if strong in _BOUNDS:
        m = _INT.match(text)
        if m is None or not INT64_MIN <= int(m.group(0)) <= INT64_MAX:
            raise BtScriptError(f"Can't convert string [{text}] to integer")
        lo, hi = _BOUNDS[strong]
        v = int(m.group(0))
        if not lo <= v <= hi:
            raise BtScriptError(f"Value out of bound when converting [{text}] to integer")
        return v
    if strong == "double":
        m = _STOD.match(text)
        if m is None:
            raise BtScriptError(f"Can't convert string [{text}] to double (std::stod)")
        got = m.group(0).strip()
        return float.fromhex(got) if "x" in got.lower() else float(got)
    if strong == "NodeStatus":
        if text not in STATUSES:
            raise BtScriptError(f"Cannot convert this to NodeStatus: {text}")
        return text
    raise BtScriptError(f"no string conversion to [{strong}]")


def cast_to(v: Any, strong: str) -> Any:
    """``Any::cast<T>`` of an entry's value to a port's type (a string is parsed)."""
    if isinstance(v, str) and strong != "string":
        return parse_string(v, strong)
    if strong == "string":
        return to_string(v)
    if strong == "bool":
        return to_bool(v)
    if strong == "double":
        return to_double(v)
    if strong in _BOUNDS:
        n = to_int(v)
        lo, hi = _BOUNDS[strong]
        if not lo <= n <= hi:
            raise BtScriptError(f"Value outside the numerical limits of {strong}: {n}")
        return n
    if strong == "NodeStatus":
        raise BtScriptError(f"no conversion from [{type_name(v)}] to [NodeStatus]")
    return v


def copy_into(value: Any, dst: Any) -> Any:
    """``Any::copyInto``: ``value`` written over ``dst`` keeps ``dst``'s type (an int stays
    an int, a whole double becomes one); an empty ``dst`` takes ``value`` as it is."""
    if dst is EMPTY or dst is None:
        return value
    if type(value) is type(dst) or (isinstance(value, str) and isinstance(dst, str)):
        return value
    if is_number(value) and is_number(dst):
        if isinstance(dst, int):  # bool and int64: BT.CPP keeps both as int64
            return to_int(value)
        return to_double(value)
    raise BtScriptError("Any::copyInto fails")


def bounded(text: str) -> str:
    if len(text) > MAX_STRING:
        raise BtScriptError(f"a script string of more than {MAX_STRING} characters")
    return text
