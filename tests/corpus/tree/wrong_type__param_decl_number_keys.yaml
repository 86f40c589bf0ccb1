params: {t: {1.5: x, 2: y}}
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
