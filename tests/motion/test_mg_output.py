"""The MG's output types and shared quaternion maths (src/motiontree/motion/mg_output.py)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from motiontree.motion.mg_output import attitude_error, quat_multiply, show_value


def test_show_value_is_repr_where_repr_works() -> None:
    assert show_value((1.0, float("nan"), [2, "x"])) == repr((1.0, float("nan"), [2, "x"]))
    assert show_value((5,)) == "(5,)"


def test_show_value_never_raises_on_a_huge_int() -> None:
    huge = 10**5000  # beyond Python's 4300-digit int-to-str limit
    assert show_value(huge) == "<int with 5001 digits>"
    assert show_value((1.0, huge)) == "(1.0, <int with 5001 digits>)"
    assert show_value([huge - 1]) == "[<int with 5000 digits>]"


unit = st.floats(-1.0, 1.0)


@given(st.tuples(unit, unit, unit, unit).filter(lambda q: sum(v * v for v in q) > 1e-3))
def test_attitude_error_of_a_quaternion_against_itself_is_zero(q: tuple[float, ...]) -> None:
    n = math.sqrt(sum(v * v for v in q))
    qn = tuple(v / n for v in q)
    assert attitude_error(qn, qn) == pytest.approx((0.0, 0.0, 0.0), abs=1e-9)


def test_quat_multiply_composes_rotations_about_one_axis() -> None:
    def about_z(a: float) -> tuple[float, float, float, float]:
        return (math.cos(a / 2), 0.0, 0.0, math.sin(a / 2))

    assert quat_multiply(about_z(0.3), about_z(0.4)) == pytest.approx(about_z(0.7))
    assert attitude_error(about_z(0.7), about_z(0.2)) == pytest.approx((0.0, 0.0, 0.5))
