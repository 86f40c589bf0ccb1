"""Our error types carry source, field, reason (and file/node when known)."""

from __future__ import annotations

from motiontree.motion import MotionConfigError, UnsafeMotionConfig


def test_unsafe_motion_config_is_a_motion_config_error_and_a_value_error() -> None:
    err = UnsafeMotionConfig("Align", "k_3", "under-damped")
    assert isinstance(err, MotionConfigError) and isinstance(err, ValueError)
    assert (err.source, err.field, err.reason, err.file, err.node) == (
        "Align",
        "k_3",
        "under-damped",
        None,
        None,
    )
    assert str(err) == "source 'Align', field 'k_3': under-damped"
