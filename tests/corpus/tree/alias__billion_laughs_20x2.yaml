params:
  l0: {type: list, default: &a0 [lol, lol, lol]}
  l1: {type: list, default: &a1 [*a0, *a0]}
  l2: {type: list, default: &a2 [*a1, *a1]}
  l3: {type: list, default: &a3 [*a2, *a2]}
  l4: {type: list, default: &a4 [*a3, *a3]}
  l5: {type: list, default: &a5 [*a4, *a4]}
  l6: {type: list, default: &a6 [*a5, *a5]}
  l7: {type: list, default: &a7 [*a6, *a6]}
  l8: {type: list, default: &a8 [*a7, *a7]}
  l9: {type: list, default: &a9 [*a8, *a8]}
  l10: {type: list, default: &a10 [*a9, *a9]}
  l11: {type: list, default: &a11 [*a10, *a10]}
  l12: {type: list, default: &a12 [*a11, *a11]}
  l13: {type: list, default: &a13 [*a12, *a12]}
  l14: {type: list, default: &a14 [*a13, *a13]}
  l15: {type: list, default: &a15 [*a14, *a14]}
  l16: {type: list, default: &a16 [*a15, *a15]}
  l17: {type: list, default: &a17 [*a16, *a16]}
  l18: {type: list, default: &a18 [*a17, *a17]}
  l19: {type: list, default: &a19 [*a18, *a18]}
  l20: {type: list, default: &a20 [*a19, *a19]}
skills:
  Done:
    primitive: Contribute
    params: {motion: stop, finish: true}
    pre:
      - {allen: [gripper, during, target, x]}
      - {distance: [gripper, target, z, "<=", 0.0]}
  Push:
    primitive: Contribute
    params: {motion: push}
    pre: {allen: [gripper, during, target, x]}
  Align:
    primitive: Contribute
    params: {motion: align}
  Branch1:
    params:
      gripper: {type: object, default: gripper}
      target: {type: object, default: hole}
    processor: Selector
    children: [Done, Push, Align]
tree:
  processor: ParallelFf
  name: Insert
  children:
    - skill: Branch1
    - skill: MotionCtrl
      remap: {step_m: align_step_m}
