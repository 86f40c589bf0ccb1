"""Port values as BT.CPP strings and back, by the declared param type.

BT.CPP convention: numbers and strings as text, booleans ``true``/``false``, vectors
``1;2;3``, anything structured as ``json:...`` (BT.CPP >= 4.5 reads that prefix);
``{key}`` is a blackboard entry and ``{=}`` the entry of the port's own name.
"""

from __future__ import annotations

import json
import math
from typing import Any

from motiontree.tree import ParamSpec


def is_remap(text: str) -> bool:
    return len(text) >= 3 and text.startswith("{") and text.endswith("}") and " " not in text


def encode(value: Any, spec: ParamSpec | None = None) -> str:
    """A literal param value as a port string (vectors ``a;b;c`` only for vector params,
    strings of ``any`` params as JSON so they do not read back as numbers)."""
    kind = spec.type if spec is not None else "any"
    if isinstance(value, str) and kind == "any":
        return "json:" + json.dumps(value)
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


def decode(text: str, spec: ParamSpec) -> Any:
    """The value of a port string for ``spec``; ``ValueError`` says why it does not fit."""
    if text.startswith("json:"):
        try:
            value = json.loads(text[5:])
        except json.JSONDecodeError as e:
            raise ValueError(f"bad json: {e.msg}") from None
        if isinstance(value, list) and spec.type.startswith("vector"):
            value = [
                float(x) if isinstance(x, int) and not isinstance(x, bool) else x for x in value
            ]
    else:
        value = _scalar(text, spec)
    if not spec.check(value):
        raise ValueError(f"{text!r} is not a {spec.type}")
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
        return int(text)
    if t == "float":
        return float(text)
    if t.startswith("vector"):
        return [float(x) for x in text.split(";") if x.strip()]
    if t == "object":
        return int(text) if text.lstrip("-").isdigit() else text
    if t in ("mapping", "list"):
        raise ValueError(f"a {t} port needs a 'json:' value")
    if t == "any":
        for conv in (int, float):
            try:
                return conv(text)
            except ValueError:
                pass
    return text
