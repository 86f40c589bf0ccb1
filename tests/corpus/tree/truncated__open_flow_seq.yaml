params:
  contributions: {type: list, description: motion contributions of this tick}
  align_step_m: {type: float, default: 0.02}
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
tree: {processor: Sequence, children: [Align