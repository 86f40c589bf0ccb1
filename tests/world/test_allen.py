"""Allen interval algebra: a partition of interval pairs, closed under inversion."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from motiontree.world.allen import ALLEN_TOLERANCE_M, AllenRelation, allen_relation

# Small integer grid endpoints make the equal-endpoint relations (meets, starts, …) common.
coord = st.integers(min_value=-6, max_value=6).map(float)


@st.composite
def interval(draw: st.DrawFn) -> tuple[float, float]:
    lo = draw(coord)
    length = draw(st.integers(min_value=1, max_value=6))
    return lo, lo + length


def textbook(a: tuple[float, float], b: tuple[float, float]) -> dict[AllenRelation, bool]:
    """Allen's definitions, written independently of the classifier under test."""
    (a0, a1), (b0, b1) = a, b
    R = AllenRelation
    return {
        R.BEFORE: a1 < b0,
        R.MEETS: a1 == b0,
        R.OVERLAPS: a0 < b0 < a1 < b1,
        R.STARTS: a0 == b0 and a1 < b1,
        R.DURING: b0 < a0 and a1 < b1,
        R.FINISHES: a1 == b1 and b0 < a0,
        R.EQUALS: a0 == b0 and a1 == b1,
        R.AFTER: b1 < a0,
        R.MET_BY: b1 == a0,
        R.OVERLAPPED_BY: b0 < a0 < b1 < a1,
        R.STARTED_BY: a0 == b0 and b1 < a1,
        R.CONTAINS: a0 < b0 and b1 < a1,
        R.FINISHED_BY: a1 == b1 and a0 < b0,
    }


@given(interval(), interval())
def test_exactly_one_textbook_relation_holds_and_matches_classifier(
    a: tuple[float, float], b: tuple[float, float]
) -> None:
    holds = [r for r, ok in textbook(a, b).items() if ok]
    assert len(holds) == 1
    assert allen_relation(a[0], a[1], b[0], b[1], tolerance_m=0.0) is holds[0]


@given(interval(), interval())
def test_inverse_holds_with_arguments_swapped(
    a: tuple[float, float], b: tuple[float, float]
) -> None:
    r = allen_relation(*a, *b)
    assert allen_relation(*b, *a) is r.inverse
    assert textbook(b, a)[r.inverse]


@given(
    st.floats(-1.0, 1.0),
    st.floats(1e-3, 1.0),
    st.floats(-1.0, 1.0),
    st.floats(1e-3, 1.0),
    st.floats(0.0, 4e-4),
)
def test_with_tolerance_still_symmetric(
    a0: float, la: float, b0: float, lb: float, tol: float
) -> None:
    r = allen_relation(a0, a0 + la, b0, b0 + lb, tol)
    assert allen_relation(b0, b0 + lb, a0, a0 + la, tol) is r.inverse


def test_all_thirteen_names_and_involutive_inverse() -> None:
    assert len(AllenRelation) == 13
    for r in AllenRelation:
        assert r.inverse.inverse is r
        assert AllenRelation.from_name(r.value) is r


def test_tolerance_absorbs_round_off() -> None:
    # 0.1 + 0.2 != 0.3 in floating point; they should still "meet".
    assert allen_relation(0.0, 0.1 + 0.2, 0.3, 1.0) is AllenRelation.MEETS
    assert allen_relation(0.0, 0.1 + 0.2, 0.3, 1.0, tolerance_m=0.0) is AllenRelation.OVERLAPS
    assert ALLEN_TOLERANCE_M < 1e-6


def test_degenerate_interval_is_rejected() -> None:
    with pytest.raises(ValueError, match="longer than"):
        allen_relation(0.0, 0.0, 0.0, 1.0)


def test_unknown_name_lists_valid_ones() -> None:
    with pytest.raises(ValueError, match="during"):
        AllenRelation.from_name("inside")
