"""The robot interface: references are validated, states expose the MG's inputs."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from motiontree.robot.interface import Reference, ReferenceError, RobotState, reference_floats

finite = st.floats(-10.0, 10.0, allow_nan=False)


def test_reference_defaults_are_upright_and_still() -> None:
    ref = Reference(position=np.array([0.1, 0.2, 0.3]))
    np.testing.assert_array_equal(ref.quaternion, [1.0, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(ref.linear_velocity, np.zeros(3))
    np.testing.assert_array_equal(ref.angular_velocity, np.zeros(3))


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"position": [0.0, 0.0]}, "position"),
        ({"position": [0.0, math.nan, 0.0]}, "position"),
        ({"position": [0.0, 0.0, 0.0], "quaternion": [0.0, 0.0, 0.0, 0.0]}, "quaternion"),
        ({"position": [0.0, 0.0, 0.0], "linear_velocity": [math.inf, 0, 0]}, "linear_velocity"),
        ({"position": [0.0, 0.0, 0.0], "angular_velocity": [0, 0]}, "angular_velocity"),
    ],
)
def test_bad_reference_names_its_field(kwargs: dict[str, object], field: str) -> None:
    with pytest.raises(ReferenceError) as info:
        Reference(**kwargs)  # type: ignore[arg-type]
    assert info.value.field == field
    assert field in str(info.value)


@given(st.lists(finite, min_size=4, max_size=4).filter(lambda q: sum(x * x for x in q) > 1e-6))
def test_reference_quaternion_is_normalised(q: list[float]) -> None:
    ref = Reference(position=np.zeros(3), quaternion=np.array(q))
    assert float(np.linalg.norm(ref.quaternion)) == pytest.approx(1.0, abs=1e-12)
    # same direction as given
    assert float(ref.quaternion @ np.asarray(q)) > 0.0


def test_reference_copies_its_inputs() -> None:
    pos = np.array([0.1, 0.2, 0.3])
    ref = Reference(position=pos)
    pos[0] = 5.0
    assert ref.position[0] == pytest.approx(0.1)


@given(st.lists(finite, min_size=6, max_size=6))
def test_state_force_norm_is_the_norm_of_the_force_part(w: list[float]) -> None:
    s = RobotState(
        time_s=0.0,
        position=np.zeros(3),
        quaternion=np.array([1.0, 0, 0, 0]),
        linear_velocity=np.zeros(3),
        angular_velocity=np.zeros(3),
        wrench=np.asarray(w),
    )
    assert s.force_norm_n == pytest.approx(math.hypot(*w[:3]))
    np.testing.assert_array_equal(s.torque, w[3:])


def test_default_orientation_and_twist_are_shared_read_only() -> None:
    ref = Reference(position=np.zeros(3))
    with pytest.raises(ValueError):
        ref.quaternion[0] = 0.0
    with pytest.raises(ValueError):
        ref.linear_velocity[0] = 1.0


@given(
    st.lists(finite, min_size=3, max_size=3),
    st.lists(finite, min_size=4, max_size=4).filter(lambda q: sum(x * x for x in q) > 1e-6),
    st.lists(finite, min_size=3, max_size=3),
    st.lists(finite, min_size=3, max_size=3),
)
def test_from_floats_is_the_constructor_without_its_copies(
    p: list[float], q: list[float], v: list[float], w: list[float]
) -> None:
    fast = Reference.from_floats(tuple(p), tuple(q), tuple(v), tuple(w))
    slow = Reference(np.array(p), np.array(q), np.array(v), np.array(w))
    for name in ("position", "quaternion", "linear_velocity", "angular_velocity"):
        np.testing.assert_array_equal(getattr(fast, name), getattr(slow, name))


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"position": (0.0, 0.0)}, "position"),
        ({"position": (0.0, math.nan, 0.0)}, "position"),
        ({"position": (0.0, 0.0, 0.0), "quaternion": (0.0, 0.0, 0.0, 0.0)}, "quaternion"),
        ({"position": (0.0, 0.0, 0.0), "linear_velocity": (math.inf, 0, 0)}, "linear_velocity"),
        ({"position": (0.0, 0.0, 0.0), "angular_velocity": (0, 0)}, "angular_velocity"),
        ({"position": (0.0, 0.0, 0.0), "angular_velocity": (0.0, "x", 0.0)}, "angular_velocity"),
    ],
)
def test_from_floats_names_the_bad_field(kwargs: dict[str, object], field: str) -> None:
    with pytest.raises(ReferenceError) as info:
        Reference.from_floats(**kwargs)  # type: ignore[arg-type]
    assert info.value.field == field


@given(
    p=st.tuples(*[st.floats(-2.0, 2.0)] * 3),
    q=st.tuples(*[st.floats(-1.0, 1.0)] * 4).filter(lambda q: sum(x * x for x in q) > 1e-6),
    v=st.tuples(*[st.floats(-1.0, 1.0)] * 3),
    w=st.tuples(*[st.floats(-1.0, 1.0)] * 3),
)
def test_reference_floats_are_the_from_floats_reference(
    p: tuple[float, ...], q: tuple[float, ...], v: tuple[float, ...], w: tuple[float, ...]
) -> None:
    ref = Reference.from_floats(p, q, v, w)
    vals = reference_floats(p, q, v, w)
    assert len(vals) == 13
    got = np.array(vals, dtype=float).tolist()
    assert got[0:3] == ref.position.tolist() and got[3:7] == ref.quaternion.tolist()
    assert got[7:10] == ref.linear_velocity.tolist()
    assert got[10:13] == ref.angular_velocity.tolist()


@pytest.mark.parametrize(
    ("args", "field"),
    [
        (((0.0, 0.0), (1.0, 0.0, 0.0, 0.0), (0.0,) * 3, (0.0,) * 3), "position"),
        (((0.0,) * 3, (1.0, 0.0, 0.0, 0.0), (0.0, math.inf, 0.0), (0.0,) * 3), "linear_velocity"),
        (((0.0,) * 3, (1.0, 0.0, 0.0, 0.0), (0.0,) * 3, ("a", 0.0, 0.0)), "angular_velocity"),
        (((0.0,) * 3, (0.0, 0.0, 0.0, 0.0), (0.0,) * 3, (0.0,) * 3), "quaternion"),
    ],
)
def test_reference_floats_name_the_bad_field(args: tuple[Any, ...], field: str) -> None:
    with pytest.raises(ReferenceError) as e:
        reference_floats(*args)
    assert e.value.field == field
