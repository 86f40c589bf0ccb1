"""motiontree.skills — the standard skill library (docs/skills.md).

Motion skills contribute partial MotionConfigs to the tick's motion channel
(:class:`ConfigMotion` and the §II presets); :class:`MotionCtrl` superposes them and hands
the result to the controller; :class:`Wait`, :class:`Check` and :class:`WaitUntil` are time
and condition leaves. :func:`standard_registry` registers them all::

    from motiontree.skills import standard_registry
    from motiontree.tree import load_tree

    tree = load_tree("polish.yaml", standard_registry(), world=world)
"""

from motiontree.skills.errors import SkillConfigError
from motiontree.skills.flow import FLOW_SKILLS, Check, Wait, WaitUntil
from motiontree.skills.motion import (
    MOTION_CHANNEL,
    MOTION_SKILLS,
    Aligning,
    CircularSearch,
    ConfigMotion,
    ConfigSink,
    GuardedMotion,
    LissajousSearch,
    MotionCtrl,
    MotionSkill,
    Screwing,
    SpiralSearch,
    Withdrawal,
)
from motiontree.tree import Registry


def standard_registry() -> Registry:
    """A fresh :class:`~motiontree.tree.Registry` with every skill of this library (and
    the built-in processors); add a task's own primitives to it with ``register``."""
    lib = Registry()
    for cls in (*MOTION_SKILLS, *FLOW_SKILLS):
        lib.register(cls)
    return lib


__all__ = [
    "FLOW_SKILLS",
    "MOTION_CHANNEL",
    "MOTION_SKILLS",
    "Aligning",
    "Check",
    "CircularSearch",
    "ConfigMotion",
    "ConfigSink",
    "GuardedMotion",
    "LissajousSearch",
    "MotionCtrl",
    "MotionSkill",
    "Screwing",
    "SkillConfigError",
    "SpiralSearch",
    "Wait",
    "WaitUntil",
    "Withdrawal",
    "standard_registry",
]
