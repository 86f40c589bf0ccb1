"""Every dimension of the piston-insertion scene, in SI units, with the reason it matters —
the one geometry source of the task: the scene (``mjcf_block``, ``mjcf_payload``) and the
controller's world model (``task.yaml`` through :func:`~motiontree.tasks.piston.scene.dimensions`)
are both built from a :class:`PistonSceneParams`.

Overrides (``--scene NAME=JSON``, a sweep's scene factors) replace one field with a plain
JSON value of the field's type: a number for a float field (an int is a number), an integer
for ``n_segments``, a list of as many numbers for a tuple field (``deck_center_m``), and for
``contact`` a mapping of the :class:`ContactParams` fields to change (the others keep their
values); :func:`params_from` checks them and names the bad one.

The numbers that decide Table II of the paper (§IV-C) are all here:

* ``radial_clearance_m`` and ``chamfer_width_m`` decide how far off the head may land and
  still be guided in by an 80 N push (experiment A: up to ~``clearance + chamfer`` ≈ 1 mm).
* ``big_end_half_width_m`` sets the big end's clearance to the deck opening
  (:attr:`PistonSceneParams.big_end_clearance_m`); together with the rod swing the arm's
  horizontal motion excites (``pin_damping_nms``, ``pin_frictionloss_nm``) it decides whether
  the big end lands on the deck on the first descent (the paper's rod collision, Fig. 7c).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any

from motiontree.sim.errors import SceneParameterError


@dataclass(frozen=True)
class ContactParams:
    """MuJoCo contact settings shared by every piston/block contact.

    Defaults are the ones that behaved in a trial on this machine: a stiff, near-hard
    contact (``solref`` time constant 2 ms, critically damped) whose impedance saturates
    after 0.5 mm, so the resting penetration at 80 N is a few micrometres — far below the
    0.1–0.5 mm radial clearance it must not eat up.
    """

    friction: float = 0.08
    solref_timeconst_s: float = 0.002
    solref_dampratio: float = 1.0
    solimp: tuple[float, float, float] = (0.95, 0.99, 0.0005)
    margin_m: float = 0.0
    multiccd: bool = True
    rod_friction: float = 0.3
    """Friction of the rod and big end (dry steel on the unoiled deck/crankcase face; the
    bore and head are oiled for assembly, hence the lower ``friction``). MuJoCo takes the
    larger coefficient of a pair, so this applies to every rod–block contact. It is what
    keeps a big end that landed on the deck there under the 80 N push (a wedge), instead of
    skidding back into the bore."""
    impratio: float = 10.0
    """Friction-to-normal impedance ratio (elliptic cones). MuJoCo's default 1 lets a
    resting, pushed head creep sideways under a small lateral load; 10 makes static
    friction hold as on the real deck."""
    ccd_tolerance_m: float = 1e-7
    """Convergence tolerance of MuJoCo's convex collider (default 1e-6). With the default,
    a head resting tilted across the deck-plate edge (the gantry's compliant wrist, the
    push drill of seed 1) was reported separated from the plate while it sank 2.4 mm into
    it, until one step found the whole depth at once: a 3.4 kN contact impulse in 1 ms
    and a kick to 0.6 m/s in a safe hold. At 1e-7 the contact is found as it forms."""


@dataclass(frozen=True)
class PistonSceneParams:
    """The generated MJCF scene: motor block with bore, piston with swinging rod, timing.

    World frame: z up. The nominal cylinder axis passes through ``deck_center_m`` (the
    centre of the bore's opening on the deck top). The tool point of every robot is the
    piston head's centre; with the reference quaternion (1, 0, 0, 0) the piston stands
    upright and its wrist pin is parallel to world y, so the rod swings in the x–z plane.

    Example::

        params = PistonSceneParams(radial_clearance_m=0.0003, chamfer_width_m=0.0008)
    """

    # --- timing -------------------------------------------------------------------------
    timestep_s: float = 0.001
    """Physics step; the robots' control period is 1 ms, so this must divide it. One step
    per control period for both robots (see :data:`DEFAULT_TIMESTEP_S`); 0.5 ms remains
    available for fidelity checks."""
    control_dt_s: float = 0.001
    """Control period of the joint-torque controllers (1 kHz, as the KUKA FRI)."""

    # --- motor block ----------------------------------------------------------------------
    deck_center_m: tuple[float, float, float] = (0.5, 0.0, 0.25)
    """Nominal bore opening centre on the deck top, world frame."""
    head_radius_m: float = 0.040
    """Piston head radius (the paper's engine: ~80 mm bore)."""
    radial_clearance_m: float = 0.0002
    """Bore radius minus head radius: the tight fit (0.1–0.5 mm)."""
    chamfer_width_m: float = 0.001
    """Radial width of the 45° lead-in chamfer at the bore's top edge."""
    chamfer_angle_rad: float = math.pi / 4
    """Chamfer face angle from the vertical (45° is the usual lead-in)."""
    bore_depth_m: float = 0.10
    """Length of the cylinder liner; the crankcase below it is open space."""
    wall_thickness_m: float = 0.03
    """Radial thickness of the liner ring (beyond it the deck plate continues)."""
    deck_half_size_m: float = 0.15
    """Half edge of the square deck plate around the bore."""
    deck_thickness_m: float = 0.02
    """Thickness of the deck plate outside the liner ring."""
    n_segments: int = 64
    """Convex pieces per ring (MuJoCo collides meshes as convex hulls, so the bore is a
    polygon of boxes whose flat faces are tangent to the bore circle)."""

    # --- piston and gripper ---------------------------------------------------------------
    head_height_m: float = 0.05
    """Piston head (crown + ring belt + skirt) length along its axis."""
    head_mass_kg: float = 0.45
    gripper_mass_kg: float = 0.6
    gripper_length_m: float = 0.08
    """Flange to the top of the piston head (fingers holding the crown)."""

    # --- connecting rod -------------------------------------------------------------------
    pin_offset_m: float = 0.01
    """Wrist pin below the head centre."""
    rod_length_m: float = 0.13
    """Pin to the big end's centre: the big end hangs ~14 cm below the head centre, so it
    reaches the deck while the head is still > 8 cm above (the paper's Branch 3 band)."""
    rod_half_width_m: float = 0.008
    """Half width of the rod shaft (a box, swing direction)."""
    rod_mass_kg: float = 0.35
    big_end_half_width_m: float = 0.033
    """Half extent of the big end in the swing direction (x in the piston frame). A FLAT-
    bottomed box: landing on the deck past the opening edge, its reaction acts outward of
    the rod axis and turns the rod further out, so it wedges instead of swinging in."""
    big_end_half_depth_m: float = 0.011
    """Half extent of the big end along the pin axis (y)."""
    big_end_half_height_m: float = 0.018
    big_end_mass_kg: float = 0.4
    pin_damping_nms: float = 0.012
    """Viscous damping of the wrist pin: sets how long the rod keeps swinging after the arm
    moved (decay time ≈ 2·I/c ≈ 1.5 s, so a 5 s Wait settles it, a quick descent does not)."""
    pin_frictionloss_nm: float = 0.001
    """Dry friction of the wrist pin (stops a residual sub-millimetre sway)."""
    pin_range_rad: float = 0.35
    """Rod swing limit where the rod meets the piston skirt."""

    contact: ContactParams = field(default_factory=ContactParams)

    def __post_init__(self) -> None:
        src = type(self).__name__
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, float) and not math.isfinite(value):
                raise SceneParameterError(src, f.name, f"must be finite, got {value}")
        positive = [
            "timestep_s", "control_dt_s", "head_radius_m", "radial_clearance_m",
            "chamfer_width_m", "chamfer_angle_rad", "bore_depth_m", "wall_thickness_m",
            "deck_half_size_m", "deck_thickness_m", "head_height_m", "head_mass_kg",
            "gripper_mass_kg", "gripper_length_m", "rod_length_m", "rod_half_width_m",
            "rod_mass_kg", "big_end_half_width_m", "big_end_half_depth_m",
            "big_end_half_height_m", "big_end_mass_kg", "pin_range_rad",
        ]  # fmt: skip
        for name in positive:
            if not getattr(self, name) > 0.0:
                raise SceneParameterError(src, name, f"must be > 0, got {getattr(self, name)}")
        for name in ("pin_damping_nms", "pin_frictionloss_nm", "pin_offset_m"):
            if getattr(self, name) < 0.0:
                raise SceneParameterError(src, name, "must be >= 0")
        ratio = self.control_dt_s / self.timestep_s
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise SceneParameterError(src, "timestep_s", "must divide control_dt_s")
        if self.chamfer_angle_rad >= math.pi / 2:
            raise SceneParameterError(src, "chamfer_angle_rad", "must be < pi/2")
        if self.n_segments < 48:
            raise SceneParameterError(src, "n_segments", "must be >= 48 for a round bore")
        if len(self.deck_center_m) != 3:
            raise SceneParameterError(src, "deck_center_m", "must have 3 components")
        corner = math.hypot(self.big_end_half_width_m, self.big_end_half_depth_m)
        if corner >= self.bore_radius_m:
            raise SceneParameterError(
                src, "big_end_half_width_m", "the big end must fit through the bore"
            )
        if self.rod_half_width_m >= self.big_end_half_width_m:
            raise SceneParameterError(src, "rod_half_width_m", "must be < big_end_half_width_m")
        if self.deck_half_size_m <= self.ring_outer_radius_m:
            raise SceneParameterError(src, "deck_half_size_m", "must exceed the liner ring")

    # --- derived dimensions ---------------------------------------------------------------
    @property
    def bore_radius_m(self) -> float:
        """Radius of the bore circle (the polygon's faces are tangent to it)."""
        return self.head_radius_m + self.radial_clearance_m

    @property
    def chamfer_height_m(self) -> float:
        """Vertical extent of the chamfer."""
        return self.chamfer_width_m / math.tan(self.chamfer_angle_rad)

    @property
    def opening_radius_m(self) -> float:
        """Radius of the bore opening at the deck top (bore plus chamfer)."""
        return self.bore_radius_m + self.chamfer_width_m

    @property
    def ring_outer_radius_m(self) -> float:
        return self.bore_radius_m + self.wall_thickness_m

    @property
    def big_end_clearance_m(self) -> float:
        """Radial room of the hanging, centred big end to the opening edge (swing direction):
        a lateral big-end offset beyond this lands its flat bottom on the deck."""
        return self.opening_radius_m - self.big_end_half_width_m

    @property
    def big_end_below_head_m(self) -> float:
        """Head centre to the big end's bottom with the rod hanging straight."""
        return self.pin_offset_m + self.rod_length_m + self.big_end_half_height_m

    @property
    def substeps(self) -> int:
        """Physics steps per control period."""
        return round(self.control_dt_s / self.timestep_s)


# --------------------------------------------------------------------------- overrides
def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _default(owner: type, name: str) -> Any:
    """The default of dataclass field ``name`` of ``owner`` (``MISSING`` if none)."""
    for f in dataclasses.fields(owner):
        if f.name == name:
            if f.default_factory is not dataclasses.MISSING:
                return f.default_factory()
            return f.default
    return dataclasses.MISSING


def _bad_value(default: Any, value: Any) -> str | None:
    """Why ``value`` cannot replace a field whose default is ``default`` (None: it can)."""
    if dataclasses.is_dataclass(default):
        cls = type(default)
        if not isinstance(value, Mapping):
            return f"must be a mapping of {cls.__name__} fields, got {value!r}"
        for key, item in value.items():
            sub = _default(cls, key)
            if sub is dataclasses.MISSING:
                return f"unknown {cls.__name__} field {key!r}"
            bad = _bad_value(sub, item)
            if bad is not None:
                return f"{key}: {bad}"
        return None
    if isinstance(default, bool):
        ok, kind = isinstance(value, bool), "true or false"
    elif isinstance(default, int):
        ok, kind = isinstance(value, int) and not isinstance(value, bool), "an integer"
    elif isinstance(default, float):
        ok, kind = _is_number(value), "a number"
    elif isinstance(default, tuple):
        ok = isinstance(value, list | tuple) and len(value) == len(default)
        ok = ok and all(_is_number(v) for v in value)
        kind = f"a list of {len(default)} numbers"
    else:
        return None
    return None if ok else f"must be {kind}, got {value!r}"


def bad_scene_override(name: str, value: Any) -> str | None:
    """Why ``value`` cannot be the override of scene field ``name`` (None: it can, or
    ``name`` is no field, which :func:`apply_scene_overrides` reports)."""
    default = _default(PistonSceneParams, name)
    if default is dataclasses.MISSING:
        return None
    return _bad_value(default, value)


def apply_scene_overrides(
    params: PistonSceneParams, overrides: Mapping[str, Any]
) -> PistonSceneParams:
    """``params`` with ``overrides`` in place (lists become tuples; a ``contact`` mapping
    changes only the ContactParams fields it names). An unknown name raises the replace's
    ``TypeError``; values are checked by :func:`bad_scene_override` beforehand."""
    values: dict[str, Any] = {}
    for name, value in overrides.items():
        current = getattr(params, name, None)
        if dataclasses.is_dataclass(current) and isinstance(value, Mapping):
            value = dataclasses.replace(current, **_tuples(value))  # type: ignore[type-var]
        elif isinstance(value, list):
            value = tuple(value)
        values[name] = value
    return dataclasses.replace(params, **values)


def _tuples(values: Mapping[str, Any]) -> dict[str, Any]:
    return {k: tuple(v) if isinstance(v, list) else v for k, v in values.items()}


def params_from(overrides: Mapping[str, Any]) -> PistonSceneParams:
    """The default :class:`PistonSceneParams` with ``overrides`` applied; an unknown name or
    a bad value is a :class:`SceneParameterError` naming the field."""
    for name, value in overrides.items():
        if _default(PistonSceneParams, name) is dataclasses.MISSING:
            known = ", ".join(f.name for f in fields(PistonSceneParams))
            raise SceneParameterError("scene", name, f"unknown scene parameter; known: {known}")
        bad = bad_scene_override(name, value)
        if bad is not None:
            raise SceneParameterError("scene", name, bad)
    return apply_scene_overrides(PistonSceneParams(), overrides)
