"""Port values as BT.CPP strings and back, by the declared param type.

BT.CPP convention: numbers and strings as text, booleans ``true``/``false``, vectors
``1;2;3``, anything structured as ``json:...`` (BT.CPP >= 4.5 reads that prefix);
``{key}`` is a blackboard entry and ``{=}`` the entry of the port's own name.
"""

from __future__ import annotations

import json
import math
from typing import Any

from motiontree._errors import TransportableError
from motiontree.tree import ParamSpec


def is_remap(text: str) -> bool:
    return len(text) >= 3 and text.startswith("{") and text.endswith("}") and " " not in text


def encode(value: Any, spec: ParamSpec | None = None) -> str:
    """A literal param value as a port string (vectors ``a;b;c`` only for vector params;
    a string of an ``any`` param plain, as BT.CPP expects it, unless it would read back as
    something else — a number, ``json:...``, ``{key}`` — then as JSON)."""
    kind = spec.type if spec is not None else "any"
    if isinstance(value, str) and kind == "any":
        return value if _plain_text(value) else "json:" + json.dumps(value)
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float | str) and not (
        isinstance(value, str) and (value.startswith("json:") or is_remap(value))
    ):
        if isinstance(value, float) and not math.isfinite(value):
            return "json:" + json.dumps(value)
        return str(value)
    if hasattr(value, "tolist"):
        value = value.tolist()
    if (
        kind.startswith("vector")
        and isinstance(value, list | tuple)
        and value
        and all(isinstance(x, int | float) and not isinstance(x, bool) for x in value)
    ):
        return ";".join(repr(float(x)) if isinstance(x, float) else str(x) for x in value)
    return "json:" + json.dumps(value, separators=(",", ":"))


def shown(text: str) -> str:
    """``repr(text)``, shortened for messages (a 5000-digit number is not quoted whole)."""
    if len(text) <= 40:
        return repr(text)
    return f"{text[:16]!r}...{text[-4:]!r} ({len(text)} characters)"


class NonFiniteJsonError(TransportableError, ValueError):
    """A JSON value holds NaN / Infinity (or a number that overflows to inf); ``where`` is
    its place inside the value (``.force_threshold_n.default``, ``[2]``)."""

    def __init__(self, where: str, value: float) -> None:
        self.where = where
        super().__init__(f"non-finite number {value!r} (NaN and inf are not allowed)")


def json_value(text: str) -> Any:
    """JSON as RFC 8259 has it: no ``NaN`` / ``Infinity``, no number overflowing to inf
    (Python's json reads all three); :class:`NonFiniteJsonError` says where, ValueError why
    the text is no JSON."""
    try:
        value = json.loads(text)
    except json.JSONDecodeError as e:
        raise ValueError(f"bad json: {e.msg}") from None
    except RecursionError:
        raise ValueError("json nested too deeply") from None
    except ValueError:  # Python refuses int strings of > 4300 digits
        raise ValueError("bad json: an integer of more than 4300 digits") from None
    stack: list[tuple[str, Any]] = [("", value)]
    while stack:
        where, v = stack.pop()
        if isinstance(v, float) and not math.isfinite(v):
            raise NonFiniteJsonError(where, v)
        if isinstance(v, dict):
            stack.extend((f"{where}.{k}", x) for k, x in v.items())
        elif isinstance(v, list):
            stack.extend((f"{where}[{i}]", x) for i, x in enumerate(v))
    return value


def decode(text: str, spec: ParamSpec) -> Any:
    """The value of a port string for ``spec``; ``ValueError`` says why it does not fit."""
    if text.startswith("json:"):
        try:
            value = json_value(text[5:])
        except NonFiniteJsonError as e:
            if spec.finite:
                raise ValueError(f"{e}{' at ' + e.where if e.where else ''}") from None
            value = json.loads(text[5:])  # the ParamSpec allows them (finite=False)
        if isinstance(value, list) and spec.type.startswith("vector"):
            value = [
                float(x) if isinstance(x, int) and not isinstance(x, bool) else x for x in value
            ]
    else:
        value = _scalar(text, spec)
    for x in value if isinstance(value, list) else [value]:  # literal ports: nan, inf, 1e999
        if isinstance(x, float) and not math.isfinite(x) and spec.finite:
            raise ValueError(f"non-finite number {shown(text)} (NaN and inf are not allowed)")
    if not spec.check(value):
        raise ValueError(f"{shown(text)} is not a {spec.type}")
    return value


def _scalar(text: str, spec: ParamSpec) -> Any:
    t = spec.type
    if t == "bool":
        if text.lower() in ("true", "1"):
            return True
        if text.lower() in ("false", "0"):
            return False
        raise ValueError(f"{text!r} is not a bool (true/false)")
    if t == "int":
        return _int(text)
    if t == "float":
        return _float(text)
    if t.startswith("vector"):
        return [_float(x) for x in text.split(";") if x.strip()]
    if t == "object":
        return int(text) if text.lstrip("-").isdigit() else text
    if t in ("mapping", "list"):
        raise ValueError(f"a {t} port needs a 'json:' value")
    if t == "any":
        for conv in (_int, _float):
            try:
                return conv(text)
            except ValueError:
                pass
    return text


def _plain_text(text: str) -> bool:
    """Whether ``text`` written plainly reads back as this string for an ``any`` param."""
    if text.startswith("json:") or is_remap(text) or text.strip() != text or not text:
        return False
    for conv in (_int, _float):
        try:
            conv(text)
        except ValueError:
            continue
        return False
    return True


def _int(text: str) -> int:
    if len(text) > 4300 and text.strip().lstrip("+-").isdigit():  # Python's own limit
        raise ValueError(f"an integer of more than 4300 digits: {shown(text)}")
    try:
        return int(text)
    except ValueError:
        raise ValueError(f"{shown(text)} is not an integer") from None


def _float(text: str) -> float:
    try:
        return float(text)  # a 5000-digit number reads as inf: refused as non-finite
    except ValueError:
        raise ValueError(f"{shown(text)} is not a number") from None
