"""Allen's interval algebra on one axis (paper §III-A.3).

Objects are reduced to world-axis-aligned boxes (see :meth:`WorldModel.world_box`); on each
world axis x, y, z their extents are intervals, and exactly one of the 13 Allen relations
holds between two intervals — 39 spatial relations in all. ``allen_relation(a, b)`` reads
"a RELATION b", e.g. ``DURING`` means a lies strictly inside b.

Endpoints closer than ``tolerance_m`` count as equal so that ``meets``/``starts``/
``equals`` survive floating-point pose chaining. The classification stays a partition
(exactly one relation, inverses symmetric) as long as both intervals are longer than
``2 * tolerance_m``; :func:`allen_relation` rejects shorter ones.
"""

from __future__ import annotations

from enum import Enum

ALLEN_TOLERANCE_M = 1e-9
"""Default endpoint tolerance: far below any physical size, above chaining round-off."""


class AllenRelation(Enum):
    """The 13 relations of Allen's interval algebra, named as in the YAML spec."""

    BEFORE = "before"
    MEETS = "meets"
    OVERLAPS = "overlaps"
    STARTS = "starts"
    DURING = "during"
    FINISHES = "finishes"
    EQUALS = "equals"
    AFTER = "after"
    MET_BY = "met_by"
    OVERLAPPED_BY = "overlapped_by"
    STARTED_BY = "started_by"
    CONTAINS = "contains"
    FINISHED_BY = "finished_by"

    @property
    def inverse(self) -> AllenRelation:
        """The relation that holds with the arguments swapped."""
        return _INVERSE[self]

    @classmethod
    def from_name(cls, name: str) -> AllenRelation:
        """Look a relation up by its YAML name; ``ValueError`` lists the valid names."""
        try:
            return cls(name)
        except ValueError:
            names = ", ".join(r.value for r in cls)
            raise ValueError(f"unknown Allen relation {name!r}; expected one of {names}") from None


_INVERSE: dict[AllenRelation, AllenRelation] = {}
for _a, _b in (
    (AllenRelation.BEFORE, AllenRelation.AFTER),
    (AllenRelation.MEETS, AllenRelation.MET_BY),
    (AllenRelation.OVERLAPS, AllenRelation.OVERLAPPED_BY),
    (AllenRelation.STARTS, AllenRelation.STARTED_BY),
    (AllenRelation.DURING, AllenRelation.CONTAINS),
    (AllenRelation.FINISHES, AllenRelation.FINISHED_BY),
    (AllenRelation.EQUALS, AllenRelation.EQUALS),
):
    _INVERSE[_a] = _b
    _INVERSE[_b] = _a

AXES: dict[str, int] = {"x": 0, "y": 1, "z": 2}


def _cmp(u: float, v: float, tol: float) -> int:
    # Compare the difference, not ``u < v - tol``: fl(u - v) == -fl(v - u) exactly, so the
    # result is antisymmetric and swapping the arguments always gives the inverse relation.
    d = u - v
    if d < -tol:
        return -1
    if d > tol:
        return 1
    return 0


def allen_relation(
    a_lo: float, a_hi: float, b_lo: float, b_hi: float, tolerance_m: float = ALLEN_TOLERANCE_M
) -> AllenRelation:
    """The one Allen relation "a R b" between intervals ``[a_lo, a_hi]`` and ``[b_lo, b_hi]``.

    >>> allen_relation(0.4, 0.6, 0.0, 1.0)
    <AllenRelation.DURING: 'during'>
    """
    if not (a_hi - a_lo > 2 * tolerance_m and b_hi - b_lo > 2 * tolerance_m):
        raise ValueError(
            f"Allen intervals must be longer than 2*tolerance ({2 * tolerance_m} m): "
            f"a=[{a_lo}, {a_hi}], b=[{b_lo}, {b_hi}]"
        )
    end_vs_start = _cmp(a_hi, b_lo, tolerance_m)
    if end_vs_start < 0:
        return AllenRelation.BEFORE
    if end_vs_start == 0:
        return AllenRelation.MEETS
    start_vs_end = _cmp(a_lo, b_hi, tolerance_m)
    if start_vs_end > 0:
        return AllenRelation.AFTER
    if start_vs_end == 0:
        return AllenRelation.MET_BY
    # From here on the intervals share an interior.
    lo = _cmp(a_lo, b_lo, tolerance_m)
    hi = _cmp(a_hi, b_hi, tolerance_m)
    return _OVERLAP_TABLE[(lo, hi)]


# (compare starts, compare ends) -> relation, for intervals that share an interior.
_OVERLAP_TABLE: dict[tuple[int, int], AllenRelation] = {
    (0, 0): AllenRelation.EQUALS,
    (0, -1): AllenRelation.STARTS,
    (0, 1): AllenRelation.STARTED_BY,
    (1, 0): AllenRelation.FINISHES,
    (-1, 0): AllenRelation.FINISHED_BY,
    (1, -1): AllenRelation.DURING,
    (-1, 1): AllenRelation.CONTAINS,
    (-1, -1): AllenRelation.OVERLAPS,
    (1, 1): AllenRelation.OVERLAPPED_BY,
}
