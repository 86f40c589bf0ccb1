"""The registry of primitive implementations."""

from __future__ import annotations

import pytest

from motiontree.tree import Registry

from .helpers import Counter


def test_register_as_call_and_decorator() -> None:
    lib = Registry()
    assert lib.register(Counter) is Counter
    lib.register(Counter, name="Count")
    assert lib.names() == ["Count", "Counter"] and "Counter" in lib and lib.get("Count") is Counter
    assert sorted(lib) == ["Count", "Counter"]
    assert lib.processor("Sequence") is not None and lib.processor("NoFail") is not None


def test_duplicate_names_and_non_primitives_are_rejected() -> None:
    lib = Registry()
    lib.register(Counter)

    class Other(Counter):
        pass

    with pytest.raises(ValueError, match="already registered"):
        lib.register(Other, name="Counter")
    with pytest.raises(ValueError, match="already registered"):
        lib.register(Counter, name="Sequence")  # a built-in processor's name
    with pytest.raises(TypeError, match="not a Primitive"):
        lib.register(int)  # type: ignore[type-var]
