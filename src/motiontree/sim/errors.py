"""Errors raised by the simulation package, each naming what was wrong and where."""

from __future__ import annotations

from motiontree._errors import TransportableError


class SimulationError(TransportableError):
    """Base class of every error the MuJoCo side raises."""


class SceneParameterError(SimulationError, ValueError):
    """A scene parameter is invalid; names the parameter set, the field and the reason.

    Example: ``SceneParameterError("PistonSceneParams", "radial_clearance_m", "must be > 0")``.
    """

    def __init__(self, source: str, field: str, reason: str) -> None:
        self.source = source
        self.field = field
        self.reason = reason
        super().__init__(f"{source}: field '{field}': {reason}")


class ModelBuildError(SimulationError):
    """MuJoCo rejected the generated MJCF (a bug in the generator, reported with context)."""


class IkError(SimulationError):
    """Inverse kinematics found no joint configuration for a requested start pose."""
