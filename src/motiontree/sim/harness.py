"""A scripted insertion, no tree needed: shows the contact mechanisms of §IV-C in physics.

:class:`ScriptedInsertion` drives a robot backend with a small stand-in admittance law of
the paper's eq. (1)–(5) (m v̇ + b v = F̄_c + F_d, F_c = −K(x − (x_g + x_off)) + F_e) and a
hard-coded version of the Fig. 6 branches (Align → Push, Shake near the deck, lift-and-wait
when a force appears high above the target). It is *not* the project's motion generator
(``motiontree.motion``) nor its tree: it exists so the physics can be checked on its own.

Example::

    result = ScriptedInsertion(robot="gantry", misalignment_m=(0.0005, 0.0)).run()
    assert result.inserted
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from motiontree.robots._backend import SimRobotBase
from motiontree.robots.gantry import GantrySim
from motiontree.robots.iiwa import IiwaSim
from motiontree.robots.interface import Reference
from motiontree.sim.params import PistonSceneParams
from motiontree.sim.scene import PistonScene, RobotKind
from motiontree.sim.truth import Truth


@dataclass(frozen=True)
class ScriptParams:
    """Stand-in MG and branch thresholds (the paper's numbers where it gives them)."""

    mass_kg: float = 3.0
    damping_xy_ns_per_m: float = 150.0
    damping_z_ns_per_m: float = 1000.0
    """Heavy vertical damping: an 80 N push descends at ≤ 8 cm/s ("slowly moved down")."""
    align_stiffness_n_per_m: float = 300.0
    lift_stiffness_n_per_m: float = 300.0
    push_force_n: float = 80.0
    shake_amplitude_n: float = 10.0
    shake_frequency_hz: float = 2.0
    force_max_n: float = 120.0
    velocity_max_mps: float = 0.15
    align_tolerance_m: float = 0.001
    """Push starts once the reference is this close to the goal in x and y."""
    force_threshold_n: float = 10.0
    shake_below_m: float = 0.04
    check_collision_above_m: float = 0.08
    lift_m: float = 0.2
    wait_s: float = 5.0
    shake: bool = True
    check_collision: bool = True
    time_limit_s: float = 30.0


@dataclass
class ScriptResult:
    """What happened: outcome, first contacts and a 100 Hz trace of the run."""

    inserted: bool
    time_s: float
    max_force_n: float
    retries: int
    shook: bool
    rod_wedged: bool
    """The big end was on the block with the rod turned outward, head > 8 cm up."""
    head_on_deck: bool
    """The head rested on the deck (force high, head above the bore) at some point."""
    first_rod_contact_height_m: float | None
    first_head_contact_height_m: float | None
    final: Truth
    trace: dict[str, list[float]] = field(default_factory=dict)


class ScriptedInsertion:
    """One scripted insertion attempt on the iiwa or the gantry (see module docstring)."""

    def __init__(
        self,
        *,
        robot: RobotKind = "gantry",
        params: PistonSceneParams | None = None,
        script: ScriptParams | None = None,
        misalignment_m: tuple[float, float] = (0.0, 0.0),
        start_offset_m: tuple[float, float, float] = (0.0, 0.0, 0.2),
        rod_angle_rad: float = 0.0,
    ) -> None:
        self.script = script if script is not None else ScriptParams()
        self.scene = PistonScene(params, robot=robot)
        self.scene.set_misalignment(misalignment_m)
        self.goal = self.scene.nominal_target_position()  # what the controller believes
        start = self.goal + np.asarray(start_offset_m, dtype=float)
        cls: type[SimRobotBase] = IiwaSim if robot == "iiwa" else GantrySim
        self.robot = cls(self.scene, start_position=start)
        self.robot.reset(start, rod_angle_rad=rod_angle_rad)

    def run(self) -> ScriptResult:
        """Run the script until the piston is in or the time limit is up."""
        robot = self.robot
        dt = robot.control_dt_s
        st = _ScriptState(x=robot.state().position.copy(), v=np.zeros(3))
        n_steps = round(self.script.time_limit_s / dt)
        for k in range(n_steps):
            s = robot.state()
            t = s.time_s
            fd = s.wrench[:3]
            fnorm = float(np.linalg.norm(fd))
            height = float(s.position[2] - self.goal[2])
            shaking = self._branch(st, t, fnorm, height)
            fc = self._control_force(st, t, shaking)
            self._integrate(st, fc, fd, dt)
            robot.command(Reference(position=st.x, linear_velocity=st.v))
            robot.step(1)
            if k % 10 == 0 and self._observe(st, t, s.position, fd, fnorm):
                break
        return self._result(st)

    def _branch(self, st: _ScriptState, t: float, fnorm: float, height: float) -> bool:
        """The scripted branches (Fig. 6): move between align, push and lift; whether to
        shake this period."""
        sp, goal = self.script, self.goal
        if st.phase == "align" and np.all(np.abs(st.x[:2] - goal[:2]) < sp.align_tolerance_m):
            st.phase = "push"
        rod_hit = fnorm > sp.force_threshold_n and height > sp.check_collision_above_m
        if st.phase == "push" and rod_hit and sp.check_collision:
            st.phase, st.wait_until, st.retries = "lift", t + sp.wait_s, st.retries + 1
        if st.phase == "lift" and t >= st.wait_until:
            st.phase = "align"
        shaking = (
            sp.shake
            and st.phase == "push"
            and fnorm > sp.force_threshold_n
            and height < sp.shake_below_m
        )
        st.shook = st.shook or shaking
        return shaking

    def _control_force(self, st: _ScriptState, t: float, shaking: bool) -> np.ndarray:
        """eq. (4)/(5): attractor, push, excitation; eq. (3) saturation."""
        sp, goal, x = self.script, self.goal, st.x
        kxy = sp.align_stiffness_n_per_m
        fc = np.array([-kxy * (x[0] - goal[0]), -kxy * (x[1] - goal[1]), 0.0])
        if st.phase == "push":
            fc[2] = -sp.push_force_n
        elif st.phase == "lift":
            fc[2] = -sp.lift_stiffness_n_per_m * (x[2] - (goal[2] + sp.lift_m))
        if shaking:
            w = 2.0 * math.pi * sp.shake_frequency_hz * t
            fc[0] += sp.shake_amplitude_n * math.sin(w)
            fc[1] += sp.shake_amplitude_n * math.sin(w + math.pi / 2)
        norm = float(np.linalg.norm(fc))
        if norm > sp.force_max_n:
            fc *= sp.force_max_n / norm
        return fc

    def _integrate(self, st: _ScriptState, fc: np.ndarray, fd: np.ndarray, dt: float) -> None:
        """eq. (1)/(2): m v̇ + b v = F̄_c + F_d, v saturated at v_max; in place on st.v, st.x."""
        sp, v = self.script, st.v
        b = np.array([sp.damping_xy_ns_per_m, sp.damping_xy_ns_per_m, sp.damping_z_ns_per_m])
        v += dt * (fc + fd - b * v) / sp.mass_kg
        speed = float(np.linalg.norm(v))
        if speed > sp.velocity_max_mps:
            v *= sp.velocity_max_mps / speed
        st.x += v * dt

    def _observe(
        self, st: _ScriptState, t: float, position: np.ndarray, fd: np.ndarray, fnorm: float
    ) -> bool:
        """Every 10th period: note the first contacts and the wedge / on-deck states from
        the truth, append to the trace. Whether the piston is in."""
        sp, tr = self.script, self.scene.truth()
        if tr.rod_block_contact and st.first_rod is None:
            st.first_rod = tr.head_center_depth_m * -1.0
        if tr.head_bore_contact and st.first_head is None:
            st.first_head = tr.head_center_depth_m * -1.0
        if tr.rod_block_contact and -tr.head_center_depth_m > sp.check_collision_above_m:
            # A positive pin angle moves the big end towards −x (piston upright).
            outward = float(tr.big_end_offset_m[0] * -tr.rod_angle_rad) > 0.0
            st.rod_wedged = st.rod_wedged or (outward and tr.rod_force_n > 5.0)
        if tr.head_bore_contact and tr.head_force_n > 30.0 and tr.head_depth_m < 0.001:
            st.head_on_deck = True
        for key, val in (
            ("t", t), ("x", position[0]), ("y", position[1]),
            ("z", position[2]), ("fz", fd[2]), ("fnorm", fnorm),
            ("rod_angle", tr.rod_angle_rad), ("phase", _PHASE_CODES[st.phase]),
        ):  # fmt: skip
            st.trace[key].append(float(val))
        return bool(tr.inserted)

    def _result(self, st: _ScriptState) -> ScriptResult:
        final = self.scene.truth()
        return ScriptResult(
            inserted=final.inserted,
            time_s=final.time_s,
            max_force_n=final.max_contact_force_n,
            retries=st.retries,
            shook=st.shook,
            rod_wedged=st.rod_wedged,
            head_on_deck=st.head_on_deck,
            first_rod_contact_height_m=st.first_rod,
            first_head_contact_height_m=st.first_head,
            final=final,
            trace=st.trace,
        )


_PHASE_CODES = {"align": 0.0, "push": 1.0, "lift": 2.0}
"""The trace's numeric code of each phase."""


@dataclass
class _ScriptState:
    """The script's state during one run: its MG (x, v), branch, and what it has seen."""

    x: np.ndarray
    v: np.ndarray
    phase: str = "align"
    wait_until: float = 0.0
    retries: int = 0
    shook: bool = False
    rod_wedged: bool = False
    head_on_deck: bool = False
    first_rod: float | None = None
    first_head: float | None = None
    trace: dict[str, list[float]] = field(
        default_factory=lambda: {
            k: [] for k in ("t", "x", "y", "z", "fz", "fnorm", "rod_angle", "phase")
        }
    )


def shake_radius_m(
    amplitude_n: float, frequency_hz: float, mass_kg: float, damping_ns_per_m: float,
    stiffness_n_per_m: float = 0.0,
) -> float:  # fmt: skip
    """Radius of the circle a free (no contact) shake draws: A_F / |k − m ω² + i b ω|."""
    w = 2.0 * math.pi * frequency_hz
    return amplitude_n / abs(complex(stiffness_n_per_m - mass_kg * w * w, damping_ns_per_m * w))


def summarize(result: ScriptResult) -> dict[str, float | bool | int | None]:
    """Flat summary for printing."""
    return {
        "inserted": result.inserted,
        "time_s": round(result.time_s, 3),
        "max_force_n": round(result.max_force_n, 1),
        "retries": result.retries,
        "shook": result.shook,
        "rod_wedged": result.rod_wedged,
        "head_on_deck": result.head_on_deck,
        "first_rod_contact_height_m": result.first_rod_contact_height_m,
        "first_head_contact_height_m": result.first_head_contact_height_m,
        "head_depth_mm": round(result.final.head_depth_m * 1e3, 2),
    }


__all__ = [
    "ScriptParams",
    "ScriptResult",
    "ScriptedInsertion",
    "shake_radius_m",
    "summarize",
]
