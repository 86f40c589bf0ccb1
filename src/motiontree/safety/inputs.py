"""Validating motion parameter mappings from files: form *and* safety, with file and node.

A ConfigMotion-like primitive carries a mapping of Table I keys (``{k_3: 0.0, c_F3: -80}``)
from a tree file. :func:`check_motion_fields` builds its :class:`MotionContribution` (form:
unknown keys, shapes, NaN, negative values) and then screens it superposed over a default
base (safety: under-damped stiffness, non-positive limits, a constant force the MG can
never deliver), so an unsafe mapping is refused when the file is loaded rather than by a
hold in the middle of a run. :func:`load_motion_file` reads the corpus format::

    source: Push            # the primitive / node the mapping belongs to
    fields: {k_3: 0.0, c_F3: -80.0}

Example::

    check_motion_fields("Push", {"k_3": 20000.0}, file="insert.yaml", node="Insert/Push")
    # UnsafeMotionConfig: insert.yaml: node 'Insert/Push', source 'Push', field 'k_3': ...
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from motiontree.motion import (
    MotionConfig,
    MotionConfigError,
    MotionContribution,
    Platform,
    UnsafeMotionConfig,
    ensure_safe,
    superpose,
)
from motiontree.tree.loader import key_line
from motiontree.tree.yaml_marks import (
    DuplicateKeyError,
    bad_numbers,
    decode_error_line,
    load_yaml,
    yaml_error_line,
    yaml_error_reason,
)

MAX_MOTION_FILE_BYTES = 1024 * 1024


def _with_place(
    e: MotionConfigError, file: str | None, node: str | None, line: int = 0
) -> MotionConfigError:
    cls = UnsafeMotionConfig if isinstance(e, UnsafeMotionConfig) else MotionConfigError
    return cls(e.source, e.field, e.reason, file=file, node=node, line=line or e.line)


def check_motion_fields(
    source: str,
    fields: Mapping[str, Any],
    *,
    file: str | None = None,
    node: str | None = None,
    platform: Platform | None = None,
    base: MotionConfig | None = None,
) -> MotionContribution:
    """The validated contribution; raises :class:`MotionConfigError` (malformed) or
    :class:`UnsafeMotionConfig` (well-formed but unsafe) carrying ``file`` and ``node``."""
    try:
        contribution = MotionContribution(source, fields)
        config = superpose([contribution], base or MotionConfig()).config
        ensure_safe(config, platform or Platform(), source=source)
    except MotionConfigError as e:
        raise _with_place(e, file, node) from None
    return contribution


def _text(path: Path) -> str:
    try:
        if path.stat().st_size > MAX_MOTION_FILE_BYTES:
            raise MotionConfigError("<file>", "-", "file larger than 1 MB", file=str(path))
        return path.read_text(encoding="utf-8")
    except OSError as e:
        raise MotionConfigError(
            "<file>", "-", f"cannot read: {e.strerror}", file=str(path)
        ) from None
    except UnicodeDecodeError as e:
        raise MotionConfigError(
            "<file>",
            "-",
            f"not UTF-8 text: {e.reason} at byte {e.start}",
            file=str(path),
            line=decode_error_line(e),
        ) from None


def load_motion_file(path: str | Path) -> MotionContribution:
    """Read and check a ``{source, fields}`` YAML file (see module doc)."""
    p = Path(path)
    file = str(p)
    try:
        text = _text(p)
        doc = load_yaml(text, bad_numbers="keep")
    except DuplicateKeyError as e:  # well-formed YAML we refuse: not a syntax error
        raise MotionConfigError(
            "<file>", e.key, f"{e} (line {e.line})", file=file, line=e.line
        ) from None
    except yaml.YAMLError as e:
        raise MotionConfigError(
            "<file>",
            "-",
            f"YAML syntax: {yaml_error_reason(e)}",
            file=file,
            line=yaml_error_line(e, text),
        ) from None
    for where, bad in bad_numbers(doc):  # NaN / inf / overlong: the first, by its field
        source = doc.get("source") if isinstance(doc, dict) else None
        src = source if isinstance(source, str) and source else "<file>"
        field = where.removeprefix("fields.")
        node = src if src != "<file>" else None
        raise MotionConfigError(src, field, bad.message(), file=file, node=node, line=bad.line)
    if not isinstance(doc, dict):
        raise MotionConfigError(
            "<file>", "-", "expected a mapping with source and fields", file=file, line=1
        )
    unknown = sorted(str(k) for k in doc if k not in ("source", "fields"))
    if unknown:
        raise MotionConfigError(
            "<file>",
            unknown[0],
            "unknown key; expected source, fields",
            file=file,
            line=key_line(doc, unknown[0]),
        )
    source = doc.get("source")
    if not isinstance(source, str) or not source:
        raise MotionConfigError(
            "<file>",
            "source",
            "needs a non-empty string",
            file=file,
            line=key_line(doc, "source") if "source" in doc else 1,
        )
    if "fields" not in doc:
        raise MotionConfigError(source, "fields", "missing", file=file, node=source, line=1)
    fields = doc["fields"]
    try:
        return check_motion_fields(source, fields, file=file, node=source)
    except MotionConfigError as e:  # at the line of the field it names
        line = key_line(fields, e.field.split("[")[0]) if isinstance(fields, dict) else 0
        raise _with_place(e, file, source, line or key_line(doc, "fields")) from None
