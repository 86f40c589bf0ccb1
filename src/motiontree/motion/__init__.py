"""motiontree.motion: the §II motion generator and the superposition of motion primitives.

Data (:class:`MotionConfig`, :class:`MotionContribution`) is separated from the function
that integrates it (:class:`MotionGenerator`); :func:`superpose` folds the contributions of
the active primitives into one config each tick. Depends on neither the tree nor the sim.
"""

from motiontree.motion.check import Issue, check_config, ensure_safe, errors
from motiontree.motion.config import (
    DEFAULT_A_MAX_M_PER_S2,
    DEFAULT_ALPHA_MAX_RAD_PER_S2,
    DEFAULT_OMEGA_MAX_RAD_PER_S,
    DEFAULT_STIFFNESS_N_PER_M,
    DEFAULT_STIFFNESS_NM_PER_RAD,
    DEFAULT_V_MAX_M_PER_S,
    MotionConfig,
    Sinusoid,
)
from motiontree.motion.contribution import KNOWN_KEYS, NON_ADDITIVE_KEYS, MotionContribution
from motiontree.motion.errors import MotionConfigError, UnsafeMotionConfig
from motiontree.motion.generator import MotionGenerator
from motiontree.motion.mg_output import Fault, MGOutput, attitude_error
from motiontree.motion.platform import Derived, Platform, derive
from motiontree.motion.presets import (
    aligning,
    circular_search,
    guarded_motion,
    lissajous_search,
    screwing,
    spiral_search,
    withdrawal,
)
from motiontree.motion.superpose import Conflict, Superposition, superpose

__all__ = [
    "DEFAULT_ALPHA_MAX_RAD_PER_S2",
    "DEFAULT_A_MAX_M_PER_S2",
    "DEFAULT_OMEGA_MAX_RAD_PER_S",
    "DEFAULT_STIFFNESS_NM_PER_RAD",
    "DEFAULT_STIFFNESS_N_PER_M",
    "DEFAULT_V_MAX_M_PER_S",
    "KNOWN_KEYS",
    "NON_ADDITIVE_KEYS",
    "Conflict",
    "Derived",
    "Fault",
    "Issue",
    "MGOutput",
    "MotionConfig",
    "MotionConfigError",
    "MotionContribution",
    "MotionGenerator",
    "Platform",
    "Sinusoid",
    "Superposition",
    "UnsafeMotionConfig",
    "aligning",
    "attitude_error",
    "check_config",
    "circular_search",
    "derive",
    "ensure_safe",
    "errors",
    "guarded_motion",
    "lissajous_search",
    "screwing",
    "spiral_search",
    "superpose",
    "withdrawal",
]
