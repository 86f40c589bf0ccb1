"""A contribution is validated once, names its source and field on bad input, then is frozen."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from motiontree.motion import KNOWN_KEYS, MotionConfigError, MotionContribution


def test_valid_contribution_keeps_its_fields_as_floats_and_tuples() -> None:
    c = MotionContribution("Push", {"k_3": 0, "c_F3": -80, "x_off": [0, 0, 0.2]})
    assert c.fields == {"k_3": 0.0, "c_F3": -80.0, "x_off": (0.0, 0.0, 0.2)}
    assert c.constant_force == (0.0, 0.0, -80.0)
    assert dict(c.assignments) == {"k_3": 0.0, "x_off": (0.0, 0.0, 0.2)}


def test_unknown_key_is_rejected_naming_source_and_field() -> None:
    with pytest.raises(MotionConfigError) as err:
        MotionContribution("Shake", {"A_F4": 1.0})
    assert err.value.source == "Shake" and err.value.field == "A_F4"
    assert "unknown" in err.value.reason


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_value_is_rejected(bad: float) -> None:
    with pytest.raises(MotionConfigError, match="finite") as err:
        MotionContribution("Push", {"c_F3": bad})
    assert err.value.field == "c_F3"


def test_non_finite_vector_component_is_rejected_naming_the_component() -> None:
    with pytest.raises(MotionConfigError) as err:
        MotionContribution("CheckCollision", {"x_off": [0.0, math.nan, 0.2]})
    assert err.value.field == "x_off[1]"


@pytest.mark.parametrize(
    ("key", "value"),
    [("x_g", [1.0, 2.0]), ("q_g", [1.0, 0.0, 0.0]), ("x_off", "0 0 1"), ("F_w", 3.0)],
)
def test_wrong_shape_is_rejected(key: str, value: object) -> None:
    with pytest.raises(MotionConfigError) as err:
        MotionContribution("P", {key: value})
    assert err.value.field == key


@pytest.mark.parametrize("key", ["k_1", "kappa_2", "v_max", "alpha_max", "A_F1", "f_T3"])
def test_negative_value_is_out_of_range(key: str) -> None:
    fields = {key: -1.0}
    if key.startswith("A_"):
        fields["f_F1"] = 1.0
    # a limit must be > 0 (zero allows no motion), the others >= 0
    with pytest.raises(MotionConfigError, match="> 0" if key.endswith("_max") else ">= 0"):
        MotionContribution("P", fields)


@pytest.mark.parametrize("key", ["v_max", "omega_max", "a_max", "alpha_max"])
def test_a_zero_limit_is_refused_when_written(key: str) -> None:
    # parameter validity is a load error (issue 14); a MotionConfig built in code may still
    # hold a zero limit, which check_config reports as non_positive_limit
    with pytest.raises(MotionConfigError, match=r"must be > 0, got 0\.0") as err:
        MotionContribution("P", {key: 0.0})
    assert err.value.field == key
    assert MotionContribution("P", {"k_1": 0.0}).fields["k_1"] == 0.0  # a zero gain is fine


def test_booleans_and_strings_are_not_numbers() -> None:
    with pytest.raises(MotionConfigError, match="number"):
        MotionContribution("P", {"k_1": True})
    with pytest.raises(MotionConfigError, match="number"):
        MotionContribution("P", {"k_1": "100"})


def test_non_unit_or_zero_quaternion_is_rejected() -> None:
    with pytest.raises(MotionConfigError, match="zero norm"):
        MotionContribution("P", {"q_g": [0, 0, 0, 0]})
    with pytest.raises(MotionConfigError, match="unit"):
        MotionContribution("P", {"q_g": [2, 0, 0, 0]})


def test_phase_in_degrees_is_converted_to_radians() -> None:
    c = MotionContribution("Shake", {"A_F2": 10.0, "f_F2": 2.0, "phi_F2_deg": 90.0})
    assert c.fields["phi_F2"] == pytest.approx(math.pi / 2)
    assert c.force_terms[0].phase_rad == pytest.approx(math.pi / 2)


def test_phase_given_twice_in_degrees_and_radians_is_rejected() -> None:
    with pytest.raises(MotionConfigError, match="together"):
        MotionContribution("S", {"A_F2": 1.0, "f_F2": 1.0, "phi_F2": 0.1, "phi_F2_deg": 5.0})


def test_sinusoid_without_frequency_or_frequency_without_amplitude_is_rejected() -> None:
    with pytest.raises(MotionConfigError, match="f_F1") as err:
        MotionContribution("S", {"A_F1": 10.0})
    assert err.value.field == "A_F1"
    with pytest.raises(MotionConfigError, match="without 'A_T2'"):
        MotionContribution("S", {"f_T2": 2.0})


@pytest.mark.parametrize("key", ["phi_F2_deg", "phi_T3_deg", "phi_F1"])
def test_an_orphan_phase_is_reported_under_the_key_as_written(key: str) -> None:
    with pytest.raises(MotionConfigError, match="given without") as err:
        MotionContribution("S", {key: 30.0})
    assert err.value.field == key


def test_one_contribution_gives_one_term_per_axis_with_amplitude() -> None:
    c = MotionContribution("Shake", {"A_F1": 10.0, "f_F1": 2.0, "A_F2": 10.0, "f_F2": 2.0})
    assert [(t.axis, t.amplitude, t.frequency_hz) for t in c.force_terms] == [
        (1, 10.0, 2.0),
        (2, 10.0, 2.0),
    ]
    assert c.force_terms[0].source == "Shake"


def test_contribution_is_immutable() -> None:
    c = MotionContribution("Align", {"k_3": 0.0})
    with pytest.raises(AttributeError):
        c.source = "other"
    with pytest.raises(TypeError):
        c.fields["k_3"] = 5.0  # type: ignore[index]


def test_error_message_names_file_and_node_when_a_loader_knows_them() -> None:
    err = MotionConfigError("Push", "c_F3", "must be finite", file="piston.yaml", node="Push")
    assert str(err) == "piston.yaml: node 'Push', source 'Push', field 'c_F3': must be finite"


@given(st.dictionaries(st.text(min_size=1, max_size=8), st.floats(allow_nan=True), max_size=4))
def test_arbitrary_input_is_accepted_or_rejected_with_a_typed_error(
    fields: dict[str, float],
) -> None:
    try:
        c = MotionContribution("Fuzz", fields)
    except MotionConfigError as err:
        assert err.source == "Fuzz" and err.field
    else:
        assert set(c.fields) <= KNOWN_KEYS
        assert all(math.isfinite(v) for v in c.fields.values() if isinstance(v, float))
