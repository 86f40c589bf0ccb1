"""Simulation errors carry the parameter set, the field and the reason."""

from __future__ import annotations

from motiontree.sim.errors import SceneParameterError, SimulationError


def test_scene_parameter_error_fields() -> None:
    err = SceneParameterError("PistonSceneParams", "bore_depth_m", "must be > 0")
    assert isinstance(err, SimulationError) and isinstance(err, ValueError)
    assert (err.source, err.field, err.reason) == (
        "PistonSceneParams",
        "bore_depth_m",
        "must be > 0",
    )
    assert str(err) == "PistonSceneParams: field 'bore_depth_m': must be > 0"
