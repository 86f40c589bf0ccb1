"""StaticContext: fixed bindings of params to world objects, and plain param values."""

from __future__ import annotations

from .helpers import ctx_for


def test_bindings_resolve_by_label_or_id() -> None:
    ctx = ctx_for()
    by_label = ctx.resolve("piston")
    assert by_label is not None and by_label.label == "piston"
    ctx.bindings = {"p": by_label.id, "none": None}
    by_id = ctx.resolve("p")
    assert by_id is not None and by_id.id == by_label.id
    assert ctx.resolve("none") is None and ctx.resolve("missing") is None


def test_values_are_the_plain_param_values() -> None:
    ctx = ctx_for()
    assert ctx.value("near_m") == 0.04 and ctx.value("missing") is None
