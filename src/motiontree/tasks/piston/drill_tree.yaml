# The fault drills' tree (motiontree.tasks.piston.drills): one motion and MotionCtrl.
# Variant "push" presses with push_n on the deck it rests on; "free" draws a circle in the
# air around the goal (the point 25 cm over the deck).
params:
  goal: {type: object, default: target}
  push_n: {type: float, default: -80.0, description: "the press force, N (down is negative)"}
skills:
  Press: {primitive: GuardedMotion, params: {force_n: $push_n}}
  Circle: {primitive: CircularSearch, params: {amplitude_n: 130.0, frequency_hz: 1.0}}
tree:
  processor: ParallelFf
  name: Drill
  children:
    - Press
    - Circle
    - {skill: MotionCtrl, params: {target: $goal}}
