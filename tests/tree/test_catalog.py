"""The names a tree file may use for processors and decorators."""

from motiontree.tree import DECORATORS, PROCESSORS, ForceSuccess


def test_catalog_names_match_classes() -> None:
    assert {n for n, f in PROCESSORS.items() if f().name != n} == set()
    assert set(PROCESSORS) >= {
        "Sequence",
        "SerialStar",
        "Selector",
        "SelectorStar",
        "ParallelFf",
        "ParallelFs",
    }
    assert DECORATORS["NoFail"][0] is ForceSuccess
    assert all(cls.is_decorator for cls, _ in DECORATORS.values())
