"""Scene parameters: derived dimensions and typed validation errors naming the field."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from motiontree.sim.errors import SceneParameterError
from motiontree.tasks.piston.params import PistonSceneParams


def test_defaults_are_a_tight_fit_with_a_lead_in() -> None:
    p = PistonSceneParams()
    assert 0.0001 <= p.radial_clearance_m <= 0.0005
    assert p.bore_radius_m == pytest.approx(p.head_radius_m + p.radial_clearance_m)
    assert p.opening_radius_m == pytest.approx(p.bore_radius_m + p.chamfer_width_m)
    assert p.chamfer_height_m == pytest.approx(p.chamfer_width_m)  # 45°
    # the big end hangs far enough below the head for the paper's Branch 3 band (> 8 cm)
    assert p.big_end_below_head_m > 0.12
    # a settled rod passes up to 5 mm misalignment
    assert p.big_end_clearance_m > 0.005


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("radial_clearance_m", 0.0),
        ("head_radius_m", -0.04),
        ("timestep_s", 0.0003),  # does not divide the 1 ms control period
        ("n_segments", 12),
        ("chamfer_angle_rad", math.pi / 2),
        ("pin_damping_nms", -1.0),
        ("big_end_half_width_m", 0.045),  # would not fit through the bore
        ("bore_depth_m", math.nan),
    ],
)
def test_invalid_field_is_named(field: str, value: float) -> None:
    with pytest.raises(SceneParameterError) as info:
        PistonSceneParams(**{field: value})  # type: ignore[arg-type]
    assert info.value.field == field
    assert "PistonSceneParams" in str(info.value) and field in str(info.value)


@given(st.floats(0.00005, 0.001), st.floats(0.0002, 0.003), st.floats(0.2, 1.2))
def test_opening_is_always_wider_than_the_bore(
    clearance: float, chamfer: float, angle: float
) -> None:
    p = PistonSceneParams(
        radial_clearance_m=clearance, chamfer_width_m=chamfer, chamfer_angle_rad=angle
    )
    assert p.opening_radius_m > p.bore_radius_m > p.head_radius_m
    assert p.chamfer_height_m > 0.0


def test_overrides_are_checked_and_named() -> None:
    from motiontree.tasks.piston.params import params_from

    p = params_from({"chamfer_width_m": 0.0005, "contact": {"friction": 0.1}})
    assert p.chamfer_width_m == 0.0005 and p.contact.friction == 0.1
    assert p.contact.impratio == PistonSceneParams().contact.impratio  # the others kept
    for bad, field in (
        ({"nope_m": 1.0}, "nope_m"),
        ({"chamfer_width_m": "wide"}, "chamfer_width_m"),
        ({"contact": {"friction": "x"}}, "contact"),
        ({"deck_center_m": [0.5, 0.0]}, "deck_center_m"),
        ({"n_segments": 64.5}, "n_segments"),
    ):
        with pytest.raises(SceneParameterError) as info:
            params_from(bad)
        assert info.value.field == field
