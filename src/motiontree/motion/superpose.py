"""Superposition: the active primitives' contributions folded into one MotionConfig."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

from motiontree.motion.config import MotionConfig
from motiontree.motion.contribution import MotionContribution


@dataclass(frozen=True, slots=True)
class Conflict:
    """Two or more contributions set the same non-additive field; ``winner`` is rightmost.

    ``sources`` and ``values`` are in tree order. ``agrees`` is True when all values are
    equal, i.e. the overlap is harmless (two Align primitives both setting ``k_3 = 0``).
    """

    field: str
    sources: tuple[str, ...]
    values: tuple[Any, ...]
    winner: str

    @property
    def agrees(self) -> bool:
        return all(v == self.values[0] for v in self.values)


class Superposition(NamedTuple):
    """The result of one merge: the config for the MG, its conflicts and its sources."""

    config: MotionConfig
    conflicts: tuple[Conflict, ...]
    sources: tuple[str, ...]


def _flat(base: MotionConfig) -> dict[str, Any]:
    flat = base._derived.get("flat")
    if flat is None:
        flat = {
            "x_g": base.x_g,
            "q_g": base.q_g,
            "x_off": base.x_off,
            "q_off": base.q_off,
            "F_w": base.F_w,
            "v_max": base.v_max,
            "omega_max": base.omega_max,
            "a_max": base.a_max,
            "alpha_max": base.alpha_max,
        }
        for i in range(3):
            flat[f"k_{i + 1}"] = base.k[i]
            flat[f"kappa_{i + 1}"] = base.kappa[i]
        base._derived["flat"] = flat
    return flat


_CACHE: dict[tuple[Any, ...], tuple[MotionConfig, Superposition]] = {}
_CACHE_SIZE = 512


def superpose(contributions: Sequence[MotionContribution], base: MotionConfig) -> Superposition:
    """Fold ``contributions`` (tree order, left to right) over ``base``.

    Rules (§II, §III-C, docs/motion.md): non-additive fields (goal, offset, stiffness,
    weight, limits) are overwritten in order, so the rightmost contribution wins as on the
    blackboard, and every overlap between contributions is reported as a :class:`Conflict`;
    excitation terms are wrench-space signals and add up: constants ``c`` sum per axis,
    sinusoids are appended as separate terms (each keeps its own frequency and phase).

    The same (base, contributions) objects give back the same Superposition object, so
    the MG sees an unchanged config by identity and the tick loop pays a dict lookup.
    """
    key = (id(base), *contributions)
    hit = _CACHE.get(key)
    if hit is not None and hit[0] is base:
        return hit[1]
    result = _merge(contributions, base)
    if len(_CACHE) >= _CACHE_SIZE:
        _CACHE.clear()
    _CACHE[key] = (base, result)
    return result


def _merge(contributions: Sequence[MotionContribution], base: MotionConfig) -> Superposition:
    flat = dict(_flat(base))
    owner: dict[str, str] = {}
    overlaps: dict[str, list[tuple[str, Any]]] = {}
    cfx, cfy, cfz = base.c_F
    ctx, cty, ctz = base.c_T
    fterms = base.force_excitation
    tterms = base.torque_excitation
    for c in contributions:
        assignments, cf, ct, ft, tt, src = c._plan
        for name, value in assignments:
            if name in owner:  # the previous owner's value is still in flat
                overlaps.setdefault(name, [(owner[name], flat[name])]).append((src, value))
            owner[name] = src
            flat[name] = value
        if cf is not None:
            cfx += cf[0]
            cfy += cf[1]
            cfz += cf[2]
        if ct is not None:
            ctx += ct[0]
            cty += ct[1]
            ctz += ct[2]
        if ft:
            fterms = fterms + ft
        if tt:
            tterms = tterms + tt
    config = MotionConfig._trusted(
        {
            "x_g": flat["x_g"],
            "q_g": flat["q_g"],
            "x_off": flat["x_off"],
            "q_off": flat["q_off"],
            "k": (flat["k_1"], flat["k_2"], flat["k_3"]),
            "kappa": (flat["kappa_1"], flat["kappa_2"], flat["kappa_3"]),
            "F_w": flat["F_w"],
            "c_F": (cfx, cfy, cfz),
            "c_T": (ctx, cty, ctz),
            "force_excitation": fterms,
            "torque_excitation": tterms,
            "v_max": flat["v_max"],
            "omega_max": flat["omega_max"],
            "a_max": flat["a_max"],
            "alpha_max": flat["alpha_max"],
        }
    )
    if not overlaps:
        return Superposition(config, (), tuple([c.source for c in contributions]))
    conflicts = tuple(
        Conflict(
            field=name,
            sources=tuple(s for s, _ in seen),
            values=tuple(v for _, v in seen),
            winner=seen[-1][0],
        )
        for name, seen in overlaps.items()
    )
    return Superposition(config, conflicts, tuple([c.source for c in contributions]))
