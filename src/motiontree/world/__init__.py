"""motiontree.world: the scene graph, ontology, Allen algebra and conditions of skills.

See ``docs/world.md`` for the conventions (frames, quaternions ``w, x, y, z``, Turtle
format, condition YAML).
"""

from motiontree.world.allen import ALLEN_TOLERANCE_M, AllenRelation, allen_relation
from motiontree.world.errors import (
    ConditionEvaluationError,
    ConditionSpecError,
    OntologyError,
    TurtleFormatError,
    WorldError,
    WorldModelError,
)
from motiontree.world.model import WorldModel, WorldObject
from motiontree.world.ontology import Ontology

__all__ = [
    "ALLEN_TOLERANCE_M",
    "AllenRelation",
    "ConditionEvaluationError",
    "ConditionSpecError",
    "Ontology",
    "OntologyError",
    "TurtleFormatError",
    "WorldError",
    "WorldModel",
    "WorldModelError",
    "WorldObject",
    "allen_relation",
]
