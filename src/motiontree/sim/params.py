"""Every dimension of the piston-insertion scene, in SI units, with the reason it matters.

The numbers that decide Table II of the paper (§IV-C) are all here:

* ``radial_clearance_m`` and ``chamfer_width_m`` decide how far off the head may land and
  still be guided in by an 80 N push (experiment A: up to ~``clearance + chamfer`` ≈ 1 mm).
* ``big_end_half_width_m`` sets the big end's clearance to the deck opening
  (:attr:`PistonSceneParams.big_end_clearance_m`); together with the rod swing the arm's
  horizontal motion excites (``pin_damping_nms``, ``pin_frictionloss_nm``) it decides whether
  the big end lands on the deck on the first descent (the paper's rod collision, Fig. 7c).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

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


DEFAULT_TIMESTEP_S = 0.001
"""Both robots' default physics step: one step per control period. The iiwa used 0.5 ms;
at 1 ms (implicitfast, the same gains) it is as stable, rests at the same ~1 µm
penetration, and the harness shows all of Fig. 7's mechanisms (A up to ~1.1-1.3 mm,
Shake from 2-5 mm, rod wedge, retry) — at half the physics cost. What grows is the 1 kHz
peak of impact transients (the head landing on the deck: ~1.1-1.9 kN sampled instead of
~0.85-1.75 kN); the tick-rate force maxima stay ~80-100 N."""
GANTRY_TIMESTEP_S = DEFAULT_TIMESTEP_S
"""Kept for callers of the old name: the gantry's step (now the common default)."""


def default_params(robot: str) -> PistonSceneParams:
    """The default scene parameters for ``robot`` ("iiwa" or "gantry"): the same for both."""
    del robot  # both robots share the defaults; the scene validates the robot kind
    return PistonSceneParams(timestep_s=DEFAULT_TIMESTEP_S)
